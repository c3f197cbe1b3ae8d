"""Python policies scored by the toolkit's own evaluator (mdp::evaluate), in `mdp evaluate --json` form."""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from . import libmdp_ext as _ext
from ._problem import load_problem


def as_policy(policy: Any) -> Callable[[np.ndarray], Any]:
    """A callable obs -> action: the policy itself, or an SB3 model's deterministic predict()."""
    if hasattr(policy, "predict") and callable(policy.predict):
        model = policy

        def predict(obs):
            return model.predict(obs, deterministic=True)[0]

        return predict
    if callable(policy):
        return policy
    raise TypeError(f"policy: a callable obs -> action or a model with predict(), not {type(policy).__name__}")


def _rows(policy: Any, name: str | None) -> list[tuple[str, Any, str | None]]:
    """(row name, policy, group) for each policy; several policies under one name are its seeds."""
    if isinstance(policy, Mapping):
        out = []
        for k, v in policy.items():
            out += _rows(v, str(k))
        return out
    if isinstance(policy, Sequence) and not isinstance(policy, str):
        if not policy:
            raise ValueError("policy: an empty list")
        base = name or "python"
        return [(f"{base}-seed{k}", p, base) for k, p in enumerate(policy)]
    if name is None:
        name = type(policy).__name__.lower() if hasattr(policy, "predict") else getattr(policy, "__name__", "python")
        if name == "<lambda>":
            name = "python"
    return [(name, policy, None)]


class Results(dict):
    """`mdp evaluate --json`'s document (a dict), plus the per-scenario values and scenarios.csv."""

    def __init__(self, doc: dict, csv_text: str):
        super().__init__(doc)
        self.csv = csv_text

    def scenario_values(self, row: str, figure: str) -> np.ndarray:
        """One figure of one row over the scenarios (in scenario order)."""
        return np.array(self["per_scenario"][row][figure])

    def write(self, folder: str | os.PathLike) -> str:
        """Writes results.json and scenarios.csv (what `mdp compare --include FILE` reads); returns the JSON path."""
        os.makedirs(folder, exist_ok=True)
        path = os.path.join(folder, "results.json")
        doc = {k: v for k, v in self.items() if k != "per_scenario"}
        with open(path, "w") as f:
            json.dump(doc, f, indent=2)
            f.write("\n")
        with open(os.path.join(folder, "scenarios.csv"), "w") as f:
            f.write(self.csv)
        return path


def _mean_rows(p: _ext.Problem, doc: dict, per: dict, groups: dict[str, list[str]]) -> str:
    """Adds each seed group's per-scenario mean row (as `mdp compare`'s learner rows); returns its CSV lines."""
    figures = p.figure_names
    lines = ""
    for group, members in groups.items():
        vals = {f: np.mean([per[m][f] for m in members], axis=0).tolist() for f in figures}
        per[group] = vals
        row: dict[str, Any] = {"name": group, "seeds": members}
        for f in figures:
            mean, ci, sd = _ext.aggregate(vals[f])
            row[f], row[f + "_ci95"], row[f + "_std"] = mean, ci, sd
        doc["controllers"].append(row)
        for i in range(len(vals[figures[0]])):
            lines += group + "," + str(i) + "".join("," + repr(float(vals[f][i])) for f in figures) + "\n"
    return lines


def evaluate(
    problem: str | os.PathLike,
    policy: Any,
    scenarios: str = "test",
    overrides: Mapping[str, Any] | None = None,
    name: str | None = None,
    threads: int = 1,
) -> Results:
    """Scores a policy (callable obs -> action, an SB3 model, a list of them: one per seed, or a dict
    name -> policy) on a scenario set with the toolkit's evaluator. Returns `mdp evaluate --json`'s
    document plus `per_scenario` (row -> figure -> values), with the problem's and scenarios' hashes.
    threads > 1 runs scenarios in parallel C++ workers that take turns at the GIL for each call."""
    p = load_problem(problem, overrides)
    rows = _rows(policy, name)
    names = [r[0] for r in rows]
    if len(set(names)) != len(names):
        raise ValueError(f"policy rows must have distinct names, got {names}")
    json_text, csv_text = _ext.evaluate(p, [(n, as_policy(pol)) for n, pol, _ in rows], scenarios, threads)
    doc = json.loads(json_text)
    per: dict[str, dict[str, list[float]]] = {}
    lines = csv_text.splitlines()
    header = lines[0].split(",")
    for line in lines[1:]:
        cells = line.split(",")
        cut = len(cells) - len(header) + 1  # a row name may hold commas (constant:a=1,b=2): not quoted
        d = per.setdefault(",".join(cells[:cut]), {f: [] for f in header[2:]})
        for f, v in zip(header[2:], cells[cut + 1:]):
            d[f].append(float(v))
    groups: dict[str, list[str]] = {}
    for n, _, g in rows:
        if g is not None:
            groups.setdefault(g, []).append(n)
    csv_text += _mean_rows(p, doc, per, groups)
    doc["per_scenario"] = per
    doc["source"] = "libmdp.evaluate (Python)"
    return Results(doc, csv_text)
