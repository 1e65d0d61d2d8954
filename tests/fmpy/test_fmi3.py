"""The FMI 3.0 FMU (HydraulicTensioner-fmi3.fmu) in FMPy's FMI 3 importer, against the FMI 2.0
FMU under the same settings and against the `tensioner` rig.

Both archives hold the same library (one implementation behind the fmi2* and fmi3* APIs), so
with the same importer settings the runs may differ only where FMPy's FMI 2 and FMI 3 loops
call the FMU differently. Tolerances (fmpy 0.3.32, baseline, measured):
- FMI 3.0 vs FMI 2.0, plunger.F over the whole run relative to the peak: FMI3_VS_FMI2 below;
- peak force of the last period vs the rig: the FMPy harness' own tolerances for the same
  runs of the FMI 2.0 FMU (test_fmu.py's RIG_TOLERANCE for Co-Simulation,
  test_model_exchange.py's for CVODE at 1e-7 and Euler at 2e-6 s), which their measurements
  argue.
"""

import ctypes

import numpy as np
import pytest

from conftest import PERIOD, input_table, last_period
from test_fmu import RIG_TOLERANCE as CS_RIG_TOLERANCE
from test_model_exchange import (CVODE_OUTPUT_INTERVAL, CVODE_RIG_TOLERANCE, CVODE_TOLERANCE,
                                 EULER_RIG_TOLERANCE, EULER_STEP)

# Largest |F(FMI 3) - F(FMI 2)| over the run, relative to the peak force: measured 0 (bit for
# bit) in all three; the bound admits rounding only.
FMI3_VS_FMI2 = 1e-12

# Root-mean-square error of the next step's force predicted by holding it, over that of
# extrapolating it with fmi3GetOutputDerivatives (test_co_simulation_instance_api): measured
# 51 over the third cycle of the baseline at 1e-5 s steps; 25 leaves a factor 2.
EXTRAPOLATION_GAIN = 25.0

# name: (simulate_fmu settings, tolerance of the peak against the rig)
RUNS = {
    "CS": (dict(fmi_type="CoSimulation", output_interval=1e-5), CS_RIG_TOLERANCE),
    "ME CVode": (dict(fmi_type="ModelExchange", solver="CVode",
                      relative_tolerance=CVODE_TOLERANCE,
                      output_interval=CVODE_OUTPUT_INTERVAL), CVODE_RIG_TOLERANCE),
    "ME Euler": (dict(fmi_type="ModelExchange", solver="Euler", step_size=EULER_STEP,
                      output_interval=EULER_STEP), EULER_RIG_TOLERANCE),
}


@pytest.fixture(scope="module")
def run(fmu, fmu3, baseline_cycles):
    """run(version, name) -> fmpy's result for the FMI `version` FMU over the baseline's
    cycles with the settings RUNS[name]."""
    import fmpy

    descriptions = {2: (fmu, fmpy.read_model_description(fmu)),
                    3: (fmu3, fmpy.read_model_description(fmu3))}
    cache = {}

    def simulate(version: int, name: str):
        if (version, name) not in cache:
            path, md = descriptions[version]
            held = {v.name: float(v.start) for v in md.modelVariables
                    if v.causality == "input" and v.name not in ("plunger.s", "plunger.v")}
            stop = baseline_cycles * PERIOD
            cache[version, name] = fmpy.simulate_fmu(
                path, validate=False, model_description=md, start_time=0.0, stop_time=stop,
                input=input_table(stop, held), output=["plunger.F", "chamber.p"],
                **RUNS[name][0])
        return cache[version, name]

    return simulate


