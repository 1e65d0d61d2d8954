//! The force-driven interface (`plunger.forceDriven`) through the safe instance API: the
//! FMU carrying the plunger's mass against the displacement-driven FMU with the mass in the
//! host, on the coupling test loop of docs/coupling.md; and its refusals.

use crate::fmi2::instance::Instance;
use crate::fmi2::logging::Logger;
use crate::fmi2::types::{fmi2False, fmi2True};
use crate::variables::vr;
use std::f64::consts::PI;
use std::ffi::CString;

const FORCE_DRIVEN: u32 = 1080;
const MASS: u32 = 1081;

fn instance() -> Instance {
    let logger = Logger::new(
        None,
        std::ptr::null_mut(),
        CString::new("test").unwrap(),
        false,
    );
    Instance::new(logger)
}

/// The coupling test loop of docs/coupling.md: a chain (tension-only spring of 2e5 N/m with
/// 400 N preload at s = 0, pulling the plunger in) and a load of 300 N at 150 Hz on a mass
/// `m` on the plunger, from the static equilibrium.
struct Loop;

/// Stroke of the static equilibrium (docs/coupling.md).
const S_EQUILIBRIUM: f64 = 1.734249e-3;

impl Loop {
    fn chain(s: f64) -> f64 {
        (400.0 - 2e5 * s).max(0.0)
    }
    fn chain_slope(s: f64) -> f64 {
        if 400.0 - 2e5 * s > 0.0 {
            -2e5
        } else {
            0.0
        }
    }
    fn load(t: f64) -> f64 {
        300.0 * (2.0 * PI * 150.0 * t).sin()
    }
    fn load_rate(t: f64) -> f64 {
        300.0 * 2.0 * PI * 150.0 * (2.0 * PI * 150.0 * t).cos()
    }
}

/// Peak force, mean stroke and stroke amplitude over a window.
#[derive(Debug)]
struct Window {
    peak: f64,
    mean: f64,
    amplitude: f64,
}

fn window(samples: &[(f64, f64)]) -> Window {
    let peak = samples.iter().map(|x| x.0).fold(f64::MIN, f64::max);
    let s_max = samples.iter().map(|x| x.1).fold(f64::MIN, f64::max);
    let s_min = samples.iter().map(|x| x.1).fold(f64::MAX, f64::min);
    let mean = samples.iter().map(|x| x.1).sum::<f64>() / samples.len() as f64;
    Window {
        peak,
        mean,
        amplitude: 0.5 * (s_max - s_min),
    }
}

fn start(fmu: &mut Instance, force_driven: bool, m: f64) {
    fmu.setup_experiment(None, 0.0, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.set_boolean(
        &[FORCE_DRIVEN],
        &[if force_driven { fmi2True } else { fmi2False }],
    )
    .unwrap();
    fmu.set_real(&[MASS, vr::PLUNGER_S], &[m, S_EQUILIBRIUM])
        .unwrap();
    fmu.exit_initialization_mode().unwrap();
}

/// The loop with the mass in the FMU, stepped at `h` for `t_end`, sampled (`plunger.FMax`,
/// stroke) over the last `window_t`. One FMU step per host step: the host hands over its
/// force, the chain's slope and the load's rate at the step's start.
fn force_driven_run(m: f64, h: f64, t_end: f64, window_t: f64) -> Window {
    let mut fmu = instance();
    start(&mut fmu, true, m);
    let n = (t_end / h).round() as usize;
    let mut samples = Vec::new();
    let mut s = S_EQUILIBRIUM;
    for k in 0..n {
        let t = k as f64 * h;
        fmu.set_real(
            &[vr::PLUNGER_FEXT, vr::PLUNGER_DFEXT_DS],
            &[Loop::chain(s) + Loop::load(t), Loop::chain_slope(s)],
        )
        .unwrap();
        fmu.set_real_input_derivatives(&[vr::PLUNGER_FEXT], &[1], &[Loop::load_rate(t)])
            .unwrap();
        fmu.do_step(t, h).unwrap();
        let mut out = [0.0; 2];
        fmu.get_real(&[vr::PLUNGER_FMAX, vr::PLUNGER_STROKE], &mut out)
            .unwrap();
        s = out[1];
        if (k + 1) as f64 * h > t_end - window_t + 0.5 * h {
            samples.push((out[0], out[1]));
        }
    }
    window(&samples)
}

/// The loop with the mass in the host, coupled explicitly at a step `h` fine enough to be the
/// reference: the FMU follows `s_k + v_k tau`, the host's stroke the same line, its velocity
/// the semi-implicit Euler update with the step-end forces.
fn prescribed_run(m: f64, h: f64, t_end: f64, window_t: f64) -> Window {
    let mut fmu = instance();
    start(&mut fmu, false, 0.01);
    let n = (t_end / h).round() as usize;
    let mut samples = Vec::new();
    let (mut s, mut v) = (S_EQUILIBRIUM, 0.0);
    for k in 0..n {
        let t = k as f64 * h;
        fmu.set_real(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v])
            .unwrap();
        fmu.do_step(t, h).unwrap();
        let mut f = [0.0];
        fmu.get_real(&[vr::PLUNGER_F], &mut f).unwrap();
        s += h * v;
        let t1 = t + h;
        v += h / m * (Loop::chain(s) + Loop::load(t1) - f[0]);
        if t1 > t_end - window_t + 0.5 * h {
            samples.push((f[0], s));
        }
    }
    window(&samples)
}

