//! `modelDescription.xml` (FMI 2.0 Model Exchange and Co-Simulation) generated from the variable table.
//!
//! The committed top-level `modelDescription.xml` and the one packed into the FMU are both
//! this module's output; a unit test fails when the committed copy is stale. The output is
//! reproducible: no `generationDateAndTime`, fixed element and attribute order, numbers in
//! their shortest round-trip form.
//!
//! Rules of the FMI 2.0 standard applied here (section numbers of FMI 2.0.4):
//! - parameters: `variability="fixed"`, `initial="exact"`, with a start value (2.2.7);
//! - inputs: `variability="continuous"`, a start value and no `initial` (the table of
//!   allowed causality/variability/initial combinations in 2.2.7 gives inputs none);
//! - outputs: `variability="continuous"`, `initial="calculated"`, so no start value;
//! - Model Exchange's states and their derivatives ([`variables::LOCALS`]): `causality="local"`,
//!   `initial="calculated"` (the state starts where the model puts it: chamber at supply
//!   pressure, ball seated), each derivative with `derivative=` its state's index;
//! - `ModelStructure/Outputs` lists every output, `Derivatives` every state derivative and
//!   `InitialUnknowns` every calculated output, state and derivative, in `ModelVariables`
//!   order (2.2.8);
//! - a derivative's `dependencies` are the states and inputs its right-hand side reads
//!   ([`model_exchange::DERIVATIVE_DEPENDENCIES`]), an output's those its formula reads at
//!   the current time ([`model_exchange::OUTPUT_DEPENDENCIES`], with why the outputs of the
//!   last Co-Simulation step declare what they declare); both are checked against the model
//!   by tests there that perturb every state and input in every ball mode;
//! - `InitialUnknowns` leave `dependencies` out, "depends on all knowns": in Initialization
//!   Mode the knowns are the inputs and every `initial="exact"` variable, the parameters
//!   included (the schema's fmi2ModelDescription.xsd, `InitialUnknowns/Unknown`), and every
//!   unknown there depends on parameters (the start state is at `supply.p` with the free air
//!   `oil.airContent`, the step Jacobian is `spring.k`), so an exact list would have to name
//!   them; the list is left to the default, which claims no less than is true.
//!
//! std only (the FMU crate builds with rustc 1.63); the writer below escapes every attribute.
//! Over 500 lines with its tests, which check the generated XML against the table line by line.

use crate::fmi2::logging::LOG_CATEGORIES;
use crate::fmi2::model_exchange;
use crate::fmi2::DEFAULT_FMU_TOLERANCE;
use crate::variables::{
    self, Causality, Reading, VarType, Variability, Variable, GUID, MODEL_IDENTIFIER,
};
use std::fmt::Write;

/// One display unit: `display = factor * value + offset` (FMI 2.0 `DisplayUnit`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    /// Name, as used in a variable's `displayUnit`.
    pub name: &'static str,
    /// Factor from the SI unit to the display unit.
    pub factor: f64,
    /// Offset added after the factor (degC only).
    pub offset: f64,
}

/// One SI unit with its exponents of the SI base units and its display units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// Name, as used in the variable table's `unit`.
    pub name: &'static str,
    /// Exponents of kg, m, s, K (the only base units this model needs).
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of K.
    pub k: i32,
    /// Display units offered for this unit.
    pub display: &'static [DisplayUnit],
}

const fn du(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit {
        name,
        factor,
        offset: 0.0,
    }
}

const fn unit(
    name: &'static str,
    kg: i32,
    m: i32,
    s: i32,
    k: i32,
    display: &'static [DisplayUnit],
) -> Unit {
    Unit {
        name,
        kg,
        m,
        s,
        k,
        display,
    }
}

