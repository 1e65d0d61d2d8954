//! The inputs of an FMU instance: one value per row of the variable table's inputs, in their
//! order, so no value reference is mapped twice (the outputs are read through the rows'
//! [`crate::variables::Reading`]).
//!
//! Inputs over a communication step: displacement-driven (`plunger.forceDriven` false),
//! `plunger.s = s0 + v0 tau (+ a0 tau^2 / 2)` with `s0`, `v0` the values of `plunger.s`,
//! `plunger.v` at the step's start and `a0` the derivative of `plunger.v` from
//! `fmi2SetRealInputDerivatives`; force-driven, the host's force
//! `plunger.FExt + dFExt/dt tau + plunger.dFExt_ds (s - s0) + plunger.dFExt_dv (v - v0)`
//! ([`HostForce`]). `supply.p` and `oil.T` are held.

use crate::model::plunger_motion::HostForce;
use crate::model::Operating;
use crate::variables::{self, vr};
use serde::{Deserialize, Serialize};

/// Number of inputs: the rows of [`variables::INPUTS`].
pub const INPUT_COUNT: usize = variables::INPUTS.len();

/// Position of input `r` in [`variables::INPUTS`] (a compile-time error if it is not one).
const fn input_index(r: u32) -> usize {
    let mut i = 0;
    while i < INPUT_COUNT {
        if variables::INPUTS[i].vr == r {
            return i;
        }
        i += 1;
    }
    panic!("not an input of the variable table")
}

const S: usize = input_index(vr::PLUNGER_S);
const V: usize = input_index(vr::PLUNGER_V);
const SUPPLY_P: usize = input_index(vr::SUPPLY_P);
const OIL_T: usize = input_index(vr::OIL_T);
const FEXT: usize = input_index(vr::PLUNGER_FEXT);
const DFEXT_DS: usize = input_index(vr::PLUNGER_DFEXT_DS);
const DFEXT_DV: usize = input_index(vr::PLUNGER_DFEXT_DV);

/// The inputs as last set (or as extrapolated to the end of the last step), one value per
/// row of [`variables::INPUTS`], in its order: the table is the only map from value
/// references to inputs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    values: [f64; INPUT_COUNT],
}

impl Inputs {
    /// The start values of the variable table.
    pub fn start() -> Self {
        let mut values = [0.0; INPUT_COUNT];
        for (value, var) in values.iter_mut().zip(variables::INPUTS) {
            *value = var.start.unwrap_or(0.0);
        }
        Inputs { values }
    }

    /// The input with value reference `r`.
    pub fn get(&self, r: u32) -> Option<f64> {
        variables::INPUTS
            .iter()
            .position(|var| var.vr == r)
            .map(|i| self.values[i])
    }

    pub(super) fn slot(&mut self, r: u32) -> Option<&mut f64> {
        let i = variables::INPUTS.iter().position(|var| var.vr == r)?;
        Some(&mut self.values[i])
    }

    /// `plunger.s` (m).
    pub fn s(&self) -> f64 {
        self.values[S]
    }

    /// `plunger.v` (m/s).
    pub fn v(&self) -> f64 {
        self.values[V]
    }

    /// Sets `plunger.s` and `plunger.v` (the motion at a step's end).
    pub(super) fn set_motion(&mut self, s: f64, v: f64) {
        self.values[S] = s;
        self.values[V] = v;
    }

    /// Supply pressure and temperature.
    pub fn operating(&self) -> Operating {
        Operating {
            supply_p: self.values[SUPPLY_P],
            temperature: self.values[OIL_T],
        }
    }

    /// The host's force over a step from `t0` at stroke `s0`, velocity `v0`, its time rate
    /// `rate` (force-driven mode).
    pub(super) fn host_force(&self, t0: f64, s0: f64, v0: f64, rate: f64) -> HostForce {
        HostForce {
            t0,
            s0,
            v0,
            f0: self.values[FEXT],
            df_dt: rate,
            df_ds: self.values[DFEXT_DS],
            df_dv: self.values[DFEXT_DV],
        }
    }
}
