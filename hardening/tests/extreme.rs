//! Extreme but legal operation through the C API at 1e-5 s communication steps: no NaN, no
//! negative pressure, no failed or stalled step; leaving the model's validity range is an
//! `fmi2Warning` with a message, once per reason.
//!
//! The grid: amplitude 0.05 / 0.2 / 1 mm x frequency 10 / 100 / 1000 Hz x supply 0 / 0.5 /
//! 1 MPa absolute x air 0 / 0.1 / 10 % x oil at -30 / 100 / 150 degC x gap 0.005 / 0.035 /
//! 0.1 mm: 729 cases, two cycles each (all of them in release builds; in debug builds every
//! 17th). Plus engine start (dry supply, air-rich oil, then the pump comes up), stroke
//! reversals inside one communication step and sudden steps in every input.

use hydraulic_tensioner::variables::vr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use tensioner_hardening::host::{Fmu, ERROR, OK, WARNING};
use tensioner_hardening::scenario::{optimized, Case, CyclePeaks, Driver};

const H: f64 = 1e-5;

/// What one case did.
#[derive(Debug)]
struct Outcome {
    label: String,
    peaks: CyclePeaks,
    warnings: Vec<String>,
    steps: u64,
    integrator_steps: u64,
    max_integrator_steps_per_step: u64,
}

fn check_row(label: &str, k: u64, row: &[f64; 5]) {
    assert!(
        row.iter().all(|x| x.is_finite()),
        "{}: step {}: non-finite output {:?}",
        label,
        k,
        row
    );
    assert!(
        row[1] > 0.0,
        "{}: step {}: chamber.p = {}",
        label,
        k,
        row[1]
    );
    assert!(row[4] >= 0.0, "{}: step {}: ball lift {}", label, k, row[4]);
}

/// The reason of a validity warning (src/fmi2/validity.rs).
fn kind(w: &str) -> &'static str {
    if w.contains("oil model") {
        "high pressure"
    } else if w.contains("cavitates") {
        "cavitation"
    } else if w.contains("ASTM D341") {
        "viscosity"
    } else if w.contains("turbulent") {
        "turbulent leakage"
    } else {
        "other"
    }
}

/// Warning texts of `fmu`, each reason at most once.
fn warnings_once(label: &str, fmu: &Fmu) -> Vec<String> {
    let warnings: Vec<String> = fmu
        .messages()
        .into_iter()
        .filter(|m| m.status == WARNING)
        .map(|m| m.text)
        .collect();
    let mut kinds: Vec<String> = warnings.iter().map(|w| kind(w).to_string()).collect();
    let n = kinds.len();
    kinds.sort();
    kinds.dedup();
    assert_eq!(
        kinds.len(),
        n,
        "{}: a warning repeated: {:?}",
        label,
        warnings
    );
    for m in fmu.messages() {
        assert!(m.status == WARNING, "{}: unexpected message {:?}", label, m);
    }
    warnings
}

fn run_case(case: &Case, cycles: f64) -> Outcome {
    let label = case.label();
    let fmu = case.instantiate("extreme");
    let mut driver = Driver::new(&fmu, case, H);
    let n = (cycles / case.frequency / H).round() as u64;
    let mut peaks = CyclePeaks::empty();
    let mut max_work = 0;
    let mut last_work = 0;
    for k in 0..n {
        let row = driver
            .step()
            .unwrap_or_else(|(s, m)| panic!("{}: step {}: {:?} {}", label, k, s, m));
        check_row(&label, k, &row);
        peaks.include(&row);
        let stats = fmu.instance().integrator_stats().unwrap();
        let work = stats.steps + stats.rejected;
        max_work = max_work.max(work - last_work);
        last_work = work;
    }
    let warnings = warnings_once(&label, &fmu);
    let stats = fmu.instance().integrator_stats().unwrap();
    Outcome {
        label,
        peaks,
        warnings,
        steps: n,
        integrator_steps: stats.steps,
        max_integrator_steps_per_step: max_work,
    }
}

