"""The one description of the timing drive: a four-cylinder DOHC engine, an 8 mm roller chain,
a fixed guide on the tight side and a pivoted tensioner arm, pushed by the hydraulic tensioner
(the FMU), on the slack side. Every number is argued in docs/chain-drive.md ("The drive").

Coordinates: x to the right, y up, viewed from the front of the engine; angles counter-clockwise
positive. All sprockets turn counter-clockwise, so the chain runs

    crank -> slack span (right, up) -> cam A (exhaust) -> top span -> cam B (intake)
          -> tight span (left, down) -> crank

The crank pulls the left span onto itself: that span is tight and runs along the fixed guide;
the right span leaves the crank: it is slack and runs over the tensioner arm's shoe.

`Drive` is plain data (json in and out); the functions below it are the geometry both levels
of the model share: pitch radii, tangents, the chain path, the arm's levers, Eq. (21).
"""
from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Chain:
    pitch: float = 8.0e-3            # m, ISO 606 05B (8 mm pitch class)
    roller_diameter: float = 5.0e-3  # m, ISO 606 05B d1
    link_mass: float = 1.44e-3       # kg per pitch: 0.18 kg/m (05B catalogue) x 8 mm
    EA: float = 7.4e5                # N, axial stiffness of the chain (docs: plates x pin-bush compliance)
    damping_ratio_link: float = 0.02  # of one link's axial mode (internal, detailed drive)
    stiffness_damping: float = 2.0e-6  # s, span damping c = beta * k (fast drive)
    breaking_load: float = 4.4e3     # N, ISO 606 05B minimum tensile strength
    allowable_tension: float = 1.5e3  # N, fatigue allowance (about 1/3 of the breaking load)
    links: int = 0                   # links in the loop; 0: the even number nearest the design path


@dataclass
class Sprocket:
    name: str
    teeth: int
    x: float
    y: float
    inertia: float                   # kg m2 about its axis (with the shaft when it is a cam)


@dataclass
class Arm:
    # Geometry relative to the slack span's straight line (from the crank's tangent point T1 to
    # cam A's tangent point T2): a = distance along it from T1, d = distance inward (towards the
    # drive's centre), at the design position.
    pivot_a: float = 0.060           # m
    pivot_d: float = -0.012          # m (outward of the chain line)
    shoe_radius: float = 0.30        # m, radius of the shoe's running face
    shoe_a: float = 0.175            # m, where the shoe's face is deepest
    shoe_depth: float = 0.025        # m, how far the face pushes the span inward at the design position
    shoe_half_length: float = 0.085  # m, half length of the running face (detailed drive contact)
    plunger_a: float = 0.170         # m, plunger contact point on the arm
    plunger_d: float = -0.008        # m
    mass: float = 0.10               # kg (glass-filled PA66 arm with steel insert)
    length: float = 0.20             # m, for the inertia m l^2 / 12 about the centre of mass
    com_a: float = 0.150             # m


@dataclass
class Guide:
    start_a: float = 0.05            # m, along the tight span from cam B's tangent point
    end_a: float = 0.27              # m
    offset: float = 0.0              # m, face offset outward of the straight span


@dataclass
class Loads:
    rpm: float = 3000.0
    crank_fluctuation: float = 0.02  # eps in omega = omega0 (1 + eps sin 2 theta)
    cam_mean_torque: float = 1.0     # N m per camshaft (friction)
    cam_torque_4: float = 8.0        # N m, 4th cam order (4 lobes per cam revolution)
    cam_torque_8: float = 2.5        # N m, 8th cam order
    cam_phase_8: float = 0.6         # rad, of the 8th order against the 4th
    intake_phase: float = math.radians(80.0)  # rad of the 4th order: cam B against cam A


@dataclass
class Tensioner:
    axis_angle_deg: float = 0.0      # plunger axis against the arm's normal at the contact
    start_values: dict = field(default_factory=dict)   # FMU start values (default: the FMU's)


