#!/usr/bin/env python3
"""Engine-speed sweep: one independent job (drive_job.py) per speed, run in parallel processes,
then the peaks against speed.

    python sweep.py --out DIR [--level fast] [--rpm 1000,2000,...] [--jobs 2] [job options]

Writes DIR/<level>-<rpm>rpm/ (each job's folder), DIR/sweep.csv, DIR/peaks.png, DIR/summary.json.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def job(args):
    level, rpm, out, extra = args
    cmd = [sys.executable, os.path.join(HERE, "drive_job.py"), "--level", level, "--rpm", str(rpm),
           "--out", out] + extra
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 3):     # 3: the solve failed, the job wrote what it recorded
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{r.stderr[-3000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    s["job_wall_s"] = time.perf_counter() - t0
    return s


def plot_peaks(path, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rpm = [r["rpm"] for r in rows]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(rpm, [r["peak_slack_tension_N"] for r in rows], "o-", label="peak slack-span tension")
    ax.plot(rpm, [r["peak_tight_tension_N"] for r in rows], "s-", label="peak tight-span tension")
    ax.plot(rpm, [r["peak_tensioner_force_N"] for r in rows], "^-", label="peak tensioner force")
    fb = rows[0]["force_boundary"]
    ax.axhline(fb["allowable_plunger_force_N"], color="k", ls="--", lw=0.8,
               label=f"Eq. (21) boundary for {fb['allowable_chain_tension_N']:.0f} N chain tension")
    out = [r["rpm"] for r in rows if not r.get("in_model_range", True)]
    for i, x in enumerate(out):
        ax.axvspan(x - 250, x + 250, color="0.85", zorder=0,
                   label="outside the model's range (span runs off the shoe's face)" if i == 0 else None)
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("force [N]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--level", default="fast", choices=["fast", "detailed"])
    ap.add_argument("--rpm", default="1000,2000,3000,4000,5000,6000")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--progress", action="store_true", help="a progress bar over the jobs")
    a, extra = ap.parse_known_args(argv)
    rpms = [float(x) for x in a.rpm.split(",")]
    os.makedirs(a.out, exist_ok=True)
    work = [(a.level, r, os.path.join(a.out, f"{a.level}-{r:g}rpm"), extra) for r in rpms]
    rows = []
    t0 = time.perf_counter()
    with cf.ProcessPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(job, w): w for w in work}
        for i, fut in enumerate(cf.as_completed(futs), 1):
            rows.append(fut.result())
            if a.progress:
                n = len(work)
                bar = "#" * int(30 * i / n)
                print(f"\r[{bar:<30}] {i}/{n} jobs ({time.perf_counter() - t0:.0f} s)",
                      end="\n" if i == n else "", file=sys.stderr, flush=True)
    rows.sort(key=lambda r: r["rpm"])
    keys = ["rpm", "peak_slack_tension_N", "peak_tight_tension_N", "peak_top_tension_N",
            "peak_tensioner_force_N", "mean_tensioner_force_N", "peak_chamber_pressure_MPa",
            "real_time_factor", "fmu_time_share", "in_model_range"]
    with open(os.path.join(a.out, "sweep.csv"), "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(f"{r[k]:.6g}" for k in keys) + "\n")
    plot_peaks(os.path.join(a.out, "peaks.png"), rows)
    summ = dict(level=a.level, jobs=[{k: r[k] for k in keys} for r in rows],
                peak_slack_tension_N=max(r["peak_slack_tension_N"] for r in rows),
                peak_tensioner_force_N=max(r["peak_tensioner_force_N"] for r in rows),
                real_time_factor=max(r["real_time_factor"] for r in rows),
                real_time_factor_means="the slowest job's wall s per simulated s (Exudyn solve with the FMU)",
                fmu_time_share=sum(r["fmu_seconds"] for r in rows) / sum(r["wall_s"] for r in rows),
                wall_s=time.perf_counter() - t0,
                rpm_outside_model_range=[r["rpm"] for r in rows if not r.get("in_model_range", True)])
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summ, f, indent=1)
    print(a.out)
    failed = [r["rpm"] for r in rows if r.get("solver_error")]
    if failed:
        print(f"sweep: the solver failed at {failed} rpm (see their summary.json)", file=sys.stderr)
        sys.exit(3)


if __name__ == "__main__":
    main()
