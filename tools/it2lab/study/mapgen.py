"""Generate a random solvable map: an open field of boxes, circles and
convex polygons at a density of its own, start and goal in opposite
regions, checked with it2 planner (a collision-free path of the robot
disc exists) and by the simulator's own map check when it is built.

  it2 mapgen --seed S --out FILE [--width M] [--height M] [--density D]

The same seed gives the same file, byte for byte. Without --width,
--height and --density they are drawn from the seed: 8 to 14 m a side,
0.04 to 0.12 obstacles per square metre. A draw that the planner cannot
solve is drawn again (from the same seed's stream), at most 50 times.
Prints "FILE: NAME, W x H m, N obstacles, shortest path L m".
Exit status: 0 written, 1 no solvable map in 50 draws, 2 bad usage.
"""
import argparse
import math
import os
import random
import subprocess
import sys

from it2lab.common import atomic, cli, geometry, paths, robot
from it2lab.study import planner

SIM = paths.IT2SIM_BIN
DRAWS = 50
WALL_M = 0.6            # obstacles keep this far inside the walls
END_CLEAR_M = 1.0       # ... and this far from the start and the goal


def r1(x):
    """One decimal: maps people can read, and exact in JSON."""
    return round(x, 1)


def r2(x):
    return round(x, 2)


class Draw:
    """A map drawn from one random stream; only rng.random() is used, so
    the stream is the same on every Python 3."""

    def __init__(self, rng, width, height, density):
        self.rng = rng
        self.w = width if width else r1(self.u(8.0, 14.0))
        self.h = height if height else r1(self.u(8.0, 14.0))
        self.density = density if density else self.u(0.04, 0.12)

    def u(self, lo, hi):
        return lo + (hi - lo) * self.rng.random()

    def ends(self):
        """Start and goal near opposite ends of the longer side."""
        w, h = self.w, self.h
        a = (1.0, r1(self.u(1.0, h - 1.0)))
        b = (w - 1.0, r1(self.u(1.0, h - 1.0)))
        if h > w:
            a, b = (r1(self.u(1.0, w - 1.0)), 1.0), (r1(self.u(1.0, w - 1.0)), h - 1.0)
        if self.rng.random() < 0.5:
            a, b = b, a
        theta = math.atan2(b[1] - a[1], b[0] - a[0]) + self.u(-1.0, 1.0)
        return a, b, r2(math.atan2(math.sin(theta), math.cos(theta)))

    def obstacle(self):
        x, y = r2(self.u(WALL_M + 0.4, self.w - WALL_M - 0.4)), r2(self.u(WALL_M + 0.4, self.h - WALL_M - 0.4))
        kind = self.rng.random()
        if kind < 0.35:
            return {"type": "circle", "x": x, "y": y, "r": r2(self.u(0.2, 0.7))}
        if kind < 0.7:
            return {"type": "box", "x": x, "y": y, "w": r2(self.u(0.3, 1.6)),
                    "h": r2(self.u(0.3, 1.2)), "angle": r2(self.u(-1.5, 1.5))}
        # Convex: corners on one circle, at angles at least 40 deg apart.
        n = 3 + int(self.rng.random() * 4)
        rad = self.u(0.3, 0.8)
        start = self.u(0.0, 2.0 * math.pi)
        gaps = [self.u(1.0, 2.0) for _ in range(n)]
        total = sum(gaps)
        pts, ang = [], start
        for g in gaps:
            pts.append([r2(x + rad * math.cos(ang)), r2(y + rad * math.sin(ang))])
            ang += 2.0 * math.pi * g / total
        return {"type": "polygon", "points": pts}

    def doc(self, name):
        start, goal, theta = self.ends()
        n = max(1, int(round(self.density * self.w * self.h)))
        obstacles, tries = [], 0
        while len(obstacles) < n and tries < 20 * n:
            tries += 1
            o = self.obstacle()
            shape = geometry.shape_of(o)
            if (shape.point_distance(start) < END_CLEAR_M or shape.point_distance(goal) < END_CLEAR_M
                    or not inside(shape, self.w, self.h)):
                continue
            obstacles.append(o)
        return {"name": name, "width": self.w, "height": self.h,
                "start": {"x": start[0], "y": start[1], "theta": theta},
                "goal": {"x": goal[0], "y": goal[1]}, "obstacles": obstacles}


def inside(shape, w, h):
    """The shape keeps WALL_M from every wall (so the robot can pass)."""
    corners = ((0.0, 0.0), (w, 0.0), (w, h), (0.0, h))
    return all(shape.segment_distance(corners[i], corners[(i + 1) % 4]) >= WALL_M
               for i in range(4))


def sim_check(path):
    """The simulator's own verdict, when it is built: '' or its error."""
    if not os.access(SIM, os.X_OK):
        return ""
    p = subprocess.run([SIM, "--map", path, "--check"], capture_output=True, text=True)
    return "" if p.returncode == 0 else p.stderr.strip()


def write(path, doc):
    atomic.write_json(path, doc, indent=1)


def main(argv):
    p = cli.Parser("it2 mapgen", __doc__)
    p.add_argument("--seed", required=True, type=int)
    p.add_argument("--out", required=True, help="the map file to write (JSON)")
    p.add_argument("--width", type=float, help="metres, 4 to 40 (default: from the seed)")
    p.add_argument("--height", type=float, help="metres, 4 to 40 (default: from the seed)")
    p.add_argument("--density", type=float, help="obstacles per m^2, 0 to 0.5 (default: from the seed)")
    a = p.parse_args(argv)
    for name, lo, hi in (("width", 4.0, 40.0), ("height", 4.0, 40.0), ("density", 0.0, 0.5)):
        v = getattr(a, name)
        if v is not None and not lo <= v <= hi:
            p.error(f"--{name} must be in [{lo:g}, {hi:g}]")
    rng = random.Random(a.seed)
    name = "gen-%d" % a.seed
    for _ in range(DRAWS):
        doc = Draw(rng, a.width, a.height, a.density).doc(name)
        m = geometry.Map(doc, a.out)
        path = planner.plan(m, robot.ROBOT_RADIUS_M, robot.GOAL_RADIUS_M)
        if path is None:
            continue
        write(a.out, doc)
        err = sim_check(a.out)
        if err:
            os.remove(a.out)
            print(f"error: mapgen: the simulator refuses a generated map: {err}", file=sys.stderr)
            return 1
        print(f"{a.out}: {name}, {doc['width']:g} x {doc['height']:g} m, "
              f"{len(doc['obstacles'])} obstacles, shortest path {path.length_m:.2f} m")
        return 0
    print(f"error: mapgen: seed {a.seed}: no solvable map in {DRAWS} draws", file=sys.stderr)
    return 1
