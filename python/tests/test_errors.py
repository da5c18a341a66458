"""Bad inputs, tried by Hypothesis: every one gets a qrrt exception with a clear message,
never a crash or a foreign exception."""

import math
import os
import tempfile

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import qrrt

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
MAP = qrrt.Map.from_array(np.zeros((16, 16), bool))

junk = st.one_of(
    st.none(), st.booleans(), st.integers(-2**70, 2**70), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12), st.binary(max_size=8), st.lists(st.integers(), max_size=3),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2), st.just(object()),
    st.complex_numbers(allow_nan=True),
)


def expect_qrrt_error(f, *a, **kw):
    """Call f; it must succeed or raise a QrrtError whose message is one non-empty line."""
    try:
        return f(*a, **kw)
    except qrrt.QrrtError as e:
        msg = str(e)
        assert msg and "\n" not in msg, repr(msg)
        assert "panicked" not in msg
        return e


@SETTINGS
@given(st.sampled_from(["float32", "float64", "complex64", "object", "U3", "datetime64[s]"]),
       st.integers(1, 6), st.integers(1, 6))
def test_wrong_map_dtypes(dtype, h, w):
    a = np.zeros((h, w)).astype(dtype) if dtype != "object" else np.full((h, w), None)
    with pytest.raises(qrrt.QrrtTypeError, match="bool or integer"):
        qrrt.Map.from_array(a)


def test_nan_map_is_refused():
    a = np.full((4, 4), np.nan)
    with pytest.raises(qrrt.QrrtTypeError):
        qrrt.Map.from_array(a)


@pytest.mark.parametrize("shape", [(0,), (0, 5), (5, 0), (0, 0, 3), (3,), (2, 2, 2, 2)])
def test_empty_or_wrong_rank_arrays(shape):
    with pytest.raises(qrrt.MapError):
        qrrt.Map.from_array(np.zeros(shape, bool))


@SETTINGS
@given(st.integers(1, 20), st.integers(1, 20), st.integers(1, 3), st.integers(0, 2**32 - 1))
def test_non_contiguous_arrays_are_taken(h, w, step, seed):
    rng = np.random.default_rng(seed)
    big = rng.random((h * step, w * step)) < 0.4
    view = big[::step, ::step]
    assert (qrrt.Map.from_array(view).to_array() == view).all()
    assert (qrrt.Map.from_array(view.T.copy().T).to_array() == view).all()


@SETTINGS
@given(junk)
def test_map_from_junk(x):
    expect_qrrt_error(qrrt.Map.from_array, x)


@SETTINGS
@given(junk)
def test_map_load_junk(x):
    assert isinstance(expect_qrrt_error(qrrt.Map.load, x), qrrt.QrrtError)


def test_bad_map_file_names_its_line(tmp_path):
    p = tmp_path / "bad.map"
    p.write_text("type octile\nheight 2\nwidth 2\nmap\n..\n.X?\n")
    with pytest.raises(qrrt.MapError) as e:
        qrrt.Map.load(p)
    assert "bad.map" in str(e.value)


@SETTINGS
@given(st.one_of(junk, st.tuples(st.floats(allow_nan=True, allow_infinity=True), st.floats(allow_nan=True, allow_infinity=True)),
                 st.lists(st.floats(-5, 25), min_size=0, max_size=4)))
def test_plan_start_junk(start):
    expect_qrrt_error(qrrt.plan, MAP, start, (8.5, 8.5), algo="rrt-connect", nodes=200)


@pytest.mark.parametrize("start", [(-1.0, 2.0), (16.0, 3.0), (3.0, 1e9), (math.nan, 1.0), (math.inf, 2.0)])
def test_plan_start_outside(start):
    with pytest.raises(qrrt.InputError):
        qrrt.plan(MAP, start, (8.5, 8.5), algo="rrt-connect")


