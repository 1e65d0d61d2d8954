//! The tensioner as a hybrid ODE system: chamber pressure and check-ball motion, with the
//! ball's seat and stop as events.
//!
//! State `y = [ln(p / P_REF), x, w, r]`: chamber pressure on a log scale (so it stays positive
//! whatever the integrator tries; its error is then a relative pressure error), ball lift,
//! ball velocity and the chamber's free air (volume fraction at `oil.airReferencePressure`,
//! [`super::air`]). The discrete mode is the ball's [`BallMode`].
//!
//! The laws, with their derivatives, are the components': the check valve's flow, force
//! balance, events and impacts ([`super::check_valve`]), the leakage ([`super::leakage`]), the
//! relief valve ([`super::relief`]), the chamber ([`super::chamber`]), the mixture and its
//! free air ([`super::oil`], [`super::air`]). This module holds the state vector, assembles the
//! right-hand side from them and builds the Jacobian's structure.

use super::air::Release;
use super::check_valve::{BallMode, CheckValve, ValveFlow};
use super::excitation::{Excitation, Kinematics};
use super::oil::{self, Mixture};
use super::relief::Relief;
use super::{chamber, leakage, plunger};
use crate::solver::{InputDerivatives, InputSensitivity, OdeSystem, Quadrature};
use crate::variables::Params;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Pressure scale of the log-pressure state (Pa).
pub const P_REF: f64 = 1.0e5;

/// Lowest pressure (Pa) the chamber starts from: a dry supply of 0 Pa absolute would make
/// `ln p` infinite; below this the entrained air alone holds the pressure.
pub const P_START_FLOOR: f64 = 100.0;

/// Index of the log-pressure state.
pub const Z: usize = 0;
/// Index of the ball lift.
pub const X: usize = 1;
/// Index of the ball velocity.
pub const W: usize = 2;
/// Index of the free-air fraction.
pub const R: usize = 3;

/// Number of states.
pub const N: usize = 4;

/// State vector.
pub type State = SVector<f64, N>;

/// The operating point set from outside: supply pressure and oil temperature.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Operating {
    /// Absolute supply pressure at the check valve (Pa).
    pub supply_p: f64,
    /// Oil temperature (K).
    pub temperature: f64,
}

/// Everything the state equations need that does not change within a step: parameters turned
/// into areas, conductances and mixture data at the current oil temperature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Plunger hydraulic area (m2).
    pub area: f64,
    /// Oil volume at s = 0 (m3): the chamber of Table 1 plus the plunger's bore.
    pub v0: f64,
    /// Plunger spring stiffness (N/m).
    pub spring_k: f64,
    /// Plunger spring force at s = 0 (N).
    pub spring_f0: f64,
    /// Ambient pressure (Pa).
    pub p_amb: f64,
    /// Oil density at the operating temperature (kg/m3).
    pub rho: f64,
    /// Dynamic viscosity at the operating temperature (Pa s).
    pub mu: f64,
    /// Leakage conductance (m3/(s Pa)).
    pub g_leak: f64,
    /// The check valve: ball, spring, seat and orifice.
    pub valve: CheckValve,
    /// Relief valve ([`Relief::none`] if not fitted).
    pub relief: Relief,
    /// Oil-air mixture; its `r0` is the supply's free air (`oil.airContent`).
    pub mixture: Mixture,
    /// Release of dissolved air, if the oil has any to release.
    pub release: Option<Release>,
}

