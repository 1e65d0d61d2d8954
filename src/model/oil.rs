//! Oil properties: viscosity and density versus temperature, and the effective bulk modulus of
//! the oil-air mixture versus pressure (paper Section 2.6, Eqs. (8)-(17)).

/// Kelvin offset of the Celsius scale: the one definition (the CLI's degC flags, the display
/// unit degC and the Bunsen coefficient's reference temperature use it).
pub const CELSIUS: f64 = 273.15;

/// Kinematic viscosity (m2/s) at `temperature` (K) on the ASTM D341 (Walther) line through
/// `nu40` at 40 degC and `nu100` at 100 degC:
/// `log10(log10(nu + 0.7)) = A - B log10(T)`, nu in mm2/s.
pub fn kinematic_viscosity(nu40: f64, nu100: f64, temperature: f64) -> f64 {
    let w = |nu_si: f64| ((nu_si * 1e6 + 0.7).log10()).log10();
    let (t1, t2) = ((40.0 + CELSIUS).log10(), (100.0 + CELSIUS).log10());
    let b = (w(nu40) - w(nu100)) / (t2 - t1);
    let a = w(nu40) + b * t1;
    let nu_cst = 10f64.powf(10f64.powf(a - b * temperature.log10())) - 0.7;
    nu_cst * 1e-6
}

/// Density (kg/m3) at `temperature` (K) from the density at 15 degC and the volumetric
/// thermal expansion coefficient.
pub fn density(rho15: f64, expansion: f64, temperature: f64) -> f64 {
    rho15 / (1.0 + expansion * (temperature - (15.0 + CELSIUS)))
}

/// Smallest free-gas fraction (at `p0`) the mixture is given: the gas nuclei that real oil
/// always holds in microbubbles and crevices and from which cavities grow. Without any gas an
/// extending chamber would drive the pressure of pure oil through zero in finite time; with
/// these nuclei the void opens at a pressure of a few pascals, below the vapour pressure of
/// mineral oil (under 1 kPa at 100 degC, docs/parameters.md section 4), which is vaporous
/// cavitation as far as the chamber's force can tell. Far below any stated air content
/// (0.1 %): it changes nothing unless `oil.airContent` is (nearly) zero.
pub const CAVITATION_NUCLEI: f64 = 1e-8;

/// Reference temperature of `oil.E0` (K): 100 degC, the paper's baseline.
pub const E0_TEMPERATURE: f64 = 100.0 + CELSIUS;

/// Air-free oil bulk modulus (Pa) at `temperature` (K) from its value `e0` at
/// [`E0_TEMPERATURE`] and the temperature coefficient `beta` (1/K):
/// `e0 exp(-beta (T - 373.15 K))`; `beta = 0` keeps `e0` at every temperature.
pub fn bulk_modulus_at(e0: f64, beta: f64, temperature: f64) -> f64 {
    if beta == 0.0 {
        return e0;
    }
    e0 * (-beta * (temperature - E0_TEMPERATURE)).exp()
}

/// Compressibility of the oil with entrained air, Eqs. (9)-(17).
///
/// A unit reference volume of mixture at `p0` holds `1 - r0` of oil and `r0` of air. At
/// pressure `p` the oil occupies `(1 - r0) (E_oil(p)/E_oil0)^(-1/c)` (Eq. (15); Eq. (16) for
/// `c = 0`) with `E_oil = E_oil0 + c (p - p0)` (Eq. (13)) and the air `r0 (p0/p)^(1/kappa)`
/// (Eq. (14)). The effective bulk modulus `-V dp/dV` is then
/// `1/E = (1 - r)/E_oil + r/(kappa p)` with `r` the air fraction at `p` (Eq. (17)).
/// The paper's Eq. (9) prints a minus between the two compliances: compliances in series add,
/// so it is a plus here (docs/physics.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mixture {
    /// Oil bulk modulus at `p0` (Pa).
    pub e0: f64,
    /// Pressure coefficient `c` of the oil bulk modulus.
    pub c: f64,
    /// Air volume fraction at `p0`.
    pub r0: f64,
    /// Reference pressure of `r0` (Pa, absolute).
    pub p0: f64,
    /// Polytropic exponent of the air.
    pub kappa: f64,
}

