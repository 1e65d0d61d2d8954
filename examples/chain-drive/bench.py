#!/usr/bin/env python3
"""Speed of both levels: wall-clock seconds of the Exudyn solve (the FMU included) per
simulated second, and the share of it spent inside the FMU's calls (FmuPort.fmu_seconds:
perf_counter around every fmi2 call). A benchmark, not a test: the numbers depend on the
machine and on what else runs on it.

    python bench.py [--short] [--rpm 3000] [--out bench.json]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import drive_job  # noqa: E402
from drive import Drive  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--short", action="store_true", help="fast 20 ms, detailed 1 ms")
    ap.add_argument("--rpm", type=float, default=3000.0)
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    cases = [("fast", "stabilised", 0.02 if a.short else 0.2),
             ("fast", "explicit", 0.02 if a.short else 0.1),
             ("detailed", "stabilised", 0.001 if a.short else 0.01)]
    rows = []
    for level, cpl, t_end in cases:
        s, _, _ = drive_job.run_job(level, a.rpm, None, cpl, 1e-5, t_end=t_end, drive=Drive(),
                                    quiet=True)
        rows.append(dict(level=level, coupling=s["coupling"], rpm=a.rpm, h_s=1e-5,
                         simulated_s=t_end, wall_s=s["wall_s"],
                         wall_s_per_simulated_s=s["real_time_factor"],
                         fmu_seconds=s["fmu_seconds"], fmu_steps=s["fmu_steps"],
                         fmu_time_share=s["fmu_time_share"], build_s=s["build_s"]))
        r = rows[-1]
        print(f"{level:9s} {r['coupling']:14s} {t_end * 1e3:6.1f} ms simulated: "
              f"{r['wall_s_per_simulated_s']:9.1f} s wall per simulated s, FMU share "
              f"{100 * r['fmu_time_share']:5.1f} % ({r['fmu_steps']} fmi2DoStep), build {r['build_s']:.1f} s")
    out = dict(cases=rows, machine=dict(python=platform.python_version(), cpus=os.cpu_count(),
                                        platform=platform.platform()))
    if a.out:
        with open(a.out, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
