"""qrrt.plan_space: the planners on a box of R^d with the caller's motion checker."""

from __future__ import annotations

import math
from typing import Any, Callable, Dict, Optional, Sequence

import numpy as np

from . import _qrrt
from ._errors import InputError, QrrtTypeError, checked_call
from ._map import _reals

#: The planners ``plan_space`` runs: the registry's planners over any space.
SPACE_ALGOS = tuple(_qrrt.SPACE_ALGOS)


class SpaceResult:
    """One :func:`plan_space` run.

    ``status`` is ``"complete"``, ``"tree_full"``, ``"budget_exhausted"`` (the call budget
    ran out), ``"time_limit"`` (``time_limit`` passed) or ``"stopped"`` (``stop()`` said so);
    the counts of a run that ended early are kept. ``path`` starts and ends at exactly the
    ``start`` and ``goal`` given (``float64``), and the checks were asked of those states.
    The whole record is :attr:`record`."""

    #: The planner (``algo``).
    algorithm: str
    #: The run's seed.
    seed: int
    #: How the run ended (above).
    status: str
    #: Whether a path joins the start and the goal.
    solved: bool
    #: SPEC 8's count: motion checks + state checks + Grover iterates.
    oracle_calls: int
    #: Every evaluation the simulation made (a database's every entry): its cost, not a
    #: quantum computer's.
    oracle_evaluations: int
    #: The calls of ``check_motion`` (a state check through it not among them).
    motion_checks: int
    #: The standalone state checks (``check_state``, or ``check_motion(s, s)``).
    state_checks: int
    #: Amplified databases searched.
    databases: int
    #: States sampled.
    samples: int
    #: Grover iterates applied.
    grover_iterations: int
    #: Final checks of a measured entry that failed.
    failed_final_checks: int
    #: The longest step.
    range: float
    #: The goal bias, for the planners that take one (else ``None``).
    goal_bias: Optional[float]
    #: The start tree, ``(N, d)`` float64.
    nodes: np.ndarray
    #: Each node's parent (the root its own), ``(N,)`` int64.
    parents: np.ndarray
    #: The goal tree of ``rrt-connect`` and ``qrrt-connect`` (else ``None``).
    goal_nodes: Optional[np.ndarray]
    #: The goal tree's parents (else ``None``).
    goal_parents: Optional[np.ndarray]
    #: ``qrrt-connect``'s rounds by kind, as ``qrrt.plan`` reports them (else ``None``).
    rounds: Optional[Dict[str, Dict[str, int]]]
    #: ``qrrt-connect``'s direct connection attempts (else ``None``).
    direct_attempts: Optional[int]
    #: The path, ``(K, d)`` float64; empty when unsolved, ``None`` without a goal.
    path: Optional[np.ndarray]
    #: The path's length (``None`` when unsolved).
    path_length: Optional[float]
    #: Wall time in seconds.
    seconds: float
    #: The record as the extension returned it.
    record: Dict[str, Any]

    def __init__(self, record: Dict[str, Any], dim: int):
        def states(key: str) -> Optional[np.ndarray]:
            v = record.get(key)
            return None if v is None else np.asarray(v, dtype=np.float64).reshape(-1, dim)

        def ints(key: str) -> Optional[np.ndarray]:
            v = record.get(key)
            return None if v is None else np.asarray(v, dtype=np.int64)

        self.record = record
        self.algorithm = str(record["algorithm"])
        self.seed = int(record["seed"])
        self.status = str(record["status"])
        self.solved = bool(record["solved"])
        self.oracle_calls = int(record["oracle_calls"])
        self.oracle_evaluations = int(record["oracle_evaluations"])
        self.motion_checks = int(record["motion_checks"])
        self.state_checks = int(record["state_checks"])
        self.databases = int(record["databases"])
        self.samples = int(record["samples"])
        self.grover_iterations = int(record["grover_iterations"])
        self.failed_final_checks = int(record["failed_final_checks"])
        self.range = float(record["range"])
        self.goal_bias = record.get("goal_bias")
        self.nodes = np.asarray(record["nodes"], dtype=np.float64).reshape(-1, dim)
        self.parents = np.asarray(record["parents"], dtype=np.int64)
        self.goal_nodes = states("goal_nodes")
        self.goal_parents = ints("goal_parents")
        self.rounds = record.get("rounds")
        self.direct_attempts = record.get("direct_attempts")
        self.path = states("path")
        self.path_length = record.get("path_length")
        self.seconds = float(record["seconds"])

    def __repr__(self) -> str:
        return (f"SpaceResult({self.algorithm}: {self.status}, {self.oracle_calls} oracle calls, "
                f"{self.motion_checks} motion checks)")


