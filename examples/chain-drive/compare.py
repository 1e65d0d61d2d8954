#!/usr/bin/env python3
"""The fast drive against the detailed one at one speed, from two job folders:

    python compare.py --fast DIR --detailed DIR --out DIR

Writes compare.json (peaks, means, ranges of both and their ratios) and compare.png (tensions
and tensioner force over the crank angle of the recorded revolution)."""
from __future__ import annotations

import argparse
import csv
import json
import os

import numpy as np


def load(d):
    with open(os.path.join(d, "timeseries.csv")) as f:
        r = csv.reader(f)
        cols = next(r)
        rows = np.array([[float(x) for x in row] for row in r])
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    return {c: rows[:, i] for i, c in enumerate(cols)}, s


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--fast", required=True)
    ap.add_argument("--detailed", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    tf, sf = load(a.fast)
    td, sd = load(a.detailed)
    os.makedirs(a.out, exist_ok=True)
    out = {}
    for key in ("tight_tension", "slack_tension", "top_tension", "tensioner_force", "stroke",
                "chamber_p"):
        f, d = tf[key], td[key]
        out[key] = dict(fast=dict(mean=float(f.mean()), max=float(f.max()), min=float(f.min()),
                                  std=float(f.std())),
                        detailed=dict(mean=float(d.mean()), max=float(d.max()), min=float(d.min()),
                                      std=float(d.std())))
    out["fast_summary"] = {k: sf[k] for k in ("rpm", "window", "real_time_factor")}
    out["detailed_summary"] = {k: sd[k] for k in ("rpm", "window", "real_time_factor")}
    with open(os.path.join(a.out, "compare.json"), "w") as f:
        json.dump(out, f, indent=1)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for tab, name, ls in ((tf, "fast", "-"), (td, "detailed", "--")):
        deg = np.degrees(tab["crank_angle"]) % 360.0
        o = np.argsort(deg)
        ax[0].plot(deg[o], tab["tight_tension"][o], ls, label=f"tight, {name}")
        ax[1].plot(deg[o], tab["slack_tension"][o], ls, label=f"slack, {name}")
        ax[2].plot(deg[o], tab["tensioner_force"][o], ls, label=f"plunger.F, {name}")
    for a_, yl in zip(ax, ("tight span [N]", "slack span [N]", "tensioner [N]")):
        a_.set_ylabel(yl)
        a_.grid(alpha=0.3)
        a_.legend(fontsize=8)
    ax[2].set_xlabel("crank angle [deg] (recorded revolution)")
    ax[0].set_title(f"fast vs detailed drive, {sf['rpm']:g} rpm")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "compare.png"), dpi=90)
    print(a.out)


if __name__ == "__main__":
    main()
