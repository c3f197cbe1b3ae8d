#!/usr/bin/python3
"""Cabin steps per second: libmdp.make_vec at num_envs 1, 64, 1024 (default threads and one thread)
against gymnasium.vector.SyncVectorEnv over 64 single libmdp environments, in one run; then an
SB3 PPO policy (MlpPolicy, untrained: the cost of an evaluation does not depend on the weights)
scored on the test scenarios by libmdp.evaluate (one predict call per step) beside one batched pass
of the vector env (libmdp.evaluate_batched, one predict call per step of all scenarios), with the
per-scenario returns checked equal.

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
    ap.add_argument("--scenarios", type=int, default=200, help="test scenarios of the SB3 evaluation (0: skip it)")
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
    default = next(x["steps_per_s"] for x in rows if x["num_envs"] == 1024 and x["env"] == "make_vec (default)")
    print(f"make_vec 1024, default mode and threads: {default:.4g} steps/s, {default / r:.0f}x SyncVectorEnv 64; "
          f"cores: {os.cpu_count()}")
    evaluation = [] if a.scenarios == 0 else sb3_evaluation(a.scenarios)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"cores": os.cpu_count(), "rows": rows, "sb3_evaluation": evaluation}, f, indent=2)


def sb3_evaluation(count):
    """libmdp.evaluate's per-step loop against one batched pass, for the same SB3 policy."""
    import torch
    from stable_baselines3 import PPO

    from libmdp.sb3 import MdpSb3VecEnv

    torch.set_num_threads(1)
    overrides = {"scenarios.test.count": count}
    model = PPO("MlpPolicy", MdpSb3VecEnv(_paths.CABIN, 1, overrides=overrides), seed=0, device="cpu")
    rows = []
    t0, c0 = time.perf_counter(), time.process_time()
    res = libmdp.evaluate(_paths.CABIN, model, overrides=overrides, name="ppo")
    rows.append({"evaluation": "libmdp.evaluate (per step)", "wall_s": time.perf_counter() - t0,
                 "cpu_s": time.process_time() - c0})
    t0, c0 = time.perf_counter(), time.process_time()
    returns = libmdp.evaluate_batched(_paths.CABIN, lambda o: model.predict(o, deterministic=True)[0],
                                      overrides=overrides)
    rows.append({"evaluation": "libmdp.evaluate_batched", "wall_s": time.perf_counter() - t0,
                 "cpu_s": time.process_time() - c0})
    same = bool(np.array_equal(returns, res.scenario_values("ppo", "return")))
    steps = count * 500
    for r in rows:
        r.update(scenarios=count, steps=steps, steps_per_s=steps / r["wall_s"], returns_equal=same)
        print(f"{r['evaluation']:28s} {count} scenarios: {r['wall_s']:.2f} s wall, {r['cpu_s']:.2f} s CPU, "
              f"{r['steps_per_s']:.4g} steps/s", flush=True)
    print(f"batched / per step: {rows[0]['wall_s'] / rows[1]['wall_s']:.1f}x faster; per-scenario returns "
          f"{'equal' if same else 'DIFFER'}", flush=True)
    return rows


if __name__ == "__main__":
    main()
