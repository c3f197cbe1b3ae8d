#!/usr/bin/python3
"""Trains Stable-Baselines3 PPO and DQN on the cabin (examples/cabin/paper.yaml) through libmdp's
C++ vector environment, scores them with the toolkit's evaluator on the test scenarios, and writes
results.json + scenarios.csv that `mdp compare ... --include OUT/results.json` adds as rows.

  MDP_BUILD_DIR=build /usr/bin/python3 examples/python/train_sb3.py --out results/sb3 \
      --ppo-steps 200000 --dqn-steps 100000

Observations are normalised by a running mean/std (VecNormalize) during training and frozen for
evaluation; rewards are used as the problem defines them (or scaled by VecNormalize with
--norm-reward; evaluation always charges the problem's own rewards)."""

import argparse
import json
import os
import resource
import time

import _paths

_paths.setup()

import torch  # noqa: E402
from stable_baselines3 import DQN, PPO  # noqa: E402
from stable_baselines3.common.vec_env import VecNormalize  # noqa: E402

import libmdp  # noqa: E402
from libmdp.sb3 import MdpSb3VecEnv  # noqa: E402


def cpu_seconds():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def train(algo, steps, envs, seed, threads, norm_reward):
    venv = MdpSb3VecEnv(_paths.CABIN, envs, threads=threads)
    norm = VecNormalize(venv, norm_obs=True, norm_reward=norm_reward, gamma=0.99)
    norm.seed(seed)
    if algo == "ppo":
        model = PPO("MlpPolicy", norm, n_steps=max(64, 4096 // envs), batch_size=512, n_epochs=5, gamma=0.99,
                    learning_rate=3e-4, ent_coef=0.01, seed=seed, device="cpu", verbose=0)
    else:
        model = DQN("MlpPolicy", norm, learning_rate=5e-4, buffer_size=100_000, learning_starts=10_000, batch_size=128,
                    gamma=0.99, train_freq=1, gradient_steps=2, target_update_interval=2_000,
                    exploration_fraction=0.2, exploration_final_eps=0.02, seed=seed, device="cpu", verbose=0)
    w0, c0 = time.perf_counter(), cpu_seconds()
    model.learn(steps)
    wall, cpu = time.perf_counter() - w0, cpu_seconds() - c0
    norm.training = False

    def policy(obs):
        return model.predict(norm.normalize_obs(obs), deterministic=True)[0]

    return policy, {"algo": algo, "env_steps": int(model.num_timesteps), "train_wall_s": wall, "train_cpu_s": cpu,
                    "num_envs": envs, "seed": seed}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="results/sb3")
    ap.add_argument("--ppo-steps", type=int, default=200_000)
    ap.add_argument("--dqn-steps", type=int, default=100_000)
    ap.add_argument("--envs", type=int, default=16)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=1, help="C++ threads stepping the batch")
    ap.add_argument("--norm-reward", action="store_true", help="train on rewards scaled by a running return std")
    a = ap.parse_args()
    torch.set_num_threads(1)
    policies, runs = {}, {}
    for algo, steps in (("ppo", a.ppo_steps), ("dqn", a.dqn_steps)):
        if steps <= 0:
            continue
        pol, info = train(algo, steps, a.envs, a.seed, a.threads, a.norm_reward)
        name = f"sb3-{algo}"
        policies[name], runs[name] = pol, info
        print(f"{name}: {info['env_steps']} steps in {info['train_wall_s']:.1f} s wall, "
              f"{info['train_cpu_s']:.1f} s CPU", flush=True)
    w0, c0 = time.perf_counter(), cpu_seconds()
    res = libmdp.evaluate(_paths.CABIN, policies)
    for c in res["controllers"]:
        c.update({k: v for k, v in runs[c["name"]].items() if k != "algo"})
    res["training"] = runs
    res["evaluate_wall_s"], res["evaluate_cpu_s"] = time.perf_counter() - w0, cpu_seconds() - c0
    path = res.write(a.out)
    for c in res["controllers"]:
        print(f"{c['name']}: mean_reward {c['mean_reward']:.4f} ± {c['mean_reward_ci95']:.4f}, "
              f"comfort {100 * c['comfort_fraction']:.1f} %, power {c['mean_hvac_power_kw']:.3f} kW, "
              f"time to comfort {c['time_to_comfort_s']:.0f} s")
    print(f"wrote {path} (evaluation {res['evaluate_wall_s']:.1f} s)")
    with open(os.path.join(a.out, "training.json"), "w") as f:
        json.dump(runs, f, indent=2)


if __name__ == "__main__":
    main()
