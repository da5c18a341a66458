"""bench/speed's table: median wall time per problem of q-RRT and RRT from each run's
results.json and timings.json (one time per result, in order), their ratio, and, with
--baseline, the baseline build's times and the speed-up."""
import json
import statistics
import sys
from pathlib import Path

out = Path(sys.argv[1])
with_baseline = "--baseline" in sys.argv[2:]
names = ["new"] + (["baseline"] if with_baseline else [])


def medians(folder):
    results = json.loads((folder / "results.json").read_text())
    times = json.loads((folder / "timings.json").read_text())
    if len(results) != len(times):
        sys.exit(f"{folder}: {len(results)} results but {len(times)} timings")
    by = {}
    for r, t in zip(results, times):
        by.setdefault(r["planner"], []).append(t)
    # q-RRT's planner name carries its rule (qrrt_adaptive).
    med = {("qrrt" if k.startswith("qrrt_") else k): statistics.median(v) for k, v in by.items()}
    return med, len(results) // max(1, len(by))


PLANNERS = ["qrrt", "qrrt-goal", "qrrt-connect", "rrt-connect", "rrt"]
rows = ["| map | problems | build | " + " | ".join(f"{p} ms" for p in PLANNERS) + " | " + " | ".join(f"{p} / rrt" for p in PLANNERS[:-1]) + " |"]
rows.append("|---" * (3 + 2 * len(PLANNERS) - 1) + "|")
speedups = []
for m in ["ost003d", "den520d", "Berlin_1_256"]:
    got = {}
    for n in names:
        med, count = medians(out / f"{m}-{n}")
        got[n] = med
        cells = [f"{1e3 * med[p]:.2f}" if p in med else "-" for p in PLANNERS]
        ratios = [f"{med[p] / med['rrt']:.0f} x" if p in med else "-" for p in PLANNERS[:-1]]
        rows.append(f"| {m} | {count} | {n} | " + " | ".join(cells) + " | " + " | ".join(ratios) + " |")
    if with_baseline:
        b, w = got["baseline"], got["new"]
        speedups.append(f"{m}: " + ", ".join(f"{p} {b[p] / w[p]:.1f} x" for p in PLANNERS if p in b and p in w) + " faster than the baseline build")
print("\n".join(rows))
print()
for n in names:
    secs = float((out / f"full-{n}.seconds").read_text())
    print(f"- `qrrt scen ost003d-random-1.scen --algo rrt,qrrt --jobs 2` ({n}): {secs:.1f} s")
for s in speedups:
    print(f"- {s}")
