//! The C ABI of FMI 3.0: every function of `fmi3Functions.h`, exported unmangled, each a
//! short body into the FMI 2.0 layer's `guard` (NULL instance, allowed states,
//! `catch_unwind`, the reason of every error logged) and on into the same safe
//! [`Instance`] as FMI 2.0. What differs from FMI 2.0 is only the calling convention:
//! - the experiment comes with `fmi3EnterInitializationMode`;
//! - arrays carry `nValues` beside `nValueReferences` (all variables here are scalars, so
//!   the two must be equal);
//! - `fmi3Boolean` is C's `bool`;
//! - `time` is a variable (value reference 0, read-only);
//! - Model Exchange's event iteration is `fmi3UpdateDiscreteStates`;
//! - `fmi3DoStep` reports `eventHandlingNeeded`, `terminateSimulation`, `earlyReturn`
//!   (always false here) and `lastSuccessfulTime`.
//!
//! Not provided, each `fmi3Error` with the reason logged: Scheduled Execution (its
//! instantiation returns NULL), configuration mode, clocks and intervals, variable
//! dependencies, directional and adjoint derivatives, `fmi3EvaluateDiscreteStates`,
//! Co-Simulation's event mode (`fmi3EnterStepMode` is therefore never allowed). The types
//! without variables (all but Float64 and Boolean) answer `nValueReferences = 0` with OK and
//! any reference with an error naming it.
//!
//! # Safety (every `unsafe` export)
//! The arguments must be what the FMI 3.0 standard says they are: `instance` NULL or a live
//! instance from an instantiate function, arrays valid for their lengths, strings
//! NUL-terminated, out pointers NULL or valid. Calls on one instance do not overlap.
//! FMU-state handles are checked against the instance's own (as in FMI 2.0).
//!
//! Its length (about 1000 lines) is the C API's: one short function per FMI 3.0 function.

// The standard's function names.
#![allow(non_snake_case)]

use super::state as api;
use super::types::{
    fmi3Binary, fmi3Boolean, fmi3Byte, fmi3Clock, fmi3ClockUpdateCallback, fmi3DependencyKind,
    fmi3FMUState, fmi3Float32, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment, fmi3Int16,
    fmi3Int32, fmi3Int64, fmi3Int8, fmi3IntermediateUpdateCallback, fmi3IntervalQualifier,
    fmi3LogMessageCallback, fmi3PreemptionCallback, fmi3Status, fmi3String, fmi3UInt16, fmi3UInt32,
    fmi3UInt64, fmi3UInt8, fmi3ValueReference,
};
use crate::fmi2::component::Component;
use crate::fmi2::exports::{
    c_str, check_token, create, deserialize_state, free_state, guard, guard_component,
    location_text, ok, out, restore_state, save_state, serialize_state, slice, slice_mut, Outcome,
};
use crate::fmi2::instance::{Instance, Interface};
use crate::fmi2::logging::Logger;
use crate::fmi2::model_exchange::{EVENT_INDICATORS, STATES};
use crate::fmi2::state::{Api, LIVE};
use crate::fmi2::types::{fmi2Boolean, fmi2False, fmi2Status, fmi2True};
use crate::variables::vr;
use libc::size_t;
use std::ffi::{CStr, CString};
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// Every function this library exports for FMI 3.0 (the whole of `fmi3Functions.h`: an
/// importer may look up any of them), for the packaging check against the export tables.
pub const EXPORTED_FUNCTIONS: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// [`guard`] in FMI 3.0's status.
fn run<F>(instance: fmi3Instance, api: Api, body: F) -> fmi3Status
where
    F: FnOnce(&mut Instance) -> Outcome,
{
    fmi3Status::from(guard(instance, api, body))
}

/// [`guard_component`] in FMI 3.0's status.
fn run_component<F>(instance: fmi3Instance, api: Api, body: F) -> fmi3Status
where
    F: FnOnce(&mut Component) -> Outcome,
{
    fmi3Status::from(guard_component(instance, api, body))
}

/// A function this FMU does not provide: `fmi3Error`, with `why` logged.
fn not_provided(instance: fmi3Instance, name: &'static str, why: &str) -> fmi3Status {
    run(instance, Api { name, mask: LIVE }, |_| {
        Err(format!("not provided by this FMU: {}", why))
    })
}

