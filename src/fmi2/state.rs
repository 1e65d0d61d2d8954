//! Instance states as bit flags, and for every function the set of states it may be called
//! in (one mask per function, as in the Modelica Reference-FMUs; functions with the same rule
//! share a mask). One check covers every function: "fmi2X: Illegal call sequence."
//!
//! The states are those of the FMI 2.0 co-simulation state machine this FMU can reach, plus
//! Model Exchange's `eventMode` and `continuousTimeMode` (an instance only ever reaches the
//! states of its own interface, so one mask serves both: `fmi2DoStep` needs `stepComplete`,
//! which a Model Exchange instance never is in; the common functions' masks name both):
//! `fmi2DoStep` is synchronous, so there is no `stepInProgress` / `stepCanceled`, and since
//! `fmi2DoStep` never returns `fmi2Discard`, `stepFailed` is the state after a step whose
//! integration failed (`fmi2Error`): the instance can then be inspected, rolled back with
//! `fmi2SetFMUstate`, reset or freed. `fatal` follows an internal error (a caught panic):
//! only `fmi2FreeInstance` is allowed.

use super::logging::Standard;

/// Where an instance is in the FMI 2.0 co-simulation state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`: parameters and inputs may be set.
    Instantiated = 1,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 2,
    /// Ready for the next `fmi2DoStep`.
    StepComplete = 4,
    /// The last `fmi2DoStep` failed (`fmi2Error`).
    StepFailed = 8,
    /// After `fmi2Terminate`: results can still be read.
    Terminated = 16,
    /// After `fmi2Fatal`: only `fmi2FreeInstance` is allowed.
    Fatal = 32,
    /// Model Exchange: discrete states may change (after initialization, at events).
    EventMode = 64,
    /// Model Exchange: the host integrates the continuous states.
    ContinuousTimeMode = 128,
}

/// Every state.
pub const ANY: u32 = 255;
/// Every state but [`State::Fatal`].
pub const LIVE: u32 = ANY & !(State::Fatal as u32);
/// States in which parameters may be set (inputs also in `stepComplete`).
pub const BEFORE_RUN: u32 = State::Instantiated as u32 | State::InitializationMode as u32;
/// States with a result to read.
pub const READABLE: u32 = LIVE;
/// Model Exchange's running states.
pub const ME_RUNNING: u32 = State::EventMode as u32 | State::ContinuousTimeMode as u32;
/// States in which inputs may be set.
pub const SET: u32 = BEFORE_RUN | State::StepComplete as u32 | ME_RUNNING;
/// Where Model Exchange's derivatives, indicators and states can be read (FMI 2.0.4, the
/// table of section 3.2.3).
pub const ME_READABLE: u32 =
    State::InitializationMode as u32 | ME_RUNNING | State::Terminated as u32;
/// States whose snapshot is worth restoring (not after a failed step).
pub const SNAPSHOT: u32 = BEFORE_RUN | State::StepComplete as u32 | State::Terminated as u32;
/// States in which the status queries mean something.
pub const RUNNING: u32 =
    State::StepComplete as u32 | State::StepFailed as u32 | State::Terminated as u32;

impl State {
    /// This state's flag.
    pub const fn bit(self) -> u32 {
        self as u32
    }

    /// Whether this state is in `mask`.
    pub const fn is_in(self, mask: u32) -> bool {
        self as u32 & mask != 0
    }

    /// The standard's name of the state (used in messages and in serialized FMU states).
    pub const fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepFailed => "stepFailed",
            State::Terminated => "terminated",
            State::Fatal => "fatal",
            State::EventMode => "eventMode",
            State::ContinuousTimeMode => "continuousTimeMode",
        }
    }

    /// The state's name in the messages of an instance of `standard`: FMI 3.0 calls
    /// `stepComplete` "stepMode" (and has no state after a failed step: the instance stays
    /// there until `fmi3SetFMUState`, `fmi3Reset` or `fmi3FreeInstance`).
    pub const fn name_in(self, standard: Standard) -> &'static str {
        match (self, standard) {
            (State::StepComplete, Standard::Fmi3) => "stepMode",
            _ => self.name(),
        }
    }

    /// The state called `name` (inverse of [`State::name`]).
    pub fn from_name(name: &str) -> Option<State> {
        [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
            State::Fatal,
            State::EventMode,
            State::ContinuousTimeMode,
        ]
        .iter()
        .copied()
        .find(|s| s.name() == name)
    }
}

