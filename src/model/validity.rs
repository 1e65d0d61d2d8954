//! Where the physics leaves the range in which the model is valid, the one check for the FMU
//! and the rig: the FMU checks it at every communication point and reports each reason once
//! per instance (until `fmi2Reset`) as an `fmi2Warning` of `fmi2DoStep`; the rig checks the
//! extremes of its periodic cycle and lists the reasons with its result. The simulation goes
//! on with the model as it stands (pressure kept positive by the log-pressure state, the oil
//! law extrapolated), so a user is never told "OK" about a result outside the model's range,
//! and never stopped by one; what the model cannot go on with is an error of its own.
//!
//! | check | limit | why |
//! |---|---|---|
//! | chamber pressure above | [`MAX_PRESSURE`] | the oil law (tangent bulk modulus linear in the pressure, Eq. (13)) rests on data up to about 100 MPa; beyond, the housing and the seals are the limit |
//! | chamber pressure below | [`CAVITATION_PRESSURE`] | deep cavitation: vapour and released air fill the void, represented only by the entrained air's expansion |
//! | kinematic viscosity below | [`MIN_VISCOSITY`] | ASTM D341's Walther equation with the constant 0.7 holds for 2 mm2/s and above |
//! | leakage Reynolds number above | [`MAX_LEAKAGE_REYNOLDS`] | the laminar clearance flow of Eq. (6) overestimates the leakage in turbulent flow |

use super::Outputs;
use crate::variables::Params;

/// Highest chamber pressure (Pa, absolute) of the oil model's validity.
pub const MAX_PRESSURE: f64 = 100.0e6;
/// Lowest chamber pressure (Pa, absolute) before the model's cavitation is too crude.
pub const CAVITATION_PRESSURE: f64 = 1.0e3;
/// Lowest kinematic viscosity (m2/s) of ASTM D341's simple Walther equation.
pub const MIN_VISCOSITY: f64 = 2.0e-6;
/// Largest Reynolds number (hydraulic diameter twice the gap) of laminar clearance flow.
pub const MAX_LEAKAGE_REYNOLDS: f64 = 2000.0;

/// The extremes the checks look at: of one state, or of a whole cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremes {
    /// Highest chamber pressure (Pa, absolute).
    pub max_pressure: f64,
    /// Lowest chamber pressure (Pa, absolute).
    pub min_pressure: f64,
    /// Largest leakage flow magnitude (m3/s).
    pub max_leakage_flow: f64,
    /// Dynamic viscosity (Pa s).
    pub mu: f64,
    /// Density (kg/m3).
    pub rho: f64,
}

/// Which warnings were given already.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Validity {
    given: u8,
}

const HIGH_PRESSURE: u8 = 1;
const CAVITATION: u8 = 2;
const VISCOSITY: u8 = 4;
const TURBULENT: u8 = 8;

impl Validity {
    /// Checks the outputs at a communication point; returns the warnings not given before.
    pub fn check(&mut self, params: &Params, temperature: f64, o: &Outputs) -> Vec<String> {
        let extremes = Extremes {
            max_pressure: o.pressure,
            min_pressure: o.pressure,
            max_leakage_flow: o.leakage_flow.abs(),
            mu: o.mu,
            rho: o.rho,
        };
        self.check_extremes(params, temperature, &extremes)
    }

    /// Checks the extremes of a run (or one state); returns the warnings not given before.
    pub fn check_extremes(
        &mut self,
        params: &Params,
        temperature: f64,
        e: &Extremes,
    ) -> Vec<String> {
        let mut new = Vec::new();
        let mut warn = |flag: u8, given: &mut u8, text: String| {
            if *given & flag == 0 {
                *given |= flag;
                new.push(text);
            }
        };
        if e.max_pressure > MAX_PRESSURE {
            warn(
                HIGH_PRESSURE,
                &mut self.given,
                format!(
                    "chamber.p = {:.4e} Pa exceeds {:e} Pa, the range of the oil model (tangent bulk modulus linear in pressure, Eq. (13)); the model is extrapolated",
                    e.max_pressure, MAX_PRESSURE
                ),
            );
        }
        if e.min_pressure < CAVITATION_PRESSURE {
            warn(
                CAVITATION,
                &mut self.given,
                format!(
                    "chamber.p = {:.4e} Pa is below {:e} Pa: the oil cavitates, which the model represents only by the expansion of the entrained air; the pressure stays positive",
                    e.min_pressure, CAVITATION_PRESSURE
                ),
            );
        }
        let nu = e.mu / e.rho;
        if nu < MIN_VISCOSITY {
            warn(
                VISCOSITY,
                &mut self.given,
                format!(
                    "oil.T = {} K gives a kinematic viscosity of {:.3e} m2/s, below the {:e} m2/s of ASTM D341's validity; the Walther line is extrapolated",
                    temperature, nu, MIN_VISCOSITY
                ),
            );
        }
        let reynolds =
            e.rho * e.max_leakage_flow / (std::f64::consts::PI * params.plunger_r * e.mu);
        if reynolds > MAX_LEAKAGE_REYNOLDS {
            warn(
                TURBULENT,
                &mut self.given,
                format!(
                    "leakage.Q = {:.4e} m3/s through leakage.h = {:e} m is turbulent (Reynolds number {:.0} > {}); the laminar gap flow of Eq. (6) overestimates it",
                    e.max_leakage_flow, params.leakage_h, reynolds, MAX_LEAKAGE_REYNOLDS
                ),
            );
        }
        new
    }
}