/// Every variable is a scalar: `nValues` must equal `nValueReferences`.
fn scalars(n_value_references: size_t, n_values: size_t) -> Result<(), String> {
    if n_values == n_value_references {
        return Ok(());
    }
    Err(format!(
        "nValues = {} but nValueReferences = {}: every variable of this FMU is a scalar",
        n_values, n_value_references
    ))
}

fn boolean(b: bool) -> fmi2Boolean {
    if b {
        fmi2True
    } else {
        fmi2False
    }
}

/// "3.0".
#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    b"3.0\0".as_ptr() as *const c_char
}

/// Switches logging categories, as `fmi2SetDebugLogging`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: size_t,
    categories: *const fmi3String,
) -> fmi3Status {
    run(instance, api::SET_DEBUG_LOGGING, |i| {
        // SAFETY: `categories` is NULL or `nCategories` readable string pointers (module docs).
        let pointers = unsafe { slice(categories, nCategories, "categories") }?;
        let mut names = Vec::with_capacity(pointers.len());
        for &p in pointers {
            // SAFETY: each category name is NULL or a NUL-terminated string (module docs).
            names.push(unsafe { c_str(p, "a category name") }?);
        }
        ok(i.logger.set_debug_logging(loggingOn, &names))
    })
}

/// The logger of a new FMI 3.0 instance.
///
/// # Safety
/// `instanceName` must be NULL or NUL-terminated.
unsafe fn logger(
    instanceName: fmi3String,
    environment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    loggingOn: fmi3Boolean,
) -> Logger {
    let name = if instanceName.is_null() {
        CString::new("(NULL instance name)").unwrap_or_default()
    } else {
        // SAFETY: not NULL, so NUL-terminated (the caller's contract); copied here.
        unsafe { CStr::from_ptr(instanceName) }.to_owned()
    };
    Logger::fmi3(logMessage, environment, name, loggingOn)
}

/// A new instance of `interface` once the token is checked.
///
/// # Safety
/// `token` and `resourcePath` must each be NULL or NUL-terminated.
unsafe fn instantiate(
    logger: Logger,
    interface: Interface,
    token: fmi3String,
    resourcePath: fmi3String,
) -> Result<Box<Component>, String> {
    // SAFETY: NULL or NUL-terminated (the caller's contract).
    unsafe { check_token(token, "instantiationToken") }?;
    // SAFETY: as above.
    let location = unsafe { location_text(resourcePath) };
    logger.event(|| format!("instantiated (resource path {} not needed)", location));
    Ok(Box::new(Component::with_interface(logger, interface)))
}

/// Creates a Model Exchange instance (NULL on a wrong token or instance name, logged).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = visible; // no user interface to show
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the name is NULL or NUL-terminated (module docs).
        let logger = unsafe { logger(instanceName, instanceEnvironment, logMessage, loggingOn) };
        let checked = if instanceName.is_null() {
            Err("instanceName is NULL".to_string())
        } else {
            Ok(())
        };
        create(logger, "fmi3InstantiateModelExchange", checked, |logger| {
            // SAFETY: the token and the path are NULL or NUL-terminated (module docs).
            unsafe {
                instantiate(
                    logger,
                    Interface::ModelExchange,
                    instantiationToken,
                    resourcePath,
                )
            }
        })
    }))
    .unwrap_or(ptr::null_mut())
}

/// Creates a Co-Simulation instance. `eventModeUsed` must be false (`hasEventMode` is
/// false: the check ball's events are handled inside `fmi3DoStep`); early return is allowed
/// or not, this FMU never returns early; intermediate variables are accepted and never
/// asked for (`providesIntermediateUpdate` is false).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: size_t,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let _ = (
        visible,
        earlyReturnAllowed,
        requiredIntermediateVariables,
        intermediateUpdate,
    );
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the name is NULL or NUL-terminated (module docs).
        let logger = unsafe { logger(instanceName, instanceEnvironment, logMessage, loggingOn) };
        let checked = if instanceName.is_null() {
            Err("instanceName is NULL".to_string())
        } else if eventModeUsed {
            Err("eventModeUsed is true, but this FMU has no event mode in Co-Simulation (hasEventMode = false): the check ball's impacts are handled inside fmi3DoStep".to_string())
        } else {
            Ok(())
        };
        create(logger, "fmi3InstantiateCoSimulation", checked, |logger| {
            if nRequiredIntermediateVariables > 0 {
                logger.event(|| {
                    format!(
                        "{} required intermediate variables noted: this FMU makes no intermediate updates",
                        nRequiredIntermediateVariables
                    )
                });
            }
            // SAFETY: the token and the path are NULL or NUL-terminated (module docs).
            unsafe {
                instantiate(
                    logger,
                    Interface::CoSimulation,
                    instantiationToken,
                    resourcePath,
                )
            }
        })
    }))
    .unwrap_or(ptr::null_mut())
}