fn grid() -> Vec<Case> {
    let mut cases = Vec::new();
    for &amplitude in &[0.05e-3, 0.2e-3, 1e-3] {
        for &frequency in &[10.0, 100.0, 1000.0] {
            // 1 kPa: the lowest admissible (a drained supply line).
            for &supply_p in &[1.0e3, 0.5e6, 1.0e6] {
                for &air in &[0.0, 0.001, 0.1] {
                    for &celsius in &[-30.0, 100.0, 150.0] {
                        for &gap in &[5e-6, 35e-6, 100e-6] {
                            cases.push(Case {
                                amplitude,
                                frequency,
                                supply_p,
                                temperature: celsius + 273.15,
                                params: vec![("leakage.h", gap), ("oil.airContent", air)],
                            });
                        }
                    }
                }
            }
        }
    }
    cases
}

#[test]
fn extreme_operation_grid_stays_finite_positive_and_warns_once() {
    let started = std::time::Instant::now();
    let all = grid();
    let cases: Vec<Case> = if optimized() {
        all
    } else {
        all.into_iter().step_by(17).collect()
    };
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let case = match cases.get(i) {
                    Some(c) => c,
                    None => break,
                };
                let outcome = run_case(case, 2.0);
                results.lock().unwrap().push(outcome);
            });
        }
    });
    let results = results.into_inner().unwrap();
    assert_eq!(results.len(), cases.len());
    let warned = results.iter().filter(|r| !r.warnings.is_empty()).count();
    let mut reasons: Vec<(String, usize)> = Vec::new();
    for r in &results {
        for w in &r.warnings {
            let kind = kind(w).to_string();
            match reasons.iter_mut().find(|(k, _)| *k == kind) {
                Some(e) => e.1 += 1,
                None => reasons.push((kind, 1)),
            }
        }
    }
    let p_min = results
        .iter()
        .map(|r| r.peaks.min_pressure)
        .fold(f64::INFINITY, f64::min);
    let p_max = results
        .iter()
        .map(|r| r.peaks.peak_pressure)
        .fold(0.0, f64::max);
    let f_max = results
        .iter()
        .map(|r| r.peaks.peak_force)
        .fold(0.0, f64::max);
    let steps: u64 = results.iter().map(|r| r.steps).sum();
    let work: u64 = results.iter().map(|r| r.integrator_steps).sum();
    let worst = results
        .iter()
        .max_by_key(|r| r.max_integrator_steps_per_step)
        .unwrap();
    eprintln!(
        "extreme grid: {} cases, {} doSteps ({} integrator steps), in {:.1?}; all finite, chamber.p in [{:.3e}, {:.3e}] Pa, peak force {:.0} N; {} cases warned: {:?}; most integrator steps in one doStep: {} ({})",
        results.len(),
        steps,
        work,
        started.elapsed(),
        p_min,
        p_max,
        f_max,
        warned,
        reasons,
        worst.max_integrator_steps_per_step,
        worst.label
    );
    // A stalled integrator would show as thousands of steps inside one 1e-5 s step.
    assert!(worst.max_integrator_steps_per_step < 2000, "{:?}", worst);
    if optimized() {
        // The corners beyond the model's range are reported.
        assert!(
            reasons.iter().any(|(k, _)| k == "high pressure"),
            "{:?}",
            reasons
        );
    }
}

#[test]
fn large_fast_stroke_beyond_the_oil_model_warns_once_and_goes_on() {
    let case = Case {
        amplitude: 1e-3,
        frequency: 1000.0,
        ..Case::default()
    }
    .with("leakage.h", 5e-6);
    let fmu = case.instantiate("warn");
    let mut driver = Driver::new(&fmu, &case, H);
    let mut statuses = Vec::new();
    for k in 0..1000 {
        let before = driver.warnings;
        let row = driver
            .step()
            .unwrap_or_else(|e| panic!("step {}: {:?}", k, e));
        check_row("1 mm 1 kHz 5 um", k, &row);
        statuses.push(driver.warnings > before);
    }
    let warnings = warnings_once("1 mm 1 kHz 5 um", &fmu);
    assert!(!warnings.is_empty());
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("chamber.p") && w.contains("oil model")),
        "{:?}",
        warnings
    );
    assert!(warnings
        .iter()
        .all(|w| w.starts_with("fmi2DoStep: at t = ")));
    // One fmi2Warning per reason, every other step fmi2OK.
    assert_eq!(
        statuses.iter().filter(|&&w| w).count(),
        warnings.len().min(statuses.len())
    );
    // After a reset the warnings come again: the instance is as new.
    assert_eq!(fmu.reset(), OK);
    fmu.recorder.clear();
    for &(name, value) in &case.params {
        fmu.set_ok(
            hydraulic_tensioner::variables::by_name(name).unwrap().vr,
            value,
        );
    }
    fmu.init();
    let mut driver = Driver::new(&fmu, &case, H);
    driver.run(1000, |_, _| {}).unwrap();
    assert_eq!(warnings_once("after reset", &fmu).len(), warnings.len());
}

