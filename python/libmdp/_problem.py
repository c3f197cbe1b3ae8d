"""Loading problem files, and the Gymnasium spaces of a problem."""

from __future__ import annotations

import errno
import json
import os
from collections.abc import Mapping
from typing import Any

import numpy as np

from . import libmdp_ext as _ext


def _override_text(key: str, value: Any) -> str:
    if not isinstance(key, str) or not key:
        raise TypeError(f"override keys are dotted key paths (str), not {key!r}")
    if isinstance(value, str):
        text = value
    elif isinstance(value, (bool, np.bool_)):
        text = "true" if value else "false"
    elif isinstance(value, (int, float, np.integer, np.floating)):
        text = json.dumps(value.item() if isinstance(value, np.generic) else value)
    elif isinstance(value, (list, tuple, dict)):
        text = json.dumps(value)  # JSON is YAML's flow style
    else:
        raise TypeError(f"override {key}: a str, number, bool, list or dict, not {type(value).__name__}")
    return f"{key}={text}"


def load_problem(problem: str | os.PathLike, overrides: Mapping[str, Any] | None = None) -> _ext.Problem:
    """Loads a problem file, applying `--set`-style overrides ({"reward.energy_weight": 10000})."""
    if isinstance(problem, _ext.Problem):
        if overrides:
            raise ValueError("overrides apply to a problem file, not to a loaded problem")
        return problem
    try:
        path = os.fspath(problem)
    except TypeError:
        raise TypeError(f"problem: a file path, not {type(problem).__name__}") from None
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    if not os.path.exists(path):
        raise FileNotFoundError(errno.ENOENT, "problem file not found", path)
    if os.path.isdir(path):
        raise IsADirectoryError(errno.EISDIR, "a problem is a YAML file, not a folder", path)
    if overrides is None:
        overrides = {}
    if not isinstance(overrides, Mapping):
        raise TypeError(f"overrides: a mapping of key paths to values, not {type(overrides).__name__}")
    return _ext.load(os.path.abspath(path), [_override_text(k, v) for k, v in overrides.items()])


def observation_space(p: _ext.Problem):
    """The observation's box (a gymnasium Box of float64): the problem's declared `observation:`
    components with their declared bounds, or, without that section, the state and its ranges."""
    from gymnasium import spaces

    lo = np.array([c[1] for c in p.observation], dtype=np.float64)
    hi = np.array([c[2] for c in p.observation], dtype=np.float64)
    return spaces.Box(lo, hi, dtype=np.float64)


def observation_names(p: _ext.Problem) -> list[str]:
    """The names of the observation's components, in order."""
    return [c[0] for c in p.observation]


class ActionCodec:
    """Between the problem's flat action index (last dimension fastest) and named values."""

    def __init__(self, p: _ext.Problem):
        self.names = [d[0] for d in p.actions]
        self.values = [list(d[1]) for d in p.actions]
        self.sizes = np.array([len(v) for v in self.values], dtype=np.int64)
        self.count = int(p.action_count)
        strides = np.ones(len(self.sizes), dtype=np.int64)
        for d in range(len(self.sizes) - 2, -1, -1):
            strides[d] = strides[d + 1] * self.sizes[d + 1]
        self.strides = strides

    def space(self, kind: str):
        """The gymnasium action space: Discrete (flat index) or MultiDiscrete (one index per dimension)."""
        from gymnasium import spaces

        if kind == "discrete":
            return spaces.Discrete(self.count)
        if kind == "multidiscrete":
            return spaces.MultiDiscrete(self.sizes)
        raise ValueError(f"action_space '{kind}': expected 'discrete' or 'multidiscrete'")

    def decode(self, a: int) -> dict[str, float]:
        """The named values of flat action `a`."""
        a = int(_ext.to_action(a, self.count))
        return {n: self.values[d][(a // int(self.strides[d])) % int(self.sizes[d])] for d, n in enumerate(self.names)}

    def encode(self, values: Mapping[str, float]) -> int:
        """The flat index of named values (each must be one of its dimension's values)."""
        if set(values) != set(self.names):
            raise ValueError(f"action values name {sorted(values)}; the action dimensions are {self.names}")
        a = 0
        for d, n in enumerate(self.names):
            v = values[n]
            if v not in self.values[d]:
                raise ValueError(f"action {n} = {v!r} is not one of {self.values[d]}")
            a += self.values[d].index(v) * int(self.strides[d])
        return a

    def flatten(self, components: Any, batch: int | None) -> np.ndarray | int:
        """Flat indices from MultiDiscrete components (shape (D,) or (batch, D))."""
        c = np.asarray(components)
        want = (len(self.sizes),) if batch is None else (batch, len(self.sizes))
        if c.dtype.kind == "f" and np.isnan(c).any():
            raise ValueError("MultiDiscrete action contains NaN")
        if c.dtype.kind not in "iu":
            raise TypeError(f"MultiDiscrete actions are integers, not dtype {c.dtype}")
        if c.shape != want:
            raise ValueError(f"MultiDiscrete action: expected shape {want}, got {c.shape}")
        if (c < 0).any() or (c >= self.sizes).any():
            raise ValueError(f"MultiDiscrete action {c.tolist()} is outside {self.sizes.tolist()}")
        flat = c.astype(np.int64) @ self.strides
        return int(flat) if batch is None else flat
