//! The FMI 3.0 C API driven as an importer would, beside the FMI 2.0 API on the same model:
//! both must give the same numbers (one implementation), FMI 3.0's own conventions must
//! hold (experiment at `fmi3EnterInitializationMode`, `nValues`, `time`, C `bool`s, the
//! event iteration), and the output derivatives must be the force's rate.

use super::exports::*;
use super::types::{fmi3Instance, fmi3InstanceEnvironment, fmi3Status, fmi3String};
use crate::fmi2::exports as fmi2;
use crate::fmi2::types::{fmi2CallbackFunctions, fmi2CoSimulation, fmi2Status};
use crate::variables::{vr, GUID};
use std::ffi::{CStr, CString};
use std::ptr;
use std::sync::Mutex;

/// The messages an instance logged: (status, category, text).
type Log = Mutex<Vec<(fmi3Status, String, String)>>;

unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: the environment is the `Log` the test passed, the strings are the FMU's.
    unsafe {
        let log = &*(env as *const Log);
        log.lock().unwrap().push((
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        ));
    }
}

fn by_name(name: &str) -> u32 {
    crate::variables::by_name(name).unwrap().vr
}

fn token() -> CString {
    CString::new(GUID).unwrap()
}

fn co_simulation(log: &Log, event_mode: bool) -> fmi3Instance {
    let name = CString::new("cs3").unwrap();
    // SAFETY: valid strings and a callback with its environment that outlive the instance.
    unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token().as_ptr(),
            ptr::null(),
            false,
            false,
            event_mode,
            false,
            ptr::null(),
            0,
            log as *const Log as *mut _,
            Some(record),
            None,
        )
    }
}

fn model_exchange(log: &Log) -> fmi3Instance {
    let name = CString::new("me3").unwrap();
    // SAFETY: as in `co_simulation`.
    unsafe {
        fmi3InstantiateModelExchange(
            name.as_ptr(),
            token().as_ptr(),
            ptr::null(),
            false,
            false,
            log as *const Log as *mut _,
            Some(record),
        )
    }
}

fn get(c: fmi3Instance, r: u32) -> f64 {
    let mut x = f64::NAN;
    // SAFETY: a live instance and one-element arrays.
    let status = unsafe { fmi3GetFloat64(c, &r, 1, &mut x, 1) };
    assert_eq!(status, fmi3Status::fmi3OK, "get {}", r);
    x
}

fn set(c: fmi3Instance, r: u32, x: f64) {
    // SAFETY: a live instance and one-element arrays.
    let status = unsafe { fmi3SetFloat64(c, &r, 1, &x, 1) };
    assert_eq!(status, fmi3Status::fmi3OK, "set {}", r);
}

/// The baseline's kind of excitation: a sine of the stroke.
fn motion(t: f64) -> (f64, f64) {
    let (a, w) = (0.1e-3, 2.0 * std::f64::consts::PI * 100.0);
    (a * (w * t).sin(), a * w * (w * t).cos())
}

