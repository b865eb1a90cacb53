"""Is a map file one the simulator runs and the robot can solve? The
simulator's own format check (`it2sim --check`), then the planner's: a
collision-free path of the robot's disc from the start into the goal.

  it2 map check MAP

Prints "ok", or one line naming the map and what is wrong.
Exit status: 0 ok, 1 no collision-free path to the goal, 2 bad usage, a
file the simulator refuses, or no simulator built (`make host`).
"""
import argparse
import os
import subprocess
import sys

from it2lab.common import cli, geometry, paths
from it2lab.study import planner


def main(argv):
    p = cli.Parser("it2 map check", __doc__)
    p.add_argument("map", help="the map file (JSON, docs/simulator.md)")
    a = p.parse_args(argv)
    if not os.access(paths.IT2SIM_BIN, os.X_OK):
        print("error: map check: %s: not built (run `make host`)" % paths.IT2SIM_BIN, file=sys.stderr)
        return 2
    sim = subprocess.run([paths.IT2SIM_BIN, "--map", a.map, "--check"], capture_output=True, text=True)
    if sim.returncode != 0:
        why = (sim.stderr.strip().splitlines() or ["it2sim --check: status %d" % sim.returncode])[-1]
        why = why.removeprefix("error: ").removeprefix("it2sim: ")
        print("error: map check: %s" % (why if why.startswith(a.map) else a.map + ": " + why),
              file=sys.stderr)
        return 2
    # The simulator accepted it: it parses here too (the same format).
    m = geometry.load_map(a.map)
    if planner.plan(m, geometry.ROBOT_RADIUS, geometry.GOAL_RADIUS) is None:
        print("error: map check: %s: the goal is not reachable by the robot's disc (radius %g m)"
              % (a.map, geometry.ROBOT_RADIUS), file=sys.stderr)
        return 1
    print("ok")
    return 0
