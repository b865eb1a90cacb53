"""Shortest collision-free path of the robot disc from the start to within
the goal radius of the goal: Dijkstra over an exact visibility graph.

The free space of a disc of radius r is the world shrunk by r minus every
obstacle inflated by r. A convex polygon inflated by r is bounded by its
edges pushed out by r and arcs of radius r about its corners; a circle of
radius R becomes one of radius R + r. A shortest path is taut: straight
segments tangent to those circles (corner circles and inflated circles)
joined by arcs along them, and it never bends at a wall (the shrunk world is
convex). So the graph's nodes are the tangent points of every bitangent of
every pair of circles (the start and the goal count as circles of radius 0),
its edges the collision-free bitangent segments and the collision-free arcs
between neighbouring tangent points on one circle. The path ends where it
first enters the goal disc (of hal.h's goal radius): every segment and arc
that enters it ends a path there. This is exact: lengths are computed in closed form;
segments are checked exactly (distance >= r - 1e-9 m); arcs are checked at
sample points 2 mm apart (>= r - 1e-7 m), so in the worst case an accepted
arc comes 1 mm nearer an obstacle than r between two samples.
"""
import argparse
import heapq
import math
import sys

from it2lab.common import atomic, cli, geometry
from it2lab.common.geometry import GOAL_RADIUS, ROBOT_RADIUS, Circle, Polygon, point_segment_distance

SEG_EPS = 1e-9      # m, tolerance of the exact segment checks
ARC_EPS = 1e-7      # m, tolerance of the sampled arc checks
ARC_STEP = 0.002    # m between the sample points of an arc check
DRAW_SAG = 1e-5    # m, how far a chord of a drawn arc may cut inside it


class Plan:
    """length_m: the shortest path length; path: its points (arcs drawn as
    polylines); legs: ("segment"|"arc", length_m) in order."""

    def __init__(self, length_m, path, legs):
        self.length_m, self.path, self.legs = length_m, path, legs


class _Free:
    """Collision checks of points, segments and arcs for the disc."""

    def __init__(self, m, r):
        self.m, self.r = m, r
        self.lo = (r, r)
        self.hi = (m.width - r, m.height - r)
        self.bounds = [o.bounding_radius() for o in m.obstacles]

    def _in_world(self, p, eps):
        return (self.lo[0] - eps <= p[0] <= self.hi[0] + eps
                and self.lo[1] - eps <= p[1] <= self.hi[1] + eps)

    def segment(self, p, q):
        if not (self._in_world(p, SEG_EPS) and self._in_world(q, SEG_EPS)):
            return False
        for o, (c, br) in zip(self.m.obstacles, self.bounds):
            if point_segment_distance(c, p, q) - br >= self.r:
                continue
            if o.segment_distance(p, q) < self.r - SEG_EPS:
                return False
        return True

    def arc(self, c, rad, a0, delta):
        near = [o for o, (oc, br) in zip(self.m.obstacles, self.bounds)
                if math.dist(oc, c) - br - rad < self.r]
        n = max(2, int(math.ceil(rad * abs(delta) / ARC_STEP)) + 1)
        for k in range(n):
            a = a0 + delta * k / (n - 1)
            p = (c[0] + rad * math.cos(a), c[1] + rad * math.sin(a))
            if not self._in_world(p, ARC_EPS):
                return False
            if any(o.point_distance(p) < self.r - ARC_EPS for o in near):
                return False
        return True


def bitangents(c1, r1, c2, r2):
    """Every line tangent to both circles, as (point on 1, point on 2)."""
    vx, vy = c2[0] - c1[0], c2[1] - c1[1]
    d2 = vx * vx + vy * vy
    if d2 < 1e-18:
        return []
    out = []
    for k2 in (1.0, -1.0):
        # unit normal n with n.c1 - h = r1 and n.c2 - h = k2 r2
        q = k2 * r2 - r1
        h2 = d2 - q * q
        if h2 < -1e-12:
            continue
        h = math.sqrt(max(0.0, h2))
        for s in ((1.0,) if h == 0.0 else (1.0, -1.0)):
            nx, ny = (q * vx - s * h * vy) / d2, (q * vy + s * h * vx) / d2
            out.append(((c1[0] - r1 * nx, c1[1] - r1 * ny),
                        (c2[0] - k2 * r2 * nx, c2[1] - k2 * r2 * ny)))
    return out