fn step3(c: fmi3Instance, t: f64, h: f64) -> fmi3Status {
    let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
    // SAFETY: a live instance and valid out pointers.
    let status = unsafe {
        fmi3DoStep(
            c,
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
    };
    if status == fmi3Status::fmi3OK {
        assert!(!event && !terminate && !early);
        assert_eq!(last, t + h);
    }
    status
}

#[test]
fn co_simulation_gives_the_fmi2_numbers_and_reads_time() {
    let log = Log::default();
    let c3 = co_simulation(&log, false);
    assert!(!c3.is_null());
    let name = CString::new("cs2").unwrap();
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    // SAFETY: valid strings and callbacks.
    let c2 = unsafe {
        fmi2::fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            token().as_ptr(),
            ptr::null(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c2.is_null());
    let h = 1e-4;
    // SAFETY: live instances, arguments as the standards say.
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(c3, true, 1e-5, 0.0, true, 0.02),
            fmi3Status::fmi3OK
        );
        assert_eq!(fmi3ExitInitializationMode(c3), fmi3Status::fmi3OK);
        assert_eq!(
            fmi2::fmi2SetupExperiment(c2, 1, 1e-5, 0.0, 1, 0.02),
            fmi2Status::fmi2OK
        );
        assert_eq!(fmi2::fmi2EnterInitializationMode(c2), fmi2Status::fmi2OK);
        assert_eq!(fmi2::fmi2ExitInitializationMode(c2), fmi2Status::fmi2OK);
    }
    let mut peak: f64 = 0.0;
    for n in 0..200 {
        let t = n as f64 * h;
        let (s, v) = motion(t);
        set(c3, vr::PLUNGER_S, s);
        set(c3, vr::PLUNGER_V, v);
        let refs = [vr::PLUNGER_S, vr::PLUNGER_V];
        // SAFETY: a live instance and two-element arrays.
        unsafe {
            assert_eq!(
                fmi2::fmi2SetReal(c2, refs.as_ptr(), 2, [s, v].as_ptr()),
                fmi2Status::fmi2OK
            );
            assert_eq!(fmi2::fmi2DoStep(c2, t, h, 1), fmi2Status::fmi2OK);
        }
        assert_eq!(step3(c3, t, h), fmi3Status::fmi3OK);
        let mut f2 = f64::NAN;
        // SAFETY: as above.
        unsafe { fmi2::fmi2GetReal(c2, &vr::PLUNGER_F, 1, &mut f2) };
        let f3 = get(c3, vr::PLUNGER_F);
        assert_eq!(f3.to_bits(), f2.to_bits(), "t = {}", t + h);
        assert_eq!(get(c3, vr::TIME), t + h);
        peak = peak.max(f3);
    }
    assert!(peak > 300.0, "the sine loads the chamber: peak {} N", peak);
    // SAFETY: live instances, freed once.
    unsafe {
        assert_eq!(fmi3Terminate(c3), fmi3Status::fmi3OK);
        fmi3FreeInstance(c3);
        fmi2::fmi2FreeInstance(c2);
    }
    assert!(log.lock().unwrap().is_empty(), "{:?}", log.lock().unwrap());
}

#[test]
fn output_derivative_of_the_force_is_its_rate() {
    let log = Log::default();
    let c = co_simulation(&log, false);
    // SAFETY: a live instance.
    unsafe {
        fmi3EnterInitializationMode(c, true, 1e-8, 0.0, false, 0.0);
        fmi3ExitInitializationMode(c);
    }
    let h = 1e-5;
    let mut checked = 0;
    for n in 0..600 {
        let t = n as f64 * h;
        let (s, v) = motion(t);
        set(c, vr::PLUNGER_S, s);
        set(c, vr::PLUNGER_V, v);
        assert_eq!(step3(c, t, h), fmi3Status::fmi3OK);
        if n % 50 != 49 {
            continue;
        }
        let refs = [
            vr::PLUNGER_F,
            vr::CHAMBER_P,
            vr::PLUNGER_STROKE,
            vr::PLUNGER_FMEAN,
        ];
        let mut rates = [f64::NAN; 4];
        // SAFETY: a live instance and four-element arrays.
        let status = unsafe {
            fmi3GetOutputDerivatives(c, refs.as_ptr(), 4, [1; 4].as_ptr(), rates.as_mut_ptr(), 4)
        };
        assert_eq!(status, fmi3Status::fmi3OK);
        // Analytic: F = F0 + k s + (p - p_amb) A, p = P_REF exp(logp).
        let p = get(c, vr::CHAMBER_P);
        let dp = p * get(c, vr::DER_CHAMBER_LOGP);
        let params = crate::Params::default();
        let area = crate::model::plunger::area(params.plunger_r);
        let v_end = get(c, vr::PLUNGER_V);
        let df = params.spring_k * v_end + area * dp;
        assert!(
            (rates[1] - dp).abs() <= 1e-6 * dp.abs().max(1e3),
            "dp/dt {} vs {}",
            rates[1],
            dp
        );
        assert!(
            (rates[0] - df).abs() <= 1e-6 * df.abs().max(1.0),
            "dF/dt {} vs {}",
            rates[0],
            df
        );
        assert!((rates[2] - v_end).abs() <= 1e-7 * v_end.abs().max(1e-3));
        assert_eq!(rates[3], 0.0, "plunger.FMean is held until the next step");
        checked += 1;
    }
    assert_eq!(checked, 12);
    // Second order is refused, with the reason.
    let mut x = 0.0;
    // SAFETY: a live instance, one-element arrays.
    let status = unsafe { fmi3GetOutputDerivatives(c, &vr::PLUNGER_F, 1, &2, &mut x, 1) };
    assert_eq!(status, fmi3Status::fmi3Error);
    let last = log.lock().unwrap().last().cloned().unwrap();
    assert!(last.2.contains("first derivatives only"), "{:?}", last);
    // SAFETY: freed once.
    unsafe { fmi3FreeInstance(c) };
}

