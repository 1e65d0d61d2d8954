//! The C API driven as an importer would: through the exported functions, with a logger
//! that records every message.
//!
//! The recording logger has one fixed string parameter where the C type has `...`: Rust
//! cannot define variadic functions on stable, and on the targets this module is compiled
//! for (x86-64, non-Apple AArch64) a variadic call passes its arguments exactly like a
//! fixed-arity one, so the callee receives the `"%s"` argument as that parameter.

use super::component::{instance_of, states_of};
use super::exports::*;
use super::fmu_state::FmuStates;
use super::instance::{Inputs, Instance};
use super::state::State;
use super::types::*;
use crate::rig::{self, RigSettings};
use crate::variables::{vr, Params, GUID};
use std::cell::RefCell;
use std::f64::consts::PI;
use std::ffi::{CStr, CString};
use std::ptr;

const OK: fmi2Status = fmi2Status::fmi2OK;
const WARNING: fmi2Status = fmi2Status::fmi2Warning;
const ERROR: fmi2Status = fmi2Status::fmi2Error;

const LEAKAGE_H: u32 = 1010;
const REVERSE_FLOW: u32 = 1030;
const RELIEF_ENABLED: u32 = 1060;
const SEAT_D: u32 = 1021;

/// One message as the logger received it.
#[derive(Clone, Debug)]
struct Message {
    instance: String,
    status: fmi2Status,
    category: String,
    format: String,
    text: String,
}

#[derive(Default)]
struct Recorder {
    messages: RefCell<Vec<Message>>,
}

fn string(p: fmi2String) -> String {
    if p.is_null() {
        return "(NULL)".into();
    }
    // SAFETY: the FMU passes NUL-terminated strings.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    text: fmi2String,
) {
    // SAFETY: the environment is the `Recorder` that `callbacks` registered, alive for as
    // long as any instance made with it.
    let recorder = unsafe { &*(env as *const Recorder) };
    recorder.messages.borrow_mut().push(Message {
        instance: string(instance),
        status,
        category: string(category),
        format: string(format),
        text: string(text),
    });
}

type FixedLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    fmi2String,
);

fn callbacks(recorder: &Recorder) -> fmi2CallbackFunctions {
    // SAFETY: see the module docs (same calling convention for the arguments passed).
    let logger =
        unsafe { std::mem::transmute::<Option<FixedLogger>, fmi2CallbackLogger>(Some(record)) };
    fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: recorder as *const Recorder as *mut std::os::raw::c_void,
    }
}

/// An instance with its recorder; freed on drop.
struct Fmu {
    c: fmi2Component,
    recorder: Box<Recorder>,
}

impl Fmu {
    fn with_logging(name: &str, logging_on: bool) -> Fmu {
        let recorder = Box::new(Recorder::default());
        let name = CString::new(name).unwrap();
        let guid = CString::new(GUID).unwrap();
        let cb = callbacks(&recorder);
        let location = CString::new("file:///nowhere/resources").unwrap();
        // SAFETY: valid strings and callbacks.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                location.as_ptr(),
                &cb,
                fmi2False,
                logging_on as fmi2Boolean,
            )
        };
        assert!(!c.is_null(), "{:?}", recorder.messages.borrow());
        Fmu { c, recorder }
    }

    fn new() -> Fmu {
        Fmu::with_logging("tensioner", false)
    }

    fn instance(&self) -> &Instance {
        // SAFETY: `c` is a live instance; the test holds no other reference during the read.
        unsafe { instance_of(self.c) }
    }

    fn states(&self) -> &FmuStates {
        // SAFETY: as in `instance`.
        unsafe { states_of(self.c) }
    }

    fn set(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of the given length.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    fn set1(&self, r: u32, value: f64) -> fmi2Status {
        self.set(&[r], &[value])
    }

    fn get1(&self, r: u32) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        // SAFETY: arrays of length 1.
        let s = unsafe { fmi2GetReal(self.c, &r, 1, &mut v) };
        (s, v)
    }

    fn get(&self, r: u32) -> f64 {
        let (s, v) = self.get1(r);
        assert_eq!(s, OK, "get {}: {}", r, self.last_text());
        v
    }

    fn outputs(&self) -> [f64; 5] {
        let vrs = [
            vr::PLUNGER_F,
            vr::CHAMBER_P,
            vr::LEAKAGE_Q,
            vr::CHECK_VALVE_Q,
            vr::CHECK_VALVE_X,
        ];
        let mut v = [0.0; 5];
        // SAFETY: arrays of length 5.
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), 5, v.as_mut_ptr()) };
        assert_eq!(s, OK, "{}", self.last_text());
        v
    }

    fn setup(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: plain values.
        unsafe {
            fmi2SetupExperiment(
                self.c,
                tol.is_some() as fmi2Boolean,
                tol.unwrap_or(0.0),
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }

    fn enter(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    fn exit(&self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    fn init(&self) {
        assert_eq!(self.setup(None, 0.0, None), OK);
        assert_eq!(self.enter(), OK);
        assert_eq!(self.exit(), OK, "{}", self.last_text());
    }

    fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, fmi2False) }
    }

    fn state(&self) -> State {
        self.instance().state()
    }

    fn messages(&self) -> Vec<Message> {
        self.recorder.messages.borrow().clone()
    }

    fn last_text(&self) -> String {
        self.messages()
            .last()
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }

    fn clear(&self) {
        self.recorder.messages.borrow_mut().clear();
    }

    fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: valid out pointer.
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut s) }, OK);
        assert!(!s.is_null());
        s
    }

    fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: a state from this FMU.
        unsafe { fmi2SetFMUstate(self.c, s) }
    }

    fn free_state(&self, mut s: fmi2FMUstate) {
        // SAFETY: a state from this FMU.
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut s) }, OK);
        assert!(s.is_null());
    }

    fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        // SAFETY: valid state and out pointers.
        unsafe {
            assert_eq!(fmi2SerializedFMUstateSize(self.c, s, &mut size), OK);
            let mut bytes = vec![0u8; size];
            let status =
                fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr() as *mut fmi2Byte, size);
            assert_eq!(status, OK, "{}", self.last_text());
            bytes
        }
    }

    fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: valid buffer and out pointer.
        let status = unsafe {
            fmi2DeSerializeFMUstate(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut s,
            )
        };
        (status, s)
    }
}

impl Fmu {
    /// Frees the instance now; its recorder, with the messages of the free, stays.
    fn free(&mut self) -> &Recorder {
        // SAFETY: `c` came from fmi2Instantiate and is freed once (NULL afterwards: drop
        // then does nothing).
        unsafe { fmi2FreeInstance(self.c) };
        self.c = ptr::null_mut();
        &self.recorder
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `c` came from fmi2Instantiate and is freed once (NULL: a no-op).
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// The paper's baseline excitation.
const AMPLITUDE: f64 = 0.2e-3;
const FREQUENCY: f64 = 100.0;
const H: f64 = 1e-5;

fn motion(t: f64) -> (f64, f64) {
    let w = 2.0 * PI * FREQUENCY;
    (AMPLITUDE * (w * t).sin(), AMPLITUDE * w * (w * t).cos())
}

/// `n` sinusoid steps from step index `k0` (time `k0 H`), the importer's time `k H`;
/// returns the outputs after each step.
fn drive(fmu: &Fmu, k0: usize, n: usize) -> Vec<[f64; 5]> {
    (k0..k0 + n)
        .map(|k| {
            let t = k as f64 * H;
            let (s, v) = motion(t);
            assert_eq!(fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v]), OK);
            assert_eq!(fmu.step(t, H), OK, "step {}: {}", k, fmu.last_text());
            fmu.outputs()
        })
        .collect()
}

fn bits(rows: &[[f64; 5]]) -> Vec<[u64; 5]> {
    rows.iter()
        .map(|r| {
            let mut b = [0u64; 5];
            for (o, x) in b.iter_mut().zip(r) {
                *o = x.to_bits();
            }
            b
        })
        .collect()
}

#[test]
fn platform_and_version() {
    assert_eq!(string(fmi2GetTypesPlatform()), "default");
    assert_eq!(string(fmi2GetVersion()), "2.0");
}

