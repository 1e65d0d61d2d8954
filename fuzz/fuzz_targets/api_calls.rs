//! Random FMI call sequences on up to two FMI 2.0 and two FMI 3.0 instances: the bytes are
//! decoded into API calls (`tensioner_hardening::calls::decode`) and every call is checked
//! against the C API's invariants; a violation panics, which libFuzzer reports as a crash.
//! Memory errors and leaks are AddressSanitizer's / LeakSanitizer's (cargo fuzz builds with
//! ASan).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    tensioner_hardening::calls::fuzz_one(data);
});