/// The mass in the FMU at a 1e-4 s step against the mass in the host at 1e-6 s: the same
/// physics (Eq. (1) with the chain and the load), integrated two ways, within the issue's
/// targets (peak force 1 %, mean stroke and amplitude 5 %) by a wide margin. The window is
/// the last three load cycles of 0.1 s (0.08-0.1 s; docs/coupling.md measures 0.18-0.25 s).
#[test]
fn force_driven_matches_mass_in_host() {
    for m in [0.05, 0.3] {
        let (t_end, w) = (0.1, 3.0 / 150.0);
        let reference = prescribed_run(m, 1e-6, t_end, w);
        let coupled = force_driven_run(m, 1e-4, t_end, w);
        let err = |a: f64, b: f64| (a - b) / b;
        let errors = [
            err(coupled.peak, reference.peak),
            err(coupled.mean, reference.mean),
            err(coupled.amplitude, reference.amplitude),
        ];
        // Measured: +0.01 / -0.28 / -0.05 % (0.05 kg), +0.09 / -0.23 / -1.0 % (0.3 kg).
        assert!(
            errors[0].abs() < 0.005 && errors[1].abs() < 0.01 && errors[2].abs() < 0.02,
            "m = {} kg: reference {:?}, force-driven {:?}",
            m,
            reference,
            coupled
        );
    }
}

/// Stable at a host step of 1e-3 s, ten times the period of the light plunger on its oil
/// column, for the lightest and the heaviest inertia of docs/coupling.md: no error, the
/// stroke bounded (measured: peak force +26 % and +21 % off the reference, the host's
/// 6.7 samples of the 150 Hz load per cycle being what is left of it).
#[test]
fn force_driven_is_stable_at_coarse_steps() {
    for m in [0.02, 1.0] {
        let coarse = force_driven_run(m, 1e-3, 0.1, 3.0 / 150.0);
        assert!(coarse.peak.is_finite() && coarse.peak < 5e3, "{:?}", coarse);
        assert!(
            coarse.mean.abs() < 5e-3 && coarse.amplitude < 5e-3,
            "{:?}",
            coarse
        );
    }
}

