#!/usr/bin/python3
"""Paired per-scenario differences between rows of a compare run, with 95 % percentile bootstrap
intervals over the test scenarios (a learner's row is its seeds' per-scenario mean, as compare
writes it in scenarios.csv).

  /usr/bin/python3 scripts/paired_differences.py RUN/scenarios.csv A:B [A:B ...] [--figure mean_reward]
      [--resamples 2000] [--seed 1]

Prints A - B for each pair: the mean difference and its interval (docs/ev-benchmark.md)."""

import argparse
import csv
import random
import sys


def read_rows(path):
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["controller"], {})[int(r["scenario"])] = r
    return rows


def paired(rows, a, b, figure, resamples, seed):
    for name in (a, b):
        if name not in rows:
            sys.exit(f"no row '{name}' in the file (rows: {', '.join(sorted(rows))})")
    if sorted(rows[a]) != sorted(rows[b]):
        sys.exit(f"rows '{a}' and '{b}' cover different scenarios")
    d = [float(rows[a][i][figure]) - float(rows[b][i][figure]) for i in sorted(rows[a])]
    rnd = random.Random(seed)
    means = sorted(sum(d[rnd.randrange(len(d))] for _ in d) / len(d) for _ in range(resamples))
    return sum(d) / len(d), means[int(0.025 * resamples)], means[int(0.975 * resamples) - 1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenarios")
    ap.add_argument("pairs", nargs="+", help="A:B (row names)")
    ap.add_argument("--figure", default="mean_reward")
    ap.add_argument("--resamples", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rows = read_rows(args.scenarios)
    for pair in args.pairs:
        a, sep, b = pair.partition(":")
        if not sep:
            sys.exit(f"{pair}: expected A:B")
        m, lo, hi = paired(rows, a, b, args.figure, args.resamples, args.seed)
        print(f"{args.figure}: {a} - {b}: {m:+.4f} [{lo:+.4f}, {hi:+.4f}]")


if __name__ == "__main__":
    main()
