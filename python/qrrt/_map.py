"""qrrt.Map: a plane lattice or a 3-D voxel map."""

from __future__ import annotations

import os
from typing import Optional, Sequence, Union

import numpy as np

from . import _qrrt
from ._errors import InputError, MapError, QrrtTypeError, checked_call, io_error

PathLike = Union[str, "os.PathLike[str]"]


class Map:
    """A map the planners run on: a plane lattice (SPEC 1, a Moving AI ``.map``) or a 3-D
    voxel map (SPEC 7, a Moving AI ``.3dmap``).

    Make one with :meth:`load`, :meth:`from_array` or :meth:`random`. Arrays are indexed
    ``a[y, x]`` (``a[z, y, x]`` in 3-D), so row ``y`` of the array is row ``y`` of the map;
    ``True`` (or nonzero) is blocked. Points are ``(x, y)`` in cells, a cell's centre at
    ``(x + 0.5, y + 0.5)``.
    """

    __slots__ = ("_native",)

    def __init__(self, native: "_qrrt.NativeMap"):
        if not isinstance(native, _qrrt.NativeMap):
            raise QrrtTypeError("make a Map with Map.load, Map.from_array or Map.random")
        self._native = native

    @classmethod
    @checked_call
    def load(cls, path: PathLike) -> "Map":
        """Read a ``.map`` file, or a ``.3dmap`` file (by its extension), no further than its
        header declares (``/dev/zero`` is refused after 64 KiB). A file that cannot be opened
        raises :class:`MapIOError` (also an ``OSError``), a malformed one
        :class:`MapError`."""
        if not isinstance(path, (str, os.PathLike)):
            raise QrrtTypeError(f"Map.load takes a path, not {type(path).__name__}")
        return cls(_qrrt.NativeMap.load(os.fspath(path)))

    @classmethod
    @checked_call
    def from_array(cls, a) -> "Map":
        """A map from a 2-D (``a[y, x]``) or 3-D (``a[z, y, x]``) boolean or integer array;
        ``True`` or nonzero is blocked. Any memory layout is taken (it is copied, once its
        shape is known to fit: a broadcast view or a memmap too large for the host is refused
        before any copy)."""
        if isinstance(a, Map):
            return a
        try:
            arr = np.asarray(a)
        except Exception as e:  # an object numpy cannot make an array of
            raise QrrtTypeError(f"Map.from_array takes an array, not {type(a).__name__}: {e}") from None
        if arr.dtype == object or not (arr.dtype == np.bool_ or np.issubdtype(arr.dtype, np.integer)):
            raise QrrtTypeError(
                f"a map array must be bool or integer (True or nonzero = blocked), not {arr.dtype}"
            )
        if arr.ndim not in (2, 3):
            raise MapError(f"a map array is 2-D (a[y, x]) or 3-D (a[z, y, x]), not {arr.ndim}-D")
        if arr.size == 0:
            raise MapError(f"an array of shape {arr.shape} has no cell")
        dims = [int(s) for s in reversed(arr.shape)]
        refused = _qrrt.NativeMap.dims_refused(dims)
        if refused is not None:
            raise MapError(refused)
        cells = (arr != 0).view(np.uint8)
        return cls(_qrrt.NativeMap.from_cells(dims, cells.tobytes()))

    @classmethod
    @checked_call
    def random(cls, width: int, height: int, r: float, seed: int = 1, generator: str = "exact") -> "Map":
        """A random ``width x height`` lattice of concentration ``r`` (SPEC 1's generators:
        ``"exact"``, ``"bernoulli"`` or ``"authors"``), drawn from ``seed`` as
        ``qrrt map random`` draws it."""
        for name, v in (("width", width), ("height", height), ("seed", seed)):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
                raise QrrtTypeError(f"Map.random: {name} must be an int, not {type(v).__name__}")
        if isinstance(r, bool) or not isinstance(r, (int, float, np.integer, np.floating)):
            raise QrrtTypeError(f"Map.random: r must be a number, not {type(r).__name__}")
        if not isinstance(generator, str):
            raise QrrtTypeError(f"Map.random: generator must be a str, not {type(generator).__name__}")
        if not (0 <= seed < 2**64):
            raise InputError(f"Map.random: seed {seed} must be in [0, 2^64)")
        if not (0 < width < 2**32 and 0 < height < 2**32):
            raise InputError(f"Map.random: a {width} x {height} map: each side must be at least 1")
        if not np.isfinite(r):
            raise InputError(f"Map.random: r = {r} is not a number in [0, 1]")
        return cls(_qrrt.NativeMap.random(int(width), int(height), float(r), int(seed), generator))

    @property
    def dims(self) -> tuple:
        """The sides as ``(width, height)`` or ``(x, y, z)``."""
        return tuple(self._native.dims)

    @property
    def shape(self) -> tuple:
        """The numpy shape of :meth:`to_array`: ``(height, width)`` or ``(z, y, x)``."""
        return tuple(reversed(self._native.dims))

    @property
    def dim(self) -> int:
        """2 for a plane lattice, 3 for a voxel map."""
        return len(self._native.dims)

    @property
    def width(self) -> int:
        """Cells along x."""
        return self._native.dims[0]

    @property
    def height(self) -> int:
        """Cells along y."""
        return self._native.dims[1]

    @property
    def name(self) -> str:
        """The file it came from, or what made it."""
        return self._native.name

    @property
    def blocked_share(self) -> float:
        """The share of blocked cells (the map's concentration ``r``)."""
        return self._native.blocked_count() / int(np.prod(self.dims))

    def to_array(self) -> np.ndarray:
        """The map as a boolean array (``True`` = blocked), ``a[y, x]`` or ``a[z, y, x]``."""
        return np.frombuffer(self._native.cells(), dtype=np.uint8).reshape(self.shape).astype(bool)

    @checked_call
    def is_free(self, point: Sequence[float]) -> bool:
        """Whether a point (``(x, y)`` or ``(x, y, z)``, in cells) lies in a free cell."""
        p = _point(point, self.dim, "point")
        return self._native.point_is_free(list(p))

    @checked_call
    def save(self, path: PathLike) -> None:
        """Write the map as a ``.map`` file (``.3dmap`` for a voxel map). A file that cannot
        be written raises :class:`QrrtIOError` (also an ``OSError``)."""
        if not isinstance(path, (str, os.PathLike)):
            raise QrrtTypeError(f"Map.save takes a path, not {type(path).__name__}")
        text = self._native.to_text()
        try:
            with open(os.fspath(path), "w", encoding="ascii") as f:
                f.write(text)
        except OSError as e:
            raise io_error(e, f"cannot write map {os.fspath(path)!s}") from None

    def __reduce__(self):
        """Pickle as the sides, the cells (a bit each) and the name: a ``Map`` goes to
        multiprocessing workers and back unchanged."""
        bits = np.packbits(np.frombuffer(self._native.cells(), dtype=np.uint8)).tobytes()
        return (_restore, (list(self._native.dims), bits, self.name))

    def __repr__(self) -> str:
        sides = " x ".join(str(d) for d in self.dims)
        return f"Map({sides}, blocked share {self.blocked_share:.3f}, {self.name})"


