//! The leak-down test, the standard acceptance test of a hydraulic tensioner: a constant force
//! on the plunger, from the installed position, and the time the plunger takes to travel a
//! given stroke as the chamber's oil leaks out through the plunger gap.
//!
//! The rig integrates the plunger's motion itself here (its mass, the spring and the oil,
//! [`crate::force_driven`]), with the supply on (the check valve can refill the chamber) or
//! off (the feed at ambient pressure). After a short transient (the load compressing the oil,
//! the plunger ringing on its column) the plunger creeps at the speed at which the gap lets
//! the oil out: with the ball seated, the chamber pressure carries the load,
//! `p - p_a = (F - F_0 - k s) / A`, and the laminar leakage of Eq. (7),
//! `Q = g (p - p_a)`, sets the bleed-down rate `v = Q / A = g (F - F_0 - k s) / A^2`
//! ([`LeakdownResult::predicted_rate`]), which the run reproduces (tests).

use crate::force_driven::ForceDrivenSimulation;
use crate::model::plunger_motion::HostForce;
use crate::model::{chamber, plunger, Coefficients, Operating};
use crate::rig::RigError;
use crate::solver::StepOutcome;
use crate::variables::Params;
use serde::Serialize;

/// What a leak-down test does.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LeakdownSettings {
    /// Constant force on the plunger, pushing it into the housing (N).
    pub force: f64,
    /// Mass moved with the plunger (kg): the plunger and the test's load carrier.
    pub mass: f64,
    /// Supply on (the operating point's supply pressure at the check valve) or off (ambient).
    pub supply: bool,
    /// Stroke travelled before the timed travel starts (m): the transient and any air are left
    /// out of the timing, as the test does.
    pub after: f64,
    /// The timed travel (m).
    pub travel: f64,
    /// The test gives up after this time (s).
    pub max_time: f64,
    /// Relative tolerance of the integrator.
    pub solver_tolerance: f64,
    /// Integrator steps the whole test may take.
    pub max_steps: u64,
}

impl Default for LeakdownSettings {
    /// 200 N (four times the force at rest of Table 1's tensioner) on a 10 g plunger with the
    /// supply on, 0.1 mm of travel before a timed 1 mm.
    fn default() -> Self {
        LeakdownSettings {
            force: 200.0,
            mass: 0.01,
            supply: true,
            after: 0.1e-3,
            travel: 1.0e-3,
            max_time: 600.0,
            solver_tolerance: 1e-6,
            max_steps: 2_000_000,
        }
    }
}

/// One recorded point of the test.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LeakdownSample {
    /// Time from the start (s).
    pub t: f64,
    /// Stroke from the installed position (m).
    pub stroke: f64,
    /// Velocity (m/s).
    pub velocity: f64,
    /// Force of the tensioner on the load (N).
    pub force: f64,
    /// Chamber pressure, absolute (Pa).
    pub pressure: f64,
    /// Leakage flow (m3/s).
    pub leakage_flow: f64,
    /// Check-valve flow into the chamber (m3/s).
    pub check_valve_flow: f64,
}

/// Why the test stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum LeakdownEnd {
    /// The timed travel was completed.
    Travelled,
    /// The plunger came within 5 % of the chamber's end (its volume nearly gone) first.
    Bottomed,
    /// `max_time` passed first.
    TimeLimit,
    /// The force is below what the tensioner pushes at rest: the plunger moves out, not in.
    Extends,
}

/// The result of a leak-down test.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LeakdownResult {
    /// The settings it ran with.
    pub settings: LeakdownSettings,
    /// Supply pressure at the check valve (Pa absolute): the operating point's, or ambient.
    pub supply_p: f64,
    /// The stroke at which the timing starts and ends (m).
    pub timed_from: f64,
    /// The stroke at which the timing ends (m).
    pub timed_to: f64,
    /// Time at which the plunger passed `timed_from` (s).
    pub start_time: Option<f64>,
    /// The leak-down time: from `timed_from` to `timed_to` (s).
    pub leakdown_time: Option<f64>,
    /// The bleed-down rate, `travel / leakdown_time` (m/s).
    pub bleed_rate: Option<f64>,
    /// The rate Eq. (7) predicts at the middle of the timed travel, `g (F - F_0 - k s) / A^2`
    /// (m/s), for the ball seated and no relief flow.
    pub predicted_rate: f64,
    /// Chamber pressure at the middle of the timed travel (Pa absolute), if reached.
    pub timed_pressure: Option<f64>,
    /// Why it stopped.
    pub end: LeakdownEnd,
    /// Every integrator step's end.
    pub samples: Vec<LeakdownSample>,
    /// Integrator steps taken.
    pub steps: u64,
}

