//! The packed FMU driven through rust-fmi: what a Rust co-simulation host sees.
//!
//! Needs `target/fmu/HydraulicTensioner.fmu`: `cargo run -p fmu-pack` first.

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::{FmiImport, FmiStatus};
use fmu_tests::*;
use hydraulic_tensioner::model_description::model_description_xml;
use hydraulic_tensioner::variables::{self, vr};

const A: f64 = 0.2e-3;
const FREQ: f64 = 100.0;
/// 1e-5 s communication step at 100 Hz.
const STEPS: usize = 1000;

fn is_error<T: std::fmt::Debug>(r: Result<T, Fmi2Error>) -> bool {
    matches!(r, Err(Fmi2Error::Error))
}

fn outputs(inst: &mut InstanceCS) -> Vec<f64> {
    let vrs = output_vrs();
    let mut values = vec![0.0; vrs.len()];
    inst.get_real(&vrs, &mut values).expect("fmi2GetReal");
    values
}

/// Steps the sinusoid from `t0` for `n` steps and returns every output after every step.
fn trace(inst: &mut InstanceCS, t0: f64, n: usize) -> Vec<Vec<f64>> {
    let h = 1.0 / FREQ / STEPS as f64;
    let k0 = (t0 / h).round() as usize;
    (k0..k0 + n)
        .map(|k| {
            let t = k as f64 * h;
            let (s, v) = sine(A, FREQ, t);
            inst.set_real(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v])
                .unwrap();
            inst.do_step(t, (k + 1) as f64 * h - t, true).unwrap();
            outputs(inst)
        })
        .collect()
}

/// Asserts two traces are bit for bit equal; on failure names the first differing output.
fn assert_identical(a: &[Vec<f64>], b: &[Vec<f64>], what: &str) {
    assert_eq!(a.len(), b.len(), "{}: trace lengths", what);
    for (k, (ra, rb)) in a.iter().zip(b).enumerate() {
        for (i, (x, y)) in ra.iter().zip(rb).enumerate() {
            assert!(
                x.to_bits() == y.to_bits(),
                "{}: step {} output {} differs: {:e} vs {:e}",
                what,
                k,
                variables::OUTPUTS[i].name,
                x,
                y
            );
        }
    }
}

#[test]
fn the_packed_model_description_is_the_generated_one() {
    let packed = packed_file("modelDescription.xml").expect("modelDescription.xml in the FMU");
    assert!(
        packed == model_description_xml().as_bytes(),
        "the FMU is stale: repack it with `cargo run -p fmu-pack`"
    );

    // rust-fmi's reading of it agrees with the table.
    let import = import();
    let md = import.model_description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.guid, variables::GUID);
    let cs = md.co_simulation.as_ref().expect("CoSimulation element");
    assert_eq!(cs.model_identifier, variables::MODEL_IDENTIFIER);
    assert_eq!(md.num_variables(), variables::all().count());
    for v in variables::all() {
        let sv = md.model_variable_by_name(v.name).unwrap();
        assert_eq!(sv.value_reference, v.vr, "{}", v.name);
    }
    assert_eq!(
        md.model_structure.outputs.unknowns.len(),
        variables::OUTPUTS.len()
    );
}

#[test]
fn two_instances_with_different_gaps_run_side_by_side() {
    let import = import();
    let mut wide = initialized(&import, "wide", &[("leakage.h", 35e-6)]);
    let mut narrow = initialized(&import, "narrow", &[("leakage.h", 25e-6)]);
    // Interleaved step by step: any state shared between instances would show.
    let h = 1.0 / FREQ / STEPS as f64;
    let mut peaks = [f64::NEG_INFINITY; 2];
    let n = 3 * STEPS;
    for k in 0..n {
        let t = k as f64 * h;
        let (s, v) = sine(A, FREQ, t);
        for (i, inst) in [&mut wide, &mut narrow].into_iter().enumerate() {
            inst.set_real(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v])
                .unwrap();
            inst.do_step(t, (k + 1) as f64 * h - t, true).unwrap();
            if k >= n - STEPS {
                let mut f = [0.0];
                inst.get_real(&[vr::PLUNGER_F], &mut f).unwrap();
                peaks[i] = peaks[i].max(f[0]);
            }
        }
    }
    // A narrower gap leaks less, so the chamber holds more pressure.
    assert!(
        peaks[1] > 1.1 * peaks[0],
        "peak force: h = 35 um {} N, h = 25 um {} N",
        peaks[0],
        peaks[1]
    );
    // The same instance run alone gives bit for bit the same.
    let mut alone = initialized(&import, "alone", &[("leakage.h", 35e-6)]);
    let peak_alone = run_sine(&mut alone, 0.0, A, FREQ, STEPS, 3);
    assert_eq!(peak_alone.to_bits(), peaks[0].to_bits());
}

