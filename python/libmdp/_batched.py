"""A batch policy scored on a scenario set in one pass of the vector environment (needs Gymnasium)."""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ._problem import load_problem
from ._vector import MdpVectorEnv


def evaluate_batched(
    problem: str | os.PathLike,
    policy: Callable[[np.ndarray], Any],
    scenarios: str = "test",
    count: int | None = None,
    overrides: Mapping[str, Any] | None = None,
    threads: int = 1,
    lengths: bool = False,
):
    """The return of each of the first `count` scenarios of a set (all: None) under a batch policy
    (observations (n, d) -> actions (n,)), every scenario an environment of one vector env stepped
    together. The episodes run as the evaluator runs them (absorbing="horizon"), so each return is
    the evaluator's per-scenario `return` for the same actions; a policy that acts per observation
    alone (an SB3 model's deterministic predict) gives libmdp.evaluate's returns at a fraction of its
    cost (examples/python/bench_vec.py). With lengths=True, also each episode's steps."""
    total = len(load_problem(problem, overrides).scenarios(scenarios))
    n = total if count is None else int(count)
    if not 1 <= n <= total:
        raise ValueError(f"count: 1..{total} scenarios of the {scenarios} set, not {count}")
    vec = MdpVectorEnv(problem, n, threads=threads, overrides=overrides, scenarios=scenarios, absorbing="horizon",
                       copy=False, infos=False)
    obs, _ = vec.reset(options={"scenario": np.arange(n)})
    returns = np.zeros(n)
    steps = np.zeros(n, dtype=np.int64)
    done = np.zeros(n, dtype=bool)
    while not done.all():
        obs, reward, terminated, truncated, _ = vec.step(np.asarray(policy(obs), dtype=np.int64).reshape(n))
        returns += np.where(done, 0.0, reward)
        steps += ~done
        done |= terminated | truncated
    return (returns, steps) if lengths else returns
