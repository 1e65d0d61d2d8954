//! Pure physics of the hydraulic automatic tensioner: no FMI, no I/O.
//!
//! Each module holds one piece of the paper's model; [`tensioner`] puts them together as the
//! state equations the integrator solves.

pub mod air;
pub mod chamber;
pub mod check_valve;
pub mod excitation;
pub mod force_boundary;
pub mod leakage;
pub mod oil;
pub mod plunger;
pub mod plunger_motion;
pub mod quantity;
pub mod relief;
pub mod tensioner;
pub mod validity;

pub use check_valve::BallMode;
pub use excitation::{Excitation, Kinematics};
pub use tensioner::{Coefficients, Operating, Outputs, Sample, Tensioner, P_REF};