/// Not provided: no Scheduled Execution (no model partitions or clocks). Returns NULL, with
/// the reason logged.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    clockUpdate: fmi3ClockUpdateCallback,
    lockPreemption: fmi3PreemptionCallback,
    unlockPreemption: fmi3PreemptionCallback,
) -> fmi3Instance {
    let _ = (
        instantiationToken,
        resourcePath,
        visible,
        clockUpdate,
        lockPreemption,
        unlockPreemption,
    );
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the name is NULL or NUL-terminated (module docs).
        let logger = unsafe { logger(instanceName, instanceEnvironment, logMessage, loggingOn) };
        let refused = Err("Scheduled Execution is not provided by this FMU (it has no model partitions or clocks): instantiate it for Co-Simulation or Model Exchange".to_string());
        create(
            logger,
            "fmi3InstantiateScheduledExecution",
            refused,
            |_| Err("unreachable".into()),
        )
    }))
    .unwrap_or(ptr::null_mut())
}

/// Frees an instance and its FMU states (NULL: nothing to do), as `fmi2FreeInstance`.
///
/// # Safety
/// See the module docs; `instance` must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: the same contract (module docs).
    unsafe { crate::fmi2::exports::fmi2FreeInstance(instance) }
}

/// The experiment (tolerance, start, stop: FMI 2.0's `fmi2SetupExperiment`), then
/// `instantiated` to `initializationMode`. A refused argument changes nothing.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    run(instance, api::ENTER_INITIALIZATION_MODE, |i| {
        i.setup_experiment(
            toleranceDefined.then_some(tolerance),
            startTime,
            stopTimeDefined.then_some(stopTime),
        )?;
        ok(i.enter_initialization_mode())
    })
}

/// Builds the simulation (Co-Simulation: to `stepMode`) or the model (Model Exchange: to
/// `eventMode`); an inadmissible parameter is an error naming it.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    run(instance, api::EXIT_INITIALIZATION_MODE, |i| {
        ok(i.exit_initialization_mode())
    })
}

/// Model Exchange: continuous-time mode to event mode.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    run(
        instance,
        api::ENTER_EVENT_MODE,
        |i| ok(i.enter_event_mode()),
    )
}

/// To `terminated`; values stay readable.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    run(instance, api::TERMINATE, |i| ok(i.terminate()))
}

/// Back to `instantiated` with the start values; name, callback and logging are kept.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    run(instance, api::RESET, |i| ok(i.reset()))
}

/// Parameters, inputs, outputs, Model Exchange's locals and `time` by value reference.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    run(instance, api::GET_FLOAT64, |i| {
        scalars(nValueReferences, nValues)?;
        // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values (module
        // docs).
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        // SAFETY: `values` is NULL or `nValues` writable values, not aliased (module docs).
        let values = unsafe { slice_mut(values, nValues, "values") }?;
        if !vrs.contains(&vr::TIME) {
            return ok(i.get_real(vrs, values));
        }
        for (r, value) in vrs.iter().zip(values.iter_mut()) {
            if *r == vr::TIME {
                *value = i.core.time;
            } else {
                i.get_real(std::slice::from_ref(r), std::slice::from_mut(value))?;
            }
        }
        Ok(fmi2Status::fmi2OK)
    })
}

/// Real parameters (before `fmi3ExitInitializationMode`) and inputs, range-checked, all or
/// nothing; outputs and `time` cannot be set.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    run(instance, api::SET_FLOAT64, |i| {
        scalars(nValueReferences, nValues)?;
        // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values (module
        // docs).
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        // SAFETY: `values` is NULL or `nValues` readable values (module docs).
        let values = unsafe { slice(values, nValues, "values") }?;
        if vrs.contains(&vr::TIME) {
            return Err("time (value reference 0) is the independent variable and cannot be set: fmi3DoStep advances it in Co-Simulation, fmi3SetTime in Model Exchange".into());
        }
        ok(i.set_real(vrs, values))
    })
}

