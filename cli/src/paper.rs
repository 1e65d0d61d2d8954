//! `tensioner paper`: every case of the paper's reported results (Section 3.2, Figs. 9-14)
//! against the model. Reading the cases, merging them over the baseline and converting the
//! model's peaks to the file's units is the library's ([`hydraulic_tensioner::paper`]); here
//! the cases run in parallel, in the file's order, and are shown as a table, JSON or plots.
//!
//! Conventions (also printed): the file's supply pressure is gauge, so
//! `supply.p = supply_pressure * 1e6 + ambient.p`; the model's peak chamber pressure is compared
//! as gauge pressure, `(chamber.p - ambient.p) / 1e6`; relative error = model / paper - 1.

use crate::config::{self, PaperConfig};
use crate::format::{self, sig, Align, Table};
use crate::output::Output;
use crate::plot::{self, Figure, Legend, Mark, Panel, Series, Style};
use crate::progress;
use anyhow::{anyhow, Context, Result};
use hydraulic_tensioner::paper::{self, CaseResult, Conditions, ModelPeaks, PaperCase, Quantity};
use hydraulic_tensioner::rig::{self, RigResult};
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// How the built-in cases are named in the output: the repository file they were built from.
pub const BUILT_IN_CASES: &str = "data/paper/reported-results.json (built in)";

/// One-line statement of the conventions, printed with the results.
pub const CONVENTIONS: &str = "supply_pressure is gauge: supply.p = supply_pressure * 1e6 Pa + \
ambient.p; the model's peak pressure is compared as gauge, chamber.p - ambient.p; \
error = model / paper - 1";

/// Value of the condition called `name` (file units), if it is one.
pub fn condition(c: &Conditions, name: &str) -> Option<f64> {
    Some(match name {
        "frequency" => c.frequency,
        "amplitude" => c.amplitude,
        "gap" => c.gap,
        "supply_pressure" => c.supply_pressure,
        "oil_temperature" => c.oil_temperature,
        "air_content" => c.air_content,
        _ => return None,
    })
}

/// The varied condition with its value and unit: "gap 0.025 mm".
pub fn varied(case: &PaperCase) -> String {
    let unit = match case.vary.as_str() {
        "frequency" => "Hz",
        "amplitude" | "gap" => "mm",
        "supply_pressure" => "MPa",
        "oil_temperature" => "degC",
        "air_content" => "%",
        _ => "",
    };
    let value = condition(&case.conditions, &case.vary).unwrap_or(f64::NAN);
    format!("{} {} {}", case.vary, value, unit)
}

/// Column label of a quantity, with the file's unit.
fn label(q: Quantity) -> &'static str {
    match q {
        Quantity::PeakForce => "peak force [N]",
        Quantity::PeakPressure => "peak pressure [MPa gauge]",
        Quantity::PeakLeakageFlow => "peak leakage [mm3/s]",
    }
}

/// The cases to run and how to name them: the file given with `--cases`, else the published
/// cases built into the library ([`paper::PUBLISHED`]; no path is looked up).
pub fn cases_source(flag: Option<&Path>) -> Result<(String, String)> {
    match flag {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            Ok((p.display().to_string(), text))
        }
        None => Ok((BUILT_IN_CASES.to_string(), paper::PUBLISHED.to_string())),
    }
}

/// One case with the model's answer and the whole run (for plots).
pub struct Outcome {
    /// Case, model peaks and error, as the library reports them.
    pub result: CaseResult,
    /// The rig run.
    pub run: RigResult,
    /// Ambient pressure of the case (Pa), the zero of its gauge pressures.
    pub ambient_p: f64,
}

/// The case with the largest |error|.
pub fn worst(outcomes: &[Outcome]) -> Option<usize> {
    (0..outcomes.len()).max_by(|&a, &b| {
        let e = |i: usize| outcomes[i].result.error.abs();
        e(a).total_cmp(&e(b))
    })
}

