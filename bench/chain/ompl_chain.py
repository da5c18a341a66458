"""OMPL's planners on the kinematic chain (the judge of issue 36): RRT, RRTConnect, KPIECE1,
BKPIECE1, LBKPIECE1 and PRM with their defaults, on RealVectorStateSpace [-pi, pi]^d, with
chain.py's checker as the state validity checker and as a counting motion validator. Every
standalone state check and every motion check is one oracle call (SPEC 8). A run ends at the
call budget or the time limit. Writes one JSON object per run on stdout and OMPL's benchmark
log (experiment KinematicChain-<d>) to LOG.

    python ompl_chain.py LINKS RUNS TIME_LIMIT MAX_CALLS SEED LOG [PLANNERS]

OMPL 2.0.1's Python bindings cannot override a state space's distance or interpolation
(nanobind binds no trampoline for StateSpace: a Python override is never called), so OMPL's
KinematicChainSpace cannot be built from Python; the chain runs in RealVectorStateSpace's
terms, which qrrt runs too (qrrt chain --space linear). EST and STRIDE are not bound in the
wheel. The bound MotionValidator trampoline answers OMPL's lastValid overload without the
last valid state, so KPIECE1 never keeps a partial motion. PRM is offered but bench/chain
leaves it out: its roadmap thread calls the Python checker while the solving thread holds the
GIL, and a d = 5 run deadlocked (0 % CPU) when its time limit ended the solve.
"""
import json
import math
import socket
import sys
import time

import numpy as np
from ompl import base as ob, geometric as og, util as ou

from chain import Chain

PLANNERS = {
    "RRT": og.RRT,
    "RRTConnect": og.RRTConnect,
    "KPIECE1": og.KPIECE1,
    "BKPIECE1": og.BKPIECE1,
    "LBKPIECE1": og.LBKPIECE1,
    "PRM": og.PRM,
}
STATUS = ["Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
          "Approximate solution", "Exact solution", "Crash", "Unknown status", "Unknown status"]


class Counter:
    def __init__(self):
        self.states = 0
        self.motions = 0

    def total(self):
        return self.states + self.motions


class Validator(ob.MotionValidator):
    def __init__(self, si, chain, counter, d):
        super().__init__(si)
        self.chain, self.counter, self.d = chain, counter, d

    def checkMotion(self, a, b, *rest):
        self.counter.motions += 1
        d = self.d
        return self.chain.check_motion(np.array([a[i] for i in range(d)]), np.array([b[i] for i in range(d)]))


def run_once(d, name, time_limit, max_calls):
    chain = Chain(d, linear=True)
    counter = Counter()
    space = ob.RealVectorStateSpace(d)
    bounds = ob.RealVectorBounds(d)
    bounds.setLow(-math.pi)
    bounds.setHigh(math.pi)
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)

    def valid(s):
        counter.states += 1
        return bool(chain.valid(np.array([s[i] for i in range(d)]))[0])

    si.setStateValidityChecker(valid)
    validator = Validator(si, chain, counter, d)
    si.setMotionValidator(validator)
    si.setup()
    start, goal = space.allocState(), space.allocState()
    for i, (x, y) in enumerate(zip(chain.start(), chain.goal())):
        start[i], goal[i] = float(x), float(y)
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal)
    planner = PLANNERS[name](si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    t0 = time.perf_counter()
    ptc = ob.PlannerTerminationCondition(
        lambda: counter.total() >= max_calls or time.perf_counter() - t0 >= time_limit)
    status = planner.solve(ptc)
    seconds = time.perf_counter() - t0
    solved = bool(pdef.hasExactSolution())
    out = {"links": d, "planner": name, "solved": solved, "status": str(status),
           "oracle_calls": counter.total(), "motion_checks": counter.motions,
           "state_checks": counter.states, "time_s": seconds}
    if solved:
        path = pdef.getSolutionPath()
        states = [[path.getState(k)[i] for i in range(d)] for k in range(path.getStateCount())]
        out["path_length"] = sum(chain.distance(np.array(a), np.array(b)) for a, b in zip(states, states[1:]))
        out["path_segments"] = len(states) - 1
        out["infeasible_edges"] = sum(
            0 if chain.check_motion(np.array(a), np.array(b)) else 1 for a, b in zip(states, states[1:]))
    pd = ob.PlannerData(si)
    planner.getPlannerData(pd)
    out["nodes"] = pd.numVertices()
    return out


def write_log(path, d, runs_per, time_limit, max_calls, seed, results, started):
    props = ["graph states INTEGER", "motion checks INTEGER", "oracle calls INTEGER", "run INTEGER",
             "solution length REAL", "solution segments INTEGER", "solved BOOLEAN", "state checks INTEGER",
             "status ENUM", "time REAL"]
    lines = [f"OMPL version {ou.version() if hasattr(ou, 'version') else '2.0.1'}",
             f"Experiment KinematicChain-{d}", "4 experiment properties",
             f"num_links INTEGER = {d}", "space TEXT = linear", f"max_oracle_calls INTEGER = {max_calls}",
             "judge TEXT = ompl",
             f"Running on {socket.gethostname() or 'UNKNOWN'}",
             f"Starting at {time.strftime('%Y-%m-%d %H:%M:%S', time.gmtime(started))}",
             "<<<|", "bench/chain/ompl_chain.py: OMPL's planners, chain.py's counting checker.", "|>>>",
             "<<<|", "1 threads", "|>>>", f"{seed} is the random seed", f"{time_limit} seconds per run",
             "0 MB per run", f"{runs_per} runs per planner",
             f"{sum(r['time_s'] for r in results)} seconds spent to collect the data",
             "1 enum type", "status|" + "|".join(STATUS)]
    names = [n for n in PLANNERS if any(r["planner"] == n for r in results)]
    lines.append(f"{len(names)} planners")
    for name in names:
        mine = [r for r in results if r["planner"] == name]
        lines += [f"geometric_{name}", "0 common properties", f"{len(props)} properties for each run"]
        lines += props
        lines.append(f"{len(mine)} runs")
        for r in mine:
            solved = r["solved"]
            vals = [r["nodes"], r["motion_checks"], r["oracle_calls"], r["run"],
                    r.get("path_length", ""), r.get("path_segments", ""), int(solved), r["state_checks"],
                    6 if solved else 4, r["time_s"]]
            lines.append("".join(f"{v}; " for v in vals))
        lines.append(".")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    d, runs, time_limit, max_calls, seed, log = (int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]),
                                                 int(sys.argv[4]), int(sys.argv[5]), sys.argv[6])
    names = sys.argv[7].split(",") if len(sys.argv) > 7 else list(PLANNERS)
    ou.RNG.setSeed(seed)
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    started = time.time()
    results = []
    for name in names:
        for r in range(runs):
            out = run_once(d, name, time_limit, max_calls)
            out["run"] = r
            results.append(out)
            print(json.dumps(out), flush=True)
    write_log(log, d, runs, time_limit, max_calls, seed, results, started)


if __name__ == "__main__":
    main()
