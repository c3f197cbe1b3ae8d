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


def args(out, *extra):
    return [CABIN, "--agent", "ppo", "--trials", "3", "--steps", "192", "--rungs", "2", "--envs", "4",
            "--score-scenarios", "3", "--seeds", "2", "--final-steps", "128", "--out", str(out), *TINY, *extra]


def run(out, *extra):
    assert tune.main(args(out, *extra)) == 0
    with open(out / "results.json") as f:
        return json.load(f)


def figures(doc):  # the rows without their timings
    return [{k: v for k, v in c.items() if not k.endswith("_seconds")} for c in doc["controllers"]]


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
    assert figures(second) == figures(first)  # same seeds, same rows
    assert (tmp_path / "a" / "scenarios.csv").read_text() == (tmp_path / "b" / "scenarios.csv").read_text()


def test_seeds_in_separate_runs_then_resumed_give_the_same_rows(tmp_path):
    whole = run(tmp_path / "whole")
    out = tmp_path / "split"
    assert tune.main(args(out, "--only-seed", "1")) == 0  # the search, then seed 1 alone
    assert not (out / "results.json").exists() and not (out / "final" / "seed0").exists()
    assert (out / "final" / "seed1" / "run.json").exists()
    trials = (out / "trials.json").read_text()
    seed1 = (out / "final" / "seed1" / "model.zip").read_bytes()
    assert tune.main(args(out, "--only-seed", "0")) == 0  # the search resumed, seed 0 trained
    resumed = run(out)  # nothing left to train: the rows are scored from the saved files
    assert (out / "trials.json").read_text() == trials and (out / "final" / "seed1" / "model.zip").read_bytes() == seed1
    assert figures(resumed) == figures(whole)
    assert (out / "scenarios.csv").read_text() == (tmp_path / "whole" / "scenarios.csv").read_text()
    cost, whole_cost = (json.loads((d / "cost.json").read_text()) for d in (out, tmp_path / "whole"))
    assert cost["search"]["env_steps"] == whole_cost["search"]["env_steps"]
    seeds = [json.loads((out / "final" / f"seed{k}" / "run.json").read_text()) for k in (0, 1)]
    assert all(s["env_steps"] >= 128 for s in seeds)  # whole rollouts: at least --final-steps
    assert cost["final"]["env_steps"] == whole_cost["final"]["env_steps"] == sum(s["env_steps"] for s in seeds)


def test_a_folder_of_other_arguments_is_refused(tmp_path):
    import pytest

    run(tmp_path)
    with pytest.raises(SystemExit) as e:
        tune.main(args(tmp_path, "--seed", "5"))
    assert "holds a run with other arguments" in str(e.value) and "seed: 0 there, 5 here" in str(e.value)


def test_bad_arguments_exit_with_a_message(capsys):
    import pytest

    with pytest.raises(SystemExit) as e:
        tune.main([CABIN, "--agent", "sac", "--trials", "1", "--steps", "10", "--out", "x"])
    assert e.value.code == 2 and "invalid choice: 'sac'" in capsys.readouterr().err
