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
COUPLINGS = ["explicit", "fd3", "stabilised", "impulse", "impulse-momentum", "impulse-iterated",
             "iterated", "force-driven"]
# steps at which only the reference coupling (explicit) runs: the other couplings agree with
# it there (measured before, docs/coupling.md) and these cells are the grid's most expensive
FINE_STEPS = [1e-6, 2e-6]
FREQ = 150.0
S_DIVERGED = 0.05  # m: a stroke beyond this is a diverged host (the FMU's range is 0.1 m)


def measure(s: np.ndarray, F: np.ndarray, h: float, window_cycles: int,
            Fm: np.ndarray | None = None, Fx: np.ndarray | None = None) -> dict:
    """Peak of the step-end force samples, mean stroke, stroke amplitude over the window;
    with ``Fm`` (the FMU's step-mean force of each step) also its peak, with ``Fx`` (the
    FMU's largest force of each step, plunger.FMax) the peak of that."""
    n = int(round(window_cycles / FREQ / h))
    s, F = s[-n:], F[-n:]
    out = {"peak_F": float(F.max()), "mean_s": float(s.mean()),
           "amp_s": float(0.5 * (s.max() - s.min())), "peak_Fmean": math.nan,
           "peak_Fmax": math.nan}
    if Fm is not None and np.isfinite(Fm[-n:]).all():
        out["peak_Fmean"] = float(Fm[-n:].max())
    if Fx is not None and np.isfinite(Fx[-n:]).all():
        out["peak_Fmax"] = float(Fx[-n:].max())
    return out


def sampled_reference(F_all: np.ndarray, h_ref: float, h: float, window_cycles: int) -> dict:
    """The reference's force (all its samples, at t = (i+1) h_ref) seen at a coarse step's
    times t = k h over the measuring window: the peak of those samples (what a step-end
    sampled run would show with no coupling error) and the peak of the mean over each coarse
    step (trapezoid of the fine samples; compare with the FMU's plunger.FMean)."""
    r = int(round(h / h_ref))
    nan = {"ref_peak_sampled": math.nan, "ref_peak_mean": math.nan}
    if r < 1 or abs(r * h_ref - h) > 1e-9 * h:
        return nan
    n = int(round(window_cycles / FREQ / h))
    end = F_all[r - 1::r]
    G = np.concatenate([[F_all[0]], F_all])          # F at t = 0 ~ the first sample
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (G[1:] + G[:-1]))]) * h_ref
    means = (cum[r::r] - cum[0:len(cum) - r:r][:len(cum[r::r])]) / h
    return {"ref_peak_sampled": float(end[-n:].max()), "ref_peak_mean": float(means[-n:].max())}


