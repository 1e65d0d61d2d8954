//! FMI 2.0 Model Exchange over the same model: the host's integrator owns the continuous
//! states, the FMU evaluates their derivatives, its event indicators and its event
//! iteration. No raw pointer and no `unsafe` here (the C functions are in `exports.rs`).
//!
//! One source of truth with the Co-Simulation integrator:
//! - the continuous states are the model's own state vector `[ln(p / P_REF), x, w, r]`
//!   ([`crate::model::tensioner`]), in its order, and the derivatives are the right-hand side
//!   the RODAS4 integrator evaluates ([`Tensioner::rhs_in_motion`]), with the plunger's stroke
//!   and velocity taken from the inputs `plunger.s`, `plunger.v` at the host's time;
//! - the event indicators are the integrator's event functions ([`OdeSystem::event`]: the
//!   ball on its seat, on its stop, lifting off the seat, leaving the stop) and an event is
//!   applied by the integrator's own map ([`OdeSystem::apply_event`]: the impact with
//!   restitution, the mode switch).
//!
//! FMI 2.0 wants a fixed number of indicators while the model's active event functions
//! depend on the ball's mode (two in flight, one at a contact), so indicator 0 is the seat's
//! surface and indicator 1 the stop's: in flight the lift `x` and the room `x_max - x`; on the
//! seat indicator 0 is minus the opening force (the ball lifts off when it turns negative);
//! on the stop indicator 1 is the force holding it there. The indicator a mode does not use
//! reads `x_max`, its in-flight value at the contact the ball rests on, so it is continuous
//! through the mode switch.
//!
//! An event is due when an indicator is negative, or zero after having been positive in
//! continuous-time mode ("armed"): a ball that has just lifted off sits at `x = 0` with
//! indicator 0 zero, which is not a new impact. The relief valve is not an event: its flow
//! is continuous in the pressure (a kink at the cracking pressure,
//! [`crate::model::relief::Relief::flow`]), and the Co-Simulation integrator steps through
//! it too.
//!
//! Over 500 lines with its tests: the `ModelStructure` dependency tables of the derivatives
//! and outputs sit next to the model they describe, with the perturbation tests that check
//! them against it (one place to change when a formula changes).

use super::inputs::Inputs;
use crate::model::check_valve::BallMode;
use crate::model::tensioner::{State, N};
use crate::model::{Coefficients, Excitation, Kinematics, Operating, Outputs, Tensioner};
use crate::simulation::{change_operating, check_operating};
use crate::solver::OdeSystem;
use crate::variables::{vr, Params};

/// Number of continuous states (`nx`).
pub const STATES: usize = N;
/// Number of event indicators (`nz`): the seat's and the stop's surfaces.
pub const EVENT_INDICATORS: usize = 2;

/// What each derivative depends on: the states (indices into the state vector) and the inputs
/// (value references), the structure of the analytic Jacobian ([`Tensioner`]'s
/// `rhs_jacobian_in_motion`) over every ball mode. `modelDescription.xml`'s `Derivatives`
/// list is written from it; a unit test checks it against the right-hand side by perturbing
/// every state and input.
pub const DERIVATIVE_DEPENDENCIES: [(&[usize], &[u32]); N] = [
    // d ln p / dt: the flows (pressure, ball lift, supply), the volume and the swept flow
    // (stroke, velocity), the mixture's stiffness (free air, temperature).
    (
        &[0, 1, 3],
        &[vr::PLUNGER_S, vr::PLUNGER_V, vr::SUPPLY_P, vr::OIL_T],
    ),
    // dx/dt = w.
    (&[2], &[]),
    // dw/dt: the ball's force balance (pressures, spring, damping, squeeze film).
    (&[0, 1, 2], &[vr::SUPPLY_P, vr::OIL_T]),
    // dr/dt: release and refill (pressure, ball lift, free air, supply, volume, temperature).
    (&[0, 1, 3], &[vr::PLUNGER_S, vr::SUPPLY_P, vr::OIL_T]),
];

