#!/usr/bin/env python3
"""docs/img/chain-tension.png: span tensions and the tensioner force over the crank angle,
from a fast-drive job folder (and a sweep folder for the peaks against speed, optional).

    python plot_readme.py --job DIR [--sweep DIR] [--out docs/img/chain-tension.png]
"""
import argparse
import csv
import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--job", required=True)
    ap.add_argument("--sweep")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "img", "chain-tension.png"))
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with open(os.path.join(a.job, "timeseries.csv")) as f:
        r = csv.reader(f)
        cols = next(r)
        rows = np.array([[float(x) for x in row] for row in r])
    t = {c: rows[:, i] for i, c in enumerate(cols)}
    s = json.load(open(os.path.join(a.job, "summary.json")))
    deg = np.degrees(t["crank_angle"] - t["crank_angle"][0])
    n = 3 if a.sweep else 2
    fig, ax = plt.subplots(n, 1, figsize=(8, 3.0 * n))
    ax[0].plot(deg, t["tight_tension"], label="tight span (guide)")
    ax[0].plot(deg, t["slack_tension"], label="slack span (tensioner arm)")
    ax[0].set_ylabel("chain tension [N]")
    ax[0].legend(fontsize=8, loc="upper right")
    ax[0].set_title(f"fast drive, {s['rpm']:g} rpm, {s['coupling']} coupling, h = {s['h_s']:g} s "
                    f"({s['window']})", fontsize=9)
    ax[1].plot(deg, t["tensioner_force"], "k", label="plunger.F (FMU)")
    eq21 = 2 * t["shoe_tension"] * t["Lt"] * np.cos(t["theta"]) / t["L"]
    ax[1].plot(deg, eq21, "tab:red", lw=0.8, label="Eq. (21) from the slack tension (quasi-static)")
    ax[1].set_ylabel("tensioner force [N]")
    ax[1].set_xlabel("crank angle [deg]")
    ax[1].legend(fontsize=8, loc="upper right")
    for x in ax[:2]:
        x.grid(alpha=0.3)
    if a.sweep:
        sw = json.load(open(os.path.join(a.sweep, "summary.json")))["jobs"]
        rpm = [j["rpm"] for j in sw]
        ax[2].plot(rpm, [j["peak_slack_tension_N"] for j in sw], "o-", label="peak slack tension")
        ax[2].plot(rpm, [j["peak_tight_tension_N"] for j in sw], "s-", label="peak tight tension")
        ax[2].plot(rpm, [j["peak_tensioner_force_N"] for j in sw], "^-", label="peak tensioner force")
        for i, x in enumerate(j["rpm"] for j in sw if not j.get("in_model_range", True)):
            ax[2].axvspan(x - 250, x + 250, color="0.85", zorder=0,
                          label="outside the model's range" if i == 0 else None)
        ax[2].set_xlabel("engine speed [rpm]")
        ax[2].set_ylabel("peak [N]")
        ax[2].set_yscale("log")
        ax[2].grid(alpha=0.3)
        ax[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=100)
    print(a.out)


if __name__ == "__main__":
    main()
