//! The assembled tensioner against closed forms and against itself: the Maxwell-element limit,
//! the analytic Jacobian, periodicity and tolerance convergence of the rig, and safety when
//! refill cannot keep up.

use hydraulic_tensioner::model::{BallMode, Coefficients, Excitation, Operating, Tensioner};
use hydraulic_tensioner::rig::{self, RigSettings};
use hydraulic_tensioner::solver::OdeSystem;
use hydraulic_tensioner::{Params, Simulation};
use nalgebra::SVector;
use std::f64::consts::PI;

fn baseline() -> Operating {
    Operating {
        supply_p: 501_325.0,
        temperature: 373.15,
    }
}

/// With air-free oil of constant bulk modulus and the check valve kept shut, the chamber is a
/// Maxwell element: oil stiffness `k_h = A^2 E / V0` in series with the leakage damper
/// `c = A^2 / G`. At small amplitude the hydraulic force on `s = S sin(wt)` is
/// `S k_h [ (wt)^2 sin(wt) + wt cos(wt) ] / (1 + (wt)^2)` with `tau = V0 / (E G)`.
#[test]
fn small_amplitude_response_is_the_maxwell_element() {
    let p = Params {
        oil_air_content: 0.0,
        oil_e_pressure_coefficient: 0.0,
        ..Params::default()
    };
    // Supply at the lowest admissible 1 kPa absolute: the ball can never lift (it would need
    // the chamber below 1 kPa - F0/A_B < 0).
    let op = Operating {
        supply_p: 1.0e3,
        temperature: 373.15,
    };
    let (amp, f) = (1e-7, 100.0);
    let w = 2.0 * PI * f;
    let mut sim = Simulation::new(
        &p,
        op,
        Excitation::Sine {
            amplitude: amp,
            omega: w,
        },
        0.0,
        1e-9,
    )
    .unwrap();
    let coef = Coefficients::new(&p, op.temperature);
    let tau = p.chamber_v0 / (p.oil_e0 * coef.g_leak);
    let k_h = coef.area * coef.area * p.oil_e0 / p.chamber_v0;

    // The mean pressure relaxes to ambient with time constant tau (< 1 ms): 8 periods suffice.
    let period = 1.0 / f;
    sim.advance_to(8.0 * period).unwrap();
    let n = 2000;
    let (mut a_sin, mut a_cos) = (0.0, 0.0);
    for k in 0..n {
        let t = 8.0 * period + period * k as f64 / n as f64;
        sim.advance_to(t).unwrap();
        let o = sim.outputs();
        let hydraulic = o.force - p.spring_f0 - p.spring_k * o.stroke;
        a_sin += hydraulic * (w * t).sin() * 2.0 / n as f64;
        a_cos += hydraulic * (w * t).cos() * 2.0 / n as f64;
    }
    let wt = w * tau;
    let expect_sin = amp * k_h * wt * wt / (1.0 + wt * wt);
    let expect_cos = amp * k_h * wt / (1.0 + wt * wt);
    assert!(sim.ball_mode() == BallMode::Seated);
    assert!(
        (a_sin / expect_sin - 1.0).abs() < 1e-3,
        "in-phase {} vs {}",
        a_sin,
        expect_sin
    );
    assert!(
        (a_cos / expect_cos - 1.0).abs() < 1e-3,
        "quadrature {} vs {}",
        a_cos,
        expect_cos
    );
}

