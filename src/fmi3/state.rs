//! The states each FMI 3.0 function may be called in, over the FMI 2.0 layer's states
//! ([`crate::fmi2::state::State`]): the two state machines this FMU reaches are the same
//! graph. Co-Simulation without event mode runs `instantiated` → `initializationMode` →
//! `stepMode` (FMI 2.0's `stepComplete`) → `terminated`; Model Exchange
//! `initializationMode` → `eventMode` ⇄ `continuousTimeMode` → `terminated`. Messages name
//! the states in FMI 3.0's words ([`State::name_in`](crate::fmi2::state::State::name_in)).
//!
//! FMI 3.0 has no `stepFailed`: after an `fmi3DoStep` that returned `fmi3Error` the instance
//! is there as in FMI 2.0, and only `fmi3SetFMUState`, `fmi3Reset`, `fmi3FreeInstance` (and
//! the getters, for diagnosis) are allowed.

use crate::fmi2::state::{
    apis, Api, State, ANY, LIVE, ME_READABLE, ME_RUNNING, READABLE, RUNNING, SET, SNAPSHOT,
};

apis! {
    /// Logging can be changed in every live state.
    SET_DEBUG_LOGGING = "fmi3SetDebugLogging", LIVE;
    /// Only once, after instantiation (or reset): FMI 3.0 passes the experiment here.
    ENTER_INITIALIZATION_MODE = "fmi3EnterInitializationMode", State::Instantiated as u32;
    /// Only in initialization mode.
    EXIT_INITIALIZATION_MODE = "fmi3ExitInitializationMode", State::InitializationMode as u32;
    /// Model Exchange: from continuous-time mode (Co-Simulation has no event mode here).
    ENTER_EVENT_MODE = "fmi3EnterEventMode", State::ContinuousTimeMode as u32;
    /// After steps, failed or not, and from Model Exchange's running states.
    TERMINATE = "fmi3Terminate", State::StepComplete as u32 | State::StepFailed as u32 | ME_RUNNING;
    /// Back to `instantiated` from every live state.
    RESET = "fmi3Reset", LIVE;
    /// Values from instantiation on, and after a failed step for diagnosis.
    GET_FLOAT64 = "fmi3GetFloat64", READABLE;
    /// Inputs until the run ends; parameters before `fmi3ExitInitializationMode` only.
    SET_FLOAT64 = "fmi3SetFloat64", SET;
    /// As [`GET_FLOAT64`].
    GET_BOOLEAN = "fmi3GetBoolean", READABLE;
    /// As [`SET_FLOAT64`] (the Boolean variables are parameters).
    SET_BOOLEAN = "fmi3SetBoolean", SET;
    /// A snapshot only of a consistent Co-Simulation instance.
    GET_FMU_STATE = "fmi3GetFMUState", SNAPSHOT;
    /// Restoring is the way out of a failed step.
    SET_FMU_STATE = "fmi3SetFMUState", LIVE;
    /// FMU states are independent allocations.
    FREE_FMU_STATE = "fmi3FreeFMUState", ANY;
    /// Works on a saved state, whatever the instance does.
    SERIALIZED_FMU_STATE_SIZE = "fmi3SerializedFMUStateSize", LIVE;
    /// As [`SERIALIZED_FMU_STATE_SIZE`].
    SERIALIZE_FMU_STATE = "fmi3SerializeFMUState", LIVE;
    /// As [`SERIALIZED_FMU_STATE_SIZE`].
    DESERIALIZE_FMU_STATE = "fmi3DeserializeFMUState", LIVE;
    /// Model Exchange's event iteration.
    UPDATE_DISCRETE_STATES = "fmi3UpdateDiscreteStates", State::EventMode as u32;
    /// The end of the event iteration.
    ENTER_CONTINUOUS_TIME_MODE = "fmi3EnterContinuousTimeMode", State::EventMode as u32;
    /// After each accepted step of the host's integrator.
    COMPLETED_INTEGRATOR_STEP = "fmi3CompletedIntegratorStep", State::ContinuousTimeMode as u32;
    /// The host's time, in Model Exchange's running states.
    SET_TIME = "fmi3SetTime", ME_RUNNING;
    /// States are set in continuous-time mode only.
    SET_CONTINUOUS_STATES = "fmi3SetContinuousStates", State::ContinuousTimeMode as u32;
    /// Readable from initialization on.
    GET_CONTINUOUS_STATE_DERIVATIVES = "fmi3GetContinuousStateDerivatives", ME_READABLE;
    /// As [`GET_CONTINUOUS_STATE_DERIVATIVES`].
    GET_EVENT_INDICATORS = "fmi3GetEventIndicators", ME_READABLE;
    /// As [`GET_CONTINUOUS_STATE_DERIVATIVES`].
    GET_CONTINUOUS_STATES = "fmi3GetContinuousStates", ME_READABLE;
    /// Parameters only: from instantiation on.
    GET_NOMINALS_OF_CONTINUOUS_STATES = "fmi3GetNominalsOfContinuousStates",
        State::Instantiated as u32 | ME_READABLE;
    /// Fixed numbers: every live state.
    GET_NUMBER_OF_EVENT_INDICATORS = "fmi3GetNumberOfEventIndicators", LIVE;
    /// As [`GET_NUMBER_OF_EVENT_INDICATORS`].
    GET_NUMBER_OF_CONTINUOUS_STATES = "fmi3GetNumberOfContinuousStates", LIVE;
    /// Only from event mode, which a Co-Simulation instance never enters here.
    ENTER_STEP_MODE = "fmi3EnterStepMode", State::EventMode as u32;
    /// After a step (or initialization), and after the end for the last values.
    GET_OUTPUT_DERIVATIVES = "fmi3GetOutputDerivatives", RUNNING;
    /// Only from step mode.
    DO_STEP = "fmi3DoStep", State::StepComplete as u32;
}
