"""Write a benchmark log with OMPL itself (its Python wheel's ompl.tools.Benchmark): RRT and
RRTConnect on a small 2-D problem, two runs each. The scen test loads it into one database
with qrrt's logs, to show that both read the same way.

    python ompl_own_log.py OUT.log
"""
import sys

from ompl import base as ob, geometric as og, tools as ot

space = ob.RealVectorStateSpace(2)
bounds = ob.RealVectorBounds(2)
bounds.setLow(0)
bounds.setHigh(10)
space.setBounds(bounds)
ss = og.SimpleSetup(space)
# A wall from the bottom to y = 8 between x = 4 and x = 6.
ss.setStateValidityChecker(lambda s: not (4 < s[0] < 6 and s[1] < 8))
start, goal = space.allocState(), space.allocState()
start[0], start[1] = 1, 1
goal[0], goal[1] = 9, 1
ss.setStartAndGoalStates(start, goal, 0.5)
bench = ot.Benchmark(ss, "ompl-own-log")
bench.addPlanner(og.RRT(ss.getSpaceInformation()))
bench.addPlanner(og.RRTConnect(ss.getSpaceInformation()))
req = ot.Request()
req.maxTime = 0.5
req.runCount = 2
req.displayProgress = False
bench.benchmark(req)
bench.saveResultsToFile(sys.argv[1])
