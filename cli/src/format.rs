//! Pure formatting shared by the commands: numbers, display units, text tables, the loop CSV
//! and the JSON objects of one experiment. Nothing here does I/O.

use hydraulic_tensioner::model::oil::CELSIUS;
use hydraulic_tensioner::model::Operating;
use hydraulic_tensioner::model_description;
use hydraulic_tensioner::rig::{CycleResult, LoopSample, RigSettings};
use hydraulic_tensioner::solver::Stats;
use hydraulic_tensioner::variables::{VarType, PARAMETERS};
use hydraulic_tensioner::Params;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

/// `x` with `digits` significant digits: fixed notation for ordinary magnitudes, exponent
/// notation for very small or large ones.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-3..7).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{:.*}", decimals, x)
}

/// `x` to 6 significant digits without trailing zeros: `2.5e-5`, `13.9843`, `400`.
pub fn short(x: f64) -> String {
    let s = sig(x, 6);
    let (mantissa, exponent) = match s.find('e') {
        Some(i) => s.split_at(i),
        None => (s.as_str(), ""),
    };
    let mantissa = if mantissa.contains('.') {
        mantissa.trim_end_matches('0').trim_end_matches('.')
    } else {
        mantissa
    };
    format!("{}{}", mantissa, exponent)
}

/// `x` exactly (shortest form that reads back to the same bits), in exponent notation when
/// very small or large: `3.927e-7`, `0.035`, `101325`.
pub fn exact(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-3..1e7).contains(&a) {
        x.to_string()
    } else {
        format!("{:e}", x)
    }
}

/// A value converted from its SI unit to a display unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    /// Display unit name.
    pub name: &'static str,
    /// Factor from SI.
    scale: f64,
    /// Added after scaling (temperatures).
    offset: f64,
}

impl DisplayUnit {
    /// The conversion from `si` to `display`, if the model description's unit table
    /// ([`model_description::unit_by_name`], the one source of display units) offers it.
    pub fn new(si: &str, display: &'static str) -> Option<Self> {
        let d = model_description::unit_by_name(si)?
            .display
            .iter()
            .find(|d| d.name == display)?;
        Some(DisplayUnit {
            name: display,
            scale: d.factor,
            offset: d.offset,
        })
    }

    /// `x` (SI) in this unit.
    pub fn convert(self, x: f64) -> f64 {
        x * self.scale + self.offset
    }
}

/// Column alignment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    /// Text.
    Left,
    /// Numbers.
    Right,
}

/// A plain-text table with a header line and columns padded to their widest cell.
#[derive(Debug)]
pub struct Table {
    /// Column titles.
    header: Vec<String>,
    /// Column alignments.
    align: Vec<Align>,
    /// Cells, row by row.
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these columns.
    pub fn new(columns: &[(&str, Align)]) -> Self {
        Table {
            header: columns.iter().map(|(h, _)| h.to_string()).collect(),
            align: columns.iter().map(|(_, a)| *a).collect(),
            rows: Vec::new(),
        }
    }

    /// The report of one experiment: quantity, value, unit.
    pub fn quantities() -> Self {
        Table::new(&[
            ("quantity", Align::Left),
            ("value", Align::Right),
            ("unit", Align::Left),
        ])
    }

    /// Appends a row of the [`Table::quantities`] shape.
    pub fn quantity(&mut self, quantity: &str, value: String, unit: &str) {
        self.row(vec![quantity.into(), value, unit.into()]);
    }

    /// Appends a row (as many cells as columns).
    pub fn row(&mut self, cells: Vec<String>) {
        debug_assert_eq!(cells.len(), self.header.len());
        self.rows.push(cells);
    }

    /// The table as lines of text, without trailing spaces.
    pub fn render(&self) -> String {
        let width = |i: usize| {
            std::iter::once(&self.header[i])
                .chain(self.rows.iter().map(|r| &r[i]))
                .map(|c| c.chars().count())
                .max()
                .unwrap_or(0)
        };
        let widths: Vec<usize> = (0..self.header.len()).map(width).collect();
        let line = |cells: &[String]| {
            let padded: Vec<String> = cells
                .iter()
                .zip(&widths)
                .zip(&self.align)
                .map(|((c, &w), a)| match a {
                    Align::Left => format!("{:<w$}", c, w = w),
                    Align::Right => format!("{:>w$}", c, w = w),
                })
                .collect();
            padded.join("  ").trim_end().to_string()
        };
        let mut out = line(&self.header);
        out.push('\n');
        for r in &self.rows {
            out.push_str(&line(r));
            out.push('\n');
        }
        out
    }
}

