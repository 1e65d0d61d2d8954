//! The Rosenbrock stepper (RODAS4 or RODAS5, [`super::tableau`]): adaptive steps, error
//! control, continuous output, event location.

use super::events::illinois_root;
use super::lu::SmallLu;
use super::svector_serde;
use super::tableau::{Rodas4Tableau, Rodas5Tableau, Tableau, MAX_STAGES};
use super::{
    Config, InputSensitivity, OdeSystem, Quadrature, SolverError, Stats, StepOutcome, MAX_EVENTS,
};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// Result of one trial step of size `h` from the current point.
struct Trial<const N: usize> {
    y_new: SVector<f64, N>,
    /// Weighted RMS norm of the error estimate (accept if <= 1).
    error: f64,
    /// Dense-output coefficients of the step.
    dense: [SVector<f64, N>; 3],
    /// The factorised `I/(h gamma) - J` of the step, for the sensitivities.
    lu: SmallLu<N>,
    /// The stages' arguments (stage 0: the step's start), for the sensitivities.
    args: [SVector<f64, N>; MAX_STAGES],
    /// The stages' increments `U_i`, for the sensitivities.
    u: [SVector<f64, N>; MAX_STAGES],
    /// The quadrature's integrand at the stages' arguments where the right-hand side computed
    /// it ([`OdeSystem::rhs_and_integrand`]; NaN where not, and at stage 0).
    g: [f64; MAX_STAGES],
}

/// Forward sensitivity `S = dy/du` of the state with respect to `P` inputs held over the
/// integration, carried by [`Rosenbrock::step_with_sensitivity`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensitivity<const N: usize, const P: usize> {
    /// `dy/du`.
    pub s: SMatrix<f64, N, P>,
    /// `dq/du` of the quadrature component carried with it ([`Quadrature`]).
    pub dq: SMatrix<f64, 1, P>,
    /// False once a step could not carry it (an event re-step whose stages failed, or a
    /// grazing event, where the event time does not depend smoothly on `u`); `s` is then
    /// meaningless.
    pub valid: bool,
}

impl<const N: usize, const P: usize> Sensitivity<N, P> {
    /// `S = 0`: the state at the start does not depend on the inputs.
    pub fn zero() -> Self {
        Sensitivity {
            s: SMatrix::zeros(),
            dq: SMatrix::zeros(),
            valid: true,
        }
    }
}

/// What the stepper tells a sensitivity computation: a step taken, an event to apply.
trait Tracker<const N: usize, S: OdeSystem<N>> {
    /// The step of `h` from `(t0, y0)` described by `trial` was taken.
    fn step_taken(&mut self, sys: &S, t0: f64, y0: &SVector<f64, N>, h: f64, trial: &Trial<N>);
    /// A step was taken without its stages (the event's re-step failed): from the start of the
    /// continuous extension `dense` to `t1`, where the state was interpolated.
    fn step_lost(&mut self, sys: &S, dense: &Dense<N>, t1: f64);
    /// Applies event `i` at `(t, y)`.
    fn event(&mut self, sys: &mut S, i: usize, t: f64, y: &mut SVector<f64, N>);
}

/// No sensitivities: the plain stepper (the rig's path).
struct NoTracking;

impl<const N: usize, S: OdeSystem<N>> Tracker<N, S> for NoTracking {
    #[inline(always)]
    fn step_taken(&mut self, _: &S, _: f64, _: &SVector<f64, N>, _: f64, _: &Trial<N>) {}
    #[inline(always)]
    fn step_lost(&mut self, _: &S, _: &Dense<N>, _: f64) {}
    #[inline(always)]
    fn event(&mut self, sys: &mut S, i: usize, t: f64, y: &mut SVector<f64, N>) {
        sys.apply_event(i, t, y);
    }
}

/// The integrand `g` and its gradient at the stages' arguments of `trial` (stage 0: the step's
/// start).
fn stage_integrands<const N: usize, T: Tableau, S: Quadrature<N>>(
    sys: &S,
    trial: &Trial<N>,
) -> ([f64; MAX_STAGES], [SVector<f64, N>; MAX_STAGES]) {
    let mut g = [0.0; MAX_STAGES];
    let mut gy = [SVector::<f64, N>::zeros(); MAX_STAGES];
    for i in 0..T::STAGES {
        let (gi, gyi) = sys.integrand(&trial.args[i]);
        g[i] = gi;
        gy[i] = gyi;
    }
    (g, gy)
}

