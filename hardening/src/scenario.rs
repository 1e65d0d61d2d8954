//! Operating cases and the drivers the physical, soak, concurrency and rig-versus-FMU tests
//! share: an FMU instance driven by a sampled sinusoid, its outputs per step, per-cycle
//! peaks, and the process's resident memory.

use crate::host::{Fmu, OK, WARNING};
use hydraulic_tensioner::fmi2::types::fmi2Status;
use hydraulic_tensioner::model::Operating;
use hydraulic_tensioner::variables::{self, vr, Params, VarType};
use std::f64::consts::PI;

/// One operating case: sinusoidal stroke, operating point and parameter overrides (by FMI
/// name, so the cases survive renumbering and new parameters).
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Stroke amplitude (m).
    pub amplitude: f64,
    /// Frequency (Hz).
    pub frequency: f64,
    /// Absolute supply pressure (Pa).
    pub supply_p: f64,
    /// Oil temperature (K).
    pub temperature: f64,
    /// Parameters set before initialization, by name.
    pub params: Vec<(&'static str, f64)>,
}

impl Default for Case {
    /// The paper's baseline: 0.2 mm at 100 Hz, start values otherwise.
    fn default() -> Self {
        Case {
            amplitude: 0.2e-3,
            frequency: 100.0,
            supply_p: start(vr::SUPPLY_P),
            temperature: start(vr::OIL_T),
            params: Vec::new(),
        }
    }
}

fn start(r: u32) -> f64 {
    variables::by_vr(r).and_then(|v| v.start).expect("an input")
}

/// The output rows the scenario tests record: force, pressure, leakage, check-valve flow,
/// ball lift (value references of `variables`).
pub const OUTPUTS: [u32; 5] = [
    vr::PLUNGER_F,
    vr::CHAMBER_P,
    vr::LEAKAGE_Q,
    vr::CHECK_VALVE_Q,
    vr::CHECK_VALVE_X,
];

impl Case {
    /// A copy with one more parameter override.
    pub fn with(mut self, name: &'static str, value: f64) -> Self {
        self.params.push((name, value));
        self
    }

    /// The parameters of the case (start values plus the overrides).
    pub fn parameters(&self) -> Params {
        let mut p = Params::default();
        for &(name, value) in &self.params {
            p.set_by_name(name, value)
                .unwrap_or_else(|e| panic!("case parameter {}: {}", name, e));
        }
        p
    }

    /// The operating point of the case.
    pub fn operating(&self) -> Operating {
        Operating {
            supply_p: self.supply_p,
            temperature: self.temperature,
        }
    }

    /// A short label for messages.
    pub fn label(&self) -> String {
        let mut s = format!(
            "{:.3} mm {} Hz supply {:.3} MPa T {:.1} degC",
            self.amplitude * 1e3,
            self.frequency,
            self.supply_p * 1e-6,
            self.temperature - 273.15
        );
        for (n, v) in &self.params {
            s.push_str(&format!(" {}={:e}", n, v));
        }
        s
    }

    /// A new instance with the case's parameters and operating point, initialized at t = 0.
    pub fn instantiate(&self, name: &str) -> Fmu {
        let fmu = Fmu::new(name, false);
        for &(pname, value) in &self.params {
            let var = variables::by_name(pname).unwrap_or_else(|| panic!("no {}", pname));
            if var.ty == VarType::Boolean {
                fmu.set_bool_ok(var.vr, value != 0.0);
            } else {
                fmu.set_ok(var.vr, value);
            }
        }
        fmu.set_ok(vr::SUPPLY_P, self.supply_p);
        fmu.set_ok(vr::OIL_T, self.temperature);
        fmu.init();
        fmu
    }

    /// Stroke, velocity and acceleration at `t`.
    pub fn motion(&self, t: f64) -> (f64, f64, f64) {
        let w = 2.0 * PI * self.frequency;
        let (sin, cos) = (w * t).sin_cos();
        (
            self.amplitude * sin,
            self.amplitude * w * cos,
            -self.amplitude * w * w * sin,
        )
    }
}

/// Drives an instance with a case's sinusoid on the importer's grid `t_k = k h`.
pub struct Driver<'a> {
    /// The instance.
    pub fmu: &'a Fmu,
    /// The case.
    pub case: &'a Case,
    /// Communication step (s).
    pub h: f64,
    /// Also pass `d(plunger.v)/dt` for every step (second-order input).
    pub acceleration: bool,
    /// Next step index.
    pub k: u64,
    /// Steps that returned `fmi2Warning`.
    pub warnings: u64,
}

