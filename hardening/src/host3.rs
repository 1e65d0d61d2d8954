//! A minimal FMI 3.0 importer over the exported `fmi3*` functions of the rlib, the FMI 3.0
//! twin of [`crate::host`]: an instance with a logger that records every message, and the
//! calls the FMI 3.0 hardening tests (`tests/fmi3.rs`) need.
//!
//! FMI 3.0's `logMessage` is not variadic (src/fmi3/types.rs), so the recorder here is an
//! ordinary `extern "C"` function, with no reliance on the calling convention.

use hydraulic_tensioner::fmi2::component::instance_of;
use hydraulic_tensioner::fmi2::state::State;
use hydraulic_tensioner::fmi3::exports::*;
use hydraulic_tensioner::fmi3::types::*;
use hydraulic_tensioner::variables::GUID;
use std::ffi::{CStr, CString};
use std::ptr;
use std::sync::Mutex;

/// `fmi3OK`.
pub const OK: fmi3Status = fmi3Status::fmi3OK;
/// `fmi3Error`.
pub const ERROR: fmi3Status = fmi3Status::fmi3Error;

/// One message as `logMessage` received it.
#[derive(Clone, Debug, PartialEq)]
pub struct Message3 {
    /// Status passed back.
    pub status: fmi3Status,
    /// Category name.
    pub category: String,
    /// The text.
    pub text: String,
}

/// The messages of one instance (its `instanceEnvironment`), from any thread.
#[derive(Default, Debug)]
pub struct Log3(Mutex<Vec<Message3>>);

impl Log3 {
    /// Every message so far.
    pub fn messages(&self) -> Vec<Message3> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

/// The `fmi3LogMessageCallback`: appends to the [`Log3`] behind the environment.
///
/// # Safety
/// `env` must be a live [`Log3`]; `category` and `message` NULL or NUL-terminated.
pub unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let text = |p: fmi3String| {
        if p.is_null() {
            "(NULL)".to_string()
        } else {
            // SAFETY: not NULL, so NUL-terminated (the FMU's contract).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: the environment is the instance's `Log3`, which outlives it (`Fmu3`).
    let log = unsafe { &*(env as *const Log3) };
    let m = Message3 {
        status,
        category: text(category),
        text: text(message),
    };
    log.0.lock().unwrap_or_else(|e| e.into_inner()).push(m);
}

/// Which FMI 3.0 interface an [`Fmu3`] was instantiated for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `fmi3InstantiateCoSimulation`.
    CoSimulation,
    /// `fmi3InstantiateModelExchange`.
    ModelExchange,
}

/// An FMU state made by [`Fmu3::get_state`] or [`Fmu3::deserialize`] (freed with its
/// instance).
#[derive(Debug)]
pub struct SavedState3(fmi3FMUState);

impl SavedState3 {
    /// A handle `fmi3GetFMUState` gave.
    pub fn of(handle: fmi3FMUState) -> SavedState3 {
        SavedState3(handle)
    }

    /// The handle the FMU gave.
    pub fn handle(&self) -> fmi3FMUState {
        self.0
    }
}

/// An FMI 3.0 instance with its own log; freed on drop.
pub struct Fmu3 {
    /// The instance.
    pub c: fmi3Instance,
    /// Its messages.
    pub log: Box<Log3>,
}

impl Fmu3 {
    /// A new instance of `kind` called `name`, with logging on (every message recorded).
    pub fn new(name: &str, kind: Kind) -> Fmu3 {
        let log = Box::<Log3>::default();
        let name = CString::new(name).expect("no NUL in the name");
        let token = CString::new(GUID).expect("no NUL in the token");
        let env = &*log as *const Log3 as fmi3InstanceEnvironment;
        // SAFETY: valid strings; the callback's environment (the boxed log) outlives the
        // instance (both are dropped together, the instance first).
        let c = unsafe {
            match kind {
                Kind::CoSimulation => fmi3InstantiateCoSimulation(
                    name.as_ptr(),
                    token.as_ptr(),
                    ptr::null(),
                    false,
                    true,
                    false,
                    false,
                    ptr::null(),
                    0,
                    env,
                    Some(record),
                    None,
                ),
                Kind::ModelExchange => fmi3InstantiateModelExchange(
                    name.as_ptr(),
                    token.as_ptr(),
                    ptr::null(),
                    false,
                    true,
                    env,
                    Some(record),
                ),
            }
        };
        assert!(!c.is_null(), "{:?}", log.messages());
        Fmu3 { c, log }
    }

    /// A Co-Simulation instance.
    pub fn cs(name: &str) -> Fmu3 {
        Fmu3::new(name, Kind::CoSimulation)
    }