/// The integrand at the stages' arguments of `trial`, reusing the right-hand side's values
/// where it computed them, and its gradient at the step's start: all the quadrature without
/// sensitivities needs (one evaluation of `g` per step instead of one per stage).
// The stage index picks the value and the argument alike.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn stage_values<const N: usize, T: Tableau, S: Quadrature<N>>(
    sys: &S,
    trial: &Trial<N>,
) -> ([f64; MAX_STAGES], SVector<f64, N>) {
    let (g0, gy0) = sys.integrand(&trial.args[0]);
    let mut g = trial.g;
    g[0] = g0;
    for i in 1..T::STAGES {
        if g[i].is_nan() {
            g[i] = sys.integrand(&trial.args[i]).0;
        }
    }
    (g, gy0)
}

/// The increment of the quadrature `q' = g(y)` over the step `trial` of `h`, from the
/// integrand at the stages `g` and its gradient at the start `gy0`: the method's own stage
/// equations for the system `(y, q)`, whose Jacobian has the row `g_y` and a zero column for
/// `q` (and `g_t = 0`). The row of `I/(h gamma) - J` for `q` is `(-g_y, 1/(h gamma))`, so
/// each stage's increment is explicit,
/// `Uq_i = h gamma (g(Y_i) + g_y U_i + sum_j (CC_ij / h) Uq_j)`,
/// and `q` advances as `y` does: the stiffly accurate last argument plus the last increment
/// (docs/solver.md, "The mean force over a communication step").
// The stage index `j` picks the increment and its coefficient alike.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn quadrature_increment<const N: usize, T: Tableau>(
    g: &[f64; MAX_STAGES],
    gy0: &SVector<f64, N>,
    h: f64,
    trial: &Trial<N>,
) -> f64 {
    let c = h * T::GAMMA;
    let inv_h = 1.0 / h;
    let mut uq = [0.0; MAX_STAGES];
    uq[0] = c * (g[0] + gy0.dot(&trial.u[0]));
    let mut arg = 0.0;
    for i in 1..T::STAGES {
        arg = if i <= T::OWN_ROWS {
            let mut a = 0.0;
            for j in 0..i {
                a += T::A[i][j] * uq[j];
            }
            a
        } else {
            arg + uq[i - 1]
        };
        let mut b = g[i] + gy0.dot(&trial.u[i]);
        for j in 0..i {
            b += T::CC[i][j] * inv_h * uq[j];
        }
        uq[i] = c * b;
    }
    arg + uq[T::STAGES - 1]
}

/// `int g(y(t)) dt` from the start of `d` to `t1` on the continuous extension, by 3-point
/// Gauss-Legendre: for the rare step whose event re-step failed (no stages to integrate by).
fn quadrature_on_extension<const N: usize, S: Quadrature<N>>(
    sys: &S,
    d: &Dense<N>,
    t1: f64,
) -> f64 {
    let half = 0.5 * (t1 - d.t0);
    let mid = d.t0 + half;
    let x = (0.6f64).sqrt() * half;
    let g = |t: f64| sys.integrand(&d.at(t)).0;
    half * ((5.0 / 9.0) * (g(mid - x) + g(mid + x)) + (8.0 / 9.0) * g(mid))
}

/// The quadrature alone, carried through each step (an FMU step without sensitivities).
struct Integrated<'a, T: Tableau> {
    q: &'a mut f64,
    method: PhantomData<T>,
}

impl<'a, const N: usize, T: Tableau, S: Quadrature<N>> Tracker<N, S> for Integrated<'a, T> {
    #[inline(always)]
    fn step_taken(&mut self, sys: &S, _: f64, _: &SVector<f64, N>, h: f64, trial: &Trial<N>) {
        let (g, gy0) = stage_values::<N, T, S>(sys, trial);
        *self.q += quadrature_increment::<N, T>(&g, &gy0, h, trial);
    }
    fn step_lost(&mut self, sys: &S, dense: &Dense<N>, t1: f64) {
        *self.q += quadrature_on_extension(sys, dense, t1);
    }
    /// `q` is continuous at events: nothing to add.
    #[inline(always)]
    fn event(&mut self, sys: &mut S, i: usize, t: f64, y: &mut SVector<f64, N>) {
        sys.apply_event(i, t, y);
    }
}

/// The sensitivities carried through each step by the method's own tableau, with the
/// quadrature and its sensitivity.
struct Tracked<'a, const N: usize, const P: usize, T: Tableau> {
    q: &'a mut f64,
    sens: &'a mut Sensitivity<N, P>,
    /// Size of each state component (`atol / rtol`): the scale of the difference quotients
    /// of the Jacobian along the sensitivity's columns.
    scale: SVector<f64, N>,
    method: PhantomData<T>,
}

