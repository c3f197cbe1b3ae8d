#!/usr/bin/python3
"""Which scale is the paper's "average reward" column on? (issue 17)

Runs the paper's 13 table rows (the 12 named controllers of the problem, untuned, and an RL
policy) on the first N test scenarios with `mdp simulate` (one CSV row per step), averages the
per-step rewards over scenarios into one 500-step profile per row, and fits candidate
definitions of the paper's column (at most one fitted parameter each, least squares over the 13
rows) with leave-one-out residuals and Spearman rank correlations.

    /usr/bin/python3 scripts/paper_reward_scale.py --mdp MDP --problem PAPER.yaml \
        --policy POLICY.bin --out DIR [--scenarios 200] [--jobs 2]

Writes DIR/reward_scale.json (per-row figures, the fit table, LOO residuals) and prints the fit
table. Deterministic: the simulations are deterministic and the fits are closed-form or a fixed
grid search followed by a fixed golden-section refinement. See docs/reward-scale.md.
"""
import argparse
import concurrent.futures as cf
import csv
import hashlib
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time


# The paper's table (cabin-comfort-rl.tex, table "tab:Reward-Comfort-and"), in its order:
# (row, average reward, % time in comfort, average HVAC power kW).
PAPER = [
    ("commercial-avg", -2.9, 5.0, 1.4),
    ("commercial-et", -2.9, 5.1, 1.4),
    ("bang-bang-et", -2.8, 28.0, 2.0),
    ("commercial-air", -2.8, 6.6, 1.3),
    ("fuzzy-avg", -2.7, 2.6, 0.94),
    ("fuzzy-air", -2.5, 2.2, 0.76),
    ("proportional-et", -2.3, 18.0, 0.91),
    ("bang-bang-air", -2.3, 13.0, 0.72),
    ("proportional-air", -2.2, 12.0, 0.59),
    ("proportional-avg", -2.2, 17.0, 0.7),
    ("fuzzy-et", -2.1, 42.0, 1.2),
    ("bang-bang-avg", -1.6, 55.0, 0.88),
    ("rl", -1.2, 67.0, 0.77),
]


def spearman(a, b):
    """Spearman's rho with average ranks for ties (the paper's column has ties)."""
    def ranks(x):
        order = sorted(range(len(x)), key=lambda i: x[i])
        r = [0.0] * len(x)
        i = 0
        while i < len(x):
            j = i
            while j + 1 < len(x) and x[order[j + 1]] == x[order[i]]:
                j += 1
            for m in range(i, j + 1):
                r[order[m]] = (i + j) / 2.0 + 1.0
            i = j + 1
        return r
    ra, rb = ranks(a), ranks(b)
    ma, mb = sum(ra) / len(ra), sum(rb) / len(rb)
    ra = [v - ma for v in ra]
    rb = [v - mb for v in rb]
    den = math.sqrt(sum(v * v for v in ra) * sum(v * v for v in rb))
    return sum(u * v for u, v in zip(ra, rb)) / den if den > 0 else float("nan")


COLS = ("reward", "r_comfort", "r_energy", "r_out_of_bounds")


def simulate(mdp, problem, controller, k, tmpdir):
    """One episode: a list of per-step [reward, r_comfort, r_energy, r_out_of_bounds]."""
    path = os.path.join(tmpdir, re.sub(r"[^A-Za-z0-9]", "_", controller)[-60:] + f"-{k}.csv")
    run = subprocess.run([mdp, "simulate", problem, "--controller", controller, "--scenario",
                          str(k), "--csv", path], capture_output=True, text=True)
    if run.returncode != 0:  # simulate prints its episode summary on stderr: keep it only on failure
        raise RuntimeError(f"simulate {controller} scenario {k}: {run.stderr}")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    os.remove(path)
    return [[float(r[c]) for c in COLS] for r in rows]


# ---- candidates: each maps the per-row mean profiles (+ a parameter) to 13 predictions -------
def fit_closed_linear(x, y):
    """y ~ p * x, least squares."""
    return sum(u * v for u, v in zip(x, y)) / sum(u * u for u in x)


def golden(f, lo, hi, iters=80):
    g = (math.sqrt(5) - 1) / 2
    a, b = lo, hi
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(iters):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
    return (a + b) / 2


def sse(pred, idx, y):
    return sum((pred[i] - yy) ** 2 for i, yy in zip(idx, y))


