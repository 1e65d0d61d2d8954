//! One probe per exported function (valid arguments, so that a refusal can only come from
//! the state, the interface or "not provided"), and every export with a NULL instance.

use super::{vr_of, NX, NZ};
use hydraulic_tensioner::fmi2::component::instance_of;
use hydraulic_tensioner::fmi3::exports::*;
use hydraulic_tensioner::fmi3::types::*;
use hydraulic_tensioner::variables::vr;
use std::collections::BTreeSet;
use std::ptr;
use tensioner_hardening::host3::{ERROR, OK};

// ---------------------------------------------------------------------------------------
// One probe per exported function: the call with valid arguments (for its state), so that
// a refusal can only come from the state, the interface or "not provided".

/// What a probe may use besides the instance: a saved FMU state (Co-Simulation) and its
/// serialized bytes.
pub(super) struct Ctx {
    /// The instance.
    pub(super) c: fmi3Instance,
    /// A state it saved.
    pub(super) saved: fmi3FMUState,
    /// That state serialized.
    pub(super) bytes: Vec<u8>,
}

pub(super) type Probe = fn(&Ctx) -> fmi3Status;

fn time_of(c: fmi3Instance) -> f64 {
    if c.is_null() {
        return 0.0;
    }
    // SAFETY: a live instance, no call on it in progress.
    unsafe { instance_of(c) }.core.time
}

macro_rules! probes {
    ($( $name:ident => |$x:ident| $body:expr; )*) => {
        /// Every probe, named by its function.
        pub(super) fn probes() -> Vec<(&'static str, Probe)> {
            vec![$( (stringify!($name), {
                fn p($x: &Ctx) -> fmi3Status {
                    // SAFETY: the instance is NULL or live; every array is valid for the
                    // length passed, every out pointer valid.
                    #[allow(unused_unsafe)]
                    unsafe { $body }
                }
                p as Probe
            }), )*]
        }
    };
}

