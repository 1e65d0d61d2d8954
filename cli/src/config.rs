//! From arguments to checked values: the parameter set, the operating point, the rig settings
//! and the output destinations. Everything that can be refused is refused here, before any
//! experiment runs.

use crate::args::{ExperimentArgs, ModelArgs, NumericsArgs};
use anyhow::{anyhow, bail, Context, Result};
use hydraulic_tensioner::model::oil::CELSIUS;
use hydraulic_tensioner::model::Operating;
use hydraulic_tensioner::param_file::{start_operating, ParamSet};
use hydraulic_tensioner::rig::{self, RigSettings};
use hydraulic_tensioner::simulation::check_operating;
use std::path::{Path, PathBuf};

/// Where the parameters came from.
#[derive(Clone, Debug)]
pub struct Model {
    /// The parameter set (defaults completed).
    pub set: ParamSet,
    /// The file, if one was given.
    pub path: Option<PathBuf>,
    /// The operating point: flags, else the file's, else the start values.
    pub operating: Operating,
}

impl Model {
    /// "FMU start values" or the file's path, for headings.
    pub fn label(&self) -> String {
        match &self.path {
            Some(p) => p.display().to_string(),
            None => "FMU start values".into(),
        }
    }
}

/// Reads and checks a parameter file; `None` gives the FMU start values.
pub fn load_set(path: Option<&Path>) -> Result<ParamSet> {
    let path = match path {
        Some(p) => p,
        None => return Ok(ParamSet::table1()),
    };
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    ParamSet::from_json(&text).map_err(|e| anyhow!("{}: {}", path.display(), e))
}

/// The parameter set and operating point of the experiment commands.
pub fn model(a: &ModelArgs) -> Result<Model> {
    let set = load_set(a.params.as_deref())?;
    let mut operating = set.operating(start_operating());
    if let Some(p) = a.supply_p {
        operating.supply_p = p;
    }
    if let Some(t) = a.temperature {
        operating.temperature = t;
    }
    if let Some(c) = a.temperature_c {
        operating.temperature = c + CELSIUS;
    }
    check_operating(&operating).map_err(|e| anyhow!("operating point: {}", e))?;
    Ok(Model {
        set,
        path: a.params.clone(),
        operating,
    })
}

/// Rig settings: the defaults (the paper's 0.2 mm at 100 Hz) with the flags applied.
pub fn settings(a: &ExperimentArgs) -> Result<RigSettings> {
    let mut s = RigSettings::default();
    if let Some(x) = a.amplitude {
        s.amplitude = x;
    }
    if let Some(mm) = a.amplitude_mm {
        s.amplitude = mm * 1e-3;
    }
    if let Some(f) = a.frequency {
        s.frequency = f;
    }
    if let Some(n) = a.min_cycles {
        s.min_cycles = n;
    }
    if let Some(x) = a.min_steps_per_cycle {
        s.min_steps_per_cycle = x;
    }
    if let Some(n) = a.max_steps {
        s.max_steps = n;
    }
    let s = numerics(
        &NumericsArgs {
            tolerance: a.tolerance,
            periodic_tolerance: a.periodic_tolerance,
            max_cycles: a.max_cycles,
            samples_per_cycle: a.samples_per_cycle,
        },
        s,
    );
    check_settings(&s)?;
    Ok(s)
}

/// `base` with the numerical flags applied (not yet checked).
pub fn numerics(a: &NumericsArgs, mut s: RigSettings) -> RigSettings {
    if let Some(x) = a.tolerance {
        s.solver_tolerance = x;
    }
    if let Some(x) = a.periodic_tolerance {
        s.periodic_tolerance = x;
    }
    if let Some(n) = a.max_cycles {
        s.max_cycles = n;
    }
    if let Some(n) = a.samples_per_cycle {
        s.samples_per_cycle = n;
    }
    s
}

/// The rig's own check, plus the integrator tolerance (checked by the library only when a
/// simulation is built).
pub fn check_settings(s: &RigSettings) -> Result<()> {
    rig::check_settings(s).map_err(|e| anyhow!("rig settings: {}", e))?;
    if !(s.solver_tolerance > 0.0 && s.solver_tolerance < 1.0) {
        bail!(
            "rig settings: tolerance = {} is outside (0, 1)",
            s.solver_tolerance
        );
    }
    Ok(())
}

/// Refuses an output path whose directory does not exist, before hours of sweeping.
pub fn check_destination(path: &Path) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        bail!(
            "{}: directory {} does not exist",
            path.display(),
            dir.display()
        );
    }
    if path.is_dir() {
        bail!("{}: is a directory", path.display());
    }
    Ok(())
}

/// [`check_destination`] for every output file of one command, and no file named twice (one
/// output would silently overwrite the other): checked before anything runs.
pub fn check_destinations(paths: &[&Path]) -> Result<()> {
    for (i, path) in paths.iter().enumerate() {
        check_destination(path)?;
        let same = |other: &&Path| {
            other == path
                || matches!(
                    (absolute(other), absolute(path)),
                    (Some(a), Some(b)) if a == b
                )
        };
        if paths[..i].iter().any(same) {
            bail!(
                "{}: given for two outputs; each output needs its own file",
                path.display()
            );
        }
    }
    Ok(())
}

/// `path` with its directory resolved (the file itself may not exist yet).
fn absolute(path: &Path) -> Option<std::path::PathBuf> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(dir.canonicalize().ok()?.join(path.file_name()?))
}

/// A thread pool with `jobs` threads (default: one per core).
pub fn thread_pool(jobs: Option<usize>) -> Result<rayon::ThreadPool> {
    if jobs == Some(0) {
        bail!("--jobs must be at least 1");
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .context("starting the worker threads")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model_args() -> ModelArgs {
        ModelArgs {
            params: None,
            supply_p: None,
            temperature: None,
            temperature_c: None,
        }
    }

    #[test]
    fn flags_override_the_start_values() {
        let mut a = model_args();
        assert_eq!(model(&a).unwrap().operating, start_operating());
        a.temperature_c = Some(80.0);
        a.supply_p = Some(3.0e5);
        let m = model(&a).unwrap();
        assert!((m.operating.temperature - 353.15).abs() < 1e-12);
        assert_eq!(m.operating.supply_p, 3.0e5);
        a.supply_p = Some(-1.0);
        let e = model(&a).unwrap_err().to_string();
        assert!(e.contains("supply.p"), "{}", e);
    }

    #[test]
    fn destinations_need_an_existing_directory() {
        assert!(check_destination(Path::new("out.svg")).is_ok());
        let e = check_destination(Path::new("/nonexistent-dir/x.csv")).unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{}", e);
        assert!(check_destination(Path::new("/")).is_err());
    }
}