impl<'a, const N: usize, const P: usize, T: Tableau> Tracked<'a, N, P, T> {
    /// The second-derivative terms of the variational stages, `(dJ/dy S0)` (one matrix per
    /// input, to multiply the stage increments with) and `(dJ/dt) S0`: central differences of
    /// the system's analytic Jacobian along each column of `S0` and in time. Zero, and not
    /// computed, on the first integrator step of a communication step, where `S0 = 0`.
    fn second_derivatives<S: OdeSystem<N>>(
        &self,
        sys: &S,
        t0: f64,
        y0: &SVector<f64, N>,
        h: f64,
    ) -> Option<([SMatrix<f64, N, N>; P], SMatrix<f64, N, P>)> {
        let s0 = &self.sens.s;
        if s0.iter().all(|&x| x == 0.0) {
            return None;
        }
        let mut dj = [SMatrix::<f64, N, N>::zeros(); P];
        for (c, d) in dj.iter_mut().enumerate() {
            let col = s0.column(c).into_owned();
            // A step of about 1e-6 of each component's size along the column.
            let reach = col
                .iter()
                .zip(self.scale.iter().zip(y0.iter()))
                .map(|(&x, (&sc, &y))| x.abs() / sc.max(y.abs()))
                .fold(0.0, f64::max);
            if reach == 0.0 {
                continue;
            }
            let eps = 1e-6 / reach;
            let (hi, _) = sys.jacobian(t0, &(y0 + col * eps));
            let (lo, _) = sys.jacobian(t0, &(y0 - col * eps));
            *d = (hi - lo) * (0.5 / eps);
        }
        let dt = 1e-4 * h;
        let (hi, _) = sys.jacobian(t0 + dt, y0);
        let (lo, _) = sys.jacobian(t0 - dt, y0);
        let jt_s0 = (hi - lo) * (0.5 / dt) * s0;
        Some((dj, jt_s0))
    }
}

/// `lu^-1 b`, column by column.
fn solve_columns<const N: usize, const P: usize>(
    lu: &SmallLu<N>,
    b: &SMatrix<f64, N, P>,
) -> SMatrix<f64, N, P> {
    let mut x = SMatrix::<f64, N, P>::zeros();
    for c in 0..P {
        x.set_column(c, &lu.solve(&b.column(c).into_owned()));
    }
    x
}

