#!/usr/bin/env python3
"""Convergence of the DP oracle as the grid and hold are refined: runs mdp-dp per setting on the
same test scenarios and prints the Markdown table of docs/dp.md.

  plugins/dp/tool/convergence.py BUILD/plugins/dp/mdp-dp examples/cabin/paper.yaml \
      --scenarios 40 --grids 26,51,101,201 --holds 1,2,5,10,20 [--replan-holds 5,10,20 --replan-grid 101]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def run(tool, problem, grid, hold, replan, args):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "r.json")
        cmd = [tool, problem, "--scenarios", str(args.scenarios), "--threads", str(args.threads), "--json", out,
               "--dp", f"hold={hold}", "--dp", f"replan={'true' if replan else 'false'}"]
        for v in args.variables.split(","):
            cmd += ["--dp", f"grid.{v}={grid}"]
        for s in args.set:
            cmd += ["--set", s]
        # mdp-dp finds libmdp.so via LD_LIBRARY_PATH or its runpath
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            return json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tool")
    ap.add_argument("problem")
    ap.add_argument("--scenarios", type=int, default=40)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--variables", default="T_c,T_m")
    ap.add_argument("--grids", default="26,51,101,201")
    ap.add_argument("--holds", default="1,2,5,10,20")
    ap.add_argument("--replan-holds", default="")
    ap.add_argument("--replan-grid", type=int, default=101)
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args()
    runs = [(int(g), int(h), False) for g in args.grids.split(",") for h in args.holds.split(",")]
    runs += [(args.replan_grid, int(h), True) for h in args.replan_holds.split(",") if h]
    print("| grid | hold | replan | rollout mean reward | grid estimate | estimate - rollout | comfort "
          "| CPU s / scenario |")
    print("|---:|---:|:---:|---:|---:|---:|---:|---:|")
    for g, h, rp in runs:
        r = run(args.tool, args.problem, g, h, rp, args)
        n = r["scenarios"]
        comfort = r.get("comfort_fraction", float("nan"))
        print(f"| {g}x{g} | {h} | {'yes' if rp else 'no'} | {r['mean_reward']:.5f} | {r['grid_estimate']:.5f} | "
              f"{r['grid_estimate'] - r['mean_reward']:+.5f} | {comfort:.4f} | {r['cpu_seconds'] / n:.3f} |",
              flush=True)


if __name__ == "__main__":
    sys.exit(main())
