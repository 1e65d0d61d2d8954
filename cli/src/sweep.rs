//! `tensioner sweep`: one parameter (or amplitude, frequency, oil.T, supply.p) varied, every
//! value an independent experiment run in parallel; results in the order of the values.

use crate::args::SweepArgs;
use crate::config::{self, Model, SweepConfig};
use crate::format::{self, sig, Align, DisplayUnit, MetricsJson, OperatingJson, Pairs, Table};
use crate::output::Output;
use crate::plot::{self, Figure, Legend, Mark, Panel, Series};
use crate::progress;
use anyhow::{anyhow, bail, Result};
use hydraulic_tensioner::model::Operating;
use hydraulic_tensioner::param_file::closest_name;
use hydraulic_tensioner::rig::{self, LoopSample, RigResult, RigSettings};
use hydraulic_tensioner::simulation::check_operating;
use hydraulic_tensioner::variables::{self, vr, Variable, PARAMETERS};
use hydraulic_tensioner::Params;
use rayon::prelude::*;
use serde::Serialize;
use std::time::{Duration, Instant};

/// What a sweep varies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// A model parameter, by its table row.
    Param(&'static Variable),
    /// Stroke amplitude (m).
    Amplitude,
    /// Excitation frequency (Hz).
    Frequency,
    /// Oil temperature (K).
    OilT,
    /// Absolute supply pressure (Pa).
    SupplyP,
}

/// Everything one experiment needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub params: Params,
    pub operating: Operating,
    pub settings: RigSettings,
}

/// The operating input `r` of the variable table (its name, unit and display unit are the
/// table's).
fn operating(r: u32) -> &'static Variable {
    variables::by_vr(r).expect("the operating inputs are in the table")
}

/// The display unit the table gives `v`, if any.
fn table_display(v: &Variable) -> Option<DisplayUnit> {
    v.display_unit.and_then(|d| DisplayUnit::new(v.unit, d))
}

impl Target {
    /// The target called `name`: a parameter's FMI name or one of the pseudo-parameters.
    pub fn parse(name: &str) -> Result<Self> {
        Ok(match name {
            "amplitude" => Target::Amplitude,
            "frequency" => Target::Frequency,
            _ if name == operating(vr::OIL_T).name => Target::OilT,
            _ if name == operating(vr::SUPPLY_P).name => Target::SupplyP,
            _ => match PARAMETERS.iter().find(|v| v.name == name) {
                Some(v) => Target::Param(v),
                None => {
                    let hint = match closest_name(name) {
                        Some(s) => format!(" (did you mean \"{}\"?)", s),
                        None => String::new(),
                    };
                    bail!(
                        "--param: unknown parameter \"{}\"{}; give an FMI parameter name \
                         (tensioner params) or amplitude, frequency, oil.T, supply.p",
                        name,
                        hint
                    )
                }
            },
        })
    }

    /// The name as given on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Target::Param(v) => v.name,
            Target::Amplitude => "amplitude",
            Target::Frequency => "frequency",
            Target::OilT => operating(vr::OIL_T).name,
            Target::SupplyP => operating(vr::SUPPLY_P).name,
        }
    }

    /// SI unit of the values.
    pub fn unit(&self) -> &'static str {
        match self {
            Target::Param(v) => v.unit,
            Target::Amplitude => "m",
            Target::Frequency => "Hz",
            Target::OilT => operating(vr::OIL_T).unit,
            Target::SupplyP => operating(vr::SUPPLY_P).unit,
        }
    }

    /// Friendlier unit for tables and plots, if any.
    pub fn display(&self) -> Option<DisplayUnit> {
        match self {
            Target::Param(v) => table_display(v),
            Target::Amplitude => DisplayUnit::new("m", "mm"),
            Target::Frequency => None,
            Target::OilT => table_display(operating(vr::OIL_T)),
            Target::SupplyP => table_display(operating(vr::SUPPLY_P)),
        }
    }

    /// `value` in the display unit with its name, e.g. "0.035 mm".
    pub fn show(&self, value: f64) -> String {
        match self.display() {
            Some(d) => format!("{} {}", sig(d.convert(value), 4), d.name),
            None if self.unit().is_empty() || self.unit() == "1" => sig(value, 4),
            None => format!("{} {}", sig(value, 4), self.unit()),
        }
    }

    /// `base` with this target set to `value`, checked.
    pub fn apply(&self, base: &Point, value: f64) -> Result<Point> {
        let mut p = base.clone();
        match self {
            Target::Param(v) => {
                p.params.set_by_name(v.name, value)?;
                p.params.validate()?;
            }
            Target::Amplitude => p.settings.amplitude = value,
            Target::Frequency => p.settings.frequency = value,
            Target::OilT => p.operating.temperature = value,
            Target::SupplyP => p.operating.supply_p = value,
        }
        check_operating(&p.operating)?;
        config::check_settings(&p.settings)?;
        Ok(p)
    }
}