def test_the_fmi3_model_description_matches_the_fmi2_one(fmu, fmu3):
    import fmpy

    md2 = fmpy.read_model_description(fmu)
    md3 = fmpy.read_model_description(fmu3)
    assert md3.fmiVersion == "3.0"
    assert md3.coSimulation is not None and md3.modelExchange is not None
    assert md3.coSimulation.modelIdentifier == md2.coSimulation.modelIdentifier
    assert md3.coSimulation.maxOutputDerivativeOrder == 1
    # Every FMI 2.0 variable is there under its name, value reference and causality (FMI 3.0
    # adds the independent variable `time`).
    v3 = {v.name: v for v in md3.modelVariables}
    for v in md2.modelVariables:
        assert v.name in v3, f"{v.name} missing from the FMI 3.0 model description"
        assert (v3[v.name].valueReference, v3[v.name].causality) == \
            (v.valueReference, v.causality), v.name
    assert [d.variable.name for d in md3.derivatives] == \
        [d.variable.name for d in md2.derivatives]
    assert len(md3.eventIndicators) == md2.numberOfEventIndicators == 2


def test_validate_fmu_finds_no_problems(fmu3):
    from fmpy.validation import validate_fmu

    assert validate_fmu(fmu3) == []


@pytest.mark.parametrize("name", RUNS)
def test_fmi3_agrees_with_fmi2(name, run):
    r2, r3 = run(2, name), run(3, name)
    assert np.array_equal(r2["time"], r3["time"]), f"{name}: different output times"
    worst = float(np.max(np.abs(r3["plunger.F"] - r2["plunger.F"]))
                  / np.max(np.abs(r2["plunger.F"])))
    print(f"{name}: max |F(FMI 3) - F(FMI 2)| / peak = {worst:.2e} over {r2.size} points")
    assert worst <= FMI3_VS_FMI2, f"{name}: FMI 3.0 and 2.0 differ by {worst:.2e} of the peak"


@pytest.mark.parametrize("name", RUNS)
def test_fmi3_peak_force_matches_the_rig(name, run, rig):
    expected = float(rig({})["peak_force"])
    peak = float(np.max(last_period(run(3, name))))
    rel = abs(peak - expected) / expected
    print(f"FMI 3 {name}: fmpy {peak:.6f} N, rig {expected:.6f} N, relative {rel:+.2e}")
    assert rel < RUNS[name][1], f"{name}: {peak} N vs rig {expected} N ({rel:.2e})"


def _unzipped(path: str, tmp_path_factory):
    import fmpy

    md = fmpy.read_model_description(path)
    directory = fmpy.extract(path, str(tmp_path_factory.mktemp("unzipped")))
    return md, directory, {v.name: v.valueReference for v in md.modelVariables}


def test_co_simulation_instance_api(fmu3, tmp_path_factory):
    """FMU3Slave by hand: instantiate, set parameters and inputs, step three cycles of the
    baseline, read the force and its time derivative (fmi3GetOutputDerivatives), terminate.
    The derivative must be what a host extrapolating the force over the next step wants: the
    step's end value plus h times it predicts the next step's force better than holding it,
    by a factor EXTRAPOLATION_GAIN in the root mean square over the last cycle."""
    from fmpy.fmi3 import FMU3Slave

    md, directory, vr = _unzipped(fmu3, tmp_path_factory)
    slave = FMU3Slave(guid=md.guid, unzipDirectory=directory,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="cs")
    slave.instantiate()
    slave.setFloat64([vr["leakage.h"]], [35e-6])
    slave.enterInitializationMode(startTime=0.0)
    slave.exitInitializationMode()
    h, n = PERIOD / 1000, 3000
    w = 2 * np.pi / PERIOD
    amplitude = 0.2e-3
    force, rate = np.empty(n), np.empty(n)
    for k in range(n):
        t = k * h
        slave.setFloat64([vr["plunger.s"], vr["plunger.v"]],
                         [amplitude * np.sin(w * t), amplitude * w * np.cos(w * t)])
        event, terminate, early, last = slave.doStep(t, h)
        assert (event, terminate, early) == (False, False, False)
        assert last == pytest.approx(t + h, abs=1e-15)
        force[k] = slave.getFloat64([vr["plunger.F"]])[0]
        rate[k] = slave.getOutputDerivatives([vr["plunger.F"]], [1])[0]
    assert slave.getFloat64([vr["leakage.h"]]) == [35e-6]
    slave.terminate()
    slave.freeInstance()
    last_cycle = slice(n - 1000, n - 1)
    hold = force[1:] - force[:-1]
    extrapolated = force[1:] - (force[:-1] + h * rate[:-1])
    gain = np.sqrt(np.mean(hold[last_cycle] ** 2) / np.mean(extrapolated[last_cycle] ** 2))
    print(f"extrapolating with dF/dt: rms error {gain:.1f} times smaller than holding F")
    assert gain > EXTRAPOLATION_GAIN
    assert 1000 < force[-1000:].max() < 2500, force[-1000:].max()


