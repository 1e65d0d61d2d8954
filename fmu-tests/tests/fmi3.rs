//! The FMI 3.0 FMU driven through rust-fmi's FMI 3 importer, against the FMI 2.0 FMU through
//! the same crate and against the library's own rig.
//!
//! Needs `target/fmu/HydraulicTensioner-fmi3.fmu` and `target/fmu/HydraulicTensioner.fmu`:
//! `cargo run -p fmu-pack` first.

use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet, ModelExchange};
use fmi::traits::{FmiImport, FmiInstance, FmiModelExchange};
use fmi::EventFlags;
use fmu_tests::*;
use hydraulic_tensioner::variables::{self, vr};

const A: f64 = 0.2e-3;
const FREQ: f64 = 100.0;
/// 1e-5 s communication step at 100 Hz.
const STEPS: usize = 1000;

/// An FMI 3.0 Co-Simulation instance in step mode at t = 0.
fn initialized_cs(import: &fmi::fmi3::import::Fmi3Import, name: &str) -> InstanceCS {
    let mut inst = import
        .instantiate_cs(name, false, true, false, false, &[])
        .expect("fmi3InstantiateCoSimulation");
    Common::enter_initialization_mode(&mut inst, None, 0.0, None)
        .expect("fmi3EnterInitializationMode");
    Common::exit_initialization_mode(&mut inst).expect("fmi3ExitInitializationMode");
    inst
}

/// `cycles` periods of the sine at STEPS steps per period: plunger.F and its time derivative
/// (fmi3GetOutputDerivatives) after every step.
fn run_sine3(inst: &mut InstanceCS, cycles: usize) -> (Vec<f64>, Vec<f64>) {
    let h = 1.0 / FREQ / STEPS as f64;
    let (mut force, mut rate) = (Vec::new(), Vec::new());
    for k in 0..cycles * STEPS {
        let t = k as f64 * h;
        let (s, v) = sine(A, FREQ, t);
        inst.set_float64(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v])
            .expect("fmi3SetFloat64");
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        CoSimulation::do_step(
            inst,
            t,
            (k + 1) as f64 * h - t,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
        .unwrap_or_else(|e| panic!("fmi3DoStep at t = {}: {:?}", t, e));
        assert!(!event && !terminate && !early, "t = {}", t);
        assert_eq!(last, (k + 1) as f64 * h, "lastSuccessfulTime");
        let mut f = [0.0];
        inst.get_float64(&[vr::PLUNGER_F], &mut f).unwrap();
        let mut df = [0.0];
        inst.get_output_derivatives(&[vr::PLUNGER_F], &[1], &mut df)
            .expect("fmi3GetOutputDerivatives");
        force.push(f[0]);
        rate.push(df[0]);
    }
    (force, rate)
}

fn last_cycle_peak(force: &[f64]) -> f64 {
    force[force.len() - STEPS..]
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn the_fmi3_model_description_names_the_same_model() {
    let import = import3();
    let md = import.model_description();
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(md.instantiation_token, variables::GUID);
    for interface in [
        md.co_simulation.as_ref().map(|c| &c.model_identifier),
        md.model_exchange.as_ref().map(|m| &m.model_identifier),
    ] {
        assert_eq!(
            interface.map(String::as_str),
            Some(variables::MODEL_IDENTIFIER)
        );
    }
    assert_eq!(md.model_structure.event_indicators().count(), 2);
    assert_eq!(md.model_structure.continuous_state_derivatives().count(), 4);
}

/// The baseline over the rig's cycles, in Co-Simulation: FMI 3.0 bit for bit the FMI 2.0 FMU
/// (one library behind both APIs, the same calls), the peak within 3e-4 of the rig (measured
/// +3.4e-5, as FMPy and fmusim), and fmi3GetOutputDerivatives the force's rate: extrapolating
/// with it predicts the next step's force 51 times better (rms, last cycle) than holding it.
#[test]
fn co_simulation_matches_fmi2_and_the_rig() {
    let rig = rig_baseline(A, FREQ);
    let fmu3 = import3();
    let mut inst = initialized_cs(&fmu3, "cs3");
    let (force, rate) = run_sine3(&mut inst, rig.cycles);
    assert!(Common::terminate(&mut inst).is_ok());

    let fmu2 = import();
    let mut inst2 = initialized(&fmu2, "cs2", &[]);
    let peak2 = run_sine(&mut inst2, 0.0, A, FREQ, STEPS, rig.cycles);
    let peak3 = last_cycle_peak(&force);
    assert_eq!(
        peak3.to_bits(),
        peak2.to_bits(),
        "FMI 3 {} N, FMI 2 {} N",
        peak3,
        peak2
    );

    let rel = (peak3 - rig.metrics.peak_force) / rig.metrics.peak_force;
    eprintln!(
        "FMI 3 CS peak force over cycle {}: {:.6} N, rig {:.6} N, relative {:+.2e}",
        rig.cycles, peak3, rig.metrics.peak_force, rel
    );
    assert!(
        rel.abs() < 3e-4,
        "FMI 3 {} N vs rig {} N",
        peak3,
        rig.metrics.peak_force
    );

    let h = 1.0 / FREQ / STEPS as f64;
    let n = force.len();
    let (mut hold, mut extrapolated) = (0.0, 0.0);
    for k in n - STEPS..n - 1 {
        hold += (force[k + 1] - force[k]).powi(2);
        extrapolated += (force[k + 1] - force[k] - h * rate[k]).powi(2);
    }
    let gain = (hold / extrapolated).sqrt();
    eprintln!(
        "extrapolating with dF/dt: rms error {:.1} times smaller than holding F",
        gain
    );
    assert!(gain > 25.0, "gain {}", gain);
}

/// A Model Exchange host: explicit Euler at `h`, an event when an indicator changes sign or
/// the FMU asks in fmi3CompletedIntegratorStep, the event iteration until no update is
/// needed, the states re-read after each. Generic over rust-fmi's FMI 2 and FMI 3 instances;
/// `set_inputs` and `force` are the version's own calls. Returns plunger.F after every step.
fn euler<M: FmiModelExchange>(
    inst: &mut M,
    h: f64,
    n: usize,
    mut set_inputs: impl FnMut(&mut M, f64, f64),
    mut force: impl FnMut(&mut M) -> f64,
) -> Vec<f64> {
    let (nx, nz) = (4, 2);
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    let (s, v) = sine(A, FREQ, 0.0);
    set_inputs(inst, s, v);
    inst.exit_initialization_mode().unwrap();
    let iterate = |inst: &mut M| loop {
        let mut flags = EventFlags::default();
        inst.update_discrete_states(&mut flags).unwrap();
        assert!(!flags.terminate_simulation);
        if !flags.discrete_states_need_update {
            break;
        }
    };
    iterate(inst);
    inst.enter_continuous_time_mode().unwrap();
    let (mut x, mut dx, mut z, mut z_before) =
        (vec![0.0; nx], vec![0.0; nx], vec![0.0; nz], vec![0.0; nz]);
    inst.get_continuous_states(&mut x).unwrap();
    inst.get_event_indicators(&mut z_before).unwrap();
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        inst.get_continuous_state_derivatives(&mut dx).unwrap();
        let t = (k + 1) as f64 * h;
        for (xi, dxi) in x.iter_mut().zip(&dx) {
            *xi += h * dxi;
        }
        inst.set_time(t).unwrap();
        let (s, v) = sine(A, FREQ, t);
        set_inputs(inst, s, v);
        inst.set_continuous_states(&x).unwrap();
        inst.get_event_indicators(&mut z).unwrap();
        let (mut step_event, mut terminate) = (false, false);
        inst.completed_integrator_step(true, &mut step_event, &mut terminate)
            .unwrap();
        assert!(!terminate);
        let crossed = z
            .iter()
            .zip(&z_before)
            .any(|(a, b)| (*a > 0.0) != (*b > 0.0));
        if crossed || step_event {
            inst.enter_event_mode().unwrap();
            iterate(inst);
            inst.enter_continuous_time_mode().unwrap();
            inst.get_continuous_states(&mut x).unwrap();
            inst.get_event_indicators(&mut z).unwrap();
        }
        z_before.copy_from_slice(&z);
        out.push(force(inst));
    }
    out
}

