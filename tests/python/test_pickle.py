"""Environments pickle mid-episode (so AsyncVectorEnv and SubprocVecEnv work)."""

import pickle

import cloudpickle
import gymnasium as gym
import numpy as np
from conftest import CABIN

import libmdp


def test_single_env_pickles_mid_episode():
    env = libmdp.make(CABIN, {"horizon": 40})
    env.reset(seed=4)
    for _ in range(15):
        env.step(7)
    for dumps in (pickle.dumps, cloudpickle.dumps):
        copy = pickle.loads(dumps(env))
        for t in range(60):  # through the end and two resets
            a, b = env.step(t % 60), copy.step(t % 60)
            assert np.array_equal(a[0], b[0]) and a[1:4] == b[1:4]
            if a[2] or a[3]:
                assert np.array_equal(env.reset()[0], copy.reset()[0])
        env.reset(seed=4)
        for _ in range(15):
            env.step(7)


def test_vector_env_pickles():
    vec = libmdp.make_vec(CABIN, 5, overrides={"horizon": 10})
    vec.reset(seed=1)
    for _ in range(7):
        vec.step(np.arange(5))
    copy = pickle.loads(pickle.dumps(vec))
    for t in range(30):
        a, b = vec.step(np.full(5, t)), copy.step(np.full(5, t))
        for x, y in zip(a[:4], b[:4]):
            assert np.array_equal(x, y)


def test_async_vector_env_matches_ours():
    fns = [lambda: libmdp.make(CABIN, {"horizon": 12}) for _ in range(2)]
    asyn = gym.vector.AsyncVectorEnv(fns)
    vec = libmdp.make_vec(CABIN, 2, overrides={"horizon": 12})
    try:
        assert np.array_equal(asyn.reset(seed=5)[0], vec.reset(seed=5)[0])
        for t in range(30):
            a, b = asyn.step(np.array([t % 60, 59])), vec.step(np.array([t % 60, 59]))
            for x, y in zip(a[:4], b[:4]):
                assert np.array_equal(x, y)
    finally:
        asyn.close()


def test_sb3_subproc_vec_env_runs_our_envs():
    from stable_baselines3.common.vec_env import SubprocVecEnv

    sub = SubprocVecEnv([lambda: libmdp.make(CABIN) for _ in range(2)], start_method="fork")
    try:
        sub.seed(8)
        obs = sub.reset()
        local = [libmdp.make(CABIN) for _ in range(2)]
        assert np.array_equal(obs, np.stack([e.reset(seed=8 + i)[0] for i, e in enumerate(local)]))
        for _ in range(3):
            sub.step_async(np.array([5, 40]))
            o, r, d, _ = sub.step_wait()
            mine = [local[0].step(5), local[1].step(40)]
            assert np.array_equal(o, np.stack([m[0] for m in mine])) and r.tolist() == [m[1] for m in mine]
    finally:
        sub.close()
