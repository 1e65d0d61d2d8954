//! [`Op::Fmi3`]: FMI 3.0 calls on FMI 3.0 instances (slots of their own), each checked
//! against the FMI 3.0 state tables of [`crate::standard3`] and the invariants in the
//! module docs of [`super`].

use super::ops::*;
use super::runner::{resolve, resolve_in};
use super::*;
use crate::host3::{Fmu3, Kind, SavedState3};
use crate::standard3::{accepted, bit_of};
use hydraulic_tensioner::fmi2::component::instance_of;
use hydraulic_tensioner::fmi2::state::State;
use hydraulic_tensioner::fmi3::exports::*;
use hydraulic_tensioner::fmi3::types::*;
use std::ptr;

const NX: usize = hydraulic_tensioner::fmi2::model_exchange::STATES;

/// An FMI 3.0 instance of a call sequence and the FMU state it saved last (with the state
/// the instance was in then).
pub(crate) struct Slot3 {
    fmu: Fmu3,
    kind: Kind,
    saved: Option<(SavedState3, State)>,
}

/// The calls [`Op::Fmi3`] chooses from (`call` modulo their number).
const CALLS: [&str; 19] = [
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateModelExchange",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3DoStep",
    "fmi3SetFloat64",
    "fmi3GetFloat64",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3CompletedIntegratorStep",
    "fmi3EnterEventMode",
    "fmi3GetOutputDerivatives",
];

/// Values a successful call read, to be checked finite.
type Read = Vec<f64>;

impl Runner {
    /// [`Op::Fmi3`].
    pub(super) fn fmi3_call(&mut self, inst: u8, call: u8, val: Val, vr: Vr) {
        let i = inst as usize % INSTANCES;
        let name = CALLS[call as usize % CALLS.len()];
        let kind = match name {
            "fmi3InstantiateCoSimulation" => Some(Kind::CoSimulation),
            "fmi3InstantiateModelExchange" => Some(Kind::ModelExchange),
            _ => None,
        };
        if let Some(kind) = kind {
            self.fmi3[i] = Some(Slot3 {
                fmu: Fmu3::new(&format!("fmi3-{}", i), kind),
                kind,
                saved: None,
            });
            self.tally.calls += 1;
            self.tally.ok += 1;
            return;
        }
        if name == "fmi3FreeInstance" {
            self.fmi3[i] = None;
            return;
        }
        let (r, var) = self.var_of(vr);
        let max_step = self.max_step;
        let Some(slot) = self.fmi3[i].as_mut() else {
            return;
        };
        let before = slot.fmu.state();
        let logged = slot.fmu.messages().len();
        let c = slot.fmu.c;
        let x = resolve(val, var);
        let mut read: Read = Vec::new();
        // SAFETY: a live instance; every array is valid for the length passed, every out
        // pointer valid; FMU-state handles are the instance's own.
        let status = unsafe {
            match name {
                "fmi3EnterInitializationMode" => {
                    let tol = resolve_in(val, TOLERANCES, -12.0, 0.0);
                    fmi3EnterInitializationMode(c, r % 2 == 0, tol, 0.0, false, 0.0)
                }
                "fmi3ExitInitializationMode" => fmi3ExitInitializationMode(c),
                "fmi3DoStep" => {
                    let h = resolve_in(val, STEPS, -7.0, -2.0).min(max_step);
                    let (mut e, mut t, mut early, mut last) = (true, true, true, f64::NAN);
                    let now = instance_of(c).core.time;
                    fmi3DoStep(c, now, h, false, &mut e, &mut t, &mut early, &mut last)
                }
                "fmi3SetFloat64" => fmi3SetFloat64(c, &r, 1, &x, 1),
                "fmi3GetFloat64" => {
                    read.push(f64::NAN);
                    fmi3GetFloat64(c, &r, 1, read.as_mut_ptr(), 1)
                }
                "fmi3Terminate" => fmi3Terminate(c),
                "fmi3Reset" => fmi3Reset(c),
                "fmi3GetFMUState" => {
                    let mut s: fmi3FMUState = ptr::null_mut();
                    let status = fmi3GetFMUState(c, &mut s);
                    if status == fmi3Status::fmi3OK {
                        // Through the bytes: the state kept is the deserialized copy.
                        let copy = slot
                            .fmu
                            .deserialize(&slot.fmu.serialize(&SavedState3::of(s)));
                        slot.saved = Some((copy, before));
                        assert_eq!(fmi3FreeFMUState(c, &mut s), fmi3Status::fmi3OK);
                    }
                    status
                }
                "fmi3SetFMUState" => {
                    let s = slot
                        .saved
                        .as_ref()
                        .map_or(ptr::null_mut(), |s| s.0.handle());
                    fmi3SetFMUState(c, s)
                }
                "fmi3UpdateDiscreteStates" => {
                    let mut f = [false; 5];
                    let mut next = f64::NAN;
                    let [a, b, d, e, g] = &mut f;
                    fmi3UpdateDiscreteStates(c, a, b, d, e, g, &mut next)
                }
                "fmi3EnterContinuousTimeMode" => fmi3EnterContinuousTimeMode(c),
                "fmi3SetTime" => {
                    let now = instance_of(c).core.time;
                    fmi3SetTime(c, now + resolve_in(val, TIME_OFFSETS, -9.0, -3.0))
                }
                "fmi3SetContinuousStates" => {
                    let mut states = [0.0; NX];
                    let _ = fmi3GetContinuousStates(c, states.as_mut_ptr(), NX);
                    states[r as usize % NX] = x;
                    fmi3SetContinuousStates(c, states.as_ptr(), NX)
                }
                "fmi3CompletedIntegratorStep" => {
                    let (mut enter, mut terminate) = (true, true);
                    fmi3CompletedIntegratorStep(c, true, &mut enter, &mut terminate)
                }
                "fmi3EnterEventMode" => fmi3EnterEventMode(c),
                _ => {
                    read.push(f64::NAN);
                    fmi3GetOutputDerivatives(c, &r, 1, &1, read.as_mut_ptr(), 1)
                }
            }
        };
        self.tally.calls += 1;
        match status {
            fmi3Status::fmi3OK => self.tally.ok += 1,
            fmi3Status::fmi3Warning => self.tally.warnings += 1,
            _ => self.tally.errors += 1,
        }
        if name == "fmi3DoStep" && status == fmi3Status::fmi3OK {
            self.tally.steps += 1;
        }
        let Some(slot) = self.fmi3[i].as_ref() else {
            return;
        };
        if let Err(why) = check(slot, name, before, logged, status, &read) {
            self.fail(format!(
                "{:?} {} in {:?} gave {:?}: {}",
                slot.kind, name, before, status, why
            ));
        }
        if slot.fmu.state() == State::StepFailed && before != State::StepFailed {
            self.tally.failed_steps += 1;
        }
    }
}

