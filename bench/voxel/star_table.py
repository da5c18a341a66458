"""RRT* against q-RRT* on 3-D scenarios: for each map folder under DIR (one `qrrt scen --algo
rrt-star,qrrt-star` output each), each planner's solved share at the budget, median calls to
the first solution (an unsolved run counts at the budget), median final path length (SPEC 6's
curve lengths) over the optimal cost on the problems both planners solved in every run, and
median wall time; then q-RRT*'s median calls to the first solution over RRT*'s, with a
bootstrap 95 % interval that resamples the problems (2,000 draws, seed 1).

    python3 bench/voxel/star_table.py DIR
"""
import json
import statistics
import sys
from pathlib import Path

from table import ratio_ci

PLANNERS = ("rrt-star", "qrrt-star")
NAMES = {"rrt-star": "RRT*", "qrrt-star": "q-RRT*"}


def first_calls(r):
    return r["first_solution_calls"] if r["solved"] else r["oracle_calls"]


def main(root):
    root = Path(root)
    print("| map | planner | runs | solved | median calls to the first solution | "
          "median length / optimal (both solved) | median s |")
    print("|---|---|---|---|---|---|---|")
    ratios = []
    for folder in sorted(p for p in root.iterdir() if (p / "results.json").exists()):
        rows = json.loads((folder / "results.json").read_text())
        times = json.loads((folder / "timings.json").read_text())
        for r, t in zip(rows, times):
            r["time_s"] = t
        both = {i for i in {r["index"] for r in rows}
                if all(r["solved"] for r in rows if r["index"] == i)}
        for a in PLANNERS:
            mine = [r for r in rows if r["planner"] == a]
            if not mine:
                continue
            solved = sum(r["solved"] for r in mine)
            lengths = [r["path_length"] / r["optimal"] for r in mine
                       if r["index"] in both and r["optimal"] > 0]
            length = f"{statistics.median(lengths):.3f}" if lengths else ""
            print(f"| {folder.name} | {NAMES[a]} | {len(mine)} | {100 * solved / len(mine):.0f} % | "
                  f"{statistics.median(first_calls(r) for r in mine):,.0f} | {length} | "
                  f"{statistics.median(r['time_s'] for r in mine):.2f} |")
        ratio, lo, hi, _ = ratio_ci(rows, "qrrt-star", "rrt-star", calls=first_calls)
        ratios.append((folder.name, ratio, lo, hi, len(both)))
    print()
    print("| map | q-RRT* / RRT*, calls to the first solution | 95 % interval | problems both solved |")
    print("|---|---|---|---|")
    for name, r, lo, hi, n in ratios:
        print(f"| {name} | {r:.3f} | {lo:.3f}-{hi:.3f} | {n} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: star_table.py DIR (folders of `qrrt scen` outputs)", file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1])
