"""Post-processing shared by the jobs and the tests: windows of whole crank revolutions, peaks,
the power balance, the Eq. (21) residual, the force boundary, CSV and plots."""
from __future__ import annotations

import csv
import json
import math
import os
import shutil
import subprocess

import numpy as np

from drive import Drive, Geometry, eq21_plunger_force, eq21_chain_tension


def table(rows, columns):
    rows = np.asarray(rows, float)
    return {c: rows[:, i] for i, c in enumerate(columns)}


def window(tab, revs_from, revs_to):
    """Index mask of crank angle in [revs_from, revs_to) revolutions."""
    th = tab["crank_angle"]
    return (th >= 2 * math.pi * revs_from) & (th < 2 * math.pi * revs_to)


def integrate(y, t):
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def power_balance(tab, drive: Drive, mask):
    """Work over the window (J): crank in; out to the cams' valve trains; into the tensioner
    (F v, plunger force times compression rate); dissipated by the span dampers; the change of
    kinetic energy of cams and arm and of elastic energy of the spans. Residual = crank - (the
    rest), relative to the crank's absolute work."""
    g = Geometry(drive)
    t = tab["t"][mask]
    w = lambda y: integrate(y[mask], t)
    W_crank = w(tab["crank_torque"] * tab["crank_speed"])
    W_cams = w(tab["camA_torque"] * tab["camA_speed"] + tab["camB_torque"] * tab["camB_speed"])
    W_tens = w(tab["tensioner_force"] * tab["stroke_rate"])
    # span dampers: (T - k e) ed for the spans in tension; the shoe force uses T - m v^2 so
    # the centrifugal part of the slack span does no work on the arm: book it with the arm
    W_damp = 0.0
    E_el = np.zeros(mask.sum())
    for span in ("tight", "top", "slack"):
        e = tab["e_" + span][mask]
        ed = tab["ed_" + span][mask]
        T = tab[span + "_tension"][mask]
        k = tab["k_" + span][0]
        Tel = np.where(e > 0, k * e, 0.0)
        W_damp += integrate((T - Tel) * ed, t)
        E_el += 0.5 * k * np.where(e > 0, e, 0.0) ** 2
    # the shoe carries T - m v^2 (not T): the centrifugal share does work -Tc dG/dt that the
    # span's elastic bookkeeping counts but the arm does not see
    W_centri = -integrate((tab["slack_tension"] - tab["shoe_tension"])[mask] * tab["dG_dt"][mask], t)
    Jarm = g.arm_inertia_pivot
    KE = (0.5 * drive.cam_a.inertia * tab["camA_speed"] ** 2
          + 0.5 * drive.cam_b.inertia * tab["camB_speed"] ** 2
          + 0.5 * Jarm * tab["arm_speed"] ** 2)[mask]
    dE = float(KE[-1] - KE[0] + E_el[-1] - E_el[0])
    out = W_cams + W_tens + W_damp + W_centri + dE
    scale = integrate(np.abs(tab["crank_torque"] * tab["crank_speed"])[mask], t)
    return dict(crank_work_J=W_crank, cam_work_J=W_cams, tensioner_work_J=W_tens,
                span_damper_work_J=W_damp, centrifugal_shoe_work_J=W_centri,
                stored_energy_change_J=dE, residual_J=W_crank - out,
                relative_residual=(W_crank - out) / scale, crank_abs_work_J=scale)