/// What each output depends on in Model Exchange: `(value reference, states, inputs)`, the
/// states (indices into the state vector) and inputs (value references) the output is a
/// function of at the current time, over every ball mode and parameter set.
/// `modelDescription.xml`'s `Outputs` list is written from it; unit tests check it by
/// perturbing every state and input, in every ball mode, of the model's outputs and of
/// the instance's `fmi2GetReal`.
///
/// The rows of [`Reading::LastStep`](crate::variables::Reading::LastStep) describe the last
/// Co-Simulation step. Model Exchange has no steps, so there they keep their values before a
/// first step: `plunger.FMean` and `plunger.FMax` read `plunger.F` (its dependencies), the
/// step Jacobian reads parameters only (`spring.k` or 0: no dependency). In Co-Simulation,
/// where the same attribute means direct feedthrough of the inputs at a communication point,
/// a held value set by the last `fmi2DoStep` changes with no input set afterwards; the
/// declared `plunger.F` inputs of `plunger.FMean` and `plunger.FMax` are then more than
/// needed (allowed: an importer only loses an algebraic loop it could have cut), and they are
/// exact before the first step, when both read `plunger.F`.
pub const OUTPUT_DEPENDENCIES: &[(u32, &[usize], &[u32])] = &[
    // Eq. (1): the spring at the stroke and the chamber pressure on the plunger's area.
    (vr::PLUNGER_F, &[0], &[vr::PLUNGER_S]),
    (vr::CHAMBER_P, &[0], &[]),
    // Eq. (7): the pressure drop over the clearance and the viscosity at the temperature.
    (vr::LEAKAGE_Q, &[0], &[vr::OIL_T]),
    // Eq. (3): the pressure drop over the valve, its opening, and the oil's properties.
    (vr::CHECK_VALVE_Q, &[0, 1], &[vr::SUPPLY_P, vr::OIL_T]),
    (vr::CHECK_VALVE_X, &[1], &[]),
    (vr::CHECK_VALVE_V, &[2], &[]),
    // Above the cracking pressure (when the valve is enabled).
    (vr::RELIEF_Q, &[0], &[]),
    // Eq. (18): the chamber's volume at the stroke.
    (vr::CHAMBER_V, &[], &[vr::PLUNGER_S]),
    // Eq. (9): the mixture's stiffness at the pressure and its free air.
    (vr::OIL_BULK_MODULUS, &[0, 3], &[]),
    (vr::OIL_MU, &[], &[vr::OIL_T]),
    (vr::OIL_RHO, &[], &[vr::OIL_T]),
    (vr::OIL_FREE_AIR, &[3], &[]),
    // The step Jacobian before a first step: parameters only.
    (vr::PLUNGER_DF_DS, &[], &[]),
    (vr::PLUNGER_DF_DV, &[], &[]),
    (vr::CHAMBER_DP_DS, &[], &[]),
    (vr::CHAMBER_DP_DV, &[], &[]),
    // Before a first step `plunger.F`.
    (vr::PLUNGER_FMEAN, &[0], &[vr::PLUNGER_S]),
    (vr::PLUNGER_DFMEAN_DS, &[], &[]),
    (vr::PLUNGER_DFMEAN_DV, &[], &[]),
    (vr::PLUNGER_STROKE, &[], &[vr::PLUNGER_S]),
    (vr::PLUNGER_VELOCITY, &[], &[vr::PLUNGER_V]),
    // Before a first step `plunger.F`.
    (vr::PLUNGER_FMAX, &[0], &[vr::PLUNGER_S]),
];

/// What each event indicator depends on, `(states, inputs)` as in [`DERIVATIVE_DEPENDENCIES`]:
/// the check valve's event functions ([`crate::model::check_valve::CheckValve::event`]) read
/// the chamber pressure, the ball's lift and the supply pressure (the squeeze film exerts no
/// force on a ball at rest, so neither the ball's velocity nor the oil's temperature enters).
/// FMI 3.0's `ModelStructure/EventIndicator` is written from it; a unit test checks it by
/// perturbation in every ball mode.
pub const INDICATOR_DEPENDENCIES: [(&[usize], &[u32]); EVENT_INDICATORS] =
    [(&[0, 1], &[vr::SUPPLY_P]), (&[0, 1], &[vr::SUPPLY_P])];

