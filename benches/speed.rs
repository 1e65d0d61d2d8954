//! Speed of the library: the baseline case to periodic steady state, all paper cases, a long
//! run's memory, and the SciPy (LSODA) peer of `benches/scipy_peer.py` side by side.
//!
//! `cargo bench --bench speed` (add `-- --long-seconds 3600` for the one-hour soak, or
//! `-- --co-simulation-only` for the FMU-style stepping table alone). The peer
//! runs with the Python given in `PEER_PYTHON`, else `tests/fmpy/.venv/bin/python`, else
//! `python3`; it needs numpy and scipy and is skipped, with a message, without them.

use hydraulic_tensioner::model::{Excitation, Operating};
use hydraulic_tensioner::paper;
use hydraulic_tensioner::rig::{self, RigSettings};
use hydraulic_tensioner::variables::PARAMETERS;
use hydraulic_tensioner::{Params, Simulation};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn rss_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn baseline() -> Operating {
    Operating {
        supply_p: 501_325.0,
        temperature: 373.15,
    }
}

fn main() {
    let long_seconds: f64 = std::env::args()
        .skip_while(|a| a != "--long-seconds")
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(60.0);
    let params = Params::default();
    let settings = RigSettings::default();
    if std::env::args().any(|a| a == "--co-simulation-only") {
        co_simulation_table(&params);
        return;
    }

    // 1. Baseline to periodic steady state.
    let mut times = Vec::new();
    let mut result = None;
    for _ in 0..300 {
        let t = Instant::now();
        let r = rig::run(&params, baseline(), &settings).expect("baseline runs");
        times.push(t.elapsed().as_secs_f64());
        result = Some(r);
    }
    let r = result.unwrap();
    let t_base = median(times.clone());
    let reference = rig::run(
        &params,
        baseline(),
        &RigSettings {
            solver_tolerance: 1e-10,
            ..settings
        },
    )
    .unwrap();
    let err =
        (r.metrics.peak_force - reference.metrics.peak_force).abs() / reference.metrics.peak_force;
    println!(
        "baseline (100 Hz, 0.2 mm, 0.035 mm gap, 100 degC, 0.1 % air), rtol {:e}:",
        settings.solver_tolerance
    );
    println!(
        "  wall time to periodic steady state: median {:.3} ms, min {:.3} ms over {} runs",
        t_base * 1e3,
        times.iter().cloned().fold(f64::INFINITY, f64::min) * 1e3,
        times.len()
    );
    println!(
        "  cycles {}, steps {}, rejected {}, RHS evaluations {}, Jacobians {}, events {}",
        r.cycles,
        r.stats.steps,
        r.stats.rejected,
        r.stats.rhs_evals,
        r.stats.jacobian_evals,
        r.stats.events
    );
    println!(
        "  peak force {:.4} N; reference (rtol 1e-10) {:.4} N; relative error {:.2e}",
        r.metrics.peak_force, reference.metrics.peak_force, err
    );

    // 2. All paper cases, one core.
    let cases = paper::published_cases();
    let mut runs = Vec::new();
    let mut steps = 0;
    let mut rhs = 0;
    let mut jac = 0;
    for i in 0..20 {
        let t = Instant::now();
        for c in &cases {
            let (p, op, s) = paper::setup(&params, &c.conditions).unwrap();
            let res = rig::run(&p, op, &s).unwrap();
            if i == 0 {
                steps += res.stats.steps;
                rhs += res.stats.rhs_evals;
                jac += res.stats.jacobian_evals;
            }
        }
        runs.push(t.elapsed().as_secs_f64());
    }
    println!(
        "all {} paper cases: median {:.2} ms (one core); steps {}, RHS {}, Jacobians {}",
        cases.len(),
        median(runs) * 1e3,
        steps,
        rhs,
        jac
    );

    // 3. Long run: memory stays flat.
    let mut sim = Simulation::new(
        &params,
        baseline(),
        Excitation::Sine {
            amplitude: 0.2e-3,
            omega: 2.0 * PI * 100.0,
        },
        0.0,
        settings.solver_tolerance,
    )
    .unwrap();
    sim.set_max_step(0.01 / settings.min_steps_per_cycle);
    let rss0 = rss_kib();
    let t = Instant::now();
    let mut rss_mid = None;
    let chunks = 100;
    for k in 1..=chunks {
        sim.advance_to(long_seconds * k as f64 / chunks as f64)
            .unwrap();
        if k == chunks / 10 {
            rss_mid = rss_kib();
        }
    }
    println!(
        "long run: {} s simulated in {:.2} s wall ({} steps); RSS {:?} KiB at 10 %, {:?} KiB at the end",
        long_seconds,
        t.elapsed().as_secs_f64(),
        sim.stats().steps,
        rss_mid.or(rss0),
        rss_kib()
    );

    // 4. Co-simulation stepping as the FMU does it (in process, no importer).
    co_simulation_table(&params);

    // 5. SciPy peer, same equations, same parameters, same number of cycles; the Rust side
    //    at five tolerances, each against the cheapest peer run at least as accurate (the peer's
    //    tolerances span the same accuracies and beyond, so that every Rust run has a match).
    let reference_loop = loop_forces(&reference);
    let tolerances = [1e-3, 3e-4, 1e-4, 1e-5, settings.solver_tolerance];
    let runs: Vec<RigSettings> = tolerances
        .iter()
        .map(|&tol| RigSettings {
            solver_tolerance: tol,
            ..settings
        })
        .collect();
    // Fastest of 300 runs each, round-robin over the tolerances (as the peer does) so that a
    // slow spell of the machine cannot spoil one tolerance alone.
    let mut seconds = vec![f64::INFINITY; runs.len()];
    for _ in 0..300 {
        for (s, best) in runs.iter().zip(seconds.iter_mut()) {
            let t = Instant::now();
            rig::run(&params, baseline(), s).expect("baseline runs");
            *best = best.min(t.elapsed().as_secs_f64());
        }
    }
    let rust: Vec<Accuracy> = runs
        .iter()
        .zip(&seconds)
        .map(|(s, &seconds)| {
            let r = rig::run(&params, baseline(), s).expect("baseline runs");
            let (peak_error, loop_error) = accuracy(&loop_forces(&r), &reference_loop);
            Accuracy {
                rtol: s.solver_tolerance,
                seconds,
                peak_error,
                loop_error,
            }
        })
        .collect();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    scipy_peer(root, &params, r.cycles, &rust, &reference_loop);
}

