//! Random FMI call sequences as a small bytecode, and an interpreter that runs them on up to
//! two instances and checks the invariants of the C API after every call.
//!
//! The same [`Op`] sequences come from three sources: the fuzz target decodes raw bytes
//! ([`decode`]), the property tests generate them (`tests/api_calls.rs`), and the committed
//! corpus and regression files are replayed through [`decode`] by a normal test. [`encode`]
//! is the inverse of [`decode`], so a scripted sequence can be written as a seed file.
//!
//! # Invariants checked after every call ([`Runner`])
//! - The status is one the standard allows: never `fmi2Fatal` (this FMU only returns it for
//!   an internal error, i.e. a caught panic), never `fmi2Pending`, `fmi2Discard` only from
//!   `fmi2DoStep`; a NULL component gives `fmi2Error`.
//! - A call the FMI 2.0 co-simulation state machine forbids in the current state is refused
//!   (`fmi2Error`, "Illegal call sequence"), except the documented extension (getters in
//!   `instantiated` read start values). A successful call moves the instance to the state
//!   the standard prescribes; a refused one leaves it where it was (only a failed
//!   integration moves it to `stepFailed`).
//! - Every `fmi2Error` / `fmi2Warning` is logged (when the instance has a logger and the
//!   status category is on) as "fmi2Xxx: reason", in the right category, with the format
//!   "%s" and the instance's name, and the reason names the problem (the offending variable
//!   or value reference, the argument, or the state). An `fmi2OK` call logs no error. A
//!   category switched off logs nothing (shadowed from `fmi2SetDebugLogging`).
//! - After `fmi2OK` from `fmi2GetReal` every value is finite, and the outputs physical
//!   (positive chamber pressure, volume, viscosity, density and bulk modulus, ball lift
//!   not negative).
//! - After `fmi2Reset` every variable reads as in a new instance, bit for bit, and at the end
//!   of a run every live instance is reset and must then reproduce a fresh instance's run
//!   bit for bit.
//! - An FMU state is used and freed only through the instance that made it: any other
//!   instance refuses it (`fmi2Error`, naming it) and changes nothing; freeing an instance
//!   frees its states.
//! - Every instance and FMU state is freed at the end, some states by `fmi2FreeFMUstate`, the
//!   others with their instance (a leak shows under LeakSanitizer or valgrind).
//!
//! - FMI 3.0 ([`Op::Fmi3`], [`fmi3`]): a status other than `fmi3OK`, `fmi3Warning`,
//!   `fmi3Error` never; a call the FMI 3.0 state tables refuse (`crate::standard3`, with
//!   this FMU's listed deviations) is an error; an error is logged as "fmi3Xxx: reason"
//!   (never in FMI 2.0's words) and changes no state (but a failed `fmi3DoStep`); a call the
//!   tables allow is never refused for the state; a successful call moves the instance
//!   where FMI 3.0 says; values, derivatives and output derivatives read are finite.
//!
//! Any violation is a panic with a description, which the fuzzer reports as a crash.
//!
//! Files: [`ops`] (the operations), [`codec`] (bytes), [`runner`] (the [`Runner`] and its
//! dispatch), [`invariants`] (the checks after every call), [`standard`] (state masks, log
//! categories), and one file per group of operations: [`instances`], [`values`],
//! [`stepping`], [`fmu_states`], [`status`]; [`fmi3`] for the FMI 3.0 calls.

mod codec;
mod fmi3;
mod fmu_states;
mod instances;
mod invariants;
mod ops;
mod runner;
mod standard;
mod status;
mod stepping;
mod values;

pub use codec::{decode, encode};
pub use fmu_states::mutate;
pub use ops::{Cur, Mutation, Op, Val, Vr, OPCODES};
pub use runner::{Runner, Tally};
use std::sync::OnceLock;

/// Most operations decoded from one input.
pub const MAX_OPS: usize = 64;

/// Most elements of an array argument.
pub const MAX_ARRAY: usize = 6;

/// Instance slots.
pub const INSTANCES: usize = 2;

/// FMU-state slots.
pub const STATE_SLOTS: usize = 3;

/// Serialized-state buffers.
pub const BUFFERS: usize = 2;

/// Special real values: every setter and time argument draws from these.
pub const SPECIAL: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    f64::MAX,
    -f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e-5,
    -1e-5,
    1e-3,
    0.1,
    10.0,
    1e6,
    1e9,
    1e-12,
    0.5,
    2.0,
];

/// Communication step sizes.
pub const STEPS: &[f64] = &[
    1e-5,
    1e-6,
    1e-4,
    1e-3,
    1e-2,
    0.1,
    1.0,
    0.0,
    -1e-5,
    f64::NAN,
    f64::INFINITY,
    1e300,
    5e-324,
    1e-12,
    2e-5,
    -0.0,
];

/// Offsets of `currentCommunicationPoint` from the instance time.
pub const TIME_OFFSETS: &[f64] = &[
    1e-15,
    -1e-15,
    1e-13,
    1e-9,
    1e-5,
    -1e-5,
    1.0,
    f64::NAN,
    f64::INFINITY,
    -1e300,
];

/// Tolerances of `fmi2SetupExperiment`.
pub const TOLERANCES: &[f64] = &[
    1e-6,
    1e-3,
    1e-9,
    1e-12,
    0.5,
    0.0,
    1.0,
    -1e-6,
    f64::NAN,
    1e-300,
];

/// Whether `HARDENING_TRACE` is set: every `fmi2DoStep` is printed before it runs (to find
/// the input of a hang).
pub(super) fn trace() -> bool {
    static TRACE: OnceLock<bool> = OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("HARDENING_TRACE").is_some())
}

/// The description a panic (an invariant violation) carries, for a test's failure message.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

/// Decodes and runs `data` with every step size.
pub fn run_bytes(data: &[u8]) -> Tally {
    Runner::new().run(&decode(data))
}

/// The fuzz target's body: [`run_bytes`] with communication steps of at most 0.02 s.
pub fn fuzz_one(data: &[u8]) -> Tally {
    let mut runner = Runner::new();
    runner.max_step = 0.02;
    runner.run(&decode(data))
}
