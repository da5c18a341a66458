"""The side-by-side table of bench/ompl/run: OMPL's planners (JSON lines of ompl_scen.py) and
qrrt's (results.csv and timings.json of qrrt scen), per map and planner.

    python table.py OUT_DIR MAP...
"""
import csv
import json
import statistics
import sys


def quart(v):
    v = sorted(v)
    if not v:
        return None
    if len(v) == 1:
        return (v[0], v[0], v[0])
    q = statistics.quantiles(v, n=4, method="inclusive")
    return (q[0], statistics.median(v), q[2])


def med(v):
    return statistics.median(v) if v else None


def fmt(v, digits=0):
    if v is None:
        return "-"
    return f"{v:,.{digits}f}"


def qrrt_rows(out, m, parts=("main", "star", "qstar")):
    rows = []
    for part in parts:
        d = f"{out}/{m}/qrrt-{part}"
        with open(f"{d}/results.csv") as f:
            res = list(csv.DictReader(f))
        with open(f"{d}/timings.json") as f:
            times = json.load(f)
        for r, t in zip(res, times):
            solved = r["solved"] == "true"
            calls, simp = int(r["oracle_calls"]), int(r["simplify_oracle_calls"])
            rows.append(
                {
                    "index": int(r["index"]),
                    "planner": "qrrt " + r["planner"],
                    "solved": solved,
                    "checks": calls - simp,
                    "simplify_checks": simp if solved else None,
                    "ratio": float(r["length_ratio"]) if solved and r["length_ratio"] else None,
                    "simplified_ratio": float(r["simplified_ratio"]) if solved and r["simplified_ratio"] else None,
                    "time_s": t,
                }
            )
    return rows


def ompl_rows(out, m, name="ompl"):
    rows = []
    with open(f"{out}/{m}/{name}.jsonl") as f:
        for line in f:
            if not line.startswith("{"):
                continue
            r = json.loads(line)
            opt = r["optimal"]
            rows.append(
                {
                    "index": r["index"],
                    "planner": "OMPL " + r["planner"],
                    "solved": r["solved"],
                    "checks": r["checks"],
                    "simplify_checks": r.get("simplify_checks"),
                    "ratio": r["length"] / opt if r["solved"] and opt > 0 else None,
                    "simplified_ratio": r["simplified_length"] / opt if r["solved"] and opt > 0 else None,
                    "time_s": r["time_s"] + r.get("simplify_time_s", 0.0),
                    "correct": r.get("correct", True),
                }
            )
    return rows


def main():
    out, maps = sys.argv[1], sys.argv[2:]
    lines = [
        "| map | planner | solved | median checks (quartiles) | length / optimal, raw | simplified | simplification checks | simplified paths that fail the oracle | time per run |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    speed = []
    for m in maps:
        rows = ompl_rows(out, m) + qrrt_rows(out, m)
        order = [
            "OMPL RRT",
            "qrrt rrt",
            "OMPL RRTConnect",
            "qrrt rrt-connect",
            "OMPL RRTstar",
            "qrrt rrt-star",
            "qrrt qrrt_adaptive",
            "qrrt qrrt-goal",
            "qrrt qrrt-connect",
            "qrrt qrrt-star",
        ]
        for name in order:
            mine = [r for r in rows if r["planner"] == name]
            if not mine:
                continue
            solved = [r for r in mine if r["solved"]]
            q = quart([r["checks"] for r in mine])
            lines.append(
                f"| {m} | {name} | {len(solved)}/{len(mine)} | {fmt(q[1])} ({fmt(q[0])}-{fmt(q[2])}) | "
                f"{fmt(med([r['ratio'] for r in solved if r['ratio'] is not None]), 3)} | "
                f"{fmt(med([r['simplified_ratio'] for r in solved if r['simplified_ratio'] is not None]), 3)} | "
                f"{fmt(med([r['simplify_checks'] for r in solved if r['simplify_checks'] is not None]))} | "
                f"{sum(1 for r in solved if not r.get('correct', True))} | "
                f"{fmt(1e3 * med([r['time_s'] for r in mine]), 2)} ms |"
            )
        for a, b in (
            ("OMPL RRT", "qrrt rrt"),
            ("OMPL RRTConnect", "qrrt rrt-connect"),
            ("OMPL RRTstar", "qrrt rrt-star"),
            ("OMPL RRT", "qrrt qrrt-goal"),
            ("OMPL RRTConnect", "qrrt qrrt-connect"),
            ("OMPL RRTstar", "qrrt qrrt-star"),
        ):
            ta = {r["index"]: r["time_s"] for r in rows if r["planner"] == a}
            tb = {r["index"]: r["time_s"] for r in rows if r["planner"] == b}
            ratios = [ta[i] / tb[i] for i in ta if i in tb and tb[i] > 0]
            if not ratios:
                continue
            speed.append(f"| {m} | {b} ({a.split()[1]}) | {fmt(med(ratios), 2)} | {fmt(min(ratios), 2)} |")
    lines += ["", "| map | qrrt planner (against OMPL's) | OMPL's time over qrrt's, median per problem | lowest |", "|---|---|---|---|"] + speed
    # The classical planners' checks on the larger sample, with a bootstrap 95 % interval of
    # the ratio of medians (2,000 resamples of the problems, seeded).
    import random
    rng = random.Random(1)
    lines += [
        "",
        "| map | planners (qrrt vs OMPL) | problems | median checks, OMPL | qrrt | qrrt / OMPL (95 % bootstrap CI) | solved, OMPL | qrrt |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for m in maps:
        rows = ompl_rows(out, m, "ompl-classic") + qrrt_rows(out, m, ("classic",))
        for a, b in (
            ("OMPL RRT", "qrrt rrt"),
            ("OMPL RRTConnect", "qrrt rrt-connect"),
            ("OMPL RRTConnect", "qrrt qrrt-connect"),
            ("OMPL RRTConnect", "qrrt qrrt-goal"),
        ):
            ca = {r["index"]: r for r in rows if r["planner"] == a}
            cb = {r["index"]: r for r in rows if r["planner"] == b}
            keys = sorted(set(ca) & set(cb))
            va, vb = [ca[k]["checks"] for k in keys], [cb[k]["checks"] for k in keys]
            ratio = statistics.median(vb) / statistics.median(va)
            boots = []
            for _ in range(2000):
                idx = [rng.randrange(len(keys)) for _ in keys]
                boots.append(statistics.median(vb[i] for i in idx) / statistics.median(va[i] for i in idx))
            boots.sort()
            lo, hi = boots[49], boots[1949]
            sa, sb = sum(ca[k]["solved"] for k in keys), sum(cb[k]["solved"] for k in keys)
            if not keys:
                continue
            label = f"{b.split()[1]} vs {a.split()[1]}"
            lines.append(
                f"| {m} | {label} | {len(keys)} | {fmt(statistics.median(va))} | {fmt(statistics.median(vb))} | "
                f"{ratio:.2f} ({lo:.2f}-{hi:.2f}) | {sa}/{len(keys)} | {sb}/{len(keys)} |"
            )
    text = "\n".join(lines) + "\n"
    with open(f"{out}/table.md", "w") as f:
        f.write(text)
    print(text)


main()
