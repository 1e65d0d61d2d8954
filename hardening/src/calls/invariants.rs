//! The invariants checked after every call (the list is in the module docs of [`super`]).

use super::runner::*;
use super::standard::*;
use super::*;
use crate::host::{boolean_vrs, instance_of, real_vrs, state_of, Fmu, Message, ERROR, OK, WARNING};
use hydraulic_tensioner::fmi2::exports::*;
use hydraulic_tensioner::fmi2::state::State;
use hydraulic_tensioner::fmi2::types::*;
use hydraulic_tensioner::variables::{self, vr};
use std::sync::OnceLock;

/// What a fresh instance reads and does: the reference of the reset checks.
pub(super) struct Fresh {
    pub(super) reals: Vec<u64>,
    pub(super) booleans: Vec<fmi2Boolean>,
    pub(super) probe: Vec<u64>,
}

/// Values of every Real and Boolean variable of `c` (panics on a non-OK status).
pub(super) unsafe fn read_everything(c: fmi2Component) -> (Vec<u64>, Vec<fmi2Boolean>) {
    let reals = real_vrs();
    let mut values = vec![0.0; reals.len()];
    let s = fmi2GetReal(c, reals.as_ptr(), reals.len(), values.as_mut_ptr());
    assert_eq!(s, OK, "fmi2GetReal of every Real variable");
    let booleans = boolean_vrs();
    let mut flags = vec![0; booleans.len()];
    let s = fmi2GetBoolean(c, booleans.as_ptr(), booleans.len(), flags.as_mut_ptr());
    assert_eq!(s, OK, "fmi2GetBoolean of every Boolean variable");
    (values.iter().map(|x| x.to_bits()).collect(), flags)
}

/// A fixed short run from a new (or reset) instance: outputs after every step, as bits.
pub(super) unsafe fn probe(c: fmi2Component) -> Vec<u64> {
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    assert_eq!(fmi2ExitInitializationMode(c), OK);
    let outs: Vec<u32> = variables::OUTPUTS.iter().map(|v| v.vr).collect();
    let mut values = vec![0.0; outs.len()];
    let mut result = Vec::new();
    let (a, w, h) = (0.3e-3, 2.0 * std::f64::consts::PI * 200.0, 1e-5);
    for k in 0..60 {
        let t = k as f64 * h;
        let sv = [a * (w * t).sin(), a * w * (w * t).cos()];
        let r = [vr::PLUNGER_S, vr::PLUNGER_V];
        assert_eq!(fmi2SetReal(c, r.as_ptr(), 2, sv.as_ptr()), OK);
        assert_eq!(fmi2DoStep(c, t, h, fmi2False), OK, "probe step {}", k);
        assert_eq!(
            fmi2GetReal(c, outs.as_ptr(), outs.len(), values.as_mut_ptr()),
            OK
        );
        result.extend(values.iter().map(|x| x.to_bits()));
    }
    result
}

pub(super) fn fresh() -> &'static Fresh {
    static FRESH: OnceLock<Fresh> = OnceLock::new();
    FRESH.get_or_init(|| {
        let fmu = Fmu::new("fresh", false);
        // SAFETY: a live instance (freed when `fmu` drops).
        let (reals, booleans) = unsafe { read_everything(fmu.c) };
        // SAFETY: as above.
        let probe = unsafe { probe(fmu.c) };
        Fresh {
            reals,
            booleans,
            probe,
        }
    })
}

pub(super) fn contains_any(text: &str, hints: &[String]) -> bool {
    hints.iter().any(|h| text.contains(h.as_str()))
}