/// Every unit the table may use, in the order of `UnitDefinitions`.
pub const UNITS: &[Unit] = &[
    unit("m", 0, 1, 0, 0, &[du("mm", 1e3), du("um", 1e6)]),
    unit("m/s", 0, 1, -1, 0, &[]),
    unit("Pa", 1, -1, -2, 0, &[du("MPa", 1e-6)]),
    unit(
        "K",
        0,
        0,
        0,
        1,
        &[DisplayUnit {
            name: "degC",
            factor: 1.0,
            offset: -crate::model::oil::CELSIUS,
        }],
    ),
    unit("N", 1, 1, -2, 0, &[]),
    unit("m3/s", 0, 3, -1, 0, &[du("mm3/s", 1e9), du("L/min", 6e4)]),
    unit("m3", 0, 3, 0, 0, &[du("mm3", 1e9)]),
    unit("kg", 1, 0, 0, 0, &[du("g", 1e3)]),
    unit("N/m", 1, 0, -2, 0, &[du("N/mm", 1e-3)]),
    unit("N.s/m", 1, 0, -1, 0, &[du("N.s/mm", 1e-3)]),
    unit("Pa/m", 1, -2, -2, 0, &[du("MPa/mm", 1e-9)]),
    unit("Pa.s/m", 1, -2, -1, 0, &[du("MPa.s/mm", 1e-9)]),
    unit("m2/s", 0, 2, -1, 0, &[du("mm2/s", 1e6)]),
    unit("kg/m3", 1, -3, 0, 0, &[]),
    unit("Pa.s", 1, -1, -1, 0, &[du("mPa.s", 1e3)]),
    unit("1/K", 0, 0, 0, -1, &[]),
    unit("s", 0, 0, 1, 0, &[du("ms", 1e3)]),
    // (m3/s) / Pa = m^4 kg^-1 s
    unit("m3/(s.Pa)", -1, 4, 1, 0, &[]),
    unit("1", 0, 0, 0, 0, &[]),
    unit("1/s", 0, 0, -1, 0, &[]),
    unit("m/s2", 0, 1, -2, 0, &[]),
];

/// The model's `description` (FMI 2.0 and 3.0).
pub const DESCRIPTION: &str = "Hydraulic automatic tensioner of an engine timing-chain drive \
     (Feng, Yang, Wang): plunger stroke and velocity in, force on the chain guide out";

/// `DefaultExperiment`: ten cycles of the paper's 100 Hz excitation.
pub const DEFAULT_START_TIME: f64 = 0.0;
/// Default stop time (s).
pub const DEFAULT_STOP_TIME: f64 = 0.1;
/// Default communication step (s): 1000 steps per cycle at 100 Hz.
pub const DEFAULT_STEP_SIZE: f64 = 1e-5;

/// The unit called `name` in [`UNITS`].
pub fn unit_by_name(name: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.name == name)
}

/// 1-based index of every variable in `ModelVariables` (what `ModelStructure` refers to).
fn indexed() -> impl Iterator<Item = (usize, &'static Variable)> {
    variables::all().enumerate().map(|(i, v)| (i + 1, v))
}

/// The complete `modelDescription.xml`, UTF-8, `\n` line ends, ending with a newline.
///
/// # Panics
/// If a variable's unit or display unit is missing from [`UNITS`]; the unit tests check
/// that this never happens for the table as committed.
pub fn model_description_xml() -> String {
    let mut w = XmlWriter::new();
    w.declaration();
    w.open(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", MODEL_IDENTIFIER.into()),
            ("guid", GUID.into()),
            ("description", DESCRIPTION.into()),
            ("version", env!("CARGO_PKG_VERSION").into()),
            (
                "generationTool",
                format!(
                    "{} {} (src/model_description.rs)",
                    env!("CARGO_PKG_NAME"),
                    env!("CARGO_PKG_VERSION")
                ),
            ),
            ("variableNamingConvention", "structured".into()),
            (
                "numberOfEventIndicators",
                model_exchange::EVENT_INDICATORS.to_string(),
            ),
        ],
    );

    // Model Exchange first, as the schema orders them; the same binary serves both.
    w.empty(
        "ModelExchange",
        &[
            ("modelIdentifier", MODEL_IDENTIFIER.into()),
            ("needsExecutionTool", "false".into()),
            ("completedIntegratorStepNotNeeded", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "false".into()),
            ("canSerializeFMUstate", "false".into()),
            ("providesDirectionalDerivative", "false".into()),
        ],
    );

    w.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", MODEL_IDENTIFIER.into()),
            ("needsExecutionTool", "false".into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("canInterpolateInputs", "true".into()),
            ("maxOutputDerivativeOrder", "0".into()),
            ("canRunAsynchronuously", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            ("providesDirectionalDerivative", "false".into()),
        ],
    );

    unit_definitions(&mut w);
    log_categories(&mut w);
    default_experiment(&mut w);

    w.open("ModelVariables", &[]);
    for v in variables::all() {
        scalar_variable(&mut w, v);
    }
    w.close("ModelVariables");

    // Each Unknown names its variable in a comment: the index alone says nothing to a reader,
    // and comments here (rather than above every ScalarVariable) keep a new parameter's diff
    // to its own lines.
    w.open("ModelStructure", &[]);
    w.open("Outputs", &[]);
    for (index, v) in indexed().filter(|(_, v)| v.causality == Causality::Output) {
        let (states, inputs) = model_exchange::output_dependencies(v.vr);
        w.empty(
            "Unknown",
            &[
                ("index", index.to_string()),
                ("dependencies", dependency_indices(states, inputs)),
            ],
        );
        w.trailing_comment(v.name);
    }
    w.close("Outputs");
    w.open("Derivatives", &[]);
    for (index, v) in indexed() {
        if let Some(Reading::Derivative(i)) = v.reading {
            let (states, inputs) = model_exchange::DERIVATIVE_DEPENDENCIES[i];
            w.empty(
                "Unknown",
                &[
                    ("index", index.to_string()),
                    ("dependencies", dependency_indices(states, inputs)),
                ],
            );
            w.trailing_comment(v.name);
        }
    }
    w.close("Derivatives");
    // Every calculated output, state and derivative (FMI 2.0.4, 2.2.8), on all knowns
    // (module docs); not the event indicators, locals that are neither.
    w.open("InitialUnknowns", &[]);
    for (index, v) in indexed().filter(|(_, v)| {
        v.causality == Causality::Output
            || matches!(v.reading, Some(Reading::State(_) | Reading::Derivative(_)))
    }) {
        w.empty("Unknown", &[("index", index.to_string())]);
        w.trailing_comment(v.name);
    }
    w.close("InitialUnknowns");
    w.close("ModelStructure");

    w.close("fmiModelDescription");
    w.finish()
}