#[test]
fn instantiate_checks_type_guid_and_pointers() {
    let recorder = Box::new(Recorder::default());
    let cb = callbacks(&recorder);
    let name = CString::new("inst%s%n").unwrap();
    let guid = CString::new(GUID).unwrap();
    let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let inst = |ty, guid: fmi2String, name: fmi2String, cb: *const fmi2CallbackFunctions| {
        // SAFETY: valid or NULL pointers, as each case intends.
        unsafe { fmi2Instantiate(name, ty, guid, ptr::null(), cb, fmi2False, fmi2False) }
    };
    let last = || recorder.messages.borrow().last().cloned().unwrap();

    assert!(inst(fmi2CoSimulation, bad.as_ptr(), name.as_ptr(), &cb).is_null());
    let m = last();
    assert_eq!(m.status, ERROR);
    assert_eq!(m.category, "logStatusError");
    assert_eq!(m.format, "%s", "the text is an argument, never the format");
    assert_eq!(m.instance, "inst%s%n");
    assert!(
        m.text
            .contains(&format!("expected GUID {} but was {{00000000-", GUID)),
        "{}",
        m.text
    );

    assert!(inst(fmi2ModelExchange, guid.as_ptr(), name.as_ptr(), &cb).is_null());
    assert!(last().text.contains("fmi2CoSimulation"), "{}", last().text);
    assert!(inst(7, guid.as_ptr(), name.as_ptr(), &cb).is_null());
    assert!(inst(fmi2CoSimulation, ptr::null(), name.as_ptr(), &cb).is_null());
    assert!(last().text.contains("but was NULL"), "{}", last().text);
    assert!(inst(fmi2CoSimulation, guid.as_ptr(), ptr::null(), &cb).is_null());
    assert!(last().text.contains("instanceName is NULL"));
    assert!(inst(fmi2CoSimulation, guid.as_ptr(), name.as_ptr(), ptr::null()).is_null());

    // No logger: works, and failures are silent rather than crashes.
    let silent = fmi2CallbackFunctions { logger: None, ..cb };
    let c = inst(fmi2CoSimulation, guid.as_ptr(), name.as_ptr(), &silent);
    assert!(!c.is_null());
    // SAFETY: live instance, freed once.
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, fmi2False), ERROR);
        fmi2FreeInstance(c);
    }
    assert!(inst(fmi2CoSimulation, bad.as_ptr(), name.as_ptr(), &silent).is_null());

    // Any resource location, or none.
    for location in ["file:///C:/x%20y/resources/", "http://example.com/r", ""] {
        let loc = CString::new(location).unwrap();
        // SAFETY: valid pointers.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                loc.as_ptr(),
                &cb,
                fmi2True,
                fmi2True,
            )
        };
        assert!(!c.is_null());
        // SAFETY: live instance.
        unsafe { fmi2FreeInstance(c) };
    }
    let events: Vec<Message> = recorder
        .messages
        .borrow()
        .iter()
        .filter(|m| m.category == "logEvents")
        .cloned()
        .collect();
    assert!(events.iter().any(|m| m.text.contains("x%20y")));
    assert!(events.iter().all(|m| m.status == OK && m.format == "%s"));
}

#[test]
fn illegal_call_sequences_are_refused_and_change_nothing() {
    let fmu = Fmu::new();
    assert_eq!(fmu.step(0.0, H), ERROR);
    let m = fmu.messages().last().cloned().unwrap();
    assert!(
        m.text.starts_with("fmi2DoStep: Illegal call sequence."),
        "{}",
        m.text
    );
    assert!(m.text.contains("instantiated"), "{}", m.text);
    assert_eq!((m.status, m.category.as_str()), (ERROR, "logStatusError"));
    assert_eq!(fmu.exit(), ERROR);
    assert!(fmu
        .last_text()
        .starts_with("fmi2ExitInitializationMode: Illegal call sequence."));
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, ERROR);
    assert_eq!(fmu.state(), State::Instantiated);

    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.setup(None, 0.0, None), ERROR);
    assert!(fmu
        .last_text()
        .contains("fmi2SetupExperiment: Illegal call sequence."));
    assert_eq!(fmu.enter(), ERROR);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.state(), State::StepComplete);
    assert_eq!(fmu.step(0.0, H), OK);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, OK);
    assert_eq!(fmu.step(H, H), ERROR);
    assert_eq!(fmu.set1(vr::PLUNGER_S, 0.0), ERROR);
    assert!(fmu
        .last_text()
        .contains("fmi2SetReal: Illegal call sequence."));
    // Results stay readable after termination.
    assert!(fmu.get(vr::PLUNGER_F) > 0.0);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    assert_eq!(fmu.state(), State::Instantiated);
}

#[test]
fn unknown_references_wrong_types_and_null_arrays() {
    let fmu = Fmu::new();
    assert_eq!(fmu.get1(9999).0, ERROR);
    assert!(
        fmu.last_text()
            .ends_with("fmi2GetReal: unknown value reference 9999"),
        "{}",
        fmu.last_text()
    );
    assert_eq!(fmu.set1(9999, 1.0), ERROR);
    assert!(fmu.last_text().contains("unknown value reference 9999"));

    let r = vr::PLUNGER_S;
    let mut v = 0.0;
    let mut b: fmi2Boolean = 0;
    let mut i: fmi2Integer = 0;
    // SAFETY: NULL arrays on purpose; non-NULL ones are valid for their length.
    unsafe {
        assert_eq!(fmi2GetReal(fmu.c, ptr::null(), 1, &mut v), ERROR);
        assert!(
            fmu.last_text().contains("vr is NULL"),
            "{}",
            fmu.last_text()
        );
        assert_eq!(fmi2GetReal(fmu.c, &r, 1, ptr::null_mut()), ERROR);
        assert!(fmu.last_text().contains("value is NULL"));
        assert_eq!(fmi2SetReal(fmu.c, &r, 1, ptr::null()), ERROR);
        assert_eq!(fmi2GetReal(fmu.c, ptr::null(), 0, ptr::null_mut()), OK);
        assert_eq!(fmi2SetReal(fmu.c, ptr::null(), 0, ptr::null()), OK);
        assert_eq!(fmi2GetInteger(fmu.c, ptr::null(), 0, ptr::null_mut()), OK);
        assert_eq!(fmi2SetString(fmu.c, ptr::null(), 0, ptr::null()), OK);
        assert_eq!(fmi2GetInteger(fmu.c, &r, 1, &mut i), ERROR);
        assert!(
            fmu.last_text().contains("plunger.s") && fmu.last_text().contains("Integer"),
            "{}",
            fmu.last_text()
        );
        let mut s: fmi2String = ptr::null();
        assert_eq!(fmi2GetString(fmu.c, &r, 1, &mut s), ERROR);
        let unknown = 4242;
        assert_eq!(fmi2SetInteger(fmu.c, &unknown, 1, &i), ERROR);
        assert!(fmu.last_text().contains("unknown value reference 4242"));

        // Booleans are Booleans.
        assert_eq!(fmi2GetBoolean(fmu.c, &REVERSE_FLOW, 1, &mut b), OK);
        assert_eq!(b, fmi2True);
        assert_eq!(fmi2GetBoolean(fmu.c, &r, 1, &mut b), ERROR);
        assert!(fmu.last_text().contains("plunger.s"));
        assert_eq!(fmu.get1(REVERSE_FLOW).0, ERROR);
        assert!(
            fmu.last_text().contains("checkValve.reverseFlow")
                && fmu.last_text().contains("Boolean"),
            "{}",
            fmu.last_text()
        );
        assert_eq!(fmu.set1(RELIEF_ENABLED, 1.0), ERROR);
        assert!(fmu.last_text().contains("relief.enabled"));
        let on = fmi2True;
        assert_eq!(fmi2SetBoolean(fmu.c, &RELIEF_ENABLED, 1, &on), OK);
        assert_eq!(fmi2GetBoolean(fmu.c, &RELIEF_ENABLED, 1, &mut b), OK);
        assert_eq!(b, fmi2True);
        assert_eq!(fmi2SetBoolean(fmu.c, &LEAKAGE_H, 1, &on), ERROR);
        assert!(fmu.last_text().contains("leakage.h"));
    }
    assert_eq!(fmu.set1(vr::PLUNGER_F, 1.0), ERROR);
    assert!(fmu.last_text().contains("plunger.F is an output"));
}

#[test]
fn values_are_range_checked_and_sets_are_all_or_nothing() {
    let fmu = Fmu::new();
    assert_eq!(fmu.set1(vr::PLUNGER_V, f64::NAN), ERROR);
    let t = fmu.last_text();
    assert!(
        t.contains("plunger.v") && t.contains("not a finite number"),
        "{}",
        t
    );
    assert_eq!(fmu.set1(vr::SUPPLY_P, f64::INFINITY), ERROR);
    assert!(fmu.last_text().contains("supply.p"));
    assert_eq!(fmu.set1(vr::OIL_T, 10.0), ERROR);
    assert!(fmu.last_text().contains("oil.T") && fmu.last_text().contains("outside"));
    assert_eq!(fmu.set1(LEAKAGE_H, 1.0), ERROR);
    assert!(fmu.last_text().contains("leakage.h") && fmu.last_text().contains("outside"));
    assert_eq!(fmu.set1(LEAKAGE_H, -1e-6), ERROR);

    // 6 mm into a 392.7 mm3 chamber of 78.5 mm2: no volume left.
    assert_eq!(fmu.set1(vr::PLUNGER_S, 6e-3), ERROR);
    assert!(
        fmu.last_text().contains("plunger.s") && fmu.last_text().contains("chamber volume"),
        "{}",
        fmu.last_text()
    );
    assert_eq!(fmu.set1(vr::PLUNGER_S, 4e-3), OK);

    // The first value is fine, the second is not: neither is stored.
    assert_eq!(
        fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[1e-3, f64::NAN]),
        ERROR
    );
    assert_eq!(fmu.get(vr::PLUNGER_S), 4e-3);
    assert_eq!(fmu.get(vr::PLUNGER_V), 0.0);
}

