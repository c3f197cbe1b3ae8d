"""Stable-Baselines3 end to end on the cabin through the C++ batch: PPO 2,048 steps, DQN 1,000 steps,
then scored by the toolkit's evaluator; an evaluated episode's return is also checked against a
Gymnasium rollout of the same policy."""

import numpy as np
import torch
from conftest import CABIN

import libmdp
from libmdp.sb3 import MdpSb3VecEnv

torch.set_num_threads(1)


def _gym_return(model, k):
    env = libmdp.make(CABIN, scenarios="test", absorbing="horizon")
    obs, _ = env.reset(options={"scenario": k})
    ret, done = 0.0, False
    while not done:
        a, _ = model.predict(obs, deterministic=True)
        obs, r, term, trunc, _ = env.step(a)
        ret += r
        done = term or trunc
    return ret


def _check(model, steps):
    assert model.num_timesteps >= steps
    res = libmdp.evaluate(CABIN, model, name="agent")
    row = res["controllers"][0]
    assert res["scenarios"] == 200 and np.isfinite(row["mean_reward"]) and 0 <= row["comfort_fraction"] <= 1
    returns = res.scenario_values("agent", "return")
    for k in (0, 101):
        assert _gym_return(model, k) == returns[k]


def test_ppo_2048_steps():
    from stable_baselines3 import PPO

    env = MdpSb3VecEnv(CABIN, 8, overrides={"reward.energy_weight": 10000})
    env.seed(0)
    model = PPO("MlpPolicy", env, n_steps=256, batch_size=256, n_epochs=2, seed=0, device="cpu")
    model.learn(2048)
    assert len(model.ep_info_buffer) == 0 or all("r" in e for e in model.ep_info_buffer)
    _check(model, 2048)


def test_dqn_1000_steps():
    from stable_baselines3 import DQN

    env = MdpSb3VecEnv(CABIN, 4)
    env.seed(0)
    model = DQN("MlpPolicy", env, learning_starts=200, buffer_size=5000, train_freq=4, seed=0, device="cpu")
    model.learn(1000)
    _check(model, 1000)


def test_sb3_vec_env_matches_make_vec_until_the_first_end():
    n = 3
    sb3, vec = MdpSb3VecEnv(CABIN, n, overrides={"horizon": 5}), libmdp.make_vec(CABIN, n, overrides={"horizon": 5})
    sb3.seed(2)
    o1, (o2, _) = sb3.reset(), vec.reset(seed=2)
    assert np.array_equal(o1, o2)
    for t in range(5):
        sb3.step_async(np.full(n, 40))
        o1, r1, d1, infos = sb3.step_wait()
        o2, r2, te, tr, _ = vec.step(np.full(n, 40))
        assert np.array_equal(r1, r2) and np.array_equal(d1, te | tr)
    assert all(np.array_equal(i["terminal_observation"], o2[j]) for j, i in enumerate(infos))
    assert all(i["episode"]["l"] == 5 for i in infos)
