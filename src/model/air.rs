//! Release of dissolved air below the saturation pressure, and its slow return into solution
//! (gaseous cavitation): the part of the air balance the paper's Eqs. (14)-(17) leave out.
//!
//! The chamber's free air is a state `r`: its volume at `oil.airReferencePressure` `P0` per
//! unit reference volume of mixture. Oil enters from the supply with free air `r_s`
//! (`oil.airContent`) and dissolved air in equilibrium at the saturation pressure `p_sat`
//! (Henry's law: a Bunsen coefficient `alpha` of gas volume at 0 degC and 1 atm per oil volume
//! and atm). Below `p_sat` the oil is supersaturated: at equilibrium the excess
//! `e* = alpha (T / 273.15 K) (p_sat - p) / P0` (gas volume at `P0` and `T`) would be free.
//! The excess free air `e = r - r_s` relaxes towards `e*` with time constant `tau_release`
//! while `e < e*` (release) and `tau_absorption` while `e > e*` (released air dissolving
//! again; above `p_sat`, `e* = 0`). The supply's own free air `r_s` is left as it comes: its
//! bubbles have already survived the supply gallery at the supply pressure.

/// Temperature of the Bunsen coefficient's gas volumes (K): 0 degC.
pub const BUNSEN_TEMPERATURE: f64 = super::oil::CELSIUS;

/// Release and absorption of dissolved air at one oil temperature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Release {
    /// Excess free air at equilibrium per Pa below saturation: `alpha (T / 273.15 K) / P0`
    /// (1/Pa).
    pub per_pa: f64,
    /// Saturation pressure (Pa, absolute).
    pub p_sat: f64,
    /// Time constant of release (s).
    pub tau_release: f64,
    /// Time constant of absorption (s).
    pub tau_absorption: f64,
}

/// Kinetic rate `dr/dt` (1/s) and its slopes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rate {
    /// `dr/dt` from release or absorption.
    pub rate: f64,
    /// `d rate / dp` (1/(s Pa)).
    pub d_dp: f64,
    /// `d rate / dr` (1/s).
    pub d_dr: f64,
}

impl Release {
    /// Release kinetics from the Bunsen coefficient `alpha`, the temperature (K), the air
    /// reference pressure `p0` (Pa), the saturation pressure and the two time constants;
    /// `None` when `alpha` is 0 (no dissolved air is released).
    pub fn new(
        alpha: f64,
        temperature: f64,
        p0: f64,
        p_sat: f64,
        tau_release: f64,
        tau_absorption: f64,
    ) -> Option<Self> {
        if alpha == 0.0 {
            return None;
        }
        Some(Release {
            per_pa: alpha * temperature / BUNSEN_TEMPERATURE / p0,
            p_sat,
            tau_release,
            tau_absorption,
        })
    }

    /// Equilibrium excess free air at pressure `p` and its slope d/dp.
    #[inline]
    pub fn equilibrium_excess(&self, p: f64) -> (f64, f64) {
        if p < self.p_sat {
            (self.per_pa * (self.p_sat - p), -self.per_pa)
        } else {
            (0.0, 0.0)
        }
    }

    /// `dr/dt` at pressure `p` with excess free air `excess = r - r_s`.
    #[inline]
    pub fn rate(&self, p: f64, excess: f64) -> Rate {
        let (target, d_target) = self.equilibrium_excess(p);
        let tau = if target > excess {
            self.tau_release
        } else {
            self.tau_absorption
        };
        Rate {
            rate: (target - excess) / tau,
            d_dp: d_target / tau,
            d_dr: -1.0 / tau,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn release() -> Release {
        Release::new(0.09, 373.15, 501_325.0, 101_325.0, 0.1, 1.0).unwrap()
    }

    #[test]
    fn nothing_is_released_without_solubility() {
        assert!(Release::new(0.0, 373.15, 1e5, 1e5, 0.1, 1.0).is_none());
    }

    #[test]
    fn equilibrium_excess_is_henrys_law() {
        // At 1 kPa: 0.09 * 373.15/273.15 * (101 325 - 1000) / 501 325 = 0.024 604 5.
        let (e, slope) = release().equilibrium_excess(1000.0);
        assert!((e - 0.024_604_5).abs() < 1e-7, "{}", e);
        assert!(slope < 0.0);
        assert_eq!(release().equilibrium_excess(2e5), (0.0, 0.0));
    }

    #[test]
    fn release_is_faster_than_absorption_and_continuous() {
        let r = release();
        let below = r.rate(5e4, 0.0);
        assert!(below.rate > 0.0 && below.d_dr == -10.0);
        let above = r.rate(5e6, 0.002);
        assert!((above.rate + 0.002).abs() < 1e-15 && above.d_dr == -1.0);
        // At equilibrium both branches give zero.
        let (e, _) = r.equilibrium_excess(5e4);
        assert!(r.rate(5e4, e).rate.abs() < 1e-15);
    }
}
