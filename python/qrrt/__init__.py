"""qrrt: quantum search approaches to sampling-based motion planning (Lathrop, Boardman,
Martinez, IEEE Access 2023), from Python.

* :class:`Map`: a lattice from a ``.map``/``.3dmap`` file, a numpy array or at random;
* :func:`plan`: any of qrrt's planners on a map, as ``qrrt plan --json`` runs it;
* :func:`plan_space`: the planners on a box of R^d with your own motion checker;
* :func:`reach`: the LTI reachability oracle; :func:`curve`: its curves; :func:`theory`: the
  paper's formulas;
* :func:`experiment`, :func:`scen`, :func:`cli`: the command line's jobs;
* :mod:`qrrt.ompl`: the quantum planners as OMPL planners.

Every exception raised is a :class:`QrrtError`.
"""

from ._errors import (CallbackError, InputError, InternalError, MapError, MapIOError, PlanError,
                      QrrtError, QrrtIOError, QrrtTypeError)
from ._map import Map
from ._plan import PlanResult, cli, curve, experiment, plan, reach, scen, theory
from ._space import SPACE_ALGOS, SpaceResult, plan_space
from . import _qrrt

__version__ = _qrrt.VERSION

__all__ = [
    "Map", "plan", "PlanResult", "curve", "plan_space", "SpaceResult", "SPACE_ALGOS", "reach", "theory",
    "cli", "experiment", "scen", "QrrtError", "InputError", "MapError", "MapIOError", "QrrtIOError",
    "QrrtTypeError",
    "PlanError", "CallbackError", "InternalError", "__version__",
]
