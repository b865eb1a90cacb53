"""Draw a recorded run: a PNG of every episode's path on the map (the
greedy evaluation path highlighted), and optionally an animated GIF of one
episode with the robot, its beams and its path.

  it2 render LOG [--map FILE] --out PNG [--gif GIF] [--episode N|eval|last]
               [--frames N] [--fps F] [--size PX] [--range-origin centre|surface]

--map defaults to the map noted in LOG.json (written by it2 log), else
maps/default.json; --range-origin (where the run's ranges are measured
from, so the GIF's beams are drawn from there) to the experiment's
--range-origin noted in LOG.json, else it2sim's default, centre. Prints
one line per file written.
"""
import argparse
import json
import os
import sys

from it2lab.common import cli, paths
from it2lab.common.extras import Missing, need

try:
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib import colors, patches
    from matplotlib import pyplot as plt
    from PIL import ImageDraw

    from it2lab.viz import draw
except ModuleNotFoundError as e:    # `it2 render --help` without the viz extra
    colors = patches = plt = ImageDraw = draw = Missing(e)
from it2lab.viz import palette as P
from it2lab.viz import world

try:
    from it2lab.viz import runlog     # lcm and the generated types
except ModuleNotFoundError as e:
    runlog = Missing(e)

TOOL = "render"


def map_for(log, given):
    if given:
        return given, None
    side = log + ".json"
    if os.path.isfile(side):
        try:
            with open(side) as f:
                m = json.load(f).get("map")
            if m:
                return (m if os.path.isabs(m) or os.path.exists(m)
                        else os.path.join(paths.ROOT, m)), None
        except (OSError, ValueError):
            pass
    return (os.path.join(paths.ROOT, "maps", "default.json"),
            "render: no map noted in %s: drawing maps/default.json (give --map)" % side)


def range_origin_for(log, given):
    """Where the logged run measured its ranges from: given, else the
    --range-origin of the experiment command noted in LOG.json, else
    it2sim's default (centre)."""
    if given:
        return given
    try:
        with open(log + ".json") as f:
            cmd = json.load(f).get("experiment") or []
    except (OSError, ValueError, AttributeError):
        return "centre"
    origin = "centre"
    for i, arg in enumerate(cmd):
        if arg == "--range-origin" and i + 1 < len(cmd):
            origin = cmd[i + 1]
        elif isinstance(arg, str) and arg.startswith("--range-origin="):
            origin = arg.split("=", 1)[1]
    return origin if origin in world.ORIGINS else "centre"


def pick(run, which):
    eps = run.ordered()
    if which == "eval":
        return run.eval_episode() or eps[-1]
    if which == "last":
        return eps[-1]
    try:
        return run.episodes[int(which)]
    except (ValueError, KeyError):
        paths.fail(TOOL, "--episode %s: not in the log (episodes %d-%d, eval, last)" % (
            which, eps[0].index, eps[-1].index), 2)


def describe(ep):
    if ep.outcome is None:
        return "cut short after %d steps" % max(0, len(ep.poses) - 1)
    return "%s in %d steps" % (ep.outcome, ep.steps)


def add_map(ax, m):
    ax.add_patch(patches.Rectangle((0, 0), m.width, m.height, fill=False, ec=P.BORDER, lw=1.5))
    for ob in m.obstacles:
        if ob[0] == "circle":
            ax.add_patch(patches.Circle(ob[1], ob[2], fc=P.OBSTACLE, ec="none"))
        else:
            ax.add_patch(patches.Polygon(ob[1], closed=True, fc=P.OBSTACLE, ec="none"))
    ax.add_patch(patches.Circle(m.goal, world.GOAL_RADIUS, fc=P.GOAL, ec="none", label="goal"))
    ax.add_patch(patches.Circle(m.start[:2], world.RADIUS, fill=False, ec=P.START, lw=1.5,
                                label="start"))


