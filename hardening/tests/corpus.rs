//! The fuzz target's committed inputs, replayed through the same decoder and invariants on
//! the stable toolchain: the seed corpus (`fuzz/corpus/api_calls/`, scripted sequences
//! written by `write_seeds`) and every reproducer the fuzzer or the property tests found
//! (`fuzz/regressions/api_calls/`).
//!
//! Regenerate the seeds after changing the bytecode or the scripts:
//! `cargo test -p tensioner-hardening --test corpus -- --ignored write_seeds`.

use std::path::{Path, PathBuf};
use tensioner_hardening::calls::{self, Cur, Mutation, Op, Tally, Val};

fn dir(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz")
        .join(name)
        .join("api_calls")
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {}", dir.display(), e))
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    v
}

/// Steps capped at 0.02 s: debug builds, or `HARDENING_SHORT_STEPS` (scripts/valgrind.sh).
fn short_steps() -> bool {
    tensioner_hardening::scenario::short()
}

fn replay(dir: &Path) -> (usize, Tally) {
    let mut total = Tally::default();
    let all = files(dir);
    for path in &all {
        let data = std::fs::read(path).expect("readable");
        let result = std::panic::catch_unwind(|| {
            if short_steps() {
                // Debug builds and memcheck: steps of at most 0.02 s (as the fuzz target);
                // the step budget of huge-step-at-rest is checked by the release run.
                calls::fuzz_one(&data)
            } else {
                calls::run_bytes(&data)
            }
        });
        match result {
            Ok(t) => total += t,
            Err(e) => {
                panic!(
                    "{}: {}\nops: {:?}",
                    path.display(),
                    calls::panic_message(&*e),
                    calls::decode(&data)
                );
            }
        }
    }
    (all.len(), total)
}

#[test]
fn seed_corpus_replays_clean() {
    let (n, t) = replay(&dir("corpus"));
    eprintln!("seed corpus: {} inputs, {:?}", n, t);
    assert!(n >= 8, "seed corpus missing: run write_seeds");
    assert!(t.steps > 1000, "{:?}", t);
}

#[test]
fn regression_inputs_replay_clean() {
    let (n, t) = replay(&dir("regressions"));
    eprintln!("regressions: {} inputs, {:?}", n, t);
    assert!(n >= 2);
    if !short_steps() {
        // huge-step-at-rest: 1e300 s with the plunger at rest. It once ended on the FMU's
        // step budget (the ball cycled on its seat); then rest became steady and the call
        // completed; now a step over 1e6 s is refused up front (the runner checks that the
        // error names communicationStepSize), and no step fails. stroke-leaves-its-range
        // completes its first step.
        assert_eq!(t.failed_steps, 0, "{:?}", t);
        assert!(t.steps >= 1, "{:?}", t);
    }
}

#[test]
fn seeds_are_current() {
    for (name, ops) in seeds() {
        let path = dir("corpus").join(format!("seed-{}", name));
        let committed = std::fs::read(&path).unwrap_or_default();
        assert_eq!(
            committed,
            calls::encode(&ops),
            "{} is stale: run write_seeds",
            path.display()
        );
    }
}

#[test]
#[ignore]
fn write_seeds() {
    for (name, ops) in seeds() {
        let path = dir("corpus").join(format!("seed-{}", name));
        std::fs::write(&path, calls::encode(&ops)).expect("writable");
    }
    for (name, ops) in regressions() {
        let path = dir("regressions").join(name);
        std::fs::write(&path, calls::encode(&ops)).expect("writable");
    }
}

const A: u8 = 0;
const B: u8 = 1;

fn init(inst: u8) -> Vec<Op> {
    vec![
        Op::Instantiate { inst, variant: 0 },
        Op::Setup {
            inst,
            tol_defined: false,
            tol: Val::Table(0),
            start: Val::Table(0),
            stop_defined: false,
            stop: Val::Table(0),
        },
        Op::Enter { inst },
        Op::Exit { inst },
    ]
}

/// `fmi2GetFMUstate` into slot `slot`, as a new state.
fn save(inst: u8, slot: u8) -> Op {
    Op::GetState {
        inst,
        slot,
        reuse: false,
    }
}

/// No damage.
const INTACT: Mutation = Mutation {
    kind: 0,
    at: 0,
    byte: 0,
};

/// The state of slot `from` serialized into buffer 0 and read back intact into slot `to`.
fn through_bytes(inst: u8, from: u8, to: u8) -> [Op; 2] {
    [
        Op::Serialize {
            inst,
            slot: from,
            buf: 0,
            size: 0,
        },
        Op::Deserialize {
            inst,
            buf: 0,
            mutation: INTACT,
            slot: to,
        },
    ]
}

fn drive(inst: u8, steps: u8, amp: u8, freq: u8) -> Op {
    Op::Drive {
        inst,
        steps,
        amp,
        freq,
        h: 0,
        accel: true,
    }
}

