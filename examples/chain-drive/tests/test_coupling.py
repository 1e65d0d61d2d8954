"""Tests of examples/chain-drive/coupling.py against the tensioner FMU (FMPy).

FMU: $HYDRAULIC_TENSIONER_FMU, else target/fmu/HydraulicTensioner.fmu. The stabilised
coupling's tests skip (with the reason) when that FMU lacks the step-Jacobian outputs
plunger.dF_ds / plunger.dF_dv, the impulse coupling's when it lacks plunger.FMean /
plunger.dFMean_ds / plunger.dFMean_dv; everything else runs on any build of the FMU.

The loop is the study's (docs/coupling.md): mass on the plunger, tension-only chain of 2e5 N/m
with 400 N preload, 300 N load at 150 Hz, started at the static equilibrium.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from coupling import (FmuPort, FmuStepError, MassChainLoad, default_fmu_path,  # noqa: E402
                      linearised_force, make_coupling, static_equilibrium)

T_END = 0.06      # s: nine load cycles (the same start, so runs compare without periodicity)
WINDOW = 3        # load cycles measured at the end

# Tolerances at 0.3 kg and 1e-4 s against the explicit 1e-6 s run of the same 60 ms (the
# measured errors on the shipped FMU, rounded up; docs/coupling.md): relative error of the
# step-end peak force, the mean stroke, the stroke amplitude. Measured: stabilised
# 1.6 / 7.0 / 1.9 %, impulse 2.0 / 3.6 / 11.0 % (the amplitude still settles at 60 ms).
# At 0.05 kg the plunger's rattling on its oil column is too sensitive for accuracy bounds:
# the same run moved from 3.6 to 9.3 % in mean stroke (impulse) between two FMU builds that
# differ only in the check ball's squeeze film; there the tests hold stability alone.
STAB_TOL = {"peak": 0.03, "mean": 0.09, "amp": 0.04}
IMP_TOL = {"peak": 0.03, "mean": 0.05, "amp": 0.14}
# |work of the carried impulses| / work absorbed by the tensioner over that run (measured:
# impulse -1.3e-3, impulse-iterated 1.8e-6, the latter from its few unconverged steps)
CARRY_TOL = {"impulse": 1e-2, "impulse-iterated": 1e-4}


@pytest.fixture(scope="module")
def fmu() -> str:
    path = default_fmu_path()
    if not Path(path).is_file():
        pytest.fail(f"{path} not found: build it (cargo run --release -p fmu-pack) or set "
                    f"HYDRAULIC_TENSIONER_FMU")
    return path


@pytest.fixture(scope="module")
def equilibrium(fmu):
    return static_equilibrium(fmu, MassChainLoad(m=1.0))


@pytest.fixture(scope="module")
def needs_jacobian(fmu):
    port = FmuPort(fmu)
    try:
        if not port.has_jacobian():
            pytest.skip(f"{fmu} has no interface-Jacobian outputs (plunger.dF_ds, "
                        f"plunger.dF_dv): the stabilised coupling needs them")
    finally:
        port.terminate()


@pytest.fixture(scope="module")
def needs_mean(fmu):
    port = FmuPort(fmu)
    try:
        if not port.has_mean():
            pytest.skip(f"{fmu} has no step-mean force outputs (plunger.FMean, "
                        f"plunger.dFMean_ds, plunger.dFMean_dv): the impulse coupling needs them")
    finally:
        port.terminate()


def simulate(fmu, coupling, m, h, s0, t_end=T_END, keep=False):
    host = MassChainLoad(m=m, s=s0)
    port = FmuPort(fmu)
    c = make_coupling(coupling)
    n = int(round(t_end / h))
    S, F = np.empty(n), np.empty(n)
    try:
        c.start(port, host)
        for i in range(n):
            F[i] = c.step(port, host, h).F
            S[i] = host.s
    finally:
        port.terminate()
    k = int(round(WINDOW / 150.0 / h))
    out = {"peak": F[-k:].max(), "mean": S[-k:].mean(),
           "amp": 0.5 * (S[-k:].max() - S[-k:].min()), "steps": port.steps / n,
           "clamps": port.clamps}
    if keep:
        out.update(coupling=c, host=host, F=F)
    return out


_refs: dict = {}


def reference(fmu, m, s0):
    """The explicit loop at 1e-6 s (cached)."""
    if m not in _refs:
        _refs[m] = simulate(fmu, "explicit", m, 1e-6, s0)
    return _refs[m]


def rel(a, b):
    return abs(a / b - 1.0)


def test_static_equilibrium(fmu, equilibrium):
    s_eq, F_eq = equilibrium
    host = MassChainLoad(m=0.3)
    # chain and tensioner balance at the stroke found; the tensioner at rest is the plunger
    # spring plus the supply pressure on the plunger: 20 N + 1000 N/m s + 0.4 MPa pi (5 mm)^2
    assert host.chain(s_eq) == pytest.approx(F_eq, abs=1e-6)
    assert F_eq == pytest.approx(20.0 + 1000.0 * s_eq + 0.4e6 * math.pi * 0.005 ** 2, rel=1e-6)
    assert s_eq == pytest.approx(1.7342e-3, rel=1e-3)
    # held there without load for 20 ms, the loop stays put: the force drifts by less than
    # 1 N (the check ball lifts and settles) and the host's stroke by less than 10 um
    # (measured 6 um: the force at rest drops by a fraction of a newton once the ball floats)
    host = MassChainLoad(m=0.3, s=s_eq, amplitude=0.0)
    port = FmuPort(fmu)
    c = make_coupling("explicit")
    try:
        c.start(port, host)
        for _ in range(2000):
            F = c.step(port, host, 1e-5).F
    finally:
        port.terminate()
    assert abs(F - F_eq) < 1.0
    assert abs(host.s - s_eq) < 1e-5


def test_rollback_is_exact(fmu, equilibrium):
    s_eq, _ = equilibrium
    port = FmuPort(fmu)
    try:
        port.start(0.0, s_eq, 0.0)
        t, h = 0.0, 1e-5
        for i in range(300):  # into the pumping motion: ball events, high pressure
            port.step(t, h, s_eq + 2e-4 * math.sin(2 * math.pi * 150 * t),
                      2e-4 * 2 * math.pi * 150 * math.cos(2 * math.pi * 150 * t))
            t += h
        state = port.save()
        F1 = port.step(t, 1e-4, s_eq, 0.05)
        out1 = port.get("chamber.p", "checkValve.x", "leakage.Q")
        port.restore(state)
        F2 = port.step(t, 1e-4, s_eq, 0.05)
        out2 = port.get("chamber.p", "checkValve.x", "leakage.Q")
        port.restore(state)
        F3 = port.step(t, 1e-4, s_eq, -0.05)
        port.free(state)
    finally:
        port.terminate()
    assert F1 == F2 and out1 == out2          # bit-identical
    assert F3 != F1                           # and the step did depend on the input


def test_explicit_converges_to_reference(fmu, equilibrium):
    """The plain loop at 1e-5 s agrees with the 1e-6 s run, 0.3 kg."""
    s_eq, _ = equilibrium
    ref = reference(fmu, 0.3, s_eq)
    r = simulate(fmu, "explicit", 0.3, 1e-5, s_eq)
    assert rel(r["peak"], ref["peak"]) < 5e-3
    assert rel(r["mean"], ref["mean"]) < 5e-3
    assert rel(r["amp"], ref["amp"]) < 1e-2


def test_iterated_agrees_with_explicit_at_the_reference_step(fmu, equilibrium):
    """Both converge to the same solution: at 1e-6 s the iterated (implicit) and the explicit
    loops differ by less than 1e-3 (0.3 kg, 10 ms only: the iterated run costs 4 FMU steps per
    host step)."""
    s_eq, _ = equilibrium
    a = simulate(fmu, "explicit", 0.3, 1e-6, s_eq, t_end=0.01)
    b = simulate(fmu, "iterated", 0.3, 1e-6, s_eq, t_end=0.01)
    for k in ("peak", "mean", "amp"):
        assert rel(a[k], b[k]) < 1e-3, k


def test_explicit_diverges_cleanly_at_0p05kg_1e4(fmu, equilibrium):
    """The issue's failure: 0.05 kg at 1e-4 s with the plain loop diverges, and the FMU says
    why (through FMPy's logger proxy) instead of returning garbage."""
    s_eq, _ = equilibrium
    with pytest.raises(FmuStepError) as err:
        simulate(fmu, "explicit", 0.05, 1e-4, s_eq, t_end=0.1)
    e = err.value
    assert e.status == 3 and e.t < 0.05
    # The refusal names the input and its range (stroke, velocity or the chamber volume) and
    # what a coupled host should try (the oil column's stiffness, the explicit step limit).
    last = e.log[-1]
    assert ("outside" in last or "chamber volume" in last), last
    assert "numerically unstable" in last and "2 sqrt(m / k)" in last, last


def test_fd3_stable_at_0p05kg_1e4(fmu, equilibrium):
    s_eq, _ = equilibrium
    r = simulate(fmu, "fd3", 0.05, 1e-4, s_eq)
    assert r["steps"] == 3.0
    assert math.isfinite(r["peak"]) and 0.0 < r["mean"] < 2e-3


def test_linearised_force_spring_damper_form():
    lin = linearised_force(F1=1000.0, K=2e6, C=300.0, s_pred=1e-3, v_pred=0.1, h=1e-4)
    s_k, s_next = 1e-3, 1e-3 + 1e-4 * 0.3
    k, s_ref, off = lin.spring_damper(s_k)
    assert off + k * (s_next - s_ref) == pytest.approx(lin.at_end(s_k, s_next), rel=1e-12)
    assert lin.at_mean_velocity(s_k, 0.3) == pytest.approx(1000.0 + 300.0 * 0.2, rel=1e-12)


def test_stabilised_agrees_at_0p3kg_1e5(fmu, equilibrium, needs_jacobian):
    s_eq, _ = equilibrium
    ref = reference(fmu, 0.3, s_eq)
    r = simulate(fmu, "stabilised", 0.3, 1e-5, s_eq)
    assert r["steps"] == 2.0
    assert rel(r["peak"], ref["peak"]) < 5e-3
    assert rel(r["mean"], ref["mean"]) < 5e-3
    assert rel(r["amp"], ref["amp"]) < 1e-2


def test_step_jacobian_switch(fmu):
    """The FMU's step Jacobian is computed only with stepJacobian.enabled = true (its outputs
    read 0 otherwise): the couplings that need it switch it on, the explicit loop off, and
    the port refuses to hand out a Jacobian that is off."""
    port = FmuPort(fmu)
    try:
        if FmuPort.JACOBIAN_SWITCH not in port._vr:
            pytest.skip(f"{fmu} has no {FmuPort.JACOBIAN_SWITCH} parameter")
        make_coupling("explicit").start(port, MassChainLoad(m=0.3, s=1.7e-3))
        assert not port.step_jacobian_enabled()
        port.step(0.0, 1e-4, 1.7e-3, 0.1)
        with pytest.raises(RuntimeError, match="off"):
            port.jacobian()
    finally:
        port.terminate()
    port = FmuPort(fmu)
    try:
        make_coupling("stabilised").start(port, MassChainLoad(m=0.3, s=1.7e-3))
        assert port.step_jacobian_enabled()
        port.step(0.0, 1e-4, 1.7e-3, 0.1)
        K, C = port.jacobian()
        assert C > 0.0 and K != 0.0
    finally:
        port.terminate()


def test_admissible_velocity(fmu):
    """The predictor/corrector clamp: |v| <= 99 m/s, and the held stroke over the step stays
    short of the crush stroke V0 / (pi r^2) by 5 % of it."""
    port = FmuPort(fmu)
    try:
        crush = port.crush_stroke()
        assert crush == pytest.approx(3.927e-7 / (math.pi * 0.005 ** 2), rel=1e-3)
        assert port.admissible_velocity(1e-3, 500.0, 1e-6) == pytest.approx(99.0)
        assert port.admissible_velocity(1e-3, -500.0, 1e-6) == pytest.approx(-99.0)
        v = port.admissible_velocity(1e-3, 10.0, 1e-3)
        assert 1e-3 + 1e-3 * v == pytest.approx(0.95 * crush, rel=1e-12)
        assert port.admissible_velocity(1e-3, 0.5, 1e-3) == 0.5
        assert port.clamps == 3
    finally:
        port.terminate()


def test_chain_mean_is_a_discrete_gradient():
    """The impulse host's chain force over a step is its mean over the straight path: its
    work is exactly minus the change of the spring's energy, also across the slack kink; the
    trapezoid of the end forces while the chain stays taut."""
    host = MassChainLoad(m=0.3)
    for s0, s1 in ((1e-3, 1.3e-3), (1.9e-3, 2.2e-3), (2.1e-3, 1.8e-3), (2.5e-3, 2.6e-3)):
        fm = host.chain_mean(s0, s1)
        assert fm * (s1 - s0) == pytest.approx(host.chain_energy(s0) - host.chain_energy(s1),
                                               rel=1e-12, abs=1e-18)
    assert host.chain_mean(1e-3, 1.3e-3) == pytest.approx(
        0.5 * (host.chain(1e-3) + host.chain(1.3e-3)), rel=1e-12)
    # the load's exact mean over a step
    h = 1e-3
    t = np.linspace(0.01, 0.01 + h, 20001)
    assert host.load_mean(0.01, h) == pytest.approx(np.trapezoid(
        [host.load(x) for x in t], t) / h, rel=1e-7)


def test_rollback_is_exact_for_the_step_outputs(fmu, equilibrium, needs_jacobian):
    """A rolled-back step repeats its force, step Jacobian and (when present) step-mean force
    and derivatives bit for bit: the two-step couplings rely on it."""
    s_eq, _ = equilibrium
    port = FmuPort(fmu)
    names = ["plunger.F", "plunger.dF_ds", "plunger.dF_dv"]
    if port.has_mean():
        names += ["plunger.FMean", "plunger.dFMean_ds", "plunger.dFMean_dv"]
    try:
        port.start(0.0, s_eq, 0.0)
        t, h = 0.0, 1e-5
        for i in range(300):
            port.step(t, h, s_eq + 2e-4 * math.sin(2 * math.pi * 150 * t),
                      2e-4 * 2 * math.pi * 150 * math.cos(2 * math.pi * 150 * t))
            t += h
        state = port.save()
        port.step(t, 1e-4, s_eq, 0.05)
        out1 = port.get(*names)
        port.step(t + 1e-4, 1e-4, s_eq + 5e-6, 0.02)    # the state moves on ...
        port.restore(state)                             # ... and back
        port.step(t, 1e-4, s_eq, 0.05)
        out2 = port.get(*names)
        port.free(state)
    finally:
        port.terminate()
    assert out1 == out2
    assert out1[2] > 0.0


@pytest.mark.parametrize("coupling", ["stabilised", "impulse"])
def test_two_step_couplings_stable_at_0p05kg_1e4(fmu, equilibrium, needs_jacobian, needs_mean,
                                                 coupling):
    """Stable where the plain loop diverges (0.05 kg, 1e-4 s), two FMU steps per host step:
    no FMU error, a finite peak force and the stroke inside the chamber."""
    s_eq, _ = equilibrium
    r = simulate(fmu, coupling, 0.05, 1e-4, s_eq)
    assert r["steps"] == 2.0
    assert math.isfinite(r["peak"]) and 0.0 < r["peak"] < 1e4
    assert 0.0 < r["mean"] < 2e-3 and r["amp"] < 2e-3


@pytest.mark.parametrize("coupling,tol", [("stabilised", STAB_TOL), ("impulse", IMP_TOL)])
def test_two_step_couplings_accurate_at_0p3kg_1e4(fmu, equilibrium, needs_jacobian, needs_mean,
                                                  coupling, tol):
    """At 0.3 kg and 1e-4 s, two FMU steps per host step, within the measured errors (not
    the issue's 1 % / 5 % at every inertia: docs/coupling.md says why)."""
    s_eq, _ = equilibrium
    ref = reference(fmu, 0.3, s_eq)
    r = simulate(fmu, coupling, 0.3, 1e-4, s_eq)
    assert r["steps"] == 2.0
    for k in ("peak", "mean", "amp"):
        assert rel(r[k], ref[k]) < tol[k], (k, rel(r[k], ref[k]))


@pytest.mark.parametrize("coupling", ["impulse", "impulse-iterated"])
def test_impulse_energy_balance(fmu, equilibrium, needs_jacobian, needs_mean, coupling):
    """The impulse coupling's discrete energy balance over the run: the host's kinetic and
    chain-spring energy change equals the load's work minus the work the tensioner absorbed
    (sum h FMean v_mean, exact for the FMU's straight path) plus the work of the carried
    linearisation defects, to rounding; the carried work itself is small against the
    absorbed work (zero for the iterated variant)."""
    s_eq, _ = equilibrium
    r = simulate(fmu, coupling, 0.05, 1e-4, s_eq, keep=True)
    c, host = r["coupling"], r["host"]
    dE = c.host_energy(host) - c.energy0
    scale = abs(c.work_fmu) + abs(c.work_load)
    assert abs(dE - (c.work_load - c.work_fmu + c.work_carry)) < 1e-12 * scale
    assert c.work_fmu > 0.0                       # the tensioner dissipates
    limit = CARRY_TOL[coupling]
    assert abs(c.work_carry) < limit * c.work_fmu, (c.work_carry, c.work_fmu)


def test_impulse_is_mass_consistent(fmu, equilibrium, needs_jacobian, needs_mean):
    """After each host step the FMU's chamber volume is that of the host's stroke: the FMU
    was stepped along the host's straight path s_k + v_mean tau."""
    s_eq, _ = equilibrium
    host = MassChainLoad(m=0.05, s=s_eq)
    port = FmuPort(fmu)
    c = make_coupling("impulse")
    A = math.pi * port.parameter("plunger.r") ** 2
    try:
        c.start(port, host)
        V0 = port.get("chamber.V")[0] + A * host.s
        for i in range(200):
            c.step(port, host, 1e-4)
            assert port.get("chamber.V")[0] == pytest.approx(V0 - A * host.s, rel=1e-12)
    finally:
        port.terminate()


def test_impulse_iterated_stable_at_1e3(fmu, equilibrium, needs_jacobian, needs_mean):
    """At 1e-3 s (two steps per oil-column rebound) the two-step couplings diverge for light
    plungers; the iterated impulse coupling, whose interface cannot inject energy, stays
    bounded (0.05 kg, 0.1 s): the host's energy never exceeds its start plus the load's work
    minus the tensioner's (>= 0) absorbed work, and the stroke stays within the chamber."""
    s_eq, _ = equilibrium
    r = simulate(fmu, "impulse-iterated", 0.05, 1e-3, s_eq, t_end=0.1, keep=True)
    c, host = r["coupling"], r["host"]
    assert c.work_fmu > 0.0
    assert abs(c.work_carry) < 1e-3 * c.work_fmu
    assert abs(host.s) < 5e-3 and 0.0 < r["mean"] < 2e-3


@pytest.fixture(scope="module")
def needs_force_driven(fmu):
    port = FmuPort(fmu)
    try:
        if not port.has_force_driven():
            pytest.skip(f"{fmu} has no force-driven mode (plunger.forceDriven, plunger.FExt)")
    finally:
        port.terminate()


def simulate_force_driven(fmu, m, h, s0, t_end=T_END):
    """The force-driven coupling: its step-end and FMax peaks, mean stroke, amplitude."""
    host = MassChainLoad(m=m, s=s0)
    port = FmuPort(fmu)
    c = make_coupling("force-driven")
    n = int(round(t_end / h))
    S, F, Fx = np.empty(n), np.empty(n), np.empty(n)
    try:
        c.start(port, host)
        for i in range(n):
            r = c.step(port, host, h)
            F[i], Fx[i], S[i] = r.F, r.F_max, host.s
    finally:
        port.terminate()
    k = int(round(WINDOW / 150.0 / h))
    return {"peak": F[-k:].max(), "peak_max": Fx[-k:].max(), "mean": S[-k:].mean(),
            "amp": 0.5 * (S[-k:].max() - S[-k:].min()), "steps": port.steps / n}


_sampled_refs: dict = {}


def reference_sampled(fmu, m, s0, h):
    """The reference's peak force seen only at the times k h (cached): what a step-end sampled
    run shows with no coupling error (docs/coupling.md, "How peak force is measured")."""
    if (m, h) not in _sampled_refs:
        F = simulate(fmu, "explicit", m, 1e-6, s0, keep=True)["F"]
        r = int(round(h / 1e-6))
        k = int(round(WINDOW / 150.0 / h))
        _sampled_refs[(m, h)] = F[r - 1::r][-k:].max()
    return _sampled_refs[(m, h)]


@pytest.mark.parametrize("m", [0.02, 0.05, 0.3, 1.0])
def test_force_driven_meets_the_targets_at_1e4(fmu, equilibrium, needs_force_driven, m):
    """The mass in the FMU, one FMU step per host step at 1e-4 s, against the mass in the host
    at 1e-6 s, within the issue's targets: the peak of plunger.FMax within 1 % of the
    reference's peak, the step-end peak within 1 % of the reference sampled at the same
    times (over 3 cycles the sampling alone costs up to 7 %), mean stroke and amplitude within
    5 % (docs/coupling.md, "Force-driven"). Measured, in %: 0.02 kg 0.08 / 0.13 / 0.47 / 0.01,
    0.05 kg 0.10 / 0.19 / 0.27 / 0.03, 0.3 kg 0.03 / 0.68 / 0.30 / 0.36, 1 kg 0.20 / 0.07 /
    0.27 / 0.15 (FMax peak / sampled peak / mean / amplitude)."""
    s_eq, _ = equilibrium
    ref = reference(fmu, m, s_eq)
    r = simulate_force_driven(fmu, m, 1e-4, s_eq)
    assert r["steps"] == 1.0
    errors = {"peak_max": rel(r["peak_max"], ref["peak"]),
              "peak_sampled": rel(r["peak"], reference_sampled(fmu, m, s_eq, 1e-4)),
              "mean": rel(r["mean"], ref["mean"]), "amp": rel(r["amp"], ref["amp"])}
    assert errors["peak_max"] < 0.01 and errors["peak_sampled"] < 0.01, errors
    assert errors["mean"] < 0.05 and errors["amp"] < 0.05, errors


@pytest.mark.parametrize("m", [0.02, 0.05, 0.1, 0.3, 1.0])
def test_force_driven_stable_at_1e3(fmu, equilibrium, needs_force_driven, m):
    """One FMU step per host step of 1e-3 s, every inertia: no FMU error, the plunger bounded
    (the errors there are the host's force description: docs/coupling.md)."""
    s_eq, _ = equilibrium
    r = simulate_force_driven(fmu, m, 1e-3, s_eq)
    assert math.isfinite(r["peak_max"]) and 0.0 < r["peak_max"] < 5e3, r
    assert 0.0 < r["mean"] < 2e-3 and r["amp"] < 2e-3, r


def test_force_driven_refuses_a_prescribed_stroke(fmu, equilibrium, needs_force_driven):
    """Once it runs, a force-driven FMU owns the stroke: setting plunger.s is an fmi2Error
    whose message says what to use instead."""
    s_eq, _ = equilibrium
    port = FmuPort(fmu)
    try:
        make_coupling("force-driven").start(port, MassChainLoad(m=0.1, s=s_eq))
        with pytest.raises(FmuStepError) as err:
            port.step(0.0, 1e-4, s_eq, 0.0)
        assert "plunger.forceDriven" in " ".join(err.value.log)
    finally:
        port.terminate()
