//! A running tensioner: the model, its operating point and prescribed motion, and the
//! integrator's state. Plain data: a clone is a complete snapshot (the FMU's state), and
//! [`SimulationState`] is its serializable form.

use crate::model::tensioner::{N, R};
use crate::model::{
    BallMode, Coefficients, Excitation, Kinematics, Operating, Outputs, Sample, Tensioner,
};
use crate::solver::{
    Config, Rodas4, Rodas4Tableau, Rosenbrock, Sensitivity, SolverError, Stats, StepOutcome,
    Tableau,
};
use crate::variables::{self, ParamError, Params};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// Model plus integrator, RODAS4 unless `T` says otherwise (the FMU's is RODAS4, the rig's
/// RODAS5: docs/solver.md).
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation<T: Tableau = Rodas4Tableau> {
    params: Params,
    operating: Operating,
    system: Tensioner,
    solver: Rosenbrock<N, T>,
}

/// Everything needed to rebuild a [`Simulation`] bit for bit (the derived coefficients are
/// recomputed, deterministically, from the parameters and the operating point).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimulationState {
    params: Params,
    operating: Operating,
    excitation: Excitation,
    mode: BallMode,
    solver: Rodas4<N>,
}

/// Integrator settings for relative tolerance `rtol`: the log-pressure error is a relative
/// pressure error; lift and velocity are scaled by the ball's travel, the free-air fraction by
/// 0.1 %. The weights are scaled by `sqrt(3/4)` so that the solver's RMS error norm over the
/// four states, while the free air stays still (no release), equals the norm over the three
/// others that docs/solver.md verified: the literal model steps as it did before the free-air
/// state existed.
pub fn solver_config(params: &Params, rtol: f64) -> Config<N> {
    let x = params.cv_x_max;
    let rtol = rtol * ((N - 1) as f64 / N as f64).sqrt();
    Config::new(
        rtol,
        SVector::<f64, N>::new(rtol, rtol * x, rtol * x * 1e3, rtol * 1e-3),
    )
}

/// Checks an operating point against the input ranges of the variable table.
pub fn check_operating(op: &Operating) -> Result<(), ParamError> {
    for (vr, value) in [
        (variables::vr::SUPPLY_P, op.supply_p),
        (variables::vr::OIL_T, op.temperature),
    ] {
        let var = variables::by_vr(vr).expect("inputs are in the table");
        var.range.check(value).map_err(|reason| ParamError {
            name: var.name.into(),
            reason,
        })?;
    }
    Ok(())
}

/// Moves `system` (built from `params`) and its record `current` to `operating`, checked;
/// the coefficients are recomputed only when the temperature changed.
pub(crate) fn change_operating(
    params: &Params,
    system: &mut Tensioner,
    current: &mut Operating,
    operating: Operating,
) -> Result<(), ParamError> {
    if operating == *current {
        // Checked when it was set; an FMU hands the operating point over at every step.
        return Ok(());
    }
    check_operating(&operating)?;
    if operating.temperature != current.temperature {
        system.coef = Coefficients::new(params, operating.temperature);
    }
    system.supply_p = operating.supply_p;
    *current = operating;
    Ok(())
}

/// Checks an integrator's relative tolerance.
pub(crate) fn check_tolerance(rtol: f64) -> Result<(), ParamError> {
    if rtol > 0.0 && rtol < 1.0 {
        Ok(())
    } else {
        Err(ParamError {
            name: "tolerance".into(),
            reason: format!("{} is outside (0, 1)", rtol),
        })
    }
}

impl Simulation {
    /// A tensioner at rest at time `t0`, integrated by RODAS4: chamber at supply pressure,
    /// ball seated.
    pub fn new(
        params: &Params,
        operating: Operating,
        excitation: Excitation,
        t0: f64,
        rtol: f64,
    ) -> Result<Self, ParamError> {
        Self::with_method(params, operating, excitation, t0, rtol)
    }

    /// The serializable state.
    pub fn state(&self) -> SimulationState {
        SimulationState {
            params: self.params.clone(),
            operating: self.operating,
            excitation: self.system.excitation,
            mode: self.system.mode,
            solver: self.solver.clone(),
        }
    }

    /// Rebuilds a simulation from its state, checking the parameters again.
    pub fn from_state(state: SimulationState) -> Result<Self, ParamError> {
        state.params.validate()?;
        check_operating(&state.operating)?;
        Ok(Simulation {
            system: Tensioner {
                coef: Coefficients::new(&state.params, state.operating.temperature),
                excitation: state.excitation,
                supply_p: state.operating.supply_p,
                mode: state.mode,
            },
            params: state.params,
            operating: state.operating,
            solver: state.solver,
        })
    }
}

