//! The safe side of an FMU instance: what the C functions do once their pointers have become
//! slices. No raw pointer and no `unsafe` here.
//!
//! An [`Instance`] is its [`Logger`] (name, callback, enabled categories: kept by `fmi2Reset`)
//! plus a [`Core`]: everything `fmi2Reset` throws away and an FMU state saves. The core holds
//! the parameters and inputs as set, the experiment setup, the current communication point,
//! and after `fmi2ExitInitializationMode` the [`Simulation`] (model plus integrator, plain
//! data: a clone is a complete snapshot).
//!
//! Rules worth knowing (the C API docs in `exports.rs` repeat them per function):
//! - A rejected call (bad value, unknown reference, wrong state) changes nothing: a multi-value
//!   set is checked completely before anything is stored. Only a step whose integration fails
//!   moves the instance to `stepFailed`; `fmi2SetFMUstate` or `fmi2Reset` get it out again.
//! - Inputs over a communication step: `plunger.s = s0 + v0 tau (+ a0 tau^2 / 2)` with `s0`,
//!   `v0` the values of `plunger.s`, `plunger.v` at the start of the step and `a0` the first
//!   derivative of `plunger.v` from `fmi2SetRealInputDerivatives` (for this one step; 0 if not
//!   set). `supply.p` and `oil.T` are held. After the step `plunger.s` and `plunger.v` read
//!   back as that motion's values at the step's end, so an importer that sets them only now
//!   and then still gets a continuous stroke.
//! - Outputs are computed lazily: a set marks them stale and the next get recomputes them at
//!   the current time with the inputs now set (the force depends directly on the stroke).
//!   Before `fmi2ExitInitializationMode` they are those of the start state: chamber at supply
//!   pressure, ball seated.
//! - Time: each step ends exactly at `currentCommunicationPoint + communicationStepSize`
//!   (the integrator stops on it), after `currentCommunicationPoint` was checked against the
//!   instance's time; the instance therefore follows the importer's own time grid and cannot
//!   drift from it.

use super::logging::Logger;
use super::state::{self, State};
use super::types::{fmi2Boolean, fmi2False, fmi2Status, fmi2True};
use crate::force_driven::ForceDrivenSimulation;
use crate::model::plunger_motion::HostForce;
use crate::model::tensioner::{N, Z};
use crate::model::validity::Validity;
use crate::model::{chamber, plunger, BallMode, Excitation, Operating, Outputs};
use crate::model_description::DEFAULT_TOLERANCE;
use crate::plant::Plant;
use crate::simulation::Simulation;
use crate::solver::{Sensitivity, StepOutcome};
use crate::variables::{self, vr, Causality, Params, VarType, Variable};
use serde::{Deserialize, Serialize};

/// Relative tolerance of the match between `currentCommunicationPoint` and the instance time
/// (and of a step's end against the stop time). The instance re-anchors on the importer's
/// time at every step, so the two differ by a rounding or two at most; this leaves room for
/// importers that compute their time grid differently (`start + n h` against a running sum).
pub const TIME_RELATIVE_TOLERANCE: f64 = 1e-10;
/// Absolute floor of the time match (s), for times near zero.
pub const TIME_ABSOLUTE_TOLERANCE: f64 = 1e-13;

/// Whether two times are the same communication point (Reference-FMUs' `isClose`).
pub fn is_close(a: f64, b: f64) -> bool {
    let d = (a - b).abs();
    d <= TIME_ABSOLUTE_TOLERANCE || d <= TIME_RELATIVE_TOLERANCE * a.abs().max(b.abs())
}

/// Number of inputs: the rows of [`variables::INPUTS`].
pub const INPUT_COUNT: usize = variables::INPUTS.len();

/// Position of input `r` in [`variables::INPUTS`] (a compile-time error if it is not one).
const fn input_index(r: u32) -> usize {
    let mut i = 0;
    while i < INPUT_COUNT {
        if variables::INPUTS[i].vr == r {
            return i;
        }
        i += 1;
    }
    panic!("not an input of the variable table")
}

