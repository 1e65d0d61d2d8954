"""The hydraulic tensioner FMU as a mechanical port, and three ways to couple it to a host.

The FMU (FMI 2.0 Co-Simulation) takes the plunger's stroke ``plunger.s`` (m, into the
housing, compression positive) and velocity ``plunger.v`` (m/s) as inputs, holds them over a
communication step as ``s_k + v_k tau`` and returns the force on the guide ``plunger.F`` (N,
outward positive) at the step's end, ``t + h``.

A host (a multibody code) advances its own mechanical state over ``[t, t+h]``. How it gets the
force it needs *during* that step is the coupling:

``explicit``
    The plain loop: step the FMU with the host's ``(s_k, v_k)``, apply the returned force
    ``F(t+h)`` over the host's next step (zero-order hold). One FMU step per host step.
    Conditionally stable: the oil column is a stiff spring (1e6-1e7 N/m) acting on a light
    plunger, and the delay of one step makes ``omega h`` of order one unstable. Also mass
    inconsistent: the FMU's stroke at ``t+h`` is ``s_k + h v_k``, not the host's ``s_{k+1}``,
    so the chamber's volume jumps at every communication point.

``stabilised``
    At most two FMU steps per host step, with the FMU's interface Jacobian (``plunger.dF_ds``,
    ``plunger.dF_dv``): save the FMU state, predictor step with ``(s_k, v_pred)`` giving
    ``F1, K, C``; the host solves its (trapezoidal) step implicitly with the linearised force
    ``F(t+h) ~ F1 + C (v_mean - v_pred)``, ``v_mean = (s_{k+1} - s_k)/h``; restore and redo
    the FMU step with ``(s_k, v_mean)``: the FMU's stroke at ``t+h`` is then exactly the
    host's ``s_{k+1}`` (mass consistent). See :func:`linearised_force` and docs/coupling.md.

``iterated``
    The reference: rollback iteration of the same implicit step to convergence of
    ``v_mean`` (Newton with the FMU's ``C`` when it has one, else secant after a rolled-back
    finite difference). Several FMU steps per host step.

``impulse`` (and ``impulse-momentum``, ``impulse-iterated``)
    The energy-consistent coupling on the FMU's step-mean force ``plunger.FMean`` (impulse
    over the step / h) and ``plunger.dFMean_dv``: the host's momentum takes the FMU's exact
    impulse, its stroke the FMU's straight path ``s_k + v_mean tau``, so the work the host
    gives, ``h FMean v_mean``, is the work the tensioner absorbed. Two FMU steps (predictor,
    corrector); the linearisation's momentum defect is carried into the next step, bounded by
    a passivity budget (``impulse``) or in full (``impulse-momentum``); ``impulse-iterated``
    solves the step exactly (the scheme's reference). See :class:`Impulse`.

``fd3``
    The baseline the issue measured: the stabilised scheme with ``C`` from a rolled-back
    finite difference instead of the FMU's Jacobian: three FMU steps per host step. Used also
    as the development fallback of ``stabilised`` when the FMU lacks the Jacobian outputs
    (named ``stabilised-fd`` then, never silently).

The host used by the study and the tests is :class:`MassChainLoad`: a mass on the plunger, the
chain as a tension-only spring pulling the plunger into the housing, a sinusoidal load. Its
step solver :meth:`MassChainLoad.solve_step` takes the FMU force as an affine function of the
step's mean velocity, :class:`LinearisedForce`, which is also what the Exudyn drive turns
into a spring-damper (:meth:`LinearisedForce.spring_damper`).

The step-Jacobian outputs (and FMean's derivatives) read 0 unless the FMU's parameter
``stepJacobian.enabled`` is true: :class:`FmuPort` switches it on when the FMU has it, the
couplings that need no Jacobian switch it off (:meth:`FmuPort.request_step_jacobian`), and a
caller's start value wins. :meth:`FmuPort.admissible_velocity` clamps a path velocity into the
FMU's input range (used by the predictor and corrector steps).

The FMU path: argument, else the environment variable ``HYDRAULIC_TENSIONER_FMU``, else
``target/fmu/HydraulicTensioner.fmu`` under the repository root (:func:`default_fmu_path`).
"""

from __future__ import annotations

import collections
import ctypes
import math
import os
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

__all__ = [
    "FmuStepError", "FmuPort", "default_fmu_path", "LinearisedForce", "linearised_force",
    "MassChainLoad", "StepResult", "Coupling", "Explicit", "Stabilised", "Iterated", "Fd3",
    "Impulse", "ForceDriven",
    "make_coupling", "COUPLINGS", "static_equilibrium",
]

REPO_ROOT = Path(__file__).resolve().parents[2]


def default_fmu_path() -> str:
    """``$HYDRAULIC_TENSIONER_FMU``, else ``<repo>/target/fmu/HydraulicTensioner.fmu``."""
    return os.environ.get("HYDRAULIC_TENSIONER_FMU",
                          str(REPO_ROOT / "target" / "fmu" / "HydraulicTensioner.fmu"))


# --------------------------------------------------------------------------------------------
# The FMU as a port
# --------------------------------------------------------------------------------------------

class FmuStepError(RuntimeError):
    """An FMU call of a communication step returned fmi2Error/fmi2Discard/fmi2Fatal (or a
    non-finite force). Carries the FMU's log messages, the step (t, h) and the inputs (s, v)."""

    def __init__(self, function: str, status: int, t: float, h: float, s: float, v: float,
                 log: Sequence[str]):
        self.function, self.status = function, status
        self.t, self.h, self.s, self.v = t, h, s, v
        self.log = list(log)
        label = {1: "fmi2Warning", 2: "fmi2Discard", 3: "fmi2Error", 4: "fmi2Fatal"}.get(
            status, f"status {status}")
        last = self.log[-1] if self.log else "(the FMU logged nothing)"
        hint = (f"the host's inputs left the model's range or its integrator failed over the "
                f"step: try a communication step of {h / 10:.3g} s (h/10), or the "
                f"'impulse' coupling (an implicit host step on the FMU's step-mean force) "
                f"at this step")
        super().__init__(f"{function} -> {label} at t={t:.9g} s, h={h:.3g} s, "
                         f"plunger.s={s:.6g} m, plunger.v={v:.6g} m/s. FMU: {last}. Hint: {hint}")


_STATUS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]