impl Coefficients {
    /// Coefficients from (validated) parameters at oil temperature `temperature` (K).
    pub fn new(p: &Params, temperature: f64) -> Self {
        let area = plunger::area(p.plunger_r);
        let rho = oil::density(p.oil_rho15, p.oil_thermal_expansion, temperature);
        let mu = oil::kinematic_viscosity(p.oil_nu40, p.oil_nu100, temperature) * rho;
        Coefficients {
            area,
            v0: chamber::oil_volume(p.chamber_v0, p.plunger_r_inner, p.plunger_bore_depth),
            spring_k: p.spring_k,
            spring_f0: p.spring_f0,
            p_amb: p.ambient_p,
            rho,
            mu,
            g_leak: leakage::conductance(
                2.0 * p.plunger_r,
                p.leakage_h,
                p.leakage_l,
                mu,
                p.leakage_eccentricity,
            ),
            valve: CheckValve::new(p, rho, mu),
            relief: if Params::flag(p.relief_enabled) {
                Relief::new(p.relief_p_crack, p.relief_conductance)
            } else {
                Relief::none()
            },
            mixture: Mixture {
                e0: oil::bulk_modulus_at(p.oil_e0, p.oil_e_thermal_coefficient, temperature),
                c: p.oil_e_pressure_coefficient,
                r0: p.oil_air_content.max(oil::CAVITATION_NUCLEI),
                p0: p.oil_air_reference_pressure,
                kappa: p.oil_polytropic_exponent,
            },
            release: Release::new(
                p.oil_air_solubility,
                temperature,
                p.oil_air_reference_pressure,
                p.oil_air_saturation_pressure,
                p.oil_air_release_time,
                p.oil_air_absorption_time,
            ),
        }
    }
}

/// Flows at one state, with the slopes the Jacobian needs.
#[derive(Clone, Copy, Debug)]
struct Flows {
    p: f64,
    check_valve: ValveFlow,
    leakage: f64,
    d_leakage_dp: f64,
    relief: f64,
    d_relief_dp: f64,
}

/// What a rig loop records at one time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Plunger stroke (m).
    pub stroke: f64,
    /// Plunger velocity (m/s).
    pub velocity: f64,
    /// Force on the guide, outward positive (N).
    pub force: f64,
    /// Chamber pressure, absolute (Pa).
    pub pressure: f64,
    /// Leakage flow out of the chamber (m3/s).
    pub leakage_flow: f64,
    /// Check-valve flow into the chamber (m3/s).
    pub check_valve_flow: f64,
    /// Ball lift (m).
    pub ball_lift: f64,
    /// Free-air fraction of the chamber at the air reference pressure.
    pub free_air: f64,
}

/// Everything a host reads back, at one time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Force on the guide, outward positive (N).
    pub force: f64,
    /// Chamber pressure, absolute (Pa).
    pub pressure: f64,
    /// Leakage flow out of the chamber (m3/s).
    pub leakage_flow: f64,
    /// Check-valve flow into the chamber (m3/s).
    pub check_valve_flow: f64,
    /// Ball lift (m).
    pub ball_lift: f64,
    /// Ball velocity (m/s).
    pub ball_velocity: f64,
    /// Relief-valve flow (m3/s).
    pub relief_flow: f64,
    /// Chamber volume (m3).
    pub volume: f64,
    /// Effective bulk modulus of the mixture (Pa).
    pub bulk_modulus: f64,
    /// Dynamic viscosity (Pa s).
    pub mu: f64,
    /// Density (kg/m3).
    pub rho: f64,
    /// Free-air fraction of the chamber at the air reference pressure.
    pub free_air: f64,
    /// Plunger stroke (m).
    pub stroke: f64,
    /// Plunger velocity (m/s).
    pub velocity: f64,
}

/// The tensioner system: coefficients, the prescribed motion, the supply pressure and the
/// ball's mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tensioner {
    /// Coefficients at the current temperature.
    pub coef: Coefficients,
    /// Plunger motion.
    pub excitation: Excitation,
    /// Supply pressure (Pa).
    pub supply_p: f64,
    /// Where the ball is.
    pub mode: BallMode,
}