def _restore(dims: list, bits: bytes, name: str) -> Map:
    """A pickled :class:`Map` (``Map.__reduce__``)."""
    count = int(np.prod(dims))
    cells = np.unpackbits(np.frombuffer(bits, dtype=np.uint8), count=count)
    return Map(_qrrt.NativeMap.from_cells([int(d) for d in dims], cells.tobytes(), str(name)))


def _reals(name: str, v, n: Optional[int] = None) -> list:
    """A one-dimensional sequence of finite real numbers (``n`` of them when given) as a list
    of floats, or a qrrt exception that says what is wrong."""
    if isinstance(v, (str, bytes)) or v is None:
        raise QrrtTypeError(f"{name} must be a sequence of numbers, not {type(v).__name__}")
    try:
        a = np.asarray(v)
    except Exception:
        raise QrrtTypeError(f"{name} must be a sequence of numbers") from None
    if a.dtype == object or a.dtype == np.bool_ or not np.issubdtype(a.dtype, np.number) or np.iscomplexobj(a):
        raise QrrtTypeError(f"{name} must hold real numbers, not {a.dtype}")
    if a.ndim != 1:
        raise InputError(f"{name} must be one-dimensional, got shape {a.shape}")
    if n is not None and a.shape[0] != n:
        raise InputError(f"{name} has {a.shape[0]} coordinates, {n} are needed")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{name} {a.tolist()} has a value that is not finite")
    return [float(x) for x in a]


def _point(p, dim: int, what: str) -> tuple:
    """A point of ``dim`` finite coordinates, or a clear exception."""
    return tuple(_reals(what, p, dim))


def as_map(m) -> Map:
    """A :class:`Map` from a Map, a path or an array."""
    if isinstance(m, Map):
        return m
    if isinstance(m, (str, os.PathLike)):
        return Map.load(m)
    if isinstance(m, np.ndarray):
        return Map.from_array(m)
    raise QrrtTypeError(f"a map is a qrrt.Map, a path or a numpy array, not {type(m).__name__}")
