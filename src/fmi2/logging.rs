//! Messages to the importer's logger callback, by category.
//!
//! Categories (declared in `modelDescription.xml` from [`LOG_CATEGORIES`]):
//! - `logEvents`: mode changes, FMU-state operations, check-ball seat/stop events (debug);
//! - `logStatusWarning`, `logStatusError`, `logStatusFatal`: the message behind a returned
//!   `fmi2Warning` / `fmi2Error` / `fmi2Fatal`;
//! - `logAll`: a switch for all of the above (never used as a message's category).
//!
//! Status messages are on by default, also with `loggingOn = fmi2False`: that flag turns
//! *debug* logging off, and an importer told only "fmi2Error" could not say why. A category
//! switched off by name in `fmi2SetDebugLogging` stays off, status or not.
//!
//! The text is always passed as the argument of a `"%s"` format, never as the format itself:
//! a `%` in a variable name or a path must not be read by the importer's printf. `#` value
//! references (the standard's `#r12#`) are not produced. Nothing is ever printed to stdout.
//!
//! The same logger serves FMI 3.0 instances ([`crate::fmi3`]): there the callback is
//! `fmi3LogMessageCallback` (no instance name, no format), and the messages of the shared
//! instance code, which name FMI 2.0 functions, are worded in FMI 3.0's names
//! ([`fmi3_wording`]).

use super::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
use crate::fmi3::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};
use std::borrow::Cow;
use std::ffi::CString;
use std::os::raw::c_char;

/// The FMU's log categories (`fmi2SetDebugLogging`), name and description; [`Category`]
/// maps the names to its flags and a test below checks that the two agree.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Mode changes, FMU state operations and check-ball seat/stop events",
    ),
    (
        "logStatusWarning",
        "Calls that return fmi2Warning, with the reason",
    ),
    (
        "logStatusError",
        "Calls that return fmi2Error: illegal call sequences, bad arguments, failed steps",
    ),
    (
        "logStatusFatal",
        "Calls that return fmi2Fatal: the instance cannot be used any more",
    ),
    ("logAll", "Every message of the other categories"),
];

/// A message category.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Debug trace of what the instance does.
    Events = 1,
    /// Reason of an `fmi2Warning`.
    StatusWarning = 2,
    /// Reason of an `fmi2Error`.
    StatusError = 4,
    /// Reason of an `fmi2Fatal`.
    StatusFatal = 8,
}

/// Every category flag.
const ALL: u32 = 15;
/// The status categories, on by default.
const STATUS: u32 =
    Category::StatusWarning as u32 | Category::StatusError as u32 | Category::StatusFatal as u32;

impl Category {
    /// NUL-terminated name, as passed to the callback.
    fn c_name(self) -> &'static [u8] {
        match self {
            Category::Events => b"logEvents\0",
            Category::StatusWarning => b"logStatusWarning\0",
            Category::StatusError => b"logStatusError\0",
            Category::StatusFatal => b"logStatusFatal\0",
        }
    }

    /// The category that reports a returned `status`.
    pub fn for_status(status: fmi2Status) -> Category {
        match status {
            fmi2Status::fmi2Warning | fmi2Status::fmi2Discard => Category::StatusWarning,
            fmi2Status::fmi2Fatal => Category::StatusFatal,
            fmi2Status::fmi2OK | fmi2Status::fmi2Pending => Category::Events,
            fmi2Status::fmi2Error => Category::StatusError,
        }
    }
}

/// Flags of the category called `name`; `logAll` stands for all of them.
fn flags_of(name: &str) -> Option<u32> {
    Some(match name {
        "logEvents" => Category::Events as u32,
        "logStatusWarning" => Category::StatusWarning as u32,
        "logStatusError" => Category::StatusError as u32,
        "logStatusFatal" => Category::StatusFatal as u32,
        "logAll" => ALL,
        _ => return None,
    })
}

