//! Helpers for the integration tests that import the packed FMU through rust-fmi (the `fmi`
//! crate), the way a Rust co-simulation host would.
//!
//! The FMU under test is `target/fmu/HydraulicTensioner.fmu` (or `$HYDRAULIC_TENSIONER_FMU`),
//! the FMI 3.0 one `target/fmu/HydraulicTensioner-fmi3.fmu` (or `$HYDRAULIC_TENSIONER_FMU3`).
//! It is not built here: run `cargo run -p fmu-pack` first (`scripts/test-all.sh` does).
//! Nesting a cargo build inside `cargo test` would fight over the target directory's lock,
//! and a test that silently packed its own FMU could test something other than what ships.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi3::import::Fmi3Import;
use hydraulic_tensioner::model::Operating;
use hydraulic_tensioner::rig::{self, RigResult, RigSettings};
use hydraulic_tensioner::variables::{self, vr, Params};
use std::f64::consts::PI;
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

pub use fmi;

/// Path of the FMU under test; panics with the command that makes it when it is missing.
pub fn fmu_path() -> PathBuf {
    packed_fmu(
        "HYDRAULIC_TENSIONER_FMU",
        &format!("{}.fmu", variables::MODEL_IDENTIFIER),
    )
}

/// Path of the FMI 3.0 FMU under test (`$HYDRAULIC_TENSIONER_FMU3`, default
/// `target/fmu/HydraulicTensioner-fmi3.fmu`); panics when it is missing.
pub fn fmu3_path() -> PathBuf {
    packed_fmu(
        "HYDRAULIC_TENSIONER_FMU3",
        &format!("{}-fmi3.fmu", variables::MODEL_IDENTIFIER),
    )
}

/// `$variable`, or `target/fmu/<file_name>`; panics with the command that makes it when
/// the file is missing (a test must not pass on an FMU it did not run).
fn packed_fmu(variable: &str, file_name: &str) -> PathBuf {
    let path = std::env::var_os(variable)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("../target/fmu")
                .join(file_name)
        });
    assert!(
        path.is_file(),
        "{} not found: build it first with `cargo run -p fmu-pack` (or set {})",
        path.display(),
        variable
    );
    path
}

/// The bytes of the file `name` inside the FMU, if it is there.
pub fn packed_file(name: &str) -> Option<Vec<u8>> {
    use std::io::Read;
    let file = std::fs::File::open(fmu_path()).expect("FMU readable");
    let mut zip = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    let mut entry = zip.by_name(name).ok()?;
    let mut data = Vec::new();
    entry.read_to_end(&mut data).expect("entry readable");
    Some(data)
}

/// Names of all files inside the FMU, in archive order.
pub fn packed_names() -> Vec<String> {
    let file = std::fs::File::open(fmu_path()).expect("FMU readable");
    let zip = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    zip.file_names().map(str::to_owned).collect()
}

/// The FMU, unzipped into a temporary directory and its model description parsed.
pub fn import() -> Fmi2Import {
    install_logger();
    fmi::import::from_path::<Fmi2Import>(fmu_path()).expect("rust-fmi imports the FMU")
}

/// The FMI 3.0 FMU, unzipped into a temporary directory and its model description parsed,
/// as `fmi::import::from_path` does, but the description given to rust-fmi is
/// [`rust_fmi_subset`] of the packed one.
pub fn import3() -> Fmi3Import {
    use fmi::traits::FmiImport;
    install_logger();
    let file = std::fs::File::open(fmu3_path()).expect("FMI 3.0 FMU readable");
    let dir = tempfile::Builder::new()
        .prefix("fmu-tests-fmi3")
        .tempdir()
        .expect("temporary directory");
    zip::ZipArchive::new(file)
        .and_then(|mut zip| zip.extract(dir.path()))
        .expect("the FMI 3.0 FMU unzips");
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml"))
        .expect("modelDescription.xml in the FMI 3.0 FMU");
    Fmi3Import::new(dir, &rust_fmi_subset(&xml)).expect("rust-fmi imports the FMI 3.0 FMU")
}

