//! The figures of `docs/validation.md` (`docs/validation/*.svg`): one function per figure,
//! drawn with the CLI's plotting module.

use super::{amp_label, varied, AMPLITUDES};
use anyhow::Result;
use hydraulic_tensioner::paper::{PaperCase, Quantity};
use hydraulic_tensioner::rig::LoopSample;
use std::path::Path;
use tensioner_cli::plot::{
    self, palette, Figure, Format, Legend, Mark, Panel, Series, Style, BLACK, GREY,
};
use tensioner_tools::cases::Run;
use tensioner_tools::frequency::{self, Point};

/// Writes `name.svg` into `dir`, and a PNG copy into `$VALIDATION_PNG_DIR` if that is set.
fn save(dir: &Path, name: &str, fig: &Figure) -> Result<()> {
    std::fs::write(
        dir.join(format!("{}.svg", name)),
        plot::render(fig, Format::Svg)?,
    )?;
    if let Some(png_dir) = std::env::var_os("VALIDATION_PNG_DIR") {
        std::fs::write(
            Path::new(&png_dir).join(format!("{}.png", name)),
            plot::render(fig, Format::Png)?,
        )?;
    }
    Ok(())
}

/// The loops of the cases of Fig. `fig` (`point` of every sample), one curve a case, and the
/// paper's values as crosses at the model's point of the largest `point(..).1`.
fn case_curves(
    cases: &[PaperCase],
    runs: &[Run],
    fig: u64,
    point: impl Fn(&LoopSample) -> (f64, f64),
    paper_label: &str,
) -> Vec<Series> {
    let mut series = Vec::new();
    let mut crosses = Vec::new();
    for (k, (c, r)) in cases
        .iter()
        .zip(runs)
        .filter(|(c, _)| c.figure == fig)
        .enumerate()
    {
        let pts: Vec<(f64, f64)> = r.rig.loop_samples.iter().map(&point).collect();
        let at_peak = pts
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(0.0, |p| p.0);
        crosses.push((at_peak, c.paper));
        series.push(Series::line(&varied(c), pts, palette(k)));
    }
    series.push(Series {
        label: Some(paper_label.into()),
        points: crosses,
        mark: Mark::Crosses,
        color: Some(BLACK),
    });
    series
}

/// The report's four figures, as SVG into `dir` (see [`save`]).
pub fn write_figures(
    dir: &Path,
    cases: &[PaperCase],
    fit_runs: &[Run],
    lit_runs: &[Run],
    scans: &[Vec<Point>],
    scans_eq4: &[Vec<Point>],
) -> Result<()> {
    save(dir, "loops", &loops_figure(cases, fit_runs))?;
    save(dir, "time", &time_figure(cases, fit_runs))?;
    save(
        dir,
        "residuals",
        &residuals_figure(cases, fit_runs, lit_runs),
    )?;
    save(dir, "frequency", &frequency_figure(cases, scans, scans_eq4))?;
    Ok(())
}

/// Figs. 9-12: loops of the paper-fit set, the paper's peaks as crosses at the model's stroke
/// of peak force.
fn loops_figure(cases: &[PaperCase], fit_runs: &[Run]) -> Figure {
    let mut panels = Vec::new();
    for fig in [9u64, 10, 11, 12] {
        let series = case_curves(
            cases,
            fit_runs,
            fig,
            |s| (s.stroke * 1e3, s.force),
            "paper: peak force",
        );
        panels.push(Panel {
            title: format!("Fig. {} (paper-fit set)", fig),
            x_label: "plunger stroke [mm]".into(),
            y_label: "force on the guide [N]".into(),
            series,
            y_range: None,
            legend: Legend::UpperLeft,
            x_log: false,
        });
    }
    Figure {
        panels,
        grid: (2, 2),
        size: (1300, 950),
        style: Style::REPORT,
    }
}

/// Figs. 13-14: pressure and leakage over one cycle of the paper-fit set, the paper's peaks
/// as crosses.
fn time_figure(cases: &[PaperCase], fit_runs: &[Run]) -> Figure {
    let mut panels = Vec::new();
    for (fig, q) in [
        (13u64, Quantity::PeakPressure),
        (14, Quantity::PeakLeakageFlow),
    ] {
        let value = |s: &LoopSample| match q {
            Quantity::PeakPressure => (s.pressure - 101_325.0) * 1e-6,
            _ => s.leakage_flow * 1e9,
        };
        let series = case_curves(
            cases,
            fit_runs,
            fig,
            |s| (s.t * 1e3, value(s)),
            "paper: peak",
        );
        panels.push(Panel {
            title: format!("Fig. {} (paper-fit set), 0.2 mm at 100 Hz", fig),
            x_label: "time in the cycle [ms] (stroke = 0.2 mm sin(2 pi 100 Hz t))".into(),
            y_label: if fig == 13 {
                "chamber pressure [MPa gauge]".into()
            } else {
                "leakage flow [mm3/s]".into()
            },
            series,
            y_range: None,
            legend: Legend::UpperMiddle,
            x_log: false,
        });
    }
    Figure {
        panels,
        grid: (1, 2),
        size: (1300, 480),
        style: Style::REPORT,
    }
}

