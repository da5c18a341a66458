"""OMPL as the judge in 3-D (issue 35): OMPL's RRTConnect on every problem of a Moving AI
.3dscen file, with qrrt's own SPEC 7 oracle as OMPL's motion validator, in
ompl.tools.Benchmark, one log per problem named as `qrrt scen X.3dscen --ompl-log` names
its logs' experiments (`<stem>-<index>`), so that ompl_benchmark_statistics puts OMPL's runs
and qrrt's into one database.

    python ompl_voxel.py SCEN RUNS TIME_LIMIT OUT_DIR [PLANNERS [PROBLEMS]]

PLANNERS: OMPL geometric planners by class name, comma-separated (default RRTConnect);
PROBLEMS: the scenario's problem indices to run, comma-separated (default all).

The space is RealVectorStateSpace over the map's box; a state is valid when its voxel is
free (Map.is_free) and a motion from a to b is valid when qrrt.reach answers that the LTI
curve from a reaches b (one oracle call, as in qrrt's planners; the goal tree of
RRTConnect asks it from the new state toward its parent, as qrrt's does). OMPL's default
range (0.2 x the box's diagonal) is qrrt's. OMPL runs until the time limit; qrrt's runs also
stop at their oracle-call budget, so compare solved shares with that in mind.
"""
import json
import pathlib
import sys

import numpy as np
from ompl import base as ob, geometric as og, util as ou

import qrrt
import qrrt.ompl as qo
from qrrt import _qrrt


class ReachValidator(ob.MotionValidator):
    """A motion is valid when SPEC 7's LTI curve from a reaches b (qrrt's oracle)."""

    def __init__(self, si, native, dims):
        super().__init__(si)
        self.native = native
        self.dims = dims

    def checkMotion(self, a, b, *rest):
        # The oracle reads f32 (as qrrt's planners hold states): OMPL's box is closed and the
        # map's voxels half-open, so a state on the far face, or one that rounds onto it (an
        # interpolated step can), lies outside the map, and no motion reaches it.
        q = np.asarray([a[0], a[1], a[2], b[0], b[1], b[2]], dtype=np.float32)
        if not all(0.0 <= v < side for v, side in zip(q.tolist(), self.dims * 2)):
            return False
        return _qrrt.reach_many(self.native, q.tolist())[0]


def problems(scen):
    lines = pathlib.Path(scen).read_text().split("\n")
    mapname = lines[1].strip()
    out = []
    for line in lines[2:]:
        f = line.split()
        if len(f) >= 6:
            out.append(([int(v) + 0.5 for v in f[0:3]], [int(v) + 0.5 for v in f[3:6]]))
    return mapname, out


def main():
    scen, runs, limit, out_dir = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), pathlib.Path(sys.argv[4])
    # OMPL planners to run (its geometric planners by class name), RRTConnect by default.
    planners = sys.argv[5].split(",") if len(sys.argv) > 5 else ["RRTConnect"]
    only = [int(i) for i in sys.argv[6].split(",")] if len(sys.argv) > 6 else None
    out_dir.mkdir(parents=True, exist_ok=True)
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    ou.RNG.setSeed(1)
    mapname, probs = problems(scen)
    m = qrrt.Map.load(pathlib.Path(scen).parent / mapname)
    native = m._native
    stem = pathlib.Path(scen).stem
    summary = {}
    for index, (start, goal) in enumerate(probs):
        if only is not None and index not in only:
            continue
        space = ob.RealVectorStateSpace(3)
        b = ob.RealVectorBounds(3)
        for i, side in enumerate(m.dims):
            b.setLow(i, 0.0)
            b.setHigh(i, float(side))
        space.setBounds(b)
        ss = qo.simple_setup(space, lambda s: native.point_is_free([s[0], s[1], s[2]]), start, goal)
        si = ss.getSpaceInformation()
        validator = ReachValidator(si, native, tuple(float(d) for d in m.dims))
        si.setMotionValidator(validator)
        ss._keep_validator = validator
        log = out_dir / f"{stem}-{index}.log"
        added = qo.benchmark(ss, [getattr(og, name)(si) for name in planners], runs=runs, time_limit=limit,
                             log=str(log), experiment=f"{stem}-{index}")
        summary[index] = added
        print(json.dumps({"problem": index, "runs": added}), flush=True)


if __name__ == "__main__":
    main()
