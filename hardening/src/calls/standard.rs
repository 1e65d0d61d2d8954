//! What the FMI 2.0 standard prescribes, as the runner checks it: the states each function may
//! be called in, the log categories, the instance names tried.

use hydraulic_tensioner::fmi2::state::State;

// ---------------------------------------------------------------------------------------
// The oracle: the FMI 2.0 co-simulation state machine, written from the standard (not from
// src/fmi2/state.rs, which it checks).

pub(super) const I: u32 = State::Instantiated as u32;

pub(super) const M: u32 = State::InitializationMode as u32;

pub(super) const C: u32 = State::StepComplete as u32;

pub(super) const F: u32 = State::StepFailed as u32;

pub(super) const T: u32 = State::Terminated as u32;

/// The functions called, with the states the standard allows them in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Call {
    pub(super) fn name(self) -> String {
        format!("fmi2{:?}", self)
    }

    /// States the standard allows the call in (FMI 2.0.4, section 4.2.4; this FMU has no
    /// `stepInProgress` / `stepCanceled`: its steps are synchronous).
    pub(super) fn standard_mask(self) -> u32 {
        use Call::*;
        match self {
            SetDebugLogging | Reset => I | M | C | F | T,
            SetupExperiment | EnterInitializationMode => I,
            ExitInitializationMode => M,
            Terminate => C | F,
            GetReal | GetInteger | GetBoolean | GetString => M | C | F | T,
            SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => I | M | C,
            GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => I | M | C | F | T,
            GetDirectionalDerivative => M | C | F | T,
            GetRealOutputDerivatives => C | F | T,
            DoStep => C,
            CancelStep => 0,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                C | F | T
            }
        }
    }

    /// Documented extensions of this FMU: values readable in `instantiated` too.
    pub(super) fn extension_mask(self) -> u32 {
        use Call::*;
        match self {
            GetReal | GetInteger | GetBoolean | GetString => I,
            _ => 0,
        }
    }
}

/// The category flags of the logger (shadow of `fmi2SetDebugLogging`).
pub(super) const EVENTS: u32 = 1;

pub(super) const LOG_WARNING: u32 = 2;

pub(super) const LOG_ERROR: u32 = 4;

pub(super) const LOG_FATAL: u32 = 8;

pub(super) const LOG_ALL: u32 = 15;

pub(super) const LOG_STATUS: u32 = LOG_WARNING | LOG_ERROR | LOG_FATAL;

/// Category names offered to `fmi2SetDebugLogging` (`None`: a NULL entry).
pub(super) const CATEGORY_NAMES: &[Option<&str>] = &[
    Some("logEvents"),
    Some("logStatusWarning"),
    Some("logStatusError"),
    Some("logStatusFatal"),
    Some("logAll"),
    Some("logNope"),
    Some(""),
    Some("%s%n"),
    None,
];

pub(super) fn category_flags(name: &str) -> Option<u32> {
    Some(match name {
        "logEvents" => EVENTS,
        "logStatusWarning" => LOG_WARNING,
        "logStatusError" => LOG_ERROR,
        "logStatusFatal" => LOG_FATAL,
        "logAll" => LOG_ALL,
        _ => return None,
    })
}

/// Instance names used (a `%` must never reach the importer's printf as a format).
pub(super) const NAMES: &[&str] = &["a", "b%s%n", ""];
