//! The published cases of the paper (Section 3.2, Figs. 9-14) as rig experiments: reading
//! `reported-results.json`, turning each case into parameters, operating point and excitation,
//! and comparing the model's peaks with the paper's.
//!
//! Units of the file: amplitude and gap mm, frequency Hz, supply pressure MPa, temperature
//! degC, air content percent, forces N, pressures MPa, flows mm3/s. The paper's pressures
//! (supply 0.4 MPa, chamber peaks) are read as gauge: the supply is `value + ambient.p`
//! absolute, and the model's chamber peak is compared as `peak - ambient.p`.

use crate::model::oil::CELSIUS;
use crate::model::Operating;
use crate::rig::{self, RigError, RigSettings};
use crate::variables::Params;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// Which peak a case reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Peak force on the guide, N.
    PeakForce,
    /// Peak chamber pressure, MPa (gauge).
    PeakPressure,
    /// Peak leakage flow, mm3/s.
    PeakLeakageFlow,
}

impl Quantity {
    /// Key of the quantity in the file.
    pub fn key(self) -> &'static str {
        match self {
            Quantity::PeakForce => "peak_force",
            Quantity::PeakPressure => "peak_pressure",
            Quantity::PeakLeakageFlow => "peak_leakage_flow",
        }
    }
}

/// Conditions of one case, in the file's units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Conditions {
    /// Excitation frequency (Hz).
    pub frequency: f64,
    /// Excitation amplitude (mm).
    pub amplitude: f64,
    /// Leakage gap (mm).
    pub gap: f64,
    /// Supply pressure (MPa, gauge).
    pub supply_pressure: f64,
    /// Oil temperature (degC).
    pub oil_temperature: f64,
    /// Entrained air (percent).
    pub air_content: f64,
}

/// One published number and the conditions it was obtained at.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PaperCase {
    /// Figure of the paper.
    pub figure: u64,
    /// Name of the varied condition.
    pub vary: String,
    /// All conditions (baseline with the varied one replaced).
    pub conditions: Conditions,
    /// Reported quantity.
    pub quantity: Quantity,
    /// Reported value (file units).
    pub paper: f64,
}

/// The model's peaks in the file's units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelPeaks {
    /// N.
    pub peak_force: f64,
    /// MPa, gauge.
    pub peak_pressure: f64,
    /// mm3/s.
    pub peak_leakage_flow: f64,
}

impl ModelPeaks {
    /// The peaks of a rig run in the file's units; `ambient_p` (Pa) is the zero of the gauge
    /// pressure. Public so that callers who keep the whole [`rig::RigResult`] (loops for
    /// plots) convert exactly as [`run_case`] does.
    pub fn from_rig(r: &rig::RigResult, ambient_p: f64) -> Self {
        ModelPeaks {
            peak_force: r.metrics.peak_force,
            peak_pressure: (r.metrics.peak_pressure - ambient_p) * 1e-6,
            peak_leakage_flow: r.metrics.peak_leakage_flow * 1e9,
        }
    }

    /// The peak a case reports.
    pub fn get(&self, q: Quantity) -> f64 {
        match q {
            Quantity::PeakForce => self.peak_force,
            Quantity::PeakPressure => self.peak_pressure,
            Quantity::PeakLeakageFlow => self.peak_leakage_flow,
        }
    }
}

/// A case with the model's answer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The case.
    #[serde(flatten)]
    pub case: PaperCase,
    /// Model peaks.
    pub model: ModelPeaks,
    /// `(model - paper) / paper` for the reported quantity.
    pub error: f64,
}

fn number(v: &Value, key: &str, what: &str) -> Result<f64, String> {
    v.get(key)
        .and_then(Value::as_f64)
        .ok_or_else(|| format!("{}: missing or non-numeric \"{}\"", what, key))
}

/// The published cases of Section 3.2 as `data/paper/reported-results.json` holds them: facts
/// of the paper, built into the library so that no binary, test or tool depends on a path.
pub const PUBLISHED: &str = include_str!("../data/paper/reported-results.json");

/// The published cases ([`PUBLISHED`]), in the file's order.
pub fn published_cases() -> Vec<PaperCase> {
    parse_cases(PUBLISHED).expect("data/paper/reported-results.json is checked by the tests")
}