impl<'a, const N: usize, const P: usize, T: Tableau, S: InputSensitivity<N, P> + Quadrature<N>>
    Tracker<N, S> for Tracked<'a, N, P, T>
{
    /// The variational equation `S' = J(t, y) S + df/du(t, y)` through the step by the same
    /// tableau, step size and LU, as the method would integrate `(y, S)` together: its stages
    /// at the stages' own points `(t0 + c_i h, Y_i)` with their Jacobians, the coupling
    /// `d(df/du)/dy U_i` to the state's increments, and as its time derivative the explicit
    /// one of `df/du` (docs/solver.md, "The communication step's Jacobian": what is left out,
    /// `(dJ/dy S0) U_i` and `(dJ/dt) S0`, vanishes on the first step of a communication step).
    // The stage index `j` picks the increment and its coefficient alike.
    #[allow(clippy::needless_range_loop)]
    ///
    /// The quadrature's sensitivity `dq/du` goes the same way, as the component `S_q' = g_y S`
    /// (`g_u = 0`) of the same augmented system: its row of `I/(h gamma) - J` couples it to the
    /// state's sensitivity increments `V_i` by `-g_y` and to the state's increments `U_i` by
    /// `-(g_yy S0)`, so `Vq_i = h gamma (g_y(Y_i) S_i + g_y V_i + U_i^T g_yy S0
    /// + sum_j (CC_ij / h) Vq_j)`, explicit like `Uq_i`.
    fn step_taken(&mut self, sys: &S, t0: f64, y0: &SVector<f64, N>, h: f64, trial: &Trial<N>) {
        let (g, gy) = stage_integrands::<N, T, S>(sys, trial);
        *self.q += quadrature_increment::<N, T>(&g, &gy[0], h, trial);
        if !self.sens.valid {
            return;
        }
        let inv_h = 1.0 / h;
        let s0 = self.sens.s;
        let c_q = h * T::GAMMA;
        // U_i^T g_yy(y0) S0, per input.
        let curvature = |i: usize| {
            let mut r = SMatrix::<f64, 1, P>::zeros();
            for c in 0..P {
                r[(0, c)] = sys.integrand_curvature(y0, &trial.u[i], &s0.column(c).into_owned());
            }
            r
        };
        let mut vq = [SMatrix::<f64, 1, P>::zeros(); MAX_STAGES];
        let d0 = sys.input_derivatives(t0, y0);
        let second = self.second_derivatives(sys, t0, y0, h);
        // The coupling of stage i to the state's increment U_i through the step's Jacobian's
        // dependence on u: (d(df/du)/dy + dJ/dy S0) U_i, per input.
        let coupling = |i: usize| {
            let mut l = SMatrix::<f64, N, P>::zeros();
            for c in 0..P {
                let mut m = d0.fu_y[c];
                if let Some((dj, _)) = &second {
                    m += dj[c];
                }
                l.set_column(c, &(m * trial.u[i]));
            }
            l
        };
        // The time derivative of df/du along the solution: d(df/du)/dt + (dJ/dt) S0.
        let fu_t = match &second {
            Some((_, jt_s0)) => d0.fu_t + jt_s0,
            None => d0.fu_t,
        };
        let mut v = [SMatrix::<f64, N, P>::zeros(); MAX_STAGES];
        v[0] = solve_columns(
            &trial.lu,
            &(d0.jac * s0 + d0.fu + coupling(0) + fu_t * (h * T::D[0])),
        );
        vq[0] = (gy[0].transpose() * (s0 + v[0]) + curvature(0)) * c_q;
        let mut arg = s0;
        let mut arg_q = SMatrix::<f64, 1, P>::zeros();
        for i in 1..T::STAGES {
            arg_q = if i <= T::OWN_ROWS {
                let mut a = SMatrix::<f64, 1, P>::zeros();
                for j in 0..i {
                    a += vq[j] * T::A[i][j];
                }
                a
            } else {
                arg_q + vq[i - 1]
            };
            arg = if i <= T::OWN_ROWS {
                let mut a = s0;
                for j in 0..i {
                    a += v[j] * T::A[i][j];
                }
                a
            } else {
                arg + v[i - 1]
            };
            let di = sys.input_derivatives(t0 + T::C[i] * h, &trial.args[i]);
            let mut b = di.jac * arg + di.fu + coupling(i);
            for j in 0..i {
                b += v[j] * (T::CC[i][j] * inv_h);
            }
            if T::D[i] != 0.0 {
                b += fu_t * (h * T::D[i]);
            }
            v[i] = solve_columns(&trial.lu, &b);
            let mut bq = gy[i].transpose() * arg + gy[0].transpose() * v[i] + curvature(i);
            for j in 0..i {
                bq += vq[j] * (T::CC[i][j] * inv_h);
            }
            vq[i] = bq * c_q;
        }
        let s1 = arg + v[T::STAGES - 1];
        let dq1 = self.sens.dq + arg_q + vq[T::STAGES - 1];
        if s1.iter().all(|x| x.is_finite()) && dq1.iter().all(|x| x.is_finite()) {
            self.sens.s = s1;
            self.sens.dq = dq1;
        } else {
            self.sens.valid = false;
        }
    }

    fn step_lost(&mut self, sys: &S, dense: &Dense<N>, t1: f64) {
        *self.q += quadrature_on_extension(sys, dense, t1);
        self.sens.valid = false;
    }

    /// The saltation of the sensitivity at the event: `S+ = D S- + (f+ - D f-) dt_e/du`,
    /// `dt_e/du = -(g_y S-) / (g_y f-)`, `D` the reset map's Jacobian. `q` does not jump; its
    /// sensitivity moves by `(g(y+) - g(y-)) dt_e/du` (zero when the reset leaves `g`
    /// unchanged, as the tensioner's does the pressure).
    fn event(&mut self, sys: &mut S, i: usize, t: f64, y: &mut SVector<f64, N>) {
        let f_minus = sys.rhs(t, y);
        let g_minus = sys.integrand(y).0;
        let g = sys.event_gradient(i, t, y);
        let d = sys.apply_event_with_jacobian(i, t, y);
        if !self.sens.valid {
            return;
        }
        let f_plus = sys.rhs(t, y);
        let s = self.sens.s;
        let rate = g.dot(&f_minus);
        let dt_du = (g.transpose() * s) * (-1.0 / rate);
        let s_plus = d * s + (f_plus - d * f_minus) * dt_du;
        let dq_plus = self.sens.dq + dt_du * (sys.integrand(y).0 - g_minus);
        if rate != 0.0
            && s_plus.iter().all(|x| x.is_finite())
            && dq_plus.iter().all(|x| x.is_finite())
        {
            self.sens.s = s_plus;
            self.sens.dq = dq_plus;
        } else {
            // A grazing event (g_y f- = 0): the event time does not depend smoothly on u.
            self.sens.valid = false;
        }
    }
}

/// Continuous extension of the last accepted step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Dense<const N: usize> {
    t0: f64,
    h: f64,
    #[serde(with = "svector_serde")]
    y0: SVector<f64, N>,
    #[serde(with = "svector_serde")]
    y1: SVector<f64, N>,
    #[serde(with = "svector_serde")]
    c2: SVector<f64, N>,
    #[serde(with = "svector_serde")]
    c3: SVector<f64, N>,
    /// Zero for RODAS4, whose continuous extension is of order 3.
    #[serde(with = "svector_serde")]
    c4: SVector<f64, N>,
}

