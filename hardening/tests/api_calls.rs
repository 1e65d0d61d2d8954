//! Property tests of the C API: random call sequences with random arguments, every call
//! checked against the invariants of `tensioner_hardening::calls` (no fatal status, statuses
//! and state transitions the standard allows, every error logged with a reason that names
//! the problem, finite and physical outputs, reset behaves as new, nothing leaked).
//!
//! Cases: `PROPTEST_CASES` (default 256 in release, 24 in debug builds). A failure prints
//! the shrunk sequence and the bytes to commit under `fuzz/regressions/api_calls/`.

use proptest::prelude::*;
use tensioner_hardening::calls::{self, Cur, Mutation, Op, Runner, Tally, Val, Vr, MAX_ARRAY};
use tensioner_hardening::scenario::optimized;

fn val() -> impl Strategy<Value = Val> {
    prop_oneof![
        3 => any::<u8>().prop_map(Val::Table),
        3 => any::<u8>().prop_map(Val::InRange),
        3 => any::<u8>().prop_map(Val::Bound),
        1 => any::<f64>().prop_map(Val::Raw),
        1 => any::<u64>().prop_map(|b| Val::Raw(f64::from_bits(b))),
    ]
}

fn vr() -> impl Strategy<Value = Vr> {
    prop_oneof![
        6 => any::<u8>().prop_map(Vr::Known),
        1 => any::<u32>().prop_map(Vr::Raw),
        1 => (0u32..1200).prop_map(Vr::Raw),
    ]
}

fn vrs() -> impl Strategy<Value = Vec<Vr>> {
    prop::collection::vec(vr(), 0..=MAX_ARRAY)
}

fn inst() -> impl Strategy<Value = u8> {
    // Mostly the first instance, so that sequences get somewhere.
    prop_oneof![4 => Just(0u8), 1 => Just(1u8)]
}

fn null() -> impl Strategy<Value = u8> {
    prop_oneof![8 => Just(0u8), 1 => Just(1u8), 1 => Just(2u8)]
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        2 => (inst(), any::<u8>()).prop_map(|(inst, variant)| Op::Instantiate { inst, variant }),
        1 => inst().prop_map(|inst| Op::Free { inst }),
        1 => (inst(), any::<bool>(), prop::collection::vec(any::<u8>(), 0..=3), prop::bool::weighted(0.1))
            .prop_map(|(inst, on, cats, null_array)| Op::SetDebugLogging { inst, on, cats, null_array }),
        2 => (inst(), any::<bool>(), val(), val(), any::<bool>(), val()).prop_map(
            |(inst, tol_defined, tol, start, stop_defined, stop)| Op::Setup {
                inst, tol_defined, tol, start, stop_defined, stop
            }),
        3 => inst().prop_map(|inst| Op::Enter { inst }),
        3 => inst().prop_map(|inst| Op::Exit { inst }),
        1 => inst().prop_map(|inst| Op::Terminate { inst }),
        1 => inst().prop_map(|inst| Op::Reset { inst }),
        3 => (inst(), vrs(), null()).prop_map(|(inst, vrs, null)| Op::GetReal { inst, vrs, null }),
        4 => (inst(), prop::collection::vec((vr(), val()), 0..=MAX_ARRAY), null())
            .prop_map(|(inst, items, null)| Op::SetReal { inst, items, null }),
        1 => (inst(), vrs(), null()).prop_map(|(inst, vrs, null)| Op::GetBoolean { inst, vrs, null }),
        1 => (inst(), prop::collection::vec((vr(), any::<u8>()), 0..=MAX_ARRAY), null())
            .prop_map(|(inst, items, null)| Op::SetBoolean { inst, items, null }),
        1 => (inst(), 0u8..4, vrs(), null())
            .prop_map(|(inst, which, vrs, null)| Op::OtherType { inst, which, vrs, null }),
        1 => (inst(), prop::collection::vec((vr(), any::<u8>(), val()), 0..=3), 0u8..4)
            .prop_map(|(inst, items, null)| Op::SetInputDerivatives { inst, items, null }),
        4 => (inst(), prop_oneof![
                3 => Just(Cur::Exact),
                1 => val().prop_map(Cur::Offset),
                1 => val().prop_map(Cur::Absolute),
            ], val(), any::<bool>())
            .prop_map(|(inst, current, h, no_prior)| Op::DoStep { inst, current, h, no_prior }),
        3 => (inst(), any::<u8>(), any::<u8>(), any::<u8>(), any::<u8>(), any::<bool>()).prop_map(
            |(inst, steps, amp, freq, h, accel)| Op::Drive { inst, steps, amp, freq, h, accel }),
        2 => (inst(), any::<u8>(), any::<u8>())
            .prop_map(|(inst, knob, level)| Op::Extreme { inst, knob, level }),
        2 => (inst(), any::<u8>(), any::<bool>())
            .prop_map(|(inst, slot, reuse)| Op::GetState { inst, slot, reuse }),
        2 => (inst(), any::<u8>(), prop::bool::weighted(0.1))
            .prop_map(|(inst, slot, null)| Op::SetState { inst, slot, null }),
        1 => (inst(), any::<u8>()).prop_map(|(inst, slot)| Op::FreeState { inst, slot }),
        2 => (inst(), any::<u8>(), any::<u8>(), prop_oneof![4 => Just(0u8), 1 => 1u8..6])
            .prop_map(|(inst, slot, buf, size)| Op::Serialize { inst, slot, buf, size }),
        2 => (inst(), any::<u8>(), 0u8..12, any::<u16>(), any::<u8>(), any::<u8>()).prop_map(
            |(inst, buf, kind, at, byte, slot)| Op::Deserialize {
                inst, buf, mutation: Mutation { kind, at, byte }, slot
            }),
        1 => (inst(), 0u8..5, any::<u8>(), prop::bool::weighted(0.1))
            .prop_map(|(inst, which, kind, null)| Op::Status { inst, which, kind, null }),
        1 => (inst(), 0u8..3).prop_map(|(inst, which)| Op::NotProvided { inst, which }),
        1 => inst().prop_map(|inst| Op::CheckReset { inst }),
        8 => (inst(), any::<u8>(), val(), vr())
            .prop_map(|(inst, call, val, vr)| Op::Fmi3 { inst, call, val, vr }),
    ]
}

