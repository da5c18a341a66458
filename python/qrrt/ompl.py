"""qrrt's quantum planners as OMPL planners.

``QRRTConnect``, ``QRRTGoal``, ``QRRT``, ``QRRTstar`` and ``QFPS`` (one per quantum planner of
the registry, :data:`PLANNERS`; and qrrt's kernel ``RRT-Connect`` as ``KernelRRTConnect``, for
a like-for-like reading) are ``ompl.base.Planner`` subclasses. They plan on
a ``RealVectorStateSpace``, an ``SO2StateSpace`` or an ``SE2StateSpace`` through the
``SpaceInformation``'s state validity checker and motion validator, honour the planner
termination condition at every check, and add an exact solution path to the
``ProblemDefinition``. Each solve runs :func:`qrrt.plan_space` with ``check_motion`` =
``si.checkMotion`` and ``check_state`` = ``si.isValid``.

:func:`benchmark` runs them in ``ompl.tools.Benchmark`` beside OMPL's own planners, counting
every planner's checks, and writes one log for ``ompl_benchmark_statistics``.

Limits of OMPL 2.0.1's Python bindings that this module works around (each was seen here):

* A state wrapper from ``pdef.getStartState(0)`` frees OMPL's start state when Python
  collects it, and OMPL frees it again with its problem definition: the interpreter crashed
  at the next free. The planners take the start through their ``PlannerInputStates`` (as
  OMPL's own planners do; it checks the start once) and hold no OMPL wrapper past a solve.
* A ``CompoundState`` has no accessors in Python, so of the compound spaces only
  ``SE2StateSpace`` (``getX``, ``getY``, ``getYaw``) can be read and written; another compound
  space is refused with :class:`qrrt.InputError`.
* The post-run event receives a copy of the run's properties, so a property it sets never
  reaches the log; :func:`benchmark` adds its ``oracle calls`` and ``checker calls`` columns
  to the log the ``Benchmark`` wrote, run by run.
* An exception raised in a post-run event is swallowed by the ``Benchmark``; :func:`benchmark`
  keeps it and raises it when the ``Benchmark`` returns.
"""

from __future__ import annotations

import math
import re
from typing import Callable, Dict, List, Optional, Sequence

from ompl import base as ob
from ompl import geometric as og

from ._errors import InputError, QrrtError, checked_call
from ._space import plan_space


class _Layout:
    """How a state of one of the supported spaces maps to a vector of reals."""

    def __init__(self, space):
        self.space = space
        if isinstance(space, ob.SE2StateSpace):
            b = space.getBounds()
            self.kind = "se2"
            self.lower = [b.low[0], b.low[1], -math.pi]
            self.upper = [b.high[0], b.high[1], math.pi]
            self.so2 = [False, False, True]
        elif isinstance(space, ob.SO2StateSpace):
            self.kind = "so2"
            self.lower, self.upper, self.so2 = [-math.pi], [math.pi], [True]
        elif isinstance(space, ob.RealVectorStateSpace):
            b = space.getBounds()
            d = space.getDimension()
            self.kind = "rv"
            self.lower = [b.low[i] for i in range(d)]
            self.upper = [b.high[i] for i in range(d)]
            self.so2 = [False] * d
        else:
            raise InputError(
                f"qrrt.ompl plans on RealVectorStateSpace, SO2StateSpace and SE2StateSpace, not "
                f"{type(space).__name__} (OMPL 2.0.1's Python bindings cannot read other compound states)")

    def read(self, s) -> List[float]:
        if self.kind == "se2":
            return [s.getX(), s.getY(), s.getYaw()]
        if self.kind == "so2":
            return [s.value]
        return [s[i] for i in range(len(self.lower))]

    def write(self, s, v: Sequence[float]) -> None:
        if self.kind == "se2":
            s.setX(v[0])
            s.setY(v[1])
            s.setYaw(v[2])
        elif self.kind == "so2":
            s.value = v[0]
        else:
            for i, x in enumerate(v):
                s[i] = x


