"""Gymnasium's env_checker (and SB3's) over every example problem, globbed at test time."""

import glob
import os
import warnings

import pytest
from conftest import CABIN, SOURCE_DIR, example_overrides
from gymnasium.utils.env_checker import check_env

import libmdp

EXAMPLES = sorted(glob.glob(os.path.join(SOURCE_DIR, "examples", "**", "*.yaml"), recursive=True))


def test_the_examples_are_found():
    names = {os.path.relpath(p, SOURCE_DIR) for p in EXAMPLES}
    assert {"examples/cabin/paper.yaml", "examples/mountaincar/mountaincar.yaml"} <= names


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: os.path.relpath(p, SOURCE_DIR))
@pytest.mark.parametrize("action_space", ["discrete", "multidiscrete"])
def test_check_env(path, action_space):
    env = libmdp.make(path, example_overrides(path), action_space=action_space)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any checker warning fails
        check_env(env, skip_render_check=True)


def declared_observation(path):
    """An observation section of every kind for this example: its state (but for variables that a
    sensor of the same name shows: a name appears once), each sensor (wide bounds),
    a feature over its first state variable, the last action and the time left."""
    p = libmdp.load_problem(path, example_overrides(path))
    first = p.state[0][0]
    state = [d[0] for d in p.state if d[0] not in p.sensor_names]  # Mountain Car's sensor `position`
    signals = [g[0] for g in p.signals]  # by default after the state; the EV cabin's sensor v_car shows one
    sensors = [s for s in p.sensor_names if s not in signals]
    return {"observation": {"state": state, "sensors": {s: {"min": -1e4, "max": 1e4} for s in sensors},
                            "features": {"twice_first": {"expr": f"2 * {first}", "min": -1e4, "max": 1e4}},
                            "last_action": True, "time_left": True}}


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: os.path.relpath(p, SOURCE_DIR))
def test_check_env_with_a_declared_observation(path):
    overrides = {**example_overrides(path), **declared_observation(path)}
    env = libmdp.make(path, overrides)
    assert env.observation_space.shape[0] > len(env.problem.state)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)


def test_sb3_check_env():
    from stable_baselines3.common.env_checker import check_env as sb3_check

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_check(libmdp.make(CABIN), warn=True)


def test_cabin_ev_registered_with_its_speed_in_the_observation():
    import gymnasium as gym

    env = gym.make("libmdp/CabinEV-v0")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    raw = env.unwrapped
    names = [d[0] for d in raw.problem.state] + [s[0] for s in raw.problem.signals]
    assert names[-1] == "v_car" and raw.observation_space.shape == (len(names),)
    obs, info = env.reset(seed=3)
    speeds = [obs[-1]]
    for _ in range(60):
        obs, *_ = env.step(0)
        speeds.append(obs[-1])
    # a drive cycle: the speed varies, within the declared bounds [0, 40] m/s
    assert min(speeds) >= 0 and max(speeds) <= 40 and max(speeds) > min(speeds)
