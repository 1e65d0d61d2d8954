//! Stepping as an FMU does it: the plunger's motion handed over at each communication point as
//! a straight line `s0 + v0 tau`, so the velocity jumps at every point. The integrator must not
//! pay for each jump with rejected steps (docs/solver.md, "Communication points").

use hydraulic_tensioner::model::{Excitation, Operating};
use hydraulic_tensioner::{Params, Simulation};
use std::f64::consts::PI;

/// Peak force over the last 100 Hz cycle and rejected steps per communication step, for
/// `cycles` cycles of the baseline sine held linear over steps of `h`, at tolerance `rtol`.
fn held_sine(h: f64, rtol: f64, cycles: usize) -> (f64, f64) {
    let omega = 2.0 * PI * 100.0;
    let line = |t: f64| Excitation::Polynomial {
        t0: t,
        s0: 0.2e-3 * (omega * t).sin(),
        v0: 0.2e-3 * omega * (omega * t).cos(),
        a0: 0.0,
    };
    let op = Operating {
        supply_p: 501_325.0,
        temperature: 373.15,
    };
    let mut sim = Simulation::new(&Params::default(), op, line(0.0), 0.0, rtol).unwrap();
    let per_cycle = (0.01 / h).round() as usize;
    let n = per_cycle * cycles;
    let mut peak = f64::NEG_INFINITY;
    for k in 0..n {
        let t = k as f64 * h;
        sim.set_excitation(line(t));
        sim.advance_to((k + 1) as f64 * h).unwrap();
        if k >= n - per_cycle {
            peak = peak.max(sim.outputs().force);
        }
    }
    (peak, sim.stats().rejected as f64 / n as f64)
}

#[test]
fn input_jumps_cost_no_rejected_steps() {
    // The ball opens and closes in every cycle. Measured: 0.01 rejections per communication
    // step; 0.75 when the first step after a jump does not start from the size the last one
    // needed (1.19 without the even split to the stop as well).
    let (peak, rejected) = held_sine(1e-5, 1e-6, 5);
    assert!(
        rejected < 0.1,
        "{} rejected steps per communication step",
        rejected
    );
    // And the answer is that of a tight tolerance (measured 1e-9 apart).
    let (reference, _) = held_sine(1e-5, 1e-10, 5);
    assert!(
        (peak - reference).abs() < 1e-6 * reference,
        "peak {} N against {} N at rtol 1e-10",
        peak,
        reference
    );
}