const S: usize = input_index(vr::PLUNGER_S);
const V: usize = input_index(vr::PLUNGER_V);
const SUPPLY_P: usize = input_index(vr::SUPPLY_P);
const OIL_T: usize = input_index(vr::OIL_T);
const FEXT: usize = input_index(vr::PLUNGER_FEXT);
const DFEXT_DS: usize = input_index(vr::PLUNGER_DFEXT_DS);
const DFEXT_DV: usize = input_index(vr::PLUNGER_DFEXT_DV);

/// The inputs as last set (or as extrapolated to the end of the last step), one value per
/// row of [`variables::INPUTS`], in its order: the table is the only map from value
/// references to inputs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    values: [f64; INPUT_COUNT],
}

impl Inputs {
    /// The start values of the variable table.
    pub fn start() -> Self {
        let mut values = [0.0; INPUT_COUNT];
        for (value, var) in values.iter_mut().zip(variables::INPUTS) {
            *value = var.start.unwrap_or(0.0);
        }
        Inputs { values }
    }

    /// The input with value reference `r`.
    pub fn get(&self, r: u32) -> Option<f64> {
        variables::INPUTS
            .iter()
            .position(|var| var.vr == r)
            .map(|i| self.values[i])
    }

    fn slot(&mut self, r: u32) -> Option<&mut f64> {
        let i = variables::INPUTS.iter().position(|var| var.vr == r)?;
        Some(&mut self.values[i])
    }

    /// `plunger.s` (m).
    pub fn s(&self) -> f64 {
        self.values[S]
    }

    /// `plunger.v` (m/s).
    pub fn v(&self) -> f64 {
        self.values[V]
    }

    /// Sets `plunger.s` and `plunger.v` (the motion at a step's end).
    fn set_motion(&mut self, s: f64, v: f64) {
        self.values[S] = s;
        self.values[V] = v;
    }

    /// Supply pressure and temperature.
    pub fn operating(&self) -> Operating {
        Operating {
            supply_p: self.values[SUPPLY_P],
            temperature: self.values[OIL_T],
        }
    }

    /// The host's force over a step from `t0` at stroke `s0`, velocity `v0`, its time rate
    /// `rate` (force-driven mode).
    fn host_force(&self, t0: f64, s0: f64, v0: f64, rate: f64) -> HostForce {
        HostForce {
            t0,
            s0,
            v0,
            f0: self.values[FEXT],
            df_dt: rate,
            df_ds: self.values[DFEXT_DS],
            df_dv: self.values[DFEXT_DV],
        }
    }
}

/// The output `r` of `o`, if it is one of the outputs at a time (the map from value
/// references to the model's outputs; the model knows no value references).
fn output_of(o: &Outputs, r: u32) -> Option<f64> {
    Some(match r {
        vr::PLUNGER_F => o.force,
        vr::CHAMBER_P => o.pressure,
        vr::LEAKAGE_Q => o.leakage_flow,
        vr::CHECK_VALVE_Q => o.check_valve_flow,
        vr::CHECK_VALVE_X => o.ball_lift,
        vr::CHECK_VALVE_V => o.ball_velocity,
        vr::RELIEF_Q => o.relief_flow,
        vr::CHAMBER_V => o.volume,
        vr::OIL_BULK_MODULUS => o.bulk_modulus,
        vr::OIL_MU => o.mu,
        vr::OIL_RHO => o.rho,
        vr::OIL_FREE_AIR => o.free_air,
        vr::PLUNGER_STROKE => o.stroke,
        vr::PLUNGER_VELOCITY => o.velocity,
        _ => return None,
    })
}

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

