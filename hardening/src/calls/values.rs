//! `fmi2Get*` / `fmi2Set*` of every type, and the extreme operating values.

use super::ops::*;
use super::runner::*;
use super::standard::*;
use crate::host::{instance_of, OK};
use hydraulic_tensioner::fmi2::exports::*;
use hydraulic_tensioner::fmi2::types::*;
use hydraulic_tensioner::variables::{self, Causality, VarType};
use std::ffi::CString;

impl Runner {
    /// [`Op::GetReal`]: `fmi2GetReal` or (`real` false) `fmi2GetBoolean`; `null` 1: vr NULL, 2:
    /// value NULL.
    pub(super) fn get_values(&mut self, inst: u8, vrs: &[Vr], null: u8, real: bool) {
        let Refs {
            vars,
            vrs,
            mut hints,
        } = self.refs(vrs.iter().copied());
        // The outputs before initialization need the start state, which an
        // inadmissible parameter set (or stroke) cannot give: the reason names it.
        hints.extend(self.vars.iter().map(|v| v.name.to_string()));
        let n = vrs.len();
        let vr_ptr = array(&vrs, null == 1);
        if real {
            let mut values = vec![f64::NAN; n];
            let out = array_mut(&mut values, null == 2);
            let status = self.call(inst, Call::GetReal, &hints, None, |c| {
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
            let out = array_mut(&mut values, null == 2);
            let status = self.call(inst, Call::GetBoolean, &hints, None, |c| {
                // SAFETY: arrays of `n` or NULL.
                unsafe { fmi2GetBoolean(c, vr_ptr, n, out) }
            });
            if status == OK && values.iter().any(|&b| b != fmi2True && b != fmi2False) {
                self.fail(format!("fmi2GetBoolean gave {:?}", values));
            }
        }
    }

    /// [`Op::SetReal`]: `fmi2SetReal`; `null` 1: vr NULL, 2: value NULL.
    pub(super) fn set_reals(&mut self, inst: u8, items: &[(Vr, Val)], null: u8) {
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
        let vr_ptr = array(&vrs, null == 1);
        let val_ptr = array(&values, null == 2);
        let c = self.component(inst);
        // SAFETY: live instance or NULL.
        let before = (!c.is_null()).then(|| unsafe { instance_of(c).core.clone() });
        let status = self.call(inst, Call::SetReal, &hints, None, |c| {
            // SAFETY: arrays of `n` or NULL.
            unsafe { fmi2SetReal(c, vr_ptr, n, val_ptr) }
        });
        if let Some(before) = before {
            // SAFETY: live instance.
            let now = unsafe { &instance_of(c).core };
            if status != OK && (now.params != before.params || now.inputs != before.inputs) {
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

    /// [`Op::SetBoolean`]: `fmi2SetBoolean` (values 0, 1, -1, 2, `i32::MIN`).
    pub(super) fn set_booleans(&mut self, inst: u8, items: &[(Vr, u8)], null: u8) {
        let Refs { vrs, hints, .. } = self.refs(items.iter().map(|(r, _)| *r));
        let table = [fmi2False, fmi2True, -1, 2, i32::MIN];
        let values: Vec<fmi2Boolean> = items
            .iter()
            .map(|(_, b)| table[*b as usize % table.len()])
            .collect();
        let n = vrs.len();
        let vr_ptr = array(&vrs, null == 1);
        let val_ptr = array(&values, null == 2);
        self.call(inst, Call::SetBoolean, &hints, None, |c| {
            // SAFETY: arrays of `n` or NULL.
            unsafe { fmi2SetBoolean(c, vr_ptr, n, val_ptr) }
        });
    }

    /// [`Op::OtherType`]: `fmi2GetInteger` / `fmi2SetInteger` / `fmi2GetString` / `fmi2SetString`
    /// (`which`).
    pub(super) fn other_type(&mut self, inst: u8, which: u8, vrs: &[Vr], null: u8) {
        let Refs { vrs, hints, .. } = self.refs(vrs.iter().copied());
        let n = vrs.len();
        let vr_ptr = array(&vrs, null == 1);
        let mut ints = vec![0 as fmi2Integer; n];
        let int_ptr = array_mut(&mut ints, null == 2);
        let text = CString::new("x").unwrap();
        let mut strs: Vec<fmi2String> = vec![text.as_ptr(); n];
        let str_ptr = array_mut(&mut strs, null == 2);
        let status = match which % 4 {
            0 => self.call(inst, Call::GetInteger, &hints, None, |c| {
                // SAFETY: arrays of `n` or NULL.
                unsafe { fmi2GetInteger(c, vr_ptr, n, int_ptr) }
            }),
            1 => self.call(inst, Call::SetInteger, &hints, None, |c| {
                // SAFETY: arrays of `n` or NULL.
                unsafe { fmi2SetInteger(c, vr_ptr, n, int_ptr) }
            }),
            2 => self.call(inst, Call::GetString, &hints, None, |c| {
                // SAFETY: arrays of `n` or NULL.
                unsafe { fmi2GetString(c, vr_ptr, n, str_ptr) }
            }),
            _ => self.call(inst, Call::SetString, &hints, None, |c| {
                // SAFETY: arrays of `n` or NULL.
                unsafe { fmi2SetString(c, vr_ptr, n, str_ptr) }
            }),
        };
        if status == OK && n > 0 {
            self.fail("a call on Integer/String variables succeeded: there are none".into());
        }
    }

    /// [`Op::Extreme`]: sets one of the extreme-but-legal operating values (gap, air, temperature,
    /// supply pressure, relief valve, restitution, polytropic exponent, stroke).
    pub(super) fn extreme(&mut self, inst: u8, knob: u8, level: u8) {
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
        let (name, levels) = knobs[knob as usize % knobs.len()];
        if let Some(var) = variables::by_name(name) {
            let x = levels[level as usize % levels.len()];
            let hints = vec![name.to_string(), "chamber volume".into()];
            self.call(inst, Call::SetReal, &hints, None, |c| {
                // SAFETY: arrays of 1.
                unsafe { fmi2SetReal(c, &var.vr, 1, &x) }
            });
            if name == "relief.pCrack" {
                if let Some(on) = variables::by_name("relief.enabled") {
                    let t = fmi2True;
                    self.call(inst, Call::SetBoolean, &[on.name.to_string()], None, |c| {
                        // SAFETY: arrays of 1.
                        unsafe { fmi2SetBoolean(c, &on.vr, 1, &t) }
                    });
                }
            }
        }
    }
}
