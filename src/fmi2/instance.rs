//! The safe side of an FMU instance: what the C functions do once their pointers have become
//! slices. No raw pointer and no `unsafe` here.
//!
//! An [`Instance`] is its [`Logger`] (name, callback, enabled categories: kept by `fmi2Reset`)
//! plus a [`Core`]: everything `fmi2Reset` throws away and an FMU state saves. The core holds
//! the parameters and inputs as set, the experiment setup, the current communication point,
//! and after `fmi2ExitInitializationMode` the [`Plant`] (model plus integrator, plain data: a
//! clone is a complete snapshot). The inputs and the output map are in [`super::inputs`], what
//! a communication step does to the plant in [`super::step`].
//!
//! Rules worth knowing (the C API docs in `exports.rs` repeat them per function):
//! - A rejected call (bad value, unknown reference, wrong state) changes nothing: a multi-value
//!   set is checked completely before anything is stored. Only a step whose integration fails
//!   moves the instance to `stepFailed`; `fmi2SetFMUstate` or `fmi2Reset` get it out again.
//! - Inputs over a communication step: [`super::inputs`]. After the step `plunger.s` and
//!   `plunger.v` read back as the motion's values at the step's end (the held motion's, or the
//!   force-driven plunger's state), so an importer that sets them only now and then still gets
//!   a continuous stroke.
//! - Outputs are computed lazily: a set marks them stale and the next get recomputes them at
//!   the current time with the inputs now set (the force depends directly on the stroke).
//!   Before `fmi2ExitInitializationMode` they are those of the start state: chamber at supply
//!   pressure, ball seated.
//! - Time: each step ends exactly at `currentCommunicationPoint + communicationStepSize`
//!   (the integrator stops on it), after `currentCommunicationPoint` was checked against the
//!   instance's time; the instance therefore follows the importer's own time grid and cannot
//!   drift from it.
//!
//! About 750 lines: one method per FMI call that reaches the instance, with its checks; the
//! step's physics, the inputs and the outputs map live in the two sibling modules, the Model
//! Exchange calls in `me_instance.rs`.

use super::inputs::Inputs;
use super::logging::Logger;
use super::model_exchange::MeModel;
use super::state::{self, State};
use super::step::{
    advance, apply_inputs, check_force_driven_motion, check_motion, coupling_hint,
    start_simulation, StepJacobian,
};
use super::types::{fmi2Boolean, fmi2False, fmi2Status, fmi2True};
use crate::model::tensioner::Z;
use crate::model::validity::Validity;
use crate::model::{chamber, BallMode, Outputs};
use crate::plant::Plant;
use crate::solver::Sensitivity;
use crate::variables::{self, vr, Causality, Params, Reading, VarType, Variable};
use serde::{Deserialize, Serialize};

/// Relative tolerance of the match between `currentCommunicationPoint` and the instance time
/// (and of a step's end against the stop time). The instance re-anchors on the importer's
/// time at every step, so the two differ by a rounding or two at most; this leaves room for
/// importers that compute their time grid differently (`start + n h` against a running sum).
pub const TIME_RELATIVE_TOLERANCE: f64 = 1e-10;
/// Absolute floor of the time match (s), for times near zero.
pub const TIME_ABSOLUTE_TOLERANCE: f64 = 1e-13;

/// The longest communication step (s) `fmi2DoStep` takes: some eleven days, beyond any run
/// of a timing drive (its slowest process, the leak-down of a loaded plunger, takes
/// seconds). A step of 3.7e302 s at rest completed and left `plunger.FMean` infinite: the
/// step's pressure integral overflowed before it was divided by the step (found by the
/// hardening suite's call sequences).
pub const MAX_COMMUNICATION_STEP: f64 = 1e6;