class _QrrtPlanner(ob.Planner):
    """The adapter: one :func:`qrrt.plan_space` run per ``solve``."""

    ALGO = "qrrt-connect"
    NAME = "QRRTConnect"

    @checked_call
    def __init__(self, si, name: Optional[str] = None, *, seed: int = 1, qubits: int = 9,
                 range: Optional[float] = None, goal_bias: Optional[float] = None,
                 max_oracle_calls: int = 100_000_000, nodes: Optional[int] = None):
        super().__init__(si, name or self.NAME)
        self._si = si
        self.seed, self.qubits, self.range, self.goal_bias = seed, qubits, range, goal_bias
        self.max_oracle_calls, self.nodes = max_oracle_calls, nodes
        self.runs = 0
        #: The last solve's :class:`qrrt.SpaceResult` (its counts kept when OMPL's
        #: termination condition ended it: ``status == "stopped"``), or ``None`` when no plan
        #: ran.
        self.last = None
        #: The start states the last solve's input states checked before the plan (OMPL's
        #: planners check theirs the same way, through ``PlannerInputStates``).
        self.input_checks = 0

    def solve(self, ptc):
        pdef = self.getProblemDefinition()
        si = self._si
        if pdef is None or pdef.getStartStateCount() < 1:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        goal = pdef.getGoal()
        if not isinstance(goal, ob.GoalState):
            return ob.PlannerStatus(ob.PlannerStatus.UNRECOGNIZED_GOAL_TYPE)
        layout = _Layout(si.getStateSpace())
        # The start through the planner's input states: a wrapper from
        # pdef.getStartState(0) frees OMPL's state when Python collects it (see the notes).
        inputs = self.getPlannerInputStates()
        inputs.restart()
        start_state = inputs.nextStart()
        self.input_checks = int(inputs.getSeenStartStatesCount())
        self.last = None
        if start_state is None:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        goal_state = goal.getState()
        start, target = layout.read(start_state), layout.read(goal_state)
        space = si.getStateSpace()
        sa, sb = space.allocState(), space.allocState()

        def check_motion(a, b):
            layout.write(sa, a)
            layout.write(sb, b)
            return bool(si.checkMotion(sa, sb))

        def check_state(s):
            layout.write(sa, s)
            return bool(si.isValid(sa))

        if ptc():
            return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)

        seed = self.seed + self.runs
        self.runs += 1
        try:
            result = plan_space(layout.lower, layout.upper, check_motion, start,
                                None if self.ALGO == "qrrt" else target,
                                algo=self.ALGO, seed=seed, so2=layout.so2, check_state=check_state,
                                nodes=self.nodes, qubits=self.qubits, range=self.range,
                                goal_bias=self.goal_bias, max_oracle_calls=self.max_oracle_calls,
                                stop=ptc)
        except InputError as e:
            self.last = None
            if "start" in str(e):
                return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
            if "goal" in str(e):
                return ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)
            raise
        self.last = result
        if not result.solved:
            return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)
        path = og.PathGeometric(si)
        for v in result.path:
            layout.write(sa, [float(x) for x in v])
            path.append(sa)
        pdef.addSolutionPath(path)
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)

    def clear(self):
        super().clear()


class QRRTConnect(_QrrtPlanner):
    """q-RRT-Connect: two trees grown by amplified q-RRT rounds, joined by RRT-Connect's
    classical connection (qrrt's ``qrrt-connect``)."""

    ALGO, NAME = "qrrt-connect", "QRRTConnect"


class QRRTGoal(_QrrtPlanner):
    """Goal-biased q-RRT (qrrt's ``qrrt-goal``)."""

    ALGO, NAME = "qrrt-goal", "QRRTGoal"


class QRRT(_QrrtPlanner):
    """q-RRT (Algorithm 2) toward the goal state: goal-biased q-RRT's rounds with no goal
    bias."""

    ALGO, NAME = "qrrt-goal", "QRRT"

    @checked_call
    def __init__(self, si, name: Optional[str] = None, **kw):
        kw.setdefault("goal_bias", 0.0)
        super().__init__(si, name, **kw)


class QRRTstar(_QrrtPlanner):
    """q-RRT*: goal-biased q-RRT's amplified extension, then RRT*'s choose-parent and rewiring
    (qrrt's ``qrrt-star``). It is anytime: it spends ``max_oracle_calls`` improving the path,
    so give it a budget."""

    ALGO, NAME = "qrrt-star", "QRRTstar"


class QFPS(_QrrtPlanner):
    """q-FPS (Algorithm 1): amplified search over perturbed start-to-goal paths (qrrt's
    ``qfps``)."""

    ALGO, NAME = "qfps", "QFPS"