/// What `fmi2SetupExperiment` said.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Start time (s).
    pub start_time: f64,
    /// Stop time (s), if defined: no step may pass it.
    pub stop_time: Option<f64>,
    /// Relative tolerance of the integrator.
    pub tolerance: f64,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            start_time: 0.0,
            stop_time: None,
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// Everything `fmi2Reset` discards and an FMU state saves.
#[derive(Clone, Debug, PartialEq)]
pub struct Core {
    /// Where the instance is in the state machine.
    pub state: State,
    /// Parameters as set.
    pub params: Params,
    /// Inputs as set.
    pub inputs: Inputs,
    /// `d(plunger.v)/dt` for the coming step, from `fmi2SetRealInputDerivatives`.
    pub acceleration: Option<f64>,
    /// `d(plunger.FExt)/dt` for the coming step, from `fmi2SetRealInputDerivatives`.
    pub f_ext_rate: Option<f64>,
    /// Experiment setup.
    pub experiment: Experiment,
    /// Current communication point (s).
    pub time: f64,
    /// Communication steps completed.
    pub steps: u64,
    /// Model and integrator, from `fmi2ExitInitializationMode` on.
    pub simulation: Option<Plant>,
    /// Outputs at `time` with the current inputs; `None` when stale.
    pub outputs: Option<Outputs>,
    /// Jacobian of the last communication step; `None` before the first.
    pub jacobian: Option<StepJacobian>,
    /// `plunger.FMean`, the mean force over the last communication step; `None` before the
    /// first (it then reads `plunger.F`).
    pub f_mean: Option<f64>,
    /// `plunger.FMax`, the largest force over the last communication step; `None` before the
    /// first.
    pub f_max: Option<f64>,
}

impl Default for Core {
    /// A fresh instance: start values, `instantiated`.
    fn default() -> Self {
        Core {
            state: State::Instantiated,
            params: Params::default(),
            inputs: Inputs::start(),
            acceleration: None,
            f_ext_rate: None,
            experiment: Experiment::default(),
            time: 0.0,
            steps: 0,
            simulation: None,
            outputs: None,
            jacobian: None,
            f_mean: None,
            f_max: None,
        }
    }
}

