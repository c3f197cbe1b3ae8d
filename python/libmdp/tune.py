"""Tuned deep-RL agents: python3 -m libmdp.tune PROBLEM --agent ppo|dqn|a2c --trials N --steps S --out DIR

An Optuna search (TPE, seeded) over the agent's declared search space (SPACES below, written to
DIR/space.json) on the problem's training scenarios only. Each trial trains a Stable-Baselines3
agent through the C++ vector environment (observations, and rewards when the trial says so,
normalised by VecNormalize) for S environment steps in rungs of S/eta^(R-1), ..., S/eta, S steps; after
each rung the greedy policy is scored on the first --score-scenarios training scenarios (one batched
pass, libmdp.evaluate_batched) and Optuna's successive-halving pruner stops the trials that trail.
Every environment step (training and scoring) and the CPU seconds are counted into DIR/cost.json,
as `mdp tune --solver` counts its search.

The chosen setting is then trained on --seeds fresh seeds (never used by the search) for
--final-steps steps each; each model is saved with its VecNormalize statistics
(DIR/final/seed<k>/model.zip, vecnormalize.pkl), loaded back from those files and scored with
libmdp.evaluate on the test scenarios: rows sb3-AGENT@tuned-seed<k> and their per-scenario mean
row sb3-AGENT@tuned in DIR/results.json + scenarios.csv, which `mdp compare --include` accepts.
The same arguments give the same rows (seeded sampler and agents, one torch thread, deterministic
C++ environments); the CPU seconds differ from run to run.

A rerun of the same command in the same DIR resumes: the search is skipped when DIR/search.json
(its result and cost) exists, a final seed when its DIR/final/seed<k>/run.json does; DIR/args.json
refuses a rerun with other arguments. --only-seed K trains final seed K alone and stops, so the
seeds can train in parallel processes once the search is done; the command without it then
scores them all.

Needs Optuna (Debian python3-optuna), Stable-Baselines3 and torch; --help works without them.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time
from typing import Any

# Declared search spaces: name -> ("log", lo, hi) | ("float", lo, hi) | ("int", lo, hi) | ("choice", [values]).
# `net_arch` is hidden layer widths ("64x64"); `norm_reward` lets VecNormalize also scale the rewards.
_COMMON = {
    "gamma": ("choice", [0.95, 0.98, 0.99, 0.995]),
    "net_arch": ("choice", ["64x64", "128x128", "256x256"]),
    "norm_reward": ("choice", [True, False]),
}
SPACES: dict[str, dict[str, tuple]] = {
    "ppo": {
        "learning_rate": ("log", 1e-5, 3e-3),
        "n_steps": ("choice", [32, 64, 128, 256]),  # per environment: a rollout is n_steps x envs
        "batch_size": ("choice", [64, 128, 256, 512]),
        "n_epochs": ("int", 3, 10),
        "gae_lambda": ("float", 0.8, 0.99),
        "clip_range": ("choice", [0.1, 0.2, 0.3]),
        "ent_coef": ("log", 1e-6, 0.05),
        **_COMMON,
    },
    "dqn": {
        "learning_rate": ("log", 1e-5, 3e-3),
        "buffer_size": ("choice", [50_000, 200_000, 1_000_000]),
        "learning_starts": ("choice", [1_000, 10_000]),
        "batch_size": ("choice", [64, 128, 256]),
        "train_freq": ("choice", [1, 4, 8]),  # vector steps between updates
        "gradient_steps": ("choice", [1, 2, 4]),
        "target_update_interval": ("choice", [500, 2_000, 10_000]),
        "exploration_fraction": ("float", 0.05, 0.5),
        "exploration_final_eps": ("float", 0.01, 0.1),
        **_COMMON,
    },
    # A2C: the third agent for a Discrete action space (SAC/TD3/DDPG need continuous actions).
    "a2c": {
        "learning_rate": ("log", 1e-5, 3e-3),
        "n_steps": ("choice", [5, 8, 16, 32]),
        "gae_lambda": ("float", 0.8, 1.0),
        "ent_coef": ("log", 1e-6, 0.05),
        "vf_coef": ("float", 0.25, 1.0),
        "max_grad_norm": ("choice", [0.5, 1.0, 5.0]),
        **_COMMON,
    },
}


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="python3 -m libmdp.tune", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("problem", help="problem file (YAML)")
    ap.add_argument("--agent", required=True, choices=sorted(SPACES), help="the SB3 agent")
    ap.add_argument("--trials", type=int, required=True, help="Optuna trials")
    ap.add_argument("--steps", type=int, required=True, help="environment steps of a trial that is not pruned")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--rungs", type=int, default=3, help="fidelities per trial (successive halving), default 3")
    ap.add_argument("--eta", type=int, default=3, help="reduction factor between rungs, default 3")
    ap.add_argument("--score-scenarios", type=int, default=50,
                    help="training scenarios a trial is scored on after each rung, default 50")
    ap.add_argument("--seeds", type=int, default=3, help="fresh seeds the chosen setting is trained on, default 3")
    ap.add_argument("--final-steps", type=int, default=1_000_000, help="steps of each final training, default 10^6")
    ap.add_argument("--envs", type=int, default=16, help="environments per vector env, default 16")
    ap.add_argument("--seed", type=int, default=0, help="seed of the sampler and the agents, default 0")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a key of the problem file (repeatable), as mdp --set")
    ap.add_argument("--only-seed", type=int, metavar="K",
                    help="train final seed K (0..seeds-1) only, after the search (run or resumed), and stop")
    a = ap.parse_args(argv)
    if a.only_seed is not None and not 0 <= a.only_seed < a.seeds:
        ap.error(f"--only-seed must be in 0..{a.seeds - 1}")
    for name in ("trials", "steps", "rungs", "eta", "score_scenarios", "seeds", "final_steps", "envs"):
        if getattr(a, name) < 1:
            ap.error(f"--{name.replace('_', '-')} must be at least 1")
    if any("=" not in s for s in a.set):
        ap.error("--set takes KEY=VALUE")
    return a


def cpu_seconds() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def write_json(path: str, doc: Any) -> None:
    """Atomically: a reader never sees half a file (nor do parallel --only-seed runs share a temporary)."""
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def read_json(path: str) -> Any | None:
    """The document at path, or None when there is none."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def defining_args(a: argparse.Namespace) -> dict[str, Any]:
    """The arguments that determine the rows (everything but where they go and which seed runs now)."""
    doc = {k: v for k, v in vars(a).items() if k not in ("out", "only_seed")}
    doc["problem"] = os.path.abspath(a.problem)
    return doc