#[test]
fn fmu_state_get_set_and_serialize_repeat_bit_for_bit() {
    let import = import();
    let mut inst = initialized(&import, "state", &[]);
    let t_save = 2.0 / FREQ + 0.3e-3;
    let n0 = (t_save * FREQ * STEPS as f64).round() as usize;
    trace(&mut inst, 0.0, n0);
    let saved = inst.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = inst
        .serialize_fmu_state(&saved)
        .expect("fmi2SerializeFMUstate");
    let first = trace(&mut inst, t_save, STEPS);

    // Roll back in the same instance.
    assert!(inst.set_fmu_state(&saved).ok().is_ok());
    let again = trace(&mut inst, t_save, STEPS);
    assert_identical(&first, &again, "after fmi2SetFMUstate");

    // Restore into another instance from the bytes.
    let mut other = initialized(&import, "state-other", &[("leakage.h", 20e-6)]);
    let restored = other
        .deserialize_fmu_state(&bytes)
        .expect("fmi2DeSerializeFMUstate");
    assert!(other.set_fmu_state(&restored).ok().is_ok());
    let copy = trace(&mut other, t_save, STEPS);
    let mut h = [0.0];
    other.get_real(&[vr_of("leakage.h")], &mut h).unwrap();
    assert_eq!(h[0], 35e-6, "the restored state carries the parameters");
    assert_identical(&first, &copy, "after fmi2DeSerializeFMUstate");

    // Serializing the deserialized state gives the same bytes back.
    assert_eq!(other.serialize_fmu_state(&restored).unwrap(), bytes);
}

#[test]
fn reset_then_rerun_repeats_the_first_run() {
    let import = import();
    let mut inst = initialized(&import, "reset", &[("leakage.h", 30e-6)]);
    let first = trace(&mut inst, 0.0, 2 * STEPS);
    assert!(Common::terminate(&mut inst).is_ok());
    assert!(Common::reset(&mut inst).is_ok());
    // After reset every variable is back at its start value: leakage.h too.
    let mut h = [0.0];
    inst.get_real(&[vr_of("leakage.h")], &mut h).unwrap();
    assert_eq!(h[0], 35e-6);
    inst.set_real(&[vr_of("leakage.h")], &[30e-6]).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    let second = trace(&mut inst, 0.0, 2 * STEPS);
    assert_identical(&first, &second, "after fmi2Reset");
}

/// A fresh instance for one error case: after fmi2Error the standard lets the host only
/// roll back, reset or free, so the cases must not share an instance.
fn fresh(import: &fmi::fmi2::import::Fmi2Import, name: &str) -> InstanceCS {
    import.instantiate_cs(name, false, true).unwrap()
}

