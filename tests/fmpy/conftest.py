"""Fixtures of the FMPy harness: the FMU under test, the `tensioner` CLI as the reference,
and the sinusoidal experiment driven through fmpy.simulate_fmu.

The FMU is target/fmu/HydraulicTensioner.fmu (override: HYDRAULIC_TENSIONER_FMU), the FMI 3.0
one target/fmu/HydraulicTensioner-fmi3.fmu (HYDRAULIC_TENSIONER_FMU3), both packed by
`cargo run -p fmu-pack`. The reference peak force is `tensioner rig --json` (override the
binary: TENSIONER_BIN), which runs the same library's rig without any FMI in between.
"""

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]

# The paper's baseline excitation (Section 3.2): 0.2 mm at 100 Hz.
AMPLITUDE = 0.2e-3
FREQUENCY = 100.0
PERIOD = 1.0 / FREQUENCY
# Input table resolution: linear interpolation of the sine between rows is off by
# a w^2 dt^2 / 8 = 1e-9 m at dt = 1e-5 s, 5e-6 of the amplitude.
INPUT_DT = 1e-5


def _target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def _packed_fmu(variable: str, file_name: str) -> str:
    """The archive named by env `variable`, default target/fmu/`file_name`; a missing file
    fails the test (never a skip: CI must not pass on an FMU it did not test)."""
    path = Path(os.environ.get(variable, ROOT / "target" / "fmu" / file_name))
    if not path.is_file():
        pytest.fail(f"{path} not found: run `cargo run -p fmu-pack` first (or set {variable})")
    return str(path)


@pytest.fixture(scope="session")
def fmu() -> str:
    """The FMI 2.0 FMU (HYDRAULIC_TENSIONER_FMU)."""
    return _packed_fmu("HYDRAULIC_TENSIONER_FMU", "HydraulicTensioner.fmu")


@pytest.fixture(scope="session")
def fmu3() -> str:
    """The FMI 3.0 FMU (HYDRAULIC_TENSIONER_FMU3)."""
    return _packed_fmu("HYDRAULIC_TENSIONER_FMU3", "HydraulicTensioner-fmi3.fmu")


@pytest.fixture(scope="session")
def tensioner() -> str:
    """Path of the CLI; the comparisons with the rig are xfailed while it does not exist."""
    env = os.environ.get("TENSIONER_BIN")
    candidates = [Path(env)] if env else [_target_dir() / "release" / "tensioner",
                                          _target_dir() / "debug" / "tensioner"]
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return str(c)
    found = shutil.which("tensioner")
    if found:
        return found
    pytest.xfail("the tensioner CLI is not built (cargo build --release -p tensioner-cli)")


@pytest.fixture(scope="session")
def rig(tensioner, tmp_path_factory):
    """rig(start_values) -> the `tensioner rig --json` object for that parameter set."""
    cache = {}

    def run(start_values: dict) -> dict:
        key = json.dumps(start_values, sort_keys=True)
        if key not in cache:
            params = tmp_path_factory.mktemp("params") / "case.json"
            params.write_text(json.dumps(start_values))
            out = subprocess.run(
                [tensioner, "rig", "--json", "--params", str(params),
                 "--amplitude", repr(AMPLITUDE), "--frequency", repr(FREQUENCY)],
                check=True, capture_output=True, text=True)
            cache[key] = json.loads(out.stdout)
        return cache[key]

    return run


@pytest.fixture(scope="session")
def baseline_cycles(rig) -> int:
    """The cycles the rig needs on the baseline (start values) for a periodic cycle."""
    reference = rig({})
    assert reference.get("periodic", True), f"the rig did not reach a periodic cycle: {reference}"
    return int(reference["cycles"])


def input_table(stop_time: float, held: dict) -> np.ndarray:
    """plunger.s and plunger.v of s = a sin(2 pi f t) every INPUT_DT up to stop_time, and
    the inputs in `held` (supply.p, oil.T) as constant columns: every input has a column, so
    fmpy has nothing to warn about and no input silently falls back to its start value."""
    n = int(round(stop_time / INPUT_DT)) + 1
    t = np.arange(n) * INPUT_DT
    w = 2 * np.pi * FREQUENCY
    names = ["plunger.s", "plunger.v", *held]
    table = np.zeros(n, dtype=[("time", np.float64)] + [(name, np.float64) for name in names])
    table["time"] = t
    table["plunger.s"] = AMPLITUDE * np.sin(w * t)
    table["plunger.v"] = AMPLITUDE * w * np.cos(w * t)
    for name, value in held.items():
        table[name] = value
    return table


@pytest.fixture(scope="session")
def simulate(fmu):
    """simulate(cycles, step, start_values) -> fmpy's result over `cycles` periods."""
    import fmpy

    model_description = fmpy.read_model_description(fmu)
    input_starts = {v.name: float(v.start) for v in model_description.modelVariables
                    if v.causality == "input" and v.name not in ("plunger.s", "plunger.v")}
    cache = {}

    def run(cycles: int, step: float, start_values=None):
        start_values = start_values or {}
        key = (cycles, step, json.dumps(start_values, sort_keys=True))
        if key not in cache:
            stop = cycles * PERIOD
            # An input given in the case (oil.T) is held at that value; parameters are
            # start values.
            held = {name: start_values.get(name, start) for name, start in input_starts.items()}
            parameters = {k: v for k, v in start_values.items() if k not in held}
            cache[key] = fmpy.simulate_fmu(
                fmu,
                validate=False,  # validated once in test_validate_fmu
                model_description=model_description,
                start_time=0.0,
                stop_time=stop,
                output_interval=step,  # the communication step of a CS FMU
                input=input_table(stop, held),
                start_values=parameters,
                output=["plunger.F", "chamber.p"],
            )
        return cache[key]

    return run


def last_period(result, name: str = "plunger.F") -> np.ndarray:
    """Values of `name` at the communication points of the last full period (both ends)."""
    t = result["time"]
    stop = t[-1]
    return result[name][t >= stop - PERIOD - 1e-12]


def readme_block(heading: str) -> str:
    """The first python block under `### heading` in README.md."""
    import re

    text = (ROOT / "README.md").read_text()
    m = re.search(r"### " + re.escape(heading) + r"\n.*?```python\n(.*?)```", text, re.S)
    assert m, f"README.md has no '### {heading}' python block"
    return m.group(1)


def run_snippet(code: str, fmu: str, tmp_path, cwd=None) -> float:
    """Runs `code` (a README snippet, its FMU path replaced by `fmu`) as a user would, in a
    fresh Python in `cwd` (default `tmp_path`; the repository root for a snippet that reads
    its files): it must succeed without any warning; returns the last line it printed as a
    number."""
    import subprocess
    import sys

    script = tmp_path / "snippet.py"
    script.write_text(code.replace("target/fmu/HydraulicTensioner.fmu", fmu))
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=300, cwd=cwd or tmp_path)
    out = done.stdout + done.stderr
    assert done.returncode == 0, out
    assert "Warning" not in out and "warning" not in out, out
    return float(done.stdout.strip().splitlines()[-1])