impl<T: Tableau> Simulation<T> {
    /// [`Simulation::new`] with the integrator's coefficients `T`.
    pub fn with_method(
        params: &Params,
        operating: Operating,
        excitation: Excitation,
        t0: f64,
        rtol: f64,
    ) -> Result<Self, ParamError> {
        params.validate()?;
        check_operating(&operating)?;
        check_tolerance(rtol)?;
        let system = Tensioner {
            coef: Coefficients::new(params, operating.temperature),
            excitation,
            supply_p: operating.supply_p,
            mode: BallMode::Seated,
        };
        let y0 = system.initial_state();
        Ok(Simulation {
            params: params.clone(),
            operating,
            system,
            solver: Rosenbrock::new(solver_config(params, rtol), t0, y0),
        })
    }

    /// Parameters in use.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.solver.time()
    }

    /// Where the check ball is.
    pub fn ball_mode(&self) -> BallMode {
        self.system.mode
    }

    /// Free-air fraction of the chamber (volume fraction at `oil.airReferencePressure`).
    pub fn free_air(&self) -> f64 {
        self.solver.state()[R]
    }

    /// Sets the chamber's free-air fraction, keeping the other states: a jump of a slow state
    /// between steps, as the rig's extrapolation to the periodic cycle does.
    pub fn set_free_air(&mut self, r: f64) {
        let mut y = *self.solver.state();
        y[R] = r.max(0.0);
        self.solver.set_state(self.solver.time(), y);
    }

    /// Integrator statistics.
    pub fn stats(&self) -> Stats {
        self.solver.stats()
    }

    /// Operating point in use.
    pub fn operating(&self) -> Operating {
        self.operating
    }

    /// Limits the integrator's step (s).
    pub fn set_max_step(&mut self, max_step: f64) {
        let mut config = *self.solver.config();
        config.max_step = max_step;
        self.solver.set_config(config);
    }

    /// Changes supply pressure and temperature; coefficients are recomputed only when the
    /// temperature changed.
    pub fn set_operating(&mut self, operating: Operating) -> Result<(), ParamError> {
        change_operating(
            &self.params,
            &mut self.system,
            &mut self.operating,
            operating,
        )
    }

    /// Changes the prescribed plunger motion from now on.
    pub fn set_excitation(&mut self, excitation: Excitation) {
        if excitation != self.system.excitation {
            self.solver.mark_discontinuity();
        }
        self.system.excitation = excitation;
    }

    /// One integrator step towards `t_stop`.
    pub fn step(&mut self, t_stop: f64) -> Result<StepOutcome, SolverError> {
        self.solver.step(&mut self.system, t_stop)
    }

    /// [`Simulation::step`], adding to `q` the integral of the chamber pressure over the step
    /// (Pa s; for [`Simulation::mean_force`]): the same steps as [`Simulation::step`], bit for
    /// bit. The rig never calls it.
    pub fn step_with_quadrature(
        &mut self,
        t_stop: f64,
        q: &mut f64,
    ) -> Result<StepOutcome, SolverError> {
        self.solver
            .step_with_quadrature(&mut self.system, t_stop, q)
    }

    /// [`Simulation::step_with_quadrature`], carrying `sens`, the sensitivity of the state (and
    /// of `q`, `sens.dq`) to the stroke and velocity held by a [`Excitation::Polynomial`]
    /// (columns `s_k`, `v_k`), through the step: the same steps as [`Simulation::step`], bit
    /// for bit. The rig never calls it.
    pub fn step_with_sensitivity(
        &mut self,
        t_stop: f64,
        q: &mut f64,
        sens: &mut Sensitivity<N, 2>,
    ) -> Result<StepOutcome, SolverError> {
        self.solver
            .step_with_sensitivity(&mut self.system, t_stop, q, sens)
    }

    /// The mean force on the guide over `[t0, t0 + tau]` (N) with the current excitation, from
    /// the integral `q` of the chamber pressure over it (Pa s): [`Tensioner::mean_force`].
    pub fn mean_force(&self, t0: f64, tau: f64, q: f64) -> f64 {
        self.system.mean_force(t0, tau, q)
    }

    /// The state (log pressure, ball lift and velocity, free air) at the current time.
    pub fn state_vector(&self) -> &SVector<f64, N> {
        self.solver.state()
    }

    /// Integrates to `t_stop`.
    pub fn advance_to(&mut self, t_stop: f64) -> Result<(), SolverError> {
        self.solver.advance_to(&mut self.system, t_stop)
    }

    /// Force on the guide at the current time (N, outward positive).
    pub fn force(&self) -> f64 {
        self.system.force(self.solver.time(), self.solver.state())
    }

    /// Outputs at the current time.
    pub fn outputs(&self) -> Outputs {
        self.system.outputs(self.solver.time(), self.solver.state())
    }

    /// Rig sample at the current time.
    pub fn sample(&self) -> Sample {
        self.system.sample(self.solver.time(), self.solver.state())
    }

    /// Rig sample at `t` in the last step, the plunger motion `k` at `t` given by the caller: the
    /// rig's loop grid has the same phases every cycle, so it evaluates the excitation there once.
    pub fn sample_at_in_motion(&self, t: f64, k: &Kinematics) -> Option<Sample> {
        let y = self.solver.interpolate(t)?;
        Some(self.system.sample_in_motion(k, &y))
    }
}
