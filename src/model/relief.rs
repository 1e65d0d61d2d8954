//! Optional pressure-relief valve from the chamber to ambient (paper Section 2.5).

/// The relief valve: closed below its cracking pressure, then open with a linear gain (a
/// pressure-compensated poppet near its cracking point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relief {
    /// Cracking pressure (Pa); infinite for no valve.
    p_crack: f64,
    /// Flow per pressure above cracking (m3/(s Pa)).
    gain: f64,
}

impl Relief {
    /// A valve cracking at `p_crack` (Pa) with gain `gain` (m3/(s Pa)).
    pub fn new(p_crack: f64, gain: f64) -> Self {
        Relief { p_crack, gain }
    }

    /// No valve fitted: closed at every pressure (so the state equations need no branch on
    /// whether there is one).
    pub fn none() -> Self {
        Relief {
            p_crack: f64::INFINITY,
            gain: 0.0,
        }
    }

    /// Relief flow (m3/s) out of the chamber at pressure `p` and its slope d/dp: zero up to
    /// the cracking pressure, then `g (p - p_crack)`.
    #[inline(always)]
    pub fn flow(&self, p: f64) -> (f64, f64) {
        if p > self.p_crack {
            (self.gain * (p - self.p_crack), self.gain)
        } else {
            (0.0, 0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Relief;

    #[test]
    fn closed_below_cracking_pressure() {
        let valve = Relief::new(10e6, 1e-11);
        assert_eq!(valve.flow(9e6), (0.0, 0.0));
        let (q, dq) = valve.flow(11e6);
        assert!((q - 1e-5).abs() < 1e-18 && dq == 1e-11);
    }

    #[test]
    fn no_valve_never_opens() {
        assert_eq!(Relief::none().flow(1e12), (0.0, 0.0));
        assert_eq!(Relief::none().flow(f64::INFINITY), (0.0, 0.0));
    }
}
