//! The operations of a call sequence and their arguments, as decoded from bytes.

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
    /// One FMI 3.0 call (`call`, modulo the list of `calls::fmi3`) on the FMI 3.0 instance of
    /// slot `inst` (its own slots, beside the FMI 2.0 ones), with `val` and `vr` as its
    /// argument where it takes one.
    Fmi3 {
        inst: u8,
        call: u8,
        val: Val,
        vr: Vr,
    },
}

/// Number of opcodes.
pub const OPCODES: u8 = 26;
