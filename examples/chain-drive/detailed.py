"""The detailed drive on Exudyn: the chain as discrete rollers (rigid bodies) joined by stiff
bushings (the chain's axial stiffness per pitch, EA/p, as spring-dampers between neighbouring
pins), in contact with the sprockets' tooth profiles, the tensioner arm's shoe and the fixed
guide through Exudyn's ObjectContactCurveCircles: one contact object per roller and body (the
fast layout of the notes), switched on only while the roller is near that body (pre-step
function). The crank's rotation is prescribed, the cams turn on revolute joints against the
valve-train torques, the arm on its pivot against the FMU (as in the fast drive).

The polygon effect, the meshing impacts and the transverse vibration of the spans come out of
the contacts and the link masses: nothing of them is imposed.
"""
from __future__ import annotations

import math
import os
import time

import numpy as np

import exudyn as exu
from exudyn.itemInterface import (NodeRigidBody2D, ObjectRigidBody2D, MarkerBodyRigid,
                                  MarkerBodyPosition, MarkerNodeCoordinate, NodePointGround,
                                  ObjectGround, RevoluteJoint2D, CoordinateConstraint,
                                  ObjectConnectorSpringDamper, ObjectContactCurveCircles,
                                  NodeGenericData, LoadTorqueVector, LoadForceVector)

from drive import Drive, Geometry, crank_angle, cam_torque, tangent, arc, rot, pitch_radius
from tensioner_link import TensionerLink

CONTACT_STIFFNESS = float(os.environ.get("CHAIN_DRIVE_CONTACT_K", "1e10"))  # contactModel 1: ~100 N at 17 um for a 2.5 mm roller at 1e10
CONTACT_DAMPING = float(os.environ.get("CHAIN_DRIVE_CONTACT_D", "0"))
# Joint friction of the chain (pin in bush), as a viscous torque on the relative rotation rate
# of neighbouring links, M = -c (w_i - w_{i-1}): zero on a straight span and on a sprocket
# (links turn together), acting where the chain articulates and on the links' zigzag. c = 1e-4
# N m s: the Coulomb joint friction mu T r_pin = 0.1 x 300 N x 1.5 mm = 0.045 N m reached at
# 450 rad/s (a link turning 2 pi/21 while its roller seats, about 0.7 ms); it gives the zigzag
# mode of a span (4 T / p per roller at 300 N, 1.6 kHz) a damping ratio of about 0.8. Applied
# as loads from the step's start (explicit: h c_roller / m = 0.02 at 1.25e-6 s).
JOINT_DAMPING = float(os.environ.get("CHAIN_DRIVE_JOINT_DAMPING", "1e-4"))
# Newton's relative tolerance (Exudyn's default 1e-8): steps failed at 2e-7 after 25
# iterations of the modified Newton (linear convergence near a contact's switch)
NEWTON_RTOL = float(os.environ.get("CHAIN_DRIVE_NEWTON_RTOL", "1e-8"))
# segments per tooth seat (an arc of 140 - 90/z deg): the contact force follows the nearest
# segment's normal, so a roller crossing a vertex turns it by the angle between segments
SEAT_SEGMENTS = int(os.environ.get("CHAIN_DRIVE_NSEAT", "6"))
# the solve runs in chunks of this length; a chunk whose Newton fails is redone with smaller steps
CHUNK = float(os.environ.get("CHAIN_DRIVE_CHUNK", "1e-3"))
RETRY_DIVISIONS = (1, 2, 4, 3, 6, 8)
CONTACT_DAMPING_FACES = float(os.environ.get("CHAIN_DRIVE_CONTACT_D_FACES", str(CONTACT_DAMPING)))