#: One OMPL planner class per quantum planner the registry runs over a space (``qrrt``, which
#: grows a tree without a goal, plans toward OMPL's goal state as :class:`QRRT`).
PLANNERS: Dict[str, type] = {
    "qrrt": QRRT,
    "qfps": QFPS,
    "qrrt-goal": QRRTGoal,
    "qrrt-connect": QRRTConnect,
    "qrrt-star": QRRTstar,
}


class KernelRRTConnect(_QrrtPlanner):
    """qrrt's kernel RRT-Connect (OMPL's algorithm, qrrt's code), for a like-for-like
    reading beside OMPL's own."""

    ALGO, NAME = "rrt-connect", "qrrtRRTConnect"


class _Counting(ob.MotionValidator):
    """Counts every motion check of every planner, then asks the validator it wraps."""

    def __init__(self, si, inner, checker):
        super().__init__(si)
        self.inner, self.checker = inner, checker
        self.calls = 0
        self.inner_state_checks = 0

    def checkMotion(self, a, b, *rest):
        self.calls += 1
        before = self.checker.calls
        ok = self.inner.checkMotion(a, b)
        # The states a motion check looks at are its internal resolution, not calls (SPEC 8).
        self.inner_state_checks += self.checker.calls - before
        return ok


@checked_call
def benchmark(setup, planners: Sequence, *, runs: int, time_limit: float, log: str,
              experiment: str = "qrrt", max_mem_mb: float = 4096.0) -> Dict[str, List[Dict[str, int]]]:
    """Run ``planners`` (OMPL's and qrrt's, all on ``setup``'s ``SpaceInformation``) in
    ``ompl.tools.Benchmark`` for ``runs`` runs of at most ``time_limit`` seconds each, and
    write its log to ``log`` with three more run properties:

    * ``oracle calls``: SPEC 8's count, what the comparison reads. For OMPL's planners, their
      motion checks plus their standalone state checks (the states a motion check looks at
      inside are its resolution, not calls); for qrrt's, the planner's own count (a Grover
      iterate is one call, its simulated mask evaluations none) plus the start check its
      input states make before the plan, as OMPL's planners' input states do.
    * ``state checks``: the standalone state checks among the checker calls (OMPL's
      RRTConnect checks each new goal-tree state before its motion).
    * ``checker calls``: the same two counts as the planner really made them in this run (for
      qrrt's quantum planners this includes the simulator's evaluation of every database
      entry, so it is the simulation's cost, not a quantum computer's).

    The Benchmark's path simplification is off (its checks are not planning). The checks the
    Benchmark itself makes after a solve (the solution path, checked twice) are subtracted;
    on qrrt's planners, whose own counts are known, every run checks that the subtraction
    gives exactly their count.

    ``setup`` is an ``ompl.geometric.SimpleSetup`` whose state validity checker is a Python
    callable (it is wrapped to count). Returns the properties added, by planner name."""
    from ompl import tools as ot

    planners = list(planners)
    if len({id(p) for p in planners}) != len(planners):
        raise InputError("benchmark: the same planner object is given twice; make one object per entry")
    names = [p.getName() for p in planners]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise InputError(
            f"benchmark: two planners are named {twice[0]!r}; the log tells planners apart by name, so "
            f"give each its own (QRRTConnect(si, 'QRRTConnect-seed9', seed=9))")
    si = setup.getSpaceInformation()
    checker = getattr(setup, "_qrrt_checker", None)
    if checker is None:
        raise QrrtError("give benchmark() a SimpleSetup made by qrrt.ompl.simple_setup (its checker is counted)")
    inner = si.getMotionValidator()
    counting = _Counting(si, inner, checker)
    si.setMotionValidator(counting)
    added: Dict[str, List[Dict[str, int]]] = {}
    errors: List[Exception] = []
    bench = ot.Benchmark(setup, experiment)
    for p in planners:
        bench.addPlanner(p)

    def pre(planner):
        counting.calls = 0
        counting.inner_state_checks = 0
        checker.calls = 0

    def post(planner, run):
        try:
            record(planner, run)
        except Exception as e:  # the Benchmark would swallow it
            errors.append(e)

    def record(planner, run):
        name = planner.getName()
        props = run.to_dict()
        # What the Benchmark itself checks after the solve (OMPL 2.0.1's Benchmark.cpp, with
        # simplification off): the solution path twice (plain and strict), each time its
        # first state and each of its segments.
        has_path = "solution segments INTEGER" in props
        after = 2 * int(props["solution segments INTEGER"]) + 2 if has_path else 0
        standalone = checker.calls - counting.inner_state_checks
        calls = counting.calls + standalone - after
        own = next((p for p in planners if p.getName() == name and isinstance(p, _QrrtPlanner)), None)
        if own is not None and own.last is not None:
            # The plan's checks and the start check of the planner's input states.
            made = own.last.motion_checks + own.last.state_checks + own.input_checks
            if made != calls:
                raise QrrtError(
                    f"{name}: the planner made {made} checks, the counters less the Benchmark's "
                    f"{after} after the solve say {calls}: the subtraction does not hold")
        oracle = calls if own is None else (own.last.oracle_calls + own.input_checks if own.last is not None else calls)
        states = standalone - (2 if has_path else 0)
        if own is not None and own.last is not None:
            states = own.last.state_checks + own.input_checks
        added.setdefault(name, []).append(
            {"oracle calls": int(oracle), "checker calls": int(calls), "state checks": int(states)})

    bench.setPreRunEvent(pre)
    bench.setPostRunEvent(post)
    req = ot.Request(float(time_limit), float(max_mem_mb), int(runs))
    req.displayProgress = False
    # Otherwise OMPL writes a .console file into the working directory for every run.
    req.saveConsoleOutput = False
    # The simplifier's checks are not planning; with it off, what the Benchmark checks after
    # a solve is known exactly and is subtracted (post() checks that on qrrt's planners).
    req.simplify = False
    try:
        bench.benchmark(req)
    finally:
        # The counting validator holds the SpaceInformation that holds it: put the setup's
        # own validator back, so that nothing keeps the setup alive past its last use.
        si.setMotionValidator(inner)
    if errors:
        raise errors[0]
    bench.saveResultsToFile(log)
    add_run_properties(log, added)
    return added


