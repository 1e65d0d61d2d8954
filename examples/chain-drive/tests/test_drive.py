"""Physics of the chain-drive example (run by run.sh --short): the static preload equilibrium,
the chain speed, the power balance over a cycle, convergence as the step halves, and a few
milliseconds of the detailed drive.

The FMU: $HYDRAULIC_TENSIONER_FMU, else target/fmu/HydraulicTensioner.fmu.
"""
import math
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, HERE)

from drive import Drive, Geometry, static_equilibrium, pitch_radius  # noqa: E402
import drive_job  # noqa: E402
import results  # noqa: E402
import coupling  # noqa: E402

if not os.path.isfile(coupling.default_fmu_path()):
    pytest.skip(f"no FMU at {coupling.default_fmu_path()} (cargo run --release -p fmu-pack)",
                allow_module_level=True)

RPM = 3000.0


@pytest.fixture(scope="module")
def run3000():
    """The fast drive at 3000 rpm: 1 revolution to settle, 1 recorded, h = 1e-5 s."""
    return drive_job.run_job("fast", RPM, None, "stabilised", 1e-5, 1.0, 1.0, Drive(), None,
                             quiet=True)


def test_static_equilibrium():
    """The installed position balances the chain's preload against the FMU's rest force
    about the pivot, and the drive stays there when nothing turns."""
    d = Drive()
    f_rest = drive_job.rest_force(None, {})
    # the rest force is the FMU's own: spring preload + (supply - ambient) x area
    assert 20.0 < f_rest < 100.0
    eq = static_equilibrium(d, f_rest)
    g = Geometry(d)
    lev = g.slack_levers(eq["phi0"])
    moment = eq["T0"] * lev["m_chain"] + f_rest * lev["m_plunger"]
    assert abs(moment) < 1e-9 * f_rest * lev["L"]
    stretched = d.chain.pitch * eq["links"] * (1 + eq["T0"] / d.chain.EA)
    assert abs(g.loop_length(eq["phi0"]) - stretched) < 1e-9
    # Eq. (21) with the installed geometry is the same balance
    from drive import eq21_plunger_force
    assert eq21_plunger_force(eq["T0"], lev["theta"], lev["Lt"], lev["L"]) == pytest.approx(f_rest, rel=1e-9)
    # held still for 20 ms (crank at rest, no cam torques): the arm stays within 20 um of
    # stroke and the tensions within 10 % of the preload. Not closer: at rest the chamber
    # leaks, the pressure sags and the check valve cycles (docs/physics.md, "At rest the ball
    # does not settle"): measured 8 um of creep and back
    s, tab, m = drive_job.run_job("fast", 0.0, None, "stabilised", 1e-5, t_end=0.02,
                                  crank_still=True, quiet=True)
    assert np.max(np.abs(tab["stroke"])) < 2e-5
    for span in ("tight", "top", "slack"):
        T = tab[span + "_tension"]
        assert np.all(np.abs(T - eq["T0"]) < 0.1 * eq["T0"]), span


def test_chain_speed(run3000):
    """Mean chain speed = pitch radius x crank speed, within the polygon effect; the cams turn
    at half the crank's speed."""
    s, tab, m = run3000
    d = Drive()
    z = d.crank.teeth
    R = pitch_radius(z, d.chain.pitch)
    w = RPM * math.pi / 30
    v = tab["chain_speed"][m]
    mean = results.integrate(v, tab["t"][m]) / (tab["t"][m][-1] - tab["t"][m][0])
    polygon = 1 - math.cos(math.pi / z)          # chordal speed variation (1.1 % at z = 21)
    assert abs(mean / (R * w) - 1) < polygon
    assert v.min() >= R * w * (1 - d.loads.crank_fluctuation) * math.cos(math.pi / z) * 0.999
    for cam in ("camA_speed", "camB_speed"):
        wc = results.integrate(tab[cam][m], tab["t"][m]) / (tab["t"][m][-1] - tab["t"][m][0])
        assert wc == pytest.approx(0.5 * w, rel=0.01)


def test_power_balance(run3000):
    """Over a crank revolution: crank work in = valve-train work + tensioner work (F v) +
    span damping + the change of stored energy, within 1e-3 of the crank's absolute work."""
    s, tab, m = run3000
    pb = s["power_balance"]
    assert pb["crank_work_J"] > 0
    assert pb["tensioner_work_J"] > 0          # the tensioner dissipates
    assert abs(pb["relative_residual"]) < 1e-3, pb


def test_step_convergence():
    """Halving the step: the crank revolution's peak tensions and tensioner force, 1e-5 s
    against 5e-6 s, agree within 5 % (the first revolution from the installed state)."""
    out = {}
    for h in (2e-5, 1e-5, 5e-6):
        s, tab, m = drive_job.run_job("fast", RPM, None, "stabilised", h, 0.0, 1.0, Drive(), None,
                                      quiet=True)
        out[h] = s
    for key in ("peak_tight_tension_N", "peak_slack_tension_N", "mean_tensioner_force_N"):
        e1 = abs(out[1e-5][key] - out[5e-6][key])
        e2 = abs(out[2e-5][key] - out[5e-6][key])
        assert e1 < 0.05 * out[5e-6][key], (key, {h: out[h][key] for h in out})
        assert e1 <= e2 + 1e-3 * out[5e-6][key], (key, {h: out[h][key] for h in out})


def test_detailed_runs():
    """The detailed drive (discrete rollers, contact with the teeth, the shoe and the guide)
    runs for a millisecond at 3000 rpm and gives plausible tensions."""
    s, tab, m = drive_job.run_job("detailed", RPM, None, "stabilised", 1e-5, t_end=1e-3,
                                  quiet=True)
    for span in ("tight_tension", "slack_tension", "top_tension"):
        T = tab[span]
        assert np.all(np.isfinite(T))
        assert np.all(T < Drive().chain.breaking_load), span
    assert 20.0 < float(np.mean(tab["tight_tension"])) < 1500.0
    assert np.all(np.isfinite(tab["tensioner_force"]))
    assert tab["active_contacts"].min() > 20
    assert s["solver_error"] is None


def test_stabilised_coupling_uses_the_fmu_jacobian():
    """The stabilised coupling switches the FMU's step Jacobian on (stepJacobian.enabled):
    with it off its outputs read 0 and every step would be held explicitly ('clamped')."""
    from tensioner_link import TensionerLink, JACOBIAN_SWITCH
    link = TensionerLink(None, mode="stabilised")
    try:
        names = {v.name for v in link.port.model_description.modelVariables}
        if JACOBIAN_SWITCH not in names:
            pytest.skip("FMU without the step-Jacobian switch")
        link.start(0.0, 0.0, 0.0)
        for i in range(20):
            link.begin_step(i * 1e-5, 1e-5, 1e-6 * i, 0.1)
            link.end_step(1e-6 * (i + 1), 0.1)
        assert link.jacobian == "fmu" and link.clamped == 0
        K, C = link.port.jacobian()
        assert C > 0.0
    finally:
        link.terminate()
