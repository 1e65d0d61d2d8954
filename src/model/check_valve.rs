//! The ball check valve between the supply and the chamber: ball dynamics (Eq. (2)) with its
//! seat and stop as contacts (impacts with restitution), flow area of the lifted ball over a
//! sharp-edged seat (Eq. (5)), orifice flow (Eqs. (3)-(4)) and the squeeze film that damps the
//! ball near its seat (not in the paper: docs/physics.md). [`CheckValve`] holds the laws and
//! their derivatives; [`super::tensioner`] puts them into the state equations.

use crate::variables::Params;
use std::f64::consts::PI;

/// Ball speeds below this after an impact (m/s) end the bounce: the ball sticks.
pub const STICK_SPEED: f64 = 1e-4;

/// Where the ball is: on its seat, between seat and stop, or on the stop of its cage.
/// The seat and the stop are contacts handled as events, not as stiff springs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BallMode {
    /// Held on the seat by the spring and the pressure difference: no flow.
    Seated,
    /// Moving between seat and stop.
    Free,
    /// Held against the stop at maximum lift.
    AtStop,
}

/// Geometry of a ball of radius `r` on a sharp-edged seat of diameter `d_seat`. Eq. (5) is the
/// frustum area between the ball and a cone of half-angle `alpha` touching it on the seat
/// circle, so `cos(alpha) = d_seat / (2 r)`: lifting the ball by `x` opens the gap normal to the
/// cone by `x sin(alpha)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seat {
    r: f64,
    sin_a: f64,
    cos_a: f64,
}

impl Seat {
    /// Seat of diameter `d_seat` under a ball of radius `r` (requires `d_seat < 2 r`).
    pub fn new(r: f64, d_seat: f64) -> Self {
        let cos_a = d_seat / (2.0 * r);
        Seat {
            r,
            sin_a: (1.0 - cos_a * cos_a).sqrt(),
            cos_a,
        }
    }

    /// Flow area (m2) at lift `x`, Eq. (5): `pi x sin(a) cos(a) (2 r + x sin(a))`.
    #[inline]
    pub fn flow_area(&self, x: f64) -> f64 {
        let x = x.max(0.0);
        PI * x * self.sin_a * self.cos_a * (2.0 * self.r + x * self.sin_a)
    }

    /// d(flow area)/dx.
    #[inline]
    pub fn flow_area_slope(&self, x: f64) -> f64 {
        if x < 0.0 {
            return 0.0;
        }
        PI * self.sin_a * self.cos_a * (2.0 * self.r + 2.0 * x * self.sin_a)
    }
}

/// The oil film between the ball and its seat, squeezed out as the ball closes and drawn in as
/// it opens: a viscous force on the ball that grows without bound as the gap closes.
///
/// Along the seat circle (radius `a = d_seat / 2`, length `2 pi a`) the ball's meridian section
/// is a circle of radius `r` against the cone's straight generator: locally a rigid cylinder
/// near a plane. Reynolds' equation gives the film pressure `p(s) = -6 mu R h' / h(s)^2` with
/// `h(s) = h + s^2 / (2 r)`, and the load per unit length `3 sqrt(2) pi mu (r / h)^(3/2) h'`
/// (Hamrock, Schmid & Jacobson, *Fundamentals of Fluid Film Lubrication*, 2nd ed., squeeze
/// film of a cylinder near a plane). The gap normal to the cone is `h = x sin(a) + h_r`
/// (`h_r`: the film left at contact, `checkValve.roughness`) and the normal force acts on the
/// axis with `sin(a)`, so the axial damping is
///
/// `c(x) = 6 sqrt(2) pi^2 a mu r^(3/2) sin^2(a) / h^(3/2)`.
///
/// A closing ball compresses the film: the full force `-c w`. An opening ball puts the film in
/// tension, and oil does not carry tension: the film cavitates where its pressure would fall
/// below zero absolute (the half-Sommerfeld condition of lubrication theory). The suction is
/// then bounded by the surrounding pressure `p` acting over the film's width,
/// `F_cav = p 2 pi a (pi/2) sqrt(2 r h) sin(a)` (`(pi/2) sqrt(2 r h)` is the width of Reynolds'
/// pressure profile: its load over its peak), and the force is `-F_cav tanh(c w / F_cav)`: the
/// full damping for the small motions of a ball settling at rest, the bound for a fast opening.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SqueezeFilm {
    /// `6 sqrt(2) pi^2 a mu r^(3/2) sin^2(a)` (N s m^(1/2)).
    gain: f64,
    /// `2 pi a (pi/2) sqrt(2 r) sin(a)` (m^(3/2)): `F_cav = p width_gain sqrt(h)`.
    width_gain: f64,
    sin_a: f64,
    h_r: f64,
}