/// Central differences of the right-hand side against the analytic Jacobian and `df/dt`,
/// in every ball mode and across the pressure range, with and without release of dissolved
/// air (below and above its saturation pressure, free air below and above equilibrium).
#[test]
fn analytic_jacobian_matches_finite_differences() {
    let literal = Params::default();
    let releasing = Params {
        oil_air_solubility: 0.09,
        oil_air_content: 0.003,
        oil_air_reference_pressure: 501_325.0,
        plunger_bore_depth: 40e-3,
        ..Params::default()
    };
    let op = baseline();
    let excitation = Excitation::Sine {
        amplitude: 0.2e-3,
        omega: 2.0 * PI * 100.0,
    };
    for (p, airs) in [(&literal, [0.001, 0.001]), (&releasing, [0.0035, 0.02])] {
        for &mode in &[BallMode::Free, BallMode::Seated, BallMode::AtStop] {
            for &(pressure, lift, speed) in &[
                (2e3, 1e-4, 0.3),
                (8e4, 3e-4, 0.1),
                (4.9e5, 2e-4, -0.5),
                (3e6, 4e-4, 1.0),
                (2e7, 5e-5, 0.0),
                // Near the seat, where the squeeze film dominates: closing (the full film)
                // and opening (suction bounded by cavitation).
                (4.5e5, 2e-6, -0.02),
                (4.5e5, 2e-6, 0.02),
                (1e5, 1e-5, 0.3),
            ] {
                for &air in &airs {
                    check_jacobian(p, op, excitation, mode, pressure, lift, speed, air);
                }
            }
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn check_jacobian(
    p: &Params,
    op: Operating,
    excitation: Excitation,
    mode: BallMode,
    pressure: f64,
    lift: f64,
    speed: f64,
    air: f64,
) {
    let sys = Tensioner {
        coef: Coefficients::new(p, op.temperature),
        excitation,
        supply_p: op.supply_p,
        mode,
    };
    let y = SVector::<f64, 4>::new((pressure / 1e5f64).ln(), lift, speed, air);
    let t = 1.3e-3;
    let (jac, dfdt) = sys.jacobian(t, &y);
    let scale = [1e-6, 1e-9, 1e-6, 1e-8];
    for j in 0..4 {
        let mut hi = y;
        let mut lo = y;
        hi[j] += scale[j];
        lo[j] -= scale[j];
        let fd = (sys.rhs(t, &hi) - sys.rhs(t, &lo)) / (2.0 * scale[j]);
        for i in 0..4 {
            let tol = 1e-5 * (jac[(i, j)].abs() + fd[i].abs()) + 1e-9;
            assert!(
                (fd[i] - jac[(i, j)]).abs() <= tol,
                "mode {:?} p {} air {} d f{}/d y{}: fd {} analytic {}",
                mode,
                pressure,
                air,
                i,
                j,
                fd[i],
                jac[(i, j)]
            );
        }
    }
    let dt = 1e-9;
    let fd_t = (sys.rhs(t + dt, &y) - sys.rhs(t - dt, &y)) / (2.0 * dt);
    for i in 0..4 {
        let tol = 1e-5 * (dfdt[i].abs() + fd_t[i].abs()) + 1e-6;
        assert!(
            (fd_t[i] - dfdt[i]).abs() <= tol,
            "df{}/dt: fd {} analytic {}",
            i,
            fd_t[i],
            dfdt[i]
        );
    }
}

#[test]
fn baseline_rig_reaches_a_periodic_cycle_that_dissipates() {
    let r = rig::run(&Params::default(), baseline(), &RigSettings::default()).unwrap();
    assert!(r.periodic, "not periodic after {} cycles", r.cycles);
    assert!(r.cycles <= 10, "took {} cycles", r.cycles);
    let m = r.metrics;
    // The loop closes: the last sample repeats the first within the periodicity tolerance.
    let (first, last) = (r.loop_samples[0], *r.loop_samples.last().unwrap());
    assert!(
        (first.force - last.force).abs() < 1e-3 * m.peak_force,
        "{} vs {}",
        first.force,
        last.force
    );
    assert!(m.energy > 0.0, "a damper absorbs energy: {}", m.energy);
    // The energy cannot exceed the rectangle the loop is drawn in.
    assert!(m.energy < (m.peak_force - m.min_force) * 2.0 * r.settings.amplitude);
    assert!(m.peak_force > Params::default().spring_f0 + 200.0);
    assert!(m.min_pressure > 0.0 && m.max_ball_lift <= Params::default().cv_x_max);
    assert!(
        m.min_check_valve_flow < 0.0,
        "reverse flow while the ball closes"
    );
}

#[test]
fn rig_converges_as_the_tolerance_tightens() {
    let run = |tol: f64| {
        let s = RigSettings {
            solver_tolerance: tol,
            periodic_tolerance: 1e-7,
            ..RigSettings::default()
        };
        rig::run(&Params::default(), baseline(), &s)
            .unwrap()
            .metrics
    };
    let reference = run(1e-10);
    let mut last = f64::INFINITY;
    for &tol in &[1e-5, 1e-6, 1e-7, 1e-8] {
        let m = run(tol);
        let err = ((m.peak_force - reference.peak_force) / reference.peak_force)
            .abs()
            .max(((m.energy - reference.energy) / reference.energy).abs());
        assert!(
            err < 50.0 * tol,
            "tolerance {}: relative error {}",
            tol,
            err
        );
        assert!(
            err <= last * 1.5,
            "tolerance {}: error {} did not fall (previous {})",
            tol,
            err,
            last
        );
        last = err;
    }
}

#[test]
fn pressure_stays_positive_and_finite_when_refill_cannot_keep_up() {
    // Dry supply (the lowest admissible, 1 kPa absolute), large fast stroke: the chamber is
    // pulled far below ambient pressure.
    let p = Params {
        oil_air_content: 1e-4,
        ..Params::default()
    };
    for &(supply, freq, amp) in &[
        (1.0e3, 400.0, 0.5e-3),
        (501_325.0, 1000.0, 1e-3),
        (101_325.0, 50.0, 1e-3),
    ] {
        let op = Operating {
            supply_p: supply,
            temperature: 373.15,
        };
        let s = RigSettings {
            amplitude: amp,
            frequency: freq,
            max_cycles: 30,
            ..RigSettings::default()
        };
        let r = rig::run(&p, op, &s).unwrap();
        for c in &r.history {
            assert!(
                c.min_pressure > 0.0 && c.peak_pressure.is_finite(),
                "{:?}",
                c
            );
            assert!(c.peak_force.is_finite() && c.energy.is_finite());
        }
    }
}

/// Released air is a slow state; the rig extrapolates it to the periodic cycle. The result must
/// be the one a plain long run reaches, and released air must cost force.
#[test]
fn released_air_extrapolation_matches_a_long_run() {
    let p = Params {
        plunger_r: 6.9e-3,
        plunger_bore_depth: 58e-3,
        oil_air_reference_pressure: 501_325.0,
        oil_air_solubility: 0.09,
        oil_air_release_time: 0.01,
        oil_air_absorption_time: 0.05,
        ..Params::default()
    };
    let settings = RigSettings {
        frequency: 400.0,
        periodic_tolerance: 1e-7,
        solver_tolerance: 1e-8,
        ..RigSettings::default()
    };
    let fast = rig::run(&p, baseline(), &settings).unwrap();
    assert!(fast.periodic);
    let no_release = rig::run(
        &Params {
            oil_air_solubility: 0.0,
            ..p.clone()
        },
        baseline(),
        &settings,
    )
    .unwrap();
    assert!(
        fast.metrics.peak_force < no_release.metrics.peak_force,
        "{} vs {}",
        fast.metrics.peak_force,
        no_release.metrics.peak_force
    );

    // The long run: 300 cycles = 15 absorption time constants.
    let w = 2.0 * PI * settings.frequency;
    let mut sim = Simulation::new(
        &p,
        baseline(),
        Excitation::Sine {
            amplitude: settings.amplitude,
            omega: w,
        },
        0.0,
        1e-8,
    )
    .unwrap();
    sim.set_max_step(1.0 / settings.frequency / settings.min_steps_per_cycle);
    let period = 1.0 / settings.frequency;
    sim.advance_to(300.0 * period).unwrap();
    // Like the rig's metrics: the largest free air and force over the cycle's samples.
    let mut long_air = sim.free_air();
    let mut peak = f64::NEG_INFINITY;
    for k in 1..=400 {
        sim.advance_to(300.0 * period + period * k as f64 / 400.0)
            .unwrap();
        peak = peak.max(sim.outputs().force);
        long_air = long_air.max(sim.free_air());
    }
    assert!(
        long_air > p.oil_air_content * 1.02,
        "air is released: {}",
        long_air
    );
    assert!(
        (fast.metrics.max_free_air / long_air - 1.0).abs() < 1e-4,
        "free air: long run {} vs extrapolated {}",
        long_air,
        fast.metrics.max_free_air
    );
    assert!(
        (peak / fast.metrics.peak_force - 1.0).abs() < 2e-3,
        "peak force: long run {} vs extrapolated {}",
        peak,
        fast.metrics.peak_force
    );
}

/// With the plunger held still, leakage drains the chamber and the check valve refills it. The
/// squeeze film between ball and seat damps the ball so hard near its seat that it settles at
/// the lift where the inflow equals the leakage: rest is a steady state, with no events. (With
/// Eq. (2)'s damping alone the ball cycles, about 540 lift-offs and seatings per second:
/// docs/physics.md.)
#[test]
fn at_rest_the_ball_settles_where_inflow_equals_leakage() {
    let mut sim = Simulation::new(
        &Params::default(),
        baseline(),
        Excitation::at_rest(0.0),
        0.0,
        1e-6,
    )
    .unwrap();
    sim.advance_to(0.1).unwrap();
    let events = sim.stats().events;
    let first = sim.outputs();
    for k in 1..=100 {
        sim.advance_to(0.1 + 1e-3 * k as f64).unwrap();
        let o = sim.outputs();
        assert!(
            (o.ball_lift / first.ball_lift - 1.0).abs() < 1e-6
                && (o.pressure / first.pressure - 1.0).abs() < 1e-9,
            "not steady at t = {}: lift {} vs {}, p {} vs {}",
            sim.time(),
            o.ball_lift,
            first.ball_lift,
            o.pressure,
            first.pressure
        );
    }
    assert_eq!(sim.stats().events, events, "events while at rest");
    let o = sim.outputs();
    assert!(
        o.ball_lift > 1e-6 && o.ball_lift < 1e-4,
        "lift {}",
        o.ball_lift
    );
    assert!(
        (o.check_valve_flow / o.leakage_flow - 1.0).abs() < 1e-6,
        "inflow {} vs leakage {}",
        o.check_valve_flow,
        o.leakage_flow
    );
    // The pressure difference holds the ball against its spring: about F0 / A_B below supply.
    let p = Params::default();
    let a_b = PI * 0.25 * p.cv_d_seat * p.cv_d_seat;
    let dp = baseline().supply_p - o.pressure;
    let spring = p.cv_f0 + p.cv_k * o.ball_lift;
    assert!(
        (dp * a_b / spring - 1.0).abs() < 1e-3,
        "{} vs {}",
        dp * a_b,
        spring
    );
}

/// Slow strokes are quasi-static: from 0.1 Hz up the rig reaches its periodic cycle in a few
/// cycles and a few hundred steps (with Eq. (2)'s damping alone, 1 Hz ran 400 cycles and
/// 8 million steps without becoming periodic).
#[test]
fn slow_strokes_reach_a_periodic_cycle_quickly() {
    for f in [0.1, 1.0, 10.0] {
        let settings = RigSettings {
            frequency: f,
            ..RigSettings::default()
        };
        let r = rig::run(&Params::default(), baseline(), &settings).unwrap();
        assert!(r.periodic, "{} Hz not periodic", f);
        assert!(r.cycles <= 6, "{} Hz: {} cycles", f, r.cycles);
        assert!(r.stats.steps < 5000, "{} Hz: {} steps", f, r.stats.steps);
    }
}

/// A run that cannot finish within its step budget stops with a message that says so, and
/// every cycle it finishes is reported as it goes.
#[test]
fn the_rig_stops_at_its_step_budget_and_reports_each_cycle() {
    let settings = RigSettings {
        max_steps: 300,
        ..RigSettings::default()
    };
    let mut seen = Vec::new();
    let err = rig::run_observed(&Params::default(), baseline(), &settings, &mut |n, m| {
        seen.push((n, m.peak_force))
    })
    .unwrap_err();
    assert!(matches!(err, rig::RigError::Budget(_)), "{:?}", err);
    let text = err.to_string();
    assert!(
        text.contains("300 integrator steps") && text.contains("budget"),
        "{}",
        text
    );
    // The baseline takes about 150 steps a cycle: one or two cycles were reported first.
    assert!(!seen.is_empty() && seen.iter().enumerate().all(|(i, &(n, _))| n == i + 1));
    // With the default budget the same run is periodic and reports every cycle.
    let mut count = 0;
    let r = rig::run_observed(
        &Params::default(),
        baseline(),
        &RigSettings::default(),
        &mut |_, _| count += 1,
    )
    .unwrap();
    assert!(r.periodic && count == r.cycles);
}

/// A small seeded generator (splitmix64) for the states of the bit-identity test: the same
/// states on every run and every machine, without a dependency.
struct Seeded(u64);

impl Seeded {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Log-uniform in `[lo, hi)`.
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.uniform(lo.ln(), hi.ln()).exp()
    }

    /// Uniform in `0..n`.
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// `a` and `b` equal bit for bit, component by component.
fn assert_bits<const N: usize>(a: &SVector<f64, N>, b: &SVector<f64, N>, what: &str) {
    for i in 0..N {
        assert!(
            a[i].to_bits() == b[i].to_bits(),
            "{}: component {}: rhs {:e} vs rhs_and_jacobian {:e}",
            what,
            i,
            a[i],
            b[i]
        );
    }
}

/// The parameter sets of the bit-identity test: every switch of the right-hand side (release
/// of dissolved air, relief valve, squeeze film, reverse flow) on and off.
fn switched_parameter_sets() -> Vec<Params> {
    let mut sets = Vec::new();
    for &solubility in &[0.0, 0.09] {
        for &relief in &[0.0, 1.0] {
            for &squeeze in &[0.0, 1.0] {
                for &reverse in &[0.0, 1.0] {
                    sets.push(Params {
                        oil_air_solubility: solubility,
                        oil_air_content: 0.003,
                        // Saturated at 0.3 MPa: the sampled pressures fall below and above it.
                        oil_air_saturation_pressure: 3.0e5,
                        relief_enabled: relief,
                        relief_p_crack: 5.0e6,
                        cv_squeeze_film: squeeze,
                        cv_reverse_flow: reverse,
                        ..Params::default()
                    });
                }
            }
        }
    }
    sets
}

/// A random hydraulic state `[ln(p / P_REF), x, w, r]` across the pressure range (1 kPa to
/// 30 MPa), lifts from slightly below the seat to the stop, both directions of the ball, and
/// free air below and above the supply's.
fn random_hydraulic_state(rng: &mut Seeded, x_max: f64) -> SVector<f64, 4> {
    let p = rng.log_uniform(1e3, 3e7);
    let x = match rng.below(3) {
        0 => rng.uniform(-0.05, 1.0) * x_max,
        1 => rng.log_uniform(1e-9, 1e-5),
        _ => x_max,
    };
    let w = match rng.below(3) {
        0 => rng.uniform(-1.0, 1.0),
        1 => 0.0,
        _ => rng.uniform(-1e-3, 1e-3),
    };
    let r = match rng.below(3) {
        0 => rng.uniform(0.0, 0.03),
        // The supply's free air: no excess to release or absorb.
        1 => 0.003,
        _ => rng.log_uniform(1e-6, 1e-3),
    };
    SVector::<f64, 4>::new((p / 1e5f64).ln(), x, w, r)
}

/// The right-hand side without the Jacobian (the integrator's stages) and the one that comes
/// with it (the step's start) are the same numbers, bit for bit: over seeded random states in
/// every ball mode, with and without released air (pressures below and above saturation),
/// relief valve, squeeze film and reverse flow, for the displacement-driven tensioner under
/// both excitations and for the force-driven one.
#[test]
fn rhs_is_bit_identical_with_and_without_the_jacobian() {
    use hydraulic_tensioner::model::plunger_motion::{ForceDriven, HostForce};
    let mut rng = Seeded(0x5eed_0010);
    let modes = [BallMode::Seated, BallMode::Free, BallMode::AtStop];
    let mut releasing = 0;
    for p in switched_parameter_sets() {
        for _ in 0..400 {
            let temperature = rng.uniform(300.0, 400.0);
            let coef = Coefficients::new(&p, temperature);
            let excitation = if rng.below(2) == 0 {
                Excitation::Sine {
                    amplitude: rng.uniform(0.0, 0.3e-3),
                    omega: 2.0 * PI * rng.uniform(10.0, 500.0),
                }
            } else {
                Excitation::Polynomial {
                    t0: 0.0,
                    s0: rng.uniform(-0.3e-3, 0.3e-3),
                    v0: rng.uniform(-0.2, 0.2),
                    a0: rng.uniform(-100.0, 100.0),
                }
            };
            let sys = Tensioner {
                coef,
                excitation,
                supply_p: rng.uniform(1e5, 1e6),
                mode: modes[rng.below(3) as usize],
            };
            let y = random_hydraulic_state(&mut rng, p.cv_x_max);
            if coef.release.is_some() {
                releasing += 1;
            }
            let t = rng.uniform(0.0, 2e-3);
            let what = format!("{:?} at y = {:?}, t = {}", sys.mode, y, t);
            let (with_jacobian, _, _) = sys.rhs_and_jacobian(t, &y);
            assert_bits(&sys.rhs(t, &y), &with_jacobian, &what);
            assert_bits(&sys.rhs_and_integrand(t, &y).0, &with_jacobian, &what);

            let s = rng.uniform(-0.3e-3, 0.3e-3);
            let v = rng.uniform(-0.3, 0.3);
            let driven = ForceDriven {
                tensioner: sys,
                mass: rng.log_uniform(0.01, 1.0),
                host: HostForce {
                    t0: 0.0,
                    s0: s,
                    v0: v,
                    f0: rng.uniform(0.0, 2000.0),
                    df_dt: rng.uniform(-1e5, 1e5),
                    df_ds: rng.uniform(-1e6, 0.0),
                    df_dv: rng.uniform(-50.0, 0.0),
                },
            };
            let mut yd = driven.initial_state(s, v);
            yd.fixed_rows_mut::<4>(0).copy_from(&y);
            let (with_jacobian, _, _) = driven.rhs_and_jacobian(t, &yd);
            assert_bits(&driven.rhs(t, &yd), &with_jacobian, &what);
            assert_bits(&driven.rhs_and_integrand(t, &yd).0, &with_jacobian, &what);
        }
    }
    assert!(releasing > 0, "some states release air");
}