/// `UnitDefinitions`: every unit of [`UNITS`] a table variable uses, with its display units
/// (the same form in FMI 2.0 and 3.0: fmi2Unit.xsd and fmi3Unit.xsd agree).
pub(crate) fn unit_definitions(w: &mut XmlWriter) {
    w.open("UnitDefinitions", &[]);
    for u in UNITS
        .iter()
        .filter(|u| variables::all().any(|v| v.unit == u.name))
    {
        w.open("Unit", &[("name", u.name.into())]);
        let exps: Vec<(&str, String)> = [("kg", u.kg), ("m", u.m), ("s", u.s), ("K", u.k)]
            .iter()
            .filter(|(_, e)| *e != 0)
            .map(|(n, e)| (*n, e.to_string()))
            .collect();
        w.empty("BaseUnit", &exps);
        for d in u.display {
            let mut attrs = vec![("name", d.name.into()), ("factor", real(d.factor))];
            if d.offset != 0.0 {
                attrs.push(("offset", real(d.offset)));
            }
            w.empty("DisplayUnit", &attrs);
        }
        w.close("Unit");
    }
    w.close("UnitDefinitions");
}

/// `LogCategories` from [`LOG_CATEGORIES`] (the same in FMI 2.0 and 3.0).
pub(crate) fn log_categories(w: &mut XmlWriter) {
    w.open("LogCategories", &[]);
    for (name, description) in LOG_CATEGORIES {
        w.empty(
            "Category",
            &[
                ("name", (*name).into()),
                ("description", (*description).into()),
            ],
        );
    }
    w.close("LogCategories");
}

/// `DefaultExperiment` (the same in FMI 2.0 and 3.0).
pub(crate) fn default_experiment(w: &mut XmlWriter) {
    w.empty(
        "DefaultExperiment",
        &[
            ("startTime", real(DEFAULT_START_TIME)),
            ("stopTime", real(DEFAULT_STOP_TIME)),
            ("tolerance", real(DEFAULT_FMU_TOLERANCE)),
            ("stepSize", real(DEFAULT_STEP_SIZE)),
        ],
    );
}

fn scalar_variable(w: &mut XmlWriter, v: &Variable) {
    w.open("ScalarVariable", &variable_attrs(v));
    match v.ty {
        VarType::Real => {
            let mut attrs = real_attrs(v);
            // Derivatives have no range, so this is where FMI 2.0's order puts it too.
            if let Some(Reading::Derivative(i)) = v.reading {
                attrs.push(("derivative", state_index(i).to_string()));
            }
            w.empty("Real", &attrs);
        }
        VarType::Boolean => w.empty("Boolean", &boolean_attrs(v)),
    }
    w.close("ScalarVariable");
}

