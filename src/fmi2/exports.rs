//! The C ABI: every function of the FMI 2.0 common and co-simulation API, exported unmangled.
//!
//! Each export is a one-liner into `guard`, which is the only place that
//! - turns the `fmi2Component` back into the `Instance` (NULL: `fmi2Error`, nothing to log to);
//! - checks the call against the function's allowed states ("fmi2X: Illegal call sequence.");
//! - runs the body under `catch_unwind`, so a panic never unwinds into the importer: it
//!   becomes `fmi2Fatal` (the instance goes to `fatal`) and is logged;
//! - logs the reason of every `fmi2Error` as "fmi2X: reason".
//!
//! Pointer arguments become slices in `slice` / `slice_mut` / `out` / `c_str` only:
//! a NULL array with a non-zero length is an `fmi2Error`, a NULL array of length 0 is fine.
//! The bodies are then safe code in `instance.rs` and `fmu_state.rs`.
//!
//! # Safety (every `unsafe` export)
//! The arguments must be what the FMI 2.0 standard says they are: `c` NULL or a component
//! returned by `fmi2Instantiate` and not yet freed, arrays valid for the given length, strings
//! NUL-terminated. Calls on one instance must not overlap (the standard's rule); different
//! instances are independent. FMU-state handles need no such promise: each instance keeps
//! its live states ([`FmuStates`](super::fmu_state::FmuStates)) and refuses, with
//! `fmi2Error`, any other pointer (freed, another instance's, garbage) without reading it.
//!
//! Not provided (each returns `fmi2Error` with a message): directional derivatives, output
//! derivatives, asynchronous steps (`fmi2CancelStep`, `fmi2GetStatus`, `fmi2GetStringStatus`,
//! `fmi2GetIntegerStatus`). `fmi2GetRealStatus(fmi2LastSuccessfulTime)` and
//! `fmi2GetBooleanStatus(fmi2Terminated)` (always false) answer.
//!
//! Its length (about 1000 lines) is the C API's: one short function per FMI 2.0 function, each
//! with the contract it keeps; split, the one list a reader checks against the standard would
//! be scattered.

// The standard's function names.
#![allow(non_snake_case, non_upper_case_globals)]

use super::component::Component;
use super::fmu_state::{self, FmuState};
use super::instance::{Instance, Interface};
use super::logging::Logger;
use super::state::{self, Api, State};
use super::types::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component,
    fmi2DoStepStatus, fmi2FMUstate, fmi2False, fmi2Integer, fmi2LastSuccessfulTime,
    fmi2ModelExchange, fmi2PendingStatus, fmi2Real, fmi2Status, fmi2StatusKind, fmi2String,
    fmi2Terminated, fmi2Type, fmi2ValueReference,
};
use crate::variables::GUID;
use libc::size_t;
use std::any::Any;
use std::ffi::{CStr, CString};
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// Every function this library exports: the complete FMI 2.0 common, co-simulation and
/// model-exchange API (for the packaging check against `nm -D` / the DLL's export table; the
/// model-exchange functions are in `me_exports.rs`).
pub const EXPORTED_FUNCTIONS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
];

pub(crate) type Outcome = Result<fmi2Status, String>;

pub(crate) fn ok(result: Result<(), String>) -> Outcome {
    result.map(|()| fmi2Status::fmi2OK)
}

pub(crate) fn panic_message(payload: &(dyn Any + Send)) -> &str {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s
    } else {
        "(no message)"
    }
}

/// Runs `body` on the instance behind `c` if `api` may be called in its state; see the
/// module docs for everything it takes care of.
pub(crate) fn guard<F>(c: fmi2Component, api: Api, body: F) -> fmi2Status
where
    F: FnOnce(&mut Instance) -> Outcome,
{
    guard_component(c, api, |component| body(&mut component.instance))
}

