//! `fmi2DoStep`, bursts of sinusoidal steps, input derivatives.

use super::ops::*;
use super::runner::*;
use super::standard::*;
use super::*;
use crate::host::{instance_of, OK, WARNING};
use hydraulic_tensioner::fmi2::exports::*;
use hydraulic_tensioner::fmi2::types::*;
use hydraulic_tensioner::variables::{self, vr};

impl Runner {
    /// [`Op::SetInputDerivatives`]: `fmi2SetRealInputDerivatives` (orders as `i8`).
    pub(super) fn set_input_derivatives(&mut self, inst: u8, items: &[(Vr, u8, Val)], null: u8) {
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
        let vr_ptr = array(&vrs, null == 1);
        let ord_ptr = array(&orders, null == 2);
        let val_ptr = array(&values, null == 3);
        self.call(inst, Call::SetRealInputDerivatives, &hints, None, |c| {
            // SAFETY: arrays of `n` or NULL.
            unsafe { fmi2SetRealInputDerivatives(c, vr_ptr, n, ord_ptr, val_ptr) }
        });
    }

    /// [`Op::DoStep`]: `fmi2DoStep`.
    pub(super) fn communication_step(&mut self, inst: u8, current: Cur, h: Val, no_prior: bool) {
        let time = self.time(inst).unwrap_or(0.0);
        let current = match current {
            Cur::Exact => time,
            Cur::Offset(v) => time + resolve_in(v, TIME_OFFSETS, -15.0, 0.0),
            Cur::Absolute(v) => resolve_in(v, SPECIAL, -6.0, 2.0),
        };
        let mut h = resolve_in(h, STEPS, -8.0, 0.0);
        if h > self.max_step {
            h = self.max_step;
        }
        self.do_step(inst, current, h, no_prior);
    }

    /// [`Op::Drive`]: a burst of legal steps with sinusoidal inputs (from a table of amplitudes up
    /// to 1 mm, frequencies up to 1 kHz, steps of 1e-6 to 1e-4 s), optionally with the acceleration
    /// as input derivative: gets the physics into interesting states.
    pub(super) fn drive(&mut self, inst: u8, steps: u8, amp: u8, freq: u8, h: u8, accel: bool) {
        let amps = [0.2e-3, 0.05e-3, 0.5e-3, 1e-3];
        let freqs = [100.0, 10.0, 400.0, 1000.0];
        let hs = [1e-5, 1e-6, 1e-4, 5e-5];
        let a = amps[amp as usize % amps.len()];
        let w = 2.0 * std::f64::consts::PI * freqs[freq as usize % freqs.len()];
        let h = hs[h as usize % hs.len()];
        let n = (steps as usize % 16 + 1) * 8;
        for _ in 0..n {
            let t = match self.time(inst) {
                Some(t) => t,
                None => break,
            };
            let r = [vr::PLUNGER_S, vr::PLUNGER_V];
            let sv = [a * (w * t).sin(), a * w * (w * t).cos()];
            let hints = vec!["plunger.s".to_string(), "plunger.v".to_string()];
            let s = self.call(inst, Call::SetReal, &hints, None, |c| {
                // SAFETY: arrays of 2.
                unsafe { fmi2SetReal(c, r.as_ptr(), 2, sv.as_ptr()) }
            });
            if s != OK {
                break;
            }
            if accel {
                let (r, o, x) = (vr::PLUNGER_V, 1, -a * w * w * (w * t).sin());
                self.call(inst, Call::SetRealInputDerivatives, &[], None, |c| {
                    // SAFETY: arrays of 1.
                    unsafe { fmi2SetRealInputDerivatives(c, &r, 1, &o, &x) }
                });
            }
            if self.do_step(inst, t, h, true) > WARNING {
                break;
            }
        }
    }

    pub(super) fn do_step(&mut self, inst: u8, current: f64, h: f64, no_prior: bool) -> fmi2Status {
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