class FmuPort:
    """The tensioner FMU through FMPy's FMU2Slave (a real importer): one fmi2DoStep per
    communication step.

    ``fmu_seconds`` is the wall time spent inside FMU calls (perf_counter around each call),
    ``steps`` the number of fmi2DoStep calls. The FMU's log messages (all categories, logging
    on) are kept in ``messages`` (the last 200) and printed when ``log`` is true.
    """

    def __init__(self, fmu_path: str | None = None, start_values: dict | None = None,
                 tolerance: float | None = None, instance_name: str = "tensioner",
                 log: bool = False,
                 jacobian_names: tuple[str, str] = ("plunger.dF_ds", "plunger.dF_dv"),
                 step_jacobian: bool | None = None,
                 mean_names: tuple[str, str, str] = ("plunger.FMean", "plunger.dFMean_ds",
                                                     "plunger.dFMean_dv")):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE,
                               fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                               fmi2CallbackLoggerTYPE)
        from fmpy.fmi1 import calloc, free

        self.fmu_path = str(fmu_path or default_fmu_path())
        if not Path(self.fmu_path).is_file():
            raise FileNotFoundError(f"{self.fmu_path} not found (set HYDRAULIC_TENSIONER_FMU "
                                    f"or build it: cargo run --release -p fmu-pack)")
        self.start_values = dict(start_values or {})
        self.tolerance = tolerance
        self.log = log
        self.messages: collections.deque[str] = collections.deque(maxlen=200)
        self.fmu_seconds = 0.0
        self.steps = 0
        self.t = 0.0

        self.model_description = md = read_model_description(self.fmu_path)
        if md.coSimulation is None:
            raise ValueError(f"{self.fmu_path} is not a Co-Simulation FMU")
        self.can_get_set_state = bool(md.coSimulation.canGetAndSetFMUstate)
        self._vars = {v.name: v for v in md.modelVariables}
        self._vr = {v.name: v.valueReference for v in md.modelVariables}
        self._jac_names = jacobian_names
        self._mean_names = mean_names
        # The step-Jacobian outputs (and FMean's derivatives) read 0 unless the FMU's Boolean
        # parameter stepJacobian.enabled is true before fmi2ExitInitializationMode. None:
        # enabled whenever the FMU has that parameter (a coupling that needs no Jacobian turns
        # it off in Coupling.start, see request_step_jacobian); a start value given by the
        # caller always wins.
        self.step_jacobian = step_jacobian
        self._started = False
        self._unzip = extract(self.fmu_path, unzipdir=tempfile.mkdtemp(prefix="tensioner-fmu-"))

        # FMI's logger is printf-like (variadic); a ctypes callback sees only the format
        # (this FMU logs its errors as ("%s", text)). FMPy's C logger proxy formats the
        # message first and then calls ours.
        def logger(_env, instance, status, category, message):
            msg = (message or b"").decode(errors="replace")
            text = (f"[{_STATUS[status] if 0 <= status < 6 else status}] "
                    f"{(category or b'').decode(errors='replace')}: {msg}")
            self.messages.append(text)
            if self.log:
                print(f"{(instance or b'').decode(errors='replace')} {text}")

        self._callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(logger)
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        try:
            from fmpy.logging import addLoggerProxy
            addLoggerProxy(ctypes.byref(self._callbacks))
        except Exception as exc:  # then messages keep their printf format ("%s")
            self.messages.append(f"(no FMPy logger proxy: {exc})")

        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self._unzip,
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=instance_name)
        t0 = time.perf_counter()
        self.fmu.instantiate(callbacks=self._callbacks, loggingOn=True)
        self.fmu_seconds += time.perf_counter() - t0
        # Raw ctypes functions (FMPy's wrappers check the status and raise without context;
        # we check it ourselves to raise FmuStepError with the FMU's message).
        fn = self.fmu._functions
        self._c = self.fmu.component
        self._setReal, self._getReal = fn["fmi2SetReal"], fn["fmi2GetReal"]
        self._doStep = fn["fmi2DoStep"]
        self._setDer = fn["fmi2SetRealInputDerivatives"]
        self._acc_vr = (ctypes.c_uint * 1)(self._vr["plunger.v"])
        self._acc_order = (ctypes.c_int * 1)(1)
        self._acc_val = (ctypes.c_double * 1)()
        self._in_vr = (ctypes.c_uint * 2)(self._vr["plunger.s"], self._vr["plunger.v"])
        self._in_val = (ctypes.c_double * 2)()
        self._F_vr = (ctypes.c_uint * 1)(self._vr["plunger.F"])
        self._F_val = (ctypes.c_double * 1)()
        if self.has_jacobian():
            self._jac_vr = (ctypes.c_uint * 2)(*(self._vr[n] for n in jacobian_names))
            self._jac_val = (ctypes.c_double * 2)()
        if all(n in self._vr for n in mean_names):
            self._mean_vr = (ctypes.c_uint * 3)(*(self._vr[n] for n in mean_names))
            self._mean_val = (ctypes.c_double * 3)()
        # the admissible input range (docs of the FMU: plunger.s in [-0.1, 0.1] m, plunger.v
        # in [-100, 100] m/s, chamber volume V0 - pi r^2 s positive along the held motion)
        self.v_range = self._range("plunger.v", (-100.0, 100.0))
        self.s_range = self._range("plunger.s", (-0.1, 0.1))
        self.clamps = 0
        self._terminated = False

    # -- set-up -------------------------------------------------------------------------------
    def _set_start_value(self, name: str, value) -> None:
        var = self._vars[name]
        vr = [var.valueReference]
        if var.type == "Real":
            self.fmu.setReal(vr, [float(value)])
        elif var.type in ("Integer", "Enumeration"):
            self.fmu.setInteger(vr, [int(value)])
        elif var.type == "Boolean":
            self.fmu.setBoolean(vr, [bool(value)])
        else:
            self.fmu.setString(vr, [str(value)])

    def start(self, t0: float, s0: float, v0: float) -> None:
        """fmi2SetupExperiment(tolerance, t0), the start values, the inputs (s0, v0), enter and
        exit initialization mode."""
        tic = time.perf_counter()
        self.fmu.setupExperiment(tolerance=self.tolerance, startTime=t0)
        for name, value in self.start_values.items():
            self._set_start_value(name, value)
        if (self.JACOBIAN_SWITCH in self._vr and self.JACOBIAN_SWITCH not in self.start_values
                and self.step_jacobian is not False):
            self._set_start_value(self.JACOBIAN_SWITCH, True)
        self._started = True
        self.fmu.setReal([self._vr["plunger.s"], self._vr["plunger.v"]], [s0, v0])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.fmu_seconds += time.perf_counter() - tic
        self.t = t0

    JACOBIAN_SWITCH = "stepJacobian.enabled"

    def request_step_jacobian(self, wanted: bool) -> None:
        """Before :meth:`start`: switch the FMU's step Jacobian on or off (it about doubles a
        step's cost), unless the caller's start values or ``step_jacobian`` decided it."""
        if not self._started and self.step_jacobian is None:
            self.step_jacobian = bool(wanted)

    def step_jacobian_enabled(self) -> bool:
        """Whether the step-Jacobian outputs are computed (they read 0 otherwise)."""
        if self.JACOBIAN_SWITCH not in self._vr:   # an FMU without the switch: always on
            return True
        if self.JACOBIAN_SWITCH in self.start_values:
            return bool(self.start_values[self.JACOBIAN_SWITCH])
        return self.step_jacobian is not False

    def _range(self, name: str, default: tuple[float, float]) -> tuple[float, float]:
        var = self._vars.get(name)
        lo = getattr(var, "min", None) if var is not None else None
        hi = getattr(var, "max", None) if var is not None else None
        return (float(lo) if lo not in (None, "") else default[0],
                float(hi) if hi not in (None, "") else default[1])

    def parameter(self, name: str) -> float:
        """A parameter's value: the caller's start value, else the model description's."""
        if name in self.start_values:
            return float(self.start_values[name])
        return float(self._vars[name].start)

    def crush_stroke(self) -> float:
        """The stroke at which the chamber volume V0 - pi r^2 s reaches zero (m)."""
        return self.parameter("chamber.V0") / (math.pi * self.parameter("plunger.r") ** 2)

    def admissible_velocity(self, s: float, v: float, h: float,
                            volume_margin: float = 0.05, v_margin: float = 0.99) -> float:
        """``v`` clamped so that the held motion s + v tau over [0, h] stays in the FMU's
        admissible range: |v| <= 0.99 * 100 m/s, the stroke within [-0.098, 0.098] m and short
        of the crush stroke by ``volume_margin`` of V0 (the chamber keeps 5 % of its volume at
        s = 0). Counts the clamps in ``clamps``."""
        lo, hi = self.v_range[0] * v_margin, self.v_range[1] * v_margin
        ds = 0.01 * (self.s_range[1] - self.s_range[0])   # off the range's ends by 1 %
        s_hi = min(self.s_range[1] - ds, (1.0 - volume_margin) * self.crush_stroke())
        s_lo = self.s_range[0] + ds
        hi = min(hi, (s_hi - s) / h)
        lo = max(lo, (s_lo - s) / h)
        if v > hi or v < lo:
            self.clamps += 1
            return hi if v > hi else lo
        return v

    # -- stepping -----------------------------------------------------------------------------
    def step(self, t: float, h: float, s: float, v: float, a: float | None = None) -> float:
        """Set plunger.s/plunger.v, fmi2DoStep(t, h); return plunger.F at t+h.

        With ``a`` (m/s^2) also d(plunger.v)/dt by fmi2SetRealInputDerivatives: the FMU's
        stroke over the step is then s + v tau + a tau^2/2 (for this one step)."""
        self._in_val[0] = s
        self._in_val[1] = v
        tic = time.perf_counter()
        st = self._setReal(self._c, self._in_vr, 2, self._in_val)
        if st > 1:
            self.fmu_seconds += time.perf_counter() - tic
            raise FmuStepError("fmi2SetReal", st, t, h, s, v, self.messages)
        if a is not None:
            self._acc_val[0] = a
            st = self._setDer(self._c, self._acc_vr, 1, self._acc_order, self._acc_val)
            if st > 1:
                self.fmu_seconds += time.perf_counter() - tic
                raise FmuStepError("fmi2SetRealInputDerivatives", st, t, h, s, v,
                                   self.messages)
        st = self._doStep(self._c, t, h, 1)
        self.steps += 1
        if st > 1:
            self.fmu_seconds += time.perf_counter() - tic
            raise FmuStepError("fmi2DoStep", st, t, h, s, v, self.messages)
        self._getReal(self._c, self._F_vr, 1, self._F_val)
        self.fmu_seconds += time.perf_counter() - tic
        F = self._F_val[0]
        if not math.isfinite(F):
            raise FmuStepError("fmi2GetReal(plunger.F)", 3, t, h, s, v,
                               list(self.messages) + [f"plunger.F = {F}"])
        self.t = t + h
        return F

    FORCE_DRIVEN = ("plunger.FExt", "plunger.dFExt_ds", "plunger.dFExt_dv")
    FORCE_DRIVEN_OUT = ("plunger.stroke", "plunger.velocity", "plunger.F", "plunger.FMax",
                        "plunger.FMean")

    def has_force_driven(self) -> bool:
        """Whether the FMU can move the plunger itself (``plunger.forceDriven``)."""
        return all(n in self._vr for n in self.FORCE_DRIVEN + ("plunger.forceDriven",))

    def step_force(self, t: float, h: float, f: float, df_ds: float, df_dv: float = 0.0,
                   rate: float = 0.0) -> tuple[float, float, float, float, float]:
        """Force-driven step (``plunger.forceDriven`` true): set the host's force on the plunger
        ``plunger.FExt = f`` with its slopes ``plunger.dFExt_ds``, ``plunger.dFExt_dv`` and its
        time rate (fmi2SetRealInputDerivatives), fmi2DoStep(t, h); return the FMU's stroke,
        velocity, force, largest force and mean force of the step."""
        if not hasattr(self, "_fd_vr"):
            self._fd_vr = (ctypes.c_uint * 3)(*(self._vr[n] for n in self.FORCE_DRIVEN))
            self._fd_val = (ctypes.c_double * 3)()
            self._fd_rate_vr = (ctypes.c_uint * 1)(self._vr["plunger.FExt"])
            self._fd_out_vr = (ctypes.c_uint * 5)(*(self._vr[n] for n in self.FORCE_DRIVEN_OUT))
            self._fd_out = (ctypes.c_double * 5)()
        self._fd_val[0], self._fd_val[1], self._fd_val[2] = f, df_ds, df_dv
        self._acc_val[0] = rate
        tic = time.perf_counter()
        try:
            st = self._setReal(self._c, self._fd_vr, 3, self._fd_val)
            if st > 1:
                raise FmuStepError("fmi2SetReal", st, t, h, math.nan, math.nan, self.messages)
            st = self._setDer(self._c, self._fd_rate_vr, 1, self._acc_order, self._acc_val)
            if st > 1:
                raise FmuStepError("fmi2SetRealInputDerivatives", st, t, h, math.nan, math.nan,
                                   self.messages)
            st = self._doStep(self._c, t, h, 1)
            self.steps += 1
            if st > 1:
                raise FmuStepError("fmi2DoStep", st, t, h, math.nan, math.nan, self.messages)
            self._getReal(self._c, self._fd_out_vr, 5, self._fd_out)
        finally:
            self.fmu_seconds += time.perf_counter() - tic
        out = tuple(self._fd_out)
        if not all(math.isfinite(x) for x in out):
            raise FmuStepError("fmi2GetReal", 3, t, h, out[0], out[1],
                               list(self.messages) + [f"outputs {out}"])
        self.t = t + h
        return out

    def get(self, *names: str) -> list[float]:
        """Real variables by name (value references from the model description)."""
        tic = time.perf_counter()
        out = self.fmu.getReal([self._vr[n] for n in names])
        self.fmu_seconds += time.perf_counter() - tic
        return out

    def has_jacobian(self) -> bool:
        """True when the FMU has the interface-Jacobian outputs (plunger.dF_ds, plunger.dF_dv)."""
        return all(n in self._vr for n in self._jac_names)

    def jacobian(self) -> tuple[float, float]:
        """(dF/ds, dF/dv) of the last step: d plunger.F(t+h)/d s_k (N/m) and d plunger.F(t+h)/
        d v_k (N.s/m), inputs held as s_k + v_k tau, from the FMU's outputs."""
        if not self.has_jacobian():
            raise RuntimeError(f"{self.fmu_path} has no interface-Jacobian outputs "
                               f"{self._jac_names}; use the 'fd3' coupling (or "
                               f"Stabilised(jacobian='fd'), development only)")
        if not self.step_jacobian_enabled():
            raise RuntimeError(f"{self.fmu_path}: the step Jacobian is off "
                               f"({self.JACOBIAN_SWITCH} = false), its outputs read 0")
        tic = time.perf_counter()
        self._getReal(self._c, self._jac_vr, 2, self._jac_val)
        self.fmu_seconds += time.perf_counter() - tic
        return self._jac_val[0], self._jac_val[1]

    def has_mean(self) -> bool:
        """True when the FMU has the step-mean force and its derivatives (plunger.FMean,
        plunger.dFMean_ds, plunger.dFMean_dv)."""
        return all(n in self._vr for n in self._mean_names)

    def mean(self) -> tuple[float, float, float]:
        """(FMean, dFMean/ds_k, dFMean/dv_k) of the last step: the mean of plunger.F over it
        (its impulse / h, N; inputs held as s_k + v tau) and its derivatives (N/m, N.s/m;
        0 unless the step Jacobian is on)."""
        if not self.has_mean():
            raise RuntimeError(f"{self.fmu_path} has no step-mean force outputs "
                               f"{self._mean_names}; the 'impulse' coupling needs them")
        tic = time.perf_counter()
        self._getReal(self._c, self._mean_vr, 3, self._mean_val)
        self.fmu_seconds += time.perf_counter() - tic
        out = (self._mean_val[0], self._mean_val[1], self._mean_val[2])
        if not math.isfinite(out[0]):
            raise FmuStepError("fmi2GetReal(plunger.FMean)", 3, self.t, 0.0, math.nan, math.nan,
                               list(self.messages) + [f"plunger.FMean = {out[0]}"])
        return out

    # -- rollback -----------------------------------------------------------------------------
    def save(self):
        """fmi2GetFMUstate (with the communication time of the port)."""
        tic = time.perf_counter()
        state = self.fmu.getFMUstate()
        self.fmu_seconds += time.perf_counter() - tic
        return (state, self.t)

    def restore(self, state) -> None:
        """fmi2SetFMUstate: a repeated step then gives bit-identical outputs."""
        tic = time.perf_counter()
        self.fmu.setFMUstate(state[0])
        self.fmu_seconds += time.perf_counter() - tic
        self.t = state[1]

    def free(self, state) -> None:
        """fmi2FreeFMUstate."""
        tic = time.perf_counter()
        self.fmu.freeFMUstate(state[0])
        self.fmu_seconds += time.perf_counter() - tic

    def terminate(self) -> None:
        """fmi2Terminate (when it was initialised without error), fmi2FreeInstance, and the
        extracted FMU is removed."""
        if self._terminated:
            return
        self._terminated = True
        try:
            try:
                self.fmu.terminate()
            except Exception:  # after an fmi2Error the instance may refuse; free it anyway
                pass
            self.fmu.freeInstance()
        finally:
            shutil.rmtree(self._unzip, ignore_errors=True)

    def __enter__(self) -> "FmuPort":
        return self

    def __exit__(self, *exc) -> None:
        self.terminate()