/// A sequence that mostly starts with a working instance, often initialized (after some
/// extreme-but-legal settings), then anything.
fn sequence() -> impl Strategy<Value = Vec<Op>> {
    let extremes = prop::collection::vec(
        (any::<u8>(), any::<u8>()).prop_map(|(knob, level)| Op::Extreme {
            inst: 0,
            knob,
            level,
        }),
        0..4,
    );
    (
        0u8..10,
        extremes,
        prop::collection::vec(op(), 1..calls::MAX_OPS),
    )
        .prop_map(|(start, extremes, ops)| {
            let mut all = Vec::new();
            if start > 0 {
                all.push(Op::Instantiate {
                    inst: 0,
                    variant: 0,
                });
            }
            if start > 3 {
                all.extend(extremes);
                all.push(Op::Enter { inst: 0 });
                all.push(Op::Exit { inst: 0 });
            }
            all.extend(ops);
            all.truncate(calls::MAX_OPS);
            all
        })
}

/// Steps capped at 0.02 s: debug builds, or `HARDENING_SHORT_STEPS` (scripts/valgrind.sh).
fn short_steps() -> bool {
    tensioner_hardening::scenario::short()
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(if optimized() { 256 } else { 24 })
}

#[test]
fn random_call_sequences_keep_every_invariant() {
    let started = std::time::Instant::now();
    let total = std::cell::RefCell::new(Tally::default());
    // Failures are reported with their sequence below; the default hook's output for every
    // shrinking step would bury it.
    thread_local!(static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) });
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !QUIET.with(|q| q.get()) {
            hook(info)
        }
    }));
    let config = ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    proptest!(config, |(ops in sequence())| {
        let bytes = calls::encode(&ops);
        QUIET.with(|q| q.set(true));
        let result = std::panic::catch_unwind(|| {
            let mut runner = Runner::new();
            if short_steps() {
                // Debug builds and memcheck: a 1e300 s step would take the FMU's whole step
                // budget (half a million integrator steps); release builds keep every step.
                runner.max_step = 0.02;
            }
            runner.run(&ops)
        });
        QUIET.with(|q| q.set(false));
        match result {
            Ok(t) => *total.borrow_mut() += t,
            Err(e) => {
                return Err(TestCaseError::fail(format!(
                    "{}\nops: {:?}\nbytes (commit as fuzz/regressions/api_calls/<name>): {:02x?}",
                    calls::panic_message(&*e),
                    ops,
                    bytes
                )));
            }
        }
    });
    let _ = std::panic::take_hook();
    let t = *total.borrow();
    eprintln!(
        "api_calls: {} sequences, {} ops, {} C calls ({} OK, {} warning, {} error), {} doSteps, {} failed steps, in {:.1?}",
        cases(),
        t.ops,
        t.calls,
        t.ok,
        t.warnings,
        t.errors,
        t.steps,
        t.failed_steps,
        started.elapsed()
    );
    assert!(t.steps > 0 && t.errors > 0 && t.ok > 0, "{:?}", t);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// The corpus format: encoding and decoding are inverse.
    #[test]
    fn encode_then_decode_is_the_identity(ops in prop::collection::vec(op(), 0..calls::MAX_OPS)) {
        let bytes = calls::encode(&ops);
        let again = calls::encode(&calls::decode(&bytes));
        prop_assert_eq!(bytes, again);
    }

    /// Any bytes decode (the fuzzer's view) and re-encode to a prefix-equivalent sequence.
    #[test]
    fn any_bytes_decode(data in prop::collection::vec(any::<u8>(), 0..400)) {
        let ops = calls::decode(&data);
        prop_assert!(ops.len() <= calls::MAX_OPS);
        let again = calls::decode(&calls::encode(&ops));
        prop_assert_eq!(calls::encode(&ops), calls::encode(&again));
    }
}
