#!/usr/bin/env python3
"""One engine speed, one level of the drive: an independent job writing its own folder.

    python drive_job.py --level fast --rpm 3000 --out DIR [--coupling stabilised|explicit|force-driven]
        [--substeps N (force-driven)]
        [--h 1e-5] [--settle-revs 4] [--revs 2] [--drive drive.json] [--fmu PATH]

DIR gets inputs.json (the drive, the run's settings, the installed position), timeseries.csv
(every step of the recorded revolutions), tensions.png, and summary.json.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from drive import Drive, Geometry, static_equilibrium  # noqa: E402
import results  # noqa: E402


SOLVER_FAILED = 3   # exit status of a job whose solve failed after writing what it recorded


def rest_force(fmu, start_values):
    from tensioner_link import TensionerLink
    link = TensionerLink(fmu, mode="explicit", start_values=start_values)
    try:
        link.start(0.0, 0.0, 0.0)
        return link.rest_force()
    finally:
        link.terminate()


def installed(drive, fmu):
    """The tensioner's rest force from the FMU at its start values (s = 0, v = 0) and the
    static preload equilibrium of the chain against it."""
    f_rest = rest_force(fmu, drive.tensioner.start_values)
    eq = static_equilibrium(drive, f_rest)
    eq["f_rest"] = f_rest
    return eq


def run_job(level="fast", rpm=3000.0, out=None, coupling="stabilised", h=1e-5, settle_revs=4.0,
            revs=2.0, drive=None, fmu=None, t_end=None, crank_still=False, quiet=False,
            progress=False, substeps=1):
    from tensioner_link import TensionerLink
    drive = drive or Drive()
    drive.loads.rpm = rpm
    eq = installed(drive, fmu)
    # the detailed drive takes adaptive steps (a step is repeated smaller when a contact
    # switches inside Newton): the FMU is then rolled back to the step's start
    link = TensionerLink(fmu, mode=coupling, start_values=drive.tensioner.start_values,
                         rollback=True)
    if coupling == "force-driven" and level != "fast":
        raise ValueError("the force-driven coupling is built for the fast drive only")
    if substeps != 1 and coupling != "force-driven":
        raise ValueError("substeps: force-driven coupling only")
    period = 60.0 / rpm if rpm > 0 else 0.02
    if t_end is None:
        t_end = (settle_revs + revs) * period
    t_wall0 = time.perf_counter()
    if level == "fast":
        from fast import FastDrive
        model = FastDrive(drive, eq, link, crank_still=crank_still, substeps=substeps)
    else:
        from detailed import DetailedDrive
        model = DetailedDrive(drive, eq, link)
    build_s = time.perf_counter() - t_wall0
    rows = model.run(t_end, h, progress=progress)
    wall = model.wall
    tab = results.table(rows, model.COLUMNS)
    solver_error = getattr(model, "error", None)
    if solver_error:
        t_end = float(tab["t"][-1])          # what was simulated
    if rpm > 0 and t_end >= (settle_revs + revs) * period * 0.999:
        mask = results.window(tab, settle_revs, settle_revs + revs)
        window = f"crank revolutions {settle_revs:g} to {settle_revs + revs:g}"
    else:
        mask = tab["t"] >= 0.5 * t_end
        window = f"t from {0.5 * t_end:g} s to {t_end:g} s"
    if not mask.any():             # a run that failed early: whatever it recorded
        mask = np.ones(len(tab["t"]), dtype=bool)
        window = f"t from 0 to {t_end:g} s (failed early)"
    m = mask
    summary = dict(
        level=level, rpm=rpm, coupling=link.name, h_s=h, t_end_s=t_end, window=window,
        fmu_substeps=substeps,
        peak_slack_tension_N=float(tab["slack_tension"][m].max()),
        peak_tight_tension_N=float(tab["tight_tension"][m].max()),
        peak_top_tension_N=float(tab["top_tension"][m].max()),
        min_slack_tension_N=float(tab["slack_tension"][m].min()),
        peak_chain_tension_N=float(max(tab[c][m].max() for c in
                                       ("slack_tension", "tight_tension", "top_tension"))),
        peak_tensioner_force_N=float(tab["tensioner_force"][m].max()),
        mean_tensioner_force_N=float(tab["tensioner_force"][m].mean()),
        stroke_range_mm=[float(tab["stroke"][m].min() * 1e3), float(tab["stroke"][m].max() * 1e3)],
        mean_stroke_mm=float(tab["stroke"][m].mean() * 1e3),
        stroke_amplitude_mm=float(0.5e3 * (tab["stroke"][m].max() - tab["stroke"][m].min())),
        peak_chamber_pressure_MPa=float(tab["chamber_p"][m].max() * 1e-6),
        peak_ball_lift_um=float(tab["ball_lift"][m].max() * 1e6),
        installed=dict(arm_angle_rad=eq["phi0"], preload_N=float(eq["T0"]),
                       tensioner_rest_force_N=eq["f_rest"], links=eq["links"],
                       theta_deg=math.degrees(eq["levers"]["theta"]), Lt_m=eq["levers"]["Lt"],
                       L_m=eq["levers"]["L"]),
        real_time_factor=wall / t_end,
        real_time_factor_means="wall-clock seconds of the Exudyn solve (with the FMU) per simulated second",
        wall_s=wall, build_s=build_s, steps=int(round(t_end / h)),
        cpu_s_per_simulated_s=(model.cpu / t_end) if hasattr(model, "cpu") else None,
        fmu_seconds=link.port.fmu_seconds, fmu_steps=link.port.steps,
        fmu_time_share=link.port.fmu_seconds / wall,
        repeated_steps=link.repeated, clamped_jacobians=link.clamped,
        substepped_fmu_steps=link.substepped, solver_error=solver_error,
        chunk_retries=getattr(model, "chunk_retries", None),
        plunger_stop=dict(stroke_mm=1e3 * link.stop_stroke, stiffness_N_m=link.stop_stiffness,
                          steps_on_stop=link.stop_steps, max_depth_mm=1e3 * link.max_stop_depth),
    )
    # the model's range: the slack span must run on and off the shoe within its face
    g0 = Geometry(drive)
    lo, hi = g0.arm_range()
    arm, arm_all = tab["arm_angle"][m], tab["arm_angle"]
    ext = lambda phi: 1e3 * (g0.stroke(phi) - g0.stroke(eq["phi0"]))
    summary["model_range"] = dict(
        arm_angle_range_rad=[lo, hi], arm_angle_seen_rad=[float(arm.min()), float(arm.max())],
        stroke_range_mm=[ext(hi), ext(lo)],
        in_range=bool(arm.min() >= lo and arm.max() <= hi),
        in_range_while_settling=bool(arm_all.min() >= lo and arm_all.max() <= hi),
        means="the slack span arrives on and leaves the shoe within its running face; outside, "
              "the fast drive's full-circle shoe carries the chain where the real face has ended")
    summary["in_model_range"] = summary["model_range"]["in_range"]
    if "tensioner_force_max" in tab and np.isfinite(tab["tensioner_force_max"][m]).all():
        # force-driven: plunger.FMax, the largest force at the FMU's own integrator steps
        summary["peak_tensioner_force_max_N"] = float(tab["tensioner_force_max"][m].max())
        summary["plunger_mass_kg"] = model.plunger_mass
    if level == "fast" and rpm > 0:
        summary["power_balance"] = results.power_balance(tab, drive, m)
    g = Geometry(drive)
    Jarm = g.arm_inertia_pivot
    summary["eq21"] = results.eq21_check(tab, m, Jarm)
    summary["force_boundary"] = results.force_boundary(drive, eq, summary["peak_tensioner_force_N"],
                                                       summary["peak_slack_tension_N"])
    if rpm > 0:
        mean_speed = float(np.mean(tab["chain_speed"][m]))
        R = drive.chain.pitch / (2 * math.sin(math.pi / drive.crank.teeth))
        summary["chain_speed"] = dict(mean_m_s=mean_speed, pitch_radius_times_speed_m_s=R * rpm * math.pi / 30,
                                      min_m_s=float(tab["chain_speed"][m].min()),
                                      max_m_s=float(tab["chain_speed"][m].max()))
    link.terminate()
    if out:
        os.makedirs(out, exist_ok=True)
        inputs = dict(drive=drive.to_dict(), level=level, rpm=rpm, coupling=coupling, h=h,
                      substeps=substeps,
                      settle_revs=settle_revs, revs=revs, t_end=t_end, fmu=link.port.fmu_path,
                      installed=summary["installed"])
        with open(os.path.join(out, "inputs.json"), "w") as f:
            json.dump(inputs, f, indent=1)
        cols = model.COLUMNS
        sub = {c: tab[c][m] for c in cols}
        results.write_csv(os.path.join(out, "timeseries.csv"), sub, cols)
        results.plot_job(os.path.join(out, "tensions.png"), tab, m,
                         f"{level} drive, {rpm:g} rpm, {link.name} coupling, h = {h:g} s")
        with open(os.path.join(out, "summary.json"), "w") as f:
            json.dump(summary, f, indent=1)
        if not quiet:
            print(out)
    return summary, tab, m


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--level", choices=["fast", "detailed"], default="fast")
    ap.add_argument("--rpm", type=float, default=3000.0)
    ap.add_argument("--out", required=True)
    ap.add_argument("--coupling", choices=["explicit", "stabilised", "force-driven"],
                    default="stabilised", help="force-driven: the arm's inertia in the FMU "
                    "(plunger.forceDriven), fast drive only")
    ap.add_argument("--h", type=float, default=1e-5, help="Exudyn (= communication) step, s")
    ap.add_argument("--substeps", type=int, default=1,
                    help="force-driven: FMU steps per Exudyn step, the chain's force anew before each")
    ap.add_argument("--settle-revs", type=float, default=4.0)
    ap.add_argument("--revs", type=float, default=2.0, help="crank revolutions recorded")
    ap.add_argument("--t-end", type=float, default=None, help="simulated time (overrides revs)")
    ap.add_argument("--drive", help="a drive json (Drive.to_json) instead of the defaults")
    ap.add_argument("--fmu", help="default: $HYDRAULIC_TENSIONER_FMU or target/fmu/HydraulicTensioner.fmu")
    a = ap.parse_args(argv)
    drive = Drive.from_json(a.drive) if a.drive else Drive()
    s, _, _ = run_job(a.level, a.rpm, a.out, a.coupling, a.h, a.settle_revs, a.revs, drive, a.fmu,
                      a.t_end, substeps=a.substeps)
    print(json.dumps({k: s[k] for k in ("peak_slack_tension_N", "peak_tensioner_force_N",
                                         "real_time_factor", "fmu_time_share")}), file=sys.stderr)
    if s.get("solver_error"):     # outputs written (what was recorded); the status says it failed
        print(f"drive_job: solver failed: {s['solver_error']}", file=sys.stderr)
        sys.exit(SOLVER_FAILED)


if __name__ == "__main__":
    main()