/// The same host loop on both FMUs' Model Exchange interfaces: FMI 3.0 bit for bit FMI 2.0,
/// and the peak force within Euler's 2e-3 of the rig (FMPy's and fmusim's Euler at 2e-6 s:
/// +3.1e-4).
#[test]
fn model_exchange_matches_fmi2_and_the_rig() {
    let rig = rig_baseline(A, FREQ);
    let h = 2e-6;
    let n = (rig.cycles as f64 / FREQ / h).round() as usize;
    let per_cycle = (1.0 / FREQ / h).round() as usize;

    let fmu3 = import3();
    let mut inst = fmu3
        .instantiate_me("me3", false, true)
        .expect("fmi3InstantiateModelExchange");
    assert_eq!(
        ModelExchange::get_number_of_continuous_states(&mut inst).unwrap(),
        4
    );
    assert_eq!(
        ModelExchange::get_number_of_event_indicators(&mut inst).unwrap(),
        2
    );
    let f3 = euler(
        &mut inst,
        h,
        n,
        |i, s, v| {
            i.set_float64(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v])
                .unwrap();
        },
        |i| {
            let mut f = [0.0];
            i.get_float64(&[vr::PLUNGER_F], &mut f).unwrap();
            f[0]
        },
    );
    assert!(FmiInstance::terminate(&mut inst).is_ok());

    let fmu2 = import();
    let mut inst2 = fmu2
        .instantiate_me("me2", false, true)
        .expect("fmi2Instantiate");
    let f2 = euler(
        &mut inst2,
        h,
        n,
        |i, s, v| {
            fmi::fmi2::instance::Common::set_real(i, &[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v])
                .unwrap();
        },
        |i| {
            let mut f = [0.0];
            fmi::fmi2::instance::Common::get_real(i, &[vr::PLUNGER_F], &mut f).unwrap();
            f[0]
        },
    );
    let differ = f3
        .iter()
        .zip(&f2)
        .position(|(a, b)| a.to_bits() != b.to_bits());
    assert_eq!(
        differ, None,
        "FMI 3 and FMI 2 differ from step {:?}",
        differ
    );

    let peak = f3[n - per_cycle..]
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let rel = (peak - rig.metrics.peak_force) / rig.metrics.peak_force;
    eprintln!(
        "FMI 3 ME Euler at {} s, peak force over cycle {}: {:.6} N, rig {:.6} N, relative {:+.2e}",
        h, rig.cycles, peak, rig.metrics.peak_force, rel
    );
    assert!(
        rel.abs() < 2e-3,
        "FMI 3 ME {} N vs rig {} N",
        peak,
        rig.metrics.peak_force
    );
    // The ball lifted: the force is not the spring's alone.
    assert!(peak > 1000.0, "peak {}", peak);
}
