"""qrrt.plan, qrrt.reach, qrrt.theory, qrrt.cli, qrrt.experiment and qrrt.scen."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import warnings
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _qrrt
from ._errors import InputError, QrrtError, QrrtTypeError, checked_call, io_error
from ._map import Map, _point, as_map

# Options that plan() sets itself.
_RESERVED = {"map", "random", "dim", "json", "start", "goal", "algo", "seed", "help"}
_OPTIONS: Optional[Dict[str, bool]] = None


def _plan_options() -> Dict[str, bool]:
    global _OPTIONS
    if _OPTIONS is None:
        _OPTIONS = {name.replace("-", "_"): takes for name, takes in _qrrt.plan_options()}
    return _OPTIONS


def _word(name: str, value: Any, takes_value: bool) -> List[str]:
    """The CLI words of one keyword option (``[]`` for ``None`` or a ``False`` flag)."""
    flag = "--" + name.replace("_", "-")
    if value is None:
        return []
    if not takes_value:
        if not isinstance(value, (bool, np.bool_)):
            raise QrrtTypeError(f"option {name} is a flag: give True or False, not {type(value).__name__}")
        return [flag] if value else []
    if isinstance(value, (bool, np.bool_)):
        raise QrrtTypeError(f"option {name} takes a value, not a bool")
    if isinstance(value, (int, np.integer)):
        return [f"{flag}={int(value)}"]
    if isinstance(value, (float, np.floating)):
        return [f"{flag}={float(value)!r}"]
    if isinstance(value, os.PathLike):
        return [f"{flag}={os.fspath(value)}"]
    if isinstance(value, str):
        return [f"{flag}={value}"]
    raise QrrtTypeError(f"option {name} takes a number or a string, not {type(value).__name__}")


def _coords(p: Sequence[float]) -> str:
    return ",".join(repr(v) for v in p)


class PlanResult:
    """One plan's result: SPEC 5's JSON object (:attr:`json`), with its trees and path as
    numpy arrays.

    Attributes: ``algorithm``, ``status`` (``"complete"``, ``"budget_exhausted"``,
    ``"goal_unreachable"``, ...), ``complete``, ``nodes`` (``(N, 2)`` or ``(N, 3)`` float32),
    ``parents`` (``(N,)`` int64; the root is its own parent), ``path`` (``(K, 2)`` float32, or
    ``None`` without a goal; empty when the goal was not reached), ``goal_nodes`` and
    ``goal_parents`` (the goal tree of a bidirectional planner, else ``None``),
    ``node_count``, ``oracle_calls``, ``rounds`` (the quantum planners' rounds by kind, ``{}``
    for the others), ``path_length``, ``summary`` (the CLI's one-line summary) and ``json``.
    A 3-D plan's JSON is the voxel planners' (``qrrt plan`` on a ``.3dmap``): its ``nodes`` is
    the tree when the run had no goal, else ``None``, and ``rounds`` counts its rounds.
    """

    def __init__(self, text: str, summary: str, complete: bool):
        self.json: Dict[str, Any] = json.loads(text)
        self.summary = summary
        self.complete = bool(complete)
        j = self.json
        dim = 3 if isinstance(j.get("map"), list) else 2
        self.algorithm: str = j.get("algorithm") or j.get("planner")
        self.status: str = j["status"]
        self.oracle_calls: int = j["oracle_calls"]
        self.path_length: Optional[float] = j.get("path_length")
        self.rounds = j.get("rounds") or {}

        def arr(key: str) -> Optional[np.ndarray]:
            v = j.get(key)
            if v is None:
                return None
            return np.asarray(v, dtype=np.float32).reshape(-1, dim)

        def ints(key: str) -> Optional[np.ndarray]:
            v = j.get(key)
            return None if v is None else np.asarray(v, dtype=np.int64)

        if dim == 3:
            # A 3-D plan's JSON (the voxel planners, SPEC 7): `nodes` counts the trees' nodes,
            # and `path` holds the tree itself when the run had no goal (with `parents`).
            tree = bool(j.get("parents"))
            self.node_count: int = j.get("nodes", 0)
            self.nodes = arr("path") if tree else None
            self.parents = ints("parents") if tree else None
            self.path = None if tree else arr("path")
            self.goal_nodes = self.goal_parents = None
        else:
            self.nodes = arr("nodes")
            self.parents = ints("parents")
            self.node_count = len(self.nodes) + (0 if j.get("goal_nodes") is None else len(j["goal_nodes"]))
            self.path = arr("path") if "path" in j else None
            self.goal_nodes = arr("goal_nodes")
            self.goal_parents = ints("goal_parents")

    def __repr__(self) -> str:
        return f"PlanResult({self.summary})"


def _words(m: Map, start, goal, algo, seed, options: Dict[str, Any]) -> List[str]:
    """The ``qrrt plan`` words of a :func:`plan` call (type errors raised here)."""
    if not isinstance(algo, str):
        raise QrrtTypeError(f"algo must be a str, not {type(algo).__name__}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise QrrtTypeError(f"seed must be an int, not {type(seed).__name__}")
    if not 0 <= int(seed) < 2**64:
        raise InputError(f"seed {seed} must be in [0, 2^64)")
    words = [f"--map={m.name}", f"--algo={algo}", f"--seed={int(seed)}", "--json"]
    if start is not None:
        words.append(f"--start={_coords(_point(start, m.dim, 'start'))}")
    if goal is not None:
        words.append(f"--goal={_coords(_point(goal, m.dim, 'goal'))}")
    known = _plan_options()
    for name, value in options.items():
        if name in _RESERVED or name not in known:
            raise QrrtTypeError(f"plan() got an unexpected keyword argument {name!r}")
        words += _word(name, value, known[name])
    return words


@checked_call
def plan(map, start=None, goal=None, *, algo: str = "qrrt-connect", seed: int = 1, **options) -> PlanResult:
    """Plan on ``map`` from ``start`` to ``goal`` with ``algo``, as ``qrrt plan --json`` does.

    ``map`` is a :class:`Map`, a path or a numpy array. ``start`` and ``goal`` are ``(x, y)``
    (``(x, y, z)`` on a 3-D map) in cells; ``start=None`` takes the CLI's default (the centre
    of a random cell of the largest component). Every other ``qrrt plan`` option is a keyword,
    its dashes as underscores: ``nodes=200``, ``rule="adaptive"``, ``max_oracle_calls=10**6``,
    ``simplify=True``, ``svg="plan.svg"``. A flag takes ``True`` or ``False``.

    The GIL is released while the plan runs; Ctrl-C stops it within about 20 ms plus one
    planner round and raises ``KeyboardInterrupt``. The CLI's warnings become Python
    warnings. A budget that runs out is a result (``status == "budget_exhausted"``), not an
    exception.
    """
    m = as_map(map)
    words = _words(m, start, goal, algo, seed, options)
    text, summary, complete, warns = _qrrt.plan_words(m._native, words)
    for w in warns:
        warnings.warn(w, stacklevel=2)
    return PlanResult(text, summary, complete)


@checked_call
def reach(map: Any, p: Any, t: Any) -> Union[bool, np.ndarray]:
    """The LTI oracle's answer: whether ``t`` is reachable from ``p`` on ``map`` (SPEC 2; on a
    3-D map SPEC 7's closed loop), as ``qrrt reach`` answers. ``p`` and ``t`` are points, or
    ``(N, 2)`` (``(N, 3)``) arrays of them for ``N`` answers as a boolean array."""
    m = as_map(map)
    d = m.dim
    pa, ta = np.asarray(p), np.asarray(t)
    if pa.ndim == 1 and ta.ndim == 1:
        q = list(_point(pa, d, "p")) + list(_point(ta, d, "t"))
        return _qrrt.reach_many(m._native, q)[0]
    for name, a in (("p", pa), ("t", ta)):
        if a.dtype == object or a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.number):
            raise QrrtTypeError(f"{name} must hold numbers, not {a.dtype}")
        if a.ndim != 2 or a.shape[1] != d:
            raise InputError(f"{name} must be a point or an (N, {d}) array, got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise InputError(f"{name} has a coordinate that is not finite")
    if pa.shape != ta.shape:
        raise InputError(f"p and t must have one shape, got {pa.shape} and {ta.shape}")
    q = np.concatenate([pa, ta], axis=1).astype(np.float32).ravel().tolist()
    return np.asarray(_qrrt.reach_many(m._native, q), dtype=bool)


@checked_call
def theory(*, qubits: Optional[int] = None, marked: Optional[int] = None,
           concentration: Optional[float] = None, size: Optional[float] = None,
           nodes: Optional[int] = None, q: float = 0.0, v: float = 0.0,
           oracle_budget: Optional[float] = None) -> Dict[str, Any]:
    """The paper's closed-form quantities, as ``qrrt theory`` prints them: for a database
    (``qubits``, ``marked``: Grover's success probabilities, ``k*``) or for a lattice
    (``concentration``, ``size`` and optionally ``nodes``, ``q``, ``v``, ``oracle_budget``:
    Eq. pstar, Theorem 2, Proposition 1, Eq. L1)."""
    if qubits is not None or marked is not None:
        if qubits is None or marked is None:
            raise InputError("theory: give both qubits and marked")
        for name, val in (("qubits", qubits), ("marked", marked)):
            if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < 0:
                raise QrrtTypeError(f"theory: {name} must be a non-negative int")
        if qubits > 62 or marked >= 2**64:
            raise InputError(f"theory: qubits {qubits} must be at most 62 and marked below 2^64")
        return json.loads(_qrrt.theory_database(int(qubits), int(marked)))
    if concentration is None or size is None:
        raise InputError("theory: give qubits and marked, or concentration and size")
    for name, val in (("concentration", concentration), ("size", size), ("q", q), ("v", v)):
        if isinstance(val, bool) or not isinstance(val, (int, float, np.integer, np.floating)):
            raise QrrtTypeError(f"theory: {name} must be a number")
        if not math.isfinite(val):
            raise InputError(f"theory: {name} = {val} is not finite")
    if nodes is not None and (isinstance(nodes, bool) or not isinstance(nodes, (int, np.integer)) or nodes < 0):
        raise QrrtTypeError("theory: nodes must be a non-negative int")
    if nodes is not None and nodes >= 2**32:
        raise InputError(f"theory: nodes {nodes} must be below 2^32")
    if oracle_budget is not None and (isinstance(oracle_budget, bool)
                                      or not isinstance(oracle_budget, (int, float, np.integer, np.floating))):
        raise QrrtTypeError("theory: oracle_budget must be a number")
    return json.loads(_qrrt.theory_lattice(float(concentration), float(size),
                                           None if nodes is None else int(nodes), float(q), float(v),
                                           None if oracle_budget is None else float(oracle_budget)))


@checked_call
def cli(args: Sequence[str]) -> int:
    """Run the ``qrrt`` command line in this process (``qrrt.cli(["map", "stats", ...])``);
    its output goes to this process's standard output. Returns its exit status."""
    if isinstance(args, (str, bytes)) or not all(isinstance(a, (str, os.PathLike)) for a in args):
        raise QrrtTypeError("cli takes a list of strings, as sys.argv[1:]")
    return _qrrt.cli_main(["qrrt", *[os.fspath(a) for a in args]])


def _run_cli(words: List[str]) -> None:
    """Run the command line in a child interpreter (Ctrl-C reaches it; its output streams)."""
    proc = subprocess.run([sys.executable, "-m", "qrrt", *words])
    if proc.returncode not in (0, 3):
        raise QrrtError(f"qrrt {' '.join(words[:1])} exited with status {proc.returncode} (its message is above)")


def _read_json(path: str) -> Any:
    """A JSON file a job wrote (an I/O failure as :class:`QrrtIOError`)."""
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise io_error(e, f"cannot read {path}") from None


def _options_words(options: Dict[str, Any]) -> List[str]:
    out: List[str] = []
    for name, value in options.items():
        if isinstance(value, (list, tuple)):
            if not value:
                continue
            out.append("--" + name.replace("_", "-") + "=" + ",".join(str(v) for v in value))
        elif isinstance(value, (bool, np.bool_)):
            out += ["--" + name.replace("_", "-")] if value else []
        elif value is not None:
            out += _word(name, value, True)
    return out


@checked_call
def experiment(out: Optional[str] = None, **options) -> Dict[str, Any]:
    """The paper's experiment, ``qrrt experiment`` with the keywords as its options (lists for
    its comma-separated ones: ``concentrations=[0.5, 0.6]``). It writes ``out`` (a temporary
    folder when ``None``) and returns ``{"dir": out, "run": run.json, "results":
    results.json}``."""
    out = out or tempfile.mkdtemp(prefix="qrrt-experiment-")
    _run_cli(["experiment", f"--out={out}", *_options_words(options)])
    run = _read_json(os.path.join(out, "run.json"))
    results = _read_json(os.path.join(out, "results.json"))
    return {"dir": out, "run": run, "results": results}


@checked_call
def scen(scen_file, out: Optional[str] = None, **options) -> List[Dict[str, Any]]:
    """Every problem of a Moving AI scenario file with each planner, ``qrrt scen`` with the
    keywords as its options (``algo=["rrt-connect", "qrrt-connect"]``, ``runs=3``). It writes
    ``out`` (a temporary folder when ``None``) and returns ``results.json``'s rows."""
    out = out or tempfile.mkdtemp(prefix="qrrt-scen-")
    _run_cli(["scen", os.fspath(scen_file), f"--out={out}", *_options_words(options)])
    return _read_json(os.path.join(out, "results.json"))


@checked_call
def curve(p: Sequence[float], t: Sequence[float]) -> np.ndarray:
    """The closed-loop curve from ``p`` to ``t`` on a plane map (SPEC 2, the paper's system):
    the points ``qrrt plan --svg`` draws a tree edge through, as a ``(K, 2)`` array. Tree edges
    are these curves, not straight lines."""
    a, b = _point(p, 2, "p"), _point(t, 2, "t")
    return np.asarray(_qrrt.lti_curve(a, b), dtype=np.float64).reshape(-1, 2)
