"""The exceptions qrrt raises. Every one is a :class:`QrrtError`.

* :class:`InputError` (also a ``ValueError``): a bad value: an option, a point, a bound.
* :class:`MapError` (an :class:`InputError`): a map file or array that cannot be read.
* :class:`QrrtTypeError` (also a ``TypeError``): an argument of the wrong type, or an
  unknown option.
* :class:`PlanError`: the planner failed while it ran (not a budget running out: that is a
  result, ``status == "budget_exhausted"``).
* :class:`CallbackError`: a user's ``check_motion`` or ``check_state`` returned something
  other than a bool. (An exception the callback raises propagates as it is.)
* :class:`InternalError`: a bug in qrrt (a Rust panic, caught at the boundary).
"""


class QrrtError(Exception):
    """The base of every exception qrrt raises."""


class InputError(QrrtError, ValueError):
    """A bad input value: an option, a point, a bound, a map."""


class MapError(InputError):
    """A map file or array that cannot be read."""


class QrrtTypeError(QrrtError, TypeError):
    """An argument of the wrong type, or an option the function does not take."""


class PlanError(QrrtError):
    """The planner failed while it ran."""


class CallbackError(QrrtError):
    """A user's callback answered something other than a bool."""


class InternalError(QrrtError):
    """A bug in qrrt: a Rust panic caught at the boundary. Please report it."""
