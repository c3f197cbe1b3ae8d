"""num_envs episodes of one problem, stepped together in C++: a gymnasium.vector.VectorEnv."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector.utils import batch_space

from . import libmdp_ext as _ext
from ._env import DRAW, info_keys, scenario_request
from ._problem import ActionCodec, load_problem, observation_space


def _seeds(seed: int | Sequence[int | None] | None, n: int) -> list[int | None]:
    if seed is None:
        return [None] * n
    if isinstance(seed, (int, np.integer)) and not isinstance(seed, (bool, np.bool_)):
        return [int(seed) + i for i in range(n)]  # SyncVectorEnv's convention: env i gets seed + i
    if isinstance(seed, Sequence) and not isinstance(seed, str):
        if len(seed) != n:
            raise ValueError(f"seed: {len(seed)} seeds for {n} environments")
        return list(seed)
    raise TypeError(f"seed: an int, a list of {n} ints or None, not {type(seed).__name__}")


class MdpVectorEnv(gym.vector.VectorEnv):
    """num_envs copies of a problem stepped in C++ threads, with Gymnasium 1.0's next-step autoreset.

    Env i is the single environment MdpEnv seeded with seed + i: the same scenarios, the same
    trajectories, bit for bit. Each env keeps its own np.random.Generator, used only when it resets.
    Observations, rewards and flags are written into buffers allocated once; `copy=True` (the default)
    returns copies of them, `copy=False` the buffers themselves (overwritten by the next step).
    """

    metadata = {"autoreset_mode": "next_step"}

    def __init__(
        self,
        problem: str | os.PathLike,
        num_envs: int,
        threads: int = 0,
        overrides: Mapping[str, Any] | None = None,
        scenarios: str = "train",
        absorbing: str = "terminate",
        action_space: str = "discrete",
        copy: bool = True,
        infos: bool = True,
    ):
        if isinstance(num_envs, (bool, np.bool_)) or not isinstance(num_envs, (int, np.integer)):
            raise TypeError(f"num_envs: an integer, not {type(num_envs).__name__}")
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, not {num_envs}")
        if isinstance(threads, (bool, np.bool_)) or not isinstance(threads, (int, np.integer)):
            raise TypeError(f"threads: an integer, not {type(threads).__name__}")
        self.problem = load_problem(problem, overrides)
        self._args = dict(problem=os.path.abspath(os.fspath(problem)), num_envs=int(num_envs), threads=int(threads),
                          overrides=dict(overrides or {}), scenarios=scenarios, absorbing=absorbing,
                          action_space=action_space, copy=copy, infos=infos)
        self.num_envs = int(num_envs)
        self._batch = _ext.Batch(self.problem, self.num_envs, int(threads), scenarios, absorbing)
        self._buf = self._batch.buffers()
        self.codec = ActionCodec(self.problem)
        self.single_observation_space = observation_space(self.problem)
        self.single_action_space = self.codec.space(action_space)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._multi = action_space == "multidiscrete"
        self._copy = bool(copy)
        self._infos = bool(infos)
        self._count = len(self.problem.scenarios(scenarios))
        self._rngs: list[np.random.Generator | None] = [None] * self.num_envs
        self._all = np.ones(self.num_envs, dtype=bool)
        self._term_keys, self._metric_keys = info_keys(self.problem)
        self._batch.set_infos(self._infos)
        self._nf, self._nu = self._batch.out_sizes  # one step's copies: doubles, bytes
        self._odim = self.single_observation_space.shape[0]
        b = self._buf
        self._obs, self._rew, self._term, self._trunc = b["obs"], b["reward"], b["terminated"], b["truncated"]
        self._pending, self._next = b["pending_reset"], b["next_scenario"]

    @property
    def threads(self) -> int:
        """The worker threads stepping the batch."""
        return self._batch.threads

    def _draw(self, i: int) -> int:
        if self._rngs[i] is None:
            self._rngs[i], _ = seeding.np_random()
        return int(self._rngs[i].integers(self._count))

    def reset(self, *, seed=None, options: dict[str, Any] | None = None):
        seeds = _seeds(seed, self.num_envs)
        for i, s in enumerate(seeds):
            if s is not None or self._rngs[i] is None:
                self._rngs[i], _ = seeding.np_random(s)
        if seed is not None:
            self._np_random, self._np_random_seed = seeding.np_random(seeds[0])
        fixed = self._scenario_option(options)
        nxt = self._buf["next_scenario"]
        for i in range(self.num_envs):
            nxt[i] = self._draw(i) if fixed is None else fixed[i]
        self._batch.reset(self._all)
        obs = self._buf["obs"]
        info = {"scenario": self._buf["scenario"].copy(), "_scenario": self._all.copy()}
        return (obs.copy() if self._copy else obs), info

    def _scenario_option(self, options) -> np.ndarray | None:
        requested = scenario_request(options)
        if requested is DRAW:
            return None
        k = np.broadcast_to(np.asarray(requested), (self.num_envs,))
        if k.dtype.kind not in "iu":
            raise TypeError(f"options['scenario']: integers, not dtype {k.dtype}")
        if (k < 0).any() or (k >= self._count).any():
            raise ValueError(f"options['scenario'] is outside the scenario set (0..{self._count - 1})")
        return k.astype(np.int64)

    def step(self, actions):
        if self._multi:
            actions = self.codec.flatten(actions, self.num_envs)
        elif not isinstance(actions, np.ndarray):
            actions = np.asarray(actions)
        resetting = self._pending.copy()
        if resetting.any():
            for i in np.flatnonzero(resetting):  # per episode, not per step
                self._next[i] = self._draw(int(i))
        if not self._copy:
            self._batch.step(actions)
            b = self._buf
            return (self._obs, self._rew, self._term, self._trunc,
                    self._info(resetting, b["terms"], b["signals"], b["absorbed"]) if self._infos else {})
        # The copies: two fresh arrays the C++ workers write as they step their chunks.
        f, u = np.empty(self._nf), np.empty(self._nu, dtype=bool)
        self._batch.step_into(actions, f, u)
        n, d = self.num_envs, self._odim
        obs, rew, term, trunc = f[:n * d].reshape(n, d), f[n * d:n * d + n], u[:n], u[n:2 * n]
        if not self._infos:
            return obs, rew, term, trunc, {}
        nt = len(self._term_keys)
        terms = f[n * d + n:n * (d + 1 + nt)].reshape(nt, n)
        signals = f[n * (d + 1 + nt):].reshape(len(self._metric_keys), n)
        return obs, rew, term, trunc, self._info(resetting, terms, signals, u[2 * n:])

    def _info(self, resetting: np.ndarray, terms: np.ndarray, signals: np.ndarray,
              absorbed: np.ndarray) -> dict[str, Any]:
        """The info arrays: one row of `terms` / `signals` per key (copies, or the buffers with copy=False)."""
        b = self._buf
        stepped = ~resetting
        info: dict[str, Any] = {}
        for j, k in enumerate(self._term_keys):
            info[k], info["_" + k] = terms[j], stepped
        for j, k in enumerate(self._metric_keys):
            info[k], info["_" + k] = signals[j], stepped
        info["absorbed"], info["_absorbed"] = absorbed, stepped
        info["scenario"], info["_scenario"] = b["scenario"].copy(), self._all
        return info

    def decode(self, action) -> dict[str, float]:
        """The named values of a flat action index."""
        return self.codec.decode(action)

    def __getstate__(self):
        rngs = [g.bit_generator.state if g is not None else None for g in self._rngs]
        eps = [self._batch.get_state(i) for i in range(self.num_envs)]
        return {"args": self._args, "rngs": rngs, "episodes": eps}

    def __setstate__(self, state):
        self.__init__(**state["args"])
        for i, st in enumerate(state["rngs"]):
            if st is not None:
                g = np.random.Generator(np.random.PCG64())
                g.bit_generator.state = st
                self._rngs[i] = g
        for i, ep in enumerate(state["episodes"]):
            self._batch.set_state(i, ep)


def make_vec(
    problem: str | os.PathLike,
    num_envs: int,
    threads: int = 0,
    overrides: Mapping[str, Any] | None = None,
    scenarios: str = "train",
    absorbing: str = "terminate",
    action_space: str = "discrete",
    copy: bool = True,
    infos: bool = True,
) -> MdpVectorEnv:
    """A gymnasium.vector.VectorEnv of num_envs copies of a problem, stepped in C++ (threads=0: all cores)."""
    return MdpVectorEnv(problem, num_envs, threads, overrides, scenarios, absorbing, action_space, copy, infos)