/// The Boolean parameters.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Boolean,
    nValues: size_t,
) -> fmi3Status {
    run(instance, api::GET_BOOLEAN, |i| {
        scalars(nValueReferences, nValues)?;
        // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values (module
        // docs).
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        // SAFETY: `values` is NULL or `nValues` writable values, not aliased (module docs).
        let values = unsafe { slice_mut(values, nValues, "values") }?;
        let mut flags = vec![fmi2False; vrs.len()];
        i.get_boolean(vrs, &mut flags)?;
        for (value, flag) in values.iter_mut().zip(flags) {
            *value = flag != fmi2False;
        }
        Ok(fmi2Status::fmi2OK)
    })
}

/// The Boolean parameters (before `fmi3ExitInitializationMode`), all or nothing.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Boolean,
    nValues: size_t,
) -> fmi3Status {
    run(instance, api::SET_BOOLEAN, |i| {
        scalars(nValueReferences, nValues)?;
        // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values (module
        // docs).
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        // SAFETY: `values` is NULL or `nValues` readable values (module docs). They are
        // read as bytes first: a C `bool` holding anything but 0 or 1 must not become a
        // Rust `bool`.
        let bytes = unsafe { slice(values as *const u8, nValues, "values") }?;
        let flags: Vec<fmi2Boolean> = bytes.iter().map(|&b| boolean(b != 0)).collect();
        ok(i.set_boolean(vrs, &flags))
    })
}

/// The getter and setter of a type this model has no variable of: `nValueReferences = 0`
/// is OK, any reference an error naming it.
macro_rules! no_variables_of_type {
    ($( $get:ident, $set:ident, $ty:ty, $type_name:literal; )*) => {$(
        #[doc = concat!("No ", $type_name, " variables: only `nValueReferences = 0` succeeds.")]
        ///
        /// # Safety
        /// See the module docs.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: size_t,
            values: *mut $ty,
            nValues: size_t,
        ) -> fmi3Status {
            let _ = values;
            run(instance, Api { name: stringify!($get), mask: api::GET_FLOAT64.mask }, |_| {
                scalars(nValueReferences, nValues)?;
                // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values
                // (module docs).
                let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
                ok(Instance::no_variables_of_type(vrs, $type_name))
            })
        }

        #[doc = concat!("No ", $type_name, " variables: only `nValueReferences = 0` succeeds.")]
        ///
        /// # Safety
        /// See the module docs.
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: size_t,
            values: *const $ty,
            nValues: size_t,
        ) -> fmi3Status {
            let _ = values;
            run(instance, Api { name: stringify!($set), mask: api::SET_FLOAT64.mask }, |_| {
                scalars(nValueReferences, nValues)?;
                // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values
                // (module docs).
                let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
                ok(Instance::no_variables_of_type(vrs, $type_name))
            })
        }
    )*};
}

no_variables_of_type! {
    fmi3GetFloat32, fmi3SetFloat32, fmi3Float32, "Float32";
    fmi3GetInt8, fmi3SetInt8, fmi3Int8, "Int8";
    fmi3GetUInt8, fmi3SetUInt8, fmi3UInt8, "UInt8";
    fmi3GetInt16, fmi3SetInt16, fmi3Int16, "Int16";
    fmi3GetUInt16, fmi3SetUInt16, fmi3UInt16, "UInt16";
    fmi3GetInt32, fmi3SetInt32, fmi3Int32, "Int32";
    fmi3GetUInt32, fmi3SetUInt32, fmi3UInt32, "UInt32";
    fmi3GetInt64, fmi3SetInt64, fmi3Int64, "Int64";
    fmi3GetUInt64, fmi3SetUInt64, fmi3UInt64, "UInt64";
    fmi3GetString, fmi3SetString, fmi3String, "String";
}

/// No Binary variables: only `nValueReferences = 0` succeeds.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    valueSizes: *mut size_t,
    values: *mut fmi3Binary,
    nValues: size_t,
) -> fmi3Status {
    let _ = (valueSizes, values);
    let get = Api {
        name: "fmi3GetBinary",
        mask: api::GET_FLOAT64.mask,
    };
    run(instance, get, |_| {
        scalars(nValueReferences, nValues)?;
        // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values (module
        // docs).
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        ok(Instance::no_variables_of_type(vrs, "Binary"))
    })
}

