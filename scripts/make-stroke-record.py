#!/usr/bin/env python3
"""Writes data/stroke/two-orders-3000rpm.csv, the example record of `tensioner rig --stroke`.

One crank revolution at 3000 rpm (20 ms) of a plunger stroke made of the drive's 2nd and 4th
orders, 0.15 mm at 100 Hz and 0.05 mm at 200 Hz, sampled at 10 kHz as a displacement sensor
would give it: white noise of 1 um RMS (a fixed, self-contained generator, so the file is the
same on every machine) and 0.1 um resolution. The last row closes the revolution (its phase is
the first row's), as `--repeat` expects. Time in ms, stroke in mm, as the header says.

usage: scripts/make-stroke-record.py [--noise MM] [OUT]
  OUT      default data/stroke/two-orders-3000rpm.csv
  --noise  RMS of the noise in mm (default 0.001; 0 gives the clean record, the reference of
           the smoothing comparison in docs/cli.md)
"""

import argparse
import math
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FS = 10_000.0          # Hz
PERIOD = 0.020         # s: one revolution at 3000 rpm
NOISE = 1e-3           # mm RMS, the default


def uniform(state):
    """The next (state, uniform in (0, 1)) of a 64-bit linear congruential generator (Knuth's
    MMIX constants)."""
    state = (6364136223846793005 * state + 1442695040888963407) % 2**64
    return state, ((state >> 11) + 0.5) / 2**53


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default=str(ROOT / "data/stroke/two-orders-3000rpm.csv"))
    ap.add_argument("--noise", type=float, default=NOISE)
    a = ap.parse_args()
    out = Path(a.out)
    n = round(PERIOD * FS)
    state, rows = 20261216, ["time[ms],stroke[mm]"]
    for i in range(n + 1):
        t = i / FS
        s = 0.15 * math.sin(2 * math.pi * 100 * t) + 0.05 * math.sin(2 * math.pi * 200 * t + 0.6)
        state, u1 = uniform(state)
        state, u2 = uniform(state)
        s += a.noise * math.sqrt(-2 * math.log(u1)) * math.cos(2 * math.pi * u2)   # Box-Muller
        rows.append(f"{t * 1e3:.1f},{s:.4f}")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(rows) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
