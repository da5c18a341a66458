"""Inputs as users break them: sizes checked before a copy or a read, values that are finite
in f64 but not in the kernel's f32, one exception family, time limits inside a round,
pickling, and a path that ends exactly where the user said."""

import math
import os
import pickle
import resource
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import qrrt

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def wall(a, b):
    """A wall at x in [0.45, 0.55] with a gap above y = 0.8 (a motion is checked at its ends
    and at 64 points between)."""
    for i in range(65):
        t = i / 64
        x, y = a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])
        if 0.45 < x < 0.55 and y < 0.8:
            return False
    return True


def peak_mb(code: str) -> tuple:
    """Run ``code`` in a fresh interpreter; its last line of output and its peak RSS in MB."""
    p = subprocess.run([sys.executable, "-c", code + "\nimport resource\n"
                        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024)"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    lines = p.stdout.strip().splitlines()
    return lines[-2], int(lines[-1])


@pytest.mark.parametrize("shape", [(20000, 20000), (1000, 1000, 1000), (100000, 100000)])
def test_from_array_refuses_a_huge_view_before_copying_it(shape):
    code = f"""
import numpy as np, qrrt
base = __import__("resource").getrusage(__import__("resource").RUSAGE_SELF).ru_maxrss // 1024
try:
    qrrt.Map.from_array(np.broadcast_to(np.False_, {shape!r}))
    print("accepted")
except qrrt.MapError as e:
    print("refused", base)
"""
    line, peak = peak_mb(code)
    word, base = line.split()
    assert word == "refused"
    assert peak - int(base) < 300, f"{peak - int(base)} MB to refuse {shape}"


def test_load_reads_no_further_than_the_header_declares(tmp_path):
    nul = tmp_path / "nul.map"
    with open(nul, "wb") as f:
        f.truncate(200 * 1024 * 1024)  # a sparse 200 MB file of NUL bytes
    for path in ("/dev/zero", str(nul)):
        if not os.path.exists(path):
            continue
        code = f"""
import qrrt
try:
    qrrt.Map.load({path!r}); print("accepted")
except qrrt.MapError as e:
    print("refused")
"""
        line, peak = peak_mb(code)
        assert line == "refused"
        assert peak < 300, f"{peak} MB to refuse {path}"
    # A header followed by more rows than it declares is refused, not read to its end.
    long = tmp_path / "long.map"
    with open(long, "w") as f:
        f.write("type octile\nheight 2\nwidth 2\nmap\n..\n..\n" + "\n" * 300_000)
    with pytest.raises(qrrt.MapError, match="longer than its header declares"):
        qrrt.Map.load(long)


def test_io_failures_are_qrrt_errors_and_os_errors(tmp_path):
    m = qrrt.Map.random(8, 8, 0.2)
    with pytest.raises(qrrt.QrrtIOError) as e:
        m.save(tmp_path / "missing" / "x.map")
    assert isinstance(e.value, OSError) and isinstance(e.value, qrrt.QrrtError)
    assert e.value.errno == 2
    with pytest.raises(qrrt.MapIOError) as e:
        qrrt.Map.load(tmp_path / "absent.map")
    assert isinstance(e.value, OSError) and isinstance(e.value, qrrt.MapError)


@pytest.mark.parametrize("call", [
    lambda: qrrt.plan_space([0, 0], [1, 1], wall, [0.1, 0.1], [0.9, 0.9], bogus=1),
    lambda: qrrt.theory(10, 3),
    lambda: qrrt.plan(np.zeros((4, 4), bool), map=1),
    lambda: qrrt.curve((0, 0)),
    lambda: qrrt.Map.random(8, 8, 0.1, colour=1),
    lambda: qrrt.reach(np.zeros((4, 4), bool), (1, 1), (2, 2), 3),
])
def test_a_call_that_does_not_bind_is_a_qrrt_type_error(call):
    with pytest.raises(qrrt.QrrtTypeError) as e:
        call()
    assert isinstance(e.value, TypeError) and "\n" not in str(e.value)


def test_a_type_error_inside_a_callback_propagates_unchanged():
    def bad(a, b):
        raise TypeError("mine")

    with pytest.raises(TypeError, match="mine") as e:
        qrrt.plan_space([0, 0], [1, 1], bad, [0.1, 0.1], [0.9, 0.9])
    assert not isinstance(e.value, qrrt.QrrtError)


@SETTINGS
@given(st.floats(3.5e38, 1e308), st.integers(0, 1), st.sampled_from([-1.0, 1.0]))
def test_bounds_beyond_f32_are_refused(big, which, sign):
    lower, upper = [0.0, 0.0], [1.0, 1.0]
    (lower if sign < 0 else upper)[which] = sign * big
    with pytest.raises(qrrt.InputError, match="not finite"):
        qrrt.plan_space(lower, upper, wall, [0.5, 0.5], [0.6, 0.6])


@SETTINGS
@given(st.floats(1.8e38, 3.4e38))
def test_a_box_whose_diagonal_overflows_is_refused(half):
    with pytest.raises(qrrt.InputError, match="diagonal"):
        qrrt.plan_space([-half, 0.0], [half, 1.0], wall, [0.0, 0.5], [1.0, 0.5])


@SETTINGS
@given(st.floats(3.5e38, 1e308) | st.floats(-1e308, -3.5e38), st.integers(0, 3))
def test_curve_refuses_ends_beyond_f32(v, which):
    ends = [0.0, 0.0, 1.0, 1.0]
    ends[which] = v
    with pytest.raises(qrrt.InputError, match="not finite"):
        qrrt.curve(ends[:2], ends[2:])


def test_a_slow_checker_ends_within_the_time_limit_plus_one_call():
    calls = []

    def slow(a, b):
        calls.append(time.perf_counter())
        time.sleep(0.05)
        return wall(a, b)

    t0 = time.perf_counter()
    r = qrrt.plan_space([0, 0], [1, 1], slow, [0.1, 0.1], [0.9, 0.1], algo="qrrt-connect", qubits=9,
                        time_limit=0.5)
    took = time.perf_counter() - t0
    assert r.status == "time_limit"
    assert took < 0.5 + 0.05 + 0.2, f"{took:.2f} s for a 0.5 s limit with 50 ms calls"
    assert r.motion_checks + r.state_checks == len(calls) and r.oracle_calls > 0


def test_time_limit_and_call_budget_end_differently():
    r = qrrt.plan_space([0, 0], [1, 1], wall, [0.1, 0.1], [0.9, 0.1], algo="qrrt-goal",
                        goal_bias=1.0, time_limit=0.3)
    assert r.status == "time_limit" and r.oracle_calls > 0
    r = qrrt.plan_space([0, 0], [1, 1], wall, [0.1, 0.1], [0.9, 0.1], algo="qrrt-goal",
                        goal_bias=1.0, max_oracle_calls=300)
    assert r.status == "budget_exhausted"


def test_stop_ends_the_plan_between_two_checks_and_keeps_its_counts():
    asked = [0]
    checks = [0]

    def stop():
        asked[0] += 1
        return asked[0] > 50

    def counted(a, b):
        checks[0] += 1
        return wall(a, b)

    r = qrrt.plan_space([0, 0], [1, 1], counted, [0.1, 0.1], [0.9, 0.1], algo="qrrt-connect", stop=stop)
    assert r.status == "stopped"
    assert r.motion_checks + r.state_checks == checks[0] <= 50
    with pytest.raises(qrrt.QrrtTypeError):
        qrrt.plan_space([0, 0], [1, 1], wall, [0.1, 0.1], [0.9, 0.1], stop=3)


@pytest.mark.parametrize("algo", ["rrt-connect", "qrrt-connect", "qrrt-goal", "rrt"])
def test_a_path_ends_exactly_at_the_start_and_goal_given(algo):
    start, goal = [0.1 + 1e-9, 0.2 - 3e-10], [0.7 + 1e-10, 0.9 + 1e-9]
    asked = set()

    def check(a, b):
        asked.add(a)
        asked.add(b)
        return wall(a, b)

    r = qrrt.plan_space([0, 0], [1, 1], check, start, goal, algo=algo, seed=3)
    assert r.solved, r
    assert r.path[0].tolist() == start and r.path[-1].tolist() == goal
    assert r.nodes[0].tolist() == start
    # The checks were asked of the user's own states, not of their f32 roundings.
    assert tuple(start) in asked and tuple(goal) in asked
    rounded = tuple(float(np.float32(v)) for v in start)
    assert rounded not in asked


def test_a_map_pickles_and_plans_the_same():
    m = qrrt.Map.random(40, 30, 0.3, seed=5)
    back = pickle.loads(pickle.dumps(m))
    assert back.dims == m.dims and back.name == m.name
    assert (back.to_array() == m.to_array()).all()
    assert qrrt.plan(back, algo="rrt", seed=2).json == qrrt.plan(m, algo="rrt", seed=2).json
    cube = np.zeros((3, 4, 5), bool)
    cube[1, 2, 3] = True
    v = pickle.loads(pickle.dumps(qrrt.Map.from_array(cube)))
    assert (v.to_array() == cube).all()


def test_a_map_goes_to_a_process_pool_and_back():
    import multiprocessing as mp

    m = qrrt.Map.random(24, 24, 0.2, seed=7)
    with mp.get_context("spawn").Pool(1) as pool:
        shares = pool.map(_share, [m, m])
    assert shares == [m.blocked_share] * 2


def _share(m):
    return m.blocked_share
