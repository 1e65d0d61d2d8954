//! The quantities of the model's [`Outputs`] by name, so that the variable table can say which
//! quantity each output row reads ([`crate::variables::Reading`]) while the model knows no
//! value references.

use super::tensioner::Outputs;

/// One quantity of [`Outputs`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// [`Outputs::force`].
    Force,
    /// [`Outputs::pressure`].
    Pressure,
    /// [`Outputs::leakage_flow`].
    LeakageFlow,
    /// [`Outputs::check_valve_flow`].
    CheckValveFlow,
    /// [`Outputs::ball_lift`].
    BallLift,
    /// [`Outputs::ball_velocity`].
    BallVelocity,
    /// [`Outputs::relief_flow`].
    ReliefFlow,
    /// [`Outputs::volume`].
    Volume,
    /// [`Outputs::bulk_modulus`].
    BulkModulus,
    /// [`Outputs::mu`].
    Viscosity,
    /// [`Outputs::rho`].
    Density,
    /// [`Outputs::free_air`].
    FreeAir,
    /// [`Outputs::stroke`].
    Stroke,
    /// [`Outputs::velocity`].
    Velocity,
}

impl Outputs {
    /// The value of quantity `q`.
    pub fn get(&self, q: Quantity) -> f64 {
        match q {
            Quantity::Force => self.force,
            Quantity::Pressure => self.pressure,
            Quantity::LeakageFlow => self.leakage_flow,
            Quantity::CheckValveFlow => self.check_valve_flow,
            Quantity::BallLift => self.ball_lift,
            Quantity::BallVelocity => self.ball_velocity,
            Quantity::ReliefFlow => self.relief_flow,
            Quantity::Volume => self.volume,
            Quantity::BulkModulus => self.bulk_modulus,
            Quantity::Viscosity => self.mu,
            Quantity::Density => self.rho,
            Quantity::FreeAir => self.free_air,
            Quantity::Stroke => self.stroke,
            Quantity::Velocity => self.velocity,
        }
    }
}
