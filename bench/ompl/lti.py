"""An independent LTI reachability oracle in plain Python (SPEC 2), for OMPL's motion validator.

The paper's closed loop A - B K = diag(-2.7, -4): from p toward t the state follows
x(s) = t + (e^{-2.7 s} (p_x - t_x), e^{-4 s} (p_y - t_y)), s >= 0, monotone on each axis.
The curve crosses grid line x = k at s = -ln((k - t_x) / (p_x - t_x)) / 2.7 (likewise y), so
the cells it enters follow from the crossings of both axes merged in time order; a crossing of
both axes at once (a grid corner) enters both side cells too. reach(p, t) is true when every
cell entered, and t's cell, is inside the map and free. Written from SPEC 2 alone, sharing no
code with the kernel; `run` checks it against `qrrt reach` before any planning.
"""
import math

RATE_X = 2.7
RATE_Y = 4.0


def read_map(path):
    """(width, height, free) of a Moving AI map; free[y][x] is a bool."""
    with open(path) as f:
        lines = f.read().split("\n")
    height = int(lines[1].split()[1])
    width = int(lines[2].split()[1])
    assert lines[3].strip() == "map", path
    rows = lines[4 : 4 + height]
    free = [[c in ".GS" for c in row[:width]] for row in rows]
    return width, height, free


def _crossings(p, t, rate):
    """[(s, step)] of the grid lines the axis crosses between p and t."""
    out = []
    if p == t:
        return out
    if t > p:
        k = math.floor(p) + 1
        while k <= t:
            s = math.inf if k == t else -math.log((k - t) / (p - t)) / rate
            out.append((s, 1))
            k += 1
    else:
        k = math.floor(p)
        while k > t:
            s = -math.log((k - t) / (p - t)) / rate
            out.append((s, -1))
            k -= 1
    return out


class Oracle:
    """reach(p, t) on one map, counting calls."""

    def __init__(self, path):
        self.width, self.height, self.free = read_map(path)
        self.calls = 0

    def is_free(self, cx, cy):
        return 0 <= cx < self.width and 0 <= cy < self.height and self.free[cy][cx]

    def point_free(self, x, y):
        return 0 <= x < self.width and 0 <= y < self.height and self.is_free(math.floor(x), math.floor(y))

    def reach(self, p, t):
        """Uncounted reachability of t from p (points as (x, y))."""
        if not (self.point_free(*p) and self.point_free(*t)):
            return False
        cx, cy = math.floor(p[0]), math.floor(p[1])
        events = [(s, 0, d) for s, d in _crossings(p[0], t[0], RATE_X)]
        events += [(s, 1, d) for s, d in _crossings(p[1], t[1], RATE_Y)]
        events.sort(key=lambda e: e[0])
        i = 0
        while i < len(events):
            s = events[i][0]
            group = [events[i]]
            while i + 1 < len(events) and events[i + 1][0] == s:
                i += 1
                group.append(events[i])
            dx = sum(d for _, axis, d in group if axis == 0)
            dy = sum(d for _, axis, d in group if axis == 1)
            if dx and dy:
                # Through a grid corner: both side cells, then the diagonal one.
                if not (self.is_free(cx + dx, cy) and self.is_free(cx, cy + dy)):
                    return False
            cx, cy = cx + dx, cy + dy
            if not self.is_free(cx, cy):
                return False
            i += 1
        return True

    def check(self, p, t):
        """Counted reachability (one oracle call, SPEC 3)."""
        self.calls += 1
        return self.reach(p, t)


def curve_length(p, t, steps=64):
    """Length of the closed-loop curve from p to t, by Gauss-Legendre quadrature of the speed
    over u = e^{-2.7 s} in (0, 1] with u = v^2 (smooth integrand), `steps` composite midpoint
    panels of 8 points: sqrt(dx^2 + (g dy)^2 u^(2 (g - 1))) du, g = 4 / 2.7."""
    dx, dy = p[0] - t[0], p[1] - t[1]
    if dx == 0 or dy == 0:
        return math.hypot(dx, dy)
    g = RATE_Y / RATE_X
    nodes = [
        (0.1834346424956498, 0.3626837833783620),
        (0.5255324099163290, 0.3137066458778873),
        (0.7966664774136267, 0.2223810344533745),
        (0.9602898564975363, 0.1012285362903763),
    ]
    h = 1.0 / steps
    total = 0.0
    for k in range(steps):
        mid = (k + 0.5) * h
        for x, w in nodes:
            for v in (mid - 0.5 * h * x, mid + 0.5 * h * x):
                total += w * 2 * v * math.sqrt(dx * dx + (g * dy) ** 2 * v ** (4 * (g - 1)))
    return 0.5 * h * total