# --------------------------------------------------------------------------------------------
# The linearised force: one definition for the test host and the Exudyn drive
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class LinearisedForce:
    """``plunger.F(t+h)`` as an affine function of the host's step, from a predictor step:

        F(t+h) ~ F1 + K (s_k - s_pred) + C (v_mean - v_pred),   v_mean = (s_{k+1} - s_k) / h

    where ``(s_pred, v_pred)`` were the predictor's inputs, ``F1`` its force, ``K = dF/ds_k``
    and ``C = dF/dv_k`` the FMU's Jacobian of that step (inputs held as s_k + v_k tau). The
    FMU's own stroke at t+h is ``s_k + h v_mean = s_{k+1}``: the corrector step with
    ``(s_k, v_mean)`` is mass consistent.
    """
    F1: float
    K: float
    C: float
    s_pred: float
    v_pred: float
    h: float

    def at_mean_velocity(self, s_k: float, v_mean: float) -> float:
        """The force for a step from s_k with mean velocity v_mean."""
        return self.F1 + self.K * (s_k - self.s_pred) + self.C * (v_mean - self.v_pred)

    def at_end(self, s_k: float, s_next: float) -> float:
        """The force for a step from s_k to s_next (v_mean = (s_next - s_k)/h)."""
        return self.at_mean_velocity(s_k, (s_next - s_k) / self.h)

    def affine_in_v_mean(self, s_k: float) -> tuple[float, float]:
        """(a, c) with F(t+h) ~ a + c v_mean."""
        return self.F1 + self.K * (s_k - self.s_pred) - self.C * self.v_pred, self.C

    def spring_damper(self, s_k: float) -> tuple[float, float, float]:
        """The force as a spring on the step's end stroke, for a host's implicit step (Exudyn):
        ``F(t+h) = offset + stiffness (s_{k+1} - s_ref)``, returned as (stiffness, s_ref,
        offset) with stiffness = C/h (N/m), s_ref = s_k + h v_pred, offset = F1 + K (s_k -
        s_pred). No damping term: the mean velocity of the step *is* the stroke increment
        over h, so the damping C acts as a stiffness C/h on s_{k+1}; that makes it
        independent of the host's velocity update (trapezoidal, generalized-alpha, ...).
        With a trapezoidal host (v_mean = (v_k + v_{k+1})/2) an equivalent damper form is
        ``F1' + (C/2) (v_{k+1} - (2 v_pred - v_k))``."""
        return self.C / self.h, s_k + self.h * self.v_pred, self.F1 + self.K * (s_k - self.s_pred)


