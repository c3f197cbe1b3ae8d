"""Bad input raises a Python exception carrying the problem's message; the interpreter never crashes."""

import re

import numpy as np
import pytest
from conftest import CABIN

import libmdp

POSITION = re.compile(r"\.yaml:\d+:\d+: ")  # FILE:LINE:COL


def test_missing_file():
    with pytest.raises(FileNotFoundError, match="no-such.yaml"):
        libmdp.make("/nonexistent/no-such.yaml")


def test_malformed_file_names_its_position(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nstate: [\n")
    with pytest.raises(libmdp.ConfigError) as e:
        libmdp.make(bad)
    assert POSITION.search(str(e.value)) and "bad.yaml" in str(e.value)
    text = open(CABIN).read().replace("horizon: 500", "horizon: -5")
    (tmp_path / "neg.yaml").write_text(text)
    (tmp_path / "fuzzy.fll").write_text(open(CABIN.replace("paper.yaml", "fuzzy.fll")).read())
    with pytest.raises(libmdp.ConfigError, match=r"neg\.yaml:\d+:\d+: horizon"):
        libmdp.make(tmp_path / "neg.yaml")


def test_bad_overrides():
    with pytest.raises(libmdp.ConfigError, match="reward.no_such_key"):
        libmdp.make(CABIN, {"reward.no_such_key": 1})
    with pytest.raises(libmdp.ConfigError, match="energy_weight"):
        libmdp.make(CABIN, {"reward.energy_weight": "lots"})
    with pytest.raises(TypeError):
        libmdp.make(CABIN, {"reward.energy_weight": object()})
    with pytest.raises(TypeError):
        libmdp.make(CABIN, overrides=["reward.energy_weight=1"])
    assert libmdp.make(CABIN, {"reward.energy_weight": 10000}).problem.name == "cabin-paper"
    with pytest.raises(TypeError):
        libmdp.make(42)


@pytest.mark.parametrize(
    "action,error",
    [(60, ValueError), (-1, ValueError), (float("nan"), ValueError), (1.0, TypeError), (True, TypeError),
     ("3", TypeError), (np.array([1, 2]), ValueError), (np.array(2.5), TypeError), (None, TypeError)],
)
def test_bad_actions(action, error):
    env = libmdp.make(CABIN)
    env.reset(seed=0)
    with pytest.raises(error):
        env.step(action)
    env.step(np.int64(3))  # still usable
    env.step(np.array(3))


def test_bad_multidiscrete_actions():
    env = libmdp.make(CABIN, action_space="multidiscrete")
    env.reset(seed=0)
    for action, error in [([4, 0, 0], ValueError), ([0, 0], ValueError), ([0.5, 0, 0], TypeError),
                          ([np.nan, 0, 0], ValueError)]:
        with pytest.raises(error):
            env.step(np.array(action))


def test_bad_vector_actions():
    vec = libmdp.make_vec(CABIN, 4)
    vec.reset(seed=0)
    for action, error in [(np.zeros(3, np.int64), ValueError), (np.zeros((4, 1), np.int64), ValueError),
                          (np.zeros(4), TypeError), (np.full(4, np.nan), ValueError),
                          (np.array([0, 0, 60, 0]), ValueError), (np.zeros(4, bool), TypeError)]:
        with pytest.raises(error):
            vec.step(action)
    vec.step(np.zeros(4, np.int32))


def test_bad_reset_and_construction():
    env = libmdp.make(CABIN)
    with pytest.raises(libmdp.Error, match="reset"):
        env.step(0)
    for options, error in [({"scenario": 200}, ValueError), ({"scenario": 1.5}, TypeError),
                           ({"start": 1}, ValueError)]:
        with pytest.raises(error):
            env.reset(options=options)
    with pytest.raises(ValueError):
        libmdp.make(CABIN, scenarios="validation")
    with pytest.raises(ValueError):
        libmdp.make(CABIN, absorbing="never")
    with pytest.raises(ValueError):
        libmdp.make_vec(CABIN, 0)
    with pytest.raises(TypeError):
        libmdp.make_vec(CABIN, 2.0)


def test_bad_policies():
    with pytest.raises(ValueError, match="outside the action space"):
        libmdp.evaluate(CABIN, lambda obs: 99)
    with pytest.raises(TypeError):
        libmdp.evaluate(CABIN, lambda obs: "up")
    with pytest.raises(ZeroDivisionError):
        libmdp.evaluate(CABIN, lambda obs: 1 / 0, threads=2)
    with pytest.raises(TypeError):
        libmdp.evaluate(CABIN, 5)