#[test]
fn parameters_only_before_the_run_and_checked_at_initialization() {
    let fmu = Fmu::new();
    assert_eq!(fmu.set1(LEAKAGE_H, 30e-6), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.set1(LEAKAGE_H, 25e-6), OK);
    // Consistent one by one, not together: the seat is wider than the ball.
    assert_eq!(fmu.set1(SEAT_D, 5e-3), OK);
    assert_eq!(fmu.exit(), ERROR);
    assert!(
        fmu.last_text().contains("checkValve.dSeat"),
        "{}",
        fmu.last_text()
    );
    assert_eq!(fmu.state(), State::InitializationMode);
    assert_eq!(fmu.set1(SEAT_D, 2.5e-3), OK);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.get(LEAKAGE_H), 25e-6);
    assert_eq!(fmu.set1(LEAKAGE_H, 35e-6), ERROR);
    assert!(
        fmu.last_text()
            .contains("parameter leakage.h can only be set before fmi2ExitInitializationMode"),
        "{}",
        fmu.last_text()
    );
    let on = fmi2False;
    // SAFETY: arrays of length 1.
    assert_eq!(
        unsafe { fmi2SetBoolean(fmu.c, &REVERSE_FLOW, 1, &on) },
        ERROR
    );
    assert_eq!(fmu.get(LEAKAGE_H), 25e-6);
    // Inputs remain settable.
    assert_eq!(fmu.set1(vr::SUPPLY_P, 0.3e6), OK);
    assert_eq!(fmu.step(0.0, H), OK);
}

#[test]
fn outputs_before_initialization_are_the_start_state() {
    let fmu = Fmu::new();
    let p = Params::default();
    let area = PI * p.plunger_r * p.plunger_r;
    let f = fmu.get(vr::PLUNGER_F);
    let supply = Inputs::start().supply_p;
    let expected = p.spring_f0 + (supply - p.ambient_p) * area;
    assert!(
        (f - expected).abs() < 1e-9 * expected,
        "{} vs {}",
        f,
        expected
    );
    assert_eq!(fmu.get(vr::CHAMBER_P), supply);
    assert_eq!(fmu.get(vr::CHECK_VALVE_X), 0.0);
    assert_eq!(fmu.get(vr::CHAMBER_V), p.chamber_v0);
    // A set makes them stale; the next get sees the new input.
    assert_eq!(fmu.set1(vr::SUPPLY_P, 0.6e6), OK);
    assert_eq!(fmu.get(vr::CHAMBER_P), 0.6e6);
    assert_eq!(fmu.set1(vr::PLUNGER_S, 1e-4), OK);
    assert!((fmu.get(vr::CHAMBER_V) - (p.chamber_v0 - area * 1e-4)).abs() < 1e-20);
    assert_eq!(fmu.get(vr::PLUNGER_S), 1e-4);
    assert_eq!(fmu.get(vr::SUPPLY_P), 0.6e6);
    assert_eq!(fmu.get(LEAKAGE_H), 35e-6);
    // Inconsistent parameters: the start state cannot be computed, and the error says why.
    assert_eq!(fmu.set1(SEAT_D, 5e-3), OK);
    assert_eq!(fmu.get1(vr::PLUNGER_F).0, ERROR);
    assert!(fmu.last_text().contains("checkValve.dSeat"));
}

#[test]
fn experiment_setup_is_checked_and_honoured() {
    let fmu = Fmu::new();
    for tol in [0.0, 1.5, f64::NAN, -1e-6] {
        assert_eq!(fmu.setup(Some(tol), 0.0, None), ERROR, "{}", tol);
        assert!(fmu.last_text().contains("tolerance"));
    }
    assert_eq!(fmu.setup(None, f64::NAN, None), ERROR);
    assert_eq!(fmu.setup(None, 1.0, Some(0.5)), ERROR);
    assert_eq!(fmu.setup(Some(1e-6), 1.0, Some(1.0 + 3.0 * H)), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.step(0.0, H), ERROR);
    assert!(
        fmu.last_text()
            .contains("currentCommunicationPoint = 0 does not match the instance time 1"),
        "{}",
        fmu.last_text()
    );
    for h in [0.0, -H, f64::NAN, f64::INFINITY] {
        assert_eq!(fmu.step(1.0, h), ERROR);
        assert!(fmu.last_text().contains("communicationStepSize"));
    }
    assert_eq!(
        fmu.state(),
        State::StepComplete,
        "argument errors change nothing"
    );
    // The importer's grid: start + k h, rounded differently from the instance's running sum.
    for k in 0..2 {
        assert_eq!(fmu.step(1.0 + k as f64 * H, H), OK, "{}", fmu.last_text());
    }
    assert_eq!(fmu.step(1.0 + 2.0 * H, 2.0 * H), ERROR);
    assert!(fmu.last_text().contains("stop time"), "{}", fmu.last_text());
    assert_eq!(fmu.step(1.0 + 2.0 * H, H), OK);
    let mut t = 0.0;
    // SAFETY: valid out pointer.
    assert_eq!(
        unsafe { fmi2GetRealStatus(fmu.c, fmi2LastSuccessfulTime, &mut t) },
        OK
    );
    assert_eq!(t, 1.0 + 2.0 * H + H);

    // The tolerance reaches the integrator: a loose one takes fewer steps.
    let work = |tol: f64| {
        let fmu = Fmu::new();
        assert_eq!(fmu.setup(Some(tol), 0.0, None), OK);
        assert_eq!(fmu.enter(), OK);
        assert_eq!(fmu.exit(), OK);
        drive(&fmu, 0, 200);
        fmu.instance().integrator_stats().unwrap().steps
    };
    let (loose, tight) = (work(1e-3), work(1e-9));
    assert!(loose < tight, "{} vs {}", loose, tight);
}

#[test]
fn full_run_matches_the_rig() {
    let fmu = Fmu::new();
    fmu.init();
    let period_steps = (1.0 / FREQUENCY / H).round() as usize;
    let n = 5 * period_steps; // 0.05 s
    let started = std::time::Instant::now();
    let rows = drive(&fmu, 0, n);
    let elapsed = started.elapsed();
    let fmu_peak = rows[n - period_steps..]
        .iter()
        .map(|r| r[0])
        .fold(f64::NEG_INFINITY, f64::max);
    let rig = rig::run(
        &Params::default(),
        Inputs::start().operating(),
        &RigSettings::default(),
    )
    .unwrap();
    let rig_peak = rig.metrics.peak_force;
    let rel = (fmu_peak - rig_peak).abs() / rig_peak;
    eprintln!(
        "peak plunger.F over the 5th cycle: FMU {:.6} N, rig {:.6} N ({} cycles, periodic {}), relative difference {:.2e}; {} doSteps in {:?} ({:.2} us/step, {} integrator steps)",
        fmu_peak,
        rig_peak,
        rig.cycles,
        rig.periodic,
        rel,
        n,
        elapsed,
        elapsed.as_secs_f64() * 1e6 / n as f64,
        fmu.instance().integrator_stats().unwrap().steps
    );
    assert!(rel < 5e-3, "FMU {} N vs rig {} N", fmu_peak, rig_peak);
    // Time followed the importer's grid exactly.
    assert_eq!(fmu.instance().core.time, (n - 1) as f64 * H + H);
    assert!(fmu.messages().is_empty(), "{:?}", fmu.messages());
}

#[test]
fn restoring_a_state_repeats_steps_bit_for_bit() {
    let fmu = Fmu::new();
    fmu.init();
    drive(&fmu, 0, 250);
    let saved = fmu.get_state();
    let first = drive(&fmu, 250, 150);
    assert_eq!(fmu.set_state(saved), OK);
    let again = drive(&fmu, 250, 150);
    assert_eq!(bits(&first), bits(&again));

    // Overwriting a state in place, then restoring it.
    let mut slot = saved;
    // SAFETY: `slot` is a live state of this FMU.
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut slot) }, OK);
    assert_eq!(slot, saved, "an existing state is reused");
    let later = drive(&fmu, 400, 50);
    assert_eq!(fmu.set_state(saved), OK);
    assert_eq!(bits(&later), bits(&drive(&fmu, 400, 50)));

    // Another instance refuses the state; its serialized bytes restore there, and outputs
    // read back at once.
    let other = Fmu::new();
    assert_eq!(other.set_state(saved), ERROR);
    assert!(other
        .last_text()
        .contains("not a live FMU state of this instance"));
    assert_eq!(other.state(), State::Instantiated);
    let (status, copy) = other.deserialize(&fmu.serialize(saved));
    assert_eq!(status, OK, "{}", other.last_text());
    assert_eq!(other.set_state(copy), OK);
    assert_eq!(other.state(), State::StepComplete);
    fmu.free_state(saved);
    other.free_state(copy);
    let mut none: fmi2FMUstate = ptr::null_mut();
    // SAFETY: NULL state slot.
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut none) }, OK);
    assert_eq!(other.set_state(ptr::null_mut()), ERROR);
    assert!(other.last_text().contains("FMUstate is NULL"));
    assert_eq!(bits(&drive(&other, 400, 50)), bits(&later));
}

