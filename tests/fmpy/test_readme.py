"""The README's FMPy snippet, run as a user would copy it: it must run without warnings and
print the baseline's peak force (the rig's, since the FMU and the rig share the library).
"""

from conftest import readme_block, run_snippet


def test_readme_fmpy_snippet_runs_clean_and_prints_the_peak_force(fmu, rig, tmp_path):
    peak = run_snippet(readme_block("In FMPy"), fmu, tmp_path)
    # The snippet's 0.1 s are ten cycles from rest: periodic within 1e-3 of the rig's cycle.
    expected = rig({"leakage.h": 35e-6})["peak_force"]
    assert abs(peak / expected - 1) < 2e-3, (peak, expected)


def test_readme_fmi3_snippet_extrapolates_and_prints_the_peak_force(fmu, fmu3, rig, tmp_path):
    code = readme_block("FMI 3.0").replace("target/fmu/HydraulicTensioner-fmi3.fmu", fmu3)
    peak = run_snippet(code, fmu, tmp_path)
    # Ten cycles from rest at 1e-5 s steps: the rig's periodic peak within 2e-3 (the same
    # bound as the FMI 2.0 snippet's).
    expected = rig({"leakage.h": 35e-6})["peak_force"]
    assert abs(peak / expected - 1) < 2e-3, (peak, expected)
