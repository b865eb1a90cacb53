"""A live window on a run: the map, the robot disc, its beams, its path
(earlier episodes fading behind it) and the episode, step and outcome,
from the IT2_POSE, IT2_SENSORS and IT2_EPISODE channels.

  it2 watch [--map FILE] [--lcm URL] [--size PX] [--trail N] [--seconds S]
              [--range-origin centre|surface]

It only listens: the lockstep between simulator and controller never waits
for it. Watch a `make run LCM_URL=...` or a `it2 replay LOG`. Prints one
summary line when closed (window, Ctrl-C, or after --seconds).

One run at a time: it follows the run id of the first run it hears and
ignores (counts) the messages of any other until that run is over (its
done frame, or 2 s without a word); messages failing their size or CRC
check (docs/simulator.md) are counted and never drawn.
"""
import argparse
import collections
import math
import select
import signal
import struct
import time
import tkinter as tk

import lcm
from it2nav import episode_event_t, robot_pose_t, sensor_frame_t

from it2lab.common import cli, lcm_url, lcmwire, paths
from it2lab.viz import palette as P
from it2lab.viz import world
from it2lab.viz.runlog import OUTCOMES

FRAME_SEQ = struct.Struct(">i")  # after the 8-byte fingerprint and int64 utime
RUN_ID = struct.Struct(">q")     # the run_id of every message: before ctl_id (frames), tag, crc
FRAME_RUN_AT = -28               # sensor_frame_t: run_id, ctl_id, tag[8], crc end it
OTHER_RUN_AT = -20               # robot_pose_t, episode_event_t: run_id, tag[8], crc
RUN_OVER_S = 2.0                 # a run not heard of this long is over
TICK_MS = 30          # how often queued messages are taken in
DRAIN_S = 0.025       # at most this long taking them in per tick
REDRAW_S = 0.05       # at most 20 redraws a second
QUEUE = 20000         # messages LCM keeps per channel between ticks


class Run:
    """What the window has heard of the run so far."""

    def __init__(self):
        self.pose = None
        self.last_seq = -1
        self.episode = None
        self.eval = False
        self.path = []                         # pixel coords, flat, current episode
        self.trails = collections.deque()      # (pixel coords, eval) of earlier episodes
        self.frames = collections.deque(maxlen=32)   # (seq, raw sensor_frame_t)
        self.last_end = None                   # the latest end event
        self.eval_end = None
        self.eval_index = None                 # from an event with eval = 1
        self.goals = 0
        self.ended = 0                         # training episodes ended
        self.done = False
        self.counts = collections.Counter()
        self.episodes_seen = set()
        self.run_id = None                     # the run followed
        self.heard = 0.0                       # when it was last heard (monotonic)