/// The chamber's stiffness and air terms at one state, shared by the right-hand side and the
/// Jacobian (derivation in docs/physics.md, "Released air").
#[derive(Clone, Copy, Debug)]
struct AirTerms {
    /// `E_Res / p` of the chamber's mixture.
    over_p: f64,
    /// Mixture volume per unit reference volume, `(1 - r) v_oil + r v_air`.
    vm: f64,
    /// `p d vm / dp = -[(1 - r) p v_oil / E_oil + r v_air / kappa]`.
    p_dvm_dp: f64,
    /// `v_air - v_oil` of unit reference volumes: d vm / dr.
    dvm_dr: f64,
    /// Volume at `p` of a unit reference volume of air.
    va1: f64,
    /// Volume at `p` of a unit reference volume of oil.
    vo1: f64,
    /// Oil bulk modulus at `p`.
    e_oil: f64,
    /// Free-air fraction, not below zero.
    r: f64,
    /// Kinetic rate of the free air (release or absorption), with slopes.
    rate: super::air::Rate,
    /// Excess free air over the supply's, `r - r_s`.
    excess: f64,
}

impl Tensioner {
    /// Initial state: chamber at supply pressure (not below [`P_START_FLOOR`]), ball seated,
    /// free air that of the supplied oil.
    pub fn initial_state(&self) -> State {
        State::new(
            (self.supply_p.max(P_START_FLOOR) / P_REF).ln(),
            0.0,
            0.0,
            self.coef.mixture.r0,
        )
    }

    /// Chamber pressure (Pa) of state `y`.
    pub fn pressure(y: &State) -> f64 {
        P_REF * y[Z].exp()
    }

    // Inlined so that the right-hand side, which needs no slopes, drops their arithmetic.
    #[inline(always)]
    fn flows(&self, y: &State) -> Flows {
        let c = &self.coef;
        let p = Self::pressure(y);
        let (leakage, d_leakage_dp) = leakage::flow(c.g_leak, p, c.p_amb);
        let (relief, d_relief_dp) = c.relief.flow(p);
        Flows {
            p,
            check_valve: c.valve.flow(self.mode, y[X], self.supply_p, p),
            leakage,
            d_leakage_dp,
            relief,
            d_relief_dp,
        }
    }

    #[inline(always)]
    fn air_terms(&self, p: f64, y: &State) -> AirTerms {
        let c = &self.coef;
        let r = y[R].max(0.0);
        let m = &c.mixture;
        let (vo1, va1, e_oil) = m.unit_volumes(p, P_REF.ln() + y[Z]);
        let vm = (1.0 - r) * vo1 + r * va1;
        let compliance = (1.0 - r) * p * vo1 / e_oil + r * va1 / m.kappa;
        let excess = y[R] - m.r0;
        let rate = match &c.release {
            Some(rel) => rel.rate(p, excess),
            None => super::air::Rate {
                rate: 0.0,
                d_dp: 0.0,
                d_dr: 0.0,
            },
        };
        AirTerms {
            over_p: vm / compliance,
            vm,
            p_dvm_dp: -compliance,
            dvm_dr: va1 - vo1,
            va1,
            vo1,
            e_oil,
            r,
            rate,
            excess,
        }
    }

    /// The quantities a rig loop records at `(t, y)`: cheaper than [`Tensioner::outputs`].
    pub fn sample(&self, t: f64, y: &State) -> Sample {
        self.sample_with(&self.excitation.at(t), y, &self.flows(y))
    }

    /// [`Tensioner::sample`] with the plunger motion `k` at the sample's time supplied by the
    /// caller (the rig's sample grid repeats every cycle, so it evaluates the sine once).
    pub fn sample_in_motion(&self, k: &Kinematics, y: &State) -> Sample {
        self.sample_with(k, y, &self.flows(y))
    }

    fn sample_with(&self, k: &Kinematics, y: &State, f: &Flows) -> Sample {
        let c = &self.coef;
        Sample {
            stroke: k.s,
            velocity: k.v,
            force: plunger::force(c.spring_f0, c.spring_k, k.s, c.area, f.p, c.p_amb),
            pressure: f.p,
            leakage_flow: f.leakage,
            check_valve_flow: f.check_valve.q,
            ball_lift: c.valve.lift(self.mode, y[X]),
            free_air: y[R].max(0.0),
        }
    }

    /// Force on the guide (N, outward positive) at `(t, y)`: [`Tensioner::outputs`]'s
    /// `force` without the rest.
    pub fn force(&self, t: f64, y: &State) -> f64 {
        let c = &self.coef;
        let s = self.excitation.at(t).s;
        plunger::force(
            c.spring_f0,
            c.spring_k,
            s,
            c.area,
            Self::pressure(y),
            c.p_amb,
        )
    }

