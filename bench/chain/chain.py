"""The kinematic chain of OMPL's demos/KinematicChain.h (SPEC 8), ported to Python with numpy:
the horn environment, OMPL's segment intersection test with its tolerances, state validity,
and the discrete motion check at OMPL's default resolution (1 % of the extent 2 pi sqrt(d)),
for both spaces qrrt runs: `chain` (KinematicChainSpace: the chain distance, short-way
interpolation) and `linear` (RealVectorStateSpace: Euclidean distance, straight lines).

Written from the demo's source, separately from qrrt's Rust (kernel f32, harness f64);
agree.py checks it against qrrt's answers.
"""
import math

import numpy as np

F32_EPS = float(np.finfo(np.float32).eps)
F64_EPS = float(np.finfo(np.float64).eps)


def horn(d):
    """The horn's two walls, (d - 1) segments each, as an array of (x0, y0, x1, y1)."""
    eps = math.log(d) / d
    w = 1.0 / d
    segs = []
    for y0, scale in ((-eps, w * (1.0 + math.pi * eps)), (eps, w * (1.0 - math.pi * eps))):
        x, y, theta = w, y0, 0.0
        for _ in range(d - 1):
            theta += math.pi / d
            xn, yn = x + math.cos(theta) * scale, y + math.sin(theta) * scale
            segs.append((x, y, xn, yn))
            x, y = xn, yn
    return np.array(segs)


def crosses(a, b):
    """OMPL's intersectionTest of segments a and b (arrays of shape (..., 4), broadcast)."""
    s10x, s10y = a[..., 2] - a[..., 0], a[..., 3] - a[..., 1]
    s32x, s32y = b[..., 2] - b[..., 0], b[..., 3] - b[..., 1]
    denom = s10x * s32y - s32x * s10y
    positive = denom > 0
    s02x, s02y = a[..., 0] - b[..., 0], a[..., 1] - b[..., 1]
    s_numer = s10x * s02y - s10y * s02x
    t_numer = s32x * s02y - s32y * s02x
    ok = np.abs(denom) >= F64_EPS
    ok &= (s_numer < F32_EPS) != positive
    ok &= (t_numer < F32_EPS) != positive
    ok &= ~(((s_numer - denom) > -F32_EPS) == positive)
    ok &= ~(((t_numer - denom) > F32_EPS) == positive)
    return ok


class Chain:
    """A d-link chain in the horn. `linear` selects RealVectorStateSpace's distance and
    interpolation instead of KinematicChainSpace's."""

    def __init__(self, d, linear=False):
        self.d = d
        self.linear = linear
        self.env = horn(d)
        self.longest = 0.01 * 2.0 * math.pi * math.sqrt(d)
        n = d + 1
        self.pi, self.pj = np.triu_indices(n, k=1)

    def start(self):
        return np.array([0.0] + [math.pi / self.d] * (self.d - 1))

    def goal(self):
        return np.array([math.pi - 0.001] + [0.0] * (self.d - 1))

    def segments(self, states):
        """The d links and the tip's 0.001 stub of each state: shape (K, d + 1, 4)."""
        states = np.atleast_2d(states)
        theta = np.cumsum(states, axis=1)
        dx, dy = np.cos(theta) / self.d, np.sin(theta) / self.d
        x = np.concatenate([np.zeros((len(states), 1)), np.cumsum(dx, axis=1)], axis=1)
        y = np.concatenate([np.zeros((len(states), 1)), np.cumsum(dy, axis=1)], axis=1)
        links = np.stack([x[:, :-1], y[:, :-1], x[:, 1:], y[:, 1:]], axis=2)
        tx, ty, tt = x[:, -1], y[:, -1], theta[:, -1]
        stub = np.stack([tx, ty, tx + np.cos(tt) * 0.001, ty + np.sin(tt) * 0.001], axis=1)[:, None, :]
        return np.concatenate([links, stub], axis=1)

    def valid(self, states):
        """Validity of each state (K,): no link or stub crosses another or the walls."""
        states = np.atleast_2d(states)
        finite = np.all(np.isfinite(states), axis=1)
        segs = self.segments(np.where(np.isfinite(states), states, 0.0))
        self_hit = crosses(segs[:, self.pi, :], segs[:, self.pj, :]).any(axis=1)
        wall_hit = crosses(segs[:, :, None, :], self.env[None, None, :, :]).any(axis=(1, 2))
        return finite & ~self_hit & ~wall_hit

    def distance(self, a, b):
        if self.linear:
            return float(np.sqrt(np.sum((np.asarray(a) - np.asarray(b)) ** 2)))
        t1, t2 = np.cumsum(a), np.cumsum(b)
        dx = np.cumsum(np.cos(t1) - np.cos(t2))
        dy = np.cumsum(np.sin(t1) - np.sin(t2))
        return float(np.sum(np.sqrt(dx * dx + dy * dy)) / self.d)

    def interpolate(self, a, b, t):
        """States a fraction t (an array) of the way from a to b: (len(t), d)."""
        a, b, t = np.asarray(a), np.asarray(b), np.asarray(t)[:, None]
        diff = b - a
        if self.linear:
            return a + diff * t
        short = np.abs(diff) <= math.pi
        wrapped = np.where(diff > 0, 2 * math.pi - diff, -2 * math.pi - diff)
        v = a - wrapped * t
        v = np.where(v > math.pi, v - 2 * math.pi, np.where(v < -math.pi, v + 2 * math.pi, v))
        return np.where(short, a + diff * t, v)

    def check_motion(self, a, b):
        """OMPL's DiscreteMotionValidator from a (assumed valid) to b: b, then the nd - 1
        interior states at j / nd (all of them at once; the answer does not depend on the
        order)."""
        if not np.all(np.isfinite(a)) or not self.valid(b)[0]:
            return False
        nd = math.ceil(self.distance(a, b) / self.longest)
        if nd <= 1:
            return True
        t = np.arange(1, nd) / nd
        return bool(self.valid(self.interpolate(a, b, t)).all())
