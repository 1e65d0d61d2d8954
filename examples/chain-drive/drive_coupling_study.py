#!/usr/bin/env python3
"""The fast drive's couplings against the step: the stabilised coupling at a small step as the
reference, then each coupling at each step, one job at a time (one process).

    python drive_coupling_study.py --out DIR [--rpm 3000] [--ref-h 1e-6]
        [--couplings stabilised,force-driven,force-driven:4] [--steps 1e-6,1e-5,5e-5,1e-4,2e-4,5e-4,1e-3]
        [--settle-revs 4] [--revs 2]

force-driven:N is the force-driven coupling with N FMU steps per Exudyn step (the chain's force
on the plunger evaluated anew before each: FastDrive's substeps).

Per run: peak slack-span tension, peak tensioner force (step-end plunger.F; force-driven also
the peak of plunger.FMax), mean and amplitude (half the range) of the stroke over the recorded
revolutions, wall and CPU seconds per simulated second (the Exudyn solve with the FMU; CPU
time depends less on what else runs) and the FMU's share of the wall time, and the errors
against the reference in %. A run counts as unstable when its solve or the FMU fails or a peak chain
tension passes the chain's breaking load. Writes DIR/study.csv, DIR/study.json, DIR/study.md.

    python drive_coupling_study.py --out DIR --figure stabilised@1e-4,force-driven@1e-4
        the last recorded revolution of the reference and those cases: DIR/study.png
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import drive_job  # noqa: E402
from drive import Drive  # noqa: E402

QUANTITIES = (("peak_slack_tension_N", "peak slack N"), ("peak_tensioner_force_N", "peak F N"),
              ("peak_tensioner_force_max_N", "peak FMax N"), ("mean_stroke_mm", "mean stroke mm"),
              ("stroke_amplitude_mm", "stroke amplitude mm"))


def run(spec, h, rpm, settle_revs, revs):
    t0 = time.perf_counter()
    row = dict(coupling=spec, h_s=h)
    coupling, _, n = spec.partition(":")
    try:
        s, _, _ = drive_job.run_job("fast", rpm, None, coupling, h, settle_revs, revs, Drive(),
                                    None, quiet=True, substeps=int(n or 1))
    except Exception as exc:          # an FMU error the link could not take past
        row.update(status="unstable", error=f"{type(exc).__name__}: {str(exc)[:300]}",
                   job_wall_s=time.perf_counter() - t0)
        return row
    for key, _ in QUANTITIES:
        row[key] = s.get(key)
    row.update(peak_chain_tension_N=s["peak_chain_tension_N"],
               wall_per_simulated_s=s["real_time_factor"], fmu_time_share=s["fmu_time_share"],
               cpu_per_simulated_s=s["cpu_s_per_simulated_s"],
               fmu_steps=s["fmu_steps"], repeated_steps=s["repeated_steps"],
               substepped_fmu_steps=s["substepped_fmu_steps"],
               steps_on_stop=s["plunger_stop"]["steps_on_stop"], in_model_range=s["in_model_range"],
               power_balance_residual=s["power_balance"]["relative_residual"],
               plunger_mass_kg=s.get("plunger_mass_kg"), solver_error=s["solver_error"],
               job_wall_s=time.perf_counter() - t0)
    broken = s["peak_chain_tension_N"] > Drive().chain.breaking_load
    row["status"] = "unstable" if (s["solver_error"] or broken) else "stable"
    if broken:
        row["error"] = f"peak chain tension {s['peak_chain_tension_N']:.0f} N > breaking load"
    return row


def errors(row, ref):
    """% against the reference; FMax against the reference's step-end peak (its step is small)."""
    if row["status"] != "stable":
        return
    for key, _ in QUANTITIES:
        r = ref["peak_tensioner_force_N"] if key == "peak_tensioner_force_max_N" else ref[key]
        if row.get(key) is not None:
            row["err_" + key] = 100.0 * (row[key] - r) / abs(r)


def write_csv(path, rows):
    keys = sorted({k for r in rows for k in r})
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in rows:
            w.writerow(["" if r.get(k) is None else " ".join(str(r[k]).split()) for k in keys])


def markdown(rows, ref, rpm):
    head = ("| coupling | h s | " + " | ".join(lbl for _, lbl in QUANTITIES)
            + " | wall s / sim s | CPU s / sim s | FMU share | status |")
    out = [f"Reference: stabilised, h = {ref['h_s']:g} s, {rpm:g} rpm. Values, in brackets % "
           "against the reference (FMax against its step-end peak).", "", head,
           "|" + "---|" * (head.count("|") - 1)]
    for r in [ref] + rows:
        if r["status"] != "stable":
            out.append(f"| {r['coupling']} | {r['h_s']:g} | " + " | ".join("" for _ in QUANTITIES)
                       + f" | | | | **unstable**: {r.get('error', '')[:80]} |")
            continue
        cells = []
        for key, _ in QUANTITIES:
            v = r.get(key)
            if v is None:
                cells.append("")
                continue
            fmt = "{:.1f}" if key.endswith("_N") else "{:.4f}"
            e = r.get("err_" + key)
            cells.append(fmt.format(v) + ("" if e is None or r is ref else f" ({e:+.1f})"))
        out.append(f"| {r['coupling']} | {r['h_s']:g} | " + " | ".join(cells)
                   + f" | {r['wall_per_simulated_s']:.1f} | {r['cpu_per_simulated_s']:.1f} | "
                   + f"{100 * r['fmu_time_share']:.1f} % | "
                   + ("stable" if r["in_model_range"] else "stable, out of model range") + " |")
    return "\n".join(out) + "\n"