#[test]
fn illegal_call_sequences_are_refused_with_a_message() {
    let import = import();

    let inst = fresh(&import, "seq-step-before-init");
    assert!(is_error(inst.do_step(0.0, 1e-5, true)));
    assert!(logged_error("seq-step-before-init", "fmi2DoStep"));

    let mut inst = fresh(&import, "seq-exit-before-enter");
    assert!(is_error(Common::exit_initialization_mode(&mut inst)));
    assert!(logged_error(
        "seq-exit-before-enter",
        "fmi2ExitInitializationMode"
    ));

    let mut inst = fresh(&import, "seq-enter-twice");
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    assert!(is_error(Common::enter_initialization_mode(&mut inst)));
    assert!(logged_error(
        "seq-enter-twice",
        "fmi2EnterInitializationMode"
    ));

    let mut inst = initialized(&import, "seq-setup-after-init", &[]);
    assert!(is_error(Common::setup_experiment(
        &mut inst, None, 0.0, None
    )));

    let mut inst = initialized(&import, "seq-after-terminate", &[]);
    Common::terminate(&mut inst).unwrap();
    assert!(is_error(inst.do_step(0.0, 1e-5, true)));
    assert!(logged_error("seq-after-terminate", "fmi2DoStep"));
    let mut inst = initialized(&import, "seq-input-after-terminate", &[]);
    Common::terminate(&mut inst).unwrap();
    assert!(is_error(inst.set_real(&[vr::PLUNGER_S], &[0.0])));

    let mut inst = initialized(&import, "seq-parameter-after-init", &[]);
    assert!(is_error(inst.set_real(&[vr_of("leakage.h")], &[30e-6])));
    assert!(logged_error("seq-parameter-after-init", "leakage.h"));
}

#[test]
fn bad_arguments_are_refused_with_a_message() {
    let import = import();

    let mut inst = fresh(&import, "arg-unknown-vr");
    assert!(is_error(inst.set_real(&[9999], &[1.0])));
    assert!(logged_error("arg-unknown-vr", "9999"));
    let mut inst = fresh(&import, "arg-unknown-vr-get");
    let mut x = [0.0];
    assert!(is_error(inst.get_real(&[9999], &mut x)));

    let mut inst = fresh(&import, "arg-out-of-range");
    assert!(is_error(inst.set_real(&[vr_of("leakage.h")], &[-1e-6])));
    assert!(logged_error("arg-out-of-range", "leakage.h"));

    let mut inst = fresh(&import, "arg-nan-input");
    assert!(is_error(inst.set_real(&[vr::PLUNGER_S], &[f64::NAN])));
    assert!(logged_error("arg-nan-input", "plunger.s"));

    let mut inst = fresh(&import, "arg-set-output");
    assert!(is_error(inst.set_real(&[vr::PLUNGER_F], &[1.0])));
    assert!(logged_error("arg-set-output", "plunger.F"));

    let inst = initialized(&import, "arg-negative-step", &[]);
    assert!(is_error(inst.do_step(0.0, -1e-5, true)));
    let inst = initialized(&import, "arg-zero-step", &[]);
    assert!(is_error(inst.do_step(0.0, 0.0, true)));
    let inst = initialized(&import, "arg-wrong-time", &[]);
    assert!(is_error(inst.do_step(1.0, 1e-5, true)));
    assert!(logged_error("arg-wrong-time", "fmi2DoStep"));

    let mut inst = initialized(&import, "arg-garbage-state", &[]);
    assert!(inst.deserialize_fmu_state(b"not an FMU state").is_err());
    assert!(logged_error("arg-garbage-state", "fmi2DeSerializeFMUstate"));

    // The instance that refused a bad value is not spoiled for good: reset makes it usable.
    let mut inst = fresh(&import, "arg-then-reset");
    assert!(is_error(inst.set_real(&[vr_of("leakage.h")], &[0.0])));
    assert!(Common::reset(&mut inst).is_ok());
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    assert!(inst.do_step(0.0, 1e-5, true).is_ok());
}

#[test]
fn peak_force_of_the_baseline_sinusoid_matches_the_rig() {
    let rig = rig_baseline(A, FREQ);

    let import = import();
    let mut inst = initialized(&import, "rig", &[]);
    let fmu = run_sine(&mut inst, 0.0, A, FREQ, STEPS, rig.cycles);
    let rel = (fmu - rig.metrics.peak_force).abs() / rig.metrics.peak_force;
    eprintln!(
        "peak force over cycle {}: FMU {:.6} N, rig {:.6} N, relative difference {:.2e}",
        rig.cycles, fmu, rig.metrics.peak_force, rel
    );
    assert!(
        rel < 5e-3,
        "FMU {} N vs rig {} N",
        fmu,
        rig.metrics.peak_force
    );
}
