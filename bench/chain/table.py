"""The chain benchmark's table and figure: median oracle calls (motion checks and standalone
state checks) per planner and d, solved share and wall time, from qrrt chain's results and
ompl_chain.py's runs; the quantum planners' ratios against OMPL's RRTConnect and against the
best OMPL planner. A run that is not solved counts at the calls it spent (the budget, or what
the time limit left), so a median over all runs carries the solved share.

    python table.py OUT D...
"""
import json
import math
import os
import statistics
import sys

QUANTUM = ("qrrt-goal", "qrrt-connect")



def fixed(v, digits=0):
    """`v` with `digits` decimals, or `-` when it is undefined (no solved run): never NaN."""
    return "-" if math.isnan(v) else f"{v:.{digits}f}"

def load(out, d):
    rows = []
    for space in ("linear", "chain"):
        base = os.path.join(out, f"qrrt-{space}-{d}")
        if not os.path.exists(os.path.join(base, "results.json")):
            continue
        res = json.load(open(os.path.join(base, "results.json")))
        times = json.load(open(os.path.join(base, "timings.json")))
        for r, t in zip(res, times):
            rows.append({"side": "qrrt", "space": space, "planner": r["planner"], "solved": r["solved"],
                         "calls": r["oracle_calls"], "time": t})
    for suffix, label in (("", ""), ("-long", " (150 s)")):
        path = os.path.join(out, f"ompl-linear-{d}{suffix}.jsonl")
        if not os.path.exists(path):
            continue
        for line in open(path):
            if line.strip():
                r = json.loads(line)
                rows.append({"side": "ompl", "space": "linear", "planner": r["planner"] + label,
                             "solved": r["solved"], "calls": r["oracle_calls"], "time": r["time_s"]})
    return rows


def groups(rows):
    out = {}
    for r in rows:
        out.setdefault((r["side"], r["space"], r["planner"]), []).append(r)
    return out


def summary(runs):
    calls = [r["calls"] for r in runs]
    solved = [r for r in runs if r["solved"]]
    return {"runs": len(runs), "solved": len(solved) / len(runs), "median": statistics.median(calls),
            "median_solved": statistics.median([r["calls"] for r in solved]) if solved else math.nan,
            "time": statistics.median([r["time"] for r in runs])}


def svg(series, ds, path):
    w, h, left, bottom, top = 860, 460, 70, 50, 40
    vals = [v for s in series.values() for v, _ in s.values() if v > 0]
    lo, hi = math.floor(math.log10(min(vals))), math.ceil(math.log10(max(vals)))
    hi = max(hi, lo + 1)
    x = lambda d: left + (w - left - 290) * (ds.index(d) / max(1, len(ds) - 1))
    y = lambda v: top + (h - top - bottom) * (1 - (math.log10(v) - lo) / (hi - lo))
    colours = ["#1f5fbf", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#7f7f7f",
               "#bcbd22"]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif">',
             f'<rect width="{w}" height="{h}" fill="white"/>',
             f'<text x="{left}" y="18" font-size="14">Kinematic chain, linear space: median oracle calls per run</text>',
             f'<text x="{left}" y="34" font-size="11">unsolved runs count at the calls they spent; labels: solved '
             f'share where below 100 %; dashed: OMPL</text>']
    for e in range(lo, hi + 1):
        yy = y(10 ** e)
        parts.append(f'<line x1="{left}" x2="{w - 290}" y1="{yy:.1f}" y2="{yy:.1f}" stroke="#ddd"/>')
        parts.append(f'<text x="{left - 8}" y="{yy + 4:.1f}" font-size="11" text-anchor="end">1e{e}</text>')
    for d in ds:
        parts.append(f'<text x="{x(d):.1f}" y="{h - bottom + 18}" font-size="11" text-anchor="middle">d = {d}</text>')
    for i, (name, s) in enumerate(series.items()):
        c = colours[i % len(colours)]
        pts = [(x(d), y(v), sh) for d, (v, sh) in sorted(s.items(), key=lambda kv: ds.index(kv[0])) if v > 0]
        dash = ' stroke-dasharray="5,3"' if name.startswith("OMPL") else ""
        parts.append(f'<polyline points="{" ".join(f"{a:.1f},{b:.1f}" for a, b, _ in pts)}" fill="none" '
                     f'stroke="{c}" stroke-width="2"{dash}/>')
        for a, b, sh in pts:
            parts.append(f'<circle cx="{a:.1f}" cy="{b:.1f}" r="3" fill="{c}"/>')
            if sh < 1:
                parts.append(f'<text x="{a + 5:.1f}" y="{b - 4:.1f}" font-size="9" fill="{c}">{100 * sh:.0f}%</text>')
        parts.append(f'<text x="{w - 200}" y="{top + 16 * i + 10}" font-size="12" fill="{c}">{name}</text>')
    parts.append("</svg>")
    open(path, "w").write("\n".join(parts) + "\n")


