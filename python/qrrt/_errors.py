"""The exceptions qrrt raises. Every one is a :class:`QrrtError`.

* :class:`InputError` (also a ``ValueError``): a bad value: an option, a point, a bound.
* :class:`MapError` (an :class:`InputError`): a map file or array that cannot be read;
  :class:`MapIOError` (a :class:`MapError` and a :class:`QrrtIOError`): a map file that
  cannot be opened or read.
* :class:`QrrtIOError` (also an ``OSError``): a file qrrt cannot read or write.
* :class:`QrrtTypeError` (also a ``TypeError``): an argument of the wrong type, an unknown
  keyword, or a call with the wrong arguments.
* :class:`PlanError`: the planner failed while it ran (not a budget running out: that is a
  result, ``status == "budget_exhausted"``).
* :class:`CallbackError`: a user's ``check_motion`` or ``check_state`` returned something
  other than a bool. (An exception the callback raises propagates as it is.)
* :class:`InternalError`: a bug in qrrt (a Rust panic, caught at the boundary).
"""

import functools
from typing import Any, Callable, TypeVar

F = TypeVar("F", bound=Callable[..., Any])


class QrrtError(Exception):
    """The base of every exception qrrt raises."""


class InputError(QrrtError, ValueError):
    """A bad input value: an option, a point, a bound, a map."""


class MapError(InputError):
    """A map file or array that cannot be read."""


class QrrtIOError(QrrtError, OSError):
    """A file qrrt cannot read or write (a missing folder, a full disk, no permission)."""


class MapIOError(MapError, QrrtIOError):
    """A map file that cannot be opened or read."""


class QrrtTypeError(QrrtError, TypeError):
    """An argument of the wrong type, or an option the function does not take."""


class PlanError(QrrtError):
    """The planner failed while it ran."""


class CallbackError(QrrtError):
    """A user's callback answered something other than a bool."""


class InternalError(QrrtError):
    """A bug in qrrt: a Rust panic caught at the boundary. Please report it."""


def checked_call(f: F) -> F:
    """``f`` with a call that does not fit its signature (an unknown keyword, a positional
    argument to a keyword-only parameter, one given twice) raised as :class:`QrrtTypeError`
    instead of Python's plain ``TypeError``. A ``TypeError`` raised inside ``f`` (or by a
    user's callback) passes unchanged."""

    @functools.wraps(f)
    def call(*args: Any, **kwargs: Any) -> Any:
        try:
            return f(*args, **kwargs)
        except TypeError as e:
            # Raised by the call itself (the arguments did not bind): no frame of f below.
            tb = e.__traceback__
            if isinstance(e, QrrtError) or tb is None or tb.tb_next is not None:
                raise
            raise QrrtTypeError(str(e)) from None

    return call  # type: ignore[return-value]


def io_error(e: OSError, what: str) -> QrrtIOError:
    """A :class:`QrrtIOError` for ``e`` that says ``what`` failed, its ``errno`` kept:
    ``[Errno 2] cannot write map x/y.map: No such file or directory``."""
    if e.errno is None:
        return QrrtIOError(f"{what}: {e}")
    return QrrtIOError(e.errno, f"{what}: {e.strerror}")