impl Runner {
    /// Makes one checked call of `f` on instance slot `inst`.
    ///
    /// `hints`: strings of which the reason of an error must contain one (besides the
    /// universal ones), `success`: the state the standard prescribes after success (`None`:
    /// unchanged).
    pub(super) fn call<G>(
        &mut self,
        inst: u8,
        func: Call,
        hints: &[String],
        success: Option<State>,
        f: G,
    ) -> fmi2Status
    where
        G: FnOnce(fmi2Component) -> fmi2Status,
    {
        let idx = inst as usize % INSTANCES;
        let c = self.component(inst);
        self.tally.calls += 1;
        let name = func.name();
        if c.is_null() {
            let status = f(c);
            if status != ERROR {
                self.fail(format!(
                    "{} with a NULL component returned {:?}",
                    name, status
                ));
            }
            self.tally.errors += 1;
            return status;
        }
        let (before_len, flags) = {
            let slot = self.slots[idx].as_ref().expect("live slot");
            (slot.recorder.len(), slot.flags)
        };
        // SAFETY: live instance, no call in progress.
        let before = unsafe { state_of(c) };
        let status = f(c);
        // SAFETY: as above (the call has returned).
        let after = unsafe { state_of(c) };
        let slot = self.slots[idx].as_ref().expect("live slot");
        let new: Vec<Message> = slot.recorder.since(before_len);
        let has_logger = slot.has_logger;
        let inst_name = slot.name.clone();
        match status {
            fmi2Status::fmi2OK => self.tally.ok += 1,
            fmi2Status::fmi2Warning => self.tally.warnings += 1,
            fmi2Status::fmi2Error => self.tally.errors += 1,
            fmi2Status::fmi2Discard if func == Call::DoStep => {}
            other => self.fail(format!(
                "{} in state {} returned {:?}; messages {:?}",
                name,
                before.name(),
                other,
                new
            )),
        }
        let allowed = before.is_in(func.standard_mask());
        let extended = before.is_in(func.extension_mask());
        // Every message: "%s", the instance's name, the category of its status, enabled.
        for m in &new {
            let category = match m.status {
                fmi2Status::fmi2OK => ("logEvents", EVENTS),
                fmi2Status::fmi2Warning => ("logStatusWarning", LOG_WARNING),
                fmi2Status::fmi2Error => ("logStatusError", LOG_ERROR),
                _ => ("logStatusFatal", LOG_FATAL),
            };
            if m.format != "%s" || m.instance != inst_name || m.category != category.0 {
                self.fail(format!("{}: malformed message {:?}", name, m));
            }
            if flags & category.1 == 0 {
                self.fail(format!(
                    "{}: message in a category switched off ({:#x}): {:?}",
                    name, flags, m
                ));
            }
            if m.status != fmi2Status::fmi2OK && !m.text.starts_with(&format!("{}: ", name)) {
                self.fail(format!(
                    "{}: message does not name the function: {:?}",
                    name, m
                ));
            }
        }
        let wants = |flag: u32| has_logger && flags & flag != 0;
        match status {
            fmi2Status::fmi2OK | fmi2Status::fmi2Warning => {
                if !allowed && !extended {
                    self.fail(format!(
                        "{} returned {:?} in state {}, where the standard forbids it",
                        name,
                        status,
                        before.name()
                    ));
                }
                if let Some(m) = new.iter().find(|m| m.status >= ERROR) {
                    self.fail(format!("{} returned {:?} but logged {:?}", name, status, m));
                }
                if status == WARNING
                    && wants(LOG_WARNING)
                    && !new.iter().any(|m| m.status == WARNING)
                {
                    self.fail(format!("{} returned fmi2Warning without a message", name));
                }
                let expected = success.unwrap_or(before);
                if func != Call::SetFMUstate && after != expected {
                    self.fail(format!(
                        "{} succeeded in state {} and left {}, not {}",
                        name,
                        before.name(),
                        after.name(),
                        expected.name()
                    ));
                }
            }
            _ => {
                // fmi2Error: state unchanged, except a failed integration.
                let failed_step = func == Call::DoStep
                    && before == State::StepComplete
                    && after == State::StepFailed;
                if after != before && !failed_step {
                    self.fail(format!(
                        "{} returned fmi2Error and moved the instance from {} to {}",
                        name,
                        before.name(),
                        after.name()
                    ));
                }
                if failed_step {
                    self.tally.failed_steps += 1;
                    if trace() || std::env::var_os("HARDENING_FAILED_STEPS").is_some() {
                        // SAFETY: live instance.
                        let core = unsafe { &instance_of(c).core };
                        eprintln!(
                            "failed step: {:?} inputs {:?} acceleration {:?}",
                            new.last().map(|m| m.text.as_str()),
                            core.inputs,
                            core.acceleration
                        );
                    }
                }
                if wants(LOG_ERROR) {
                    let m = match new.iter().find(|m| m.status == ERROR) {
                        Some(m) => m.clone(),
                        None => self.fail(format!(
                            "{} returned fmi2Error in state {} without logging why",
                            name,
                            before.name()
                        )),
                    };
                    let reason = &m.text[name.len() + 2..];
                    if reason.len() < 8 {
                        self.fail(format!("{}: reason too short: {:?}", name, m.text));
                    }
                    if !allowed && !extended {
                        if !reason.contains("Illegal call sequence")
                            && !reason.contains("not provided")
                        {
                            self.fail(format!(
                                "{} refused in state {} without saying so: {:?}",
                                name,
                                before.name(),
                                m.text
                            ));
                        }
                    } else if failed_step {
                        if !reason.contains("integration from t = ") {
                            self.fail(format!("failed step without its reason: {:?}", m.text));
                        }
                    } else {
                        let mut all = hints.to_vec();
                        all.extend(
                            ["Illegal call sequence", "NULL", "not provided", "internal"]
                                .iter()
                                .map(|s| s.to_string()),
                        );
                        if !contains_any(reason, &all) {
                            self.fail(format!(
                                "{}: the reason names none of {:?}: {:?}",
                                name, all, m.text
                            ));
                        }
                    }
                }
            }
        }
        status
    }

