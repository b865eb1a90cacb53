"""Tests of the viewers and recorders: it2lab.viz geometry, it2 log,
it2 replay, it2 render, and it2 watch and it2 spy in an Xvfb
display of their own, each against a real short run over a private LCM URL.

Prints CMocka-like summary lines so scripts/run-tests counts each case.
Usage: run_viz.py [SUBSTRING...]   (run only cases whose name holds one)
"""
import json
import math
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import cmocka_runner  # noqa: E402
from vizkit import (IT2, MAP, TMP, TYPES_JAR, Display, Listener, PortCollision,  # noqa: E402
                    Recorded, colour_count, content_box, experiment, keep, need,
                    private_url, stop, tool)

from it2lab.viz import palette as P  # noqa: E402
from it2lab.viz import runlog, world  # noqa: E402

CASES = []
case = cmocka_runner.collector(CASES)
near = cmocka_runner.near


# --- geometry -------------------------------------------------------------

@case
def test_box_corners_turn_counter_clockwise_about_the_centre():
    c = world.box_corners(2.0, 1.0, 2.0, 1.0, math.pi / 2)
    # a quarter turn maps the (-1, -0.5) corner to (0.5, -1) about the centre
    want = [(2.5, 0.0), (2.5, 2.0), (1.5, 2.0), (1.5, 0.0)]
    for (x, y), (wx, wy) in zip(c, want):
        near(x, wx, 1e-12, "x")
        near(y, wy, 1e-12, "y")


@case
def test_beam_ends_are_range_plus_radius_from_the_centre_and_flag_free_beams():
    ranges = [1.0] * 15
    ranges[7] = 5.0          # nothing ahead within range
    ranges[0] = 7.5          # noise past D: still drawn to D
    ends = list(world.beam_ends(1.0, 2.0, math.pi / 2, ranges, 5.0, "surface"))
    assert len(ends) == 15
    x, y, hit = ends[7]
    near(x, 1.0, 1e-12, "front x")
    near(y, 2.0 + 5.2, 1e-12, "front y")
    assert not hit
    x, y, hit = ends[0]      # rightmost beam of a robot facing +y points along +x
    near(x, 1.0 + 5.2, 1e-12, "right x")
    assert not hit
    x, y, hit = ends[14]
    near(x, 1.0 - 1.2, 1e-12, "left x")
    near(y, 2.0, 1e-12, "left y")
    assert hit


@case
def test_beam_ends_are_range_from_the_centre_by_default_as_it2sim_measures():
    ranges = [1.0] * 15
    ranges[7] = 5.0
    ends = list(world.beam_ends(1.0, 2.0, math.pi / 2, ranges, 5.0))
    near(ends[7][1], 2.0 + 5.0, 1e-12, "front y")
    assert not ends[7][2]
    near(ends[14][0], 1.0 - 1.0, 1e-12, "left x")
    assert ends[14][2]


@case
def test_view_puts_the_world_origin_bottom_left_with_y_up():
    m = world.load_map(MAP)
    v = world.View.fit(m, 500, margin=10)
    assert (v.width, v.height) == (520, 520), (v.width, v.height)
    assert v.px(0, 0) == (10, 510) and v.px(10, 10) == (510, 10), (v.px(0, 0), v.px(10, 10))


@case
def test_every_shipped_map_loads_with_all_its_obstacles():
    maps = os.path.join(os.path.dirname(MAP))
    names = sorted(f for f in os.listdir(maps) if f.endswith(".json"))
    assert names, "no maps"
    for name in names:
        path = os.path.join(maps, name)
        with open(path) as f:
            doc = json.load(f)
        m = world.load_map(path)
        assert len(m.obstacles) == len(doc["obstacles"]), name
        assert all(s[0] in ("polygon", "circle") for s in m.obstacles), name


@case
def test_a_broken_map_is_a_value_error_naming_the_file():
    bad = os.path.join(TMP, "bad.json")
    with open(bad, "w") as f:
        f.write('{"width": 3')
    try:
        world.load_map(bad)
    except ValueError as e:
        assert bad in str(e), str(e)
    else:
        raise AssertionError("no error")


# --- log and replay -------------------------------------------------------