/// The leak-down test on the tensioner `params` at `operating`: a plunger of `settings.mass`
/// under `settings.force`, from rest at the installed position (`plunger.s = 0`), the
/// chamber at the supply pressure.
pub fn run(
    params: &Params,
    operating: Operating,
    settings: &LeakdownSettings,
) -> Result<LeakdownResult, RigError> {
    check(settings)?;
    let mut params = params.clone();
    params.plunger_m = settings.mass;
    let supply_p = if settings.supply {
        operating.supply_p
    } else {
        params.ambient_p
    };
    let operating = Operating {
        supply_p,
        ..operating
    };
    let timed_from = settings.after;
    let timed_to = settings.after + settings.travel;
    let crush = params.chamber_v0 / plunger::area(params.plunger_r);
    if timed_to >= 0.95 * crush {
        return Err(RigError::Setting(format!(
            "the timed travel ends at {} m, beyond 95 % of the chamber's empty stroke {} m (chamber.V0 / (pi plunger.r^2))",
            timed_to, crush
        )));
    }
    chamber::check_stroke(&params, timed_to).map_err(RigError::Setting)?;
    let mut sim =
        ForceDrivenSimulation::new(&params, operating, 0.0, 0.0, 0.0, settings.solver_tolerance)
            .map_err(RigError::Param)?;
    let rest_force = sim.force();
    let c = Coefficients::new(&params, operating.temperature);
    let mid = 0.5 * (timed_from + timed_to);
    let predicted_rate =
        c.g_leak * (settings.force - c.spring_f0 - c.spring_k * mid) / (c.area * c.area);
    let mut result = LeakdownResult {
        settings: *settings,
        supply_p,
        timed_from,
        timed_to,
        start_time: None,
        leakdown_time: None,
        bleed_rate: None,
        predicted_rate,
        timed_pressure: None,
        end: LeakdownEnd::TimeLimit,
        samples: vec![sample(&sim)],
        steps: 0,
    };
    if settings.force <= rest_force {
        result.end = LeakdownEnd::Extends;
        return Ok(result);
    }
    sim.set_host_force(HostForce {
        f0: settings.force,
        ..HostForce::none(0.0, 0.0, 0.0)
    });
    let mut q = 0.0;
    loop {
        let before = *result.samples.last().expect("the start is recorded");
        let outcome = sim
            .step_with_quadrature(settings.max_time, &mut q)
            .map_err(RigError::Solver)?;
        let now = sample(&sim);
        result.samples.push(now);
        let crossing = |level: f64| -> Option<f64> {
            (before.stroke < level && now.stroke >= level).then(|| {
                before.t
                    + (level - before.stroke) / (now.stroke - before.stroke) * (now.t - before.t)
            })
        };
        if let Some(t) = crossing(timed_from) {
            result.start_time.get_or_insert(t);
        }
        if before.stroke < mid && now.stroke >= mid {
            let w = (mid - before.stroke) / (now.stroke - before.stroke);
            result.timed_pressure = Some(before.pressure + w * (now.pressure - before.pressure));
        }
        if let (Some(t0), Some(t1)) = (result.start_time, crossing(timed_to)) {
            result.leakdown_time = Some(t1 - t0);
            result.bleed_rate = Some(settings.travel / (t1 - t0));
            result.end = LeakdownEnd::Travelled;
            break;
        }
        if now.stroke >= 0.95 * crush {
            result.end = LeakdownEnd::Bottomed;
            break;
        }
        if outcome == StepOutcome::StopReached {
            break;
        }
        if sim.stats().steps >= settings.max_steps {
            return Err(RigError::Budget(format!(
                "the leak-down test used its {} integrator steps by t = {} s at a stroke of {} m; raise the step budget or shorten --max-time",
                settings.max_steps,
                sim.time(),
                sim.stroke()
            )));
        }
    }
    result.steps = sim.stats().steps;
    Ok(result)
}

fn sample(sim: &ForceDrivenSimulation) -> LeakdownSample {
    let o = sim.outputs();
    LeakdownSample {
        t: sim.time(),
        stroke: sim.stroke(),
        velocity: sim.velocity(),
        force: o.force,
        pressure: o.pressure,
        leakage_flow: o.leakage_flow,
        check_valve_flow: o.check_valve_flow,
    }
}

