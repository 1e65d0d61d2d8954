"""Tests of examples/chain-drive/coupling.py against the tensioner FMU (FMPy).

FMU: $HYDRAULIC_TENSIONER_FMU, else target/fmu/HydraulicTensioner.fmu. The stabilised
coupling's tests skip (with the reason) when that FMU lacks the interface-Jacobian outputs
plunger.dF_ds / plunger.dF_dv; everything else runs on any build of the FMU.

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


def simulate(fmu, coupling, m, h, s0, t_end=T_END):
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
    return {"peak": F[-k:].max(), "mean": S[-k:].mean(),
            "amp": 0.5 * (S[-k:].max() - S[-k:].min()), "steps": port.steps / n}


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
    assert any("outside [-0.1, 0.1]" in m or "chamber volume" in m for m in e.log[-1:])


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


def test_stabilised_stable_at_0p05kg_1e4(fmu, equilibrium, needs_jacobian):
    """Stable where the plain loop diverges. The peak force is within 5 % of the 1e-6 s run,
    not the 1 % aimed at (docs/coupling.md says why: the plunger's rebound on the oil column
    is faster than the step)."""
    s_eq, _ = equilibrium
    ref = reference(fmu, 0.05, s_eq)
    r = simulate(fmu, "stabilised", 0.05, 1e-4, s_eq)
    assert r["steps"] == 2.0
    assert rel(r["peak"], ref["peak"]) < 5e-2
