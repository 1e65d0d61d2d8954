"""The FMI 2.0 and FMI 3.0 FMUs run by fmusim, the Reference FMUs' importer (v0.0.39, built
from third_party/reference-fmus-fmusim/), in Co-Simulation and in Model Exchange with its
CVODE and its explicit Euler, on the rig's baseline excitation (0.2 mm at 100 Hz, from an
input CSV). Each run covers the cycles the rig needs for periodicity (`tensioner rig --json`).

What is asserted, and the tolerances (measured with this FMU, fmusim v0.0.39, SUNDIALS 6.4.1):
- FMI 3.0 against FMI 2.0, same interface, same solver: the plunger.F trajectories over the
  whole run. Both archives hold one library with one implementation behind both APIs, and
  fmusim's FMI 2 and FMI 3 loops make the same calls at the same times, so any difference is
  the API layer's. Measured: FMI3_VS_FMI2 below.
- the peak force of the last period against the rig's, which the same library computes with
  its own RODAS5 and located events, without FMI. Measured: RIG_TOLERANCE below.
"""

import subprocess

import numpy as np
import pytest

from fmpy_harness import PERIOD, input_table

# The runs: fmusim options and the output interval (fmusim's communication step in CS and
# the Euler step in ME; CVODE steps as it likes between output points).
RUNS = {
    "cs": (["--interface-type", "cs"], 1e-5),
    "me-cvode": (["--interface-type", "me", "--solver", "cvode", "--tolerance", "1e-7"], 1e-5),
    "me-euler": (["--interface-type", "me", "--solver", "euler"], 2e-6),
}

# Largest |F3 - F2| over the run, relative to the peak force: measured 0 (bit for bit) in all
# three; the bound admits rounding only.
FMI3_VS_FMI2 = 1e-12
# |peak - rig peak| / rig peak, measured for both FMUs (the same numbers, FMI 2.0 and 3.0):
# - cs +3.4e-5 (the FMU's own integrator at its default tolerance, the peak sampled at 1e-5 s
#   points: (w dt)^2 / 8 = 5e-5 of the swing at most; FMPy and fmi-sim give the same
#   1633.511 N): 3e-4 leaves a factor 9;
# - me-cvode +3.8e-4 at relative tolerance 1e-7 (FMPy's CVODE: +5.7e-4 at 1e-7, its global
#   error through the ball's impacts, tests/fmpy/test_model_exchange.py): 2e-3, a factor 5;
# - me-euler +3.1e-4 at 2e-6 s, first order, FMPy's Euler to the digit: 2e-3, a factor 6.
RIG_TOLERANCE = {"cs": 3e-4, "me-cvode": 2e-3, "me-euler": 2e-3}


@pytest.fixture(scope="module")
def input_csv(baseline_cycles, tmp_path_factory) -> str:
    """The baseline stroke and velocity every 1e-5 s as fmusim's input CSV (the other
    inputs keep their start values, which are the baseline's)."""
    table = input_table(baseline_cycles * PERIOD, {})
    path = tmp_path_factory.mktemp("fmusim") / "input.csv"
    np.savetxt(path, np.column_stack([table[n] for n in table.dtype.names]), delimiter=",",
               header=",".join(table.dtype.names), comments="", fmt="%.17g")
    return str(path)


@pytest.fixture(scope="module")
def simulate(fmusim, fmu, fmu3, baseline_cycles, input_csv, tmp_path_factory):
    """simulate(version, run) -> (time, plunger.F) of fmusim's run of the FMI `version` FMU."""
    cycles = baseline_cycles
    cache = {}

    def run(version: int, name: str):
        if (version, name) not in cache:
            options, interval = RUNS[name]
            out = tmp_path_factory.mktemp("fmusim") / f"fmi{version}-{name}.csv"
            done = subprocess.run(
                [fmusim, *options, "--stop-time", repr(cycles * PERIOD),
                 "--output-interval", repr(interval), "--input-file", input_csv,
                 "--output-variable", "plunger.F", "--output-file", str(out),
                 {2: fmu, 3: fmu3}[version]],
                capture_output=True, text=True, timeout=120)
            assert done.returncode == 0, f"fmusim FMI {version} {name}:\n{done.stdout}{done.stderr}"
            data = np.genfromtxt(out, delimiter=",", names=True)
            assert data.size > cycles * PERIOD / interval / 2, f"fmusim wrote {data.size} rows"
            cache[version, name] = data["time"], data["plungerF"]
        return cache[version, name]

    return run


def last_period_peak(t: np.ndarray, f: np.ndarray) -> float:
    return float(f[t >= t[-1] - PERIOD - 1e-12].max())


@pytest.mark.parametrize("name", RUNS)
def test_fmi3_agrees_with_fmi2(name, simulate):
    t2, f2 = simulate(2, name)
    t3, f3 = simulate(3, name)
    assert np.array_equal(t2, t3), f"{name}: fmusim sampled the two FMUs at different times"
    worst = float(np.max(np.abs(f3 - f2)) / np.max(np.abs(f2)))
    print(f"{name}: max |F(FMI 3) - F(FMI 2)| / peak = {worst:.2e} over {t2.size} points")
    assert worst <= FMI3_VS_FMI2, f"{name}: FMI 3.0 and 2.0 differ by {worst:.2e} of the peak"


@pytest.mark.parametrize("name", RUNS)
@pytest.mark.parametrize("version", [2, 3])
def test_peak_force_matches_the_rig(version, name, simulate, rig):
    expected = float(rig({})["peak_force"])
    peak = last_period_peak(*simulate(version, name))
    rel = abs(peak - expected) / expected
    print(f"FMI {version} {name}: fmusim {peak:.6f} N, rig {expected:.6f} N, "
          f"relative difference {rel:+.2e}")
    assert rel < RIG_TOLERANCE[name], f"FMI {version} {name}: {peak} N vs rig {expected} N"