@case
def test_log_records_every_frame_pose_and_event_of_a_run():
    rec = Recorded.get()
    assert rec.seconds < 25, "recording took %.1f s" % rec.seconds
    assert "log: " in rec.proc.stdout and "done frame yes" in rec.proc.stdout, rec.proc.stdout
    with open(rec.log + ".json") as f:
        assert json.load(f)["map"] == MAP
    run = runlog.read(rec.log)
    with open(os.path.join(rec.run_dir, "sim.json")) as f:
        sim = json.load(f)
    eps = run.ordered()
    assert [e.index for e in eps] == list(range(len(sim["episodes"]) + 1)), [e.index for e in eps]
    for e, want in zip(eps, sim["episodes"]):
        assert (e.outcome, e.steps) == (want["outcome"], want["steps"]), (e.index, e.outcome)
        assert [p[1] for p in e.poses] == list(range(want["steps"] + 1)), "steps of %d" % e.index
    seqs = [p[0] for e in eps for p in e.poses]
    assert seqs == list(range(len(seqs))), "a pose is missing from the log"
    assert run.counts["IT2_EPISODE"] == 2 * len(eps), run.counts
    assert run.counts["IT2_MOTORS"] >= len(seqs), run.counts
    assert run.done


@case
def test_logged_eval_path_is_the_simulators_own():
    rec = Recorded.get()
    ev = runlog.read(rec.log).eval_episode()
    with open(os.path.join(rec.run_dir, "sim.json")) as f:
        want = json.load(f)["eval"]
    assert ev is not None and ev.eval
    assert (ev.outcome, ev.steps) == (want["outcome"], want["steps"])
    path = ev.path()
    assert len(path) == len(want["path"]), (len(path), len(want["path"]))
    for (x, y), (wx, wy) in zip(path, want["path"]):   # sim.json keeps 6 digits
        near(x, wx, 1e-4, "x")
        near(y, wy, 1e-4, "y")


@case
def test_replay_republishes_every_logged_message():
    # A listener with a deep queue: lcm-logger's (C default) may drop a few
    # of the bursts lcm-logplayer sends when it catches up with the clock.
    rec = Recorded.get()
    want = {k: v for k, v in runlog.read(rec.log).counts.items() if k.startswith("IT2_")}
    url = private_url()
    lis = Listener(url)
    try:
        p = tool("replay", rec.log, "--lcm", url)
        lis.wait_for(want)
    finally:
        lis.close()
    assert p.returncode == 0, p.stderr
    assert dict(lis.counts) == want, (dict(lis.counts), want)


@case
def test_replay_at_half_speed_takes_twice_the_recorded_time():
    rec = Recorded.get()
    run = runlog.read(rec.log)
    span = (run.last_utime - run.first_utime) / 1e6
    url = private_url()
    t0 = time.monotonic()
    p = tool("replay", rec.log, "--lcm", url, "--speed", "0.5", "--channels", "IT2_EPISODE")
    took = time.monotonic() - t0
    assert p.returncode == 0, p.stderr
    assert took >= 2 * span * 0.9, "took %.2f s for a %.2f s log at 0.5x" % (took, span)


@case
def test_replay_refuses_a_missing_log_with_one_line():
    p = tool("replay", os.path.join(TMP, "nothing.lcmlog"))
    assert p.returncode == 2, p.returncode
    assert p.stderr.startswith("error: replay: ") and "no such log file" in p.stderr, p.stderr


# --- render ---------------------------------------------------------------

@case
def test_render_draws_the_map_every_path_and_the_eval_path_highlighted():
    from PIL import Image
    rec = Recorded.get()
    out = os.path.join(TMP, "paths.png")
    p = tool("render", rec.log, "--out", out)
    assert p.returncode == 0, p.stderr
    img = Image.open(out).convert("RGB")
    assert img.size[0] >= 600 and img.size[1] >= 600, img.size
    for what, colour, least in (("obstacles", P.OBSTACLE, 5000), ("goal", P.GOAL, 300),
                                ("eval path", P.EVAL, 200), ("robot", P.ROBOT, 100)):
        n = colour_count(img, colour, 12)
        assert n >= least, "%s: %d pixels of %s" % (what, n, colour)


