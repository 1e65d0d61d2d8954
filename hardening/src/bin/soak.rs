//! The long soak: the baseline case (0.2 mm, 100 Hz) for hours of simulated time at a
//! 1e-5 s communication step, printing resident memory and the drift of the periodic
//! solution (peak force of every cycle against the 10th) as it goes; with `--split N` a
//! second instance in lockstep is checkpointed (FMU state saved, serialized, the instance
//! freed, the bytes restored into a new one) about every N steps and must stay bit-identical.
//!
//! usage: soak [--hours H | --seconds S] [--h STEP] [--split N] [--report SECONDS]
//! (1 hour = 3.6e8 steps: about 20 minutes, twice that with --split, in a release build:
//! `cargo run --release -p tensioner-hardening --bin soak -- --hours 1 --split 100000`)

use tensioner_hardening::scenario::soak;

fn main() {
    let mut seconds = 3600.0;
    let mut h = 1e-5;
    let mut split = None;
    let mut report = 60.0;
    let mut args = std::env::args().skip(1);
    let usage = || -> ! {
        eprintln!(
            "usage: soak [--hours H | --seconds S] [--h STEP] [--split N] [--report SECONDS]"
        );
        std::process::exit(2)
    };
    while let Some(a) = args.next() {
        let mut value = || -> f64 {
            args.next()
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| usage())
        };
        match a.as_str() {
            "--hours" => seconds = value() * 3600.0,
            "--seconds" => seconds = value(),
            "--h" => h = value(),
            "--split" => split = Some(value() as u64),
            "--report" => report = value(),
            _ => usage(),
        }
    }
    println!(
        "soak: {} s simulated at h = {} s ({} steps), split {:?}",
        seconds,
        h,
        (seconds / h).round(),
        split
    );
    let r = soak(seconds, h, split, report, |r| {
        println!(
            "t = {:8.1} s  wall {:8.1} s  rss {} kB (max {})  cycles {}  max drift {:.3e}  splits {}",
            r.simulated, r.wall, r.rss_last_kb, r.rss_max_kb, r.cycles, r.max_drift, r.splits
        );
    });
    println!("done: {}", r.summary());
}