/// What a refused motion usually means when a host is coupled to the FMU, and what to try:
/// a stroke or velocity far out of range comes from a coupled host gone unstable, most often
/// an explicit coupling whose step does not resolve the body's oscillation on the oil column.
/// Names the column's present stiffness `k = spring.k + A^2 E_Res / V` and the largest stable
/// explicit step `2 sqrt(m / k)` for a 0.1 kg body (a centred difference of a mass on a spring).
fn coupling_hint(params: &Params, o: &Outputs) -> String {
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
fn check_motion(params: &Params, inputs: &Inputs, a0: f64, h: f64) -> Result<(), String> {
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
fn apply_inputs(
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
fn start_simulation(core: &Core) -> Result<Plant, String> {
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

fn unknown(r: u32) -> String {
    format!("unknown value reference {}", r)
}

fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Real",
        VarType::Boolean => "Boolean",
    }
}

/// The variable `r`, which must be of type `ty`.
fn variable_of_type(r: u32, ty: VarType) -> Result<&'static Variable, String> {
    let var = variables::by_vr(r).ok_or_else(|| unknown(r))?;
    if var.ty != ty {
        let actual = type_name(var.ty);
        return Err(format!(
            "{} (value reference {}) is a {} variable, not a {} one: use fmi2Get{}/fmi2Set{}",
            var.name,
            r,
            actual,
            type_name(ty),
            actual,
            actual
        ));
    }
    Ok(var)
}

/// A live FMU instance.
#[derive(Debug)]
pub struct Instance {
    /// Callback, instance name and logging switches.
    pub logger: Logger,
    /// Everything else.
    pub core: Core,
    /// Validity warnings given (once each; cleared by `fmi2Reset`, not part of FMU states).
    pub validity: Validity,
}

impl Instance {
    /// The integrator's work so far (`None` before initialization).
    pub fn integrator_stats(&self) -> Option<crate::solver::Stats> {
        self.core.simulation.as_ref().map(Plant::stats)
    }

    /// A new instance in state `instantiated` with the start values.
    pub fn new(logger: Logger) -> Self {
        Instance {
            logger,
            core: Core::default(),
            validity: Validity::default(),
        }
    }

    /// Current state.
    pub fn state(&self) -> State {
        self.core.state
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), String> {
        let tolerance = match tolerance {
            Some(tol) if !(tol > 0.0 && tol < 1.0) => {
                return Err(format!("tolerance {} is outside (0, 1)", tol))
            }
            Some(tol) => tol,
            None => DEFAULT_TOLERANCE,
        };
        if !start_time.is_finite() {
            return Err(format!("startTime {} is not finite", start_time));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(format!(
                    "stopTime {} is not a finite time at or after startTime {}",
                    stop, start_time
                ));
            }
        }
        self.core.experiment = Experiment {
            start_time,
            stop_time,
            tolerance,
        };
        self.core.time = start_time;
        self.core.outputs = None;
        self.logger.event(|| {
            format!(
                "experiment: start {} s, stop {}, relative tolerance {}",
                start_time,
                stop_time.map_or("undefined".into(), |t| format!("{} s", t)),
                tolerance
            )
        });
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<(), String> {
        self.core.time = self.core.experiment.start_time;
        self.core.state = State::InitializationMode;
        self.logger.event(|| "initialization mode".into());
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: builds the simulation from the parameters and inputs.
    /// On a bad parameter the instance stays in initialization mode, so it can be corrected.
    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        let sim = start_simulation(&self.core)?;
        self.core.time = sim.time();
        self.core.outputs = Some(sim.outputs());
        self.core.simulation = Some(sim);
        self.core.jacobian = None;
        self.core.f_mean = None;
        self.core.f_max = None;
        self.core.acceleration = None;
        self.core.f_ext_rate = None;
        self.core.state = State::StepComplete;
        self.logger
            .event(|| format!("initialized at t = {} s", self.core.time));
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<(), String> {
        self.core.state = State::Terminated;
        self.logger.event(|| {
            format!(
                "terminated at t = {} s after {} steps",
                self.core.time, self.core.steps
            )
        });
        Ok(())
    }

    /// `fmi2Reset`: start values and `instantiated`; name, callback and logging are kept.
    pub fn reset(&mut self) -> Result<(), String> {
        self.core = Core::default();
        self.validity = Validity::default();
        self.logger.event(|| "reset".into());
        Ok(())
    }

    /// Outputs at the current time with the current inputs (recomputed if stale).
    fn outputs(&mut self) -> Result<Outputs, String> {
        if let Some(o) = self.core.outputs {
            return Ok(o);
        }
        let a0 = self.core.acceleration.unwrap_or(0.0);
        let f_rate = self.core.f_ext_rate.unwrap_or(0.0);
        let outputs = match self.core.simulation.as_mut() {
            Some(sim) => {
                apply_inputs(sim, &self.core.inputs, a0, f_rate)?;
                sim.outputs()
            }
            None => start_simulation(&self.core)?.outputs(),
        };
        self.core.outputs = Some(outputs);
        Ok(outputs)
    }

    /// `fmi2GetReal`: parameters, inputs and outputs (`vrs` and `values` of equal length).
    /// Allocates nothing unless it fails.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        for (&r, value) in vrs.iter().zip(values.iter_mut()) {
            *value = if let Some(x) = self.core.inputs.get(r) {
                x
            } else if let Some(x) = self.core.params.get(r) {
                variable_of_type(r, VarType::Real)?;
                x
            } else if variables::STEP_JACOBIAN.contains(&r) {
                let params = &self.core.params;
                let j = match self.core.jacobian {
                    _ if !Params::flag(params.step_jacobian_enabled) => StepJacobian::OFF,
                    Some(j) => j,
                    None => StepJacobian::before_first_step(params),
                };
                j.by_vr(r)
                    .ok_or_else(|| format!("output {} has no value", r))?
            } else if r == vr::PLUNGER_FMEAN || r == vr::PLUNGER_FMAX {
                let last_step = if r == vr::PLUNGER_FMEAN {
                    self.core.f_mean
                } else {
                    self.core.f_max
                };
                match last_step {
                    Some(f) => f,
                    // Before the first step: a step of zero length.
                    None => self.outputs()?.force,
                }
            } else if variables::OUTPUTS.iter().any(|v| v.vr == r) {
                output_of(&self.outputs()?, r)
                    .ok_or_else(|| format!("output {} has no value", r))?
            } else {
                return Err(unknown(r));
            };
        }
        Ok(())
    }

    /// `fmi2GetBoolean`: the Boolean parameters.
    pub fn get_boolean(&self, vrs: &[u32], values: &mut [fmi2Boolean]) -> Result<(), String> {
        for (&r, value) in vrs.iter().zip(values.iter_mut()) {
            variable_of_type(r, VarType::Boolean)?;
            let x = self.core.params.get(r).ok_or_else(|| unknown(r))?;
            *value = if Params::flag(x) { fmi2True } else { fmi2False };
        }
        Ok(())
    }

    /// `fmi2GetInteger` / `fmi2GetString` / their setters: this model has no such variable,
    /// so any reference is an error (naming the variable if it exists with another type).
    pub fn no_variables_of_type(vrs: &[u32], type_name: &str) -> Result<(), String> {
        match vrs.first() {
            None => Ok(()),
            Some(&r) => Err(match variables::by_vr(r) {
                Some(var) => format!(
                    "{} (value reference {}) is not an {} variable; this model has none",
                    var.name, r, type_name
                ),
                None => unknown(r),
            }),
        }
    }

    /// Checks that parameter `var` may be set now.
    fn parameter_settable(&self, var: &Variable) -> Result<(), String> {
        if self.core.state.is_in(state::BEFORE_RUN) {
            return Ok(());
        }
        Err(format!(
            "parameter {} can only be set before fmi2ExitInitializationMode (the instance is in state {})",
            var.name,
            self.core.state.name()
        ))
    }

    /// Stores checked candidate values; outputs become stale.
    fn commit(&mut self, params: Option<Params>, inputs: Inputs) {
        if let Some(params) = params {
            self.core.params = params;
        }
        self.core.inputs = inputs;
        self.core.outputs = None;
    }

    /// [`coupling_hint`] for a refused stroke or velocity once the instance runs (empty for
    /// other variables and before initialization, when no host is stepping it yet).
    fn motion_hint(&self, r: u32) -> String {
        match &self.core.simulation {
            Some(Plant::Prescribed(sim)) if r == vr::PLUNGER_S || r == vr::PLUNGER_V => {
                coupling_hint(&self.core.params, &sim.outputs())
            }
            _ => String::new(),
        }
    }

    /// In force-driven mode the stroke and velocity are the FMU's states once it runs: a host
    /// setting them has mistaken the interface.
    fn motion_settable(&self, var: &Variable) -> Result<(), String> {
        let running = matches!(self.core.simulation, Some(Plant::ForceDriven(_)));
        if running && (var.vr == vr::PLUNGER_S || var.vr == vr::PLUNGER_V) {
            return Err(format!(
                "{} cannot be set while the FMU moves the plunger (plunger.forceDriven = true): it is the FMU's state, set only as the start value before fmi2ExitInitializationMode; read plunger.stroke and plunger.velocity, drive the plunger with plunger.FExt",
                var.name
            ));
        }
        Ok(())
    }

    /// `fmi2SetReal`: Real parameters (before the run) and inputs, each range-checked; all
    /// or nothing.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        // The parameters are copied only when a parameter is set: a host sets the inputs at
        // every step, and the copy was a tenth of a step's cost.
        let mut new_params: Option<Params> = None;
        let mut inputs = self.core.inputs;
        let mut stroke_set = false;
        for (&r, &value) in vrs.iter().zip(values) {
            let var = variables::by_vr(r).ok_or_else(|| unknown(r))?;
            match var.causality {
                Causality::Parameter => {
                    self.parameter_settable(var)?;
                    variable_of_type(r, VarType::Real)?;
                    new_params
                        .get_or_insert_with(|| self.core.params.clone())
                        .set(r, value)
                        .map_err(|e| e.to_string())?;
                }
                Causality::Input => {
                    self.motion_settable(var)?;
                    var.range.check(value).map_err(|reason| {
                        format!("{}: {}{}", var.name, reason, self.motion_hint(r))
                    })?;
                    *inputs.slot(r).ok_or_else(|| unknown(r))? = value;
                    stroke_set |= r == vr::PLUNGER_S;
                }
                Causality::Output => {
                    return Err(format!("{} is an output and cannot be set", var.name))
                }
            }
        }
        if stroke_set {
            chamber::check_stroke(new_params.as_ref().unwrap_or(&self.core.params), inputs.s())
                .map_err(|e| format!("{}{}", e, self.motion_hint(vr::PLUNGER_S)))?;
        }
        self.commit(new_params, inputs);
        Ok(())
    }

    /// `fmi2SetBoolean`: the Boolean parameters (before the run); all or nothing.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> Result<(), String> {
        let mut params = self.core.params.clone();
        for (&r, &value) in vrs.iter().zip(values) {
            let var = variable_of_type(r, VarType::Boolean)?;
            if var.causality == Causality::Parameter {
                self.parameter_settable(var)?;
            }
            let x = if value != fmi2False { 1.0 } else { 0.0 };
            params.set(r, x).map_err(|e| e.to_string())?;
        }
        let inputs = self.core.inputs;
        self.commit(Some(params), inputs);
        Ok(())
    }

    /// `fmi2SetRealInputDerivatives`: the first derivative of `plunger.v` (equivalently the
    /// second of `plunger.s`) sets the acceleration of the coming step. The first derivative
    /// of `plunger.s` is `plunger.v` already: it is ignored, with a warning if it disagrees
    /// with `plunger.v` as set when this is called (set the inputs first).
    /// `supply.p` and `oil.T` are held over a step: a non-zero derivative is ignored with a
    /// warning, as are higher orders. All values are checked before any is used.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<fmi2Status, String> {
        let mut acceleration = self.core.acceleration;
        let mut f_ext_rate = self.core.f_ext_rate;
        let mut warnings: Vec<String> = Vec::new();
        for ((&r, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let var = variables::by_vr(r).ok_or_else(|| unknown(r))?;
            if var.causality != Causality::Input {
                return Err(format!("{} is not an input", var.name));
            }
            if order < 1 {
                return Err(format!(
                    "derivative order {} of {} must be 1 or more",
                    order, var.name
                ));
            }
            if !value.is_finite() {
                return Err(format!(
                    "derivative of order {} of {}: {} is not a finite number",
                    order, var.name, value
                ));
            }
            match (r, order) {
                (vr::PLUNGER_FEXT, 1) => f_ext_rate = Some(value),
                (vr::PLUNGER_V, 1) | (vr::PLUNGER_S, 2) => acceleration = Some(value),
                (vr::PLUNGER_S, 1) => {
                    let v = self.core.inputs.v();
                    if !is_close_value(value, v) {
                        warnings.push(format!(
                            "d(plunger.s)/dt = {} ignored: the stroke follows plunger.v = {}",
                            value, v
                        ));
                    }
                }
                _ if value != 0.0 => warnings.push(format!(
                    "derivative of order {} of {} ignored: only the acceleration of the plunger and the rate of plunger.FExt are used, other inputs are held over a step",
                    order, var.name
                )),
                _ => {}
            }
        }
        self.core.acceleration = acceleration;
        self.core.f_ext_rate = f_ext_rate;
        for w in &warnings {
            self.logger.status(
                fmi2Status::fmi2Warning,
                &format!("fmi2SetRealInputDerivatives: {}", w),
            );
        }
        Ok(if warnings.is_empty() {
            fmi2Status::fmi2OK
        } else {
            fmi2Status::fmi2Warning
        })
    }

    /// `fmi2DoStep` from `current` over `h`. Argument errors change nothing; an integration
    /// failure moves the instance to `stepFailed`. `fmi2Warning` (logged) the first time the
    /// state leaves the model's validity range ([`Validity`]).
    pub fn do_step(&mut self, current: f64, h: f64) -> Result<fmi2Status, String> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!(
                "communicationStepSize = {} must be positive and finite",
                h
            ));
        }
        let t = self.core.time;
        if !current.is_finite() || !is_close(current, t) {
            return Err(format!(
                "currentCommunicationPoint = {} does not match the instance time {}",
                current, t
            ));
        }
        let t_end = current + h;
        if t_end <= t {
            return Err(format!(
                "the step ends at {} s, not after the instance time {} s",
                t_end, t
            ));
        }
        if let Some(stop) = self.core.experiment.stop_time {
            if t_end > stop && !is_close(t_end, stop) {
                return Err(format!(
                    "the step to {} s would pass the stop time {} s",
                    t_end, stop
                ));
            }
        }
        let a0 = self.core.acceleration.unwrap_or(0.0);
        let f_rate = self.core.f_ext_rate.unwrap_or(0.0);
        if !matches!(self.core.simulation, Some(Plant::ForceDriven(_))) {
            check_motion(&self.core.params, &self.core.inputs, a0, t_end - t)
                .map_err(|e| format!("{}{}", e, self.motion_hint(vr::PLUNGER_S)))?;
        }
        let track = Params::flag(self.core.params.step_jacobian_enabled);
        let plant = self
            .core
            .simulation
            .as_mut()
            .ok_or("no simulation (internal error: stepComplete without one)")?;
        let excitation = apply_inputs(plant, &self.core.inputs, a0, f_rate)?;
        let mode_before = plant.ball_mode();
        let events_before = plant.stats().events;
        let mut sens = Sensitivity::zero();
        let mut q = 0.0;
        let mut f_max = plant.force();
        let advanced = advance(plant, t_end, &mut q, track.then_some(&mut sens), &mut f_max)
            .and_then(|()| check_force_driven_motion(plant));
        if let Err(e) = advanced {
            self.core.state = State::StepFailed;
            self.core.outputs = None;
            return Err(format!(
                "integration from t = {} s to {} s failed: {}",
                t, t_end, e
            ));
        }
        let t_reached = plant.time();
        let outputs = plant.outputs();
        let events = plant.stats().events - events_before;
        let mode_after = plant.ball_mode();
        let tau = t_reached - t;
        let mut warnings = Vec::new();
        let (f_mean, jacobian) = match (&*plant, excitation) {
            (Plant::Prescribed(sim), Some(excitation)) => {
                let k = excitation.at(t_reached);
                self.core.inputs.set_motion(k.s, k.v);
                // The mean force over the step from the integral q of the pressure over it.
                let f_mean = sim.mean_force(t, tau, q);
                // dp/du = p dz/du of the log-pressure state; the mean pressure's, (dq/du)/tau.
                let p = outputs.pressure;
                let jacobian = StepJacobian::of_step(
                    &self.core.params,
                    tau,
                    p * sens.s[(Z, 0)],
                    p * sens.s[(Z, 1)],
                    sens.dq[(0, 0)] / tau,
                    sens.dq[(0, 1)] / tau,
                );
                let jacobian = if !track {
                    StepJacobian::OFF
                } else if sens.valid && jacobian.is_finite() {
                    jacobian
                } else {
                    warnings.push(
                        "the step Jacobian could not follow the step (a grazing check-ball event): its outputs hold only the spring's direct terms for this step".to_string(),
                    );
                    StepJacobian::of_step(&self.core.params, tau, 0.0, 0.0, 0.0, 0.0)
                };
                (f_mean, jacobian)
            }
            (Plant::ForceDriven(sim), _) => {
                self.core.inputs.set_motion(sim.stroke(), sim.velocity());
                // Here the quadrature's integrand is the force itself.
                (q / tau, StepJacobian::OFF)
            }
            (Plant::Prescribed(_), None) => {
                return Err("internal error: a prescribed motion without its excitation".into())
            }
        };
        self.core.jacobian = Some(jacobian);
        self.core.f_mean = Some(f_mean);
        self.core.f_max = Some(f_max);
        self.core.acceleration = None;
        self.core.f_ext_rate = None;
        self.core.time = t_reached;
        self.core.steps += 1;
        self.core.outputs = Some(outputs);
        if events > 0 {
            self.logger.event(|| {
                format!(
                    "step to t = {} s: {} check-ball event(s), ball {} -> {}",
                    t_reached,
                    events,
                    ball_name(mode_before),
                    ball_name(mode_after)
                )
            });
        }
        warnings.extend(
            self.validity
                .check(
                    &self.core.params,
                    self.core.inputs.operating().temperature,
                    &outputs,
                )
                .into_iter()
                .map(|w| format!("{} (reported once)", w)),
        );
        for w in &warnings {
            self.logger.status(
                fmi2Status::fmi2Warning,
                &format!("fmi2DoStep: at t = {} s {}", t_reached, w),
            );
        }
        Ok(if warnings.is_empty() {
            fmi2Status::fmi2OK
        } else {
            fmi2Status::fmi2Warning
        })
    }

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the current communication point.
    pub fn last_successful_time(&self) -> f64 {
        self.core.time
    }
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
fn advance(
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
fn check_force_driven_motion(plant: &Plant) -> Result<(), String> {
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

fn ball_name(mode: BallMode) -> &'static str {
    match mode {
        BallMode::Seated => "seated",
        BallMode::Free => "free",
        BallMode::AtStop => "at its stop",
    }
}

/// Equal up to rounding (the importer computed `d(plunger.s)/dt` itself).
fn is_close_value(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) + 1e-15
}
