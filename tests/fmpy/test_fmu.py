"""The packed FMU in FMPy, the reference Python importer: the model description validates,
and fmpy.simulate_fmu with a sampled input table reproduces the CLI rig's peak force.

Tolerances:
- vs the rig, 0.5 % (the product requirement): the rig samples its periodic cycle at 400
  points plus every integrator step, fmpy at every communication point, and the FMU sees the
  stroke as s0 + v0 (t - t0) within a step instead of the exact sine.
- between communication steps of 1e-6, 1e-5 and 1e-4 s: see PEAK_STEP_TOLERANCE and
  SHIFTED_TRAJECTORY_TOLERANCE below, with the measurements they are based on.
"""

import numpy as np
import pytest

from conftest import PERIOD, last_period

# Cases of the comparison with the rig: the baseline, one leakage gap, one oil temperature.
CASES = {
    "baseline": {},
    "gap 25 um": {"leakage.h": 2.5e-5},
    "oil 80 degC": {"oil.T": 353.15},
}

RIG_TOLERANCE = 5e-3

# Communication steps compared; the finest is the reference.
STEPS = (1e-6, 1e-5, 1e-4)
# Cycles of the step comparison: the rig's baseline reaches its periodic cycle in 4; the
# comparison needs the same cycles at every step, not periodicity.
STEP_CYCLES = 4

# Peak force over the last period, relative to the 1e-6 s result. Measured (fmpy 0.3.32,
# this FMU, its default tolerance 1e-4): 1.5e-5 at 1e-5 s, 1.1e-5 at 1e-4 s (the same with
# tolerance 1e-6), the level of sampling the peak at 100 points per cycle. 2e-4 leaves
# a factor > 10 for model changes and stays 25 times below the 0.5 % asked of the FMU
# against the rig.
PEAK_STEP_TOLERANCE = 2e-4

# The force trajectory over the last period on the 1e-4 s grid, relative to the peak force,
# after removing the lag of half a step (see test_force_trajectory_lags_half_a_step).
# Measured residual: 2.7e-5 at 1e-5 s, 7.4e-4 at 1e-4 s. What is left is the stroke's
# extrapolation error within a step, a w^2 h^2 / 2 = 2e-3 of the amplitude at 1e-4 s, so
# 2e-3 is the bound that error allows.
SHIFTED_TRAJECTORY_TOLERANCE = 2e-3


def test_validate_fmu(fmu):
    from fmpy.validation import validate_fmu

    problems = validate_fmu(fmu)
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("case", CASES)
def test_peak_force_matches_the_rig(case, rig, simulate):
    start_values = CASES[case]
    reference = rig(start_values)
    assert reference.get("periodic", True), f"the rig did not reach a periodic cycle: {reference}"
    cycles = int(reference["cycles"])
    result = simulate(cycles, 1e-5, start_values)
    peak = float(np.max(last_period(result)))
    expected = float(reference["peak_force"])
    rel = abs(peak - expected) / abs(expected)
    print(f"{case}: fmpy {peak:.6f} N, rig {expected:.6f} N over cycle {cycles}, "
          f"relative difference {rel:.2e}")
    assert rel < RIG_TOLERANCE, f"{case}: fmpy {peak} N vs rig {expected} N ({rel:.2e})"


def test_peak_force_is_independent_of_the_step(simulate):
    peaks = {h: float(np.max(last_period(simulate(STEP_CYCLES, h)))) for h in STEPS}
    reference = peaks[STEPS[0]]
    for h, peak in peaks.items():
        rel = abs(peak - reference) / abs(reference)
        print(f"step {h:g} s: peak {peak:.6f} N, relative to {STEPS[0]:g} s: {rel:.2e}")
        assert rel < PEAK_STEP_TOLERANCE, f"step {h}: {peak} N vs {reference} N"


def _last_period_on_grid(result, grid):
    """plunger.F of `result` interpolated onto `grid` (times inside the last period)."""
    return np.interp(grid, result["time"], result["plunger.F"])


def test_force_trajectory_lags_half_a_step(simulate):
    """Between communication points the FMU moves the plunger as s0 + v0 (t - t0): the
    velocity is held over the step (fmpy sets no input derivatives), so the displaced
    volume, a left Riemann sum of v, lags the true one by h/2, and so does the force.
    Shifted by h/2 the coarse results match the fine one; unshifted they differ by up to
    3 % of the peak force at 1e-4 s (measured), which an importer sees as a phase lag of
    h/2 (1.8 degrees at 1e-4 s and 100 Hz). Peaks are not affected (previous test)."""
    fine = simulate(STEP_CYCLES, STEPS[0])
    stop = fine["time"][-1]
    grid = np.linspace(stop - PERIOD + STEPS[-1], stop, int(round(PERIOD / STEPS[-1])))
    scale = float(np.max(np.abs(_last_period_on_grid(fine, grid))))
    for h in STEPS[1:]:
        coarse = _last_period_on_grid(simulate(STEP_CYCLES, h), grid)
        unshifted = float(np.max(np.abs(coarse - _last_period_on_grid(fine, grid)))) / scale
        # The reference lags by STEPS[0] / 2 itself.
        lag = (h - STEPS[0]) / 2
        shifted = float(np.max(np.abs(coarse - _last_period_on_grid(fine, grid - lag)))) / scale
        print(f"step {h:g} s: force vs {STEPS[0]:g} s, max difference / peak: "
              f"{unshifted:.2e} as is, {shifted:.2e} shifted by the lag")
        assert shifted < SHIFTED_TRAJECTORY_TOLERANCE, f"step {h}: {shifted:.2e}"
        # The lag is what makes the difference: shifting must help (by 10x at 1e-4 s).
        assert shifted < unshifted