impl<const N: usize> Dense<N> {
    /// The continuous extension of `trial`, a step of `h` from `(t0, y0)`.
    fn of(t0: f64, h: f64, y0: SVector<f64, N>, trial: &Trial<N>) -> Self {
        let [c2, c3, c4] = trial.dense;
        Dense {
            t0,
            h,
            y0,
            y1: trial.y_new,
            c2,
            c3,
            c4,
        }
    }

    fn at(&self, t: f64) -> SVector<f64, N> {
        let s = if self.h > 0.0 {
            (t - self.t0) / self.h
        } else {
            1.0
        };
        let s1 = 1.0 - s;
        self.y0 * s1 + (self.y1 + (self.c2 + (self.c3 + self.c4 * s) * s) * s1) * s
    }
}

/// Rosenbrock integrator state with the coefficients `T`: time, state vector, proposed step,
/// statistics and the continuous extension of the last step. Plain data: cloning it is a
/// complete snapshot (FMU state).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Rosenbrock<const N: usize, T: Tableau> {
    config: Config<N>,
    t: f64,
    #[serde(with = "svector_serde")]
    y: SVector<f64, N>,
    h: f64,
    /// Size and error of the last accepted step, for the predictive controller.
    last_accepted: Option<(f64, f64)>,
    /// The next step starts where the right-hand side jumps in time (new inputs of an FMU).
    at_discontinuity: bool,
    /// Step size to try first after a discontinuity: learnt from the last first step after
    /// one (see [`Rosenbrock::mark_discontinuity`]).
    h_discontinuity: Option<f64>,
    stats: Stats,
    dense: Option<Dense<N>>,
    #[serde(skip)]
    method: PhantomData<T>,
}

/// RODAS4: order 4, continuous extension of order 3; the FMU's integrator (its communication
/// steps are one or two integrator steps each, where RODAS4's fewer stages are cheaper).
pub type Rodas4<const N: usize> = Rosenbrock<N, Rodas4Tableau>;

/// RODAS5: order 5, continuous extension of order 4; the rig's integrator (docs/solver.md,
/// "RODAS5 for the rig": 1.3x cheaper at its default tolerance, for a smaller loop error).
pub type Rodas5<const N: usize> = Rosenbrock<N, Rodas5Tableau>;

impl<const N: usize, T: Tableau> Rosenbrock<N, T> {
    /// Integrator at `(t0, y0)` with `config`.
    pub fn new(config: Config<N>, t0: f64, y0: SVector<f64, N>) -> Self {
        Rosenbrock {
            h: config.initial_step,
            config,
            t: t0,
            y: y0,
            last_accepted: None,
            at_discontinuity: false,
            h_discontinuity: None,
            stats: Stats::default(),
            dense: None,
            method: PhantomData,
        }
    }