# ------------------------------------------------------------------ geometry of the chain
class Path:
    """The pitch line of the loop at arm rotation phi, as pieces (lines and arcs) in the
    chain's direction of travel, starting at the crank's departure into the slack span."""

    def __init__(self, g: Geometry, phi):
        sp = g.slack_path(phi)
        rs = -g.d.arm.shoe_radius
        self.S = sp["S"]
        segs = []

        def line(a, b):
            segs.append(("L", np.array(a), np.array(b), float(np.linalg.norm(np.array(b) - a))))

        def arcp(c, r, p_in, p_out):
            length, a_in, _ = arc(c, r, p_in, p_out)
            segs.append(("A", np.array(c), r, a_in, length))

        line(sp["p1"], sp["q1"])
        arcp(sp["S"], rs, sp["q1"], sp["q2"])
        line(sp["q2"], sp["p2"])
        arcp(g.A, g.Ra, sp["p2"], g.T5)
        line(g.T5, g.T6)
        arcp(g.B, g.Rb, g.T6, g.T3)
        line(g.T3, g.T4)
        arcp(g.C, g.Rc, g.T4, sp["p1"])
        self.segs = segs
        self.starts = np.cumsum([0.0] + [s[-1] for s in segs])
        self.length = self.starts[-1]

    def point(self, s):
        """(point, unit tangent, piece index) at arc length s (mod length)."""
        s = s % self.length
        i = min(int(np.searchsorted(self.starts, s, side="right") - 1), len(self.segs) - 1)
        seg = self.segs[i]
        u = s - self.starts[i]
        if seg[0] == "L":
            a, b, L = seg[1], seg[2], seg[3]
            t = (b - a) / L
            return a + u * t, t, i
        c, r, a_in = seg[1], seg[2], seg[3]
        ang = a_in + u / r          # r signed: clockwise for the shoe
        p = c + abs(r) * np.array([math.cos(ang), math.sin(ang)])
        t = np.sign(r) * np.array([-math.sin(ang), math.cos(ang)])
        return p, t, i

    def walk(self, n, chord):
        """n points along the path, each at Euclidean distance `chord` from the previous one;
        returns (arc lengths, points, closure gap = arc length of point n - path length)."""
        s = [0.0]
        pts = [self.point(0.0)[0]]
        for _ in range(n):
            p0 = pts[-1]
            lo, hi = s[-1], s[-1] + 1.2 * chord
            for _ in range(50):
                mid = 0.5 * (lo + hi)
                if np.linalg.norm(self.point(mid)[0] - p0) < chord:
                    lo = mid
                else:
                    hi = mid
            s.append(0.5 * (lo + hi))
            pts.append(self.point(s[-1])[0])
        return np.array(s[:-1]), np.array(pts[:-1]), s[-1] - self.length


def installed_chain(drive: Drive, eq: dict):
    """Place the links: the arm angle at which `links` pins, each one stretched pitch
    p (1 + T/EA) apart, close the loop, with T the tension that balances the tensioner's rest
    force about the pivot at that angle (the same static equilibrium as the fast drive, on the
    polygonal chain)."""
    g = Geometry(drive)
    n = eq["links"]
    ch = drive.chain

    def gap(phi):
        lev = g.slack_levers(phi)
        T = -eq["f_rest"] * lev["m_plunger"] / lev["m_chain"]
        return Path(g, phi).walk(n, ch.pitch * (1 + T / ch.EA))[2], T

    a, b = eq["phi0"] - 0.01, eq["phi0"] + 0.01
    ga, gb = gap(a)[0], gap(b)[0]
    for _ in range(40):      # regula falsi / bisection: the gap grows with phi
        m = 0.5 * (a + b)
        gm = gap(m)[0]
        if (gm > 0) == (gb > 0):
            b, gb = m, gm
        else:
            a, ga = m, gm
        if abs(b - a) < 1e-9:
            break
    phi = 0.5 * (a + b)
    T = gap(phi)[1]
    path = Path(g, phi)
    s, pts, gp = path.walk(n, ch.pitch * (1 + T / ch.EA))
    return dict(phi=phi, T0=T, s=s, pts=pts, path=path, closure_gap=gp)