def _segment_entry(p, q, g, rho):
    """Distance along p->q at which it first comes within rho of g, or None
    (p itself outside the disc)."""
    L = math.dist(p, q)
    if L == 0.0:
        return None
    ux, uy = (q[0] - p[0]) / L, (q[1] - p[1]) / L
    wx, wy = p[0] - g[0], p[1] - g[1]
    b = wx * ux + wy * uy
    disc = b * b - (wx * wx + wy * wy - rho * rho)
    if disc < 0.0:
        return None
    t = -b - math.sqrt(disc)
    return t if 0.0 <= t <= L else None


def _arc_entry(c, rad, a, span, sense, g, rho):
    """Angle travelled from a (sense +1 counter-clockwise, -1 clockwise,
    at most span) before the circle point comes within rho of g, or None."""
    D = math.dist(c, g)
    if D == 0.0:
        return 0.0 if rad <= rho else None
    kappa = (D * D + rad * rad - rho * rho) / (2.0 * rad * D)
    if kappa > 1.0:
        return None
    if kappa <= -1.0:
        return 0.0
    alpha = math.acos(kappa)
    phi = math.atan2(g[1] - c[1], g[0] - c[0])
    off = (phi - sense * alpha - a) * sense % (2.0 * math.pi)
    return off if off <= span else None


class _Graph:
    def __init__(self):
        self.points, self.circle, self.index = [], [], {}
        self.edges, self.ends = [], []

    def node(self, ci, p):
        key = (ci, round(p[0], 9), round(p[1], 9))
        if key not in self.index:
            self.index[key] = len(self.points)
            self.points.append(p)
            self.circle.append(ci)
            self.edges.append([])
            self.ends.append([])
        return self.index[key]


def _circles(m, r):
    out = []
    for o in m.obstacles:
        if isinstance(o, Polygon):
            out.extend((v, r) for v in o.points)
        elif isinstance(o, Circle):
            out.append((o.centre, o.r + r))
    return out


def plan(m, radius=ROBOT_RADIUS, goal_radius=GOAL_RADIUS):
    """The shortest path of the disc on map m, or None when there is none."""
    g, rho = m.goal, goal_radius
    if math.dist(m.start, g) <= rho:
        return Plan(0.0, [m.start], [])
    free = _Free(m, radius)
    circles = _circles(m, radius)
    start_ci, goal_ci = len(circles), len(circles) + 1
    circles += [(m.start, 0.0), (g, 0.0)]
    gr = _Graph()
    start = gr.node(start_ci, m.start)
    _add_segments(gr, free, circles, goal_ci, g, rho)
    _add_arcs(gr, free, circles, g, rho)
    return _dijkstra(gr, start, g, rho)


def _add_segments(gr, free, circles, goal_ci, g, rho):
    for i in range(len(circles)):
        for j in range(i + 1, len(circles)):
            for ti, tj in bitangents(circles[i][0], circles[i][1], circles[j][0], circles[j][1]):
                if j == goal_ci:
                    _add_end_segment(gr, free, gr.node(i, ti), tj, rho)
                    continue
                a, b = gr.node(i, ti), gr.node(j, tj)
                for u, p, q in ((a, ti, tj), (b, tj, ti)):
                    t = _segment_entry(p, q, g, rho)
                    if t is not None and t > 0.0:
                        e = _along(p, q, t)
                        if free.segment(p, e):
                            gr.ends[u].append((t, ("segment", p, e)))
                if free.segment(ti, tj):
                    L = math.dist(ti, tj)
                    gr.edges[a].append((b, L, ("segment", ti, tj)))
                    gr.edges[b].append((a, L, ("segment", tj, ti)))


def _add_end_segment(gr, free, u, g, rho):
    """Straight from node u toward the goal, ending on the goal disc."""
    p = gr.points[u]
    d = math.dist(p, g)
    if d > rho:
        e = _along(p, g, d - rho)
        if free.segment(p, e):
            gr.ends[u].append((d - rho, ("segment", p, e)))