/// A variable's `name`, `valueReference`, `description`, `causality`, `variability` and
/// `initial`: the same attributes and rules in FMI 2.0 and 3.0 (module docs).
pub(crate) fn variable_attrs(v: &Variable) -> Vec<(&'static str, String)> {
    let (causality, initial) = match v.causality {
        Causality::Parameter => ("parameter", Some("exact")),
        Causality::Input => ("input", None),
        Causality::Output => ("output", Some("calculated")),
        Causality::Local => ("local", Some("calculated")),
    };
    let variability = match v.variability {
        Variability::Fixed => "fixed",
        Variability::Continuous => "continuous",
    };
    let mut attrs = vec![
        ("name", v.name.into()),
        ("valueReference", v.vr.to_string()),
        ("description", v.description.into()),
        ("causality", causality.into()),
        ("variability", variability.into()),
    ];
    if let Some(initial) = initial {
        attrs.push(("initial", initial.into()));
    }
    attrs
}

/// The start value written: exactly when the standard requires one (initial exact, or an
/// input); with initial="calculated" it is forbidden.
fn written_start(v: &Variable) -> Option<f64> {
    match v.causality {
        Causality::Output | Causality::Local => None,
        _ => v.start,
    }
}

/// A Real's (FMI 3.0: Float64's) `unit`, `displayUnit`, `start`, `min` and `max`.
///
/// # Panics
/// If the unit or display unit is not in [`UNITS`] (module docs of [`model_description_xml`]).
pub(crate) fn real_attrs(v: &Variable) -> Vec<(&'static str, String)> {
    let mut attrs = Vec::new();
    // A Real without a unit (the event indicators: a length or a force by mode).
    let u = (!v.unit.is_empty()).then(|| {
        unit_by_name(v.unit)
            .unwrap_or_else(|| panic!("{}: unit {:?} is not in UNITS", v.name, v.unit))
    });
    if let Some(u) = u {
        attrs.push(("unit", u.name.into()));
    }
    if let (Some(d), Some(u)) = (v.display_unit, u) {
        assert!(
            u.display.iter().any(|x| x.name == d),
            "{}: display unit {:?} is not defined for {:?}",
            v.name,
            d,
            u.name
        );
        attrs.push(("displayUnit", d.into()));
    }
    if let Some(s) = written_start(v) {
        attrs.push(("start", real(s)));
    }
    if let Some((min, max)) = v.range.bounds() {
        attrs.push(("min", real(min)));
        attrs.push(("max", real(max)));
    }
    attrs
}

/// A Boolean's `start`, if written.
pub(crate) fn boolean_attrs(v: &Variable) -> Vec<(&'static str, String)> {
    written_start(v)
        .map(|s| ("start", if s != 0.0 { "true" } else { "false" }.into()))
        .into_iter()
        .collect()
}

/// A `dependencies` attribute: the `ModelVariables` indices of states `states` and inputs
/// `inputs`, ascending as FMI 2.0 wants them (empty: depends on none).
fn dependency_indices(states: &[usize], inputs: &[u32]) -> String {
    let mut deps: Vec<usize> = states
        .iter()
        .map(|&j| state_index(j))
        .chain(inputs.iter().map(|&r| vr_index(r)))
        .collect();
    deps.sort_unstable();
    let deps: Vec<String> = deps.iter().map(usize::to_string).collect();
    deps.join(" ")
}

/// 1-based `ModelVariables` index of the variable with value reference `r`.
///
/// # Panics
/// If `r` is not in the table (the dependency lists name only table rows; a unit test
/// writes the whole description).
fn vr_index(r: u32) -> usize {
    indexed()
        .find(|(_, v)| v.vr == r)
        .map(|(i, _)| i)
        .unwrap_or_else(|| panic!("value reference {} is not in the table", r))
}

/// 1-based `ModelVariables` index of continuous state `i`.
///
/// # Panics
/// If state `i` has no row in [`variables::LOCALS`].
fn state_index(i: usize) -> usize {
    indexed()
        .find(|(_, v)| v.reading == Some(Reading::State(i)))
        .map(|(i, _)| i)
        .unwrap_or_else(|| panic!("state {} has no variable", i))
}