/// A force on the ball (opening positive) and its slopes: the squeeze film's
/// ([`SqueezeFilm::force`]), or the net force's slopes ([`CheckValve::ball_force_slopes`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FilmForce {
    /// Force (N).
    pub force: f64,
    /// d force / d lift (N/m).
    pub d_dx: f64,
    /// d force / d ball velocity (N s/m).
    pub d_dw: f64,
    /// d force / d chamber pressure (N/Pa).
    pub d_dp: f64,
}

impl SqueezeFilm {
    /// The film of a ball of radius `r` on a seat of diameter `d_seat`, oil of dynamic viscosity
    /// `mu`, with the film `h_r` left at contact.
    pub fn new(r: f64, d_seat: f64, mu: f64, h_r: f64) -> Self {
        let seat = Seat::new(r, d_seat);
        let a = 0.5 * d_seat;
        SqueezeFilm {
            gain: 6.0 * 2f64.sqrt() * PI * PI * a * mu * r.powf(1.5) * seat.sin_a * seat.sin_a,
            width_gain: 2.0 * PI * a * 0.5 * PI * (2.0 * r).sqrt() * seat.sin_a,
            sin_a: seat.sin_a,
            h_r,
        }
    }

    /// No film: Eq. (2)'s damping alone.
    pub fn none() -> Self {
        SqueezeFilm {
            gain: 0.0,
            width_gain: 0.0,
            sin_a: 0.0,
            h_r: 1.0,
        }
    }

    /// The force at lift `x`, ball velocity `w` and chamber pressure `p` (negative lifts, which
    /// an integrator may try before the seat event is located, count as contact).
    #[inline]
    pub fn force(&self, x: f64, w: f64, p: f64) -> FilmForce {
        if self.gain == 0.0 {
            return FilmForce::default();
        }
        let dh_dx = if x > 0.0 { self.sin_a } else { 0.0 };
        let h = x.max(0.0) * self.sin_a + self.h_r;
        let sqrt_h = h.sqrt();
        let c = self.gain / (h * sqrt_h);
        let dc_dx = -1.5 * c / h * dh_dx;
        if w <= 0.0 {
            return FilmForce {
                force: -c * w,
                d_dx: -dc_dx * w,
                d_dw: -c,
                d_dp: 0.0,
            };
        }
        // Opening: -F_cav tanh(c w / F_cav), F_cav = p g sqrt(h).
        let f_cav = p.max(0.0) * self.width_gain * sqrt_h;
        if f_cav <= 0.0 {
            return FilmForce::default();
        }
        let u = c * w / f_cav;
        let th = u.tanh();
        let sech2 = 1.0 - th * th;
        // dF/dc = -w sech2; dF/dF_cav = -(th - u sech2).
        let df_dcav = -(th - u * sech2);
        let dcav_dx = 0.5 * f_cav / h * dh_dx;
        FilmForce {
            force: -f_cav * th,
            d_dx: -w * sech2 * dc_dx + df_dcav * dcav_dx,
            d_dw: -c * sech2,
            d_dp: if p > 0.0 { df_dcav * f_cav / p } else { 0.0 },
        }
    }
}

/// The valve's ball, spring, seat and orifice at one oil temperature: the ball's force balance
/// (Eq. (2) with the squeeze film), its events and impacts, and the flow through the open
/// valve (Eqs. (3)-(5)), each with the slopes the Jacobian needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckValve {
    /// Seat geometry.
    pub seat: Seat,
    /// Area the pressure difference acts on at the ball (m2): the seat circle.
    pub ball_area: f64,
    /// Ball mass (kg).
    pub ball_mass: f64,
    /// Check spring stiffness (N/m).
    pub ball_k: f64,
    /// Check spring preload (N).
    pub ball_f0: f64,
    /// Ball damping (N s/m).
    pub ball_c: f64,
    /// Squeeze film between ball and seat, if modelled.
    pub squeeze: SqueezeFilm,
    /// Maximum lift (m).
    pub x_max: f64,
    /// `Cd sqrt(2/rho)` of the orifice law.
    pub orifice_gain: f64,
    /// Laminar transition pressure difference (Pa).
    pub dp_transition: f64,
    /// Coefficient of restitution at seat and stop.
    pub restitution: f64,
    /// Reverse flow through the open valve allowed.
    pub reverse_flow: bool,
}