/// Runs `tensioner paper` up to its rendered output.
pub fn run(c: PaperConfig) -> Result<Output> {
    let PaperConfig {
        source,
        cases,
        params: params_file,
        points,
        jobs,
        json,
        plot: plot_file,
    } = c;
    let pool = config::thread_pool(jobs)?;
    let bar = progress::bar(points.len(), json, "paper cases");
    let start = Instant::now();
    let runs = pool.install(|| {
        points
            .par_iter()
            .zip(cases.par_iter())
            .map(|((params, op, settings), c)| {
                let r = rig::run(params, *op, settings)
                    .map_err(|e| anyhow!("Fig. {} ({}): {}", c.figure, varied(c), e));
                bar.inc(1);
                r
            })
            .collect::<Result<Vec<_>>>()
    })?;
    bar.finish_and_clear();
    let elapsed = start.elapsed();
    let outcomes: Vec<Outcome> = cases
        .into_iter()
        .zip(runs)
        .zip(&points)
        .map(|((case, run), (params, _, _))| {
            let model = ModelPeaks::from_rig(&run, params.ambient_p);
            let error = (model.get(case.quantity) - case.paper) / case.paper;
            Outcome {
                result: CaseResult { case, model, error },
                run,
                ambient_p: params.ambient_p,
            }
        })
        .collect();

    let label = match &params_file {
        Some(p) => p.display().to_string(),
        None => "FMU start values".into(),
    };
    let mut out = Output::text(if json {
        format::json_text(&json_value(&outcomes, &source, params_file.as_deref()))
    } else {
        format!(
            "{}\n{} cases in {:.2} s on {} threads\n",
            table(&outcomes, &source, &label),
            outcomes.len(),
            elapsed.as_secs_f64(),
            pool.current_num_threads()
        )
    });
    if let Some(f) = &plot_file {
        out.file(&f.path, plot::render(&figure(&outcomes), f.format)?);
    }
    Ok(out)
}

/// The human-readable comparison.
pub fn table(outcomes: &[Outcome], source: &str, params_label: &str) -> String {
    let mut t = Table::new(&[
        ("fig", Align::Right),
        ("varied", Align::Left),
        ("quantity", Align::Left),
        ("paper", Align::Right),
        ("model", Align::Right),
        ("error", Align::Right),
        ("cycles", Align::Right),
    ]);
    for o in outcomes {
        let r = &o.result;
        t.row(vec![
            r.case.figure.to_string(),
            varied(&r.case),
            label(r.case.quantity).into(),
            r.case.paper.to_string(),
            sig(r.model.get(r.case.quantity), 5),
            format!("{:+.1}%", r.error * 100.0),
            format!(
                "{}{}",
                o.run.cycles,
                if o.run.periodic {
                    ""
                } else {
                    " (not periodic)"
                }
            ),
        ]);
    }
    let worst = match worst(outcomes) {
        Some(i) => {
            let r = &outcomes[i].result;
            format!(
                "worst |error|: {:.1}% (Fig. {}, {}, {})",
                r.error.abs() * 100.0,
                r.case.figure,
                varied(&r.case),
                r.case.quantity.key()
            )
        }
        None => "no cases".into(),
    };
    format!(
        "tensioner paper: {} ({} cases), parameters: {}\n{}\n\n{}\n{}",
        source,
        outcomes.len(),
        params_label,
        CONVENTIONS,
        t.render(),
        worst
    )
}

/// JSON: the cases in the file's order, each the library's [`CaseResult`] (figure, vary,
/// conditions, quantity, `paper`, `model` with all three peaks in the file's units, `error`)
/// plus the run's cycle count.
#[derive(Serialize)]
pub struct PaperJson<'a> {
    /// The cases file read.
    pub cases_file: String,
    /// The parameter file, if any.
    pub params_file: Option<String>,
    /// How pressures and errors are compared.
    pub conventions: &'static str,
    /// Units of the `paper` and `model` values.
    pub units: format::Pairs<&'static str, &'static str>,
    /// Every case, in the file's order.
    pub cases: Vec<CaseJson<'a>>,
    /// Index (0-based) of the case with the largest |error|.
    pub worst_case: Option<usize>,
    /// Its |error|.
    pub worst_abs_error: Option<f64>,
}

/// One case of [`PaperJson`].
#[derive(Serialize)]
pub struct CaseJson<'a> {
    /// The library's result.
    #[serde(flatten)]
    pub result: &'a CaseResult,
    /// Cycles run to periodic steady state.
    pub cycles: usize,
    /// Whether the periodicity test passed.
    pub periodic: bool,
}

