"""The tensioner FMU as an Exudyn force element: coupling.FmuPort (FMPy's FMU2Slave, one
fmi2DoStep per communication step) and the two couplings of coupling.py turned into the
parameters of one Exudyn spring along the plunger axis, F = offset + stiffness (s - s_ref):

explicit    FMU step with the arm's (s_k, v_k) from the pre-step function, its force F(t+h)
            held over the Exudyn step (stiffness 0, offset F).
stabilised  save the FMU state; predictor step with (s_k, v_k) and the FMU's interface
            Jacobian C = dF/dv (plunger.dF_dv; a rolled-back finite difference when the FMU
            has no Jacobian outputs: then the mode is reported as 'stabilised-fd');
            coupling.LinearisedForce.spring_damper gives (C/h, s_ref, offset), so Exudyn's
            implicit step sees the FMU's force as a function of its own end stroke; in the
            post-step function the FMU step is redone from the saved state with the step's
            consistent mean velocity (s_{k+1} - s_k)/h, so the FMU's stroke at t+h is the
            arm's.
force-driven
            the plunger's mass inside the FMU (plunger.forceDriven, plunger.m = the arm's
            inertia reduced to the plunger axis): `force_step` hands the FMU the chain's force
            on the plunger at the step's start with its slopes and rate
            (coupling.FmuPort.step_force), one FMU step, and the host then prescribes the
            arm's angle from the FMU's stroke (fast.FastDrive). No Exudyn spring.
"""
from __future__ import annotations

import coupling

JACOBIAN_SWITCH = "stepJacobian.enabled"
STOP_FRACTION = 0.8        # the plunger's bottom stop, as a fraction of the chamber's empty stroke
STOP_STIFFNESS = 1.0e7     # N/m
MODES = ("explicit", "stabilised", "force-driven")


