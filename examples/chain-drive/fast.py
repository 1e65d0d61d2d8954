"""The fast drive on Exudyn: cam sprockets and the tensioner arm as rigid bodies on revolute
joints, the crank's rotation prescribed, the three spans as tension-only spring-dampers whose
elongation comes from the sprockets' chordal feed (the polygon effect) and, for the slack
span, from the path over the arm's shoe; the tensioner (the FMU) as a spring-damper-and-force
along the plunger axis, updated once per step from the pre-step function.

Force-driven (TensionerLink mode 'force-driven'): the arm's inertia about its pivot, reduced to
the plunger axis (Geometry.plunger_mass), is the FMU's plunger.m; the FMU moves the plunger
under the chain's force reduced to the plunger axis (with its slopes from the span model), and
the arm's angle in Exudyn is prescribed from the FMU's stroke (a CoordinateConstraint on the
arm's rotation whose offset the pre-step function sets; see docs/chain-drive.md).

Chain mass enters as the centrifugal tension m v^2 of the free spans: a running chain presses on
a curved shoe with (T - m v^2)/R per length, so the shoe carries 2 (T - m v^2) sin(wrap/2).
"""
from __future__ import annotations

import math
import time

import numpy as np

import exudyn as exu
from exudyn.itemInterface import (NodeRigidBody2D, ObjectRigidBody2D, MarkerBodyRigid,
                                  MarkerBodyPosition, ObjectGround, RevoluteJoint2D,
                                  ObjectGenericODE2, ObjectConnectorSpringDamper,
                                  NodePointGround, MarkerNodeCoordinate,
                                  ObjectConnectorCoordinate)

from drive import (Drive, Geometry, chordal_feed, crank_angle, cam_torque, rot)
from tensioner_link import TensionerLink


