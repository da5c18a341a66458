"""OMPL problems for qrrt.ompl beside OMPL's planners in ompl.tools.Benchmark :

* ``disc``: a 2-D RealVectorStateSpace [0, 1]^2 with disc obstacles (a narrow gap between
  the discs), start (0.05, 0.05), goal (0.95, 0.95);
* ``chain-D``: OMPL's kinematic chain with D links in the horn (bench/chain/chain.py's
  checker, RealVectorStateSpace [-pi, pi]^D: OMPL 2.0.1's Python bindings cannot build
  KinematicChainSpace).

    python ompl_problems.py PROBLEM RUNS TIME_LIMIT LOG [PLANNERS]

Writes OMPL's benchmark log (with qrrt.ompl's "oracle calls" and "checker calls" run
properties) to LOG and one JSON line of the added properties on stdout.
"""
import json
import math
import pathlib
import sys

import numpy as np
from ompl import base as ob, geometric as og, util as ou

import qrrt.ompl as qo

DISCS = [(0.5, 0.5, 0.25), (0.18, 0.72, 0.16), (0.72, 0.18, 0.16), (0.82, 0.62, 0.1)]


def disc_problem():
    space = ob.RealVectorStateSpace(2)
    b = ob.RealVectorBounds(2)
    b.setLow(0.0)
    b.setHigh(1.0)
    space.setBounds(b)

    def valid(s):
        return all((s[0] - x) ** 2 + (s[1] - y) ** 2 > r * r for x, y, r in DISCS)

    return qo.simple_setup(space, valid, [0.05, 0.05], [0.95, 0.95]), space


class ChainValidator(ob.MotionValidator):
    """The chain's discrete motion check at OMPL's resolution (bench/chain/chain.py)."""

    def __init__(self, si, chain, d):
        super().__init__(si)
        self.chain, self.d = chain, d

    def checkMotion(self, a, b, *rest):
        d = self.d
        return bool(self.chain.check_motion(np.array([a[i] for i in range(d)]), np.array([b[i] for i in range(d)])))


def chain_problem(d):
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "chain"))
    from chain import Chain

    chain = Chain(d, linear=True)
    space = ob.RealVectorStateSpace(d)
    b = ob.RealVectorBounds(d)
    b.setLow(-math.pi)
    b.setHigh(math.pi)
    space.setBounds(b)

    def valid(s):
        return bool(chain.valid(np.array([s[i] for i in range(d)]))[0])

    ss = qo.simple_setup(space, valid, [float(v) for v in chain.start()], [float(v) for v in chain.goal()])
    si = ss.getSpaceInformation()
    validator = ChainValidator(si, chain, d)
    si.setMotionValidator(validator)
    ss._keep_validator = validator
    return ss, space


def main():
    problem, runs, time_limit, log = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
    names = sys.argv[5].split(",") if len(sys.argv) > 5 else ["RRTConnect", "QRRTConnect"]
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    ou.RNG.setSeed(1)
    if problem == "disc":
        ss, _ = disc_problem()
    elif problem.startswith("chain-"):
        ss, _ = chain_problem(int(problem.split("-")[1]))
    else:
        raise SystemExit(f"unknown problem {problem}")
    si = ss.getSpaceInformation()
    make = {"RRTConnect": lambda: og.RRTConnect(si), "RRT": lambda: og.RRT(si),
            "QRRTConnect": lambda: qo.QRRTConnect(si), "QRRTGoal": lambda: qo.QRRTGoal(si),
            "QRRT": lambda: qo.QRRT(si), "qrrtRRTConnect": lambda: qo.KernelRRTConnect(si),
            "QFPS": lambda: qo.QFPS(si), "QRRTstar": lambda: qo.QRRTstar(si, max_oracle_calls=3000)}
    planners = [make[n]() for n in names]
    added = qo.benchmark(ss, planners, runs=runs, time_limit=time_limit, log=log, experiment=problem)
    print(json.dumps(added), flush=True)


if __name__ == "__main__":
    main()
