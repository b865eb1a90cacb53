"""Map files (docs/simulator.md) as drawable shapes, and the view from
world metres to pixels. The robot's geometry (disc radius, goal radius,
beam directions and end points, box corners) is the one geometry module's,
tools/it2lab/common/geometry.py, re-exported here for the viewers."""
import json

from it2lab.common.geometry import (  # noqa: F401  (re-exported for the viewers)
    BEAMS,
    GOAL_RADIUS,
    ORIGINS,
    RANGE_MAX,
    ROBOT_RADIUS as RADIUS,
    Circle,
    beam_angle,
    beam_ends,
    box_corners,
    shape_of,
)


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
    """An obstacle of a map file as a drawable tuple, parsed by
    common.geometry.shape_of (boxes become their corners)."""
    s = shape_of(o)
    if isinstance(s, Circle):
        return ("circle", s.centre, s.r)
    return ("polygon", list(s.points))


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