/// No Binary variables: only `nValueReferences = 0` succeeds.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    valueSizes: *const size_t,
    values: *const fmi3Binary,
    nValues: size_t,
) -> fmi3Status {
    let _ = (valueSizes, values);
    let set = Api {
        name: "fmi3SetBinary",
        mask: api::SET_FLOAT64.mask,
    };
    run(instance, set, |_| {
        scalars(nValueReferences, nValues)?;
        // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values (module
        // docs).
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        ok(Instance::no_variables_of_type(vrs, "Binary"))
    })
}

/// No clocks: only `nValueReferences = 0` succeeds.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *mut fmi3Clock,
) -> fmi3Status {
    let _ = values;
    let get = Api {
        name: "fmi3GetClock",
        mask: api::GET_FLOAT64.mask,
    };
    run(instance, get, |_| {
        // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values (module
        // docs).
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        ok(Instance::no_variables_of_type(vrs, "Clock"))
    })
}

/// No clocks: only `nValueReferences = 0` succeeds.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    values: *const fmi3Clock,
) -> fmi3Status {
    let _ = values;
    let set = Api {
        name: "fmi3SetClock",
        mask: api::SET_FLOAT64.mask,
    };
    run(instance, set, |_| {
        // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values (module
        // docs).
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        ok(Instance::no_variables_of_type(vrs, "Clock"))
    })
}

/// Not provided (`providesPerElementDependencies` is false: the dependencies are in
/// `modelDescription.xml`).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut size_t,
) -> fmi3Status {
    let _ = (valueReference, nDependencies);
    not_provided(
        instance,
        "fmi3GetNumberOfVariableDependencies",
        "providesPerElementDependencies is false; the dependencies are in modelDescription.xml",
    )
}

/// Not provided (as [`fmi3GetNumberOfVariableDependencies`]).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    elementIndicesOfDependent: *mut size_t,
    independents: *mut fmi3ValueReference,
    elementIndicesOfIndependents: *mut size_t,
    dependencyKinds: *mut fmi3DependencyKind,
    nDependencies: size_t,
) -> fmi3Status {
    let _ = (
        dependent,
        elementIndicesOfDependent,
        independents,
        elementIndicesOfIndependents,
        dependencyKinds,
        nDependencies,
    );
    not_provided(
        instance,
        "fmi3GetVariableDependencies",
        "providesPerElementDependencies is false; the dependencies are in modelDescription.xml",
    )
}

/// Saves a Co-Simulation instance into a new FMU state (`*FMUState == NULL`) or into the
/// given one, as `fmi2GetFMUstate`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    run_component(instance, api::GET_FMU_STATE, |comp| {
        // SAFETY: `FMUState` is NULL or a valid, unaliased out pointer (module docs).
        save_state(comp, unsafe { out(FMUState, "FMUState") }?)
    })
}

/// Restores a live state of this instance (also the way out of a failed step).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    run_component(instance, api::SET_FMU_STATE, |comp| {
        restore_state(comp, FMUState)
    })
}

/// Frees a live state of this instance and sets `*FMUState` to NULL.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    run_component(instance, api::FREE_FMU_STATE, |comp| {
        // SAFETY: `FMUState` is NULL or a valid, unaliased out pointer (module docs).
        free_state(comp, unsafe { out(FMUState, "FMUState") }?)
    })
}

/// Bytes `fmi3SerializeFMUState` will write for this state.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut size_t,
) -> fmi3Status {
    run_component(instance, api::SERIALIZED_FMU_STATE_SIZE, |comp| {
        let bytes = crate::fmi2::fmu_state::serialize(comp.states.get(FMUState)?)?;
        // SAFETY: `size` is NULL or a valid, unaliased out pointer (module docs).
        *unsafe { out(size, "size") }? = bytes.len();
        Ok(fmi2Status::fmi2OK)
    })
}

/// Writes the state as versioned bytes (the FMI 2.0 layer's format; FMI 2.0 and 3.0
/// instances can read each other's).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: size_t,
) -> fmi3Status {
    run_component(instance, api::SERIALIZE_FMU_STATE, |comp| {
        // SAFETY: `serializedState` is NULL or `size` writable bytes, not aliased (module
        // docs).
        let buffer = unsafe { slice_mut(serializedState, size, "serializedState") }?;
        serialize_state(comp, FMUState, buffer)
    })
}