def run_cell(fmu: str, coupling: str, m: float, h: float, t_end: float, s_eq: float,
             window_cycles: int, keep_series: bool = False) -> dict:
    """One simulation; never raises: an unstable run is reported as such."""
    host = MassChainLoad(m=m, s=s_eq)
    row = {"coupling": coupling, "m": m, "h": h, "stable": False, "failure": "",
           "t_fail": math.nan, "peak_F": math.nan, "mean_s": math.nan, "amp_s": math.nan}
    n = int(round(t_end / h))
    S = np.empty(n)
    F = np.empty(n)
    Fm = np.full(n, np.nan)
    Fx = np.full(n, np.nan)
    tic = time.perf_counter()
    port = FmuPort(fmu)
    c = make_coupling(coupling)
    row["coupling_used"] = c.name
    fmu_steps = 0
    i = 0
    mean_out = port.has_mean()
    try:
        c.start(port, host)
        for i in range(n):
            r = c.step(port, host, h)
            fmu_steps += r.fmu_steps
            S[i], F[i], Fx[i] = host.s, r.F, r.F_max
            if mean_out:
                Fm[i] = r.F_mean if math.isfinite(r.F_mean) else port.mean()[0]
            if not (abs(host.s) < S_DIVERGED and math.isfinite(host.v)):
                raise FloatingPointError(f"host diverged: s = {host.s:.4g} m, v = {host.v:.4g} m/s")
        row.update(measure(S, F, h, window_cycles, Fm if mean_out else None, Fx))
        row["stable"] = True
        if keep_series:
            row["series_F"] = F.copy()
        if hasattr(c, "work_fmu"):
            row["work_fmu"], row["work_load"] = c.work_fmu, c.work_load
            row["work_carry"] = c.work_carry
            row["energy_change"] = c.host_energy(host) - c.energy0
            row["unconverged"] = c.unconverged
            row["substepped"] = c.substepped
            row["momentum_dropped"] = c.momentum_dropped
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
    row["clamps"] = port.clamps
    if hasattr(c, "unconverged"):
        row["unconverged"] = c.unconverged
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fmu", default=default_fmu_path())
    ap.add_argument("--masses", default=",".join(map(str, MASSES)))
    ap.add_argument("--steps", default=",".join(map(str, STEPS)))
    ap.add_argument("--couplings", default=",".join(COUPLINGS))
    ap.add_argument("--fine-steps", default=",".join(map(str, FINE_STEPS)),
                    help="steps run with the reference coupling only ('' for all)")
    ap.add_argument("--time", type=float, default=0.25, help="simulated time, s")
    ap.add_argument("--window", type=int, default=10, help="load cycles measured at the end")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(REPO_ROOT / "docs" / "img"))
    ap.add_argument("--tag", default="", help="suffix of the output files")
    ap.add_argument("--from-csv", default="", help="only redraw figures/tables from this CSV")
    ap.add_argument("--pulse-figure", action="store_true",
                    help="only draw docs/img/coupling-pulse.png (the force pulse at 1e-4 s)")
    a = ap.parse_args(argv)
    if a.pulse_figure:
        pulse_figure(a.fmu, Path(a.out), tag=a.tag)
        return 0
    if a.from_csv:   # redraw the figures and tables from a grid's CSV
        rows = []
        with open(a.from_csv) as fh:
            for r in csv.DictReader(fh):
                for k, v in r.items():
                    if k in ("coupling", "coupling_used", "failure"):
                        continue
                    r[k] = (v == "True") if k == "stable" else (float(v) if v else math.nan)
                rows.append(r)
        couplings = [c for c in dict.fromkeys(r["coupling"] for r in rows)]
        masses = sorted({r["m"] for r in rows})
        steps = sorted({r["h"] for r in rows})
        print(doc_tables(rows, couplings, masses, steps, {}, math.nan, a.jobs))
        plot(rows, couplings, masses, steps, Path(a.out), a.tag)
        return 0
    masses = [float(x) for x in a.masses.split(",")]
    steps = [float(x) for x in a.steps.split(",")]
    couplings = a.couplings.split(",")
    probe = FmuPort(a.fmu)
    has_jac, has_mean = probe.has_jacobian(), probe.has_mean()
    probe.terminate()
    if "stabilised" in couplings and not has_jac:
        print(f"{a.fmu} has no Jacobian outputs: 'stabilised' runs as 'stabilised-fd' "
              f"(rolled-back finite difference, three FMU steps: development only)")
        couplings = ["stabilised-fd" if c == "stabilised" else c for c in couplings]
    if not has_mean:
        dropped = [c for c in couplings if c.startswith("impulse")]
        if dropped:
            print(f"{a.fmu} has no plunger.FMean outputs: {', '.join(dropped)} not run")
        couplings = [c for c in couplings if not c.startswith("impulse")]
    ref_coupling = "explicit"
    h_ref = min(steps)
    fine = [float(x) for x in a.fine_steps.split(",") if x]

    t0 = time.perf_counter()
    s_eq, F_eq = static_equilibrium(a.fmu, MassChainLoad(m=1.0))
    print(f"static equilibrium: s = {s_eq * 1e3:.6f} mm, F = {F_eq:.4f} N "
          f"(chain {MassChainLoad(m=1.0).chain(s_eq):.4f} N)")
    cells = [(c, m, h) for m in masses for h in steps for c in couplings
             if c == ref_coupling or not any(abs(h - f) <= 1e-12 for f in fine)]
    cells.sort(key=lambda x: (x[2], "iterated" not in x[0]))  # the longest first
    rows = []
    with cf.ProcessPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(run_cell, a.fmu, c, m, h, a.time, s_eq, a.window,
                          c == ref_coupling and h == h_ref): (c, m, h)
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
    window_cycles = a.window
    for r in rows:
        ref = refs.get(r["m"])
        for k, e in (("peak_F", "err_peak_F"), ("mean_s", "err_mean_s"), ("amp_s", "err_amp_s")):
            r[e] = (r[k] / ref[k] - 1.0) if (ref and r["stable"]) else math.nan
        # sampling loss vs coupling error: the reference seen at this cell's step-end times
        sr = sampled_reference(ref["series_F"], h_ref, r["h"], window_cycles) if ref \
            else {"ref_peak_sampled": math.nan, "ref_peak_mean": math.nan}
        r.update(sr)
        r["ref_sampling_loss"] = sr["ref_peak_sampled"] / ref["peak_F"] - 1.0 if ref else math.nan
        r["err_peak_F_sampled"] = r["peak_F"] / sr["ref_peak_sampled"] - 1.0 \
            if r["stable"] else math.nan
        r["err_peak_Fmean"] = r.get("peak_Fmean", math.nan) / sr["ref_peak_mean"] - 1.0 \
            if r["stable"] else math.nan
        r["err_peak_Fmax"] = r.get("peak_Fmax", math.nan) / ref["peak_F"] - 1.0 \
            if (ref and r["stable"]) else math.nan
    for r in rows:
        r.pop("series_F", None)
    rows.sort(key=lambda r: (couplings.index(r["coupling"]), r["m"], r["h"]))

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / f"coupling-grid{a.tag}.csv"
    keys = ["coupling", "coupling_used", "m", "h", "stable", "peak_F", "mean_s", "amp_s",
            "err_peak_F", "err_mean_s", "err_amp_s", "ref_peak_sampled", "ref_sampling_loss",
            "err_peak_F_sampled", "peak_Fmean", "ref_peak_mean", "err_peak_Fmean",
            "peak_Fmax", "err_peak_Fmax",
            "fmu_steps_per_host_step", "clamps", "unconverged", "work_fmu", "work_load",
            "work_carry", "energy_change", "substepped", "momentum_dropped", "wall_s", "fmu_s", "t_fail", "failure"]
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
    print(doc_tables(rows, couplings, masses, steps, refs, wall, a.jobs))
    plot(rows, couplings, masses, steps, out, a.tag)
    return 0


