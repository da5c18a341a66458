"""qrrt.ompl inside ompl.tools.Benchmark, its log through ompl_benchmark_statistics into one
database with OMPL's RRTConnect. Skips when OMPL's wheel is not installed."""

import json
import os
import pathlib
import shutil
import sqlite3
import subprocess
import sys

import pytest

ob = pytest.importorskip("ompl.base", reason="OMPL's wheel (ompl==2.0.1) is not installed in this environment")

REPO = pathlib.Path(__file__).resolve().parents[2]
DRIVER = REPO / "bench" / "python" / "ompl_problems.py"


def run_benchmark(tmp_path, problem, runs, limit, planners):
    log = tmp_path / f"{problem}.log"
    p = subprocess.run([sys.executable, str(DRIVER), problem, str(runs), str(limit), str(log), planners],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    return log, json.loads(p.stdout.strip().splitlines()[-1])


def statistics(log, db):
    tool = pathlib.Path(sys.executable).with_name("ompl_benchmark_statistics")
    cmd = [str(tool)] if tool.exists() else [shutil.which("ompl_benchmark_statistics") or "ompl_benchmark_statistics"]
    p = subprocess.run([*cmd, str(log), "-d", str(db)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr


def test_adapter_in_a_benchmark_beside_ompl(tmp_path):
    log, added = run_benchmark(tmp_path, "disc", 4, 10, "RRTConnect,QRRTConnect")
    assert set(added) == {"RRTConnect", "QRRTConnect"}
    db = tmp_path / "disc.db"
    statistics(log, db)
    con = sqlite3.connect(db)
    rows = con.execute(
        "select plannerConfigs.name, runs.solved, runs.oracle_calls, runs.checker_calls, runs.correct_solution "
        "from runs join plannerConfigs on runs.plannerid = plannerConfigs.id").fetchall()
    names = {r[0] for r in rows}
    assert names == {"geometric_RRTConnect", "geometric_QRRTConnect"}, names
    assert len(rows) == 8
    for name, solved, calls, checker, correct in rows:
        assert solved == 1, (name, solved)
        # OMPL checks the path it was given, edge by edge at its own resolution.
        assert correct == 1, name
        assert calls > 0 and checker >= calls
    by = {n: sorted(c for m, _, c, _, _ in rows if m == n) for n in names}
    assert by == {("geometric_" + k): sorted(r["oracle calls"] for r in v) for k, v in added.items()}


def test_one_planner_class_per_quantum_space_planner_of_the_registry(tmp_path):
    code = """
import qrrt, qrrt.ompl as qo
assert set(qo.PLANNERS) == set(qrrt._qrrt.SPACE_QUANTUM_ALGOS), (set(qo.PLANNERS), qrrt._qrrt.SPACE_QUANTUM_ALGOS)
print("ok")
"""
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and p.stdout.strip() == "ok", p.stderr[-2000:]
    # The two that joined with the registry plan in a Benchmark beside OMPL's.
    log, added = run_benchmark(tmp_path, "disc", 2, 10, "QFPS,QRRTstar")
    assert set(added) == {"QFPS", "QRRTstar"}


def test_adapter_plans_a_second_solve_after_clear(tmp_path):
    code = f"""
import os, sys
sys.path.insert(0, {str(DRIVER.parent)!r})
from ompl import base as ob, util as ou
import ompl_problems as op
import qrrt.ompl as qo
ou.setLogLevel(ou.LogLevel.LOG_WARN)
ss, space = op.disc_problem()
planner = qo.QRRTConnect(ss.getSpaceInformation(), seed=5)
ss.setPlanner(planner)
ok = []
for _ in range(3):
    ss.clear()
    ok.append(bool(ss.solve(5.0)) and ss.haveExactSolutionPath())
print(ok, planner.last.oracle_calls, flush=True)
"""
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.startswith("[True, True, True]"), p.stdout


def test_adapter_on_se2_and_so2_spaces(tmp_path):
    code = """
import math, os
from ompl import base as ob, geometric as og, util as ou
import qrrt.ompl as qo
ou.setLogLevel(ou.LogLevel.LOG_WARN)
out = []
se2 = ob.SE2StateSpace()
b = ob.RealVectorBounds(2); b.setLow(0.0); b.setHigh(1.0); se2.setBounds(b)
# A wall at x in [0.45, 0.55] except a gap at y > 0.8, and a heading that must stay within
# 2.5 rad of 0 (so the planner must not wrap the long way).
def valid(s):
    in_wall = 0.45 < s.getX() < 0.55 and s.getY() < 0.8
    return not in_wall and abs(s.getYaw()) < 2.5
ss = qo.simple_setup(se2, valid, [0.1, 0.1, 0.0], [0.9, 0.1, 1.0])
p = qo.QRRTConnect(ss.getSpaceInformation(), seed=3)
ss.setPlanner(p)
solved = bool(ss.solve(20.0)) and ss.haveExactSolutionPath()
path = ss.getSolutionPath()
out.append(solved and path.check())
so2 = ob.SO2StateSpace()
ss2 = qo.simple_setup(so2, lambda s: abs(s.value) > 0.5, [2.0], [-2.0])
p2 = qo.QRRTGoal(ss2.getSpaceInformation(), seed=1)
ss2.setPlanner(p2)
out.append(bool(ss2.solve(20.0)) and ss2.haveExactSolutionPath() and ss2.getSolutionPath().check())
try:
    c = ob.CompoundStateSpace()
    r = ob.RealVectorStateSpace(1); rb = ob.RealVectorBounds(1); rb.setLow(0.0); rb.setHigh(1.0); r.setBounds(rb)
    c.addSubspace(r, 1.0); c.addSubspace(ob.SO2StateSpace(), 1.0)
    qo._Layout(c)
    out.append("accepted")
except Exception as e:
    out.append(type(e).__name__)
print(out, flush=True)
"""
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.strip().splitlines()[-1] == "[True, True, 'InputError']", p.stdout


def test_adapter_honours_the_termination_condition():
    code = """
import os, time
from ompl import base as ob, geometric as og, util as ou
import qrrt.ompl as qo
ou.setLogLevel(ou.LogLevel.LOG_NONE)
space = ob.RealVectorStateSpace(2)
b = ob.RealVectorBounds(2); b.setLow(0.0); b.setHigh(1.0); space.setBounds(b)
# A wall across the whole square: no path exists, so only the termination condition ends it.
ss = qo.simple_setup(space, lambda s: not (0.45 < s[0] < 0.55), [0.1, 0.5], [0.9, 0.5])
p = qo.QRRTConnect(ss.getSpaceInformation(), seed=2)
ss.setPlanner(p)
t0 = time.perf_counter()
status = ss.solve(1.0)
took = time.perf_counter() - t0
print(str(status), ss.haveExactSolutionPath(), round(took, 2), p.last.status, p.last.oracle_calls > 0, flush=True)
"""
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    status, exact, took, last, counted = p.stdout.split()
    assert status.lower().startswith("timeout") and exact == "False", p.stdout
    # The run's counts are kept: the termination condition ended the plan, not an exception.
    assert last == "stopped" and counted == "True", p.stdout
    assert float(took) < 1.5, f"solve(1.0) took {took} s"


def test_twenty_solves_with_frees_do_not_crash():
    """A SimpleSetup freed after each solve (del, a reused name, and a Benchmark), then a
    normal interpreter exit: exit code 0, no crash."""
    code = f"""
import gc, sys
sys.path.insert(0, {str(DRIVER.parent)!r})
from ompl import geometric as og, util as ou
import ompl_problems as op
import qrrt.ompl as qo
ou.setLogLevel(ou.LogLevel.LOG_NONE)
solved = 0
for i in range(20):
    ss, _ = op.disc_problem()
    kind = [qo.QRRTConnect, qo.KernelRRTConnect][i % 2]
    p = kind(ss.getSpaceInformation(), seed=i + 1)
    ss.setPlanner(p)
    solved += bool(ss.solve(10.0)) and ss.haveExactSolutionPath()
    if i % 3 != 2:
        del ss, p
        gc.collect()
ss, _ = op.disc_problem()
si = ss.getSpaceInformation()
qo.benchmark(ss, [og.RRTConnect(si), qo.QRRTConnect(si)], runs=2, time_limit=5,
             log={str(pathlib.Path('/tmp') / 'qrrt-frees.log')!r})
del ss, si
gc.collect()
print(solved, flush=True)
"""
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, (p.returncode, p.stderr[-2000:])
    assert p.stdout.strip().splitlines()[-1] == "20", p.stdout


def test_benchmark_refuses_duplicates_and_takes_one_class_under_two_names(tmp_path):
    code = f"""
import sys
sys.path.insert(0, {str(DRIVER.parent)!r})
from ompl import util as ou
import ompl_problems as op
import qrrt, qrrt.ompl as qo
ou.setLogLevel(ou.LogLevel.LOG_NONE)
ss, _ = op.disc_problem()
si = ss.getSpaceInformation()
q = qo.QRRTConnect(si)
out = []
for planners in ([q, q], [qo.QRRTConnect(si, seed=1), qo.QRRTConnect(si, seed=9)]):
    try:
        qo.benchmark(ss, planners, runs=1, time_limit=5, log={str(tmp_path / 'dup.log')!r})
        out.append("ran")
    except qrrt.InputError as e:
        out.append("refused")
added = qo.benchmark(ss, [qo.QRRTConnect(si, "QRRTConnect-1", seed=1), qo.QRRTConnect(si, "QRRTConnect-9", seed=9)],
                     runs=2, time_limit=5, log={str(tmp_path / 'two.log')!r})
out.append(sorted(added))
print(out, flush=True)
"""
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.strip().splitlines()[-1] == "['refused', 'refused', ['QRRTConnect-1', 'QRRTConnect-9']]", p.stdout
