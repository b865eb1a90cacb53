"""The one plain-Python geometry of it2nav: map files (docs/simulator.md)
as convex polygons and circles with exact distances, and the robot's beams
(directions, end points, the noiseless ranges a map gives). The robot's
numbers are hal.h's, through common.robot.

A box becomes the polygon of its four corners; every polygon is stored
counter-clockwise. Distances are Euclidean, 0 when the point or segment
touches or enters the shape.

Ranges: it2sim measures them from the robot's centre by default, or from
its body surface (`--range-origin surface`); ORIGINS names both, and every
function here that turns a range into a distance from the centre, or back,
takes the origin (default "centre").
"""
import json
import math

from . import robot

ROBOT_RADIUS = robot.ROBOT_RADIUS_M   # m, the robot disc
GOAL_RADIUS = robot.GOAL_RADIUS_M     # m, the goal is reached when the centre is this near
BEAMS = robot.BEAMS
RANGE_MAX = robot.RANGE_MAX_M         # sensor range D, m (frames carry their own)
beam_angle = robot.beam_angle

ORIGINS = ("centre", "surface")       # it2sim --range-origin


def origin_offset(origin):
    """Metres from the robot's centre to where a range is measured from."""
    if origin == "centre":
        return 0.0
    if origin == "surface":
        return ROBOT_RADIUS
    raise ValueError("range origin %r: need centre or surface" % (origin,))


class Polygon:
    def __init__(self, points):
        pts = [(float(x), float(y)) for x, y in points]
        if _signed_area(pts) < 0.0:
            pts.reverse()
        self.points = pts

    def edges(self):
        n = len(self.points)
        return [(self.points[i], self.points[(i + 1) % n]) for i in range(n)]

    def contains(self, p):
        return all(_cross(a, b, p) >= 0.0 for a, b in self.edges())

    def point_distance(self, p):
        if self.contains(p):
            return 0.0
        return min(point_segment_distance(p, a, b) for a, b in self.edges())

    def segment_distance(self, p, q):
        if self.contains(p) or self.contains(q):
            return 0.0
        return min(segment_segment_distance(p, q, a, b) for a, b in self.edges())

    def ray_distance(self, o, d):
        return min(ray_segment_distance(o, d, a, b) for a, b in self.edges())

    def bounding_radius(self):
        """(centre, radius) of a disc holding the polygon: for quick rejects."""
        n = len(self.points)
        cx = sum(x for x, _ in self.points) / n
        cy = sum(y for _, y in self.points) / n
        return (cx, cy), max(math.hypot(x - cx, y - cy) for x, y in self.points)


class Circle:
    def __init__(self, x, y, r):
        self.centre = (float(x), float(y))
        self.r = float(r)

    def point_distance(self, p):
        return max(0.0, math.dist(p, self.centre) - self.r)

    def segment_distance(self, p, q):
        return max(0.0, point_segment_distance(self.centre, p, q) - self.r)

    def ray_distance(self, o, d):
        return ray_circle_distance(o, d, self.centre, self.r)

    def bounding_radius(self):
        return self.centre, self.r


class Map:
    """A loaded map: world size, start (x, y) and start_theta, goal (x, y),
    shapes (Polygon or Circle)."""

    def __init__(self, doc, path=None):
        self.path = path
        self.name = doc.get("name", "")
        self.width = float(doc["width"])
        self.height = float(doc["height"])
        s = doc["start"]
        self.start = (float(s["x"]), float(s["y"]))
        self.start_theta = float(s.get("theta", 0.0))
        self.goal = (float(doc["goal"]["x"]), float(doc["goal"]["y"]))
        self.obstacles = [shape_of(o) for o in doc["obstacles"]]

    def clearance(self, p):
        """Distance from the point to the nearest obstacle or wall (m)."""
        walls = min(p[0], p[1], self.width - p[0], self.height - p[1])
        return min([walls] + [o.point_distance(p) for o in self.obstacles])

    def ray_distance(self, o, angle):
        """Distance along the ray from o (outside every obstacle) at angle
        (rad) to the first obstacle or wall, in closed form; inf if none."""
        d = (math.cos(angle), math.sin(angle))
        w, h = self.width, self.height
        best = min(ray_segment_distance(o, d, a, b) for a, b in
                   (((0.0, 0.0), (w, 0.0)), ((w, 0.0), (w, h)), ((w, h), (0.0, h)),
                    ((0.0, h), (0.0, 0.0))))
        for ob in self.obstacles:
            best = min(best, ob.ray_distance(o, d))
        return best

    def ranges(self, pose, origin="centre", range_max=RANGE_MAX):
        """The noiseless sensor of a robot at pose (x, y, theta): per beam,
        the distance to the first obstacle or wall from the origin,
        clipped to [0, range_max] (as it2sim's RangeSensor::read)."""
        x, y, th = pose
        off = origin_offset(origin)
        return [min(range_max, max(0.0, self.ray_distance((x, y), th + beam_angle(i)) - off))
                for i in range(BEAMS)]