/// Reads the cases of `reported-results.json` (the text of the file), in order.
pub fn parse_cases(text: &str) -> Result<Vec<PaperCase>, String> {
    let root: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {}", e))?;
    let base = root.get("baseline").ok_or("missing \"baseline\"")?;
    let baseline = Conditions {
        frequency: number(base, "frequency", "baseline")?,
        amplitude: number(base, "amplitude", "baseline")?,
        gap: number(base, "gap", "baseline")?,
        supply_pressure: number(base, "supply_pressure", "baseline")?,
        oil_temperature: number(base, "oil_temperature", "baseline")?,
        air_content: number(base, "air_content", "baseline")?,
    };
    let cases = root
        .get("cases")
        .and_then(Value::as_array)
        .ok_or("missing \"cases\" array")?;
    let mut out = Vec::with_capacity(cases.len());
    for (i, c) in cases.iter().enumerate() {
        let what = format!("case {}", i + 1);
        let vary = c
            .get("vary")
            .and_then(Value::as_str)
            .ok_or(format!("{}: missing \"vary\"", what))?;
        let mut cond = baseline;
        let value = number(c, vary, &what)?;
        match vary {
            "frequency" => cond.frequency = value,
            "amplitude" => cond.amplitude = value,
            "gap" => cond.gap = value,
            "supply_pressure" => cond.supply_pressure = value,
            "oil_temperature" => cond.oil_temperature = value,
            "air_content" => cond.air_content = value,
            other => return Err(format!("{}: unknown varied condition \"{}\"", what, other)),
        }
        let quantity = [
            Quantity::PeakForce,
            Quantity::PeakPressure,
            Quantity::PeakLeakageFlow,
        ]
        .into_iter()
        .find(|q| c.get(q.key()).is_some())
        .ok_or(format!("{}: no reported peak", what))?;
        out.push(PaperCase {
            figure: c.get("figure").and_then(Value::as_u64).unwrap_or(0),
            vary: vary.to_string(),
            conditions: cond,
            quantity,
            paper: number(c, quantity.key(), &what)?,
        });
    }
    Ok(out)
}

/// Parameters, operating point and rig settings of `conditions` on top of `base`.
pub fn setup(
    base: &Params,
    conditions: &Conditions,
) -> Result<(Params, Operating, RigSettings), RigError> {
    let mut params = base.clone();
    params.set_by_name("leakage.h", conditions.gap * 1e-3)?;
    params.set_by_name("oil.airContent", conditions.air_content * 1e-2)?;
    let operating = Operating {
        supply_p: conditions.supply_pressure * 1e6 + params.ambient_p,
        temperature: conditions.oil_temperature + CELSIUS,
    };
    let settings = RigSettings {
        amplitude: conditions.amplitude * 1e-3,
        frequency: conditions.frequency,
        ..RigSettings::default()
    };
    Ok((params, operating, settings))
}

/// Runs one case with parameter set `base`.
pub fn run_case(base: &Params, case: &PaperCase) -> Result<CaseResult, RigError> {
    let (params, operating, settings) = setup(base, &case.conditions)?;
    let r = rig::run(&params, operating, &settings)?;
    let model = ModelPeaks::from_rig(&r, params.ambient_p);
    let error = (model.get(case.quantity) - case.paper) / case.paper;
    Ok(CaseResult {
        case: case.clone(),
        model,
        error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = r#"{"baseline": {"frequency": 100, "amplitude": 0.2, "gap": 0.035,
        "supply_pressure": 0.4, "oil_temperature": 100, "air_content": 0.1},
        "cases": [{"figure": 10, "vary": "gap", "gap": 0.025, "peak_force": 1942.3},
                  {"figure": 14, "vary": "gap", "gap": 0.045, "peak_leakage_flow": 17533}]}"#;

    #[test]
    fn cases_merge_the_varied_condition_into_the_baseline() {
        let cases = parse_cases(FILE).unwrap();
        assert_eq!(cases.len(), 2);
        assert_eq!(cases[0].conditions.gap, 0.025);
        assert_eq!(cases[0].conditions.amplitude, 0.2);
        assert_eq!(cases[0].quantity, Quantity::PeakForce);
        assert_eq!(cases[1].quantity, Quantity::PeakLeakageFlow);
        let (p, op, s) = setup(&Params::default(), &cases[0].conditions).unwrap();
        assert!((p.leakage_h - 25e-6).abs() < 1e-18);
        assert!((op.supply_p - 501_325.0).abs() < 1e-6);
        assert!((op.temperature - 373.15).abs() < 1e-12);
        assert!((s.amplitude - 0.2e-3).abs() < 1e-18);
    }

    #[test]
    fn bad_files_are_reported() {
        assert!(parse_cases("{").is_err());
        assert!(parse_cases(r#"{"cases": []}"#)
            .unwrap_err()
            .contains("baseline"));
        let unknown = FILE.replace(
            "\"vary\": \"gap\", \"gap\": 0.025",
            "\"vary\": \"speed\", \"speed\": 1",
        );
        assert!(parse_cases(&unknown).unwrap_err().contains("speed"));
    }
}
