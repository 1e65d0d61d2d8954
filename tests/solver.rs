//! Verification of the RODAS4 and RODAS5 integrators on problems with known answers: measured
//! order of convergence (solution and continuous extension), a stiff reference problem
//! (Robertson), tolerance proportionality, and event location.

use hydraulic_tensioner::solver::{
    Config, OdeSystem, Quadrature, Rodas4Tableau, Rodas5Tableau, Rosenbrock, StepOutcome, Tableau,
};
use nalgebra::{SMatrix, SVector};

/// `y' = -y + sin t`, `y(0) = 1`: exact `y = 1.5 e^-t + (sin t - cos t) / 2`. Non-autonomous,
/// so the `d_i f_t` terms of the method are exercised.
struct Forced;

impl OdeSystem<1> for Forced {
    fn rhs(&self, t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(-y[0] + t.sin())
    }
    fn rhs_and_jacobian(
        &self,
        t: f64,
        y: &SVector<f64, 1>,
    ) -> (SVector<f64, 1>, SMatrix<f64, 1, 1>, SVector<f64, 1>) {
        (
            self.rhs(t, y),
            SMatrix::<f64, 1, 1>::new(-1.0),
            SVector::<f64, 1>::new(t.cos()),
        )
    }
}

fn forced_exact(t: f64) -> f64 {
    1.5 * (-t).exp() + 0.5 * (t.sin() - t.cos())
}

/// Settings that accept every step: the step size is then exactly `h` throughout.
fn fixed_step<const N: usize>(h: f64) -> Config<N> {
    let mut c = Config::new(1.0, SVector::<f64, N>::repeat(1e12));
    c.initial_step = h;
    c.max_step = h;
    c
}

fn forced_error<T: Tableau>(h: f64) -> f64 {
    let mut solver = Rosenbrock::<1, T>::new(fixed_step::<1>(h), 0.0, SVector::<f64, 1>::new(1.0));
    solver.advance_to(&mut Forced, 2.0).unwrap();
    (solver.state()[0] - forced_exact(2.0)).abs()
}

/// The orders observed with fixed steps 0.2 ... 0.025 must lie in `range`.
fn assert_order<T: Tableau>(range: std::ops::Range<f64>) {
    let hs = [0.2, 0.1, 0.05, 0.025];
    let errors: Vec<f64> = hs.iter().map(|&h| forced_error::<T>(h)).collect();
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            range.contains(&order),
            "observed order {} from errors {:?}",
            order,
            errors
        );
    }
}

/// The quadrature `q' = y^2 + y` of the forced problem (nonlinear, so its gradient row in the
/// stage equations matters).
impl Quadrature<1> for Forced {
    fn integrand(&self, y: &SVector<f64, 1>) -> (f64, SVector<f64, 1>) {
        (y[0] * y[0] + y[0], SVector::<f64, 1>::new(2.0 * y[0] + 1.0))
    }
    fn integrand_curvature(
        &self,
        _y: &SVector<f64, 1>,
        a: &SVector<f64, 1>,
        b: &SVector<f64, 1>,
    ) -> f64 {
        2.0 * a[0] * b[0]
    }
}

/// `int_0^2 (y^2 + y) dt` of the exact solution, by composite Simpson on 20000 intervals.
fn forced_quadrature_exact() -> f64 {
    let n = 20_000;
    let dt = 2.0 / n as f64;
    let g = |t: f64| {
        let y = forced_exact(t);
        y * y + y
    };
    let mut sum = g(0.0) + g(2.0);
    for i in 1..n {
        sum += g(i as f64 * dt) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * dt / 3.0
}

fn forced_quadrature_error<T: Tableau>(h: f64, exact: f64) -> f64 {
    let mut solver = Rosenbrock::<1, T>::new(fixed_step::<1>(h), 0.0, SVector::<f64, 1>::new(1.0));
    let mut plain = solver.clone();
    let mut q = 0.0;
    while solver.time() < 2.0 {
        if solver
            .step_with_quadrature(&mut Forced, 2.0, &mut q)
            .unwrap()
            == StepOutcome::StopReached
        {
            break;
        }
    }
    // The quadrature rides along: the same steps to the bit.
    plain.advance_to(&mut Forced, 2.0).unwrap();
    assert_eq!(plain.state()[0].to_bits(), solver.state()[0].to_bits());
    (q - exact).abs()
}

/// The quadrature integrated by the method's stages converges at the method's order.
fn assert_quadrature_order<T: Tableau>(hs: &[f64], range: std::ops::Range<f64>) {
    let exact = forced_quadrature_exact();
    let errors: Vec<f64> = hs
        .iter()
        .map(|&h| forced_quadrature_error::<T>(h, exact))
        .collect();
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            range.contains(&order),
            "observed quadrature order {} from errors {:?}",
            order,
            errors
        );
    }
    println!("quadrature errors at h = {:?}: {:?}", hs, errors);
}

