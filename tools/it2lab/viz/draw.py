"""Pillow drawing of the map, paths and the robot with its beams, for
render's GIF frames."""
import math

from PIL import Image, ImageDraw, ImageFont

from it2lab.viz import palette as P
from it2lab.viz.world import GOAL_RADIUS, RADIUS, RANGE_MAX, beam_ends


def font(size=12):
    try:
        return ImageFont.truetype("DejaVuSans.ttf", size)
    except OSError:
        return ImageFont.load_default()


def map_image(view, banner=0):
    """The map alone: world border, obstacles, start disc outline, goal
    disc; banner pixels of blank space above it for text."""
    m = view.map
    img = Image.new("RGB", (view.width, view.height + banner), P.BACKGROUND)
    d = ImageDraw.Draw(img)
    off = lambda pts: [(x, y + banner) for x, y in pts]
    x0, y0 = view.px(0.0, m.height)
    x1, y1 = view.px(m.width, 0.0)
    d.rectangle((x0, y0 + banner, x1, y1 + banner), outline=P.BORDER, width=2)
    for ob in m.obstacles:
        if ob[0] == "circle":
            b = view.box(ob[1][0], ob[1][1], ob[2])
            d.ellipse((b[0], b[1] + banner, b[2], b[3] + banner), fill=P.OBSTACLE)
        else:
            d.polygon(off(view.pts(ob[1])), fill=P.OBSTACLE)
    b = view.box(m.goal[0], m.goal[1], GOAL_RADIUS)
    d.ellipse((b[0], b[1] + banner, b[2], b[3] + banner), fill=P.GOAL)
    b = view.box(m.start[0], m.start[1], RADIUS)
    d.ellipse((b[0], b[1] + banner, b[2], b[3] + banner), outline=P.START, width=2)
    return img


def path(d, view, points, colour, width=2, banner=0):
    if len(points) >= 2:
        d.line([(x, y + banner) for x, y in view.pts(points)], fill=colour, width=width)


def robot(d, view, x, y, theta, ranges=None, range_max=RANGE_MAX, banner=0, origin="centre"):
    """The disc with a heading tick, and its beams when ranges are given
    (measured from origin: "centre", it2sim's default, or "surface")."""
    cx, cy = view.px(x, y)
    cy += banner
    if ranges is not None:
        for ex, ey, hit in beam_ends(x, y, theta, ranges, range_max, origin):
            px, py = view.px(ex, ey)
            d.line((cx, cy, px, py + banner), fill=P.BEAM_HIT if hit else P.BEAM_FREE, width=1)
    r = RADIUS * view.scale
    d.ellipse((cx - r, cy - r, cx + r, cy + r), fill=P.ROBOT)
    d.line((cx, cy, cx + r * math.cos(theta), cy - r * math.sin(theta)), fill=P.HEADING, width=2)