@case
def test_render_gif_animates_the_eval_episode_with_robot_and_beams():
    from PIL import Image, ImageSequence
    rec = Recorded.get()
    png, gif = os.path.join(TMP, "g.png"), os.path.join(TMP, "eval.gif")
    p = tool("render", rec.log, "--out", png, "--gif", gif, "--frames", "40")
    assert p.returncode == 0, p.stderr
    ev = runlog.read(rec.log).eval_episode()
    im = Image.open(gif)
    frames = [f.convert("RGB") for f in ImageSequence.Iterator(im)]
    assert len(frames) == min(40, len(ev.poses)), len(frames)
    assert "episode %d" % ev.index in p.stdout, p.stdout
    first, last = frames[0], frames[-1]
    assert colour_count(first, P.ROBOT, 12) >= 50, "no robot in the first frame"
    assert colour_count(last, P.BEAM_HIT, 30) + colour_count(last, P.BEAM_FREE, 12) >= 30, \
        "no beams in the last frame"
    assert colour_count(last, P.EVAL, 12) > colour_count(first, P.EVAL, 12), "the path did not grow"


@case
def test_render_gif_of_a_training_episode_by_index():
    rec = Recorded.get()
    gif = os.path.join(TMP, "ep0.gif")
    p = tool("render", rec.log, "--out", os.path.join(TMP, "e0.png"), "--gif", gif,
             "--episode", "0", "--frames", "10")
    assert p.returncode == 0, p.stderr
    assert "episode 0," in p.stdout and "10 frames" in p.stdout, p.stdout
    p = tool("render", rec.log, "--out", os.path.join(TMP, "e9.png"), "--gif", gif,
             "--episode", "99")
    assert p.returncode == 2 and "--episode 99: not in the log" in p.stderr, p.stderr


@case
def test_render_refuses_a_log_without_poses():
    import lcm
    path = os.path.join(TMP, "motors-only.lcmlog")
    log = lcm.EventLog(path, "w", overwrite=True)
    log.write_event(0, "IT2_MOTORS", b"\x00" * 40)
    log.close()
    p = tool("render", path, "--map", MAP, "--out", os.path.join(TMP, "none.png"))
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert "no IT2_POSE messages in the log" in p.stderr, p.stderr


# --- watch and spy, each in an Xvfb display of its own -----------------------

