//! The plunger's equation of motion, Eq. (1) read for the stroke: the force-driven tensioner.
//!
//! Displacement-driven (the FMU's default, [`super::tensioner`]), the host prescribes the
//! stroke and Eq. (1) is read for the load `F` the guide receives. Force-driven, the FMU moves
//! the plunger itself: a mass `m` (the plunger's `m_p` plus whatever the host reduces onto the
//! plunger axis: arm, guide shoe) under the host's force `F_ext` along `+s` and the
//! tensioner's own force `F = F0 + k s + (p - p_a) A` outward,
//!
//! ```text
//! s' = v,    m v' = F_ext(t, s, v) - F(s, p)
//! ```
//!
//! with Eq. (1)'s sign convention turned to the FMU's (`s = -X_p`, compression positive) and
//! its gravity `F_g` left in `F_ext` (the host knows the installation angle). The mass and the
//! oil column then sit in one implicit integration, so the stiff oscillation of the mass on
//! the column (1e6-1e8 N/m) is resolved by the FMU's own adaptive steps rather than by the
//! host's communication step (docs/coupling.md, "Force-driven").
//!
//! Over a communication step the host's force is its linearisation at the step's start,
//! [`HostForce`]: `F_ext = F_k + dF/dt (t - t_k) + dF/ds (s - s_k) + dF/dv (v - v_k)`. With the
//! host's stiffness and damping inside the FMU's implicit step, a chain spring on a light
//! plunger stays stable at any step (the coupling left is the host's own, soft, dynamics).
//!
//! The state is the tensioner's four, [`super::tensioner::State`], followed by `s` and `v`.

use super::excitation::Kinematics;
use super::plunger;
use super::tensioner::{self, Tensioner, N as N_HYDRAULIC, P_REF, Z};
use crate::solver::{OdeSystem, Quadrature};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Number of states: the tensioner's plus stroke and velocity.
pub const N: usize = N_HYDRAULIC + 2;
/// Index of the stroke (m, compression positive).
pub const S: usize = N_HYDRAULIC;
/// Index of the velocity (m/s).
pub const V: usize = N_HYDRAULIC + 1;

/// State vector of the force-driven tensioner.
pub type State = SVector<f64, N>;

/// The host's force on the plunger over one communication step, linearised at its start
/// `(t0, s0, v0)`: `f0 + df_dt (t - t0) + df_ds (s - s0) + df_dv (v - v0)` (N, pushing the
/// plunger into the housing positive).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HostForce {
    /// Start of the step (s).
    pub t0: f64,
    /// Stroke at the step's start (m).
    pub s0: f64,
    /// Velocity at the step's start (m/s).
    pub v0: f64,
    /// Force at the step's start (N).
    pub f0: f64,
    /// Its rate in time (N/s).
    pub df_dt: f64,
    /// Its slope in the stroke (N/m): minus the host's stiffness seen at the plunger.
    pub df_ds: f64,
    /// Its slope in the velocity (N s/m): minus the host's damping seen at the plunger.
    pub df_dv: f64,
}

impl HostForce {
    /// No force: a plunger left to its spring and oil.
    pub fn none(t0: f64, s0: f64, v0: f64) -> Self {
        HostForce {
            t0,
            s0,
            v0,
            f0: 0.0,
            df_dt: 0.0,
            df_ds: 0.0,
            df_dv: 0.0,
        }
    }

    /// The force at `(t, s, v)` (N).
    pub fn at(&self, t: f64, s: f64, v: f64) -> f64 {
        self.f0
            + self.df_dt * (t - self.t0)
            + self.df_ds * (s - self.s0)
            + self.df_dv * (v - self.v0)
    }
}

/// The tensioner with the plunger's mass, driven by the host's force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceDriven {
    /// The hydraulics (its excitation is not used: the stroke is a state here).
    pub tensioner: Tensioner,
    /// Mass moving with the plunger (kg).
    pub mass: f64,
    /// The host's force over the current communication step.
    pub host: HostForce,
}

/// The tensioner's part of a force-driven state.
fn hydraulic(y: &State) -> tensioner::State {
    y.fixed_rows::<N_HYDRAULIC>(0).into_owned()
}

/// The plunger's motion of a force-driven state (its acceleration does not enter the
/// hydraulics' right-hand side).
fn motion(y: &State) -> Kinematics {
    Kinematics {
        s: y[S],
        v: y[V],
        a: 0.0,
    }
}

impl ForceDriven {
    /// Initial state: the tensioner's at rest ([`Tensioner::initial_state`]) at stroke `s0`
    /// moving at `v0`.
    pub fn initial_state(&self, s0: f64, v0: f64) -> State {
        let h = self.tensioner.initial_state();
        State::from_iterator(h.iter().copied().chain([s0, v0]))
    }

