//! Every function in every state, against the FMI 3.0.2 standard's state tables.

use super::probes::{probes, Ctx};
use super::vr_of;
use hydraulic_tensioner::fmi2::logging::Standard;
use hydraulic_tensioner::fmi2::state::State;
use hydraulic_tensioner::fmi3::exports::*;
use hydraulic_tensioner::variables::vr;
use std::collections::BTreeSet;
use std::ptr;
use tensioner_hardening::host3::{Fmu3, Kind, ERROR, OK};

// ---------------------------------------------------------------------------------------
// The state machine.

/// The states of this test: the FMU's own, and `X`, the state after a failed `fmi3DoStep`
/// (FMI 3.0.2, section 2.3.1: "If any function called in super state FMU State Settable
/// returns fmi3Error, the FMU enters state Terminated": so `X` is Terminated for the
/// standard).
const I: u32 = 1;
const M: u32 = 2;
const S: u32 = 4; // stepMode
const E: u32 = 8; // eventMode
const C: u32 = 16; // continuousTimeMode
const T: u32 = 32;
const X: u32 = 64;
const ALL: u32 = I | M | S | E | C | T | X;
const CS_STATES: [u32; 5] = [I, M, S, T, X];
const ME_STATES: [u32; 5] = [I, M, E, C, T];

fn state_name(s: u32) -> &'static str {
    match s {
        I => "instantiated",
        M => "initializationMode",
        S => "stepMode",
        E => "eventMode",
        C => "continuousTimeMode",
        T => "terminated",
        _ => "terminated (after a failed fmi3DoStep)",
    }
}

/// The types of `fmi3Get{VariableType}` and `fmi3Set{VariableType}` (the clocks apart).
const TYPES: [&str; 13] = [
    "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
    "Boolean", "String", "Binary",
];

/// Whether `f` is `prefix` followed by one of [`TYPES`].
fn of_a_type(f: &str, prefix: &str) -> bool {
    f.strip_prefix(prefix).is_some_and(|t| TYPES.contains(&t))
}

/// The states the FMI 3.0.2 standard allows `f` in for `kind` (sections 2.3, 3.2.1, 4.2.1),
/// for this FMU's capabilities (no event mode in Co-Simulation, no FMU states in Model
/// Exchange, no clocks, no configuration mode, none of the not-provided functions).
fn standard(f: &str, kind: Kind) -> u32 {
    let cs = kind == Kind::CoSimulation;
    let me = !cs;
    let either = |m: bool, mask: u32| if m { mask } else { 0 };
    match f {
        // Super state FMU State Settable: every state.
        "fmi3SetDebugLogging" | "fmi3Reset" => ALL,
        "fmi3GetFMUState"
        | "fmi3SetFMUState"
        | "fmi3FreeFMUState"
        | "fmi3SerializedFMUStateSize"
        | "fmi3SerializeFMUState"
        | "fmi3DeserializeFMUState" => either(cs, ALL),
        "fmi3EnterInitializationMode" => I,
        "fmi3ExitInitializationMode" => M,
        // Co-Simulation only with eventModeUsed, which this FMU refuses.
        "fmi3EnterEventMode" => either(me, C),
        // Super state Initialized.
        "fmi3Terminate" => S | E | C,
        // Clocks: event mode only; the other types: every state with values.
        "fmi3GetClock" | "fmi3SetClock" => E,
        f if of_a_type(f, "fmi3Get") => I | M | S | E | C | T | X,
        f if of_a_type(f, "fmi3Set") => I | M | S | E | C,
        "fmi3UpdateDiscreteStates" | "fmi3EnterContinuousTimeMode" => either(me, E),
        "fmi3CompletedIntegratorStep" | "fmi3SetTime" | "fmi3SetContinuousStates" => either(me, C),
        "fmi3GetContinuousStateDerivatives"
        | "fmi3GetEventIndicators"
        | "fmi3GetContinuousStates"
        | "fmi3GetNominalsOfContinuousStates" => either(me, M | E | C | T),
        // Listed in Instantiated and Event Mode only (sections 2.3.2, 2.3.5).
        "fmi3GetNumberOfEventIndicators" | "fmi3GetNumberOfContinuousStates" => either(me, I | E),
        "fmi3GetOutputDerivatives" => either(cs, S | T | X),
        "fmi3DoStep" => either(cs, S),
        // From event mode, which neither interface reaches here.
        "fmi3EnterStepMode" => 0,
        // Not provided.
        _ => 0,
    }
}

