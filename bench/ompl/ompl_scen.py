"""OMPL's RRT (its defaults: goal bias 0.05, range 0.2 x the extent), RRTConnect and RRTstar
on Moving AI scenarios, with the LTI oracle of lti.py as OMPL's motion validator, the same goal
rule as qrrt's (SPEC 1 and 6) and OMPL's PathSimplifier on every found path. One JSON object a
run on stdout.

    python ompl_scen.py SCEN MAP_DIR EVERY PLANNERS BUDGET STAR_BUDGET GOAL_RADIUS SEED [OFFSET]

EVERY keeps the problems whose 0-based index is OFFSET (default 0) modulo it (qrrt scen
--shard OFFSET+1/EVERY).
BUDGET caps each RRT and RRTConnect run's checks, STAR_BUDGET each RRTstar run's (RRTstar is
anytime: it runs until its budget). A check is one reachability query: a motion check, a goal
attempt, or a state validity check that fails (RRTConnect's goal tree asks isValid before its
motion check; qrrt's one query answers both). The goal rule: a new state within GOAL_RADIUS of the goal tries the exact goal once
(one check); the path then ends at the goal. RRTConnect grows a goal tree from the exact goal
and needs no attempt.
"""
import json
import math
import os
import sys
import time

from ompl import base as ob, geometric as og, util as ou

from lti import Oracle, curve_length


class Validator(ob.MotionValidator):
    """Every OMPL motion check is one LTI reachability query, from the first state to the
    second (OMPL checks goal-tree motions of RRTConnect child to parent, as SPEC 6 does)."""

    def __init__(self, si, oracle):
        super().__init__(si)
        self.oracle = oracle

    def checkMotion(self, a, b, *rest):
        return self.oracle.check((a[0], a[1]), (b[0], b[1]))


class Goal(ob.GoalSampleableRegion):
    """The exact goal point. With `attempts`, a state within `radius` tries reaching the goal
    once (one counted check): distanceGoal is 0 when it succeeded, so OMPL's isSatisfied holds."""

    def __init__(self, si, oracle, goal, radius, attempts):
        super().__init__(si)
        self.oracle, self.goal, self.radius, self.attempts = oracle, goal, radius, attempts
        self.tried = {}
        self.setThreshold(1e-9)

    def distanceGoal(self, s):
        p = (s[0], s[1])
        d = math.hypot(p[0] - self.goal[0], p[1] - self.goal[1])
        if d == 0 or not self.attempts or d > self.radius:
            return d
        if p not in self.tried:
            self.tried[p] = self.oracle.check(p, self.goal)
        return 0.0 if self.tried[p] else d

    def sampleGoal(self, s):
        s[0], s[1] = self.goal

    def maxSampleCount(self):
        return 1


def path_points(path):
    return [(path.getState(i)[0], path.getState(i)[1]) for i in range(path.getStateCount())]


def length(points):
    return sum(curve_length(a, b) for a, b in zip(points, points[1:]))


def run(map_path, problem, planner_name, budget, radius, seed):
    oracle = Oracle(map_path)
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0.0)
    bounds.setHigh(0, float(oracle.width))
    bounds.setLow(1, 0.0)
    bounds.setHigh(1, float(oracle.height))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    def valid(s):
        # RRTConnect checks a goal-tree state with isValid before its motion; a state in a
        # blocked cell then ends the step without a motion check. In qrrt's accounting
        # (SPEC 3) that step is one reachability query, so it is counted as a check here.
        ok = oracle.point_free(s[0], s[1])
        if not ok:
            oracle.calls += 1
        return ok

    si.setStateValidityChecker(valid)
    validator = Validator(si, oracle)
    si.setMotionValidator(validator)
    si.setup()
    start, goal = problem["start"], problem["goal"]
    pdef = ob.ProblemDefinition(si)
    st = space.allocState()
    st[0], st[1] = start
    pdef.addStartState(st)
    g = Goal(si, oracle, goal, radius, not planner_name.startswith("RRTConnect"))
    pdef.setGoal(g)
    kind = {"RRT": og.RRT, "RRTConnect": og.RRTConnect, "RRTConnectFar": og.RRTConnect, "RRTstar": og.RRTstar}
    planner = kind[planner_name](si)
    if planner_name == "RRTConnectFar":
        # RRTConnect whose range is the map's diagonal: its connection step reaches any
        # point in one motion check, as qrrt-connect's direct attempts and bridges do.
        planner.setRange(math.hypot(oracle.width, oracle.height))
    planner.setProblemDefinition(pdef)
    planner.setup()
    ptc = ob.PlannerTerminationCondition(lambda: oracle.calls >= budget)
    t0 = time.perf_counter()
    status = planner.solve(ptc)
    seconds = time.perf_counter() - t0
    checks = oracle.calls
    solved = pdef.hasExactSolution()
    out = {
        "index": problem["index"],
        "planner": planner_name,
        "solved": bool(solved),
        "status": str(status),
        "checks": checks,
        "time_s": seconds,
        "optimal": problem["optimal"],
    }
    if solved:
        path = pdef.getSolutionPath()
        pts = path_points(path)
        if pts[-1] != tuple(goal):
            # The last state reached the goal through its counted attempt.
            pts.append(tuple(goal))
            gs = space.allocState()
            gs[0], gs[1] = goal
            path.append(gs)
        out["length"] = length(pts)
        out["segments"] = len(pts) - 1
        before = oracle.calls
        t1 = time.perf_counter()
        og.PathSimplifier(si).simplify(path, 1.0)
        out["simplify_time_s"] = time.perf_counter() - t1
        out["simplify_checks"] = oracle.calls - before
        simple = path_points(path)
        out["simplified_length"] = length(simple)
        out["simplified_segments"] = len(simple) - 1
        legs = list(zip(simple, simple[1:]))
        out["correct"] = simple[0] == tuple(start) and simple[-1] == tuple(goal) and all(oracle.reach(a, b) for a, b in legs)
    return out


def main():
    scen, map_dir, every, planners, budget, star_budget, radius, seed = sys.argv[1:9]
    every, budget, star_budget, radius, seed = int(every), int(budget), int(star_budget), float(radius), int(seed)
    offset = int(sys.argv[9]) if len(sys.argv) > 9 else 0
    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(seed)
    with open(scen) as f:
        lines = f.read().split("\n")
    problems = []
    index = 0
    for line in lines[1:]:
        cols = line.split("\t")
        if len(cols) < 9:
            continue
        if index % every == offset:
            problems.append(
                {
                    "index": index,
                    "map": cols[1],
                    "start": (int(cols[4]) + 0.5, int(cols[5]) + 0.5),
                    "goal": (int(cols[6]) + 0.5, int(cols[7]) + 0.5),
                    "optimal": float(cols[8]),
                }
            )
        index += 1
    for p in problems:
        for name in planners.split(","):
            b = star_budget if name == "RRTstar" else budget
            r = run(os.path.join(map_dir, p["map"]), p, name, b, radius, seed)
            print(json.dumps(r), flush=True)


main()
