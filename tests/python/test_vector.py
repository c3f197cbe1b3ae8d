"""The vector environment: bit-identical to single environments (through autoresets), to
Gymnasium's own SyncVectorEnv, and independent of the thread count."""

import gymnasium as gym
import numpy as np
import pytest
from conftest import CABIN, MOUNTAINCAR

import libmdp

SHORT = {"horizon": 25}  # many autoresets in few steps


def _actions(n, steps, count, seed=5):
    return np.random.default_rng(seed).integers(0, count, size=(steps, n))


def _single_trajectories(path, n, seed, acts, overrides):
    """Each env i alone, seeded seed + i, reset by hand when its episode ends (next-step autoreset)."""
    envs = [libmdp.make(path, overrides) for _ in range(n)]
    out = []
    for i, env in enumerate(envs):
        obs, _ = env.reset(seed=seed + i)
        rows, done, resets = [], False, 0
        for t in range(len(acts)):
            if done:
                obs, _ = env.reset()
                rows.append((obs, 0.0, False, False))
                done, resets = False, resets + 1
                continue
            obs, r, term, trunc, _ = env.step(acts[t, i])
            rows.append((obs, r, term, trunc))
            done = term or trunc
        out.append((rows, resets))
    return out


@pytest.mark.parametrize("path,threads", [(CABIN, 2), (CABIN, 1), (MOUNTAINCAR, 2)])
def test_vector_equals_single_envs_through_autoresets(path, threads):
    n, steps, seed = 6, 120, 11
    vec = libmdp.make_vec(path, n, threads=threads, overrides=SHORT)
    acts = _actions(n, steps, vec.single_action_space.n)
    single = _single_trajectories(path, n, seed, acts, SHORT)
    obs, _ = vec.reset(seed=seed)
    for t in range(steps):
        obs, r, term, trunc, _ = vec.step(acts[t])
        for i in range(n):
            o, ri, te, tr = single[i][0][t]
            assert np.array_equal(obs[i], o) and r[i] == ri and term[i] == te and trunc[i] == tr, (t, i)
    assert all(resets >= 2 for _, resets in single)


def test_vector_equals_gymnasium_sync_vector_env():
    n, steps = 4, 80
    sync = gym.vector.SyncVectorEnv([lambda: libmdp.make(CABIN, SHORT) for _ in range(n)])
    vec = libmdp.make_vec(CABIN, n, overrides=SHORT)
    acts = _actions(n, steps, 60, seed=9)
    o1, _ = sync.reset(seed=3)
    o2, _ = vec.reset(seed=3)
    assert np.array_equal(o1, o2)
    for t in range(steps):
        a = sync.step(acts[t])
        b = vec.step(acts[t])
        for x, y in zip(a[:4], b[:4]):
            assert np.array_equal(x, y), t
        mask = a[4].get("_r_comfort", np.zeros(n, bool))  # absent when every env reset in this step
        assert np.array_equal(mask, b[4]["_r_comfort"])
        assert np.array_equal(a[4]["r_comfort"][mask], b[4]["r_comfort"][mask]) if mask.any() else True


def test_results_do_not_depend_on_the_thread_count():
    n, steps = 700, 60  # batches under 128 envs run on the calling thread alone: this one is split
    acts = _actions(n, steps, 60, seed=1)
    runs = []
    for threads in (1, 2, 4):
        vec = libmdp.make_vec(CABIN, n, threads=threads, overrides=SHORT)
        assert vec.threads == threads
        vec.reset(seed=0)
        runs.append(np.stack([np.concatenate([x.ravel() for x in vec.step(acts[t])[:4]]) for t in range(steps)]))
    assert np.array_equal(runs[0], runs[1]) and np.array_equal(runs[0], runs[2])
    single = libmdp.make(CABIN, SHORT)  # and env 699 is the single env seeded 699
    single.reset(seed=699)
    obs = [single.step(acts[t, 699])[0] for t in range(20)]
    assert np.array_equal(np.stack(obs), runs[2][:20, 699 * 3:700 * 3])


def test_copy_false_returns_the_preallocated_buffers():
    vec = libmdp.make_vec(CABIN, 8, copy=False)
    o0, _ = vec.reset(seed=0)
    o1, r1, *_ = vec.step(np.zeros(8, dtype=np.int64))
    o2, r2, *_ = vec.step(np.zeros(8, dtype=np.int64))
    assert o1 is o2 and r1 is r2 and o0 is o1
    copied = libmdp.make_vec(CABIN, 8)
    c0, _ = copied.reset(seed=0)
    c1, *_ = copied.step(np.zeros(8, dtype=np.int64))
    assert c0 is not c1 and not np.array_equal(c0, c1)


def test_spaces_and_info_masks():
    vec = libmdp.make_vec(CABIN, 3, overrides={"horizon": 2})
    assert vec.observation_space.shape == (3, 3) and vec.action_space.nvec.tolist() == [60, 60, 60]
    vec.reset(seed=0)
    a = np.zeros(3, dtype=np.int64)
    vec.step(a)
    _, _, _, trunc, _ = vec.step(a)
    assert trunc.all()
    obs, r, term, trunc, info = vec.step(a)  # the autoreset step
    assert not term.any() and not trunc.any() and (r == 0).all()
    assert not info["_r_comfort"].any() and info["_scenario"].all()
