//! `fmi2SetReal` / `fmi2GetReal` and the Boolean, Integer and String variants: value
//! references, types, NULL arrays, range checks, all-or-nothing sets, parameters only before
//! the run, outputs before initialization.

use super::harness::*;
use crate::fmi2::exports::*;
use crate::fmi2::inputs::Inputs;
use crate::fmi2::state::State;
use crate::fmi2::types::*;
use crate::variables::{vr, Params};
use std::f64::consts::PI;
use std::ptr;

#[test]
fn unknown_references_wrong_types_and_null_arrays() {
    let fmu = Fmu::new();
    assert_eq!(fmu.get1(9999).0, ERROR);
    assert!(
        fmu.last_text()
            .ends_with("fmi2GetReal: unknown value reference 9999"),
        "{}",
        fmu.last_text()
    );
    assert_eq!(fmu.set1(9999, 1.0), ERROR);
    assert!(fmu.last_text().contains("unknown value reference 9999"));

    let r = vr::PLUNGER_S;
    let mut v = 0.0;
    let mut b: fmi2Boolean = 0;
    let mut i: fmi2Integer = 0;
    // SAFETY: NULL arrays on purpose; non-NULL ones are valid for their length.
    unsafe {
        assert_eq!(fmi2GetReal(fmu.c, ptr::null(), 1, &mut v), ERROR);
        assert!(
            fmu.last_text().contains("vr is NULL"),
            "{}",
            fmu.last_text()
        );
        assert_eq!(fmi2GetReal(fmu.c, &r, 1, ptr::null_mut()), ERROR);
        assert!(fmu.last_text().contains("value is NULL"));
        assert_eq!(fmi2SetReal(fmu.c, &r, 1, ptr::null()), ERROR);
        assert_eq!(fmi2GetReal(fmu.c, ptr::null(), 0, ptr::null_mut()), OK);
        assert_eq!(fmi2SetReal(fmu.c, ptr::null(), 0, ptr::null()), OK);
        assert_eq!(fmi2GetInteger(fmu.c, ptr::null(), 0, ptr::null_mut()), OK);
        assert_eq!(fmi2SetString(fmu.c, ptr::null(), 0, ptr::null()), OK);
        assert_eq!(fmi2GetInteger(fmu.c, &r, 1, &mut i), ERROR);
        assert!(
            fmu.last_text().contains("plunger.s") && fmu.last_text().contains("Integer"),
            "{}",
            fmu.last_text()
        );
        let mut s: fmi2String = ptr::null();
        assert_eq!(fmi2GetString(fmu.c, &r, 1, &mut s), ERROR);
        let unknown = 4242;
        assert_eq!(fmi2SetInteger(fmu.c, &unknown, 1, &i), ERROR);
        assert!(fmu.last_text().contains("unknown value reference 4242"));

        // Booleans are Booleans.
        assert_eq!(fmi2GetBoolean(fmu.c, &REVERSE_FLOW, 1, &mut b), OK);
        assert_eq!(b, fmi2True);
        assert_eq!(fmi2GetBoolean(fmu.c, &r, 1, &mut b), ERROR);
        assert!(fmu.last_text().contains("plunger.s"));
        assert_eq!(fmu.get1(REVERSE_FLOW).0, ERROR);
        assert!(
            fmu.last_text().contains("checkValve.reverseFlow")
                && fmu.last_text().contains("Boolean"),
            "{}",
            fmu.last_text()
        );
        assert_eq!(fmu.set1(RELIEF_ENABLED, 1.0), ERROR);
        assert!(fmu.last_text().contains("relief.enabled"));
        let on = fmi2True;
        assert_eq!(fmi2SetBoolean(fmu.c, &RELIEF_ENABLED, 1, &on), OK);
        assert_eq!(fmi2GetBoolean(fmu.c, &RELIEF_ENABLED, 1, &mut b), OK);
        assert_eq!(b, fmi2True);
        assert_eq!(fmi2SetBoolean(fmu.c, &LEAKAGE_H, 1, &on), ERROR);
        assert!(fmu.last_text().contains("leakage.h"));
    }
    assert_eq!(fmu.set1(vr::PLUNGER_F, 1.0), ERROR);
    assert!(fmu.last_text().contains("plunger.F is an output"));
}