def make_candidates(prof_r, prof_c, prof_e):
    """prof_*: per row, the per-step mean over scenarios (a list of T floats)."""
    T = len(prof_r[0])
    mean = lambda v: sum(v) / len(v)
    mean_r = [mean(p) for p in prof_r]
    mean_c = [mean(p) for p in prof_c]
    mean_e = [mean(p) for p in prof_e]
    cum = []  # cum[row][W-1] = sum of the first W steps
    for p in prof_r:
        s, c = 0.0, []
        for v in p:
            s += v
            c.append(s)
        cum.append(c)

    def disc(gamma):
        return [sum(v * gamma ** t for t, v in enumerate(p)) for p in prof_r]

    # grid over 1 - gamma, log-spaced from 1e-4 to 0.9 (gamma 0.1 ... 0.9999), then golden section
    NG = 200
    grid_l = [-4 + (math.log10(0.9) + 4) * i / (NG - 1) for i in range(NG)]
    grid_pred = [disc(1 - 10 ** u) for u in grid_l]

    def fit_gamma(idx, y):
        e = [sse(gp, idx, y) for gp in grid_pred]
        i = min(range(NG), key=lambda j: e[j])
        lo, hi = grid_l[max(i - 1, 0)], grid_l[min(i + 1, NG - 1)]
        best = golden(lambda u: sse(disc(1 - 10 ** u), idx, y), lo, hi, iters=40)
        return 1 - 10 ** best

    def fit_window(idx, y):
        e = [sse([c[W - 1] for c in cum], idx, y) for W in range(1, T + 1)]
        return min(range(T), key=lambda j: e[j]) + 1

    sub = lambda x, idx: [x[i] for i in idx]
    return [
        # name, description, number of fitted parameters, fit(idx, y) -> p, pred(p) -> 13 values
        dict(name="mean", desc="mean per-step reward (what we report), no parameter", n=0,
             fit=lambda idx, y: None, pred=lambda p: mean_r),
        dict(name="c*mean", desc="scaled mean c * mean per-step reward, c fitted", n=1,
             fit=lambda idx, y: fit_closed_linear(sub(mean_r, idx), y),
             pred=lambda p: [p * v for v in mean_r]),
        dict(name="return", desc="undiscounted return sum_t r_t over the episode, no parameter",
             n=0, fit=lambda idx, y: None, pred=lambda p: [c[-1] for c in cum]),
        dict(name="disc0.99", desc="discounted return sum_t 0.99^t r_t from the start, no parameter",
             n=0, fit=lambda idx, y: None, pred=lambda p: disc(0.99)),
        dict(name="(1-g)disc0.99", desc="normalised discounted return 0.01 sum_t 0.99^t r_t, no parameter",
             n=0, fit=lambda idx, y: None, pred=lambda p: [0.01 * v for v in disc(0.99)]),
        dict(name="disc(gamma)", desc="discounted return sum_t gamma^t r_t, gamma fitted", n=1,
             fit=fit_gamma, pred=lambda p: disc(p)),
        dict(name="window(W)", desc="sum of the first W steps' rewards, W fitted (integer)", n=1,
             fit=fit_window, pred=lambda p: [c[p - 1] for c in cum]),
        dict(name="comfort+k*energy",
             desc="mean per-step reward with the energy term scaled by k (k fitted): "
                  "mean(R_C) + k mean(-E/w)", n=1,
             fit=lambda idx, y: fit_closed_linear(sub(mean_e, idx),
                                                  [yy - mean_c[i] for i, yy in zip(idx, y)]),
             pred=lambda p: [c + p * e for c, e in zip(mean_c, mean_e)]),
        dict(name="2*mean@w3000",
             desc="2 x mean per-step reward recomputed with w = 3 000 W instead of 30 000: "
                  "2 mean(R_C) + 20 mean(-E/30000), no parameter (the reading the paper's own "
                  "columns suggest, see paper_internal)", n=0,
             fit=lambda idx, y: None, pred=lambda p: [2 * (c + 10 * e) for c, e in zip(mean_c, mean_e)]),
        dict(name="c*mean@w3000", desc="c x mean per-step reward with w = 3 000 W, c fitted", n=1,
             fit=lambda idx, y: fit_closed_linear([mean_c[i] + 10 * mean_e[i] for i in idx], y),
             pred=lambda p: [p * (c + 10 * e) for c, e in zip(mean_c, mean_e)]),
        dict(name="2*R_C+k*energy", desc="2 mean(R_C) + k mean(-E/30000), k fitted", n=1,
             fit=lambda idx, y: fit_closed_linear(sub(mean_e, idx),
                                                  [yy - 2 * mean_c[i] for i, yy in zip(idx, y)]),
             pred=lambda p: [2 * c + p * e for c, e in zip(mean_c, mean_e)]),
        dict(name="constant", desc="reference: the paper column's own mean (ignores our runs)", n=1,
             fit=lambda idx, y: sum(y) / len(y), pred=lambda p: [p] * len(mean_r)),
    ]