#[test]
fn model_exchange_runs_the_event_iteration() {
    let log = Log::default();
    let c = model_exchange(&log);
    assert!(!c.is_null());
    let (mut nx, mut nz) = (0, 0);
    // SAFETY: a live instance, valid arrays and out pointers throughout.
    unsafe {
        assert_eq!(
            fmi3GetNumberOfContinuousStates(c, &mut nx),
            fmi3Status::fmi3OK
        );
        assert_eq!(
            fmi3GetNumberOfEventIndicators(c, &mut nz),
            fmi3Status::fmi3OK
        );
        assert_eq!((nx, nz), (4, 2));
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            fmi3Status::fmi3OK
        );
        assert_eq!(fmi3ExitInitializationMode(c), fmi3Status::fmi3OK);
        let mut flags = [true; 5];
        let mut next = f64::NAN;
        assert_eq!(
            fmi3UpdateDiscreteStates(
                c,
                &mut flags[0],
                &mut flags[1],
                &mut flags[2],
                &mut flags[3],
                &mut flags[4],
                &mut next
            ),
            fmi3Status::fmi3OK
        );
        assert_eq!(flags, [false; 5], "at rest nothing is due");
        assert_eq!(fmi3EnterContinuousTimeMode(c), fmi3Status::fmi3OK);
        // Compress the plunger: the pressure rises, the ball stays seated.
        set(c, vr::PLUNGER_V, 0.05);
        let mut dx = [f64::NAN; 4];
        assert_eq!(
            fmi3GetContinuousStateDerivatives(c, dx.as_mut_ptr(), 4),
            fmi3Status::fmi3OK
        );
        assert!(dx[0] > 0.0, "d logp/dt {}", dx[0]);
        let mut z = [f64::NAN; 2];
        assert_eq!(
            fmi3GetEventIndicators(c, z.as_mut_ptr(), 2),
            fmi3Status::fmi3OK
        );
        assert_eq!(z[0], get(c, vr::SEAT_INDICATOR));
        assert_eq!(z[1], get(c, vr::STOP_INDICATOR));
        assert_eq!(dx[0], get(c, vr::DER_CHAMBER_LOGP));
        let (mut enter, mut terminate) = (true, true);
        assert_eq!(fmi3SetTime(c, 1e-4), fmi3Status::fmi3OK);
        assert_eq!(get(c, vr::TIME), 1e-4);
        assert_eq!(
            fmi3CompletedIntegratorStep(c, true, &mut enter, &mut terminate),
            fmi3Status::fmi3OK
        );
        assert!(!enter && !terminate);
        // A wrong length names the argument.
        assert_eq!(
            fmi3GetContinuousStates(c, dx.as_mut_ptr(), 3),
            fmi3Status::fmi3Error
        );
        // Co-Simulation's step is refused in Model Exchange, in FMI 3.0's words.
        let mut b = [false; 3];
        let mut last = 0.0;
        assert_eq!(
            fmi3DoStep(c, 1e-4, 1e-4, true, &mut b[0], &mut b[1], &mut b[2], &mut last),
            fmi3Status::fmi3Error
        );
        fmi3FreeInstance(c);
    }
    let log = log.lock().unwrap();
    let texts: Vec<&str> = log.iter().map(|m| m.2.as_str()).collect();
    assert!(texts[0].contains("nx"), "{:?}", texts);
    assert!(
        texts[1].starts_with("fmi3DoStep: Illegal call sequence. The instance is in state continuousTimeMode; allowed in: stepMode."),
        "{:?}",
        texts
    );
    assert!(texts.iter().all(|t| !t.contains("fmi2")), "{:?}", texts);
}

