"""Map files (docs/simulator.md) as drawable shapes, and the robot's
geometry: disc radius, beam directions, beam end points."""
import json
import math

RADIUS = 0.2          # robot disc, metres
GOAL_RADIUS = 0.3     # the goal counts as reached within this, metres
BEAMS = 15
RANGE_MAX = 5.0       # sensor range D, metres (frames carry their own)


class Map:
    """A map file: world size, start, goal and the obstacles, each as
    ("polygon", [(x, y), ...]) or ("circle", (x, y), r), in metres."""

    def __init__(self, doc, path=""):
        self.path = path
        self.name = doc.get("name", "")
        self.width = float(doc["width"])
        self.height = float(doc["height"])
        s = doc["start"]
        self.start = (float(s["x"]), float(s["y"]), float(s.get("theta", 0.0)))
        self.goal = (float(doc["goal"]["x"]), float(doc["goal"]["y"]))
        self.obstacles = [shape(o) for o in doc["obstacles"]]


def load_map(path):
    """Read a map file; raises ValueError with the file and the reason."""
    try:
        with open(path) as f:
            doc = json.load(f)
        return Map(doc, path)
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise ValueError("%s: cannot read map: %s" % (path, e)) from None


def shape(o):
    kind = o["type"]
    if kind == "circle":
        return ("circle", (float(o["x"]), float(o["y"])), float(o["r"]))
    if kind == "box":
        return ("polygon", box_corners(float(o["x"]), float(o["y"]), float(o["w"]),
                                       float(o["h"]), float(o.get("angle", 0.0))))
    if kind == "polygon":
        return ("polygon", [(float(x), float(y)) for x, y in o["points"]])
    raise ValueError("unknown obstacle type %r" % kind)


def box_corners(cx, cy, w, h, angle):
    """Corners of a w x h box centred on (cx, cy), turned by angle (rad)
    counter-clockwise, in counter-clockwise order."""
    c, s = math.cos(angle), math.sin(angle)
    out = []
    for dx, dy in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)):
        out.append((cx + c * dx - s * dy, cy + s * dx + c * dy))
    return out


def beam_angle(i):
    """Direction of beam i from the heading, rad: -90 deg (i = 0, rightmost)
    to +90 deg (i = 14)."""
    return math.radians(-90.0 + i * 180.0 / (BEAMS - 1))


def beam_ends(x, y, theta, ranges, range_max=RANGE_MAX):
    """End points of the beams of a robot at (x, y, theta). A range is
    measured from the body surface, so the beam reaches range + RADIUS from
    the centre. Yields (x_end, y_end, hit): hit is False when the beam saw
    nothing within range_max."""
    for i, r in enumerate(ranges):
        r = max(0.0, float(r))
        hit = r < range_max
        d = RADIUS + min(r, range_max)
        a = theta + beam_angle(i)
        yield x + d * math.cos(a), y + d * math.sin(a), hit


class View:
    """World metres to pixels: the world [0, w] x [0, h] drawn with y up in
    an image of scale px/m plus a margin in pixels on each side."""

    def __init__(self, world_map, scale, margin=10):
        self.map = world_map
        self.scale = float(scale)
        self.margin = margin
        self.width = int(round(world_map.width * scale)) + 2 * margin
        self.height = int(round(world_map.height * scale)) + 2 * margin

    @classmethod
    def fit(cls, world_map, longest_px, margin=10):
        """The scale that makes the longer side of the world longest_px."""
        return cls(world_map, longest_px / max(world_map.width, world_map.height), margin)

    def px(self, x, y):
        return (self.margin + x * self.scale,
                self.margin + (self.map.height - y) * self.scale)

    def pts(self, points):
        return [self.px(x, y) for x, y in points]

    def box(self, x, y, r):
        """Bounding box (x0, y0, x1, y1) in pixels of a circle of radius r m."""
        cx, cy = self.px(x, y)
        d = r * self.scale
        return (cx - d, cy - d, cx + d, cy + d)