/// Header of the loop CSV (SI units in the column names).
pub const LOOP_CSV_HEADER: &str = "time_s,stroke_m,velocity_m_per_s,force_N,pressure_Pa,\
leakage_flow_m3_per_s,check_valve_flow_m3_per_s,ball_lift_m";

/// One loop sample as CSV fields (shortest exact form of each number).
fn loop_fields(s: &LoopSample) -> String {
    [
        s.t,
        s.stroke,
        s.velocity,
        s.force,
        s.pressure,
        s.leakage_flow,
        s.check_valve_flow,
        s.ball_lift,
    ]
    .iter()
    .map(|x| x.to_string())
    .collect::<Vec<_>>()
    .join(",")
}

/// The loop of one experiment as CSV.
pub fn loop_csv(samples: &[LoopSample]) -> String {
    let mut out = format!("{}\n", LOOP_CSV_HEADER);
    for s in samples {
        out.push_str(&loop_fields(s));
        out.push('\n');
    }
    out
}

/// Several loops in long format, the swept value first.
pub fn loops_csv(value_column: &str, loops: &[(f64, &[LoopSample])]) -> String {
    let mut out = format!("{},{}\n", value_column, LOOP_CSV_HEADER);
    for (value, samples) in loops {
        for s in *samples {
            out.push_str(&format!("{},{}\n", value, loop_fields(s)));
        }
    }
    out
}

/// Keys and values serialized as a JSON object in this order (serde_json's own map sorts).
#[derive(Clone, Debug, PartialEq)]
pub struct Pairs<K, V>(pub Vec<(K, V)>);

impl<K: Serialize, V: Serialize> Serialize for Pairs<K, V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// The design notes' metrics of one experiment (SI) with the run's bookkeeping.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricsJson {
    pub peak_force: f64,
    pub min_force: f64,
    pub peak_pressure: f64,
    pub min_pressure: f64,
    pub peak_leakage_flow: f64,
    pub peak_check_valve_flow: f64,
    pub min_check_valve_flow: f64,
    pub max_ball_lift: f64,
    pub min_ball_lift: f64,
    pub energy_per_cycle: f64,
    pub cycles: usize,
    pub periodic: bool,
    pub stats: Stats,
}

impl<S> From<&CycleResult<S>> for MetricsJson {
    fn from(r: &CycleResult<S>) -> Self {
        let m = &r.metrics;
        MetricsJson {
            peak_force: m.peak_force,
            min_force: m.min_force,
            peak_pressure: m.peak_pressure,
            min_pressure: m.min_pressure,
            peak_leakage_flow: m.peak_leakage_flow,
            peak_check_valve_flow: m.peak_check_valve_flow,
            min_check_valve_flow: m.min_check_valve_flow,
            max_ball_lift: m.max_ball_lift,
            min_ball_lift: m.min_ball_lift,
            energy_per_cycle: m.energy,
            cycles: r.cycles,
            periodic: r.periodic,
            stats: r.stats,
        }
    }
}

/// Units of the quantities of [`MetricsJson`].
pub fn metrics_units() -> Pairs<&'static str, &'static str> {
    Pairs(vec![
        ("peak_force", "N"),
        ("min_force", "N"),
        ("peak_pressure", "Pa"),
        ("min_pressure", "Pa"),
        ("peak_leakage_flow", "m3/s"),
        ("peak_check_valve_flow", "m3/s"),
        ("min_check_valve_flow", "m3/s"),
        ("max_ball_lift", "m"),
        ("min_ball_lift", "m"),
        ("energy_per_cycle", "J"),
    ])
}

/// The operating point keyed by FMI names.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OperatingJson {
    #[serde(rename = "supply.p")]
    pub supply_p: f64,
    #[serde(rename = "oil.T")]
    pub oil_t: f64,
}

impl From<&Operating> for OperatingJson {
    fn from(op: &Operating) -> Self {
        OperatingJson {
            supply_p: op.supply_p,
            oil_t: op.temperature,
        }
    }
}

/// Every parameter keyed by FMI name in table order (Booleans as true/false), for
/// reproducing a run.
pub struct ParamsJson<'a>(pub &'a Params);

impl Serialize for ParamsJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(PARAMETERS.len()))?;
        for var in PARAMETERS {
            let v = self.0.get(var.vr).expect("every parameter has a value");
            match var.ty {
                VarType::Boolean => m.serialize_entry(var.name, &Params::flag(v))?,
                VarType::Real => m.serialize_entry(var.name, &v)?,
            }
        }
        m.end()
    }
}