/// Flow through the check valve into the chamber (m3/s) and its slopes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ValveFlow {
    /// Flow into the chamber (negative: reverse flow through the open valve).
    pub q: f64,
    /// d q / d chamber pressure (m3/(s Pa)).
    pub d_dp: f64,
    /// d q / d lift (m2/s).
    pub d_dx: f64,
}

impl CheckValve {
    /// The valve of (validated) parameters `p` with oil of density `rho` and dynamic viscosity
    /// `mu`.
    pub fn new(p: &Params, rho: f64, mu: f64) -> Self {
        let seat_r = 0.5 * p.cv_d_seat;
        CheckValve {
            seat: Seat::new(p.cv_r_ball, p.cv_d_seat),
            ball_area: PI * seat_r * seat_r,
            ball_mass: p.cv_m_ball,
            ball_k: p.cv_k,
            ball_f0: p.cv_f0,
            ball_c: p.cv_c,
            squeeze: if Params::flag(p.cv_squeeze_film) {
                SqueezeFilm::new(p.cv_r_ball, p.cv_d_seat, mu, p.cv_roughness)
            } else {
                SqueezeFilm::none()
            },
            x_max: p.cv_x_max,
            orifice_gain: p.cv_cd * (2.0 / rho).sqrt(),
            dp_transition: p.cv_dp_transition,
            restitution: p.cv_restitution,
            reverse_flow: Params::flag(p.cv_reverse_flow),
        }
    }

    /// The lift in `mode` whose lift state is `x`: zero on the seat, `x_max` at the stop.
    #[inline]
    pub fn lift(&self, mode: BallMode, x: f64) -> f64 {
        match mode {
            BallMode::Seated => 0.0,
            BallMode::Free => x,
            BallMode::AtStop => self.x_max,
        }
    }

    /// Flow into the chamber from the supply at `supply_p` with the chamber at `p` and the ball
    /// in `mode` at lift state `x`, Eqs. (3)-(5): the orifice law through the frustum area;
    /// none while seated, none at a negative lift (before the seat event is located), and none
    /// backwards unless reverse flow is allowed (Eq. (4)).
    #[inline(always)]
    pub fn flow(&self, mode: BallMode, x: f64, supply_p: f64, p: f64) -> ValveFlow {
        let x = if mode == BallMode::Seated { 0.0 } else { x };
        let dp = supply_p - p;
        if x > 0.0 && (dp > 0.0 || self.reverse_flow) {
            let (phi, dphi) = orifice_law(dp, self.dp_transition);
            let area = self.seat.flow_area(x);
            ValveFlow {
                q: self.orifice_gain * area * phi,
                d_dp: -self.orifice_gain * area * dphi,
                d_dx: self.orifice_gain * self.seat.flow_area_slope(x) * phi,
            }
        } else {
            ValveFlow::default()
        }
    }

    /// Net force on the ball (N, opening positive) with the supply at `supply_p`, the chamber
    /// at `p`, lift `x` and velocity `w`: Eq. (2) with the pressure difference acting on the
    /// seat circle, and the squeeze film.
    #[inline(always)]
    pub fn ball_force(&self, supply_p: f64, p: f64, x: f64, w: f64) -> f64 {
        self.ball_area * (supply_p - p) - self.ball_f0 - self.ball_k * x - self.ball_c * w
            + self.squeeze.force(x, w, p).force
    }

    /// The slopes of [`CheckValve::ball_force`] in the chamber pressure, the lift and the
    /// velocity (its `force` is the film's alone).
    #[inline(always)]
    pub fn ball_force_slopes(&self, p: f64, x: f64, w: f64) -> FilmForce {
        let film = self.squeeze.force(x, w, p);
        FilmForce {
            force: film.force,
            d_dx: -self.ball_k + film.d_dx,
            d_dw: -self.ball_c + film.d_dw,
            d_dp: -self.ball_area + film.d_dp,
        }
    }

    /// Number of event functions in `mode`: seat and stop in flight, one to leave a contact.
    pub fn event_count(mode: BallMode) -> usize {
        match mode {
            BallMode::Free => 2,
            BallMode::Seated | BallMode::AtStop => 1,
        }
    }