/// The invariants after `name` returned `status` (the instance was in `before`, its log had
/// `logged` messages, `read` holds what a successful getter read).
fn check(
    slot: &Slot3,
    name: &str,
    before: State,
    logged: usize,
    status: fmi3Status,
    read: &[f64],
) -> Result<(), String> {
    let after = slot.fmu.state();
    let s = bit_of(before).ok_or("called in state fatal")?;
    let messages = slot.fmu.messages();
    let new = &messages[logged.min(messages.len())..];
    let last = new.last().map(|m| m.text.as_str()).unwrap_or("");
    match status {
        fmi3Status::fmi3OK | fmi3Status::fmi3Warning | fmi3Status::fmi3Error => {}
        _ => return Err("a status this FMU never returns".into()),
    }
    if after == State::Fatal {
        return Err("the instance became fatal (a caught panic)".into());
    }
    if new.iter().any(|m| m.text.contains("fmi2")) {
        return Err(format!("a message in FMI 2.0's words: {:?}", new));
    }
    let allowed = accepted(name, slot.kind, s);
    if status == fmi3Status::fmi3Error {
        if !last.starts_with(&format!("{}: ", name))
            || new.last().map(|m| m.category.as_str()) != Some("logStatusError")
        {
            return Err(format!("the error is not logged as {}: {:?}", name, new));
        }
        let failed_step = name == "fmi3DoStep" && after == State::StepFailed;
        if after != before && !failed_step {
            return Err(format!("a refused call moved the instance to {:?}", after));
        }
        if allowed && last.contains("Illegal call sequence") {
            return Err(format!(
                "refused for the state, which FMI 3.0 allows: {}",
                last
            ));
        }
        return Ok(());
    }
    if !allowed {
        return Err("accepted in a state FMI 3.0 refuses it in".into());
    }
    if status == fmi3Status::fmi3Warning && !last.starts_with(&format!("{}: ", name)) {
        return Err(format!("the warning is not logged as {}: {:?}", name, new));
    }
    let me = slot.kind == Kind::ModelExchange;
    let expected = match name {
        "fmi3EnterInitializationMode" => State::InitializationMode,
        "fmi3ExitInitializationMode" if me => State::EventMode,
        "fmi3ExitInitializationMode" => State::StepComplete,
        "fmi3Terminate" => State::Terminated,
        "fmi3Reset" => State::Instantiated,
        "fmi3EnterContinuousTimeMode" => State::ContinuousTimeMode,
        "fmi3EnterEventMode" => State::EventMode,
        "fmi3SetFMUState" => slot.saved.as_ref().map_or(before, |s| s.1),
        _ => before,
    };
    if after != expected {
        return Err(format!("now in {:?}, FMI 3.0 says {:?}", after, expected));
    }
    if read.iter().any(|x| !x.is_finite()) {
        return Err(format!("read {:?}", read));
    }
    Ok(())
}
