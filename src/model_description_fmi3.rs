//! `modelDescription.xml` of the FMI 3.0 archive (`HydraulicTensioner-fmi3.fmu`), generated
//! from the same variable table as the FMI 2.0 one ([`crate::model_description`], whose
//! writer, units and variable attributes it reuses), committed as `fmi3/modelDescription.xml`.
//!
//! Its own module rather than a branch inside the FMI 2.0 generator: the two standards share
//! the variables' attributes but not the document around them (interface elements, the
//! independent variable, value references instead of indices in `ModelStructure`, which
//! knowns a dependency list names), and each file reads top to bottom as its standard's
//! layout.
//!
//! Rules of the FMI 3.0 standard applied here (section numbers of FMI 3.0.2):
//! - `instantiationToken` is FMI 2.0's `guid` ([`GUID`]): one table, one token;
//! - exactly one variable with `causality="independent"`, `time` at value reference
//!   [`vr::TIME`] (2.4.7.4), first; then the table's variables as in FMI 2.0, `Real` written
//!   as `<Float64>` and `Boolean` as `<Boolean>`, with the same causality, variability,
//!   `initial` and start values (the FMI 2.0 rules of [`crate::model_description`] are FMI
//!   3.0's too);
//! - a state derivative's `derivative` is its state's value reference (FMI 2.0: an index);
//! - `reinit="true"` on the states an event changes (the ball's lift and velocity:
//!   [`REINIT_STATES`]); FMI 3.0 says a state without it is never reinitialized at an event;
//! - `ModelStructure` (2.4.8): `<Output>` for every output, `<ContinuousStateDerivative>` for
//!   every derivative in the state vector's order (it defines `fmi3GetContinuousStates`'
//!   order), `<InitialUnknown>` for every calculated output, state and derivative, and
//!   `<EventIndicator>` for both indicators (which must not be initial unknowns);
//! - dependencies are value references, and the knowns of `Output`,
//!   `ContinuousStateDerivative` and `EventIndicator` are the inputs, the states, the
//!   independent variable **and the parameters** (FMI 2.0's leave the parameters out).
//!   Every list names the states and inputs of
//!   [`model_exchange::OUTPUT_DEPENDENCIES`] / [`model_exchange::DERIVATIVE_DEPENDENCIES`] /
//!   [`model_exchange::INDICATOR_DEPENDENCIES`] (checked by perturbation there) plus every
//!   parameter: "not listed" means "partial derivative identically zero", per-parameter
//!   lists would need a perturbation test of their own for each of some 40 parameters, and
//!   a parameter listed that does not matter costs an importer nothing (it cannot change
//!   during the run). Nothing depends on `time` explicitly (the plunger's motion enters only
//!   through the inputs), so `time` is in no list;
//! - `InitialUnknown` leaves `dependencies` out, "depends on all knowns", for the reason FMI
//!   2.0's module gives (every initial unknown depends on parameters);
//! - the capability flags are [`crate::fmi3`]'s constants; the flags without one there are
//!   features this FMU does not have (intermediate update, early return, evaluate discrete
//!   states, execution tool), written `false` explicitly so the file says so.
//!
//! Over 500 lines with its tests, which check the generated XML against the table and the
//! Model Exchange dependency tables element by element.

use crate::fmi2::model_exchange;
use crate::fmi3;
use crate::model::tensioner::{W, X};
use crate::model_description::{
    boolean_attrs, default_experiment, log_categories, real_attrs, unit_definitions,
    variable_attrs, XmlWriter, DESCRIPTION,
};
use crate::variables::{self, vr, Causality, Reading, VarType, Variable, GUID, MODEL_IDENTIFIER};

/// The states an event changes (`Tensioner::apply_event` sets the ball's lift and velocity,
/// nothing else): `reinit="true"` on their variables.
pub const REINIT_STATES: [usize; 2] = [X, W];

fn flag(b: bool) -> String {
    if b { "true" } else { "false" }.into()
}