def claim_folder(a: argparse.Namespace) -> None:
    """DIR/args.json: a rerun resumes only what the same arguments started."""
    path, mine = os.path.join(a.out, "args.json"), defining_args(a)
    held = read_json(path)
    if held is None:
        write_json(path, mine)
    elif held != mine:
        diff = ", ".join(f"{k}: {held.get(k)!r} there, {mine.get(k)!r} here"
                         for k in sorted(set(held) | set(mine)) if held.get(k) != mine.get(k))
        raise SystemExit(f"{path}: {a.out} holds a run with other arguments ({diff}); use another --out")


def suggest(trial, space: dict[str, tuple]) -> dict[str, Any]:
    params = {}
    for name, (kind, *args) in space.items():
        if kind == "log":
            params[name] = trial.suggest_float(name, args[0], args[1], log=True)
        elif kind == "float":
            params[name] = trial.suggest_float(name, args[0], args[1])
        elif kind == "int":
            params[name] = trial.suggest_int(name, args[0], args[1])
        else:
            params[name] = trial.suggest_categorical(name, args[0])
    return params


class Runner:
    """Builds, trains and scores agents of one problem; counts every environment step."""

    def __init__(self, a: argparse.Namespace):
        from ._extras import require

        for module in ("gymnasium", "stable_baselines3", "torch", "optuna"):
            require(module, "libmdp.tune")
        import torch

        torch.set_num_threads(1)  # reproducible and fair: one core per agent
        torch.use_deterministic_algorithms(True)
        self.a = a
        self.problem = os.path.abspath(a.problem)
        self.overrides = dict(s.split("=", 1) for s in a.set)
        self.env_steps = 0  # training and scoring, all of them

    def venv(self, params: dict[str, Any], seed: int):
        from stable_baselines3.common.vec_env import VecNormalize

        from .sb3 import MdpSb3VecEnv

        env = MdpSb3VecEnv(self.problem, self.a.envs, threads=1, overrides=self.overrides, scenarios="train")
        norm = VecNormalize(env, norm_obs=True, norm_reward=bool(params["norm_reward"]), gamma=params["gamma"])
        norm.seed(seed)
        return norm

    def model(self, params: dict[str, Any], env, seed: int):
        import stable_baselines3 as sb3

        kwargs = {k: v for k, v in params.items() if k not in ("net_arch", "norm_reward")}
        arch = [int(w) for w in str(params["net_arch"]).split("x")]
        cls = {"ppo": sb3.PPO, "dqn": sb3.DQN, "a2c": sb3.A2C}[self.a.agent]
        return cls("MlpPolicy", env, policy_kwargs={"net_arch": arch}, seed=seed, device="cpu", verbose=0, **kwargs)

    def learn(self, model, steps: int) -> None:
        before = model.num_timesteps
        model.learn(steps, reset_num_timesteps=False)
        self.env_steps += model.num_timesteps - before

    @staticmethod
    def policy(model, norm):
        """The greedy policy on raw observations (normalised with the frozen statistics)."""
        def act(obs):
            return model.predict(norm.normalize_obs(obs), deterministic=True)[0]
        return act

    def score(self, model, norm) -> float:
        """Mean return over the first --score-scenarios training scenarios, one batched pass."""
        from ._batched import evaluate_batched

        returns, lengths = evaluate_batched(self.problem, self.policy(model, norm), scenarios="train",
                                            count=self.a.score_scenarios, overrides=self.overrides, lengths=True)
        self.env_steps += int(lengths.sum())
        return float(returns.mean())


