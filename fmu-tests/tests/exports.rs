//! The binaries inside the FMUs export exactly the FMI 2.0 and FMI 3.0 APIs (one library
//! serves both archives): every function an importer may look up (missing ones make some
//! importers refuse the FMU at load time) and nothing else (no Rust internals). The FMI 3.0
//! archive (`$HYDRAULIC_TENSIONER_FMU3`, by default `NAME-fmi3.fmu` next to the FMI 2.0 one)
//! is checked too, and must carry the same binaries under FMI 3.0's platform tuples.
//!
//! Read with the `object` crate rather than `nm -D`, so the check also covers the win64 DLL's
//! export table and needs no binutils.

use fmu_tests::{fmu_path, packed_file, packed_names};
use hydraulic_tensioner::variables::MODEL_IDENTIFIER;
use object::read::Object;
use std::collections::BTreeSet;

/// FMI 2.0.4, section 2.1.1 (common functions), 3.2.1 (model-exchange functions) and 4.2
/// (co-simulation functions).
///
/// Written from the standard on purpose, not taken from the crate's own
/// `hydraulic_tensioner::fmi2::exports::EXPORTED_FUNCTIONS`: the binaries' real export tables
/// are checked against an independent source, so a function dropped from (or added to) both
/// the code and the crate's list still fails here.
const FMI2_FUNCTIONS: &[&str] = &[
    // Inquire platform and version
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    // Creation, destruction and logging
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    // Initialization, termination, reset
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    // Getting and setting variable values
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    // FMU state
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    // Partial derivatives
    "fmi2GetDirectionalDerivative",
    // Co-simulation
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
    // Model exchange
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// FMI 3.0.2's `fmi3Functions.h`, every `FMI3_Export` in its order (the common functions,
/// then Model Exchange's, then Co-Simulation's), grouped by the header's comments. Written
/// from the standard for the reason [`FMI2_FUNCTIONS`] is; a test checks that the crate's own
/// `hydraulic_tensioner::fmi3::exports::EXPORTED_FUNCTIONS` says the same.
const FMI3_FUNCTIONS: &[&str] = &[
    // Inquire version numbers and set debug logging
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    // Creation and destruction of FMU instances
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    // Enter and exit initialization mode, terminate and reset
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    // Getting and setting variables values
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    // Getting Variable Dependency Information
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    // Getting and setting the internal FMU state
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    // Getting partial derivatives
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    // Entering and exiting the Configuration or Reconfiguration Mode
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    // Clock related functions
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    // Providing independent variables and re-initialization of caching
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    // Evaluation of the model equations
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    // Simulating the FMU
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

fn exported(binary: &[u8]) -> BTreeSet<String> {
    let file = object::File::parse(binary).expect("a binary object file");
    file.exports()
        .expect("export table readable")
        .iter()
        .map(|e| String::from_utf8_lossy(e.name()).into_owned())
        .collect()
}

/// Both standards' functions: what each binary must export, exactly.
fn wanted() -> BTreeSet<String> {
    FMI2_FUNCTIONS
        .iter()
        .chain(FMI3_FUNCTIONS)
        .map(|s| s.to_string())
        .collect()
}

fn check_exports(path: &str, data: &[u8]) {
    let got = exported(data);
    let want = wanted();
    let missing: Vec<_> = want.difference(&got).collect();
    let extra: Vec<_> = got.difference(&want).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "{}: missing {:?}, unexpected {:?}",
        path,
        missing,
        extra
    );
}

fn check(path: &str) {
    let data = packed_file(path).unwrap_or_else(|| panic!("{} not in the FMU", path));
    check_exports(path, &data);
}

/// The FMI 3.0 archive's path (module docs); panics with the command that makes it.
fn fmu3_path() -> std::path::PathBuf {
    let path = std::env::var_os("HYDRAULIC_TENSIONER_FMU3")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            let fmu = fmu_path();
            let stem = fmu.file_stem().unwrap().to_string_lossy().into_owned();
            fmu.with_file_name(format!("{}-fmi3.fmu", stem))
        });
    assert!(
        path.is_file(),
        "{} not found: `cargo run -p fmu-pack` writes it next to the FMI 2.0 FMU (or set \
         HYDRAULIC_TENSIONER_FMU3)",
        path.display()
    );
    path
}

