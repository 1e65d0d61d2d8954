//! The mean force over a communication step (`plunger.FMean` and its derivatives) against a
//! dense reference and finite differences.

use super::harness::*;
use super::perturbed::*;
use crate::fmi2::exports::*;
use crate::variables::{vr, Params};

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
