"""The design table of bench/quantum-goal/run: per map and variant, solved runs, median
planning calls (quartiles), mean, and the ratio of medians to RRT-Connect's on the same
problems; then, per variant, the geometric mean of that ratio over the maps. Also
OUT_DIR/runs.csv, one row per run, the table's own data.

    python table.py OUT_DIR MAP...
"""
import csv
import json
import math
import os
import statistics
import sys


def runs(out, m, variant):
    with open(f"{out}/{m}/{variant}/results.json") as f:
        return json.load(f)


def main():
    out, maps = sys.argv[1], sys.argv[2:]
    lines = [
        "| map | variant | planner | solved | median calls (quartiles) | mean | median / RRT-Connect's | median bridge share |",
        "|---|---|---|---|---|---|---|---|",
    ]
    ratios = {}
    rows = []
    for m in maps:
        base = [r["oracle_calls"] for r in runs(out, m, "base") if r["planner"] == "rrt-connect"]
        bm = statistics.median(base)
        q = statistics.quantiles(base, n=4, method="inclusive")
        solved = sum(r["solved"] for r in runs(out, m, "base") if r["planner"] == "rrt-connect")
        lines.append(
            f"| {m} | base | rrt-connect | {solved}/{len(base)} | {bm:,.0f} ({q[0]:,.0f}-{q[2]:,.0f}) | "
            f"{statistics.mean(base):,.0f} | 1.00 | - |"
        )
        variants = sorted(d for d in os.listdir(f"{out}/{m}") if d != "base" and os.path.isdir(f"{out}/{m}/{d}"))
        for v in ["base"] + variants:
            for r in runs(out, m, v):
                share = (r.get("shares") or {}).get("bridge")
                rows.append([m, v, r["planner"], r["index"], r.get("run", 0), r["solved"], r["oracle_calls"], share])
        for v in variants:
            rs = runs(out, m, v)
            for planner in sorted({r["planner"] for r in rs}):
                mine = [r for r in rs if r["planner"] == planner]
                calls = [r["oracle_calls"] for r in mine]
                med = statistics.median(calls)
                q = statistics.quantiles(calls, n=4, method="inclusive")
                shares = [r["shares"]["bridge"] for r in mine if r.get("shares") and "bridge" in r["shares"]]
                share = f"{statistics.median(shares):.2e}" if shares else "-"
                ratio = med / bm
                kind = planner.split("_")[0]
                ratios.setdefault((v, kind), []).append(ratio)
                lines.append(
                    f"| {m} | {v} | {planner} | {sum(r['solved'] for r in mine)}/{len(mine)} | "
                    f"{med:,.0f} ({q[0]:,.0f}-{q[2]:,.0f}) | {statistics.mean(calls):,.0f} | {ratio:.2f} | {share} |"
                )
    lines += ["", "| variant | planner | maps | geometric mean of median / RRT-Connect's | worst map |", "|---|---|---|---|---|"]
    for (v, kind), rs in sorted(ratios.items(), key=lambda kv: math.exp(sum(map(math.log, kv[1])) / len(kv[1]))):
        gm = math.exp(sum(math.log(r) for r in rs) / len(rs))
        lines.append(f"| {v} | {kind} | {len(rs)} | {gm:.3f} | {max(rs):.2f} |")
    with open(f"{out}/runs.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["map", "variant", "planner", "index", "run", "solved", "oracle_calls", "bridge_share"])
        w.writerows(rows)
    text = "\n".join(lines) + "\n"
    with open(f"{out}/table.md", "w") as f:
        f.write(text)
    print(text)


main()