/// The values of the sweep, from a list or a range.
pub fn values(a: &SweepArgs) -> Result<Vec<f64>> {
    if !a.values.is_empty() {
        return Ok(a.values.clone());
    }
    let (from, to, steps) = match (a.from, a.to, a.steps) {
        (Some(f), Some(t), Some(n)) => (f, t, n),
        _ => bail!("give --values LIST, or --from X --to Y --steps N"),
    };
    range(from, to, steps, a.log)
}

/// `steps` values from `from` to `to`, ends included, evenly or geometrically spaced.
pub fn range(from: f64, to: f64, steps: usize, log: bool) -> Result<Vec<f64>> {
    if steps == 0 {
        bail!("--steps must be at least 1");
    }
    if log && !(from > 0.0 && to > 0.0) {
        bail!("--log needs positive --from and --to");
    }
    if steps == 1 {
        return Ok(vec![from]);
    }
    Ok((0..steps)
        .map(|i| {
            let f = i as f64 / (steps - 1) as f64;
            if i == steps - 1 {
                to
            } else if log {
                from * (to / from).powf(f)
            } else {
                from + (to - from) * f
            }
        })
        .collect())
}

/// A finished sweep.
pub struct SweepRun {
    pub target: Target,
    pub model: Model,
    pub base: RigSettings,
    pub values: Vec<f64>,
    pub results: Vec<RigResult>,
    pub elapsed: Duration,
    pub threads: usize,
    /// The values were spaced logarithmically (`--log`): plots draw them on a log axis.
    pub log: bool,
}

/// Runs `tensioner sweep` up to its rendered output.
pub fn run(c: SweepConfig) -> Result<Output> {
    let target = c.target;
    let points = &c.points;
    let values = c.values;
    let pool = config::thread_pool(c.jobs)?;
    let bar = progress::bar(points.len(), c.json, &format!("sweep {}", target.name()));
    let start = Instant::now();
    let results = pool.install(|| {
        points
            .par_iter()
            .zip(values.par_iter())
            .map(|(p, v)| {
                let r = rig::run(&p.params, p.operating, &p.settings)
                    .map_err(|e| anyhow!("{} = {}: {}", target.name(), v, e));
                bar.inc(1);
                r
            })
            .collect::<Result<Vec<_>>>()
    })?;
    bar.finish_and_clear();
    let run = SweepRun {
        target,
        model: c.model,
        base: c.base,
        values,
        results,
        elapsed: start.elapsed(),
        threads: pool.current_num_threads(),
        log: c.log,
    };

    let mut out = Output::text(if c.json {
        format::json_text(&json_value(&run))
    } else {
        table(&run)
    });
    if let Some(path) = &c.csv {
        out.file(path, summary_csv(&run).into_bytes());
    }
    if let Some(path) = &c.loops_csv {
        let loops: Vec<(f64, &[LoopSample])> = run
            .values
            .iter()
            .zip(&run.results)
            .map(|(v, r)| (*v, r.loop_samples.as_slice()))
            .collect();
        let csv = format::loops_csv(&value_column(target), &loops);
        out.file(path, csv.into_bytes());
    }
    if let Some(f) = &c.plot {
        out.file(&f.path, plot::render(&loops_figure(&run), f.format)?);
    }
    if let Some(f) = &c.plot_peak {
        out.file(&f.path, plot::render(&peak_figure(&run), f.format)?);
    }
    Ok(out)
}

/// CSV column name of the swept value: name and SI unit, e.g. `leakage.h_m`.
pub fn value_column(target: Target) -> String {
    match target.unit() {
        "" | "1" => target.name().to_string(),
        u => format!("{}_{}", target.name(), u.replace('/', "_per_")),
    }
}

