"""The declared observation (`observation:` section) in the Python environments: components equal
what they name, bounds are respected, and without the section the observation is the state."""

import numpy as np
import pytest
from conftest import CABIN

import libmdp

OBSERVED = {"observation": {
    "state": ["T_c", "T_m"],
    "sensors": {"air": {"min": 0, "max": 50}, "avg": {"min": 0, "max": 50}, "et": {"min": -20, "max": 80}},
    "features": {"dT": {"expr": "T_c - T_m", "min": -5, "max": 5}},  # narrower than its values: clipped
    "last_action": True, "time_left": True}}
NAMES = ["T_c", "T_m", "air", "avg", "et", "dT", "last_v_i", "last_T_i", "last_A_r", "time_left"]


def test_the_space_is_the_declared_one():
    env = libmdp.make(CABIN, OBSERVED)
    assert [c[0] for c in env.problem.observation] == NAMES
    box = env.observation_space
    assert box.shape == (10,)
    assert box.low[4] == -20 and box.high[4] == 80 and box.low[5] == -5 and box.high[5] == 5
    assert box.low[6] == 1 and box.high[6] == 100 and box.high[9] == 500 * 2


def test_components_equal_what_they_name_and_stay_in_bounds():
    vec = libmdp.make_vec(CABIN, num_envs=64, overrides=OBSERVED, threads=2)
    rng = np.random.default_rng(5)
    obs, _ = vec.reset(seed=3)
    box = vec.single_observation_space
    t = np.zeros(64, dtype=np.int64)  # each env's step within its episode
    legal = np.ones(64, dtype=bool)
    done = np.zeros(64, dtype=bool)
    clipped = 0
    for _ in range(600):  # through the horizon: autoresets included
        assert np.all(obs >= box.low) and np.all(obs <= box.high)
        tc, tm = obs[legal, 0], obs[legal, 1]
        np.testing.assert_array_equal(obs[legal, 2], tc)  # sensor `air` reads T_c
        np.testing.assert_allclose(obs[legal, 3], (tc + tm) / 2, rtol=0, atol=1e-12)  # sensor `avg`
        np.testing.assert_allclose(obs[legal, 5], np.clip(tc - tm, -5, 5), rtol=0, atol=1e-12)
        clipped += int(np.sum(np.abs(tc - tm) > 5))
        np.testing.assert_array_equal(obs[:, 9], (500 - t) * 2.0)  # time left
        actions = rng.integers(vec.single_action_space.n, size=64)
        obs, _, term, trunc, info = vec.step(actions)
        t = np.where(done, 0, t + 1)  # an env done at the last step resets in this one
        for i in np.flatnonzero(~done):
            values = vec.decode(int(actions[i]))
            assert list(obs[i, 6:9]) == [values["v_i"], values["T_i"], values["A_r"]]
        legal = ~info["absorbed"]
        done = term | trunc
    assert clipped > 0  # the narrow feature bound was exercised


def test_a_single_env_equals_the_vector_env():
    single = libmdp.make(CABIN, OBSERVED)
    vec = libmdp.make_vec(CABIN, num_envs=2, overrides=OBSERVED)
    o1, _ = single.reset(seed=11)
    ov, _ = vec.reset(seed=11)
    np.testing.assert_array_equal(o1, ov[0])
    for a in (3, 17, 59, 0, 44):
        o1 = single.step(a)[0]
        ov = vec.step(np.array([a, a]))[0]
        np.testing.assert_array_equal(o1, ov[0])


def test_without_the_section_the_observation_is_the_state():
    env = libmdp.make(CABIN)
    assert [c[0] for c in env.problem.observation] == ["T_c", "T_m", "T_amb"]
    obs, _ = env.reset(seed=0, options={"scenario": 4})
    np.testing.assert_array_equal(obs, env.problem.scenarios("train")[4])


def test_policies_in_the_evaluator_see_the_declared_observation():
    seen = []

    def policy(obs):
        seen.append(np.array(obs))
        return 0

    libmdp.evaluate(CABIN, policy, overrides={**OBSERVED, "scenarios.test.count": 2}, threads=1)
    assert seen and all(o.shape == (10,) for o in seen)
    assert seen[0][9] == 1000.0 and seen[1][9] == 998.0  # time left at steps 0 and 1


def test_bad_sections_are_config_errors():
    with pytest.raises(libmdp.ConfigError, match="unknown sensor 'ett'"):
        libmdp.make(CABIN, {"observation": {"sensors": {"ett": {"min": 0, "max": 1}}}})