/// Scripted sequences that reach every part of the API (names are the file names).
fn seeds() -> Vec<(&'static str, Vec<Op>)> {
    use calls::Vr::Known;
    let mut all = Vec::new();

    let mut basic = init(A);
    basic.push(drive(A, 31, 0, 0));
    basic.push(Op::GetReal {
        inst: A,
        vrs: (0..6).map(Known).collect(),
        null: 0,
    });
    basic.push(Op::Status {
        inst: A,
        which: 1,
        kind: 2,
        null: false,
    });
    basic.push(Op::Terminate { inst: A });
    basic.push(Op::Reset { inst: A });
    all.push(("basic", basic));

    let mut states = init(A);
    states.push(drive(A, 10, 1, 2));
    states.push(save(A, 0));
    states.push(drive(A, 10, 1, 2));
    states.extend(through_bytes(A, 0, 1));
    states.push(Op::SetState {
        inst: A,
        slot: 1,
        null: false,
    });
    states.push(drive(A, 10, 1, 2));
    states.push(Op::GetState {
        inst: A,
        slot: 1,
        reuse: true,
    });
    states.push(Op::FreeState { inst: A, slot: 0 });
    all.push(("states", states));

    let mut corrupt = init(A);
    corrupt.push(drive(A, 4, 0, 0));
    corrupt.push(save(A, 0));
    corrupt.push(Op::Serialize {
        inst: A,
        slot: 0,
        buf: 0,
        size: 0,
    });
    for kind in 1..12 {
        corrupt.push(Op::Deserialize {
            inst: A,
            buf: 0,
            mutation: Mutation {
                kind,
                at: 37 * kind as u16,
                byte: kind,
            },
            slot: 2,
        });
    }
    for size in 1..6 {
        corrupt.push(Op::Serialize {
            inst: A,
            slot: 0,
            buf: 1,
            size,
        });
    }
    all.push(("corrupt-states", corrupt));

    // Every kind of call before initialization, after termination and with NULL arrays.
    let mut sequence = vec![Op::Instantiate {
        inst: A,
        variant: 8,
    }];
    let anywhere = |inst: u8| {
        vec![
            Op::DoStep {
                inst,
                current: Cur::Exact,
                h: Val::Table(0),
                no_prior: false,
            },
            Op::Exit { inst },
            Op::Terminate { inst },
            Op::GetReal {
                inst,
                vrs: vec![Known(0), Known(4)],
                null: 1,
            },
            Op::SetReal {
                inst,
                items: vec![(Known(1), Val::Table(4))],
                null: 2,
            },
            Op::OtherType {
                inst,
                which: 1,
                vrs: vec![Known(0)],
                null: 0,
            },
            Op::Status {
                inst,
                which: 0,
                kind: 0,
                null: false,
            },
            Op::NotProvided { inst, which: 0 },
            Op::NotProvided { inst, which: 1 },
            Op::NotProvided { inst, which: 2 },
            Op::SetInputDerivatives {
                inst,
                items: vec![(Known(1), 1, Val::Table(3)), (Known(0), 0, Val::Table(4))],
                null: 0,
            },
        ]
    };
    sequence.extend(anywhere(A));
    sequence.push(Op::Enter { inst: A });
    sequence.extend(anywhere(A));
    sequence.push(Op::Exit { inst: A });
    sequence.extend(anywhere(A));
    sequence.push(Op::Terminate { inst: A });
    sequence.extend(anywhere(A));
    sequence.extend(anywhere(B));
    all.push(("call-sequences", sequence));

    // Values: NaN, infinities, bounds and just outside them, for the first variables.
    let mut values = vec![Op::Instantiate {
        inst: A,
        variant: 0,
    }];
    for k in 0..40u8 {
        values.push(Op::SetReal {
            inst: A,
            items: vec![(Known(k), Val::Bound(k % 7)), (Known(k), Val::Table(k))],
            null: 0,
        });
        values.push(Op::SetBoolean {
            inst: A,
            items: vec![(Known(k), k)],
            null: 0,
        });
    }
    values.push(Op::Enter { inst: A });
    values.push(Op::Exit { inst: A });
    values.push(drive(A, 3, 0, 0));
    all.push(("values", values));

    // Extreme but legal operation, then a fast, large stroke.
    for (name, knob, level, amp, freq) in [
        ("extreme-gap", 0u8, 0u8, 3u8, 3u8),
        ("extreme-air", 1, 0, 3, 2),
        ("extreme-cold", 2, 0, 2, 1),
        ("extreme-dry-supply", 3, 0, 3, 3),
    ] {
        let mut ops = vec![
            Op::Instantiate {
                inst: A,
                variant: 0,
            },
            Op::Extreme {
                inst: A,
                knob,
                level,
            },
            Op::Enter { inst: A },
            Op::Exit { inst: A },
        ];
        ops.push(drive(A, 31, amp, freq));
        ops.push(Op::DoStep {
            inst: A,
            current: Cur::Exact,
            h: Val::Table(3),
            no_prior: true,
        });
        all.push((name, ops));
    }

    // Logging switched around, with unknown and NULL names.
    let mut logging = vec![Op::Instantiate {
        inst: A,
        variant: 16,
    }];
    for cats in [vec![], vec![0, 5], vec![4], vec![8], vec![2, 1]] {
        for on in [false, true] {
            logging.push(Op::SetDebugLogging {
                inst: A,
                on,
                cats: cats.clone(),
                null_array: false,
            });
            logging.push(Op::GetReal {
                inst: A,
                vrs: vec![calls::Vr::Raw(99_999)],
                null: 0,
            });
        }
    }
    logging.extend(init(A).into_iter().skip(1));
    logging.push(drive(A, 2, 0, 0));
    all.push(("logging", logging));

    // Two instances, a state moved from one to the other; instantiation variants.
    let mut two = init(A);
    two.extend(init(B));
    two.push(drive(A, 5, 0, 1));
    two.push(save(A, 0));
    two.push(Op::SetState {
        inst: B,
        slot: 0,
        null: false,
    });
    two.push(drive(B, 5, 0, 1));
    for variant in 1..8 {
        two.push(Op::Instantiate { inst: B, variant });
    }
    two.push(Op::CheckReset { inst: A });
    all.push(("two-instances", two));

    // Step sizes and communication points.
    let mut steps = init(A);
    for k in 0..16u8 {
        steps.push(Op::DoStep {
            inst: A,
            current: if k % 3 == 0 {
                Cur::Offset(Val::Table(k))
            } else {
                Cur::Exact
            },
            h: Val::Table(k),
            no_prior: false,
        });
    }
    all.push(("step-sizes", steps));

    // FMI 3.0: a Co-Simulation run with a checkpoint and a Model Exchange event iteration,
    // beside an FMI 2.0 instance (calls by their index in hardening/src/calls/fmi3.rs).
    let f = |inst: u8, call: u8, val: Val, k: u8| Op::Fmi3 {
        inst,
        call,
        val,
        vr: Known(k),
    };
    let t0 = Val::Table(0);
    let mut fmi3 = init(A);
    fmi3.extend([f(A, 0, t0, 0), f(A, 3, t0, 0), f(A, 4, t0, 0)]);
    fmi3.extend((0..6).map(|_| f(A, 5, t0, 0)));
    fmi3.extend([f(A, 6, Val::Bound(0), 1), f(A, 6, Val::Table(4), 1)]);
    fmi3.extend((0..12).map(|k| f(A, 7, t0, k)));
    fmi3.extend((0..12).map(|k| f(A, 18, t0, k)));
    fmi3.push(f(A, 10, t0, 0));
    fmi3.extend((0..4).map(|_| f(A, 5, t0, 0)));
    fmi3.push(drive(A, 8, 1, 1));
    fmi3.extend([
        f(A, 11, t0, 0),
        f(A, 5, t0, 0),
        f(A, 8, t0, 0),
        f(A, 7, t0, 1),
    ]);
    fmi3.extend([f(A, 9, t0, 0), f(A, 5, t0, 0)]);
    fmi3.extend([
        f(B, 1, t0, 0),
        f(B, 3, t0, 0),
        f(B, 4, t0, 0),
        f(B, 12, t0, 0),
    ]);
    fmi3.extend([f(B, 13, t0, 0), f(B, 14, Val::Table(4), 0)]);
    fmi3.extend([f(B, 15, Val::Bound(0), 0), f(B, 16, t0, 0), f(B, 17, t0, 0)]);
    fmi3.extend([f(B, 12, t0, 0), f(B, 13, t0, 0), f(B, 10, t0, 0)]);
    fmi3.extend([f(B, 8, t0, 0), f(B, 7, t0, 2), f(B, 2, t0, 0)]);
    all.push(("fmi3", fmi3));
    all
}

/// Reproducers of what was found (see hardening/README.md).
fn regressions() -> Vec<(&'static str, Vec<Op>)> {
    let mut huge = init(A);
    // 1e300 s at rest: never returned while the ball cycled on its seat ~500 times a second
    // (then rest became steady and the step completed; since steps over 1e6 s are refused,
    // it is an error naming communicationStepSize).
    huge.push(Op::DoStep {
        inst: A,
        current: Cur::Exact,
        h: Val::Table(11),
        no_prior: false,
    });
    huge.push(Op::Reset { inst: A });
    // A held velocity carried the stroke out of plunger.s's range: the FMU state saved after
    // the step could not be deserialized ("an intact serialized state was refused").
    let mut range = init(A);
    range.push(Op::Extreme {
        inst: A,
        knob: 7,
        level: 0,
    });
    for _ in 0..2 {
        range.push(Op::DoStep {
            inst: A,
            current: Cur::Exact,
            h: Val::Table(4),
            no_prior: false,
        });
    }
    range.push(save(A, 0));
    range.extend(through_bytes(A, 0, 1));
    vec![
        ("huge-step-at-rest", huge),
        ("stroke-leaves-its-range", range),
    ]
}