/// The complete FMI 3.0 `modelDescription.xml`, UTF-8, `\n` line ends, ending with a newline.
///
/// # Panics
/// As [`crate::model_description::model_description_xml`]: if a unit is missing from the
/// table of units (the unit tests write the whole description).
pub fn model_description_fmi3_xml() -> String {
    let mut w = XmlWriter::new();
    w.declaration();
    w.open(
        "fmiModelDescription",
        &[
            ("fmiVersion", fmi3::VERSION.into()),
            ("modelName", MODEL_IDENTIFIER.into()),
            ("instantiationToken", GUID.into()),
            ("description", DESCRIPTION.into()),
            ("version", env!("CARGO_PKG_VERSION").into()),
            (
                "generationTool",
                format!(
                    "{} {} (src/model_description_fmi3.rs)",
                    env!("CARGO_PKG_NAME"),
                    env!("CARGO_PKG_VERSION")
                ),
            ),
            ("variableNamingConvention", "structured".into()),
        ],
    );

    // Model Exchange first, as fmi3ModelDescription.xsd orders them; one binary serves both.
    let me_states = flag(fmi3::MODEL_EXCHANGE_FMU_STATES);
    w.empty(
        "ModelExchange",
        &[
            ("modelIdentifier", MODEL_IDENTIFIER.into()),
            ("needsExecutionTool", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canGetAndSetFMUState", me_states.clone()),
            ("canSerializeFMUState", me_states),
            (
                "providesDirectionalDerivatives",
                flag(fmi3::PROVIDES_DIRECTIONAL_DERIVATIVES),
            ),
            (
                "providesAdjointDerivatives",
                flag(fmi3::PROVIDES_DIRECTIONAL_DERIVATIVES),
            ),
            (
                "needsCompletedIntegratorStep",
                flag(fmi3::NEEDS_COMPLETED_INTEGRATOR_STEP),
            ),
            ("providesEvaluateDiscreteStates", "false".into()),
        ],
    );

    let cs_states = flag(fmi3::CO_SIMULATION_FMU_STATES);
    w.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", MODEL_IDENTIFIER.into()),
            ("needsExecutionTool", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canGetAndSetFMUState", cs_states.clone()),
            ("canSerializeFMUState", cs_states),
            (
                "providesDirectionalDerivatives",
                flag(fmi3::PROVIDES_DIRECTIONAL_DERIVATIVES),
            ),
            (
                "providesAdjointDerivatives",
                flag(fmi3::PROVIDES_DIRECTIONAL_DERIVATIVES),
            ),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            (
                "maxOutputDerivativeOrder",
                fmi3::MAX_OUTPUT_DERIVATIVE_ORDER.to_string(),
            ),
            ("providesIntermediateUpdate", "false".into()),
            ("mightReturnEarlyFromDoStep", "false".into()),
            ("canReturnEarlyAfterIntermediateUpdate", "false".into()),
            ("hasEventMode", flag(fmi3::HAS_EVENT_MODE)),
            ("providesEvaluateDiscreteStates", "false".into()),
        ],
    );

    unit_definitions(&mut w);
    log_categories(&mut w);
    default_experiment(&mut w);

    w.open("ModelVariables", &[]);
    w.empty(
        "Float64",
        &[
            ("name", "time".into()),
            ("valueReference", vr::TIME.to_string()),
            ("description", "Simulation time".into()),
            ("causality", "independent".into()),
            ("variability", "continuous".into()),
            ("unit", "s".into()),
        ],
    );
    for v in variables::all() {
        variable(&mut w, v);
    }
    w.close("ModelVariables");

    w.open("ModelStructure", &[]);
    for v in variables::OUTPUTS {
        let (states, inputs) = model_exchange::output_dependencies(v.vr);
        unknown(&mut w, "Output", v, Some(dependencies(states, inputs)));
    }
    for i in 0..model_exchange::STATES {
        let (states, inputs) = model_exchange::DERIVATIVE_DEPENDENCIES[i];
        let deps = dependencies(states, inputs);
        unknown(
            &mut w,
            "ContinuousStateDerivative",
            by_reading(Reading::Derivative(i)),
            Some(deps),
        );
    }
    for v in variables::all().filter(|v| is_initial_unknown(v)) {
        unknown(&mut w, "InitialUnknown", v, None);
    }
    for k in 0..model_exchange::EVENT_INDICATORS {
        let (states, inputs) = model_exchange::INDICATOR_DEPENDENCIES[k];
        let deps = dependencies(states, inputs);
        unknown(
            &mut w,
            "EventIndicator",
            by_reading(Reading::Indicator(k)),
            Some(deps),
        );
    }
    w.close("ModelStructure");

    w.close("fmiModelDescription");
    w.finish()
}