#[test]
fn quadrature_has_the_methods_order() {
    // RODAS4 from 0.05 on: between 0.2 and 0.1 its error changes sign (1.1e-6, -3.1e-8, then
    // -4.3e-9, -3.4e-10, -2.4e-11, -1.6e-12: orders 3.7, 3.8, 3.9).
    assert_quadrature_order::<Rodas4Tableau>(&[0.05, 0.025, 0.0125, 0.00625], 3.6..4.6);
    // RODAS5 down to 0.0125 (at 0.00625 its error, 5e-14, meets the reference's rounding).
    assert_quadrature_order::<Rodas5Tableau>(&[0.1, 0.05, 0.025, 0.0125], 4.5..6.0);
}

#[test]
fn order_of_convergence_is_four() {
    assert_order::<Rodas4Tableau>(3.7..4.6);
}

#[test]
fn rodas5_order_of_convergence_is_five() {
    // Measured: 5.28, 5.00, 4.94 (a transcription error in the tableau would drop it).
    assert_order::<Rodas5Tableau>(4.7..5.6);
}

/// The interpolant's error at the middle of the first step, for steps `h1` and `h1 / 2`: the
/// observed local order must exceed `min_order`, the error at `h1 / 2` stay below `max_error`.
fn assert_extension_order<T: Tableau>(h1: f64, min_order: f64, max_error: f64) {
    let err = |h: f64| {
        let mut solver =
            Rosenbrock::<1, T>::new(fixed_step::<1>(h), 0.0, SVector::<f64, 1>::new(1.0));
        solver.step(&mut Forced, 10.0).unwrap();
        let mid = solver.interpolate(0.5 * h).unwrap()[0];
        (mid - forced_exact(0.5 * h)).abs()
    };
    let (e1, e2) = (err(h1), err(0.5 * h1));
    let order = (e1 / e2).log2();
    assert!(
        order > min_order,
        "interpolation error ratio gives order {} ({} / {})",
        order,
        e1,
        e2
    );
    assert!(e2 < max_error, "interpolation error {}", e2);
}

#[test]
fn continuous_extension_has_local_order_four() {
    // O(h^4) for RODAS4's order-3 extension.
    assert_extension_order::<Rodas4Tableau>(0.2, 3.6, 1e-6);
}

#[test]
fn rodas5_continuous_extension_has_local_order_five() {
    // O(h^5) for RODAS5's order-4 extension (measured 4.9 at these steps).
    assert_extension_order::<Rodas5Tableau>(0.1, 4.6, 1e-8);
}

/// Robertson's stiff chemical kinetics (Hairer & Wanner, Section IV.1).
struct Robertson;

impl OdeSystem<3> for Robertson {
    fn rhs(&self, _t: f64, y: &SVector<f64, 3>) -> SVector<f64, 3> {
        let a = -0.04 * y[0] + 1e4 * y[1] * y[2];
        let c = 3e7 * y[1] * y[1];
        SVector::<f64, 3>::new(a, -a - c, c)
    }
    fn rhs_and_jacobian(
        &self,
        t: f64,
        y: &SVector<f64, 3>,
    ) -> (SVector<f64, 3>, SMatrix<f64, 3, 3>, SVector<f64, 3>) {
        let j = SMatrix::<f64, 3, 3>::new(
            -0.04,
            1e4 * y[2],
            1e4 * y[1],
            0.04,
            -1e4 * y[2] - 6e7 * y[1],
            -1e4 * y[1],
            0.0,
            6e7 * y[1],
            0.0,
        );
        (self.rhs(t, y), j, SVector::<f64, 3>::zeros())
    }
}