/// One run's cost and accuracy against a tight-tolerance reference on the loop's sample grid.
#[derive(Clone, Copy, Debug)]
struct Accuracy {
    rtol: f64,
    /// Fastest wall time (s).
    seconds: f64,
    /// Relative error of the peak force over the last cycle's grid.
    peak_error: f64,
    /// Largest force error over the grid, relative to the peak.
    loop_error: f64,
}

/// The last cycle's force at the loop's sample times.
fn loop_forces(r: &rig::RigResult) -> Vec<f64> {
    r.loop_samples.iter().map(|s| s.force).collect()
}

/// `(peak error, loop error)` of `forces` against `reference` on the same grid (a missing or
/// non-finite sample counts as infinitely wrong).
fn accuracy(forces: &[f64], reference: &[f64]) -> (f64, f64) {
    let max = |v: &[f64]| v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let peak = max(reference);
    if forces.len() != reference.len() || forces.iter().any(|f| !f.is_finite()) {
        return (f64::INFINITY, f64::INFINITY);
    }
    let worst = forces
        .iter()
        .zip(reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    ((max(forces) - peak).abs() / peak, worst / peak)
}

/// Co-simulation stepping as the FMU does it (in process, no importer): the inputs of every
/// communication step as a straight line s0 + v0 tau, at two communication steps and four
/// tolerances, against a tight-tolerance run of the same inputs.
fn co_simulation_table(params: &Params) {
    println!("co-simulation in process (1 s of the baseline sine, inputs linear in each step):");
    for &h in &[1e-5, 1e-4] {
        let reference = co_simulation(params, h, 1e-10);
        for &rtol in &[1e-3, 1e-4, 1e-5, 1e-6] {
            let c = co_simulation(params, h, rtol);
            // Largest deviation over the last cycle, relative to the peak (force) or to the
            // supply pressure (pressure: its trough matters, not its peak).
            let (mut df, mut dp) = (0.0f64, 0.0f64);
            for (a, b) in c.last_cycle.iter().zip(&reference.last_cycle) {
                df = df.max((a.0 - b.0).abs() / reference.peak);
                dp = dp.max((a.1 - b.1).abs() / baseline().supply_p);
            }
            println!(
                "  step {:e} s, rtol {:e}: {:.3} us per step; per step {:.2} integrator steps, {:.2} rejected, {:.1} RHS; peak force {:.3} N; against rtol 1e-10: peak {:.1e}, force {:.1e} of the peak, pressure {:.1e} of the supply",
                h,
                rtol,
                c.wall_per_step * 1e6,
                c.steps,
                c.rejected,
                c.rhs,
                c.peak,
                (c.peak - reference.peak).abs() / reference.peak,
                df,
                dp
            );
        }
    }
}

/// Integrator work and result of one co-simulation run.
struct CoSim {
    wall_per_step: f64,
    steps: f64,
    rejected: f64,
    rhs: f64,
    peak: f64,
    /// Force and pressure at the communication points of the last cycle.
    last_cycle: Vec<(f64, f64)>,
}

/// One second of the baseline sine fed as the FMU receives it: the stroke and velocity at each
/// communication point, linear within the step (no input derivatives). Returns the work per
/// communication step and the peak force of the last cycle.
fn co_simulation(params: &Params, h: f64, rtol: f64) -> CoSim {
    let omega = 2.0 * PI * 100.0;
    let amplitude = 0.2e-3;
    let motion = |t: f64| {
        (
            amplitude * (omega * t).sin(),
            amplitude * omega * (omega * t).cos(),
        )
    };
    let line = |t0: f64, (s0, v0): (f64, f64)| Excitation::Polynomial {
        t0,
        s0,
        v0,
        a0: 0.0,
    };
    let mut sim = Simulation::new(params, baseline(), line(0.0, motion(0.0)), 0.0, rtol).unwrap();
    let n = (1.0 / h).round() as usize;
    let last_cycle = n - (0.01 / h).round() as usize;
    let mut peak = f64::NEG_INFINITY;
    let mut trace = Vec::with_capacity(n - last_cycle);
    let started = Instant::now();
    for k in 0..n {
        let t = k as f64 * h;
        sim.set_excitation(line(t, motion(t)));
        sim.advance_to((k + 1) as f64 * h).unwrap();
        let out = sim.outputs();
        if k >= last_cycle {
            peak = peak.max(out.force);
            trace.push((out.force, out.pressure));
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let st = sim.stats();
    let per = |x: u64| x as f64 / n as f64;
    CoSim {
        wall_per_step: wall / n as f64,
        steps: per(st.steps),
        rejected: per(st.rejected),
        rhs: per(st.rhs_evals),
        peak,
        last_cycle: trace,
    }
}

fn peer_python(root: &Path) -> PathBuf {
    if let Ok(p) = std::env::var("PEER_PYTHON") {
        return PathBuf::from(p);
    }
    let venv = root.join("tests/fmpy/.venv/bin/python");
    if venv.exists() {
        venv
    } else {
        PathBuf::from("python3")
    }
}

/// Runs the peer at a range of tolerances and prints, for each Rust run, the speed-up over
/// the cheapest peer run at least as accurate: over the whole loop, and at the peak alone.
fn scipy_peer(
    root: &Path,
    params: &Params,
    cycles: usize,
    rust: &[Accuracy],
    reference_loop: &[f64],
) {
    let mut json = serde_json::Map::new();
    for v in PARAMETERS {
        json.insert(v.name.into(), params.get(v.vr).unwrap().into());
    }
    let file = std::env::temp_dir().join(format!("tensioner-peer-{}.json", std::process::id()));
    std::fs::write(&file, serde_json::Value::Object(json).to_string()).unwrap();
    let python = peer_python(root);
    let out = Command::new(&python)
        .arg(root.join("benches/scipy_peer.py"))
        .arg(&file)
        // The fastest of 15 runs per tolerance, round-robin over the tolerances: Python's
        // timings here scatter by up to 2x.
        .args(["--cycles", &cycles.to_string(), "--repeat", "15"])
        .args(
            [
                "1e-3", "3e-4", "1e-4", "3e-5", "1e-5", "3e-6", "1e-6", "3e-7", "1e-7", "3e-8",
            ]
            .iter()
            .flat_map(|r| ["--rtol", r]),
        )
        .output();
    let _ = std::fs::remove_file(&file);
    let out = match out {
        Ok(o) if o.status.success() => o,
        Ok(o) => {
            println!(
                "SciPy peer skipped ({}): {}",
                python.display(),
                String::from_utf8_lossy(&o.stderr).trim()
            );
            return;
        }
        Err(e) => {
            println!("SciPy peer skipped ({}): {}", python.display(), e);
            return;
        }
    };
    println!(
        "SciPy peer (solve_ivp LSODA, {} cycles, same equations, fastest of 15 runs):",
        cycles
    );
    let mut peer = Vec::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let v: serde_json::Value = match serde_json::from_str(line) {
            Ok(v) => v,
            Err(_) => continue,
        };
        let forces: Vec<f64> = v["loop_force"]
            .as_array()
            .map(|a| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect())
            .unwrap_or_default();
        let (peak_error, loop_error) = accuracy(&forces, reference_loop);
        let run = Accuracy {
            rtol: v["rtol"].as_f64().unwrap_or(f64::NAN),
            seconds: v["seconds"].as_f64().unwrap_or(f64::NAN),
            peak_error,
            loop_error,
        };
        println!(
            "  rtol {:e}: {:.1} ms, {} RHS evaluations; force error over the loop {:.2e}, at the peak {:.2e}",
            run.rtol,
            run.seconds * 1e3,
            v["rhs_evals"],
            run.loop_error,
            run.peak_error
        );
        peer.push(run);
    }
    for r in rust {
        // Same accuracy: the cheapest peer run at least as accurate as the Rust run.
        let cheapest = |error: fn(&Accuracy) -> f64| {
            peer.iter()
                .filter(|p| error(p) <= error(r))
                .map(|p| p.seconds)
                .fold(None, |b: Option<f64>, x| Some(b.map_or(x, |b| b.min(x))))
        };
        let ratio = |best: Option<f64>| match best {
            Some(b) => format!("{:.0}x ({:.1} ms)", b / r.seconds, b * 1e3),
            None => "no peer run as accurate".to_string(),
        };
        println!(
            "  Rust rtol {:e}: fastest {:.3} ms, force error over the loop {:.2e}, at the peak {:.2e}; speed-up over the cheapest peer run as accurate over the loop {}, at the peak {}",
            r.rtol,
            r.seconds * 1e3,
            r.loop_error,
            r.peak_error,
            ratio(cheapest(|a| a.loop_error)),
            ratio(cheapest(|a| a.peak_error))
        );
    }
}
