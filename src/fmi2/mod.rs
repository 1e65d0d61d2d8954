//! FMI 2.0 Co-Simulation and Model Exchange interfaces: the C functions an importer calls,
//! over the [`Simulation`](crate::Simulation) (Co-Simulation) and the model's right-hand
//! side and events ([`model_exchange`]).
//!
//! Layers, outside in:
//! - [`exports`]: the `#[no_mangle] extern "C"` functions, one line each into one guard (NULL
//!   checks, allowed-state check, `catch_unwind`, error logging, pointers to slices);
//! - [`state`]: instance states as bit flags and one allowed-state mask per function;
//! - [`component`]: what the `fmi2Component` handle points to, the instance with its live FMU
//!   states;
//! - [`instance`]: the safe instance (parameters, inputs, experiment, time, outputs cache,
//!   the simulation, `doStep`);
//! - [`fmu_state`]: saved FMU states and their versioned serialization;
//! - [`logging`]: the logger callback, categories and `fmi2SetDebugLogging`;
//! - [`types`]: the FMI 2.0 C types, by hand;
//!
//! No global mutable state: everything lives in the instance, so instances are independent.
//!
//! What `modelDescription.xml` promises about this API ([`crate::model_description`]):
//! variable step sizes; `canInterpolateInputs` (the derivative of `plunger.v` is used over the
//! step); `maxOutputDerivativeOrder = 0`; no asynchronous steps; memory callbacks never called;
//! FMU state get/set and serialization; no directional derivatives (the step Jacobian is
//! offered as outputs instead, `plunger.dF_ds` ...: docs/solver.md). Model Exchange
//! ([`model_exchange`], [`me_exports`], docs/model-exchange.md): four continuous states, two
//! event indicators, no FMU states, no directional derivatives, the force-driven plunger
//! refused.
//!
//! Every unsafe operation stands in its own `unsafe { }` block with a `// SAFETY:` comment,
//! also inside `unsafe fn`s (`unsafe_op_in_unsafe_fn`, denied for this module and below).

#![deny(unsafe_op_in_unsafe_fn)]

/// Default relative tolerance of the FMU's integrator (when `fmi2SetupExperiment` defines
/// none), and the `DefaultExperiment`'s. Looser than the rig's
/// [`crate::rig::DEFAULT_RIG_TOLERANCE`] because a co-simulation's error is dominated by
/// the inputs held linear over each communication step: with the baseline sine at 1e-4 s
/// steps that is ~2e-3 of the stroke amplitude, while this tolerance keeps the force within
/// 3e-5 of its peak of a 1e-10 run with the same inputs, at a third of the cost of 1e-6
/// (`cargo bench --bench speed -- --co-simulation-only`; docs/solver.md).
pub const DEFAULT_FMU_TOLERANCE: f64 = 1e-4;

pub mod component;
pub mod exports;
pub mod fmu_state;
pub mod inputs;
pub mod instance;
pub mod logging;
pub mod me_exports;
mod me_instance;
pub mod model_exchange;
mod output_derivatives;
pub mod state;
pub mod step;
pub mod types;

// The recording logger of the tests relies on variadic and fixed-arity calls passing their
// arguments alike (tests/recorder.rs): true on these targets.
#[cfg(all(
    test,
    any(
        target_arch = "x86_64",
        all(target_arch = "aarch64", not(target_vendor = "apple"))
    )
))]
mod tests;
