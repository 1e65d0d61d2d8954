//! Laminar leakage through the plunger clearance, Eqs. (6)-(7): the clearance's conductance and
//! the flow through it.

use std::f64::consts::PI;

/// Hydraulic conductance (m3/(s Pa)) of the annular clearance of height `h` and length `l`
/// around a plunger of diameter `d`, with dynamic viscosity `mu` (the paper says "kinematic",
/// but the Poiseuille flow needs the dynamic viscosity) and eccentricity ratio `eps = e/h`:
/// `G = pi d h^3 / (12 mu L) (1 + 1.5 eps^2)`.
///
/// The paper prints the eccentricity factor as `1 + 1.5 e^2/(2 h^2)` and a leading minus
/// sign; the sign only encodes the flow direction, and the factor here is the standard one for
/// an eccentric annulus with `eps` the ratio of the centre offset to the mean clearance
/// (docs/physics.md). With `eps` = 0, as assumed by default, both forms agree.
pub fn conductance(d: f64, h: f64, l: f64, mu: f64, eps: f64) -> f64 {
    PI * d * h.powi(3) / (12.0 * mu * l) * (1.0 + 1.5 * eps * eps)
}

/// Leakage flow (m3/s) out of the chamber at pressure `p` to ambient at `p_amb` through the
/// clearance of conductance `g` ([`conductance`]), Eq. (6): `G (p - p_a)`, and its slope
/// d/dp.
#[inline(always)]
pub fn flow(g: f64, p: f64, p_amb: f64) -> (f64, f64) {
    (g * (p - p_amb), g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_calculation_for_table1_geometry() {
        // d = 10 mm, h = 35 um, L = 30 mm, mu = 8 mPa s:
        // G = pi * 0.01 * 4.2875e-14 / (12 * 0.008 * 0.03) = 4.6770e-13 m3/(s Pa).
        let g = conductance(0.01, 35e-6, 0.03, 0.008, 0.0);
        assert!((g / 4.6770e-13 - 1.0).abs() < 1e-4, "{}", g);
    }

    #[test]
    fn full_eccentricity_gives_two_and_a_half_times_the_flow() {
        let c = conductance(0.01, 35e-6, 0.03, 0.008, 0.0);
        let e = conductance(0.01, 35e-6, 0.03, 0.008, 1.0);
        assert!((e / c - 2.5).abs() < 1e-12);
    }
}
