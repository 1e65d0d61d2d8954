"""Physics of the chain-drive example (run by run.sh --short): the static preload equilibrium,
the chain speed, the power balance over a cycle, convergence as the step halves, a few
milliseconds of the detailed drive, and the fast drive with the tensioner force-driven.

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


# ------------------------------------------------------------------------------------------
# The fast drive with the tensioner force-driven (plunger.forceDriven: the arm's inertia in the
# FMU, the arm's angle prescribed from the FMU's stroke): the reduction of the arm and the chain
# to the plunger axis, the installed position held at rest, agreement with the stabilised
# coupling at the same small step, and stability at a step the stabilised coupling cannot take.
# docs/chain-drive.md, "Force-driven".


@pytest.fixture(scope="module")
def force_driven_fmu():
    port = coupling.FmuPort(None)
    try:
        if not port.has_force_driven():
            pytest.skip(f"{port.fmu_path} has no force-driven mode (plunger.forceDriven)")
    finally:
        port.terminate()


def fast_model(rpm, crank_still=False):
    from fast import FastDrive
    from tensioner_link import TensionerLink
    d = Drive()
    d.loads.rpm = rpm
    eq = drive_job.installed(d, None)
    link = TensionerLink(None, mode="force-driven", rollback=True)
    return FastDrive(d, eq, link, crank_still=crank_still), eq


def test_reduction_to_the_plunger_axis(force_driven_fmu):
    """plunger.m is the arm's inertia about its pivot over the plunger's lever squared; the
    chain's force on the plunger at the installed position is the FMU's rest force (with the
    crank still), and its slopes by stroke and stroke rate are those of the host's own force
    law (central differences of chain_force_on_plunger, the arm moved along the stroke)."""
    model, eq = fast_model(0.0, crank_still=True)
    g = Geometry(Drive())
    l = g.stroke_lever(eq["phi0"])
    assert abs(abs(l) - eq["levers"]["L"]) < 1e-12      # the plunger's lever, 110 mm
    assert model.plunger_mass == pytest.approx(g.arm_inertia_pivot / l ** 2, rel=1e-12)
    assert 0.05 < model.plunger_mass < 0.15                # 0.0946 kg
    q, qt = model.all_q()
    f, df_ds, df_dv, rate = model.chain_force_on_plunger(0.0, q, qt)
    assert f == pytest.approx(eq["f_rest"], rel=1e-9)
    assert rate == 0.0

    # the 3000 rpm drive at its start (the spans moving): slopes against differences
    model, eq = fast_model(3000.0)
    q, qt = model.all_q()
    phi0 = eq["phi0"]

    def f_at(s, v):
        phi = g.arm_angle(s, phi0)
        model._arm = (phi, v / g.stroke_lever(phi))
        return model.chain_force_on_plunger(0.0, q, qt)

    f0, df_ds, df_dv, _ = f_at(0.0, 0.0)
    assert f0 > 0.0 and df_ds < 0.0            # the taut span pulls in, less as it shortens
    ds, dv = 1e-7, 1e-3
    fd_s = (f_at(ds, 0.0)[0] - f_at(-ds, 0.0)[0]) / (2 * ds)
    fd_v = (f_at(0.0, dv)[0] - f_at(0.0, -dv)[0]) / (2 * dv)
    assert df_ds == pytest.approx(fd_s, rel=1e-4)          # about -4.5e5 N/m
    assert df_dv == pytest.approx(fd_v, rel=1e-4)
    model.link.terminate()


def test_force_driven_holds_the_installed_position(force_driven_fmu):
    """Crank held still, no cam torques, 20 ms at 1e-5 s: the plunger stays within 20 um of
    its installed position (the stabilised coupling's tolerance: the chamber leaks and the
    check valve cycles at rest), the tensions within 10 % of the preload, and Exudyn's arm
    follows the FMU's stroke through the geometry (the constraint holds)."""
    s, tab, m = drive_job.run_job("fast", 0.0, None, "force-driven", 1e-5, t_end=0.02,
                                  crank_still=True, quiet=True)
    assert s["solver_error"] is None
    assert np.max(np.abs(tab["stroke"])) < 2e-5
    T0 = s["installed"]["preload_N"]
    for span in ("tight", "top", "slack"):
        T = tab[span + "_tension"]
        assert np.all(np.abs(T - T0) < 0.1 * T0), span
    assert tab["chain_force_on_plunger"][0] == pytest.approx(s["installed"]["tensioner_rest_force_N"],
                                                             rel=1e-9)
    g = Geometry(Drive())
    phi = np.array([g.arm_angle(x, s["installed"]["arm_angle_rad"]) for x in tab["stroke"][-50:]])
    assert np.max(np.abs(phi - tab["arm_angle"][-50:])) < 1e-9


