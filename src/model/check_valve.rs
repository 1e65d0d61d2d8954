//! The ball check valve between the supply and the chamber: ball dynamics (Eq. (2)), flow area
//! of the lifted ball over a sharp-edged seat (Eq. (5)) and orifice flow (Eqs. (3)-(4)).

use std::f64::consts::PI;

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
