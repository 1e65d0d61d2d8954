//! `fmi2SetupExperiment` and `fmi2DoStep`: the run against the rig, a failed step and its
//! recovery, input derivatives.

use super::harness::*;
use crate::fmi2::exports::*;
use crate::fmi2::inputs::Inputs;
use crate::fmi2::state::State;
use crate::fmi2::types::*;
use crate::rig::{self, RigSettings};
use crate::variables::{vr, Params};
use std::ptr;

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