@dataclass
class Drive:
    chain: Chain = field(default_factory=Chain)
    crank: Sprocket = field(default_factory=lambda: Sprocket("crank", 21, 0.0, 0.0, 0.0))
    cam_a: Sprocket = field(default_factory=lambda: Sprocket("cam A (exhaust)", 42, 0.070, 0.340, 2.4e-3))
    cam_b: Sprocket = field(default_factory=lambda: Sprocket("cam B (intake)", 42, -0.070, 0.340, 2.4e-3))
    arm: Arm = field(default_factory=Arm)
    guide: Guide = field(default_factory=Guide)
    loads: Loads = field(default_factory=Loads)
    tensioner: Tensioner = field(default_factory=Tensioner)

    def to_dict(self):
        return dataclasses.asdict(self)

    def to_json(self, path=None):
        s = json.dumps(self.to_dict(), indent=1)
        if path:
            with open(path, "w") as f:
                f.write(s + "\n")
        return s

    @staticmethod
    def from_dict(d):
        d = dict(d)
        kw = {}
        for k, cls in (("chain", Chain), ("arm", Arm), ("guide", Guide), ("loads", Loads),
                       ("tensioner", Tensioner)):
            if k in d:
                kw[k] = cls(**d[k])
        for k in ("crank", "cam_a", "cam_b"):
            if k in d:
                kw[k] = Sprocket(**d[k])
        return Drive(**kw)

    @staticmethod
    def from_json(path):
        with open(path) as f:
            return Drive.from_dict(json.load(f))


# ----------------------------------------------------------------------------- geometry

def pitch_radius(teeth, pitch):
    return pitch / (2.0 * math.sin(math.pi / teeth))


def rot(v, a):
    c, s = math.cos(a), math.sin(a)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def tangent(ci, ri, cj, rj):
    """The straight run of a chain leaving circle i (centre ci, signed radius ri: > 0 when the
    chain wraps it counter-clockwise) towards circle j: (tangent point on i, on j, unit
    direction, length)."""
    D = np.asarray(cj, float) - np.asarray(ci, float)
    d = math.hypot(D[0], D[1])
    # clamped: when the circles overlap (the shoe's circle reaching a sprocket's at an arm
    # rotation far beyond the installed one) the run goes on with a zero-length run
    tau = math.atan2(D[1], D[0]) - math.asin(max(-1.0, min(1.0, (rj - ri) / d)))
    t = np.array([math.cos(tau), math.sin(tau)])
    nl = np.array([-t[1], t[0]])
    return ci - ri * nl, cj - rj * nl, t, math.sqrt(max(0.0, d * d - (rj - ri) ** 2))


def arc(c, r, p_in, p_out):
    """Length of chain on circle (centre c, signed radius r) from arrival p_in to departure p_out."""
    a_in = math.atan2(p_in[1] - c[1], p_in[0] - c[0])
    a_out = math.atan2(p_out[1] - c[1], p_out[0] - c[0])
    if r > 0:
        da = (a_out - a_in) % (2 * math.pi)
    else:
        da = -((a_in - a_out) % (2 * math.pi))
    return r * da, a_in, a_out