/// Pretty JSON with a final newline.
pub fn json_text<T: Serialize>(value: &T) -> String {
    let mut s = serde_json::to_string_pretty(value).expect("output types serialize");
    s.push('\n');
    s
}

/// "0.2 mm at 100 Hz".
pub fn describe_excitation(s: &RigSettings) -> String {
    format!(
        "{} mm at {} Hz",
        sig(s.amplitude * 1e3, 4),
        sig(s.frequency, 4)
    )
}

/// "supply 0.5013 MPa abs (0.4 MPa gauge), oil 100 degC".
pub fn describe_operating(op: &Operating, ambient_p: f64) -> String {
    format!(
        "supply {} MPa abs ({} MPa gauge), oil {} degC",
        sig(op.supply_p * 1e-6, 4),
        sig((op.supply_p - ambient_p) * 1e-6, 4),
        sig(op.temperature - CELSIUS, 4)
    )
}

/// "steps 1234, rejected 5, ...".
pub fn describe_stats<S>(r: &CycleResult<S>) -> String {
    let s = &r.stats;
    format!(
        "{} steps ({} rejected), {} rhs, {} Jacobians, {} events",
        s.steps, s.rejected, s.rhs_evals, s.jacobian_evals, s.events
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(1086.3456, 5), "1086.3");
        assert_eq!(sig(0.2, 4), "0.2000");
        assert_eq!(sig(12.7, 3), "12.7");
        assert_eq!(sig(-0.0123456, 3), "-0.0123");
        assert_eq!(sig(3.5e-5, 2), "3.5e-5");
        assert_eq!(sig(0.0, 3), "0");
        assert_eq!(sig(123456789.0, 3), "1.23e8");
        assert_eq!(short(2.5e-5), "2.5e-5");
        assert_eq!(short(13.984334944969824), "13.9843");
        assert_eq!(short(400.0), "400");
        assert_eq!(short(0.035), "0.035");
        assert_eq!(short(1e-11), "1e-11");
        assert_eq!(exact(3.927e-7), "3.927e-7");
        assert_eq!(exact(101325.0), "101325");
        assert_eq!(exact(0.0), "0");
        assert_eq!(exact(1.5e9), "1.5e9");
    }

    #[test]
    fn display_units() {
        let mm = DisplayUnit::new("m", "mm").unwrap();
        assert!((mm.convert(3.5e-5) - 0.035).abs() < 1e-15);
        let c = DisplayUnit::new("K", "degC").unwrap();
        assert!((c.convert(373.15) - 100.0).abs() < 1e-12);
        assert!(DisplayUnit::new("m", "furlong").is_none());
    }

    #[test]
    fn table_pads_columns() {
        let mut t = Table::new(&[("name", Align::Left), ("value", Align::Right)]);
        t.row(vec!["a".into(), "1.5".into()]);
        t.row(vec!["longer".into(), "10".into()]);
        assert_eq!(t.render(), "name    value\na         1.5\nlonger     10\n");
    }

    #[test]
    fn loop_csv_rows() {
        let s = LoopSample {
            t: 0.0,
            stroke: 1e-4,
            velocity: 0.1,
            force: 20.0,
            pressure: 5e5,
            leakage_flow: 1e-9,
            check_valve_flow: 0.0,
            ball_lift: 0.0,
        };
        let csv = loop_csv(&[s, s]);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[0], LOOP_CSV_HEADER);
        assert_eq!(lines[1], "0,0.0001,0.1,20,500000,0.000000001,0,0");
        assert_eq!(lines[1].split(',').count(), lines[0].split(',').count());
        let long = loops_csv("leakage.h_m", &[(2.5e-5, &[s][..])]);
        assert!(long.starts_with("leakage.h_m,time_s,"));
        assert!(long.lines().nth(1).unwrap().starts_with("0.000025,0,"));
    }

    #[test]
    fn json_objects_keep_their_order() {
        let p = Pairs(vec![("b", 1), ("a", 2)]);
        assert_eq!(serde_json::to_string(&p).unwrap(), r#"{"b":1,"a":2}"#);
        let params = Params::default();
        let text = serde_json::to_string(&ParamsJson(&params)).unwrap();
        assert!(
            text.starts_with(&format!("{{\"{}\":", PARAMETERS[0].name)),
            "{}",
            text
        );
        assert!(text.contains("\"checkValve.reverseFlow\":true"), "{}", text);
    }
}