    /// Checks values read by an OK `fmi2GetReal`.
    pub(super) fn check_values(&self, vrs: &[u32], values: &[f64]) {
        for (&r, &x) in vrs.iter().zip(values) {
            if !x.is_finite() {
                self.fail(format!("fmi2GetReal OK but value reference {} = {}", r, x));
            }
            let positive = [
                vr::CHAMBER_P,
                vr::CHAMBER_V,
                vr::OIL_MU,
                vr::OIL_RHO,
                vr::OIL_BULK_MODULUS,
            ];
            if positive.contains(&r) && x <= 0.0 {
                self.fail(format!("unphysical output: value reference {} = {}", r, x));
            }
            if r == vr::CHECK_VALVE_X && x < 0.0 {
                self.fail(format!("negative ball lift {}", x));
            }
        }
    }

    /// After a successful reset: every variable as in a new instance.
    pub(super) fn check_as_new(&self, inst: u8) {
        let c = self.component(inst);
        // SAFETY: live instance.
        let (reals, booleans) = unsafe { read_everything(c) };
        let f = fresh();
        if reals != f.reals || booleans != f.booleans {
            self.fail("after fmi2Reset the variables differ from a new instance's".into());
        }
        // SAFETY: live instance.
        if unsafe { state_of(c) } != State::Instantiated {
            self.fail("after fmi2Reset the instance is not instantiated".into());
        }
    }

    /// Reset, probe run compared with a fresh instance's, reset again.
    pub(super) fn check_reset_probe(&mut self, inst: u8) {
        let c = self.component(inst);
        if c.is_null() {
            return;
        }
        let status = self.call(inst, Call::Reset, &[], Some(State::Instantiated), |c| {
            // SAFETY: live instance.
            unsafe { fmi2Reset(c) }
        });
        if status != OK {
            // Only in `fatal`, which `call` already refused.
            self.fail(format!("fmi2Reset returned {:?}", status));
        }
        self.check_as_new(inst);
        // SAFETY: live instance.
        let run = unsafe { probe(c) };
        if run != fresh().probe {
            self.fail("after fmi2Reset a run differs from a new instance's".into());
        }
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi2Reset(c) }, OK);
    }
}