/// The human-readable table.
pub fn table(run: &SweepRun) -> String {
    let t = run.target;
    let si_header = if t.unit().is_empty() {
        t.name().to_string()
    } else {
        format!("{} [{}]", t.name(), t.unit())
    };
    let display = t.display();
    let display_header = display.map(|d| format!("{} [{}]", t.name(), d.name));
    let mut columns: Vec<(&str, Align)> = vec![(&si_header, Align::Right)];
    if let Some(h) = &display_header {
        columns.push((h, Align::Right));
    }
    columns.extend_from_slice(&[
        ("peak force [N]", Align::Right),
        ("peak p [MPa abs]", Align::Right),
        ("min p [MPa abs]", Align::Right),
        ("peak leakage [mm3/s]", Align::Right),
        ("energy [J]", Align::Right),
        ("cycles", Align::Right),
        ("periodic", Align::Left),
    ]);
    let mut table = Table::new(&columns);
    for (v, r) in run.values.iter().zip(&run.results) {
        let m = &r.metrics;
        let mut cells = vec![format::short(*v)];
        if let Some(d) = display {
            cells.push(sig(d.convert(*v), 4));
        }
        cells.extend([
            sig(m.peak_force, 5),
            sig(m.peak_pressure * 1e-6, 4),
            sig(m.min_pressure * 1e-6, 3),
            sig(m.peak_leakage_flow * 1e9, 5),
            sig(m.energy, 4),
            r.cycles.to_string(),
            if r.periodic { "yes" } else { "NO" }.into(),
        ]);
        table.row(cells);
    }
    format!(
        "tensioner sweep of {} ({} values): {}\nexcitation       {}\noperating point  {}\n\n{}\n{} runs in {:.2} s on {} threads\n",
        t.name(),
        run.values.len(),
        run.model.label(),
        fixed(run),
        match t {
            Target::OilT | Target::SupplyP => format!("{} swept", t.name()),
            _ => format::describe_operating(&run.model.operating, run.model.set.params.ambient_p),
        },
        table.render(),
        run.results.len(),
        run.elapsed.as_secs_f64(),
        run.threads
    )
}

/// JSON: the swept name and unit, the base inputs, and one metrics object per value (SI).
#[derive(Serialize)]
pub struct SweepJson<'a> {
    pub parameter: &'static str,
    pub unit: &'static str,
    pub values: &'a [f64],
    pub settings: &'a RigSettings,
    pub operating: OperatingJson,
    pub params_file: Option<String>,
    pub points: Vec<PointJson>,
    pub units: Pairs<&'static str, &'static str>,
}

/// One value of a sweep and its metrics.
#[derive(Serialize)]
pub struct PointJson {
    pub value: f64,
    #[serde(flatten)]
    pub metrics: MetricsJson,
}

/// The JSON shape of a sweep.
pub fn json_value(run: &SweepRun) -> SweepJson<'_> {
    SweepJson {
        parameter: run.target.name(),
        unit: run.target.unit(),
        values: &run.values,
        settings: &run.base,
        operating: (&run.model.operating).into(),
        params_file: run.model.path.as_ref().map(|p| p.display().to_string()),
        points: run
            .values
            .iter()
            .zip(&run.results)
            .map(|(v, r)| PointJson {
                value: *v,
                metrics: r.into(),
            })
            .collect(),
        units: format::metrics_units(),
    }
}

/// One row per value (SI).
pub fn summary_csv(run: &SweepRun) -> String {
    let mut out = format!(
        "{},peak_force_N,min_force_N,peak_pressure_Pa,min_pressure_Pa,peak_leakage_flow_m3_per_s,energy_per_cycle_J,cycles,periodic\n",
        value_column(run.target)
    );
    for (v, r) in run.values.iter().zip(&run.results) {
        let m = &r.metrics;
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            v,
            m.peak_force,
            m.min_force,
            m.peak_pressure,
            m.min_pressure,
            m.peak_leakage_flow,
            m.energy,
            r.cycles,
            r.periodic
        ));
    }
    out
}

/// The excitation held fixed, for plot titles: "0.2 mm at 100 Hz" less what is swept.
fn fixed(run: &SweepRun) -> String {
    let s = &run.base;
    match run.target {
        Target::Amplitude => format!("at {} Hz", sig(s.frequency, 4)),
        Target::Frequency => format!("{} mm amplitude", sig(s.amplitude * 1e3, 4)),
        _ => format::describe_excitation(s),
    }
}

