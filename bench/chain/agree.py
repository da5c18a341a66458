"""The Python chain checker (chain.py) against qrrt's kernel on random motions: reads
qrrt chain --dump-motions's motions.csv and prints the disagreements. Exit 1 on any.

    python agree.py MOTIONS_CSV LINKS SPACE      (SPACE: chain or linear)
"""
import sys

import numpy as np

from chain import Chain


def main():
    path, d, space = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    rows = np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.float64)
    chain = Chain(d, linear=(space == "linear"))
    # qrrt's states are f32: the Python side reads their exact decimal expansions.
    a, b, want = rows[:, :d], rows[:, d:2 * d], rows[:, 2 * d] > 0.5
    got = np.array([chain.check_motion(x, y) for x, y in zip(a, b)])
    bad = np.flatnonzero(got != want)
    print(f"d = {d} ({space}): {len(rows)} motions, {int(want.sum())} valid, {len(bad)} disagreements")
    for i in bad[:5]:
        print(f"  motion {i}: qrrt {bool(want[i])}, python {bool(got[i])}")
    return 1 if len(bad) else 0


if __name__ == "__main__":
    sys.exit(main())
