"""qrrt.plan_space with a Python motion checker: paths valid edge by edge, call counting,
exceptions, Ctrl-C, and the GIL."""

import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import qrrt

DISCS = [(0.5, 0.5, 0.22), (0.2, 0.75, 0.12), (0.78, 0.25, 0.12)]


def free(p):
    return all((p[0] - x) ** 2 + (p[1] - y) ** 2 > r * r for x, y, r in DISCS)


def motion_free(a, b, step=0.002):
    n = max(1, int(math.dist(a, b) / step))
    return all(free((a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n)) for i in range(n + 1))


@pytest.mark.parametrize("algo", [a for a in qrrt.SPACE_ALGOS if a != "qrrt"])
def test_paths_are_valid_edge_by_edge(algo):
    calls = {"n": 0}

    def check(a, b):
        calls["n"] += 1
        assert isinstance(a, tuple) and len(a) == 2 and all(isinstance(v, float) for v in a)
        return motion_free(a, b)

    # The anytime planners spend their whole budget improving the path: a small one.
    budget = 3000 if algo.endswith("star") else 200_000
    r = qrrt.plan_space([0, 0], [1, 1], check, [0.05, 0.05], [0.95, 0.95], algo=algo, seed=3,
                        qubits=6, max_oracle_calls=budget)
    assert r.solved, r
    assert r.oracle_calls <= budget
    assert r.motion_checks + r.state_checks == calls["n"]
    assert np.allclose(r.path[0], [0.05, 0.05]) and np.allclose(r.path[-1], [0.95, 0.95])
    for a, b in zip(r.path, r.path[1:]):
        assert motion_free(tuple(a), tuple(b)), (a, b)
    assert r.path_length >= math.dist((0.05, 0.05), (0.95, 0.95)) - 1e-6


def test_space_planners_are_the_registrys():
    assert set(qrrt.SPACE_ALGOS) == {"rrt", "qrrt", "qfps", "rrt-connect", "rrt-star", "qrrt-goal",
                                     "qrrt-connect", "qrrt-star"}
    with pytest.raises(qrrt.InputError, match="lattices only"):
        qrrt.plan_space([0, 0], [1, 1], motion_free, [0.05, 0.05], [0.95, 0.95], algo="pqrrt")


def test_qrrt_connect_reports_its_rounds_by_kind():
    r = qrrt.plan_space([0, 0], [1, 1], motion_free, [0.05, 0.05], [0.95, 0.95], algo="qrrt-connect",
                        seed=7, qubits=6, max_oracle_calls=200_000)
    assert r.solved, r
    assert set(r.rounds) == {"grow_start", "grow_goal", "bridge"}
    # SPEC 6: the two setup checks, every round's calls and one call per direct attempt.
    assert r.oracle_calls == 2 + sum(k["oracle_calls"] for k in r.rounds.values()) + r.direct_attempts
    b = r.rounds["bridge"]
    assert b["oracle_calls"] == 3 * b["iterates"] + b["check_queries"]


@pytest.mark.parametrize("rule", ["exact", "counting", "counting:5", "bbht"])
def test_model_free_rules_plan_valid_paths(rule):
    r = qrrt.plan_space([0, 0], [1, 1], motion_free, [0.05, 0.05], [0.95, 0.95], algo="qrrt-connect",
                        seed=5, qubits=6, rule=rule, max_oracle_calls=500_000)
    assert r.solved, r
    for a, b in zip(r.path[:-1], r.path[1:]):
        assert motion_free(tuple(a), tuple(b))
    if rule.startswith("counting"):
        # Every grow database pays its count first: 2^t - 1 calls at one query an iterate.
        bits = int(rule.split(":")[1]) if ":" in rule else 7
        assert r.oracle_calls >= (2 ** bits - 1)


@pytest.mark.parametrize("rule", ["paper", "reference", "counting:0", "counting:x", "adaptive:1", ""])
def test_rules_that_model_the_plane_are_refused(rule):
    with pytest.raises(qrrt.InputError, match="rule"):
        qrrt.plan_space([0, 0], [1, 1], motion_free, [0.05, 0.05], [0.95, 0.95], algo="qrrt-connect",
                        rule=rule)


def test_same_seed_same_result():
    a = qrrt.plan_space([0, 0], [1, 1], motion_free, [0.05, 0.05], [0.95, 0.95], seed=11, qubits=6)
    b = qrrt.plan_space([0, 0], [1, 1], motion_free, [0.05, 0.05], [0.95, 0.95], seed=11, qubits=6)
    assert a.record == {**b.record, "seconds": a.record["seconds"]}