    /// Force on the guide (N, outward positive) at state `y`: Eq. (1)'s spring and oil.
    pub fn force(&self, y: &State) -> f64 {
        let c = &self.tensioner.coef;
        let p = P_REF * y[Z].exp();
        plunger::force(c.spring_f0, c.spring_k, y[S], c.area, p, c.p_amb)
    }

    /// The tensioner's outputs at state `y`.
    pub fn outputs(&self, y: &State) -> super::Outputs {
        self.tensioner.outputs_in_motion(&motion(y), &hydraulic(y))
    }

    /// Acceleration of the plunger at `(t, y)` whose chamber pressure is `p`.
    fn acceleration(&self, t: f64, y: &State, p: f64) -> f64 {
        let c = &self.tensioner.coef;
        let force = plunger::force(c.spring_f0, c.spring_k, y[S], c.area, p, c.p_amb);
        (self.host.at(t, y[S], y[V]) - force) / self.mass
    }

    /// The right-hand side at `(t, y)` from the hydraulics' `f4` at chamber pressure `p`: the
    /// plunger's rows added in one place for both [`OdeSystem::rhs`] and
    /// [`OdeSystem::rhs_and_jacobian`], which must agree bit for bit.
    #[inline(always)]
    fn with_motion(&self, t: f64, y: &State, f4: &tensioner::State, p: f64) -> State {
        let mut rhs = State::zeros();
        rhs.fixed_rows_mut::<N_HYDRAULIC>(0).copy_from(f4);
        rhs[S] = y[V];
        rhs[V] = self.acceleration(t, y, p);
        rhs
    }

    /// `f`, `df/dy`, `df/dt` and the chamber pressure.
    fn rhs_jacobian(&self, t: f64, y: &State) -> (State, SMatrix<f64, N, N>, State, f64) {
        let c = &self.tensioner.coef;
        // Held time 0: the input columns are df/ds and df/dv of the hydraulics at fixed y.
        let (f4, jac4, _motion_rate, inputs) =
            self.tensioner
                .rhs_jacobian_in_motion::<true>(&motion(y), Some(0.0), &hydraulic(y));
        let p = P_REF * y[Z].exp();
        let rhs = self.with_motion(t, y, &f4, p);
        let mut jac = SMatrix::<f64, N, N>::zeros();
        jac.fixed_view_mut::<N_HYDRAULIC, N_HYDRAULIC>(0, 0)
            .copy_from(&jac4);
        jac.fixed_view_mut::<N_HYDRAULIC, 1>(0, S)
            .copy_from(&inputs.fu.column(0));
        jac.fixed_view_mut::<N_HYDRAULIC, 1>(0, V)
            .copy_from(&inputs.fu.column(1));
        jac[(S, V)] = 1.0;
        // dF/dz = A p (z = ln(p / P_REF)), dF/ds = k.
        jac[(V, Z)] = -c.area * p / self.mass;
        jac[(V, S)] = (self.host.df_ds - c.spring_k) / self.mass;
        jac[(V, V)] = self.host.df_dv / self.mass;
        // The hydraulics depend on time only through the stroke, a state here.
        let mut ft = State::zeros();
        ft[V] = self.host.df_dt / self.mass;
        (rhs, jac, ft, p)
    }
}

impl OdeSystem<N> for ForceDriven {
    fn rhs(&self, t: f64, y: &State) -> State {
        self.rhs_and_integrand(t, y).0
    }

    /// The integrand of the mean force, [`Quadrature`], is the force on the guide.
    fn rhs_and_integrand(&self, t: f64, y: &State) -> (State, f64) {
        let (f4, p) = self.tensioner.rhs_in_motion(&motion(y), &hydraulic(y));
        (self.with_motion(t, y, &f4, p), self.force(y))
    }

    fn rhs_and_jacobian(&self, t: f64, y: &State) -> (State, SMatrix<f64, N, N>, State) {
        let (rhs, jac, ft, _) = self.rhs_jacobian(t, y);
        (rhs, jac, ft)
    }

    fn event_count(&self) -> usize {
        self.tensioner.event_count()
    }

    /// The check ball's events: they depend on the hydraulic states only.
    fn event(&self, i: usize, t: f64, y: &State) -> f64 {
        self.tensioner.event(i, t, &hydraulic(y))
    }

    fn apply_event(&mut self, i: usize, t: f64, y: &mut State) {
        let mut h = hydraulic(y);
        self.tensioner.apply_event(i, t, &mut h);
        y.fixed_rows_mut::<N_HYDRAULIC>(0).copy_from(&h);
    }
}

