//! The FMI 3.0.2 standard's state tables as this crate checks them (`tests/fmi3/` and the
//! FMI 3.0 operations of [`crate::calls`]), written from the standard (sections 2.3, 3.2.1,
//! 4.2.1), not from src/fmi3/state.rs, which they check; with this FMU's deviations, each
//! with its reason (the state test checks that they are exactly these).

use crate::host3::Kind;
use hydraulic_tensioner::fmi2::state::State;

// The states, as bits: the FMU's own, and `X`, the state after a failed `fmi3DoStep`
// (FMI 3.0.2, section 2.3.1: "If any function called in super state FMU State Settable
// returns fmi3Error, the FMU enters state Terminated": so `X` is Terminated for the
// standard).
/// `instantiated`.
pub const I: u32 = 1;
/// `initializationMode`.
pub const M: u32 = 2;
/// `stepMode` (Co-Simulation).
pub const S: u32 = 4;
/// `eventMode` (Model Exchange).
pub const E: u32 = 8;
/// `continuousTimeMode` (Model Exchange).
pub const C: u32 = 16;
/// `terminated`.
pub const T: u32 = 32;
/// After a failed `fmi3DoStep` (the FMI 2.0 layer's `stepFailed`; Terminated to FMI 3.0).
pub const X: u32 = 64;
/// Every state.
pub const ALL: u32 = I | M | S | E | C | T | X;
/// The states a Co-Simulation instance reaches.
pub const CS_STATES: [u32; 5] = [I, M, S, T, X];
/// The states a Model Exchange instance reaches.
pub const ME_STATES: [u32; 5] = [I, M, E, C, T];

/// The name of state `s` in messages.
pub fn state_name(s: u32) -> &'static str {
    match s {
        I => "instantiated",
        M => "initializationMode",
        S => "stepMode",
        E => "eventMode",
        C => "continuousTimeMode",
        T => "terminated",
        _ => "terminated (after a failed fmi3DoStep)",
    }
}

/// The types of `fmi3Get{VariableType}` and `fmi3Set{VariableType}` (the clocks apart).
pub const TYPES: [&str; 13] = [
    "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
    "Boolean", "String", "Binary",
];

/// Whether `f` is `prefix` followed by one of [`TYPES`].
pub fn of_a_type(f: &str, prefix: &str) -> bool {
    f.strip_prefix(prefix).is_some_and(|t| TYPES.contains(&t))
}

/// The states the FMI 3.0.2 standard allows `f` in for `kind` (sections 2.3, 3.2.1, 4.2.1),
/// for this FMU's capabilities (no event mode in Co-Simulation, no FMU states in Model
/// Exchange, no clocks, no configuration mode, none of the not-provided functions).
pub fn standard(f: &str, kind: Kind) -> u32 {
    let cs = kind == Kind::CoSimulation;
    let me = !cs;
    let either = |m: bool, mask: u32| if m { mask } else { 0 };
    match f {
        // Super state FMU State Settable: every state.
        "fmi3SetDebugLogging" | "fmi3Reset" => ALL,
        "fmi3GetFMUState"
        | "fmi3SetFMUState"
        | "fmi3FreeFMUState"
        | "fmi3SerializedFMUStateSize"
        | "fmi3SerializeFMUState"
        | "fmi3DeserializeFMUState" => either(cs, ALL),
        "fmi3EnterInitializationMode" => I,
        "fmi3ExitInitializationMode" => M,
        // Co-Simulation only with eventModeUsed, which this FMU refuses.
        "fmi3EnterEventMode" => either(me, C),
        // Super state Initialized.
        "fmi3Terminate" => S | E | C,
        // Clocks: event mode only; the other types: every state with values.
        "fmi3GetClock" | "fmi3SetClock" => E,
        f if of_a_type(f, "fmi3Get") => I | M | S | E | C | T | X,
        f if of_a_type(f, "fmi3Set") => I | M | S | E | C,
        "fmi3UpdateDiscreteStates" | "fmi3EnterContinuousTimeMode" => either(me, E),
        "fmi3CompletedIntegratorStep" | "fmi3SetTime" | "fmi3SetContinuousStates" => either(me, C),
        "fmi3GetContinuousStateDerivatives"
        | "fmi3GetEventIndicators"
        | "fmi3GetContinuousStates"
        | "fmi3GetNominalsOfContinuousStates" => either(me, M | E | C | T),
        // Listed in Instantiated and Event Mode only (sections 2.3.2, 2.3.5).
        "fmi3GetNumberOfEventIndicators" | "fmi3GetNumberOfContinuousStates" => either(me, I | E),
        "fmi3GetOutputDerivatives" => either(cs, S | T | X),
        "fmi3DoStep" => either(cs, S),
        // From event mode, which neither interface reaches here.
        "fmi3EnterStepMode" => 0,
        // Not provided.
        _ => 0,
    }
}