def linearised_force(F1: float, K: float, C: float, s_pred: float, v_pred: float,
                     h: float) -> LinearisedForce:
    """The linearised FMU force of a step from the predictor's (F1, K, C) at (s_pred, v_pred);
    see :class:`LinearisedForce`."""
    return LinearisedForce(F1, K, C, s_pred, v_pred, h)


# --------------------------------------------------------------------------------------------
# The test host: a mass on the plunger, a tension-only chain spring, a sinusoidal load
# --------------------------------------------------------------------------------------------

@dataclass
class MassChainLoad:
    """Mass ``m`` on the plunger (arm inertia reduced to it), state (s, v) with s into the
    housing. Forces on the mass along +s: the chain, a tension-only spring that pulls the
    plunger in, ``max(0, preload - k_chain s)`` (preload at s = 0: stretching the chain moves
    the plunger out); the load ``amplitude sin(2 pi f t)``; minus the FMU's force (outward).

    The step is trapezoidal: s_{k+1} = s_k + h v_mean, v_mean = (v_k + v_{k+1})/2,
    m (v_{k+1} - v_k) = h/2 (f_k + f_{k+1}) for chain and load; the FMU's impulse over the
    step is given by the coupling: h/2 (F_k + F(t+h)) with F(t+h) affine in v_mean
    (``fmu_hold=False``), or h F held (``fmu_hold=True``, the explicit loop).
    """
    m: float
    k_chain: float = 2e5
    preload: float = 400.0
    amplitude: float = 300.0
    frequency: float = 150.0
    s: float = 0.0
    v: float = 0.0
    t: float = 0.0

    def chain(self, s: float) -> float:
        return max(0.0, self.preload - self.k_chain * s)

    def chain_stiffness(self, s: float) -> float:
        """d(chain)/ds."""
        return -self.k_chain if self.preload - self.k_chain * s > 0.0 else 0.0

    def load(self, t: float) -> float:
        return self.amplitude * math.sin(2.0 * math.pi * self.frequency * t)

    def load_rate(self, t: float) -> float:
        """d(load)/dt."""
        w = 2.0 * math.pi * self.frequency
        return self.amplitude * w * math.cos(w * t)

    def solve_step(self, h: float, F_k: float, a: float, c: float,
                   fmu_hold: bool = False, extra_impulse: float = 0.0) -> float:
        """The step's mean velocity v_mean with the FMU force at t+h = a + c v_mean (c = 0 for
        a known force). Does not change the state (see :meth:`advance`)."""
        s0, v0, t = self.s, self.v, self.t
        ext0 = self.chain(s0) + self.load(t)
        L1 = self.load(t + h)

        def residual(vm: float) -> tuple[float, float]:
            s1 = s0 + h * vm
            Ff = a + c * vm
            if fmu_hold:
                imp_fmu, dimp = h * Ff, h * c
            else:
                imp_fmu, dimp = 0.5 * h * (F_k + Ff), 0.5 * h * c
            r = 2.0 * self.m * (vm - v0) - 0.5 * h * (ext0 + self.chain(s1) + L1) \
                + imp_fmu - extra_impulse
            dr = 2.0 * self.m - 0.5 * h * h * self.chain_stiffness(s1) + dimp
            return r, dr

        vm = v0
        for _ in range(50):  # piecewise linear and monotone: Newton ends in 1-3 iterations
            r, dr = residual(vm)
            dv = -r / dr
            vm += dv
            if abs(dv) <= 1e-15 * max(1.0, abs(vm)):
                break
        return vm

    # -- the energy-consistent (impulse) step ---------------------------------------------------
    def chain_energy(self, s: float) -> float:
        """The chain spring's potential energy U(s), chain(s) = -dU/ds (J): zero when slack."""
        x = self.preload - self.k_chain * s
        return 0.5 * x * x / self.k_chain if x > 0.0 else 0.0

    def chain_mean(self, s0: float, s1: float) -> float:
        """The chain's mean force over the straight path from s0 to s1,
        (U(s0) - U(s1)) / (s1 - s0): its work h v_mean chain_mean is exactly -dU (a discrete
        gradient; equal to the trapezoid of the end forces while the chain stays taut)."""
        ds = s1 - s0
        if abs(ds) <= 1e-14:
            return self.chain(0.5 * (s0 + s1))
        return (self.chain_energy(s0) - self.chain_energy(s1)) / ds

    def chain_mean_slope(self, s0: float, s1: float) -> float:
        """d chain_mean / d s1."""
        ds = s1 - s0
        if abs(ds) <= 1e-14:
            return 0.5 * self.chain_stiffness(0.5 * (s0 + s1))
        return (self.chain(s1) - self.chain_mean(s0, s1)) / ds

    def load_mean(self, t: float, h: float) -> float:
        """The load's exact mean over [t, t+h]: its work along a straight path is
        h v_mean load_mean."""
        w = 2.0 * math.pi * self.frequency
        return self.amplitude * (math.cos(w * t) - math.cos(w * (t + h))) / (w * h)

    def impulse_residual(self, h: float, vm: float, fmu_mean: float, carry: float = 0.0,
                         load: str = "mean") -> float:
        """Momentum residual of the impulse step: m (v_{k+1} - v_k) - h (chain_mean +
        load_mean - fmu_mean) - carry, with v_{k+1} = 2 vm - v_k (N.s)."""
        s1 = self.s + h * vm
        L = self.load_mean(self.t, h) if load == "mean" else \
            0.5 * (self.load(self.t) + self.load(self.t + h))
        return 2.0 * self.m * (vm - self.v) - h * (self.chain_mean(self.s, s1) + L - fmu_mean) \
            - carry

    def solve_impulse_step(self, h: float, a: float, c: float, carry: float = 0.0,
                           load: str = "mean") -> float:
        """The step's path velocity v_mean of the energy-consistent step

            m (v_{k+1} - v_k) = h (chain_mean(s_k, s_{k+1}) + load_mean - FMean) + carry,
            s_{k+1} = s_k + h v_mean,  v_mean = (v_k + v_{k+1}) / 2,

        with the FMU's step-mean force FMean = a + c v_mean (c = dFMean/dv >= 0). The residual
        is increasing in v_mean (U convex, c >= 0): Newton, safeguarded by bisection."""
        s0 = self.s
        cc = max(c, 0.0)

        def res(vm):
            r = self.impulse_residual(h, vm, a + cc * vm, carry, load)
            dr = 2.0 * self.m - h * h * self.chain_mean_slope(s0, s0 + h * vm) + h * cc
            return r, dr

        vm = self.v
        r, dr = res(vm)
        lo = hi = None
        for _ in range(100):
            if r > 0.0:
                hi = vm if hi is None or vm < hi else hi
            else:
                lo = vm if lo is None or vm > lo else lo
            step = -r / dr
            vn = vm + step
            if lo is not None and hi is not None and not (lo < vn < hi):
                vn = 0.5 * (lo + hi)
            if abs(vn - vm) <= 1e-15 * max(1.0, abs(vm)):
                vm = vn
                break
            vm = vn
            r, dr = res(vm)
        return vm

    def advance(self, h: float, v_mean: float) -> None:
        """Commit the step: s += h v_mean, v = 2 v_mean - v, t += h."""
        self.s += h * v_mean
        self.v = 2.0 * v_mean - self.v
        self.t += h

    def at_rest_residual(self, s: float, F_tensioner: float) -> float:
        """Chain minus tensioner force at stroke s (zero at static equilibrium)."""
        return self.chain(s) - F_tensioner