/// [`guard`] for the functions that also need the instance's FMU states.
pub(crate) fn guard_component<F>(c: fmi2Component, api: Api, body: F) -> fmi2Status
where
    F: FnOnce(&mut Component) -> Outcome,
{
    // SAFETY: a non-NULL component is a live one from `fmi2Instantiate`, and calls on one
    // instance do not overlap (module docs).
    let component = match unsafe { Component::from_handle(c) } {
        Some(component) => component,
        None => return fmi2Status::fmi2Error,
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let now = component.instance.state();
        if !now.is_in(api.mask) {
            let standard = component.instance.logger.standard();
            return Err(format!(
                "Illegal call sequence. The instance is in state {}; allowed in: {}.",
                now.name_in(standard),
                state::mask_names_in(api.mask, standard)
            ));
        }
        body(&mut *component)
    }));
    let inst = &mut component.instance;
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(reason)) => {
            let _ = catch_unwind(AssertUnwindSafe(|| {
                let message = format!("{}: {}", api.name, reason);
                inst.logger.status(fmi2Status::fmi2Error, &message);
            }));
            fmi2Status::fmi2Error
        }
        Err(payload) => {
            inst.core.state = State::Fatal;
            let _ = catch_unwind(AssertUnwindSafe(|| {
                let message = format!(
                    "{}: internal error (panic: {}); the instance can only be freed",
                    api.name,
                    panic_message(&*payload)
                );
                inst.logger.status(fmi2Status::fmi2Fatal, &message);
            }));
            fmi2Status::fmi2Fatal
        }
    }
}

/// The array `ptr[0..n]`; NULL is fine only for `n == 0`.
///
/// # Safety
/// A non-NULL `ptr` must be valid for `n` reads for as long as the slice is used.
pub(crate) unsafe fn slice<'a, T>(
    ptr: *const T,
    n: size_t,
    what: &'static str,
) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(format!("{} is NULL but its length is {}", what, n));
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(format!("{}: length {} is impossible", what, n));
    }
    // SAFETY: `ptr` is not NULL, so by the caller's contract it is aligned and valid for `n`
    // reads while the slice is used; `n` elements fit in `isize::MAX` bytes (checked above).
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The writable array `ptr[0..n]`; NULL is fine only for `n == 0`.
///
/// # Safety
/// A non-NULL `ptr` must be valid for `n` writes, and not aliased, while the slice is used.
pub(crate) unsafe fn slice_mut<'a, T>(
    ptr: *mut T,
    n: size_t,
    what: &'static str,
) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(format!("{} is NULL but its length is {}", what, n));
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(format!("{}: length {} is impossible", what, n));
    }
    // SAFETY: `ptr` is not NULL, so by the caller's contract it is aligned, valid for `n`
    // writes and not aliased while the slice is used; `n` elements fit in `isize::MAX` bytes
    // (checked above).
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The output argument `*ptr`.
///
/// # Safety
/// A non-NULL `ptr` must be valid for writes while the reference is used.
pub(crate) unsafe fn out<'a, T>(ptr: *mut T, what: &'static str) -> Result<&'a mut T, String> {
    // SAFETY: `as_mut` checks for NULL; a non-NULL `ptr` is aligned and valid for writes
    // while the reference is used (the caller's contract).
    unsafe { ptr.as_mut() }.ok_or_else(|| format!("{} is NULL", what))
}

/// The string argument `ptr`.
///
/// # Safety
/// A non-NULL `ptr` must be NUL-terminated and stay valid while the reference is used.
pub(crate) unsafe fn c_str<'a>(ptr: fmi2String, what: &'static str) -> Result<&'a str, String> {
    if ptr.is_null() {
        return Err(format!("{} is NULL", what));
    }
    // SAFETY: `ptr` is not NULL, so by the caller's contract it is NUL-terminated and valid
    // while the reference is used.
    unsafe { CStr::from_ptr(ptr) }
        .to_str()
        .map_err(|_| format!("{} is not UTF-8", what))
}

