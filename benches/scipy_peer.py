#!/usr/bin/env python3
"""SciPy peer of the Rust tensioner: the same equations and parameters, solved the
straightforward way (solve_ivp with LSODA, events restart the integration), to measure the Rust
solver against.

Usage: scipy_peer.py PARAMS_JSON --cycles N --rtol R [--rtol R ...] [--reference F]
Prints one JSON object per tolerance: wall time, RHS evaluations, peak force of the last cycle
and the force at the last cycle's 401 sample times (the rig's loop grid).
The equations mirror src/model/*.rs; docs/physics.md derives them.
"""
import argparse
import json
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

P_REF = 1e5


def load_params(path):
    with open(path) as f:
        raw = json.load(f)
    out = {}
    for key, val in raw.items():
        if isinstance(val, dict) and "value" in val:
            val = val["value"]
        if isinstance(val, bool):
            val = 1.0 if val else 0.0
        if isinstance(val, (int, float)):
            out[key] = float(val)
    return out


class Tensioner:
    def __init__(self, P, supply_p, temperature, amplitude, frequency):
        self.P = P
        nu = self.walther(P["oil.nu40"], P["oil.nu100"], temperature)
        self.rho = P["oil.rho15"] / (1.0 + P["oil.thermalExpansion"] * (temperature - 288.15))
        mu = nu * self.rho
        r = P["plunger.r"]
        self.area = math.pi * r * r
        self.g_leak = (math.pi * 2 * r * P["leakage.h"] ** 3 / (12 * mu * P["leakage.L"])
                       * (1 + 1.5 * P["leakage.eccentricity"] ** 2))
        cos_a = P["checkValve.dSeat"] / (2 * P["checkValve.rBall"])
        self.sin_a, self.cos_a = math.sqrt(1 - cos_a * cos_a), cos_a
        self.ball_area = math.pi * (0.5 * P["checkValve.dSeat"]) ** 2
        self.gain = P["checkValve.Cd"] * math.sqrt(2.0 / self.rho)
        self.supply_p = supply_p
        self.amp = amplitude
        self.omega = 2 * math.pi * frequency
        self.mode = "seated"
        self.rhs_evals = 0

    @staticmethod
    def walther(nu40, nu100, T):
        w = lambda nu: math.log10(math.log10(nu * 1e6 + 0.7))
        t1, t2 = math.log10(313.15), math.log10(373.15)
        b = (w(nu40) - w(nu100)) / (t2 - t1)
        a = w(nu40) + b * t1
        return (10 ** (10 ** (a - b * math.log10(T))) - 0.7) * 1e-6

    def stiffness_over_p(self, p):
        P = self.P
        e0, c, r0 = P["oil.E0"], P["oil.EPressureCoefficient"], P["oil.airContent"]
        p0, kappa = P["oil.airReferencePressure"], P["oil.polytropicExponent"]
        e_oil = e0 + c * (p - p0)
        v_oil = (1 - r0) * (e_oil / e0) ** (-1 / c) if c > 0 else (1 - r0) * math.exp(-(p - p0) / e0)
        v_air = r0 * math.exp((math.log(p0) - math.log(p)) / kappa) if r0 > 0 else 0.0
        bulk = (v_oil + v_air) / (v_oil / e_oil + v_air / (kappa * p))
        return bulk / p

    def check_valve_flow(self, p, x):
        dp = self.supply_p - p
        if x <= 0 or (dp <= 0 and self.P["checkValve.reverseFlow"] == 0):
            return 0.0
        area = math.pi * x * self.sin_a * self.cos_a * (2 * self.P["checkValve.rBall"] + x * self.sin_a)
        phi = dp / (dp * dp + self.P["checkValve.dpTransition"] ** 2) ** 0.25
        return self.gain * area * phi

    def ball_force(self, p, x, w):
        P = self.P
        return (self.ball_area * (self.supply_p - p) - P["checkValve.F0"] - P["checkValve.k"] * x
                - P["checkValve.c"] * w)

    def rhs(self, t, y):
        self.rhs_evals += 1
        P = self.P
        p = P_REF * math.exp(y[0])
        s = self.amp * math.sin(self.omega * t)
        v = self.amp * self.omega * math.cos(self.omega * t)
        x = y[1] if self.mode == "free" else 0.0
        q = self.check_valve_flow(p, x) - self.g_leak * (p - P["ambient.p"]) + self.area * v
        dz = self.stiffness_over_p(p) / (P["chamber.V0"] - self.area * s) * q
        if self.mode == "free":
            return [dz, y[2], self.ball_force(p, y[1], y[2]) / P["checkValve.mBall"]]
        return [dz, 0.0, 0.0]

    def force(self, t, y):
        P = self.P
        p = P_REF * math.exp(y[0])
        s = self.amp * math.sin(self.omega * t)
        return P["spring.F0"] + P["spring.k"] * s + (p - P["ambient.p"]) * self.area

    def events(self):
        P = self.P
        x_max = P["checkValve.xMax"]

        def seat(t, y):
            return y[1]

        def stop(t, y):
            return x_max - y[1]

        def lift_off(t, y):
            return -self.ball_force(P_REF * math.exp(y[0]), 0.0, 0.0)

        def leave_stop(t, y):
            return self.ball_force(P_REF * math.exp(y[0]), x_max, 0.0)

        for e in (seat, stop, lift_off, leave_stop):
            e.terminal, e.direction = True, -1
        if self.mode == "free":
            return [seat, stop]
        return [lift_off] if self.mode == "seated" else [leave_stop]

    def apply_event(self, index, y):
        P = self.P
        y = list(y)
        if self.mode == "free":
            y[1], y[2] = (0.0, 0.0) if index == 0 else (P["checkValve.xMax"], 0.0)
            p = P_REF * math.exp(y[0])
            if index == 0 and self.ball_force(p, 0.0, 0.0) <= 0:
                self.mode = "seated"
            elif index == 1 and self.ball_force(p, y[1], 0.0) >= 0:
                self.mode = "stop"
        else:
            y[2] = 0.0
            y[1] = 0.0 if self.mode == "seated" else P["checkValve.xMax"]
            self.mode = "free"
        return y


