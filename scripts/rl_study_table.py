#!/usr/bin/env python3
"""The tables of docs/rl-study.md from the results.json of each scripts/rl_study.sh group.

For every learner row of each group (the paper's `rl` and the named variants): seeds, the
normalised score's mean and IQM with their 95 % stratified bootstrap intervals, the probability of
improvement over the paper's `rl` (paired per scenario), comfort and HVAC power, and each seed's
score. Every number is read from the run's results.json; nothing is recomputed here.

Usage: scripts/rl_study_table.py [OUT] [GROUP ...]   (default OUT results/study, every group found)
"""
import json
import pathlib
import sys


def interval(i):
    return f"{i['estimate']:.3f} [{i['ci95'][0]:.3f}, {i['ci95'][1]:.3f}]"


def group_table(results):
    rows = {c["name"]: c for c in results["controllers"]}
    learners = [c for c in results["controllers"] if c["kind"] == "learned_mean"]
    out = [
        "| learner | seeds | score: mean [95 % CI] | IQM | P(> rl) | comfort | power (kW) | per seed |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for c in learners:
        name = c["name"]
        seeds = [rows[f"{name}-seed{k}"]["normalised_score"] for k in range(1, c["statistics_seeds"] + 1)]
        poi = "—" if name == "rl" else interval(c["probability_of_improvement"]["rl"])
        out.append(
            f"| {name} | {c['statistics_seeds']} | {interval(c['mean_interval'])} | {interval(c['iqm'])} | {poi} "
            f"| {100 * c['comfort_fraction']:.1f} % | {c['mean_hvac_power_kw']:.2f} | "
            + ", ".join(f"{s:.3f}" for s in seeds)
            + " |"
        )
    return "\n".join(out)


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "results/study")
    groups = sys.argv[2:] or sorted(p.parent.name for p in out.glob("*/results.json"))
    for g in groups:
        f = out / g / "results.json"
        if not f.exists():
            print(f"## {g}\n\n(no {f})\n")
            continue
        print(f"## {g}\n\n`{(out / g / 'command.txt').read_text().strip()}`\n")
        print(group_table(json.loads(f.read_text())) + "\n")


if __name__ == "__main__":
    main()
