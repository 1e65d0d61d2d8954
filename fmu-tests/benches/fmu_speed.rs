//! Speed of the packed FMU driven through a native importer (rust-fmi, FMI 2 CS): 1 s of
//! simulated time of the baseline excitation (100 Hz, 0.2 mm) with communication steps of
//! 1e-5 s and 1e-4 s, the way a multibody host drives it (set stroke and velocity, doStep, get
//! the force). Prints wall time per communication step and the real-time factor.
//!
//! `cargo run -p fmu-pack --release && cargo bench -p fmu-tests --bench fmu_speed`
//!
//! Wall time per step includes the importer's own cost of `fmi2SetReal`/`fmi2GetReal`; the
//! integrator's work (steps, RHS evaluations) comes from the FMU's `fmi2GetIntegerStatus`-free
//! statistics printed by `cargo bench --bench speed` of the library. Allocation per doStep and
//! instance memory are asserted by the library's test `tests/fmu_memory.rs`.

use fmi::fmi2::instance::{CoSimulation, Common};
use fmu_tests::{import, initialized_with_tolerance, sine};
use hydraulic_tensioner::fmi2::DEFAULT_FMU_TOLERANCE;
use hydraulic_tensioner::variables::vr;
use std::time::Instant;

const AMPLITUDE: f64 = 0.2e-3;
const FREQUENCY: f64 = 100.0;
/// Repeats of each run; the median is reported (a busy machine shows in the spread).
const REPEATS: usize = 5;

fn main() {
    // `FMU_BENCH_SECONDS` shortens the run (profiling under callgrind); the figures the issue
    // asks for are for 1 s.
    let simulated: f64 = std::env::var("FMU_BENCH_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let import = import();
    println!(
        "packed FMU {} through rust-fmi, {} Hz / {} mm sine, {} s simulated, median of {}",
        fmu_tests::fmu_path().display(),
        FREQUENCY,
        AMPLITUDE * 1e3,
        simulated,
        REPEATS
    );
    // The FMU's default tolerance, and the rig's tighter one set through fmi2SetupExperiment.
    for &(tolerance, label) in &[(None, "default"), (Some(1e-6), "set")] {
        for &h in &[1e-5, 1e-4] {
            let n = (simulated / h).round() as usize;
            // The host's inputs, computed before the clock starts: the time measured is the
            // FMU's and the importer's, not the benchmark's own sine.
            let inputs: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let (s, v) = sine(AMPLITUDE, FREQUENCY, k as f64 * h);
                    [s, v]
                })
                .collect();
            let mut per_step = Vec::with_capacity(REPEATS);
            let mut peak = 0.0;
            for rep in 0..REPEATS {
                let mut inst =
                    initialized_with_tolerance(&import, &format!("bench{}", rep), &[], tolerance);
                let mut force = [0.0];
                let started = Instant::now();
                let mut last_cycle_peak = f64::NEG_INFINITY;
                for (k, input) in inputs.iter().enumerate() {
                    let t = k as f64 * h;
                    inst.set_real(&[vr::PLUNGER_S, vr::PLUNGER_V], input)
                        .expect("fmi2SetReal");
                    inst.do_step(t, (k + 1) as f64 * h - t, true)
                        .expect("fmi2DoStep");
                    inst.get_real(&[vr::PLUNGER_F], &mut force)
                        .expect("fmi2GetReal");
                    if (k + 1) as f64 * h > simulated - 1.0 / FREQUENCY {
                        last_cycle_peak = f64::max(last_cycle_peak, force[0]);
                    }
                }
                per_step.push(started.elapsed().as_secs_f64() / n as f64);
                peak = last_cycle_peak;
                Common::terminate(&mut inst).expect("fmi2Terminate");
            }
            per_step.sort_by(|a, b| a.partial_cmp(b).expect("finite times"));
            let median = per_step[REPEATS / 2];
            println!(
            "  tolerance {:e} ({}), step {:e} s: {} steps, {:.3} us per step (set + doStep + get; min {:.3}, max {:.3}), real-time factor {:.1}, peak force of the last cycle {:.1} N",
            tolerance.unwrap_or(DEFAULT_FMU_TOLERANCE),
            label,
            h,
            n,
            median * 1e6,
            per_step[0] * 1e6,
            per_step[REPEATS - 1] * 1e6,
            h / median,
            peak
        );
        }
    }
}