/// The JSON shape of the comparison.
pub fn json_value<'a>(
    outcomes: &'a [Outcome],
    source: &str,
    params: Option<&Path>,
) -> PaperJson<'a> {
    let worst = worst(outcomes);
    PaperJson {
        cases_file: source.to_string(),
        params_file: params.map(|p| p.display().to_string()),
        conventions: CONVENTIONS,
        units: format::Pairs(vec![
            ("peak_force", "N"),
            ("peak_pressure", "MPa gauge"),
            ("peak_leakage_flow", "mm^3/s"),
        ]),
        cases: outcomes
            .iter()
            .map(|o| CaseJson {
                result: &o.result,
                cycles: o.run.cycles,
                periodic: o.run.periodic,
            })
            .collect(),
        worst_case: worst,
        worst_abs_error: worst.map(|i| outcomes[i].result.error.abs()),
    }
}

/// The paper's Figs. 9-14 from the model: loops for the force figures, pressure and leakage
/// vs time for Figs. 13 and 14, each case's published peak as a dashed line in its colour.
pub fn figure(outcomes: &[Outcome]) -> Figure {
    let mut figures: Vec<u64> = Vec::new();
    for o in outcomes {
        if !figures.contains(&o.result.case.figure) {
            figures.push(o.result.case.figure);
        }
    }
    let panels: Vec<Panel> = figures
        .iter()
        .map(|&fig| {
            let cases: Vec<&Outcome> = outcomes
                .iter()
                .filter(|o| o.result.case.figure == fig)
                .collect();
            let quantity = cases[0].result.case.quantity;
            let mut series: Vec<Series> = cases
                .iter()
                .map(|o| {
                    let s = &o.run.loop_samples;
                    let points = match quantity {
                        Quantity::PeakForce => {
                            s.iter().map(|x| (x.stroke * 1e3, x.force)).collect()
                        }
                        Quantity::PeakPressure => s
                            .iter()
                            .map(|x| (x.t * 1e3, (x.pressure - o.ambient_p) * 1e-6))
                            .collect(),
                        Quantity::PeakLeakageFlow => s
                            .iter()
                            .map(|x| (x.t * 1e3, x.leakage_flow * 1e9))
                            .collect(),
                    };
                    Series {
                        label: Some(varied(&o.result.case)),
                        points,
                        mark: Mark::Line,
                        color: None,
                    }
                })
                .collect();
            // Where in the cycle the paper's peak lies is not reported: a dashed line across
            // the case's curve.
            for (i, o) in cases.iter().enumerate() {
                let (x0, x1) = series[i]
                    .points
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                        (a.min(p.0), b.max(p.0))
                    });
                let value = o.result.case.paper;
                series.push(Series {
                    label: (i == 0).then(|| "dashed: the paper's peak values".to_string()),
                    points: vec![(x0, value), (x1, value)],
                    mark: Mark::Dashed,
                    color: Some(plot::palette(i)),
                });
            }
            let (x_label, y_label, legend) = match quantity {
                Quantity::PeakForce => ("plunger stroke [mm]", "force [N]", Legend::UpperLeft),
                Quantity::PeakPressure => (
                    "time in the cycle [ms]",
                    "chamber pressure [MPa gauge]",
                    Legend::UpperMiddle,
                ),
                Quantity::PeakLeakageFlow => (
                    "time in the cycle [ms]",
                    "leakage flow [mm³/s]",
                    Legend::UpperMiddle,
                ),
            };
            Panel {
                title: format!("Fig. {}: {} varied", fig, cases[0].result.case.vary),
                x_label: x_label.into(),
                y_label: y_label.into(),
                series,
                y_range: None,
                legend,
                x_log: false,
            }
        })
        .collect();
    let rows = panels.len().div_ceil(2);
    Figure {
        panels,
        grid: (rows, 2),
        size: (1400, 450 * rows as u32),
        style: Style::STANDALONE,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn varied_conditions_are_shown_with_their_unit() {
        let case = PaperCase {
            figure: 10,
            vary: "gap".into(),
            conditions: Conditions {
                frequency: 100.0,
                amplitude: 0.2,
                gap: 0.025,
                supply_pressure: 0.4,
                oil_temperature: 100.0,
                air_content: 0.1,
            },
            quantity: Quantity::PeakForce,
            paper: 1942.3,
        };
        assert_eq!(varied(&case), "gap 0.025 mm");
        let air = PaperCase {
            vary: "air_content".into(),
            ..case
        };
        assert_eq!(varied(&air), "air_content 0.1 %");
        assert_eq!(condition(&air.conditions, "speed"), None);
    }
}