class Geometry:
    """Derived layout: radii, the straight slack and tight spans, the arm in the ground frame at
    a given arm rotation phi (rad, counter-clockwise, 0 = design position)."""

    def __init__(self, drive: Drive):
        self.d = drive
        p = drive.chain.pitch
        self.Rc = pitch_radius(drive.crank.teeth, p)
        self.Ra = pitch_radius(drive.cam_a.teeth, p)
        self.Rb = pitch_radius(drive.cam_b.teeth, p)
        self.C = np.array([drive.crank.x, drive.crank.y])
        self.A = np.array([drive.cam_a.x, drive.cam_a.y])
        self.B = np.array([drive.cam_b.x, drive.cam_b.y])
        # straight slack span, crank -> cam A, and its inward normal
        self.T1, self.T2, self.u_s, self.len_s0 = tangent(self.C, self.Rc, self.A, self.Ra)
        self.n_s = np.array([-self.u_s[1], self.u_s[0]])      # left of travel = inward
        # tight span, cam B -> crank
        self.T3, self.T4, self.u_t, self.len_t = tangent(self.B, self.Rb, self.C, self.Rc)
        self.n_t = np.array([-self.u_t[1], self.u_t[0]])
        # top span, cam A -> cam B
        self.T5, self.T6, self.u_top, self.len_top = tangent(self.A, self.Ra, self.B, self.Rb)
        a = drive.arm
        sp = lambda aa, dd: self.T1 + aa * self.u_s + dd * self.n_s
        self.pivot = sp(a.pivot_a, a.pivot_d)
        # the shoe circle: the chain wraps it clockwise (signed radius < 0), centre outward
        self.shoe_c0 = sp(a.shoe_a, a.shoe_depth - a.shoe_radius)
        self.plunger0 = sp(a.plunger_a, a.plunger_d)
        self.com0 = sp(a.com_a, 0.5 * (a.pivot_d + a.plunger_d))
        # plunger axis: outward force on the arm, a = unit vector from the housing to the arm
        ang = math.radians(drive.tensioner.axis_angle_deg)
        self.axis = rot(self.n_s, ang)
        self.arm_inertia = a.mass * a.length ** 2 / 12.0     # about the centre of mass
        # about the pivot (Steiner): the arm's inertia the chain and the plunger turn
        self.arm_inertia_pivot = self.arm_inertia + a.mass * float(np.sum((self.com0 - self.pivot) ** 2))

    def on_arm(self, p0, phi):
        return self.pivot + rot(np.asarray(p0) - self.pivot, phi)

    def slack_path(self, phi):
        """The slack span at arm rotation phi: its path crank -> shoe -> cam A. Returns dict with
        the geometric length G (tangent runs + arc on the shoe + the change of the wrap on crank
        and cam A, measured from fixed angles), the tangent points and unit strand directions."""
        S = self.on_arm(self.shoe_c0, phi)
        rs = -self.d.arm.shoe_radius
        p1, q1, t1, l1 = tangent(self.C, self.Rc, S, rs)
        q2, p2, t2, l2 = tangent(S, rs, self.A, self.Ra)
        l_shoe, _, _ = arc(S, rs, q1, p2 * 0 + q2)
        a_dep = math.atan2(p1[1] - self.C[1], p1[0] - self.C[0])
        a_arr = math.atan2(p2[1] - self.A[1], p2[0] - self.A[0])
        # wrap changes: more chain between the crank's fixed entry and its departure = longer span
        G = l1 + l_shoe + l2 + self.Rc * a_dep - self.Ra * a_arr
        return dict(G=G, S=S, p1=p1, q1=q1, q2=q2, p2=p2, t1=t1, t2=t2, l1=l1, l2=l2,
                    l_shoe=l_shoe, wrap=abs(l_shoe / rs))

    def chain_on_shoe(self, phi):
        """True when the chain touches the shoe (the wrap is a sensible arc, < 90 deg)."""
        sp = self.slack_path(phi)
        return 0.0 < sp["wrap"] < math.pi / 2

    def loop_length(self, phi):
        """Pitch-line length of the whole loop at arm rotation phi."""
        sp = self.slack_path(phi)
        la, _, _ = arc(self.A, self.Ra, sp["p2"], self.T5)
        lb, _, _ = arc(self.B, self.Rb, self.T6, self.T3)
        lc, _, _ = arc(self.C, self.Rc, self.T4, sp["p1"])
        return sp["l1"] + sp["l_shoe"] + sp["l2"] + la + self.len_top + lb + self.len_t + lc

    def slack_levers(self, phi):
        """Eq. (21)'s quantities at arm rotation phi: the resultant of the two strands per unit
        tension, theta (angle of each strand to the resultant), L_t (its lever about the
        pivot) and L (the plunger force's lever)."""
        sp = self.slack_path(phi)
        e = -sp["t1"] + sp["t2"]          # unit pulls on the shoe: back along strand 1, along strand 2
        Fc = np.linalg.norm(e)
        theta = math.acos(min(1.0, Fc / 2.0))
        r = sp["S"] - self.pivot
        Lt = abs(r[0] * e[1] - r[1] * e[0]) / Fc
        q = self.on_arm(self.plunger0, phi) - self.pivot
        L = abs(q[0] * self.axis[1] - q[1] * self.axis[0])
        m_chain = r[0] * e[1] - r[1] * e[0]                   # moment per unit tension
        m_plunger = q[0] * self.axis[1] - q[1] * self.axis[0]  # moment per unit plunger force
        return dict(resultant_per_N=Fc, theta=theta, Lt=Lt, L=L, m_chain=m_chain,
                    m_plunger=m_plunger, S=sp["S"])

    def shoe_face_position(self, p, phi):
        """Where point p lies on the shoe's running face at arm rotation phi: its angle about
        the shoe's centre from the face's middle, in units of the face's half angle (|x| <= 1:
        on the face)."""
        S = self.on_arm(self.shoe_c0, phi)
        mid = rot(self.n_s, phi)
        r = np.asarray(p) - S
        half = self.d.arm.shoe_half_length / self.d.arm.shoe_radius
        return math.atan2(r[0] * mid[1] - r[1] * mid[0], float(r @ mid)) / half

    def arm_range(self):
        """The arm rotations (rad) over which the fast drive's path is valid: the slack span
        arrives on and leaves the shoe within its running face (170 mm; the fast model's shoe
        is a full circle, so beyond this the span would run over a face that is not there, and
        a little further the shoe's circle reaches cam A's, where `tangent` clamps). Returns
        (phi_min, phi_max) by bisection on the tangent points' face positions."""
        def edge(f, lo, hi):        # f(lo) < 0 <= f(hi)
            for _ in range(60):
                m = 0.5 * (lo + hi)
                lo, hi = (m, hi) if f(m) < 0 else (lo, m)
            return 0.5 * (lo + hi)
        q2 = lambda phi: self.shoe_face_position(self.slack_path(phi)["q2"], phi) - 1.0
        q1 = lambda phi: -1.0 - self.shoe_face_position(self.slack_path(phi)["q1"], phi)
        hi = edge(q2, 0.0, 0.2) if q2(0.2) >= 0 else 0.2
        lo = -edge(lambda x: q1(-x), 0.0, 0.2) if q1(-0.2) >= 0 else -0.2
        return lo, hi

    def stroke(self, phi):
        """Plunger stroke (into the housing) of the arm's contact point at rotation phi, along
        the fixed plunger axis."""
        return -float(np.dot(self.on_arm(self.plunger0, phi) - self.plunger0, self.axis))

    def stroke_lever(self, phi):
        """d stroke / d phi (m per rad) = -m_plunger: the plunger's lever about the pivot, with
        its sign (negative here: the arm turning inward, phi up, lets the plunger out)."""
        q = self.on_arm(self.plunger0, phi) - self.pivot
        return -float(q[0] * self.axis[1] - q[1] * self.axis[0])

    def arm_angle(self, s, phi_ref):
        """The arm rotation at which the plunger's stroke, measured from its position at
        phi_ref, is s (Newton on `stroke`; the inverse of stroke(phi) - stroke(phi_ref))."""
        target = self.stroke(phi_ref) + s
        phi = phi_ref + s / self.stroke_lever(phi_ref)
        for _ in range(20):
            r = self.stroke(phi) - target
            phi -= r / self.stroke_lever(phi)
            if abs(r) < 1e-15:
                break
        return phi

    def plunger_mass(self, phi):
        """The arm's inertia about its pivot reduced to the plunger axis at rotation phi,
        J_pivot / (d stroke / d phi)^2 (kg): what the plunger moves with (the drive's plunger
        itself is massless, as in the displacement-driven couplings)."""
        return self.arm_inertia_pivot / self.stroke_lever(phi) ** 2

    def chain_to_plunger(self, phi):
        """The slack span's pull reduced to the plunger axis, per unit shoe tension: the
        generalised force along the stroke (into the housing positive) of the chain's moment
        about the pivot, m_chain / (d stroke / d phi), and its derivative by phi (a central
        difference of this geometry, 1e-6 rad)."""
        def ratio(p):
            return self.slack_levers(p)["m_chain"] / self.stroke_lever(p)
        e = 1e-6
        return ratio(phi), (ratio(phi + e) - ratio(phi - e)) / (2 * e)