/// Reads serialized bytes into a new FMU state of this instance; anything else (wrong
/// magic, version, length, token, content) is an error saying what is wrong.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: size_t,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    run_component(instance, api::DESERIALIZE_FMU_STATE, |comp| {
        // SAFETY: `FMUState` is NULL or a valid, unaliased out pointer (module docs).
        let slot = unsafe { out(FMUState, "FMUState") }?;
        // SAFETY: `serializedState` is NULL or `size` readable bytes (module docs).
        let bytes = unsafe { slice(serializedState, size, "serializedState") }?;
        deserialize_state(comp, bytes, slot)
    })
}

/// Why there are no directional or adjoint derivatives (src/fmi3/mod.rs).
const NO_PARTIAL_DERIVATIVES: &str = "providesDirectionalDerivatives and providesAdjointDerivatives are false: the coupling's Jacobian over a communication step is offered as the outputs plunger.dF_ds, plunger.dF_dv, chamber.dp_ds, chamber.dp_dv (docs/solver.md)";

/// Not provided: `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: size_t,
    knowns: *const fmi3ValueReference,
    nKnowns: size_t,
    seed: *const fmi3Float64,
    nSeed: size_t,
    sensitivity: *mut fmi3Float64,
    nSensitivity: size_t,
) -> fmi3Status {
    let _ = (
        unknowns,
        nUnknowns,
        knowns,
        nKnowns,
        seed,
        nSeed,
        sensitivity,
        nSensitivity,
    );
    not_provided(
        instance,
        "fmi3GetDirectionalDerivative",
        NO_PARTIAL_DERIVATIVES,
    )
}

/// Not provided: `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: size_t,
    knowns: *const fmi3ValueReference,
    nKnowns: size_t,
    seed: *const fmi3Float64,
    nSeed: size_t,
    sensitivity: *mut fmi3Float64,
    nSensitivity: size_t,
) -> fmi3Status {
    let _ = (
        unknowns,
        nUnknowns,
        knowns,
        nKnowns,
        seed,
        nSeed,
        sensitivity,
        nSensitivity,
    );
    not_provided(instance, "fmi3GetAdjointDerivative", NO_PARTIAL_DERIVATIVES)
}

/// Why there is no configuration mode.
const NO_CONFIGURATION: &str = "this model has no structural parameters";

/// Not provided: `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    not_provided(instance, "fmi3EnterConfigurationMode", NO_CONFIGURATION)
}

/// Not provided: `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    not_provided(instance, "fmi3ExitConfigurationMode", NO_CONFIGURATION)
}

/// Why the clock functions answer nothing.
const NO_CLOCKS: &str = "this model has no clocks";

/// Not provided (no clocks): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    intervals: *mut fmi3Float64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    let _ = (valueReferences, nValueReferences, intervals, qualifiers);
    not_provided(instance, "fmi3GetIntervalDecimal", NO_CLOCKS)
}

/// Not provided (no clocks): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
    qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    let _ = (
        valueReferences,
        nValueReferences,
        counters,
        resolutions,
        qualifiers,
    );
    not_provided(instance, "fmi3GetIntervalFraction", NO_CLOCKS)
}

/// Not provided (no clocks): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    shifts: *mut fmi3Float64,
) -> fmi3Status {
    let _ = (valueReferences, nValueReferences, shifts);
    not_provided(instance, "fmi3GetShiftDecimal", NO_CLOCKS)
}

/// Not provided (no clocks): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    let _ = (valueReferences, nValueReferences, counters, resolutions);
    not_provided(instance, "fmi3GetShiftFraction", NO_CLOCKS)
}

/// Not provided (no clocks): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    intervals: *const fmi3Float64,
) -> fmi3Status {
    let _ = (valueReferences, nValueReferences, intervals);
    not_provided(instance, "fmi3SetIntervalDecimal", NO_CLOCKS)
}

/// Not provided (no clocks): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3Status {
    let _ = (valueReferences, nValueReferences, counters, resolutions);
    not_provided(instance, "fmi3SetIntervalFraction", NO_CLOCKS)
}

/// Not provided (no clocks): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    shifts: *const fmi3Float64,
) -> fmi3Status {
    let _ = (valueReferences, nValueReferences, shifts);
    not_provided(instance, "fmi3SetShiftDecimal", NO_CLOCKS)
}