#[test]
fn serialized_states_round_trip_bit_for_bit_and_bad_bytes_are_refused() {
    let fmu = Fmu::new();
    fmu.init();
    drive(&fmu, 0, 300);
    let saved = fmu.get_state();
    let bytes = fmu.serialize(saved);
    assert_eq!(&bytes[..8], b"HTFMUST\0");
    let expected = drive(&fmu, 300, 200);

    let other = Fmu::new();
    let (status, restored) = other.deserialize(&bytes);
    assert_eq!(status, OK, "{}", other.last_text());
    assert_eq!(other.serialize(restored), bytes, "deterministic bytes");
    assert_eq!(other.set_state(restored), OK);
    // The simulation (integrator internals included) is identical.
    let a = &fmu.states().get(saved).unwrap().core;
    let b = &other.states().get(restored).unwrap().core;
    assert_eq!(a.simulation, b.simulation);
    assert_eq!(a.inputs, b.inputs);
    assert_eq!(bits(&drive(&other, 300, 200)), bits(&expected));

    // Corrupted, truncated, padded, wrong version, wrong GUID, garbage.
    let mut cases: Vec<(Vec<u8>, &str)> = Vec::new();
    let mut magic = bytes.clone();
    magic[0] ^= 0xff;
    cases.push((magic, "magic"));
    let mut version = bytes.clone();
    let next_version = super::fmu_state::FORMAT_VERSION + 1;
    version[8..12].copy_from_slice(&next_version.to_le_bytes());
    let version_text = format!("format version {}", next_version);
    cases.push((version, &version_text));
    cases.push((bytes[..bytes.len() - 1].to_vec(), "announces"));
    let mut padded = bytes.clone();
    padded.push(b' ');
    cases.push((padded, "announces"));
    cases.push((bytes[..10].to_vec(), "shorter than"));
    cases.push((Vec::new(), "shorter than"));
    let text = String::from_utf8(bytes[20..].to_vec()).unwrap();
    let with_payload = |json: String| {
        let mut b = bytes[..12].to_vec();
        b.extend_from_slice(&(json.len() as u64).to_le_bytes());
        b.extend_from_slice(json.as_bytes());
        b
    };
    cases.push((
        with_payload(text.replace(GUID, "{6b1f6f5e-0000-0000-0000-000000000000}")),
        "GUID",
    ));
    cases.push((with_payload(text.replacen('{', "[", 1)), "payload"));
    cases.push((
        with_payload(text.replace("\"stepComplete\"", "\"stepFailed\"")),
        "never saved",
    ));
    cases.push((
        with_payload(text.replace("\"stepComplete\"", "\"instantiated\"")),
        "before initialization",
    ));
    let h = Params::default().leakage_h;
    let h_text = format!("\"leakage_h\":{}", serde_json::to_string(&h).unwrap());
    assert!(text.contains(&h_text), "{}", h_text);
    cases.push((
        with_payload(text.replace(&h_text, "\"leakage_h\":1.0")),
        "leakage.h",
    ));
    for (case, why) in cases {
        let (status, s) = other.deserialize(&case);
        assert_eq!(status, ERROR, "{}", why);
        assert!(s.is_null());
        assert!(
            other.last_text().contains(why),
            "{}: {}",
            why,
            other.last_text()
        );
        assert!(other.last_text().starts_with("fmi2DeSerializeFMUstate: "));
    }

    // A buffer of the wrong size is refused.
    let mut small = vec![0u8; bytes.len() - 1];
    // SAFETY: valid buffer of the given length.
    let status = unsafe {
        fmi2SerializeFMUstate(
            fmu.c,
            saved,
            small.as_mut_ptr() as *mut fmi2Byte,
            small.len(),
        )
    };
    assert_eq!(status, ERROR);
    fmu.free_state(saved);
    other.free_state(restored);
}

#[test]
fn foreign_freed_and_wild_fmu_state_pointers_are_refused_without_being_read() {
    let fmu = Fmu::new();
    fmu.init();
    drive(&fmu, 0, 20);
    let other = Fmu::new();
    other.init();
    let theirs = other.get_state();
    // `live` first: the freed state's address must not be handed out again below.
    let live = fmu.get_state();
    let freed = fmu.get_state();
    fmu.free_state(freed);
    let mut garbage = [0xa5u8; 64];
    let pointers: [(fmi2FMUstate, &str); 5] = [
        (theirs, "another instance's"),
        (freed, "freed"),
        (garbage.as_mut_ptr() as fmi2FMUstate, "garbage"),
        (1 as fmi2FMUstate, "misaligned"),
        (usize::MAX as fmi2FMUstate, "unmapped"),
    ];
    let time = fmu.instance().core.time;
    for &(p, what) in &pointers {
        fmu.clear();
        let mut slot = p;
        let mut size = 7usize;
        let mut buffer = [0u8; 16];
        let out = buffer.as_mut_ptr() as *mut fmi2Byte;
        // SAFETY: valid out pointers and buffer; the state pointer is what the test is about.
        let statuses = unsafe {
            [
                fmi2SetFMUstate(fmu.c, p),
                fmi2GetFMUstate(fmu.c, &mut slot),
                fmi2FreeFMUstate(fmu.c, &mut slot),
                fmi2SerializedFMUstateSize(fmu.c, p, &mut size),
                fmi2SerializeFMUstate(fmu.c, p, out, buffer.len()),
            ]
        };
        assert_eq!(statuses, [ERROR; 5], "{}", what);
        assert_eq!((slot, size, buffer), (p, 7, [0; 16]), "{}", what);
        let messages = fmu.messages();
        assert_eq!(messages.len(), 5, "{}: {:?}", what, messages);
        for m in &messages {
            assert_eq!(m.status, ERROR);
            assert!(
                m.text.contains("is not a live FMU state of this instance"),
                "{}: {}",
                what,
                m.text
            );
        }
    }
    assert_eq!(
        garbage, [0xa5; 64],
        "nothing written through a foreign pointer"
    );
    // The instance and the other one go on as before.
    assert_eq!(fmu.state(), State::StepComplete);
    assert_eq!(fmu.instance().core.time, time);
    assert_eq!(fmu.states().len(), 1);
    assert_eq!(other.states().len(), 1);
    assert_eq!(fmu.set_state(live), OK);
    drive(&fmu, 20, 5);
    assert_eq!(other.set_state(theirs), OK);
    fmu.free_state(live);
    other.free_state(theirs);
}

#[test]
fn fmu_states_still_live_are_freed_with_the_instance() {
    let mut fmu = Fmu::with_logging("keeps", true);
    fmu.init();
    let saved = fmu.get_state();
    let (status, copy) = fmu.deserialize(&fmu.serialize(saved));
    assert_eq!(status, OK);
    assert_ne!(copy, saved);
    assert_eq!(fmu.states().len(), 2);
    let recorder = fmu.free();
    let last = recorder.messages.borrow().last().cloned().unwrap();
    assert_eq!(last.text, "freed, with the 2 FMU states still live");
}

#[test]
fn a_failed_step_is_recoverable_by_state_or_reset() {
    let fmu = Fmu::new();
    fmu.init();
    drive(&fmu, 0, 20);
    let good = fmu.get_state();
    let expected = drive(&fmu, 20, 20);
    // A valid-looking state whose chamber pressure overflows: the integrator must fail.
    let bytes = fmu.serialize(good);
    let text = String::from_utf8(bytes[20..].to_vec()).unwrap();
    let at = text.find("\"y\":[").unwrap() + 5;
    // Only the first state (ln p) is poisoned; the others keep their values, whatever their
    // number.
    let end = at + text[at..].find(',').unwrap();
    let json = format!("{}800.0{}", &text[..at], &text[end..]);
    let mut bad = bytes[..12].to_vec();
    bad.extend_from_slice(&(json.len() as u64).to_le_bytes());
    bad.extend_from_slice(json.as_bytes());
    let (status, poisoned) = fmu.deserialize(&bad);
    assert_eq!(status, OK, "{}", fmu.last_text());
    assert_eq!(fmu.set_state(poisoned), OK);
    assert_eq!(fmu.step(20.0 * H, H), ERROR);
    assert!(
        fmu.last_text().contains("integration from t = ") && fmu.last_text().contains("not finite"),
        "{}",
        fmu.last_text()
    );
    assert_eq!(fmu.state(), State::StepFailed);
    assert_eq!(fmu.step(20.0 * H, H), ERROR);
    assert!(fmu.last_text().contains("Illegal call sequence"));
    // Diagnosis is possible; a snapshot of the failure is not.
    assert_eq!(fmu.get1(vr::PLUNGER_S).0, OK);
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: valid out pointer.
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut s) }, ERROR);
    // Rollback.
    assert_eq!(fmu.set_state(good), OK);
    assert_eq!(fmu.state(), State::StepComplete);
    assert_eq!(bits(&drive(&fmu, 20, 20)), bits(&expected));
    // Or reset.
    assert_eq!(fmu.set_state(poisoned), OK);
    assert_eq!(fmu.step(20.0 * H, H), ERROR);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    fmu.init();
    assert_eq!(fmu.step(0.0, H), OK);
    fmu.free_state(good);
    fmu.free_state(poisoned);
}