/// The residuals of both sets, case by case, with the 5 % band.
fn residuals_figure(cases: &[PaperCase], fit_runs: &[Run], lit_runs: &[Run]) -> Figure {
    let idx = |i: usize| (i + 1) as f64;
    let band = |y: f64| vec![(0.5, y), (cases.len() as f64 + 0.5, y)];
    Figure {
        panels: vec![Panel {
            title: "Relative error of the 19 published numbers (cases in the order of the table)"
                .into(),
            x_label: "case".into(),
            y_label: "model / paper - 1 [%]".into(),
            series: vec![
                Series {
                    label: Some("paper-fit".into()),
                    points: fit_runs
                        .iter()
                        .enumerate()
                        .map(|(i, r)| (idx(i), 100.0 * r.result.error))
                        .collect(),
                    mark: Mark::Points,
                    color: Some(palette(0)),
                },
                Series {
                    label: Some("Table 1 literal (clipped at +60 %)".into()),
                    points: lit_runs
                        .iter()
                        .enumerate()
                        .map(|(i, r)| (idx(i), (100.0 * r.result.error).min(60.0)))
                        .collect(),
                    mark: Mark::Crosses,
                    color: Some(palette(3)),
                },
                Series {
                    label: Some("+-5 %".into()),
                    points: band(5.0),
                    mark: Mark::Dashed,
                    color: Some(GREY),
                },
                Series {
                    label: None,
                    points: band(-5.0),
                    mark: Mark::Dashed,
                    color: Some(GREY),
                },
            ],
            y_range: Some((-50.0, 95.0)),
            legend: Legend::UpperLeft,
            x_log: false,
        }],
        grid: (1, 1),
        size: (1000, 420),
        style: Style::REPORT,
    }
}

/// Peak force, energy and lowest pressure versus frequency at the three amplitudes, with the
/// ideal valve's peak force, the predicted maxima and the paper's 100 Hz values.
fn frequency_figure(cases: &[PaperCase], scans: &[Vec<Point>], scans_eq4: &[Vec<Point>]) -> Figure {
    let mut force = Vec::new();
    let mut energy = Vec::new();
    let mut pmin = Vec::new();
    for (k, (s, s4)) in scans.iter().zip(scans_eq4).enumerate() {
        let a = AMPLITUDES[k];
        force.push(Series::line(
            &amp_label(a),
            s.iter().map(|p| (p.f, p.peak_force)).collect(),
            palette(k),
        ));
        force.push(Series {
            label: if k == 2 {
                Some("no reverse flow (Eq. (4))".into())
            } else {
                None
            },
            points: s4.iter().map(|p| (p.f, p.peak_force)).collect(),
            mark: Mark::Dashed,
            color: Some(palette(k)),
        });
        energy.push(Series::line(
            &amp_label(a),
            s.iter().map(|p| (p.f, p.energy)).collect(),
            palette(k),
        ));
        pmin.push(Series::line(
            &amp_label(a),
            s.iter().map(|p| (p.f, p.min_pressure * 1e-6)).collect(),
            palette(k),
        ));
    }
    let maxima: Vec<(f64, f64)> = scans
        .iter()
        .map(|s| frequency::maximum(s))
        .filter(|m| m.interior)
        .map(|m| (m.f, m.force))
        .collect();
    force.push(Series {
        label: Some("predicted maximum".into()),
        points: maxima,
        mark: Mark::Points,
        color: Some(BLACK),
    });
    let paper100: Vec<(f64, f64)> = cases
        .iter()
        .filter(|c| {
            c.figure == 9
                && AMPLITUDES
                    .iter()
                    .any(|a| (a * 1e3 - c.conditions.amplitude).abs() < 1e-9)
        })
        .map(|c| (100.0, c.paper))
        .collect();
    force.push(Series {
        label: Some("paper, Fig. 9 (simulation, 100 Hz)".into()),
        points: paper100,
        mark: Mark::Crosses,
        color: Some(BLACK),
    });
    pmin.push(Series {
        label: Some("air saturation (atmospheric)".into()),
        points: vec![(20.0, 0.101325), (400.0, 0.101325)],
        mark: Mark::Dashed,
        color: Some(GREY),
    });
    Figure {
        panels: vec![
            Panel {
                title: "Predicted peak force vs frequency (paper-fit set, 0.4 MPa, 100 degC)"
                    .into(),
                x_label: "excitation frequency [Hz]".into(),
                y_label: "peak force [N]".into(),
                series: force,
                y_range: None,
                legend: Legend::UpperLeft,
                x_log: false,
            },
            Panel {
                title: "Energy dissipated per cycle (loop area)".into(),
                x_label: "excitation frequency [Hz]".into(),
                y_label: "energy per cycle [J]".into(),
                series: energy,
                y_range: None,
                legend: Legend::UpperLeft,
                x_log: false,
            },
            Panel {
                title: "Lowest chamber pressure of the cycle (refill)".into(),
                x_label: "excitation frequency [Hz]".into(),
                y_label: "minimum pressure [MPa abs]".into(),
                series: pmin,
                y_range: None,
                legend: Legend::UpperLeft,
                x_log: false,
            },
        ],
        grid: (3, 1),
        size: (1000, 1250),
        style: Style::REPORT,
    }
}
