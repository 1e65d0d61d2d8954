//! One communication step of an instance, the parts that are not the instance's bookkeeping:
//! the plant it integrates ([`start_simulation`]), the inputs handed over ([`apply_inputs`]),
//! the checks of a prescribed motion before it runs ([`check_motion`]) and of a force-driven
//! one after ([`check_force_driven_motion`]), the integration within its budget
//! ([`advance`]), and the step's Jacobian ([`StepJacobian`]).

use super::inputs::Inputs;
use super::instance::Core;
use crate::force_driven::ForceDrivenSimulation;
use crate::model::tensioner::N;
use crate::model::{chamber, plunger, Excitation, Outputs};
use crate::plant::Plant;
use crate::simulation::Simulation;
use crate::solver::{Sensitivity, StepOutcome};
use crate::variables::{self, vr, Params};
use serde::{Deserialize, Serialize};

/// The Jacobian of the last communication step from `t` to `t + h` with respect to the
/// inputs it held, `plunger.s` and `plunger.v` at `t` (docs/solver.md, "The communication
/// step's Jacobian" and "The mean force over a communication step"): the outputs
/// `plunger.dF_ds`, `plunger.dF_dv`, `chamber.dp_ds`, `chamber.dp_dv`, `plunger.dFMean_ds`,
/// `plunger.dFMean_dv`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepJacobian {
    /// `d plunger.F(t+h) / d plunger.s(t)` (N/m).
    pub df_ds: f64,
    /// `d plunger.F(t+h) / d plunger.v(t)` (N s/m).
    pub df_dv: f64,
    /// `d chamber.p(t+h) / d plunger.s(t)` (Pa/m).
    pub dp_ds: f64,
    /// `d chamber.p(t+h) / d plunger.v(t)` (Pa s/m).
    pub dp_dv: f64,
    /// `d plunger.FMean / d plunger.s(t)` (N/m).
    pub df_mean_ds: f64,
    /// `d plunger.FMean / d plunger.v(t)` (N s/m).
    pub df_mean_dv: f64,
}

impl StepJacobian {
    /// A step of length `tau` with the sensitivities of the chamber pressure at its end,
    /// `dp_ds`, `dp_dv`, and of its mean over the step, `dpm_ds`, `dpm_dv`: the spring's direct
    /// terms (`F = F0 + k s(t+h) + (p - p_a) A`, `s(t+h) = s + v tau + ...`; the mean stroke
    /// `s + v tau/2 + ...`) plus the pressure's.
    pub fn of_step(
        params: &Params,
        tau: f64,
        dp_ds: f64,
        dp_dv: f64,
        dpm_ds: f64,
        dpm_dv: f64,
    ) -> Self {
        let area = plunger::area(params.plunger_r);
        StepJacobian {
            df_ds: params.spring_k + area * dp_ds,
            df_dv: params.spring_k * tau + area * dp_dv,
            dp_ds,
            dp_dv,
            df_mean_ds: params.spring_k + area * dpm_ds,
            df_mean_dv: params.spring_k * 0.5 * tau + area * dpm_dv,
        }
    }

    /// While `stepJacobian.enabled` is false: not computed, zero.
    pub const OFF: StepJacobian = StepJacobian {
        df_ds: 0.0,
        df_dv: 0.0,
        dp_ds: 0.0,
        dp_dv: 0.0,
        df_mean_ds: 0.0,
        df_mean_dv: 0.0,
    };

    /// Before the first step: the limit of a step of zero length.
    pub fn before_first_step(params: &Params) -> Self {
        Self::of_step(params, 0.0, 0.0, 0.0, 0.0, 0.0)
    }

    /// The output with value reference `r`, if it is one of these.
    pub fn by_vr(&self, r: u32) -> Option<f64> {
        Some(match r {
            vr::PLUNGER_DF_DS => self.df_ds,
            vr::PLUNGER_DF_DV => self.df_dv,
            vr::CHAMBER_DP_DS => self.dp_ds,
            vr::CHAMBER_DP_DV => self.dp_dv,
            vr::PLUNGER_DFMEAN_DS => self.df_mean_ds,
            vr::PLUNGER_DFMEAN_DV => self.df_mean_dv,
            _ => return None,
        })
    }

    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.df_ds,
            self.df_dv,
            self.dp_ds,
            self.dp_dv,
            self.df_mean_ds,
            self.df_mean_dv,
        ]
        .iter()
        .all(|x| x.is_finite())
    }
}