/// Where this FMU accepts a call the standard does not allow (all harmless: a conforming
/// importer never makes the call; FMI 2.0 allowed most of them). Checked to be exact.
pub const LENIENT: &[(&str, Kind, u32, &str)] = &[
    (
        "fmi3Terminate",
        Kind::CoSimulation,
        X,
        "after a failed step FMI 3.0 is already in Terminated; we move from stepFailed to terminated",
    ),
    (
        "fmi3SetTime",
        Kind::ModelExchange,
        E,
        "FMI 2.0 allowed fmi2SetTime in eventMode; FMI 3.0 lists fmi3SetTime in continuousTimeMode only",
    ),
    (
        "fmi3GetNominalsOfContinuousStates",
        Kind::ModelExchange,
        I,
        "the nominals are parameters (FMI 2.0 allowed instantiated)",
    ),
    (
        "fmi3GetNumberOfEventIndicators",
        Kind::ModelExchange,
        M | C | T,
        "fixed numbers, answered in every live state",
    ),
    (
        "fmi3GetNumberOfContinuousStates",
        Kind::ModelExchange,
        M | C | T,
        "fixed numbers, answered in every live state",
    ),
    (
        "fmi3FreeFMUState",
        Kind::ModelExchange,
        I | M | E | C | T,
        "freeing a NULL state is ignored, as FMI 3.0 says (only the probe's NULL reaches it)",
    ),
    (
        "fmi3GetClock",
        Kind::CoSimulation,
        I | M | S | T | X,
        "no clocks: an empty call (nValueReferences = 0) is OK wherever values are read",
    ),
    (
        "fmi3GetClock",
        Kind::ModelExchange,
        I | M | C | T,
        "as above",
    ),
    (
        "fmi3SetClock",
        Kind::CoSimulation,
        I | M | S,
        "no clocks: an empty call is OK wherever values are set",
    ),
    (
        "fmi3SetClock",
        Kind::ModelExchange,
        I | M | C,
        "as above",
    ),
];

/// Where this FMU refuses a call the standard allows. Checked to be exact.
pub const STRICTER: &[(&str, Kind, u32, &str)] = &[
    (
        "fmi3GetFMUState",
        Kind::CoSimulation,
        X,
        "no snapshot of the state a failed step left (src/fmi3/state.rs: SNAPSHOT); rolling back with fmi3SetFMUState works",
    ),
    (
        "fmi3GetOutputDerivatives",
        Kind::CoSimulation,
        X,
        "not the state: X is reached here with plunger.forceDriven = true, which has no output derivatives in any state",
    ),
];

/// The test's state of an instance in `state` (`None`: fatal, which no call may reach).
pub fn bit_of(state: State) -> Option<u32> {
    Some(match state {
        State::Instantiated => I,
        State::InitializationMode => M,
        State::StepComplete => S,
        State::EventMode => E,
        State::ContinuousTimeMode => C,
        State::Terminated => T,
        State::StepFailed => X,
        State::Fatal => return None,
    })
}

/// Whether this FMU accepts `f` of `kind` in state `s` (the standard with [`LENIENT`] and
/// without [`STRICTER`]), as far as the state decides it.
pub fn accepted(f: &str, kind: Kind, s: u32) -> bool {
    let listed = |list: &[(&str, Kind, u32, &str)]| {
        list.iter()
            .any(|&(g, k, mask, _)| g == f && k == kind && mask & s != 0)
    };
    (standard(f, kind) & s != 0 || listed(LENIENT)) && !listed(STRICTER)
}
