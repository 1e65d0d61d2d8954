//! The communication step's Jacobian (`plunger.dF_ds` ...) against finite differences with
//! rollback.

use super::harness::*;
use super::perturbed::*;
use crate::fmi2::exports::*;
use crate::variables::{vr, Params};

/// The four step-Jacobian outputs: dF/ds, dF/dv, dp/ds, dp/dv.
fn step_jacobian(fmu: &Fmu) -> [f64; 4] {
    let mut j = [0.0; 4];
    for (x, &r) in j.iter_mut().zip(crate::variables::STEP_JACOBIAN.iter()) {
        *x = fmu.get(r);
    }
    j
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
