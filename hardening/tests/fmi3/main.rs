//! The FMI 3.0 C API against bad input, as tests/model_exchange.rs and the call-sequence
//! tests do for FMI 2.0 (one test binary, its parts in files):
//! - `probes.rs`: one probe per exported function; every export with a NULL instance;
//! - `states.rs`: every function in every state this FMU reaches, against the state tables
//!   of the FMI 3.0.2 standard (written from the standard, not from src/fmi3/state.rs, with
//!   this FMU's deviations listed and checked to be exactly those);
//! - `arguments.rs`: NULL arrays and out pointers; NaN, infinite and absurd values;
//! - `side_by_side.rs`: FMI 2.0 and 3.0 instances in threads; FMU states through FMI 3.0
//!   and between FMI 2.0 and FMI 3.0 instances.
//!
//! Cost: well under a second in release; under memcheck (scripts/valgrind.sh --quick) see
//! hardening/README.md.

mod arguments;
mod probes;
mod side_by_side;
mod states;

use hydraulic_tensioner::variables::by_name;

/// Model Exchange's number of continuous states.
const NX: usize = 4;
/// Model Exchange's number of event indicators.
const NZ: usize = 2;

/// The value reference of the variable called `name`.
fn vr_of(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable {}", name))
        .vr
}
