//! FMU states: get, set, free, serialize and deserialize (damaged bytes: [`mutate`]); a state
//! belongs to the instance that made it.

use super::ops::*;
use super::runner::*;
use super::standard::*;
use super::*;
use crate::host::{state_of, states_of, ERROR, OK};
use hydraulic_tensioner::fmi2::exports::*;
use hydraulic_tensioner::fmi2::types::*;
use hydraulic_tensioner::variables::GUID;
use std::ptr;

/// An FMU state in a state slot: its handle and the instance slot whose instance made it.
/// The state belongs to that instance: only it may use or free it (any other refuses it),
/// and freeing the instance frees it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Held {
    pub(super) s: fmi2FMUstate,
    pub(super) owner: usize,
}

/// What an error about another instance's FMU state says.
pub(super) const FOREIGN: &str = "not a live FMU state of this instance";

impl Runner {
    /// Frees `old` (if any), the state of a slot about to be overwritten or emptied, through
    /// the instance that owns it.
    pub(super) fn free_replaced(&self, old: Option<Held>) {
        if let Some(mut held) = old {
            let owner = self.slots[held.owner].as_ref();
            let c = owner.expect("a state's instance outlives it").c;
            // SAFETY: a live state of the live instance `c`, freed once (its slot is
            // overwritten or emptied next).
            assert_eq!(unsafe { fmi2FreeFMUstate(c, &mut held.s) }, OK);
            assert!(held.s.is_null());
        }
    }

    pub(super) fn stored_state(&self, slot: u8) -> Option<Held> {
        self.states[slot as usize % STATE_SLOTS]
    }

    /// A call on instance slot `inst` with `held` must have been refused if the state belongs
    /// to another instance.
    pub(super) fn check_owner(&self, inst: u8, held: Option<Held>, name: &str, status: fmi2Status) {
        let idx = inst as usize % INSTANCES;
        match held {
            Some(h) if h.owner != idx && status != ERROR => self.fail(format!(
                "{} in instance slot {} returned {:?} for a state of instance slot {}",
                name, idx, status, h.owner
            )),
            _ => {}
        }
    }

    /// [`Op::GetState`]: `fmi2GetFMUstate` into slot `slot` (a new state, or `reuse` the one
    /// there).
    pub(super) fn get_state(&mut self, inst: u8, slot: u8, reuse: bool) {
        let k = slot as usize % STATE_SLOTS;
        let existing = self.states[k];
        let given = if reuse { existing } else { None };
        let handle = given.map_or(ptr::null_mut(), |h| h.s);
        let mut s = handle;
        let hints = [FOREIGN.to_string()];
        let status = self.call(inst, Call::GetFMUstate, &hints, None, |c| {
            // SAFETY: out pointer to NULL or to a state handle (never read behind).
            unsafe { fmi2GetFMUstate(c, &mut s) }
        });
        self.check_owner(inst, given, "fmi2GetFMUstate", status);
        if status == OK {
            if s.is_null() {
                self.fail("fmi2GetFMUstate OK but NULL".into());
            }
            if !reuse {
                self.free_replaced(existing);
            }
            if !handle.is_null() && s != handle {
                self.fail("fmi2GetFMUstate did not reuse the state given".into());
            }
            let owner = inst as usize % INSTANCES;
            self.states[k] = Some(Held { s, owner });
        } else if s != handle {
            self.fail("a failed fmi2GetFMUstate changed its out argument".into());
        }
    }