/// What a refused motion usually means when a host is coupled to the FMU, and what to try:
/// a stroke or velocity far out of range comes from a coupled host gone unstable, most often
/// an explicit coupling whose step does not resolve the body's oscillation on the oil column.
/// Names the column's present stiffness `k = spring.k + A^2 E_Res / V` and the largest stable
/// explicit step `2 sqrt(m / k)` for a 0.1 kg body (a centred difference of a mass on a spring).
pub(super) fn coupling_hint(params: &Params, o: &Outputs) -> String {
    let area = plunger::area(params.plunger_r);
    let k = params.spring_k + area * area * o.bulk_modulus / o.volume;
    format!(
        "; if a coupled host produced this motion, it has probably gone numerically unstable: \
         the oil column is now a spring of {:.3e} N/m, so an explicit coupling of a body of \
         reduced mass m is stable only for communication steps below about 2 sqrt(m / k) \
         ({:.1e} s for 0.1 kg): use shorter steps, or couple implicitly with the step \
         Jacobian (stepJacobian.enabled = true, outputs plunger.dF_ds and plunger.dF_dv; \
         docs/coupling.md)",
        k,
        2.0 * (0.1 / k).sqrt()
    )
}

/// The plunger motion over a step of length `h` from `inputs` with acceleration `a0`:
/// `Err` if the stroke reaches a non-positive chamber volume anywhere on it, or if the stroke
/// or the velocity leave their input ranges (the values at the step's end become the inputs,
/// and an FMU state holding them must deserialize again).
pub(super) fn check_motion(
    params: &Params,
    inputs: &Inputs,
    a0: f64,
    h: f64,
) -> Result<(), String> {
    let s_at = |tau: f64| inputs.s() + tau * (inputs.v() + 0.5 * a0 * tau);
    let mut s_max = inputs.s().max(s_at(h));
    let mut s_min = inputs.s().min(s_at(h));
    if a0 != 0.0 {
        let vertex = -inputs.v() / a0;
        if vertex > 0.0 && vertex < h {
            s_max = s_max.max(s_at(vertex));
            s_min = s_min.min(s_at(vertex));
        }
    }
    let held = || {
        format!(
            "over this step the held motion (plunger.v = {} m/s, acceleration {} m/s2) reaches",
            inputs.v(),
            a0
        )
    };
    chamber::check_stroke(params, s_max).map_err(|e| format!("{} {}", held(), e))?;
    for (r, value) in [
        (vr::PLUNGER_S, s_min),
        (vr::PLUNGER_S, s_max),
        (vr::PLUNGER_V, inputs.v() + a0 * h),
    ] {
        if let Some(var) = variables::by_vr(r) {
            var.range
                .check(value)
                .map_err(|reason| format!("{} {}: {}", held(), var.name, reason))?;
        }
    }
    Ok(())
}

/// Hands the inputs to `plant` for the coming step: the operating point, and the motion
/// (prescribed) or the host's force (force-driven) from its current time on, the latter with
/// the time rate `f_rate` of `plunger.FExt`.
pub(super) fn apply_inputs(
    plant: &mut Plant,
    inputs: &Inputs,
    a0: f64,
    f_rate: f64,
) -> Result<Option<Excitation>, String> {
    plant
        .set_operating(inputs.operating())
        .map_err(|e| e.to_string())?;
    Ok(match plant {
        Plant::Prescribed(sim) => {
            let excitation = Excitation::Polynomial {
                t0: sim.time(),
                s0: inputs.s(),
                v0: inputs.v(),
                a0,
            };
            sim.set_excitation(excitation);
            Some(excitation)
        }
        Plant::ForceDriven(sim) => {
            let host = inputs.host_force(sim.time(), sim.stroke(), sim.velocity(), f_rate);
            sim.set_host_force(host);
            None
        }
    })
}

