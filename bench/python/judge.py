"""How much does qrrt.ompl.benchmark's counting motion validator change OMPL's planners?

    python judge.py [SEEDS] [PLANNERS]

On the disc problem (ompl_problems.py), each planner runs SEEDS times (default 10, OMPL's
RNG seeded 1..SEEDS, 10 s each) with OMPL's own DiscreteMotionValidator, its motion checks
read from ``si.getCheckedMotionCount()``, and again through ``qrrt.ompl._Counting``, the
Python wrapper ``benchmark`` puts in front of it. OMPL 2.0.1's bindings hand a Python
MotionValidator only the two-argument ``checkMotion``, so through the wrapper KPIECE's
three-argument calls (partial motions) lose their last valid state. Prints, per planner,
the median motion checks and the solved count both ways. Standalone state checks are not
in either count.
"""
import statistics
import sys

from ompl import geometric as og, util as ou

import ompl_problems as op
import qrrt.ompl as qo


def run(name, wrapped, seed):
    ou.RNG.setSeed(seed)
    ss, _ = op.disc_problem()
    si = ss.getSpaceInformation()
    ss.setup()
    inner = si.getMotionValidator()
    counting = None
    if wrapped:
        counting = qo._Counting(si, inner, ss._qrrt_checker)
        si.setMotionValidator(counting)
    ss.setPlanner(getattr(og, name)(si))
    before = si.getCheckedMotionCount()
    solved = bool(ss.solve(10.0)) and ss.haveExactSolutionPath()
    motions = counting.calls if wrapped else si.getCheckedMotionCount() - before
    si.setMotionValidator(inner)
    return solved, motions


def main():
    seeds = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    names = sys.argv[2].split(",") if len(sys.argv) > 2 else ["KPIECE1", "BKPIECE1", "LBKPIECE1", "RRTConnect"]
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    print("| planner | OMPL's validator: median motion checks | solved | through benchmark's wrapper | solved |")
    print("|---|---|---|---|---|")
    for name in names:
        own = [run(name, False, s) for s in range(1, seeds + 1)]
        wrapped = [run(name, True, s) for s in range(1, seeds + 1)]
        print(f"| {name} | {statistics.median(m for _, m in own)} | {sum(o for o, _ in own)}/{seeds} "
              f"| {statistics.median(m for _, m in wrapped)} | {sum(o for o, _ in wrapped)}/{seeds} |", flush=True)


if __name__ == "__main__":
    main()
