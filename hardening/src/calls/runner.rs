//! The [`Runner`]: the instances, states and buffers of one call sequence, run op by op.

use super::fmu_states::*;
use super::invariants::*;
use super::ops::*;
use super::*;
use crate::host::{instance_of, Recorder};
use hydraulic_tensioner::fmi2::types::*;
use hydraulic_tensioner::variables::{self, Variable};
use std::ptr;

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

pub(super) struct Slot {
    pub(super) c: fmi2Component,
    pub(super) recorder: Box<Recorder>,
    pub(super) name: String,
    pub(super) has_logger: bool,
    /// Shadow of the enabled log categories.
    pub(super) flags: u32,
}

/// Runs operations and checks the invariants; owns every instance, state and buffer.
pub struct Runner {
    pub(super) slots: Vec<Option<Slot>>,
    pub(super) states: Vec<Option<Held>>,
    pub(super) buffers: Vec<Option<Vec<u8>>>,
    pub(super) vars: Vec<&'static Variable>,
    /// What was done so far.
    pub tally: Tally,
    /// Keeps every op's index for messages.
    pub(super) op_index: usize,
    /// Communication steps longer than this (s) are shortened to it: the fuzz target's
    /// throughput (a 1 s step at rest is some 35 000 integrator steps, 1e300 s hits the
    /// FMU's step budget); the property tests and the regression inputs keep them.
    pub max_step: f64,
    /// The FMI 3.0 instances ([`Op::Fmi3`]), freed with the runner.
    pub(super) fmi3: Vec<Option<super::fmi3::Slot3>>,
}

impl Default for Runner {
    fn default() -> Self {
        Self::new()
    }
}

/// The value `v` resolves to for variable `var` (or the special table without one).
pub(super) fn resolve(v: Val, var: Option<&Variable>) -> f64 {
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

pub(super) fn resolve_in(v: Val, table: &[f64], log_lo: f64, log_hi: f64) -> f64 {
    match v {
        Val::Table(b) | Val::Bound(b) => table[b as usize % table.len()],
        Val::InRange(b) => 10f64.powf(log_lo + (log_hi - log_lo) * b as f64 / 255.0),
        Val::Raw(x) => x,
    }
}

/// An array argument: `values`, or NULL where the operation asks for one (`null`) and the
/// array is not empty (a NULL array of length 0 is legal).
pub(super) fn array<T>(values: &[T], null: bool) -> *const T {
    if null && !values.is_empty() {
        ptr::null()
    } else {
        values.as_ptr()
    }
}

/// [`array`] for an output array.
pub(super) fn array_mut<T>(values: &mut [T], null: bool) -> *mut T {
    if null && !values.is_empty() {
        ptr::null_mut()
    } else {
        values.as_mut_ptr()
    }
}

/// The value references of one call: each with its variable (if the table has one), the bare
/// numbers for the C array, and what an error about them may name.
pub(super) struct Refs {
    pub(super) vars: Vec<(u32, Option<&'static Variable>)>,
    pub(super) vrs: Vec<u32>,
    pub(super) hints: Vec<String>,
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
            fmi3: (0..INSTANCES).map(|_| None).collect(),
        }
    }

    pub(super) fn var_of(&self, r: Vr) -> (u32, Option<&'static Variable>) {
        match r {
            Vr::Known(b) => {
                let v = self.vars[b as usize % self.vars.len()];
                (v.vr, Some(v))
            }
            Vr::Raw(x) => (x, variables::by_vr(x)),
        }
    }

    pub(super) fn component(&self, inst: u8) -> fmi2Component {
        self.slots[inst as usize % INSTANCES]
            .as_ref()
            .map_or(ptr::null_mut(), |s| s.c)
    }

    /// The time of instance slot `inst` (`None`: no instance there).
    pub(super) fn time(&self, inst: u8) -> Option<f64> {
        let c = self.component(inst);
        // SAFETY: live instance, no call in progress.
        (!c.is_null()).then(|| unsafe { instance_of(c).core.time })
    }

    pub(super) fn fail(&self, what: String) -> ! {
        panic!("invariant violated at op {}: {}", self.op_index, what)
    }

    pub(super) fn refs(&self, vrs: impl Iterator<Item = Vr>) -> Refs {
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

    /// Runs one operation (each kind in its own method, by topic in the sibling files).
    fn op(&mut self, op: &Op) {
        match op {
            Op::Instantiate { inst, variant } => self.instantiate(*inst, *variant),
            Op::Free { inst } => self.free_instance(*inst),
            Op::SetDebugLogging {
                inst,
                on,
                cats,
                null_array,
            } => self.set_debug_logging(*inst, *on, cats, *null_array),
            Op::Setup {
                inst,
                tol_defined,
                tol,
                start,
                stop_defined,
                stop,
            } => self.setup_experiment(*inst, *tol_defined, *tol, *start, *stop_defined, *stop),
            Op::Enter { inst } => self.enter_initialization(*inst),
            Op::Exit { inst } => self.exit_initialization(*inst),
            Op::Terminate { inst } => self.terminate(*inst),
            Op::Reset { inst } => self.reset(*inst),
            Op::GetReal { inst, vrs, null } => self.get_values(*inst, vrs, *null, true),
            Op::GetBoolean { inst, vrs, null } => self.get_values(*inst, vrs, *null, false),
            Op::SetReal { inst, items, null } => self.set_reals(*inst, items, *null),
            Op::SetBoolean { inst, items, null } => self.set_booleans(*inst, items, *null),
            Op::OtherType {
                inst,
                which,
                vrs,
                null,
            } => self.other_type(*inst, *which, vrs, *null),
            Op::SetInputDerivatives { inst, items, null } => {
                self.set_input_derivatives(*inst, items, *null)
            }
            Op::DoStep {
                inst,
                current,
                h,
                no_prior,
            } => self.communication_step(*inst, *current, *h, *no_prior),
            Op::Drive {
                inst,
                steps,
                amp,
                freq,
                h,
                accel,
            } => self.drive(*inst, *steps, *amp, *freq, *h, *accel),
            Op::Extreme { inst, knob, level } => self.extreme(*inst, *knob, *level),
            Op::GetState { inst, slot, reuse } => self.get_state(*inst, *slot, *reuse),
            Op::SetState { inst, slot, null } => self.set_state(*inst, *slot, *null),
            Op::FreeState { inst, slot } => self.free_state(*inst, *slot),
            Op::Serialize {
                inst,
                slot,
                buf,
                size,
            } => self.serialize(*inst, *slot, *buf, *size),
            Op::Deserialize {
                inst,
                buf,
                mutation,
                slot,
            } => self.deserialize(*inst, *buf, *mutation, *slot),
            Op::Status {
                inst,
                which,
                kind,
                null,
            } => self.status(*inst, *which, *kind, *null),
            Op::NotProvided { inst, which } => self.not_provided(*inst, *which),
            Op::CheckReset { inst } => self.check_reset(*inst),
            Op::Fmi3 {
                inst,
                call,
                val,
                vr,
            } => self.fmi3_call(*inst, *call, *val, *vr),
        }
    }
}