/// Robertson to t = 40 at rtol 1e-9 with `T`: the state must match the reference to 1e-6
/// relative, and the step count lie in `steps` (an effort snapshot: a regression in step-size
/// control shows as a jump; an explicit method would need millions).
fn assert_robertson<T: Tableau>(steps_range: std::ops::Range<u64>) {
    // Reference solution at t = 40 (Hairer & Wanner's test set, computed at tolerance 1e-14):
    // y = (0.715 827 068 7, 9.185 534 765e-6, 0.284 163 745 7).
    let reference = [0.715_827_068_7, 9.185_534_765e-6, 0.284_163_745_7];
    let atol = SVector::<f64, 3>::new(1e-12, 1e-16, 1e-12);
    let mut solver = Rosenbrock::<3, T>::new(
        Config::new(1e-9, atol),
        0.0,
        SVector::<f64, 3>::new(1.0, 0.0, 0.0),
    );
    solver.advance_to(&mut Robertson, 40.0).unwrap();
    for (k, r) in reference.iter().enumerate() {
        let got = solver.state()[k];
        let rel = (got - r).abs() / r;
        assert!(
            rel < 1e-6,
            "component {}: {} vs {} (rel {})",
            k,
            got,
            r,
            rel
        );
    }
    let steps = solver.stats().steps;
    assert!(
        steps_range.contains(&steps),
        "Robertson took {} steps, outside {:?}",
        steps,
        steps_range
    );
}

#[test]
fn robertson_matches_reference_at_t40() {
    // Measured: 1959 steps.
    assert_robertson::<Rodas4Tableau>(1700..2300);
}

#[test]
fn rodas5_robertson_matches_reference_at_t40() {
    // Measured: 766 steps, 2.6x fewer than RODAS4 at this tight tolerance.
    assert_robertson::<Rodas5Tableau>(650..900);
}

/// The global error at `t = 5` stays below the tolerance and falls with it.
fn assert_tolerance_proportionality<T: Tableau>() {
    let run = |rtol: f64| {
        let mut solver = Rosenbrock::<1, T>::new(
            Config::new(rtol, SVector::<f64, 1>::new(rtol)),
            0.0,
            SVector::<f64, 1>::new(1.0),
        );
        solver.advance_to(&mut Forced, 5.0).unwrap();
        (solver.state()[0] - forced_exact(5.0)).abs()
    };
    let (e5, e7, e9) = (run(1e-5), run(1e-7), run(1e-9));
    assert!(
        e5 < 1e-4 && e7 < 1e-6 && e9 < 1e-8,
        "errors {} {} {}",
        e5,
        e7,
        e9
    );
    assert!(
        e9 < e7 && e7 < e5,
        "errors must fall with the tolerance: {} {} {}",
        e5,
        e7,
        e9
    );
}

#[test]
fn error_falls_in_proportion_to_tolerance() {
    assert_tolerance_proportionality::<Rodas4Tableau>();
    assert_tolerance_proportionality::<Rodas5Tableau>();
}

/// A falling ball on the floor: `x'' = -g`, event at `x = 0`, stops there. The first impact
/// time is known exactly.
struct Drop {
    landed: bool,
}