/// The files of the FMI 3.0 archive, by name.
fn fmi3_archive() -> std::collections::BTreeMap<String, Vec<u8>> {
    use std::io::Read;
    let file = std::fs::File::open(fmu3_path()).expect("FMI 3.0 FMU readable");
    let mut zip = zip::ZipArchive::new(file).expect("the FMI 3.0 FMU is a zip archive");
    (0..zip.len())
        .map(|i| {
            let mut entry = zip.by_index(i).unwrap();
            let mut data = Vec::new();
            entry.read_to_end(&mut data).unwrap();
            (entry.name().to_owned(), data)
        })
        .collect()
}

#[test]
fn the_crates_fmi3_list_is_the_standards() {
    let ours: BTreeSet<&str> = hydraulic_tensioner::fmi3::exports::EXPORTED_FUNCTIONS
        .iter()
        .copied()
        .collect();
    let standard: BTreeSet<&str> = FMI3_FUNCTIONS.iter().copied().collect();
    assert_eq!(ours, standard);
    assert_eq!(FMI3_FUNCTIONS.len(), standard.len(), "no duplicates");
}

/// The FMI 3.0 archive's binaries are the FMI 2.0 archive's, byte for byte, under FMI 3.0's
/// platform tuples, so their export tables are checked by the tests above; a binary there
/// without its FMI 2.0 twin is checked here directly.
#[test]
fn fmi3_archive_carries_the_same_binaries() {
    let files = fmi3_archive();
    let tuples = [("linux64", "x86_64-linux"), ("win64", "x86_64-windows")];
    let so = format!("binaries/x86_64-linux/{}.so", MODEL_IDENTIFIER);
    assert!(files.contains_key(&so), "{} missing", so);
    for (name, data) in files.iter().filter(|(n, _)| n.starts_with("binaries/")) {
        let rest = &name["binaries/".len()..];
        let (tuple, file) = rest.split_once('/').unwrap();
        let fmi2 = tuples
            .iter()
            .find(|t| t.1 == tuple)
            .unwrap_or_else(|| panic!("{}: not an FMI 3.0 platform tuple this FMU ships", name));
        match packed_file(&format!("binaries/{}/{}", fmi2.0, file)) {
            Some(twin) => assert!(twin == *data, "{} differs from the FMI 2.0 archive's", name),
            None => check_exports(name, data),
        }
    }
    for required in [
        "modelDescription.xml",
        "terminalsAndIcons/terminalsAndIcons.xml",
        "documentation/index.html",
    ] {
        assert!(files.contains_key(required), "{} missing", required);
    }
}

#[test]
fn linux64_library_exports_exactly_the_fmi2_and_fmi3_apis() {
    check(&format!("binaries/linux64/{}.so", MODEL_IDENTIFIER));
}

#[test]
fn win64_dll_exports_exactly_the_fmi2_and_fmi3_apis() {
    let path = format!("binaries/win64/{}.dll", MODEL_IDENTIFIER);
    if !packed_names().contains(&path) {
        // fmu-pack skips win64 without the cross toolchain; CI packs with --require-win64.
        eprintln!("{} not in the FMU: skipped", path);
        return;
    }
    check(&path);
}

#[test]
fn the_fmu_has_the_standard_layout() {
    let names = packed_names();
    for required in [
        "modelDescription.xml".to_string(),
        format!("binaries/linux64/{}.so", MODEL_IDENTIFIER),
        "documentation/index.html".to_string(),
    ] {
        assert!(
            names.contains(&required),
            "{} missing: {:?}",
            required,
            names
        );
    }
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(names, sorted, "entries are sorted (reproducible packing)");
}