class Watch:
    def __init__(self, root, world_map, url, size, trail, range_origin="centre"):
        self.root, self.map, self.url, self.trail = root, world_map, url, trail
        self.range_origin = range_origin       # where the run's ranges are measured from
        self.view = world.View.fit(world_map, size)
        self.run = Run()
        self.dirty = True
        self.last_draw = 0.0
        self.rate = (time.monotonic(), 0, 0.0)   # (t, poses, poses/s)
        self.stop = False
        self.other = 0                         # messages of other runs, ignored
        self.bad = 0                           # messages failing their size or CRC

        root.title("it2nav watch: %s  %s" % (world_map.name or world_map.path, url))
        root.configure(bg=P.BACKGROUND)
        self.canvas = tk.Canvas(root, width=self.view.width, height=self.view.height,
                                bg=P.BACKGROUND, highlightthickness=0)
        self.canvas.pack(side=tk.TOP)
        self.status = tk.Label(root, text="", justify=tk.LEFT, anchor="w", bg=P.BACKGROUND,
                               fg=P.TEXT, font=("DejaVu Sans Mono", 10))
        self.status.pack(side=tk.TOP, fill=tk.X, padx=8, pady=(0, 6))
        self.draw_map()
        self.path_item = self.canvas.create_line(0, 0, 0, 0, fill=P.PATH, width=2, state="hidden")
        self.trail_items = []
        self.beam_items = [self.canvas.create_line(0, 0, 0, 0, fill=P.BEAM_HIT, state="hidden")
                           for _ in range(world.BEAMS)]
        self.robot_item = self.canvas.create_oval(0, 0, 0, 0, fill=P.ROBOT, outline=P.ROBOT,
                                                  state="hidden")
        self.heading_item = self.canvas.create_line(0, 0, 0, 0, fill=P.HEADING, width=2,
                                                    state="hidden")

        self.lc = lcm.LCM(lcm_url.listen_url(url))
        for ch, fn in (("IT2_POSE", self.on_pose), ("IT2_SENSORS", self.on_frame),
                       ("IT2_EPISODE", self.on_event)):
            self.lc.subscribe(ch, fn).set_queue_capacity(QUEUE)
        self.fd = self.lc.fileno()

    def draw_map(self):
        c, v, m = self.canvas, self.view, self.map
        x0, y0 = v.px(0.0, m.height)
        x1, y1 = v.px(m.width, 0.0)
        c.create_rectangle(x0, y0, x1, y1, outline=P.BORDER, width=2)
        for ob in m.obstacles:
            if ob[0] == "circle":
                c.create_oval(*v.box(ob[1][0], ob[1][1], ob[2]), fill=P.OBSTACLE, outline=P.OBSTACLE)
            else:
                c.create_polygon(*[q for p in v.pts(ob[1]) for q in p], fill=P.OBSTACLE,
                                 outline=P.OBSTACLE)
        c.create_oval(*v.box(m.goal[0], m.goal[1], world.GOAL_RADIUS), fill=P.GOAL, outline=P.GOAL)
        c.create_oval(*v.box(m.start[0], m.start[1], world.RADIUS), outline=P.START, width=2)

    # --- LCM handlers: keep them cheap, the drawing happens at most 20/s ---

    def ours(self, cls, data, run_at):
        """Whether data is a whole message of the run followed (a new run
        is followed once the last one is over)."""
        r = self.run
        if len(data) != lcmwire.size_of(cls) or not lcmwire.crc_ok(data):
            self.bad += 1
            return False
        run_id = RUN_ID.unpack_from(data, len(data) + run_at)[0]
        now = time.monotonic()
        if r.run_id is None or run_id == r.run_id:
            r.run_id, r.heard = run_id, now
            return True
        if r.done or now - r.heard > RUN_OVER_S:
            self.reset()
            self.run.run_id, self.run.heard = run_id, now
            return True
        self.other += 1
        return False

    def on_pose(self, channel, data):
        if not self.ours(robot_pose_t, data, OTHER_RUN_AT):
            return
        p = robot_pose_t.decode(data)
        if p.seq < self.run.last_seq:    # a replay began again
            run_id = self.run.run_id
            self.reset()
            self.run.run_id, self.run.heard = run_id, time.monotonic()
        r = self.run
        r.counts["pose"] += 1
        if p.seq == r.last_seq:          # a resend
            return
        r.last_seq = p.seq
        if p.episode != r.episode:
            self.new_episode(p.episode)
        r.pose = p
        r.path.extend(self.view.px(p.x_m, p.y_m))
        self.dirty = True

    def on_frame(self, channel, data):
        if not self.ours(sensor_frame_t, data, FRAME_RUN_AT):
            return
        self.run.counts["frame"] += 1
        self.run.done = self.run.done or bool(data[FRAME_RUN_AT - 1])  # done: just before run_id
        self.run.frames.append((FRAME_SEQ.unpack_from(data, 16)[0], data))
        self.dirty = True

    def on_event(self, channel, data):
        if not self.ours(episode_event_t, data, OTHER_RUN_AT):
            return
        r = self.run
        e = episode_event_t.decode(data)
        r.counts["event"] += 1
        if e.eval:
            r.eval_index = e.episode
            r.eval = r.eval or e.episode == r.episode
        if e.kind in OUTCOMES:
            r.last_end = e
            if e.eval:
                r.eval_end = e
            else:
                r.ended += 1
                r.goals += e.kind == episode_event_t.GOAL
        self.dirty = True

    def reset(self):
        self.run = Run()
        for item in self.trail_items:
            self.canvas.delete(item)
        self.trail_items = []

    def new_episode(self, index):
        r = self.run
        if len(r.path) >= 4:
            r.trails.append((r.path, r.eval))
            while len(r.trails) > self.trail:
                r.trails.popleft()
        r.path = []
        r.episode = index
        r.eval = index == r.eval_index
        r.episodes_seen.add(index)
        self.redraw_trails()

    def redraw_trails(self):
        for item in self.trail_items:
            self.canvas.delete(item)
        self.trail_items = []
        for coords, was_eval in self.run.trails:
            self.trail_items.append(self.canvas.create_line(
                *coords, fill=P.EVAL if was_eval else P.TRAIL, width=1))
        for item in self.trail_items:
            self.canvas.tag_lower(item, self.path_item)

    # --- the loop ---

    def tick(self):
        if self.stop:
            self.root.quit()
            return
        t0 = time.monotonic()
        while time.monotonic() - t0 < DRAIN_S:
            if not select.select([self.fd], [], [], 0)[0]:
                break
            self.lc.handle()
        now = time.monotonic()
        if self.dirty and now - self.last_draw >= REDRAW_S:
            self.draw()
            self.last_draw = now
            self.dirty = False
        elif now - self.last_draw >= 1.0:
            self.draw_status()
            self.last_draw = now
        self.root.after(TICK_MS, self.tick)

    def frame_for(self, seq):
        """The sensor frame published with pose seq, else the latest."""
        for s, data in reversed(self.run.frames):
            if s == seq:
                return sensor_frame_t.decode(data)
        return sensor_frame_t.decode(self.run.frames[-1][1]) if self.run.frames else None

    def draw(self):
        r, c, v = self.run, self.canvas, self.view
        if r.pose is None:
            self.draw_status()
            return
        p = r.pose
        f = self.frame_for(p.seq)
        if f is not None:
            r.eval = r.eval or bool(f.eval)
            r.done = r.done or bool(f.done)
        if len(r.path) >= 4:
            c.coords(self.path_item, *r.path)
            c.itemconfigure(self.path_item, state="normal", fill=P.EVAL if r.eval else P.PATH,
                            width=3 if r.eval else 2)
        cx, cy = v.px(p.x_m, p.y_m)
        if f is not None:
            ends = world.beam_ends(p.x_m, p.y_m, p.theta_rad, f.ranges_m, f.range_max_m,
                                   self.range_origin)
            for item, (ex, ey, hit) in zip(self.beam_items, ends):
                c.coords(item, cx, cy, *v.px(ex, ey))
                c.itemconfigure(item, state="normal", fill=P.BEAM_HIT if hit else P.BEAM_FREE)
        c.coords(self.robot_item, *v.box(p.x_m, p.y_m, world.RADIUS))
        rr = world.RADIUS * v.scale
        c.coords(self.heading_item, cx, cy, cx + rr * math.cos(p.theta_rad),
                 cy - rr * math.sin(p.theta_rad))
        for item in (self.robot_item, self.heading_item):
            c.itemconfigure(item, state="normal")
            c.tag_raise(item)
        self.draw_status(f)

    def draw_status(self, f=None):
        r = self.run
        t, n, rate = self.rate
        now = time.monotonic()
        if now - t >= 1.0:
            rate = (r.counts["pose"] - n) / (now - t)
            self.rate = (now, r.counts["pose"], rate)
        lines = []
        if r.pose is None:
            lines.append("waiting for IT2_POSE on %s" % self.url)
        else:
            p = r.pose
            lines.append("episode %d  %s  step %d  sim time %.1f s" % (
                p.episode, "EVALUATION" if r.eval else "training", p.step, p.utime / 1e6))
            near = (" nearest %.2f m" % min(f.ranges_m)) if f is not None else ""
            lines.append("x %.2f  y %.2f  heading %.0f deg  v %.2f m/s%s" % (
                p.x_m, p.y_m, math.degrees(p.theta_rad), p.v_mps, near))
        e = r.last_end
        last = ("last: episode %d %s in %d steps, reward %.2f" % (
            e.episode, OUTCOMES[e.kind], e.steps, e.reward)) if e else "last: none yet"
        lines.append("%s   goals %d/%d" % (last, r.goals, r.ended))
        if r.done:
            ev = r.eval_end
            lines.append("run over%s" % (": eval %s in %d steps" % (OUTCOMES[ev.kind], ev.steps)
                                          if ev else ""))
        else:
            lines.append("%s  %d poses, %.0f/s" % (self.url, r.counts["pose"], rate))
        self.status.configure(text="\n".join(lines))

    def summary(self):
        r = self.run
        eps = sorted(r.episodes_seen)
        e = r.last_end
        return ("watch: %d poses, %d frames, %d events; episodes %s; last: %s; done %s" % (
            r.counts["pose"], r.counts["frame"], r.counts["event"],
            "%d-%d" % (eps[0], eps[-1]) if eps else "none",
            "episode %d%s %s in %d steps" % (e.episode, " (eval)" if e.eval else "",
                                             OUTCOMES[e.kind], e.steps) if e else "none",
            "yes" if r.done else "no")
            + (", %d of other runs ignored" % self.other if self.other else "")
            + (", %d corrupt dropped" % self.bad if self.bad else ""))