/// An `xs:double` in its shortest round-trip form: plain notation for everyday magnitudes,
/// exponent notation for very small or large ones (`1e-11` rather than `0.00000000001`).
pub fn real(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e7).contains(&a) {
        format!("{}", x)
    } else {
        format!("{:e}", x)
    }
}

/// Escapes text for an attribute value in double quotes (also for comments' text).
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Attribute-value normalization would turn raw whitespace into spaces.
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            _ => out.push(c),
        }
    }
    out
}

/// A minimal indenting XML writer: elements, attributes in the given order, comments (shared
/// with [`crate::model_description_fmi3`] and [`crate::terminals_and_icons`]).
pub(crate) struct XmlWriter {
    out: String,
    depth: usize,
}

impl XmlWriter {
    pub(crate) fn new() -> Self {
        XmlWriter {
            out: String::new(),
            depth: 0,
        }
    }

    pub(crate) fn declaration(&mut self) {
        self.out
            .push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    }

    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
    }

    /// `<name a="..."`; the long top-level elements get one attribute per line (as in the
    /// Reference FMUs), everything below stays on one line so a variable is one grep hit.
    fn start_tag(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.indent();
        self.out.push('<');
        self.out.push_str(name);
        let multiline = self.depth <= 1 && attrs.len() > 2;
        for (key, value) in attrs {
            if multiline {
                self.out.push('\n');
                self.depth += 2;
                self.indent();
                self.depth -= 2;
            } else {
                self.out.push(' ');
            }
            // Writing to a String cannot fail.
            let _ = write!(self.out, "{}=\"{}\"", key, escape(value));
        }
    }

    pub(crate) fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.start_tag(name, attrs);
        self.out.push_str(">\n");
        self.depth += 1;
    }

    pub(crate) fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.start_tag(name, attrs);
        self.out.push_str("/>\n");
    }

    pub(crate) fn close(&mut self, name: &str) {
        self.depth -= 1;
        self.indent();
        let _ = writeln!(self.out, "</{}>", name);
    }

    /// Appends ` <!-- text -->` to the line just written.
    pub(crate) fn trailing_comment(&mut self, text: &str) {
        assert!(
            !text.contains("--"),
            "'--' is not allowed in an XML comment"
        );
        debug_assert!(self.out.ends_with('\n'));
        self.out.pop();
        let _ = writeln!(self.out, " <!-- {} -->", escape(text));
    }

    pub(crate) fn finish(self) -> String {
        assert_eq!(self.depth, 0, "unbalanced XML elements");
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The command that rewrites the committed file; named in the failure message.
    const REGENERATE: &str = "cargo run -p fmu-pack -- --xml-only";

    #[test]
    fn committed_model_description_is_current() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription.xml");
        let committed = std::fs::read_to_string(path).unwrap_or_default();
        let generated = model_description_xml();
        if committed != generated {
            let line = committed
                .lines()
                .zip(generated.lines())
                .position(|(a, b)| a != b)
                .map_or(
                    committed.lines().count().min(generated.lines().count()),
                    |i| i,
                )
                + 1;
            panic!(
                "{} is not what src/model_description.rs generates from src/variables.rs \
                 (first difference at line {}); regenerate it with `{}` and commit it",
                path, line, REGENERATE
            );
        }
    }

    #[test]
    fn every_unit_and_display_unit_of_the_table_is_defined() {
        // Only the event indicators are Reals without a unit (a length or a force by mode).
        let unitless = |v: &Variable| matches!(v.reading, Some(Reading::Indicator(_)));
        for v in variables::all().filter(|v| v.ty == VarType::Real && !unitless(v)) {
            let u = unit_by_name(v.unit)
                .unwrap_or_else(|| panic!("{}: unit {:?} missing from UNITS", v.name, v.unit));
            if let Some(d) = v.display_unit {
                assert!(
                    u.display.iter().any(|x| x.name == d),
                    "{}: display unit {}",
                    v.name,
                    d
                );
            }
        }
        for v in variables::all().filter(|v| v.ty == VarType::Boolean || unitless(v)) {
            assert_eq!(
                v.unit, "",
                "{}: a Boolean or an indicator has no unit",
                v.name
            );
            assert_eq!(v.display_unit, None, "{}", v.name);
        }
    }

    #[test]
    fn display_unit_factors_are_consistent_with_their_names() {
        let d = |u: &str, d: &str| {
            *unit_by_name(u)
                .unwrap()
                .display
                .iter()
                .find(|x| x.name == d)
                .unwrap()
        };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        // 0.035 mm gap, 0.4 MPa, 100 degC, 1 L/min = 16666.67 mm3/s, 10 mm2/s, 1 g.
        assert!(close(d("m", "mm").factor * 35e-6, 0.035));
        assert!(close(d("Pa", "MPa").factor * 0.4e6, 0.4));
        let c = d("K", "degC");
        assert!(close(c.factor * 373.15 + c.offset, 100.0));
        let q = 1.0 / d("m3/s", "L/min").factor;
        assert!(close(q * d("m3/s", "mm3/s").factor, 1e6 / 60.0));
        assert!(close(d("m2/s", "mm2/s").factor * 10e-6, 10.0));
        assert!(close(d("kg", "g").factor * 1e-3, 1.0));
        assert!(close(d("N/m", "N/mm").factor * 1000.0, 1.0));
        assert!(close(d("Pa.s", "mPa.s").factor * 5e-3, 5.0));
    }

    #[test]
    fn value_references_and_names_are_unique() {
        let vars: Vec<_> = variables::all().collect();
        for (i, a) in vars.iter().enumerate() {
            for b in &vars[i + 1..] {
                assert_ne!(a.vr, b.vr, "{} and {}", a.name, b.name);
                assert_ne!(a.name, b.name);
            }
        }
    }

    #[test]
    fn structure_lists_every_output_by_its_index() {
        let xml = model_description_xml();
        let outputs: Vec<usize> = indexed()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(i, _)| i)
            .collect();
        assert_eq!(outputs.len(), variables::OUTPUTS.len());
        let mut initial = outputs.clone();
        initial.extend(
            indexed()
                .filter(|(_, v)| v.causality == Causality::Local)
                .filter(|(_, v)| !matches!(v.reading, Some(Reading::Indicator(_))))
                .map(|(i, _)| i),
        );
        let derivatives: Vec<usize> = indexed()
            .filter(|(_, v)| matches!(v.reading, Some(Reading::Derivative(_))))
            .map(|(i, _)| i)
            .collect();
        assert_eq!(derivatives.len(), model_exchange::STATES);
        for (list, expected) in [
            ("Outputs", &outputs),
            ("Derivatives", &derivatives),
            ("InitialUnknowns", &initial),
        ] {
            let start = xml.find(&format!("<{}>", list)).unwrap();
            let end = xml.find(&format!("</{}>", list)).unwrap();
            let found: Vec<usize> = xml[start..end]
                .match_indices("index=\"")
                .map(|(p, m)| {
                    let rest = &xml[start + p + m.len()..];
                    rest[..rest.find('"').unwrap()].parse().unwrap()
                })
                .collect();
            assert_eq!(&found, expected, "{}", list);
        }
    }

    #[test]
    fn starts_follow_causality() {
        let xml = model_description_xml();
        // Every ScalarVariable block: outputs and locals (calculated) have no start, the rest
        // have one.
        for block in xml.split("<ScalarVariable").skip(1) {
            let block = &block[..block.find("</ScalarVariable>").unwrap()];
            let is_output =
                block.contains("causality=\"output\"") || block.contains("causality=\"local\"");
            assert_eq!(block.contains("start="), !is_output, "{}", block);
            assert_eq!(block.contains("initial="), !block.contains("\"input\""));
        }
        assert!(xml.contains("<Boolean start=\"true\"/>"));
        assert!(xml.contains("<Boolean start=\"false\"/>"));
    }

    #[test]
    fn reals_round_trip_and_read_well() {
        for x in [
            0.0, 35e-6, 1e-11, 101_325.0, 1.5e9, -273.15, 6e4, 0.4e6, 392.7e-9,
        ] {
            assert_eq!(real(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(real(1e-11), "1e-11");
        assert_eq!(real(101_325.0), "101325");
        assert_eq!(real(1.5e9), "1.5e9");
        assert_eq!(real(0.001), "0.001");
    }

    #[test]
    fn attributes_are_escaped() {
        assert_eq!(
            escape("a<b & \"c\" 'd'>\n"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;&#10;"
        );
    }

    #[test]
    fn output_is_reproducible_and_has_no_date() {
        let a = model_description_xml();
        assert_eq!(a, model_description_xml());
        assert!(!a.contains("generationDateAndTime"));
        assert!(a.ends_with("</fmiModelDescription>\n"));
    }
}