#[test]
fn two_instances_side_by_side_are_independent() {
    let a = Fmu::with_logging("a", false);
    let b = Fmu::with_logging("b", false);
    assert_eq!(b.set1(LEAKAGE_H, 20e-6), OK);
    a.init();
    b.init();
    let (mut ra, mut rb) = (Vec::new(), Vec::new());
    for k in 0..1000 {
        ra.extend(drive(&a, k, 1));
        rb.extend(drive(&b, k, 1));
    }
    let alone = Fmu::new();
    alone.init();
    assert_eq!(bits(&drive(&alone, 0, 1000)), bits(&ra));
    let peak = |rows: &[[f64; 5]]| rows.iter().map(|r| r[0]).fold(f64::MIN, f64::max);
    assert!(
        peak(&rb) > 1.2 * peak(&ra),
        "a narrower gap damps more: {} vs {}",
        peak(&rb),
        peak(&ra)
    );
}

#[test]
fn reset_returns_to_start_values_and_reruns_identically() {
    let fmu = Fmu::with_logging("r", true);
    assert_eq!(fmu.set1(LEAKAGE_H, 30e-6), OK);
    fmu.init();
    let first = drive(&fmu, 0, 400);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, OK);
    assert_eq!(fmu.state(), State::Instantiated);
    assert_eq!(fmu.get(LEAKAGE_H), Params::default().leakage_h);
    assert_eq!(fmu.get(vr::PLUNGER_S), 0.0);
    assert_eq!(fmu.set1(LEAKAGE_H, 30e-6), OK);
    fmu.clear();
    fmu.init();
    assert_eq!(bits(&drive(&fmu, 0, 400)), bits(&first));
    // Logging settings survived the reset: debug events are still reported.
    let m = fmu.messages();
    assert!(m.iter().any(|m| m.text.contains("initialized")), "{:?}", m);
    assert!(m.iter().all(|m| m.instance == "r"));
}

#[test]
fn debug_logging_categories() {
    let fmu = Fmu::new();
    fmu.init();
    drive(&fmu, 0, 100);
    assert!(fmu.messages().is_empty(), "debug logging is off by default");
    let names: Vec<CString> = ["logEvents"]
        .iter()
        .map(|s| CString::new(*s).unwrap())
        .collect();
    let ptrs: Vec<fmi2String> = names.iter().map(|s| s.as_ptr()).collect();
    // SAFETY: arrays of the given length.
    unsafe {
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2True, 1, ptrs.as_ptr()), OK);
    }
    drive(&fmu, 100, 900);
    let events: Vec<Message> = fmu.messages();
    assert!(
        events.iter().any(|m| m.text.contains("check-ball event")),
        "{:?}",
        events
    );
    assert!(events
        .iter()
        .all(|m| m.category == "logEvents" && m.status == OK && m.format == "%s"));
    fmu.clear();
    let weird = CString::new("log%s%n").unwrap();
    let p = [weird.as_ptr()];
    // SAFETY: arrays of the given length; NULL entries on purpose.
    unsafe {
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2False, 1, p.as_ptr()), ERROR);
        assert!(fmu.last_text().contains("unknown log category \"log%s%n\""));
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2True, 1, ptr::null()), ERROR);
        let nul = [ptr::null()];
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2True, 1, nul.as_ptr()), ERROR);
        // Everything off, by name: not even errors are reported.
        let all = CString::new("logAll").unwrap();
        let p = [all.as_ptr()];
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2False, 1, p.as_ptr()), OK);
        fmu.clear();
        assert_eq!(fmu.get1(12345).0, ERROR);
        assert!(fmu.messages().is_empty());
        // Debug off with no names: status reports come back.
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2False, 0, ptr::null()), OK);
        assert_eq!(fmu.get1(12345).0, ERROR);
        assert_eq!(fmu.messages().len(), 1);
    }
}

#[test]
fn input_derivatives_accelerate_the_held_motion() {
    let fmu = Fmu::new();
    fmu.init();
    assert_eq!(fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[1e-5, 0.1]), OK);
    let deriv = |vrs: &[u32], orders: &[i32], values: &[f64]| {
        // SAFETY: arrays of the given length.
        unsafe {
            fmi2SetRealInputDerivatives(
                fmu.c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        }
    };
    assert_eq!(deriv(&[vr::PLUNGER_V], &[1], &[50.0]), OK);
    // d(plunger.s)/dt consistent with plunger.v: fine; not: ignored with a warning.
    assert_eq!(deriv(&[vr::PLUNGER_S], &[1], &[0.1]), OK);
    assert_eq!(deriv(&[vr::PLUNGER_S], &[1], &[0.2]), WARNING);
    let m = fmu.messages().last().cloned().unwrap();
    assert_eq!(
        (m.status, m.category.as_str()),
        (WARNING, "logStatusWarning")
    );
    assert!(m.text.contains("ignored"), "{}", m.text);
    assert_eq!(deriv(&[vr::SUPPLY_P], &[1], &[1e6]), WARNING);
    assert_eq!(deriv(&[vr::SUPPLY_P], &[1], &[0.0]), OK);
    assert_eq!(deriv(&[vr::PLUNGER_V], &[0], &[1.0]), ERROR);
    assert_eq!(deriv(&[vr::PLUNGER_V], &[1], &[f64::NAN]), ERROR);
    assert_eq!(deriv(&[vr::PLUNGER_F], &[1], &[1.0]), ERROR);
    assert!(fmu.last_text().contains("plunger.F is not an input"));
    assert_eq!(deriv(&[777], &[1], &[1.0]), ERROR);

    assert_eq!(fmu.step(0.0, 1e-3), OK);
    let (s, v) = (fmu.get(vr::PLUNGER_S), fmu.get(vr::PLUNGER_V));
    let tau = 1e-3;
    assert!(
        (s - (1e-5 + 0.1 * tau + 25.0 * tau * tau)).abs() < 1e-15,
        "{}",
        s
    );
    assert!((v - (0.1 + 50.0 * tau)).abs() < 1e-12, "{}", v);
    // Used for one step only.
    assert_eq!(fmu.step(1e-3, 1e-3), OK);
    assert!((fmu.get(vr::PLUNGER_V) - v).abs() < 1e-15);

    // A held motion that would crush the chamber is refused before integrating, with what a
    // coupled host should try: the oil column's stiffness and the explicit step it allows.
    assert_eq!(fmu.set1(vr::PLUNGER_V, 100.0), OK);
    assert_eq!(fmu.step(2e-3, 1e-3), ERROR);
    let text = fmu.last_text();
    assert!(text.contains("chamber volume"), "{}", text);
    assert!(
        text.contains("N/m") && text.contains("2 sqrt(m / k)") && text.contains("stepJacobian"),
        "{}",
        text
    );
    // A velocity out of range while running says the same.
    assert_eq!(fmu.set1(vr::PLUNGER_V, -800.0), ERROR);
    assert!(
        fmu.last_text().contains("outside") && fmu.last_text().contains("unstable"),
        "{}",
        fmu.last_text()
    );
    assert_eq!(fmu.state(), State::StepComplete);
}

