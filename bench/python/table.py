"""Medians of an OMPL benchmark database (from ompl_benchmark_statistics), planner by planner
and experiment by experiment: solved share, median oracle calls of the solved runs (SPEC 8's
count: qrrt.ompl's "oracle calls" run property), median checker calls, median time, and the
ratio of each planner's median calls to RRTConnect's.

    python table.py DB
"""
import sqlite3
import statistics
import sys


def main():
    con = sqlite3.connect(sys.argv[1])
    rows = con.execute(
        "select experiments.name, plannerConfigs.name, runs.solved, runs.oracle_calls, runs.checker_calls, runs.time "
        "from runs join plannerConfigs on runs.plannerid = plannerConfigs.id "
        "join experiments on runs.experimentid = experiments.id").fetchall()
    experiments = sorted({r[0] for r in rows})
    print("| problem | planner | runs | solved | median oracle calls (solved) | median checker calls | median time (s) | calls / RRTConnect's |")
    print("|---|---|---|---|---|---|---|---|")
    for e in experiments:
        mine = [r for r in rows if r[0] == e]
        planners = sorted({r[1] for r in mine}, key=lambda n: (n != "geometric_RRTConnect", n))
        base = None
        for p in planners:
            runs = [r for r in mine if r[1] == p]
            solved = [r for r in runs if r[2] == 1]
            calls = statistics.median(r[3] for r in solved) if solved else None
            checker = statistics.median(r[4] for r in runs)
            t = statistics.median(r[5] for r in runs)
            if p == "geometric_RRTConnect":
                base = calls
            ratio = f"{calls / base:.3f}" if calls is not None and base else "-"
            print(f"| {e} | {p.replace('geometric_', '')} | {len(runs)} | {len(solved)}/{len(runs)} | "
                  f"{'-' if calls is None else f'{calls:g}'} | {checker:g} | {t:.3f} | {ratio} |")


if __name__ == "__main__":
    main()
