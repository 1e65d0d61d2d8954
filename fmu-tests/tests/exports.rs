//! The binaries inside the FMUs export exactly the FMI 2.0 and FMI 3.0 APIs (one library
//! serves both archives): every function an importer may look up (missing ones make some
//! importers refuse the FMU at load time) and nothing else (no Rust internals).
//!
//! Read with the `object` crate rather than `nm -D`, so the check also covers the win64 DLL's
//! export table and needs no binutils.

use fmu_tests::{fmu3_path, packed_file, packed_file_of, packed_names};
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

/// FMI 3.0, every function of the standard's `fmi3Functions.h` (section 2.2 common functions,
/// 3.2 Model Exchange, 4.2 Co-Simulation, 5.2 Scheduled Execution: an FMU exports them all,
/// also those of interfaces and capabilities it does not declare). Written from the
/// standard, for the reason given at [`FMI2_FUNCTIONS`].
const FMI3_FUNCTIONS: &[&str] = &[
    // Inquire version numbers, logging
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    // Creation and destruction
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    // Initialization, events, termination, reset
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    // Getting and setting variable values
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
    // Variable dependencies
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    // FMU state
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    // Partial derivatives
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    // Configuration mode
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    // Clocks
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
    // Model Exchange
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    // Co-Simulation
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    // Scheduled Execution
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

fn check(path: &str) {
    let data = packed_file(path).unwrap_or_else(|| panic!("{} not in the FMU", path));
    check_exports(path, &data);
}

fn check_exports(path: &str, data: &[u8]) {
    let got = exported(data);
    let want: BTreeSet<String> = FMI2_FUNCTIONS
        .iter()
        .chain(FMI3_FUNCTIONS)
        .map(|s| s.to_string())
        .collect();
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
fn linux64_library_exports_exactly_the_fmi2_and_fmi3_api() {
    check(&format!("binaries/linux64/{}.so", MODEL_IDENTIFIER));
}

#[test]
fn the_fmi3_archive_holds_the_same_library() {
    let path = format!("binaries/x86_64-linux/{}.so", MODEL_IDENTIFIER);
    let data = packed_file_of(&fmu3_path(), &path)
        .unwrap_or_else(|| panic!("{} not in the FMI 3.0 FMU", path));
    check_exports(&path, &data);
    let fmi2 = packed_file(&format!("binaries/linux64/{}.so", MODEL_IDENTIFIER)).unwrap();
    assert!(data == fmi2, "the two archives hold different libraries");
}

#[test]
fn win64_dll_exports_exactly_the_fmi2_and_fmi3_api() {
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