fn status_kind_name(kind: fmi2StatusKind) -> String {
    match kind {
        fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        fmi2PendingStatus => "fmi2PendingStatus".into(),
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        fmi2Terminated => "fmi2Terminated".into(),
        other => format!("unknown status kind {}", other),
    }
}

fn not_provided(kind: fmi2StatusKind, why: &str) -> Outcome {
    Err(format!(
        "{} is not provided: {}",
        status_kind_name(kind),
        why
    ))
}

/// "default": the standard's platform types.
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    b"default\0".as_ptr() as *const c_char
}

/// "2.0".
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    b"2.0\0".as_ptr() as *const c_char
}

/// Switches logging categories (see `logging.rs`): none given means all (on) or all debug
/// categories (off).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: size_t,
    categories: *const fmi2String,
) -> fmi2Status {
    guard(c, state::SET_DEBUG_LOGGING, |i| {
        // SAFETY: `categories` is NULL or `nCategories` readable string pointers (module docs).
        let pointers = unsafe { slice(categories, nCategories, "categories") }?;
        let mut names = Vec::with_capacity(pointers.len());
        for &p in pointers {
            // SAFETY: each category name is NULL or a NUL-terminated string (module docs).
            names.push(unsafe { c_str(p, "a category name") }?);
        }
        ok(i.logger.set_debug_logging(loggingOn != fmi2False, &names))
    })
}

/// The instance data of `fmi2Instantiate` once its arguments are checked.
///
/// # Safety
/// `fmuGUID` and `fmuResourceLocation` must each be NULL or NUL-terminated.
unsafe fn instantiate(
    logger: Logger,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
) -> Result<Box<Component>, String> {
    let interface = match fmuType {
        fmi2CoSimulation => Interface::CoSimulation,
        fmi2ModelExchange => Interface::ModelExchange,
        other => {
            return Err(format!(
                "fmuType {} is neither fmi2ModelExchange ({}) nor fmi2CoSimulation ({})",
                other, fmi2ModelExchange, fmi2CoSimulation
            ))
        }
    };
    // SAFETY: NULL or NUL-terminated (the caller's contract).
    unsafe { check_token(fmuGUID, "GUID") }?;
    // Resources are not read: any location, or none, will do.
    // SAFETY: as above.
    let location = unsafe { location_text(fmuResourceLocation) };
    logger.event(|| format!("instantiated (resource location {} not needed)", location));
    Ok(Box::new(Component::with_interface(logger, interface)))
}

/// Why `fmi2Instantiate` made no instance.
enum NotInstantiated {
    /// An argument was refused: the reason, to be logged as `fmi2Error`.
    Refused(String),
    /// Already logged (a caught panic, reported as `fmi2Fatal`): nothing more to say.
    Logged,
}

/// The common end of `fmi2Instantiate` and FMI 3.0's instantiate functions (`function`):
/// unless `checked` refused the arguments, `make` builds the component under
/// `catch_unwind`; a refusal is logged as `fmi2Error`, a panic as `fmi2Fatal`, and both give
/// NULL.
pub(crate) fn create<F>(
    logger: Logger,
    function: &str,
    checked: Result<(), String>,
    make: F,
) -> fmi2Component
where
    F: FnOnce(Logger) -> Result<Box<Component>, String>,
{
    let backup = logger.clone();
    let result = checked.map_err(NotInstantiated::Refused).and_then(|()| {
        catch_unwind(AssertUnwindSafe(|| {
            make(logger).map_err(NotInstantiated::Refused)
        }))
        .unwrap_or_else(|payload| {
            backup.status(
                fmi2Status::fmi2Fatal,
                &format!(
                    "{}: internal error (panic: {})",
                    function,
                    panic_message(&*payload)
                ),
            );
            Err(NotInstantiated::Logged)
        })
    });
    match result {
        Ok(component) => component.into_raw(),
        Err(NotInstantiated::Refused(reason)) => {
            backup.status(fmi2Status::fmi2Error, &format!("{}: {}", function, reason));
            ptr::null_mut()
        }
        Err(NotInstantiated::Logged) => ptr::null_mut(),
    }
}