/// A table variable as `<Float64>` or `<Boolean>`.
fn variable(w: &mut XmlWriter, v: &Variable) {
    let mut attrs = variable_attrs(v);
    match v.ty {
        VarType::Real => {
            attrs.extend(real_attrs(v));
            match v.reading {
                Some(Reading::Derivative(i)) => {
                    let state = by_reading(Reading::State(i));
                    attrs.push(("derivative", state.vr.to_string()));
                }
                Some(Reading::State(i)) if REINIT_STATES.contains(&i) => {
                    attrs.push(("reinit", "true".into()));
                }
                _ => {}
            }
            w.empty("Float64", &attrs);
        }
        VarType::Boolean => {
            attrs.extend(boolean_attrs(v));
            w.empty("Boolean", &attrs);
        }
    }
}

/// An output, state or derivative computed in Initialization Mode (FMI 3.0.2, 2.4.8); not the
/// event indicators, which the standard keeps out of the list.
fn is_initial_unknown(v: &Variable) -> bool {
    v.causality == Causality::Output
        || matches!(v.reading, Some(Reading::State(_) | Reading::Derivative(_)))
}

/// One `ModelStructure` element for `v`, with the variable's name as a trailing comment.
fn unknown(w: &mut XmlWriter, element: &str, v: &Variable, deps: Option<String>) {
    let mut attrs = vec![("valueReference", v.vr.to_string())];
    if let Some(deps) = deps {
        attrs.push(("dependencies", deps));
    }
    w.empty(element, &attrs);
    w.trailing_comment(v.name);
}

/// A `dependencies` attribute: the value references of states `states`, inputs `inputs` and
/// every parameter (module docs), ascending.
fn dependencies(states: &[usize], inputs: &[u32]) -> String {
    let mut deps: Vec<u32> = states
        .iter()
        .map(|&i| by_reading(Reading::State(i)).vr)
        .chain(inputs.iter().copied())
        .chain(variables::PARAMETERS.iter().map(|p| p.vr))
        .collect();
    deps.sort_unstable();
    let deps: Vec<String> = deps.iter().map(u32::to_string).collect();
    deps.join(" ")
}