/// The mean force over a communication step: here the stroke is a state, so the integrand is
/// the force itself (`F0 + k s + (p - p_a) A`) rather than the pressure alone.
impl Quadrature<N> for ForceDriven {
    fn integrand(&self, y: &State) -> (f64, State) {
        let c = &self.tensioner.coef;
        let p = P_REF * y[Z].exp();
        let mut gradient = State::zeros();
        gradient[Z] = c.area * p;
        gradient[S] = c.spring_k;
        (self.force(y), gradient)
    }

    fn integrand_curvature(&self, y: &State, a: &State, b: &State) -> f64 {
        let c = &self.tensioner.coef;
        c.area * P_REF * y[Z].exp() * a[Z] * b[Z]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{BallMode, Coefficients, Excitation};
    use crate::variables::Params;

    fn system(host: HostForce, mass: f64) -> ForceDriven {
        let params = Params::default();
        ForceDriven {
            tensioner: Tensioner {
                coef: Coefficients::new(&params, 373.15),
                excitation: Excitation::Polynomial {
                    t0: 0.0,
                    s0: 0.0,
                    v0: 0.0,
                    a0: 0.0,
                },
                supply_p: 501_325.0,
                mode: BallMode::Seated,
            },
            mass,
            host,
        }
    }

    /// The analytic Jacobian against central differences of the right-hand side, seated and
    /// with the ball free (where the lift enters the flow), with a host stiffness and damping.
    #[test]
    fn jacobian_matches_differences() {
        let host = HostForce {
            t0: 0.0,
            s0: 1e-4,
            v0: 0.01,
            f0: 300.0,
            df_dt: 1e4,
            df_ds: -2e5,
            df_dv: -5.0,
        };
        for mode in [BallMode::Seated, BallMode::Free] {
            let mut sys = system(host, 0.05);
            sys.tensioner.mode = mode;
            let mut y = sys.initial_state(1.2e-4, -0.02);
            y[Z] = (2.0e6 / P_REF).ln();
            if mode == BallMode::Free {
                y[tensioner::X] = 0.1e-3;
                y[tensioner::W] = 0.05;
            }
            let t = 1e-5;
            let (jac, ft) = sys.jacobian(t, &y);
            for j in 0..N {
                let d = 1e-7 * y[j].abs().max(1e-6);
                let (mut yp, mut ym) = (y, y);
                yp[j] += d;
                ym[j] -= d;
                let fd = (sys.rhs(t, &yp) - sys.rhs(t, &ym)) / (2.0 * d);
                for i in 0..N {
                    let scale = jac[(i, j)].abs().max(fd[i].abs()).max(1e-3);
                    assert!(
                        (jac[(i, j)] - fd[i]).abs() <= 1e-5 * scale,
                        "{:?}: d f{} / d y{}: analytic {} difference {}",
                        mode,
                        i,
                        j,
                        jac[(i, j)],
                        fd[i]
                    );
                }
            }
            let dt = 1e-9;
            let fd_t = (sys.rhs(t + dt, &y) - sys.rhs(t - dt, &y)) / (2.0 * dt);
            for i in 0..N {
                assert!((ft[i] - fd_t[i]).abs() <= 1e-6 * fd_t[i].abs().max(1.0));
            }
        }
    }

    /// The hydraulic rows equal the displacement-driven tensioner's with the same motion, and
    /// the force balance is Eq. (1): a plunger pushed by exactly the tensioner's force does
    /// not accelerate.
    #[test]
    fn same_hydraulics_and_force_balance() {
        let mut sys = system(HostForce::none(0.0, 0.0, 0.0), 0.1);
        let y = sys.initial_state(2e-4, 0.03);
        sys.host.f0 = sys.force(&y);
        sys.host.s0 = y[S];
        let f = sys.rhs(0.0, &y);
        assert_eq!(f[V], 0.0);
        assert_eq!(f[S], 0.03);
        let mut prescribed = sys.tensioner;
        prescribed.excitation = Excitation::Polynomial {
            t0: 0.0,
            s0: 2e-4,
            v0: 0.03,
            a0: 0.0,
        };
        let f4 = prescribed.rhs(0.0, &hydraulic(&y));
        assert_eq!(f.fixed_rows::<N_HYDRAULIC>(0).into_owned(), f4);
        // The spring and the supply pressure push a free plunger out (s decreasing).
        sys.host.f0 = 0.0;
        assert!(sys.rhs(0.0, &y)[V] < 0.0);
    }
}