/// The states and inputs output `r` depends on ([`OUTPUT_DEPENDENCIES`]).
///
/// # Panics
/// If `r` has no row (a unit test writes every output's).
pub fn output_dependencies(r: u32) -> (&'static [usize], &'static [u32]) {
    OUTPUT_DEPENDENCIES
        .iter()
        .find(|row| row.0 == r)
        .map(|&(_, states, inputs)| (states, inputs))
        .unwrap_or_else(|| panic!("output {} has no row in OUTPUT_DEPENDENCIES", r))
}

/// What `fmi2NewDiscreteStates` reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EventInfo {
    /// Another `fmi2NewDiscreteStates` is needed (a further indicator is due).
    pub new_discrete_states_needed: bool,
    /// The states were changed by an impact or a mode switch.
    pub values_of_continuous_states_changed: bool,
}

/// A Model Exchange instance after `fmi2ExitInitializationMode`: the model, its operating
/// point, the states as the host last set them, and which indicators were positive since the
/// last event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeModel {
    system: Tensioner,
    operating: Operating,
    y: State,
    armed: [bool; EVENT_INDICATORS],
}

/// The plunger's motion the inputs give: stroke and velocity (no acceleration enters the
/// right-hand side).
fn motion(inputs: &Inputs) -> Kinematics {
    Kinematics {
        s: inputs.s(),
        v: inputs.v(),
        a: 0.0,
    }
}

impl MeModel {
    /// The tensioner at rest with parameters `params` and inputs `inputs`: chamber at supply
    /// pressure, ball seated, the supply's free air (the Co-Simulation start state).
    /// Force-driven mode is refused: its plunger states are not offered in Model Exchange.
    pub fn new(params: &Params, inputs: &Inputs) -> Result<Self, String> {
        if Params::flag(params.plunger_force_driven) {
            return Err("plunger.forceDriven = true is not available in Model Exchange: the host's integrator moves the plunger, so give its stroke and velocity in plunger.s and plunger.v (or use the Co-Simulation interface, where the FMU carries the plunger's mass)".into());
        }
        params.validate().map_err(|e| e.to_string())?;
        let operating = inputs.operating();
        check_operating(&operating).map_err(|e| e.to_string())?;
        crate::model::chamber::check_stroke(params, inputs.s())?;
        let k = motion(inputs);
        let system = Tensioner {
            coef: Coefficients::new(params, operating.temperature),
            // Unused: the right-hand side takes the motion from the inputs.
            excitation: Excitation::Polynomial {
                t0: 0.0,
                s0: k.s,
                v0: k.v,
                a0: 0.0,
            },
            supply_p: operating.supply_p,
            mode: BallMode::Seated,
        };
        let y = system.initial_state();
        let mut model = MeModel {
            system,
            operating,
            y,
            armed: [false; EVENT_INDICATORS],
        };
        model.arm();
        Ok(model)
    }

    /// Takes over the operating point of `inputs` (the coefficients are recomputed only when
    /// the temperature changed), checked.
    fn follow(&mut self, params: &Params, inputs: &Inputs) -> Result<(), String> {
        change_operating(
            params,
            &mut self.system,
            &mut self.operating,
            inputs.operating(),
        )
        .map_err(|e| e.to_string())
    }

    /// The continuous states.
    pub fn states(&self) -> &State {
        &self.y
    }

    /// Where the check ball is.
    pub fn ball_mode(&self) -> BallMode {
        self.system.mode
    }

    /// The model at the state `y` with the ball in `mode` (a Co-Simulation integrator's
    /// state, read as Model Exchange's variables).
    pub fn view(&mut self, y: &State, mode: BallMode) {
        self.y = *y;
        self.system.mode = mode;
    }