/// Every value's loop on one set of axes.
fn loops_figure(run: &SweepRun) -> Figure {
    let t = run.target;
    Figure::single(Panel {
        title: format!(
            "Hysteresis loops for different {}: {}",
            t.name(),
            fixed(run)
        ),
        x_label: "plunger stroke [mm]".into(),
        y_label: "force on the guide [N]".into(),
        series: run
            .values
            .iter()
            .zip(&run.results)
            .map(|(v, r)| {
                crate::rig::loop_series(
                    &r.loop_samples,
                    Some(format!("{} = {}", t.name(), t.show(*v))),
                )
            })
            .collect(),
        y_range: None,
        legend: Legend::UpperLeft,
        x_log: false,
    })
}

/// Peak force against the swept value, in its display unit.
fn peak_figure(run: &SweepRun) -> Figure {
    let t = run.target;
    let (x_unit, to_x): (String, Box<dyn Fn(f64) -> f64>) = match t.display() {
        Some(d) => (d.name.to_string(), Box::new(move |v| d.convert(v))),
        None => (t.unit().to_string(), Box::new(|v| v)),
    };
    Figure::single(Panel {
        title: format!("Peak damping force vs {}: {}", t.name(), fixed(run)),
        x_label: if x_unit.is_empty() || x_unit == "1" {
            t.name().to_string()
        } else {
            format!("{} [{}]", t.name(), x_unit)
        },
        y_label: "peak force [N]".into(),
        series: vec![Series {
            label: None,
            points: run
                .values
                .iter()
                .zip(&run.results)
                .map(|(v, r)| (to_x(*v), r.metrics.peak_force))
                .collect(),
            mark: Mark::LinePoints,
            color: None,
        }],
        y_range: None,
        legend: Legend::UpperLeft,
        x_log: run.log,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use hydraulic_tensioner::param_file::start_operating;

    fn base() -> Point {
        Point {
            params: Params::default(),
            operating: start_operating(),
            settings: RigSettings::default(),
        }
    }

    #[test]
    fn targets_by_name() {
        assert_eq!(Target::parse("frequency").unwrap(), Target::Frequency);
        assert_eq!(Target::parse("leakage.h").unwrap().unit(), "m");
        let e = Target::parse("leakage.hh").unwrap_err().to_string();
        assert!(
            e.contains("\"leakage.hh\"") && e.contains("leakage.h\"?"),
            "{}",
            e
        );
        // Outputs and the driven inputs are not sweepable.
        assert!(Target::parse("plunger.F").is_err());
        assert!(Target::parse("plunger.s").is_err());
    }

    #[test]
    fn applying_checks_the_value() {
        let b = base();
        let p = Target::parse("leakage.h")
            .unwrap()
            .apply(&b, 2.5e-5)
            .unwrap();
        assert_eq!(p.params.leakage_h, 2.5e-5);
        let p = Target::OilT.apply(&b, 353.15).unwrap();
        assert_eq!(p.operating.temperature, 353.15);
        let e = Target::parse("leakage.h")
            .unwrap()
            .apply(&b, -1.0)
            .unwrap_err();
        assert!(e.to_string().contains("leakage.h"), "{}", e);
        assert!(Target::Amplitude.apply(&b, 0.0).is_err());
        assert!(Target::SupplyP.apply(&b, -5.0).is_err());
        let e = Target::parse("oil.airContent")
            .unwrap()
            .apply(&b, 1.0)
            .unwrap_err();
        assert!(e.to_string().contains("oil.airContent"), "{}", e);
    }

    #[test]
    fn ranges() {
        assert_eq!(range(1.0, 3.0, 3, false).unwrap(), vec![1.0, 2.0, 3.0]);
        let g = range(10.0, 1000.0, 3, true).unwrap();
        assert!((g[1] - 100.0).abs() < 1e-9 && g[2] == 1000.0);
        assert_eq!(range(5.0, 9.0, 1, false).unwrap(), vec![5.0]);
        assert!(range(0.0, 1.0, 3, true).is_err());
        assert!(range(0.0, 1.0, 0, false).is_err());
    }

    #[test]
    fn value_columns_and_display() {
        let h = Target::parse("leakage.h").unwrap();
        assert_eq!(value_column(h), "leakage.h_m");
        assert_eq!(h.show(3.5e-5), "0.03500 mm");
        assert_eq!(value_column(Target::Frequency), "frequency_Hz");
        assert_eq!(
            value_column(Target::parse("relief.conductance").unwrap()),
            "relief.conductance_m3_per_(s.Pa)"
        );
        assert_eq!(
            value_column(Target::parse("oil.airContent").unwrap()),
            "oil.airContent"
        );
        assert_eq!(Target::OilT.show(373.15), "100.0 degC");
    }
}
