//! `fmi2SetDebugLogging` and the messages' categories.

use super::harness::*;
use super::recorder::Message;
use crate::fmi2::exports::*;
use crate::fmi2::types::*;
use std::ffi::CString;
use std::ptr;

#[test]
fn debug_logging_categories() {
    let fmu = Fmu::new();
    fmu.init();
    drive(&fmu, 0, 100);
    assert!(fmu.messages().is_empty(), "debug logging is off by default");
    let names: Vec<CString> = ["logEvents"]
        .iter()
        .map(|s| CString::new(*s).unwrap())
        .collect();
    let ptrs: Vec<fmi2String> = names.iter().map(|s| s.as_ptr()).collect();
    // SAFETY: arrays of the given length.
    unsafe {
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2True, 1, ptrs.as_ptr()), OK);
    }
    drive(&fmu, 100, 900);
    let events: Vec<Message> = fmu.messages();
    assert!(
        events.iter().any(|m| m.text.contains("check-ball event")),
        "{:?}",
        events
    );
    assert!(events
        .iter()
        .all(|m| m.category == "logEvents" && m.status == OK && m.format == "%s"));
    fmu.clear();
    let weird = CString::new("log%s%n").unwrap();
    let p = [weird.as_ptr()];
    // SAFETY: arrays of the given length; NULL entries on purpose.
    unsafe {
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2False, 1, p.as_ptr()), ERROR);
        assert!(fmu.last_text().contains("unknown log category \"log%s%n\""));
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2True, 1, ptr::null()), ERROR);
        let nul = [ptr::null()];
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2True, 1, nul.as_ptr()), ERROR);
        // Everything off, by name: not even errors are reported.
        let all = CString::new("logAll").unwrap();
        let p = [all.as_ptr()];
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2False, 1, p.as_ptr()), OK);
        fmu.clear();
        assert_eq!(fmu.get1(12345).0, ERROR);
        assert!(fmu.messages().is_empty());
        // Debug off with no names: status reports come back.
        assert_eq!(fmi2SetDebugLogging(fmu.c, fmi2False, 0, ptr::null()), OK);
        assert_eq!(fmu.get1(12345).0, ERROR);
        assert_eq!(fmu.messages().len(), 1);
    }
}