impl<'a> Driver<'a> {
    /// A driver at step 0.
    pub fn new(fmu: &'a Fmu, case: &'a Case, h: f64) -> Self {
        Driver {
            fmu,
            case,
            h,
            acceleration: true,
            k: 0,
            warnings: 0,
        }
    }

    /// One communication step; the outputs after it, or the failing status with the last
    /// message.
    pub fn step(&mut self) -> Result<[f64; 5], (fmi2Status, String)> {
        let t = self.k as f64 * self.h;
        let (s, v, a) = self.case.motion(t);
        let status = self.fmu.set(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v]);
        if status != OK {
            return Err((status, self.fmu.last_text()));
        }
        if self.acceleration {
            let status = self.fmu.set_acceleration(a);
            if status != OK {
                return Err((status, self.fmu.last_text()));
            }
        }
        let status = self.fmu.step(t, self.h);
        if status == WARNING {
            self.warnings += 1;
        } else if status != OK {
            return Err((status, self.fmu.last_text()));
        }
        self.k += 1;
        let (status, values) = self.fmu.get_all(&OUTPUTS);
        if status != OK {
            return Err((status, self.fmu.last_text()));
        }
        let mut row = [0.0; 5];
        row.copy_from_slice(&values);
        Ok(row)
    }

    /// `n` steps, calling `each` with every row.
    pub fn run<G: FnMut(u64, &[f64; 5])>(
        &mut self,
        n: u64,
        mut each: G,
    ) -> Result<(), (fmi2Status, String)> {
        for _ in 0..n {
            let row = self.step()?;
            each(self.k - 1, &row);
        }
        Ok(())
    }
}

/// Per-cycle extremes of a driven run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CyclePeaks {
    /// Largest force (N).
    pub peak_force: f64,
    /// Largest chamber pressure (Pa).
    pub peak_pressure: f64,
    /// Smallest chamber pressure (Pa).
    pub min_pressure: f64,
}

impl CyclePeaks {
    /// Nothing seen yet.
    pub fn empty() -> Self {
        CyclePeaks {
            peak_force: f64::NEG_INFINITY,
            peak_pressure: f64::NEG_INFINITY,
            min_pressure: f64::INFINITY,
        }
    }

    /// Includes one output row.
    pub fn include(&mut self, row: &[f64; 5]) {
        self.peak_force = self.peak_force.max(row[0]);
        self.peak_pressure = self.peak_pressure.max(row[1]);
        self.min_pressure = self.min_pressure.min(row[1]);
    }
}

/// Resident set size of this process (kB), from /proc (0 where unavailable).
pub fn rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|n| n.parse().ok())
        })
        .unwrap_or(0)
}

/// Whether the tests run in an optimized build: the heavy ones scale down otherwise so that a
/// plain `cargo test --workspace` stays quick (`cargo test --release -p tensioner-hardening`
/// runs the full quick versions).
pub fn optimized() -> bool {
    !cfg!(debug_assertions)
}

/// Whether the heavy tests run their short versions: debug builds, or under memcheck
/// (`HARDENING_SHORT_STEPS`, set by scripts/valgrind.sh).
pub fn short() -> bool {
    !optimized() || std::env::var_os("HARDENING_SHORT_STEPS").is_some()
}

/// FNV-1a over the bit patterns of output rows: equal hashes of two runs mean bit-identical
/// outputs (with overwhelming probability).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowHash(pub u64);

impl Default for RowHash {
    fn default() -> Self {
        RowHash(0xcbf2_9ce4_8422_2325)
    }
}