/// Names of the states in `mask`, for "allowed: ..." in messages.
pub fn mask_names(mask: u32) -> String {
    mask_names_in(mask, Standard::Fmi2)
}

/// [`mask_names`] in the words of `standard` ([`State::name_in`]).
pub fn mask_names_in(mask: u32, standard: Standard) -> String {
    let names: Vec<&str> = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ]
    .iter()
    .filter(|s| s.is_in(mask))
    .map(|s| s.name_in(standard))
    .collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// One API function: its name (for messages) and the states it may be called in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Api {
    /// The C name, e.g. `"fmi2DoStep"`.
    pub name: &'static str,
    /// Allowed states, a union of [`State`] flags.
    pub mask: u32,
}

/// Declares one [`Api`] constant per line, `NAME = "fmiXName", mask;` (FMI 3.0's table in
/// `crate::fmi3::state` uses it too).
macro_rules! apis {
    ($( $(#[$doc:meta])* $id:ident = $name:literal, $mask:expr; )*) => {
        $( $(#[$doc])* pub const $id: Api = Api { name: $name, mask: $mask }; )*
    };
}
pub(crate) use apis;

apis! {
    /// Logging can be changed in every live state.
    SET_DEBUG_LOGGING = "fmi2SetDebugLogging", LIVE;
    /// Freeing is always allowed (the mask is informative: `fmi2FreeInstance` has no check).
    FREE_INSTANCE = "fmi2FreeInstance", ANY;
    /// Only before initialization.
    SETUP_EXPERIMENT = "fmi2SetupExperiment", State::Instantiated as u32;
    /// Only once, after instantiation (or reset).
    ENTER_INITIALIZATION_MODE = "fmi2EnterInitializationMode", State::Instantiated as u32;
    /// Only in initialization mode.
    EXIT_INITIALIZATION_MODE = "fmi2ExitInitializationMode", State::InitializationMode as u32;
    /// After steps, failed or not, and from Model Exchange's running states.
    TERMINATE = "fmi2Terminate", State::StepComplete as u32 | State::StepFailed as u32 | ME_RUNNING;
    /// Back to `instantiated` from every live state.
    RESET = "fmi2Reset", LIVE;
    /// Values can be read from instantiation on (outputs are the start state's before
    /// initialization), and after a failed step for diagnosis.
    GET_REAL = "fmi2GetReal", READABLE;
    /// As [`GET_REAL`].
    GET_INTEGER = "fmi2GetInteger", READABLE;
    /// As [`GET_REAL`].
    GET_BOOLEAN = "fmi2GetBoolean", READABLE;
    /// As [`GET_REAL`].
    GET_STRING = "fmi2GetString", READABLE;
    /// Inputs until the run ends; parameters are further limited to [`BEFORE_RUN`].
    SET_REAL = "fmi2SetReal", SET;
    /// As [`SET_REAL`].
    SET_INTEGER = "fmi2SetInteger", SET;
    /// As [`SET_REAL`] (the Boolean variables are parameters, so [`BEFORE_RUN`] applies).
    SET_BOOLEAN = "fmi2SetBoolean", SET;
    /// As [`SET_REAL`].
    SET_STRING = "fmi2SetString", SET;
    /// A snapshot only of a consistent instance (not of a failed step).
    GET_FMU_STATE = "fmi2GetFMUstate", SNAPSHOT;
    /// Restoring is the way out of a failed step.
    SET_FMU_STATE = "fmi2SetFMUstate", LIVE;
    /// FMU states are independent allocations: freeing them is always allowed.
    FREE_FMU_STATE = "fmi2FreeFMUstate", ANY;
    /// Works on a saved state, whatever the instance does.
    SERIALIZED_FMU_STATE_SIZE = "fmi2SerializedFMUstateSize", LIVE;
    /// As [`SERIALIZED_FMU_STATE_SIZE`].
    SERIALIZE_FMU_STATE = "fmi2SerializeFMUstate", LIVE;
    /// As [`SERIALIZED_FMU_STATE_SIZE`].
    DESERIALIZE_FMU_STATE = "fmi2DeSerializeFMUstate", LIVE;
    /// Not provided; the mask is the standard's.
    GET_DIRECTIONAL_DERIVATIVE = "fmi2GetDirectionalDerivative",
        State::InitializationMode as u32 | RUNNING;
    /// Derivatives of the inputs for the coming step.
    SET_REAL_INPUT_DERIVATIVES = "fmi2SetRealInputDerivatives", SET;
    /// Not provided; the mask is the standard's.
    GET_REAL_OUTPUT_DERIVATIVES = "fmi2GetRealOutputDerivatives", RUNNING;
    /// Only from a completed step (or the end of initialization).
    DO_STEP = "fmi2DoStep", State::StepComplete as u32;
    /// Not provided (no step is ever in progress); answered in every live state.
    CANCEL_STEP = "fmi2CancelStep", LIVE;
    /// Status queries.
    GET_STATUS = "fmi2GetStatus", RUNNING;
    /// As [`GET_STATUS`].
    GET_REAL_STATUS = "fmi2GetRealStatus", RUNNING;
    /// As [`GET_STATUS`].
    GET_INTEGER_STATUS = "fmi2GetIntegerStatus", RUNNING;
    /// As [`GET_STATUS`].
    GET_BOOLEAN_STATUS = "fmi2GetBooleanStatus", RUNNING;
    /// As [`GET_STATUS`].
    GET_STRING_STATUS = "fmi2GetStringStatus", RUNNING;
    /// Model Exchange: the host's time, in its running states.
    SET_TIME = "fmi2SetTime", ME_RUNNING;
    /// Model Exchange: states are set in continuous-time mode only.
    SET_CONTINUOUS_STATES = "fmi2SetContinuousStates", State::ContinuousTimeMode as u32;
    /// Model Exchange: readable from initialization on.
    GET_CONTINUOUS_STATES = "fmi2GetContinuousStates", ME_READABLE;
    /// As [`GET_CONTINUOUS_STATES`].
    GET_DERIVATIVES = "fmi2GetDerivatives", ME_READABLE;
    /// As [`GET_CONTINUOUS_STATES`].
    GET_EVENT_INDICATORS = "fmi2GetEventIndicators", ME_READABLE;
    /// Parameters only: from instantiation on.
    GET_NOMINALS_OF_CONTINUOUS_STATES = "fmi2GetNominalsOfContinuousStates",
        State::Instantiated as u32 | ME_READABLE;
    /// From continuous-time mode.
    ENTER_EVENT_MODE = "fmi2EnterEventMode", State::ContinuousTimeMode as u32;
    /// The event iteration, in event mode.
    NEW_DISCRETE_STATES = "fmi2NewDiscreteStates", State::EventMode as u32;
    /// The end of the event iteration.
    ENTER_CONTINUOUS_TIME_MODE = "fmi2EnterContinuousTimeMode", State::EventMode as u32;
    /// After each accepted step of the host's integrator.
    COMPLETED_INTEGRATOR_STEP = "fmi2CompletedIntegratorStep", State::ContinuousTimeMode as u32;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_masks_read_well() {
        for s in [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
            State::Fatal,
        ] {
            assert_eq!(State::from_name(s.name()), Some(s));
            assert!(s.is_in(ANY));
            assert_eq!(s.is_in(LIVE), s != State::Fatal);
        }
        assert_eq!(State::from_name("bogus"), None);
        assert_eq!(mask_names(DO_STEP.mask), "stepComplete");
        assert_eq!(mask_names(0), "none");
        assert!(!State::Fatal.is_in(RESET.mask));
        assert!(State::Fatal.is_in(FREE_FMU_STATE.mask));
    }
}