# --------------------------------------------------------------------------------------------
# Couplings
# --------------------------------------------------------------------------------------------

@dataclass
class StepResult:
    F: float            # the FMU's force at t+h (as stepped, i.e. the committed FMU state)
    fmu_steps: int      # fmi2DoStep calls this host step
    iterations: int = 1
    F_mean: float = math.nan   # the FMU's mean force over the step (impulse couplings)
    F_max: float = math.nan    # the FMU's largest force over the step (plunger.FMax)


class Coupling:
    """A coupling strategy: ``step(port, host, h)`` advances both over one host step."""
    name = "coupling"
    needs_jacobian = False   # the FMU's step Jacobian (stepJacobian.enabled) is switched on

    def __init__(self) -> None:
        self.F = math.nan  # the FMU's force at the host's current time

    def start(self, port: FmuPort, host: MassChainLoad) -> None:
        port.request_step_jacobian(self.needs_jacobian)
        port.start(host.t, host.s, host.v)
        self.F = port.get("plunger.F")[0]

    def step(self, port: FmuPort, host: MassChainLoad, h: float) -> StepResult:
        raise NotImplementedError


class Explicit(Coupling):
    """The plain loop: FMU step with (s_k, v_k), then the host's step with that force held."""
    name = "explicit"

    def step(self, port, host, h):
        F1 = port.step(host.t, h, host.s, host.v)
        vm = host.solve_step(h, self.F, F1, 0.0, fmu_hold=True)
        host.advance(h, vm)
        self.F = F1
        return StepResult(F1, 1)