/// Checks the `what` argument (`fmuGUID`, `instantiationToken`) against [`GUID`].
///
/// # Safety
/// `token` must be NULL or NUL-terminated.
pub(crate) unsafe fn check_token(token: *const c_char, what: &str) -> Result<(), String> {
    if token.is_null() {
        return Err(format!("expected {} {} but was NULL", what, GUID));
    }
    // SAFETY: not NULL, so NUL-terminated (the caller's contract).
    let given = unsafe { CStr::from_ptr(token) };
    if given.to_bytes() != GUID.as_bytes() {
        return Err(format!(
            "expected {} {} but was {}",
            what,
            GUID,
            given.to_string_lossy()
        ));
    }
    Ok(())
}

/// The resource location or path argument, for the log (resources are not read).
///
/// # Safety
/// `location` must be NULL or NUL-terminated.
pub(crate) unsafe fn location_text(location: *const c_char) -> String {
    if location.is_null() {
        "NULL".into()
    } else {
        // SAFETY: not NULL, so NUL-terminated (the caller's contract).
        unsafe { CStr::from_ptr(location) }
            .to_string_lossy()
            .into_owned()
    }
}

/// Creates an instance: checks the type (model exchange or co-simulation), the GUID and the callbacks
/// (`logger` may be NULL: no logging; the memory callbacks are accepted and never used) and
/// copies the name. Returns NULL on failure, after logging why if there is a logger.
///
/// # Safety
/// See the module docs; `functions` must point to a valid struct (it is copied).
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let _ = visible; // no user interface to show
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `functions` is NULL or points to a valid struct (module docs), copied here.
        let callbacks: Option<fmi2CallbackFunctions> = unsafe { functions.as_ref() }.copied();
        let name = if instanceName.is_null() {
            CString::new("(NULL instance name)").unwrap_or_default()
        } else {
            // SAFETY: not NULL, so NUL-terminated (module docs); copied here.
            unsafe { CStr::from_ptr(instanceName) }.to_owned()
        };
        let logger = Logger::new(
            callbacks.and_then(|f| f.logger),
            callbacks.map_or(ptr::null_mut(), |f| f.componentEnvironment),
            name,
            loggingOn != fmi2False,
        );
        let checked = if callbacks.is_none() {
            Err("functions is NULL".to_string())
        } else if instanceName.is_null() {
            Err("instanceName is NULL".to_string())
        } else {
            Ok(())
        };
        create(logger, "fmi2Instantiate", checked, |logger| {
            // SAFETY: the GUID and the resource location are NULL or NUL-terminated (module
            // docs).
            unsafe { instantiate(logger, fmuType, fmuGUID, fmuResourceLocation) }
        })
    }))
    .unwrap_or(ptr::null_mut())
}

/// Frees an instance and the FMU states it still holds (NULL: nothing to do). Allowed in
/// every state.
///
/// # Safety
/// See the module docs; `c` must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` is not NULL, so a live component from `fmi2Instantiate` that the
        // importer gives up here (module docs).
        let component = unsafe { Component::from_raw(c) };
        let live = component.states.len();
        component.instance.logger.event(|| {
            if live == 0 {
                "freed".into()
            } else {
                format!("freed, with the {} FMU states still live", live)
            }
        });
        drop(component);
    }));
}

/// Tolerance (the integrator's relative tolerance, default
/// [`crate::fmi2::DEFAULT_FMU_TOLERANCE`]), start time and stop time (checked by every
/// step). Only in `instantiated`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    guard(c, state::SETUP_EXPERIMENT, |i| {
        ok(i.setup_experiment(
            (toleranceDefined != fmi2False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi2False).then_some(stopTime),
        ))
    })
}