#[test]
fn bad_calls_are_errors_that_say_why() {
    let log = Log::default();
    let wrong = CString::new("{not-the-token}").unwrap();
    let name = CString::new("bad").unwrap();
    // SAFETY: valid strings; NULL results are not used.
    unsafe {
        let c = fmi3InstantiateModelExchange(
            name.as_ptr(),
            wrong.as_ptr(),
            ptr::null(),
            false,
            false,
            &log as *const Log as *mut _,
            Some(record),
        );
        assert!(c.is_null());
    }
    assert!(co_simulation(&log, true).is_null());
    let c = co_simulation(&log, false);
    // SAFETY: a live instance and valid arrays throughout.
    unsafe {
        let mut x = [0.0; 2];
        let refs = [vr::PLUNGER_F, vr::CHAMBER_P];
        assert_eq!(
            fmi3GetFloat64(c, refs.as_ptr(), 2, x.as_mut_ptr(), 1),
            fmi3Status::fmi3Error
        );
        assert_eq!(
            fmi3SetFloat64(c, &vr::TIME, 1, &1.0, 1),
            fmi3Status::fmi3Error
        );
        let mut i = 0i32;
        assert_eq!(
            fmi3GetInt32(c, &vr::PLUNGER_F, 1, &mut i, 1),
            fmi3Status::fmi3Error
        );
        assert_eq!(
            fmi3GetInt32(c, ptr::null(), 0, &mut i, 0),
            fmi3Status::fmi3OK
        );
        assert_eq!(
            fmi3GetFloat64(c, ptr::null(), 2, x.as_mut_ptr(), 2),
            fmi3Status::fmi3Error
        );
        assert_eq!(fmi3EnterConfigurationMode(c), fmi3Status::fmi3Error);
        fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0);
        fmi3ExitInitializationMode(c);
        let k = by_name("spring.k");
        assert_eq!(fmi3SetFloat64(c, &k, 1, &2000.0, 1), fmi3Status::fmi3Error);
        let mut on = false;
        let force_driven = by_name("plunger.forceDriven");
        assert_eq!(
            fmi3GetBoolean(c, &force_driven, 1, &mut on, 1),
            fmi3Status::fmi3OK
        );
        assert!(!on);
        assert_eq!(fmi3Reset(c), fmi3Status::fmi3OK);
        assert_eq!(
            fmi3SetBoolean(c, &force_driven, 1, &true, 1),
            fmi3Status::fmi3OK
        );
        assert_eq!(
            fmi3GetBoolean(c, &force_driven, 1, &mut on, 1),
            fmi3Status::fmi3OK
        );
        assert!(on);
        assert!(fmi3InstantiateScheduledExecution(
            ptr::null(),
            ptr::null(),
            ptr::null(),
            false,
            false,
            ptr::null_mut(),
            None,
            None,
            None,
            None
        )
        .is_null());
        assert_eq!(fmi3Reset(ptr::null_mut()), fmi3Status::fmi3Error);
        fmi3FreeInstance(c);
        fmi3FreeInstance(ptr::null_mut());
    }
    let log = log.lock().unwrap();
    let texts: Vec<&str> = log.iter().map(|m| m.2.as_str()).collect();
    let expected = [
        "fmi3InstantiateModelExchange: expected instantiationToken",
        "fmi3InstantiateCoSimulation: eventModeUsed is true",
        "fmi3GetFloat64: nValues = 1 but nValueReferences = 2",
        "fmi3SetFloat64: time (value reference 0) is the independent variable",
        "fmi3GetInt32: plunger.F (value reference 101) is not of type Int32",
        "fmi3GetFloat64: valueReferences is NULL but its length is 2",
        "fmi3EnterConfigurationMode: not provided by this FMU",
        "fmi3SetFloat64: parameter spring.k can only be set before fmi3ExitInitializationMode (the instance is in state stepMode)",
    ];
    assert_eq!(texts.len(), expected.len(), "{:?}", texts);
    for (text, start) in texts.iter().zip(expected) {
        assert!(
            text.starts_with(start),
            "{:?} should start with {:?}",
            text,
            start
        );
    }
    assert!(log
        .iter()
        .all(|m| m.0 == fmi3Status::fmi3Error && m.1 == "logStatusError"));
}

#[test]
fn every_export_is_listed() {
    assert_eq!(EXPORTED_FUNCTIONS.len(), 75);
    assert_eq!(
        // SAFETY: a static NUL-terminated string.
        unsafe { CStr::from_ptr(fmi3GetVersion()) }
            .to_str()
            .unwrap(),
        super::VERSION
    );
}
