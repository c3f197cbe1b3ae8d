#!/usr/bin/env python3
"""Generates the calibration example's logs (docs/calibration.md) from a "true" cabin.

The true plant is the paper's lumped cabin (examples/cabin/paper.yaml) with five constants changed
by 20-30 %; this script integrates it on its own (classical RK4, 20 substeps per second), not with
libmdp, so a fit that recovers the constants checks the toolkit against an independent simulation.
A proportional controller on the averaged sensor (the paper's v_i = 100 - 99 exp(-|e|/10), the
extreme vent temperature outside a 1 K band, the target inside it) drives a warm-up from a cold
soak and a cool-down from a hot soak, one hour each at 1 s; the logger records the inputs at its
resolution (1 l/s, 0.1 K) and the cabin air at the head rest with Gaussian noise of 0.2 K.

  python3 examples/calibration/generate.py [--lag SECONDS] [--out DIR] [--seed N] [--minutes M]

--lag adds a first-order lag to the logged air temperature (a slow sensor the model lacks:
examples/calibration-lag/). Writes DIR/warmup.csv, DIR/cooldown.csv and DIR/truth.json.
"""
import argparse
import json
import math
import os
import random

RHO, CP = 1.2, 1005.0
AIR_VOLUME = 2.5
OCCUPANTS = 120.0  # W, as in paper.yaml (not fitted: it adds to the solar gain, which is)

# The true constants, by the key paths the problem's fit: section names (paper.yaml's in comments).
TRUTH = {
    "transition.nodes.0.capacity_factor": 10.4,        # 8      (+30 %)
    "transition.nodes.1.capacity": 56520.0,            # 70650  (-20 %)
    "transition.conductances.0.conductance": 28.7,     # 22.97  (+25 %)
    "transition.conductances.1.conductance": 97.2,     # 81     (+20 %)
    "transition.heat_sources.0.power": 195.0,          # 150    (+30 %)
}


def derivative(tc, tm, t_amb, flow, vent, k):
    c_c = AIR_VOLUME * RHO * CP * k["transition.nodes.0.capacity_factor"]
    c_m = k["transition.nodes.1.capacity"]
    g_ca, g_cm = k["transition.conductances.0.conductance"], k["transition.conductances.1.conductance"]
    fan = RHO * CP * flow / 1000.0
    q = k["transition.heat_sources.0.power"] + OCCUPANTS
    dtc = (g_ca * (t_amb - tc) + g_cm * (tm - tc) + q + fan * (vent - tc)) / c_c
    dtm = g_cm * (tc - tm) / c_m
    return dtc, dtm


def rk4(tc, tm, t_amb, flow, vent, k, dt, substeps=20):
    h = dt / substeps
    for _ in range(substeps):
        a = derivative(tc, tm, t_amb, flow, vent, k)
        b = derivative(tc + h / 2 * a[0], tm + h / 2 * a[1], t_amb, flow, vent, k)
        c = derivative(tc + h / 2 * b[0], tm + h / 2 * b[1], t_amb, flow, vent, k)
        d = derivative(tc + h * c[0], tm + h * c[1], t_amb, flow, vent, k)
        tc += h / 6 * (a[0] + 2 * b[0] + 2 * c[0] + d[0])
        tm += h / 6 * (a[1] + 2 * b[1] + 2 * c[1] + d[1])
    return tc, tm


def proportional(sensor, target=24.0, band=1.0):
    e = target - sensor
    flow = 100.0 - 99.0 * math.exp(-abs(e) / 10.0)
    vent = target if abs(e) <= band else (60.0 if e > 0 else 7.0)
    return flow, vent


def run(name, start, t_amb, seconds, rng, lag, out):
    tc, tm = start, start
    sensed = tc  # the lagged sensor's state
    rows = ["time,v_i,T_i,A_r,T_amb,T_c"]
    for t in range(seconds + 1):
        flow, vent = proportional(0.5 * (tc + tm))
        flow, vent = round(flow), round(vent, 1)  # the logger's resolution
        reading = (sensed if lag > 0 else tc) + rng.gauss(0.0, 0.2)
        rows.append(f"{t},{flow},{vent},1,{t_amb},{reading:.3f}")
        new_tc, tm = rk4(tc, tm, t_amb, flow, vent, TRUTH, 1.0)
        if lag > 0:  # first-order sensor, exact for the mean of the step's endpoints
            sensed += (1.0 - math.exp(-1.0 / lag)) * (0.5 * (tc + new_tc) - sensed)
        tc = new_tc
    with open(os.path.join(out, name), "w") as f:
        f.write("\n".join(rows) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--seed", type=int, default=28)
    ap.add_argument("--lag", type=float, default=0.0, help="head-rest sensor time constant, s (0: none)")
    ap.add_argument("--minutes", type=int, default=60)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    run("warmup.csv", start=2.0, t_amb=2.0, seconds=60 * a.minutes, rng=rng, lag=a.lag, out=a.out)
    run("cooldown.csv", start=48.0, t_amb=38.0, seconds=60 * a.minutes, rng=rng, lag=a.lag, out=a.out)
    with open(os.path.join(a.out, "truth.json"), "w") as f:
        json.dump(TRUTH, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
