"""bench/voxel's goal table: for each map folder under DIR (one `qrrt scen` output each), each
planner's solved share, median calls (an unsolved run counts at the calls it spent), median
calls over solved runs, median wall time per run and (q-RRT-Connect) the share of all its
calls spent in classical connection steps; then q-RRT-Connect's median calls over
RRT-Connect's with a bootstrap 95 % interval that resamples the problems (2,000 draws,
seed 1)."""
import csv
import json
import random
import statistics
import sys
from pathlib import Path


def load(folder):
    rows = list(csv.DictReader(open(folder / "results.csv")))
    times = json.loads((folder / "timings.json").read_text())
    for r, t in zip(rows, times):
        r["time_s"] = t
    return rows


def ratio_ci(rows, num, den, draws=2000, calls=lambda r: int(r["oracle_calls"])):
    """Planner `num`'s median `calls` over planner `den`'s on the problems both ran, with a
    bootstrap 95 % interval that resamples the problems; and how many problems."""
    by = {}
    for r in rows:
        by.setdefault(r["index"], {}).setdefault(r["planner"], []).append(calls(r))
    probs = [p for p in by.values() if num in p and den in p]

    def ratio(sample):
        a = [c for p in sample for c in p[num]]
        b = [c for p in sample for c in p[den]]
        return statistics.median(a) / statistics.median(b)

    rng = random.Random(1)
    boots = sorted(ratio([rng.choice(probs) for _ in probs]) for _ in range(draws))
    return ratio(probs), boots[int(0.025 * draws)], boots[int(0.975 * draws) - 1], len(probs)


def main(root):
    root = Path(root)
    print("| map | planner | runs | solved | median calls | median calls (solved) | median s | connection share |")
    print("|---|---|---|---|---|---|---|---|")
    ratios = []
    for folder in sorted(p for p in root.iterdir() if (p / "results.csv").exists()):
        rows = load(folder)
        planners = sorted({r["planner"] for r in rows})
        for name in planners:
            mine = [r for r in rows if r["planner"] == name]
            solved = [r for r in mine if r["solved"] == "true"]
            med = statistics.median(int(r["oracle_calls"]) for r in mine)
            meds = f'{statistics.median(int(r["oracle_calls"]) for r in solved):.0f}' if solved else "-"
            secs = statistics.median(r["time_s"] for r in mine)
            conn = [int(r["connect_calls"]) for r in mine if r.get("connect_calls")]
            share = f"{sum(conn) / sum(int(r['oracle_calls']) for r in mine):.2f}" if conn else ""
            print(f"| {folder.name} | {name} | {len(mine)} | {100 * len(solved) / len(mine):.0f} % "
                  f"| {med:.0f} | {meds} | {secs:.3f} | {share} |")
        if "qrrt-connect" in planners and "rrt-connect" in planners:
            ratios.append((folder.name, *ratio_ci(rows, "qrrt-connect", "rrt-connect")))
    print()
    print("| map | problems | q-RRT-Connect / RRT-Connect, median calls | 95 % interval |")
    print("|---|---|---|---|")
    for name, r, lo, hi, n in ratios:
        print(f"| {name} | {n} | {r:.3f} | {lo:.3f}-{hi:.3f} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: table.py DIR (the folder of qrrt scen outputs)")
    main(sys.argv[1])