    /// Outputs at `(t, y)`.
    pub fn outputs(&self, t: f64, y: &State) -> Outputs {
        self.outputs_in_motion(&self.excitation.at(t), y)
    }

    /// Outputs at state `y` with the plunger moving as `k`.
    pub fn outputs_in_motion(&self, k: &Kinematics, y: &State) -> Outputs {
        let c = &self.coef;
        let f = self.flows(y);
        let s = self.sample_with(k, y, &f);
        Outputs {
            force: s.force,
            pressure: s.pressure,
            leakage_flow: s.leakage_flow,
            check_valve_flow: s.check_valve_flow,
            ball_lift: s.ball_lift,
            ball_velocity: if self.mode == BallMode::Free {
                y[W]
            } else {
                0.0
            },
            relief_flow: f.relief,
            volume: chamber::volume(c.v0, c.area, s.stroke),
            bulk_modulus: self.air_terms(f.p, y).over_p * s.pressure,
            mu: c.mu,
            rho: c.rho,
            free_air: s.free_air,
            stroke: s.stroke,
            velocity: s.velocity,
        }
    }
}

impl Tensioner {
    /// The right-hand side and the chamber pressure it computed.
    #[inline(always)]
    fn rhs_and_pressure(&self, t: f64, y: &State) -> (State, f64) {
        self.rhs_in_motion(&self.excitation.at(t), y)
    }

    /// The right-hand side and the chamber pressure with the plunger moving as `k` (only the
    /// stroke and the velocity enter): for [`super::plunger_motion`], whose stroke is a state.
    #[inline(always)]
    pub(crate) fn rhs_in_motion(&self, k: &Kinematics, y: &State) -> (State, f64) {
        let e = self.evaluate(k, y);
        (e.rhs, e.flows.p)
    }

    /// The right-hand side at state `y` with the plunger moving as `k`, with what it computed
    /// on the way: the one place the right-hand side is written, so that the stages' values
    /// ([`Tensioner::rhs_in_motion`]) and the step start's (with the Jacobian,
    /// [`Tensioner::rhs_jacobian_in_motion`]) are the same numbers. Inlined into both: the
    /// right-hand side alone drops what only the Jacobian reads.
    #[inline(always)]
    fn evaluate(&self, k: &Kinematics, y: &State) -> Evaluation {
        let c = &self.coef;
        let f = self.flows(y);
        let volume = chamber::volume(c.v0, c.area, k.s);
        let q = chamber::compression_flow(f.check_valve.q, f.leakage + f.relief, c.area, k.v);
        let a = self.air_terms(f.p, y);
        let inv_volume = 1.0 / volume;
        // Released air adds its volume at p: M dr_kin v_air/(1 - r) per unit time, M = V/vm
        // (skipped, with its division, while no air is released or absorbed).
        let released = if a.rate.rate != 0.0 {
            a.rate.rate * a.va1 / (a.vm * (1.0 - y[R]))
        } else {
            0.0
        };
        let s_flow = q * inv_volume + released;
        let dz = a.over_p * s_flow;
        let inflow = f.check_valve.q.max(0.0);
        let dr = a.rate.rate - a.excess * inflow * a.vm * inv_volume;
        let rhs = if self.mode == BallMode::Free {
            let acc = c.valve.ball_force(self.supply_p, f.p, y[X], y[W]) / c.valve.ball_mass;
            State::new(dz, y[W], acc, dr)
        } else {
            State::new(dz, 0.0, 0.0, dr)
        };
        Evaluation {
            flows: f,
            air: a,
            inv_volume,
            q,
            s_flow,
            inflow,
            rhs,
        }
    }
}