def render_png(run, m, out, size):
    train, ev = run.training(), run.eval_episode()
    w_in = 7.0
    fig, ax = plt.subplots(figsize=(w_in, w_in * m.height / m.width + 0.9), dpi=size / w_in)
    add_map(ax, m)
    cmap = matplotlib.colormaps["Blues"]
    norm = colors.Normalize(vmin=-0.3 * max(1, len(train)), vmax=max(1, len(train) - 1))
    for k, ep in enumerate(train):
        xy = ep.path()
        if len(xy) >= 2:
            ax.plot(*zip(*xy), color=cmap(norm(k)), lw=0.8, alpha=0.8,
                    label="training (light = early)" if k == len(train) - 1 else None)
    if ev is not None and len(ev.poses) >= 2:
        ax.plot(*zip(*ev.path()), color=P.EVAL, lw=2.4, label="evaluation: " + describe(ev))
        x, y = ev.path()[-1]
        ax.add_patch(patches.Circle((x, y), world.RADIUS, fc=P.ROBOT, ec="none", zorder=5,
                                    label="robot at the end"))
    goals = sum(1 for e in train if e.outcome == "goal")
    name = m.name or os.path.basename(m.path)
    ax.set_title("%s: %d training episodes, %d reached the goal" % (name, len(train), goals),
                 fontsize=10)
    ax.set_xlim(-0.2, m.width + 0.2)
    ax.set_ylim(-0.2, m.height + 0.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def render_gif(run, m, ep, out, frames, fps, size, origin="centre"):
    view = world.View.fit(m, size)
    banner = 22
    base = draw.map_image(view, banner)
    bd = ImageDraw.Draw(base)
    for other in run.training():
        if other is not ep:
            draw.path(bd, view, other.path(), P.TRAIL, 1, banner)
    poses = ep.poses
    n = len(poses)
    idx = sorted(set(int(round(i * (n - 1) / max(1, frames - 1))) for i in range(min(frames, n))))
    colour = P.EVAL if ep.eval else P.PATH
    fnt = draw.font(13)
    images = []
    for i in idx:
        img = base.copy()
        d = ImageDraw.Draw(img)
        seq, step, x, y, theta = poses[i]
        draw.path(d, view, [(p[2], p[3]) for p in poses[:i + 1]], colour, 3 if ep.eval else 2, banner)
        rng = ep.ranges.get(seq)
        draw.robot(d, view, x, y, theta, rng[0] if rng else None,
                   rng[1] if rng else world.RANGE_MAX, banner, origin)
        label = "episode %d%s  step %d" % (ep.index, " (eval)" if ep.eval else "", step)
        if i == n - 1:
            label += "  " + describe(ep)
        d.text((8, 4), label, fill=P.TEXT, font=fnt)
        images.append(img)
    ms = int(round(1000.0 / fps))
    durations = [ms] * (len(images) - 1) + [2000]
    images[0].save(out, save_all=True, append_images=images[1:], duration=durations, loop=0,
                   optimize=True)
    return len(images)


def main(argv):
    ap = cli.Parser("it2 render", __doc__)
    ap.add_argument("log")
    ap.add_argument("--map", help="map file (default: from LOG.json)")
    ap.add_argument("--out", required=True, help="PNG of all the paths")
    ap.add_argument("--gif", help="animated GIF of one episode")
    ap.add_argument("--episode", default="eval", help="episode of the GIF: N, eval (default), last")
    ap.add_argument("--frames", type=int, default=120, help="GIF frames at most (default 120)")
    ap.add_argument("--fps", type=float, default=20.0, help="GIF frames per second (default 20)")
    ap.add_argument("--size", type=int, default=560, help="pixels of the longer side (default 560)")
    ap.add_argument("--range-origin", choices=world.ORIGINS,
                    help="where the run measured ranges from (default: as noted in LOG.json, "
                         "else centre, it2sim's default)")
    a = ap.parse_args(argv)
    need(plt, runlog)
    if a.frames < 2 or not a.fps > 0 or a.size < 100:
        ap.error("need --frames >= 2, --fps > 0, --size >= 100")
    if not os.path.isfile(a.log):
        paths.fail(TOOL, "%s: no such log file" % a.log, 2)
    map_path, note = map_for(a.log, a.map)
    if note:
        print(note, file=sys.stderr)
    try:
        m = world.load_map(map_path)
    except ValueError as e:
        paths.fail(TOOL, str(e), 2)
    try:
        run = runlog.read(a.log)
    except (OSError, IOError, ValueError) as e:
        paths.fail(TOOL, "%s: not an LCM log: %s" % (a.log, e), 2)
    if not any(e.poses for e in run.ordered()):
        paths.fail(TOOL, "%s: no IT2_POSE messages in the log (%d messages)" % (
            a.log, sum(run.counts.values())), 2)
    for path in (a.out, a.gif):
        if path and os.path.dirname(path):
            os.makedirs(os.path.dirname(path), exist_ok=True)
    render_png(run, m, a.out, a.size * 1.6)
    print("render: wrote %s (%d episodes)" % (a.out, len(run.ordered())))
    if a.gif:
        ep = pick(run, a.episode)
        keep = ep.index
        run = runlog.read(a.log, ranges_of=lambda i: i == keep)
        n = render_gif(run, m, run.episodes[keep], a.gif, a.frames, a.fps, a.size,
                       range_origin_for(a.log, a.range_origin))
        print("render: wrote %s (episode %d, %s, %d frames)" % (a.gif, keep, describe(ep), n))