def add_run_properties(log: str, added: Dict[str, List[Dict[str, int]]]) -> None:
    """Add INTEGER run properties to an OMPL benchmark log, planner by planner, run by run
    (``added[name][run][property]``; a planner's block is ``geometric_<name>``)."""
    with open(log) as f:
        lines = f.read().split("\n")
    out: List[str] = []
    i = 0
    current: Optional[str] = None
    while i < len(lines):
        line = lines[i]
        if line.startswith("geometric_") or line.startswith("control_"):
            current = line.split("_", 1)[1]
        m = re.fullmatch(r"(\d+) properties for each run", line)
        if m and current in added and added[current]:
            n = int(m.group(1))
            names = sorted(added[current][0])
            out.append(f"{n + len(names)} properties for each run")
            out += lines[i + 1:i + 1 + n]
            out += [f"{k} INTEGER" for k in names]
            i += 1 + n
            rm = re.fullmatch(r"(\d+) runs", lines[i])
            if not rm:
                raise QrrtError(f"{log}: expected 'N runs' at line {i + 1}")
            k = int(rm.group(1))
            if k != len(added[current]):
                raise QrrtError(f"{log}: {current} has {k} runs, the counters {len(added[current])}")
            out.append(lines[i])
            for j in range(k):
                row = lines[i + 1 + j]
                out.append(row + "".join(f"{added[current][j][name]}; " for name in names))
            i += 1 + k
            continue
        out.append(line)
        i += 1
    with open(log, "w") as f:
        f.write("\n".join(out))


class _CountingChecker:
    def __init__(self, fn: Callable):
        self.fn = fn
        self.calls = 0

    def __call__(self, s):
        self.calls += 1
        return bool(self.fn(s))


@checked_call
def simple_setup(space, is_valid: Callable, start: Sequence[float], goal: Sequence[float]):
    """An ``ompl.geometric.SimpleSetup`` on ``space`` with ``is_valid(state)`` as its (counted)
    state validity checker and the start and goal given as vectors of reals."""
    ss = og.SimpleSetup(space)
    checker = _CountingChecker(is_valid)
    ss.setStateValidityChecker(checker)
    layout = _Layout(space)
    s, g = space.allocState(), space.allocState()
    layout.write(s, list(start))
    layout.write(g, list(goal))
    ss.setStartAndGoalStates(s, g)
    ss._qrrt_checker = checker
    ss._qrrt_states = (s, g)
    return ss
