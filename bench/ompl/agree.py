"""Check lti.py against `qrrt reach` on random pairs of a map: prints the counts, exits 1 on
any disagreement.

    python agree.py QRRT MAP PAIRS SEED
"""
import random
import struct
import subprocess
import sys

from lti import Oracle


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def main():
    qrrt, path, n, seed = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    o = Oracle(path)
    rng = random.Random(seed)
    free = [(x, y) for y in range(o.height) for x in range(o.width) if o.free[y][x]]
    pairs = []
    for _ in range(n):
        # A start in a free cell, a target up to 24 cells away on each axis (a third anywhere),
        # as float32 values that both sides read exactly.
        cx, cy = rng.choice(free)
        p = (f32(cx + rng.random()), f32(cy + rng.random()))
        if rng.random() < 1 / 3:
            t = (f32(rng.random() * o.width), f32(rng.random() * o.height))
        else:
            t = (
                f32(min(max(p[0] + rng.uniform(-24, 24), 0.0), o.width - 1e-3)),
                f32(min(max(p[1] + rng.uniform(-24, 24), 0.0), o.height - 1e-3)),
            )
        pairs.append((p, t))
    text = "".join(f"{p[0]!r},{p[1]!r},{t[0]!r},{t[1]!r}\n" for p, t in pairs)
    out = subprocess.run([qrrt, "reach", "--map", path, "--pairs", "-"], input=text, capture_output=True, text=True, check=True)
    got = out.stdout.split()
    assert len(got) == n, (len(got), n)
    mine = [o.reach(p, t) for p, t in pairs]
    bad = [(pairs[i], mine[i], got[i]) for i in range(n) if mine[i] != (got[i] == "1")]
    print(f"{path}: {n} pairs, {sum(mine)} reachable, {len(bad)} disagreements")
    for b in bad[:5]:
        print("  disagree:", b)
    sys.exit(1 if bad else 0)


main()