    /// Current time.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn state(&self) -> &SVector<f64, N> {
        &self.y
    }

    /// Replaces the state (mode switches decided outside the integrator, restarts).
    pub fn set_state(&mut self, t: f64, y: SVector<f64, N>) {
        self.t = t;
        self.y = y;
        self.dense = None;
    }

    /// Says that the right-hand side jumps at the current time (an FMU's inputs change at every
    /// communication point: the velocity is piecewise constant). The solution then has a fast
    /// transient right after this time (the chamber pressure settling to the new flow), which
    /// the smooth-solution step proposal overrates: the first step after a jump was rejected
    /// two to four times in a row while the ball was open (docs/solver.md, "Communication
    /// points"). The first step after a jump therefore starts from the size the error control
    /// chose for the first step after the previous jump, grown or shrunk by its error as any
    /// proposal is.
    pub fn mark_discontinuity(&mut self) {
        self.at_discontinuity = true;
    }

    /// Work done so far.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Settings.
    pub fn config(&self) -> &Config<N> {
        &self.config
    }

    /// Changes the settings (a new tolerance); the state is kept.
    pub fn set_config(&mut self, config: Config<N>) {
        self.config = config;
    }

    /// State at `t` inside the last step (continuous extension of order 3 for RODAS4, 4 for
    /// RODAS5); `None` if `t` is outside it or no step has been taken since the last state
    /// change.
    pub fn interpolate(&self, t: f64) -> Option<SVector<f64, N>> {
        let d = self.dense.as_ref()?;
        let tol = 1e-12 * (d.t0.abs() + d.h);
        if t < d.t0 - tol || t > d.t0 + d.h + tol {
            return None;
        }
        Some(d.at(t))
    }

    /// Integrates until `t_stop`, applying every event on the way.
    pub fn advance_to<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t_stop: f64,
    ) -> Result<(), SolverError> {
        while self.t < t_stop {
            if self.step(sys, t_stop)? == StepOutcome::StopReached {
                break;
            }
        }
        Ok(())
    }

    /// One accepted step towards `t_stop` (never beyond it), ending early at the first event.
    pub fn step<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t_stop: f64,
    ) -> Result<StepOutcome, SolverError> {
        self.step_tracked(sys, t_stop, &mut NoTracking)
    }

    /// [`Rosenbrock::step`], adding to `q` the integral of the system's quadrature integrand
    /// `g(y)` over the step ([`Quadrature`]), by the method's own stages: the steps are those
    /// of `step`, bit for bit (`q` is not error-controlled).
    pub fn step_with_quadrature<S: Quadrature<N>>(
        &mut self,
        sys: &mut S,
        t_stop: f64,
        q: &mut f64,
    ) -> Result<StepOutcome, SolverError> {
        let mut integrated = Integrated::<T> {
            q,
            method: PhantomData,
        };
        self.step_tracked(sys, t_stop, &mut integrated)
    }

    /// [`Rosenbrock::step_with_quadrature`], also carrying the sensitivity `sens` of the state
    /// (and of `q`, `sens.dq`) with respect to the system's held inputs through the step and
    /// its event (staggered direct method: the steps, their sizes and their error control are
    /// those of `step`, bit for bit).
    pub fn step_with_sensitivity<S: InputSensitivity<N, P> + Quadrature<N>, const P: usize>(
        &mut self,
        sys: &mut S,
        t_stop: f64,
        q: &mut f64,
        sens: &mut Sensitivity<N, P>,
    ) -> Result<StepOutcome, SolverError> {
        let mut tracked = Tracked::<N, P, T> {
            q,
            sens,
            scale: self.config.atol / self.config.rtol,
            method: PhantomData,
        };
        self.step_tracked(sys, t_stop, &mut tracked)
    }

    fn step_tracked<S: OdeSystem<N>, K: Tracker<N, S>>(
        &mut self,
        sys: &mut S,
        t_stop: f64,
        tracker: &mut K,
    ) -> Result<StepOutcome, SolverError> {
        let t = self.t;
        if !t_stop.is_finite() || t_stop < t {
            return Err(SolverError::BadStopTime {
                time: t,
                stop: t_stop,
            });
        }
        // Time-ulp-level remainders are not worth a step: treat them as reached.
        let remaining = t_stop - t;
        if remaining <= 4.0 * f64::EPSILON * t.abs().max(1.0) {
            self.t = t_stop;
            return Ok(StepOutcome::StopReached);
        }
        let (f0, jac, ft) = sys.rhs_and_jacobian(t, &self.y);
        self.stats.rhs_evals += 1;
        self.stats.jacobian_evals += 1;
        if !all_finite(&f0) || !all_finite(&self.y) || !jac.iter().all(|v| v.is_finite()) {
            return Err(SolverError::NonFiniteState { time: t });
        }

        let first_after_jump = self.at_discontinuity;
        self.at_discontinuity = false;
        // The proposal of the smooth steps, and the one for this step.
        let smooth = self.h.min(self.config.max_step);
        let mut h = match self.h_discontinuity {
            Some(hd) if first_after_jump => smooth.min(hd),
            _ => smooth,
        };
        let mut rejections = 0u32;
        loop {
            let clipped = h >= remaining;
            if clipped {
                h = remaining;
            } else if 2.0 * h > remaining {
                // Two equal steps to the stop rather than a full one and a sliver.
                h = 0.5 * remaining;
            }
            let trial = self.trial(sys, &f0, &jac, &ft, h);
            let error = trial.as_ref().map_or(f64::INFINITY, |tr| tr.error);
            if error <= 1.0 {
                let trial = trial.expect("finite error means a trial");
                let err = error.max(1e-10);
                // What this step's error says of the next one's size, before the predictive
                // correction and the growth cap.
                let own = self.config.safety / T::controller_root(err);
                let mut factor = own;
                // Gustafsson's predictive controller (as in Hairer's rodas.f): when the error
                // grows from step to step, shrink before a rejection forces it.
                if let Some((h_acc, err_acc)) = self.last_accepted {
                    let predictive = self.config.safety
                        * (h / h_acc)
                        * T::controller_root(err_acc / (err * err));
                    factor = factor.min(predictive);
                }
                self.last_accepted = Some((h, err.max(1e-2)));
                let cap = if rejections > 0 {
                    1.0
                } else {
                    self.config.max_growth
                };
                let mut next = h * factor.min(cap).max(self.config.min_shrink);
                if first_after_jump {
                    // The next first step after a jump: from this one's own error, not from the
                    // smooth steps' history.
                    self.h_discontinuity = Some(h * own.min(cap).max(self.config.min_shrink));
                }
                if clipped || first_after_jump {
                    // A step cut short by the stop time, or one through the transient after a
                    // jump, says nothing against the smooth proposal.
                    next = next.max(smooth);
                }
                self.h = next;
                return Ok(self.accept(sys, &f0, &jac, &ft, h, trial, t_stop, clipped, tracker));
            }
            rejections += 1;
            self.stats.rejected += 1;
            let factor = if error.is_finite() {
                (self.config.safety / T::controller_root(error)).max(self.config.min_shrink)
            } else {
                0.25
            };
            h *= factor.min(0.9);
            if h < self.config.minimum_step * (t.abs() + 1.0) {
                return Err(SolverError::StepSizeTooSmall { time: t, step: h });
            }
            if rejections >= self.config.maximum_rejections {
                return Err(SolverError::TooManyRejections {
                    time: t,
                    rejections,
                });
            }
        }
    }

    /// Takes the accepted trial, or the part of it up to the first event.
    #[allow(clippy::too_many_arguments)]
    fn accept<S: OdeSystem<N>, K: Tracker<N, S>>(
        &mut self,
        sys: &mut S,
        f0: &SVector<f64, N>,
        jac: &SMatrix<f64, N, N>,
        ft: &SVector<f64, N>,
        h: f64,
        trial: Trial<N>,
        t_stop: f64,
        clipped: bool,
        tracker: &mut K,
    ) -> StepOutcome {
        let t0 = self.t;
        let y0 = self.y;
        let t1 = if clipped { t_stop } else { t0 + h };
        self.stats.steps += 1;
        let dense = Dense::of(t0, h, y0, &trial);

        // Event detection: a function that was >= 0 and ends < 0 crossed during the step.
        let n_events = sys.event_count().min(MAX_EVENTS);
        let mut first: Option<(usize, f64)> = None;
        for i in 0..n_events {
            let g0 = sys.event(i, t0, &y0);
            let g1 = sys.event(i, t1, &trial.y_new);
            if g0 >= 0.0 && g1 < 0.0 {
                let root = illinois_root(
                    |t| sys.event(i, t, &dense.at(t)),
                    t0,
                    g0,
                    t1,
                    g1,
                    1e-13 * (t1.abs() + 1.0),
                );
                if first.map_or(true, |(_, tf)| root < tf) {
                    first = Some((i, root));
                }
            }
        }

        if let Some((i, t_event)) = first {
            // Re-step exactly to the event rather than trusting the interpolant: the
            // shorter step from the same point is at least as accurate as the accepted one.
            let h_event = t_event - t0;
            let y_event = if h_event > 0.0 {
                match self.trial(sys, f0, jac, ft, h_event) {
                    Some(tr) => {
                        self.dense = Some(Dense::of(t0, h_event, y0, &tr));
                        tracker.step_taken(sys, t0, &y0, h_event, &tr);
                        tr.y_new
                    }
                    None => {
                        tracker.step_lost(sys, &dense, t_event);
                        dense.at(t_event)
                    }
                }
            } else {
                self.dense = None;
                y0
            };
            let mut y = y_event;
            tracker.event(sys, i, t_event, &mut y);
            self.stats.events += 1;
            self.t = t_event;
            self.y = y;
            return StepOutcome::Event(i);
        }

        tracker.step_taken(sys, t0, &y0, h, &trial);
        self.dense = Some(dense);
        self.t = t1;
        self.y = trial.y_new;
        if clipped {
            StepOutcome::StopReached
        } else {
            StepOutcome::InternalStep
        }
    }

    /// One Rosenbrock step of size `h` from the current point; `None` if the stage equations
    /// are singular or produce non-finite numbers.
    // The stage index `j` picks the increment and its coefficient alike.
    #[allow(clippy::needless_range_loop)]
    fn trial<S: OdeSystem<N>>(
        &mut self,
        sys: &S,
        f0: &SVector<f64, N>,
        jac: &SMatrix<f64, N, N>,
        ft: &SVector<f64, N>,
        h: f64,
    ) -> Option<Trial<N>> {
        // A tableau with more stages than are written out below does not compile.
        #[allow(clippy::let_unit_value)]
        let () = StageCount::<T>::CHECKED;
        let t = self.t;
        let y = self.y;
        let e = SMatrix::<f64, N, N>::identity() * (1.0 / (h * T::GAMMA)) - jac;
        let lu = SmallLu::new(&e)?;
        let start = StepStart {
            lu: &lu,
            t,
            y: &y,
            h,
            inv_h: 1.0 / h,
            ft,
        };
        let mut stages = Stages {
            u: [SVector::<f64, N>::zeros(); MAX_STAGES],
            args: [y; MAX_STAGES],
            g: [f64::NAN; MAX_STAGES],
        };
        // The stages one by one with their index a constant, so that every sum over the earlier
        // increments unrolls (a loop over the stages left them as loops: 4.4 % of the rig's
        // instructions); the stages a method does not have are skipped at compile time.
        stages.u[0] = lu.solve(&(f0 + ft * (h * T::D[0])));
        self.stage::<S, 1>(sys, &start, &mut stages);
        self.stage::<S, 2>(sys, &start, &mut stages);
        self.stage::<S, 3>(sys, &start, &mut stages);
        self.stage::<S, 4>(sys, &start, &mut stages);
        self.stage::<S, 5>(sys, &start, &mut stages);
        self.stage::<S, 6>(sys, &start, &mut stages);
        self.stage::<S, 7>(sys, &start, &mut stages);
        let Stages { u, args, g } = stages;
        // Stiffly accurate: the new solution is the last stage's argument plus its increment,
        // and that increment is the error estimate.
        let last = u[T::STAGES - 1];
        let y_new = args[T::STAGES - 1] + last;
        let mut sum = 0.0;
        for k in 0..N {
            let scale = self.config.atol[k] + self.config.rtol * y[k].abs().max(y_new[k].abs());
            let r = last[k] / scale;
            sum += r * r;
        }
        let error = (sum / N as f64).sqrt();
        let mut dense = [SVector::<f64, N>::zeros(); 3];
        for (row, d) in dense.iter_mut().enumerate().take(T::DENSE_ROWS) {
            for j in 0..T::STAGES {
                *d += u[j] * T::H[row][j];
            }
        }
        if !error.is_finite() || !all_finite(&y_new) {
            return None;
        }
        Some(Trial {
            y_new,
            error,
            dense,
            lu,
            args,
            u,
            g,
        })
    }

    /// Stage `I` (1 to [`WRITTEN_STAGES`] - 1; nothing from `T::STAGES` on) of a trial: its
    /// right-hand side at its argument (up to `T::OWN_ROWS`: `y + sum_j A[I][j] U_j`; after
    /// it: the previous stage's argument plus its increment), the coupling to the earlier
    /// increments, the time-derivative term, and the solve for `U_I`, into `stages` with the
    /// argument and the quadrature's integrand there if the right-hand side gave it.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn stage<S: OdeSystem<N>, const I: usize>(
        &mut self,
        sys: &S,
        start: &StepStart<N>,
        stages: &mut Stages<N>,
    ) {
        if I >= T::STAGES {
            return;
        }
        let u = &mut stages.u;
        let arg = if I <= T::OWN_ROWS {
            let mut a = *start.y;
            for j in 0..I {
                a += u[j] * T::A[I][j];
            }
            a
        } else {
            stages.args[I - 1] + u[I - 1]
        };
        self.stats.rhs_evals += 1;
        let (mut b, g_i) = sys.rhs_and_integrand(start.t + T::C[I] * start.h, &arg);
        stages.g[I] = g_i;
        for j in 0..I {
            b += u[j] * (T::CC[I][j] * start.inv_h);
        }
        if T::D[I] != 0.0 {
            b += start.ft * (start.h * T::D[I]);
        }
        u[I] = start.lu.solve(&b);
        stages.args[I] = arg;
    }
}