def rung_steps(a: argparse.Namespace) -> list[int]:
    """Cumulative steps after each rung: S/eta^(R-1), ..., S/eta, S."""
    return [max(1, a.steps // a.eta ** (a.rungs - 1 - r)) for r in range(a.rungs)]


def search(run: Runner, a: argparse.Namespace) -> dict[str, Any]:
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    space = SPACES[a.agent]
    rungs = rung_steps(a)
    trials: list[dict[str, Any]] = []

    def objective(trial):
        params = suggest(trial, space)
        seed = a.seed + trial.number  # search seeds: seed .. seed + trials - 1
        steps0, cpu0, wall0 = run.env_steps, cpu_seconds(), time.perf_counter()
        record = {"number": trial.number, "seed": seed, "params": params, "scores": [], "pruned": False}
        trials.append(record)
        try:
            norm = run.venv(params, seed)
            model = run.model(params, norm, seed)
            value = float("-inf")
            for r, target in enumerate(rungs):
                run.learn(model, max(0, target - model.num_timesteps))
                value = run.score(model, norm)
                record["scores"].append({"steps": int(model.num_timesteps), "mean_return": value})
                trial.report(value, target)  # the rung's step count: Optuna's rungs are min_resource * eta^k
                if r + 1 < len(rungs) and trial.should_prune():
                    record["pruned"] = True
                    raise optuna.TrialPruned()
            return value
        finally:
            record.update(env_steps=run.env_steps - steps0, cpu_seconds=cpu_seconds() - cpu0,
                          wall_seconds=time.perf_counter() - wall0)
            write_json(os.path.join(a.out, "trials.json"), trials)

    sampler = optuna.samplers.TPESampler(seed=a.seed)
    # Multi-fidelity: successive halving over the rungs (keeps the best 1/eta at each).
    # Its rungs at rungs[0] * eta^k steps are ours, so every rung but the last can stop a trial.
    pruner = optuna.pruners.SuccessiveHalvingPruner(min_resource=rungs[0], reduction_factor=a.eta)
    study = optuna.create_study(direction="maximize", sampler=sampler, pruner=pruner)
    study.optimize(objective, n_trials=a.trials)
    best = study.best_trial
    return {"best_trial": best.number, "best_value": best.value, "best_params": best.params, "trials": trials}


def train_seed(run: Runner, a: argparse.Namespace, params: dict[str, Any], k: int) -> dict[str, Any]:
    """Final seed k trained and saved with its VecNormalize statistics; its record in run.json."""
    seed = a.seed + 1_000_000 + k  # never a search seed
    folder = os.path.join(a.out, "final", f"seed{k}")
    done = read_json(os.path.join(folder, "run.json"))
    if done is not None:
        print(f"final seed {seed}: done before ({folder}/run.json)", flush=True)
        return done
    os.makedirs(folder, exist_ok=True)
    cpu0, wall0 = cpu_seconds(), time.perf_counter()
    norm = run.venv(params, seed)
    model = run.model(params, norm, seed)
    run.learn(model, a.final_steps)
    model.save(os.path.join(folder, "model.zip"))
    norm.save(os.path.join(folder, "vecnormalize.pkl"))
    record = {"seed": seed, "env_steps": int(model.num_timesteps), "cpu_seconds": cpu_seconds() - cpu0,
              "wall_seconds": time.perf_counter() - wall0, "folder": os.path.relpath(folder, a.out)}
    write_json(os.path.join(folder, "run.json"), record)  # last: the seed counts as done once its files are
    print(f"final seed {seed}: {record['env_steps']} steps, {record['cpu_seconds']:.1f} s CPU", flush=True)
    return record


def load_policy(run: Runner, a: argparse.Namespace, folder: str):
    """What is scored is what was saved: the model and its statistics, read back."""
    import stable_baselines3 as sb3
    from stable_baselines3.common.vec_env import VecNormalize

    from .sb3 import MdpSb3VecEnv

    cls = {"ppo": sb3.PPO, "dqn": sb3.DQN, "a2c": sb3.A2C}[a.agent]
    env = MdpSb3VecEnv(run.problem, 1, threads=1, overrides=run.overrides, scenarios="test")
    stats = VecNormalize.load(os.path.join(folder, "vecnormalize.pkl"), env)
    stats.training, stats.norm_reward = False, False
    loaded = cls.load(os.path.join(folder, "model.zip"), device="cpu")
    return run.policy(loaded, stats)


def final(run: Runner, a: argparse.Namespace, params: dict[str, Any]) -> tuple[list, list[dict[str, Any]]]:
    """The chosen setting on fresh seeds (each trained here or resumed), loaded back from the files."""
    runs = [train_seed(run, a, params, k) for k in range(a.seeds)]
    policies = [load_policy(run, a, os.path.join(a.out, r["folder"])) for r in runs]
    return policies, runs


def searched(run: Runner, a: argparse.Namespace) -> tuple[dict[str, Any], dict[str, Any]]:
    """The search's result and cost: from DIR/search.json when a run of the same arguments wrote it."""
    path = os.path.join(a.out, "search.json")
    done = read_json(path)
    if done is not None:
        print(f"search: done before ({path})", flush=True)
        return done["result"], done["cost"]
    cpu0, wall0 = cpu_seconds(), time.perf_counter()
    found = search(run, a)
    cost = {"env_steps": run.env_steps, "trainings": a.trials, "cpu_seconds": cpu_seconds() - cpu0,
            "wall_seconds": time.perf_counter() - wall0}
    result = {k: found[k] for k in ("best_trial", "best_value", "best_params")}
    write_json(path, {"result": result, "cost": cost})
    return result, cost


def main(argv: list[str] | None = None) -> int:
    a = parse_args(argv)
    run = Runner(a)
    os.makedirs(a.out, exist_ok=True)
    claim_folder(a)
    write_json(os.path.join(a.out, "space.json"), {"agent": a.agent, "space": SPACES[a.agent],
                                                    "rungs": rung_steps(a), "eta": a.eta})
    found, search_cost = searched(run, a)
    print(f"search: best trial {found['best_trial']} (mean training return {found['best_value']:.4f}); "
          f"{search_cost['env_steps']} env steps, {search_cost['cpu_seconds']:.1f} s CPU", flush=True)
    params = dict(found["best_params"])
    write_json(os.path.join(a.out, "best.json"), {"agent": a.agent, "params": params, "trial": found["best_trial"],
                                                   "mean_training_return": found["best_value"]})
    if a.only_seed is not None:
        train_seed(run, a, params, a.only_seed)
        return 0
    policies, runs = final(run, a, params)
    name = f"sb3-{a.agent}@tuned"
    from ._evaluate import evaluate

    cpu1, wall1 = cpu_seconds(), time.perf_counter()
    res = evaluate(run.problem, policies, scenarios="test", overrides=run.overrides, name=name)
    # The seeds' own training costs (whichever process trained them) plus this test-set evaluation.
    final_cost = {"env_steps": sum(r["env_steps"] for r in runs), "trainings": a.seeds,
                  "cpu_seconds": sum(r["cpu_seconds"] for r in runs) + cpu_seconds() - cpu1,
                  "wall_seconds": sum(r["wall_seconds"] for r in runs) + time.perf_counter() - wall1}
    cost = {"agent": a.agent, "search": search_cost, "final": final_cost,
            "env_steps": search_cost["env_steps"] + final_cost["env_steps"],
            "cpu_seconds": search_cost["cpu_seconds"] + final_cost["cpu_seconds"],
            "note": "search env_steps: training steps plus scoring rollouts, counted exactly; final env_steps: the "
                    "trainings; final cpu_seconds: the trainings' plus the test-set evaluation's; final "
                    "wall_seconds: their sum (seeds trained in parallel with --only-seed overlap)"}
    write_json(os.path.join(a.out, "cost.json"), cost)
    res["tuning"] = {"agent": a.agent, "params": params, "seeds": runs, "cost": cost}
    path = res.write(a.out)
    for c in res["controllers"]:
        print(f"{c['name']}: mean_reward {c['mean_reward']:.4f} ± {c['mean_reward_ci95']:.4f}", flush=True)
    print(f"wrote {path}, {os.path.join(a.out, 'cost.json')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
