//! `tensioner gap`: the leakage-gap design calculation of the paper's Section 2.8. The chain
//! allows a peak plunger force (Eq. (21), or given directly); the peak force at the given
//! excitation falls as the gap widens, so the smallest gap that keeps within the allowance is
//! found by bisection on `leakage.h` (on a log scale: the force goes roughly as 1/h^3).

use crate::args::GapArgs;
use crate::config::{GapConfig, Model};
use crate::format::{self, sig, OperatingJson, Pairs};
use crate::output::Output;
use anyhow::{anyhow, bail, Result};
use hydraulic_tensioner::model::force_boundary::allowable_plunger_force;
use hydraulic_tensioner::rig::{self, RigSettings};
use serde::Serialize;
use std::time::Instant;

/// The allowable peak plunger force and how it was obtained.
#[derive(Clone, Debug, PartialEq)]
pub struct Allowance {
    /// Force (N).
    pub force: f64,
    /// How it was obtained, in words.
    pub how: String,
}

/// From `--max-force`, or from the chain through Eq. (21).
pub fn allowance(a: &GapArgs) -> Result<Allowance> {
    let force = |f: f64, how: String| {
        if f.is_finite() && f > 0.0 {
            Ok(Allowance { force: f, how })
        } else {
            bail!("the allowable force must be positive, got {} N", f)
        }
    };
    if let Some(f) = a.max_force {
        return force(f, "given (--max-force)".into());
    }
    match (a.chain_tension, a.theta_deg, a.lt, a.l) {
        (Some(fs), Some(theta), Some(lt), Some(l)) => {
            if !(l > 0.0 && lt > 0.0) {
                bail!("--lt and --l must be positive lever arms (m)");
            }
            force(
                allowable_plunger_force(fs, theta.to_radians(), lt, l),
                format!(
                    "Eq. (21): 2 F_s L_t cos(theta) / L = 2 x {} N x {} m x cos({} deg) / {} m",
                    fs, lt, theta, l
                ),
            )
        }
        (None, None, None, None) => {
            bail!("give --max-force N, or --chain-tension N --theta-deg DEG --lt M --l M")
        }
        _ => bail!("Eq. (21) needs all of --chain-tension, --theta-deg, --lt and --l"),
    }
}

/// Result of the search.
#[derive(Clone, Debug, PartialEq)]
pub struct Search {
    /// The smallest gap found within the allowance (m).
    pub gap: f64,
    /// Peak force at that gap (N).
    pub peak: f64,
    /// Every run, `(gap, peak force)`, in the order run.
    pub runs: Vec<(f64, f64)>,
    /// The lower end of the range already keeps within the allowance: the answer may be smaller.
    pub at_lower_end: bool,
    /// Some run broke the assumption that the peak force falls as the gap widens.
    pub non_monotonic: bool,
}

/// Bisection (geometric) on `[lo, hi]` for the smallest gap with `peak(gap) <= allowed`,
/// until `hi / lo - 1 <= rel_tol`; `peak` must fall as the gap grows.
pub fn search(
    allowed: f64,
    mut lo: f64,
    mut hi: f64,
    rel_tol: f64,
    mut peak: impl FnMut(f64) -> Result<f64>,
) -> Result<Search> {
    if !(lo > 0.0 && hi > lo) {
        bail!("the gap range needs 0 < --gap-min < --gap-max");
    }
    if rel_tol.is_nan() || rel_tol <= 0.0 {
        bail!("--gap-tolerance must be positive");
    }
    let mut runs = Vec::new();
    let mut eval = |h: f64, runs: &mut Vec<(f64, f64)>| -> Result<f64> {
        let f = peak(h)?;
        runs.push((h, f));
        Ok(f)
    };
    let mut f_hi = eval(hi, &mut runs)?;
    if f_hi > allowed {
        bail!(
            "even the largest gap searched, {} mm, gives a peak force of {} N > the allowable {} N; raise --gap-max",
            sig(hi * 1e3, 4),
            sig(f_hi, 5),
            sig(allowed, 5)
        );
    }
    let f_lo = eval(lo, &mut runs)?;
    let at_lower_end = f_lo <= allowed;
    if at_lower_end {
        hi = lo;
        f_hi = f_lo;
    } else {
        while hi / lo - 1.0 > rel_tol {
            let mid = (lo * hi).sqrt();
            let f = eval(mid, &mut runs)?;
            if f <= allowed {
                hi = mid;
                f_hi = f;
            } else {
                lo = mid;
            }
        }
    }
    let mut sorted = runs.clone();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let non_monotonic = sorted.windows(2).any(|w| w[1].1 > w[0].1 * (1.0 + 1e-9));
    Ok(Search {
        gap: hi,
        peak: f_hi,
        runs,
        at_lower_end,
        non_monotonic,
    })
}

/// Runs `tensioner gap` up to its rendered output.
pub fn run(c: GapConfig) -> Result<Output> {
    let GapConfig {
        allowance,
        model,
        settings,
        ..
    } = &c;
    let start = Instant::now();
    let s = search(
        allowance.force,
        c.gap_min,
        c.gap_max,
        c.gap_tolerance,
        |h| {
            let mut p = model.set.params.clone();
            p.set_by_name("leakage.h", h)?;
            let r = rig::run(&p, model.operating, settings)
                .map_err(|e| anyhow!("leakage.h = {} m: {}", h, e))?;
            Ok(r.metrics.peak_force)
        },
    )?;
    let elapsed = start.elapsed().as_secs_f64();
    Ok(Output::text(if c.json {
        format::json_text(&json_value(allowance, &s, model, settings))
    } else {
        format!(
            "{}search: {} runs in {:.2} s\n",
            table(&s, &c),
            s.runs.len(),
            elapsed
        )
    }))
}