/// The variable that reads `reading` (a state, a derivative or an indicator).
///
/// # Panics
/// If no row reads it (the unit tests write every state's, derivative's and indicator's).
fn by_reading(reading: Reading) -> &'static Variable {
    variables::all()
        .find(|v| v.reading == Some(reading))
        .unwrap_or_else(|| panic!("no variable reads {:?}", reading))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The command that rewrites the committed file; named in the failure message.
    const REGENERATE: &str = "cargo run -p fmu-pack -- --xml-only";

    /// The committed copy of the FMI 3.0 description.
    const COMMITTED: &str = "fmi3/modelDescription.xml";

    /// The value of attribute `key` on a one-line element `line`.
    fn attr<'a>(line: &'a str, key: &str) -> Option<&'a str> {
        let pat = format!(" {}=\"", key);
        let start = line.find(&pat)? + pat.len();
        Some(&line[start..start + line[start..].find('"')?])
    }

    /// The lines of the elements `<name ...` (variables and structure are one line each).
    fn elements<'a>(xml: &'a str, name: &str) -> Vec<&'a str> {
        let open = format!("<{} ", name);
        xml.lines()
            .map(str::trim_start)
            .filter(|l| l.starts_with(&open))
            .collect()
    }

    fn vrs(lines: &[&str]) -> Vec<u32> {
        lines
            .iter()
            .map(|l| attr(l, "valueReference").unwrap().parse().unwrap())
            .collect()
    }

    #[test]
    fn committed_fmi3_model_description_is_current() {
        let path = format!("{}/{}", env!("CARGO_MANIFEST_DIR"), COMMITTED);
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        let generated = model_description_fmi3_xml();
        if committed != generated {
            let line = committed
                .lines()
                .zip(generated.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(committed.lines().count().min(generated.lines().count()))
                + 1;
            panic!(
                "{} is not what src/model_description_fmi3.rs generates from src/variables.rs \
                 (first difference at line {}); regenerate it with `{}` and commit it",
                path, line, REGENERATE
            );
        }
    }

    #[test]
    fn time_first_then_every_table_variable_once_with_its_type() {
        let xml = model_description_fmi3_xml();
        let vars: Vec<&str> = xml
            .lines()
            .map(str::trim_start)
            .filter(|l| l.starts_with("<Float64 ") || l.starts_with("<Boolean "))
            .collect();
        assert_eq!(attr(vars[0], "name"), Some("time"));
        assert_eq!(attr(vars[0], "causality"), Some("independent"));
        assert_eq!(attr(vars[0], "valueReference"), Some("0"));
        assert!(xml.contains("<Unit name=\"s\">"), "time's unit is defined");
        assert_eq!(xml.matches("\"independent\"").count(), 1);
        let table: Vec<&Variable> = variables::all().collect();
        assert_eq!(vars.len(), table.len() + 1);
        for (line, v) in vars[1..].iter().zip(table) {
            assert_eq!(attr(line, "name"), Some(v.name));
            assert_eq!(attr(line, "valueReference"), Some(&*v.vr.to_string()));
            let element = match v.ty {
                VarType::Real => "<Float64 ",
                VarType::Boolean => "<Boolean ",
            };
            assert!(line.starts_with(element), "{}", line);
            let unit = (!v.unit.is_empty()).then_some(v.unit);
            assert_eq!(attr(line, "unit"), unit, "{}", v.name);
            // Start values exactly where FMI 2.0 writes them, in the same form.
            let start = match v.causality {
                Causality::Parameter | Causality::Input => v.start,
                _ => None,
            };
            assert_eq!(attr(line, "start").is_some(), start.is_some(), "{}", v.name);
            if let (Some(s), VarType::Real) = (start, v.ty) {
                assert_eq!(attr(line, "start").unwrap().parse::<f64>().unwrap(), s);
            }
        }
    }

    #[test]
    fn derivatives_name_their_states_by_value_reference_and_events_reinit_the_ball() {
        let xml = model_description_fmi3_xml();
        let floats = elements(&xml, "Float64");
        let find = |r: Reading| {
            let v = by_reading(r);
            *floats
                .iter()
                .find(|l| attr(l, "name") == Some(v.name))
                .unwrap()
        };
        for i in 0..model_exchange::STATES {
            let state = by_reading(Reading::State(i));
            let der = find(Reading::Derivative(i));
            assert_eq!(attr(der, "derivative"), Some(&*state.vr.to_string()));
            let reinit = attr(find(Reading::State(i)), "reinit");
            assert_eq!(
                reinit == Some("true"),
                REINIT_STATES.contains(&i),
                "state {}",
                i
            );
        }
        assert_eq!(xml.matches("reinit=").count(), REINIT_STATES.len());
    }

    #[test]
    fn structure_lists_outputs_derivatives_initial_unknowns_and_indicators() {
        let xml = model_description_fmi3_xml();
        let outputs: Vec<u32> = variables::OUTPUTS.iter().map(|v| v.vr).collect();
        assert_eq!(vrs(&elements(&xml, "Output")), outputs);
        let derivatives: Vec<u32> = (0..model_exchange::STATES)
            .map(|i| by_reading(Reading::Derivative(i)).vr)
            .collect();
        assert_eq!(
            vrs(&elements(&xml, "ContinuousStateDerivative")),
            derivatives
        );
        assert_eq!(
            vrs(&elements(&xml, "EventIndicator")),
            [vr::SEAT_INDICATOR, vr::STOP_INDICATOR]
        );
        let initial = vrs(&elements(&xml, "InitialUnknown"));
        // Outputs, the four states and their derivatives; never an indicator.
        assert_eq!(
            initial.len(),
            outputs.len() + 2 * model_exchange::STATES,
            "{:?}",
            initial
        );
        assert!(!initial.contains(&vr::SEAT_INDICATOR) && !initial.contains(&vr::STOP_INDICATOR));
        for line in elements(&xml, "InitialUnknown") {
            assert_eq!(attr(line, "dependencies"), None, "{}", line);
        }
    }

    /// Every dependency is a known of FMI 3.0.2's 2.4.8 (an input, a state or a parameter),
    /// the states and inputs are the Model Exchange tables', and every parameter is listed.
    #[test]
    fn dependencies_are_knowns_from_the_model_exchange_tables() {
        let xml = model_description_fmi3_xml();
        let params: Vec<u32> = variables::PARAMETERS.iter().map(|p| p.vr).collect();
        let state_vr = |i: usize| by_reading(Reading::State(i)).vr;
        let check = |line: &str, states: &[usize], inputs: &[u32]| {
            let deps: Vec<u32> = attr(line, "dependencies")
                .unwrap()
                .split(' ')
                .map(|d| d.parse().unwrap())
                .collect();
            let mut sorted = deps.clone();
            sorted.sort_unstable();
            assert_eq!(deps, sorted, "ascending: {}", line);
            let mut want: Vec<u32> = states.iter().map(|&i| state_vr(i)).collect();
            want.extend(inputs);
            want.extend(&params);
            want.sort_unstable();
            assert_eq!(deps, want, "{}", line);
            for d in deps {
                let v = variables::by_vr(d).unwrap();
                let known = matches!(v.causality, Causality::Input | Causality::Parameter)
                    || matches!(v.reading, Some(Reading::State(_)));
                assert!(known, "{} is not a known: {}", v.name, line);
            }
        };
        for (line, v) in elements(&xml, "Output").iter().zip(variables::OUTPUTS) {
            let (states, inputs) = model_exchange::output_dependencies(v.vr);
            check(line, states, inputs);
        }
        let derivatives = elements(&xml, "ContinuousStateDerivative");
        for (line, (states, inputs)) in derivatives
            .iter()
            .zip(model_exchange::DERIVATIVE_DEPENDENCIES)
        {
            check(line, states, inputs);
        }
        let indicators = elements(&xml, "EventIndicator");
        for (line, (states, inputs)) in indicators
            .iter()
            .zip(model_exchange::INDICATOR_DEPENDENCIES)
        {
            check(line, states, inputs);
        }
    }

    #[test]
    fn capabilities_are_the_fmi3_modules_constants() {
        let xml = model_description_fmi3_xml();
        let cs = &xml[xml.find("<CoSimulation").unwrap()..xml.find("<UnitDefinitions").unwrap()];
        let me = &xml[xml.find("<ModelExchange").unwrap()..xml.find("<CoSimulation").unwrap()];
        let get = |block: &str, key: &str| {
            let pat = format!("{}=\"", key);
            let start = block
                .find(&pat)
                .unwrap_or_else(|| panic!("{} missing", key))
                + pat.len();
            block[start..start + block[start..].find('"').unwrap()].to_string()
        };
        assert_eq!(get(cs, "hasEventMode"), flag(fmi3::HAS_EVENT_MODE));
        assert_eq!(
            get(cs, "maxOutputDerivativeOrder"),
            fmi3::MAX_OUTPUT_DERIVATIVE_ORDER.to_string()
        );
        assert_eq!(
            get(cs, "canGetAndSetFMUState"),
            flag(fmi3::CO_SIMULATION_FMU_STATES)
        );
        assert_eq!(
            get(me, "canGetAndSetFMUState"),
            flag(fmi3::MODEL_EXCHANGE_FMU_STATES)
        );
        assert_eq!(
            get(me, "needsCompletedIntegratorStep"),
            flag(fmi3::NEEDS_COMPLETED_INTEGRATOR_STEP)
        );
        for block in [cs, me] {
            assert_eq!(get(block, "modelIdentifier"), MODEL_IDENTIFIER);
            assert_eq!(
                get(block, "providesDirectionalDerivatives"),
                flag(fmi3::PROVIDES_DIRECTIONAL_DERIVATIVES)
            );
        }
        // FMI 2.0-only attributes must not leak into the FMI 3.0 file.
        for gone in [
            "guid=",
            "numberOfEventIndicators",
            "canInterpolateInputs",
            "FMUstate",
        ] {
            assert!(!xml.contains(gone), "{}", gone);
        }
        assert!(xml.contains(&format!("instantiationToken=\"{}\"", GUID)));
    }

    #[test]
    fn output_is_reproducible_and_has_no_date() {
        let a = model_description_fmi3_xml();
        assert_eq!(a, model_description_fmi3_xml());
        assert!(!a.contains("generationDateAndTime"));
        assert!(a.contains("fmiVersion=\"3.0\""));
        assert!(a.ends_with("</fmiModelDescription>\n"));
    }
}