/// `instantiated` to `initializationMode`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    guard(c, state::ENTER_INITIALIZATION_MODE, |i| {
        ok(i.enter_initialization_mode())
    })
}

/// Builds the simulation from the parameters and inputs (an inadmissible parameter is an
/// error naming it; the instance then stays in `initializationMode`), to `stepComplete`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    guard(c, state::EXIT_INITIALIZATION_MODE, |i| {
        ok(i.exit_initialization_mode())
    })
}

/// To `terminated`; values stay readable.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    guard(c, state::TERMINATE, |i| ok(i.terminate()))
}

/// Back to `instantiated` with the start values; name, callbacks and logging are kept.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    guard(c, state::RESET, |i| ok(i.reset()))
}

/// Parameters, inputs and outputs by value reference (Boolean parameters: `fmi2GetBoolean`).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Real,
) -> fmi2Status {
    guard(c, state::GET_REAL, |i| {
        // SAFETY: `vr` is NULL or `nvr` readable value references (module docs).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` is NULL or `nvr` writable values, not aliased (module docs).
        let values = unsafe { slice_mut(value, nvr, "value") }?;
        ok(i.get_real(vrs, values))
    })
}

/// No Integer variables: only `nvr = 0` succeeds.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Integer,
) -> fmi2Status {
    guard(c, state::GET_INTEGER, |_| {
        // SAFETY: `value` is NULL or `nvr` writable values, not aliased (module docs).
        let _values = unsafe { slice_mut(value, nvr, "value") }?;
        // SAFETY: `vr` is NULL or `nvr` readable value references (module docs).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        ok(Instance::no_variables_of_type(vrs, "Integer"))
    })
}

/// The Boolean parameters.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    guard(c, state::GET_BOOLEAN, |i| {
        // SAFETY: `vr` is NULL or `nvr` readable value references (module docs).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` is NULL or `nvr` writable values, not aliased (module docs).
        let values = unsafe { slice_mut(value, nvr, "value") }?;
        ok(i.get_boolean(vrs, values))
    })
}

/// No String variables: only `nvr = 0` succeeds.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2String,
) -> fmi2Status {
    guard(c, state::GET_STRING, |_| {
        // SAFETY: `value` is NULL or `nvr` writable values, not aliased (module docs).
        let _values = unsafe { slice_mut(value, nvr, "value") }?;
        // SAFETY: `vr` is NULL or `nvr` readable value references (module docs).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        ok(Instance::no_variables_of_type(vrs, "String"))
    })
}

/// Real parameters (before `fmi2ExitInitializationMode`) and inputs, range-checked, all or
/// nothing; outputs cannot be set.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Real,
) -> fmi2Status {
    guard(c, state::SET_REAL, |i| {
        // SAFETY: `vr` is NULL or `nvr` readable value references (module docs).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` is NULL or `nvr` readable values (module docs).
        let values = unsafe { slice(value, nvr, "value") }?;
        ok(i.set_real(vrs, values))
    })
}

/// No Integer variables: only `nvr = 0` succeeds.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Integer,
) -> fmi2Status {
    guard(c, state::SET_INTEGER, |_| {
        // SAFETY: `value` is NULL or `nvr` readable values (module docs).
        let _values = unsafe { slice(value, nvr, "value") }?;
        // SAFETY: `vr` is NULL or `nvr` readable value references (module docs).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        ok(Instance::no_variables_of_type(vrs, "Integer"))
    })
}

/// The Boolean parameters (before `fmi2ExitInitializationMode`), all or nothing.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Boolean,
) -> fmi2Status {
    guard(c, state::SET_BOOLEAN, |i| {
        // SAFETY: `vr` is NULL or `nvr` readable value references (module docs).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `value` is NULL or `nvr` readable values (module docs).
        let values = unsafe { slice(value, nvr, "value") }?;
        ok(i.set_boolean(vrs, values))
    })
}