@pytest.fixture(scope="module")
def one_revolution(force_driven_fmu):
    """3000 rpm, 20 ms (one crank revolution) at 1e-5 s, both couplings; window 10-20 ms."""
    return {c: drive_job.run_job("fast", 3000.0, None, c, 1e-5, t_end=0.02, quiet=True)
            for c in ("stabilised", "force-driven")}


def test_force_driven_agrees_with_stabilised(one_revolution):
    """Same drive, same 1e-5 s step: peak slack tension within 1 %, peak tensioner force within
    2 %, mean stroke and stroke amplitude within 3 % (measured 0.01 %, 0.3 %, 0.9 %, 1.3 %);
    plunger.FMax never below the step-end force; the power balance closes within 1e-4 of the
    crank's absolute work (measured 2e-7)."""
    ref, fd = one_revolution["stabilised"][0], one_revolution["force-driven"][0]
    assert fd["coupling"] == "force-driven" and fd["solver_error"] is None
    for key, tol in (("peak_slack_tension_N", 0.01), ("peak_tensioner_force_N", 0.02),
                     ("mean_stroke_mm", 0.03), ("stroke_amplitude_mm", 0.03)):
        assert fd[key] == pytest.approx(ref[key], rel=tol), key
    tab = one_revolution["force-driven"][1]
    assert np.all(tab["tensioner_force_max"][1:] >= tab["tensioner_force"][1:] - 1e-9)
    assert abs(fd["power_balance"]["relative_residual"]) < 1e-4


def test_force_driven_stable_at_1e3(force_driven_fmu):
    """At 1e-3 s (the stabilised coupling diverges from 5e-4 s in this drive) the force-driven
    drive stays bounded over two revolutions: no FMU or solver error, the chain below its
    breaking load, the plunger within the model's range."""
    s, tab, m = drive_job.run_job("fast", 3000.0, None, "force-driven", 1e-3, 1.0, 1.0, quiet=True)
    assert s["solver_error"] is None
    assert s["peak_chain_tension_N"] < Drive().chain.breaking_load
    assert s["in_model_range"]


def test_force_driven_repeated_step_is_rolled_back(force_driven_fmu):
    """A step Exudyn repeats (adaptive step after a failed Newton) starts again from the
    FMU's state at its start: the redone step gives bit-identical stroke, velocity, force and
    FMax, and the link's (s, v, F) are back at the step's start in between."""
    from tensioner_link import TensionerLink
    link = TensionerLink(None, mode="force-driven", rollback=True,
                         start_values={"plunger.m": 0.0946})
    try:
        link.start(0.0, 0.0, 0.0)
        law = lambda tau, s, v: (400.0 - 3.7e5 * s, -3.7e5, 0.0, 2e4)
        for i in range(30):                       # the chain pushes the plunger in
            link.force_step(i * 1e-4, 1e-4, law)
            link.end_step(link.s, link.v)
        start = (link.s, link.v, link.F)
        first = link.force_step(3e-3, 1e-4, law) + (link.F, link.F_max)
        link.roll_back()
        assert (link.s, link.v, link.F) == start and link.repeated == 1
        again = link.force_step(3e-3, 1e-4, law) + (link.F, link.F_max)
        assert again == first
        assert first[0] > start[0] > 0.0           # still moving in
    finally:
        link.terminate()