def _fmax(r: dict) -> str:
    """`` (FMax +0.1)``: the error of the peak of plunger.FMax, where the cell has it."""
    e = r.get("err_peak_Fmax", math.nan)
    return f" (FMax {100 * e:+.1f})" if isinstance(e, float) and math.isfinite(e) else ""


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


def doc_tables(rows, couplings, masses, steps, refs, wall, jobs) -> str:
    """The Markdown of docs/coupling.md: per coupling the h x m table of errors, and the
    1e-4 s summary with both peak-force measures."""
    L = [f"Grid wall time {wall:.0f} s on {jobs} processes, "
         f"{sum(r['wall_s'] for r in rows):.0f} s of cell time.", ""]
    for c in couplings:
        rr = [r for r in rows if r["coupling"] == c]
        if not rr:
            continue
        sp = [r["fmu_steps_per_host_step"] for r in rr if r["stable"]]
        name = rr[0]["coupling_used"]
        L.append(f"**{name}** (FMU steps per host step {min(sp, default=math.nan):.2f}-"
                 f"{max(sp, default=math.nan):.2f}; wall time of its {len(rr)} cells "
                 f"{sum(r['wall_s'] for r in rr):.0f} s). Errors in % of peak force (step-end "
                 f"samples vs the fine reference) / mean stroke / stroke amplitude:")
        L.append("")
        L.append("| h s | " + " | ".join(f"{m:g} kg" for m in masses) + " |")
        L.append("|---|" + "---|" * len(masses))
        for h in steps:
            cells = []
            for m in masses:
                x = [r for r in rr if r["m"] == m and r["h"] == h]
                if not x:
                    cells.append("")
                elif not x[0]["stable"]:
                    cells.append(f"**unstable** (t={x[0]['t_fail']:.3g} s)")
                else:
                    r = x[0]
                    cells.append(f"{100 * r['err_peak_F']:+.1f}{_fmax(r)} / "
                                 f"{100 * r['err_mean_s']:+.1f} / {100 * r['err_amp_s']:+.1f}")
            if any(cells):
                L.append(f"| {h:.0e} | " + " | ".join(cells) + " |")
        L.append("")
    for h in (1e-4,):
        L.append(f"At h = {h:g} s: error of the step-end peak vs the fine reference's peak "
                 f"(the targets) [vs the reference sampled at the same times]; mean stroke; "
                 f"amplitude; FMU steps per host step. Sampling loss of the reference itself:"
                 f" " + ", ".join(
                     f"{m:g} kg {100 * x[0]['ref_sampling_loss']:+.2f} %"
                     for m in masses for x in [[r for r in rows if r['m'] == m and
                                                r['h'] == h and r['stable']]] if x) + ".")
        L.append("")
        L.append("| coupling | " + " | ".join(f"{m:g} kg" for m in masses) + " |")
        L.append("|---|" + "---|" * len(masses))
        for c in couplings:
            cells = []
            for m in masses:
                x = [r for r in rows if r["coupling"] == c and r["m"] == m and r["h"] == h]
                if not x:
                    cells.append("")
                elif not x[0]["stable"]:
                    cells.append(f"**unstable** (t={x[0]['t_fail']:.3g} s)")
                else:
                    r = x[0]
                    cells.append(f"{100 * r['err_peak_F']:+.1f} [{100 * r['err_peak_F_sampled']:+.1f}]"
                                 f"{_fmax(r)} / {100 * r['err_mean_s']:+.1f}"
                                 f" / {100 * r['err_amp_s']:+.1f}"
                                 f" ({r['fmu_steps_per_host_step']:.1f})")
            name = next((r["coupling_used"] for r in rows if r["coupling"] == c), c)
            L.append(f"| {name} | " + " | ".join(cells) + " |")
        L.append("")
    return "\n".join(L)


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
                errs = [abs(r[k]) for k in ("err_peak_F", "err_mean_s", "err_amp_s")]
                ok = r["stable"] and all(math.isfinite(e) and e <= 1.0 for e in errs)
                grid[masses.index(r["m"]), steps.index(r["h"])] = \
                    1.0 if ok else (0.5 if r["stable"] else 0.0)
        ax.imshow(grid, cmap="RdYlGn", vmin=0, vmax=1, aspect="auto", origin="lower")
        ax.set_xticks(range(len(steps)), [f"{h:.0e}" for h in steps], rotation=90, fontsize=7)
        ax.set_yticks(range(len(masses)), [f"{m:g}" for m in masses])
        ax.set_title(rows[[r["coupling"] for r in rows].index(c)]["coupling_used"], fontsize=9)
        ax.set_xlabel("h, s")
    axes[0][0].set_ylabel("m, kg")
    fig.suptitle("Stable (green) / bounded but an error beyond 100 % (yellow) / FMU error or "
                 "divergence (red); white: not run", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / f"coupling-stability{tag}.png", dpi=110)
    plt.close(fig)