def test_plan_start_in_an_obstacle():
    a = np.zeros((8, 8), bool)
    a[2, 3] = True
    with pytest.raises(qrrt.InputError, match="blocked|obstacle"):
        qrrt.plan(qrrt.Map.from_array(a), (3.5, 2.5), (6.5, 6.5), algo="rrt-connect")


OPTIONS = sorted(n.replace("-", "_") for n, _ in qrrt._qrrt.plan_options()
                 if n not in ("map", "random", "dim", "json", "start", "goal", "algo", "seed"))


SCRATCH = tempfile.mkdtemp(prefix="qrrt-junk-")


@SETTINGS
@given(st.sampled_from(OPTIONS), junk)
def test_every_option_with_junk(name, value):
    # An output option (--svg) given a junk name writes that file: in a scratch folder.
    here = os.getcwd()
    os.chdir(SCRATCH)
    try:
        expect_qrrt_error(qrrt.plan, MAP, (1.5, 1.5), (12.5, 12.5), algo="qrrt-connect",
                          **{name: value, "max_oracle_calls": 2000} if name != "max_oracle_calls" else {name: value})
    finally:
        os.chdir(here)


@SETTINGS
@given(junk, junk)
def test_algo_and_seed_junk(algo, seed):
    expect_qrrt_error(qrrt.plan, MAP, (1.5, 1.5), (12.5, 12.5), algo=algo, seed=seed)


def test_unknown_option_is_a_type_error():
    with pytest.raises(qrrt.QrrtTypeError, match="unexpected keyword argument 'bogus'"):
        qrrt.plan(MAP, (1.5, 1.5), (12.5, 12.5), bogus=3)


@SETTINGS
@given(junk, junk, junk)
def test_plan_space_junk(lower, start, goal):
    expect_qrrt_error(qrrt.plan_space, lower, [1, 1], lambda a, b: True, start, goal, max_oracle_calls=500)


@SETTINGS
@given(st.sampled_from(["seed", "nodes", "qubits", "range", "goal_bias", "max_oracle_calls",
                        "time_limit", "rule", "algo", "so2", "check_state"]), junk)
def test_plan_space_option_junk(name, value):
    kw = {"max_oracle_calls": 500, name: value} if name != "max_oracle_calls" else {name: value}
    expect_qrrt_error(qrrt.plan_space, [0, 0], [1, 1], lambda a, b: True, [0.1, 0.1], [0.9, 0.9], **kw)


@SETTINGS
@given(junk)
def test_callback_returning_junk(answer):
    r = expect_qrrt_error(qrrt.plan_space, [0, 0], [1, 1], lambda a, b: answer, [0.1, 0.1], [0.9, 0.9],
                          algo="rrt-connect", max_oracle_calls=200)
    if not isinstance(answer, (bool, np.bool_)):
        assert isinstance(r, qrrt.CallbackError)


def test_not_callable_checker():
    with pytest.raises(qrrt.QrrtTypeError, match="callable"):
        qrrt.plan_space([0, 0], [1, 1], 42, [0.1, 0.1], [0.9, 0.9])


def test_callback_with_wrong_arity_propagates_type_error():
    with pytest.raises(TypeError):
        qrrt.plan_space([0, 0], [1, 1], lambda a: True, [0.1, 0.1], [0.9, 0.9])


def test_a_panic_becomes_internal_error():
    with pytest.raises(qrrt.InternalError, match="Rust panic"):
        qrrt._qrrt._panic_for_test()
    # The interpreter is still fine afterwards.
    assert qrrt.plan(MAP, (1.5, 1.5), (12.5, 12.5), algo="rrt-connect", nodes=500).complete


@SETTINGS
@given(junk, junk)
def test_reach_junk(p, t):
    expect_qrrt_error(qrrt.reach, MAP, p, t)


@SETTINGS
@given(junk, junk, junk)
def test_random_map_junk(w, h, r):
    expect_qrrt_error(qrrt.Map.random, w, h, r)


@SETTINGS
@given(junk, junk)
def test_theory_junk(q, m):
    expect_qrrt_error(qrrt.theory, qubits=q, marked=m)
