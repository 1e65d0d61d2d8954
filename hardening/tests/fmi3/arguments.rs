//! NULL arrays and out pointers; NaN, infinite and absurd values.

use super::{vr_of, NX, NZ};
use hydraulic_tensioner::fmi2::state::State;
use hydraulic_tensioner::fmi3::exports::*;
use hydraulic_tensioner::fmi3::types::*;
use hydraulic_tensioner::variables::vr;
use std::ptr;
use tensioner_hardening::host;
use tensioner_hardening::host3::{Fmu3, ERROR, OK};

// ---------------------------------------------------------------------------------------
// NULL arrays and out pointers with a non-zero length.

/// `call` on `fmu` must be an error whose message names `argument` and change nothing.
fn refused_naming(fmu: &Fmu3, what: &str, argument: &str, status: fmi3Status) {
    assert_eq!(status, ERROR, "{}", what);
    let last = fmu.last_text();
    assert!(
        last.contains(&format!("{} is NULL", argument)),
        "{}: {:?}",
        what,
        last
    );
}

#[test]
fn null_arrays_and_out_pointers_are_errors_naming_the_argument() {
    let null_f = ptr::null_mut::<f64>();
    let null_b = ptr::null_mut::<bool>();
    let (mut f, mut b, mut n) = (0.0, false, 0usize);
    let cs = Fmu3::cs("nulls");
    // SAFETY: a live instance; every non-NULL pointer is valid for its length.
    unsafe {
        let c = cs.c;
        refused_naming(
            &cs,
            "logging",
            "categories",
            fmi3SetDebugLogging(c, true, 2, ptr::null()),
        );
        let r = vr::PLUNGER_S;
        refused_naming(
            &cs,
            "get refs",
            "valueReferences",
            fmi3GetFloat64(c, ptr::null(), 1, &mut f, 1),
        );
        refused_naming(
            &cs,
            "get values",
            "values",
            fmi3GetFloat64(c, &r, 1, null_f, 1),
        );
        refused_naming(
            &cs,
            "set refs",
            "valueReferences",
            fmi3SetFloat64(c, ptr::null(), 1, &f, 1),
        );
        refused_naming(
            &cs,
            "set values",
            "values",
            fmi3SetFloat64(c, &r, 1, ptr::null(), 1),
        );
        let flag = vr_of("plunger.forceDriven");
        refused_naming(
            &cs,
            "get bool",
            "values",
            fmi3GetBoolean(c, &flag, 1, null_b, 1),
        );
        refused_naming(
            &cs,
            "set bool",
            "values",
            fmi3SetBoolean(c, &flag, 1, ptr::null(), 1),
        );
        refused_naming(
            &cs,
            "int refs",
            "valueReferences",
            fmi3GetInt32(c, ptr::null(), 1, &mut 0, 1),
        );
        refused_naming(
            &cs,
            "get state",
            "FMUState",
            fmi3GetFMUState(c, ptr::null_mut()),
        );
        refused_naming(
            &cs,
            "free state",
            "FMUState",
            fmi3FreeFMUState(c, ptr::null_mut()),
        );
        let saved = cs.get_state();
        let s = saved.handle();
        refused_naming(
            &cs,
            "size",
            "size",
            fmi3SerializedFMUStateSize(c, s, ptr::null_mut()),
        );
        refused_naming(
            &cs,
            "serialize",
            "serializedState",
            fmi3SerializeFMUState(c, s, ptr::null_mut(), 100),
        );
        let mut out: fmi3FMUState = ptr::null_mut();
        refused_naming(
            &cs,
            "deserialize",
            "serializedState",
            fmi3DeserializeFMUState(c, ptr::null(), 100, &mut out),
        );
        let bytes = cs.serialize(&saved);
        refused_naming(
            &cs,
            "deserialize out",
            "FMUState",
            fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), ptr::null_mut()),
        );
        cs.init();
        for step in 0..2 {
            assert_eq!(cs.step(step as f64 * 1e-5, 1e-5), OK);
        }
        let t = cs.get(vr::TIME);
        let one = 1;
        let (refs, orders) = (&vr::PLUNGER_F as *const u32, &one as *const i32);
        refused_naming(
            &cs,
            "od refs",
            "valueReferences",
            fmi3GetOutputDerivatives(c, ptr::null(), 1, orders, &mut f, 1),
        );
        refused_naming(
            &cs,
            "od orders",
            "orders",
            fmi3GetOutputDerivatives(c, refs, 1, ptr::null(), &mut f, 1),
        );
        refused_naming(
            &cs,
            "od values",
            "values",
            fmi3GetOutputDerivatives(c, refs, 1, orders, null_f, 1),
        );
        let (mut e, mut term, mut early) = (false, false, false);
        let names = [
            "eventHandlingNeeded",
            "terminateSimulation",
            "earlyReturn",
            "lastSuccessfulTime",
        ];
        for (k, name) in names.iter().enumerate() {
            let p = |i: usize, v: *mut bool| if i == k { null_b } else { v };
            let last = if k == 3 { null_f } else { &mut f as *mut f64 };
            let status = fmi3DoStep(
                c,
                t,
                1e-5,
                false,
                p(0, &mut e),
                p(1, &mut term),
                p(2, &mut early),
                last,
            );
            refused_naming(&cs, "do step", name, status);
            assert_eq!(cs.get(vr::TIME), t, "a refused step does not advance");
            assert_eq!(cs.state(), State::StepComplete);
        }
        assert_eq!(cs.step(t, 1e-5), OK, "{}", cs.last_text());
    }
    let me = Fmu3::me("nulls");
    // SAFETY: as above.
    unsafe {
        let c = me.c;
        refused_naming(
            &me,
            "nx",
            "nContinuousStates",
            fmi3GetNumberOfContinuousStates(c, ptr::null_mut()),
        );
        refused_naming(
            &me,
            "nz",
            "nEventIndicators",
            fmi3GetNumberOfEventIndicators(c, ptr::null_mut()),
        );
        me.init();
        let mut x = [0.0; NX];
        refused_naming(
            &me,
            "states",
            "continuousStates",
            fmi3GetContinuousStates(c, null_f, NX),
        );
        refused_naming(
            &me,
            "derivatives",
            "derivatives",
            fmi3GetContinuousStateDerivatives(c, null_f, NX),
        );
        refused_naming(
            &me,
            "indicators",
            "eventIndicators",
            fmi3GetEventIndicators(c, null_f, NZ),
        );
        refused_naming(
            &me,
            "nominals",
            "nominals",
            fmi3GetNominalsOfContinuousStates(c, null_f, NX),
        );
        let names = [
            "discreteStatesNeedUpdate",
            "terminateSimulation",
            "nominalsOfContinuousStatesChanged",
            "valuesOfContinuousStatesChanged",
            "nextEventTimeDefined",
            "nextEventTime",
        ];
        let mut flags = [false; 5];
        for (k, name) in names.iter().enumerate() {
            let fp = flags.as_mut_ptr();
            let p = |i: usize| if i == k { null_b } else { fp.add(i) };
            let next = if k == 5 { null_f } else { &mut f as *mut f64 };
            let status = fmi3UpdateDiscreteStates(c, p(0), p(1), p(2), p(3), p(4), next);
            refused_naming(&me, "update", name, status);
            assert_eq!(me.state(), State::EventMode);
        }
        assert_eq!(fmi3EnterContinuousTimeMode(c), OK);
        refused_naming(
            &me,
            "set states",
            "continuousStates",
            fmi3SetContinuousStates(c, ptr::null(), NX),
        );
        refused_naming(
            &me,
            "cis enter",
            "enterEventMode",
            fmi3CompletedIntegratorStep(c, false, null_b, &mut b),
        );
        refused_naming(
            &me,
            "cis terminate",
            "terminateSimulation",
            fmi3CompletedIntegratorStep(c, false, &mut b, null_b),
        );
        assert_eq!(fmi3GetContinuousStates(c, x.as_mut_ptr(), NX), OK);
        assert_eq!(fmi3GetNumberOfContinuousStates(c, &mut n), OK);
        assert_eq!(n, NX);
    }
}