def figure(path, rpm, ref_h, cases, settle_revs, revs):
    """The last recorded revolution: slack-span tension, tensioner force and stroke over the
    crank angle for the reference and each case (a coupling spec and a step)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for k, (spec, h) in enumerate([("stabilised", ref_h)] + cases):
        coupling, _, n = spec.partition(":")
        _, tab, m = drive_job.run_job("fast", rpm, None, coupling, h, settle_revs, revs, Drive(),
                                      None, quiet=True, substeps=int(n or 1))
        last = m & (tab["crank_angle"] >= 2 * np.pi * (settle_revs + revs - 1))
        deg = np.degrees(tab["crank_angle"][last]) % 360.0
        style = dict(color="k", lw=1.6) if k == 0 else dict(lw=0.9)
        label = f"{spec}, {h:g} s" + (" (reference)" if k == 0 else "")
        ax[0].plot(deg, tab["slack_tension"][last], label=label, **style)
        line, = ax[1].plot(deg, tab["tensioner_force"][last], label=label + ", plunger.F", **style)
        if np.isfinite(tab["tensioner_force_max"][last]).all() and k > 0:
            ax[1].plot(deg, tab["tensioner_force_max"][last], ls=":", color=line.get_color(),
                       lw=0.9, label=label + ", plunger.FMax")
        ax[2].plot(deg, 1e3 * tab["stroke"][last], label=label, **style)
    ax[0].set_ylabel("slack-span tension [N]")
    ax[1].set_ylabel("tensioner force [N]")
    ax[2].set_ylabel("stroke [mm]")
    ax[2].set_xlabel("crank angle [deg], last recorded revolution")
    ax[0].set_title(f"fast drive, {rpm:g} rpm: couplings against the step")
    for a in ax:
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=7, loc="upper right")
    ax[1].legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--rpm", type=float, default=3000.0)
    ap.add_argument("--ref-h", type=float, default=1e-6)
    ap.add_argument("--couplings", default="stabilised,force-driven")
    ap.add_argument("--steps", default="1e-6,1e-5,5e-5,1e-4,2e-4,5e-4,1e-3")
    ap.add_argument("--settle-revs", type=float, default=4.0)
    ap.add_argument("--revs", type=float, default=2.0)
    ap.add_argument("--figure", metavar="CASES",
                    help="instead of the study: plot the last revolution of the reference and "
                         "CASES (spec@h,..., e.g. stabilised@1e-4,force-driven@1e-4) to DIR/study.png")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    if a.figure:
        cases = [(c.split("@")[0], float(c.split("@")[1])) for c in a.figure.split(",")]
        figure(os.path.join(a.out, "study.png"), a.rpm, a.ref_h, cases, a.settle_revs, a.revs)
        print(os.path.join(a.out, "study.png"))
        return
    ref = run("stabilised", a.ref_h, a.rpm, a.settle_revs, a.revs)
    print(f"reference stabilised {a.ref_h:g} s: {ref['status']} ({ref['job_wall_s']:.0f} s)",
          file=sys.stderr, flush=True)
    if ref["status"] != "stable":
        raise SystemExit(f"the reference failed: {ref.get('error')}")
    rows = []
    for c in a.couplings.split(","):
        for h in (float(x) for x in a.steps.split(",")):
            if c == "stabilised" and h == a.ref_h:
                continue
            r = run(c, h, a.rpm, a.settle_revs, a.revs)
            errors(r, ref)
            rows.append(r)
            print(f"{c} {h:g} s: {r['status']} ({r['job_wall_s']:.1f} s)", file=sys.stderr, flush=True)
    write_csv(os.path.join(a.out, "study.csv"), [ref] + rows)
    with open(os.path.join(a.out, "study.json"), "w") as f:
        json.dump(dict(rpm=a.rpm, settle_revs=a.settle_revs, revs=a.revs, reference=ref, runs=rows,
                       fmu=os.environ.get("HYDRAULIC_TENSIONER_FMU")), f, indent=1)
    md = markdown(rows, ref, a.rpm)
    with open(os.path.join(a.out, "study.md"), "w") as f:
        f.write(md)
    print(md)
    print(a.out)


if __name__ == "__main__":
    main()
