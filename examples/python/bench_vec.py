#!/usr/bin/python3
"""Cabin steps per second: libmdp.make_vec at num_envs 1, 64, 1024 (default threads and one thread)
against gymnasium.vector.SyncVectorEnv over 64 single libmdp environments, in one run.

  MDP_BUILD_DIR=build /usr/bin/python3 examples/python/bench_vec.py [--seconds 2] [--json out.json]

Steps are environment steps (num_envs per batch step); actions are random, drawn before timing.
"lean" is copy=False, infos=False (the preallocated buffers themselves, no info dict); "default"
is make_vec's defaults (copies of obs/reward/flags and the info arrays)."""

import argparse
import json
import os
import time

import _paths

_paths.setup()

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402

import libmdp  # noqa: E402


def rate(env, n, seconds, count):
    acts = np.random.default_rng(0).integers(0, count, size=(64, n))
    env.reset(seed=0)
    env.step(acts[0])
    steps, t0 = 0, time.perf_counter()
    c0 = time.process_time()
    while True:
        for k in range(16):
            env.step(acts[(steps + k) % 64])
        steps += 16
        el = time.perf_counter() - t0
        if el >= seconds:
            return steps * n / el, (time.process_time() - c0) / el


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=2.0, help="timing per configuration")
    ap.add_argument("--json", help="also write the figures as JSON")
    a = ap.parse_args()
    rows = []
    for n in (1, 64, 1024):
        for threads in (0, 1):
            for mode, kw in (("default", {}), ("lean", {"copy": False, "infos": False})):
                env = libmdp.make_vec(_paths.CABIN, n, threads=threads, **kw)
                r, cpu = rate(env, n, a.seconds, 60)
                rows.append({"env": f"make_vec ({mode})", "num_envs": n, "threads": env.threads, "steps_per_s": r,
                             "cpu_per_wall": cpu})
                print(f"make_vec {mode:7s} num_envs={n:5d} threads={env.threads}: {r:12.4g} steps/s "
                      f"(CPU/wall {cpu:.2f})", flush=True)
    sync = gym.vector.SyncVectorEnv([lambda: libmdp.make(_paths.CABIN) for _ in range(64)])
    r, cpu = rate(sync, 64, a.seconds, 60)
    rows.append({"env": "SyncVectorEnv", "num_envs": 64, "threads": 1, "steps_per_s": r, "cpu_per_wall": cpu})
    print(f"SyncVectorEnv of 64 libmdp.make envs: {r:12.4g} steps/s", flush=True)
    best = max(x["steps_per_s"] for x in rows if x["num_envs"] == 1024 and x["threads"] != 1)
    print(f"make_vec 1024 (default threads, best mode) / SyncVectorEnv 64: {best / r:.0f}x; "
          f"cores: {os.cpu_count()}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"cores": os.cpu_count(), "rows": rows}, f, indent=2)


if __name__ == "__main__":
    main()
