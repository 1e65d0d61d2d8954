//! Stiff, adaptive, error-controlled integration with located events.
//!
//! The methods are RODAS4 (Hairer & Wanner) and RODAS5 (Di Marzo), linearly implicit Rosenbrock
//! methods: one Jacobian and one LU decomposition per step, no Newton iteration, L-stable and
//! stiffly accurate. RODAS4 is of order 4 with an embedded order-3 error estimate and a
//! continuous extension of order 3; RODAS5 of order 5, 4 and 4. The continuous extension
//! locates events. The FMU steps with RODAS4, the rig with RODAS5. Why these methods and not a
//! crate: docs/solver.md.
//!
//! Everything works on nalgebra's statically sized vectors and matrices: nothing is allocated
//! while stepping.

mod events;
mod lu;
mod rosenbrock;
mod tableau;

pub use rosenbrock::{Rodas4, Rodas5, Rosenbrock, Sensitivity};
pub use tableau::{Rodas4Tableau, Rodas5Tableau, Tableau};

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// The most event functions a system may declare.
pub const MAX_EVENTS: usize = 4;

/// What the integrator needs of a system `y' = f(t, y)` with discrete modes.
///
/// An event function `g_i` is positive while the current mode holds; the integrator locates the
/// time it crosses below zero and calls [`OdeSystem::apply_event`], which switches the mode and
/// may change the state (an impact).
pub trait OdeSystem<const N: usize> {
    /// Right-hand side `f(t, y)`.
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// `f(t, y)` and, for a system with a [`Quadrature`] whose right-hand side computes the
    /// integrand anyway, `g(y)` (equal to `Quadrature::integrand(y).0`): the stepper keeps the
    /// stages' values for the quadrature. NaN (the default) means "not computed": the
    /// quadrature then evaluates `g` itself.
    fn rhs_and_integrand(&self, t: f64, y: &SVector<f64, N>) -> (SVector<f64, N>, f64) {
        (self.rhs(t, y), f64::NAN)
    }

    /// `f(t, y)`, the Jacobian `df/dy` and the partial derivative `df/dt` at `(t, y)`: the one
    /// place a system writes its Jacobian. They come together because the integrator needs all
    /// three at every step start, and a Jacobian shares most of its work with the right-hand
    /// side; its `f` must equal [`OdeSystem::rhs`]'s bit for bit.
    fn rhs_and_jacobian(
        &self,
        t: f64,
        y: &SVector<f64, N>,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SVector<f64, N>);

    /// `df/dy` and `df/dt` alone (the sensitivities' difference quotients of the Jacobian):
    /// [`OdeSystem::rhs_and_jacobian`] without its `f`.
    #[inline(always)]
    fn jacobian(&self, t: f64, y: &SVector<f64, N>) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
        let (_, jac, ft) = self.rhs_and_jacobian(t, y);
        (jac, ft)
    }

    /// Number of event functions active in the current mode (at most [`MAX_EVENTS`]).
    fn event_count(&self) -> usize {
        0
    }

    /// Event function `i` at `(t, y)`.
    fn event(&self, _i: usize, _t: f64, _y: &SVector<f64, N>) -> f64 {
        f64::INFINITY
    }

    /// Event `i` happened at `(t, y)`: switch the mode, map the state.
    fn apply_event(&mut self, _i: usize, _t: f64, _y: &mut SVector<f64, N>) {}
}

/// A system whose right-hand side depends on `P` inputs `u` held over the integration (an
/// FMU's stroke and velocity at the start of a communication step), for the forward
/// sensitivity `S = dy/du` ([`Rosenbrock::step_with_sensitivity`], docs/solver.md,
/// "The communication step's Jacobian").
pub trait InputSensitivity<const N: usize, const P: usize>: OdeSystem<N> {
    /// `df/dy`, `df/du`, `d(df/du)/dt` at fixed `y` and `d(df/du)/dy` at `(t, y)`.
    fn input_derivatives(&self, t: f64, y: &SVector<f64, N>) -> InputDerivatives<N, P>;

    /// Gradient `dg_i/dy` of event function `i` at `(t, y)`; event functions must not depend
    /// on `t` or `u` explicitly.
    fn event_gradient(&self, i: usize, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// [`OdeSystem::apply_event`], returning the Jacobian `D = dy+/dy-` of the reset map it
    /// applied.
    fn apply_event_with_jacobian(
        &mut self,
        i: usize,
        t: f64,
        y: &mut SVector<f64, N>,
    ) -> SMatrix<f64, N, N>;
}

/// A system with a quadrature component `q' = g(y)`: an integral over the steps that feeds
/// nothing back (an FMU's mean output over a communication step). The stepper integrates it
/// with the states' own stage equations ([`Rosenbrock::step_with_quadrature`], docs/solver.md,
/// "The mean force over a communication step"). `g` must not depend on `t` or on held inputs
/// explicitly (so `g_t = 0`, `g_u = 0`).
pub trait Quadrature<const N: usize>: OdeSystem<N> {
    /// `g(y)` and its gradient `g_y(y)`.
    fn integrand(&self, y: &SVector<f64, N>) -> (f64, SVector<f64, N>);

