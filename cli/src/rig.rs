//! `tensioner rig`: one sinusoidal experiment, its metrics as a table or JSON, the periodic
//! cycle as CSV and plots.

use crate::config::{Model, RigConfig};
use crate::format::{self, sig, Align, MetricsJson, OperatingJson, Pairs, ParamsJson, Table};
use crate::output::Output;
use crate::plot::{self, Figure, Legend, Mark, Panel, Series};
use crate::progress;
use anyhow::{anyhow, Result};
use hydraulic_tensioner::rig::{self, LoopSample, RigResult, RigSettings};
use serde::Serialize;
use std::time::{Duration, Instant};

/// One finished experiment with where its inputs came from.
pub struct RigRun {
    pub model: Model,
    pub result: RigResult,
    pub elapsed: Duration,
}

/// Runs `tensioner rig` up to its rendered output.
pub fn run(c: RigConfig) -> Result<Output> {
    let settings = c.settings;
    let start = Instant::now();
    let bar = progress::cycles(c.json);
    let mut show = |cycles: usize, m: &rig::CycleMetrics| {
        if start.elapsed() > Duration::from_secs(1) {
            bar.set_message(format!(
                "cycle {} of at most {}, peak force {:.1} N",
                cycles, settings.max_cycles, m.peak_force
            ));
            bar.tick();
        }
    };
    let result = rig::run_observed(&c.model.set.params, c.model.operating, &settings, &mut show)
        .map_err(|e| anyhow!("rig: {}", e));
    bar.finish_and_clear();
    let result = result?;
    let run = RigRun {
        model: c.model,
        result,
        elapsed: start.elapsed(),
    };
    let mut out = Output::text(if c.json {
        format::json_text(&json_value(&run))
    } else {
        table(&run)
    });
    if let Some(path) = &c.csv {
        out.file(
            path,
            format::loop_csv(&run.result.loop_samples).into_bytes(),
        );
    }
    if let Some(f) = &c.plot {
        out.file(&f.path, plot::render(&loop_figure(&run), f.format)?);
    }
    if let Some(f) = &c.plot_time {
        out.file(&f.path, plot::render(&time_figure(&run), f.format)?);
    }
    Ok(out)
}

/// The human-readable report.
pub fn table(run: &RigRun) -> String {
    let r = &run.result;
    let m = &r.metrics;
    let p_amb = run.model.set.params.ambient_p;
    let mut t = Table::new(&[
        ("quantity", Align::Left),
        ("value", Align::Right),
        ("unit", Align::Left),
    ]);
    let mut row = |q: &str, v: String, u: &str| t.row(vec![q.into(), v, u.into()]);
    let range = |lo: f64, hi: f64, digits| format!("{} .. {}", sig(lo, digits), sig(hi, digits));
    row("peak damping force", sig(m.peak_force, 5), "N");
    row("minimum force", sig(m.min_force, 5), "N");
    row(
        "peak chamber pressure",
        sig(m.peak_pressure * 1e-6, 5),
        "MPa abs",
    );
    row(
        "minimum chamber pressure",
        sig(m.min_pressure * 1e-6, 4),
        "MPa abs",
    );
    row(
        "peak leakage flow",
        sig(m.peak_leakage_flow * 1e9, 5),
        "mm3/s",
    );
    row(
        "check-valve flow range",
        range(
            m.min_check_valve_flow * 1e9,
            m.peak_check_valve_flow * 1e9,
            4,
        ),
        "mm3/s",
    );
    row(
        "ball lift range",
        range(m.min_ball_lift * 1e3, m.max_ball_lift * 1e3, 3),
        "mm",
    );
    row("energy per cycle (loop area)", sig(m.energy, 4), "J");
    row(
        "cycles to periodic steady state",
        r.cycles.to_string(),
        if r.periodic {
            "periodic"
        } else {
            "NOT periodic (max cycles reached)"
        },
    );
    let warnings: String = r
        .warnings
        .iter()
        .map(|w| format!("warning: {}\n", w))
        .collect();
    format!(
        "tensioner rig: {}\nexcitation       {}\noperating point  {}\n\n{}\nsolver: {}; {:.1} ms\n{}",
        run.model.label(),
        format::describe_excitation(&r.settings),
        format::describe_operating(&r.operating, p_amb),
        t.render(),
        format::describe_stats(r),
        run.elapsed.as_secs_f64() * 1e3,
        warnings
    )
}