#[test]
fn values_are_range_checked_and_sets_are_all_or_nothing() {
    let fmu = Fmu::new();
    assert_eq!(fmu.set1(vr::PLUNGER_V, f64::NAN), ERROR);
    let t = fmu.last_text();
    assert!(
        t.contains("plunger.v") && t.contains("not a finite number"),
        "{}",
        t
    );
    assert_eq!(fmu.set1(vr::SUPPLY_P, f64::INFINITY), ERROR);
    assert!(fmu.last_text().contains("supply.p"));
    assert_eq!(fmu.set1(vr::OIL_T, 10.0), ERROR);
    assert!(fmu.last_text().contains("oil.T") && fmu.last_text().contains("outside"));
    assert_eq!(fmu.set1(LEAKAGE_H, 1.0), ERROR);
    assert!(fmu.last_text().contains("leakage.h") && fmu.last_text().contains("outside"));
    assert_eq!(fmu.set1(LEAKAGE_H, -1e-6), ERROR);

    // 6 mm into a 392.7 mm3 chamber of 78.5 mm2: no volume left.
    assert_eq!(fmu.set1(vr::PLUNGER_S, 6e-3), ERROR);
    assert!(
        fmu.last_text().contains("plunger.s") && fmu.last_text().contains("chamber volume"),
        "{}",
        fmu.last_text()
    );
    assert_eq!(fmu.set1(vr::PLUNGER_S, 4e-3), OK);

    // The first value is fine, the second is not: neither is stored.
    assert_eq!(
        fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[1e-3, f64::NAN]),
        ERROR
    );
    assert_eq!(fmu.get(vr::PLUNGER_S), 4e-3);
    assert_eq!(fmu.get(vr::PLUNGER_V), 0.0);
}

#[test]
fn parameters_only_before_the_run_and_checked_at_initialization() {
    let fmu = Fmu::new();
    assert_eq!(fmu.set1(LEAKAGE_H, 30e-6), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.set1(LEAKAGE_H, 25e-6), OK);
    // Consistent one by one, not together: the seat is wider than the ball.
    assert_eq!(fmu.set1(SEAT_D, 5e-3), OK);
    assert_eq!(fmu.exit(), ERROR);
    assert!(
        fmu.last_text().contains("checkValve.dSeat"),
        "{}",
        fmu.last_text()
    );
    assert_eq!(fmu.state(), State::InitializationMode);
    assert_eq!(fmu.set1(SEAT_D, 2.5e-3), OK);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.get(LEAKAGE_H), 25e-6);
    assert_eq!(fmu.set1(LEAKAGE_H, 35e-6), ERROR);
    assert!(
        fmu.last_text()
            .contains("parameter leakage.h can only be set before fmi2ExitInitializationMode"),
        "{}",
        fmu.last_text()
    );
    let on = fmi2False;
    // SAFETY: arrays of length 1.
    assert_eq!(
        unsafe { fmi2SetBoolean(fmu.c, &REVERSE_FLOW, 1, &on) },
        ERROR
    );
    assert_eq!(fmu.get(LEAKAGE_H), 25e-6);
    // Inputs remain settable.
    assert_eq!(fmu.set1(vr::SUPPLY_P, 0.3e6), OK);
    assert_eq!(fmu.step(0.0, H), OK);
}

#[test]
fn outputs_before_initialization_are_the_start_state() {
    let fmu = Fmu::new();
    let p = Params::default();
    let area = PI * p.plunger_r * p.plunger_r;
    let f = fmu.get(vr::PLUNGER_F);
    let supply = Inputs::start().operating().supply_p;
    let expected = p.spring_f0 + (supply - p.ambient_p) * area;
    assert!(
        (f - expected).abs() < 1e-9 * expected,
        "{} vs {}",
        f,
        expected
    );
    assert_eq!(fmu.get(vr::CHAMBER_P), supply);
    assert_eq!(fmu.get(vr::CHECK_VALVE_X), 0.0);
    assert_eq!(fmu.get(vr::CHAMBER_V), p.chamber_v0);
    // A set makes them stale; the next get sees the new input.
    assert_eq!(fmu.set1(vr::SUPPLY_P, 0.6e6), OK);
    assert_eq!(fmu.get(vr::CHAMBER_P), 0.6e6);
    assert_eq!(fmu.set1(vr::PLUNGER_S, 1e-4), OK);
    assert!((fmu.get(vr::CHAMBER_V) - (p.chamber_v0 - area * 1e-4)).abs() < 1e-20);
    assert_eq!(fmu.get(vr::PLUNGER_S), 1e-4);
    assert_eq!(fmu.get(vr::SUPPLY_P), 0.6e6);
    assert_eq!(fmu.get(LEAKAGE_H), 35e-6);
    // Inconsistent parameters: the start state cannot be computed, and the error says why.
    assert_eq!(fmu.set1(SEAT_D, 5e-3), OK);
    assert_eq!(fmu.get1(vr::PLUNGER_F).0, ERROR);
    assert!(fmu.last_text().contains("checkValve.dSeat"));
}