/// The human-readable answer.
pub fn table(s: &Search, c: &GapConfig) -> String {
    let (al, model, settings) = (&c.allowance, &c.model, &c.settings);
    let mut out = format!(
        "tensioner gap: {}\nexcitation       {}\noperating point  {}\n\n",
        model.label(),
        format::describe_excitation(settings),
        format::describe_operating(&model.operating, model.set.params.ambient_p)
    );
    out += &format!(
        "allowable plunger force  {} N   ({})\n",
        sig(al.force, 5),
        al.how
    );
    out += &format!(
        "smallest gap             {} mm   (leakage.h = {:.4e} m)\n",
        sig(s.gap * 1e3, 4),
        s.gap
    );
    out += &format!(
        "peak force at that gap   {} N   (margin {} N)\n",
        sig(s.peak, 5),
        sig(al.force - s.peak, 4)
    );
    if s.at_lower_end {
        out += &format!(
            "note: the smallest gap searched ({} mm) already keeps within the allowance; lower --gap-min to search further\n",
            sig(c.gap_min * 1e3, 4)
        );
    } else {
        out += &format!(
            "bracket                  {} .. {} mm, to {} relative\n",
            sig(c.gap_min * 1e3, 3),
            sig(c.gap_max * 1e3, 3),
            c.gap_tolerance
        );
    }
    if s.non_monotonic {
        out += "warning: the peak force did not fall monotonically with the gap; the bisection may have missed a smaller gap\n";
    }
    out
}

/// JSON: the allowance, the gap (m and mm), the peak force there and every run.
#[derive(Serialize)]
pub struct GapJson<'a> {
    pub allowable_force: f64,
    pub allowable_force_from: &'a str,
    pub gap: f64,
    pub gap_mm: f64,
    pub peak_force: f64,
    pub at_lower_end: bool,
    pub non_monotonic: bool,
    pub runs: Vec<Pairs<&'static str, f64>>,
    pub settings: &'a RigSettings,
    pub operating: OperatingJson,
    pub params_file: Option<String>,
}

/// The JSON shape of a search.
pub fn json_value<'a>(
    al: &'a Allowance,
    s: &Search,
    model: &Model,
    settings: &'a RigSettings,
) -> GapJson<'a> {
    GapJson {
        allowable_force: al.force,
        allowable_force_from: &al.how,
        gap: s.gap,
        gap_mm: s.gap * 1e3,
        peak_force: s.peak,
        at_lower_end: s.at_lower_end,
        non_monotonic: s.non_monotonic,
        runs: s
            .runs
            .iter()
            .map(|&(h, f)| Pairs(vec![("gap", h), ("peak_force", f)]))
            .collect(),
        settings,
        operating: (&model.operating).into(),
        params_file: model.path.as_ref().map(|p| p.display().to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stand-in for the model: force falling as 1/h^3, like the laminar leakage.
    fn model_force(h: f64) -> Result<f64> {
        Ok(1086.3 * (35e-6 / h).powi(3))
    }

    #[test]
    fn finds_the_smallest_admissible_gap() {
        let s = search(2000.0, 5e-6, 2e-4, 1e-4, model_force).unwrap();
        let exact = 35e-6 * (1086.3f64 / 2000.0).cbrt();
        assert!(
            s.gap >= exact && s.gap / exact - 1.0 < 1e-4,
            "{} vs {}",
            s.gap,
            exact
        );
        assert!(s.peak <= 2000.0);
        assert!(!s.at_lower_end && !s.non_monotonic);
        // About log2(ln(40) / 1e-4) + 2 runs.
        assert!(s.runs.len() < 20, "{}", s.runs.len());
    }

    #[test]
    fn ends_of_the_range() {
        let e = search(1.0, 5e-6, 2e-4, 1e-3, model_force).unwrap_err();
        assert!(e.to_string().contains("raise --gap-max"), "{}", e);
        let s = search(1e9, 5e-6, 2e-4, 1e-3, model_force).unwrap();
        assert!(s.at_lower_end && s.gap == 5e-6);
        assert!(search(1.0, 2e-4, 5e-6, 1e-3, model_force).is_err());
    }

    #[test]
    fn flags_a_force_that_does_not_fall() {
        let bumpy = |h: f64| {
            Ok(if (20e-6..30e-6).contains(&h) {
                100.0
            } else {
                model_force(h)?
            })
        };
        let s = search(1500.0, 5e-6, 2e-4, 1e-3, bumpy).unwrap();
        assert!(s.non_monotonic);
    }

    #[test]
    fn allowance_from_eq_21() {
        let mut a = crate::args::GapArgs {
            max_force: None,
            chain_tension: Some(1500.0),
            theta_deg: Some(10.0),
            lt: Some(0.12),
            l: Some(0.15),
            gap_min: 5e-6,
            gap_max: 2e-4,
            gap_tolerance: 1e-3,
            model: crate::args::ModelArgs {
                params: None,
                supply_p: None,
                temperature: None,
                temperature_c: None,
            },
            experiment: crate::args::ExperimentArgs {
                amplitude: None,
                amplitude_mm: None,
                frequency: None,
                tolerance: None,
                periodic_tolerance: None,
                min_cycles: None,
                max_cycles: None,
                samples_per_cycle: None,
                min_steps_per_cycle: None,
                max_steps: None,
            },
            json: false,
        };
        assert!((allowance(&a).unwrap().force - 2363.54).abs() < 0.01);
        a.l = None;
        assert!(allowance(&a).unwrap_err().to_string().contains("needs all"));
        a.max_force = Some(800.0);
        assert_eq!(allowance(&a).unwrap().force, 800.0);
    }
}