impl RowHash {
    /// Adds one row.
    pub fn add(&mut self, row: &[f64; 5]) {
        for x in row {
            for b in x.to_bits().to_le_bytes() {
                self.0 ^= b as u64;
                self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
}

/// What a soak run measured.
#[derive(Clone, Debug, Default)]
pub struct SoakReport {
    /// Communication steps done.
    pub steps: u64,
    /// Simulated time (s).
    pub simulated: f64,
    /// Wall time (s).
    pub wall: f64,
    /// Resident memory (kB) after the first reporting interval and at the end.
    pub rss_first_kb: u64,
    /// ... at the end.
    pub rss_last_kb: u64,
    /// Largest resident memory seen (kB).
    pub rss_max_kb: u64,
    /// Peak force of the reference cycle (N): the first after the settling time.
    pub reference_peak: f64,
    /// Largest relative deviation of a later cycle's peak force from the reference.
    pub max_drift: f64,
    /// Cycles compared.
    pub cycles: u64,
    /// Times the split instance was saved, serialized, freed and restored into a new one.
    pub splits: u64,
    /// Whether the split run stayed bit-identical to the continuous one at every step.
    pub split_identical: bool,
    /// Hash of the continuous run's outputs.
    pub hash: u64,
}

impl SoakReport {
    /// Everything measured, on one line.
    pub fn summary(&self) -> String {
        format!(
            "{} steps, {} s simulated in {:.1} s; rss first {} kB last {} kB max {} kB; reference peak force {:.6} N, max drift over {} cycles {:.3e}; {} splits, identical {}; hash {:016x}",
            self.steps,
            self.simulated,
            self.wall,
            self.rss_first_kb,
            self.rss_last_kb,
            self.rss_max_kb,
            self.reference_peak,
            self.cycles,
            self.max_drift,
            self.splits,
            self.split_identical,
            self.hash
        )
    }
}

/// Runs the baseline case for `seconds` of simulated time at communication step `h`; with
/// `split_mean` = `Some(n)` a second instance runs in lockstep and is, at pseudo-random
/// points about every `n` steps, saved, serialized, freed and deserialized into a new
/// instance; its outputs must equal the continuous run's at every step. `report` gets the
/// report every `report_every` simulated seconds.
pub fn soak<G: FnMut(&SoakReport)>(
    seconds: f64,
    h: f64,
    split_mean: Option<u64>,
    report_every: f64,
    mut report: G,
) -> SoakReport {
    let case = Case::default();
    let started = std::time::Instant::now();
    let fmu = case.instantiate("soak");
    let mut split = split_mean.map(|_| case.instantiate("split"));
    let n = (seconds / h).round() as u64;
    let per_cycle = (1.0 / case.frequency / h).round() as u64;
    let settle_cycles = 10;
    let report_steps = ((report_every / h).round() as u64).max(1);
    let mut r = SoakReport {
        split_identical: true,
        ..SoakReport::default()
    };
    let mut hash = RowHash::default();
    let mut cycle = CyclePeaks::empty();
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next_split = split_mean.map_or(u64::MAX, |m| 1 + m / 2);
    let mut driver = Driver::new(&fmu, &case, h);
    for k in 0..n {
        let row = driver
            .step()
            .unwrap_or_else(|e| panic!("soak step {}: {:?}", k, e));
        hash.add(&row);
        if let Some(other) = split.as_mut() {
            if k == next_split {
                *other = restore_into_new(other, &case);
                r.splits += 1;
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                let mean = split_mean.unwrap_or(1);
                next_split = k + 1 + seed % (2 * mean);
            }
            let mut d = Driver::new(other, &case, h);
            d.k = k;
            let again = d
                .step()
                .unwrap_or_else(|e| panic!("split step {}: {:?}", k, e));
            if again
                .iter()
                .zip(&row)
                .any(|(a, b)| a.to_bits() != b.to_bits())
            {
                r.split_identical = false;
                panic!(
                    "split run differs at step {} (after {} splits): {:?} vs {:?}",
                    k, r.splits, again, row
                );
            }
        }
        cycle.include(&row);
        if (k + 1) % per_cycle == 0 {
            let index = (k + 1) / per_cycle;
            if index == settle_cycles {
                r.reference_peak = cycle.peak_force;
            } else if index > settle_cycles {
                let d = (cycle.peak_force - r.reference_peak).abs() / r.reference_peak;
                r.max_drift = r.max_drift.max(d);
                r.cycles += 1;
            }
            cycle = CyclePeaks::empty();
        }
        if (k + 1) % report_steps == 0 {
            let rss = rss_kb();
            if r.rss_first_kb == 0 {
                r.rss_first_kb = rss;
            }
            r.rss_last_kb = rss;
            r.rss_max_kb = r.rss_max_kb.max(rss);
            r.steps = k + 1;
            r.simulated = (k + 1) as f64 * h;
            r.wall = started.elapsed().as_secs_f64();
            r.hash = hash.0;
            report(&r);
        }
    }
    r.steps = n;
    r.simulated = n as f64 * h;
    r.wall = started.elapsed().as_secs_f64();
    r.hash = hash.0;
    r.rss_last_kb = rss_kb();
    r
}

/// Saves `fmu`'s state, serializes it, frees the instance and restores the bytes into a new
/// instance (what an importer does to checkpoint a long run to disk).
pub fn restore_into_new(fmu: &Fmu, case: &Case) -> Fmu {
    let state = fmu.get_state();
    let bytes = fmu.serialize(&state);
    fmu.free_state(state);
    let fresh = Fmu::new("restored", false);
    let _ = case;
    let (status, restored) = fresh.deserialize(&bytes);
    assert_eq!(status, OK, "{}", fresh.last_text());
    let restored = restored.expect("a state");
    assert_eq!(fresh.set_state(&restored), OK, "{}", fresh.last_text());
    fresh.free_state(restored);
    fresh
}
