//! The recording logger of the tests that drive the C API as an importer would: every message
//! the FMU logs, in order.
//!
//! One file compiled twice, and never into the library itself: as `fmi2::tests::recorder` in
//! the library's unit tests, and through `#[path]` as `tensioner_hardening::host::recorder`.
//! Each includer has the FMI 2.0 C types in scope as `types` (this file's `super::types`).
//!
//! The logger has one fixed string parameter where the C type has `...`: Rust cannot define
//! variadic functions on stable, and on the targets it is compiled for (x86-64, and
//! non-Apple AArch64 for the unit tests) a variadic call passes its arguments exactly like a
//! fixed-arity one. The FMU always logs with the format `"%s"` and the text as the one
//! variadic argument (src/fmi2/logging.rs), so the callee receives the text as that
//! parameter.

// Each includer uses a part of it.
#![allow(dead_code)]

use super::types::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2String,
};
use std::ffi::CStr;
use std::os::raw::c_void;
use std::sync::{Mutex, MutexGuard};

/// One message as the logger received it.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// Instance name passed back.
    pub instance: String,
    /// Status passed back.
    pub status: fmi2Status,
    /// Category name.
    pub category: String,
    /// The printf format (always "%s").
    pub format: String,
    /// The text (the "%s" argument).
    pub text: String,
}

/// Collects the messages of one or more instances (from any thread).
#[derive(Default, Debug)]
pub struct Recorder {
    messages: Mutex<Vec<Message>>,
}

impl Recorder {
    /// Every message so far.
    pub fn messages(&self) -> Vec<Message> {
        self.lock().clone()
    }

    /// Number of messages so far.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether nothing was logged.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Messages from index `from` on.
    pub fn since(&self, from: usize) -> Vec<Message> {
        self.lock()
            .get(from..)
            .map(<[_]>::to_vec)
            .unwrap_or_default()
    }

    /// The last message, if any.
    pub fn last(&self) -> Option<Message> {
        self.lock().last().cloned()
    }

    /// Forgets everything.
    pub fn clear(&self) {
        self.lock().clear();
    }

    fn lock(&self) -> MutexGuard<'_, Vec<Message>> {
        self.messages.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// The NUL-terminated string `p` (`"(NULL)"` for NULL).
///
/// # Safety
/// A non-NULL `p` must be NUL-terminated and valid for the call.
pub unsafe fn string(p: fmi2String) -> String {
    if p.is_null() {
        return "(NULL)".into();
    }
    // SAFETY: not NULL, so NUL-terminated and valid (the caller's contract).
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    text: fmi2String,
) {
    // SAFETY: the environment is the `Recorder` that `callbacks` registered, which outlives
    // every instance made with it.
    let recorder = unsafe { &*(env as *const Recorder) };
    // SAFETY: the FMU passes NUL-terminated strings that outlive the call.
    let [instance, category, format, text] =
        [instance, category, format, text].map(|p| unsafe { string(p) });
    recorder.lock().push(Message {
        instance,
        status,
        category,
        format,
        text,
    });
}

type FixedLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    fmi2String,
);

/// Callbacks logging into `recorder` (which must outlive every instance made with them).
pub fn callbacks(recorder: &Recorder) -> fmi2CallbackFunctions {
    // SAFETY: see the module docs (same calling convention for the arguments passed).
    let logger =
        unsafe { std::mem::transmute::<Option<FixedLogger>, fmi2CallbackLogger>(Some(record)) };
    fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: recorder as *const Recorder as *mut c_void,
    }
}
