"""Stable-Baselines3's VecEnv over the C++ batch (import libmdp.sb3; needs stable_baselines3).

SB3 resets an env in the step that ends it (the final observation goes to
info["terminal_observation"]), where Gymnasium 1.0's vector envs reset on the next step; this
adapter drives the same C++ batch the SB3 way, with the same per-env seeding as make_vec.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np

from ._extras import require

require("gymnasium", "libmdp.sb3")
require("stable_baselines3", "libmdp.sb3")
from gymnasium.utils import seeding  # noqa: E402
from stable_baselines3.common.vec_env import VecEnv  # noqa: E402

from . import libmdp_ext as _ext  # noqa: E402
from ._problem import ActionCodec, load_problem, observation_space


class MdpSb3VecEnv(VecEnv):
    """num_envs copies of a problem for SB3 (PPO, DQN, A2C ...), stepped in C++ threads.

    info of an env whose episode ended carries "terminal_observation", "TimeLimit.truncated" and
    "episode" ({"r": return, "l": length}, as SB3's Monitor writes it).
    """

    def __init__(
        self,
        problem: str | os.PathLike,
        num_envs: int,
        threads: int = 0,
        overrides: Mapping[str, Any] | None = None,
        scenarios: str = "train",
        absorbing: str = "terminate",
    ):
        self.problem = load_problem(problem, overrides)
        self._batch = _ext.Batch(self.problem, int(num_envs), int(threads), scenarios, absorbing)
        self._buf = self._batch.buffers()
        self.codec = ActionCodec(self.problem)
        self.render_mode = None
        super().__init__(int(num_envs), observation_space(self.problem), self.codec.space("discrete"))
        self._count = len(self.problem.scenarios(scenarios))
        self._rngs: list[np.random.Generator | None] = [None] * self.num_envs
        self._returns = np.zeros(self.num_envs)
        self._lengths = np.zeros(self.num_envs, dtype=np.int64)
        self._actions: np.ndarray | None = None
        self._empty = [{} for _ in range(self.num_envs)]

    def _draw(self, i: int) -> int:
        if self._rngs[i] is None:
            self._rngs[i], _ = seeding.np_random()
        return int(self._rngs[i].integers(self._count))

    def reset(self):
        for i, s in enumerate(self._seeds):
            if s is not None or self._rngs[i] is None:
                self._rngs[i], _ = seeding.np_random(s)
        self._reset_seeds()
        nxt = self._buf["next_scenario"]
        for i in range(self.num_envs):
            nxt[i] = self._draw(i)
        self._batch.reset(np.ones(self.num_envs, dtype=bool))
        self._returns[:] = 0
        self._lengths[:] = 0
        return self._buf["obs"].copy()

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions).reshape(self.num_envs)

    def step_wait(self):
        b = self._buf
        self._batch.step(self._actions)
        reward = b["reward"].copy()
        self._returns += reward
        self._lengths += 1
        done = b["terminated"] | b["truncated"]
        infos = list(self._empty)
        if done.any():
            idx = np.flatnonzero(done)
            final = b["obs"][idx].copy()
            nxt = b["next_scenario"]
            for j, i in enumerate(idx):
                i = int(i)
                infos[i] = {
                    "terminal_observation": final[j],
                    "TimeLimit.truncated": bool(b["truncated"][i] and not b["terminated"][i]),
                    "episode": {"r": float(self._returns[i]), "l": int(self._lengths[i])},
                }
                nxt[i] = self._draw(i)
            self._batch.reset(done)
            self._returns[idx] = 0
            self._lengths[idx] = 0
        return b["obs"].copy(), reward, done, infos

    def close(self) -> None:
        pass

    def get_attr(self, attr_name: str, indices=None):
        return [getattr(self, attr_name)] * len(self._get_indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        setattr(self, attr_name, value)

    def env_method(self, method_name: str, *args, indices=None, **kwargs):
        return [getattr(self, method_name)(*args, **kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(self._get_indices(indices))

    def get_images(self):
        return [None] * self.num_envs
