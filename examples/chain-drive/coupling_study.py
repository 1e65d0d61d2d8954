"""The coupling of the tensioner FMU to a mass-chain-load host, measured over a grid of
inertias, communication steps and couplings (docs/coupling.md).

The loop: a mass m on the plunger, the chain as a tension-only spring (2e5 N/m, 400 N preload
at s = 0) pulling it into the housing, a 300 N load at 150 Hz; started from the static
equilibrium. Measured over the last ``--window`` load cycles of ``--time`` s: peak force, mean
stroke, stroke amplitude ((max - min)/2), against the 1e-6 s run of the explicit loop.

    python examples/chain-drive/coupling_study.py            # the full grid, 2 processes
    python examples/chain-drive/coupling_study.py --masses 0.3 --steps 1e-6,1e-4 --couplings explicit,stabilised

Writes docs/img/coupling-grid.csv, docs/img/coupling-errors.png, docs/img/coupling-stability.png
and prints the Markdown table. FMU: --fmu, else $HYDRAULIC_TENSIONER_FMU, else
target/fmu/HydraulicTensioner.fmu.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from coupling import (REPO_ROOT, FmuPort, FmuStepError, MassChainLoad,  # noqa: E402
                      default_fmu_path, make_coupling, static_equilibrium)

MASSES = [0.02, 0.05, 0.1, 0.3, 1.0]
STEPS = [1e-6, 2e-6, 5e-6, 1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3]
COUPLINGS = ["explicit", "fd3", "stabilised", "iterated"]
FREQ = 150.0
S_DIVERGED = 0.05  # m: a stroke beyond this is a diverged host (the FMU's range is 0.1 m)


def measure(s: np.ndarray, F: np.ndarray, h: float, window_cycles: int) -> dict:
    n = int(round(window_cycles / FREQ / h))
    s, F = s[-n:], F[-n:]
    return {"peak_F": float(F.max()), "mean_s": float(s.mean()),
            "amp_s": float(0.5 * (s.max() - s.min()))}


def run_cell(fmu: str, coupling: str, m: float, h: float, t_end: float, s_eq: float,
             window_cycles: int) -> dict:
    """One simulation; never raises: an unstable run is reported as such."""
    host = MassChainLoad(m=m, s=s_eq)
    row = {"coupling": coupling, "m": m, "h": h, "stable": False, "failure": "",
           "t_fail": math.nan, "peak_F": math.nan, "mean_s": math.nan, "amp_s": math.nan}
    n = int(round(t_end / h))
    S = np.empty(n)
    F = np.empty(n)
    tic = time.perf_counter()
    port = FmuPort(fmu)
    c = make_coupling(coupling)
    row["coupling_used"] = c.name
    fmu_steps = 0
    i = 0
    try:
        c.start(port, host)
        for i in range(n):
            r = c.step(port, host, h)
            fmu_steps += r.fmu_steps
            S[i], F[i] = host.s, r.F
            if not (abs(host.s) < S_DIVERGED and math.isfinite(host.v)):
                raise FloatingPointError(f"host diverged: s = {host.s:.4g} m, v = {host.v:.4g} m/s")
        row.update(measure(S, F, h, window_cycles))
        row["stable"] = True
    except FmuStepError as e:
        row["failure"] = f"FmuStepError: {e.function}: {e.log[-1] if e.log else ''}"
        row["t_fail"] = e.t
    except (FloatingPointError, ZeroDivisionError, OverflowError, ValueError) as e:
        row["failure"] = f"{type(e).__name__}: {e}"
        row["t_fail"] = host.t
    finally:
        port.terminate()
    row["wall_s"] = time.perf_counter() - tic
    row["fmu_s"] = port.fmu_seconds
    row["fmu_steps_per_host_step"] = fmu_steps / max(i + 1, 1)
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fmu", default=default_fmu_path())
    ap.add_argument("--masses", default=",".join(map(str, MASSES)))
    ap.add_argument("--steps", default=",".join(map(str, STEPS)))
    ap.add_argument("--couplings", default=",".join(COUPLINGS))
    ap.add_argument("--time", type=float, default=0.25, help="simulated time, s")
    ap.add_argument("--window", type=int, default=10, help="load cycles measured at the end")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(REPO_ROOT / "docs" / "img"))
    ap.add_argument("--tag", default="", help="suffix of the output files")
    a = ap.parse_args(argv)
    masses = [float(x) for x in a.masses.split(",")]
    steps = [float(x) for x in a.steps.split(",")]
    couplings = a.couplings.split(",")
    if "stabilised" in couplings and not FmuPort(a.fmu).has_jacobian():
        print(f"{a.fmu} has no Jacobian outputs: 'stabilised' runs as 'stabilised-fd' "
              f"(rolled-back finite difference, three FMU steps: development only)")
        couplings = ["stabilised-fd" if c == "stabilised" else c for c in couplings]
    ref_coupling = "explicit"
    h_ref = min(steps)

    t0 = time.perf_counter()
    s_eq, F_eq = static_equilibrium(a.fmu, MassChainLoad(m=1.0))
    print(f"static equilibrium: s = {s_eq * 1e3:.6f} mm, F = {F_eq:.4f} N "
          f"(chain {MassChainLoad(m=1.0).chain(s_eq):.4f} N)")
    cells = [(c, m, h) for m in masses for h in steps for c in couplings]
    cells.sort(key=lambda x: (x[2], x[0] != "iterated"))  # the longest first
    rows = []
    with cf.ProcessPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(run_cell, a.fmu, c, m, h, a.time, s_eq, a.window): (c, m, h)
                for c, m, h in cells}
        for f in cf.as_completed(futs):
            r = f.result()
            rows.append(r)
            print(f"  {r['coupling']:>14} m={r['m']:<5} h={r['h']:.0e} "
                  f"{'ok ' if r['stable'] else 'FAIL'} {r['wall_s']:6.1f} s {r['failure'][:90]}",
                  flush=True)
    wall = time.perf_counter() - t0

    refs = {}
    for r in rows:
        if r["coupling"] == ref_coupling and r["h"] == h_ref and r["stable"]:
            refs[r["m"]] = r
    for r in rows:
        ref = refs.get(r["m"])
        for k, e in (("peak_F", "err_peak_F"), ("mean_s", "err_mean_s"), ("amp_s", "err_amp_s")):
            r[e] = (r[k] / ref[k] - 1.0) if (ref and r["stable"]) else math.nan
    rows.sort(key=lambda r: (couplings.index(r["coupling"]), r["m"], r["h"]))

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / f"coupling-grid{a.tag}.csv"
    keys = ["coupling", "coupling_used", "m", "h", "stable", "peak_F", "mean_s", "amp_s",
            "err_peak_F", "err_mean_s", "err_amp_s", "fmu_steps_per_host_step", "wall_s",
            "fmu_s", "t_fail", "failure"]
    with open(csv_path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {csv_path}; grid wall time {wall:.0f} s on {a.jobs} processes")

    # explicit vs iterated at the reference step
    for m in masses:
        it = [r for r in rows if r["coupling"] == "iterated" and r["m"] == m and r["h"] == h_ref]
        if it and m in refs and it[0]["stable"]:
            r = it[0]
            print(f"m={m}: iterated vs explicit at {h_ref:g} s: peak {r['err_peak_F']:+.2e}, "
                  f"mean stroke {r['err_mean_s']:+.2e}, amplitude {r['err_amp_s']:+.2e}")
    print(markdown_table(rows, couplings, masses, steps))
    plot(rows, couplings, masses, steps, out, a.tag)
    return 0


def _pct(x: float) -> str:
    return "" if not math.isfinite(x) else f"{100 * x:+.2f}"


def markdown_table(rows, couplings, masses, steps) -> str:
    lines = ["| coupling | m kg | h s | stable | peak F N | err peak % | mean s mm | err mean % "
             "| amp mm | err amp % | FMU steps/step | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['coupling_used']} | {r['m']:g} | {r['h']:.0e} | "
            f"{'yes' if r['stable'] else 'NO (t=%.4g s)' % r['t_fail']} | "
            f"{r['peak_F']:.1f} | {_pct(r['err_peak_F'])} | {r['mean_s'] * 1e3:.4f} | "
            f"{_pct(r['err_mean_s'])} | {r['amp_s'] * 1e3:.4f} | {_pct(r['err_amp_s'])} | "
            f"{r['fmu_steps_per_host_step']:.2f} | {r['wall_s']:.1f} |")
    return "\n".join(lines)


def plot(rows, couplings, masses, steps, out: Path, tag: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    metrics = [("err_peak_F", "peak force"), ("err_mean_s", "mean stroke"),
               ("err_amp_s", "stroke amplitude")]
    fig, axes = plt.subplots(len(metrics), len(couplings), figsize=(4 * len(couplings), 9),
                             sharex=True, sharey=True, squeeze=False)
    for j, c in enumerate(couplings):
        for i, (k, label) in enumerate(metrics):
            ax = axes[i][j]
            for m in masses:
                rr = [r for r in rows if r["coupling"] == c and r["m"] == m and r["h"] > min(steps)]
                hs = [r["h"] for r in rr if r["stable"]]
                es = [max(abs(r[k]), 1e-6) for r in rr if r["stable"]]
                ax.loglog(hs, es, "o-", label=f"{m:g} kg")
                bad = [r["h"] for r in rr if not r["stable"]]
                ax.plot(bad, [3.0] * len(bad), "x", color=ax.lines[-1].get_color())
            ax.axhline(0.01 if k == "err_peak_F" else 0.05, color="k", lw=0.6, ls="--")
            ax.axvline(1e-4, color="grey", lw=0.6, ls=":")
            ax.grid(True, which="both", alpha=0.3)
            if i == 0:
                ax.set_title(rows[[r["coupling"] for r in rows].index(c)]["coupling_used"])
            if j == 0:
                ax.set_ylabel(f"|error| of {label}")
            if i == len(metrics) - 1:
                ax.set_xlabel("communication step h, s")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Error vs the 1e-6 s explicit run (x at the top: unstable); dashed: targets")
    fig.tight_layout()
    fig.savefig(out / f"coupling-errors{tag}.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, len(couplings), figsize=(3.2 * len(couplings), 3.2),
                             sharey=True, squeeze=False)
    for j, c in enumerate(couplings):
        ax = axes[0][j]
        grid = np.full((len(masses), len(steps)), np.nan)
        for r in rows:
            if r["coupling"] == c:
                grid[masses.index(r["m"]), steps.index(r["h"])] = 1.0 if r["stable"] else 0.0
        ax.imshow(grid, cmap="RdYlGn", vmin=0, vmax=1, aspect="auto", origin="lower")
        ax.set_xticks(range(len(steps)), [f"{h:.0e}" for h in steps], rotation=90, fontsize=7)
        ax.set_yticks(range(len(masses)), [f"{m:g}" for m in masses])
        ax.set_title(rows[[r["coupling"] for r in rows].index(c)]["coupling_used"], fontsize=9)
        ax.set_xlabel("h, s")
    axes[0][0].set_ylabel("m, kg")
    fig.suptitle("Stable (green) / FMU error or divergence (red)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / f"coupling-stability{tag}.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
