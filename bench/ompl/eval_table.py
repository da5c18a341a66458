"""The tables of bench/ompl/eval, written from its raw outputs (no number is copied by hand):
DIR/runs.csv, one row per run (map, problem, planner, run), and DIR/table.md.

    python eval_table.py DIR MAP...

Per map and planner: solved share, median checks with quartiles (every run pooled), mean
checks, and against OMPL's RRTConnect (default range) on the same problems: the ratio of the
medians and the geometric mean of the per-problem ratios (each problem's median over its
runs; +1 on both sides so a zero cannot break it), each with a 95 % bootstrap interval over
problems (2,000 resamples, seed 1). Checks exclude path simplification. Raw and simplified
path length over the scenario's optimal are medians over solved runs.
"""
import csv
import json
import math
import random
import statistics
import sys

BASE = "OMPL RRTConnect"
RESAMPLES = 2000


def ompl_runs(d):
    rows = []
    with open(f"{d}/ompl.jsonl") as f:
        for line in f:
            if not line.startswith("{"):
                continue
            r = json.loads(line)
            opt = r["optimal"]
            solved = r["solved"]
            rows.append({
                "index": r["index"], "planner": "OMPL " + r["planner"], "run": r.get("run", 0),
                "solved": solved, "checks": r["checks"],
                "length_ratio": r["length"] / opt if solved and opt > 0 else None,
                "simplified_ratio": r["simplified_length"] / opt if solved and opt > 0 else None,
                "time_s": r["time_s"],
            })
    return rows


def qrrt_runs(d):
    with open(f"{d}/qrrt/results.csv") as f:
        res = list(csv.DictReader(f))
    with open(f"{d}/qrrt/timings.json") as f:
        times = json.load(f)
    rows = []
    for r, t in zip(res, times):
        solved = r["solved"] == "true"
        rows.append({
            "index": int(r["index"]), "planner": "qrrt " + r["planner"], "run": int(r["run"]),
            "solved": solved, "checks": int(r["oracle_calls"]) - int(r["simplify_oracle_calls"]),
            "length_ratio": float(r["length_ratio"]) if solved and r["length_ratio"] else None,
            "simplified_ratio": float(r["simplified_ratio"]) if solved and r["simplified_ratio"] else None,
            "time_s": t,
        })
    return rows


def quartiles(v):
    v = sorted(v)
    if len(v) == 1:
        return v[0], v[0], v[0]
    q = statistics.quantiles(v, n=4, method="inclusive")
    return q[0], statistics.median(v), q[2]


def per_problem(rows):
    by = {}
    for r in rows:
        by.setdefault(r["index"], []).append(r["checks"])
    return by


def ratio_stats(mine, base, rng):
    """Ratio of pooled medians and geometric mean of per-problem ratios, with bootstrap CIs."""
    problems = sorted(set(mine) & set(base))
    if not problems:
        return None

    def stats(sample):
        a = [c for p in sample for c in mine[p]]
        b = [c for p in sample for c in base[p]]
        med = statistics.median(a) / max(statistics.median(b), 1e-9)
        logs = [math.log((statistics.median(mine[p]) + 1) / (statistics.median(base[p]) + 1)) for p in sample]
        return med, math.exp(sum(logs) / len(logs))

    point = stats(problems)
    boots = [stats([rng.choice(problems) for _ in problems]) for _ in range(RESAMPLES)]
    ci = []
    for j in range(2):
        v = sorted(b[j] for b in boots)
        ci.append((v[int(0.025 * len(v))], v[int(0.975 * len(v)) - 1]))
    return point, ci


def fmt(v, d=0):
    return "-" if v is None else f"{v:,.{d}f}"


def main():
    out, maps = sys.argv[1], sys.argv[2:]
    rng = random.Random(1)
    all_rows = []
    lines = [
        "| map | planner | solved | median checks (quartiles) | mean checks | median / RRTConnect's (95 % CI) "
        "| geometric mean of per-problem ratios (95 % CI) | length / optimal, raw | simplified | time per run |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for m in maps:
        d = f"{out}/{m}"
        rows = ompl_runs(d) + qrrt_runs(d)
        for r in rows:
            all_rows.append({"map": m, **r})
        planners = sorted({r["planner"] for r in rows}, key=lambda p: (not p.startswith("OMPL"), p))
        base = per_problem([r for r in rows if r["planner"] == BASE])
        for p in planners:
            mine = [r for r in rows if r["planner"] == p]
            checks = [r["checks"] for r in mine]
            q1, med, q3 = quartiles(checks)
            solved = sum(r["solved"] for r in mine)
            raw = [r["length_ratio"] for r in mine if r["length_ratio"] is not None]
            simp = [r["simplified_ratio"] for r in mine if r["simplified_ratio"] is not None]
            rs = ratio_stats(per_problem(mine), base, rng) if p != BASE else None
            if rs:
                (mr, gm), ((ml, mh), (gl, gh)) = rs
                ratio = f"{mr:.2f} ({ml:.2f}-{mh:.2f})"
                geo = f"{gm:.2f} ({gl:.2f}-{gh:.2f})"
            else:
                ratio = geo = "-"
            lines.append(
                f"| {m} | {p} | {solved}/{len(mine)} | {fmt(med)} ({fmt(q1)}-{fmt(q3)}) | {fmt(statistics.mean(checks), 1)} "
                f"| {ratio} | {geo} | {fmt(statistics.median(raw) if raw else None, 3)} "
                f"| {fmt(statistics.median(simp) if simp else None, 3)} "
                f"| {statistics.median(r['time_s'] for r in mine) * 1e3:,.2f} ms |"
            )
    with open(f"{out}/runs.csv", "w", newline="") as f:
        cols = ["map", "index", "planner", "run", "solved", "checks", "length_ratio", "simplified_ratio", "time_s"]
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in all_rows:
            w.writerow({k: r[k] for k in cols})
    with open(f"{out}/table.md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"(wrote {out}/table.md and {out}/runs.csv, {len(all_rows)} runs)")


main()