def eq21_plunger_force(f_slack, theta, lt, l):
    """Eq. (21) of Feng, Yang, Wang, as src/model/force_boundary.rs (tensioner gap):
    F_r = 2 F_s L_t cos(theta) / L."""
    return 2.0 * f_slack * lt * math.cos(theta) / l


def eq21_chain_tension(f_r, theta, lt, l):
    """Eq. (21) solved for the slack-span tension the plunger force F_r balances."""
    return f_r * l / (2.0 * lt * math.cos(theta))


def static_equilibrium(drive: Drive, f_rest: float):
    """The installed position: the arm rotation phi0 at which the chain (links x pitch, elastic
    with EA) stretched over the path carries the tension T0 that balances the tensioner's rest
    force f_rest about the pivot (Eq. (21) with the arm's geometry). Returns dict(phi0, T0,
    links, levers)."""
    g = Geometry(drive)
    n = drive.chain.links or 2 * int(round(g.loop_length(0.0) / drive.chain.pitch / 2.0))
    L0 = n * drive.chain.pitch

    def residual(phi):
        lev = g.slack_levers(phi)
        T = -f_rest * lev["m_plunger"] / lev["m_chain"]
        return g.loop_length(phi) - L0 * (1.0 + T / drive.chain.EA), T

    lo, hi = -0.04, 0.04      # rad; the loop lengthens as the arm turns inward
    rlo, rhi = residual(lo)[0], residual(hi)[0]
    if rlo * rhi > 0:
        raise ValueError(f"no installed position within +-0.04 rad (residuals {rlo}, {rhi})")
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        r = residual(mid)[0]
        if (r > 0) == (rhi > 0):
            hi, rhi = mid, r
        else:
            lo, rlo = mid, r
    phi0 = 0.5 * (lo + hi)
    T0 = residual(phi0)[1]
    return dict(phi0=phi0, T0=T0, links=n, levers=g.slack_levers(phi0),
                loop_length=g.loop_length(phi0))


