"""SIL cases of a shared bus (docs/reliability.md): the run id, the pairing
of a run with one controller, the CRC and the seq rules on both sides, a
hostile publisher during a real run, two runs on one URL, and the
controller killed mid-run."""
import atexit
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

import lcm
from it2nav import episode_event_t, motor_command_t, robot_pose_t, sensor_frame_t

from ctl_cases import IT2NAV, ScriptedSim, drive
from runner import case, port
from silkit import (IT2SIM, MAPS, ROOT, Cmd, lcm_url, lcmwire, run_sim, wait_listening,
                    wheels)

EXPERIMENT = [sys.executable, "-m", "it2lab", "run"]   # `it2 run`
HOSTILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "hostile.py")
LANE = os.path.join(MAPS, "lane.json")
DEFAULT_MAP = os.path.join(ROOT, "maps", "default.json")


def write_key(path, key=None, mode=0o600):
    """A key file at path (a fresh key unless given), as it2 run
    writes one; returns path."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, mode)
    os.write(fd, os.urandom(lcmwire.KEY_BYTES) if key is None else key)
    os.close(fd)
    os.chmod(path, mode)   # past the umask
    return path


def short_run(args=()):
    return ["--episodes", "0", "--max-steps", "3", "--quiet"] + list(args)


# --- the simulator's side ------------------------------------------------

@case
def test_every_message_of_a_run_carries_its_run_id_and_a_matching_crc():
    run = run_sim(LANE, port(), None, ["--episodes", "1", "--max-steps", "3", "--quiet"])
    assert run.returncode == 0, run.stderr
    assert run.rejected == [], run.rejected[:3]
    ids = {m.run_id for m in run.calls + run.frames + run.poses + run.events}
    assert len(ids) == 1 and 0 not in ids, ids
    assert run.frames and all(f.ctl_id == run.ctl_id for f in run.frames)


@case
def test_the_run_id_is_new_for_every_run_whatever_the_seed():
    a = run_sim(LANE, port(), None, short_run(["--seed", "5"]), out=True)
    b = run_sim(LANE, port(), None, short_run(["--seed", "5"]), out=True)
    assert a.returncode == b.returncode == 0, (a.stderr, b.stderr)
    assert a.frames[0].run_id != b.frames[0].run_id
    assert a.out_bytes == b.out_bytes, "the run id reached the results"


@case
def test_the_first_frame_calls_for_a_controller_and_waits_for_a_claim():
    run = run_sim(LANE, port(), None, short_run())
    assert run.returncode == 0, run.stderr
    call = run.calls[0]
    assert (call.seq, call.step, call.ctl_id, call.done) == (0, 0, 0, 0)
    first = run.frames[0]
    assert first.seq == 0 and first.ctl_id == run.ctl_id
    assert first.ranges_m == call.ranges_m and first.utime == call.utime


@case
def test_commands_of_another_run_or_controller_or_with_a_bad_crc_or_seq_are_dropped_and_counted():
    # Every frame gets four bad commands to drive, then the good one, a stop.
    def policy(f):
        return [Cmd(1.0, 1.0, run_id=lcmwire.new_id()), Cmd(1.0, 1.0, ctl_id=lcmwire.new_id()),
                Cmd(1.0, 1.0, bad_crc=True), Cmd(1.0, 1.0, seq=f.seq + (1 << 29)), Cmd()]
    run = run_sim(LANE, port(), policy, short_run(), out=True)
    assert run.returncode == 0, run.stderr
    xs = {round(p.x_m, 6) for p in run.poses}
    assert xs == {1.0}, "a dropped command moved the robot: %s" % xs
    d = run.out["dropped"]
    answered = 4  # steps 0..3
    for k in ("wrong_run", "other_controller", "bad_crc", "unexpected_seq"):
        assert d[k] >= answered, d
    assert d["undecodable"] == 0, d
    assert d["bad_tag"] == 0, d
    line = [l for l in run.stderr.splitlines() if "dropped motor commands" in l]
    assert len(line) == 1 and re.search(r"\d+ bad CRC, \d+ wrong run id, \d+ other controller, "
                                        r"\d+ unexpected seq, 0 bad tag", line[0]), run.stderr


@case
def test_padded_and_truncated_commands_are_undecodable():
    def noise(lc, f):
        m = motor_command_t()
        m.seq, m.left_mps, m.right_mps, m.q = f.seq, 1.0, 1.0, [0.0] * 5
        m.run_id, m.ctl_id = f.run_id, f.ctl_id
        good = lcmwire.seal(m)
        lc.publish("IT2_MOTORS", good + b"\0")
        lc.publish("IT2_MOTORS", good[:-1])
    run = run_sim(LANE, port(), lambda f: Cmd(), short_run(), out=True, extra=noise)
    assert run.returncode == 0, run.stderr
    assert {round(p.x_m, 6) for p in run.poses} == {1.0}
    assert run.out["dropped"]["undecodable"] >= 8, run.out["dropped"]


@case
def test_a_quiet_bus_drops_nothing():
    run = run_sim(LANE, port(), lambda f: Cmd(*wheels(1.0, 0.0)),
                  ["--episodes", "1", "--max-steps", "5", "--quiet"], out=True)
    assert run.returncode == 0 and run.stderr == "", run.stderr
    assert set(run.out["dropped"].values()) == {0}, run.out["dropped"]
    assert run.out["aborted"] is None


@case
def test_silent_controller_ends_the_episode_as_aborted_stops_and_sends_the_done_frames():
    run = run_sim(LANE, port(), lambda f: Cmd(*wheels(1.0, 0.0)) if f.seq < 6 else None,
                  ["--episodes", "3", "--max-steps", "3", "--peer-timeout", "1", "--quiet"],
                  out=True)
    assert run.returncode == 3, (run.returncode, run.stderr)
    # episode 0: frames 0..3; episode 1: frames 4, 5 answered, 6 not
    assert run.out["complete"] is False and run.out["eval"] is None
    assert run.out["aborted"] == {"index": 1, "eval": False, "outcome": "aborted", "steps": 2,
                                  "reward": 0, "sim_time_s": 0.2}, run.out["aborted"]
    assert [e["index"] for e in run.out["episodes"]] == [0]
    last = run.events[-1]
    assert (last.kind, last.episode, last.steps) == (episode_event_t.ABORTED, 1, 2), last.kind
    done = [f for f in run.frames if f.done]
    assert len(done) == 3 and done[0].seq == 7, [f.seq for f in done]
    stop = [p for p in run.poses if p.seq == 7]
    assert stop and stop[-1].v_mps == 0.0 and stop[-1].omega_radps == 0.0
    assert math.isclose(stop[-1].x_m, run.pose_for(6).x_m), "moved after the last command"


# --- the controller's side ----------------------------------------------

def call_until_claimed(sim, call, wait=5.0):
    """Publishes the call every 0.1 s (the controller may still be starting)
    until a claim comes."""
    t0 = time.monotonic()
    while not sim.claims and time.monotonic() - t0 < wait:
        sim.publish(call)
        sim.listen(0.1)
    assert sim.claims, "no claim within %g s" % wait


@case
def test_controller_claims_the_call_and_acts_only_on_frames_naming_it():
    sim = ScriptedSim()
    call = sim.make(0)
    call_until_claimed(sim, call)
    sim.listen(0.2)
    assert sim.answers == [], sim.answers
    claim = sim.claims[0]
    assert (claim.claim, claim.seq, claim.run_id, claim.action) == (1, 0, sim.run_id, -1)
    assert claim.ctl_id != 0 and claim.left_mps == claim.right_mps == 0.0
    sim.publish(call, ctl_id=lcmwire.new_id())   # names someone else: not ours
    sim.listen(0.3)
    assert [c for c, _ in sim.answers if c.seq == 0] == []
    cmd, _ = sim.exchange(call)
    assert (cmd.run_id, cmd.ctl_id, cmd.claim) == (sim.run_id, claim.ctl_id, 0)
    assert cmd.action >= 0
    assert sim.finish(1) == 0, sim.stderr
    assert sim.rejected == [], "a command failed its CRC"


@case
def test_frames_of_another_run_with_a_bad_crc_or_an_unexpected_seq_never_reach_the_firmware():
    sim = ScriptedSim()
    drive(sim, 3)
    nan = [float("nan")] * 15    # a frame the firmware would answer with a stop
    good = sim.seal(sim.make(3, step=3, ranges=nan))
    for data in (sim.seal(sim.make(3, step=3, ranges=nan), run_id=lcmwire.new_id()),
                 sim.seal(sim.make(3, step=3, ranges=nan), ctl_id=lcmwire.new_id()),
                 good[:-1] + bytes([good[-1] ^ 0x10]),           # bad CRC
                 good + b"\0", good[:-3],                        # padded, truncated
                 sim.seal(sim.make(3 + (1 << 29), step=3, ranges=nan)),   # far ahead
                 sim.seal(sim.make(5, step=5, ranges=nan)),      # skips one
                 sim.seal(sim.make(1, step=1, ranges=nan))):     # old
        sim.lc.publish("IT2_SENSORS", data)
    sim.listen(0.3)
    assert [c.seq for c, _ in sim.answers if c.seq not in (0, 1, 2)] == []
    cmd, _ = sim.exchange(sim.make(3, step=3, goal=4.7))
    assert cmd.action >= 0, "the firmware saw a forged frame"
    assert sim.finish(4) == 0, sim.stderr
    assert "bad sensor frame" not in sim.stderr, sim.stderr
    assert ("it2nav: dropped sensor frames: 2 undecodable, 2 wrong run id, 1 bad CRC, "
            "3 unexpected seq, 0 bad tag") in sim.stderr.splitlines(), sim.stderr


@case
def test_controller_that_loses_the_claim_lets_that_run_go_and_claims_the_next():
    sim = ScriptedSim(["--timeout", "5"])
    call = sim.make(0)
    call_until_claimed(sim, call)
    other = lcmwire.new_id()             # the run went on with another controller
    sim.publish(call, ctl_id=other)
    sim.publish(sim.make(1, step=1), ctl_id=other)
    sim.listen(0.2)
    n = len(sim.claims)
    sim.publish(call, ctl_id=0)          # that run's stale call: let go, not claimed again
    sim.listen(0.2)
    assert len(sim.claims) == n and sim.answers == [], (len(sim.claims), sim.answers)
    sim.run_id, sim.ctl_id = lcmwire.new_id(), 0   # a second run calls
    cmd, _ = sim.exchange(sim.make(0))
    assert cmd.run_id == sim.run_id and cmd.action >= 0
    assert sim.finish(1) == 0, sim.stderr


@case
def test_two_controllers_on_one_run_the_first_claim_drives_and_the_other_never_acts():
    p = port()
    url = lcm_url(p)
    with tempfile.TemporaryDirectory() as tmp:
        errs = [open(os.path.join(tmp, "ctl%d" % i), "w+") for i in (0, 1)]
        key = write_key(os.path.join(tmp, "key"))   # both hold the run's key
        # --verbose: the counters line, which names the loser's claim
        ctls = [subprocess.Popen([IT2NAV, "run", "--lcm", url, "--key-file", key, "--timeout",
                                  "2", "--verbose"], stdout=subprocess.DEVNULL, stderr=e)
                for e in errs]
        # Both must hear the call: one that subscribes after the first claim
        # never sees it, never claims, and the race is not tested.
        wait_listening([c.pid for c in ctls], p)
        out = os.path.join(tmp, "out.json")
        sim = subprocess.run([IT2SIM, "--map", LANE, "--lcm", url, "--key-file", key,
                              "--episodes", "2",
                              "--max-steps", "20", "--quiet", "--out", out],
                             capture_output=True, text=True, timeout=30)
        rcs = sorted(c.wait(timeout=10) for c in ctls)
        for e in errs:
            e.seek(0)
        texts = [e.read() for e in errs]
        assert sim.returncode == 0, sim.stderr
        assert rcs == [0, 3], (rcs, texts)  # the loser never got a frame of its own
        loser = texts[[c.returncode for c in ctls].index(3)]
        assert re.search(r"dropped sensor frames: 0 undecodable, [1-9]\d* wrong run id", loser), loser
        # It claimed too, and lost. (The simulator counts the losing claim
        # only if it arrives before the run is over: not asserted.)
        assert re.search(r" frames=0 .* host_claims=1 ", loser), loser
        r = json.load(open(out))
        assert r["complete"] is True, r


# --- real runs on a shared bus ------------------------------------------

def experiment(out, seed=3, episodes=20, url=None, extra=(), wait=True, **kw):
    cmd = [*EXPERIMENT, "--map", DEFAULT_MAP, "--algo", "it2fnn-q", "--episodes", str(episodes),
           "--seed", str(seed), "--noise", "0.05", "--out", out, *extra]
    if url:
        cmd += ["--lcm", url]
    if not wait:
        return subprocess.Popen(cmd, text=True, **kw)
    return subprocess.run(cmd + ["--quiet"], capture_output=True, text=True, timeout=120)


def result(out):
    with open(os.path.join(out, "result.json")) as f:
        return json.load(f)


_quiet = {}
_quiet_lock = threading.Lock()
QUIET_DIR = tempfile.mkdtemp(prefix="it2-quiet-")
atexit.register(shutil.rmtree, QUIET_DIR, ignore_errors=True)


def quiet_result(seed, episodes=10):
    """result.json of the run on a private URL of its own (a quiet bus), run
    once per suite for the cases that compare with it."""
    with _quiet_lock:
        if (seed, episodes) not in _quiet:
            out = os.path.join(QUIET_DIR, "seed%d-ep%d" % (seed, episodes))
            p = experiment(out, seed=seed, episodes=episodes)
            assert p.returncode == 0, p.stderr
            _quiet[(seed, episodes)] = result(out)
        return _quiet[(seed, episodes)]


def same_run(a, b, what):
    assert a["episodes"] == b["episodes"], "%s: the training episodes differ" % what
    assert a["eval"] == b["eval"], "%s: the greedy run differs" % what


def controller_drops(stderr):
    m = re.search(r"it2nav: dropped sensor frames: (\d+) undecodable, (\d+) wrong run id, "
                  r"(\d+) bad CRC, (\d+) unexpected seq, (\d+) bad tag", stderr)
    assert m, "no drop line of the controller: %s" % stderr
    return dict(zip(("undecodable", "wrong_run", "bad_crc", "unexpected_seq", "bad_tag"),
                    map(int, m.groups())))


@case
def test_a_hostile_publisher_on_the_bus_changes_nothing_and_every_drop_is_counted():
    url = lcm_url(port())
    with tempfile.TemporaryDirectory() as tmp:
        quiet, noisy = quiet_result(3), os.path.join(tmp, "noisy")
        stats = os.path.join(tmp, "hostile.json")
        h = subprocess.Popen([sys.executable, HOSTILE, "--lcm", url, "--stats", stats],
                             stdout=subprocess.PIPE, text=True)
        try:
            assert h.stdout.readline().strip() == "hostile: ready"
            t0 = time.monotonic()
            p = experiment(noisy, episodes=10, url=url)
            wall = time.monotonic() - t0
        finally:
            h.send_signal(signal.SIGTERM)
            h.wait(timeout=10)
        assert p.returncode == 0, p.stderr
        same_run(result(noisy), quiet, "hostile bus")
        sent = json.load(open(stats))["sent"]
        kinds = {k.split()[0] for k in sent}
        assert kinds == {"flip", "truncate", "pad", "other_run", "other_ctl", "bad_crc",
                         "seq_ahead", "random"}, sent
        ctl = controller_drops(p.stderr)
        with open(os.path.join(noisy, "sim.json")) as f:
            sim = json.load(f)["dropped"]
        # It has no key: every copy it made whole again (ids or seq changed,
        # the CRC recomputed) fails its tag before any other rule sees it.
        for side, d in (("controller", ctl), ("simulator", sim)):
            assert all(d[k] > 0 for k in ("undecodable", "bad_crc", "bad_tag")), \
                "%s dropped %s" % (side, d)
            assert d["wrong_run"] == 0, "%s dropped %s" % (side, d)
        assert sim["other_controller"] == sim["unexpected_seq"] == 0, sim
        print("(hostile: %d messages sent, %.1f s; controller dropped %s; simulator dropped %s)"
              % (sum(sent.values()), wall, ctl, sim))


def paired(url, timeout=10.0):
    """Waits until a run on url is paired with a controller (a frame names one)."""
    lc = lcm.LCM(url)
    seen = []

    def on_frame(_c, data):
        try:
            f = lcmwire.open_msg(sensor_frame_t, data)
        except lcmwire.Dropped:
            return
        if f.ctl_id != 0:
            seen.append(f.run_id)
    sub = lc.subscribe("IT2_SENSORS", on_frame)
    t0 = time.monotonic()
    while not seen and time.monotonic() - t0 < timeout:
        lc.handle_timeout(20)
    lc.unsubscribe(sub)
    assert seen, "no run on %s paired within %g s" % (url, timeout)


@case
def test_two_runs_on_one_url_both_complete_with_their_own_results():
    url = lcm_url(port())
    with tempfile.TemporaryDirectory() as tmp:
        refs = {seed: quiet_result(seed) for seed in (3, 4)}
        a = experiment(os.path.join(tmp, "a"), seed=3, episodes=10, url=url, wait=False,
                       extra=["--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        paired(url)   # B starts while A runs
        b = experiment(os.path.join(tmp, "b"), seed=4, episodes=10, url=url, wait=False,
                       extra=["--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        errs = [x.communicate(timeout=120)[1] for x in (a, b)]
        assert a.returncode == 0 and b.returncode == 0, errs
        same_run(result(os.path.join(tmp, "a")), refs[3], "run A (seed 3)")
        same_run(result(os.path.join(tmp, "b")), refs[4], "run B (seed 4)")


@case
def test_two_runs_started_at_once_on_one_url_pair_one_controller_each():
    url = lcm_url(port())
    with tempfile.TemporaryDirectory() as tmp:
        ref = quiet_result(3)
        runs = [experiment(os.path.join(tmp, n), seed=3, episodes=10, url=url, wait=False,
                           extra=["--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                for n in ("a", "b")]
        errs = [x.communicate(timeout=120)[1] for x in runs]
        assert [x.returncode for x in runs] == [0, 0], errs
        for n in ("a", "b"):
            same_run(result(os.path.join(tmp, n)), ref, "run " + n)


def children(pid):
    try:
        with open("/proc/%d/task/%d/children" % (pid, pid)) as f:
            return [int(c) for c in f.read().split()]
    except OSError:
        return []


def cmdline(pid):
    try:
        with open("/proc/%d/cmdline" % pid, "rb") as f:
            return f.read().split(b"\0")
    except OSError:
        return []


@case
def test_killed_controller_gives_an_aborted_episode_and_an_incomplete_result():
    url = lcm_url(port())
    lc = lcm.LCM(url)
    events, done = [], []

    def on_event(_c, data):
        events.append(episode_event_t.decode(data))

    def on_frame(_c, data):
        f = sensor_frame_t.decode(data)
        if f.done:
            done.append(f)
    lc.subscribe("IT2_EPISODE", on_event)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        exp = experiment(out, seed=1, episodes=200, url=url, wait=False,
                         extra=["--peer-timeout", "1"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
        lines = []
        reader = threading.Thread(target=lambda: lines.extend(exp.stdout), daemon=True)
        reader.start()
        t0 = time.monotonic()
        while len(lines) < 3 and time.monotonic() - t0 < 30:
            lc.handle_timeout(20)
        assert len(lines) >= 3, lines
        ctl = [c for c in children(exp.pid) if b"run" in cmdline(c)[1:2]]
        assert len(ctl) == 1, [cmdline(c) for c in children(exp.pid)]
        os.kill(ctl[0], signal.SIGKILL)
        lc.subscribe("IT2_SENSORS", on_frame)   # for the done frames
        while exp.poll() is None and time.monotonic() - t0 < 30:
            lc.handle_timeout(20)
        reader.join(5)
        err = exp.stderr.read()
        assert exp.returncode == 3, (exp.returncode, err)
        said = [l for l in err.splitlines() if "experiment" in l]
        assert len(said) == 1 and "run incomplete: the controller fell silent" in said[0], err
        r = result(out)
        assert r["complete"] is False and r["eval"] is None, r.get("complete")
        ab = r["aborted"]
        assert ab["outcome"] == "aborted" and ab["eval"] is False
        assert ab["index"] == len(r["episodes"]) >= 3, (ab, len(r["episodes"]))
        with open(os.path.join(out, "sim.json")) as f:
            assert json.load(f)["complete"] is False
        assert any(l.split(":")[1].split()[0] == "aborted" for l in lines if l.startswith("episode")), lines
    lc.handle_timeout(50)
    aborted = [e for e in events if e.kind == episode_event_t.ABORTED]
    assert len(aborted) == 1 and aborted[0].episode == ab["index"], [e.kind for e in events[-3:]]
    assert aborted[0].steps == ab["steps"]
    assert len(done) == 3, len(done)
