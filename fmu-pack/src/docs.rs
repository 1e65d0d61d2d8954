//! `documentation/index.html`: one self-contained page (styles inline, images as data URIs)
//! so that it reads the same when an importer shows it from inside the unzipped FMU.
//!
//! Everything on it comes from the variable table, the parameter-set files and `docs/img/`:
//! nothing is written twice by hand.

use hydraulic_tensioner::model_description::{self, unit_by_name};
use hydraulic_tensioner::variables::{self, Causality, Range, VarType, Variable};
use serde_json::Value;
use std::fmt::Write;

/// A parameter set as read from `params/NAME.json`.
pub struct ParamSet {
    /// File name, e.g. `table1.json`.
    pub file: String,
    /// Parsed contents.
    pub json: Value,
}

/// An image from `docs/img/`.
pub struct Image {
    /// File name (shown as the caption).
    pub file: String,
    /// MIME type (`image/png` or `image/svg+xml`).
    pub mime: &'static str,
    /// File contents.
    pub data: Vec<u8>,
}

/// What the page says about the standard of its archive: the FMI 2.0 and the FMI 3.0 FMU
/// carry the same page but for these words.
#[derive(Clone, Copy, Debug)]
pub struct Standard {
    /// The interfaces, as in the page's title.
    pub title: &'static str,
    /// The C functions that save and restore the FMU's state.
    pub get_state: &'static str,
    /// See `get_state`.
    pub set_state: &'static str,
    /// What the standard calls the token an importer checks against the binary.
    pub token: &'static str,
}

/// The FMI 2.0 archive's page.
pub const FMI2: Standard = Standard {
    title: "FMI 2.0 Co-Simulation and Model Exchange",
    get_state: "fmi2GetFMUstate",
    set_state: "fmi2SetFMUstate",
    token: "GUID",
};

/// The FMI 3.0 archive's page.
pub const FMI3: Standard = Standard {
    title: "FMI 3.0 Co-Simulation and Model Exchange",
    get_state: "fmi3GetFMUState",
    set_state: "fmi3SetFMUState",
    token: "Instantiation token",
};