def main():
    out, ds = sys.argv[1], [int(v) for v in sys.argv[2:]]
    lines = ["| d | side | space | planner | runs | solved | median calls | median calls (solved) | median s |",
             "|---|---|---|---|---|---|---|---|---|"]
    ratios = ["| d | best quantum (linear) | its median | OMPL RRTConnect | ratio | best OMPL planner | its median "
              "| ratio | qrrt rrt-connect / OMPL RRTConnect | qrrt rrt / OMPL RRT |",
              # (OMPL RRTConnect is its 150 s runs where they exist.)
              "|---|---|---|---|---|---|---|---|---|---|"]
    series = {}
    runs_csv = ["side,space,links,planner,solved,oracle_calls,time_s"]
    for d in ds:
        rows = load(out, d)
        runs_csv += [f"{r['side']},{r['space']},{d},{r['planner']},{int(r['solved'])},{r['calls']},{r['time']:.4f}"
                     for r in rows]
        g = {k: summary(v) for k, v in groups(rows).items()}
        for (side, space, planner), s in sorted(g.items()):
            lines.append(f"| {d} | {side} | {space} | {planner} | {s['runs']} | {100 * s['solved']:.0f} % | "
                         f"{s['median']:.0f} | {fixed(s['median_solved'])} | {s['time']:.2f} |")
            if space == "linear":
                series.setdefault(("OMPL " if side == "ompl" else "qrrt ") + planner, {})[d] = (s["median"], s["solved"])
        # The best planner of a side: the highest solved share, then the fewest median calls (a
        # run the time limit stopped early would otherwise look cheap).
        q = [(g[k]["median"], k[2], -g[k]["solved"]) for k in g if k[0] == "qrrt" and k[1] == "linear" and k[2] in QUANTUM]
        o = [(g[k]["median"], k[2], -g[k]["solved"]) for k in g if k[0] == "ompl"]
        rc = g.get(("ompl", "linear", "RRTConnect (150 s)")) or g.get(("ompl", "linear", "RRTConnect"))
        if q and o and rc:
            bq, bo = min(q, key=lambda t: (t[2], t[0])), min(o, key=lambda t: (t[2], t[0]))
            mine_rc = g.get(("qrrt", "linear", "rrt-connect"))
            mine_rrt, o_rrt = g.get(("qrrt", "linear", "rrt")), g.get(("ompl", "linear", "RRT"))
            f = lambda a, b: f"{a['median'] / b['median']:.2f}" if a and b and b["median"] > 0 else "-"
            ratios.append(f"| {d} | {bq[1]} | {bq[0]:.0f} | {rc['median']:.0f} | {bq[0] / rc['median']:.3f} | "
                          f"{bo[1]} | {bo[0]:.0f} | {bq[0] / bo[0]:.3f} | {f(mine_rc, rc)} | {f(mine_rrt, o_rrt)} |")
    text = "## Median oracle calls per run\n\n" + "\n".join(lines) + "\n\n## Ratios (linear space)\n\n" + \
        "\n".join(ratios) + "\n"
    open(os.path.join(out, "table.md"), "w").write(text)
    open(os.path.join(out, "runs.csv"), "w").write("\n".join(runs_csv) + "\n")
    print(text)
    if series:
        svg(series, ds, os.path.join(out, "checks.svg"))


if __name__ == "__main__":
    main()