/// The right-hand side at one state and the intermediate values the Jacobian reuses.
#[derive(Clone, Copy, Debug)]
struct Evaluation {
    flows: Flows,
    air: AirTerms,
    /// `1 / V` of the chamber.
    inv_volume: f64,
    /// Net compression flow, [`chamber::compression_flow`].
    q: f64,
    /// `q / V` plus the released air's volume rate per unit volume: `dz/dt = (E/p) s_flow`.
    s_flow: f64,
    /// Flow into the chamber through the check valve, not below zero.
    inflow: f64,
    /// The right-hand side.
    rhs: State,
}

impl OdeSystem<N> for Tensioner {
    fn rhs(&self, t: f64, y: &State) -> State {
        self.rhs_and_pressure(t, y).0
    }

    /// The pressure comes with the right-hand side: the quadrature of the mean force needs it at
    /// every stage, and its exponential is the right-hand side's own.
    fn rhs_and_integrand(&self, t: f64, y: &State) -> (State, f64) {
        self.rhs_and_pressure(t, y)
    }

    fn rhs_and_jacobian(&self, t: f64, y: &State) -> (State, SMatrix<f64, N, N>, State) {
        let (rhs, jac, ft, _) = self.rhs_jacobian_inputs::<false>(t, y);
        (rhs, jac, ft)
    }

    /// The check ball's seat and stop ([`CheckValve::event`]).
    fn event_count(&self) -> usize {
        CheckValve::event_count(self.mode)
    }

    fn event(&self, i: usize, _t: f64, y: &State) -> f64 {
        self.coef
            .valve
            .event(self.mode, i, self.supply_p, Self::pressure(y), y[X])
    }

    fn apply_event(&mut self, i: usize, t: f64, y: &mut State) {
        self.apply_event_with_jacobian(i, t, y);
    }
}

/// The quadrature of an FMU's communication step: the chamber pressure, `q = int p dt`, for
/// the mean force over the step ([`Tensioner::mean_force`]). `p = P_REF exp(z)` depends on the
/// log-pressure state alone (not on `t` or the inputs), and no event changes it.
impl Quadrature<N> for Tensioner {
    #[inline(always)]
    fn integrand(&self, y: &State) -> (f64, State) {
        let p = Self::pressure(y);
        (p, State::new(p, 0.0, 0.0, 0.0))
    }

    fn integrand_curvature(&self, y: &State, a: &State, b: &State) -> f64 {
        Self::pressure(y) * a[Z] * b[Z]
    }
}

impl Tensioner {
    /// The mean force on the guide over `[t0, t0 + tau]` (N), from `pressure_integral`, the
    /// integral of the chamber pressure over it (Pa s): the force is affine in stroke and
    /// pressure (`plunger::force`), so its mean is the force at the mean stroke (exact over the
    /// excitation's path) and the mean pressure. `tau` must be positive.
    pub fn mean_force(&self, t0: f64, tau: f64, pressure_integral: f64) -> f64 {
        let c = &self.coef;
        let s_mean = self.excitation.mean_stroke(t0, tau);
        plunger::force(
            c.spring_f0,
            c.spring_k,
            s_mean,
            c.area,
            pressure_integral / tau,
            c.p_amb,
        )
    }
}

/// Columns of `df/du`, `u` = (stroke, velocity) held at the start of a communication step.
pub type InputColumns = SMatrix<f64, N, 2>;

/// The sensitivity to the held inputs `u = (s_k, v_k)` of an FMU's communication step: the
/// excitation `Excitation::Polynomial` moves as `s = s_k + v_k tau (+ a tau^2/2)`, so `s_k`
/// enters through the chamber volume and `v_k` through the volume and the swept flow `A v`.
/// A sinusoidal excitation has no held inputs: its columns are zero.
impl InputSensitivity<N, 2> for Tensioner {
    fn input_derivatives(&self, t: f64, y: &State) -> InputDerivatives<N, 2> {
        self.rhs_jacobian_inputs::<true>(t, y).3
    }

    fn event_gradient(&self, i: usize, _t: f64, y: &State) -> State {
        let (d_dp, d_dx) = self.coef.valve.event_slopes(self.mode, i);
        // z = ln(p / P_REF): d/dz = p d/dp.
        State::new(d_dp * Self::pressure(y), d_dx, 0.0, 0.0)
    }