def test_qrrt_without_goal_grows_a_tree():
    r = qrrt.plan_space([0, 0], [1, 1], motion_free, [0.05, 0.05], None, algo="qrrt", nodes=25, qubits=6)
    assert r.nodes.shape == (25, 2) and r.path is None
    for child, parent in enumerate(r.parents):
        if child:
            assert motion_free(tuple(r.nodes[parent]), tuple(r.nodes[child]))


def test_so2_coordinates_wrap():
    # Only angles with |theta| > 2.5 are valid: from 3.0 to -3.0 a path exists only the short
    # way, across pi. A planner that did not wrap would have to pass theta = 0.
    seen = []

    def short(a, b):
        d = (b - a + math.pi) % (2 * math.pi) - math.pi
        return [a + d * i / 50 for i in range(51)]

    def check(a, b):
        seen.extend([a[1], b[1]])
        return all(abs(math.remainder(t, 2 * math.pi)) > 2.5 for t in short(a[1], b[1]))

    r = qrrt.plan_space([0, -math.pi], [1, math.pi], check, [0.1, 3.0], [0.9, -3.0],
                        so2=[False, True], algo="rrt-connect", seed=2, max_oracle_calls=100_000)
    assert r.solved, r
    assert all(-math.pi <= v < math.pi for v in seen)
    assert all(abs(p[1]) > 2.5 for p in r.path)


def test_callback_exception_propagates():
    class Boom(RuntimeError):
        pass

    n = {"calls": 0}

    def check(a, b):
        n["calls"] += 1
        if n["calls"] == 5:
            raise Boom("the checker failed")
        return True

    with pytest.raises(Boom, match="the checker failed"):
        qrrt.plan_space([0, 0], [1, 1], check, [0.1, 0.1], [0.9, 0.9], algo="rrt", seed=1, range=0.05)
    assert n["calls"] == 5, "the plan stops at the first exception"


@pytest.mark.parametrize("answer", [None, 1, "yes", 0.0, [True]])
def test_callback_non_bool_is_an_error(answer):
    with pytest.raises(qrrt.CallbackError, match="must return a bool"):
        qrrt.plan_space([0, 0], [1, 1], lambda a, b: answer, [0.1, 0.1], [0.9, 0.9], algo="rrt-connect")


def test_numpy_bool_is_a_bool():
    r = qrrt.plan_space([0, 0], [1, 1], lambda a, b: np.bool_(True), [0.1, 0.1], [0.9, 0.9], algo="rrt-connect")
    assert r.solved


def test_invalid_start_is_an_input_error():
    with pytest.raises(qrrt.InputError, match="start"):
        qrrt.plan_space([0, 0], [1, 1], lambda a, b: free(b) and free(a), [0.5, 0.5], [0.9, 0.9])


@pytest.fixture
def ctrl_c():
    """Python's own SIGINT handler for the test: a process started in the background by a
    shell without job control inherits SIGINT ignored, and Python then installs no handler,
    so the Ctrl-C these tests send would be lost and the plan run on."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_ctrl_c_stops_a_callback_plan(ctrl_c):
    def later():
        time.sleep(0.3)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=later, daemon=True).start()
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        # A goal no motion reaches: the plan would run to its budget. The time limit only
        # bounds a missed Ctrl-C: the test then fails after 20 s instead of hanging.
        qrrt.plan_space([0, 0], [1, 1], lambda a, b: (a[0] < 0.5) == (b[0] < 0.5), [0.1, 0.1], [0.9, 0.9],
                        algo="qrrt-connect", max_oracle_calls=10**12, nodes=60000, time_limit=20)
    assert time.perf_counter() - t0 < 5.0


def test_ctrl_c_stops_a_map_plan_within_100_ms(ctrl_c):
    m = qrrt.Map.random(512, 512, 0.25, seed=4)
    fired = {}

    def later():
        time.sleep(0.5)
        fired["t"] = time.perf_counter()
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=later, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        qrrt.plan(m, None, None, algo="qrrt", nodes=60000, qubits=10, rule="adaptive", seed=1)
    late = time.perf_counter() - fired["t"]
    assert late < 0.1, f"the plan ended {late * 1000:.0f} ms after Ctrl-C"


def test_the_gil_is_released_while_a_map_plan_runs():
    m = qrrt.Map.random(256, 256, 0.25, seed=5)
    ticks = {"n": 0}
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks["n"] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.perf_counter()
    qrrt.plan(m, None, None, algo="qrrt", nodes=3000, qubits=9, seed=2)
    took = time.perf_counter() - t0
    done.set()
    t.join()
    assert took > 0.2, f"the plan took {took:.3f} s: too short to tell"
    # A held GIL would leave the counter near 0 (it only runs at the plan's end).
    assert ticks["n"] > took * 1000 * 0.3, (ticks, took)
