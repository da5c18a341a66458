"""Medians of an OMPL benchmark database (from ompl_benchmark_statistics), planner by planner
and experiment by experiment: solved share, median oracle calls of the solved runs (SPEC 8's
count: qrrt.ompl's "oracle calls" run property), median checker calls, median time, and the
ratio of each planner's median calls to RRTConnect's with a 95 % bootstrap interval (2,000
resamples of each side's solved runs, seeded).

    python table.py DB
"""
import random
import sqlite3
import statistics
import sys


def interval(a, b, n=2000, seed=1):
    """The 2.5 and 97.5 percentiles of median(a*) / median(b*) over bootstrap resamples."""
    rng = random.Random(seed)
    ratios = sorted(statistics.median(rng.choices(a, k=len(a))) / statistics.median(rng.choices(b, k=len(b)))
                    for _ in range(n))
    return ratios[int(0.025 * n)], ratios[int(0.975 * n) - 1]


def main():
    con = sqlite3.connect(sys.argv[1])
    rows = con.execute(
        "select experiments.name, plannerConfigs.name, runs.solved, runs.oracle_calls, runs.checker_calls, runs.time "
        "from runs join plannerConfigs on runs.plannerid = plannerConfigs.id "
        "join experiments on runs.experimentid = experiments.id").fetchall()
    experiments = sorted({r[0] for r in rows})
    print("| problem | planner | runs | solved | median oracle calls (solved) | median checker calls | median time (s) | calls / RRTConnect's | 95 % interval |")
    print("|---|---|---|---|---|---|---|---|---|")
    for e in experiments:
        mine = [r for r in rows if r[0] == e]
        planners = sorted({r[1] for r in mine}, key=lambda n: (n != "geometric_RRTConnect", n))
        base = base_calls = None
        for p in planners:
            runs = [r for r in mine if r[1] == p]
            solved = [r for r in runs if r[2] == 1]
            calls = statistics.median(r[3] for r in solved) if solved else None
            checker = statistics.median(r[4] for r in runs)
            t = statistics.median(r[5] for r in runs)
            mine_calls = [r[3] for r in solved]
            if p == "geometric_RRTConnect":
                base, base_calls = calls, mine_calls
            ratio = f"{calls / base:.3f}" if calls is not None and base else "-"
            ci = "-"
            if calls is not None and base_calls and p != "geometric_RRTConnect":
                lo, hi = interval(mine_calls, base_calls)
                ci = f"{lo:.2f}-{hi:.2f}"
            print(f"| {e} | {p.replace('geometric_', '')} | {len(runs)} | {len(solved)}/{len(runs)} | "
                  f"{'-' if calls is None else f'{calls:g}'} | {checker:g} | {t:.3f} | {ratio} | {ci} |")


if __name__ == "__main__":
    main()