#[test]
fn engine_start_with_dry_supply_and_air_rich_oil() {
    // Empty chamber (supply at the lowest admissible 1 kPa absolute), 10 % air, cold oil; the pump comes up to
    // 0.5 MPa after 50 ms, the oil warms up in steps.
    let case = Case {
        amplitude: 0.5e-3,
        frequency: 100.0,
        supply_p: 1.0e3,
        temperature: 243.15,
        ..Case::default()
    }
    .with("oil.airContent", 0.1);
    let fmu = case.instantiate("start");
    let mut driver = Driver::new(&fmu, &case, H);
    let n = if optimized() { 30_000 } else { 3_000 };
    for k in 0..n {
        if k == n / 6 {
            fmu.set_ok(vr::SUPPLY_P, 0.6e6);
        }
        if k % (n / 6) == 0 && k > 0 {
            let t = 243.15 + 30.0 * (k / (n / 6)) as f64;
            fmu.set_ok(vr::OIL_T, t.min(423.15));
        }
        let row = driver
            .step()
            .unwrap_or_else(|e| panic!("step {}: {:?}", k, e));
        check_row("engine start", k, &row);
    }
    warnings_once("engine start", &fmu);
    assert!(fmu.get(vr::CHAMBER_P) > 0.0);
}

#[test]
fn stroke_reversal_within_one_communication_step() {
    // 1 kHz with steps of 0.1 ms (and 0.25 ms): the second-order input polynomial reverses
    // inside most steps.
    for &h in &[1e-4, 2.5e-4] {
        let case = Case {
            amplitude: 1e-3,
            frequency: 1000.0,
            ..Case::default()
        };
        let fmu = case.instantiate("reversal");
        let mut driver = Driver::new(&fmu, &case, h);
        let n = (0.05 / h) as u64;
        for k in 0..n {
            let row = driver
                .step()
                .unwrap_or_else(|e| panic!("h {} step {}: {:?}", h, k, e));
            check_row("reversal", k, &row);
        }
        warnings_once("reversal", &fmu);
    }
}

#[test]
fn sudden_steps_in_every_input() {
    // A deterministic walk of jumps: stroke, velocity, supply pressure and temperature jump
    // between communication steps, each followed by a few steps at 1e-5 s.
    let fmu = Fmu::new("jumps", false);
    fmu.init();
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = |lo: f64, hi: f64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        lo + (hi - lo) * (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut t = 0.0;
    let jumps = if optimized() { 400 } else { 60 };
    let mut refused = 0;
    for j in 0..jumps {
        let s = next(-1e-3, 1e-3);
        let v = next(-5.0, 5.0);
        let p = next(1.0e3, 1.0e6);
        let temp = next(243.15, 423.15);
        assert_eq!(
            fmu.set(
                &[vr::PLUNGER_S, vr::PLUNGER_V, vr::SUPPLY_P, vr::OIL_T],
                &[s, v, p, temp]
            ),
            OK,
            "{}",
            fmu.last_text()
        );
        for _ in 0..20 {
            let status = fmu.step(t, H);
            if status == ERROR {
                // Only a held motion that would crush the chamber may be refused.
                assert!(
                    fmu.last_text().contains("chamber volume"),
                    "{}",
                    fmu.last_text()
                );
                refused += 1;
                assert_eq!(fmu.set(&[vr::PLUNGER_V], &[0.0]), OK);
                continue;
            }
            assert!(
                status == OK || status == WARNING,
                "jump {}: {:?}",
                j,
                status
            );
            t += H;
            let (status, values) = fmu.get_all(&tensioner_hardening::scenario::OUTPUTS);
            assert_eq!(status, OK);
            let mut row = [0.0; 5];
            row.copy_from_slice(&values);
            check_row("jumps", j, &row);
        }
    }
    eprintln!(
        "sudden steps: {} jumps, {} steps refused (chamber volume)",
        jumps, refused
    );
}