def _fd_jacobian(port: FmuPort, state, t: float, h: float, s: float, v: float, F_v: float,
                 rel: float = 1e-6) -> float:
    """dF(t+h)/dv by a rolled-back forward difference (one more FMU step; leaves the FMU at
    the perturbed step, the caller restores). The increment is relative to the step's
    velocity scale with a floor of 1e-6 m/s."""
    dv = rel * max(abs(v), 1.0)
    port.restore(state)
    F_d = port.step(t, h, s, v + dv)
    return (F_d - F_v) / dv


class Stabilised(Coupling):
    """Predictor step with (s_k, v_pred) -> F1, K, C; the host's implicit step with the
    linearised force; restore; corrector step with (s_k, v_mean): two FMU steps per host step.

    ``jacobian='fmu'`` uses the FMU's outputs (raises when absent); ``'fd'`` a rolled-back
    finite difference (development fallback, three FMU steps: that is :class:`Fd3`).
    ``predictor``: 'vmean' (v_pred = the previous step's v_mean: smooth, the trapezoidal
    host's own v_k rings at large steps), 'v' (v_pred = v_k) or 'extrapolate' (v_pred =
    2 v_mean,k-1 - v_mean,k-2). ``defect``: carry the impulse the linearisation
    missed, h/2 (F_corrector - F_linear), into the next step (momentum consistent).
    """
    name = "stabilised"

    def __init__(self, jacobian: str = "fmu", predictor: str = "vmean", defect: bool = True,
                 path: str = "linear"):
        super().__init__()
        if jacobian not in ("fmu", "fd") or path not in ("linear", "quadratic"):
            raise ValueError((jacobian, path))
        self.jacobian, self.predictor, self.defect = jacobian, predictor, defect
        self.path = path
        if jacobian == "fd":
            self.name = "stabilised-fd"
        self.needs_jacobian = jacobian == "fmu"
        self._vm_hist: list[float] = []
        self._carry = 0.0
        self.last_linear: LinearisedForce | None = None

    def start(self, port, host):
        super().start(port, host)
        if self.jacobian == "fmu" and not port.has_jacobian():
            port.jacobian()  # raises with the reason

    def _v_pred(self, host: MassChainLoad) -> float:
        if self.predictor == "extrapolate" and len(self._vm_hist) >= 2:
            return 2.0 * self._vm_hist[-1] - self._vm_hist[-2]
        if self.predictor == "vmean" and self._vm_hist:
            return self._vm_hist[-1]
        return host.v

    def step(self, port, host, h):
        t, s_k = host.t, host.s
        vp = port.admissible_velocity(s_k, self._v_pred(host), h)
        quad = self.path == "quadratic"
        v_k = host.v
        state = port.save()
        try:
            F1 = port.step(t, h, s_k, v_k, 2.0 * (vp - v_k) / h) if quad else \
                port.step(t, h, s_k, vp)
            n = 1
            if self.jacobian == "fmu":
                K, C = port.jacobian()
            else:
                K, C = 0.0, _fd_jacobian(port, state, t, h, s_k, vp, F1)
                n += 1
            lin = linearised_force(F1, K, C, s_k, vp, h)
            self.last_linear = lin
            a, c = lin.affine_in_v_mean(s_k)
            vm = port.admissible_velocity(
                s_k, host.solve_step(h, self.F, a, c, extra_impulse=self._carry), h)
            port.restore(state)
            # s_k + h vm = the host's s_{k+1}; quadratic: also the host's v_{k+1} at t+h
            F = port.step(t, h, s_k, v_k, 2.0 * (vm - v_k) / h) if quad else \
                port.step(t, h, s_k, vm)
            n += 1
        finally:
            port.free(state)
        if self.defect:
            # the momentum the host still owes: h/2 (F_linear - F_corrector) when the step was
            # solved with the linear force; also what a clamped v_mean left out
            ext = host.chain(host.s) + host.load(t) + host.chain(s_k + h * vm) + host.load(t + h)
            self._carry = 0.5 * h * (ext - self.F - F) + self._carry - 2.0 * host.m * (vm - v_k)
        else:
            self._carry = 0.0
        host.advance(h, vm)
        self._vm_hist = (self._vm_hist + [vm])[-2:]
        self.F = F
        return StepResult(F, n)


class Fd3(Stabilised):
    """The issue's baseline: trapezoidal host, dF/dv from a rolled-back finite difference,
    the FMU step redone with the consistent mean velocity: three FMU steps per host step
    (no defect carry, predictor v_k, as measured there)."""
    name = "fd3"

    def __init__(self):
        super().__init__(jacobian="fd", predictor="v", defect=False)
        self.name = "fd3"


class Iterated(Coupling):
    """The reference: the host's trapezoidal step with the FMU's exact force F(t+h; s_k,
    v_mean), solved by rollback iteration on v_mean: Newton with the FMU's C when it has the
    Jacobian outputs, else secant (first slope by a rolled-back finite difference).
    Converged when the stroke change of an iteration is below ``stroke_tol`` (m)."""
    name = "iterated"

    def __init__(self, stroke_tol: float = 1e-13, max_iter: int = 30,
                 use_fmu_jacobian: bool = True, path: str = "linear"):
        super().__init__()
        self.path = path
        self.stroke_tol, self.max_iter = stroke_tol, max_iter
        self.use_fmu_jacobian = use_fmu_jacobian
        self.needs_jacobian = use_fmu_jacobian
        self.max_iterations_seen = 0
        self.unconverged = 0

    def step(self, port, host, h):
        t, s_k = host.t, host.s
        jac = self.use_fmu_jacobian and port.has_jacobian()
        v_k = host.v
        if self.path == "quadratic":
            def fstep(vm: float) -> float:
                return port.step(t, h, s_k, v_k, 2.0 * (vm - v_k) / h)
        else:
            def fstep(vm: float) -> float:
                return port.step(t, h, s_k, vm)
        state = port.save()
        n = 0
        try:
            vm = host.v
            F = fstep(vm)
            n += 1
            if jac:
                C = port.jacobian()[1]
            else:
                dv = 1e-6 * max(abs(vm), 1.0)
                port.restore(state)
                C = (fstep(vm + dv) - F) / dv
                n += 1
            converged = False
            for it in range(self.max_iter):
                # Newton/secant: the host's step with F ~ F + C (v - vm)
                vm_new = host.solve_step(h, self.F, F - C * vm, C)
                if abs(vm_new - vm) * h <= self.stroke_tol:
                    converged = True
                    if vm_new == vm:
                        break
                port.restore(state)
                F_new = fstep(vm_new)
                n += 1
                if jac:
                    C = port.jacobian()[1]
                elif vm_new != vm:
                    C_sec = (F_new - F) / (vm_new - vm)
                    if math.isfinite(C_sec) and C_sec > 0.0:
                        C = C_sec
                vm, F = vm_new, F_new
                if converged:
                    break
            if not converged:
                self.unconverged += 1
        finally:
            port.free(state)
        self.max_iterations_seen = max(self.max_iterations_seen, n)
        host.advance(h, vm)
        self.F = F
        return StepResult(F, n, n)


