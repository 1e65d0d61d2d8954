//! The status queries and the functions not provided.

use super::runner::*;
use super::standard::*;
use crate::host::{ERROR, OK};
use hydraulic_tensioner::fmi2::exports::*;
use hydraulic_tensioner::fmi2::types::*;
use hydraulic_tensioner::variables::vr;
use std::ptr;

impl Runner {
    /// [`Op::Status`]: `fmi2GetStatus` / `GetRealStatus` / `GetIntegerStatus` / `GetBooleanStatus`
    /// / `GetStringStatus` (`which`) of kind `kind` (as `i8`), `null` out pointer.
    pub(super) fn status(&mut self, inst: u8, which: u8, kind: u8, null: bool) {
        let kind = kind as i8 as fmi2StatusKind;
        let nul = null;
        let hints = vec!["status kind".to_string(), "fmi2".to_string()];
        let mut st = OK;
        let mut r = 0.0;
        let mut i: fmi2Integer = 0;
        let mut b: fmi2Boolean = 7;
        let mut s: fmi2String = ptr::null();
        let time = self.time(inst).unwrap_or(f64::NAN);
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
                self.call(inst, Call::GetStatus, &hints, None, |c| unsafe {
                    fmi2GetStatus(c, kind, p)
                });
            }
            1 => {
                let p = out!(r);
                // SAFETY: out pointer or NULL.
                let status = self.call(inst, Call::GetRealStatus, &hints, None, |c| unsafe {
                    fmi2GetRealStatus(c, kind, p)
                });
                if status == OK && r.to_bits() != time.to_bits() {
                    self.fail(format!("fmi2LastSuccessfulTime {} but time {}", r, time));
                }
            }
            2 => {
                let p = out!(i);
                // SAFETY: out pointer or NULL.
                self.call(inst, Call::GetIntegerStatus, &hints, None, |c| unsafe {
                    fmi2GetIntegerStatus(c, kind, p)
                });
            }
            3 => {
                let p = out!(b);
                // SAFETY: out pointer or NULL.
                let status = self.call(inst, Call::GetBooleanStatus, &hints, None, |c| unsafe {
                    fmi2GetBooleanStatus(c, kind, p)
                });
                if status == OK && b != fmi2False {
                    self.fail(format!("fmi2Terminated = {}", b));
                }
            }
            _ => {
                let p = out!(s);
                // SAFETY: out pointer or NULL.
                self.call(inst, Call::GetStringStatus, &hints, None, |c| unsafe {
                    fmi2GetStringStatus(c, kind, p)
                });
            }
        }
    }

    /// [`Op::NotProvided`]: `fmi2CancelStep`, `fmi2GetDirectionalDerivative`,
    /// `fmi2GetRealOutputDerivatives`.
    pub(super) fn not_provided(&mut self, inst: u8, which: u8) {
        let r = [vr::PLUNGER_F];
        let k = [vr::PLUNGER_S];
        let dv = [1.0];
        let mut out = [0.0];
        let order = [1];
        let status = match which % 3 {
            // SAFETY: component or NULL.
            0 => self.call(inst, Call::CancelStep, &[], None, |c| unsafe {
                fmi2CancelStep(c)
            }),
            1 => self.call(inst, Call::GetDirectionalDerivative, &[], None, |c| {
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
            _ => self.call(inst, Call::GetRealOutputDerivatives, &[], None, |c| {
                // SAFETY: arrays of 1.
                unsafe {
                    fmi2GetRealOutputDerivatives(c, r.as_ptr(), 1, order.as_ptr(), out.as_mut_ptr())
                }
            }),
        };
        if status != ERROR {
            self.fail("a function not provided succeeded".into());
        }
    }
}