def _number(name: str, v, *, integer: bool = False, positive: bool = False, allow_inf: bool = False):
    if v is None:
        return None
    kinds = (int, np.integer) if integer else (int, float, np.integer, np.floating)
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, kinds):
        raise QrrtTypeError(f"{name} must be {'an int' if integer else 'a number'}, not {type(v).__name__}")
    if not integer and (math.isnan(v) or (math.isinf(v) and not allow_inf)):
        raise InputError(f"{name} = {v} is not a finite number")
    if positive and v <= 0:
        raise InputError(f"{name} = {v} must be positive")
    return int(v) if integer else float(v)


@checked_call
def plan_space(lower: Sequence[float], upper: Sequence[float], check_motion: Callable[..., bool],
               start: Sequence[float], goal: Optional[Sequence[float]] = None, *,
               algo: str = "qrrt-connect", seed: int = 1, so2: Optional[Sequence[bool]] = None,
               check_state: Optional[Callable[..., bool]] = None, nodes: Optional[int] = None,
               qubits: int = 9, range: Optional[float] = None, goal_bias: Optional[float] = None,
               max_oracle_calls: int = 100_000_000, time_limit: Optional[float] = None,
               rule: str = "adaptive", stop: Optional[Callable[[], bool]] = None) -> SpaceResult:
    """Plan in the box ``[lower, upper]`` of R^d from ``start`` to ``goal`` with the kernel's
    space planners (SPEC 8), every motion checked by the caller's ``check_motion(a, b) ->
    bool`` (``a`` and ``b`` are tuples of ``d`` floats). One call of a callable is one oracle
    call.

    * ``so2``: per coordinate, whether it is an SO(2) angle (it wraps in ``[-pi, pi)``, its
      bounds are ignored, and interpolation takes the short way).
    * ``check_state(s) -> bool``: a standalone state check. Without it, ``check_motion(a, b)``
      must decide both ``a`` and ``b``, and a state check is ``check_motion(s, s)``. With it
      (OMPL's motion validators), ``check_motion`` may assume ``a`` valid.
    * ``algo``: one of :data:`SPACE_ALGOS`: ``"rrt"``, ``"qrrt"`` (a tree of ``nodes`` nodes
      without a goal), ``"qfps"``, ``"rrt-connect"``, ``"rrt-star"``, ``"qrrt-goal"``,
      ``"qrrt-connect"`` or ``"qrrt-star"`` (the others need a goal). ``"qfps"`` perturbs its
      waypoints by up to 0.2 x the box's diagonal over ``sqrt(d)`` per coordinate.
    * ``range`` (default 0.2 x the box's diagonal, OMPL's), ``goal_bias`` (default 0.05),
      ``nodes`` (each tree's cap, default 16,384; the tree size for ``rrt``/``qrrt`` without a
      goal, default 11), ``qubits`` (databases of 2^qubits entries), ``max_oracle_calls``,
      ``time_limit`` (seconds), ``rule`` (``"adaptive"``; ``"exact"``: the true marked
      count, a bound that asks the checker of every entry without counting those calls;
      ``"counting"`` or ``"counting:BITS"``: quantum counting, 7 bits by default, its
      ``2^BITS - 1`` controlled iterates counted; ``"bbht"``: Boyer-Brassard-Hoyer-Tapp).
    * ``time_limit`` and ``stop() -> bool`` (asked before every check, as OMPL asks its
      termination condition) end the plan between any two checks, inside a database round
      too: the run ends within the limit plus one check, with status ``"time_limit"`` or
      ``"stopped"`` and its counts (``oracle_calls`` includes the round it ended in).

    An exception raised by a callable ends the plan and propagates; one that returns a
    non-bool raises :class:`qrrt.CallbackError`. Ctrl-C ends the plan at once.
    """
    lo = _reals("lower", lower)
    d = len(lo)
    if d == 0 or d > _qrrt.MAX_DIM:
        raise InputError(f"a space of {d} dimensions: qrrt plans in 1 to {_qrrt.MAX_DIM}")
    hi = _reals("upper", upper, d)
    if so2 is not None and (isinstance(so2, (str, bytes, dict)) or not hasattr(so2, "__iter__")):
        raise QrrtTypeError(f"so2 must be {d} bools, one per coordinate, not {type(so2).__name__}")
    flags = [False] * d if so2 is None else list(so2)
    if len(flags) != d or not all(isinstance(f, (bool, np.bool_)) for f in flags):
        raise QrrtTypeError(f"so2 must be {d} bools, one per coordinate")
    if not callable(check_motion):
        raise QrrtTypeError("check_motion must be callable: check_motion(a, b) -> bool")
    if check_state is not None and not callable(check_state):
        raise QrrtTypeError("check_state must be callable: check_state(s) -> bool")
    if stop is not None and not callable(stop):
        raise QrrtTypeError("stop must be callable: stop() -> bool")
    s = _reals("start", start, d)
    g = None if goal is None else _reals("goal", goal, d)
    if not isinstance(algo, str):
        raise QrrtTypeError(f"algo must be a str, not {type(algo).__name__}")
    if algo not in SPACE_ALGOS:
        raise InputError(f"algo {algo!r}: plan_space runs {', '.join(SPACE_ALGOS)} (the others run on lattices only)")
    if not isinstance(rule, str):
        raise QrrtTypeError(f"rule must be a str, not {type(rule).__name__}")
    if seed is None:
        raise QrrtTypeError("seed must be an int, not None")
    seed_v = _number("seed", seed, integer=True)
    if not 0 <= seed_v < 2**64:
        raise InputError(f"seed {seed} must be in [0, 2^64)")
    nodes_v = _number("nodes", nodes, integer=True, positive=True)
    if nodes_v is not None and nodes_v > 65535:
        raise InputError(f"nodes {nodes} must be at most 65535 (a tree's nodes are u16)")
    if qubits is None or max_oracle_calls is None:
        raise QrrtTypeError("qubits and max_oracle_calls must be ints, not None")
    qubits_v = _number("qubits", qubits, integer=True, positive=True)
    if qubits_v > 16:
        raise InputError(f"qubits {qubits} must be at most 16")
    calls_v = _number("max_oracle_calls", max_oracle_calls, integer=True, positive=True)
    if calls_v >= 2**64:
        raise InputError("max_oracle_calls must be below 2^64")
    range_v = _number("range", range, positive=True, allow_inf=True)
    bias_v = _number("goal_bias", goal_bias)
    if bias_v is not None and not 0.0 <= bias_v <= 1.0:
        raise InputError(f"goal_bias = {goal_bias} must lie in [0, 1]")
    limit_v = _number("time_limit", time_limit, positive=True)
    record = _qrrt.plan_space(lo, hi, [bool(f) for f in flags], check_motion, check_state, s, g,
                              algo, seed_v, nodes_v, qubits_v, range_v, bias_v, calls_v, limit_v,
                              rule, stop)
    return SpaceResult(record, d)