    /// Event function `i` in `mode`, positive while the mode holds, at chamber pressure `p`
    /// and lift `x`: in flight the lift (`i = 0`, the seat) and the room to the stop; seated,
    /// minus the opening force at rest (the ball lifts off when it turns positive); at the
    /// stop, the force at rest (the ball leaves when it turns towards the seat).
    pub fn event(&self, mode: BallMode, i: usize, supply_p: f64, p: f64, x: f64) -> f64 {
        match (mode, i) {
            (BallMode::Free, 0) => x,
            (BallMode::Free, _) => self.x_max - x,
            (BallMode::Seated, _) => -self.ball_force(supply_p, p, 0.0, 0.0),
            (BallMode::AtStop, _) => self.ball_force(supply_p, p, self.x_max, 0.0),
        }
    }

    /// `(d/dp, d/dx)` of [`CheckValve::event`] (constants: the event functions are affine in
    /// `p` and `x`, and the film exerts no force on a ball at rest).
    pub fn event_slopes(&self, mode: BallMode, i: usize) -> (f64, f64) {
        match (mode, i) {
            (BallMode::Free, 0) => (0.0, 1.0),
            (BallMode::Free, _) => (0.0, -1.0),
            (BallMode::Seated, _) => (self.ball_area, 0.0),
            (BallMode::AtStop, _) => (-self.ball_area, 0.0),
        }
    }

    /// Applies event `i` of `*mode` to the lift `x` and velocity `w` at chamber pressure `p`.
    /// On the seat (`i = 0`) or the stop the ball rebounds with the coefficient of
    /// restitution, or, slower than [`STICK_SPEED`], comes to rest there and stays if the
    /// force holds it (else it stays in flight, at rest, to leave again); a seated ball lifts
    /// off and one at the stop leaves it, at rest. Returns `dw+/dw-`: `-e` on a rebound, zero
    /// otherwise (the lift is set to a constant by every event).
    pub fn apply_event(
        &self,
        mode: &mut BallMode,
        i: usize,
        supply_p: f64,
        p: f64,
        x: &mut f64,
        w: &mut f64,
    ) -> f64 {
        match (*mode, i) {
            (BallMode::Free, _) => {
                let (contact, rests, sign) = if i == 0 {
                    (0.0, BallMode::Seated, 1.0)
                } else {
                    (self.x_max, BallMode::AtStop, -1.0)
                };
                let rebound = -self.restitution * *w;
                *x = contact;
                // Away from the contact: up off the seat, down off the stop.
                if sign * rebound > STICK_SPEED {
                    *w = rebound;
                    return -self.restitution;
                }
                *w = 0.0;
                // Held there: pressed onto the seat, or pushed against the stop.
                if sign * self.ball_force(supply_p, p, contact, 0.0) <= 0.0 {
                    *mode = rests;
                }
            }
            (BallMode::Seated, _) => {
                *mode = BallMode::Free;
                *x = 0.0;
                *w = 0.0;
            }
            (BallMode::AtStop, _) => {
                *mode = BallMode::Free;
                *x = self.x_max;
                *w = 0.0;
            }
        }
        0.0
    }
}