def pulse_figure(fmu: str, out: Path, masses=(0.05, 0.3), h: float = 1e-4,
                 couplings=("stabilised", "impulse", "impulse-iterated"), t_end: float = 0.25,
                 tag: str = "") -> None:
    """docs/img/coupling-pulse.png: one load cycle at the end of the run, the reference's
    force (explicit, 1e-6 s), its samples at the coarse step's times, and each coupling's
    step-end force samples and step-mean force (FMean, as steps) at h."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s_eq, _ = static_equilibrium(fmu, MassChainLoad(m=1.0))

    def run(c, m, hh):
        host = MassChainLoad(m=m, s=s_eq)
        port = FmuPort(fmu)
        cp = make_coupling(c)
        n = int(round(t_end / hh))
        F, Fm = np.empty(n), np.full(n, np.nan)
        try:
            cp.start(port, host)
            for i in range(n):
                r = cp.step(port, host, hh)
                F[i] = r.F
                Fm[i] = r.F_mean if math.isfinite(r.F_mean) else (
                    port.mean()[0] if port.has_mean() else math.nan)
        finally:
            port.terminate()
        return (np.arange(1, n + 1) * hh), F, Fm

    fig, axes = plt.subplots(len(masses), 1, figsize=(9, 3.6 * len(masses)), squeeze=False)
    for ax, m in zip(axes[:, 0], masses):
        t, F, _ = run("explicit", m, 1e-6)
        # the cycle with the largest force in the last 1/150 s, +-1.5 ms around the peak
        w = t > t_end - 1.0 / FREQ
        tp = t[w][np.argmax(F[w])]
        sel = (t > tp - 1.5e-3) & (t < tp + 1.5e-3)
        ax.plot(1e3 * t[sel], F[sel], "k-", lw=1.2, label="reference (explicit, 1e-6 s)")
        r = int(round(h / 1e-6))
        ts, Fs = t[r - 1::r], F[r - 1::r]
        ss = (ts > tp - 1.5e-3) & (ts < tp + 1.5e-3)
        ax.plot(1e3 * ts[ss], Fs[ss], "ko", mfc="none", ms=7,
                label=f"reference sampled every {h:g} s")
        for c, col in zip(couplings, ["C0", "C1", "C2", "C3"]):
            try:
                tc, Fc, Fmc = run(c, m, h)
            except Exception as exc:  # an unstable coupling is left out of the figure
                print(f"pulse figure: {c} at {m} kg failed: {exc}")
                continue
            sc = (tc > tp - 1.5e-3) & (tc < tp + 1.5e-3)
            ax.plot(1e3 * tc[sc], Fc[sc], "o-", color=col, ms=4, lw=0.8,
                    label=f"{c}: step-end F")
            if np.isfinite(Fmc[sc]).any():
                ax.step(1e3 * tc[sc], Fmc[sc], where="pre", color=col, lw=0.8, ls="--",
                        label=f"{c}: step-mean FMean")
        ax.set_title(f"{m:g} kg, h = {h:g} s (the coarse runs' own peaks need not line up "
                     f"in time with the reference's)", fontsize=9)
        ax.set_xlabel("t, ms")
        ax.set_ylabel("plunger.F, N")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(out / f"coupling-pulse{tag}.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
