//! Random FMI call sequences as a small bytecode, and an interpreter that runs them on up to
//! two instances and checks the invariants of the C API after every call.
//!
//! The same [`Op`] sequences come from three sources: the fuzz target decodes raw bytes
//! ([`decode`]), the property tests generate them (`tests/api_calls.rs`), and the committed
//! corpus and regression files are replayed through [`decode`] by a normal test. [`encode`]
//! is the inverse of [`decode`], so a scripted sequence can be written as a seed file.
//!
//! # Invariants checked after every call ([`Runner`])
//! - The status is one the standard allows: never `fmi2Fatal` (this FMU only returns it for
//!   an internal error, i.e. a caught panic), never `fmi2Pending`, `fmi2Discard` only from
//!   `fmi2DoStep`; a NULL component gives `fmi2Error`.
//! - A call the FMI 2.0 co-simulation state machine forbids in the current state is refused
//!   (`fmi2Error`, "Illegal call sequence"), except the documented extension (getters in
//!   `instantiated` read start values). A successful call moves the instance to the state
//!   the standard prescribes; a refused one leaves it where it was (only a failed
//!   integration moves it to `stepFailed`).
//! - Every `fmi2Error` / `fmi2Warning` is logged (when the instance has a logger and the
//!   status category is on) as "fmi2Xxx: reason", in the right category, with the format
//!   "%s" and the instance's name, and the reason names the problem (the offending variable
//!   or value reference, the argument, or the state). An `fmi2OK` call logs no error. A
//!   category switched off logs nothing (shadowed from `fmi2SetDebugLogging`).
//! - After `fmi2OK` from `fmi2GetReal` every value is finite, and the outputs physical
//!   (positive chamber pressure, volume, viscosity, density and bulk modulus, ball lift
//!   not negative).
//! - After `fmi2Reset` every variable reads as in a new instance, bit for bit, and at the end
//!   of a run every live instance is reset and must then reproduce a fresh instance's run
//!   bit for bit.
//! - An FMU state is used and freed only through the instance that made it: any other
//!   instance refuses it (`fmi2Error`, naming it) and changes nothing; freeing an instance
//!   frees its states.
//! - Every instance and FMU state is freed at the end, some states by `fmi2FreeFMUstate`, the
//!   others with their instance (a leak shows under LeakSanitizer or valgrind).
//!
//! Any violation is a panic with a description, which the fuzzer reports as a crash.

use crate::host::{
    boolean_vrs, callbacks, instance_of, real_vrs, state_of, states_of, Fmu, Message, Recorder,
    ERROR, OK, WARNING,
};
use hydraulic_tensioner::fmi2::exports::*;
use hydraulic_tensioner::fmi2::logging::Category;
use hydraulic_tensioner::fmi2::state::State;
use hydraulic_tensioner::fmi2::types::*;
use hydraulic_tensioner::variables::{self, vr, Causality, VarType, Variable, GUID};
use std::ffi::CString;
use std::ptr;
use std::sync::OnceLock;

/// Most operations decoded from one input.
pub const MAX_OPS: usize = 64;
/// Most elements of an array argument.
pub const MAX_ARRAY: usize = 6;
/// Instance slots.
pub const INSTANCES: usize = 2;
/// FMU-state slots.
pub const STATE_SLOTS: usize = 3;
/// Serialized-state buffers.
pub const BUFFERS: usize = 2;

/// Special real values: every setter and time argument draws from these.
pub const SPECIAL: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    f64::MAX,
    -f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e-5,
    -1e-5,
    1e-3,
    0.1,
    10.0,
    1e6,
    1e9,
    1e-12,
    0.5,
    2.0,
];

/// Communication step sizes.
pub const STEPS: &[f64] = &[
    1e-5,
    1e-6,
    1e-4,
    1e-3,
    1e-2,
    0.1,
    1.0,
    0.0,
    -1e-5,
    f64::NAN,
    f64::INFINITY,
    1e300,
    5e-324,
    1e-12,
    2e-5,
    -0.0,
];

/// Offsets of `currentCommunicationPoint` from the instance time.
pub const TIME_OFFSETS: &[f64] = &[
    1e-15,
    -1e-15,
    1e-13,
    1e-9,
    1e-5,
    -1e-5,
    1.0,
    f64::NAN,
    f64::INFINITY,
    -1e300,
];

/// Tolerances of `fmi2SetupExperiment`.
pub const TOLERANCES: &[f64] = &[
    1e-6,
    1e-3,
    1e-9,
    1e-12,
    0.5,
    0.0,
    1.0,
    -1e-6,
    f64::NAN,
    1e-300,
];

/// A real argument, resolved against its context when run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Val {
    /// Entry of the context's table ([`SPECIAL`], [`STEPS`], ...), modulo its length.
    Table(u8),
    /// A point of the variable's range (for values) or of a log scale (step sizes).
    InRange(u8),
    /// Start value, bounds and the values just outside them.
    Bound(u8),
    /// Any bit pattern.
    Raw(f64),
}

/// A value reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Vr {
    /// The variable at this index of `variables::all()` (modulo its length).
    Known(u8),
    /// Any number (mostly unknown references).
    Raw(u32),
}

/// `currentCommunicationPoint` of `fmi2DoStep`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cur {
    /// The instance's time.
    Exact,
    /// The instance's time plus an entry of [`TIME_OFFSETS`] (or any value).
    Offset(Val),
    /// Any time.
    Absolute(Val),
}

/// How a serialized state is damaged before `fmi2DeSerializeFMUstate`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mutation {
    /// 0 none, 1 truncate, 2 flip a byte, 3 version byte, 4 append a byte, 5 JSON token
    /// into the payload (header fixed up), 6 truncate the payload (header fixed up), 7 empty,
    /// 8 NULL buffer, 9 NULL out pointer, 10 another GUID, 11 size 1 too small.
    pub kind: u8,
    /// Where (modulo the length).
    pub at: u16,
    /// The byte or token used.
    pub byte: u8,
}