/// Where this FMU accepts a call the standard does not allow (all harmless: a conforming
/// importer never makes the call; FMI 2.0 allowed most of them). Checked to be exact.
const LENIENT: &[(&str, Kind, u32, &str)] = &[
    (
        "fmi3Terminate",
        Kind::CoSimulation,
        X,
        "after a failed step FMI 3.0 is already in Terminated; we move from stepFailed to terminated",
    ),
    (
        "fmi3SetTime",
        Kind::ModelExchange,
        E,
        "FMI 2.0 allowed fmi2SetTime in eventMode; FMI 3.0 lists fmi3SetTime in continuousTimeMode only",
    ),
    (
        "fmi3GetNominalsOfContinuousStates",
        Kind::ModelExchange,
        I,
        "the nominals are parameters (FMI 2.0 allowed instantiated)",
    ),
    (
        "fmi3GetNumberOfEventIndicators",
        Kind::ModelExchange,
        M | C | T,
        "fixed numbers, answered in every live state",
    ),
    (
        "fmi3GetNumberOfContinuousStates",
        Kind::ModelExchange,
        M | C | T,
        "fixed numbers, answered in every live state",
    ),
    (
        "fmi3FreeFMUState",
        Kind::ModelExchange,
        I | M | E | C | T,
        "freeing a NULL state is ignored, as FMI 3.0 says (only the probe's NULL reaches it)",
    ),
    (
        "fmi3GetClock",
        Kind::CoSimulation,
        I | M | S | T | X,
        "no clocks: an empty call (nValueReferences = 0) is OK wherever values are read",
    ),
    (
        "fmi3GetClock",
        Kind::ModelExchange,
        I | M | C | T,
        "as above",
    ),
    (
        "fmi3SetClock",
        Kind::CoSimulation,
        I | M | S,
        "no clocks: an empty call is OK wherever values are set",
    ),
    (
        "fmi3SetClock",
        Kind::ModelExchange,
        I | M | C,
        "as above",
    ),
];

/// Where this FMU refuses a call the standard allows. Checked to be exact.
const STRICTER: &[(&str, Kind, u32, &str)] = &[
    (
        "fmi3GetFMUState",
        Kind::CoSimulation,
        X,
        "no snapshot of the state a failed step left (src/fmi3/state.rs: SNAPSHOT); rolling back with fmi3SetFMUState works",
    ),
    (
        "fmi3GetOutputDerivatives",
        Kind::CoSimulation,
        X,
        "not the state: X is reached here with plunger.forceDriven = true, which has no output derivatives in any state",
    ),
];

