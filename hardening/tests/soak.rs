//! Long runs: constant memory, no drift of the periodic solution, and the same outputs bit
//! for bit when the run is checkpointed (FMU state saved, serialized, the instance freed,
//! the bytes restored into a new instance) at pseudo-random points.
//!
//! Quick version (CI): 10 s simulated at 1e-5 s (1e6 communication steps, a checkpoint about
//! every 20 000 steps) in release builds, 0.2 s in debug builds. The one-hour version is
//! `one_hour_soak` (ignored: about 40 minutes; or the `soak` binary with `--hours`).

use tensioner_hardening::scenario::{short, soak};

#[test]
fn quick_soak_memory_flat_no_drift_split_identical() {
    let seconds = if short() { 0.2 } else { 10.0 };
    let r = soak(seconds, 1e-5, Some(20_000), seconds / 5.0, |_| {});
    eprintln!("quick soak: {}", r.summary());
    assert!(r.split_identical);
    assert!(r.splits >= if short() { 0 } else { 20 }, "{}", r.splits);
    // Memory: no growth beyond allocator noise while running (not under memcheck, whose own
    // shadow memory and translations grow; it checks for leaks itself).
    if !short() {
        assert!(
            r.rss_max_kb <= r.rss_first_kb + 1024,
            "rss grew from {} to {} kB",
            r.rss_first_kb,
            r.rss_max_kb
        );
    }
    if !short() {
        assert!(r.cycles > 900);
        assert!(r.max_drift < 1e-9, "drift {:e}", r.max_drift);
    }
}

#[test]
#[ignore]
fn one_hour_soak() {
    let r = soak(3600.0, 1e-5, Some(100_000), 300.0, |r| {
        eprintln!(
            "t = {:.0} s wall {:.0} s rss {} kB drift {:.3e} splits {}",
            r.simulated, r.wall, r.rss_last_kb, r.max_drift, r.splits
        )
    });
    assert!(r.split_identical);
    assert!(r.rss_max_kb <= r.rss_first_kb + 1024);
    assert!(r.max_drift < 1e-9, "drift {:e}", r.max_drift);
}