/// The start state from the current parameters and inputs.
pub(super) fn start_simulation(core: &Core) -> Result<Plant, String> {
    let params = &core.params;
    chamber::check_stroke(params, core.inputs.s())?;
    let t0 = core.experiment.start_time;
    let (s0, v0) = (core.inputs.s(), core.inputs.v());
    let operating = core.inputs.operating();
    let tolerance = core.experiment.tolerance;
    if Params::flag(params.plunger_force_driven) {
        if Params::flag(params.step_jacobian_enabled) {
            return Err("stepJacobian.enabled and plunger.forceDriven are both true: the step Jacobian describes the response to a prescribed stroke, which a force-driven plunger does not have; a force-driven host gives its own linearisation in plunger.dFExt_ds and plunger.dFExt_dv instead".into());
        }
        let sim = ForceDrivenSimulation::new(params, operating, s0, v0, t0, tolerance)
            .map_err(|e| e.to_string())?;
        return Ok(Plant::ForceDriven(sim));
    }
    let excitation = Excitation::Polynomial {
        t0,
        s0,
        v0,
        a0: 0.0,
    };
    let sim =
        Simulation::new(params, operating, excitation, t0, tolerance).map_err(|e| e.to_string())?;
    Ok(Plant::Prescribed(sim))
}

/// Most integrator steps (accepted and rejected) one `fmi2DoStep` may take: about a second
/// of computing. It bounds the time an importer waits on a single call (a communication step
/// of 1e300 s at rest would otherwise never return, the check ball chattering on its seat
/// some 500 times a second with the start values); the usual 1e-6 to 1e-3 s steps take
/// a few at most. Deterministic, unlike a clock.
pub const MAX_INTEGRATOR_STEPS_PER_DO_STEP: u64 = 500_000;

/// Integrates `plant` to `t_end` within [`MAX_INTEGRATOR_STEPS_PER_DO_STEP`], adding to `q`
/// the integral of the chamber pressure (prescribed motion) or of the force on the guide
/// (force-driven), raising `f_max` to the largest force at the integrator's steps, and
/// carrying the state's sensitivity `sens` to the step's held stroke and velocity if there is
/// one (prescribed motion only).
pub(super) fn advance(
    plant: &mut Plant,
    t_end: f64,
    q: &mut f64,
    mut sens: Option<&mut Sensitivity<N, 2>>,
    f_max: &mut f64,
) -> Result<(), String> {
    let work = |p: &Plant| p.stats().steps + p.stats().rejected;
    let start = work(plant);
    while plant.time() < t_end {
        let step = match (&mut *plant, sens.as_mut()) {
            (Plant::Prescribed(sim), Some(sens)) => sim.step_with_sensitivity(t_end, q, sens),
            (Plant::Prescribed(sim), None) => sim.step_with_quadrature(t_end, q),
            (Plant::ForceDriven(sim), _) => sim.step_with_quadrature(t_end, q),
        };
        let outcome = step.map_err(|e| e.to_string())?;
        *f_max = f_max.max(plant.force());
        if outcome == StepOutcome::StopReached {
            break;
        }
        if work(plant) - start >= MAX_INTEGRATOR_STEPS_PER_DO_STEP {
            return Err(format!(
                "the communication step needs more than {} integrator steps (reached t = {} s); use shorter communication steps",
                MAX_INTEGRATOR_STEPS_PER_DO_STEP,
                plant.time()
            ));
        }
    }
    Ok(())
}

/// A force-driven plunger must stay where an FMU state can hold it: its stroke and velocity
/// within the ranges of `plunger.s` and `plunger.v`, its chamber not crushed. Leaving them
/// means the host's force has gone far beyond a tensioner's (a diverging host).
pub(super) fn check_force_driven_motion(plant: &Plant) -> Result<(), String> {
    let sim = match plant {
        Plant::ForceDriven(sim) => sim,
        Plant::Prescribed(_) => return Ok(()),
    };
    let hint = "; the host's force (plunger.FExt) has driven the plunger out of a tensioner's working range: check its sign (positive pushes the plunger in) and magnitude, and the host's stability";
    for (r, value) in [
        (vr::PLUNGER_S, sim.stroke()),
        (vr::PLUNGER_V, sim.velocity()),
    ] {
        if let Some(var) = variables::by_vr(r) {
            var.range.check(value).map_err(|reason| {
                format!(
                    "the plunger left the range of {}: {}{}",
                    var.name, reason, hint
                )
            })?;
        }
    }
    chamber::check_stroke(sim.params(), sim.stroke()).map_err(|e| format!("{}{}", e, hint))
}