    /// Every event sets the lift to a constant (seat or stop), so `dx+/dy- = 0`; the velocity
    /// becomes `-e w` on a rebound (`dw+/dw- = -e`) and a constant otherwise; pressure and
    /// free air pass unchanged.
    fn apply_event_with_jacobian(
        &mut self,
        i: usize,
        _t: f64,
        y: &mut State,
    ) -> SMatrix<f64, N, N> {
        let p = Self::pressure(y);
        let mut d = SMatrix::<f64, N, N>::identity();
        d[(X, X)] = 0.0;
        let (mut x, mut w) = (y[X], y[W]);
        d[(W, W)] =
            self.coef
                .valve
                .apply_event(&mut self.mode, i, self.supply_p, p, &mut x, &mut w);
        y[X] = x;
        y[W] = w;
        d
    }
}

impl Tensioner {
    /// `f`, `df/dy`, `df/dt` and, with `INPUTS`, `df/du` and its explicit time derivative
    /// `d(df/du)/dt` at fixed `y` ([`InputSensitivity`]); without, the compiler drops them.
    #[inline(always)]
    fn rhs_jacobian_inputs<const INPUTS: bool>(
        &self,
        t: f64,
        y: &State,
    ) -> (State, SMatrix<f64, N, N>, State, InputDerivatives<N, 2>) {
        let held = match self.excitation {
            Excitation::Polynomial { t0, .. } => Some(t - t0),
            Excitation::Sine { .. } => None,
        };
        self.rhs_jacobian_in_motion::<INPUTS>(&self.excitation.at(t), held, y)
    }

