//! FMI 2.0 and FMI 3.0 instances in threads, and FMU states between them.

use super::NX;
use hydraulic_tensioner::fmi2::me_exports as m2;
use hydraulic_tensioner::fmi2::state::State;
use hydraulic_tensioner::fmi3::exports::*;
use hydraulic_tensioner::variables::vr;
use tensioner_hardening::host::{self, Fmu};
use tensioner_hardening::host3::{Fmu3, ERROR, OK};

// ---------------------------------------------------------------------------------------
// FMI 2.0 and FMI 3.0 side by side in threads.

/// The four ways to run the model.
#[derive(Clone, Copy, Debug)]
enum Way {
    Cs2,
    Cs3,
    Me2,
    Me3,
}

const WAYS: [Way; 4] = [Way::Cs2, Way::Cs3, Way::Me2, Way::Me3];
/// Co-Simulation: communication steps of 10 us; Model Exchange: explicit Euler steps of the
/// host, short enough for the stiff pressure state.
const CS_H: f64 = 1e-5;
const ME_H: f64 = 1e-8;
const STEPS: usize = 200;

/// The prescribed motion of case `i`: a sine of a few hundred N of force.
fn motion(i: usize, t: f64) -> (f64, f64) {
    let a = 0.05e-3 * (1 + i % 3) as f64;
    let w = 2.0 * std::f64::consts::PI * (100.0 + 150.0 * (i % 4) as f64);
    (a * (w * t).sin(), a * w * (w * t).cos())
}

/// What the drive loop needs of an instance, through either standard's C API; every call
/// must succeed.
trait Host {
    /// `plunger.s`, `plunger.v`.
    fn inputs(&self, s: f64, v: f64);
    /// Co-Simulation: one step.
    fn co_step(&self, t: f64, h: f64);
    /// Model Exchange: from event mode on to continuous-time mode.
    fn enter_continuous_time_mode(&self);
    /// Model Exchange: the states and their derivatives at `t`.
    fn states(&self, t: f64) -> ([f64; NX], [f64; NX]);
    /// Model Exchange: the states at `t`, and the completed integrator step.
    fn accept(&self, t: f64, x: &[f64; NX]);
    /// `plunger.F`.
    fn force(&self) -> f64;
}

impl Host for Fmu {
    fn inputs(&self, s: f64, v: f64) {
        assert_eq!(self.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v]), host::OK);
    }
    fn co_step(&self, t: f64, h: f64) {
        assert_eq!(self.step(t, h), host::OK, "{}", self.last_text());
    }
    fn enter_continuous_time_mode(&self) {
        // SAFETY: a live instance.
        assert_eq!(unsafe { m2::fmi2EnterContinuousTimeMode(self.c) }, host::OK);
    }
    fn states(&self, t: f64) -> ([f64; NX], [f64; NX]) {
        let (mut x, mut dx) = ([0.0; NX], [0.0; NX]);
        // SAFETY: a live instance, arrays of the lengths passed.
        unsafe {
            assert_eq!(m2::fmi2SetTime(self.c, t), host::OK);
            assert_eq!(
                m2::fmi2GetContinuousStates(self.c, x.as_mut_ptr(), NX),
                host::OK
            );
            assert_eq!(
                m2::fmi2GetDerivatives(self.c, dx.as_mut_ptr(), NX),
                host::OK
            );
        }
        (x, dx)
    }
    fn accept(&self, t: f64, x: &[f64; NX]) {
        let (mut enter, mut stop) = (1, 1);
        // SAFETY: a live instance, arrays of the lengths passed, valid out pointers.
        unsafe {
            assert_eq!(m2::fmi2SetTime(self.c, t), host::OK);
            assert_eq!(
                m2::fmi2SetContinuousStates(self.c, x.as_ptr(), NX),
                host::OK
            );
            let s = m2::fmi2CompletedIntegratorStep(self.c, 1, &mut enter, &mut stop);
            assert_eq!(s, host::OK, "{}", self.last_text());
        }
        assert_eq!((enter, stop), (0, 0));
    }
    fn force(&self) -> f64 {
        self.get(vr::PLUNGER_F)
    }
}

