//! The paper's published cases (`data/paper/reported-results.json`, built into the library) run with a parameter
//! set, in parallel.

use anyhow::{Context, Result};
use hydraulic_tensioner::paper::{self, CaseResult, ModelPeaks, PaperCase};
use hydraulic_tensioner::rig::{self, RigResult, RigSettings};
use hydraulic_tensioner::Params;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// The repository root (this crate lives in `tools/`).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .canonicalize()
        .expect("the repository root exists")
}

/// Indices of the distinct published numbers: the baseline's 1086.3 N is printed in four
/// figures (9-12) but is one number, so it counts once in a fit.
pub fn distinct(cases: &[PaperCase]) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    for (i, c) in cases.iter().enumerate() {
        let dup = out.iter().any(|&j| {
            cases[j].quantity == c.quantity
                && cases[j].conditions == c.conditions
                && cases[j].paper == c.paper
        });
        if !dup {
            out.push(i);
        }
    }
    out
}

/// Rig settings for identification and the report: tighter than the rig's defaults so that the
/// peaks are smooth functions of the parameters (finite-difference Jacobians).
pub fn precise(settings: RigSettings) -> RigSettings {
    RigSettings {
        solver_tolerance: 1e-8,
        periodic_tolerance: 1e-7,
        min_cycles: 4,
        max_cycles: 3000,
        ..settings
    }
}

/// One case with its full rig result.
pub struct Run {
    /// The comparison, in the file's units.
    pub result: CaseResult,
    /// The rig run (loop, metrics, history).
    pub rig: RigResult,
}

/// Runs one case with parameter set `base`.
pub fn run_one(base: &Params, case: &PaperCase) -> Result<Run> {
    let (params, operating, settings) = paper::setup(base, &case.conditions)?;
    let r = rig::run(&params, operating, &precise(settings))?;
    let model = ModelPeaks::from_rig(&r, params.ambient_p);
    let error = model.get(case.quantity) / case.paper - 1.0;
    Ok(Run {
        result: CaseResult {
            case: case.clone(),
            model,
            error,
        },
        rig: r,
    })
}

/// Runs every case of `cases` with `base`, in parallel, results in order.
pub fn run_all(base: &Params, cases: &[PaperCase]) -> Result<Vec<Run>> {
    cases
        .par_iter()
        .enumerate()
        .map(|(i, c)| run_one(base, c).with_context(|| format!("case {} (Fig. {})", i, c.figure)))
        .collect()
}
