//! The FMI 3.0 C types this library's functions take, by hand (`fmi3PlatformTypes.h`,
//! `fmi3FunctionTypes.h`): a bindgen build would need libclang for a dozen declarations.

// The standard's type names.
#![allow(non_camel_case_types)]

use std::os::raw::{c_char, c_void};

/// `fmi3Instance`: what the instantiate functions hand out (a
/// [`Component`](crate::fmi2::component::Component), as in FMI 2.0).
pub type fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's pointer, passed back to its logger.
pub type fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: a saved FMU state (the FMI 2.0 layer's handles).
pub type fmi3FMUState = *mut c_void;
/// `fmi3ValueReference`.
pub type fmi3ValueReference = u32;
/// `fmi3Float64`.
pub type fmi3Float64 = f64;
/// `fmi3Float32`.
pub type fmi3Float32 = f32;
/// `fmi3Int8`.
pub type fmi3Int8 = i8;
/// `fmi3UInt8`.
pub type fmi3UInt8 = u8;
/// `fmi3Int16`.
pub type fmi3Int16 = i16;
/// `fmi3UInt16`.
pub type fmi3UInt16 = u16;
/// `fmi3Int32`.
pub type fmi3Int32 = i32;
/// `fmi3UInt32`.
pub type fmi3UInt32 = u32;
/// `fmi3Int64`.
pub type fmi3Int64 = i64;
/// `fmi3UInt64`.
pub type fmi3UInt64 = u64;
/// `fmi3Boolean`: C99 `bool`, which Rust's `bool` matches in size and values on every
/// platform Rust supports.
pub type fmi3Boolean = bool;
/// `fmi3String`.
pub type fmi3String = *const c_char;
/// `fmi3Byte`.
pub type fmi3Byte = u8;
/// `fmi3Binary`.
pub type fmi3Binary = *const fmi3Byte;
/// `fmi3Clock`.
pub type fmi3Clock = bool;

/// Return status of every FMI 3.0 function: the FMI 2.0 values without `fmi2Pending`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi3Status {
    /// All well.
    fmi3OK,
    /// Things are not quite right, but the computation can continue.
    fmi3Warning,
    /// The step was not completed (never returned).
    fmi3Discard,
    /// The call failed.
    fmi3Error,
    /// The instance is unusable: only `fmi3FreeInstance` may follow.
    fmi3Fatal,
}

impl From<crate::fmi2::types::fmi2Status> for fmi3Status {
    /// The FMI 2.0 layer's status in FMI 3.0 terms (`fmi2Pending` is never returned; it would
    /// be an error).
    fn from(s: crate::fmi2::types::fmi2Status) -> Self {
        use crate::fmi2::types::fmi2Status as S;
        match s {
            S::fmi2OK => fmi3Status::fmi3OK,
            S::fmi2Warning => fmi3Status::fmi3Warning,
            S::fmi2Discard => fmi3Status::fmi3Discard,
            S::fmi2Error | S::fmi2Pending => fmi3Status::fmi3Error,
            S::fmi2Fatal => fmi3Status::fmi3Fatal,
        }
    }
}

/// `fmi3DependencyKind` (of `fmi3GetVariableDependencies`, which this FMU does not provide).
pub type fmi3DependencyKind = i32;
/// `fmi3IntervalQualifier` (clocks: none here).
pub type fmi3IntervalQualifier = i32;

/// `void logMessage(instanceEnvironment, status, category, message)`: no format string,
/// unlike FMI 2.0's logger.
pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
/// `intermediateUpdate(...)` of Co-Simulation (accepted, never called:
/// `providesIntermediateUpdate="false"`).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
/// `clockUpdate(instanceEnvironment)` of Scheduled Execution (not supported).
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
/// `lockPreemption()` / `unlockPreemption()` of Scheduled Execution (not supported).
pub type fmi3PreemptionCallback = Option<unsafe extern "C" fn()>;
