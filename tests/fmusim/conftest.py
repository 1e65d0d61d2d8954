"""Fixtures of the fmusim check: the FMPy harness' own (tests/fmpy/conftest.py: the two FMUs,
the `tensioner` CLI's rig as the reference, the baseline excitation), and the fmusim binary.

The FMPy harness' conftest is loaded under the name `fmpy_harness` (a second module called
`conftest` would shadow this one) and its fixtures re-exported here, so both checks read the
same FMU paths and the same rig results, and the excitation is written in one place.
"""

import importlib.util
import os
import sys
from pathlib import Path

import pytest

_spec = importlib.util.spec_from_file_location(
    "fmpy_harness", Path(__file__).resolve().parents[1] / "fmpy" / "conftest.py")
fmpy_harness = importlib.util.module_from_spec(_spec)
sys.modules["fmpy_harness"] = fmpy_harness
_spec.loader.exec_module(fmpy_harness)

fmu = fmpy_harness.fmu
fmu3 = fmpy_harness.fmu3
tensioner = fmpy_harness.tensioner
rig = fmpy_harness.rig
baseline_cycles = fmpy_harness.baseline_cycles


@pytest.fixture(scope="session")
def fmusim() -> str:
    """The fmusim binary (env FMUSIM, which tests/fmusim/run.sh sets from
    scripts/build-fmusim.sh); missing is a failure."""
    path = os.environ.get("FMUSIM", "")
    if not (path and os.path.isfile(path) and os.access(path, os.X_OK)):
        pytest.fail(f"fmusim not found (FMUSIM={path!r}): run tests/fmusim/run.sh, "
                    "which builds it with scripts/build-fmusim.sh")
    return path
