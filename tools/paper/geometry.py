"""Map files (docs/simulator.md) as plain-Python geometry: convex polygons
and circles, with exact distances from points and segments to them.

A box becomes the polygon of its four corners; every polygon is stored
counter-clockwise. Distances are Euclidean, 0 when the point or segment
touches or enters the shape.
"""
import json
import math

ROBOT_RADIUS = 0.2   # m, the robot disc (docs/simulator.md)
GOAL_RADIUS = 0.3    # m, the goal is reached when the centre is this near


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

    def bounding_radius(self):
        return self.centre, self.r


class Map:
    """A loaded map: world size, start (x, y, theta), goal (x, y), shapes."""

    def __init__(self, doc, path=None):
        self.path = path
        self.name = doc["name"]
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
        return Polygon(box_corners(o["x"], o["y"], o["w"], o["h"], o.get("angle", 0.0)))
    raise ValueError("unknown obstacle type %r" % kind)


def box_corners(x, y, w, h, angle):
    c, s = math.cos(angle), math.sin(angle)
    out = []
    for dx, dy in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)):
        out.append((x + c * dx - s * dy, y + s * dx + c * dy))
    return out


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


def _cross(a, b, p):
    """z of (b - a) x (p - a): > 0 when p is left of a->b."""
    return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])


def _signed_area(pts):
    n = len(pts)
    return 0.5 * sum(pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1]
                     for i in range(n))