impl Host for Fmu3 {
    fn inputs(&self, s: f64, v: f64) {
        assert_eq!(self.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v]), OK);
    }
    fn co_step(&self, t: f64, h: f64) {
        assert_eq!(self.step(t, h), OK, "{}", self.last_text());
    }
    fn enter_continuous_time_mode(&self) {
        // SAFETY: a live instance.
        assert_eq!(unsafe { fmi3EnterContinuousTimeMode(self.c) }, OK);
    }
    fn states(&self, t: f64) -> ([f64; NX], [f64; NX]) {
        let (mut x, mut dx) = ([0.0; NX], [0.0; NX]);
        // SAFETY: a live instance, arrays of the lengths passed.
        unsafe {
            assert_eq!(fmi3SetTime(self.c, t), OK);
            assert_eq!(fmi3GetContinuousStates(self.c, x.as_mut_ptr(), NX), OK);
            let s = fmi3GetContinuousStateDerivatives(self.c, dx.as_mut_ptr(), NX);
            assert_eq!(s, OK);
        }
        (x, dx)
    }
    fn accept(&self, t: f64, x: &[f64; NX]) {
        let (mut enter, mut stop) = (true, true);
        // SAFETY: a live instance, arrays of the lengths passed, valid out pointers.
        unsafe {
            assert_eq!(fmi3SetTime(self.c, t), OK);
            assert_eq!(fmi3SetContinuousStates(self.c, x.as_ptr(), NX), OK);
            let s = fmi3CompletedIntegratorStep(self.c, true, &mut enter, &mut stop);
            assert_eq!(s, OK, "{}", self.last_text());
        }
        assert!(!enter && !stop);
    }
    fn force(&self) -> f64 {
        self.get(vr::PLUNGER_F)
    }
}

/// Steps `steps` of case `i` on the initialized `fmu`: the plunger force after each, as bit patterns
/// (Model Exchange: the host's explicit Euler steps).
fn drive(fmu: &impl Host, me: bool, i: usize, steps: std::ops::Range<usize>) -> Vec<u64> {
    let h = if me { ME_H } else { CS_H };
    if me && steps.start == 0 {
        fmu.enter_continuous_time_mode();
    }
    steps
        .map(|n| {
            let t = n as f64 * h;
            let (s, v) = motion(i, t);
            fmu.inputs(s, v);
            if me {
                let (mut x, dx) = fmu.states(t);
                for (x, dx) in x.iter_mut().zip(dx) {
                    *x += h * dx;
                }
                fmu.accept(t + h, &x);
            } else {
                fmu.co_step(t, h);
            }
            fmu.force().to_bits()
        })
        .collect()
}

/// Case `i` run the `way`.
fn run(way: Way, i: usize) -> Vec<u64> {
    use hydraulic_tensioner::fmi2::types::fmi2ModelExchange;
    match way {
        Way::Cs2 | Way::Me2 => {
            let me = matches!(way, Way::Me2);
            let fmu = if me {
                Fmu::of_type("two", false, fmi2ModelExchange)
            } else {
                Fmu::new("two", false)
            };
            fmu.init();
            let forces = drive(&fmu, me, i, 0..STEPS);
            assert!(fmu.messages().is_empty(), "{:?}", fmu.messages());
            forces
        }
        Way::Cs3 | Way::Me3 => {
            let me = matches!(way, Way::Me3);
            let fmu = if me {
                Fmu3::me("three")
            } else {
                Fmu3::cs("three")
            };
            fmu.init();
            let forces = drive(&fmu, me, i, 0..STEPS);
            // Logging is on: only the instantiation's event messages, no warning or error.
            let statuses: Vec<_> = fmu.messages().iter().map(|m| m.status).collect();
            assert!(statuses.iter().all(|&s| s == OK), "{:?}", fmu.messages());
            forces
        }
    }
}