def _add_arcs(gr, free, circles, g, rho):
    on = {}
    for u, ci in enumerate(gr.circle):
        if circles[ci][1] > 0.0:
            c = circles[ci][0]
            p = gr.points[u]
            on.setdefault(ci, []).append((math.atan2(p[1] - c[1], p[0] - c[0]), u))
    two_pi = 2.0 * math.pi
    for ci, nodes in on.items():
        c, rad = circles[ci]
        nodes.sort()
        n = len(nodes)
        for k in range(n):
            a1, u = nodes[k]
            a2, v = nodes[(k + 1) % n]
            span = (a2 - a1) % two_pi if n > 1 else two_pi
            if n > 1 and span > 1e-12 and free.arc(c, rad, a1, span):
                L = rad * span
                gr.edges[u].append((v, L, ("arc", c, rad, a1, span)))
                gr.edges[v].append((u, L, ("arc", c, rad, a2, -span)))
            # from u counter-clockwise, and from v clockwise, into the goal disc
            for w, a, sense in ((u, a1, 1.0), (v, a2, -1.0)):
                off = _arc_entry(c, rad, a, span, sense, g, rho)
                if off is not None and off > 0.0 and free.arc(c, rad, a, sense * off):
                    gr.ends[w].append((rad * off, ("arc", c, rad, a, sense * off)))


def _along(p, q, t):
    L = math.dist(p, q)
    return (p[0] + (q[0] - p[0]) * t / L, p[1] + (q[1] - p[1]) * t / L)


def _dijkstra(gr, start, g, rho):
    n = len(gr.points)
    dist = [math.inf] * n
    prev = [None] * n
    dist[start] = 0.0
    heap = [(0.0, start)]
    best, best_end = math.inf, None
    while heap:
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        if d >= best:
            break
        if math.dist(gr.points[u], g) <= rho:
            best, best_end = d, (u, None)
            continue
        for cost, geom in gr.ends[u]:
            if d + cost < best:
                best, best_end = d + cost, (u, geom)
        for v, L, geom in gr.edges[u]:
            if d + L < dist[v]:
                dist[v] = d + L
                prev[v] = (u, geom)
                heapq.heappush(heap, (d + L, v))
    if best_end is None:
        return None
    u, last = best_end
    geoms = [] if last is None else [last]
    while prev[u] is not None:
        u, geom = prev[u]
        geoms.append(geom)
    geoms.reverse()
    return _plan_of(best, gr.points[start], geoms)


def _plan_of(length, start, geoms):
    path, legs = [start], []
    for geom in geoms:
        if geom[0] == "segment":
            path.append(geom[2])
            legs.append(("segment", math.dist(geom[1], geom[2])))
        else:
            _, c, rad, a0, delta = geom
            step = 2.0 * math.acos(1.0 - DRAW_SAG / rad)
            k = max(1, int(math.ceil(abs(delta) / step)))
            for i in range(1, k + 1):
                a = a0 + delta * i / k
                path.append((c[0] + rad * math.cos(a), c[1] + rad * math.sin(a)))
            legs.append(("arc", rad * abs(delta)))
    return Plan(length, path, legs)


USAGE = """Shortest collision-free path of the robot disc (radius 0.2 m) from a
map's start to within 0.3 m of its goal (exact visibility graph over the
obstacles inflated by the radius; the module's docstring says how exact).

  it2 planner MAP [--json FILE] [--radius M] [--goal-radius M]

Prints the length in metres ("12.345678 m"); --json writes
{"map", "radius_m", "goal_radius_m", "length_m", "straight_m", "path"}.
Exit status: 0 a path, 1 no collision-free path, 2 bad usage or map.
"""


def main(argv):
    p = cli.Parser("it2 planner", USAGE)
    p.add_argument("map")
    p.add_argument("--json", metavar="FILE", help="write the path as JSON")
    p.add_argument("--radius", type=float, default=geometry.ROBOT_RADIUS)
    p.add_argument("--goal-radius", type=float, default=geometry.GOAL_RADIUS)
    a = p.parse_args(argv)
    try:
        m = geometry.load_map(a.map)
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"error: planner: {a.map}: {e}", file=sys.stderr)
        return 2
    result = plan(m, a.radius, a.goal_radius)
    if result is None:
        print(f"error: planner: {a.map}: no collision-free path to the goal", file=sys.stderr)
        return 1
    print("%.6f m" % result.length_m)
    if a.json:
        doc = {"map": a.map, "radius_m": a.radius, "goal_radius_m": a.goal_radius,
               "length_m": round(result.length_m, 6),
               "straight_m": round(math.dist(m.start, m.goal) - a.goal_radius, 6),
               "path": [[round(x, 6), round(y, 6)] for x, y in result.path]}
        atomic.write_json(a.json, doc)
    return 0