    /// `a^T g_yy(y) b`: the integrand's curvature, for the sensitivity of `q` on steps after
    /// the first of an integration (where the sensitivity at the start is not zero).
    fn integrand_curvature(
        &self,
        y: &SVector<f64, N>,
        a: &SVector<f64, N>,
        b: &SVector<f64, N>,
    ) -> f64;
}

/// The derivatives [`InputSensitivity::input_derivatives`] returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputDerivatives<const N: usize, const P: usize> {
    /// `df/dy`.
    pub jac: SMatrix<f64, N, N>,
    /// `df/du`.
    pub fu: SMatrix<f64, N, P>,
    /// `d(df/du)/dt` at fixed `y`.
    pub fu_t: SMatrix<f64, N, P>,
    /// `d(df/du_c)/dy`, one matrix per input `c`.
    pub fu_y: [SMatrix<f64, N, N>; P],
}

/// Integrator settings; every limit has a name.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config<const N: usize> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per component.
    #[serde(with = "svector_serde")]
    pub atol: SVector<f64, N>,
    /// Largest step the integrator takes.
    pub max_step: f64,
    /// First step size tried.
    pub initial_step: f64,
    /// A step shorter than this (relative to |t| + 1) is a failure.
    pub minimum_step: f64,
    /// Safety factor of the step-size controller.
    pub safety: f64,
    /// Largest step growth after an accepted step.
    pub max_growth: f64,
    /// Smallest step reduction after a rejected step.
    pub min_shrink: f64,
    /// Rejections in a row that count as a failure.
    pub maximum_rejections: u32,
}

impl<const N: usize> Config<N> {
    /// Settings with relative tolerance `rtol` and absolute tolerances `atol`.
    pub fn new(rtol: f64, atol: SVector<f64, N>) -> Self {
        Config {
            rtol,
            atol,
            // No limit; f64::MAX rather than infinity so the state serializes to JSON.
            max_step: f64::MAX,
            initial_step: 1e-6,
            minimum_step: 1e-14,
            safety: 0.9,
            max_growth: 6.0,
            min_shrink: 0.2,
            maximum_rejections: 60,
        }
    }
}

/// Work done by the integrator, for benchmarks and effort regression tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (error test or non-finite stage).
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Jacobian evaluations (equal to LU decompositions).
    pub jacobian_evals: u64,
    /// Events located and applied.
    pub events: u64,
}

/// Why a step could not be taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolverError {
    /// The error test kept failing until the step size fell below the minimum.
    StepSizeTooSmall {
        /// Time reached.
        time: f64,
        /// Last step size tried.
        step: f64,
    },
    /// Too many rejections in a row.
    TooManyRejections {
        /// Time reached.
        time: f64,
        /// Rejections in a row.
        rejections: u32,
    },
    /// The state or its derivative is not finite at the start of a step.
    NonFiniteState {
        /// Time reached.
        time: f64,
    },
    /// The stop time is before the current time or not finite.
    BadStopTime {
        /// Time reached.
        time: f64,
        /// Requested stop time.
        stop: f64,
    },
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            SolverError::StepSizeTooSmall { time, step } => write!(
                f,
                "integrator step size fell to {:e} s at t = {} s (error test keeps failing)",
                step, time
            ),
            SolverError::TooManyRejections { time, rejections } => write!(
                f,
                "integrator rejected {} steps in a row at t = {} s",
                rejections, time
            ),
            SolverError::NonFiniteState { time } => {
                write!(f, "state or derivative not finite at t = {} s", time)
            }
            SolverError::BadStopTime { time, stop } => {
                write!(
                    f,
                    "stop time {} s is not after the current time {} s",
                    stop, time
                )
            }
        }
    }
}

impl std::error::Error for SolverError {}

/// How a call to [`Rosenbrock::step`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepOutcome {
    /// An internal step was taken; the stop time is still ahead.
    InternalStep,
    /// The step ended on event `i`, which was applied.
    Event(usize),
    /// The stop time was reached.
    StopReached,
}

/// Serde for statically sized vectors as plain arrays (nalgebra's own serde needs a feature
/// whose dependency graph we keep out of the 1.63 build).
pub(crate) mod svector_serde {
    use nalgebra::SVector;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer, const N: usize>(
        v: &SVector<f64, N>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        v.as_slice().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<SVector<f64, N>, D::Error> {
        let v: Vec<f64> = Vec::deserialize(d)?;
        if v.len() != N {
            return Err(serde::de::Error::invalid_length(
                v.len(),
                &"the state dimension",
            ));
        }
        Ok(SVector::from_column_slice(&v))
    }
}
