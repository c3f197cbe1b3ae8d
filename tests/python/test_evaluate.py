"""libmdp.evaluate against `mdp evaluate`: a constant Python policy gives the same figures, bit for bit."""

import json
import os
import subprocess

import numpy as np
import pytest
from conftest import CABIN, MDP, MOUNTAINCAR

import libmdp

SPEC = "v_i=67,T_i=33.5,A_r=0.5"
VALUES = {"v_i": 67, "T_i": 33.5, "A_r": 0.5}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    if not os.path.exists(MDP):
        pytest.fail(f"{MDP} is missing: build the mdp target first")
    out = tmp_path_factory.mktemp("mdp")
    subprocess.run([MDP, "evaluate", CABIN, "--controller", "constant:" + SPEC, "--json", str(out / "r.json"),
                    "--csv", str(out / "s.csv")], check=True, capture_output=True)
    return json.loads((out / "r.json").read_text()), (out / "s.csv").read_text()


def test_constant_policy_matches_mdp_evaluate_bit_for_bit(reference, tmp_path):
    ref_json, ref_csv = reference
    env = libmdp.make(CABIN)
    a = env.encode(VALUES)
    res = libmdp.evaluate(CABIN, lambda obs: a, name=ref_json["controllers"][0]["name"])
    for key in ("problem", "scenario_set", "scenarios", "scenarios_crc32", "figures"):
        assert res[key] == ref_json[key], key
    mine, theirs = res["controllers"][0], ref_json["controllers"][0]
    for f in theirs:
        assert mine[f] == theirs[f], f  # exact: the same evaluator, the same JSON printer
    assert res.csv == ref_csv
    path = res.write(tmp_path)
    assert json.load(open(path))["scenarios_crc32"] == ref_json["scenarios_crc32"]
    assert (tmp_path / "scenarios.csv").read_text() == ref_csv


def test_threads_do_not_change_figures():
    a = libmdp.make(CABIN).encode(VALUES)
    one = libmdp.evaluate(CABIN, lambda obs: a, threads=1)
    two = libmdp.evaluate(CABIN, lambda obs: a, threads=2)
    assert one.csv == two.csv


def test_observation_dependent_policy_and_hashes():
    def thermostat(obs):  # heat below 23 degC, cool above 25
        return 59 if obs[0] < 23 else (0 if obs[0] > 25 else 30)

    res = libmdp.evaluate(CABIN, thermostat, name="thermostat")
    assert res["controllers"][0]["name"] == "thermostat" and res["scenarios"] == 200
    assert len(res["space_hash"]) == 16 and res["resolved_crc32"] > 0
    assert len(res.scenario_values("thermostat", "comfort_fraction")) == 200


def test_several_policies_are_seeds_with_a_mean_row():
    env = libmdp.make(CABIN)
    pols = [lambda obs, a=env.encode({"v_i": v, "T_i": 33.5, "A_r": 0.5}): a for v in (34, 67)]
    res = libmdp.evaluate(CABIN, {"const": pols})
    names = [c["name"] for c in res["controllers"]]
    assert names == ["const-seed0", "const-seed1", "const"]
    mean = (res.scenario_values("const-seed0", "return") + res.scenario_values("const-seed1", "return")) / 2
    assert np.allclose(res.scenario_values("const", "return"), mean, rtol=0, atol=0)
    assert res["controllers"][2]["return"] == pytest.approx(mean.mean())


class Model:
    """Stands in for an SB3 model: predict(obs, deterministic) -> (action, state)."""

    def __init__(self, a):
        self.a = a

    def predict(self, obs, deterministic=False):
        assert deterministic
        return np.array(self.a), None


def test_models_with_predict(reference):
    a = libmdp.make(CABIN).encode(VALUES)
    res = libmdp.evaluate(CABIN, Model(a))
    assert res["controllers"][0]["name"] == "model"
    assert res["controllers"][0]["mean_reward"] == reference[0]["controllers"][0]["mean_reward"]


def test_other_problems_and_sets_are_labelled():
    res = libmdp.evaluate(MOUNTAINCAR, lambda obs: 2, scenarios="train")
    assert res["problem"] == "mountain-car" and res["scenario_set"] == "train" and res["scenarios"] == 50


def test_mdp_compare_includes_the_rows_and_refuses_another_problem(tmp_path):
    a = libmdp.make(CABIN).encode(VALUES)
    inc = libmdp.evaluate(CABIN, lambda obs: a, name="py-const").write(tmp_path / "inc")
    out = tmp_path / "cmp"
    quick = [MDP, "compare", CABIN, "--quick", "--no-tune", "--no-alpha", "--no-optimal", "--threads", "2"]
    run = subprocess.run(quick + ["--out", str(out), "--include", inc], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "py-const" in (out / "table.md").read_text() and "py-const" in (out / "results.json").read_text()
    other = libmdp.evaluate(MOUNTAINCAR, lambda obs: 1, name="car").write(tmp_path / "car")
    bad = subprocess.run(quick + ["--out", str(tmp_path / "cmp2"), "--include", other], capture_output=True,
                         text=True)
    assert bad.returncode != 0 and "mountain-car" in bad.stderr