class FastDrive:
    """Build with a Drive, the installed position (from drive.static_equilibrium) and a
    TensionerLink (the FMU port and its coupling); run with run(t_end, h)."""

    def __init__(self, drive: Drive, eq: dict, link: TensionerLink, record_every: int = 1,
                 crank_still: bool = False, substeps: int = 1):
        """crank_still: the crank held at 0 and no cam torques (the static check). substeps:
        force-driven, FMU steps per Exudyn step, the chain's force on the plunger evaluated
        anew before each (the cams moved on with their speeds at the step's start)."""
        self.substeps = substeps
        self.d, self.eq, self.link = drive, eq, link
        self.g = g = Geometry(drive)
        self.crank_still = crank_still
        ch = drive.chain
        self.k = {"tight": ch.EA / g.len_t, "top": ch.EA / g.len_top}
        phi0 = eq["phi0"]
        sp0 = g.slack_path(phi0)
        self.G0 = sp0["G"]
        self.k["slack"] = ch.EA / (sp0["l1"] + sp0["l_shoe"] + sp0["l2"])
        self.e0 = eq["T0"] / np.array([self.k["tight"], self.k["top"], self.k["slack"]])
        self.beta = ch.stiffness_damping
        self.m_per_m = ch.link_mass / ch.pitch
        self.record_every = record_every
        self.rows = []
        # force-driven: the arm's (phi, dphi) are the FMU's (prescribed), not Exudyn's
        self.force_driven = link.mode == "force-driven"
        self._arm = None
        if self.force_driven:
            link.port.start_values.setdefault("plunger.m", g.plunger_mass(phi0))
            self.plunger_mass = float(link.port.start_values["plunger.m"])
            self._arm = self._arm_k = (phi0, 0.0)
            # d(m_chain / l)/dphi, the levers' change, tabulated over the model's range and a
            # margin (pure geometry: three slack paths per point, once, not per step)
            lo, hi = g.arm_range()          # (no inner limit within 0.2 rad: -0.2)
            grid = np.linspace(max(lo, -0.06) - 0.01, hi + 0.01, 241)
            self._dratio = (grid, np.array([g.chain_to_plunger(p)[1] for p in grid]))
        self._build()

    # ---------------------------------------------------------------- model
    def _build(self):
        d, g = self.d, self.g
        self.SC = exu.SystemContainer()
        self.mbs = mbs = self.SC.AddSystem()
        ground = mbs.AddObject(ObjectGround())
        w0 = d.loads.rpm * 2 * math.pi / 60.0 * (0.0 if self.crank_still else 1.0)
        self.nodes = {}
        for key, sp in (("A", d.cam_a), ("B", d.cam_b)):
            n = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[sp.x, sp.y, 0.0],
                                            initialVelocities=[0.0, 0.0, 0.5 * w0]))
            b = mbs.AddObject(ObjectRigidBody2D(nodeNumber=n, mass=1.0, inertia=sp.inertia))
            mg = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[sp.x, sp.y, 0]))
            mb = mbs.AddMarker(MarkerBodyRigid(bodyNumber=b, localPosition=[0, 0, 0]))
            mbs.AddObject(RevoluteJoint2D(markerNumbers=[mg, mb]))
            self.nodes[key] = n
        # the arm, installed at phi0 (reference configuration = design position)
        phi0 = self.eq["phi0"]
        com = g.on_arm(g.com0, phi0)
        n = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[g.com0[0], g.com0[1], 0.0],
                                        initialCoordinates=[com[0] - g.com0[0],
                                                            com[1] - g.com0[1], phi0]))
        self.arm_body = b = mbs.AddObject(ObjectRigidBody2D(nodeNumber=n, mass=d.arm.mass,
                                                            inertia=g.arm_inertia))
        self.nodes["arm"] = n
        # markers in the body frame are given in the reference (design) configuration
        mg = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[*g.pivot, 0]))
        mb = mbs.AddMarker(MarkerBodyRigid(bodyNumber=b, localPosition=[*(g.pivot - g.com0), 0]))
        mbs.AddObject(RevoluteJoint2D(markerNumbers=[mg, mb]))
        if self.force_driven:
            # the arm's angle prescribed from the FMU's stroke: phi_arm - offset = 0, the
            # offset set in the pre-step function once the FMU has stepped
            ng = mbs.AddNode(NodePointGround(referenceCoordinates=[0, 0, 0]))
            m0 = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ng, coordinate=0))
            m1 = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=2))
            self.arm_constraint = mbs.AddObject(ObjectConnectorCoordinate(
                markerNumbers=[m0, m1], offset=phi0))
        # the tensioner: spring along the plunger axis to a far point on it (1 m beyond the arm)
        Q0 = g.on_arm(g.plunger0, phi0)
        self.Q_inst = Q0
        self.D = 1.0
        mq = mbs.AddMarker(MarkerBodyPosition(bodyNumber=b, localPosition=[*(g.plunger0 - g.com0), 0]))
        mh = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ground,
                                              localPosition=[*(Q0 + self.D * g.axis), 0]))
        self.spring = mbs.AddObject(ObjectConnectorSpringDamper(
            markerNumbers=[mh, mq], referenceLength=self.D, stiffness=0.0, damping=0.0,
            force=0.0))
        # the spans and cam torques: one generic ODE2 object over the cams' and the arm's nodes
        nn = [self.nodes["A"], self.nodes["B"], self.nodes["arm"]]
        self.gen = mbs.AddObject(ObjectGenericODE2(nodeNumbers=nn, massMatrix=np.zeros((9, 9)),
                                                   forceUserFunction=self._force_uf))
        mbs.SetPreStepUserFunction(self._prestep)
        mbs.SetPostStepUserFunction(self._poststep)
        mbs.Assemble()

    # ---------------------------------------------------------------- physics
    def crank(self, t):
        if self.crank_still:
            return 0.0, 0.0
        return crank_angle(t, self.d.loads)

    def spans(self, t, q, qt):
        """Span tensions and everything derived, from the generic object's coordinates
        q = [xA, yA, thA, xB, yB, thB, xarm, yarm, phi] (displacements) and velocities."""
        d, g = self.d, self.g
        p = d.chain.pitch
        thc, omc = self.crank(t)
        xc, dxc = chordal_feed(thc, d.crank.teeth, p)
        xa, dxa = chordal_feed(q[2], d.cam_a.teeth, p)
        xb, dxb = chordal_feed(q[5], d.cam_b.teeth, p)
        phi, dphi = (q[8], qt[8]) if self._arm is None else self._arm
        sp = g.slack_path(phi)
        S = sp["S"]
        pull = sp["t2"] - sp["t1"]                     # force on the shoe per unit tension
        dS = np.array([-(S - g.pivot)[1], (S - g.pivot)[0]])   # dS/dphi
        dG = -float(np.dot(pull, dS))
        e = np.array([xc - xb, xb - xa, sp["G"] - self.G0 + xa - xc]) + self.e0
        ed = np.array([dxc * omc - dxb * qt[5], dxb * qt[5] - dxa * qt[2],
                       dG * dphi + dxa * qt[2] - dxc * omc])
        kk = np.array([self.k["tight"], self.k["top"], self.k["slack"]])
        Tel = kk * e
        T = np.where(e > 0.0, np.maximum(0.0, Tel + self.beta * kk * ed), 0.0)
        v_chain = dxc * omc
        Tc = self.m_per_m * v_chain ** 2
        return dict(T=T, e=e, ed=ed, kk=kk, dxa=dxa, dxb=dxb, dxc=dxc, omc=omc, thc=thc,
                    pull=pull, S=S, Tshoe=max(0.0, T[2] - Tc), Tc=Tc, dG=dG, phi=phi, dphi=dphi)

    def cam_torques(self, q):
        if self.crank_still:
            return 0.0, 0.0
        L = self.d.loads
        return cam_torque(q[2], L, 0.0), cam_torque(q[5], L, L.intake_phase)

    def _force_uf(self, mbs, t, itemNumber, q, q_t):
        q = np.asarray(q)
        qt = np.asarray(q_t)
        r = self.spans(t, q, qt)
        T = r["T"]
        L = self.d.loads
        f = np.zeros(9)
        f[2] = (T[1] - T[2]) * r["dxa"] - self.cam_torques(q)[0]
        f[5] = (T[0] - T[1]) * r["dxb"] - self.cam_torques(q)[1]
        F = r["Tshoe"] * r["pull"]
        com = self.g.com0 + q[6:8]
        rr = r["S"] - com
        f[6], f[7] = F[0], F[1]
        f[8] = rr[0] * F[1] - rr[1] * F[0]
        return f

    def arm_state(self):
        mbs = self.mbs
        q = mbs.GetNodeOutput(self.nodes["arm"], exu.OutputVariableType.Coordinates)
        qt = mbs.GetNodeOutput(self.nodes["arm"], exu.OutputVariableType.Coordinates_t)
        return q, qt

    def plunger_state(self):
        """Stroke (into the housing) and its rate of the arm's contact point along the fixed
        plunger axis, measured from the installed position (force-driven: the FMU's own)."""
        if self.force_driven:
            return self.link.s, self.link.v
        g = self.g
        mq = self.mbs.GetObjectOutputBody(self.arm_body, exu.OutputVariableType.Position,
                                          localPosition=[*(g.plunger0 - g.com0), 0])
        vq = self.mbs.GetObjectOutputBody(self.arm_body, exu.OutputVariableType.Velocity,
                                          localPosition=[*(g.plunger0 - g.com0), 0])
        s = -float(np.dot(np.asarray(mq[:2]) - self.Q_inst, g.axis))
        v = -float(np.dot(np.asarray(vq[:2]), g.axis))
        return s, v

    def all_q(self):
        mbs = self.mbs
        q, qt = [], []
        for k in ("A", "B", "arm"):
            q += list(mbs.GetNodeOutput(self.nodes[k], exu.OutputVariableType.Coordinates))
            qt += list(mbs.GetNodeOutput(self.nodes[k], exu.OutputVariableType.Coordinates_t))
        return np.array(q), np.array(qt)

    # ---------------------------------------------------------------- coupling
    def chain_force_on_plunger(self, t, q, qt):
        """The host's force on the plunger (N, into the housing positive) for the force-driven
        FMU: the shoe's moment about the pivot, T_shoe m_chain, reduced to the stroke by
        d stroke / d phi; and its slopes from the span model: by the stroke (the slack span's
        stiffness through dG/dphi, and the levers' change), by the stroke rate (the span
        damper) and by time at a fixed stroke (crank and cam A feeding the span). Zero slopes
        while the span is slack. Returns (f, df_ds, df_dv, rate)."""
        r = self.spans(t, q, qt)
        phi = r["phi"]
        lev = self.g.stroke_lever(phi)
        arm = r["S"] - self.g.pivot
        ratio = (arm[0] * r["pull"][1] - arm[1] * r["pull"][0]) / lev   # m_chain / l
        dratio = float(np.interp(phi, *self._dratio))
        f = r["Tshoe"] * ratio
        if r["Tshoe"] <= 0.0:
            return f, 0.0, 0.0, 0.0
        k = r["kk"][2]
        df_ds = (k * r["dG"] * ratio + r["Tshoe"] * dratio) / lev
        df_dv = self.beta * k * r["dG"] / lev * ratio
        rate = k * (r["dxa"] * qt[2] - r["dxc"] * r["omc"]) * ratio
        return f, df_ds, df_dv, rate

    def _prestep(self, mbs, t_end):
        t = self.t_done                 # the step is [t_done, t_end] (repeated smaller when
        h = t_end - t                   # Newton fails at a span going slack)
        if self.force_driven:           # a repeated step starts again from the arm and the
            self._arm = self._arm_k     # FMU at t
            self.link.roll_back()
        s, v = self.plunger_state()
        if self.nstep % self.record_every == 0 and t > self.t_rec:
            self._record(t, s, v)          # the state at t, the FMU's force at t
            self.t_rec = t
        if self.force_driven:
            q, qt = self.all_q()
            phi0 = self.eq["phi0"]

            def force(tau, s_i, v_i):
                # the chain's force at t + tau: cams moved on with their speeds at t (they
                # are Exudyn's, solved after the FMU's step), the arm at the FMU's (s_i, v_i)
                if tau > 0.0:
                    phi = self.g.arm_angle(s_i, phi0)
                    self._arm = (phi, v_i / self.g.stroke_lever(phi))
                return self.chain_force_on_plunger(t + tau, q + tau * qt, qt)
            s1, v1 = self.link.force_step(t, h, force, self.substeps)
            phi1 = self.g.arm_angle(s1, self.eq["phi0"])
            self._arm = (phi1, v1 / self.g.stroke_lever(phi1))
            mbs.SetObjectParameter(self.arm_constraint, "offset", phi1)
            self.nstep += 1
            return True
        k, s_ref, F_off = self.link.begin_step(t, h, s, v)
        mbs.SetObjectParameter(self.spring, "stiffness", k)
        mbs.SetObjectParameter(self.spring, "referenceLength", self.D + s_ref)
        mbs.SetObjectParameter(self.spring, "force", F_off)
        self.nstep += 1
        return True

    def _poststep(self, mbs, t_end):
        s, v = self.plunger_state()
        self.link.end_step(s, v)
        self._arm_k = self._arm
        self.t_done = t_end
        return True

    def _record(self, t, s, v):
        q, qt = self.all_q()
        r = self.spans(t, q, qt)
        L = self.d.loads
        F = self.link.F
        p, xb = self.link.outputs()
        tauA, tauB = self.cam_torques(q)
        lev = self.g.slack_levers(r["phi"])
        self.rows.append([t, r["thc"], r["omc"], q[2], qt[2], q[5], qt[5], r["phi"], r["dphi"],
                          r["T"][0], r["T"][1], r["T"][2], r["Tshoe"], r["Tc"], F, s, v, p, xb,
                          tauA, tauB, (r["T"][0] - r["T"][2]) * r["dxc"],
                          r["dxc"] * r["omc"], lev["m_chain"], lev["m_plunger"],
                          lev["theta"], lev["Lt"], lev["L"], *r["e"], *r["ed"],
                          *r["kk"], r["dG"] * r["dphi"], self.link.F_max,
                          r["Tshoe"] * lev["m_chain"] / -lev["m_plunger"]])

    COLUMNS = ["t", "crank_angle", "crank_speed", "camA_angle", "camA_speed", "camB_angle",
               "camB_speed", "arm_angle", "arm_speed", "tight_tension", "top_tension",
               "slack_tension", "shoe_tension", "centrifugal_tension", "tensioner_force",
               "stroke", "stroke_rate", "chamber_p", "ball_lift", "camA_torque", "camB_torque",
               "crank_torque", "chain_speed", "m_chain", "m_plunger", "theta", "Lt", "L",
               "e_tight", "e_top", "e_slack", "ed_tight", "ed_top", "ed_slack",
               "k_tight", "k_top", "k_slack", "dG_dt", "tensioner_force_max",
               "chain_force_on_plunger"]

    def run(self, t_end, h, progress=None):
        self.h = h
        self.t_done, self.t_rec = 0.0, -1.0
        self.nstep = 0
        s, v = self.plunger_state()
        self.link.start(0.0, s, v)
        ss = exu.SimulationSettings()
        n = int(round(t_end / h))
        ss.timeIntegration.numberOfSteps = n
        ss.timeIntegration.endTime = n * h
        ss.timeIntegration.verboseMode = 0
        # a step whose Newton fails (a span going slack inside it) is repeated with half the
        # step; TensionerLink rolls the FMU back to the step's start
        ss.timeIntegration.adaptiveStep = True
        ss.timeIntegration.minimumStepSize = h / 64
        ss.timeIntegration.generalizedAlpha.spectralRadius = 0.9
        ss.timeIntegration.newton.useModifiedNewton = True
        ss.solution.file.write = False
        ss.solution.sensors.writePeriod = 1e9
        ss.linearSolver.solverType = exu.LinearSolverType.EXUdense
        if progress:
            self._progress = progress
        t0, c0 = time.perf_counter(), time.process_time()
        exu.SolveDynamic(self.mbs, ss, storeSolver=False)
        self.wall = time.perf_counter() - t0
        self.cpu = time.process_time() - c0     # the process's CPU time: less load-dependent
        s, v = self.plunger_state()
        self._record(n * h, s, v)
        return np.array(self.rows)
