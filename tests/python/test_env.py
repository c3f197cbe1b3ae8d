"""The single environment: seeding, scenarios, spaces, truncation, info, absorbing semantics."""

import numpy as np
import pytest
from conftest import CABIN, MOUNTAINCAR

import libmdp

HEAT = {"v_i": 100, "T_i": 60, "A_r": 1}  # full heating: leaves T_c <= 50 from warm starts


def test_seeded_reset_is_deterministic_and_seeds_differ():
    env = libmdp.make(CABIN)
    a, _ = env.reset(seed=7)
    b, _ = env.reset(seed=7)
    assert np.array_equal(a, b)
    starts = {tuple(env.reset(seed=s)[0]) for s in range(20)}
    assert len(starts) >= 15  # 20 seeds over 200 scenarios


def test_reset_draws_from_the_scenario_set():
    env = libmdp.make(CABIN, scenarios="test")
    table = np.array(env.problem.scenarios("test"))
    for s in range(5):
        obs, info = env.reset(seed=s)
        assert np.array_equal(obs, table[info["scenario"]])
    obs, info = env.reset(options={"scenario": 17})
    assert info["scenario"] == 17 and np.array_equal(obs, table[17])


def test_spaces_follow_the_problem():
    env = libmdp.make(CABIN)
    assert env.observation_space.dtype == np.float64
    assert env.observation_space.low.tolist() == [0, 0, 0] and env.observation_space.high.tolist() == [50, 50, 40]
    assert env.action_space.n == 4 * 5 * 3
    assert env.decode(0) == {"v_i": 1, "T_i": 7, "A_r": 0}
    for a in range(env.action_space.n):
        assert env.encode(env.decode(a)) == a
    multi = libmdp.make(CABIN, action_space="multidiscrete")
    assert multi.action_space.nvec.tolist() == [4, 5, 3]


def test_multidiscrete_steps_as_the_flat_index():
    flat, multi = libmdp.make(CABIN), libmdp.make(CABIN, action_space="multidiscrete")
    flat.reset(seed=3)
    multi.reset(seed=3)
    a = flat.encode({"v_i": 67, "T_i": 46.75, "A_r": 0.5})
    for _ in range(10):
        o1, r1, *_ = flat.step(a)
        o2, r2, *_ = multi.step(np.array([2, 3, 1]))
        assert np.array_equal(o1, o2) and r1 == r2


def test_horizon_truncates_and_terms_sum_to_reward():
    env = libmdp.make(CABIN, scenarios="test")
    env.reset(options={"scenario": 0})
    a = env.encode({"v_i": 34, "T_i": 20.25, "A_r": 1})
    for t in range(1, 501):
        obs, r, term, trunc, info = env.step(a)
        assert obs in env.observation_space
        terms = sum(v for k, v in info.items() if k.startswith("r_"))
        assert terms == pytest.approx(r, abs=1e-12)
        assert {"comfort_fraction", "mean_hvac_power_kw", "absorbed", "step"} <= set(info)
        assert info["step"] == t
        assert not term
        assert trunc == (t == 500)


def test_mountain_car_reaches_a_terminal_state():
    env = libmdp.make(MOUNTAINCAR)
    env.reset(seed=0)
    # Energy pumping: push along the velocity.
    obs, term, steps = env.reset(seed=0)[0], False, 0
    while not term:
        obs, r, term, trunc, _ = env.step(2 if obs[1] >= 0 else 0)
        steps += 1
        assert r == -1.0 and not trunc
    assert obs[0] >= 0.5 - 1e-12 or obs[0] == 0.5
    assert steps < 300


def _rollout(env, k, action):
    env.reset(options={"scenario": k})
    ret, steps, term, trunc = 0.0, 0, False, False
    while not (term or trunc):
        _, r, term, trunc, info = env.step(action)
        ret += r
        steps += 1
    return ret, steps, term, info


def test_gymnasium_return_equals_what_the_evaluator_charges():
    """Absorbing out-of-bounds states: 'horizon' runs them as the evaluator does (bit-identical
    returns); 'terminate' ends the episode at once and charges the remaining steps' penalties."""
    terminate = libmdp.make(CABIN, scenarios="test")
    horizon = libmdp.make(CABIN, scenarios="test", absorbing="horizon")
    a = terminate.encode(HEAT)
    res = libmdp.evaluate(CABIN, lambda obs: a, name="heat")
    returns = res.scenario_values("heat", "return")
    absorbed = 0
    for k in range(0, 200, 5):
        r_h, n_h, term_h, _ = _rollout(horizon, k, a)
        r_t, n_t, term_t, info = _rollout(terminate, k, a)
        assert r_h == returns[k] and n_h == 500 and not term_h
        assert r_t == pytest.approx(returns[k], rel=1e-12, abs=1e-9)
        if n_t < 500:
            absorbed += 1
            assert term_t and info["absorbed"]
            assert info["r_out_of_bounds"] == pytest.approx(terminate.problem.out_of_bounds_penalty * (500 - n_t + 1))
    assert absorbed >= 3  # full heating leaves the legal region from warm starts
    # No policy gains by leaving: each absorbed step pays the worst single-step reward.
    assert terminate.problem.out_of_bounds_penalty <= min(0.0, returns.min() / 500)