/// Whether two times are the same communication point (Reference-FMUs' `isClose`).
pub fn is_close(a: f64, b: f64) -> bool {
    let d = (a - b).abs();
    d <= TIME_ABSOLUTE_TOLERANCE || d <= TIME_RELATIVE_TOLERANCE * a.abs().max(b.abs())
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
            tolerance: super::DEFAULT_FMU_TOLERANCE,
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

pub(super) fn unknown(r: u32) -> String {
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

/// The FMI interface an instance was instantiated for (`fmuType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    /// `fmi2CoSimulation`: the FMU integrates (`fmi2DoStep`).
    CoSimulation,
    /// `fmi2ModelExchange`: the host integrates ([`super::model_exchange`]).
    ModelExchange,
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
    /// Co-Simulation or Model Exchange (kept by `fmi2Reset`).
    pub interface: Interface,
    /// Model Exchange's model from `fmi2ExitInitializationMode` on (Model Exchange has no
    /// FMU states, so it is not in [`Core`]).
    pub me: Option<MeModel>,
}

impl Instance {
    /// The integrator's work so far (`None` before initialization).
    pub fn integrator_stats(&self) -> Option<crate::solver::Stats> {
        self.core.simulation.as_ref().map(Plant::stats)
    }

    /// A new Co-Simulation instance in state `instantiated` with the start values.
    pub fn new(logger: Logger) -> Self {
        Self::with_interface(logger, Interface::CoSimulation)
    }

    /// A new instance of `interface` in state `instantiated` with the start values.
    pub fn with_interface(logger: Logger, interface: Interface) -> Self {
        Instance {
            logger,
            core: Core::default(),
            validity: Validity::default(),
            interface,
            me: None,
        }
    }

    /// `Err` unless this is a Model Exchange instance.
    pub fn require_model_exchange(&self) -> Result<(), String> {
        match self.interface {
            Interface::ModelExchange => Ok(()),
            Interface::CoSimulation => Err(
                "a Model Exchange function, but this instance was instantiated as fmi2CoSimulation"
                    .into(),
            ),
        }
    }

    /// `Err` unless this is a Co-Simulation instance.
    pub fn require_co_simulation(&self) -> Result<(), String> {
        match self.interface {
            Interface::CoSimulation => Ok(()),
            Interface::ModelExchange => Err(
                "a Co-Simulation function (modelDescription.xml's ModelExchange element does not offer it), but this instance was instantiated as fmi2ModelExchange"
                    .into(),
            ),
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
            None => super::DEFAULT_FMU_TOLERANCE,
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
        if self.interface == Interface::ModelExchange {
            self.me = Some(MeModel::new(&self.core.params, &self.core.inputs)?);
            self.core.outputs = None;
            self.core.state = State::EventMode;
            self.logger.event(|| {
                format!(
                    "initialized at t = {} s (Model Exchange, event mode)",
                    self.core.time
                )
            });
            return Ok(());
        }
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
        self.me = None;
        self.logger.event(|| "reset".into());
        Ok(())
    }

    /// Outputs at the current time with the current inputs (recomputed if stale).
    pub(super) fn outputs(&mut self) -> Result<Outputs, String> {
        if let Some(o) = self.core.outputs {
            return Ok(o);
        }
        if let Some(me) = self.me.as_mut() {
            let outputs = me.outputs(&self.core.params, &self.core.inputs)?;
            self.core.outputs = Some(outputs);
            return Ok(outputs);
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
            } else if let Some(reading) = variables::output_by_vr(r).and_then(|v| v.reading) {
                match reading {
                    Reading::Now(q) => self.outputs()?.get(q),
                    Reading::LastStep => self.last_step_output(r)?,
                    Reading::State(_) | Reading::Derivative(_) | Reading::Indicator(_) => {
                        return Err(unknown(r))
                    }
                }
            } else if let Some(var) = variables::LOCALS.iter().find(|v| v.vr == r) {
                self.local(var)?
            } else {
                return Err(unknown(r));
            };
        }
        Ok(())
    }

    /// An output that describes the last communication step ([`Reading::LastStep`]): the step
    /// Jacobian (0 while `stepJacobian.enabled` is false), `plunger.FMean`, `plunger.FMax`.
    /// Before the first step, those of a step of zero length.
    fn last_step_output(&mut self, r: u32) -> Result<f64, String> {
        if variables::STEP_JACOBIAN.contains(&r) {
            let params = &self.core.params;
            let j = match self.core.jacobian {
                _ if !Params::flag(params.step_jacobian_enabled) => StepJacobian::OFF,
                Some(j) => j,
                None => StepJacobian::before_first_step(params),
            };
            return j
                .by_vr(r)
                .ok_or_else(|| format!("output {} has no value", r));
        }
        let last_step = match r {
            vr::PLUNGER_FMEAN => self.core.f_mean,
            vr::PLUNGER_FMAX => self.core.f_max,
            _ => return Err(format!("output {} is not kept by the last step", r)),
        };
        match last_step {
            Some(f) => Ok(f),
            None => Ok(self.outputs()?.force),
        }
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
                    "{} (value reference {}) is not of type {}: this model has no variables of that type",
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
            self.core.state.name_in(self.logger.standard())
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
                Causality::Local => {
                    return Err(format!(
                        "{} is a Model Exchange state or derivative and cannot be set by fmi2SetReal: states are set with fmi2SetContinuousStates",
                        var.name
                    ))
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
        if h > MAX_COMMUNICATION_STEP {
            return Err(format!(
                "communicationStepSize = {} s is longer than {} s, which is no step of a timing drive (and the step's pressure integral, for plunger.FMean, would overflow towards 1e300 s)",
                h, MAX_COMMUNICATION_STEP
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
        if !t_end.is_finite() {
            return Err(format!(
                "the step from {} s over {} s ends at {} s",
                current, h, t_end
            ));
        }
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

pub(super) fn ball_name(mode: BallMode) -> &'static str {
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