def load_map(path):
    with open(path) as f:
        return Map(json.load(f), path)


def shape_of(o):
    kind = o["type"]
    if kind == "circle":
        return Circle(o["x"], o["y"], o["r"])
    if kind == "polygon":
        return Polygon(o["points"])
    if kind == "box":
        return Polygon(box_corners(float(o["x"]), float(o["y"]), float(o["w"]), float(o["h"]),
                                   float(o.get("angle", 0.0))))
    raise ValueError("unknown obstacle type %r" % kind)


def box_corners(cx, cy, w, h, angle):
    """Corners of a w x h box centred on (cx, cy), turned by angle (rad)
    counter-clockwise, in counter-clockwise order."""
    c, s = math.cos(angle), math.sin(angle)
    out = []
    for dx, dy in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)):
        out.append((cx + c * dx - s * dy, cy + s * dx + c * dy))
    return out


def beam_ends(x, y, theta, ranges, range_max=RANGE_MAX, origin="centre"):
    """End points of the beams of a robot at (x, y, theta) whose ranges are
    measured from origin ("centre", it2sim's default, or "surface": then
    a beam reaches range + ROBOT_RADIUS from the centre). Yields
    (x_end, y_end, hit): hit is False when the beam saw nothing within
    range_max (drawn to range_max)."""
    off = origin_offset(origin)
    for i, r in enumerate(ranges):
        r = max(0.0, float(r))
        hit = r < range_max
        d = off + min(r, range_max)
        a = theta + beam_angle(i)
        yield x + d * math.cos(a), y + d * math.sin(a), hit


def point_segment_distance(p, a, b):
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    den = dx * dx + dy * dy
    t = 0.0 if den == 0.0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / den))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


def segments_cross(p, q, a, b):
    """True when pq and ab cross at a point inside both (touching is not
    crossing; segment_segment_distance sees touching as distance 0)."""
    d1, d2 = _cross(a, b, p), _cross(a, b, q)
    d3, d4 = _cross(p, q, a), _cross(p, q, b)
    return d1 * d2 < 0.0 and d3 * d4 < 0.0


def segment_segment_distance(p, q, a, b):
    if segments_cross(p, q, a, b):
        return 0.0
    return min(point_segment_distance(p, a, b), point_segment_distance(q, a, b),
               point_segment_distance(a, p, q), point_segment_distance(b, p, q))


def ray_segment_distance(o, d, a, b):
    """t >= 0 where the ray o + t d (d a unit vector) meets segment ab, or inf."""
    ex, ey = b[0] - a[0], b[1] - a[1]
    den = d[0] * ey - d[1] * ex
    if abs(den) < 1e-15:
        return math.inf
    wx, wy = a[0] - o[0], a[1] - o[1]
    t = (wx * ey - wy * ex) / den
    u = (wx * d[1] - wy * d[0]) / den
    return t if t >= 0 and 0 <= u <= 1 else math.inf


def ray_circle_distance(o, d, c, r):
    """t >= 0 where the ray o + t d (d a unit vector, o outside the circle)
    first meets the circle about c of radius r, or inf."""
    fx, fy = o[0] - c[0], o[1] - c[1]
    b = fx * d[0] + fy * d[1]
    disc = b * b - (fx * fx + fy * fy - r * r)
    if disc < 0:
        return math.inf
    t = -b - math.sqrt(disc)
    return t if t >= 0 else math.inf


def _cross(a, b, p):
    """z of (b - a) x (p - a): > 0 when p is left of a->b."""
    return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])


def _signed_area(pts):
    n = len(pts)
    return 0.5 * sum(pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1]
                     for i in range(n))