def sprocket_profile(teeth, pitch, roller_d, offset):
    """Tooth profile after ISO 606 (seat radius 0.505 d1 + 0.025 mm... here 0.51 d1, seating
    angle 140 - 90/z deg, tip diameter d + 1.25 p - d1) as segments, counter-clockwise with the
    exterior on the right, seats centred on the pitch polygon's vertices at angles
    offset + k 2pi/z."""
    R = pitch_radius(teeth, pitch)
    rs = 0.51 * roller_d
    alpha = math.radians(140.0 - 90.0 / teeth)
    Ra = R + 0.625 * pitch - 0.5 * roller_d
    w = 2 * math.pi / teeth
    pts = []
    nseat = SEAT_SEGMENTS
    for k in range(teeth):
        b = offset + k * w
        pts.append(Ra * np.array([math.cos(b - 0.5 * w), math.sin(b - 0.5 * w)]))
        c = R * np.array([math.cos(b), math.sin(b)])
        for j in range(nseat + 1):
            a = b + math.pi + 0.5 * alpha - alpha * j / nseat
            pts.append(c + rs * np.array([math.cos(a), math.sin(a)]))
    pts.append(pts[0])
    return np.array([[*pts[i], *pts[i + 1]] for i in range(len(pts) - 1)])


class DetailedDrive:
    COLUMNS = ["t", "crank_angle", "crank_speed", "camA_angle", "camA_speed", "camB_angle",
               "camB_speed", "arm_angle", "arm_speed", "tight_tension", "top_tension",
               "slack_tension", "shoe_tension", "slack_tension_2", "tensioner_force", "stroke",
               "stroke_rate", "chamber_p", "ball_lift", "chain_speed", "m_chain", "m_plunger",
               "theta", "Lt", "L", "active_contacts"]

    def __init__(self, drive: Drive, eq: dict, link: TensionerLink, record_every: int = 1):
        self.d, self.eq, self.link = drive, eq, link
        self.g = Geometry(drive)
        self.record_every = record_every
        self.rows = []
        self.chain0 = installed_chain(drive, eq)
        self._build()

    def _build(self):
        d, g, ch = self.d, self.g, self.d.chain
        inst = self.chain0
        phi0 = inst["phi"]
        self.phi0 = phi0
        self.SC = exu.SystemContainer()
        self.mbs = mbs = self.SC.AddSystem()
        ground = mbs.AddObject(ObjectGround())
        gnode = mbs.AddNode(NodePointGround())
        w0 = d.loads.rpm * math.pi / 30.0
        r_roll = 0.5 * ch.roller_diameter
        n = len(inst["pts"])
        self.n = n
        # ---- sprockets: profile offsets put a seat under a pin of the wrap
        pts = inst["pts"]
        self.sprockets = {}
        for key, sp, R, omega in (("crank", d.crank, g.Rc, w0), ("A", d.cam_a, g.Ra, 0.5 * w0),
                                  ("B", d.cam_b, g.Rb, 0.5 * w0)):
            c = np.array([sp.x, sp.y])
            dist = np.linalg.norm(pts - c, axis=1)
            i = int(np.argmin(np.abs(dist - R)))
            off = math.atan2(pts[i][1] - c[1], pts[i][0] - c[0])
            nd = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[sp.x, sp.y, 0.0],
                                             initialVelocities=[0, 0, omega]))
            inertia = sp.inertia if key != "crank" else 1e-3
            b = mbs.AddObject(ObjectRigidBody2D(nodeNumber=nd, mass=1.0, inertia=inertia))
            if key == "crank":
                for coord in (0, 1):
                    mbs.AddObject(CoordinateConstraint(markerNumbers=[
                        mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0)),
                        mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nd, coordinate=coord))]))
                loads = d.loads
                mbs.AddObject(CoordinateConstraint(markerNumbers=[
                    mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0)),
                    mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nd, coordinate=2))],
                    offsetUserFunction=lambda mbs, t, item, off: crank_angle(t, loads)[0]))
            else:
                mg = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[sp.x, sp.y, 0]))
                mb = mbs.AddMarker(MarkerBodyRigid(bodyNumber=b, localPosition=[0, 0, 0]))
                mbs.AddObject(RevoluteJoint2D(markerNumbers=[mg, mb]))
            mk = mbs.AddMarker(MarkerBodyRigid(bodyNumber=b, localPosition=[0, 0, 0]))
            load = None
            if key != "crank":
                load = mbs.AddLoad(LoadTorqueVector(markerNumber=mk, loadVector=[0, 0, 0]))
            prof = sprocket_profile(sp.teeth, ch.pitch, ch.roller_diameter, off)
            self.sprockets[key] = dict(node=nd, body=b, marker=mk, centre=c, R=R, load=load,
                                       profile=prof)
        # ---- arm
        com = g.on_arm(g.com0, phi0)
        nd = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[g.com0[0], g.com0[1], 0.0],
                                         initialCoordinates=[com[0] - g.com0[0], com[1] - g.com0[1], phi0]))
        self.arm_node = nd
        self.arm_body = ab = mbs.AddObject(ObjectRigidBody2D(nodeNumber=nd, mass=d.arm.mass,
                                                             inertia=g.arm_inertia))
        mg = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[*g.pivot, 0]))
        mb = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ab, localPosition=[*(g.pivot - g.com0), 0]))
        mbs.AddObject(RevoluteJoint2D(markerNumbers=[mg, mb]))
        Q0 = g.on_arm(g.plunger0, phi0)
        self.Q_inst, self.D = Q0, 1.0
        mq = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ab, localPosition=[*(g.plunger0 - g.com0), 0]))
        mh = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ground, localPosition=[*(Q0 + self.D * g.axis), 0]))
        self.spring = mbs.AddObject(ObjectConnectorSpringDamper(markerNumbers=[mh, mq],
                                    referenceLength=self.D, stiffness=0.0, damping=0.0, force=0.0))
        # shoe face (in the arm's body frame = design configuration): arc of radius R_s - r
        a = d.arm
        Rf = a.shoe_radius - r_roll
        S0 = g.shoe_c0
        a_mid = math.atan2(g.n_s[1], g.n_s[0])
        half = a.shoe_half_length / a.shoe_radius
        angs = np.linspace(a_mid - half, a_mid + half, 24)
        fp = [S0 - g.com0 + Rf * np.array([math.cos(t), math.sin(t)]) for t in angs]
        shoe_prof = np.array([[*fp[i], *fp[i + 1]] for i in range(len(fp) - 1)])
        self.arm_marker = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ab, localPosition=[0, 0, 0]))
        # guide (ground): the tight span's line, outward by the roller radius
        p_far = g.T3 + d.guide.end_a * g.u_t - (r_roll + d.guide.offset) * g.n_t
        p_near = g.T3 + d.guide.start_a * g.u_t - (r_roll + d.guide.offset) * g.n_t
        gp = [p_far + (p_near - p_far) * k / 6 for k in range(7)]
        guide_prof = np.array([[*gp[i], *gp[i + 1]] for i in range(6)])
        guide_marker = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0]))
        # ---- rollers
        s_arc, path = inst["s"], inst["path"]
        m_link = ch.link_mass
        J_roll = 0.5 * m_link * r_roll ** 2
        self.roller_nodes, self.roller_markers = [], []
        for i in range(n):
            p, t, piece = path.point(s_arc[i])
            kind = path.segs[piece]
            if kind[0] == "A" and piece != 1:     # on a sprocket: turn with it
                c = kind[1]
                om = w0 if piece == 7 else 0.5 * w0
                v = om * np.array([-(p - c)[1], (p - c)[0]])
            else:
                v = w0 * g.Rc * t
            nd = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[p[0], p[1], 0.0],
                                             initialVelocities=[v[0], v[1], 0.0]))
            b = mbs.AddObject(ObjectRigidBody2D(nodeNumber=nd, mass=m_link, inertia=J_roll))
            self.roller_nodes.append(nd)
            self.roller_markers.append(mbs.AddMarker(MarkerBodyRigid(bodyNumber=b, localPosition=[0, 0, 0])))
        self.roller_loads = [mbs.AddLoad(LoadForceVector(markerNumber=mk, loadVector=[0, 0, 0]))
                             for mk in self.roller_markers]
        k_link = ch.EA / ch.pitch
        c_link = 2 * ch.damping_ratio_link * math.sqrt(k_link * 0.5 * m_link)
        self.k_link, self.c_link = k_link, c_link
        for i in range(n):
            j = (i + 1) % n
            mbs.AddObject(ObjectConnectorSpringDamper(markerNumbers=[self.roller_markers[i], self.roller_markers[j]],
                                                      referenceLength=ch.pitch, stiffness=k_link,
                                                      damping=c_link))
        # ---- contacts: one object per roller and body
        bodies = [("crank", self.sprockets["crank"]["marker"], self.sprockets["crank"]["profile"]),
                  ("A", self.sprockets["A"]["marker"], self.sprockets["A"]["profile"]),
                  ("B", self.sprockets["B"]["marker"], self.sprockets["B"]["profile"]),
                  ("shoe", self.arm_marker, shoe_prof), ("guide", guide_marker, guide_prof)]
        self.contact = np.zeros((len(bodies), n), dtype=int)
        self.active = np.zeros((len(bodies), n), dtype=bool)
        for bi, (name, mk, prof) in enumerate(bodies):
            nseg = len(prof)
            for i in range(n):
                dn = mbs.AddNode(NodeGenericData(initialCoordinates=[-1, 0, 0] * nseg,
                                                 numberOfDataCoordinates=3 * nseg))
                self.contact[bi, i] = mbs.AddObject(ObjectContactCurveCircles(
                    markerNumbers=[mk, self.roller_markers[i]], nodeNumber=dn,
                    circlesRadii=[r_roll], segmentsData=exu.MatrixContainer(prof),
                    contactStiffness=CONTACT_STIFFNESS,
                    contactDamping=CONTACT_DAMPING_FACES if name in ("shoe", "guide") else CONTACT_DAMPING,
                    contactModel=1, activeConnector=False))
        self.body_names = [b[0] for b in bodies]
        mbs.SetPreStepUserFunction(self._prestep)
        mbs.SetPostStepUserFunction(self._poststep)
        mbs.Assemble()
        # index of each roller's x,y in the ODE2 vector
        self.idx = np.array([mbs.GetNodeODE2Index(nd) for nd in self.roller_nodes])
        self.ref = np.array([mbs.GetNodeParameter(nd, "referenceCoordinates")[:2] for nd in self.roller_nodes])
        self._update_contacts(0.0)

    # ------------------------------------------------------------------ per step
    def roller_state(self):
        q = self.mbs.systemData.GetODE2Coordinates()
        v = self.mbs.systemData.GetODE2Coordinates_t()
        q, v = np.asarray(q), np.asarray(v)
        P = self.ref + np.stack([q[self.idx], q[self.idx + 1]], axis=1)
        V = np.stack([v[self.idx], v[self.idx + 1]], axis=1)
        return P, V

    def _update_contacts(self, t):
        """Switch each roller's contact objects on only near their body: sprockets within
        +-4 mm of the pitch circle; the shoe and the guide within 5 mm of their face and along
        their length (+1 pitch)."""
        P, _ = self.roller_state() if t > 0 else (self.chain0["pts"], None)
        g, d = self.g, self.d
        want = np.zeros_like(self.active)
        for bi, key in enumerate(("crank", "A", "B")):
            sp = self.sprockets[key]
            r = np.linalg.norm(P - sp["centre"], axis=1)
            want[bi] = np.abs(r - sp["R"]) < 4e-3
        qa = self.mbs.GetNodeOutput(self.arm_node, exu.OutputVariableType.Coordinates)
        phi = qa[2]
        S = g.on_arm(g.shoe_c0, phi)
        r = np.linalg.norm(P - S, axis=1)
        mid = rot(g.n_s, phi)
        cosang = ((P - S) @ mid) / np.maximum(r, 1e-12)
        half = (d.arm.shoe_half_length + d.chain.pitch) / d.arm.shoe_radius
        want[3] = (np.abs(r - d.arm.shoe_radius) < 5e-3) & (cosang > math.cos(half))
        rel = P - g.T3
        along = rel @ g.u_t
        across = rel @ g.n_t
        want[4] = (np.abs(across) < 5e-3) & (along > d.guide.start_a - d.chain.pitch) & \
                  (along < d.guide.end_a + d.chain.pitch)
        for bi, name in enumerate(self.body_names):
            if name in os.environ.get("CHAIN_DRIVE_NO_CONTACT", "").split(","):
                want[bi] = False
        changed = np.argwhere(want != self.active)
        for bi, i in changed:
            self.mbs.SetObjectParameter(int(self.contact[bi, i]), "activeConnector", bool(want[bi, i]))
        self.active = want
        return P

    def _joint_friction(self, P):
        """Loads of the joint friction (JOINT_DAMPING) from the state at the step's start."""
        _, V = self.roller_state()
        d = np.roll(P, -1, axis=0) - P              # link i: roller i -> i+1
        dv = np.roll(V, -1, axis=0) - V
        L2 = np.sum(d * d, axis=1)
        w = (d[:, 0] * dv[:, 1] - d[:, 1] * dv[:, 0]) / L2     # link rotation rates
        M = -JOINT_DAMPING * (w - np.roll(w, 1))   # joint i (roller i): on link i, -M on link i-1
        Mlink = M - np.roll(M, -1)                  # net torque on link i (joints i and i+1)
        perp = np.stack([-d[:, 1], d[:, 0]], axis=1) / L2[:, None]
        Fb = Mlink[:, None] * perp                  # torque as a couple: +Fb on i+1, -Fb on i
        F = np.roll(Fb, 1, axis=0) - Fb
        self.joint_power = float(np.sum(M * (w - np.roll(w, 1))))
        for ld, f in zip(self.roller_loads, F):
            self.mbs.SetLoadParameter(ld, "loadVector", [float(f[0]), float(f[1]), 0.0])

    def span_tensions(self, P, V):
        """Tensions of the links nearest to the midpoints of the tight, top and the two slack
        strands (either side of the shoe)."""
        dP = np.roll(P, -1, axis=0) - P
        dV = np.roll(V, -1, axis=0) - V
        L = np.linalg.norm(dP, axis=1)
        Ld = np.sum(dP * dV, axis=1) / L
        T = self.k_link * (L - self.d.chain.pitch) + self.c_link * Ld
        mids = P + 0.5 * dP
        g = self.g
        phi = self.mbs.GetNodeOutput(self.arm_node, exu.OutputVariableType.Coordinates)[2]
        sp = g.slack_path(phi)
        probes = [0.5 * (g.T3 + g.T4), 0.5 * (g.T5 + g.T6), 0.5 * (sp["p1"] + sp["q1"]),
                  0.5 * (sp["q2"] + sp["p2"])]
        out = [T[int(np.argmin(np.linalg.norm(mids - pr, axis=1)))] for pr in probes]
        speed = float(np.mean(np.linalg.norm(V, axis=1)))
        return out, speed

    def _prestep(self, mbs, t_end):
        t = self.t_done                 # adaptive steps: the step is [t_done, t_end]
        h = t_end - t
        P = self._update_contacts(t)
        s, v = self.plunger_state()
        if self.nstep % self.record_every == 0 and t > self.t_rec:
            self._record(t, s, v)
            self.t_rec = t
        for key, ph in (("A", 0.0), ("B", self.d.loads.intake_phase)):
            sp = self.sprockets[key]
            th = mbs.GetNodeOutput(sp["node"], exu.OutputVariableType.Coordinates)[2]
            mbs.SetLoadParameter(sp["load"], "loadVector", [0, 0, -cam_torque(th, self.d.loads, ph)])
        if JOINT_DAMPING > 0:
            self._joint_friction(P)
        k, s_ref, F_off = self.link.begin_step(t, h, s, v)
        mbs.SetObjectParameter(self.spring, "stiffness", k)
        mbs.SetObjectParameter(self.spring, "referenceLength", self.D + s_ref)
        mbs.SetObjectParameter(self.spring, "force", F_off)
        self.nstep += 1
        if self.progress and self.nstep % 200 == 0:
            self.progress(self.nstep, self.nsteps)
        return True

    def _poststep(self, mbs, t_end):
        s, v = self.plunger_state()
        self.link.end_step(s, v)
        self.t_done = t_end
        return True

    def plunger_state(self):
        g = self.g
        lp = [*(g.plunger0 - g.com0), 0]
        mq = self.mbs.GetObjectOutputBody(self.arm_body, exu.OutputVariableType.Position, localPosition=lp)
        vq = self.mbs.GetObjectOutputBody(self.arm_body, exu.OutputVariableType.Velocity, localPosition=lp)
        return (-float(np.dot(np.asarray(mq[:2]) - self.Q_inst, g.axis)),
                -float(np.dot(np.asarray(vq[:2]), g.axis)))

    def _record(self, t, s, v):
        mbs = self.mbs
        P, V = self.roller_state()
        (Tt, Ttop, Ts1, Ts2), speed = self.span_tensions(P, V)
        qA = mbs.GetNodeOutput(self.sprockets["A"]["node"], exu.OutputVariableType.Coordinates)[2]
        wA = mbs.GetNodeOutput(self.sprockets["A"]["node"], exu.OutputVariableType.Coordinates_t)[2]
        qB = mbs.GetNodeOutput(self.sprockets["B"]["node"], exu.OutputVariableType.Coordinates)[2]
        wB = mbs.GetNodeOutput(self.sprockets["B"]["node"], exu.OutputVariableType.Coordinates_t)[2]
        qa = mbs.GetNodeOutput(self.arm_node, exu.OutputVariableType.Coordinates)
        va = mbs.GetNodeOutput(self.arm_node, exu.OutputVariableType.Coordinates_t)
        thc, omc = crank_angle(t, self.d.loads)
        lev = self.g.slack_levers(qa[2])
        p, xb = self.link.outputs()
        Tc = self.d.chain.link_mass / self.d.chain.pitch * speed ** 2
        Ts = 0.5 * (Ts1 + Ts2)
        self.rows.append([t, thc, omc, qA, wA, qB, wB, qa[2], va[2], Tt, Ttop, Ts1, max(0.0, Ts - Tc),
                          Ts2, self.link.F, s, v, p, xb, speed, lev["m_chain"], lev["m_plunger"],
                          lev["theta"], lev["Lt"], lev["L"], int(self.active.sum())])

    def _snapshot(self):
        sd, cur = self.mbs.systemData, exu.ConfigurationType.Current
        return dict(q=np.array(sd.GetODE2Coordinates(cur)), v=np.array(sd.GetODE2Coordinates_t(cur)),
                    d=np.array(sd.GetDataCoordinates(cur)), fmu=self.link.port.save(), F=self.link.F,
                    rows=len(self.rows), t_rec=self.t_rec, nstep=self.nstep, active=self.active.copy())

    def _restore(self, snap):
        sd, ini = self.mbs.systemData, exu.ConfigurationType.Initial
        sd.SetODE2Coordinates(snap["q"], ini)
        sd.SetODE2Coordinates_t(snap["v"], ini)
        sd.SetDataCoordinates(snap["d"], ini)
        if self.link._state is not None:         # a step left half done by the failure
            self.link.port.free(self.link._state)
            self.link._state = None
        self.link.port.restore(snap["fmu"])
        self.link.F = snap["F"]
        del self.rows[snap["rows"]:]
        self.t_rec, self.nstep = snap["t_rec"], snap["nstep"]
        for bi, i in np.argwhere(snap["active"] != self.active):
            self.mbs.SetObjectParameter(int(self.contact[bi, i]), "activeConnector", bool(snap["active"][bi, i]))
        self.active = snap["active"].copy()

    def _solve_in_chunks(self, ss, t_end, h):
        """SolveDynamic over chunks of CHUNK seconds, each from the state the last one ended in.
        Exudyn's Newton on the contacts fails now and then at its minimum step (a roller's
        nearest segment switching inside the iteration: the residual stalls); such a chunk is
        rolled back (system, contact data, FMU state, records) and solved again with smaller
        steps (RETRY_DIVISIONS: a different step sequence takes it past the configuration)."""
        t = 0.0
        n_chunk = max(1, int(round(CHUNK / h)))
        while t < t_end - 0.5 * h and self.error is None:
            n = min(n_chunk, int(round((t_end - t) / h)))
            snap = self._snapshot()
            for k, div in enumerate(RETRY_DIVISIONS):
                if k:
                    self._restore(snap)
                    self.chunk_retries += 1
                else:
                    sd, cur, ini = self.mbs.systemData, exu.ConfigurationType.Current, exu.ConfigurationType.Initial
                    sd.SetODE2Coordinates(snap["q"], ini)
                    sd.SetODE2Coordinates_t(snap["v"], ini)
                    sd.SetDataCoordinates(snap["d"], ini)
                self.t_done = t
                ss.timeIntegration.startTime = t
                ss.timeIntegration.endTime = t + n * h
                ss.timeIntegration.numberOfSteps = n * div
                ss.timeIntegration.minimumStepSize = h / div / 64
                try:
                    ok = exu.SolveDynamic(self.mbs, ss, storeSolver=False)
                    err = None if ok is not False else "SolveDynamic returned False"
                except Exception as exc:
                    err = f"{type(exc).__name__} at t = {self.t_done:.6g} s: {str(exc)[-600:]}"
                if err is None:
                    break
            self.link.port.free(snap["fmu"])
            if err is not None:
                self.error = err + (f" (after the chunk from {t:.6g} s was retried with h/"
                                    + ", h/".join(str(x) for x in RETRY_DIVISIONS[1:]) + ")")
                break
            t += n * h
            self.t_done = t

    def run(self, t_end, h, progress=None):
        self.h = h
        self.t_done, self.t_rec = 0.0, -1.0
        self.nstep = 0
        self.nsteps = int(round(t_end / h))
        self.progress = progress if callable(progress) else None
        s, v = self.plunger_state()
        self.link.start(0.0, s, v)
        ss = exu.SimulationSettings()
        n = self.nsteps
        ss.timeIntegration.numberOfSteps = n
        ss.timeIntegration.endTime = n * h
        ss.timeIntegration.verboseMode = 0
        # adaptive: a step whose Newton fails (a contact switching inside it) is repeated with
        # a smaller one; the FMU is rolled back to the step's start (TensionerLink)
        ss.timeIntegration.adaptiveStep = True
        ss.timeIntegration.minimumStepSize = h / 64
        ss.timeIntegration.generalizedAlpha.spectralRadius = float(os.environ.get("CHAIN_DRIVE_RHO", "0.7"))
        ss.timeIntegration.adaptiveStepRecoveryIterations = int(os.environ.get("CHAIN_DRIVE_RECOVERY_IT", "7"))
        ss.timeIntegration.verboseMode = int(os.environ.get("CHAIN_DRIVE_VERBOSE", "0"))
        ss.timeIntegration.newton.useModifiedNewton = True
        ss.timeIntegration.newton.relativeTolerance = NEWTON_RTOL
        # the contacts' active sets (gaps per segment) are updated after Newton: one update per
        # step, no repeated iteration (the area-based contact force is continuous in the gap)
        ss.timeIntegration.discontinuous.maxIterations = int(os.environ.get("CHAIN_DRIVE_DISC_IT", "1"))
        ss.timeIntegration.discontinuous.ignoreMaxIterations = True
        ss.solution.file.write = False
        ss.solution.sensors.writePeriod = 1e9
        ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        t0 = time.perf_counter()
        self.error = None
        self.chunk_retries = 0
        self._solve_in_chunks(ss, t_end, h)
        self.wall = time.perf_counter() - t0
        s, v = self.plunger_state()
        self._record(self.t_done, s, v)     # the end of the last step done (a failed run: before n h)
        return np.array(self.rows)
