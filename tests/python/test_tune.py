"""python3 -m libmdp.tune with tiny budgets: the search, its cost file, the final models saved with
their VecNormalize statistics and scored from the files, rows that rerun identically."""

import csv
import json
import os
import subprocess
import sys

import numpy as np
from conftest import BUILD_DIR, CABIN

import libmdp
from libmdp import tune

TINY = ["--set", "horizon=40", "--set", "scenarios.test.count=4", "--set", "scenarios.train.count=6"]


def run(out, agent="ppo"):
    assert tune.main([CABIN, "--agent", agent, "--trials", "3", "--steps", "192", "--rungs", "2", "--envs", "4",
                      "--score-scenarios", "3", "--seeds", "2", "--final-steps", "128", "--out", str(out), *TINY]) == 0
    with open(out / "results.json") as f:
        return json.load(f)


def test_help_needs_neither_optuna_nor_sb3(tmp_path):
    code = ("import sys, runpy\n"
            "for m in ('optuna', 'stable_baselines3', 'torch', 'gymnasium'): sys.modules[m] = None\n"
            "sys.argv = ['libmdp.tune', '--help']\n"
            "runpy.run_module('libmdp.tune', run_name='__main__')\n")
    env = {"PATH": os.environ.get("PATH", ""), "PYTHONPATH": os.path.join(BUILD_DIR, "python")}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "--agent" in out.stdout and "--trials" in out.stdout and "ppo" in out.stdout


def test_search_final_rows_and_rerun(tmp_path):
    first = run(tmp_path / "a")
    names = [c["name"] for c in first["controllers"]]
    assert names == ["sb3-ppo@tuned-seed0", "sb3-ppo@tuned-seed1", "sb3-ppo@tuned"]
    assert first["problem"] == "cabin-paper" and first["scenario_set"] == "test" and first["scenarios"] == 4

    cost = json.loads((tmp_path / "a" / "cost.json").read_text())
    trials = json.loads((tmp_path / "a" / "trials.json").read_text())
    assert len(trials) == 3
    # every step counted: each trial's training steps and its scoring rollouts (3 scenarios x 40 steps per rung)
    for t in trials:
        assert t["scores"] and t["env_steps"] == t["scores"][-1]["steps"] + 3 * 40 * len(t["scores"])
        assert [s["steps"] >= r for s, r in zip(t["scores"], [64, 192])] == [True] * len(t["scores"])
    assert cost["search"]["env_steps"] == sum(t["env_steps"] for t in trials)
    assert cost["search"]["cpu_seconds"] > 0 and cost["final"]["trainings"] == 2
    best = json.loads((tmp_path / "a" / "best.json").read_text())
    complete = [t for t in trials if not t["pruned"]]
    assert best["mean_training_return"] == max(t["scores"][-1]["mean_return"] for t in complete)

    # The saved model and statistics, loaded again, score the test scenarios as the row says; the
    # batched pass through the vector env gives the evaluator's per-scenario returns.
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from libmdp.sb3 import MdpSb3VecEnv

    overrides = dict(s.split("=", 1) for s in TINY[1::2])
    folder = tmp_path / "a" / "final" / "seed1"
    stats = VecNormalize.load(str(folder / "vecnormalize.pkl"), MdpSb3VecEnv(CABIN, 1, overrides=overrides))
    model = PPO.load(str(folder / "model.zip"), device="cpu")
    returns = libmdp.evaluate_batched(CABIN, lambda o: model.predict(stats.normalize_obs(o), deterministic=True)[0],
                                      scenarios="test", overrides=overrides)
    with open(tmp_path / "a" / "scenarios.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["controller"] == "sb3-ppo@tuned-seed1"]
    np.testing.assert_allclose(returns, [float(r["return"]) for r in rows], rtol=1e-12, atol=0)

    second = run(tmp_path / "b")
    def figures(doc):  # the rows without their timings
        return [{k: v for k, v in c.items() if not k.endswith("_seconds")} for c in doc["controllers"]]

    assert figures(second) == figures(first)  # same seeds, same rows
    assert (tmp_path / "a" / "scenarios.csv").read_text() == (tmp_path / "b" / "scenarios.csv").read_text()


def test_bad_arguments_exit_with_a_message(capsys):
    import pytest

    with pytest.raises(SystemExit) as e:
        tune.main([CABIN, "--agent", "sac", "--trials", "1", "--steps", "10", "--out", "x"])
    assert e.value.code == 2 and "invalid choice: 'sac'" in capsys.readouterr().err