def evaluate_candidates(cands, y):
    n = len(y)
    allidx = list(range(n))
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))
    table = []
    for c in cands:
        p = c["fit"](allidx, y)
        pred = c["pred"](p)
        res = [yy - pp for yy, pp in zip(y, pred)]
        loo = []
        for k in range(n):
            idx = [i for i in allidx if i != k]
            pk = c["fit"](idx, [y[i] for i in idx])
            loo.append(y[k] - c["pred"](pk)[k])
        table.append(dict(
            name=c["name"], description=c["desc"], fitted_parameters=c["n"], parameter=p,
            predictions=pred, residuals=res, rms=rms(res), max_abs_residual=max(map(abs, res)),
            loo_residuals=loo, loo_rms=rms(loo), max_abs_loo=max(map(abs, loo)),
            spearman=(spearman(y, pred) if max(pred) > min(pred) else None)))
    return table


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mdp", required=True)
    ap.add_argument("--problem", required=True)
    ap.add_argument("--policy", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--scenarios", type=int, default=200, help="first N test scenarios (default 200)")
    ap.add_argument("--jobs", type=int, default=2, help="simulate processes at once (default 2)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()

    v = subprocess.run([a.mdp, "validate", a.problem], capture_output=True, text=True)
    if v.returncode != 0:
        sys.exit(f"{a.mdp} rejects {a.problem}:\n{v.stderr}\n(an older binary may not know a newer "
                 "metric kind: use the problem file of a commit it reads, see docs/reward-scale.md)")

    rows = [r[0] for r in PAPER]
    ctrl = {r: (f"policy:{a.policy}" if r == "rl" else r) for r in rows}
    N = a.scenarios
    data = {}
    with tempfile.TemporaryDirectory() as tmp, cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = {(r, k): ex.submit(simulate, a.mdp, a.problem, ctrl[r], k, tmp)
                for r in rows for k in range(N)}
        for (r, k), f in futs.items():
            data[(r, k)] = f.result()
    t_sim = time.time() - t0
    T = len(data[(rows[0], 0)])
    # prof[row][col][t]: mean over the N scenarios at step t
    prof = [[[sum(data[(r, k)][t][c] for k in range(N)) / N for t in range(T)]
             for c in range(len(COLS))] for r in rows]
    mean = lambda v: sum(v) / len(v)

    # cross-check against `mdp evaluate` (same binary, same scenarios)
    ev_path = os.path.join(a.out, "evaluate.json")
    cmd = [a.mdp, "evaluate", a.problem, "--threads", "1", "--json", ev_path]
    for r in rows:
        cmd += ["--controller", ctrl[r]]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ev = {c["name"]: c for c in json.load(open(ev_path))["controllers"]}
    check = {}
    for i, r in enumerate(rows):
        ours = mean(prof[i][0])
        check[r] = dict(simulate_mean=ours, evaluate_mean_reward=ev[ctrl[r]]["mean_reward"],
                        diff=ours - ev[ctrl[r]]["mean_reward"])
    if N == 200:
        worst = max(abs(c["diff"]) for c in check.values())
        if worst > 1e-9:
            sys.exit(f"simulate and evaluate disagree by {worst}")

    y = [r[1] for r in PAPER]
    cands = make_candidates([p[0] for p in prof], [p[1] for p in prof], [p[2] for p in prof])
    table = evaluate_candidates(cands, y)

    # The paper's own columns: is its reward column a function of its comfort and power columns?
    # x_c = comfort fraction - 1 (the mean of R_C), P = HVAC power in kW (fan power not in it).
    xc = [com / 100.0 - 1.0 for _, _, com, _ in PAPER]
    pk = [pkw for _, _, _, pkw in PAPER]

    def fit2(idx, yy):  # y ~ a x_c - b P, least squares (two parameters)
        X = [(xc[i], -pk[i]) for i in idx]
        s11 = sum(u * u for u, _ in X); s12 = sum(u * v for u, v in X); s22 = sum(v * v for _, v in X)
        t1 = sum(u * q for (u, _), q in zip(X, yy)); t2 = sum(v * q for (_, v), q in zip(X, yy))
        det = s11 * s22 - s12 * s12
        return ((t1 * s22 - t2 * s12) / det, (s11 * t2 - s12 * t1) / det)

    internal_cands = [
        dict(name="c*[(comfort-1)-P/30kW]",
             desc="the paper's stated reward (w = 30 000 W) from its own comfort and power columns, "
                  "scaled by c (fitted); fan power left out", n=1,
             fit=lambda idx, yy: fit_closed_linear([xc[i] - pk[i] / 30 for i in idx], yy),
             pred=lambda p: [p * (c - q / 30) for c, q in zip(xc, pk)]),
        dict(name="2*[(comfort-1)-P/3kW]",
             desc="2 x the per-step reward with w = 3 000 W, no parameter; fan power left out", n=0,
             fit=lambda idx, yy: None, pred=lambda p: [2 * (c - q / 3) for c, q in zip(xc, pk)]),
        dict(name="c*[(comfort-1)-P/3kW]", desc="as above, scale c fitted", n=1,
             fit=lambda idx, yy: fit_closed_linear([xc[i] - pk[i] / 3 for i in idx], yy),
             pred=lambda p: [p * (c - q / 3) for c, q in zip(xc, pk)]),
        dict(name="2*(comfort-1)-b*P", desc="comfort term x 2, power coefficient b (per kW) fitted", n=1,
             fit=lambda idx, yy: fit_closed_linear([-pk[i] for i in idx],
                                                   [q - 2 * xc[i] for i, q in zip(idx, yy)]),
             pred=lambda p: [2 * c - p * q for c, q in zip(xc, pk)]),
        dict(name="a*(comfort-1)-b*P", desc="TWO fitted parameters (a, b): the best any linear "
             "reading of comfort and power can do", n=2,
             fit=fit2, pred=lambda p: [p[0] * c - p[1] * q for c, q in zip(xc, pk)]),
    ]
    internal = evaluate_candidates(internal_cands, y)

    per_row = []
    for i, r in enumerate(rows):
        per_row.append(dict(
            row=r, controller=ctrl[r], paper_reward=PAPER[i][1], paper_comfort_pct=PAPER[i][2],
            paper_power_kw=PAPER[i][3],
            mean_reward=mean(prof[i][0]), mean_r_comfort=mean(prof[i][1]),
            mean_r_energy=mean(prof[i][2]), mean_r_out_of_bounds=mean(prof[i][3]),
            comfort_pct=100 + 100 * mean(prof[i][1]),
            mean_hvac_power_kw=float(ev[ctrl[r]]["mean_hvac_power_kw"]) if N == 200 else None,
            return_=sum(prof[i][0]),
            disc_return_099=sum(v * 0.99 ** t for t, v in enumerate(prof[i][0])),
            first10_mean_reward=mean(prof[i][0][:10]),
            profile_mean_reward=prof[i][0]))
    prob_sha = hashlib.sha256(open(a.problem, "rb").read()).hexdigest()
    pol_sha = hashlib.sha256(open(a.policy, "rb").read()).hexdigest()
    out = dict(problem=a.problem, problem_sha256=prob_sha, policy=a.policy, policy_sha256=pol_sha,
               mdp=a.mdp, scenarios=N, steps=T, rows=per_row, simulate_vs_evaluate=check,
               fits=table, paper_internal=internal,
               wall_seconds=dict(simulate=round(t_sim, 1), total=round(time.time() - t0, 1)))
    with open(os.path.join(a.out, "reward_scale.json"), "w") as f:
        json.dump(out, f, indent=1)

    print(f"{N} test scenarios x {len(rows)} rows, {T} steps; simulate {t_sim:.1f} s")
    def show(title, tab):
        print(title)
        print(f"{'candidate':24} {'param':>14} {'RMS':>7} {'max|res|':>8} {'LOO RMS':>8} {'max|LOO|':>9} {'rho':>6}")
        for t in tab:
            q = t["parameter"]
            q = "-" if q is None else (", ".join(f"{v:.4g}" for v in q) if isinstance(q, tuple) else f"{q:.5g}")
            rho = "-" if t["spearman"] is None else f"{t['spearman']:.3f}"
            print(f"{t['name']:24} {q:>14} {t['rms']:7.3f} {t['max_abs_residual']:8.3f} "
                  f"{t['loo_rms']:8.3f} {t['max_abs_loo']:9.3f} {rho:>6}")

    show("Fits of the paper's column from OUR runs:", table)
    show("The paper's column from the paper's OWN comfort and power columns:", internal)


if __name__ == "__main__":
    main()