impl OdeSystem<2> for Drop {
    fn rhs(&self, _t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        if self.landed {
            SVector::<f64, 2>::zeros()
        } else {
            SVector::<f64, 2>::new(y[1], -9.81)
        }
    }
    fn rhs_and_jacobian(
        &self,
        t: f64,
        y: &SVector<f64, 2>,
    ) -> (SVector<f64, 2>, SMatrix<f64, 2, 2>, SVector<f64, 2>) {
        let mut j = SMatrix::<f64, 2, 2>::zeros();
        if !self.landed {
            j[(0, 1)] = 1.0;
        }
        (self.rhs(t, y), j, SVector::<f64, 2>::zeros())
    }
    fn event_count(&self) -> usize {
        if self.landed {
            0
        } else {
            1
        }
    }
    fn event(&self, _i: usize, _t: f64, y: &SVector<f64, 2>) -> f64 {
        y[0]
    }
    fn apply_event(&mut self, _i: usize, _t: f64, y: &mut SVector<f64, 2>) {
        self.landed = true;
        y[0] = 0.0;
        y[1] = 0.0;
    }
}

/// A dropped ball lands at `sqrt(2/g)` within 1e-10 s, once.
fn assert_event_located<T: Tableau>() {
    let mut sys = Drop { landed: false };
    let mut config = Config::new(1e-8, SVector::<f64, 2>::repeat(1e-10));
    config.initial_step = 0.05;
    let mut solver = Rosenbrock::<2, T>::new(config, 0.0, SVector::<f64, 2>::new(1.0, 0.0));
    let mut event_time = None;
    loop {
        match solver.step(&mut sys, 2.0).unwrap() {
            StepOutcome::Event(0) => event_time = Some(solver.time()),
            StepOutcome::StopReached => break,
            _ => {}
        }
    }
    let exact = (2.0f64 / 9.81).sqrt();
    let t = event_time.expect("the ball must land");
    assert!(
        (t - exact).abs() < 1e-10,
        "landed at {} instead of {}",
        t,
        exact
    );
    assert_eq!(solver.stats().events, 1);
    assert_eq!(solver.state()[0], 0.0);
}

#[test]
fn event_is_located_exactly_and_applied_once() {
    assert_event_located::<Rodas4Tableau>();
    assert_event_located::<Rodas5Tableau>();
}

/// A seven-stage tableau: RODAS5's coefficients cut after its seventh stage. Not a method of
/// any order; it has the stage count the stepper once got wrong (it ran a seven-stage
/// tableau's stages as eight).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct SevenStages;

impl Tableau for SevenStages {
    const STAGES: usize = 7;
    const OWN_ROWS: usize = <Rodas5Tableau as Tableau>::OWN_ROWS;
    const DENSE_ROWS: usize = <Rodas5Tableau as Tableau>::DENSE_ROWS;
    const GAMMA: f64 = <Rodas5Tableau as Tableau>::GAMMA;
    const C: [f64; 8] = <Rodas5Tableau as Tableau>::C;
    const D: [f64; 8] = <Rodas5Tableau as Tableau>::D;
    const A: [[f64; 8]; 8] = <Rodas5Tableau as Tableau>::A;
    const CC: [[f64; 8]; 8] = <Rodas5Tableau as Tableau>::CC;
    const H: [[f64; 8]; 3] = <Rodas5Tableau as Tableau>::H;
    fn controller_root(x: f64) -> f64 {
        <Rodas5Tableau as Tableau>::controller_root(x)
    }
}

/// Every accepted step of `T` with fixed steps costs one right-hand side with the Jacobian and
/// one per further stage: `T::STAGES` in all, no more, no fewer.
fn assert_stage_count<T: Tableau>() {
    let mut solver =
        Rosenbrock::<1, T>::new(fixed_step::<1>(0.125), 0.0, SVector::<f64, 1>::new(1.0));
    solver.advance_to(&mut Forced, 1.0).unwrap();
    let stats = solver.stats();
    assert_eq!(stats.rejected, 0);
    assert_eq!(stats.steps, 8);
    assert_eq!(
        stats.rhs_evals,
        stats.jacobian_evals * T::STAGES as u64,
        "{} stages",
        T::STAGES
    );
}

#[test]
fn each_step_evaluates_every_stage_once() {
    assert_stage_count::<Rodas4Tableau>();
    assert_stage_count::<Rodas5Tableau>();
    assert_stage_count::<SevenStages>();
}
