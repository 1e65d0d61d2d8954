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
use tensioner_hardening::standard3::*;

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