#[test]
fn status_queries_and_functions_not_provided() {
    let fmu = Fmu::new();
    let mut r = 0.0;
    let mut b: fmi2Boolean = 1;
    let mut i: fmi2Integer = 0;
    let mut st = OK;
    let mut text: fmi2String = ptr::null();
    // SAFETY: valid out pointers / arrays of length 1.
    unsafe {
        assert_eq!(
            fmi2GetRealStatus(fmu.c, fmi2LastSuccessfulTime, &mut r),
            ERROR
        );
        assert!(fmu.last_text().contains("Illegal call sequence"));
        fmu.init();
        assert_eq!(fmu.step(0.0, H), OK);
        assert_eq!(fmi2GetRealStatus(fmu.c, fmi2LastSuccessfulTime, &mut r), OK);
        assert_eq!(r, H);
        assert_eq!(fmi2GetRealStatus(fmu.c, fmi2DoStepStatus, &mut r), ERROR);
        assert_eq!(
            fmi2GetRealStatus(fmu.c, fmi2LastSuccessfulTime, ptr::null_mut()),
            ERROR
        );
        assert_eq!(fmi2GetBooleanStatus(fmu.c, fmi2Terminated, &mut b), OK);
        assert_eq!(b, fmi2False);
        assert_eq!(fmi2GetStatus(fmu.c, fmi2DoStepStatus, &mut st), ERROR);
        assert!(fmu.last_text().contains("fmi2DoStepStatus is not provided"));
        assert_eq!(fmi2GetIntegerStatus(fmu.c, fmi2DoStepStatus, &mut i), ERROR);
        assert_eq!(
            fmi2GetStringStatus(fmu.c, fmi2PendingStatus, &mut text),
            ERROR
        );
        assert_eq!(fmi2GetStatus(fmu.c, 99, &mut st), ERROR);
        assert!(fmu.last_text().contains("unknown status kind 99"));
        assert_eq!(fmi2CancelStep(fmu.c), ERROR);
        assert!(fmu.last_text().starts_with("fmi2CancelStep: not provided"));
        let unknown = vr::PLUNGER_F;
        let known = vr::PLUNGER_S;
        let dv = 1.0;
        assert_eq!(
            fmi2GetDirectionalDerivative(fmu.c, &unknown, 1, &known, 1, &dv, &mut r),
            ERROR
        );
        assert!(fmu.last_text().contains("not provided"));
        let order = 1;
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.c, &unknown, 1, &order, &mut r),
            ERROR
        );
        assert!(fmu.last_text().contains("not provided"));
    }
    assert_eq!(fmu.state(), State::StepComplete);
    assert_eq!(fmu.step(H, H), OK);
}

// ---- The communication step's Jacobian against finite differences with rollback ----

use crate::model::BallMode;

/// The four step-Jacobian outputs: dF/ds, dF/dv, dp/ds, dp/dv.
fn step_jacobian(fmu: &Fmu) -> [f64; 4] {
    let mut j = [0.0; 4];
    for (x, &r) in j.iter_mut().zip(crate::variables::STEP_JACOBIAN.iter()) {
        *x = fmu.get(r);
    }
    j
}

fn ball_mode(fmu: &Fmu) -> BallMode {
    fmu.instance().core.simulation.as_ref().unwrap().ball_mode()
}

fn events(fmu: &Fmu) -> u64 {
    fmu.instance().integrator_stats().unwrap().events
}

/// `stepJacobian.enabled` := true.
fn enable_step_jacobian(fmu: &Fmu) {
    let r = crate::variables::by_name("stepJacobian.enabled")
        .unwrap()
        .vr;
    // SAFETY: arrays of length 1.
    assert_eq!(unsafe { fmi2SetBoolean(fmu.c, &r, 1, &fmi2True) }, OK);
}

/// An instance at integrator tolerance 1e-10 (finite differences of its steps are then clean)
/// computing the step Jacobian.
fn tight() -> Fmu {
    let fmu = Fmu::new();
    enable_step_jacobian(&fmu);
    assert_eq!(fmu.setup(Some(1e-10), 0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK);
    fmu
}

/// Steps `n` sine steps of `h` (amplitude `a`, frequency `f`) from step `k0`.
fn drive_sine(fmu: &Fmu, a: f64, f: f64, h: f64, k0: usize, n: usize) {
    let w = 2.0 * PI * f;
    for k in k0..k0 + n {
        let t = k as f64 * h;
        let (s, v) = (a * (w * t).sin(), a * w * (w * t).cos());
        assert_eq!(fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v]), OK);
        assert_eq!(fmu.step(t, h), OK, "step {}: {}", k, fmu.last_text());
    }
}

/// The step of `h` from `t` with inputs `(s + ds, v)`, `(s - ds, v)`, `(s, v + dv)` and
/// `(s, v - dv)`, each from the same FMU state (rollback), read by `read` after it: 1 nm of
/// stroke and the velocity that moves the end of the step by as much. The instance is left
/// after the nominal step; returns the readings and `(ds, dv)`.
fn perturbed_steps<const M: usize>(
    fmu: &Fmu,
    t: f64,
    h: f64,
    s: f64,
    v: f64,
    read: impl Fn(&Fmu) -> [f64; M],
) -> ([[f64; M]; 4], (f64, f64)) {
    let (ds, dv) = (1e-9, 1e-9 / h);
    let saved = fmu.get_state();
    let mut ends = [[0.0; M]; 4];
    for (end, (ps, pv)) in ends
        .iter_mut()
        .zip([(ds, 0.0), (-ds, 0.0), (0.0, dv), (0.0, -dv)])
    {
        assert_eq!(fmu.set_state(saved), OK);
        assert_eq!(
            fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s + ps, v + pv]),
            OK
        );
        assert_eq!(fmu.step(t, h), OK, "{}", fmu.last_text());
        *end = read(fmu);
    }
    assert_eq!(fmu.set_state(saved), OK);
    assert_eq!(fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v]), OK);
    assert_eq!(fmu.step(t, h), OK);
    fmu.free_state(saved);
    (ends, (ds, dv))
}

/// The step Jacobian of a step of `h` from `t` with inputs `(s, v)`, and the same by central
/// differences with rollback; the instance is left after the nominal step.
fn jacobian_and_differences(fmu: &Fmu, t: f64, h: f64, s: f64, v: f64) -> ([f64; 4], [f64; 4]) {
    let (ends, (ds, dv)) = perturbed_steps(fmu, t, h, s, v, |f| {
        [f.get(vr::PLUNGER_F), f.get(vr::CHAMBER_P)]
    });
    let fd = [
        (ends[0][0] - ends[1][0]) / (2.0 * ds),
        (ends[2][0] - ends[3][0]) / (2.0 * dv),
        (ends[0][1] - ends[1][1]) / (2.0 * ds),
        (ends[2][1] - ends[3][1]) / (2.0 * dv),
    ];
    (step_jacobian(fmu), fd)
}

/// What a checked step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// Ball seated throughout (compression stroke).
    Seated,
    /// Ball open between seat and stop throughout (refill stroke).
    Open,
    /// Ball on its stop throughout.
    AtStop,
    /// The ball lifted off its seat or left its stop during the step (and maybe more).
    Release,
    /// The ball hit its seat or stop during the step, coming from between them.
    Impact,
}

/// Drives the second cycle of a sine of amplitude `a` and frequency `f` at communication steps
/// `h` and, at every `every`-th step and every step with an event, calls `check(fmu, t, s, v)`
/// with the instance back at the step's start: the largest of each of its relative errors per
/// kind of step, with the count of steps checked.
fn worst_per_kind<const M: usize>(
    a: f64,
    f: f64,
    h: f64,
    every: usize,
    mut check: impl FnMut(&Fmu, f64, f64, f64) -> [f64; M],
) -> Vec<(Kind, usize, [f64; M])> {
    let fmu = tight();
    let w = 2.0 * PI * f;
    let n = (1.0 / f / h).round() as usize;
    drive_sine(&fmu, a, f, h, 0, n);
    let mut worst: Vec<(Kind, usize, [f64; M])> = Vec::new();
    for k in n..2 * n {
        let t = k as f64 * h;
        let (s, v) = (a * (w * t).sin(), a * w * (w * t).cos());
        let mode = ball_mode(&fmu);
        let saved = fmu.get_state();
        let e0 = events(&fmu);
        assert_eq!(fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v]), OK);
        assert_eq!(fmu.step(t, h), OK);
        // A free ball's first event is an impact; a seated or stopped one's a release.
        let kind = match (events(&fmu) == e0, mode) {
            (true, BallMode::Seated) => Kind::Seated,
            (true, BallMode::Free) => Kind::Open,
            (true, BallMode::AtStop) => Kind::AtStop,
            (false, BallMode::Free) => Kind::Impact,
            (false, _) => Kind::Release,
        };
        if events(&fmu) != e0 || k % every == 0 {
            assert_eq!(fmu.set_state(saved), OK);
            let rel = check(&fmu, t, s, v);
            match worst.iter_mut().find(|(kd, _, _)| *kd == kind) {
                Some((_, count, w)) => {
                    *count += 1;
                    for (w, r) in w.iter_mut().zip(&rel) {
                        *w = w.max(*r);
                    }
                }
                None => worst.push((kind, 1, rel)),
            }
        }
        fmu.free_state(saved);
    }
    worst
}