/// The mixture's stiffness at one pressure, in the form the chamber equation needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stiffness {
    /// Effective bulk modulus E_Res (Pa).
    pub bulk_modulus: f64,
    /// `E_Res / p`: the chamber equation is written for `ln p`.
    pub over_p: f64,
    /// `d ln(E_Res/p) / d ln p`, for the Jacobian.
    pub dln_over_p: f64,
}

impl Mixture {
    /// Volume at `p` of a unit volume of pure oil at `p0`, of a unit volume of air at `p0`, and
    /// the oil bulk modulus at `p`, given also `ln p`.
    #[inline]
    pub fn unit_volumes(&self, p: f64, ln_p: f64) -> (f64, f64, f64) {
        let x = (p - self.p0) / self.e0;
        let e_oil = self.e0 * (1.0 + self.c * x);
        let v_oil = if self.c > 0.0 {
            (-(self.c * x).ln_1p() / self.c).exp()
        } else {
            (-x).exp()
        };
        let v_air = if self.kappa == 1.0 {
            // Isothermal (the default): Boyle's law needs no exponential.
            self.p0 / p
        } else {
            ((self.p0.ln() - ln_p) / self.kappa).exp()
        };
        (v_oil, v_air, e_oil)
    }

    /// Oil and air volumes (per unit reference volume) and oil bulk modulus at `p`, given
    /// also `ln p` (the chamber state is `ln p`: no logarithm needed on the hot path).
    fn volumes(&self, p: f64, ln_p: f64) -> (f64, f64, f64) {
        let (v_oil, v_air, e_oil) = self.unit_volumes(p, ln_p);
        let v_air = if self.r0 == 0.0 { 0.0 } else { self.r0 * v_air };
        ((1.0 - self.r0) * v_oil, v_air, e_oil)
    }

    /// Stiffness of the mixture at absolute pressure `p` (> 0).
    pub fn stiffness(&self, p: f64) -> Stiffness {
        self.stiffness_ln(p, p.ln())
    }

    /// [`Mixture::stiffness`] with `ln p` supplied by the caller.
    pub fn stiffness_ln(&self, p: f64, ln_p: f64) -> Stiffness {
        let (v_oil, v_air, e_oil) = self.volumes(p, ln_p);
        self.stiffness_of(p, v_oil, v_air, e_oil)
    }

