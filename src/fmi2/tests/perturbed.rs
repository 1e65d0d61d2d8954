//! What the step-Jacobian and the mean-force tests share: an instance at a tight tolerance,
//! sine steps, perturbed steps from one FMU state (rollback), and the walk over a cycle's
//! steps classified by ball mode.

use super::harness::*;
use crate::fmi2::exports::*;
use crate::fmi2::types::*;
use crate::model::BallMode;
use crate::variables::vr;
use std::f64::consts::PI;

pub(super) fn ball_mode(fmu: &Fmu) -> BallMode {
    fmu.instance().core.simulation.as_ref().unwrap().ball_mode()
}

pub(super) fn events(fmu: &Fmu) -> u64 {
    fmu.instance().integrator_stats().unwrap().events
}

/// `stepJacobian.enabled` := true.
pub(super) fn enable_step_jacobian(fmu: &Fmu) {
    let r = crate::variables::by_name("stepJacobian.enabled")
        .unwrap()
        .vr;
    // SAFETY: arrays of length 1.
    assert_eq!(unsafe { fmi2SetBoolean(fmu.c, &r, 1, &fmi2True) }, OK);
}

/// An instance at integrator tolerance 1e-10 (finite differences of its steps are then clean)
/// computing the step Jacobian.
pub(super) fn tight() -> Fmu {
    let fmu = Fmu::new();
    enable_step_jacobian(&fmu);
    assert_eq!(fmu.setup(Some(1e-10), 0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK);
    fmu
}

/// Steps `n` sine steps of `h` (amplitude `a`, frequency `f`) from step `k0`.
pub(super) fn drive_sine(fmu: &Fmu, a: f64, f: f64, h: f64, k0: usize, n: usize) {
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
pub(super) fn perturbed_steps<const M: usize>(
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

/// What a checked step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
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
pub(super) fn worst_per_kind<const M: usize>(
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