class Impulse(Coupling):
    """The energy-consistent coupling, with the FMU's step-mean force ``plunger.FMean`` (its
    impulse over the step / h, inputs held as s_k + v tau) and ``plunger.dFMean_dv``:

        m (v_{k+1} - v_k) = h (chain_mean + load_mean - FMean) + carry,
        s_{k+1} = s_k + h v_mean,   v_mean = (v_k + v_{k+1}) / 2,

    ``v_mean`` being the FMU's path velocity: the host's momentum takes the FMU's own impulse,
    its stroke is the FMU's, and the work the host gives, ``h FMean v_mean``, is exactly the
    work the tensioner absorbed over its straight path. With the chain's mean over the same
    path (a discrete gradient of its energy) and the load's exact mean over the step, the
    host's energy change is ``h v_mean (load_mean - FMean)`` plus the work of the carried
    impulses (see ``work_carry``): with the step solved exactly (``iterate``) the interface
    cannot inject energy, whatever the step.

    Two FMU steps: save; predictor with (s_k, v_pred) -> FMean1, D = dFMean/dv; the host's
    step with FMean ~ FMean1 + D (v_mean - v_pred); restore; corrector with (s_k, v_mean).
    The momentum the linearisation missed, h (FMean_lin - FMean_corr), is carried into the
    next step (``defect``). ``passive`` (default): the carried impulse is scaled down so that
    its work in the next step does not exceed the energy the interface has taken out of the
    host so far (``-work_carry``; the passivity budget of a time-domain passivity controller):
    momentum is then exact only while the budget lasts (``momentum_dropped`` sums what was
    not carried, N.s). ``passive=False`` carries it all (momentum exact, energy not bounded:
    ``impulse-momentum``). ``iterate``: Newton on v_mean with the FMU's exact FMean and D,
    bracketed (rolled-back FMU steps to a stroke change below ``stroke_tol``): the reference
    of the scheme, no defect left. The predictor and the corrector velocities are clamped
    into the FMU's admissible range (:meth:`FmuPort.admissible_velocity`); a clamped
    corrector's momentum defect is carried as well. An FMU step whose integrator gives up is
    redone as sub-steps along the same path (``substepped`` counts them).

    Energy bookkeeping (J, since start): ``work_fmu = sum h FMean v_mean`` (absorbed by the
    tensioner), ``work_load = sum h load_mean v_mean``, ``work_carry = sum (carry_in -
    carry_out) v_mean``; ``host_energy(host)`` = kinetic + chain spring energy. Then
    ``host_energy - host_energy_0 = work_load - work_fmu + work_carry`` to rounding.
    """
    name = "impulse"
    needs_jacobian = True

    def __init__(self, predictor: str = "vmean", defect: bool = True, load: str = "mean",
                 iterate: bool = False, stroke_tol: float = 1e-13, max_iter: int = 12,
                 passive: bool = True, substeps: int = 10):
        super().__init__()
        self.passive, self.substeps = passive, substeps
        self.substepped = 0
        self.momentum_dropped = 0.0
        if predictor not in ("vmean", "v", "host-trend") or \
                load not in ("mean", "trapezoid"):
            raise ValueError((predictor, load))
        self.predictor, self.defect, self.load, self.iterate = predictor, defect, load, iterate
        self.stroke_tol, self.max_iter = stroke_tol, max_iter
        if iterate:
            self.name = "impulse-iterated"
        self._vm_prev: float | None = None
        self._vm_prev2: float | None = None
        self._D_prev = 0.0
        self._Fm_prev = math.nan
        self._carry = 0.0
        self.F_mean = math.nan
        self.work_fmu = self.work_load = self.work_carry = 0.0
        self.energy0 = math.nan
        self.unconverged = 0
        self.max_iterations_seen = 0
        self.debug = False

    @staticmethod
    def host_energy(host: MassChainLoad) -> float:
        """Kinetic energy of the mass plus the chain spring's energy (J)."""
        return 0.5 * host.m * host.v * host.v + host.chain_energy(host.s)

    def start(self, port, host):
        if not port.has_mean():
            port.mean()  # raises with the reason
        super().start(port, host)
        if not port.step_jacobian_enabled():
            port.jacobian()  # raises: dFMean_dv would read 0
        self.energy0 = self.host_energy(host)

    def _predict(self, host: MassChainLoad, h: float) -> float:
        """The predictor's path velocity."""
        p = self.predictor
        if p == "v" or self._vm_prev is None:
            return host.v
        if p == "vmean":
            return self._vm_prev
        # 'host-trend': the host's own step with the last step's slope D and its mean force
        # extrapolated in time, 2 F(t_k) - FMean_{k-1}
        Fm = 2.0 * self.F - self._Fm_prev
        return host.solve_impulse_step(h, Fm - self._D_prev * self._vm_prev, self._D_prev,
                                       self._carry, self.load)

    def _fmu_step(self, port: FmuPort, state, t: float, h: float, s: float, v: float):
        """One FMU step along s + v tau -> (F(t+h), FMean, dFMean/dv). When the FMU's
        integrator gives up over the step (its step budget: a stiff check-valve corner), the
        step is redone from ``state`` as ``substeps`` sub-steps along the same path: FMean is
        their mean, dFMean/dv ~ the mean of (dFMean_dv_i + dFMean_ds_i tau_i) (the sub-steps'
        start strokes move with v; the carried-over state's sensitivity is left out)."""
        try:
            F = port.step(t, h, s, v)
            Fm, _, D = port.mean()
            return F, Fm, D, 1
        except FmuStepError as e:
            if e.function != "fmi2DoStep" or not any("integrator steps" in m
                                                     for m in e.log[-1:]) or not self.substeps:
                raise
        self.substepped += 1
        port.restore(state)
        n, dt = self.substeps, h / self.substeps
        Fm = D = 0.0
        for i in range(n):
            F = port.step(t + i * dt, dt, s + v * i * dt, v)
            fm, ds, dv = port.mean()
            Fm += fm / n
            D += (dv + ds * i * dt) / n
        return F, Fm, D, n

    def step(self, port, host, h):
        t, s_k, v_k = host.t, host.s, host.v
        vp = self._predict(host, h)
        vp = port.admissible_velocity(s_k, vp, h)
        state = port.save()
        n = 0
        try:
            F_end, Fm, D, k = self._fmu_step(port, state, t, h, s_k, vp)
            n += k
            v_fmu = vp   # the path velocity the FMU's state was stepped with
            lo = hi = None   # iterate: a bracket of the root, (v, residual) with r < 0 / r > 0
            if self.passive and self._carry != 0.0:
                # the carried impulse may do at most the work the interface has taken out of
                # the host so far (budget = -work_carry >= 0): scale it down
                budget = max(0.0, -self.work_carry)
                vm0 = host.solve_impulse_step(h, Fm - D * v_fmu, D, self._carry, self.load)
                w = self._carry * vm0
                if w > budget:
                    self.momentum_dropped += abs(self._carry) * (1.0 - budget / w)
                    self._carry *= budget / w
            while True:
                vm = host.solve_impulse_step(h, Fm - D * v_fmu, D, self._carry, self.load)
                vm = port.admissible_velocity(s_k, vm, h)
                if self.iterate:
                    if abs(vm - v_fmu) * h <= self.stroke_tol:
                        break    # converged: keep the FMU's path v_fmu (mass consistent)
                    # safeguard: the residual is increasing in v_mean; keep a bracket from the
                    # FMU's exact evaluations, bisect when Newton leaves it (a check-valve
                    # event makes FMean kinked in v_mean)
                    r = host.impulse_residual(h, v_fmu, Fm, self._carry, self.load)
                    if r < 0.0:
                        lo = v_fmu if lo is None else max(lo, v_fmu)
                    else:
                        hi = v_fmu if hi is None else min(hi, v_fmu)
                    if lo is not None and hi is not None:
                        if abs(hi - lo) * h <= self.stroke_tol:
                            break
                        if not (min(lo, hi) < vm < max(lo, hi)):
                            vm = 0.5 * (lo + hi)
                port.restore(state)
                F_end, Fm, D, k = self._fmu_step(port, state, t, h, s_k, vm)
                n += k
                if self.debug:
                    print(f"  it {n}: v {vm!r} FMean {Fm!r} D {D:.6g} r "
                          f"{host.impulse_residual(h, vm, Fm, self._carry, self.load):.3e}")
                v_fmu = vm
                if not self.iterate:
                    break
                if n >= self.max_iter:
                    self.unconverged += 1
                    break
        finally:
            port.free(state)
        vm = v_fmu
        carry_in = self._carry
        # the momentum the host still owes (zero when the step was solved with the FMU's
        # exact FMean at this v_mean): h (chain + load - FMean) + carry - m (v_{k+1} - v_k)
        owed = -host.impulse_residual(h, vm, Fm, carry_in, self.load)
        self._carry = owed if self.defect else 0.0
        L = host.load_mean(t, h) if self.load == "mean" else \
            0.5 * (host.load(t) + host.load(t + h))
        self.work_fmu += h * Fm * vm
        self.work_load += h * L * vm
        self.work_carry += (carry_in - owed) * vm
        host.advance(h, vm)
        self._vm_prev2, self._vm_prev = self._vm_prev, vm
        self._D_prev, self._Fm_prev = D, Fm
        self.F, self.F_mean = F_end, Fm
        self.max_iterations_seen = max(self.max_iterations_seen, n)
        return StepResult(F_end, n, n, Fm)


