//! `terminalsAndIcons/terminalsAndIcons.xml` of the FMI 3.0 archive (FMI 3.0.2, 2.4.9
//! "Terminals and Icons"), committed as `fmi3/terminalsAndIcons.xml`: the plunger's
//! translational mechanical connection as terminals, so that a system tool can connect it
//! as one port instead of three loose variables.
//!
//! Choices, against the standard's predefined vocabulary:
//! - `matchingRule="plug"`: members are matched by `memberName` and a tool should connect
//!   only when all of them match. Not `bus` (which connects whatever members are present): a
//!   counterpart without a velocity would leave `plunger.v` at its start value 0, and the
//!   FMU would hold the stroke still over every step, a silently wrong coupling;
//! - member names `s`, `v`, `f`, as Modelica's `Modelica.Mechanics.Translational.Interfaces`
//!   flanges call position and cut force, plus the velocity this FMU needs as an input;
//! - `f` is `variableKind="inflow"`, the other two `signal`: the force obeys the cut-force
//!   balance (Kirchhoff's law of the mechanical domain), and Modelica's sign convention for
//!   a flange's `f` is the force the connection exerts on the component in the direction of
//!   `s`, here the guide's force on the plunger in the compression direction, which is
//!   `plunger.F` (the tensioner pushes the guide outward with `plunger.F`) and `plunger.FExt`
//!   (defined so);
//! - `terminalKind` is this FMU's own name for the causal flange (the standard asks vendor
//!   kinds to start with `_vendorName`): a flange of an FMU is not acausal, and the kind says
//!   which side computes what. Not Modelica's `Flange_a`, which has no velocity member;
//! - two terminals, since the standard allows any number: [`PLUNGER`] for the default
//!   motion-driven use (stroke and velocity in, force out) and [`PLUNGER_FORCE_DRIVEN`] for
//!   `plunger.forceDriven = true` (force in, the FMU's own stroke and velocity out). Which one
//!   is live depends on that parameter; the terminals do not change any causality. The
//!   host's linearisation `plunger.dFExt_ds`, `plunger.dFExt_dv` is not a member (a plug
//!   match would then need the host to have it too); left at 0 it means explicit coupling.
//!
//! No graphical representation: the FMU ships no icon.

use crate::fmi3;
use crate::model_description::XmlWriter;
use crate::variables::{self, vr};

/// One terminal member: `(memberName, variable's value reference, variableKind)`.
pub type Member = (&'static str, u32, &'static str);

/// One terminal: name, `terminalKind`, description and members.
#[derive(Clone, Copy, Debug)]
pub struct Terminal {
    /// The terminal's `name`.
    pub name: &'static str,
    /// Its `terminalKind` (module docs).
    pub kind: &'static str,
    /// Its `description`.
    pub description: &'static str,
    /// Its members, in the order written.
    pub members: &'static [Member],
}

/// The motion-driven plunger: stroke and velocity in, force out.
pub const PLUNGER: Terminal = Terminal {
    name: "plunger",
    kind: "_HydraulicTensioner_TranslationalFlange_MotionIn",
    description: "The plunger's translational flange, motion-driven (plunger.forceDriven = \
                  false): stroke s and velocity v (compression positive) in, the guide's force \
                  f on the plunger along s out",
    members: &[
        ("s", vr::PLUNGER_S, "signal"),
        ("v", vr::PLUNGER_V, "signal"),
        ("f", vr::PLUNGER_F, "inflow"),
    ],
};

/// The force-driven plunger: force in, the FMU's own stroke and velocity out.
pub const PLUNGER_FORCE_DRIVEN: Terminal = Terminal {
    name: "plungerForceDriven",
    kind: "_HydraulicTensioner_TranslationalFlange_ForceIn",
    description: "The plunger's translational flange, force-driven (plunger.forceDriven = \
                  true): the host's force f on the plunger along s in, the stroke s and \
                  velocity v the FMU integrates out",
    members: &[
        ("s", vr::PLUNGER_STROKE, "signal"),
        ("v", vr::PLUNGER_VELOCITY, "signal"),
        ("f", vr::PLUNGER_FEXT, "inflow"),
    ],
};