/// The JSON object of the design notes (SI units), with the inputs used.
#[derive(Serialize)]
pub struct RigJson<'a> {
    #[serde(flatten)]
    pub metrics: MetricsJson,
    pub settings: &'a RigSettings,
    pub operating: OperatingJson,
    pub params_file: Option<String>,
    pub parameters: ParamsJson<'a>,
    pub units: Pairs<&'static str, &'static str>,
    /// Where the periodic cycle leaves the model's range of validity.
    pub warnings: &'a [String],
}

/// The JSON shape of one experiment.
pub fn json_value(run: &RigRun) -> RigJson<'_> {
    let r = &run.result;
    RigJson {
        metrics: r.into(),
        settings: &r.settings,
        operating: (&r.operating).into(),
        params_file: run.model.path.as_ref().map(|p| p.display().to_string()),
        parameters: ParamsJson(&run.model.set.params),
        units: format::metrics_units(),
        warnings: &r.warnings,
    }
}

/// Force vs stroke in mm, as in the paper's Figs. 9-12.
pub fn loop_series(samples: &[LoopSample], label: Option<String>) -> Series {
    Series {
        label,
        points: samples.iter().map(|s| (s.stroke * 1e3, s.force)).collect(),
        mark: Mark::Line,
        color: None,
    }
}

/// Title line naming the conditions of one experiment.
fn conditions(run: &RigRun) -> String {
    let r = &run.result;
    format!(
        "{}, gap {} mm, oil {} °C, air {} %",
        format::describe_excitation(&r.settings),
        sig(run.model.set.params.leakage_h * 1e3, 3),
        sig(
            r.operating.temperature - hydraulic_tensioner::model::oil::CELSIUS,
            4
        ),
        sig(run.model.set.params.oil_air_content * 100.0, 3)
    )
}

/// The hysteresis loop of one experiment.
fn loop_figure(run: &RigRun) -> Figure {
    Figure::single(Panel {
        title: format!("Hysteresis loop: {}", conditions(run)),
        x_label: "plunger stroke [mm]".into(),
        y_label: "force on the guide [N]".into(),
        series: vec![loop_series(&run.result.loop_samples, None)],
        y_range: None,
        legend: Legend::UpperLeft,
        x_log: false,
    })
}

/// Chamber pressure and flows over the periodic cycle, as in the paper's Figs. 13-14.
fn time_figure(run: &RigRun) -> Figure {
    let s = &run.result.loop_samples;
    let trace = |label: &str, f: &dyn Fn(&LoopSample) -> f64| Series {
        label: Some(label.into()),
        points: s.iter().map(|x| (x.t * 1e3, f(x))).collect(),
        mark: Mark::Line,
        color: None,
    };
    Figure::stacked(vec![
        Panel {
            title: format!("Chamber pressure: {}", conditions(run)),
            x_label: "time in the cycle [ms]".into(),
            y_label: "chamber pressure [MPa abs]".into(),
            series: vec![trace("chamber pressure", &|x| x.pressure * 1e-6)],
            y_range: None,
            legend: Legend::UpperMiddle,
            x_log: false,
        },
        Panel {
            title: "Flows out of and into the chamber".into(),
            x_label: "time in the cycle [ms]".into(),
            y_label: "flow [mm³/s]".into(),
            series: vec![
                trace("leakage", &|x| x.leakage_flow * 1e9),
                trace("check valve (into chamber)", &|x| x.check_valve_flow * 1e9),
            ],
            y_range: None,
            legend: Legend::UpperMiddle,
            x_log: false,
        },
    ])
}