// ---------------------------------------------------------------------------------------
// NaN, infinite and absurd arguments.

const NAN: f64 = f64::NAN;
const INF: f64 = f64::INFINITY;

/// The last message must be an error of `function` that names `what`.
fn says(fmu: &Fmu3, function: &str, what: &str) {
    let m = fmu.messages().last().cloned().expect("a message");
    assert_eq!(m.status, ERROR, "{:?}", m);
    assert!(
        m.text.starts_with(function) && m.text.contains(what),
        "{:?} should name {} and {}",
        m.text,
        function,
        what
    );
}

#[test]
fn non_finite_and_absurd_values_are_errors_and_the_instance_goes_on() {
    let cs = Fmu3::cs("bad values");
    let k = vr_of("spring.k");
    let k0 = cs.get(k);
    for bad in [NAN, INF, -INF, -1.0, 2e7, 1e300] {
        assert_eq!(cs.set(&[k], &[bad]), ERROR, "spring.k = {}", bad);
        says(&cs, "fmi3SetFloat64", "spring.k");
        assert_eq!(cs.get(k).to_bits(), k0.to_bits(), "unchanged");
    }
    // All or nothing: a good value beside a bad one is not set either.
    assert_eq!(cs.set(&[k, vr::PLUNGER_S], &[1.1 * k0, NAN]), ERROR);
    says(&cs, "fmi3SetFloat64", "plunger.s");
    assert_eq!(cs.get(k).to_bits(), k0.to_bits());
    cs.set_ok(k, 1.1 * k0);
    assert_eq!(cs.get(k), 1.1 * k0);
    let experiments = [
        (Some(NAN), 0.0, None, "tolerance"),
        (Some(-1e-6), 0.0, None, "tolerance"),
        (Some(INF), 0.0, None, "tolerance"),
        (None, NAN, None, "startTime"),
        (None, -INF, None, "startTime"),
        (None, 0.0, Some(NAN), "stopTime"),
        (None, 1.0, Some(0.5), "stopTime"),
        (None, 0.0, Some(INF), "stopTime"),
    ];
    for (tol, start, stop, what) in experiments {
        assert_eq!(cs.enter_init(tol, start, stop), ERROR, "{}", what);
        says(&cs, "fmi3EnterInitializationMode", what);
        assert_eq!(cs.state(), State::Instantiated, "refused: no state change");
    }
    assert_eq!(cs.enter_init(Some(1e-6), 0.0, Some(1.0)), OK);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi3ExitInitializationMode(cs.c) }, OK);
    let s0 = cs.get(vr::PLUNGER_S);
    for bad in [NAN, INF, -INF, 1.0, -1.0] {
        assert_eq!(
            cs.set(&[vr::PLUNGER_S], &[bad]),
            ERROR,
            "plunger.s = {}",
            bad
        );
        says(&cs, "fmi3SetFloat64", "plunger.s");
        assert_eq!(cs.get(vr::PLUNGER_S).to_bits(), s0.to_bits());
    }
    assert_eq!(cs.set(&[vr::PLUNGER_V], &[NAN]), ERROR);
    says(&cs, "fmi3SetFloat64", "plunger.v");
    let steps = [
        (NAN, 1e-5, "currentCommunicationPoint"),
        (INF, 1e-5, "currentCommunicationPoint"),
        (1e-3, 1e-5, "currentCommunicationPoint"),
        (0.0, NAN, "communicationStepSize"),
        (0.0, INF, "communicationStepSize"),
        (0.0, 0.0, "communicationStepSize"),
        (0.0, -1e-5, "communicationStepSize"),
        (0.0, 2.0, "stop time"),
    ];
    for (t, h, what) in steps {
        assert_eq!(cs.step(t, h), ERROR, "doStep({}, {})", t, h);
        says(&cs, "fmi3DoStep", what);
        assert_eq!(cs.state(), State::StepComplete);
        assert_eq!(cs.get(vr::TIME), 0.0);
    }
    cs.set_ok(vr::PLUNGER_V, 0.01);
    assert_eq!(cs.step(0.0, 1e-5), OK, "{}", cs.last_text());
    assert_eq!(cs.get(vr::TIME), 1e-5);
    assert!(cs.get(vr::PLUNGER_F).is_finite());

    let me = Fmu3::me("bad values");
    me.init();
    // SAFETY: a live instance; arrays of the lengths passed.
    unsafe {
        assert_eq!(fmi3EnterContinuousTimeMode(me.c), OK);
        for bad in [NAN, INF, -INF] {
            assert_eq!(fmi3SetTime(me.c, bad), ERROR);
            says(&me, "fmi3SetTime", "not finite");
            assert_eq!(me.get(vr::TIME), 0.0);
        }
        let mut x = [0.0; NX];
        assert_eq!(fmi3GetContinuousStates(me.c, x.as_mut_ptr(), NX), OK);
        for i in 0..NX {
            for bad in [NAN, INF, -INF] {
                let mut y = x;
                y[i] = bad;
                assert_eq!(fmi3SetContinuousStates(me.c, y.as_ptr(), NX), ERROR);
                says(&me, "fmi3SetContinuousStates", &format!("x[{}]", i));
            }
        }
        let mut y = [0.0; NX];
        assert_eq!(fmi3GetContinuousStates(me.c, y.as_mut_ptr(), NX), OK);
        assert_eq!(host::bits(&y), host::bits(&x), "states unchanged");
        assert_eq!(fmi3SetContinuousStates(me.c, x.as_ptr(), NX - 1), ERROR);
        says(&me, "fmi3SetContinuousStates", "nx");
        assert_eq!(fmi3SetTime(me.c, 1e-6), OK);
        assert_eq!(fmi3SetContinuousStates(me.c, x.as_ptr(), NX), OK);
        let mut dx = [NAN; NX];
        assert_eq!(
            fmi3GetContinuousStateDerivatives(me.c, dx.as_mut_ptr(), NX),
            OK
        );
        assert!(dx.iter().all(|d| d.is_finite()), "{:?}", dx);
    }
}

/// Found by the call-sequence property test (FMI 2.0 and 3.0 alike, one implementation): a
/// communication step of 3.7e302 s at rest succeeds, and then `plunger.FMean` (the mean force
/// over the step, from the integral of the pressure over it) reads `inf` or NaN: the
/// integral, some 1e5 Pa x 3.7e302 s, overflows. Either the step must be refused or its
/// outputs finite: the FMU now refuses steps over `MAX_COMMUNICATION_STEP` (1e6 s).
#[test]
fn an_absurdly_long_step_is_refused_or_leaves_finite_outputs() {
    let cs = Fmu3::cs("long step");
    cs.init();
    if cs.step(0.0, 3.666184734838331e302) == OK {
        for r in host::output_vrs() {
            let x = cs.get(r);
            assert!(x.is_finite(), "value reference {} = {}", r, x);
        }
    } else {
        says(&cs, "fmi3DoStep", "communicationStepSize");
    }
}