    /// [`Op::SetState`]: `fmi2SetFMUstate` from slot `slot` (or NULL).
    pub(super) fn set_state(&mut self, inst: u8, slot: u8, null: bool) {
        let held = if null { None } else { self.stored_state(slot) };
        let s = held.map_or(ptr::null_mut(), |h| h.s);
        // What the state holds, looked up in its own instance's table.
        let expected = held.map(|h| {
            let owner = self.slots[h.owner].as_ref().expect("a live owner").c;
            // SAFETY: a live instance, no call in progress.
            let states = unsafe { states_of(owner) };
            states.get(h.s).expect("a live state").core.state
        });
        let hints = [FOREIGN.to_string()];
        let status = self.call(inst, Call::SetFMUstate, &hints, None, |c| {
            // SAFETY: a state handle (never read behind) or NULL.
            unsafe { fmi2SetFMUstate(c, s) }
        });
        self.check_owner(inst, held, "fmi2SetFMUstate", status);
        let c = self.component(inst);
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

    /// [`Op::FreeState`]: `fmi2FreeFMUstate` of slot `slot` (empty: a NULL state).
    pub(super) fn free_state(&mut self, inst: u8, slot: u8) {
        let k = slot as usize % STATE_SLOTS;
        let held = self.states[k];
        let handle = held.map_or(ptr::null_mut(), |h| h.s);
        let mut s = handle;
        let hints = [FOREIGN.to_string()];
        let status = self.call(inst, Call::FreeFMUstate, &hints, None, |c| {
            // SAFETY: a state handle (never read behind) or NULL.
            unsafe { fmi2FreeFMUstate(c, &mut s) }
        });
        self.check_owner(inst, held, "fmi2FreeFMUstate", status);
        if status == OK {
            if !s.is_null() {
                self.fail("fmi2FreeFMUstate OK but the pointer is not NULL".into());
            }
            self.states[k] = None;
        } else if s != handle {
            self.fail("a failed fmi2FreeFMUstate changed its argument".into());
        }
    }

    /// [`Op::Serialize`]: `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate` of `slot` into
    /// buffer `buf`; `size` 0: right, 1: one short, 2: one long, 3: zero, 4: NULL buffer, 5: NULL
    /// size.
    pub(super) fn serialize(&mut self, inst: u8, slot: u8, buf: u8, size: u8) {
        let held = self.stored_state(slot);
        let s = held.map_or(ptr::null_mut(), |h| h.s);
        let mut n: usize = usize::MAX;
        let size_ptr: *mut usize = if size == 5 { ptr::null_mut() } else { &mut n };
        let hints = [FOREIGN.to_string()];
        let status = self.call(inst, Call::SerializedFMUstateSize, &hints, None, |c| {
            // SAFETY: a state handle (never read behind) or NULL; out pointer or NULL.
            unsafe { fmi2SerializedFMUstateSize(c, s, size_ptr) }
        });
        self.check_owner(inst, held, "fmi2SerializedFMUstateSize", status);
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
        let out = array_mut(&mut bytes, size == 4) as *mut fmi2Byte;
        let hints = vec!["size".to_string()];
        let status = self.call(inst, Call::SerializeFMUstate, &hints, None, |c| {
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
            self.buffers[buf as usize % BUFFERS] = Some(bytes);
        }
    }

    /// [`Op::Deserialize`]: `fmi2DeSerializeFMUstate` of buffer `buf`, damaged by `mutation`, into
    /// `slot`.
    pub(super) fn deserialize(&mut self, inst: u8, buf: u8, mutation: Mutation, slot: u8) {
        let mut bytes = self.buffers[buf as usize % BUFFERS]
            .clone()
            .unwrap_or_default();
        let intact = !bytes.is_empty() && mutation.kind == 0;
        mutate(&mut bytes, mutation);
        let k = slot as usize % STATE_SLOTS;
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
        let status = self.call(inst, Call::DeSerializeFMUstate, &hints, None, |c| {
            // SAFETY: a buffer of `len` bytes or NULL; out pointer or NULL.
            unsafe { fmi2DeSerializeFMUstate(c, data, len, out) }
        });
        if status == OK {
            if s.is_null() {
                self.fail("fmi2DeSerializeFMUstate OK but NULL".into());
            }
            self.free_replaced(self.states[k]);
            let owner = inst as usize % INSTANCES;
            self.states[k] = Some(Held { s, owner });
        } else {
            if !s.is_null() {
                self.fail("a failed fmi2DeSerializeFMUstate returned a state".into());
            }
            if intact && !self.component(inst).is_null() {
                self.fail("an intact serialized state was refused".into());
            }
        }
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

pub(super) fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}