/// Largest relative error of the step Jacobian against central differences with rollback, per
/// kind of step, over the second cycle of a sine of amplitude `a` and frequency `f` at
/// communication steps `h` (every `every`-th step, and every step with an event).
fn fd_errors(a: f64, f: f64, h: f64, every: usize) -> Vec<(Kind, usize, [f64; 4])> {
    worst_per_kind(a, f, h, every, |fmu, t, s, v| {
        let (j, fd) = jacobian_and_differences(fmu, t, h, s, v);
        // The pressure's: relative to the difference quotient with a floor of 1e-4 of
        // k/A (k h/A), since open, dp/ds crosses zero: below the floor the pressure term
        // moves K (C) by less than 1e-4 of the spring's, and the quotient itself resolves
        // dp/ds only to about 0.03 Pa/m per unit in the last place of p (worst open step
        // with the squeeze film: -18.41 against -18.54 Pa/m, 4 ulps of p apart). The
        // force's, k + A dp/ds (k h + A dp/dv), can cancel: relative to the larger of its
        // two terms.
        let params = Params::default();
        let k = params.spring_k;
        let area = crate::model::plunger::area(params.plunger_r);
        let scale = [
            k.max(area * fd[2].abs()),
            (k * h).max(area * fd[3].abs()),
            fd[2].abs() + 1e-4 * k / area,
            fd[3].abs() + 1e-4 * k * h / area,
        ];
        let mut rel = [0.0; 4];
        for ((r, (x, d)), sc) in rel.iter_mut().zip(j.iter().zip(&fd)).zip(scale) {
            *r = (x - d).abs() / sc;
        }
        rel
    })
}

fn assert_within(case: &str, worst: &[(Kind, usize, [f64; 4])], kind: Kind, tol: f64) {
    let (_, count, rel) = worst
        .iter()
        .find(|(k, _, _)| *k == kind)
        .unwrap_or_else(|| panic!("{}: no {:?} step: {:?}", case, kind, worst));
    println!(
        "{}: {:?} ({} steps): largest relative error of dF/ds, dF/dv, dp/ds, dp/dv {:.1e} {:.1e} {:.1e} {:.1e}",
        case, kind, count, rel[0], rel[1], rel[2], rel[3]
    );
    for r in rel {
        assert!(*r < tol, "{}: {:?}: {:?} over {}", case, kind, rel, tol);
    }
}

#[test]
fn step_jacobian_matches_finite_differences_with_rollback_in_every_ball_mode() {
    // The baseline sine at 1e-5 s steps: seated compression, the refill with the ball open,
    // lift-off, the ball striking its stop (and falling back) and its seat.
    let case = "0.2 mm, 100 Hz, 1e-5 s";
    let worst = fd_errors(0.2e-3, 100.0, 1e-5, 20);
    assert_within(case, &worst, Kind::Seated, 1e-4);
    assert_within(case, &worst, Kind::Open, 3e-4);
    assert_within(case, &worst, Kind::Release, 3e-4);
    assert_within(case, &worst, Kind::Impact, 3e-4);
    // A faster refill holds the ball on its stop.
    let case = "0.4 mm, 150 Hz, 1e-5 s";
    let worst = fd_errors(0.4e-3, 150.0, 1e-5, 20);
    assert_within(case, &worst, Kind::AtStop, 3e-4);
    assert_within(case, &worst, Kind::Impact, 3e-4);
    // 1e-4 s steps: several integrator steps and events inside one communication step.
    let case = "0.2 mm, 100 Hz, 1e-4 s";
    let worst = fd_errors(0.2e-3, 100.0, 1e-4, 4);
    assert_within(case, &worst, Kind::Seated, 1e-4);
    assert_within(case, &worst, Kind::Open, 3e-4);
    assert_within(case, &worst, Kind::Release, 3e-4);
    assert_within(case, &worst, Kind::Impact, 3e-4);
}

#[test]
fn step_jacobian_is_off_by_default_and_changes_no_step() {
    let plain = Fmu::new();
    plain.init();
    let with = Fmu::new();
    enable_step_jacobian(&with);
    with.init();
    // The sensitivities ride along: the solution is the same to the bit.
    assert_eq!(bits(&drive(&plain, 0, 2000)), bits(&drive(&with, 0, 2000)));
    assert_eq!(step_jacobian(&plain), [0.0; 4]);
    assert!(step_jacobian(&with).iter().all(|x| *x != 0.0));
}

#[test]
fn step_jacobian_is_restored_bit_for_bit_by_rollback_and_serialization() {
    let fmu = Fmu::new();
    enable_step_jacobian(&fmu);
    // Before the first step: the limit of a zero-length step.
    let k = Params::default().spring_k;
    assert_eq!(step_jacobian(&fmu), [k, 0.0, 0.0, 0.0]);
    fmu.init();
    assert_eq!(step_jacobian(&fmu), [k, 0.0, 0.0, 0.0]);
    drive(&fmu, 0, 300);
    let at_save = step_jacobian(&fmu);
    let saved = fmu.get_state();
    let bytes = fmu.serialize(saved);
    drive(&fmu, 300, 1);
    let first = step_jacobian(&fmu);
    assert_ne!(first, at_save);
    // Setting inputs after a step does not change it (dependencies="").
    assert_eq!(fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[1e-5, 0.3]), OK);
    assert_eq!(step_jacobian(&fmu), first);
    assert_eq!(fmu.set_state(saved), OK);
    assert_eq!(
        step_jacobian(&fmu).map(f64::to_bits),
        at_save.map(f64::to_bits)
    );
    drive(&fmu, 300, 1);
    assert_eq!(
        step_jacobian(&fmu).map(f64::to_bits),
        first.map(f64::to_bits)
    );
    let other = Fmu::new();
    let (status, restored) = other.deserialize(&bytes);
    assert_eq!(status, OK, "{}", other.last_text());
    assert_eq!(other.set_state(restored), OK);
    assert_eq!(
        step_jacobian(&other).map(f64::to_bits),
        at_save.map(f64::to_bits)
    );
    drive(&other, 300, 1);
    assert_eq!(
        step_jacobian(&other).map(f64::to_bits),
        first.map(f64::to_bits)
    );
    // A reset forgets it (and the switch).
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(other.c) }, OK);
    assert_eq!(step_jacobian(&other), [0.0; 4]);
    enable_step_jacobian(&other);
    assert_eq!(step_jacobian(&other), [k, 0.0, 0.0, 0.0]);
    fmu.free_state(saved);
    other.free_state(restored);
}

// ---- The mean force over a communication step ----

/// `plunger.FMean`, `plunger.dFMean_ds`, `plunger.dFMean_dv`.
fn mean_force(fmu: &Fmu) -> [f64; 3] {
    [
        fmu.get(vr::PLUNGER_FMEAN),
        fmu.get(vr::PLUNGER_DFMEAN_DS),
        fmu.get(vr::PLUNGER_DFMEAN_DV),
    ]
}

/// Sub-steps of the dense reference of one communication step.
const SUB_STEPS: usize = 256;

/// The independent reference of a communication step of `h` from `t` with inputs `(s, v)`
/// held: the same step as `SUB_STEPS` equal FMU steps on the same held path (the stroke set to
/// `s + v tau_j` at each), `plunger.F` sampled at each end, composite Simpson over the samples
/// (and over every other one, for the reference's own error). Returns the mean force, its
/// error estimate `|S_n - S_n/2| / 15`, and the work `int F v dt` by Simpson over the
/// samples of `plunger.F` times the read-back `plunger.v`, with the read-back stroke's change.
/// The instance is left where it was (rolled back).
fn dense_reference(fmu: &Fmu, t: f64, h: f64, s: f64, v: f64) -> (f64, f64, f64, f64) {
    let saved = fmu.get_state();
    assert_eq!(fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v]), OK);
    let mut force = vec![fmu.get(vr::PLUNGER_F)];
    let mut power = vec![force[0] * fmu.get(vr::PLUNGER_V)];
    let dt = h / SUB_STEPS as f64;
    for j in 0..SUB_STEPS {
        let tj = t + j as f64 * dt;
        let tn = if j + 1 == SUB_STEPS {
            t + h
        } else {
            t + (j + 1) as f64 * dt
        };
        if j > 0 {
            let tau = tj - t;
            assert_eq!(
                fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s + v * tau, v]),
                OK
            );
        }
        assert_eq!(fmu.step(tj, tn - tj), OK, "{}", fmu.last_text());
        let f = fmu.get(vr::PLUNGER_F);
        force.push(f);
        power.push(f * fmu.get(vr::PLUNGER_V));
    }
    let ds = fmu.get(vr::PLUNGER_S) - s;
    assert_eq!(fmu.set_state(saved), OK);
    fmu.free_state(saved);
    let simpson = |x: &[f64], stride: usize| {
        let n = (x.len() - 1) / stride;
        let mut sum = x[0] + x[n * stride];
        for i in 1..n {
            sum += x[i * stride] * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * (stride as f64 * dt) / 3.0
    };
    let fine = simpson(&force, 1);
    let coarse = simpson(&force, 2);
    let work = simpson(&power, 1);
    // The read-back stroke moved by v h along the held path.
    assert!(
        (ds - v * h).abs() <= 1e-12 * (v * h).abs() + 1e-18,
        "{} {}",
        ds,
        v * h
    );
    (fine / h, (fine - coarse).abs() / 15.0 / h, work, ds)
}