probes! {
    fmi3SetDebugLogging => |x| fmi3SetDebugLogging(x.c, true, 0, ptr::null());
    fmi3EnterInitializationMode => |x| fmi3EnterInitializationMode(x.c, false, 0.0, 0.0, false, 0.0);
    fmi3ExitInitializationMode => |x| fmi3ExitInitializationMode(x.c);
    fmi3EnterEventMode => |x| fmi3EnterEventMode(x.c);
    fmi3Terminate => |x| fmi3Terminate(x.c);
    fmi3Reset => |x| fmi3Reset(x.c);
    fmi3GetFloat32 => |x| fmi3GetFloat32(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetFloat64 => |x| { let mut v = 0.0; fmi3GetFloat64(x.c, &vr::PLUNGER_F, 1, &mut v, 1) };
    fmi3GetInt8 => |x| fmi3GetInt8(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetUInt8 => |x| fmi3GetUInt8(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetInt16 => |x| fmi3GetInt16(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetUInt16 => |x| fmi3GetUInt16(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetInt32 => |x| fmi3GetInt32(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetUInt32 => |x| fmi3GetUInt32(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetInt64 => |x| fmi3GetInt64(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetUInt64 => |x| fmi3GetUInt64(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetBoolean => |x| {
        let (r, mut b) = (vr_of("plunger.forceDriven"), true);
        fmi3GetBoolean(x.c, &r, 1, &mut b, 1)
    };
    fmi3GetString => |x| fmi3GetString(x.c, ptr::null(), 0, ptr::null_mut(), 0);
    fmi3GetBinary => |x| fmi3GetBinary(x.c, ptr::null(), 0, ptr::null_mut(), ptr::null_mut(), 0);
    fmi3GetClock => |x| fmi3GetClock(x.c, ptr::null(), 0, ptr::null_mut());
    fmi3SetFloat32 => |x| fmi3SetFloat32(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetFloat64 => |x| fmi3SetFloat64(x.c, &vr::PLUNGER_V, 1, &0.0, 1);
    fmi3SetInt8 => |x| fmi3SetInt8(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetUInt8 => |x| fmi3SetUInt8(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetInt16 => |x| fmi3SetInt16(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetUInt16 => |x| fmi3SetUInt16(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetInt32 => |x| fmi3SetInt32(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetUInt32 => |x| fmi3SetUInt32(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetInt64 => |x| fmi3SetInt64(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetUInt64 => |x| fmi3SetUInt64(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetBoolean => |x| fmi3SetBoolean(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetString => |x| fmi3SetString(x.c, ptr::null(), 0, ptr::null(), 0);
    fmi3SetBinary => |x| fmi3SetBinary(x.c, ptr::null(), 0, ptr::null(), ptr::null(), 0);
    fmi3SetClock => |x| fmi3SetClock(x.c, ptr::null(), 0, ptr::null());
    fmi3GetNumberOfVariableDependencies => |x| {
        let mut n = 0;
        fmi3GetNumberOfVariableDependencies(x.c, vr::PLUNGER_F, &mut n)
    };
    fmi3GetVariableDependencies => |x| {
        let (mut e, mut i, mut k) = ([0usize; 1], [0u32; 1], [0i32; 1]);
        let mut f = [0usize; 1];
        fmi3GetVariableDependencies(x.c, vr::PLUNGER_F, e.as_mut_ptr(), i.as_mut_ptr(), f.as_mut_ptr(), k.as_mut_ptr(), 1)
    };
    fmi3GetFMUState => |x| {
        let mut s: fmi3FMUState = ptr::null_mut();
        let status = fmi3GetFMUState(x.c, &mut s);
        if !s.is_null() {
            assert_eq!(fmi3FreeFMUState(x.c, &mut s), OK);
        }
        status
    };
    fmi3SetFMUState => |x| fmi3SetFMUState(x.c, x.saved);
    fmi3FreeFMUState => |x| {
        // A state of its own to free (from the bytes: deserializing is allowed everywhere).
        let mut s: fmi3FMUState = ptr::null_mut();
        let _ = fmi3DeserializeFMUState(x.c, x.bytes.as_ptr(), x.bytes.len(), &mut s);
        let status = fmi3FreeFMUState(x.c, &mut s);
        assert!(status != OK || s.is_null(), "freed and set to NULL");
        status
    };
    fmi3SerializedFMUStateSize => |x| { let mut n = 0; fmi3SerializedFMUStateSize(x.c, x.saved, &mut n) };
    fmi3SerializeFMUState => |x| {
        let mut buffer = vec![0u8; x.bytes.len()];
        fmi3SerializeFMUState(x.c, x.saved, buffer.as_mut_ptr(), buffer.len())
    };
    fmi3DeserializeFMUState => |x| {
        let mut s: fmi3FMUState = ptr::null_mut();
        fmi3DeserializeFMUState(x.c, x.bytes.as_ptr(), x.bytes.len(), &mut s)
    };
    fmi3GetDirectionalDerivative => |x| {
        let (mut out, seed) = (0.0, 1.0);
        fmi3GetDirectionalDerivative(x.c, &vr::PLUNGER_F, 1, &vr::PLUNGER_S, 1, &seed, 1, &mut out, 1)
    };
    fmi3GetAdjointDerivative => |x| {
        let (mut out, seed) = (0.0, 1.0);
        fmi3GetAdjointDerivative(x.c, &vr::PLUNGER_F, 1, &vr::PLUNGER_S, 1, &seed, 1, &mut out, 1)
    };
    fmi3EnterConfigurationMode => |x| fmi3EnterConfigurationMode(x.c);
    fmi3ExitConfigurationMode => |x| fmi3ExitConfigurationMode(x.c);
    fmi3GetIntervalDecimal => |x| { let (mut v, mut q) = (0.0, 0); fmi3GetIntervalDecimal(x.c, &1, 1, &mut v, &mut q) };
    fmi3GetIntervalFraction => |x| {
        let (mut a, mut b, mut q) = (0, 0, 0);
        fmi3GetIntervalFraction(x.c, &1, 1, &mut a, &mut b, &mut q)
    };
    fmi3GetShiftDecimal => |x| { let mut v = 0.0; fmi3GetShiftDecimal(x.c, &1, 1, &mut v) };
    fmi3GetShiftFraction => |x| { let (mut a, mut b) = (0, 0); fmi3GetShiftFraction(x.c, &1, 1, &mut a, &mut b) };
    fmi3SetIntervalDecimal => |x| fmi3SetIntervalDecimal(x.c, &1, 1, &1.0);
    fmi3SetIntervalFraction => |x| fmi3SetIntervalFraction(x.c, &1, 1, &1, &1);
    fmi3SetShiftDecimal => |x| fmi3SetShiftDecimal(x.c, &1, 1, &1.0);
    fmi3SetShiftFraction => |x| fmi3SetShiftFraction(x.c, &1, 1, &1, &1);
    fmi3EvaluateDiscreteStates => |x| fmi3EvaluateDiscreteStates(x.c);
    fmi3UpdateDiscreteStates => |x| {
        let mut f = [false; 5];
        let mut next = 0.0;
        let [a, b, c, d, e] = &mut f;
        fmi3UpdateDiscreteStates(x.c, a, b, c, d, e, &mut next)
    };
    fmi3EnterContinuousTimeMode => |x| fmi3EnterContinuousTimeMode(x.c);
    fmi3CompletedIntegratorStep => |x| {
        let (mut enter, mut terminate) = (true, true);
        fmi3CompletedIntegratorStep(x.c, false, &mut enter, &mut terminate)
    };
    fmi3SetTime => |x| fmi3SetTime(x.c, time_of(x.c));
    fmi3SetContinuousStates => |x| {
        let mut s = [0.0; NX];
        // Its own states back where they can be read; else any (the call is refused).
        let _ = fmi3GetContinuousStates(x.c, s.as_mut_ptr(), NX);
        fmi3SetContinuousStates(x.c, s.as_ptr(), NX)
    };
    fmi3GetContinuousStateDerivatives => |x| { let mut d = [0.0; NX]; fmi3GetContinuousStateDerivatives(x.c, d.as_mut_ptr(), NX) };
    fmi3GetEventIndicators => |x| { let mut z = [0.0; NZ]; fmi3GetEventIndicators(x.c, z.as_mut_ptr(), NZ) };
    fmi3GetContinuousStates => |x| { let mut s = [0.0; NX]; fmi3GetContinuousStates(x.c, s.as_mut_ptr(), NX) };
    fmi3GetNominalsOfContinuousStates => |x| { let mut s = [0.0; NX]; fmi3GetNominalsOfContinuousStates(x.c, s.as_mut_ptr(), NX) };
    fmi3GetNumberOfEventIndicators => |x| { let mut n = 0; fmi3GetNumberOfEventIndicators(x.c, &mut n) };
    fmi3GetNumberOfContinuousStates => |x| { let mut n = 0; fmi3GetNumberOfContinuousStates(x.c, &mut n) };
    fmi3EnterStepMode => |x| fmi3EnterStepMode(x.c);
    fmi3GetOutputDerivatives => |x| { let mut d = 0.0; fmi3GetOutputDerivatives(x.c, &vr::PLUNGER_F, 1, &1, &mut d, 1) };
    fmi3DoStep => |x| {
        let (mut e, mut t, mut r, mut last) = (true, true, true, 0.0);
        fmi3DoStep(x.c, time_of(x.c), 1e-5, false, &mut e, &mut t, &mut r, &mut last)
    };
    fmi3ActivateModelPartition => |x| fmi3ActivateModelPartition(x.c, 1, 0.0);
}

/// The functions without an instance argument (or that take ownership of it).
const NO_INSTANCE_PROBE: [&str; 5] = [
    "fmi3GetVersion",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
];

#[test]
fn every_export_refuses_a_null_instance() {
    let listed: BTreeSet<&str> = EXPORTED_FUNCTIONS
        .iter()
        .copied()
        .filter(|f| !NO_INSTANCE_PROBE.contains(f))
        .collect();
    let probed: BTreeSet<&str> = probes().iter().map(|p| p.0).collect();
    assert_eq!(probed, listed, "one probe per exported function");
    let x = Ctx {
        c: ptr::null_mut(),
        saved: ptr::null_mut(),
        bytes: vec![0; 8],
    };
    for (name, probe) in probes() {
        assert_eq!(probe(&x), ERROR, "{} with a NULL instance", name);
    }
    // SAFETY: NULL is ignored.
    unsafe { fmi3FreeInstance(ptr::null_mut()) };
}
