//! FMI 3.0 Co-Simulation and Model Exchange interfaces, in the same library as FMI 2.0
//! ([`crate::fmi2`]): the `fmi3*` C functions over the same safe instance
//! ([`crate::fmi2::instance::Instance`]), so both standards run one implementation of the
//! state machine, the checks, the Co-Simulation step and the Model Exchange right-hand side.
//! The FMI 3.0 archive (`HydraulicTensioner-fmi3.fmu`) packs the same binary under the
//! FMI 3.0 platform names; its `modelDescription.xml` is generated from the same table
//! (docs/fmi3.md).
//!
//! What FMI 3.0 adds for a host, and what this FMU does with it:
//! - `fmi3GetOutputDerivatives` (Co-Simulation, [`MAX_OUTPUT_DERIVATIVE_ORDER`] = 1): the
//!   time derivatives of the outputs at the end of a step, along the model's trajectory, so
//!   a host can extrapolate the force over its next step;
//! - no event mode in Co-Simulation ([`HAS_EVENT_MODE`]): the check ball's impacts are
//!   events of the FMU's own integrator and change no variable a host could react to at an
//!   event; event mode is for exchanging discrete and clocked variables, which this model
//!   has none of;
//! - no directional or adjoint derivatives ([`PROVIDES_DIRECTIONAL_DERIVATIVES`]): the
//!   coupling's Jacobian is the Jacobian of a whole communication step (`plunger.dF_ds`, ...,
//!   docs/solver.md), which is not a partial derivative at an instant; the instant's partial
//!   derivatives of the force are the spring's alone (the pressure is a state);
//! - no FMU states in Model Exchange, none of the clocks, intervals or configuration mode.
//!
//! Every unsafe operation stands in its own `unsafe { }` block with a `// SAFETY:` comment.

#![deny(unsafe_op_in_unsafe_fn)]

pub mod exports;
pub mod state;
pub mod types;

/// `CoSimulation/@maxOutputDerivativeOrder`: first time derivatives of the outputs.
pub const MAX_OUTPUT_DERIVATIVE_ORDER: u32 = 1;
/// `CoSimulation/@hasEventMode` (module docs).
pub const HAS_EVENT_MODE: bool = false;
/// `providesDirectionalDerivatives` and `providesAdjointDerivatives` (module docs).
pub const PROVIDES_DIRECTIONAL_DERIVATIVES: bool = false;
/// `CoSimulation/@canGetAndSetFMUState` and `@canSerializeFMUState`: as in FMI 2.0.
pub const CO_SIMULATION_FMU_STATES: bool = true;
/// `ModelExchange/@canGetAndSetFMUState`: as in FMI 2.0, Model Exchange has no FMU states.
pub const MODEL_EXCHANGE_FMU_STATES: bool = false;
/// `ModelExchange/@needsCompletedIntegratorStep`: it arms the event indicators.
pub const NEEDS_COMPLETED_INTEGRATOR_STEP: bool = true;
/// `fmi3GetVersion`.
pub const VERSION: &str = "3.0";

#[cfg(test)]
mod tests;