/// No String variables: only `nvr = 0` succeeds.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2String,
) -> fmi2Status {
    guard(c, state::SET_STRING, |_| {
        // SAFETY: `value` is NULL or `nvr` readable values (module docs).
        let _values = unsafe { slice(value, nvr, "value") }?;
        // SAFETY: `vr` is NULL or `nvr` readable value references (module docs).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        ok(Instance::no_variables_of_type(vrs, "String"))
    })
}

/// Saves the instance into a new FMU state (`*FMUstate == NULL`) or into the given one,
/// which must be a live state of this instance.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    guard_component(c, state::GET_FMU_STATE, |comp| {
        // SAFETY: `FMUstate` is NULL or a valid, unaliased out pointer (module docs).
        save_state(comp, unsafe { out(FMUstate, "FMUstate") }?)
    })
}

/// `fmi2GetFMUstate` / `fmi3GetFMUState` into `*slot` (NULL: a new state).
pub(crate) fn save_state(comp: &mut Component, slot: &mut fmi2FMUstate) -> Outcome {
    comp.instance.require_co_simulation()?;
    let i = &comp.instance;
    if slot.is_null() {
        *slot = comp.states.insert(FmuState::new(i.core.clone()));
    } else {
        comp.states.get_mut(*slot)?.core.clone_from(&i.core);
    }
    i.logger
        .event(|| format!("FMU state saved at t = {} s", i.core.time));
    Ok(fmi2Status::fmi2OK)
}

/// Restores a live state of this instance (also the way out of `stepFailed`).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    guard_component(c, state::SET_FMU_STATE, |comp| {
        restore_state(comp, FMUstate)
    })
}

/// `fmi2SetFMUstate` / `fmi3SetFMUState`.
pub(crate) fn restore_state(comp: &mut Component, handle: fmi2FMUstate) -> Outcome {
    comp.instance.require_co_simulation()?;
    let i = &mut comp.instance;
    i.core.clone_from(&comp.states.get(handle)?.core);
    i.logger.event(|| {
        format!(
            "FMU state restored: t = {} s, state {}",
            i.core.time,
            i.core.state.name_in(i.logger.standard())
        )
    });
    Ok(fmi2Status::fmi2OK)
}

/// Frees a live state of this instance and sets `*FMUstate` to NULL (already NULL: nothing
/// to do).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    guard_component(c, state::FREE_FMU_STATE, |comp| {
        // SAFETY: `FMUstate` is NULL or a valid, unaliased out pointer (module docs).
        free_state(comp, unsafe { out(FMUstate, "FMUstate") }?)
    })
}

/// `fmi2FreeFMUstate` / `fmi3FreeFMUState` of `*slot` (NULL: nothing to do), which becomes
/// NULL.
pub(crate) fn free_state(comp: &mut Component, slot: &mut fmi2FMUstate) -> Outcome {
    if slot.is_null() {
        return Ok(fmi2Status::fmi2OK);
    }
    comp.states.free(*slot)?;
    *slot = ptr::null_mut();
    Ok(fmi2Status::fmi2OK)
}

/// Bytes `fmi2SerializeFMUstate` will write for this state.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut size_t,
) -> fmi2Status {
    guard_component(c, state::SERIALIZED_FMU_STATE_SIZE, |comp| {
        let bytes = fmu_state::serialize(comp.states.get(FMUstate)?)?;
        // SAFETY: `size` is NULL or a valid, unaliased out pointer (module docs).
        *unsafe { out(size, "size") }? = bytes.len();
        Ok(fmi2Status::fmi2OK)
    })
}