/// Turbulent orifice law with a laminar core: `phi(dp) = dp / (dp^2 + dp_t^2)^(1/4)` equals
/// `sign(dp) sqrt(|dp|)` for `|dp| >> dp_t` and `dp / sqrt(dp_t)` for `|dp| << dp_t`, so the flow
/// `Cd A sqrt(2/rho) phi(dp)` of Eq. (3) has a finite slope at zero. Returns `(phi, dphi/ddp)`.
#[inline]
pub fn orifice_law(dp: f64, dp_t: f64) -> (f64, f64) {
    let s = dp * dp + dp_t * dp_t;
    let q = s.sqrt().sqrt();
    let phi = dp / q;
    let dphi = (0.5 * dp * dp + dp_t * dp_t) / (s * q);
    (phi, dphi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_seat_angle_and_area() {
        // cos(a) = 1.25/2 = 0.625, sin(a) = 0.780 62; at 0.1 mm lift:
        // A = pi * 1e-4 * 0.78062 * 0.625 * (4e-3 + 0.78062e-4) = 6.2506e-7 m2.
        let s = Seat::new(2e-3, 2.5e-3);
        let a = s.flow_area(1e-4);
        assert!((a / 6.2506e-7 - 1.0).abs() < 1e-4, "{}", a);
        assert_eq!(s.flow_area(-1e-6), 0.0);
    }

    #[test]
    fn area_slope_matches_finite_difference() {
        let s = Seat::new(2e-3, 2.5e-3);
        let x = 2e-4;
        let fd = (s.flow_area(x + 1e-9) - s.flow_area(x - 1e-9)) / 2e-9;
        assert!((fd / s.flow_area_slope(x) - 1.0).abs() < 1e-7);
    }

    fn table1_valve() -> CheckValve {
        let p = Params {
            cv_restitution: 0.5,
            ..Params::default()
        };
        CheckValve::new(&p, 850.0, 0.008)
    }

    #[test]
    fn impacts_rebound_or_stick() {
        let v = table1_valve();
        let supply_p = 5e5;
        // Onto the seat at 0.1 m/s: back up at 0.05 m/s, still in flight.
        let (mut mode, mut x, mut w) = (BallMode::Free, -1e-9, -0.1);
        let dw = v.apply_event(&mut mode, 0, supply_p, 1e6, &mut x, &mut w);
        assert_eq!((mode, x, w, dw), (BallMode::Free, 0.0, 0.05, -0.5));
        // Too slow to bounce, and pressed on: seated.
        let (mut mode, mut x, mut w) = (BallMode::Free, -1e-9, -1e-4);
        let dw = v.apply_event(&mut mode, 0, supply_p, 1e6, &mut x, &mut w);
        assert_eq!((mode, x, w, dw), (BallMode::Seated, 0.0, 0.0, 0.0));
        // Too slow to bounce off the stop, but pulled back by the chamber pressure: in flight.
        let (mut mode, mut x, mut w) = (BallMode::Free, v.x_max, 1e-4);
        let dw = v.apply_event(&mut mode, 1, supply_p, 1e6, &mut x, &mut w);
        assert_eq!((mode, x, w, dw), (BallMode::Free, v.x_max, 0.0, 0.0));
        // Onto the stop fast: rebound towards the seat.
        let (mut mode, mut x, mut w) = (BallMode::Free, v.x_max, 0.2);
        let dw = v.apply_event(&mut mode, 1, supply_p, 1e4, &mut x, &mut w);
        assert_eq!((mode, x, w, dw), (BallMode::Free, v.x_max, -0.1, -0.5));
        // Seated lifts off, at the stop leaves it, at rest.
        let (mut mode, mut x, mut w) = (BallMode::Seated, 3e-6, 0.3);
        v.apply_event(&mut mode, 0, supply_p, 1e4, &mut x, &mut w);
        assert_eq!((mode, x, w), (BallMode::Free, 0.0, 0.0));
    }

    #[test]
    fn event_slopes_match_differences() {
        let v = table1_valve();
        for (mode, n) in [
            (BallMode::Free, 2),
            (BallMode::Seated, 1),
            (BallMode::AtStop, 1),
        ] {
            assert_eq!(CheckValve::event_count(mode), n);
            for i in 0..n {
                let (p, x) = (3e5, 1e-4);
                let g = |p: f64, x: f64| v.event(mode, i, 5e5, p, x);
                let (d_dp, d_dx) = v.event_slopes(mode, i);
                let fd_p = (g(p + 1.0, x) - g(p - 1.0, x)) / 2.0;
                let fd_x = (g(p, x + 1e-7) - g(p, x - 1e-7)) / 2e-7;
                assert!(
                    (fd_p - d_dp).abs() <= 1e-9 * d_dp.abs().max(1e-9),
                    "{:?}",
                    mode
                );
                assert!((fd_x - d_dx).abs() <= 1e-6, "{:?} {} {}", mode, fd_x, d_dx);
            }
        }
    }

    #[test]
    fn orifice_law_limits_and_slope() {
        let (phi, _) = orifice_law(1e6, 5e3);
        assert!((phi / 1e3 - 1.0).abs() < 1e-4, "turbulent: sqrt(dp)");
        let (phi_neg, _) = orifice_law(-1e6, 5e3);
        assert_eq!(phi_neg, -phi);
        let (_, slope0) = orifice_law(0.0, 5e3);
        assert!(
            (slope0 - 1.0 / 5e3f64.sqrt()).abs() < 1e-12,
            "laminar slope"
        );
        for &dp in &[-3e4f64, -2e3, 10.0, 4e3, 2e5] {
            let h = 1e-3 * (1.0 + dp.abs());
            let fd = (orifice_law(dp + h, 5e3).0 - orifice_law(dp - h, 5e3).0) / (2.0 * h);
            let an = orifice_law(dp, 5e3).1;
            assert!((fd / an - 1.0).abs() < 1e-6, "dp {}: {} vs {}", dp, fd, an);
        }
    }
}