class TensionerLink:
    def __init__(self, fmu_path=None, mode="stabilised", start_values=None, tolerance=None,
                 rollback=False):
        """rollback: save the FMU state at every step so that a step the host repeats
        (Exudyn's adaptive step after a failed Newton) starts from the same FMU state."""
        self.rollback = rollback
        self.repeated = 0
        if mode not in MODES:
            raise ValueError(f"coupling must be one of {', '.join(MODES)}, not {mode!r}")
        self.port = coupling.FmuPort(fmu_path, start_values=start_values, tolerance=tolerance)
        self.mode = mode
        if mode == "force-driven":
            if not self.port.has_force_driven():
                raise ValueError(f"{self.port.fmu_path} has no force-driven mode "
                                 f"(plunger.forceDriven, plunger.FExt)")
            # the FMU refuses the step Jacobian together with the force-driven mode;
            # plunger.m is set by the host before start (fast.FastDrive: the arm reduced)
            self.port.start_values.setdefault("plunger.forceDriven", True)
            self.port.start_values[JACOBIAN_SWITCH] = False
        # the FMU's plunger state (force-driven: its own; the host's otherwise) and its
        # largest force within the last step (force-driven only)
        self.s, self.v, self.F_max = 0.0, 0.0, float("nan")
        # The FMU's step-Jacobian outputs read 0 unless the Boolean parameter
        # stepJacobian.enabled is set before fmi2ExitInitializationMode (it about doubles a
        # step's cost, so the FMU has it off by default): on for the stabilised coupling, which
        # needs them, off for the explicit one. Without it the stabilised coupling saw C = 0 at
        # every step (all steps 'clamped': the explicit coupling in disguise).
        names = {v.name for v in self.port.model_description.modelVariables}
        if JACOBIAN_SWITCH in names:
            self.port.start_values.setdefault(JACOBIAN_SWITCH, mode == "stabilised")
        self.jacobian = "fmu" if (self.port.has_jacobian()
                                  and self.port.start_values.get(JACOBIAN_SWITCH, True)) else "fd"
        self.name = mode if mode != "stabilised" or self.jacobian == "fmu" else "stabilised-fd"
        self.F = float("nan")
        self._state = None
        self.clamped = 0
        self.substepped = 0
        # The plunger's bottom stop: the FMU's chamber is empty at plunger.s = chamber.V0 /
        # (pi plunger.r^2) (5.0 mm at its start values) and it refuses a negative volume; a
        # real tensioner's plunger bottoms on its housing before that. Stop at 80 % of that
        # stroke (a dead volume of 1 mm of bore), as a one-sided spring of 1e7 N/m (the arm's
        # PA66 compliance at the plunger dominates the steel-on-steel contact). Past it the
        # FMU sees the plunger held on the stop.
        par = {v.name: v.start for v in self.port.model_description.modelVariables}
        par.update(self.port.start_values)
        V0, r = float(par.get("chamber.V0", 3.927e-7)), float(par.get("plunger.r", 0.005))
        self.stop_stroke = STOP_FRACTION * V0 / (3.141592653589793 * r * r)
        self.stop_stiffness = STOP_STIFFNESS
        self.stop_steps = 0
        self.max_stop_depth = 0.0

    def _step(self, t, h, s, v, state):
        """One communication step; when the FMU fails it (its integrator's step budget, e.g.
        a check-valve event storm), the step is redone from `state` as 10 sub-steps with the
        same held inputs s + v tau (the FMU takes variable communication steps)."""
        try:
            return self.port.step(t, h, s, v)
        except coupling.FmuStepError:
            if state is None:
                raise
            self.substepped += 1
            self.port.restore(state)
            n = 10
            for i in range(n):
                F = self.port.step(t + i * h / n, h / n, s + v * i * h / n, v)
            return F

    def start(self, t0, s0, v0):
        self.port.start(t0, s0, v0)
        self.F = self.port.get("plunger.F")[0]
        self.s, self.v = s0, v0

    def rest_force(self):
        return self.port.get("plunger.F")[0]

    def begin_step(self, t, h, s, v):
        """(stiffness N/m, s_ref m, offset N) of the force over the step [t, t+h]: the FMU's
        force and, beyond STOP_STROKE, the plunger's bottom stop (see `stop`)."""
        s_stop = self.stop_stroke
        sf, vf = s, v
        if s >= s_stop:                      # on the stop: the plunger does not move further in
            sf, vf = s_stop, min(v, 0.0)
        elif s + v * h > s_stop:             # reaches it within the step
            vf = (s_stop - s) / h
        self._s_arm = s
        k, s_ref, F_off = self._begin_fmu(t, h, sf, vf)
        if s + v * h > s_stop or s > s_stop:
            # one-sided stop spring k_stop (s_end - s_stop), switched for the whole step from
            # its start and predicted end (one step of lag)
            self.stop_steps += 1
            self.max_stop_depth = max(self.max_stop_depth, s - s_stop)
            F_off += self.stop_stiffness * (s_ref - s_stop)
            k += self.stop_stiffness
        return k, s_ref, F_off

    def roll_back(self):
        """The host repeats a step (adaptive step size after a failed Newton): back to the
        FMU's state at the step's start (a no-op when the last step was ended)."""
        if self._state is not None:
            self.port.restore(self._state)
            self.port.free(self._state)
            self._state = None
            self.repeated += 1
            if self.mode == "force-driven":
                self.s, self.v, self.F, self.F_max = self._sv

    def force_step(self, t, h, force, substeps=1):
        """Force-driven step [t, t+h] from the FMU's own state (s, v) as `substeps` FMU steps:
        before each, force(tau, s, v) -> (f, df_ds, df_dv, rate) gives the host's force on the
        plunger at t + tau for the FMU's state there (N, into the housing positive), its slopes
        (N/m, N s/m) and its rate (N/s); the plunger's bottom stop is added to it as in
        `begin_step`. Returns the FMU's (stroke, velocity) at t+h; F (at t+h) and F_max (the
        largest within the step) are kept. When the FMU fails a step, the whole step is redone
        from the saved state with 10 times the sub-steps."""
        self.roll_back()
        self._sv = (self.s, self.v, self.F, self.F_max)
        if self.rollback:
            self._state = self.port.save()
        try:
            out = self._force_substeps(t, h, force, substeps)
        except coupling.FmuStepError:
            if self._state is None:
                raise
            self.substepped += 1
            self.port.restore(self._state)
            self.s, self.v = self._sv[:2]
            out = self._force_substeps(t, h, force, 10 * substeps)
        self.s, self.v, self.F = out[0], out[1], out[2]
        return self.s, self.v

    def _force_substeps(self, t, h, force, n):
        s_stop, hn = self.stop_stroke, h / n
        s_i, v_i, F_max = self.s, self.v, -float("inf")
        for i in range(n):
            f, df_ds, df_dv, rate = force(i * hn, s_i, v_i)
            if s_i + max(v_i, 0.0) * hn > s_stop:     # on the stop or reaching it
                self.stop_steps += 1
                self.max_stop_depth = max(self.max_stop_depth, s_i - s_stop)
                f -= self.stop_stiffness * (s_i - s_stop)
                df_ds -= self.stop_stiffness
            out = self.port.step_force(t + i * hn, hn, f, df_ds, df_dv, rate)
            s_i, v_i, F_max = out[0], out[1], max(F_max, out[3])
        self.F_max = F_max
        return out

    def _begin_fmu(self, t, h, s, v):
        self.roll_back()
        self._t, self._h, self._s = t, h, s
        if self.rollback or self.mode == "stabilised":
            self._state = self.port.save()
        st = self._state
        if self.mode == "explicit":
            self.F = self._step(t, h, s, v, st)
            return 0.0, 0.0, self.F
        F1 = self._step(t, h, s, v, st)
        if self.jacobian == "fmu":
            K, C = self.port.jacobian()
        else:
            try:
                K, C = 0.0, coupling._fd_jacobian(self.port, st, t, h, s, v, F1)
            except coupling.FmuStepError:
                K, C = 0.0, 0.0
        if not C > 0.0:          # a negative slope (check-valve events) would be fed to the
            self.clamped += 1    # implicit step as a negative stiffness: hold the force instead
            C = 0.0
        lin = coupling.linearised_force(F1, K, C, s, v, h)
        self.last_linear = lin
        return lin.spring_damper(s)

    def end_step(self, s_next, v_next):
        s_next = min(s_next, self.stop_stroke)
        if self._state is None:
            return
        if self.mode != "stabilised":
            self.port.free(self._state)
            self._state = None
            return
        vm = (s_next - self._s) / self._h
        try:
            self.port.restore(self._state)
            self.F = self._step(self._t, self._h, self._s, vm, self._state)
        finally:
            self.port.free(self._state)
            self._state = None

    def outputs(self):
        """(chamber.p, checkValve.x) after the last step."""
        p, x = self.port.get("chamber.p", "checkValve.x")
        return p, x

    def terminate(self):
        self.port.terminate()