# ---------------------------------------------------------------------- loads

def crank_angle(t, loads: Loads):
    """Prescribed crank angle and speed: omega = omega0 (1 + eps sin 2 theta) with theta ~
    omega0 t inside the fluctuation (error O(eps^2)):
    theta = omega0 t + eps/2 (1 - cos 2 omega0 t)."""
    w0 = loads.rpm * 2 * math.pi / 60.0
    e = loads.crank_fluctuation
    th = w0 * t + 0.5 * e * (1.0 - math.cos(2 * w0 * t))
    om = w0 * (1.0 + e * math.sin(2 * w0 * t))
    return th, om


def cam_torque(theta_cam, loads: Loads, phase=0.0):
    """Valve-train torque on one camshaft (N m, resisting when positive), 4 lobe events per cam
    revolution: mean friction + 4th and 8th cam orders."""
    return (loads.cam_mean_torque + loads.cam_torque_4 * math.sin(4 * theta_cam + phase)
            + loads.cam_torque_8 * math.sin(8 * theta_cam + 2 * phase + loads.cam_phase_8))


def chordal_feed(theta, teeth, pitch, phase=0.0):
    """Chain length a sprocket has fed through a fixed point after turning theta: exactly one
    pitch per tooth, with the polygon (chordal) action inside each tooth:
    x = R (2 n sin(pi/z) + sin(psi) + sin(pi/z)), psi = ((theta+phase) mod 2pi/z) - pi/z.
    Returns (x, dx/dtheta = R cos psi)."""
    R = pitch_radius(teeth, pitch)
    w = 2 * math.pi / teeth
    s = math.sin(math.pi / teeth)

    def feed(th):
        n = math.floor(th / w)
        psi = th - n * w - 0.5 * w
        return R * (2 * n * s + math.sin(psi) + s), R * math.cos(psi)

    x, dx = feed(theta + phase)
    return x - feed(phase)[0], dx
