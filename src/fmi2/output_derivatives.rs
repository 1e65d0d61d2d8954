//! Time derivatives of the outputs at the current communication point, for
//! `fmi3GetOutputDerivatives` (first order, `maxOutputDerivativeOrder = 1`): what a host
//! extrapolating the force over its next step needs. FMI 2.0's
//! `fmi2GetRealOutputDerivatives` could answer from the same code; it is still declared not
//! provided there (`maxOutputDerivativeOrder = 0`), so the FMI 2.0 archive's contract, and
//! the hardening suite's model of it, stay as they were.
//!
//! An output is a function `y(x, s, v)` of the states and the motion inputs at an instant
//! (the operating inputs, supply pressure and temperature, are held over a step). Its rate
//! is the directional derivative along the trajectory, `dy/dt = y_x x' + y_s v + y_v a`,
//! with `x'` the model's own right-hand side (the Model Exchange derivatives), the stroke
//! moving at `plunger.v` and the velocity held (FMI 3.0 has no input derivatives; an
//! acceleration set through FMI 2.0's `fmi2SetRealInputDerivatives` for the coming step
//! would be used). It is taken by a central difference along that direction in the
//! ball's current mode: the outputs are smooth functions inside a mode, so the difference
//! has an error of order `h^2` and rounding of order `eps / h_rel` ([`RELATIVE_STEP`]),
//! both far below the integrator's tolerance (a unit test checks it against the analytic
//! rate of the force, `A dp/dt + k v`). An analytic rate for each of the twenty outputs
//! would be twenty formulas more to keep in step with the model.
//!
//! The outputs describing the last step (`plunger.FMean`, `plunger.FMax`, the step
//! Jacobian) are held until the next step: their rate is zero. The force-driven plunger
//! carries its own states, which Model Exchange's model does not: refused with a message.

use super::instance::{unknown, Instance, Interface};
use super::model_exchange::MeModel;
use crate::model::tensioner::State;
use crate::plant::Plant;
use crate::variables::{self, Reading};

/// The largest relative change of a state (against its nominal value) or of the stroke
/// (against the ball's travel) over the half-step of the difference.
pub const RELATIVE_STEP: f64 = 1e-6;
/// The longest half-step of the difference (s): when nothing moves.
pub const MAX_HALF_STEP: f64 = 1e-7;

impl Instance {
    /// The first time derivatives of outputs `vrs` (each of `orders` must be 1) into
    /// `values`, at the current communication point of a Co-Simulation instance.
    pub fn output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<(), String> {
        if self.interface != Interface::CoSimulation {
            return Err(
                "output derivatives are a Co-Simulation function; in Model Exchange the host has the state derivatives".into(),
            );
        }
        for (&r, &order) in vrs.iter().zip(orders) {
            let var = variables::output_by_vr(r).ok_or_else(|| match variables::by_vr(r) {
                Some(v) => format!("{} (value reference {}) is not an output", v.name, r),
                None => unknown(r),
            })?;
            if order != 1 {
                return Err(format!(
                    "order {} of {}: this FMU gives first derivatives only (maxOutputDerivativeOrder = 1)",
                    order, var.name
                ));
            }
        }
        let core = &self.core;
        let (y, mode) = match &core.simulation {
            Some(Plant::Prescribed(sim)) => (*sim.state_vector(), sim.ball_mode()),
            Some(Plant::ForceDriven(_)) => return Err(
                "output derivatives are not available while the FMU moves the plunger (plunger.forceDriven = true)".into(),
            ),
            None => return Err("no simulation (internal error: running without one)".into()),
        };
        let mut model = MeModel::new(&core.params, &core.inputs)?;
        model.view(&y, mode);
        let dy = model.derivatives(&core.params, &core.inputs)?;
        let (s, v) = (core.inputs.s(), core.inputs.v());
        let a = core.acceleration.unwrap_or(0.0);
        let nominal = MeModel::nominals(&core.params);
        let travel = core.params.cv_x_max;
        let rate = dy
            .iter()
            .zip(nominal.iter())
            .map(|(d, n)| (d / n).abs())
            .fold((v / travel).abs(), f64::max);
        let h = if rate > 0.0 {
            (RELATIVE_STEP / rate).min(MAX_HALF_STEP)
        } else {
            MAX_HALF_STEP
        };
        let mut at = |sign: f64| -> Result<crate::model::Outputs, String> {
            let mut inputs = core.inputs;
            inputs.set_motion(s + sign * h * v, v + sign * h * a);
            let ys: State = y + dy * (sign * h);
            model.view(&ys, mode);
            model.outputs(&core.params, &inputs)
        };
        let ahead = at(1.0)?;
        let behind = at(-1.0)?;
        for (&r, value) in vrs.iter().zip(values.iter_mut()) {
            *value = match variables::output_by_vr(r).and_then(|v| v.reading) {
                Some(Reading::Now(q)) => (ahead.get(q) - behind.get(q)) / (2.0 * h),
                _ => 0.0,
            };
            if !value.is_finite() {
                return Err(format!(
                    "the derivative of value reference {} is {} (the state has left the model's range)",
                    r, value
                ));
            }
        }
        Ok(())
    }
}