    /// `fmi2SetContinuousStates`: every value must be finite.
    pub fn set_states(&mut self, x: &[f64]) -> Result<(), String> {
        check_length("nx", x.len(), STATES)?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!("x[{}] = {} is not a finite number", i, x[i]));
        }
        self.y = State::from_column_slice(x);
        Ok(())
    }

    /// The derivatives at the current states with the inputs `inputs`: the integrator's
    /// right-hand side.
    pub fn derivatives(&mut self, params: &Params, inputs: &Inputs) -> Result<State, String> {
        self.follow(params, inputs)?;
        let (dy, _) = self.system.rhs_in_motion(&motion(inputs), &self.y);
        if let Some(i) = dy.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "derivative {} is {} at the states {:?} (chamber pressure {} Pa): the host's integrator has left the model's range",
                i,
                dy[i],
                self.y.as_slice(),
                Tensioner::pressure(&self.y)
            ));
        }
        Ok(dy)
    }

    /// The outputs at the current states with the inputs `inputs`.
    pub fn outputs(&mut self, params: &Params, inputs: &Inputs) -> Result<Outputs, String> {
        self.follow(params, inputs)?;
        Ok(self.system.outputs_in_motion(&motion(inputs), &self.y))
    }

    /// The integrator's event function behind indicator `k` in the current mode, if it is
    /// active (module docs).
    fn event_of(&self, k: usize) -> Option<usize> {
        match (self.system.mode, k) {
            (BallMode::Free, k) => Some(k),
            (BallMode::Seated, 0) | (BallMode::AtStop, 1) => Some(0),
            _ => None,
        }
    }

    /// The event indicators at the current states (the inputs' operating point applied).
    pub fn indicators(
        &mut self,
        params: &Params,
        inputs: &Inputs,
    ) -> Result<[f64; EVENT_INDICATORS], String> {
        self.follow(params, inputs)?;
        Ok(self.indicator_values())
    }

    fn indicator_values(&self) -> [f64; EVENT_INDICATORS] {
        let mut z = [self.system.coef.valve.x_max; EVENT_INDICATORS];
        for (k, zk) in z.iter_mut().enumerate() {
            if let Some(i) = self.event_of(k) {
                *zk = self.system.event(i, 0.0, &self.y);
            }
        }
        z
    }

    /// The first indicator whose event is due (module docs).
    fn due(&self) -> Option<usize> {
        let z = self.indicator_values();
        (0..EVENT_INDICATORS).find(|&k| z[k] < 0.0 || (z[k] == 0.0 && self.armed[k]))
    }

    /// An indicator is armed once it has been positive.
    fn arm(&mut self) {
        let z = self.indicator_values();
        for (a, zk) in self.armed.iter_mut().zip(z) {
            *a = zk > 0.0;
        }
    }

    /// `fmi2CompletedIntegratorStep` and `fmi2EnterContinuousTimeMode`: indicators now
    /// positive are armed. With `reset`, those not positive are disarmed (entering
    /// continuous-time mode after an event).
    pub fn accept(&mut self, reset: bool) {
        if reset {
            self.arm();
        } else {
            let z = self.indicator_values();
            for (a, zk) in self.armed.iter_mut().zip(z) {
                *a |= zk > 0.0;
            }
        }
    }

    /// `fmi2NewDiscreteStates`: applies the first due event with the integrator's own map
    /// (impact with restitution, mode switch) and says whether another is due.
    pub fn new_discrete_states(
        &mut self,
        params: &Params,
        inputs: &Inputs,
        t: f64,
    ) -> Result<EventInfo, String> {
        self.follow(params, inputs)?;
        let mut info = EventInfo::default();
        if let Some(k) = self.due() {
            let i = self.event_of(k).unwrap_or(0);
            let before = (self.y, self.system.mode);
            self.system.apply_event(i, t, &mut self.y);
            // A mode switch that moves no state (lift-off, leaving the stop) still changes
            // the right-hand side discontinuously: it is reported as a change so that the
            // host restarts its integrator. A multistep integrator that is not restarted
            // (fmusim's CVODE restarts only on this flag) extrapolates its steps on the
            // seat, x = 0, past a lift-off: indicator 0 reads zero on both sides of the
            // event and CVODE stops ("Root found at and very near t").
            info.values_of_continuous_states_changed =
                self.y != before.0 || self.system.mode != before.1;
            self.arm();
            info.new_discrete_states_needed = self.due().is_some();
        }
        Ok(info)
    }

    /// The nominal values of the states: the scales of the Co-Simulation integrator's error
    /// norm ([`crate::simulation::solver_config`]): 1 for the log pressure (its error is a
    /// relative pressure error), the ball's travel for the lift, the travel per millisecond
    /// for the velocity, 0.1 % for the free air.
    pub fn nominals(params: &Params) -> State {
        let x = params.cv_x_max;
        State::new(1.0, x, x * 1e3, 1e-3)
    }
}