/// Not provided (no clocks): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64,
) -> fmi3Status {
    let _ = (valueReferences, nValueReferences, counters, resolutions);
    not_provided(instance, "fmi3SetShiftFraction", NO_CLOCKS)
}

/// Not provided (`providesEvaluateDiscreteStates` is false: there are no discrete states
/// to evaluate): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    not_provided(
        instance,
        "fmi3EvaluateDiscreteStates",
        "providesEvaluateDiscreteStates is false (the model has no discrete states)",
    )
}

/// Model Exchange's event iteration, as `fmi2NewDiscreteStates`: one event applied per
/// call; `discreteStatesNeedUpdate` asks for another call.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    run(instance, api::UPDATE_DISCRETE_STATES, |i| {
        // SAFETY: each is NULL or a valid, unaliased out pointer (module docs).
        let (need, terminate, nominals, values, defined, next) = unsafe {
            (
                out(discreteStatesNeedUpdate, "discreteStatesNeedUpdate")?,
                out(terminateSimulation, "terminateSimulation")?,
                out(
                    nominalsOfContinuousStatesChanged,
                    "nominalsOfContinuousStatesChanged",
                )?,
                out(
                    valuesOfContinuousStatesChanged,
                    "valuesOfContinuousStatesChanged",
                )?,
                out(nextEventTimeDefined, "nextEventTimeDefined")?,
                out(nextEventTime, "nextEventTime")?,
            )
        };
        i.require_model_exchange()?;
        let info = i.new_discrete_states()?;
        *need = info.new_discrete_states_needed;
        *terminate = false;
        *nominals = false;
        *values = info.values_of_continuous_states_changed;
        *defined = false;
        *next = 0.0;
        Ok(fmi2Status::fmi2OK)
    })
}

/// The end of the event iteration: the indicators positive now are armed.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    run(instance, api::ENTER_CONTINUOUS_TIME_MODE, |i| {
        ok(i.enter_continuous_time_mode())
    })
}

/// After each accepted step of the host's integrator: arms the indicators now positive;
/// never asks for an event (the indicators do) or the end of the simulation.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint; // no history is kept
    run(instance, api::COMPLETED_INTEGRATOR_STEP, |i| {
        // SAFETY: both are NULL or valid, unaliased out pointers (module docs).
        let enter = unsafe { out(enterEventMode, "enterEventMode") }?;
        // SAFETY: as above.
        let terminate = unsafe { out(terminateSimulation, "terminateSimulation") }?;
        let status = i.completed_integrator_step()?;
        *enter = false;
        *terminate = false;
        Ok(status)
    })
}

/// Model Exchange: the host's time.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    run(instance, api::SET_TIME, |i| ok(i.set_time(time)))
}

/// Model Exchange: the states, in the order of `modelDescription.xml`'s
/// `ContinuousStateDerivative` elements.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    run(instance, api::SET_CONTINUOUS_STATES, |i| {
        // SAFETY: NULL or `nContinuousStates` readable values (module docs).
        let x = unsafe { slice(continuousStates, nContinuousStates, "continuousStates") }?;
        ok(i.set_continuous_states(x))
    })
}

/// Model Exchange: the derivatives of the states, the Co-Simulation integrator's
/// right-hand side.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    run(instance, api::GET_CONTINUOUS_STATE_DERIVATIVES, |i| {
        // SAFETY: NULL or `nContinuousStates` writable values, not aliased (module docs).
        let dx = unsafe { slice_mut(derivatives, nContinuousStates, "derivatives") }?;
        ok(i.get_derivatives(dx))
    })
}

/// Model Exchange: the event indicators (the seat's and the stop's surfaces,
/// `checkValve.seatIndicator`, `checkValve.stopIndicator`).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: size_t,
) -> fmi3Status {
    run(instance, api::GET_EVENT_INDICATORS, |i| {
        // SAFETY: NULL or `nEventIndicators` writable values, not aliased (module docs).
        let z = unsafe { slice_mut(eventIndicators, nEventIndicators, "eventIndicators") }?;
        ok(i.get_event_indicators(z))
    })
}

/// Model Exchange: the states.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    run(instance, api::GET_CONTINUOUS_STATES, |i| {
        // SAFETY: NULL or `nContinuousStates` writable values, not aliased (module docs).
        let x = unsafe { slice_mut(continuousStates, nContinuousStates, "continuousStates") }?;
        ok(i.get_continuous_states(x))
    })
}