class ForceDriven(Coupling):
    """The plunger's mass inside the FMU (``plunger.forceDriven = true``, ``plunger.m`` = the
    host's mass): the host keeps only its soft side, the chain and the load, and hands the FMU
    their force on the plunger at the step's start with its linearisation, the chain's slope
    ``plunger.dFExt_ds`` and the load's rate (fmi2SetRealInputDerivatives of
    ``plunger.FExt``). The FMU integrates the mass on its oil column with its own
    error-controlled steps, and returns the stroke and velocity the host takes over. One FMU
    step per host step, no rollback. The host's own state is then the FMU's."""
    name = "force-driven"

    def start(self, port, host):
        if not port.has_force_driven():
            raise ValueError(f"{port.fmu_path} has no force-driven mode (plunger.forceDriven)")
        port.request_step_jacobian(False)
        port.start_values.setdefault("plunger.forceDriven", True)
        port.start_values.setdefault("plunger.m", host.m)
        port.start(host.t, host.s, host.v)
        self.F = port.get("plunger.F")[0]

    def step(self, port, host, h):
        f = host.chain(host.s) + host.load(host.t)
        s, v, F, F_max, F_mean = port.step_force(host.t, h, f, host.chain_stiffness(host.s),
                                                 0.0, host.load_rate(host.t))
        host.s, host.v, host.t = s, v, host.t + h
        self.F = F
        return StepResult(F, 1, F_mean=F_mean, F_max=F_max)


COUPLINGS: dict[str, Callable[[], Coupling]] = {
    "explicit": Explicit,
    "fd3": Fd3,
    "stabilised": Stabilised,
    "stabilised-fd": lambda: Stabilised(jacobian="fd"),
    "iterated": Iterated,
    "impulse": Impulse,
    "impulse-momentum": lambda: Impulse(passive=False),
    "impulse-iterated": lambda: Impulse(iterate=True),
    "impulse-nodefect": lambda: Impulse(defect=False),
    "impulse-host-trend": lambda: Impulse(predictor="host-trend"),
    "impulse-trapezoid-load": lambda: Impulse(load="trapezoid"),
    "force-driven": ForceDriven,
}


def make_coupling(name: str) -> Coupling:
    """A fresh coupling by name: explicit, fd3, stabilised, stabilised-fd, iterated, impulse,
    impulse-iterated (and the variants of :data:`COUPLINGS`)."""
    c = COUPLINGS[name]()
    if isinstance(c, Impulse):
        c.name = name
    return c


# --------------------------------------------------------------------------------------------
# Static equilibrium
# --------------------------------------------------------------------------------------------

def static_equilibrium(fmu_path: str | None, host: MassChainLoad,
                       start_values: dict | None = None, tol: float = 1e-12,
                       tolerance: float | None = None) -> tuple[float, float]:
    """(s_eq, F_eq): the stroke where the chain's force equals the tensioner's at rest (v = 0,
    as initialised: chamber at supply pressure), by secant iteration on a fresh FMU instance
    each time (the FMU's initial state depends on s0). The load is not included (zero at t=0)."""

    def force_at(s: float) -> float:
        port = FmuPort(fmu_path, start_values, tolerance=tolerance, instance_name="equilibrium")
        try:
            port.start(0.0, s, 0.0)
            return port.get("plunger.F")[0]
        finally:
            port.terminate()

    s0, s1 = 0.0, host.preload / host.k_chain * 0.5
    r0 = host.at_rest_residual(s0, force_at(s0))
    r1 = host.at_rest_residual(s1, force_at(s1))
    for _ in range(30):
        s2 = s1 - r1 * (s1 - s0) / (r1 - r0)
        s0, r0 = s1, r1
        s1 = s2
        F1 = force_at(s1)
        r1 = host.at_rest_residual(s1, F1)
        if abs(s1 - s0) < tol:
            return s1, F1
    raise RuntimeError("static equilibrium: no convergence")