/// `Err` naming the argument when an array's length is not the model's.
pub fn check_length(what: &str, n: usize, expected: usize) -> Result<(), String> {
    if n == expected {
        Ok(())
    } else {
        Err(format!(
            "{} = {} but this model has {} (modelDescription.xml)",
            what, n, expected
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::instance::{Instance, Interface};
    use crate::fmi2::logging::Logger;
    use crate::fmi2::types::fmi2True;
    use crate::model::quantity::Quantity;
    use crate::variables::{self, Reading, Variable};

    fn inputs_with(s: f64, v: f64) -> Inputs {
        let mut i = Inputs::start();
        *i.slot(vr::PLUNGER_S).unwrap() = s;
        *i.slot(vr::PLUNGER_V).unwrap() = v;
        i
    }

    /// Every flag that adds a term on (the relief valve is off by default, and then
    /// `relief.Q` depends on nothing): the dependency lists hold for every parameter set.
    fn all_terms_on() -> Params {
        Params {
            relief_enabled: 1.0,
            ..Params::default()
        }
    }

    /// How far each input is perturbed: a small change in its own unit.
    const INPUT_STEPS: [(u32, f64); 7] = [
        (vr::PLUNGER_S, 1e-6),
        (vr::PLUNGER_V, 1e-3),
        (vr::SUPPLY_P, 1e3),
        (vr::OIL_T, 1.0),
        (vr::PLUNGER_FEXT, 1.0),
        (vr::PLUNGER_DFEXT_DS, 1.0),
        (vr::PLUNGER_DFEXT_DV, 1.0),
    ];

    /// The states and inputs whose perturbation changes component `i` of `f(model, inputs)`
    /// at some point: a free ball in flight, a seated and a stopped one, each at a chamber
    /// pressure below supply (inflow, relief closed) and above the relief's cracking pressure
    /// (outflow, relief open), with more free air than the supply's.
    fn found_dependencies<F>(params: &Params, n: usize, f: F) -> Vec<(Vec<usize>, Vec<u32>)>
    where
        F: Fn(&mut MeModel, &Inputs) -> Vec<f64>,
    {
        let base = inputs_with(1e-4, 0.05);
        let mut found = vec![(Vec::new(), Vec::new()); n];
        let mut note = |i: usize, state: Option<usize>, input: Option<u32>| {
            let (states, inputs) = &mut found[i];
            if let Some(j) = state.filter(|j| !states.contains(j)) {
                states.push(j);
            }
            if let Some(r) = input.filter(|r| !inputs.contains(r)) {
                inputs.push(r);
            }
        };
        for p in [2e5, 1.2 * params.relief_p_crack] {
            for (mode, x, w) in [
                (BallMode::Free, 0.3 * params.cv_x_max, 0.02),
                (BallMode::Seated, 0.0, 0.0),
                (BallMode::AtStop, params.cv_x_max, 0.0),
            ] {
                let mut m = MeModel::new(params, &base).unwrap();
                m.system.mode = mode;
                let y = State::new((p / 1e5).ln(), x, w, 3e-3);
                m.y = y;
                let f0 = f(&mut m, &base);
                for j in 0..N {
                    let mut yp = y;
                    yp[j] += 1e-6 * yp[j].abs().max(1e-6);
                    m.y = yp;
                    let fp = f(&mut m, &base);
                    m.y = y;
                    for i in (0..n).filter(|&i| fp[i] != f0[i]) {
                        note(i, Some(j), None);
                    }
                }
                for (r, dv) in INPUT_STEPS {
                    let mut inputs = base;
                    *inputs.slot(r).unwrap() += dv;
                    let fp = f(&mut m, &inputs);
                    for i in (0..n).filter(|&i| fp[i] != f0[i]) {
                        note(i, None, Some(r));
                    }
                }
            }
        }
        for (states, inputs) in found.iter_mut() {
            states.sort_unstable();
            inputs.sort_unstable();
        }
        found
    }

    /// `(states, inputs)` sorted.
    fn sorted(states: &[usize], inputs: &[u32]) -> (Vec<usize>, Vec<u32>) {
        let (mut s, mut i) = (states.to_vec(), inputs.to_vec());
        s.sort_unstable();
        i.sort_unstable();
        (s, i)
    }

    /// The declared dependencies are exactly the ones a perturbation of each state and
    /// input changes, in every ball mode (a derivative listed as depending on something
    /// must change with it in some mode, one not listed in none).
    #[test]
    fn derivative_dependencies_are_the_right_hand_sides() {
        let params = all_terms_on();
        let found = found_dependencies(&params, N, |m, inputs| {
            m.derivatives(&params, inputs).unwrap().as_slice().to_vec()
        });
        for (i, (states, inputs)) in DERIVATIVE_DEPENDENCIES.iter().enumerate() {
            assert_eq!(found[i], sorted(states, inputs), "derivative {}", i);
        }
    }

    /// The declared output dependencies of the model's current-time outputs are exactly the
    /// ones a perturbation changes, in some ball mode.
    #[test]
    fn output_dependencies_are_the_outputs_formulas() {
        let params = all_terms_on();
        let now: Vec<(&Variable, Quantity)> = variables::OUTPUTS
            .iter()
            .filter_map(|v| match v.reading {
                Some(Reading::Now(q)) => Some((v, q)),
                _ => None,
            })
            .collect();
        let found = found_dependencies(&params, now.len(), |m, inputs| {
            let o = m.outputs(&params, inputs).unwrap();
            now.iter().map(|&(_, q)| o.get(q)).collect()
        });
        for ((v, _), found) in now.iter().zip(&found) {
            let (states, inputs) = output_dependencies(v.vr);
            assert_eq!(*found, sorted(states, inputs), "{}", v.name);
        }
    }

    /// The declared indicator dependencies are exactly the ones a perturbation changes, in
    /// some ball mode.
    #[test]
    fn indicator_dependencies_are_the_event_functions() {
        let params = all_terms_on();
        let found = found_dependencies(&params, EVENT_INDICATORS, |m, inputs| {
            m.indicators(&params, inputs).unwrap().to_vec()
        });
        for (k, (states, inputs)) in INDICATOR_DEPENDENCIES.iter().enumerate() {
            assert_eq!(found[k], sorted(states, inputs), "indicator {}", k);
        }
    }

    /// An instance of `interface` after initialization at a moving plunger, with the step
    /// Jacobian on.
    fn running_instance(interface: Interface) -> Instance {
        let logger = Logger::new(
            None,
            std::ptr::null_mut(),
            std::ffi::CString::new("deps").unwrap(),
            false,
        );
        let mut c = Instance::with_interface(logger, interface);
        c.setup_experiment(None, 0.0, None).unwrap();
        c.enter_initialization_mode().unwrap();
        c.set_real(&[vr::PLUNGER_S, vr::PLUNGER_V], &[1e-4, 0.05])
            .unwrap();
        let enabled = variables::by_name("stepJacobian.enabled").unwrap().vr;
        c.set_boolean(&[enabled], &[fmi2True]).unwrap();
        c.exit_initialization_mode().unwrap();
        c
    }

    /// The states (Model Exchange only) and inputs whose perturbation changes each output's
    /// `fmi2GetReal`, in the order of [`variables::OUTPUTS`].
    fn instance_found(c: &mut Instance, states: bool) -> Vec<(Vec<usize>, Vec<u32>)> {
        let outputs: Vec<u32> = variables::OUTPUTS.iter().map(|v| v.vr).collect();
        let read = |c: &mut Instance| {
            let mut values = vec![0.0; outputs.len()];
            c.get_real(&outputs, &mut values).unwrap();
            values
        };
        let f0 = read(c);
        let mut found = vec![(Vec::new(), Vec::new()); outputs.len()];
        if states {
            let mut y = [0.0; N];
            c.get_continuous_states(&mut y).unwrap();
            for j in 0..N {
                let mut yp = y;
                yp[j] += 1e-6 * yp[j].abs().max(1e-6);
                c.set_continuous_states(&yp).unwrap();
                let f = read(c);
                c.set_continuous_states(&y).unwrap();
                for i in (0..outputs.len()).filter(|&i| f[i] != f0[i]) {
                    found[i].0.push(j);
                }
            }
        }
        for (r, dv) in INPUT_STEPS {
            let mut x = [0.0];
            c.get_real(&[r], &mut x).unwrap();
            c.set_real(&[r], &[x[0] + dv]).unwrap();
            let f = read(c);
            c.set_real(&[r], &x).unwrap();
            for i in (0..outputs.len()).filter(|&i| f[i] != f0[i]) {
                found[i].1.push(r);
            }
        }
        found
    }

    /// Through `fmi2GetReal` of a Model Exchange instance, which also reads the outputs of
    /// the last step ([`Reading::LastStep`]): at the start state (ball seated) every output
    /// changes with declared states and inputs only, and those of the last step with all
    /// theirs (they read `plunger.F` or parameters, whose dependencies are mode-independent).
    #[test]
    fn instance_outputs_change_with_declared_dependencies_only() {
        assert_eq!(
            OUTPUT_DEPENDENCIES.len(),
            variables::OUTPUTS.len(),
            "one row per output"
        );
        let mut c = running_instance(Interface::ModelExchange);
        c.enter_continuous_time_mode().unwrap();
        let found = instance_found(&mut c, true);
        for (v, (states, inputs)) in variables::OUTPUTS.iter().zip(&found) {
            let (s, i) = sorted(states, inputs);
            let (want_s, want_i) = output_dependencies(v.vr);
            let (want_s, want_i) = sorted(want_s, want_i);
            if v.reading == Some(Reading::LastStep) {
                assert_eq!((&s, &i), (&want_s, &want_i), "{}", v.name);
            } else {
                assert!(s.iter().all(|j| want_s.contains(j)), "{}: {:?}", v.name, s);
                assert!(i.iter().all(|r| want_i.contains(r)), "{}: {:?}", v.name, i);
            }
        }
    }

    /// In Co-Simulation the same lists mean direct feedthrough: after a step, an input set
    /// changes only outputs that declare it, and none of the outputs the step holds (the
    /// declaration of `plunger.FMean` and `plunger.FMax` is more than needed there:
    /// [`OUTPUT_DEPENDENCIES`]).
    #[test]
    fn co_simulation_feedthrough_is_declared_and_held_outputs_have_none() {
        let mut c = running_instance(Interface::CoSimulation);
        c.do_step(0.0, 1e-4).unwrap();
        let found = instance_found(&mut c, false);
        for (v, (_, inputs)) in variables::OUTPUTS.iter().zip(&found) {
            let (_, want) = output_dependencies(v.vr);
            if v.reading == Some(Reading::LastStep) {
                assert!(inputs.is_empty(), "{}: {:?}", v.name, inputs);
            } else {
                assert!(
                    inputs.iter().all(|r| want.contains(r)),
                    "{}: {:?}",
                    v.name,
                    inputs
                );
            }
        }
        // Feedthrough is there: the spring follows the stroke at once.
        assert_eq!(found[0].1, [vr::PLUNGER_S], "plunger.F");
    }

    #[test]
    fn every_state_and_derivative_has_one_row() {
        for i in 0..N {
            let rows = |r: Reading| {
                variables::LOCALS
                    .iter()
                    .filter(move |v| v.reading == Some(r))
            };
            assert_eq!(rows(Reading::State(i)).count(), 1, "state {}", i);
            let der = rows(Reading::Derivative(i)).next().unwrap();
            let state = rows(Reading::State(i)).next().unwrap();
            assert_eq!(der.name, format!("der({})", state.name));
        }
    }

    #[test]
    fn force_driven_is_refused_by_name() {
        let params = Params {
            plunger_force_driven: 1.0,
            ..Params::default()
        };
        let e = MeModel::new(&params, &Inputs::start()).unwrap_err();
        assert!(e.contains("plunger.forceDriven"), "{}", e);
    }

    /// A ball thrown at its seat: indicator 0 crosses zero, the event reverses the velocity
    /// with the restitution (the integrator's map), and a ball just lifted off its seat is
    /// no new event.
    #[test]
    fn seat_impact_rebounds_and_lift_off_is_not_an_impact() {
        let params = Params {
            cv_restitution: 0.5,
            ..Params::default()
        };
        let inputs = Inputs::start();
        let mut m = MeModel::new(&params, &inputs).unwrap();
        m.system.mode = BallMode::Free;
        let mut y = *m.states();
        y[1] = 1e-6;
        y[2] = -0.05;
        m.set_states(y.as_slice()).unwrap();
        m.accept(true);
        assert!(m.indicators(&params, &inputs).unwrap()[0] > 0.0);
        y[1] = -1e-9;
        m.set_states(y.as_slice()).unwrap();
        assert!(m.indicators(&params, &inputs).unwrap()[0] < 0.0);
        let info = m.new_discrete_states(&params, &inputs, 0.0).unwrap();
        assert!(info.values_of_continuous_states_changed);
        assert_eq!(m.states()[1], 0.0);
        assert_eq!(m.states()[2], 0.05 * params.cv_restitution);
        assert_eq!(m.ball_mode(), BallMode::Free);
        // Now at x = 0 moving up: indicator 0 is zero but not armed, nothing is due.
        let again = m.new_discrete_states(&params, &inputs, 0.0).unwrap();
        assert_eq!(again, EventInfo::default());
    }

    /// A lift-off moves no state but switches the right-hand side: it is reported as a
    /// change of the states, so that the host restarts its integrator.
    #[test]
    fn lift_off_is_reported_as_a_change_of_the_states() {
        let params = Params::default();
        let inputs = Inputs::start();
        let mut m = MeModel::new(&params, &inputs).unwrap();
        m.system.mode = BallMode::Seated;
        let mut y = *m.states();
        y[1] = 0.0;
        y[2] = 0.0;
        // The chamber at half the supply pressure (the state is its logarithm): the ball
        // is pushed open.
        y[0] += 0.5f64.ln();
        m.set_states(y.as_slice()).unwrap();
        assert!(m.indicators(&params, &inputs).unwrap()[0] < 0.0);
        let info = m.new_discrete_states(&params, &inputs, 0.0).unwrap();
        assert_eq!(m.ball_mode(), BallMode::Free);
        assert_eq!(m.states(), &y, "lift-off moves no state");
        assert!(info.values_of_continuous_states_changed);
    }

    #[test]
    fn wrong_lengths_and_non_finite_states_are_refused() {
        let params = Params::default();
        let mut m = MeModel::new(&params, &Inputs::start()).unwrap();
        let e = m.set_states(&[0.0; 3]).unwrap_err();
        assert!(e.contains("nx = 3") && e.contains("has 4"), "{}", e);
        let e = m.set_states(&[0.0, f64::NAN, 0.0, 0.0]).unwrap_err();
        assert!(e.contains("x[1]"), "{}", e);
    }
}