    /// [`Mixture::stiffness`] from the oil and air volumes (per unit reference volume of
    /// mixture) and the oil bulk modulus at `p`, for callers that have them already.
    pub fn stiffness_of(&self, p: f64, v_oil: f64, v_air: f64, e_oil: f64) -> Stiffness {
        let vm = v_oil + v_air;
        // Compliance terms a = V_oil/E_oil, b = V_air/(kappa p): 1/E = (a + b)/V.
        let a = v_oil / e_oil;
        let b = v_air / (self.kappa * p);
        let bulk_modulus = vm / (a + b);
        // d/d ln p of the terms (derivation in docs/physics.md).
        let da = -a * p * (1.0 + self.c) / e_oil;
        let db = -b * (1.0 + 1.0 / self.kappa);
        let dvm = -p * (a + b);
        let dln_over_p = dvm / vm - 1.0 - (da + db) / (a + b);
        Stiffness {
            bulk_modulus,
            over_p: bulk_modulus / p,
            dln_over_p,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walther_line_passes_through_its_two_points() {
        let nu40 = 60e-6;
        let nu100 = 10e-6;
        let a = kinematic_viscosity(nu40, nu100, 40.0 + CELSIUS);
        let b = kinematic_viscosity(nu40, nu100, 100.0 + CELSIUS);
        assert!((a / nu40 - 1.0).abs() < 1e-12, "{}", a);
        assert!((b / nu100 - 1.0).abs() < 1e-12, "{}", b);
    }

    #[test]
    fn walther_line_matches_hand_calculation_at_80_degc() {
        // By hand: W40 = log10(log10(60.7)) = 0.251 197, W100 = log10(log10(10.7)) = 0.012 577,
        // B = (W40 - W100)/(log10 373.15 - log10 313.15) = 3.134 33, A = 8.073 72,
        // at 353.15 K: nu = 10^10^(A - B log10 353.15) - 0.7 = 16.026 cSt.
        let nu = kinematic_viscosity(60e-6, 10e-6, 80.0 + CELSIUS) * 1e6;
        assert!((nu - 16.026).abs() < 0.001, "nu(80 degC) = {} cSt", nu);
    }

    #[test]
    fn bulk_modulus_falls_with_temperature() {
        // 1.2 GPa at 100 degC, beta = 5.5e-3/K: exp(0.11) = 1.116 28 at 80 degC.
        let e80 = bulk_modulus_at(1.2e9, 5.5e-3, 80.0 + CELSIUS);
        assert!((e80 / 1.2e9 - 1.116_278).abs() < 1e-6, "{}", e80);
        assert_eq!(bulk_modulus_at(1.2e9, 0.0, 80.0 + CELSIUS), 1.2e9);
    }

    #[test]
    fn density_falls_with_temperature() {
        let rho = density(855.0, 6.5e-4, 100.0 + CELSIUS);
        assert!((rho - 855.0 / (1.0 + 6.5e-4 * 85.0)).abs() < 1e-12);
    }

    #[test]
    fn air_free_oil_has_the_oil_bulk_modulus() {
        let m = Mixture {
            e0: 1.5e9,
            c: 10.0,
            r0: 0.0,
            p0: 1e5,
            kappa: 1.4,
        };
        let s = m.stiffness(10.1e6);
        assert!((s.bulk_modulus - (1.5e9 + 10.0 * 10e6)).abs() < 1e-3);
    }

    #[test]
    fn air_softens_the_mixture_as_eq9_corrected_says() {
        // At p0 with 1 % air: 1/E = 0.99/E_oil + 0.01/(1.4 p0).
        let m = Mixture {
            e0: 1.5e9,
            c: 10.0,
            r0: 0.01,
            p0: 1e5,
            kappa: 1.4,
        };
        let e = m.stiffness(1e5).bulk_modulus;
        let expected = 1.0 / (0.99 / 1.5e9 + 0.01 / 1.4e5);
        assert!((e / expected - 1.0).abs() < 1e-12, "{} vs {}", e, expected);
    }

    #[test]
    fn bulk_modulus_tends_to_kappa_p_at_low_pressure() {
        let m = Mixture {
            e0: 1.5e9,
            c: 10.0,
            r0: 0.001,
            p0: 1e5,
            kappa: 1.4,
        };
        let s = m.stiffness(1e-4);
        assert!((s.over_p / 1.4 - 1.0).abs() < 1e-3, "E/p = {}", s.over_p);
    }

    #[test]
    fn stiffness_derivative_matches_finite_difference() {
        let m = Mixture {
            e0: 1.5e9,
            c: 10.0,
            r0: 0.003,
            p0: 1e5,
            kappa: 1.4,
        };
        for &p in &[2e3, 1e5, 4e5, 2e6, 1e7, 5e7] {
            let d: f64 = 1e-6;
            let hi = m.stiffness(p * d.exp()).over_p.ln();
            let lo = m.stiffness(p * (-d).exp()).over_p.ln();
            let fd = (hi - lo) / (2.0 * d);
            let an = m.stiffness(p).dln_over_p;
            assert!(
                (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                "p {}: fd {} an {}",
                p,
                fd,
                an
            );
        }
    }
}