/// Writes the state as versioned bytes (layout in `fmu_state.rs`); `size` must be the one
/// `fmi2SerializedFMUstateSize` gave.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: size_t,
) -> fmi2Status {
    guard_component(c, state::SERIALIZE_FMU_STATE, |comp| {
        // SAFETY: `serializedState` is NULL or `size` writable bytes, not aliased (module
        // docs).
        let buffer = unsafe { slice_mut(serializedState as *mut u8, size, "serializedState") }?;
        serialize_state(comp, FMUstate, buffer)
    })
}

/// `fmi2SerializeFMUstate` / `fmi3SerializeFMUState` of `handle` into `buffer`, which must
/// have the size the size function gave.
pub(crate) fn serialize_state(
    comp: &mut Component,
    handle: fmi2FMUstate,
    buffer: &mut [u8],
) -> Outcome {
    let bytes = fmu_state::serialize(comp.states.get(handle)?)?;
    if buffer.len() != bytes.len() {
        return Err(format!(
            "size {} differs from the {} bytes fmi2SerializedFMUstateSize gives",
            buffer.len(),
            bytes.len()
        ));
    }
    buffer.copy_from_slice(&bytes);
    Ok(fmi2Status::fmi2OK)
}

/// Reads bytes written by `fmi2SerializeFMUstate` (by any instance) into a new FMU state of
/// this instance; anything else (wrong magic, version, length, GUID, content) is an error
/// saying what is wrong.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: size_t,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    guard_component(c, state::DESERIALIZE_FMU_STATE, |comp| {
        // SAFETY: `FMUstate` is NULL or a valid, unaliased out pointer (module docs).
        let slot = unsafe { out(FMUstate, "FMUstate") }?;
        // SAFETY: `serializedState` is NULL or `size` readable bytes (module docs).
        let bytes = unsafe { slice(serializedState as *const u8, size, "serializedState") }?;
        deserialize_state(comp, bytes, slot)
    })
}

/// `fmi2DeSerializeFMUstate` / `fmi3DeserializeFMUState`: `bytes` into a new state of this
/// instance, in `*slot`.
pub(crate) fn deserialize_state(
    comp: &mut Component,
    bytes: &[u8],
    slot: &mut fmi2FMUstate,
) -> Outcome {
    comp.instance.require_co_simulation()?;
    let state = fmu_state::deserialize(bytes)?;
    *slot = comp.states.insert(state);
    Ok(fmi2Status::fmi2OK)
}

/// Not provided (`providesDirectionalDerivative="false"`): `fmi2Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: size_t,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: size_t,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    let _ = (
        vUnknown_ref,
        nUnknown,
        vKnown_ref,
        nKnown,
        dvKnown,
        dvUnknown,
    );
    guard(c, state::GET_DIRECTIONAL_DERIVATIVE, |_| {
        Err("not provided by this FMU (providesDirectionalDerivative is false)".into())
    })
}

/// Derivatives of the inputs for the coming step: `d(plunger.v)/dt` is used (see
/// `Instance::set_real_input_derivatives`), others are ignored with `fmi2Warning`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    guard(c, state::SET_REAL_INPUT_DERIVATIVES, |i| {
        i.require_co_simulation()?;
        // SAFETY: `vr` is NULL or `nvr` readable value references (module docs).
        let vrs = unsafe { slice(vr, nvr, "vr") }?;
        // SAFETY: `order` is NULL or `nvr` readable orders (module docs).
        let orders = unsafe { slice(order, nvr, "order") }?;
        // SAFETY: `value` is NULL or `nvr` readable values (module docs).
        let values = unsafe { slice(value, nvr, "value") }?;
        i.set_real_input_derivatives(vrs, orders, values)
    })
}

/// Not provided (`maxOutputDerivativeOrder="0"`): `fmi2Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    guard(c, state::GET_REAL_OUTPUT_DERIVATIVES, |_| {
        Err("not provided by this FMU (maxOutputDerivativeOrder is 0)".into())
    })
}