def run(P, rtol, cycles, samples=400, supply_p=501325.0, temperature=373.15, amplitude=0.2e-3,
        frequency=100.0):
    m = Tensioner(P, supply_p, temperature, amplitude, frequency)
    period = 1.0 / frequency
    y = [math.log(max(supply_p, 100.0) / P_REF), 0.0, 0.0]
    atol = [rtol, rtol * P["checkValve.xMax"], rtol * P["checkValve.xMax"] * 1e3]
    t, t_end = 0.0, cycles * period
    t_last = (cycles - 1) * period
    sample_times = t_last + period * np.arange(samples + 1) / samples
    peak = -math.inf
    loop_force = {}
    start = time.perf_counter()
    while t < t_end * (1 - 1e-14):
        evals = sample_times[(sample_times >= t) & (sample_times <= t_end)]
        sol = solve_ivp(m.rhs, (t, t_end), y, method="LSODA", rtol=rtol, atol=atol,
                        events=m.events(), t_eval=evals if len(evals) else None,
                        max_step=period / 32)
        ys = np.asarray(sol.y).reshape(3, -1)
        for ti, yi in zip(sol.t, ys.T):
            if ti >= t_last:
                f = m.force(ti, yi)
                peak = max(peak, f)
                loop_force[int(round((ti - t_last) / period * samples))] = f
        if sol.status == 1:
            index = next(i for i, te in enumerate(sol.t_events) if len(te))
            t = float(sol.t_events[index][0])
            y = m.apply_event(index, sol.y_events[index][0])
        elif sol.status == 0:
            t, y = t_end, list(ys[:, -1])
        else:
            raise RuntimeError(sol.message)
    seconds = time.perf_counter() - start
    return {"rtol": rtol, "seconds": seconds, "rhs_evals": m.rhs_evals, "peak_force": peak,
            "loop_force": [loop_force.get(k, math.nan) for k in range(samples + 1)]}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("params")
    ap.add_argument("--cycles", type=int, default=3)
    ap.add_argument("--rtol", type=float, action="append")
    ap.add_argument("--reference", type=float, help="peak force of a tight-tolerance reference")
    ap.add_argument("--repeat", type=int, default=3, help="runs per tolerance; the fastest counts")
    a = ap.parse_args()
    P = load_params(a.params)
    rtols = a.rtol or [1e-6]
    # Round-robin over the tolerances, so that a slow spell of the machine spreads over all of
    # them instead of spoiling one tolerance's every run.
    runs = {rtol: [] for rtol in rtols}
    for _ in range(a.repeat):
        for rtol in rtols:
            runs[rtol].append(run(P, rtol, a.cycles))
    for rtol in rtols:
        r = min(runs[rtol], key=lambda x: x["seconds"])
        if a.reference:
            r["relative_error"] = abs(r["peak_force"] - a.reference) / a.reference
        print(json.dumps(r))


if __name__ == "__main__":
    main()