/// Model Exchange: the nominal values of the states (the scales of the Co-Simulation
/// integrator's error norm).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: size_t,
) -> fmi3Status {
    run(instance, api::GET_NOMINALS_OF_CONTINUOUS_STATES, |i| {
        // SAFETY: NULL or `nContinuousStates` writable values, not aliased (module docs).
        let x = unsafe { slice_mut(nominals, nContinuousStates, "nominals") }?;
        ok(i.get_nominals(x))
    })
}

/// Model Exchange: the number of event indicators (2, fixed).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut size_t,
) -> fmi3Status {
    run(instance, api::GET_NUMBER_OF_EVENT_INDICATORS, |i| {
        // SAFETY: NULL or a valid, unaliased out pointer (module docs).
        let n = unsafe { out(nEventIndicators, "nEventIndicators") }?;
        i.require_model_exchange()?;
        *n = EVENT_INDICATORS;
        Ok(fmi2Status::fmi2OK)
    })
}

/// Model Exchange: the number of continuous states (4, fixed).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut size_t,
) -> fmi3Status {
    run(instance, api::GET_NUMBER_OF_CONTINUOUS_STATES, |i| {
        // SAFETY: NULL or a valid, unaliased out pointer (module docs).
        let n = unsafe { out(nContinuousStates, "nContinuousStates") }?;
        i.require_model_exchange()?;
        *n = STATES;
        Ok(fmi2Status::fmi2OK)
    })
}

/// Co-Simulation: from event mode to step mode. Never allowed here: without event mode
/// (`hasEventMode` false) `fmi3ExitInitializationMode` goes to step mode itself.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    run(instance, api::ENTER_STEP_MODE, |i| {
        i.require_co_simulation()?;
        Err("internal error: a Co-Simulation instance in event mode".into())
    })
}

/// Co-Simulation: the first time derivatives (`orders` all 1) of outputs at the current
/// communication point, along the model's trajectory (src/fmi2/output_derivatives.rs).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: size_t,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    nValues: size_t,
) -> fmi3Status {
    run(instance, api::GET_OUTPUT_DERIVATIVES, |i| {
        scalars(nValueReferences, nValues)?;
        // SAFETY: `valueReferences` is NULL or `nValueReferences` readable values (module
        // docs).
        let vrs = unsafe { slice(valueReferences, nValueReferences, "valueReferences") }?;
        // SAFETY: `orders` is NULL or `nValueReferences` readable values (module docs).
        let orders = unsafe { slice(orders, nValueReferences, "orders") }?;
        // SAFETY: `values` is NULL or `nValues` writable values, not aliased (module docs).
        let values = unsafe { slice_mut(values, nValues, "values") }?;
        ok(i.output_derivatives(vrs, orders, values))
    })
}

/// One communication step, as `fmi2DoStep` (the instance's time must be
/// `currentCommunicationPoint`; an integration failure is `fmi3Error` and leaves the
/// instance where only `fmi3SetFMUState`, `fmi3Reset` and `fmi3FreeInstance` help). It never
/// needs event handling, never asks to terminate and never returns early;
/// `lastSuccessfulTime` is the time reached (the step's end, or where it started after an
/// error).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint; // no history is kept
    run(instance, api::DO_STEP, |i| {
        // SAFETY: each is NULL or a valid, unaliased out pointer (module docs).
        let (event, terminate, early, last) = unsafe {
            (
                out(eventHandlingNeeded, "eventHandlingNeeded")?,
                out(terminateSimulation, "terminateSimulation")?,
                out(earlyReturn, "earlyReturn")?,
                out(lastSuccessfulTime, "lastSuccessfulTime")?,
            )
        };
        let result = i.do_step(currentCommunicationPoint, communicationStepSize);
        *event = false;
        *terminate = false;
        *early = false;
        *last = i.last_successful_time();
        result
    })
}

/// Not provided (no Scheduled Execution): `fmi3Error`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    clockReference: fmi3ValueReference,
    activationTime: fmi3Float64,
) -> fmi3Status {
    let _ = (clockReference, activationTime);
    not_provided(
        instance,
        "fmi3ActivateModelPartition",
        "Scheduled Execution is not provided (no model partitions)",
    )
}