    /// A Model Exchange instance.
    pub fn me(name: &str) -> Fmu3 {
        Fmu3::new(name, Kind::ModelExchange)
    }

    /// The instance's state (FMI 2.0 layer's names: `StepComplete` is FMI 3.0's stepMode).
    pub fn state(&self) -> State {
        // SAFETY: live instance, no call on it in progress.
        unsafe { instance_of(self.c) }.state()
    }

    /// `fmi3SetFloat64`.
    pub fn set(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        // SAFETY: arrays of the given lengths.
        unsafe {
            fmi3SetFloat64(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// `fmi3SetFloat64` of one value, which must succeed.
    pub fn set_ok(&self, r: u32, value: f64) {
        let s = self.set(&[r], &[value]);
        assert_eq!(s, OK, "set {} = {}: {}", r, value, self.last_text());
    }

    /// `fmi3SetBoolean` of one value, which must succeed.
    pub fn set_bool_ok(&self, r: u32, value: bool) {
        // SAFETY: arrays of length 1.
        let s = unsafe { fmi3SetBoolean(self.c, &r, 1, &value, 1) };
        assert_eq!(s, OK, "set {} = {}: {}", r, value, self.last_text());
    }

    /// `fmi3GetFloat64` of one value, which must succeed.
    pub fn get(&self, r: u32) -> f64 {
        let mut x = f64::NAN;
        // SAFETY: arrays of length 1.
        let s = unsafe { fmi3GetFloat64(self.c, &r, 1, &mut x, 1) };
        assert_eq!(s, OK, "get {}: {}", r, self.last_text());
        x
    }

    /// `fmi3EnterInitializationMode`.
    pub fn enter_init(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> fmi3Status {
        // SAFETY: plain values.
        unsafe {
            fmi3EnterInitializationMode(
                self.c,
                tol.is_some(),
                tol.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }

    /// Enter (start 0, no tolerance or stop) and exit initialization mode, which must succeed.
    pub fn init(&self) {
        assert_eq!(self.enter_init(None, 0.0, None), OK, "{}", self.last_text());
        // SAFETY: live instance.
        let s = unsafe { fmi3ExitInitializationMode(self.c) };
        assert_eq!(s, OK, "{}", self.last_text());
    }

    /// `fmi3DoStep`; on OK the flags must say: no event, no termination, no early return,
    /// and the step's end reached.
    pub fn step(&self, t: f64, h: f64) -> fmi3Status {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: valid out pointers.
        let s = unsafe {
            fmi3DoStep(
                self.c,
                t,
                h,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        if s == OK {
            assert!(!event && !terminate && !early, "flags after a step");
            assert_eq!(last, t + h, "lastSuccessfulTime");
        }
        s
    }

    /// A new FMU state, which must succeed.
    pub fn get_state(&self) -> SavedState3 {
        let mut s: fmi3FMUState = ptr::null_mut();
        // SAFETY: valid out pointer.
        let status = unsafe { fmi3GetFMUState(self.c, &mut s) };
        assert_eq!(status, OK, "{}", self.last_text());
        SavedState3(s)
    }

    /// `fmi3SetFMUState`.
    pub fn set_state(&self, s: &SavedState3) -> fmi3Status {
        // SAFETY: the FMU compares the handle with its own, never reads behind it.
        unsafe { fmi3SetFMUState(self.c, s.0) }
    }

    /// The serialized bytes of a state of this instance, which must succeed.
    pub fn serialize(&self, s: &SavedState3) -> Vec<u8> {
        let (s, mut size) = (s.0, 0usize);
        // SAFETY: valid out pointer; a buffer of the announced size.
        unsafe {
            let status = fmi3SerializedFMUStateSize(self.c, s, &mut size);
            assert_eq!(status, OK, "{}", self.last_text());
            let mut bytes = vec![0u8; size];
            let status = fmi3SerializeFMUState(self.c, s, bytes.as_mut_ptr(), size);
            assert_eq!(status, OK, "{}", self.last_text());
            bytes
        }
    }

    /// A new state of this instance from bytes, which must succeed.
    pub fn deserialize(&self, bytes: &[u8]) -> SavedState3 {
        let mut s: fmi3FMUState = ptr::null_mut();
        // SAFETY: a buffer of its length and a valid out pointer.
        let status =
            unsafe { fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s) };
        assert_eq!(status, OK, "{}", self.last_text());
        assert!(!s.is_null());
        SavedState3(s)
    }

    /// Every message so far.
    pub fn messages(&self) -> Vec<Message3> {
        self.log.messages()
    }

    /// Text of the last message ("" if none).
    pub fn last_text(&self) -> String {
        self.messages()
            .last()
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: `c` came from an instantiate function and is freed once.
        unsafe { fmi3FreeInstance(self.c) };
    }
}