/// One API operation.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// (Re-)instantiate slot `inst` (freeing what is there) with one of the argument variants.
    Instantiate { inst: u8, variant: u8 },
    /// `fmi2FreeInstance`.
    Free { inst: u8 },
    /// `fmi2SetDebugLogging` with categories from a list of known, unknown and NULL names.
    SetDebugLogging {
        inst: u8,
        on: bool,
        cats: Vec<u8>,
        null_array: bool,
    },
    /// `fmi2SetupExperiment`.
    Setup {
        inst: u8,
        tol_defined: bool,
        tol: Val,
        start: Val,
        stop_defined: bool,
        stop: Val,
    },
    /// `fmi2EnterInitializationMode`.
    Enter { inst: u8 },
    /// `fmi2ExitInitializationMode`.
    Exit { inst: u8 },
    /// `fmi2Terminate`.
    Terminate { inst: u8 },
    /// `fmi2Reset`.
    Reset { inst: u8 },
    /// `fmi2GetReal`; `null` 1: vr NULL, 2: value NULL.
    GetReal { inst: u8, vrs: Vec<Vr>, null: u8 },
    /// `fmi2SetReal`; `null` 1: vr NULL, 2: value NULL.
    SetReal {
        inst: u8,
        items: Vec<(Vr, Val)>,
        null: u8,
    },
    /// `fmi2GetBoolean`.
    GetBoolean { inst: u8, vrs: Vec<Vr>, null: u8 },
    /// `fmi2SetBoolean` (values 0, 1, -1, 2, `i32::MIN`).
    SetBoolean {
        inst: u8,
        items: Vec<(Vr, u8)>,
        null: u8,
    },
    /// `fmi2GetInteger` / `fmi2SetInteger` / `fmi2GetString` / `fmi2SetString` (`which`).
    OtherType {
        inst: u8,
        which: u8,
        vrs: Vec<Vr>,
        null: u8,
    },
    /// `fmi2SetRealInputDerivatives` (orders as `i8`).
    SetInputDerivatives {
        inst: u8,
        items: Vec<(Vr, u8, Val)>,
        null: u8,
    },
    /// `fmi2DoStep`.
    DoStep {
        inst: u8,
        current: Cur,
        h: Val,
        no_prior: bool,
    },
    /// A burst of legal steps with sinusoidal inputs (from a table of amplitudes up to 1 mm,
    /// frequencies up to 1 kHz, steps of 1e-6 to 1e-4 s), optionally with the acceleration
    /// as input derivative: gets the physics into interesting states.
    Drive {
        inst: u8,
        steps: u8,
        amp: u8,
        freq: u8,
        h: u8,
        accel: bool,
    },
    /// Sets one of the extreme-but-legal operating values (gap, air, temperature, supply
    /// pressure, relief valve, restitution, polytropic exponent, stroke).
    Extreme { inst: u8, knob: u8, level: u8 },
    /// `fmi2GetFMUstate` into slot `slot` (a new state, or `reuse` the one there).
    GetState { inst: u8, slot: u8, reuse: bool },
    /// `fmi2SetFMUstate` from slot `slot` (or NULL).
    SetState { inst: u8, slot: u8, null: bool },
    /// `fmi2FreeFMUstate` of slot `slot` (empty: a NULL state).
    FreeState { inst: u8, slot: u8 },
    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate` of `slot` into buffer `buf`;
    /// `size` 0: right, 1: one short, 2: one long, 3: zero, 4: NULL buffer, 5: NULL size.
    Serialize {
        inst: u8,
        slot: u8,
        buf: u8,
        size: u8,
    },
    /// `fmi2DeSerializeFMUstate` of buffer `buf`, damaged by `mutation`, into `slot`.
    Deserialize {
        inst: u8,
        buf: u8,
        mutation: Mutation,
        slot: u8,
    },
    /// `fmi2GetStatus` / `GetRealStatus` / `GetIntegerStatus` / `GetBooleanStatus` /
    /// `GetStringStatus` (`which`) of kind `kind` (as `i8`), `null` out pointer.
    Status {
        inst: u8,
        which: u8,
        kind: u8,
        null: bool,
    },
    /// `fmi2CancelStep`, `fmi2GetDirectionalDerivative`, `fmi2GetRealOutputDerivatives`.
    NotProvided { inst: u8, which: u8 },
    /// `fmi2Reset`, then a fixed run that must match a fresh instance's bit for bit.
    CheckReset { inst: u8 },
}

/// Number of opcodes.
pub const OPCODES: u8 = 25;

/// Reads an input byte by byte; zeros once exhausted.
struct Reader<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn done(&self) -> bool {
        self.at >= self.data.len()
    }
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn f64(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.u8();
        }
        f64::from_le_bytes(b)
    }
    fn val(&mut self) -> Val {
        match self.u8() % 4 {
            0 => Val::Table(self.u8()),
            1 => Val::InRange(self.u8()),
            2 => Val::Bound(self.u8()),
            _ => Val::Raw(self.f64()),
        }
    }
    fn vr(&mut self) -> Vr {
        if self.u8() % 8 != 7 {
            Vr::Known(self.u8())
        } else {
            Vr::Raw(self.u32())
        }
    }
    fn len(&mut self) -> usize {
        self.u8() as usize % (MAX_ARRAY + 1)
    }
    fn vrs(&mut self) -> Vec<Vr> {
        let n = self.len();
        (0..n).map(|_| self.vr()).collect()
    }
    fn cur(&mut self) -> Cur {
        match self.u8() % 4 {
            0 | 1 => Cur::Exact,
            2 => Cur::Offset(self.val()),
            _ => Cur::Absolute(self.val()),
        }
    }
}

/// The operations encoded in `data` (total: every input decodes to something).
pub fn decode(data: &[u8]) -> Vec<Op> {
    let mut r = Reader { data, at: 0 };
    let mut ops = Vec::new();
    while !r.done() && ops.len() < MAX_OPS {
        let code = r.u8() % OPCODES;
        let inst = r.u8();
        let op = match code {
            0 => Op::Instantiate {
                inst,
                variant: r.u8(),
            },
            1 => Op::Free { inst },
            2 => {
                let on = r.bool();
                let n = r.len();
                let cats = (0..n).map(|_| r.u8()).collect();
                Op::SetDebugLogging {
                    inst,
                    on,
                    cats,
                    null_array: r.bool(),
                }
            }
            3 => Op::Setup {
                inst,
                tol_defined: r.bool(),
                tol: r.val(),
                start: r.val(),
                stop_defined: r.bool(),
                stop: r.val(),
            },
            4 => Op::Enter { inst },
            5 => Op::Exit { inst },
            6 => Op::Terminate { inst },
            7 => Op::Reset { inst },
            8 => Op::GetReal {
                inst,
                vrs: r.vrs(),
                null: r.u8() % 3,
            },
            9 => {
                let n = r.len();
                let items = (0..n).map(|_| (r.vr(), r.val())).collect();
                Op::SetReal {
                    inst,
                    items,
                    null: r.u8() % 3,
                }
            }
            10 => Op::GetBoolean {
                inst,
                vrs: r.vrs(),
                null: r.u8() % 3,
            },
            11 => {
                let n = r.len();
                let items = (0..n).map(|_| (r.vr(), r.u8())).collect();
                Op::SetBoolean {
                    inst,
                    items,
                    null: r.u8() % 3,
                }
            }
            12 => Op::OtherType {
                inst,
                which: r.u8() % 4,
                vrs: r.vrs(),
                null: r.u8() % 3,
            },
            13 => {
                let n = r.len();
                let items = (0..n).map(|_| (r.vr(), r.u8(), r.val())).collect();
                Op::SetInputDerivatives {
                    inst,
                    items,
                    null: r.u8() % 4,
                }
            }
            14 => Op::DoStep {
                inst,
                current: r.cur(),
                h: r.val(),
                no_prior: r.bool(),
            },
            15 => Op::Drive {
                inst,
                steps: r.u8(),
                amp: r.u8(),
                freq: r.u8(),
                h: r.u8(),
                accel: r.bool(),
            },
            16 => Op::Extreme {
                inst,
                knob: r.u8(),
                level: r.u8(),
            },
            17 => Op::GetState {
                inst,
                slot: r.u8(),
                reuse: r.bool(),
            },
            18 => Op::SetState {
                inst,
                slot: r.u8(),
                null: r.bool(),
            },
            19 => Op::FreeState { inst, slot: r.u8() },
            20 => Op::Serialize {
                inst,
                slot: r.u8(),
                buf: r.u8(),
                size: r.u8() % 6,
            },
            21 => Op::Deserialize {
                inst,
                buf: r.u8(),
                mutation: Mutation {
                    kind: r.u8() % 12,
                    at: r.u16(),
                    byte: r.u8(),
                },
                slot: r.u8(),
            },
            22 => Op::Status {
                inst,
                which: r.u8() % 5,
                kind: r.u8(),
                null: r.bool(),
            },
            23 => Op::NotProvided {
                inst,
                which: r.u8() % 3,
            },
            _ => Op::CheckReset { inst },
        };
        ops.push(op);
    }
    ops
}

/// Writes operations so that [`decode`] reads them back.
struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, b: u8) {
        self.0.push(b);
    }
    fn bool(&mut self, b: bool) {
        self.0.push(b as u8);
    }
    fn u16(&mut self, x: u16) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn val(&mut self, v: Val) {
        match v {
            Val::Table(b) => self.0.extend_from_slice(&[0, b]),
            Val::InRange(b) => self.0.extend_from_slice(&[1, b]),
            Val::Bound(b) => self.0.extend_from_slice(&[2, b]),
            Val::Raw(x) => {
                self.u8(3);
                self.0.extend_from_slice(&x.to_le_bytes());
            }
        }
    }
    fn vr(&mut self, v: Vr) {
        match v {
            Vr::Known(b) => self.0.extend_from_slice(&[0, b]),
            Vr::Raw(x) => {
                self.u8(7);
                self.u32(x);
            }
        }
    }
    fn len(&mut self, n: usize) {
        assert!(n <= MAX_ARRAY, "array of {} > {}", n, MAX_ARRAY);
        self.u8(n as u8);
    }
    fn cur(&mut self, c: Cur) {
        match c {
            Cur::Exact => self.u8(0),
            Cur::Offset(v) => {
                self.u8(2);
                self.val(v);
            }
            Cur::Absolute(v) => {
                self.u8(3);
                self.val(v);
            }
        }
    }
}

/// The bytes [`decode`] turns into `ops` (at most [`MAX_OPS`] of them are read back).
pub fn encode(ops: &[Op]) -> Vec<u8> {
    let mut w = Writer(Vec::new());
    for op in ops {
        match op {
            Op::Instantiate { inst, variant } => w.0.extend_from_slice(&[0, *inst, *variant]),
            Op::Free { inst } => w.0.extend_from_slice(&[1, *inst]),
            Op::SetDebugLogging {
                inst,
                on,
                cats,
                null_array,
            } => {
                w.0.extend_from_slice(&[2, *inst]);
                w.bool(*on);
                w.len(cats.len());
                w.0.extend_from_slice(cats);
                w.bool(*null_array);
            }
            Op::Setup {
                inst,
                tol_defined,
                tol,
                start,
                stop_defined,
                stop,
            } => {
                w.0.extend_from_slice(&[3, *inst]);
                w.bool(*tol_defined);
                w.val(*tol);
                w.val(*start);
                w.bool(*stop_defined);
                w.val(*stop);
            }
            Op::Enter { inst } => w.0.extend_from_slice(&[4, *inst]),
            Op::Exit { inst } => w.0.extend_from_slice(&[5, *inst]),
            Op::Terminate { inst } => w.0.extend_from_slice(&[6, *inst]),
            Op::Reset { inst } => w.0.extend_from_slice(&[7, *inst]),
            Op::GetReal { inst, vrs, null } | Op::GetBoolean { inst, vrs, null } => {
                let code = if matches!(op, Op::GetReal { .. }) {
                    8
                } else {
                    10
                };
                w.0.extend_from_slice(&[code, *inst]);
                w.len(vrs.len());
                for v in vrs {
                    w.vr(*v);
                }
                w.u8(*null);
            }
            Op::SetReal { inst, items, null } => {
                w.0.extend_from_slice(&[9, *inst]);
                w.len(items.len());
                for (r, v) in items {
                    w.vr(*r);
                    w.val(*v);
                }
                w.u8(*null);
            }
            Op::SetBoolean { inst, items, null } => {
                w.0.extend_from_slice(&[11, *inst]);
                w.len(items.len());
                for (r, v) in items {
                    w.vr(*r);
                    w.u8(*v);
                }
                w.u8(*null);
            }
            Op::OtherType {
                inst,
                which,
                vrs,
                null,
            } => {
                w.0.extend_from_slice(&[12, *inst, *which]);
                w.len(vrs.len());
                for v in vrs {
                    w.vr(*v);
                }
                w.u8(*null);
            }
            Op::SetInputDerivatives { inst, items, null } => {
                w.0.extend_from_slice(&[13, *inst]);
                w.len(items.len());
                for (r, order, v) in items {
                    w.vr(*r);
                    w.u8(*order);
                    w.val(*v);
                }
                w.u8(*null);
            }
            Op::DoStep {
                inst,
                current,
                h,
                no_prior,
            } => {
                w.0.extend_from_slice(&[14, *inst]);
                w.cur(*current);
                w.val(*h);
                w.bool(*no_prior);
            }
            Op::Drive {
                inst,
                steps,
                amp,
                freq,
                h,
                accel,
            } => {
                w.0.extend_from_slice(&[15, *inst, *steps, *amp, *freq, *h]);
                w.bool(*accel);
            }
            Op::Extreme { inst, knob, level } => w.0.extend_from_slice(&[16, *inst, *knob, *level]),
            Op::GetState { inst, slot, reuse } => {
                w.0.extend_from_slice(&[17, *inst, *slot]);
                w.bool(*reuse);
            }
            Op::SetState { inst, slot, null } => {
                w.0.extend_from_slice(&[18, *inst, *slot]);
                w.bool(*null);
            }
            Op::FreeState { inst, slot } => w.0.extend_from_slice(&[19, *inst, *slot]),
            Op::Serialize {
                inst,
                slot,
                buf,
                size,
            } => w.0.extend_from_slice(&[20, *inst, *slot, *buf, *size]),
            Op::Deserialize {
                inst,
                buf,
                mutation,
                slot,
            } => {
                w.0.extend_from_slice(&[21, *inst, *buf, mutation.kind]);
                w.u16(mutation.at);
                w.u8(mutation.byte);
                w.u8(*slot);
            }
            Op::Status {
                inst,
                which,
                kind,
                null,
            } => {
                w.0.extend_from_slice(&[22, *inst, *which, *kind]);
                w.bool(*null);
            }
            Op::NotProvided { inst, which } => w.0.extend_from_slice(&[23, *inst, *which]),
            Op::CheckReset { inst } => w.0.extend_from_slice(&[24, *inst]),
        }
    }
    w.0
}

// ---------------------------------------------------------------------------------------
// The oracle: the FMI 2.0 co-simulation state machine, written from the standard (not from
// src/fmi2/state.rs, which it checks).

const I: u32 = State::Instantiated as u32;
const M: u32 = State::InitializationMode as u32;
const C: u32 = State::StepComplete as u32;
const F: u32 = State::StepFailed as u32;
const T: u32 = State::Terminated as u32;

/// The functions called, with the states the standard allows them in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Call {
    fn name(self) -> String {
        format!("fmi2{:?}", self)
    }

    /// States the standard allows the call in (FMI 2.0.4, section 4.2.4; this FMU has no
    /// `stepInProgress` / `stepCanceled`: its steps are synchronous).
    fn standard_mask(self) -> u32 {
        use Call::*;
        match self {
            SetDebugLogging | Reset => I | M | C | F | T,
            SetupExperiment | EnterInitializationMode => I,
            ExitInitializationMode => M,
            Terminate => C | F,
            GetReal | GetInteger | GetBoolean | GetString => M | C | F | T,
            SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => I | M | C,
            GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => I | M | C | F | T,
            GetDirectionalDerivative => M | C | F | T,
            GetRealOutputDerivatives => C | F | T,
            DoStep => C,
            CancelStep => 0,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                C | F | T
            }
        }
    }

    /// Documented extensions of this FMU: values readable in `instantiated` too.
    fn extension_mask(self) -> u32 {
        use Call::*;
        match self {
            GetReal | GetInteger | GetBoolean | GetString => I,
            _ => 0,
        }
    }
}

/// The category flags of the logger (shadow of `fmi2SetDebugLogging`).
const EVENTS: u32 = 1;
const LOG_WARNING: u32 = 2;
const LOG_ERROR: u32 = 4;
const LOG_FATAL: u32 = 8;
const LOG_ALL: u32 = 15;
const LOG_STATUS: u32 = LOG_WARNING | LOG_ERROR | LOG_FATAL;

/// Category names offered to `fmi2SetDebugLogging` (`None`: a NULL entry).
const CATEGORY_NAMES: &[Option<&str>] = &[
    Some("logEvents"),
    Some("logStatusWarning"),
    Some("logStatusError"),
    Some("logStatusFatal"),
    Some("logAll"),
    Some("logNope"),
    Some(""),
    Some("%s%n"),
    None,
];

fn category_flags(name: &str) -> Option<u32> {
    Some(match name {
        "logEvents" => EVENTS,
        "logStatusWarning" => LOG_WARNING,
        "logStatusError" => LOG_ERROR,
        "logStatusFatal" => LOG_FATAL,
        "logAll" => LOG_ALL,
        _ => return None,
    })
}

/// Instance names used (a `%` must never reach the importer's printf as a format).
const NAMES: &[&str] = &["a", "b%s%n", ""];

/// Counts of what a run did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Operations run.
    pub ops: u64,
    /// C API calls made.
    pub calls: u64,
    /// Calls that returned `fmi2OK`.
    pub ok: u64,
    /// ... `fmi2Warning`.
    pub warnings: u64,
    /// ... `fmi2Error`.
    pub errors: u64,
    /// Successful `fmi2DoStep`s.
    pub steps: u64,
    /// Steps that ended in `stepFailed`.
    pub failed_steps: u64,
}

impl std::ops::AddAssign for Tally {
    fn add_assign(&mut self, o: Tally) {
        self.ops += o.ops;
        self.calls += o.calls;
        self.ok += o.ok;
        self.warnings += o.warnings;
        self.errors += o.errors;
        self.steps += o.steps;
        self.failed_steps += o.failed_steps;
    }
}

struct Slot {
    c: fmi2Component,
    recorder: Box<Recorder>,
    name: String,
    has_logger: bool,
    /// Shadow of the enabled log categories.
    flags: u32,
}

/// An FMU state in a state slot: its handle and the instance slot whose instance made it.
/// The state belongs to that instance: only it may use or free it (any other refuses it),
/// and freeing the instance frees it.
#[derive(Clone, Copy, Debug)]
struct Held {
    s: fmi2FMUstate,
    owner: usize,
}

/// What an error about another instance's FMU state says.
const FOREIGN: &str = "not a live FMU state of this instance";

/// What a fresh instance reads and does: the reference of the reset checks.
struct Fresh {
    reals: Vec<u64>,
    booleans: Vec<fmi2Boolean>,
    probe: Vec<u64>,
}

/// Values of every Real and Boolean variable of `c` (panics on a non-OK status).
unsafe fn read_everything(c: fmi2Component) -> (Vec<u64>, Vec<fmi2Boolean>) {
    let reals = real_vrs();
    let mut values = vec![0.0; reals.len()];
    let s = fmi2GetReal(c, reals.as_ptr(), reals.len(), values.as_mut_ptr());
    assert_eq!(s, OK, "fmi2GetReal of every Real variable");
    let booleans = boolean_vrs();
    let mut flags = vec![0; booleans.len()];
    let s = fmi2GetBoolean(c, booleans.as_ptr(), booleans.len(), flags.as_mut_ptr());
    assert_eq!(s, OK, "fmi2GetBoolean of every Boolean variable");
    (values.iter().map(|x| x.to_bits()).collect(), flags)
}

/// A fixed short run from a new (or reset) instance: outputs after every step, as bits.
unsafe fn probe(c: fmi2Component) -> Vec<u64> {
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    assert_eq!(fmi2ExitInitializationMode(c), OK);
    let outs: Vec<u32> = variables::OUTPUTS.iter().map(|v| v.vr).collect();
    let mut values = vec![0.0; outs.len()];
    let mut result = Vec::new();
    let (a, w, h) = (0.3e-3, 2.0 * std::f64::consts::PI * 200.0, 1e-5);
    for k in 0..60 {
        let t = k as f64 * h;
        let sv = [a * (w * t).sin(), a * w * (w * t).cos()];
        let r = [vr::PLUNGER_S, vr::PLUNGER_V];
        assert_eq!(fmi2SetReal(c, r.as_ptr(), 2, sv.as_ptr()), OK);
        assert_eq!(fmi2DoStep(c, t, h, fmi2False), OK, "probe step {}", k);
        assert_eq!(
            fmi2GetReal(c, outs.as_ptr(), outs.len(), values.as_mut_ptr()),
            OK
        );
        result.extend(values.iter().map(|x| x.to_bits()));
    }
    result
}

fn fresh() -> &'static Fresh {
    static FRESH: OnceLock<Fresh> = OnceLock::new();
    FRESH.get_or_init(|| {
        let fmu = Fmu::new("fresh", false);
        // SAFETY: a live instance (freed when `fmu` drops).
        let (reals, booleans) = unsafe { read_everything(fmu.c) };
        // SAFETY: as above.
        let probe = unsafe { probe(fmu.c) };
        Fresh {
            reals,
            booleans,
            probe,
        }
    })
}

/// Runs operations and checks the invariants; owns every instance, state and buffer.
pub struct Runner {
    slots: Vec<Option<Slot>>,
    states: Vec<Option<Held>>,
    buffers: Vec<Option<Vec<u8>>>,
    vars: Vec<&'static Variable>,
    /// What was done so far.
    pub tally: Tally,
    /// Keeps every op's index for messages.
    op_index: usize,
    /// Communication steps longer than this (s) are shortened to it: the fuzz target's
    /// throughput (a 1 s step at rest is some 35 000 integrator steps, 1e300 s hits the
    /// FMU's step budget); the property tests and the regression inputs keep them.
    pub max_step: f64,
}

impl Default for Runner {
    fn default() -> Self {
        Self::new()
    }
}

/// The value `v` resolves to for variable `var` (or the special table without one).
fn resolve(v: Val, var: Option<&Variable>) -> f64 {
    let bounds = var.and_then(|var| var.range.bounds());
    match (v, bounds) {
        (Val::Table(b), _) => SPECIAL[b as usize % SPECIAL.len()],
        (Val::Raw(x), _) => x,
        (Val::InRange(b), Some((lo, hi))) => lo + (hi - lo) * b as f64 / 255.0,
        (Val::InRange(b), None) => b as f64 / 255.0,
        (Val::Bound(b), Some((lo, hi))) => {
            let start = var.and_then(|v| v.start).unwrap_or(0.0);
            match b % 7 {
                0 => start,
                1 => lo,
                2 => hi,
                3 => lo.next_down(),
                4 => hi.next_up(),
                5 => start.next_up(),
                _ => -start,
            }
        }
        (Val::Bound(b), None) => {
            let start = var.and_then(|v| v.start).unwrap_or(0.0);
            if b % 2 == 0 {
                start
            } else {
                -start
            }
        }
    }
}

fn resolve_in(v: Val, table: &[f64], log_lo: f64, log_hi: f64) -> f64 {
    match v {
        Val::Table(b) | Val::Bound(b) => table[b as usize % table.len()],
        Val::InRange(b) => 10f64.powf(log_lo + (log_hi - log_lo) * b as f64 / 255.0),
        Val::Raw(x) => x,
    }
}

fn contains_any(text: &str, hints: &[String]) -> bool {
    hints.iter().any(|h| text.contains(h.as_str()))
}

/// An array argument: `values`, or NULL where the operation asks for one (`null`) and the
/// array is not empty (a NULL array of length 0 is legal).
fn array<T>(values: &[T], null: bool) -> *const T {
    if null && !values.is_empty() {
        ptr::null()
    } else {
        values.as_ptr()
    }
}

/// [`array`] for an output array.
fn array_mut<T>(values: &mut [T], null: bool) -> *mut T {
    if null && !values.is_empty() {
        ptr::null_mut()
    } else {
        values.as_mut_ptr()
    }
}

/// The value references of one call: each with its variable (if the table has one), the bare
/// numbers for the C array, and what an error about them may name.
struct Refs {
    vars: Vec<(u32, Option<&'static Variable>)>,
    vrs: Vec<u32>,
    hints: Vec<String>,
}

impl Runner {
    /// A runner with no instance yet.
    pub fn new() -> Self {
        let _ = fresh();
        Runner {
            slots: (0..INSTANCES).map(|_| None).collect(),
            states: vec![None; STATE_SLOTS],
            buffers: vec![None; BUFFERS],
            vars: variables::all().collect(),
            tally: Tally::default(),
            op_index: 0,
            max_step: f64::INFINITY,
        }
    }

    fn var_of(&self, r: Vr) -> (u32, Option<&'static Variable>) {
        match r {
            Vr::Known(b) => {
                let v = self.vars[b as usize % self.vars.len()];
                (v.vr, Some(v))
            }
            Vr::Raw(x) => (x, variables::by_vr(x)),
        }
    }

    fn component(&self, inst: u8) -> fmi2Component {
        self.slots[inst as usize % INSTANCES]
            .as_ref()
            .map_or(ptr::null_mut(), |s| s.c)
    }

    /// The time of instance slot `inst` (`None`: no instance there).
    fn time(&self, inst: u8) -> Option<f64> {
        let c = self.component(inst);
        // SAFETY: live instance, no call in progress.
        (!c.is_null()).then(|| unsafe { instance_of(c).core.time })
    }

    fn fail(&self, what: String) -> ! {
        panic!("invariant violated at op {}: {}", self.op_index, what)
    }

    /// Makes one checked call of `f` on instance slot `inst`.
    ///
    /// `hints`: strings of which the reason of an error must contain one (besides the
    /// universal ones), `success`: the state the standard prescribes after success (`None`:
    /// unchanged).
    fn call<G>(
        &mut self,
        inst: u8,
        func: Call,
        hints: &[String],
        success: Option<State>,
        f: G,
    ) -> fmi2Status
    where
        G: FnOnce(fmi2Component) -> fmi2Status,
    {
        let idx = inst as usize % INSTANCES;
        let c = self.component(inst);
        self.tally.calls += 1;
        let name = func.name();
        if c.is_null() {
            let status = f(c);
            if status != ERROR {
                self.fail(format!(
                    "{} with a NULL component returned {:?}",
                    name, status
                ));
            }
            self.tally.errors += 1;
            return status;
        }
        let (before_len, flags) = {
            let slot = self.slots[idx].as_ref().expect("live slot");
            (slot.recorder.len(), slot.flags)
        };
        // SAFETY: live instance, no call in progress.
        let before = unsafe { state_of(c) };
        let status = f(c);
        // SAFETY: as above (the call has returned).
        let after = unsafe { state_of(c) };
        let slot = self.slots[idx].as_ref().expect("live slot");
        let new: Vec<Message> = slot.recorder.since(before_len);
        let has_logger = slot.has_logger;
        let inst_name = slot.name.clone();
        match status {
            fmi2Status::fmi2OK => self.tally.ok += 1,
            fmi2Status::fmi2Warning => self.tally.warnings += 1,
            fmi2Status::fmi2Error => self.tally.errors += 1,
            fmi2Status::fmi2Discard if func == Call::DoStep => {}
            other => self.fail(format!(
                "{} in state {} returned {:?}; messages {:?}",
                name,
                before.name(),
                other,
                new
            )),
        }
        let allowed = before.is_in(func.standard_mask());
        let extended = before.is_in(func.extension_mask());
        // Every message: "%s", the instance's name, the category of its status, enabled.
        for m in &new {
            let category = match m.status {
                fmi2Status::fmi2OK => ("logEvents", EVENTS),
                fmi2Status::fmi2Warning => ("logStatusWarning", LOG_WARNING),
                fmi2Status::fmi2Error => ("logStatusError", LOG_ERROR),
                _ => ("logStatusFatal", LOG_FATAL),
            };
            if m.format != "%s" || m.instance != inst_name || m.category != category.0 {
                self.fail(format!("{}: malformed message {:?}", name, m));
            }
            if flags & category.1 == 0 {
                self.fail(format!(
                    "{}: message in a category switched off ({:#x}): {:?}",
                    name, flags, m
                ));
            }
            if m.status != fmi2Status::fmi2OK && !m.text.starts_with(&format!("{}: ", name)) {
                self.fail(format!(
                    "{}: message does not name the function: {:?}",
                    name, m
                ));
            }
        }
        let wants = |flag: u32| has_logger && flags & flag != 0;
        match status {
            fmi2Status::fmi2OK | fmi2Status::fmi2Warning => {
                if !allowed && !extended {
                    self.fail(format!(
                        "{} returned {:?} in state {}, where the standard forbids it",
                        name,
                        status,
                        before.name()
                    ));
                }
                if let Some(m) = new.iter().find(|m| m.status >= ERROR) {
                    self.fail(format!("{} returned {:?} but logged {:?}", name, status, m));
                }
                if status == WARNING
                    && wants(LOG_WARNING)
                    && !new.iter().any(|m| m.status == WARNING)
                {
                    self.fail(format!("{} returned fmi2Warning without a message", name));
                }
                let expected = success.unwrap_or(before);
                if func != Call::SetFMUstate && after != expected {
                    self.fail(format!(
                        "{} succeeded in state {} and left {}, not {}",
                        name,
                        before.name(),
                        after.name(),
                        expected.name()
                    ));
                }
            }
            _ => {
                // fmi2Error: state unchanged, except a failed integration.
                let failed_step = func == Call::DoStep
                    && before == State::StepComplete
                    && after == State::StepFailed;
                if after != before && !failed_step {
                    self.fail(format!(
                        "{} returned fmi2Error and moved the instance from {} to {}",
                        name,
                        before.name(),
                        after.name()
                    ));
                }
                if failed_step {
                    self.tally.failed_steps += 1;
                    if trace() || std::env::var_os("HARDENING_FAILED_STEPS").is_some() {
                        // SAFETY: live instance.
                        let core = unsafe { &instance_of(c).core };
                        eprintln!(
                            "failed step: {:?} inputs {:?} acceleration {:?}",
                            new.last().map(|m| m.text.as_str()),
                            core.inputs,
                            core.acceleration
                        );
                    }
                }
                if wants(LOG_ERROR) {
                    let m = match new.iter().find(|m| m.status == ERROR) {
                        Some(m) => m.clone(),
                        None => self.fail(format!(
                            "{} returned fmi2Error in state {} without logging why",
                            name,
                            before.name()
                        )),
                    };
                    let reason = &m.text[name.len() + 2..];
                    if reason.len() < 8 {
                        self.fail(format!("{}: reason too short: {:?}", name, m.text));
                    }
                    if !allowed && !extended {
                        if !reason.contains("Illegal call sequence")
                            && !reason.contains("not provided")
                        {
                            self.fail(format!(
                                "{} refused in state {} without saying so: {:?}",
                                name,
                                before.name(),
                                m.text
                            ));
                        }
                    } else if failed_step {
                        if !reason.contains("integration from t = ") {
                            self.fail(format!("failed step without its reason: {:?}", m.text));
                        }
                    } else {
                        let mut all = hints.to_vec();
                        all.extend(
                            ["Illegal call sequence", "NULL", "not provided", "internal"]
                                .iter()
                                .map(|s| s.to_string()),
                        );
                        if !contains_any(reason, &all) {
                            self.fail(format!(
                                "{}: the reason names none of {:?}: {:?}",
                                name, all, m.text
                            ));
                        }
                    }
                }
            }
        }
        status
    }

    /// Checks values read by an OK `fmi2GetReal`.
    fn check_values(&self, vrs: &[u32], values: &[f64]) {
        for (&r, &x) in vrs.iter().zip(values) {
            if !x.is_finite() {
                self.fail(format!("fmi2GetReal OK but value reference {} = {}", r, x));
            }
            let positive = [
                vr::CHAMBER_P,
                vr::CHAMBER_V,
                vr::OIL_MU,
                vr::OIL_RHO,
                vr::OIL_BULK_MODULUS,
            ];
            if positive.contains(&r) && x <= 0.0 {
                self.fail(format!("unphysical output: value reference {} = {}", r, x));
            }
            if r == vr::CHECK_VALVE_X && x < 0.0 {
                self.fail(format!("negative ball lift {}", x));
            }
        }
    }

    /// After a successful reset: every variable as in a new instance.
    fn check_as_new(&self, inst: u8) {
        let c = self.component(inst);
        // SAFETY: live instance.
        let (reals, booleans) = unsafe { read_everything(c) };
        let f = fresh();
        if reals != f.reals || booleans != f.booleans {
            self.fail("after fmi2Reset the variables differ from a new instance's".into());
        }
        // SAFETY: live instance.
        if unsafe { state_of(c) } != State::Instantiated {
            self.fail("after fmi2Reset the instance is not instantiated".into());
        }
    }

    /// Reset, probe run compared with a fresh instance's, reset again.
    fn check_reset_probe(&mut self, inst: u8) {
        let c = self.component(inst);
        if c.is_null() {
            return;
        }
        let status = self.call(inst, Call::Reset, &[], Some(State::Instantiated), |c| {
            // SAFETY: live instance.
            unsafe { fmi2Reset(c) }
        });
        if status != OK {
            // Only in `fatal`, which `call` already refused.
            self.fail(format!("fmi2Reset returned {:?}", status));
        }
        self.check_as_new(inst);
        // SAFETY: live instance.
        let run = unsafe { probe(c) };
        if run != fresh().probe {
            self.fail("after fmi2Reset a run differs from a new instance's".into());
        }
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi2Reset(c) }, OK);
    }

    fn instantiate(&mut self, inst: u8, variant: u8) {
        self.free_instance(inst);
        let idx = inst as usize % INSTANCES;
        let recorder = Box::new(Recorder::default());
        let cb = callbacks(&recorder);
        let silent = fmi2CallbackFunctions { logger: None, ..cb };
        let name_text = NAMES[(variant as usize / 16) % NAMES.len()];
        let name = CString::new(name_text).unwrap();
        let guid = CString::new(GUID).unwrap();
        let bad_guid = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        let location = CString::new("file:///nowhere/resources").unwrap();
        let logging_on = variant & 8 != 0;
        // 0 normal, 1 no logger, 2 NULL functions, 3 wrong GUID, 4 model exchange,
        // 5 NULL name, 6 NULL GUID, 7 NULL resource location
        let kind = variant % 8;
        let functions: *const fmi2CallbackFunctions = match kind {
            1 => &silent,
            2 => ptr::null(),
            _ => &cb,
        };
        let ty = if kind == 4 {
            fmi2ModelExchange
        } else {
            fmi2CoSimulation
        };
        let name_ptr = if kind == 5 {
            ptr::null()
        } else {
            name.as_ptr()
        };
        let guid_ptr = match kind {
            3 => bad_guid.as_ptr(),
            6 => ptr::null(),
            _ => guid.as_ptr(),
        };
        let loc_ptr = if kind == 7 {
            ptr::null()
        } else {
            location.as_ptr()
        };
        self.tally.calls += 1;
        // SAFETY: valid or NULL pointers as each variant intends; the recorder outlives
        // the instance (both live in the slot).
        let c = unsafe {
            fmi2Instantiate(
                name_ptr,
                ty,
                guid_ptr,
                loc_ptr,
                functions,
                fmi2False,
                logging_on as fmi2Boolean,
            )
        };
        let should_work = matches!(kind, 0 | 1 | 7);
        if should_work == c.is_null() {
            self.fail(format!(
                "fmi2Instantiate variant {}: returned {:?}; {:?}",
                kind,
                c,
                recorder.messages()
            ));
        }
        if c.is_null() {
            self.tally.errors += 1;
            let messages = recorder.messages();
            if kind != 2 {
                let ok = messages.iter().any(|m| {
                    m.status == ERROR
                        && m.format == "%s"
                        && m.text.starts_with("fmi2Instantiate: ")
                        && contains_any(
                            &m.text,
                            &[
                                "GUID".into(),
                                "fmuType".into(),
                                "instanceName".into(),
                                "functions".into(),
                            ],
                        )
                });
                if !ok {
                    self.fail(format!(
                        "failed fmi2Instantiate not explained: {:?}",
                        messages
                    ));
                }
            }
            return;
        }
        self.tally.ok += 1;
        let has_logger = kind != 1;
        let slot = Slot {
            c,
            recorder,
            name: name_text.to_string(),
            has_logger,
            flags: if logging_on { LOG_ALL } else { LOG_STATUS },
        };
        self.slots[idx] = Some(slot);
        self.check_flags(inst);
    }

    fn free_instance(&mut self, inst: u8) {
        let idx = inst as usize % INSTANCES;
        if let Some(slot) = self.slots[idx].take() {
            self.tally.calls += 1;
            // SAFETY: live instance, freed once.
            unsafe { fmi2FreeInstance(slot.c) };
            // Its states went with it.
            for held in self.states.iter_mut() {
                if held.is_some_and(|h| h.owner == idx) {
                    *held = None;
                }
            }
        } else {
            // SAFETY: NULL is a no-op.
            unsafe { fmi2FreeInstance(ptr::null_mut()) };
        }
    }

    /// The shadow of the log categories against the instance's own.
    fn check_flags(&self, inst: u8) {
        let slot = match self.slots[inst as usize % INSTANCES].as_ref() {
            Some(s) => s,
            None => return,
        };
        // SAFETY: live instance, no call in progress.
        let logger = unsafe { &instance_of(slot.c).logger };
        for (cat, flag) in [
            (Category::Events, EVENTS),
            (Category::StatusWarning, LOG_WARNING),
            (Category::StatusError, LOG_ERROR),
            (Category::StatusFatal, LOG_FATAL),
        ] {
            let expected = slot.has_logger && slot.flags & flag != 0;
            if logger.enabled(cat) != expected {
                self.fail(format!(
                    "log category {:?} is {} but the calls made say {}",
                    cat,
                    logger.enabled(cat),
                    expected
                ));
            }
        }
    }

    /// Frees `old` (if any), the state of a slot about to be overwritten or emptied, through
    /// the instance that owns it.
    fn free_replaced(&self, old: Option<Held>) {
        if let Some(mut held) = old {
            let owner = self.slots[held.owner].as_ref();
            let c = owner.expect("a state's instance outlives it").c;
            // SAFETY: a live state of the live instance `c`, freed once (its slot is
            // overwritten or emptied next).
            assert_eq!(unsafe { fmi2FreeFMUstate(c, &mut held.s) }, OK);
            assert!(held.s.is_null());
        }
    }

    fn stored_state(&self, slot: u8) -> Option<Held> {
        self.states[slot as usize % STATE_SLOTS]
    }

    /// A call on instance slot `inst` with `held` must have been refused if the state belongs
    /// to another instance.
    fn check_owner(&self, inst: u8, held: Option<Held>, name: &str, status: fmi2Status) {
        let idx = inst as usize % INSTANCES;
        match held {
            Some(h) if h.owner != idx && status != ERROR => self.fail(format!(
                "{} in instance slot {} returned {:?} for a state of instance slot {}",
                name, idx, status, h.owner
            )),
            _ => {}
        }
    }

    /// Runs `ops` (checking every call), then [`Runner::finish`].
    pub fn run(mut self, ops: &[Op]) -> Tally {
        for (i, op) in ops.iter().enumerate() {
            self.op_index = i;
            self.tally.ops += 1;
            self.op(op);
        }
        self.finish();
        self.tally
    }

    /// Resets and probes every live instance, frees everything.
    pub fn finish(&mut self) {
        self.op_index = usize::MAX;
        for i in 0..INSTANCES as u8 {
            if self.slots[i as usize].is_some() {
                self.check_reset_probe(i);
            }
        }
        // The first slot's state is freed by its instance, the others are left to
        // fmi2FreeInstance: either way nothing may be left (the leak checks).
        let first = self.states[0].take();
        self.free_replaced(first);
        for i in 0..INSTANCES as u8 {
            self.free_instance(i);
        }
    }

    fn refs(&self, vrs: impl Iterator<Item = Vr>) -> Refs {
        let vars: Vec<(u32, Option<&'static Variable>)> = vrs.map(|r| self.var_of(r)).collect();
        let mut hints = Vec::new();
        for (r, var) in &vars {
            hints.push(format!("value reference {}", r));
            if let Some(v) = var {
                hints.push(v.name.to_string());
            }
        }
        Refs {
            vrs: vars.iter().map(|r| r.0).collect(),
            vars,
            hints,
        }
    }

    fn op(&mut self, op: &Op) {
        match op {
            Op::Instantiate { inst, variant } => self.instantiate(*inst, *variant),
            Op::Free { inst } => self.free_instance(*inst),
            Op::SetDebugLogging {
                inst,
                on,
                cats,
                null_array,
            } => {
                let names: Vec<Option<CString>> = cats
                    .iter()
                    .map(|&b| {
                        CATEGORY_NAMES[b as usize % CATEGORY_NAMES.len()]
                            .map(|s| CString::new(s).unwrap())
                    })
                    .collect();
                let ptrs: Vec<fmi2String> = names
                    .iter()
                    .map(|n| n.as_ref().map_or(ptr::null(), |s| s.as_ptr()))
                    .collect();
                let mut hints: Vec<String> = vec!["unknown log category".into()];
                hints.extend(
                    names
                        .iter()
                        .flatten()
                        .map(|s| format!("\"{}\"", s.to_str().unwrap())),
                );
                let arr = array(&ptrs, *null_array);
                let (on, n) = (*on, ptrs.len());
                let status = self.call(*inst, Call::SetDebugLogging, &hints, None, |c| {
                    // SAFETY: an array of `n` strings or NULL.
                    unsafe { fmi2SetDebugLogging(c, on as fmi2Boolean, n, arr) }
                });
                // The shadow: what the standard's semantics make of the call.
                let idx = *inst as usize % INSTANCES;
                let valid = !(*null_array && n > 0)
                    && names.iter().all(|s| {
                        s.as_ref()
                            .and_then(|s| category_flags(s.to_str().unwrap()))
                            .is_some()
                    });
                if let Some(slot) = self.slots[idx].as_mut() {
                    if valid != (status == OK) {
                        self.fail(format!(
                            "fmi2SetDebugLogging {:?} returned {:?}",
                            names, status
                        ));
                    }
                    if status == OK {
                        if n == 0 {
                            slot.flags = if on { LOG_ALL } else { LOG_STATUS };
                        } else {
                            let f = names
                                .iter()
                                .flatten()
                                .filter_map(|s| category_flags(s.to_str().unwrap()))
                                .fold(0, |a, b| a | b);
                            if on {
                                slot.flags |= f;
                            } else {
                                slot.flags &= !f;
                            }
                        }
                    }
                }
                self.check_flags(*inst);
            }
            Op::Setup {
                inst,
                tol_defined,
                tol,
                start,
                stop_defined,
                stop,
            } => {
                let tol = resolve_in(*tol, TOLERANCES, -12.0, 0.0);
                let start = resolve_in(*start, SPECIAL, -6.0, 3.0);
                let stop = resolve_in(*stop, SPECIAL, -6.0, 3.0);
                let (td, sd) = (*tol_defined, *stop_defined);
                let hints: Vec<String> =
                    vec!["tolerance".into(), "startTime".into(), "stopTime".into()];
                self.call(*inst, Call::SetupExperiment, &hints, None, |c| {
                    // SAFETY: plain values.
                    unsafe {
                        fmi2SetupExperiment(
                            c,
                            td as fmi2Boolean,
                            tol,
                            start,
                            sd as fmi2Boolean,
                            stop,
                        )
                    }
                });
            }
            Op::Enter { inst } => {
                self.call(
                    *inst,
                    Call::EnterInitializationMode,
                    &[],
                    Some(State::InitializationMode),
                    // SAFETY: component or NULL.
                    |c| unsafe { fmi2EnterInitializationMode(c) },
                );
            }
            Op::Exit { inst } => {
                // An inadmissible parameter combination or stroke names a parameter or input.
                let hints: Vec<String> = self.vars.iter().map(|v| v.name.to_string()).collect();
                self.call(
                    *inst,
                    Call::ExitInitializationMode,
                    &hints,
                    Some(State::StepComplete),
                    // SAFETY: component or NULL.
                    |c| unsafe { fmi2ExitInitializationMode(c) },
                );
            }
            Op::Terminate { inst } => {
                self.call(
                    *inst,
                    Call::Terminate,
                    &[],
                    Some(State::Terminated),
                    // SAFETY: component or NULL.
                    |c| unsafe { fmi2Terminate(c) },
                );
            }
            Op::Reset { inst } => {
                let status = self.call(
                    *inst,
                    Call::Reset,
                    &[],
                    Some(State::Instantiated),
                    // SAFETY: component or NULL.
                    |c| unsafe { fmi2Reset(c) },
                );
                if status == OK {
                    self.check_as_new(*inst);
                }
            }
            Op::GetReal { inst, vrs, null } | Op::GetBoolean { inst, vrs, null } => {
                let real = matches!(op, Op::GetReal { .. });
                let Refs {
                    vars,
                    vrs,
                    mut hints,
                } = self.refs(vrs.iter().copied());
                // The outputs before initialization need the start state, which an
                // inadmissible parameter set (or stroke) cannot give: the reason names it.
                hints.extend(self.vars.iter().map(|v| v.name.to_string()));
                let n = vrs.len();
                let vr_ptr = array(&vrs, *null == 1);
                if real {
                    let mut values = vec![f64::NAN; n];
                    let out = array_mut(&mut values, *null == 2);
                    let status = self.call(*inst, Call::GetReal, &hints, None, |c| {
                        // SAFETY: arrays of `n` or NULL.
                        unsafe { fmi2GetReal(c, vr_ptr, n, out) }
                    });
                    if status == OK {
                        self.check_values(&vrs, &values);
                        let unknown = vars
                            .iter()
                            .find(|(_, v)| v.is_none_or(|v| v.ty != VarType::Real));
                        if let Some((r, _)) = unknown {
                            self.fail(format!("fmi2GetReal of value reference {} succeeded", r));
                        }
                    }
                } else {
                    let mut values: Vec<fmi2Boolean> = vec![7; n];
                    let out = array_mut(&mut values, *null == 2);
                    let status = self.call(*inst, Call::GetBoolean, &hints, None, |c| {
                        // SAFETY: arrays of `n` or NULL.
                        unsafe { fmi2GetBoolean(c, vr_ptr, n, out) }
                    });
                    if status == OK && values.iter().any(|&b| b != fmi2True && b != fmi2False) {
                        self.fail(format!("fmi2GetBoolean gave {:?}", values));
                    }
                }
            }
            Op::SetReal { inst, items, null } => {
                let Refs {
                    vars,
                    vrs,
                    mut hints,
                } = self.refs(items.iter().map(|(r, _)| *r));
                let values: Vec<f64> = items
                    .iter()
                    .zip(&vars)
                    .map(|((_, v), (_, var))| resolve(*v, *var))
                    .collect();
                hints.push("chamber volume".into());
                let n = vrs.len();
                let vr_ptr = array(&vrs, *null == 1);
                let val_ptr = array(&values, *null == 2);
                let c = self.component(*inst);
                // SAFETY: live instance or NULL.
                let before = (!c.is_null()).then(|| unsafe { instance_of(c).core.clone() });
                let status = self.call(*inst, Call::SetReal, &hints, None, |c| {
                    // SAFETY: arrays of `n` or NULL.
                    unsafe { fmi2SetReal(c, vr_ptr, n, val_ptr) }
                });
                if let Some(before) = before {
                    // SAFETY: live instance.
                    let now = unsafe { &instance_of(c).core };
                    if status != OK && (now.params != before.params || now.inputs != before.inputs)
                    {
                        self.fail("a refused fmi2SetReal changed values".into());
                    }
                    if status == OK {
                        // Every value is stored, the last of duplicates winning.
                        for &r in &vrs {
                            let last = vrs.iter().rposition(|&q| q == r).expect("r is in vrs");
                            let stored = now.inputs.get(r).or_else(|| now.params.get(r));
                            if stored.map(f64::to_bits) != Some(values[last].to_bits()) {
                                self.fail(format!(
                                    "fmi2SetReal OK but value reference {} holds {:?}, not {}",
                                    r, stored, values[last]
                                ));
                            }
                        }
                        let bad = vars.iter().zip(&values).find(|((_, var), x)| {
                            var.is_none_or(|v| {
                                v.ty != VarType::Real
                                    || v.causality == Causality::Output
                                    || v.range.check(**x).is_err()
                            })
                        });
                        if let Some(((r, _), x)) = bad {
                            self.fail(format!(
                                "fmi2SetReal accepted value reference {} = {}",
                                r, x
                            ));
                        }
                    }
                }
            }
            Op::SetBoolean { inst, items, null } => {
                let Refs { vrs, hints, .. } = self.refs(items.iter().map(|(r, _)| *r));
                let table = [fmi2False, fmi2True, -1, 2, i32::MIN];
                let values: Vec<fmi2Boolean> = items
                    .iter()
                    .map(|(_, b)| table[*b as usize % table.len()])
                    .collect();
                let n = vrs.len();
                let vr_ptr = array(&vrs, *null == 1);
                let val_ptr = array(&values, *null == 2);
                self.call(*inst, Call::SetBoolean, &hints, None, |c| {
                    // SAFETY: arrays of `n` or NULL.
                    unsafe { fmi2SetBoolean(c, vr_ptr, n, val_ptr) }
                });
            }
            Op::OtherType {
                inst,
                which,
                vrs,
                null,
            } => {
                let Refs { vrs, hints, .. } = self.refs(vrs.iter().copied());
                let n = vrs.len();
                let vr_ptr = array(&vrs, *null == 1);
                let mut ints = vec![0 as fmi2Integer; n];
                let int_ptr = array_mut(&mut ints, *null == 2);
                let text = CString::new("x").unwrap();
                let mut strs: Vec<fmi2String> = vec![text.as_ptr(); n];
                let str_ptr = array_mut(&mut strs, *null == 2);
                let status = match which % 4 {
                    0 => self.call(*inst, Call::GetInteger, &hints, None, |c| {
                        // SAFETY: arrays of `n` or NULL.
                        unsafe { fmi2GetInteger(c, vr_ptr, n, int_ptr) }
                    }),
                    1 => self.call(*inst, Call::SetInteger, &hints, None, |c| {
                        // SAFETY: arrays of `n` or NULL.
                        unsafe { fmi2SetInteger(c, vr_ptr, n, int_ptr) }
                    }),
                    2 => self.call(*inst, Call::GetString, &hints, None, |c| {
                        // SAFETY: arrays of `n` or NULL.
                        unsafe { fmi2GetString(c, vr_ptr, n, str_ptr) }
                    }),
                    _ => self.call(*inst, Call::SetString, &hints, None, |c| {
                        // SAFETY: arrays of `n` or NULL.
                        unsafe { fmi2SetString(c, vr_ptr, n, str_ptr) }
                    }),
                };
                if status == OK && n > 0 {
                    self.fail(
                        "a call on Integer/String variables succeeded: there are none".into(),
                    );
                }
            }
            Op::SetInputDerivatives { inst, items, null } => {
                let Refs { vrs, mut hints, .. } = self.refs(items.iter().map(|(r, _, _)| *r));
                let orders: Vec<fmi2Integer> = items
                    .iter()
                    .map(|(_, o, _)| *o as i8 as fmi2Integer)
                    .collect();
                let values: Vec<f64> = items
                    .iter()
                    .map(|(_, _, v)| resolve_in(*v, SPECIAL, -3.0, 6.0))
                    .collect();
                hints.push("derivative order".into());
                let n = vrs.len();
                let vr_ptr = array(&vrs, *null == 1);
                let ord_ptr = array(&orders, *null == 2);
                let val_ptr = array(&values, *null == 3);
                self.call(*inst, Call::SetRealInputDerivatives, &hints, None, |c| {
                    // SAFETY: arrays of `n` or NULL.
                    unsafe { fmi2SetRealInputDerivatives(c, vr_ptr, n, ord_ptr, val_ptr) }
                });
            }
            Op::DoStep {
                inst,
                current,
                h,
                no_prior,
            } => {
                let time = self.time(*inst).unwrap_or(0.0);
                let current = match current {
                    Cur::Exact => time,
                    Cur::Offset(v) => time + resolve_in(*v, TIME_OFFSETS, -15.0, 0.0),
                    Cur::Absolute(v) => resolve_in(*v, SPECIAL, -6.0, 2.0),
                };
                let mut h = resolve_in(*h, STEPS, -8.0, 0.0);
                if h > self.max_step {
                    h = self.max_step;
                }
                self.do_step(*inst, current, h, *no_prior);
            }
            Op::Drive {
                inst,
                steps,
                amp,
                freq,
                h,
                accel,
            } => {
                let amps = [0.2e-3, 0.05e-3, 0.5e-3, 1e-3];
                let freqs = [100.0, 10.0, 400.0, 1000.0];
                let hs = [1e-5, 1e-6, 1e-4, 5e-5];
                let a = amps[*amp as usize % amps.len()];
                let w = 2.0 * std::f64::consts::PI * freqs[*freq as usize % freqs.len()];
                let h = hs[*h as usize % hs.len()];
                let n = (*steps as usize % 16 + 1) * 8;
                for _ in 0..n {
                    let t = match self.time(*inst) {
                        Some(t) => t,
                        None => break,
                    };
                    let r = [vr::PLUNGER_S, vr::PLUNGER_V];
                    let sv = [a * (w * t).sin(), a * w * (w * t).cos()];
                    let hints = vec!["plunger.s".to_string(), "plunger.v".to_string()];
                    let s = self.call(*inst, Call::SetReal, &hints, None, |c| {
                        // SAFETY: arrays of 2.
                        unsafe { fmi2SetReal(c, r.as_ptr(), 2, sv.as_ptr()) }
                    });
                    if s != OK {
                        break;
                    }
                    if *accel {
                        let (r, o, x) = (vr::PLUNGER_V, 1, -a * w * w * (w * t).sin());
                        self.call(*inst, Call::SetRealInputDerivatives, &[], None, |c| {
                            // SAFETY: arrays of 1.
                            unsafe { fmi2SetRealInputDerivatives(c, &r, 1, &o, &x) }
                        });
                    }
                    if self.do_step(*inst, t, h, true) > WARNING {
                        break;
                    }
                }
            }
            Op::Extreme { inst, knob, level } => {
                let knobs: &[(&str, &[f64])] = &[
                    ("leakage.h", &[5e-6, 1e-4, 35e-6]),
                    ("oil.airContent", &[0.1, 0.0, 0.05]),
                    ("oil.T", &[243.15, 423.15, 373.15]),
                    ("supply.p", &[1.0e3, 1.0e6, 101_325.0]),
                    ("checkValve.restitution", &[0.95, 0.5, 0.0]),
                    ("oil.polytropicExponent", &[1.4, 1.67, 1.0]),
                    ("plunger.s", &[-0.05, 4e-3, 1e-3]),
                    ("plunger.v", &[-10.0, 10.0, 0.0]),
                    ("relief.pCrack", &[2e5, 1e6, 1e7]),
                ];
                let (name, levels) = knobs[*knob as usize % knobs.len()];
                if let Some(var) = variables::by_name(name) {
                    let x = levels[*level as usize % levels.len()];
                    let hints = vec![name.to_string(), "chamber volume".into()];
                    self.call(*inst, Call::SetReal, &hints, None, |c| {
                        // SAFETY: arrays of 1.
                        unsafe { fmi2SetReal(c, &var.vr, 1, &x) }
                    });
                    if name == "relief.pCrack" {
                        if let Some(on) = variables::by_name("relief.enabled") {
                            let t = fmi2True;
                            self.call(*inst, Call::SetBoolean, &[on.name.to_string()], None, |c| {
                                // SAFETY: arrays of 1.
                                unsafe { fmi2SetBoolean(c, &on.vr, 1, &t) }
                            });
                        }
                    }
                }
            }
            Op::GetState { inst, slot, reuse } => {
                let k = *slot as usize % STATE_SLOTS;
                let existing = self.states[k];
                let given = if *reuse { existing } else { None };
                let handle = given.map_or(ptr::null_mut(), |h| h.s);
                let mut s = handle;
                let hints = [FOREIGN.to_string()];
                let status = self.call(*inst, Call::GetFMUstate, &hints, None, |c| {
                    // SAFETY: out pointer to NULL or to a state handle (never read behind).
                    unsafe { fmi2GetFMUstate(c, &mut s) }
                });
                self.check_owner(*inst, given, "fmi2GetFMUstate", status);
                if status == OK {
                    if s.is_null() {
                        self.fail("fmi2GetFMUstate OK but NULL".into());
                    }
                    if !*reuse {
                        self.free_replaced(existing);
                    }
                    if !handle.is_null() && s != handle {
                        self.fail("fmi2GetFMUstate did not reuse the state given".into());
                    }
                    let owner = *inst as usize % INSTANCES;
                    self.states[k] = Some(Held { s, owner });
                } else if s != handle {
                    self.fail("a failed fmi2GetFMUstate changed its out argument".into());
                }
            }
            Op::SetState { inst, slot, null } => {
                let held = if *null {
                    None
                } else {
                    self.stored_state(*slot)
                };
                let s = held.map_or(ptr::null_mut(), |h| h.s);
                // What the state holds, looked up in its own instance's table.
                let expected = held.map(|h| {
                    let owner = self.slots[h.owner].as_ref().expect("a live owner").c;
                    // SAFETY: a live instance, no call in progress.
                    let states = unsafe { states_of(owner) };
                    states.get(h.s).expect("a live state").core.state
                });
                let hints = [FOREIGN.to_string()];
                let status = self.call(*inst, Call::SetFMUstate, &hints, None, |c| {
                    // SAFETY: a state handle (never read behind) or NULL.
                    unsafe { fmi2SetFMUstate(c, s) }
                });
                self.check_owner(*inst, held, "fmi2SetFMUstate", status);
                let c = self.component(*inst);
                if status == OK {
                    // SAFETY: live instance.
                    let now = unsafe { state_of(c) };
                    if Some(now) != expected {
                        self.fail(format!(
                            "fmi2SetFMUstate left the instance in {} instead of the saved {:?}",
                            now.name(),
                            expected
                        ));
                    }
                }
            }
            Op::FreeState { inst, slot } => {
                let k = *slot as usize % STATE_SLOTS;
                let held = self.states[k];
                let handle = held.map_or(ptr::null_mut(), |h| h.s);
                let mut s = handle;
                let hints = [FOREIGN.to_string()];
                let status = self.call(*inst, Call::FreeFMUstate, &hints, None, |c| {
                    // SAFETY: a state handle (never read behind) or NULL.
                    unsafe { fmi2FreeFMUstate(c, &mut s) }
                });
                self.check_owner(*inst, held, "fmi2FreeFMUstate", status);
                if status == OK {
                    if !s.is_null() {
                        self.fail("fmi2FreeFMUstate OK but the pointer is not NULL".into());
                    }
                    self.states[k] = None;
                } else if s != handle {
                    self.fail("a failed fmi2FreeFMUstate changed its argument".into());
                }
            }
            Op::Serialize {
                inst,
                slot,
                buf,
                size,
            } => {
                let held = self.stored_state(*slot);
                let s = held.map_or(ptr::null_mut(), |h| h.s);
                let mut n: usize = usize::MAX;
                let size_ptr: *mut usize = if *size == 5 { ptr::null_mut() } else { &mut n };
                let hints = [FOREIGN.to_string()];
                let status = self.call(*inst, Call::SerializedFMUstateSize, &hints, None, |c| {
                    // SAFETY: a state handle (never read behind) or NULL; out pointer or NULL.
                    unsafe { fmi2SerializedFMUstateSize(c, s, size_ptr) }
                });
                self.check_owner(*inst, held, "fmi2SerializedFMUstateSize", status);
                if status != OK {
                    return;
                }
                let given = match size {
                    1 => n - 1,
                    2 => n + 1,
                    3 => 0,
                    _ => n,
                };
                let mut bytes = vec![0u8; given.max(1)];
                let out = array_mut(&mut bytes, *size == 4) as *mut fmi2Byte;
                let hints = vec!["size".to_string()];
                let status = self.call(*inst, Call::SerializeFMUstate, &hints, None, |c| {
                    // SAFETY: a buffer of at least `given` bytes, or NULL.
                    unsafe { fmi2SerializeFMUstate(c, s, out, given) }
                });
                if status == OK {
                    if given != n || out.is_null() {
                        self.fail(format!(
                            "fmi2SerializeFMUstate OK with size {} of {}",
                            given, n
                        ));
                    }
                    bytes.truncate(n);
                    self.buffers[*buf as usize % BUFFERS] = Some(bytes);
                }
            }
            Op::Deserialize {
                inst,
                buf,
                mutation,
                slot,
            } => {
                let mut bytes = self.buffers[*buf as usize % BUFFERS]
                    .clone()
                    .unwrap_or_default();
                let intact = !bytes.is_empty() && mutation.kind == 0;
                mutate(&mut bytes, *mutation);
                let k = *slot as usize % STATE_SLOTS;
                let mut s: fmi2FMUstate = ptr::null_mut();
                let data = array(&bytes, mutation.kind == 8) as *const fmi2Byte;
                let out: *mut fmi2FMUstate = if mutation.kind == 9 {
                    ptr::null_mut()
                } else {
                    &mut s
                };
                let len = if mutation.kind == 11 {
                    bytes.len().saturating_sub(1)
                } else {
                    bytes.len()
                };
                let hints = vec!["not a valid serialized FMU state".to_string()];
                let status = self.call(*inst, Call::DeSerializeFMUstate, &hints, None, |c| {
                    // SAFETY: a buffer of `len` bytes or NULL; out pointer or NULL.
                    unsafe { fmi2DeSerializeFMUstate(c, data, len, out) }
                });
                if status == OK {
                    if s.is_null() {
                        self.fail("fmi2DeSerializeFMUstate OK but NULL".into());
                    }
                    self.free_replaced(self.states[k]);
                    let owner = *inst as usize % INSTANCES;
                    self.states[k] = Some(Held { s, owner });
                } else {
                    if !s.is_null() {
                        self.fail("a failed fmi2DeSerializeFMUstate returned a state".into());
                    }
                    if intact && !self.component(*inst).is_null() {
                        self.fail("an intact serialized state was refused".into());
                    }
                }
            }
            Op::Status {
                inst,
                which,
                kind,
                null,
            } => {
                let kind = *kind as i8 as fmi2StatusKind;
                let nul = *null;
                let hints = vec!["status kind".to_string(), "fmi2".to_string()];
                let mut st = OK;
                let mut r = 0.0;
                let mut i: fmi2Integer = 0;
                let mut b: fmi2Boolean = 7;
                let mut s: fmi2String = ptr::null();
                let time = self.time(*inst).unwrap_or(f64::NAN);
                macro_rules! out {
                    ($v:expr) => {
                        if nul {
                            ptr::null_mut()
                        } else {
                            &mut $v
                        }
                    };
                }
                match which % 5 {
                    0 => {
                        let p = out!(st);
                        // SAFETY: out pointer or NULL.
                        self.call(*inst, Call::GetStatus, &hints, None, |c| unsafe {
                            fmi2GetStatus(c, kind, p)
                        });
                    }
                    1 => {
                        let p = out!(r);
                        // SAFETY: out pointer or NULL.
                        let status =
                            self.call(*inst, Call::GetRealStatus, &hints, None, |c| unsafe {
                                fmi2GetRealStatus(c, kind, p)
                            });
                        if status == OK && r.to_bits() != time.to_bits() {
                            self.fail(format!("fmi2LastSuccessfulTime {} but time {}", r, time));
                        }
                    }
                    2 => {
                        let p = out!(i);
                        // SAFETY: out pointer or NULL.
                        self.call(*inst, Call::GetIntegerStatus, &hints, None, |c| unsafe {
                            fmi2GetIntegerStatus(c, kind, p)
                        });
                    }
                    3 => {
                        let p = out!(b);
                        // SAFETY: out pointer or NULL.
                        let status =
                            self.call(*inst, Call::GetBooleanStatus, &hints, None, |c| unsafe {
                                fmi2GetBooleanStatus(c, kind, p)
                            });
                        if status == OK && b != fmi2False {
                            self.fail(format!("fmi2Terminated = {}", b));
                        }
                    }
                    _ => {
                        let p = out!(s);
                        // SAFETY: out pointer or NULL.
                        self.call(*inst, Call::GetStringStatus, &hints, None, |c| unsafe {
                            fmi2GetStringStatus(c, kind, p)
                        });
                    }
                }
            }
            Op::NotProvided { inst, which } => {
                let r = [vr::PLUNGER_F];
                let k = [vr::PLUNGER_S];
                let dv = [1.0];
                let mut out = [0.0];
                let order = [1];
                let status = match which % 3 {
                    // SAFETY: component or NULL.
                    0 => self.call(*inst, Call::CancelStep, &[], None, |c| unsafe {
                        fmi2CancelStep(c)
                    }),
                    1 => self.call(*inst, Call::GetDirectionalDerivative, &[], None, |c| {
                        // SAFETY: arrays of 1.
                        unsafe {
                            fmi2GetDirectionalDerivative(
                                c,
                                r.as_ptr(),
                                1,
                                k.as_ptr(),
                                1,
                                dv.as_ptr(),
                                out.as_mut_ptr(),
                            )
                        }
                    }),
                    _ => self.call(*inst, Call::GetRealOutputDerivatives, &[], None, |c| {
                        // SAFETY: arrays of 1.
                        unsafe {
                            fmi2GetRealOutputDerivatives(
                                c,
                                r.as_ptr(),
                                1,
                                order.as_ptr(),
                                out.as_mut_ptr(),
                            )
                        }
                    }),
                };
                if status != ERROR {
                    self.fail("a function not provided succeeded".into());
                }
            }
            Op::CheckReset { inst } => {
                let c = self.component(*inst);
                // SAFETY: live instance.
                if !c.is_null() && unsafe { state_of(c) } != State::Fatal {
                    self.check_reset_probe(*inst);
                }
            }
        }
    }

    fn do_step(&mut self, inst: u8, current: f64, h: f64, no_prior: bool) -> fmi2Status {
        let hints: Vec<String> = [
            "communicationStepSize",
            "currentCommunicationPoint",
            "stop time",
            "chamber volume",
            "the step ends at",
            "held motion",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let c = self.component(inst);
        if trace() && !c.is_null() {
            // SAFETY: live instance.
            let core = unsafe { &instance_of(c).core };
            eprintln!(
                "trace: fmi2DoStep({:e}, {:e}) state {} inputs {:?} acceleration {:?} params {:?} experiment {:?}",
                current, h, core.state.name(), core.inputs, core.acceleration, core.params, core.experiment
            );
        }
        let status = self.call(inst, Call::DoStep, &hints, None, |c| {
            // SAFETY: component or NULL.
            unsafe { fmi2DoStep(c, current, h, no_prior as fmi2Boolean) }
        });
        if status <= WARNING {
            self.tally.steps += 1;
            let now = self.time(inst).expect("a live instance");
            if now.to_bits() != (current + h).to_bits() {
                self.fail(format!(
                    "fmi2DoStep({}, {}) OK but the time is {}, not {}",
                    current,
                    h,
                    now,
                    current + h
                ));
            }
            // Outputs after a successful step: finite and physical.
            let outs: Vec<u32> = variables::OUTPUTS.iter().map(|v| v.vr).collect();
            let mut values = vec![f64::NAN; outs.len()];
            // SAFETY: arrays of the given length.
            let s = unsafe { fmi2GetReal(c, outs.as_ptr(), outs.len(), values.as_mut_ptr()) };
            if s != OK {
                self.fail(format!(
                    "fmi2GetReal of the outputs after a step gave {:?}",
                    s
                ));
            }
            self.check_values(&outs, &values);
        }
        status
    }
}

/// Applies `m` to serialized state bytes.
pub fn mutate(bytes: &mut Vec<u8>, m: Mutation) {
    let at = |len: usize| if len == 0 { 0 } else { m.at as usize % len };
    const HEADER: usize = 20;
    let fix_header = |b: &mut Vec<u8>| {
        if b.len() >= HEADER {
            let n = (b.len() - HEADER) as u64;
            b[12..20].copy_from_slice(&n.to_le_bytes());
        }
    };
    match m.kind {
        1 => {
            let k = at(bytes.len());
            bytes.truncate(k);
        }
        2 if !bytes.is_empty() => {
            let k = at(bytes.len());
            bytes[k] ^= m.byte | 1;
        }
        3 if bytes.len() > 8 => bytes[8] = m.byte,
        4 => bytes.push(m.byte),
        5 if bytes.len() > HEADER => {
            let tokens: &[&str] = &[
                "null",
                "1e400",
                "-1",
                "NaN",
                "\"x\"",
                "[]",
                "{}",
                "0.0",
                "true",
                "-0",
                "1e-320",
                "18446744073709551616",
            ];
            let payload = bytes.len() - HEADER;
            let k = HEADER + m.at as usize % payload;
            let mut end = k;
            // Replace one JSON value-ish run (up to the next delimiter).
            while end < bytes.len() && !b",:]}".contains(&bytes[end]) {
                end += 1;
            }
            let token = tokens[m.byte as usize % tokens.len()].as_bytes();
            bytes.splice(k..end, token.iter().copied());
            fix_header(bytes);
        }
        6 if bytes.len() > HEADER => {
            let k = HEADER + m.at as usize % (bytes.len() - HEADER);
            bytes.truncate(k);
            fix_header(bytes);
        }
        7 => bytes.clear(),
        10 => {
            // Another model's GUID: one hex digit changed.
            if let Some(k) = find(bytes, GUID.as_bytes()) {
                let i = k + 1 + m.byte as usize % 8;
                bytes[i] = if bytes[i] == b'0' { b'1' } else { b'0' };
            }
        }
        _ => {}
    }
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// Whether `HARDENING_TRACE` is set: every `fmi2DoStep` is printed before it runs (to find
/// the input of a hang).
fn trace() -> bool {
    static TRACE: OnceLock<bool> = OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("HARDENING_TRACE").is_some())
}

/// The description a panic (an invariant violation) carries, for a test's failure message.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

/// Decodes and runs `data` with every step size.
pub fn run_bytes(data: &[u8]) -> Tally {
    Runner::new().run(&decode(data))
}

/// The fuzz target's body: [`run_bytes`] with communication steps of at most 0.02 s.
pub fn fuzz_one(data: &[u8]) -> Tally {
    let mut runner = Runner::new();
    runner.max_step = 0.02;
    runner.run(&decode(data))
}
