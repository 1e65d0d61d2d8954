#!/usr/bin/env python3
"""A picture of the drive from drive.py: sprockets (tooth profiles), the chain's pitch line at
the installed position, the fixed guide, the tensioner arm with its shoe and pivot, the
tensioner (housing and plunger along its axis).

    python draw_layout.py [--out docs/img/chain-drive.png]
"""
from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
ROOT = os.path.dirname(os.path.dirname(HERE))

from drive import Drive, Geometry, static_equilibrium  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "img", "chain-drive.png"))
    ap.add_argument("--rest-force", type=float, default=None,
                    help="tensioner rest force, N (default: from the FMU)")
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from detailed import Path, sprocket_profile
    d = Drive()
    g = Geometry(d)
    if a.rest_force is None:
        import drive_job
        f_rest = drive_job.rest_force(None, {})
    else:
        f_rest = a.rest_force
    eq = static_equilibrium(d, f_rest)
    phi = eq["phi0"]
    fig, ax = plt.subplots(figsize=(6.5, 9))
    for sp, R in ((d.crank, g.Rc), (d.cam_a, g.Ra), (d.cam_b, g.Rb)):
        prof = sprocket_profile(sp.teeth, d.chain.pitch, d.chain.roller_diameter, 0.0)
        xy = np.vstack([prof[:, :2], prof[-1:, 2:]]) + [sp.x, sp.y]
        ax.fill(xy[:, 0] * 1e3, xy[:, 1] * 1e3, color="0.85", ec="0.3", lw=0.6)
        ax.plot(sp.x * 1e3, sp.y * 1e3, "k+")
        ax.annotate(f"{sp.name}\n{sp.teeth} teeth, R = {R * 1e3:.1f} mm", (sp.x * 1e3, sp.y * 1e3),
                    xytext=(0, -14), textcoords="offset points", ha="center", va="top", fontsize=7)
    path = Path(g, phi)
    ss = np.linspace(0, path.length, 2000)
    P = np.array([path.point(s)[0] for s in ss])
    ax.plot(P[:, 0] * 1e3, P[:, 1] * 1e3, color="tab:blue", lw=1.2,
            label=f"chain pitch line ({eq['links']} links x {d.chain.pitch * 1e3:g} mm)")
    # direction arrows
    for s in np.linspace(0, path.length, 9)[:-1]:
        p, t, _ = path.point(s)
        ax.annotate("", xy=(p + 0.012 * t) * 1e3, xytext=p * 1e3,
                    arrowprops=dict(arrowstyle="->", color="tab:blue"))
    # guide
    r = 0.5 * d.chain.roller_diameter
    a0 = g.T3 + d.guide.start_a * g.u_t - (r + 0.002) * g.n_t
    a1 = g.T3 + d.guide.end_a * g.u_t - (r + 0.002) * g.n_t
    ax.plot([a0[0] * 1e3, a1[0] * 1e3], [a0[1] * 1e3, a1[1] * 1e3], color="tab:green", lw=5,
            solid_capstyle="butt", label="fixed guide (tight side)")
    # arm: pivot, shoe face, plunger pad
    S = g.on_arm(g.shoe_c0, phi)
    mid = math.atan2(*(np.array([g.n_s[1], g.n_s[0]])))
    half = d.arm.shoe_half_length / d.arm.shoe_radius
    th = np.linspace(mid - half, mid + half, 50) + phi
    face = S + (d.arm.shoe_radius - r) * np.stack([np.cos(th), np.sin(th)], 1)
    back = S + (d.arm.shoe_radius - r - 0.007) * np.stack([np.cos(th), np.sin(th)], 1)
    pv = g.pivot
    Q = g.on_arm(g.plunger0, phi)
    band = np.vstack([face, back[::-1]])
    ax.fill(band[:, 0] * 1e3, band[:, 1] * 1e3, color="tab:orange", alpha=0.7, ec="tab:orange",
            label="tensioner arm with shoe")
    lo = back[0] if np.linalg.norm(back[0] - pv) < np.linalg.norm(back[-1] - pv) else back[-1]
    for a_, b_ in ((pv, lo), (back[len(back) // 2], Q), (pv, Q)):
        ax.plot([a_[0] * 1e3, b_[0] * 1e3], [a_[1] * 1e3, b_[1] * 1e3], color="tab:orange", lw=3)
    ax.plot(pv[0] * 1e3, pv[1] * 1e3, "ko", ms=5)
    ax.annotate("pivot", pv * 1e3, xytext=(6, -4), textcoords="offset points", fontsize=7)
    # tensioner: housing behind the pad along -axis, plunger to the pad
    ax_ = g.axis
    nrm = np.array([-ax_[1], ax_[0]])
    h0 = Q - 0.012 * ax_
    h1 = Q - 0.045 * ax_
    hous = np.array([h0 + 0.008 * nrm, h1 + 0.008 * nrm, h1 - 0.008 * nrm, h0 - 0.008 * nrm])
    ax.fill(hous[:, 0] * 1e3, hous[:, 1] * 1e3, color="tab:red", alpha=0.7,
            label="hydraulic tensioner (the FMU)")
    pl = np.array([Q + 0.005 * nrm, h0 + 0.005 * nrm, h0 - 0.005 * nrm, Q - 0.005 * nrm])
    ax.fill(pl[:, 0] * 1e3, pl[:, 1] * 1e3, color="0.4")
    ax.annotate("", xy=(Q + 0.02 * ax_) * 1e3, xytext=Q * 1e3,
                arrowprops=dict(arrowstyle="->", color="tab:red", lw=1.5))
    ax.annotate("plunger.F", (Q + 0.02 * ax_) * 1e3, xytext=(4, 4), textcoords="offset points",
                fontsize=7, color="tab:red")
    lev = eq["levers"]
    ax.set_title(f"Four-cylinder DOHC timing drive (drive.py)\ninstalled: arm at {math.degrees(phi):.2f} deg, "
                 f"preload {eq['T0']:.0f} N vs rest force {f_rest:.1f} N\n"
                 f"Eq. (21): theta = {math.degrees(lev['theta']):.1f} deg, L_t = {lev['Lt'] * 1e3:.0f} mm, "
                 f"L = {lev['L'] * 1e3:.0f} mm", fontsize=9)
    ax.text(-0.03e3, 0.20e3, "slack side: leaves the crank\ntight side: pulled onto it\n"
            "all sprockets counter-clockwise", fontsize=7)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.legend(loc="lower center", fontsize=7, bbox_to_anchor=(0.5, -0.22), ncol=2)
    ax.grid(alpha=0.2)
    fig.tight_layout()
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    fig.savefig(a.out, dpi=110)
    print(a.out)


if __name__ == "__main__":
    main()