    /// [`Tensioner::rhs_jacobian_inputs`] with the plunger moving as `k`; `held` is the time
    /// `tau` since the start of a held polynomial motion (`None`: no held inputs, their columns
    /// zero). With `held = Some(0.0)` the input columns are `df/ds` and `df/dv` at fixed `y`,
    /// the blocks [`super::plunger_motion`] needs where stroke and velocity are states.
    #[inline(always)]
    pub(crate) fn rhs_jacobian_in_motion<const INPUTS: bool>(
        &self,
        k: &Kinematics,
        held: Option<f64>,
        y: &State,
    ) -> (State, SMatrix<f64, N, N>, State, InputDerivatives<N, 2>) {
        let c = &self.coef;
        let Evaluation {
            flows: f,
            air: a,
            inv_volume,
            q,
            s_flow,
            inflow,
            rhs,
        } = self.evaluate(k, y);
        let r = y[R];
        let st = c
            .mixture
            .stiffness_of(f.p, (1.0 - a.r) * a.vo1, a.r * a.va1, a.e_oil);
        let g = a.va1 / (a.vm * (1.0 - r));
        let dq_dz = f.p * (f.check_valve.d_dp - f.d_leakage_dp - f.d_relief_dp);
        let open = if f.check_valve.q > 0.0 { 1.0 } else { 0.0 };
        let mut jac = SMatrix::<f64, N, N>::zeros();
        // d ln g / d ln p = -1/kappa - p dvm/dp / vm; d ln g / dr = -dvm/dr / vm + 1/(1 - r).
        let dlng_dlnp = -1.0 / c.mixture.kappa - a.p_dvm_dp / a.vm;
        let dlng_dr = -a.dvm_dr / a.vm + 1.0 / (1.0 - r);
        let rate_g = a.rate.rate * g;
        jac[(Z, Z)] = a.over_p
            * (st.dln_over_p * s_flow
                + dq_dz * inv_volume
                + g * f.p * a.rate.d_dp
                + rate_g * dlng_dlnp);
        jac[(Z, X)] = a.over_p * inv_volume * f.check_valve.d_dx;
        // d ln(E/p) / dr of the mixture: d ln vm/dr - d ln(compliance)/dr.
        let dln_over_p_dr = {
            let compliance = -a.p_dvm_dp;
            a.dvm_dr / a.vm - (a.va1 / c.mixture.kappa - f.p * a.vo1 / a.e_oil) / compliance
        };
        jac[(Z, R)] = a.over_p * (dln_over_p_dr * s_flow + g * a.rate.d_dr + rate_g * dlng_dr);
        // The motion enters through V(s(t)) and the swept flow A v(t).
        let dfdt_z = a.over_p * (q * c.area * k.v * inv_volume + c.area * k.a) * inv_volume;
        // Free air: dr = rate - e Q_in vm / V.
        jac[(R, Z)] = f.p * a.rate.d_dp
            - a.excess
                * inv_volume
                * (f.p * f.check_valve.d_dp * open * a.vm + inflow * a.p_dvm_dp);
        jac[(R, X)] = -a.excess * open * f.check_valve.d_dx * a.vm * inv_volume;
        jac[(R, R)] =
            a.rate.d_dr - inflow * a.vm * inv_volume - a.excess * inflow * a.dvm_dr * inv_volume;
        let dfdt_r = -a.excess * inflow * a.vm * c.area * k.v * inv_volume * inv_volume;
        if self.mode == BallMode::Free {
            jac[(X, W)] = 1.0;
            let ball = c.valve.ball_force_slopes(f.p, y[X], y[W]);
            let m = c.valve.ball_mass;
            jac[(W, Z)] = ball.d_dp * f.p / m;
            jac[(W, X)] = ball.d_dx / m;
            jac[(W, W)] = ball.d_dw / m;
        }
        let mut inputs = InputDerivatives {
            jac,
            fu: InputColumns::zeros(),
            fu_t: InputColumns::zeros(),
            fu_y: [SMatrix::<f64, N, N>::zeros(); 2],
        };
        if INPUTS {
            if let Some(tau) = held {
                // At fixed y: df/ds (through 1/V), df/dv (through A v) and their rates.
                let sv = c.area * inv_volume * inv_volume;
                let air_out = -a.excess * inflow * a.vm;
                let fs = State::new(a.over_p * q * sv, 0.0, 0.0, air_out * sv);
                let fv = State::new(a.over_p * c.area * inv_volume, 0.0, 0.0, 0.0);
                let dsv_dt = 2.0 * sv * c.area * k.v * inv_volume;
                let fs_t = State::new(
                    a.over_p * (c.area * k.a * sv + q * dsv_dt),
                    0.0,
                    0.0,
                    air_out * dsv_dt,
                );
                let fv_t = State::new(a.over_p * c.area * sv * k.v, 0.0, 0.0, 0.0);
                inputs.fu.set_column(0, &fs);
                inputs.fu.set_column(1, &(fs * tau + fv));
                inputs.fu_t.set_column(0, &fs_t);
                inputs.fu_t.set_column(1, &(fs + fs_t * tau + fv_t));
                // Their slopes in y: d(E/p q)/dy A/V^2 for dz/ds, d(E/p)/dy A/V for dz/dv, and
                // the air row's dr/ds = (dr/dt - rate) A/V.
                let h_z = a.over_p * st.dln_over_p;
                let h_r = a.over_p * dln_over_p_dr;
                let mut fs_y = SMatrix::<f64, N, N>::zeros();
                fs_y[(Z, Z)] = (h_z * q + a.over_p * dq_dz) * sv;
                fs_y[(Z, X)] = a.over_p * f.check_valve.d_dx * sv;
                fs_y[(Z, R)] = h_r * q * sv;
                let av = c.area * inv_volume;
                fs_y[(R, Z)] = (jac[(R, Z)] - f.p * a.rate.d_dp) * av;
                fs_y[(R, X)] = jac[(R, X)] * av;
                fs_y[(R, R)] = (jac[(R, R)] - a.rate.d_dr) * av;
                let mut fv_y = SMatrix::<f64, N, N>::zeros();
                fv_y[(Z, Z)] = h_z * av;
                fv_y[(Z, R)] = h_r * av;
                inputs.fu_y = [fs_y, fs_y * tau + fv_y];
            }
        }
        (rhs, jac, State::new(dfdt_z, 0.0, 0.0, dfdt_r), inputs)
    }
}