/// Checks the settings: every quantity finite and in its range, named in the error.
pub fn check(s: &LeakdownSettings) -> Result<(), RigError> {
    let bad = |what: &str, value: f64, range: &str| {
        Err(RigError::Setting(format!(
            "{} = {} is outside {}",
            what, value, range
        )))
    };
    if !(s.force.is_finite() && s.force > 0.0 && s.force <= 1e5) {
        return bad("force (N)", s.force, "(0, 1e5]");
    }
    if !(s.mass.is_finite() && s.mass > 0.0 && s.mass <= 1e3) {
        return bad("mass (kg)", s.mass, "(0, 1e3]");
    }
    if !(s.after.is_finite() && s.after >= 0.0 && s.after < 0.1) {
        return bad("travel before timing (m)", s.after, "[0, 0.1)");
    }
    if !(s.travel.is_finite() && s.travel > 0.0 && s.travel < 0.1) {
        return bad("timed travel (m)", s.travel, "(0, 0.1)");
    }
    if !(s.max_time.is_finite() && s.max_time > 0.0 && s.max_time <= 1e6) {
        return bad("time limit (s)", s.max_time, "(0, 1e6]");
    }
    if !(s.solver_tolerance > 0.0 && s.solver_tolerance < 1.0) {
        return bad("solver tolerance", s.solver_tolerance, "(0, 1)");
    }
    if s.max_steps == 0 {
        return Err(RigError::Setting(
            "the step budget must be at least 1".into(),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn operating() -> Operating {
        Operating {
            supply_p: 501_325.0,
            temperature: 373.15,
        }
    }

    /// Table 1's tensioner at 200 N: the timed bleed-down rate is Eq. (7)'s laminar leakage
    /// under the pressure that carries the load, and the pressure is that load over the area.
    #[test]
    fn bleed_rate_is_the_gap_leakage() {
        let params = Params::default();
        let r = run(&params, operating(), &LeakdownSettings::default()).unwrap();
        assert_eq!(r.end, LeakdownEnd::Travelled);
        let rate = r.bleed_rate.unwrap();
        assert!(
            (rate - r.predicted_rate).abs() < 2e-3 * r.predicted_rate,
            "{} vs {}",
            rate,
            r.predicted_rate
        );
        let area = plunger::area(params.plunger_r);
        let mid = 0.5 * (r.timed_from + r.timed_to);
        let carried = (200.0 - params.spring_f0 - params.spring_k * mid) / area;
        let p = r.timed_pressure.unwrap() - params.ambient_p;
        assert!((p - carried).abs() < 1e-3 * carried, "{} vs {}", p, carried);
    }

    /// The leak-down time scales as the cube of the gap (Eq. (7)); supply on or off makes no
    /// difference while the load holds the ball on its seat.
    #[test]
    fn time_goes_as_the_gap_cubed_and_ignores_the_supply() {
        let settings = LeakdownSettings::default();
        let mut narrow = Params::default();
        narrow.leakage_h *= 0.5;
        let wide = run(&Params::default(), operating(), &settings).unwrap();
        let slow = run(&narrow, operating(), &settings).unwrap();
        let ratio = slow.leakdown_time.unwrap() / wide.leakdown_time.unwrap();
        assert!((ratio - 8.0).abs() < 0.02 * 8.0, "ratio {}", ratio);
        let off = run(
            &Params::default(),
            operating(),
            &LeakdownSettings {
                supply: false,
                ..settings
            },
        )
        .unwrap();
        let t_on = wide.leakdown_time.unwrap();
        assert!((off.leakdown_time.unwrap() - t_on).abs() < 1e-3 * t_on);
    }

    /// A load below the force at rest does not leak the plunger down; a timed travel past the
    /// chamber's end and absurd settings are refused.
    #[test]
    fn refusals() {
        let params = Params::default();
        let light = LeakdownSettings {
            force: 30.0,
            ..LeakdownSettings::default()
        };
        assert_eq!(
            run(&params, operating(), &light).unwrap().end,
            LeakdownEnd::Extends
        );
        for s in [
            LeakdownSettings {
                travel: 5e-3,
                ..LeakdownSettings::default()
            },
            LeakdownSettings {
                force: f64::NAN,
                ..LeakdownSettings::default()
            },
            LeakdownSettings {
                mass: 0.0,
                ..LeakdownSettings::default()
            },
        ] {
            let e = run(&params, operating(), &s).unwrap_err();
            assert!(matches!(e, RigError::Setting(_)), "{}", e);
        }
    }
}
