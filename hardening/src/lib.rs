//! Hardening of the HydraulicTensioner FMU: a small importer over the exported C functions
//! ([`host`]; its FMI 3.0 twin [`host3`]), random FMI call sequences with their invariants ([`calls`], shared by the
//! property tests, the fuzz target in `fuzz/` and the corpus replay test) and the
//! scenario helpers of the physical, soak, concurrency and rig-versus-FMU tests
//! ([`scenario`]); the FMI 3.0 state tables ([`standard3`]).
//!
//! x86-64 only: the recording logger relies on variadic and fixed-arity calls passing their
//! arguments alike (see [`host`]).

#[cfg(not(target_arch = "x86_64"))]
compile_error!("tensioner-hardening's recording logger needs x86-64 (see host.rs)");

pub mod calls;
pub mod host;
pub mod host3;
pub mod scenario;
pub mod standard3;