/// The FMI standard an instance was instantiated through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    /// `fmi2Instantiate`.
    Fmi2,
    /// `fmi3InstantiateCoSimulation` / `fmi3InstantiateModelExchange`.
    Fmi3,
}

/// The importer's callback, of either standard.
#[derive(Clone, Copy, Debug)]
enum Sink {
    Fmi2(fmi2CallbackLogger, fmi2ComponentEnvironment),
    Fmi3(fmi3LogMessageCallback, fmi3InstanceEnvironment),
}

/// The importer's logger with the instance name and the enabled categories.
#[derive(Clone, Debug)]
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    enabled: u32,
}

/// FMI 2.0 function names in the shared instance code's messages, and their FMI 3.0
/// counterparts where the name is not the same with `fmi3` in front.
const FMI3_NAMES: &[(&str, &str)] = &[
    ("fmi2GetReal", "fmi3GetFloat64"),
    ("fmi2SetReal", "fmi3SetFloat64"),
    ("fmi2GetDerivatives", "fmi3GetContinuousStateDerivatives"),
    ("fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates"),
    ("fmi2CoSimulation", "fmi3InstantiateCoSimulation"),
    ("fmi2ModelExchange", "fmi3InstantiateModelExchange"),
    ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
    ("fmi2GetFMUstate", "fmi3GetFMUState"),
    ("fmi2SetFMUstate", "fmi3SetFMUState"),
];

/// `message` in FMI 3.0's function names (the shared instance code speaks FMI 2.0).
pub fn fmi3_wording(message: &str) -> Cow<'_, str> {
    if !message.contains("fmi2") {
        return Cow::Borrowed(message);
    }
    let mut text = message.to_string();
    for (old, new) in FMI3_NAMES {
        text = text.replace(old, new);
    }
    Cow::Owned(text.replace("fmi2", "fmi3"))
}