/// The page: `advice` is the Markdown of docs/coupling-advice.md (how to couple the FMU to a
/// host), `platforms` the binaries' platforms in this archive, `standard` its standard.
pub fn index_html(
    sets: &[ParamSet],
    images: &[Image],
    advice: &str,
    platforms: &[&str],
    standard: Standard,
) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{id} FMU</title>
<style>
body {{ font-family: sans-serif; max-width: 75em; margin: 2em auto; padding: 0 1em; line-height: 1.4; }}
table {{ border-collapse: collapse; margin: 1em 0; font-size: 90%; }}
th, td {{ border: 1px solid #bbb; padding: 0.2em 0.5em; vertical-align: top; text-align: left; }}
th {{ background: #eee; }}
td.num {{ text-align: right; white-space: nowrap; font-family: monospace; }}
code {{ font-family: monospace; }}
img {{ max-width: 100%; }}
</style>
</head>
<body>
<h1>{id}: hydraulic chain tensioner ({title})</h1>
<p>Hydraulic automatic tensioner of an engine timing-chain drive after Feng, Yang and Wang:
a plunger in a housing, a high-pressure oil chamber behind it, refilled from the engine's oil
supply through a ball check valve and emptied by leakage through the radial clearance around
the plunger. The oil is compressible (bulk modulus of oil with entrained air, depending on
pressure), its viscosity and density depend on temperature.</p>
<p>The importer prescribes the plunger's motion (<code>plunger.s</code>, <code>plunger.v</code>,
compression positive) and the oil supply (<code>supply.p</code>, <code>oil.T</code>) and reads
back the force on the chain guide (<code>plunger.F</code>) and the internal quantities. A stiff
integrator with events (ball on its seat or stop) runs inside every communication step; steps
of 1e-6 s to 1e-4 s are intended, with rollback through <code>{get_state}</code> /
<code>{set_state}</code>. All values are SI, pressures absolute.</p>
<p>{token} <code>{guid}</code>, FMU version {version}.</p>
"#,
        id = variables::MODEL_IDENTIFIER,
        title = standard.title,
        get_state = standard.get_state,
        set_state = standard.set_state,
        token = standard.token,
        guid = variables::GUID,
        version = env!("CARGO_PKG_VERSION"),
    );

    let _ = writeln!(
        h,
        "<h2>Platforms in this archive</h2>\n<p>{}</p>",
        platforms
            .iter()
            .map(|p| format!("<code>binaries/{}</code>", esc(p)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    h.push_str("<h2>Coupling it to a multibody host</h2>\n");
    h.push_str(&markdown_html(advice));

    for (title, rows) in [
        ("Inputs", variables::INPUTS),
        ("Outputs", variables::OUTPUTS),
        ("Parameters", variables::PARAMETERS),
        ("Model Exchange states and derivatives", variables::LOCALS),
    ] {
        let _ = writeln!(h, "<h2>{}</h2>", title);
        variable_table(&mut h, rows);
    }

    if !sets.is_empty() {
        h.push_str(
            "<h2>Parameter sets</h2>\n<p>Shipped in <code>resources/params/</code>, each as JSON \
             and as SSP 1.0 parameter values (<code>.ssv</code>, for system tools); keys are the \
             FMI variable names, values SI. Use them as start values.</p>\n",
        );
        for set in sets {
            param_set(&mut h, set);
        }
    }

    if !images.is_empty() {
        h.push_str("<h2>Results</h2>\n");
        for img in images {
            let _ = writeln!(
                h,
                "<figure><img alt=\"{f}\" src=\"data:{m};base64,{d}\"><figcaption>{f}</figcaption></figure>",
                f = esc(&img.file),
                m = img.mime,
                d = base64(&img.data)
            );
        }
    }

    let _ = writeln!(
        h,
        "<h2>Default experiment</h2>\n<p>{} s to {} s, communication step {} s, tolerance {}.</p>",
        model_description::real(model_description::DEFAULT_START_TIME),
        model_description::real(model_description::DEFAULT_STOP_TIME),
        model_description::real(model_description::DEFAULT_STEP_SIZE),
        model_description::real(hydraulic_tensioner::fmi2::DEFAULT_FMU_TOLERANCE),
    );
    h.push_str("</body>\n</html>\n");
    h
}

/// Markdown as HTML (pulldown-cmark, CommonMark), its headings two levels down so that they
/// sit under the page's own; links to other repository documents are kept as text.
fn markdown_html(md: &str) -> String {
    use pulldown_cmark::{Event, HeadingLevel, Parser, Tag, TagEnd};
    let lower = |l: HeadingLevel| match l {
        HeadingLevel::H1 => HeadingLevel::H3,
        HeadingLevel::H2 => HeadingLevel::H4,
        _ => HeadingLevel::H5,
    };
    let events = Parser::new(md).filter_map(|e| match e {
        Event::Start(Tag::Heading {
            level,
            id,
            classes,
            attrs,
        }) => Some(Event::Start(Tag::Heading {
            level: lower(level),
            id,
            classes,
            attrs,
        })),
        Event::End(TagEnd::Heading(level)) => Some(Event::End(TagEnd::Heading(lower(level)))),
        Event::Start(Tag::Link { .. }) | Event::End(TagEnd::Link) => None,
        e => Some(e),
    });
    let mut out = String::new();
    pulldown_cmark::html::push_html(&mut out, events);
    out
}

fn variable_table(h: &mut String, rows: &[Variable]) {
    let with_start = rows.iter().any(|v| v.causality != Causality::Output);
    h.push_str("<table>\n<tr><th>name</th><th>vr</th><th>unit</th>");
    if with_start {
        h.push_str("<th>start</th><th>range</th>");
    }
    h.push_str("<th>description</th>");
    if with_start {
        h.push_str("<th>source</th>");
    }
    h.push_str("</tr>\n");
    for v in rows {
        let _ = write!(
            h,
            "<tr><td><code>{}</code></td><td class=\"num\">{}</td><td>{}</td>",
            esc(v.name),
            v.vr,
            esc(&unit_label(v))
        );
        if with_start {
            let _ = write!(
                h,
                "<td class=\"num\">{}</td><td class=\"num\">{}</td>",
                esc(&start_label(v)),
                esc(&range_label(v.range))
            );
        }
        let _ = write!(h, "<td>{}</td>", esc(v.description));
        if with_start {
            let _ = write!(h, "<td>{}</td>", esc(v.source));
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
}

fn unit_label(v: &Variable) -> String {
    match (v.ty, v.display_unit) {
        (VarType::Boolean, _) => "Boolean".into(),
        (_, Some(d)) => format!("{} (shown in {})", v.unit, d),
        (_, None) => v.unit.into(),
    }
}

/// The start value in SI and, when the variable has one, in its display unit.
fn start_label(v: &Variable) -> String {
    let Some(s) = v.start else {
        return String::new();
    };
    if v.ty == VarType::Boolean {
        return if s != 0.0 { "true" } else { "false" }.into();
    }
    let si = model_description::real(s);
    let shown = v.display_unit.and_then(|d| {
        let du = unit_by_name(v.unit)?.display.iter().find(|x| x.name == d)?;
        // Rounded for reading only: 0.035 mm, not 0.035000000000000003 mm.
        Some(format!(
            "{} {}",
            trim(&format!("{:.6}", du.factor * s + du.offset)),
            d
        ))
    });
    match shown {
        Some(shown) => format!("{} = {}", si, shown),
        None => si,
    }
}

fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s.to_owned()
    }
}

fn range_label(r: Range) -> String {
    let f = model_description::real;
    match r {
        Range::Positive(max) => format!("(0, {}]", f(max)),
        Range::NonNegative(max) => format!("[0, {}]", f(max)),
        Range::Closed(lo, hi) => format!("[{}, {}]", f(lo), f(hi)),
        Range::Fraction => "[0, 1)".into(),
        Range::Flag => "false / true".into(),
        Range::Any => String::new(),
    }
}

/// One parameter set: every key with its value, the FMU's start value and the source.
/// Accepts `"name": number` and `"name": {"value": number, "source": "..."}`; other
/// top-level strings (a description, say) are shown as text.
fn param_set(h: &mut String, set: &ParamSet) {
    let _ = writeln!(h, "<h3><code>{}</code></h3>", esc(&set.file));
    let Some(obj) = set.json.as_object() else {
        h.push_str("<p>(not a JSON object)</p>\n");
        return;
    };
    let mut rows = String::new();
    for (key, value) in obj {
        let (number, source) = match value {
            Value::Number(n) => (n.as_f64(), None),
            Value::Bool(b) => (Some(if *b { 1.0 } else { 0.0 }), None),
            Value::Object(o) => (
                o.get("value").and_then(|v| {
                    v.as_f64()
                        .or_else(|| v.as_bool().map(|b| if b { 1.0 } else { 0.0 }))
                }),
                o.get("source").and_then(Value::as_str),
            ),
            Value::String(s) => {
                let _ = writeln!(h, "<p><b>{}</b>: {}</p>", esc(key), esc(s));
                continue;
            }
            _ => (None, None),
        };
        let var = variables::by_name(key);
        let value_cell = number.map_or_else(|| esc(&value.to_string()), model_description::real);
        let start_cell = var
            .and_then(|v| v.start)
            .map_or(String::new(), model_description::real);
        let differs = match (number, var.and_then(|v| v.start)) {
            (Some(a), Some(b)) => a != b,
            _ => false,
        };
        let _ = writeln!(
            rows,
            "<tr><td><code>{}</code>{}</td><td class=\"num\">{}{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
            esc(key),
            if var.is_none() { " (not a variable)" } else { "" },
            if differs { "<b>" } else { "" },
            value_cell + if differs { "</b>" } else { "" },
            start_cell,
            esc(source.unwrap_or(""))
        );
    }
    if !rows.is_empty() {
        h.push_str(
            "<table>\n<tr><th>name</th><th>value</th><th>FMU start</th><th>source</th></tr>\n",
        );
        h.push_str(&rows);
        h.push_str("</table>\n<p>Values in bold differ from the FMU's start values.</p>\n");
    }
}

/// HTML text and attribute escaping.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Standard base64 with padding (RFC 4648), for the data URIs.
fn base64(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (i, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if i <= chunk.len() {
                out.push(A[(n >> shift & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
    }

    #[test]
    fn page_lists_every_variable_and_the_sets() {
        let set = ParamSet {
            file: "table1.json".into(),
            json: serde_json::json!({
                "description": "Table 1",
                "leakage.h": {"value": 2.5e-5, "source": "Fig. 13"},
                "oil.T": 353.15,
            }),
        };
        let html = index_html(
            &[set],
            &[],
            "Use **1e-5 s** steps.\n",
            &["linux64", "win64"],
            FMI2,
        );
        for v in variables::all() {
            assert!(
                html.contains(&format!("<code>{}</code>", v.name)),
                "{}",
                v.name
            );
        }
        assert!(html.contains("<b>2.5e-5</b>"));
        assert!(html.contains("Fig. 13"));
        assert!(html.contains("3.5e-5 = 0.035 mm"));
        assert!(html.contains("373.15 = 100 degC"));
        assert!(!html.contains("<h2>Results</h2>"));
        assert!(html.contains("<code>binaries/linux64</code>, <code>binaries/win64</code>"));
        assert!(html.contains("Use <strong>1e-5 s</strong> steps."));
        assert!(html.contains("fmi2GetFMUstate") && !html.contains("fmi3"));
    }

    /// The FMI 3.0 archive's page introduces itself with FMI 3.0's functions and token.
    #[test]
    fn fmi3_page_speaks_fmi3() {
        let html = index_html(&[], &[], "", &["x86_64-linux"], FMI3);
        assert!(html.contains("(FMI 3.0 Co-Simulation and Model Exchange)</h1>"));
        assert!(html.contains("<code>fmi3GetFMUState</code>"));
        assert!(html.contains("Instantiation token <code>"));
        // The introduction (the variables' own descriptions name FMI 2.0 functions).
        let intro = &html[..html.find("<h2>Platforms").unwrap()];
        assert!(
            !intro.contains("fmi2") && !intro.contains("GUID"),
            "{}",
            intro
        );
    }

    /// The repository's coupling advice goes into the page whole: the connection, the step,
    /// the phase lag of held inputs, the step Jacobian.
    #[test]
    fn page_carries_the_coupling_advice() {
        let md = include_str!("../../docs/coupling-advice.md");
        let html = index_html(&[], &[], md, &["linux64"], FMI2);
        for phrase in [
            "<h2>Coupling it to a multibody host</h2>",
            "<code>plunger.s</code>",
            "half a step",
            "<code>stepJacobian.enabled",
        ] {
            assert!(html.contains(phrase), "{}", phrase);
        }
        assert!(
            !html.contains("<a href"),
            "links to repository files are kept as text"
        );
    }
}