def start_watch(disp, url, seconds):
    need_tk()
    return subprocess.Popen([IT2, "watch",
                             "--lcm", url, "--map", MAP, "--seconds", str(seconds)],
                            env=disp.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def need_tk():
    try:
        import tkinter  # noqa: F401
    except ImportError:
        raise AssertionError("tkinter missing: `scripts/deps.sh viz` could not install python3-tk")


def wait_for_window(disp, timeout=10):
    """Until something is drawn on the black root window."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        img = disp.screenshot(os.path.join(TMP, "probe.png"))
        if content_box(img):
            return img
        time.sleep(0.2)
    raise AssertionError("no window appeared within %d s" % timeout)


@case
def test_watch_window_shows_map_robot_beams_and_path_of_a_live_run():
    url = private_url()
    with Display() as disp:
        w = start_watch(disp, url, 8)
        try:
            wait_for_window(disp)
            experiment(url, os.path.join(TMP, "watched"), episodes=2)
            time.sleep(1.0)
            img = disp.screenshot(os.path.join(TMP, "watch.png"))
            out, err = w.communicate(timeout=20)
        finally:
            stop(w)
    assert w.returncode == 0, err
    with open(os.path.join(TMP, "watched", "sim.json")) as f:
        sim = json.load(f)
    frames = sum(e["steps"] + 1 for e in sim["episodes"]) + sim["eval"]["steps"] + 1
    assert "episodes 0-2" in out and "(eval)" in out and "done yes" in out, out
    poses = int(out.split("watch: ")[1].split()[0])
    # every frame comes with a pose; a busy machine may drop some for the watch
    assert poses >= frames // 2, "heard %d poses of %d frames" % (poses, frames)
    # The goal disc (r 0.3 m) may have the robot (r 0.2 m) standing on it,
    # which hides up to 44 % of it.
    for what, colour, least in (("obstacles", P.OBSTACLE, 20000), ("goal", P.GOAL, 500),
                                ("robot", P.ROBOT, 150), ("eval path", P.EVAL, 100),
                                ("earlier paths", P.TRAIL, 200), ("beams", P.BEAM_HIT, 30)):
        n = colour_count(img, colour, 10)
        assert n >= least, "%s: %d pixels of %s in the window" % (what, n, colour)
    keep(img, "watch.png")


@case
def test_watch_follows_a_replayed_log_and_publishes_nothing():
    rec = Recorded.get()
    run = runlog.read(rec.log)
    url = private_url()
    with Display() as disp:
        w = start_watch(disp, url, 6)
        try:
            wait_for_window(disp)
            lis = Listener(url)
            time.sleep(1.0)   # the watch alone: nothing may be heard
            lis.close()
            p = tool("replay", rec.log, "--lcm", url, "--speed", "0.5")
            out, err = w.communicate(timeout=20)
        finally:
            stop(w)
    assert dict(lis.counts) == {}, "the watch published: %s" % dict(lis.counts)
    assert p.returncode == 0, p.stderr
    assert w.returncode == 0, err
    ev = run.eval_episode()
    assert "episodes 0-%d" % ev.index in out and "done yes" in out, out
    assert "episode %d (eval) %s in %d steps" % (ev.index, ev.outcome, ev.steps) in out, out
    poses = int(out.split("watch: ")[1].split()[0])
    # it may drop when the machine is busy; it must not invent any
    assert run.counts["IT2_POSE"] // 2 <= poses <= run.counts["IT2_POSE"], (poses, run.counts)


@case
def test_watch_without_a_display_fails_with_one_line():
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    p = subprocess.run([IT2, "watch",
                        "--seconds", "1"], env=env, capture_output=True, text=True, timeout=30)
    assert p.returncode == 1, (p.returncode, p.stderr)
    assert p.stderr.startswith("error: watch: no display"), p.stderr


def text_bands(img, x0, x1, y0, y1):
    """Rows of text: runs of pixel rows with dark pixels between x0 and x1."""
    g = img.convert("L")
    bands, inside = 0, False
    for y in range(y0, y1):
        dark = any(g.getpixel((x, y)) < 96 for x in range(x0, x1))
        if dark and not inside:
            bands += 1
        inside = dark
    return bands


@case
def test_spy_lists_every_channel_with_the_types_decoded():
    need("java")
    assert os.path.isfile(TYPES_JAR), \
        "%s missing: no JDK to build it (`scripts/deps.sh viz` installs one)" % TYPES_JAR
    url = private_url()
    log = open(os.path.join(TMP, "spy.out"), "w+")
    with Display() as disp:
        spy = subprocess.Popen([IT2, "spy",
                                "--lcm", url], env=disp.env, stdout=log, stderr=subprocess.STDOUT)
        try:
            before = wait_for_window(disp, 20)
            t0 = time.monotonic()
            while "LCM: " not in open(log.name).read() and time.monotonic() - t0 < 10:
                time.sleep(0.2)
            time.sleep(0.5)
            before = disp.screenshot(os.path.join(TMP, "spy0.png"))
            experiment(url, os.path.join(TMP, "spied"), episodes=3)
            time.sleep(1.5)
            img = disp.screenshot(os.path.join(TMP, "spy.png"))
        finally:
            stop(spy)
    text = open(log.name).read()
    assert "Found 4 LCM types" in text, "the spy did not load the it2nav types: %s" % text[-500:]
    box = content_box(img)
    assert box and box[2] - box[0] > 300, "blank screenshot: %s" % (box,)
    x0, y0, x1, y1 = box
    col = (x0 + 2, x0 + (x1 - x0) // 6)      # the Channel column
    rows0 = text_bands(before, col[0], col[1], y0, y0 + 200)
    rows1 = text_bands(img, col[0], col[1], y0, y0 + 200)
    # the header, then IT2_EPISODE, IT2_MOTORS, IT2_POSE, IT2_SENSORS, LCM_SELF_TEST
    assert rows1 - rows0 >= 4, "channel rows: %d before the run, %d after" % (rows0, rows1)
    keep(img, "spy.png")


# --- runner -----------------------------------------------------------------

def _finish(failed):
    if failed:
        print("logs, screenshots and images kept in %s" % TMP)
    else:
        shutil.rmtree(TMP, ignore_errors=True)


def main(argv):
    return cmocka_runner.main(CASES, argv, retry=(PortCollision,), finish=_finish)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
