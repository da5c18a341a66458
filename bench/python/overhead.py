"""The Python layer's cost, measured (issue 37's targets):

1. A plan on den520d through `qrrt.plan` against the same plan through `qrrt plan`'s library
   path in Rust (`_qrrt.bench_library_plan`: `cli::plan::outcome` on the same loaded map),
   interleaved (the order alternating), medians of REPS runs each.
2. `qrrt.plan_space` with a Python `check_motion` that answers True against the same plan
   with the checker answered in Rust (`free=True`; the two build the same tree): the extra
   time per call, less the callable's own cost (the same callable called from a Python loop
   with the same argument types).

    python overhead.py DEN520D_MAP [REPS]

Prints one JSON object.
"""
import json
import statistics
import sys
import time

import qrrt
from qrrt import _plan


def largest_pair(m):
    sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2] / "python" / "tests"))
    from conftest import far_pair

    return far_pair(m)


def plan_overhead(path, reps):
    m = qrrt.Map.load(path)
    s, g = largest_pair(m)
    out = {}
    for algo in ("qrrt-connect", "rrt-connect"):
        opts = {"nodes": 16384}
        words = _plan._words(m, s, g, algo, 1, opts)
        py, lib = [], []
        for i in range(reps):
            # The order alternates, so that neither side always runs on a warmer cache.
            if i % 2:
                lib += qrrt._qrrt.bench_library_plan(m._native, words, 1)
            t = time.perf_counter()
            r = qrrt.plan(m, s, g, algo=algo, seed=1, **opts)
            py.append(time.perf_counter() - t)
            if not i % 2:
                lib += qrrt._qrrt.bench_library_plan(m._native, words, 1)
        out[algo] = {"python_s": statistics.median(py), "library_s": statistics.median(lib),
                     "ratio": statistics.median(py) / statistics.median(lib), "status": r.status,
                     "oracle_calls": r.oracle_calls, "nodes": r.node_count, "reps": reps,
                     "start": s, "goal": g}
    return out


def callback_overhead(reps):
    def yes(a, b):
        return True

    kw = dict(algo="qrrt", nodes=1500, qubits=9, seed=3)
    native, python, calls = [], [], None
    for _ in range(reps):
        t = time.perf_counter()
        f = qrrt._qrrt.plan_space([0, 0], [1, 1], [False, False], yes, None, [0.5, 0.5], None, "qrrt", 3, 1500,
                                  9, None, None, 10**12, None, "adaptive", free=True)
        native.append(time.perf_counter() - t)
        t = time.perf_counter()
        r = qrrt.plan_space([0, 0], [1, 1], yes, [0.5, 0.5], None, **kw)
        python.append(time.perf_counter() - t)
        calls = r.motion_checks + r.state_checks
    assert f["nodes"] == r.record["nodes"], "the native and the Python checker must build one tree"
    a, b = (0.25, 0.75), (0.5, 0.125)
    n = 1_000_000
    t = time.perf_counter()
    for _ in range(n):
        yes(a, b)
    loop_call = (time.perf_counter() - t) / n
    t = time.perf_counter()
    for _ in range(n):
        pass
    loop_empty = (time.perf_counter() - t) / n
    callable_cost = loop_call - loop_empty
    extra = (statistics.median(python) - statistics.median(native)) / calls
    return {"calls": calls, "native_s": statistics.median(native), "python_s": statistics.median(python),
            "extra_per_call_us": extra * 1e6, "callable_own_us": callable_cost * 1e6,
            "overhead_per_call_us": (extra - callable_cost) * 1e6, "reps": reps}


def main():
    path = sys.argv[1]
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    print(json.dumps({"plan": plan_overhead(path, reps), "callback": callback_overhead(reps)}, indent=1))


if __name__ == "__main__":
    main()