#[test]
fn fmi2_and_fmi3_instances_in_threads_match_their_runs_alone() {
    const CASES: usize = 2;
    let alone: Vec<Vec<u64>> = WAYS
        .iter()
        .flat_map(|&w| (0..CASES).map(move |i| run(w, i)))
        .collect();
    // One implementation: FMI 2.0 and FMI 3.0 give the same numbers.
    for i in 0..CASES {
        assert_eq!(alone[i], alone[CASES + i], "Co-Simulation, case {}", i);
        assert_eq!(
            alone[2 * CASES + i],
            alone[3 * CASES + i],
            "Model Exchange, case {}",
            i
        );
    }
    let peak = |bits: &[u64]| bits.iter().map(|&b| f64::from_bits(b)).fold(0.0, f64::max);
    assert!(
        peak(&alone[0]) > 100.0,
        "the motion loads the chamber: {} N",
        peak(&alone[0])
    );
    assert!(alone[0] != alone[1], "the cases differ");
    let threaded: Vec<Vec<u64>> = std::thread::scope(|s| {
        let handles: Vec<_> = WAYS
            .iter()
            .flat_map(|&w| (0..CASES).map(move |i| (w, i)))
            .map(|(w, i)| s.spawn(move || run(w, i)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (k, (a, b)) in alone.iter().zip(&threaded).enumerate() {
        assert_eq!(
            a,
            b,
            "{:?} case {}: threaded differs from alone",
            WAYS[k / CASES],
            k % CASES
        );
    }
}

// ---------------------------------------------------------------------------------------
// FMU states.

/// The first 50 Co-Simulation steps of case 0.
const BEFORE: std::ops::Range<usize> = 0..50;
/// The 50 after them.
const AFTER: std::ops::Range<usize> = 50..100;

#[test]
fn fmu_states_round_trip_through_fmi3_and_from_fmi2() {
    // FMI 3.0: get, serialize, deserialize into a new instance, set, continue.
    let a = Fmu3::cs("a");
    a.init();
    drive(&a, false, 0, BEFORE);
    let saved = a.get_state();
    let bytes = a.serialize(&saved);
    let t = a.get(vr::TIME);
    let reference = drive(&a, false, 0, AFTER);
    let b = Fmu3::cs("b");
    let restored = b.deserialize(&bytes);
    assert_eq!(b.set_state(&restored), OK, "{}", b.last_text());
    assert_eq!(b.state(), State::StepComplete);
    assert_eq!(b.get(vr::TIME), t);
    assert_eq!(
        drive(&b, false, 0, AFTER),
        reference,
        "restored into a new instance"
    );
    assert_eq!(a.set_state(&saved), OK);
    assert_eq!(
        drive(&a, false, 0, AFTER),
        reference,
        "restored into itself"
    );
    // A state of one instance is not another's: refused, never read.
    assert_eq!(b.set_state(&saved), ERROR);
    assert!(
        b.last_text()
            .contains("not a live FMU state of this instance"),
        "{}",
        b.last_text()
    );

    // FMI 2.0 to FMI 3.0 and back.
    let two = Fmu::new("two", false);
    two.init();
    drive(&two, false, 0, BEFORE);
    let saved2 = two.get_state();
    let bytes2 = two.serialize(&saved2);
    let reference2 = drive(&two, false, 0, AFTER);
    assert_eq!(
        reference2, reference,
        "the same run through either standard"
    );
    let three = Fmu3::cs("three");
    let restored = three.deserialize(&bytes2);
    assert_eq!(three.set_state(&restored), OK, "{}", three.last_text());
    assert_eq!(
        drive(&three, false, 0, AFTER),
        reference2,
        "FMI 2.0 state in an FMI 3.0 instance"
    );
    let back = Fmu::new("back", false);
    let (status, state) = back.deserialize(&bytes);
    assert_eq!(status, host::OK, "{}", back.last_text());
    assert_eq!(back.set_state(&state.expect("a state")), host::OK);
    assert_eq!(
        drive(&back, false, 0, AFTER),
        reference,
        "FMI 3.0 state in an FMI 2.0 instance"
    );
}
