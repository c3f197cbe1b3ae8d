"""One problem as a gymnasium.Env (a C++ batch of one)."""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from . import libmdp_ext as _ext
from ._problem import ActionCodec, load_problem, observation_space

_ONE = np.ones(1, dtype=bool)


DRAW = object()  # scenario_request: no scenario asked for


def scenario_request(options: Mapping[str, Any] | None) -> Any:
    """The value of reset(options={"scenario": ...}) as given (DRAW: none); other options are errors."""
    if options is None:
        return DRAW
    if not isinstance(options, Mapping):
        raise TypeError(f"options: a dict, not {type(options).__name__}")
    unknown = set(options) - {"scenario"}
    if unknown:
        raise ValueError(f"unknown reset options {sorted(unknown)}; the one option is 'scenario'")
    return options.get("scenario", DRAW)


def scenario_option(options: Mapping[str, Any] | None, count: int) -> int | None:
    """The scenario that reset(options={"scenario": k}) asks for (None: draw one)."""
    k = scenario_request(options)
    if k is DRAW:
        return None
    if isinstance(k, (bool, np.bool_)) or not isinstance(k, (int, np.integer)):
        raise TypeError(f"options['scenario']: an integer, not {type(k).__name__}")
    if not 0 <= int(k) < count:
        raise ValueError(f"options['scenario'] = {k} is outside the scenario set (0..{count - 1})")
    return int(k)


def info_keys(p: _ext.Problem) -> tuple[list[str], list[str]]:
    """Keys of the reward terms and of the metrics' per-step signals in `info`."""
    return ["r_" + t for t in p.term_names], [m[0] for m in p.metrics]


class MdpEnv(gym.Env):
    """A libmdp problem as a Gymnasium environment (docs/python.md).

    Observations are the state (float64, clipped onto the state space); actions are the flat index
    of the problem's action set (Discrete) or one index per action dimension (MultiDiscrete).
    reset() draws the start from the scenario set with the env's np_random; the horizon truncates.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        problem: str | os.PathLike,
        overrides: Mapping[str, Any] | None = None,
        scenarios: str = "train",
        absorbing: str = "terminate",
        action_space: str = "discrete",
    ):
        self.problem = load_problem(problem, overrides)
        self._args = dict(
            problem=os.path.abspath(os.fspath(problem)) if not isinstance(problem, _ext.Problem) else problem,
            overrides=dict(overrides or {}),
            scenarios=scenarios,
            absorbing=absorbing,
            action_space=action_space,
        )
        self._batch = _ext.Batch(self.problem, 1, 1, scenarios, absorbing)
        self._buf = self._batch.buffers()
        self.codec = ActionCodec(self.problem)
        self.observation_space = observation_space(self.problem)
        self.action_space = self.codec.space(action_space)
        self._multi = action_space == "multidiscrete"
        self._count = len(self.problem.scenarios(scenarios))
        self._term_keys, self._metric_keys = info_keys(self.problem)

    # --- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        k = scenario_option(options, self._count)
        if k is None:
            k = int(self.np_random.integers(self._count))
        self._buf["next_scenario"][0] = k
        self._batch.reset(_ONE)
        return self._buf["obs"][0].copy(), {"scenario": k}

    def step(self, action):
        if self._multi:
            a = self.codec.flatten(action, None)
        else:
            a = _ext.to_action(action, self.codec.count)
        self._batch.step_one(a)
        b = self._buf
        return (b["obs"][0].copy(), float(b["reward"][0]), bool(b["terminated"][0]), bool(b["truncated"][0]),
                self._info())

    def _info(self) -> dict[str, Any]:
        b = self._buf
        info: dict[str, Any] = dict(zip(self._term_keys, b["terms"][:, 0].tolist()))
        info.update(zip(self._metric_keys, b["signals"][:, 0].tolist()))
        info["absorbed"] = bool(b["absorbed"][0])
        info["scenario"] = int(b["scenario"][0])
        info["step"] = int(b["steps"][0])
        return info

    # --- helpers ---------------------------------------------------------------------------------
    def decode(self, action) -> dict[str, float]:
        """The named values of a flat action index."""
        return self.codec.decode(action)

    def encode(self, values: Mapping[str, float]) -> int:
        """The flat action index of named values."""
        return self.codec.encode(values)

    # --- pickling: the constructor's arguments, the generator and the episode ---------------------
    def __getstate__(self):
        rng = self._np_random.bit_generator.state if self._np_random is not None else None
        return {"args": self._args, "rng": rng, "seed": self._np_random_seed, "episode": self._batch.get_state(0)}

    def __setstate__(self, state):
        self.__init__(**state["args"])
        if state["rng"] is not None:
            g = np.random.Generator(np.random.PCG64())
            g.bit_generator.state = state["rng"]
            self._np_random = g
        self._np_random_seed = state["seed"]
        self._batch.set_state(0, state["episode"])


def make(
    problem: str | os.PathLike,
    overrides: Mapping[str, Any] | None = None,
    scenarios: str = "train",
    absorbing: str = "terminate",
    action_space: str = "discrete",
) -> MdpEnv:
    """A gymnasium.Env of a problem file (docs/python.md)."""
    return MdpEnv(problem, overrides, scenarios, absorbing, action_space)
