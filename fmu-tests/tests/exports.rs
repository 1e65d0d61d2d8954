//! The binaries inside the FMU export exactly the FMI 2.0 Co-Simulation and Model Exchange
//! APIs: every function an importer may look up (missing ones make some importers refuse the
//! FMU at load time) and nothing else (no Rust internals).
//!
//! Read with the `object` crate rather than `nm -D`, so the check also covers the win64 DLL's
//! export table and needs no binutils.

use fmu_tests::{packed_file, packed_names};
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

fn exported(binary: &[u8]) -> BTreeSet<String> {
    let file = object::File::parse(binary).expect("a binary object file");
    file.exports()
        .expect("export table readable")
        .iter()
        .map(|e| String::from_utf8_lossy(e.name()).into_owned())
        .collect()
}

fn check(path: &str) {
    let data = packed_file(path).unwrap_or_else(|| panic!("{} not in the FMU", path));
    let got = exported(&data);
    let want: BTreeSet<String> = FMI2_FUNCTIONS.iter().map(|s| s.to_string()).collect();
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

#[test]
fn linux64_library_exports_exactly_the_fmi2_api() {
    check(&format!("binaries/linux64/{}.so", MODEL_IDENTIFIER));
}

#[test]
fn win64_dll_exports_exactly_the_fmi2_api() {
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