/// One communication step, synchronous: `currentCommunicationPoint` must be the instance's
/// time, `communicationStepSize` positive and finite, the end not past the stop time.
/// An integration failure is `fmi2Error` with the solver's message and leaves the instance
/// in `stepFailed` (restore a state or reset); so is a step that needs more than
/// `MAX_INTEGRATOR_STEPS_PER_DO_STEP` integrator steps. `fmi2Warning` (logged once per
/// instance and reason) when the state leaves the model's validity range (`validity.rs`).
/// `noSetFMUStatePriorToCurrentPoint` is not needed: no history is kept.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    guard(c, state::DO_STEP, |i| {
        i.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// Not provided (a step is complete when `fmi2DoStep` returns): `fmi2Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    guard(c, state::CANCEL_STEP, |_| {
        Err(
            "not provided: fmi2DoStep completes before it returns, there is no step to cancel"
                .into(),
        )
    })
}

/// Not provided (`fmi2DoStep` never returns `fmi2Pending`): `fmi2Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    let _ = value;
    guard(c, state::GET_STATUS, |_| {
        not_provided(s, "fmi2DoStep is synchronous and never returns fmi2Pending")
    })
}

/// `fmi2LastSuccessfulTime`: the last communication point reached.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    guard(c, state::GET_REAL_STATUS, |i| {
        if s != fmi2LastSuccessfulTime {
            return not_provided(s, "only fmi2LastSuccessfulTime is a Real status");
        }
        // SAFETY: `value` is NULL or a valid, unaliased out pointer (module docs).
        *unsafe { out(value, "value") }? = i.last_successful_time();
        Ok(fmi2Status::fmi2OK)
    })
}

/// Not provided (FMI 2.0 defines no Integer status): `fmi2Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let _ = value;
    guard(c, state::GET_INTEGER_STATUS, |_| {
        not_provided(s, "FMI 2.0 defines no Integer status")
    })
}

/// `fmi2Terminated`: always false (the FMU never asks to end the simulation).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    guard(c, state::GET_BOOLEAN_STATUS, |_| {
        if s != fmi2Terminated {
            return not_provided(s, "only fmi2Terminated is a Boolean status");
        }
        // SAFETY: `value` is NULL or a valid, unaliased out pointer (module docs).
        *unsafe { out(value, "value") }? = fmi2False;
        Ok(fmi2Status::fmi2OK)
    })
}

/// Not provided (no asynchronous step is ever pending): `fmi2Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let _ = value;
    guard(c, state::GET_STRING_STATUS, |_| {
        not_provided(s, "no asynchronous step is ever pending")
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_fatal_and_only_free_remains() {
        let logger = Logger::new(None, ptr::null_mut(), CString::new("p").unwrap(), false);
        let c = Box::new(Component::new(logger)).into_raw();
        let status = guard(c, state::RESET, |_| panic!("boom"));
        assert_eq!(status, fmi2Status::fmi2Fatal);
        // SAFETY: `c` is the live instance made above.
        unsafe {
            assert_eq!(
                super::super::component::instance_of(c).state(),
                State::Fatal
            );
            assert_eq!(fmi2Reset(c), fmi2Status::fmi2Error);
            fmi2FreeInstance(c);
        }
    }

    #[test]
    fn null_component_is_an_error_everywhere() {
        let n = ptr::null_mut();
        // SAFETY: NULL components are handled before anything is dereferenced.
        unsafe {
            assert_eq!(fmi2Reset(n), fmi2Status::fmi2Error);
            assert_eq!(fmi2DoStep(n, 0.0, 1e-3, 0), fmi2Status::fmi2Error);
            assert_eq!(
                fmi2GetReal(n, ptr::null(), 0, ptr::null_mut()),
                fmi2Status::fmi2Error
            );
            fmi2FreeInstance(n);
        }
        assert_eq!(EXPORTED_FUNCTIONS.len(), 44);
    }
}
