"""The README's FMPy snippet, run as a user would copy it: it must run without warnings and
print the baseline's peak force (the rig's, since the FMU and the rig share the library).
"""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def readme_snippet() -> str:
    text = (ROOT / "README.md").read_text()
    m = re.search(r"### In FMPy\n\n```python\n(.*?)```", text, re.S)
    assert m, "README.md has no '### In FMPy' python block"
    return m.group(1)


def test_readme_fmpy_snippet_runs_clean_and_prints_the_peak_force(fmu, rig, tmp_path):
    code = readme_snippet().replace("target/fmu/HydraulicTensioner.fmu", fmu)
    script = tmp_path / "snippet.py"
    script.write_text(code)
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=300, cwd=tmp_path)
    out = done.stdout + done.stderr
    assert done.returncode == 0, out
    assert "Warning" not in out and "warning" not in out, out
    peak = float(done.stdout.strip().splitlines()[-1])
    # The snippet's 0.1 s are ten cycles from rest: periodic within 1e-3 of the rig's cycle.
    expected = rig({"leakage.h": 35e-6})["peak_force"]
    assert abs(peak / expected - 1) < 2e-3, (peak, expected)
