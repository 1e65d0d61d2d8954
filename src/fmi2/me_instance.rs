//! The Model Exchange calls of an [`Instance`]: the safe side of `me_exports.rs` over the
//! instance's [`MeModel`] (docs/model-exchange.md). Every call but the reading of the
//! states and derivatives refuses a Co-Simulation instance with a message; reads in
//! initialization mode see the start state the model will have.

use super::inputs::Inputs;
use super::instance::{ball_name, unknown, Instance, Interface};
use super::model_exchange::{check_length, EventInfo, MeModel, EVENT_INDICATORS, STATES};
use super::state::State;
use super::types::fmi2Status;
use crate::plant::Plant;
use crate::variables::{Params, Reading, Variable};

impl Instance {
    /// A Model Exchange state or derivative ([`variables::LOCALS`]). A Co-Simulation
    /// instance reads them too, from its integrator's state (an importer may read every
    /// variable), except while the FMU moves the plunger itself.
    pub(super) fn local(&mut self, var: &Variable) -> Result<f64, String> {
        if self.interface == Interface::CoSimulation {
            return self.co_simulation_local(var);
        }
        match var.reading {
            Some(Reading::State(i)) => self.with_model(|m, _, _| Ok(m.states()[i])),
            Some(Reading::Derivative(i)) => {
                self.with_model(|m, params, inputs| Ok(m.derivatives(params, inputs)?[i]))
            }
            Some(Reading::Indicator(k)) => {
                self.with_model(|m, params, inputs| Ok(m.indicators(params, inputs)?[k]))
            }
            _ => Err(unknown(var.vr)),
        }
    }

    /// [`Instance::local`] of a Co-Simulation instance: the integrator's state at the current
    /// communication point and the right-hand side there (before initialization, the start
    /// state).
    fn co_simulation_local(&self, var: &Variable) -> Result<f64, String> {
        let core = &self.core;
        if Params::flag(core.params.plunger_force_driven) {
            return Err(format!(
                "{} is not readable while plunger.forceDriven is true (the FMU's state then carries the plunger too): read chamber.p, checkValve.x, checkValve.v, oil.freeAir",
                var.name
            ));
        }
        let mut m = MeModel::new(&core.params, &core.inputs)?;
        if let Some(Plant::Prescribed(sim)) = &core.simulation {
            m.view(sim.state_vector(), sim.ball_mode());
        }
        match var.reading {
            Some(Reading::State(i)) => Ok(m.states()[i]),
            Some(Reading::Derivative(i)) => Ok(m.derivatives(&core.params, &core.inputs)?[i]),
            Some(Reading::Indicator(k)) => Ok(m.indicators(&core.params, &core.inputs)?[k]),
            _ => Err(unknown(var.vr)),
        }
    }

    /// Runs `f` on the Model Exchange model, or in initialization mode on the start state
    /// the model will have (as the Co-Simulation outputs before initialization).
    fn with_model<R, F>(&mut self, f: F) -> Result<R, String>
    where
        F: FnOnce(&mut MeModel, &Params, &Inputs) -> Result<R, String>,
    {
        self.require_model_exchange()?;
        let core = &self.core;
        match self.me.as_mut() {
            Some(m) => f(m, &core.params, &core.inputs),
            None => f(
                &mut MeModel::new(&core.params, &core.inputs)?,
                &core.params,
                &core.inputs,
            ),
        }
    }

    /// The running Model Exchange model (after `fmi2ExitInitializationMode`).
    fn running_model(&mut self) -> Result<&mut MeModel, String> {
        self.require_model_exchange()?;
        self.me
            .as_mut()
            .ok_or_else(|| "no model (internal error: running without one)".into())
    }

    /// `fmi2SetTime`.
    pub fn set_time(&mut self, time: f64) -> Result<(), String> {
        self.require_model_exchange()?;
        if !time.is_finite() {
            return Err(format!("time {} is not finite", time));
        }
        self.core.time = time;
        self.core.outputs = None;
        Ok(())
    }

    /// `fmi2SetContinuousStates`.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.running_model()?.set_states(x)?;
        self.core.outputs = None;
        Ok(())
    }

    /// `fmi2GetContinuousStates`.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), String> {
        check_length("nx", x.len(), STATES)?;
        let y = self.with_model(|m, _, _| Ok(*m.states()))?;
        x.copy_from_slice(y.as_slice());
        Ok(())
    }

    /// `fmi2GetDerivatives`: the Co-Simulation integrator's right-hand side.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), String> {
        check_length("nx", dx.len(), STATES)?;
        let d = self.with_model(|m, params, inputs| m.derivatives(params, inputs))?;
        dx.copy_from_slice(d.as_slice());
        Ok(())
    }

    /// `fmi2GetEventIndicators`.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), String> {
        check_length("nz", z.len(), EVENT_INDICATORS)?;
        let values = self.with_model(|m, params, inputs| m.indicators(params, inputs))?;
        z.copy_from_slice(&values);
        Ok(())
    }

    /// `fmi2GetNominalsOfContinuousStates`.
    pub fn get_nominals(&self, x: &mut [f64]) -> Result<(), String> {
        self.require_model_exchange()?;
        check_length("nx", x.len(), STATES)?;
        x.copy_from_slice(MeModel::nominals(&self.core.params).as_slice());
        Ok(())
    }

    /// `fmi2EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Result<(), String> {
        self.running_model()?;
        self.core.state = State::EventMode;
        Ok(())
    }

    /// `fmi2NewDiscreteStates`: one event applied per call (the host iterates while
    /// `newDiscreteStatesNeeded`).
    pub fn new_discrete_states(&mut self) -> Result<EventInfo, String> {
        let t = self.core.time;
        let core = &self.core;
        let m = self
            .me
            .as_mut()
            .ok_or("no model (internal error: event mode without one)")?;
        let mode_before = m.ball_mode();
        let info = m.new_discrete_states(&core.params, &core.inputs, t)?;
        let mode_after = m.ball_mode();
        if info.values_of_continuous_states_changed || mode_before != mode_after {
            self.core.outputs = None;
            self.logger.event(|| {
                format!(
                    "event at t = {} s: ball {} -> {}",
                    t,
                    ball_name(mode_before),
                    ball_name(mode_after)
                )
            });
        }
        Ok(info)
    }

    /// `fmi2EnterContinuousTimeMode`: the indicators positive now are armed.
    pub fn enter_continuous_time_mode(&mut self) -> Result<(), String> {
        self.running_model()?.accept(true);
        self.core.state = State::ContinuousTimeMode;
        Ok(())
    }

    /// `fmi2CompletedIntegratorStep`: arms the indicators now positive; `fmi2Warning`
    /// (logged, once each) when the state leaves the model's validity range. Never asks for
    /// an event or the end of the simulation.
    pub fn completed_integrator_step(&mut self) -> Result<fmi2Status, String> {
        self.running_model()?.accept(false);
        let outputs = self.outputs()?;
        let warnings = self.validity.check(
            &self.core.params,
            self.core.inputs.operating().temperature,
            &outputs,
        );
        for w in &warnings {
            self.logger.status(
                fmi2Status::fmi2Warning,
                &format!(
                    "fmi2CompletedIntegratorStep: at t = {} s {} (reported once)",
                    self.core.time, w
                ),
            );
        }
        Ok(if warnings.is_empty() {
            fmi2Status::fmi2OK
        } else {
            fmi2Status::fmi2Warning
        })
    }
}
