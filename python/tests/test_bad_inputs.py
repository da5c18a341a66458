"""The Python section of tests/bad-inputs.txt (its ``PY | EXCEPTION | FRAGMENT | EXPRESSION``
lines): each expression raises that qrrt exception with a one-line message holding the
fragment, within 5 s."""

import pathlib
import time

import numpy as np
import pytest

import qrrt

TABLE = pathlib.Path(__file__).resolve().parents[2] / "tests" / "bad-inputs.txt"


def cases():
    out = []
    for n, line in enumerate(TABLE.read_text().splitlines(), 1):
        if line.startswith("PY |"):
            _, exc, fragment, expr = (p.strip() for p in line.split(" | ", 3))
            out.append(pytest.param(exc, fragment, expr, id=f"line{n}"))
    return out


def ok(a, b):
    return True


def test_the_table_has_a_python_section():
    assert len(cases()) >= 10


@pytest.mark.parametrize("exc,fragment,expr", cases())
def test_bad_input(exc, fragment, expr):
    cls = getattr(qrrt, exc)
    t0 = time.perf_counter()
    with pytest.raises(cls) as e:
        eval(expr, {"np": np, "qrrt": qrrt, "ok": ok})
    assert time.perf_counter() - t0 < 5.0
    msg = str(e.value)
    assert fragment in msg and "\n" not in msg, msg
    assert isinstance(e.value, qrrt.QrrtError)
