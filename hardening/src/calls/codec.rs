//! Bytes to operations ([`decode`], the fuzz input) and back ([`encode`], for seed files).

use super::ops::*;
use super::*;

/// Reads an input byte by byte; zeros once exhausted.
pub(super) struct Reader<'a> {
    pub(super) data: &'a [u8],
    pub(super) at: usize,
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
            24 => Op::CheckReset { inst },
            _ => Op::Fmi3 {
                inst,
                call: r.u8(),
                val: r.val(),
                vr: r.vr(),
            },
        };
        ops.push(op);
    }
    ops
}

/// Writes operations so that [`decode`] reads them back.
pub(super) struct Writer(Vec<u8>);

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
            Op::Fmi3 {
                inst,
                call,
                val,
                vr,
            } => {
                w.0.extend_from_slice(&[25, *inst, *call]);
                w.val(*val);
                w.vr(*vr);
            }
        }
    }
    w.0
}
