#!/usr/bin/env python3
"""Choose the adaptive rule's constants (drift, optimism) on seeds apart from its evaluation.

Tuning: every (drift, optimism) of the grid on the tuning seeds (the paper's configuration,
L = 72, M = 11, n = 9, r = 0.45 to 0.7, --cases per r and seed); the pair with the lowest mean
oracle calls over all tuning cases is chosen. Evaluation: the chosen pair and the shipped one
(0.2, 0.5) on a fresh seed that no tuning run used, with 2,000 cases per r, on the same cases.
Writes a Markdown table to --out (and prints it). Optimism 0 is not in the grid: it locks the
rule into k = 1 on an empty map, 2 calls per node instead of 1 (docs/adaptive.md).
"""
import argparse
import csv
import itertools
import math
import os
import subprocess
import sys
import tempfile


def run(qrrt, seed, cases, drift, optimism, out):
    cmd = [qrrt, "experiment", "--rule", "adaptive", "--no-rrt", "--cases", str(cases), "--seed", str(seed),
           "--drift", str(drift), "--optimism", str(optimism), "--out", out]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.csv")) as f:
        row = next(r for r in csv.DictReader(f) if r["r"] == "all")
    return float(row["mean_oracle_calls"]), float(row["se_oracle_calls"]), int(row["runs"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qrrt", required=True)
    ap.add_argument("--tune-seeds", default="1,2,3")
    ap.add_argument("--eval-seed", type=int, default=2024)
    ap.add_argument("--cases", type=int, default=200, help="cases per r and tuning seed")
    ap.add_argument("--eval-cases", type=int, default=2000)
    ap.add_argument("--drifts", default="0,0.05,0.1,0.2,0.3,0.4,0.6")
    ap.add_argument("--optimisms", default="0.25,0.5,0.75,1,1.5")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    seeds = [int(s) for s in a.tune_seeds.split(",")]
    if a.eval_seed in seeds or a.eval_seed == 2023:
        sys.exit("the evaluation seed must differ from the tuning seeds and from 2023 (the old tuning seed)")
    grid = list(itertools.product([float(d) for d in a.drifts.split(",")], [float(o) for o in a.optimisms.split(",")]))
    tmp = tempfile.mkdtemp(prefix="qrrt-adaptive-")
    rows = []
    for i, (d, o) in enumerate(grid):
        means, variances, runs = [], [], 0
        for s in seeds:
            m, se, n = run(a.qrrt, s, a.cases, d, o, os.path.join(tmp, f"t{i}-{s}"))
            means.append(m * n)
            variances.append((se * n) ** 2)
            runs += n
        mean = sum(means) / runs
        se = math.sqrt(sum(variances)) / runs
        rows.append((mean, se, d, o))
        print(f"tuning {i + 1}/{len(grid)}: drift {d}, optimism {o}: {mean:.1f} +- {se:.1f}", file=sys.stderr)
    rows.sort()
    best = rows[0]
    shipped = next(r for r in rows if r[2] == 0.2 and r[3] == 0.5)
    ev_best = run(a.qrrt, a.eval_seed, a.eval_cases, best[2], best[3], os.path.join(tmp, "eval-best"))
    ev_ship = run(a.qrrt, a.eval_seed, a.eval_cases, 0.2, 0.5, os.path.join(tmp, "eval-shipped"))
    lines = [
        "# The adaptive rule's constants, chosen apart from their evaluation",
        "",
        "Made by `bench/adaptive/run` (2 minutes on 2 cores; `bench/adaptive/tune.py` writes this table). "
        f"Tuning: seeds {a.tune_seeds}, {a.cases} cases per r and seed ({a.cases * 6 * len(seeds)} cases per pair), "
        f"{len(grid)} pairs. Evaluation: seed {a.eval_seed}, {a.eval_cases} cases per r ({a.eval_cases * 6} cases), the same "
        "cases for both pairs. Mean oracle calls +- SE.",
        "",
        "| drift | optimism | tuning seeds | rank |",
        "|---|---|---|---|",
    ]
    for rank, (m, se, d, o) in enumerate(rows, 1):
        lines.append(f"| {d:g} | {o:g} | {m:.1f} +- {se:.1f} | {rank} |")
    lines += [
        "",
        "| pair | tuning seeds | fresh seed " + str(a.eval_seed) + " |",
        "|---|---|---|",
        f"| chosen: drift {best[2]:g}, optimism {best[3]:g} | {best[0]:.1f} +- {best[1]:.1f} | {ev_best[0]:.1f} +- {ev_best[1]:.1f} |",
        f"| shipped: drift 0.2, optimism 0.5 | {shipped[0]:.1f} +- {shipped[1]:.1f} | {ev_ship[0]:.1f} +- {ev_ship[1]:.1f} |",
    ]
    text = "\n".join(lines) + "\n"
    with open(a.out, "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