/// The mean force and its derivatives of a step of `h` from `t` with inputs `(s, v)`, and the
/// derivatives by central differences with rollback; the instance is left after the nominal
/// step.
fn mean_and_differences(fmu: &Fmu, t: f64, h: f64, s: f64, v: f64) -> ([f64; 3], [f64; 2]) {
    let (ends, (ds, dv)) = perturbed_steps(fmu, t, h, s, v, |f| [f.get(vr::PLUNGER_FMEAN)]);
    let fd = [
        (ends[0][0] - ends[1][0]) / (2.0 * ds),
        (ends[2][0] - ends[3][0]) / (2.0 * dv),
    ];
    (mean_force(fmu), fd)
}

/// Per kind of step: the largest relative errors of `plunger.FMean` against the dense
/// reference, of `dFMean_ds` and `dFMean_dv` against central differences, of the work
/// `h FMean v` against the reference's `int F v dt`, and the reference's own error estimate.
fn mean_errors(a: f64, f: f64, h: f64, every: usize) -> Vec<(Kind, usize, [f64; 5])> {
    let k = Params::default().spring_k;
    worst_per_kind(a, f, h, every, |fmu, t, s, v| {
        let (reference, ref_error, work, _) = dense_reference(fmu, t, h, s, v);
        let (m, fd) = mean_and_differences(fmu, t, h, s, v);
        // dFMean/ds = k + A dpm/ds (dFMean/dv = k h/2 + A dpm/dv) can cancel: relative to
        // the larger of its two terms, as for dF/ds.
        let scale = [
            k.max((fd[0] - k).abs()),
            (0.5 * k * h).max((fd[1] - 0.5 * k * h).abs()),
        ];
        [
            (m[0] - reference).abs() / reference.abs(),
            (m[1] - fd[0]).abs() / scale[0],
            (m[2] - fd[1]).abs() / scale[1],
            (h * m[0] * v - work).abs() / work.abs().max(1e-300),
            ref_error / reference.abs(),
        ]
    })
}

fn assert_mean_within(
    case: &str,
    worst: &[(Kind, usize, [f64; 5])],
    kind: Kind,
    tol_mean: f64,
    tol_fd: f64,
) {
    let (_, count, rel) = worst
        .iter()
        .find(|(k, _, _)| *k == kind)
        .unwrap_or_else(|| panic!("{}: no {:?} step: {:?}", case, kind, worst));
    println!(
        "{}: {:?} ({} steps): largest relative error of FMean {:.1e} (reference's own {:.1e}), dFMean/ds {:.1e}, dFMean/dv {:.1e}, work h FMean v {:.1e}",
        case, kind, count, rel[0], rel[4], rel[1], rel[2], rel[3]
    );
    assert!(rel[0] < tol_mean, "{}: {:?}: FMean {:?}", case, kind, rel);
    assert!(rel[3] < tol_mean, "{}: {:?}: work {:?}", case, kind, rel);
    assert!(rel[1] < tol_fd, "{}: {:?}: dFMean/ds {:?}", case, kind, rel);
    assert!(rel[2] < tol_fd, "{}: {:?}: dFMean/dv {:?}", case, kind, rel);
}

#[test]
fn mean_force_matches_a_dense_reference_and_its_derivatives_finite_differences() {
    let case = "0.2 mm, 100 Hz, 1e-5 s";
    let worst = mean_errors(0.2e-3, 100.0, 1e-5, 20);
    assert_mean_within(case, &worst, Kind::Seated, 1e-6, 1e-4);
    assert_mean_within(case, &worst, Kind::Open, 1e-6, 1e-3);
    assert_mean_within(case, &worst, Kind::Release, 1e-6, 1e-3);
    assert_mean_within(case, &worst, Kind::Impact, 1e-6, 1e-3);
    let case = "0.4 mm, 150 Hz, 1e-5 s";
    let worst = mean_errors(0.4e-3, 150.0, 1e-5, 20);
    assert_mean_within(case, &worst, Kind::AtStop, 1e-6, 1e-3);
    assert_mean_within(case, &worst, Kind::Impact, 1e-6, 1e-3);
    let case = "0.2 mm, 100 Hz, 1e-4 s";
    let worst = mean_errors(0.2e-3, 100.0, 1e-4, 4);
    assert_mean_within(case, &worst, Kind::Seated, 1e-6, 1e-4);
    assert_mean_within(case, &worst, Kind::Open, 1e-6, 1e-3);
    assert_mean_within(case, &worst, Kind::Release, 1e-6, 1e-3);
    assert_mean_within(case, &worst, Kind::Impact, 1e-6, 1e-3);
}

#[test]
fn mean_force_is_always_on_and_restored_bit_for_bit_by_rollback_and_serialization() {
    // Without stepJacobian.enabled: FMean computed, its derivatives 0.
    let plain = Fmu::new();
    // Before the first step: plunger.F (a step of zero length).
    assert_eq!(plain.get(vr::PLUNGER_FMEAN), plain.get(vr::PLUNGER_F));
    plain.init();
    assert_eq!(plain.get(vr::PLUNGER_FMEAN), plain.get(vr::PLUNGER_F));
    assert_eq!(plain.set(&[vr::PLUNGER_S], &[1e-5]), OK);
    assert_eq!(plain.get(vr::PLUNGER_FMEAN), plain.get(vr::PLUNGER_F));
    let k = Params::default().spring_k;
    assert_eq!(mean_force(&plain)[1..], [0.0, 0.0]);
    let fmu = Fmu::new();
    enable_step_jacobian(&fmu);
    assert_eq!(mean_force(&fmu)[1..], [k, 0.0]);
    fmu.init();
    drive(&fmu, 0, 300);
    drive(&plain, 0, 300);
    // The same FMean with and without the sensitivities (the quadrature is the same), and
    // between the step's end forces.
    assert_eq!(
        plain.get(vr::PLUNGER_FMEAN).to_bits(),
        fmu.get(vr::PLUNGER_FMEAN).to_bits()
    );
    let at_save = mean_force(&fmu);
    let saved = fmu.get_state();
    let bytes = fmu.serialize(saved);
    let f_before = fmu.get(vr::PLUNGER_F);
    drive(&fmu, 300, 1);
    let first = mean_force(&fmu);
    let f_after = fmu.get(vr::PLUNGER_F);
    assert_ne!(first, at_save);
    assert!(first[0] > f_before.min(f_after) && first[0] < f_before.max(f_after));
    // Setting inputs after a step does not change it.
    assert_eq!(fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[1e-5, 0.3]), OK);
    assert_eq!(mean_force(&fmu), first);
    assert_eq!(fmu.set_state(saved), OK);
    assert_eq!(
        mean_force(&fmu).map(f64::to_bits),
        at_save.map(f64::to_bits)
    );
    drive(&fmu, 300, 1);
    assert_eq!(mean_force(&fmu).map(f64::to_bits), first.map(f64::to_bits));
    let other = Fmu::new();
    let (status, restored) = other.deserialize(&bytes);
    assert_eq!(status, OK, "{}", other.last_text());
    assert_eq!(other.set_state(restored), OK);
    assert_eq!(
        mean_force(&other).map(f64::to_bits),
        at_save.map(f64::to_bits)
    );
    drive(&other, 300, 1);
    assert_eq!(
        mean_force(&other).map(f64::to_bits),
        first.map(f64::to_bits)
    );
    // A reset forgets it.
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi2Reset(other.c) }, OK);
    assert_eq!(other.get(vr::PLUNGER_FMEAN), other.get(vr::PLUNGER_F));
    fmu.free_state(saved);
    other.free_state(restored);
}

#[test]
fn mean_force_at_the_default_tolerance_is_as_accurate_as_the_step_end_force() {
    // Over the second cycle of the baseline sine: FMean and F at the default tolerance against
    // the same run at rtol 1e-10, relative to the peak force.
    for &h in &[1e-5f64, 1e-4] {
        let default = Fmu::new();
        default.init();
        let reference = tight();
        let (a, f) = (0.2e-3f64, 100.0f64);
        let n = (1.0 / f / h).round() as usize;
        drive_sine(&default, a, f, h, 0, n);
        drive_sine(&reference, a, f, h, 0, n);
        let (mut err_mean, mut err_end, mut peak) = (0.0f64, 0.0f64, 0.0f64);
        for k in n..2 * n {
            drive_sine(&default, a, f, h, k, 1);
            drive_sine(&reference, a, f, h, k, 1);
            let d = [default.get(vr::PLUNGER_FMEAN), default.get(vr::PLUNGER_F)];
            let r = [
                reference.get(vr::PLUNGER_FMEAN),
                reference.get(vr::PLUNGER_F),
            ];
            err_mean = err_mean.max((d[0] - r[0]).abs());
            err_end = err_end.max((d[1] - r[1]).abs());
            peak = peak.max(r[1]);
        }
        println!(
            "h = {:e} s, default tolerance: largest error over the second cycle (of the peak {:.1} N): FMean {:.1e}, F {:.1e}",
            h,
            peak,
            err_mean / peak,
            err_end / peak
        );
        assert!(
            err_mean <= 2.0 * err_end + 1e-9 * peak,
            "{} {}",
            err_mean,
            err_end
        );
    }
}