def test_model_exchange_instance_api(fmu, fmu3, tmp_path_factory):
    """FMU3Model by hand at the start values, against FMU2Model of the FMI 2.0 FMU: the same
    states, derivatives and event indicators, bit for bit, after the same calls."""
    from fmpy.fmi2 import FMU2Model
    from fmpy.fmi3 import FMU3Model

    md3, dir3, vr3 = _unzipped(fmu3, tmp_path_factory)
    md2, dir2, vr2 = _unzipped(fmu, tmp_path_factory)
    m3 = FMU3Model(guid=md3.guid, unzipDirectory=dir3,
                   modelIdentifier=md3.modelExchange.modelIdentifier, instanceName="me3")
    m2 = FMU2Model(guid=md2.guid, unzipDirectory=dir2,
                   modelIdentifier=md2.modelExchange.modelIdentifier, instanceName="me2")
    m3.instantiate()
    m2.instantiate()
    m3.enterInitializationMode(startTime=0.0)
    m2.setupExperiment(startTime=0.0)
    m2.enterInitializationMode()
    m3.exitInitializationMode()
    m2.exitInitializationMode()
    assert m3.updateDiscreteStates()[0] is False  # no discrete state update needed
    m2.newDiscreteStates()
    m3.enterContinuousTimeMode()
    m2.enterContinuousTimeMode()
    nx, nz = 4, 2
    DOUBLE_P = ctypes.POINTER(ctypes.c_double)
    assert (m3.getNumberOfContinuousStates(), m3.getNumberOfEventIndicators()) == (nx, nz)

    def snapshot(model, getter_names):
        x, dx, z = (np.zeros(nx), np.zeros(nx), np.zeros(nz))
        getattr(model, getter_names[0])(x.ctypes.data_as(DOUBLE_P), nx)
        getattr(model, getter_names[1])(dx.ctypes.data_as(DOUBLE_P), nx)
        model.getEventIndicators(z.ctypes.data_as(DOUBLE_P), nz)
        return x, dx, z

    for t, s, v in [(0.0, 0.0, 0.0), (1e-3, 1e-4, 0.1), (2e-3, 1.5e-4, -0.05)]:
        m3.setTime(t)
        m2.setTime(t)
        m3.setFloat64([vr3["plunger.s"], vr3["plunger.v"]], [s, v])
        m2.setReal([vr2["plunger.s"], vr2["plunger.v"]], [s, v])
        got3 = snapshot(m3, ("getContinuousStates", "getContinuousStateDerivatives"))
        got2 = snapshot(m2, ("getContinuousStates", "getDerivatives"))
        for a, b, what in zip(got3, got2, ("states", "derivatives", "event indicators")):
            assert np.array_equal(a, b), f"t = {t}: {what} {a} (FMI 3) vs {b} (FMI 2)"
        assert m3.getFloat64([vr3["plunger.F"]]) == m2.getReal([vr2["plunger.F"]])
    m3.terminate()
    m2.terminate()
    m3.freeInstance()
    m2.freeInstance()