/// `xml` reduced to what rust-fmi 0.8's FMI 3.0 schema (fmi-schema 0.8.0, the newest) reads.
/// It parses strictly (an attribute it does not know is an error) and knows less than the
/// standard: `Float64` variables without `quantity`, `unit`, `displayUnit`,
/// `relativeQuantity`, `unbounded` and `nominal` (fmi3Variable.xsd has them all), and it
/// spells `BaseUnit`'s `A` and `K` (ampere and kelvin exponents, fmi3Unit.xsd) `a` and `k`.
/// Those attributes are dropped (they are metadata: no call of the FMI 3.0 API depends on
/// them) and the two renamed; nothing else changes. The FMU's own description is checked
/// against the standard's schema by FMPy's validate_fmu (tests/fmpy/test_fmi3.py).
pub fn rust_fmi_subset(xml: &str) -> String {
    const UNREAD: [&str; 6] = [
        "quantity",
        "unit",
        "displayUnit",
        "relativeQuantity",
        "unbounded",
        "nominal",
    ];
    let mut out = String::with_capacity(xml.len());
    let mut rest = xml;
    while let Some(start) = rest.find('<') {
        let end = start + rest[start..].find('>').expect("every tag is closed");
        out.push_str(&rest[..start]);
        let tag = &rest[start..end];
        if tag.starts_with("<Float64 ") {
            out.push_str(&without_attributes(tag, &UNREAD));
        } else if tag.starts_with("<BaseUnit ") {
            out.push_str(&tag.replace(" A=", " a=").replace(" K=", " k="));
        } else {
            out.push_str(tag);
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// The start tag `tag` without the attributes `names` (values in double quotes, as the
/// generated description writes them).
fn without_attributes(tag: &str, names: &[&str]) -> String {
    let mut tag = tag.to_owned();
    for name in names {
        let key = format!(" {}=\"", name);
        if let Some(at) = tag.find(&key) {
            let value_end = at + key.len() + tag[at + key.len()..].find('"').expect("quoted");
            tag.replace_range(at..=value_end, "");
        }
    }
    tag
}

/// Value reference of the variable called `name` (from the library's table, which the FMU's
/// model description is checked against).
pub fn vr_of(name: &str) -> u32 {
    variables::by_name(name)
        .unwrap_or_else(|| panic!("no variable {}", name))
        .vr
}

/// A co-simulation instance with `parameters` set, initialized at t = 0 with the plunger at
/// rest, ready for `do_step`. Logging is on so that error messages reach [`messages`].
pub fn initialized(import: &Fmi2Import, name: &str, parameters: &[(&str, f64)]) -> InstanceCS {
    initialized_with_tolerance(import, name, parameters, None)
}

/// [`initialized`] with the integrator's relative tolerance passed to `fmi2SetupExperiment`
/// (`None`: the FMU's default).
pub fn initialized_with_tolerance(
    import: &Fmi2Import,
    name: &str,
    parameters: &[(&str, f64)],
    tolerance: Option<f64>,
) -> InstanceCS {
    let mut inst = import
        .instantiate_cs(name, false, true)
        .expect("fmi2Instantiate");
    for &(n, value) in parameters {
        inst.set_real(&[vr_of(n)], &[value])
            .unwrap_or_else(|e| panic!("setting {} = {}: {:?}", n, value, e));
    }
    // `Common::` because `FmiInstance` has methods of the same names with other arguments.
    Common::setup_experiment(&mut inst, tolerance, 0.0, None).expect("fmi2SetupExperiment");
    Common::enter_initialization_mode(&mut inst).expect("fmi2EnterInitializationMode");
    Common::exit_initialization_mode(&mut inst).expect("fmi2ExitInitializationMode");
    inst
}

/// The library's own rig on the baseline (its default settings: 0.2 mm at 100 Hz, the start
/// values' parameters, supply pressure and oil temperature), the reference of the FMU runs;
/// panics unless that is the excitation the caller drives the FMU with.
pub fn rig_baseline(amplitude: f64, frequency: f64) -> RigResult {
    let settings = RigSettings::default();
    assert_eq!(
        (settings.amplitude, settings.frequency),
        (amplitude, frequency)
    );
    let start = |r| variables::by_vr(r).and_then(|v| v.start).unwrap();
    let operating = Operating {
        supply_p: start(vr::SUPPLY_P),
        temperature: start(vr::OIL_T),
    };
    rig::run(&Params::default(), operating, &settings).expect("rig runs")
}

/// Plunger stroke and velocity of the rig's excitation `s = a sin(2 pi f t)`.
pub fn sine(amplitude: f64, frequency: f64, t: f64) -> (f64, f64) {
    let w = 2.0 * PI * frequency;
    (amplitude * (w * t).sin(), amplitude * w * (w * t).cos())
}

/// Runs `cycles` full periods of the sinusoid from `t0` with communication step
/// `period / steps_per_cycle` (time from the step count, so no drift) and returns the
/// largest `plunger.F` seen at the communication points of the last cycle.
pub fn run_sine(
    inst: &mut InstanceCS,
    t0: f64,
    amplitude: f64,
    frequency: f64,
    steps_per_cycle: usize,
    cycles: usize,
) -> f64 {
    let period = 1.0 / frequency;
    let h = period / steps_per_cycle as f64;
    let n = steps_per_cycle * cycles;
    let mut peak = f64::NEG_INFINITY;
    let mut f = [0.0];
    for k in 0..n {
        let t = t0 + k as f64 * h;
        let (s, v) = sine(amplitude, frequency, t);
        inst.set_real(&[vr::PLUNGER_S, vr::PLUNGER_V], &[s, v])
            .expect("fmi2SetReal of the inputs");
        inst.do_step(t, t0 + (k + 1) as f64 * h - t, true)
            .unwrap_or_else(|e| panic!("fmi2DoStep at t = {}: {:?}", t, e));
        if k >= n - steps_per_cycle {
            inst.get_real(&[vr::PLUNGER_F], &mut f)
                .expect("fmi2GetReal");
            peak = peak.max(f[0]);
        }
    }
    peak
}

/// Every output, in value-reference order of the table.
pub fn output_vrs() -> Vec<u32> {
    variables::OUTPUTS.iter().map(|v| v.vr).collect()
}

/// Messages the FMU sent through the logger callback, per instance name.
static LOG: Mutex<Vec<(String, log::Level, String)>> = Mutex::new(Vec::new());

struct Recorder;

impl log::Log for Recorder {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    // rust-fmi's logger callback forwards every FMU message as a record whose target is the
    // instance name; records of other targets are rust-fmi's own tracing.
    fn log(&self, record: &log::Record) {
        if record.module_path() == Some("logger") {
            LOG.lock().unwrap_or_else(|e| e.into_inner()).push((
                record.target().to_owned(),
                record.level(),
                record.args().to_string(),
            ));
        }
    }

    fn flush(&self) {}
}

/// Installs the recording logger once per test process.
pub fn install_logger() {
    static ONCE: OnceLock<()> = OnceLock::new();
    ONCE.get_or_init(|| {
        // Another logger may already be set by a test; then messages are not recorded.
        if log::set_logger(&Recorder).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
}

/// The messages instance `name` has logged so far, with their level.
pub fn messages(name: &str) -> Vec<(log::Level, String)> {
    LOG.lock()
        .unwrap_or_else(|e| e.into_inner())
        .iter()
        .filter(|(n, _, _)| n == name)
        .map(|(_, l, m)| (*l, m.clone()))
        .collect()
}

/// Whether instance `name` has logged an error message containing `needle`.
pub fn logged_error(name: &str, needle: &str) -> bool {
    messages(name)
        .iter()
        .any(|(l, m)| *l == log::Level::Error && m.contains(needle))
}