/// A fresh instance of `kind` in state `s`, with a saved FMU state (Co-Simulation) taken in
/// `instantiated`.
fn in_state(kind: Kind, s: u32) -> (Fmu3, Ctx) {
    let fmu = Fmu3::new(state_name(s), kind);
    let (saved, bytes) = if kind == Kind::CoSimulation {
        let saved = fmu.get_state();
        let bytes = fmu.serialize(&saved);
        (saved.handle(), bytes)
    } else {
        (ptr::null_mut(), vec![0; 8])
    };
    if s == X {
        // A host force that drives the plunger out of its range within one step.
        fmu.set_bool_ok(vr_of("plunger.forceDriven"), true);
        fmu.set_ok(vr::PLUNGER_FEXT, -1.0e6);
    }
    if s != I {
        assert_eq!(fmu.enter_init(None, 0.0, None), OK, "{}", fmu.last_text());
    }
    if s & (S | E | C | T | X) != 0 {
        // SAFETY: a live instance.
        assert_eq!(unsafe { fmi3ExitInitializationMode(fmu.c) }, OK);
    }
    if s == C {
        // SAFETY: a live instance.
        assert_eq!(unsafe { fmi3EnterContinuousTimeMode(fmu.c) }, OK);
    }
    if s == T {
        // SAFETY: a live instance.
        assert_eq!(unsafe { fmi3Terminate(fmu.c) }, OK);
    }
    if s == X {
        assert_eq!(fmu.step(0.0, 1e-2), ERROR);
        assert_eq!(fmu.state(), State::StepFailed, "{}", fmu.last_text());
    }
    let ctx = Ctx {
        c: fmu.c,
        saved,
        bytes,
    };
    (fmu, ctx)
}

#[test]
fn every_function_in_every_state_as_the_fmi3_standard_says() {
    let mut lenient = BTreeSet::new();
    let mut stricter = BTreeSet::new();
    let mut wrong = Vec::new();
    let mut calls = 0;
    for kind in [Kind::CoSimulation, Kind::ModelExchange] {
        let states = if kind == Kind::CoSimulation {
            CS_STATES
        } else {
            ME_STATES
        };
        for s in states {
            let (mut fmu, mut ctx) = in_state(kind, s);
            for (name, probe) in probes() {
                let before = fmu.state();
                let n = fmu.messages().len();
                let status = probe(&ctx);
                calls += 1;
                let accepted = status == OK;
                let allowed = standard(name, kind) & s != 0;
                if accepted && !allowed {
                    lenient.insert((name, kind as u8, s));
                } else if !accepted && allowed {
                    stricter.insert((name, kind as u8, s));
                }
                if !accepted {
                    // Refused: an error, explained in FMI 3.0's words, and nothing changed.
                    let log = fmu.messages();
                    let last = log.last().map(|m| m.text.clone()).unwrap_or_default();
                    if status != ERROR
                        || log.len() <= n
                        || !last.starts_with(&format!("{}: ", name))
                        || last.contains("fmi2")
                        || fmu.state() != before
                    {
                        wrong.push(format!(
                            "{:?} {}: {} gave {:?}, state {:?} -> {:?}, messages {:?}",
                            kind,
                            state_name(s),
                            name,
                            status,
                            before,
                            fmu.state(),
                            &log[n..]
                        ));
                    }
                    if last.contains("Illegal call sequence") {
                        let said = format!(
                            "The instance is in state {};",
                            before.name_in(Standard::Fmi3)
                        );
                        assert!(last.contains(&said), "{}", last);
                    }
                }
                if fmu.state() != before {
                    // An accepted transition: a fresh instance for the next probe.
                    (fmu, ctx) = in_state(kind, s);
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    let expected = |list: &[(&'static str, Kind, u32, &str)]| {
        let mut set = BTreeSet::new();
        for &(f, kind, mask, _) in list {
            for s in [I, M, S, E, C, T, X] {
                if mask & s != 0 {
                    set.insert((f, kind as u8, s));
                }
            }
        }
        set
    };
    let show = |set: &BTreeSet<(&str, u8, u32)>| -> Vec<String> {
        set.iter()
            .map(|(f, k, s)| format!("{} ({}) in {}", f, k, state_name(*s)))
            .collect()
    };
    assert_eq!(
        show(&lenient),
        show(&expected(LENIENT)),
        "accepted though the standard refuses"
    );
    assert_eq!(
        show(&stricter),
        show(&expected(STRICTER)),
        "refused though the standard allows"
    );
    assert!(calls >= 700, "{} calls: 70 functions in 10 states", calls);
}