impl Logger {
    /// A logger calling `callback` (if any) with `environment` for instance `instance_name`;
    /// `logging_on` enables the debug categories as well as the status ones.
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        Logger {
            sink: Sink::Fmi2(callback, environment),
            instance_name,
            enabled: if logging_on { ALL } else { STATUS },
        }
    }

    /// A logger for an FMI 3.0 instance, calling `callback` (if any) with `environment`.
    pub fn fmi3(
        callback: fmi3LogMessageCallback,
        environment: fmi3InstanceEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        Logger {
            sink: Sink::Fmi3(callback, environment),
            instance_name,
            enabled: if logging_on { ALL } else { STATUS },
        }
    }

    /// The standard of the instance (and of its messages' wording).
    pub fn standard(&self) -> Standard {
        match self.sink {
            Sink::Fmi2(..) => Standard::Fmi2,
            Sink::Fmi3(..) => Standard::Fmi3,
        }
    }

    fn has_callback(&self) -> bool {
        match self.sink {
            Sink::Fmi2(cb, _) => cb.is_some(),
            Sink::Fmi3(cb, _) => cb.is_some(),
        }
    }

    /// The instance name given to `fmi2Instantiate`.
    pub fn instance_name(&self) -> &str {
        self.instance_name
            .to_str()
            .unwrap_or("(instance name not UTF-8)")
    }

    /// Whether a message of `category` would reach a callback (check this before formatting
    /// a debug message, so that disabled logging costs no allocation).
    pub fn enabled(&self, category: Category) -> bool {
        self.has_callback() && self.enabled & category as u32 != 0
    }

    /// Passes `message` to the callback, if there is one and `category` is enabled.
    pub fn log(&self, category: Category, status: fmi2Status, message: &str) {
        if !self.enabled(category) {
            return;
        }
        let message = match self.sink {
            Sink::Fmi2(..) => Cow::Borrowed(message),
            Sink::Fmi3(..) => fmi3_wording(message),
        };
        // A NUL inside the text would cut it short: make it visible instead.
        let text = CString::new(message.as_bytes())
            .or_else(|_| CString::new(message.replace('\0', "\\0")))
            .unwrap_or_default();
        let category = category.c_name().as_ptr() as *const c_char;
        match self.sink {
            Sink::Fmi2(Some(callback), environment) => {
                // SAFETY: the callback is the importer's logger, called with valid
                // NUL-terminated strings that outlive the call, and with a "%s" format whose
                // one argument is `text`.
                unsafe {
                    callback(
                        environment,
                        self.instance_name.as_ptr(),
                        status,
                        category,
                        b"%s\0".as_ptr() as *const c_char,
                        text.as_ptr(),
                    );
                }
            }
            Sink::Fmi3(Some(callback), environment) => {
                // SAFETY: the callback is the importer's `fmi3LogMessageCallback`, called with
                // valid NUL-terminated strings that outlive the call (no format: FMI 3.0
                // passes the message as it is).
                unsafe {
                    callback(
                        environment,
                        fmi3Status::from(status),
                        category,
                        text.as_ptr(),
                    )
                }
            }
            Sink::Fmi2(None, _) | Sink::Fmi3(None, _) => {}
        }
    }

    /// Logs the reason for a returned `status` in its status category.
    pub fn status(&self, status: fmi2Status, message: &str) {
        self.log(Category::for_status(status), status, message);
    }

    /// Logs a debug message, formatted only when `logEvents` is enabled.
    pub fn event<F: FnOnce() -> String>(&self, message: F) {
        if self.enabled(Category::Events) {
            self.log(Category::Events, fmi2Status::fmi2OK, &message());
        }
    }

    /// `fmi2SetDebugLogging`: with no categories, `on` enables every category and `!on`
    /// disables the debug ones (status reports stay); with categories, each named one is
    /// switched on or off. An unknown name changes nothing and is an error.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = if on { ALL } else { STATUS };
            return Ok(());
        }
        let mut flags = 0;
        for name in categories {
            flags |= flags_of(name).ok_or_else(|| {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                format!(
                    "unknown log category \"{}\" (known: {})",
                    name,
                    known.join(", ")
                )
            })?;
        }
        if on {
            self.enabled |= flags;
        } else {
            self.enabled &= !flags;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn categories_switch_as_documented() {
        let name = CString::new("x").unwrap();
        let mut l = Logger::new(None, std::ptr::null_mut(), name, false);
        // No callback: nothing is ever enabled, whatever the flags.
        assert!(!l.enabled(Category::StatusError));
        assert_eq!(l.enabled, STATUS);
        l.set_debug_logging(true, &[]).unwrap();
        assert_eq!(l.enabled, ALL);
        l.set_debug_logging(false, &["logStatusWarning", "logEvents"])
            .unwrap();
        assert_eq!(
            l.enabled,
            Category::StatusError as u32 | Category::StatusFatal as u32
        );
        let err = l.set_debug_logging(true, &["logEvents", "logNope"]);
        assert!(err.unwrap_err().contains("logNope"));
        assert_eq!(
            l.enabled,
            Category::StatusError as u32 | Category::StatusFatal as u32,
            "a failed call changes nothing"
        );
        l.set_debug_logging(false, &["logAll"]).unwrap();
        assert_eq!(l.enabled, 0);
        l.set_debug_logging(false, &[]).unwrap();
        assert_eq!(l.enabled, STATUS);
        // The categories handled here are exactly those modelDescription.xml declares.
        for (name, _) in LOG_CATEGORIES {
            assert!(flags_of(name).is_some(), "{}", name);
        }
        let declared: u32 = LOG_CATEGORIES
            .iter()
            .map(|c| flags_of(c.0).unwrap())
            .fold(0, |a, b| a | b);
        assert_eq!(declared, ALL);
        for c in [
            Category::Events,
            Category::StatusWarning,
            Category::StatusError,
            Category::StatusFatal,
        ] {
            let name = std::str::from_utf8(c.c_name())
                .unwrap()
                .trim_end_matches('\0');
            assert!(LOG_CATEGORIES.iter().any(|d| d.0 == name), "{}", name);
        }
    }
}
