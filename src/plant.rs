//! What an FMU instance integrates, chosen by `plunger.forceDriven`: the tensioner under a
//! motion the host prescribes ([`Simulation`]), or the tensioner moving the plunger's mass
//! under the host's force ([`ForceDrivenSimulation`]). Plain data; [`PlantState`] is the
//! serializable form.

use crate::force_driven::{ForceDrivenSimulation, ForceDrivenState};
use crate::model::{BallMode, Operating, Outputs};
use crate::simulation::{Simulation, SimulationState};
use crate::solver::Stats;
use crate::variables::{ParamError, Params};
use serde::{Deserialize, Serialize};

/// A running tensioner of either interface.
#[derive(Clone, Debug, PartialEq)]
pub enum Plant {
    /// The host prescribes stroke and velocity (`plunger.forceDriven` false).
    Prescribed(Simulation),
    /// The FMU moves the plunger under the host's force (`plunger.forceDriven` true).
    ForceDriven(ForceDrivenSimulation),
}

/// Everything needed to rebuild a [`Plant`] bit for bit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum PlantState {
    /// [`Plant::Prescribed`].
    Prescribed(SimulationState),
    /// [`Plant::ForceDriven`].
    ForceDriven(ForceDrivenState),
}

impl Plant {
    /// The serializable state.
    pub fn state(&self) -> PlantState {
        match self {
            Plant::Prescribed(sim) => PlantState::Prescribed(sim.state()),
            Plant::ForceDriven(sim) => PlantState::ForceDriven(sim.state()),
        }
    }

    /// Rebuilds a plant from its state, checking the parameters again.
    pub fn from_state(state: PlantState) -> Result<Self, ParamError> {
        Ok(match state {
            PlantState::Prescribed(s) => Plant::Prescribed(Simulation::from_state(s)?),
            PlantState::ForceDriven(s) => Plant::ForceDriven(ForceDrivenSimulation::from_state(s)?),
        })
    }

    /// Parameters in use.
    pub fn params(&self) -> &Params {
        match self {
            Plant::Prescribed(sim) => sim.params(),
            Plant::ForceDriven(sim) => sim.params(),
        }
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        match self {
            Plant::Prescribed(sim) => sim.time(),
            Plant::ForceDriven(sim) => sim.time(),
        }
    }

    /// Integrator statistics.
    pub fn stats(&self) -> Stats {
        match self {
            Plant::Prescribed(sim) => sim.stats(),
            Plant::ForceDriven(sim) => sim.stats(),
        }
    }

    /// Where the check ball is.
    pub fn ball_mode(&self) -> BallMode {
        match self {
            Plant::Prescribed(sim) => sim.ball_mode(),
            Plant::ForceDriven(sim) => sim.ball_mode(),
        }
    }

    /// Changes supply pressure and temperature.
    pub fn set_operating(&mut self, operating: Operating) -> Result<(), ParamError> {
        match self {
            Plant::Prescribed(sim) => sim.set_operating(operating),
            Plant::ForceDriven(sim) => sim.set_operating(operating),
        }
    }

    /// Outputs at the current time (for a prescribed motion, the motion last set).
    pub fn outputs(&self) -> Outputs {
        match self {
            Plant::Prescribed(sim) => sim.outputs(),
            Plant::ForceDriven(sim) => sim.outputs(),
        }
    }

    /// Force on the guide at the current time (N, outward positive).
    pub fn force(&self) -> f64 {
        match self {
            Plant::Prescribed(sim) => sim.force(),
            Plant::ForceDriven(sim) => sim.force(),
        }
    }
}