def main(argv):
    ap = cli.Parser("it2 watch", __doc__)
    ap.add_argument("--map", default=paths.DEFAULT_MAP,
                    help="map file of the run (default maps/default.json)")
    ap.add_argument("--lcm", default=lcm_url.DEFAULT_URL, help="LCM URL (default %(default)s)")
    ap.add_argument("--size", type=int, default=640, help="pixels of the map's longer side")
    ap.add_argument("--trail", type=int, default=5, help="earlier episodes to keep drawn")
    ap.add_argument("--seconds", type=float, help="close after S seconds")
    ap.add_argument("--range-origin", choices=world.ORIGINS, default="centre",
                    help="where the run measures ranges from, as its it2sim --range-origin "
                         "(default %(default)s, it2sim's): the beams are drawn from there")
    a = ap.parse_args(argv)
    try:
        world_map = world.load_map(a.map)
    except ValueError as e:
        paths.fail("watch", str(e), 2)
    try:
        root = tk.Tk()
    except tk.TclError as e:
        paths.fail("watch", "no display: %s (run under X, or xvfb-run)" % e)
    try:
        w = Watch(root, world_map, a.lcm, max(100, a.size), max(0, a.trail), a.range_origin)
    except (RuntimeError, OSError) as e:
        paths.fail("watch", "cannot listen on %s: %s (try `make lcm-net`)" % (a.lcm, e))

    def stop(*_):
        w.stop = True
    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)
    root.protocol("WM_DELETE_WINDOW", stop)
    if a.seconds is not None:
        root.after(int(a.seconds * 1000), stop)
    root.after(0, w.tick)
    root.mainloop()
    print(w.summary(), flush=True)
