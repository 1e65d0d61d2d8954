//! Heap use of an FMU instance, counted by a global allocator that wraps the system's: what
//! `fmi2Instantiate` and initialization keep (the budget: under 64 KiB), and that a
//! communication step (`fmi2SetReal` of the inputs, `fmi2DoStep`, `fmi2GetReal` of the
//! outputs) allocates nothing, ball events included.
//!
//! Counting is per thread (a thread-local switch), so the test harness's own threads do not
//! disturb it; this file holds one test so nothing else runs on its thread meanwhile.

use hydraulic_tensioner::fmi2::exports::*;
use hydraulic_tensioner::fmi2::types::*;
use hydraulic_tensioner::variables::{vr, OUTPUTS};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::f64::consts::PI;
use tensioner_hardening::host::{Fmu, OK};

/// The budget for one instance.
const INSTANCE_BUDGET: usize = 64 * 1024;

thread_local! {
    /// Counting on for this thread.
    static ARMED: Cell<bool> = const { Cell::new(false) };
    /// Allocations (including reallocations) while armed.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    /// Bytes allocated minus bytes freed while armed.
    static LIVE: Cell<isize> = const { Cell::new(0) };
}

struct Counting;

// SAFETY: every call is forwarded to `System` unchanged; the bookkeeping touches only
// thread-locals with const initializers (no allocation, no re-entry).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size() as isize, true);
        System.alloc(layout)
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        note(-(layout.size() as isize), false);
        System.dealloc(ptr, layout)
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(layout.size() as isize, true);
        System.alloc_zeroed(layout)
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size as isize - layout.size() as isize, true);
        System.realloc(ptr, layout, new_size)
    }
}

fn note(bytes: isize, counts: bool) {
    // `try_with`: the thread-locals may be gone while a thread shuts down.
    let armed = ARMED.try_with(Cell::get).unwrap_or(false);
    if armed {
        let _ = LIVE.try_with(|l| l.set(l.get() + bytes));
        if counts {
            let _ = ALLOCATIONS.try_with(|a| a.set(a.get() + 1));
        }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Runs `f` with counting on; returns its result, the allocations and the net bytes.
fn counted<T>(f: impl FnOnce() -> T) -> (T, usize, isize) {
    ALLOCATIONS.with(|a| a.set(0));
    LIVE.with(|l| l.set(0));
    ARMED.with(|a| a.set(true));
    let out = f();
    ARMED.with(|a| a.set(false));
    (out, ALLOCATIONS.with(Cell::get), LIVE.with(Cell::get))
}

/// One communication step as a host makes it, with stack arrays only.
fn host_step(fmu: &Fmu, k: usize, h: f64, outputs: &[u32], values: &mut [f64]) {
    let t = k as f64 * h;
    let w = 2.0 * PI * 100.0;
    let motion = [0.2e-3 * (w * t).sin(), 0.2e-3 * w * (w * t).cos()];
    let inputs = [vr::PLUNGER_S, vr::PLUNGER_V];
    // SAFETY: live instance; arrays of the lengths given.
    unsafe {
        assert_eq!(fmi2SetReal(fmu.c, inputs.as_ptr(), 2, motion.as_ptr()), OK);
        assert_eq!(fmi2DoStep(fmu.c, t, h, fmi2False), OK);
        assert_eq!(
            fmi2GetReal(fmu.c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()),
            OK
        );
    }
}

#[test]
fn instance_fits_its_budget_and_steps_do_not_allocate() {
    // What instantiation and initialization keep, the host's name string and logger box
    // included (a few hundred bytes: the bound is conservative for the FMU alone).
    let (fmu, allocations, live) = counted(|| {
        let fmu = Fmu::new("memory", false);
        fmu.init();
        fmu
    });
    eprintln!(
        "instance: {} bytes kept after instantiate + initialization ({} allocations); size_of Instance {} bytes",
        live,
        allocations,
        std::mem::size_of::<hydraulic_tensioner::fmi2::instance::Instance>()
    );
    assert!(live > 0, "the instance lives on the heap");
    assert!(
        (live as usize) < INSTANCE_BUDGET,
        "an instance keeps {} bytes, over the {} of the budget",
        live,
        INSTANCE_BUDGET
    );

    let outputs: Vec<u32> = OUTPUTS.iter().map(|v| v.vr).collect();
    let mut values = vec![0.0; outputs.len()];
    let events = |fmu: &Fmu| fmu.instance().integrator_stats().unwrap().events;
    let mut steps = |ks: std::ops::Range<usize>, h: f64| {
        counted(|| {
            for k in ks {
                host_step(&fmu, k, h, &outputs, &mut values);
            }
        })
    };
    // Warm-up: the first cycle at 1e-5 s, where the ball first lifts.
    steps(0..1000, 1e-5);
    let events_before = events(&fmu);
    // Three cycles of the baseline sine at 1e-5 s, ball opening and closing in each.
    let ((), allocations, live) = steps(1000..4000, 1e-5);
    let events = events(&fmu) - events_before;
    eprintln!(
        "3000 steps of 1e-5 s with {} ball events: {} allocations, {} bytes",
        events, allocations, live
    );
    assert!(events >= 6, "the ball opened and closed: {} events", events);
    assert_eq!(allocations, 0, "a communication step allocated");
    assert_eq!(live, 0);

    // A 1e-4 s step (several integrator steps and events inside one doStep) neither.
    let ((), allocations, _) = steps(400..600, 1e-4);
    assert_eq!(allocations, 0, "a 1e-4 s communication step allocated");

    // With the step Jacobian (sensitivities and the mean force's derivatives) neither.
    let with_jacobian = Fmu::new("memory-jacobian", false);
    let enabled = hydraulic_tensioner::variables::by_name("stepJacobian.enabled")
        .unwrap()
        .vr;
    // SAFETY: live instance; arrays of length 1.
    assert_eq!(
        unsafe { fmi2SetBoolean(with_jacobian.c, &enabled, 1, &fmi2True) },
        OK
    );
    with_jacobian.init();
    for k in 0..1000 {
        host_step(&with_jacobian, k, 1e-5, &outputs, &mut values);
    }
    let ((), allocations, _) = counted(|| {
        for k in 1000..2000 {
            host_step(&with_jacobian, k, 1e-5, &outputs, &mut values);
        }
        for k in 200..300 {
            host_step(&with_jacobian, k, 1e-4, &outputs, &mut values);
        }
    });
    assert_eq!(
        allocations, 0,
        "a communication step with stepJacobian.enabled allocated"
    );
    drop(with_jacobian);

    let ((), _, live) = counted(move || drop(fmu));
    assert!(
        live <= -(INSTANCE_BUDGET as isize / 64),
        "fmi2FreeInstance returned the instance's memory: {} bytes",
        live
    );
}