/// The stages [`Rosenbrock::trial`] writes out (stage 0 and `stage::<S, 1>` to
/// `stage::<S, 7>`).
const WRITTEN_STAGES: usize = 8;

/// The compile-time check of a tableau's shape against the stepper: evaluated where a trial
/// step is compiled for `T`, so a method with more stages than [`Rosenbrock::trial`] writes out
/// (or rows out of order) fails to build instead of silently skipping stages.
struct StageCount<T>(PhantomData<T>);

impl<T: Tableau> StageCount<T> {
    const CHECKED: () = assert!(
        T::STAGES >= 2
            && T::STAGES <= WRITTEN_STAGES
            && T::STAGES <= MAX_STAGES
            && T::OWN_ROWS < T::STAGES
            && T::DENSE_ROWS <= 3,
        "tableau shape: 2 to 8 stages, its own rows before the last, at most 3 dense rows"
    );
}

/// What every stage of a trial reads: the step's start, its size and the factorised
/// `I/(h gamma) - J`.
struct StepStart<'a, const N: usize> {
    lu: &'a SmallLu<N>,
    t: f64,
    y: &'a SVector<f64, N>,
    h: f64,
    inv_h: f64,
    ft: &'a SVector<f64, N>,
}

/// What the stages of a trial write: their increments `U_i`, their arguments (stage 0: the
/// step's start) and the quadrature's integrand where the right-hand side gave it.
struct Stages<const N: usize> {
    u: [SVector<f64, N>; MAX_STAGES],
    args: [SVector<f64, N>; MAX_STAGES],
    g: [f64; MAX_STAGES],
}

fn all_finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}