def eq21_check(tab, mask, Jarm):
    """Eq. (21) in the running drive: the plunger force the slack tension balances about the
    pivot, 2 F_s L_t cos(theta) / L with the arm's geometry at each instant, against the FMU's
    force. Residual statistics (N), with F_s the span tension and with the shoe's share
    (T - m v^2)."""
    Fs = tab["slack_tension"][mask]
    Fsh = tab["shoe_tension"][mask]
    th, Lt, L = tab["theta"][mask], tab["Lt"][mask], tab["L"][mask]
    F = tab["tensioner_force"][mask]
    pred = 2 * Fs * Lt * np.cos(th) / L
    pred_sh = 2 * Fsh * Lt * np.cos(th) / L
    Fpk = float(np.max(np.abs(F)))
    # with the arm's inertia about the pivot: J phi'' = m_chain T_shoe + m_plunger F
    t = tab["t"][mask]
    acc = np.gradient(tab["arm_speed"][mask], t)
    dyn = (tab["shoe_tension"][mask] * tab["m_chain"][mask] + F * tab["m_plunger"][mask]
           - Jarm * acc) / tab["m_plunger"][mask]
    i = int(np.argmax(Fs))
    return dict(rms_residual_N=float(np.sqrt(np.mean((pred - F) ** 2))),
                rms_residual_shoe_share_N=float(np.sqrt(np.mean((pred_sh - F) ** 2))),
                mean_residual_shoe_share_N=float(np.mean(pred_sh - F)),
                max_abs_residual_shoe_share_N=float(np.max(np.abs(pred_sh - F))),
                relative_rms_residual_shoe_share=float(np.sqrt(np.mean((pred_sh - F) ** 2)) / Fpk),
                peak_eq21_force_N=float(np.max(pred)),
                rms_residual_with_arm_inertia_N=float(np.sqrt(np.mean(dyn ** 2))),
                at_peak_slack_tension=dict(F_s=float(Fs[i]), theta_deg=math.degrees(th[i]),
                                           Lt_m=float(Lt[i]), L_m=float(L[i]),
                                           eq21_force_N=float(pred[i]),
                                           fmu_force_N=float(F[i])))


def force_boundary(drive: Drive, eq: dict, peak_force: float, peak_slack: float):
    """Eq. (21)'s force boundary (tensioner gap): the largest plunger force the chain's
    allowable tension permits, with the installed geometry; the CLI when it is built."""
    lev = eq["levers"]
    Fs = drive.chain.allowable_tension
    Fr = eq21_plunger_force(Fs, lev["theta"], lev["Lt"], lev["L"])
    out = dict(allowable_chain_tension_N=Fs, theta_deg=math.degrees(lev["theta"]),
               Lt_m=lev["Lt"], L_m=lev["L"], allowable_plunger_force_N=Fr,
               peak_tensioner_force_N=peak_force, force_margin_N=Fr - peak_force,
               peak_slack_tension_N=peak_slack,
               tension_margin_N=Fs - peak_slack,
               formula="F_r = 2 F_s L_t cos(theta) / L (Eq. (21); src/model/force_boundary.rs)")
    exe = os.environ.get("TENSIONER_BIN") or shutil.which("tensioner")
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    for cand in (exe, os.path.join(root, "target", "release", "tensioner")):
        if cand and os.path.isfile(cand):
            cmd = [cand, "gap", "--chain-tension", repr(Fs), "--theta-deg",
                   repr(math.degrees(lev["theta"])), "--lt", repr(lev["Lt"]), "--l", repr(lev["L"]),
                   "--json"]
            try:
                r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
                j = json.loads(r.stdout)
                out["cli"] = dict(command=" ".join(cmd), allowable_force=j.get("allowable_force"),
                                  gap_mm=j.get("gap_mm"))
            except Exception as exc:  # reported, not fatal
                out["cli"] = dict(command=" ".join(cmd), error=str(exc))
            break
    else:
        out["cli"] = "tensioner CLI not built (cargo build --release -p tensioner-cli); Eq. (21) computed here"
    return out


def write_csv(path, tab, columns, every=1):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        n = len(tab[columns[0]])
        for i in range(0, n, every):
            w.writerow([f"{tab[c][i]:.9g}" for c in columns])


def plot_job(path, tab, mask, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    deg = np.degrees(tab["crank_angle"][mask])
    deg = deg - deg[0] + (np.degrees(tab["crank_angle"][mask][0]) % 360.0)
    fig, ax = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    ax[0].plot(deg, tab["tight_tension"][mask], label="tight span")
    ax[0].plot(deg, tab["slack_tension"][mask], label="slack span")
    ax[0].plot(deg, tab["top_tension"][mask], label="top span", lw=0.8)
    ax[0].set_ylabel("chain tension [N]")
    ax[0].legend(loc="upper right", fontsize=8)
    ax[1].plot(deg, tab["tensioner_force"][mask], "k")
    ax[1].set_ylabel("plunger.F [N]")
    ax[2].plot(deg, tab["stroke"][mask] * 1e3)
    ax[2].set_ylabel("stroke [mm]")
    ax[3].plot(deg, tab["chamber_p"][mask] * 1e-6)
    ax[3].set_ylabel("chamber.p [MPa abs]")
    ax[4].plot(deg, tab["ball_lift"][mask] * 1e6)
    ax[4].set_ylabel("ball lift [um]")
    ax[4].set_xlabel("crank angle [deg]")
    for a in ax:
        a.grid(alpha=0.3)
    ax[0].set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
