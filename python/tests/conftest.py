"""Shared fixtures of the Python package's tests: the repository, the `qrrt` binary to
compare with, and the shared real maps (tests that need them skip without them)."""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SHARED_MAPS = REPO.parent / "shared" / "maps"


def qrrt_command():
    """The `qrrt` CLI to compare with: $QRRT_BIN, else the workspace's release or debug
    build, else this package's own `python -m qrrt` (the same code, another front end)."""
    env = os.environ.get("QRRT_BIN")
    if env:
        return [env]
    for profile in ("release", "debug"):
        b = REPO / "target" / profile / "qrrt"
        if b.exists():
            return [str(b)]
    return [sys.executable, "-m", "qrrt"]


@pytest.fixture(scope="session")
def cli():
    cmd = qrrt_command()

    def run(*args, check=True):
        p = subprocess.run([*cmd, *map(str, args)], capture_output=True, text=True)
        if check and p.returncode not in (0, 3):
            raise AssertionError(f"{cmd} {args} exited {p.returncode}: {p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def fixtures_dir():
    return REPO / "fixtures" / "lattices"


def shared_map(name):
    p = SHARED_MAPS / name
    if not p.exists():
        pytest.skip(f"{p} is missing (a fresh clone has no ../shared)")
    return p


def largest_component(blocked):
    """The cells (y, x) of the largest 4-connected free component of a 2-D boolean array."""
    from collections import deque

    h, w = blocked.shape
    seen = blocked.copy()
    best = []
    for y0 in range(h):
        for x0 in range(w):
            if seen[y0, x0]:
                continue
            comp, queue = [], deque([(y0, x0)])
            seen[y0, x0] = True
            while queue:
                y, x = queue.popleft()
                comp.append((y, x))
                for dy, dx in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                    ny, nx = y + dy, x + dx
                    if 0 <= ny < h and 0 <= nx < w and not seen[ny, nx]:
                        seen[ny, nx] = True
                        queue.append((ny, nx))
            if len(comp) > len(best):
                best = comp
    return best


def far_pair(m):
    """Two cell centres of the map's largest component, far apart: (x, y) each."""
    comp = largest_component(m.to_array())
    a = comp[0]
    b = max(comp, key=lambda c: abs(c[0] - a[0]) + abs(c[1] - a[1]))
    return (a[1] + 0.5, a[0] + 0.5), (b[1] + 0.5, b[0] + 0.5)
