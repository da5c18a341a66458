"""OMPL's RRTConnect against qrrt's RRT-Connect and q-RRT-Connect on 3-D scenarios, from one
database that ompl_benchmark_statistics made of both sides' logs (ompl_voxel.py's and
`qrrt scen --ompl-log`'s). Per map: each planner's solved share, its median oracle calls over
its solved runs, and that median over OMPL RRTConnect's with a 95 % bootstrap interval
(problems resampled, 2,000 times, seeded). A second table keeps only the problems that every
planner solved in every run (no budget or tree cap then cuts a side short) and gives OMPL's
count also without its standalone state checks (RRTConnect checks each new goal-tree state
before its motion; qrrt's voxel planners' motion check decides that state itself). A third
table, when the database holds OMPL's other planners (`ompl_run --others`), gives each one's
solved share and median calls over its solved runs against OMPL RRTConnect's.

    python ompl_table.py DB
"""
import random
import sqlite3
import statistics
import sys


def main():
    con = sqlite3.connect(sys.argv[1])
    rows = con.execute(
        "select experiments.name, plannerConfigs.name, runs.solved, runs.oracle_calls, "
        "coalesce(runs.state_checks, 0) from runs "
        "join plannerConfigs on runs.plannerid = plannerConfigs.id "
        "join experiments on runs.experimentid = experiments.id").fetchall()
    maps = sorted({e.rsplit("-", 1)[0] for e, *_ in rows})
    names = {"geometric_RRTConnect": "OMPL RRTConnect", "rrt-connect": "qrrt RRT-Connect",
             "qrrt-connect": "qrrt q-RRT-Connect"}
    print("| map | planner | runs | solved | median oracle calls (solved) | / OMPL RRTConnect's | 95 % interval |")
    print("|---|---|---|---|---|---|---|")
    for mp in maps:
        mine = [r for r in rows if r[0].rsplit("-", 1)[0] == mp]
        problems = sorted({r[0] for r in mine})

        def solved_calls(planner, probs):
            return [r[3] for p in probs for r in mine if r[0] == p and r[1] == planner and r[2] == 1]

        base = solved_calls("geometric_RRTConnect", problems)
        for planner in names:
            runs = [r for r in mine if r[1] == planner]
            if not runs:
                continue
            calls = solved_calls(planner, problems)
            med = statistics.median(calls) if calls else None
            ratio = ci = "-"
            if med is not None and base and planner != "geometric_RRTConnect":
                ratio = f"{med / statistics.median(base):.3f}"
                rng = random.Random(1)
                samples = []
                for _ in range(2000):
                    pick = rng.choices(problems, k=len(problems))
                    a, b = solved_calls(planner, pick), solved_calls("geometric_RRTConnect", pick)
                    if a and b:
                        samples.append(statistics.median(a) / statistics.median(b))
                samples.sort()
                ci = f"{samples[int(0.025 * len(samples))]:.2f}-{samples[int(0.975 * len(samples)) - 1]:.2f}"
            solved = sum(1 for r in runs if r[2] == 1)
            print(f"| {mp} | {names[planner]} | {len(runs)} | {solved}/{len(runs)} | "
                  f"{'-' if med is None else f'{med:g}'} | {ratio} | {ci} |")
    print()
    print("| map | problems all solved | OMPL RRTConnect | its motion checks only | qrrt RRT-Connect | qrrt q-RRT-Connect | RRT-Connect / OMPL (motion only) | q-RRT-Connect / OMPL (motion only) |")
    print("|---|---|---|---|---|---|---|---|")
    for mp in maps:
        mine = [r for r in rows if r[0].rsplit("-", 1)[0] == mp]
        problems = sorted({r[0] for r in mine})
        done = [p for p in problems if all(r[2] == 1 for r in mine if r[0] == p and r[1] in names)]
        if not done:
            continue

        def med(planner, motion_only=False):
            v = [r[3] - (r[4] if motion_only else 0) for r in mine if r[0] in done and r[1] == planner]
            return statistics.median(v) if v else None

        o, om, q, qq = (med("geometric_RRTConnect"), med("geometric_RRTConnect", True), med("rrt-connect"),
                        med("qrrt-connect"))
        if None in (o, om, q, qq):
            continue
        print(f"| {mp} | {len(done)} of {len(problems)} | {o:g} | {om:g} | {q:g} | {qq:g} | "
              f"{q / o:.3f} ({q / om:.3f}) | {qq / o:.3f} ({qq / om:.3f}) |")

    others = sorted({r[1] for r in rows if r[1].startswith("geometric_") and r[1] != "geometric_RRTConnect"})
    if not others:
        return
    print()
    print("| map | OMPL planner | runs | solved | median oracle calls (solved) | OMPL RRTConnect on its solved problems | qrrt q-RRT-Connect on them | its calls / RRTConnect's | / q-RRT-Connect's |")
    print("|---|---|---|---|---|---|---|---|---|")
    for mp in maps:
        mine = [r for r in rows if r[0].rsplit("-", 1)[0] == mp]
        for planner in others:
            runs = [r for r in mine if r[1] == planner]
            if not runs:
                continue
            solved = [r for r in runs if r[2] == 1]
            med = statistics.median([r[3] for r in solved]) if solved else None
            probs = {r[0] for r in solved}

            def on_them(who):
                v = [r[3] for r in mine if r[1] == who and r[2] == 1 and r[0] in probs]
                return statistics.median(v) if v else None

            bmed, qmed = on_them("geometric_RRTConnect"), on_them("qrrt-connect")
            fmt = lambda v: "-" if v is None else f"{v:g}"
            ratio = lambda b: f"{med / b:.3f}" if med is not None and b else "-"
            print(f"| {mp} | {planner.split('_', 1)[1]} | {len(runs)} | {len(solved)}/{len(runs)} | {fmt(med)} | "
                  f"{fmt(bmed)} | {fmt(qmed)} | {ratio(bmed)} | {ratio(qmed)} |")


if __name__ == "__main__":
    main()