/// Every terminal, in the order written.
pub const TERMINALS: [Terminal; 2] = [PLUNGER, PLUNGER_FORCE_DRIVEN];

/// The complete `terminalsAndIcons.xml`, UTF-8, `\n` line ends, ending with a newline.
///
/// # Panics
/// If a member's value reference is not in the variable table (the unit tests write it).
pub fn terminals_and_icons_xml() -> String {
    let mut w = XmlWriter::new();
    w.declaration();
    // `fmiVersion` must match the model description's (2.4.9).
    w.open(
        "fmiTerminalsAndIcons",
        &[("fmiVersion", fmi3::VERSION.into())],
    );
    w.open("Terminals", &[]);
    for t in TERMINALS {
        w.open(
            "Terminal",
            &[
                ("name", t.name.into()),
                ("matchingRule", "plug".into()),
                ("terminalKind", t.kind.into()),
                ("description", t.description.into()),
            ],
        );
        for &(member, r, kind) in t.members {
            let v = variables::by_vr(r)
                .unwrap_or_else(|| panic!("terminal {}: no variable {}", t.name, r));
            w.empty(
                "TerminalMemberVariable",
                &[
                    ("variableName", v.name.into()),
                    ("memberName", member.into()),
                    ("variableKind", kind.into()),
                ],
            );
        }
        w.close("Terminal");
    }
    w.close("Terminals");
    w.close("fmiTerminalsAndIcons");
    w.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::Causality;

    #[test]
    fn committed_terminals_and_icons_is_current() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fmi3/terminalsAndIcons.xml");
        let committed = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            committed == terminals_and_icons_xml(),
            "{} is not what src/terminals_and_icons.rs generates; regenerate it with \
             `cargo run -p fmu-pack -- --xml-only` and commit it",
            path
        );
    }

    /// Each terminal is a complete causal flange: s, v and f once each, all of one side
    /// computed by the FMU and the other by the host, with the flow the only inflow.
    #[test]
    fn each_terminal_is_one_causal_flange() {
        for t in TERMINALS {
            let mut names: Vec<&str> = t.members.iter().map(|m| m.0).collect();
            names.sort_unstable();
            assert_eq!(names, ["f", "s", "v"], "{}", t.name);
            let causality = |member: &str| {
                let r = t.members.iter().find(|m| m.0 == member).unwrap().1;
                variables::by_vr(r).unwrap().causality
            };
            let motion = causality("s");
            assert_eq!(causality("v"), motion, "{}", t.name);
            assert!(matches!(motion, Causality::Input | Causality::Output));
            assert_ne!(causality("f"), motion, "{}: f on the other side", t.name);
            for &(member, r, kind) in t.members {
                assert_eq!(kind == "inflow", member == "f", "{}.{}", t.name, member);
                let unit = variables::by_vr(r).unwrap().unit;
                let want = match member {
                    "s" => "m",
                    "v" => "m/s",
                    _ => "N",
                };
                assert_eq!(unit, want, "{}.{}", t.name, member);
            }
        }
        assert_ne!(PLUNGER.name, PLUNGER_FORCE_DRIVEN.name);
    }

    #[test]
    fn xml_names_the_table_variables() {
        let xml = terminals_and_icons_xml();
        for name in [
            "plunger.s",
            "plunger.v",
            "plunger.F",
            "plunger.FExt",
            "plunger.stroke",
            "plunger.velocity",
        ] {
            assert!(
                xml.contains(&format!("variableName=\"{}\"", name)),
                "{}",
                name
            );
        }
        assert!(xml.starts_with("<?xml"));
        assert!(xml.contains("<fmiTerminalsAndIcons fmiVersion=\"3.0\">"));
        assert_eq!(xml.matches("matchingRule=\"plug\"").count(), 2);
    }
}