/// What a force-driven instance refuses, each with a message naming the problem.
#[test]
fn force_driven_refusals() {
    // The step Jacobian belongs to the prescribed motion.
    let mut fmu = instance();
    fmu.setup_experiment(None, 0.0, None).unwrap();
    fmu.enter_initialization_mode().unwrap();
    fmu.set_boolean(&[FORCE_DRIVEN, 1070], &[fmi2True, fmi2True])
        .unwrap();
    let e = fmu.exit_initialization_mode().unwrap_err();
    assert!(e.contains("plunger.dFExt_ds"), "{}", e);

    // The stroke is the FMU's state once it runs.
    let mut fmu = instance();
    start(&mut fmu, true, 0.05);
    let e = fmu.set_real(&[vr::PLUNGER_S], &[1e-3]).unwrap_err();
    assert!(
        e.contains("plunger.forceDriven") && e.contains("plunger.FExt"),
        "{}",
        e
    );
    let e = fmu.set_real(&[vr::PLUNGER_V], &[0.1]).unwrap_err();
    assert!(e.contains("plunger.v cannot be set"), "{}", e);

    // A force no tensioner can hold drives the plunger out of range: a failed step, an
    // fmi2Error with what happened, never a NaN.
    fmu.set_real(&[vr::PLUNGER_FEXT], &[-1e6]).unwrap();
    let mut t = 0.0;
    let e = loop {
        match fmu.do_step(t, 1e-3) {
            Ok(_) => t += 1e-3,
            Err(e) => break e,
        }
        assert!(t < 1.0, "a pull of 1 MN never left the range");
    };
    assert!(e.contains("plunger.FExt"), "{}", e);
    assert_eq!(fmu.state(), crate::fmi2::state::State::StepFailed);
}

/// An FMU state of a force-driven instance restores its motion exactly: the repeated step
/// gives bit-identical outputs.
#[test]
fn force_driven_state_round_trip() {
    use crate::fmi2::fmu_state::{deserialize, serialize, FmuState};
    let mut fmu = instance();
    start(&mut fmu, true, 0.05);
    let step = |fmu: &mut Instance, t: f64| {
        fmu.set_real(&[vr::PLUNGER_FEXT, vr::PLUNGER_DFEXT_DS], &[400.0, -2e5])
            .unwrap();
        fmu.do_step(t, 1e-4).unwrap();
        let mut out = [0.0; 4];
        fmu.get_real(
            &[
                vr::PLUNGER_STROKE,
                vr::PLUNGER_VELOCITY,
                vr::PLUNGER_FMAX,
                vr::PLUNGER_FMEAN,
            ],
            &mut out,
        )
        .unwrap();
        out
    };
    for k in 0..20 {
        step(&mut fmu, k as f64 * 1e-4);
    }
    let bytes = serialize(&FmuState::new(fmu.core.clone())).unwrap();
    let first = step(&mut fmu, 20e-4);
    fmu.core = deserialize(&bytes).unwrap().core;
    let again = step(&mut fmu, 20e-4);
    assert_eq!(first, again);
    // The plunger moved in under 400 N (more than the 51 N at rest), and FMax is the
    // largest force over the step, at least its mean.
    assert!(first[0] > S_EQUILIBRIUM, "{:?}", first);
    assert!(first[2] >= first[3], "{:?}", first);
}

/// Every output of the table reads a finite value in both interfaces after a step, and
/// `plunger.stroke`, `plunger.velocity` are the stroke and velocity the FMU computed with:
/// the held motion's end when prescribed, the state when force-driven.
#[test]
fn every_output_reads_in_both_interfaces() {
    let outputs: Vec<u32> = crate::variables::OUTPUTS.iter().map(|v| v.vr).collect();
    for force_driven in [false, true] {
        let mut fmu = instance();
        start(&mut fmu, force_driven, 0.05);
        if force_driven {
            fmu.set_real(&[vr::PLUNGER_FEXT], &[300.0]).unwrap();
        } else {
            fmu.set_real(&[vr::PLUNGER_V], &[0.02]).unwrap();
        }
        fmu.do_step(0.0, 1e-4).unwrap();
        let mut values = vec![0.0; outputs.len()];
        fmu.get_real(&outputs, &mut values).unwrap();
        assert!(values.iter().all(|x| x.is_finite()), "{:?}", values);
        let mut motion = [0.0; 4];
        fmu.get_real(
            &[
                vr::PLUNGER_S,
                vr::PLUNGER_V,
                vr::PLUNGER_STROKE,
                vr::PLUNGER_VELOCITY,
            ],
            &mut motion,
        )
        .unwrap();
        assert_eq!(motion[0], motion[2]);
        assert_eq!(motion[1], motion[3]);
        if force_driven {
            // 300 N against 53 N at rest: the plunger moved in.
            assert!(motion[2] > S_EQUILIBRIUM && motion[3] > 0.0, "{:?}", motion);
        } else {
            assert_eq!(motion[2], S_EQUILIBRIUM + 0.02 * 1e-4);
        }
    }
}
