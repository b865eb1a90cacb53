"""Software-in-the-loop kit: run it2sim against a scripted controller over
LCM, and plain-Python geometry of map files to check its answers against.

The controller behaves like the real one: it claims the run (the frame
that calls for a controller), answers every frame once with a motor command
of the same seq carrying the run id, its own ctl_id, the tag and the CRC,
answers a repeated seq with its cached command, and expects no answer to a
done frame. The run is keyed as it2 run keys one: a fresh 32-byte
key in a 0600 file handed to it2sim --key-file; the kit signs with it and
drops what it did not sign (run_sim(key=False): it2sim --insecure).
"""
import json
import math
import os
import subprocess
import tempfile
import time

import lcm
from it2nav import episode_event_t, motor_command_t, robot_pose_t, sensor_frame_t

IT2SIM = os.environ.get("IT2SIM", "build/host/it2sim")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAPS = os.path.join(ROOT, "tests", "sil", "maps")

# The robot's numbers and the map geometry: hal.h's robot block through
# it2lab.common (robot, geometry), never a copy.
from it2lab.common import geometry, lcmwire, robot  # noqa: E402

RADIUS = robot.ROBOT_RADIUS_M
WHEEL_BASE = robot.WHEEL_BASE_M
DT = robot.DT_S
RANGE = robot.RANGE_MAX_M
BEAMS = robot.BEAMS
GOAL_RADIUS = robot.GOAL_RADIUS_M
beam_angle = robot.beam_angle


def lcm_url(port):
    """A URL of its own per test: runs on other ports never hear it; ttl=0
    keeps the traffic on this machine."""
    return "udpm://239.255.76.67:%d?ttl=0" % port


def wait_listening(pids, port, timeout=10.0):
    """Returns once every process in pids holds a UDP socket on port (LCM
    binds it when the process subscribes): a process started is not yet one
    that hears the bus, and on a loaded machine it may take seconds."""
    t0 = time.monotonic()
    while True:
        bound = _udp_inodes(port)
        waiting = [p for p in pids if not bound & _socket_inodes(p)]
        if not waiting:
            return
        if time.monotonic() - t0 > timeout:
            raise AssertionError("pids %s bound no socket on port %d within %g s"
                                 % (waiting, port, timeout))
        time.sleep(0.02)


def _udp_inodes(port):
    inodes = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(table) as f:
                rows = f.read().splitlines()[1:]
        except OSError:
            continue
        for row in rows:
            cols = row.split()
            if int(cols[1].rsplit(":", 1)[1], 16) == port:
                inodes.add(cols[9])
    return inodes


def _socket_inodes(pid):
    fds = "/proc/%d/fd" % pid
    inodes = set()
    try:
        names = os.listdir(fds)
    except OSError:
        return inodes  # exited: the caller's wait fails on its timeout
    for name in names:
        try:
            target = os.readlink(os.path.join(fds, name))
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[len("socket:["):-1])
    return inodes


def wheels(v, omega):
    """(left, right) wheel speeds for forward speed v and turn rate omega."""
    return v - omega * WHEEL_BASE / 2, v + omega * WHEEL_BASE / 2


class Cmd:
    """A scripted answer. seq=None answers the frame's own seq; run_id and
    ctl_id None are the run's and the controller's own; bad_crc sends it
    with its CRC off by one bit."""

    def __init__(self, left=0.0, right=0.0, reward=0.0, seq=None, run_id=None, ctl_id=None,
                 bad_crc=False, unsigned=False):
        self.left, self.right, self.reward, self.seq = left, right, reward, seq
        self.run_id, self.ctl_id, self.bad_crc = run_id, ctl_id, bad_crc
        self.unsigned = unsigned   # no tag (all 0), the CRC right: a forger without the key


class Run:
    """What one it2sim run did, as the controller saw it."""

    def __init__(self):
        self.frames = []       # every sensor_frame_t addressed to us, repeats included
        self.raw_frames = []   # their bytes
        self.calls = []        # frames that called for a controller (we claimed them)
        self.rejected = []     # (channel, bytes) of messages failing their size, CRC or tag
        self.ctl_id = None     # our controller id
        self.poses = []
        self.events = []
        self.returncode = None
        self.stdout = ""
        self.stderr = ""
        self.out = None        # parsed --out, when asked for
        self.out_bytes = None
        self.elapsed = 0.0
        self.key = None        # the run's key (None: --insecure)

    def unique_frames(self):
        seen, out = set(), []
        for f in self.frames:
            if f.seq not in seen:
                seen.add(f.seq)
                out.append(f)
        return out

    def pose_for(self, seq):
        return next(p for p in self.poses if p.seq == seq)

    def episode_frames(self, episode):
        return [f for f in self.unique_frames() if f.episode == episode and not f.done]


def run_sim(map_path, port, policy=None, args=(), out=False, timeout=30.0, extra=None,
            key=True):
    """Runs it2sim on map_path with a scripted controller.

    policy(frame) -> Cmd, a list of Cmd (all published), or None (no answer
    this time; asked again when the frame is repeated). Default: stop.
    extra(lc, frame) is called before the answer, e.g. to publish noise.
    key: True, a run keyed as it2 run keys one; False, it2sim
    --insecure (the kit then signs nothing and checks no tag).
    """
    with lcmwire.key_file() as (key_path, run_key):
        if not key:
            key_path = run_key = None
        return _run_sim(map_path, port, policy, args, out, timeout, extra, key_path, run_key)


def _run_sim(map_path, port, policy, args, out, timeout, extra, key_path, key):
    policy = policy or (lambda f: Cmd())
    url = lcm_url(port)
    lc = lcm.LCM(url)
    run = Run()
    run.key = key
    answered = {}
    pairing = lcmwire.Pairing(key=key)
    run.ctl_id = pairing.ctl_id

    def publish(cmd, frame):
        m = motor_command_t()
        m.utime = frame.utime
        m.seq = frame.seq if cmd.seq is None else cmd.seq
        m.left_mps, m.right_mps = cmd.left, cmd.right
        m.action = -1
        m.q = [0.0] * 5
        m.reward = cmd.reward
        m.errors = 0
        data = pairing.stamp(m)
        if cmd.run_id is not None or cmd.ctl_id is not None:
            m.run_id = pairing.run_id if cmd.run_id is None else cmd.run_id
            m.ctl_id = pairing.ctl_id if cmd.ctl_id is None else cmd.ctl_id
            data = lcmwire.seal(m, key)
        if cmd.unsigned:
            data = lcmwire.reseal(data)
        if cmd.bad_crc:
            data = data[:-1] + bytes([data[-1] ^ 1])
        lc.publish("IT2_MOTORS", data)

    def checked(cls, channel, data):
        try:
            return lcmwire.open_msg(cls, data, key)
        except lcmwire.Dropped:
            run.rejected.append((channel, bytes(data)))
            return None

    def on_frame(channel, data):
        f = checked(sensor_frame_t, channel, data)
        if f is None:
            return
        verdict = pairing.take(f)
        if verdict == "claim":
            run.calls.append(f)
            lc.publish("IT2_MOTORS", pairing.claim_for(f, motor_command_t))
            return
        if verdict is None:
            return
        run.frames.append(f)
        run.raw_frames.append(bytes(data))
        if f.done:
            return
        if f.seq in answered:
            for c in answered[f.seq]:
                publish(c, f)
            return
        if extra:
            extra(lc, f)
        cmds = policy(f)
        if cmds is None:
            return
        cmds = cmds if isinstance(cmds, list) else [cmds]
        answered[f.seq] = cmds
        for c in cmds:
            publish(c, f)

    def on_other(cls, into):
        def handler(channel, data):
            m = checked(cls, channel, data)
            if m is not None:
                into.append(m)
        return handler

    lc.subscribe("IT2_SENSORS", on_frame)
    lc.subscribe("IT2_POSE", on_other(robot_pose_t, run.poses))
    lc.subscribe("IT2_EPISODE", on_other(episode_event_t, run.events))

    with tempfile.TemporaryDirectory() as tmp:
        out_path = os.path.join(tmp, "out.json")
        cmd = [IT2SIM, "--map", map_path, "--lcm", url]
        cmd += ["--key-file", key_path] if key_path else ["--insecure"]
        cmd += list(args)
        if out:
            cmd += ["--out", out_path]
        so = open(os.path.join(tmp, "stdout"), "w+")
        se = open(os.path.join(tmp, "stderr"), "w+")
        t0 = time.monotonic()
        proc = subprocess.Popen(cmd, stdout=so, stderr=se)
        try:
            while proc.poll() is None:
                if time.monotonic() - t0 > timeout:
                    proc.kill()
                    raise AssertionError("it2sim did not finish within %g s" % timeout)
                lc.handle_timeout(20)
            run.elapsed = time.monotonic() - t0
            while lc.handle_timeout(30) > 0:
                pass  # what was still in flight (the done frames)
        finally:
            if proc.poll() is None:
                proc.kill()
            proc.wait()
        run.returncode = proc.returncode
        so.seek(0)
        se.seek(0)
        run.stdout, run.stderr = so.read(), se.read()
        so.close()
        se.close()
        if out and os.path.exists(out_path):
            with open(out_path, "rb") as f:
                run.out_bytes = f.read()
            run.out = json.loads(run.out_bytes)
    return run


def check_map(path):
    """it2sim --check: (returncode, stdout, stderr)."""
    p = subprocess.run([IT2SIM, "--map", path, "--check"], capture_output=True, text=True,
                       timeout=10)
    return p.returncode, p.stdout, p.stderr


# --- plain geometry of a map, independent of Box2D -----------------------
# (tools/it2lab/common/geometry.py; maps are the JSON documents, as loaded here)

def load(path):
    with open(path) as f:
        return json.load(f)


def _geo(m):
    """m (a map document, or a geometry.Map already) as a geometry.Map."""
    return m if isinstance(m, geometry.Map) else geometry.Map(m)


def clearance(m, p):
    """Distance from point p to the nearest obstacle or wall."""
    return _geo(m).clearance(p)


def solvable(m, cell=0.1, goal_radius=GOAL_RADIUS):
    """Breadth-first search over grid points whose clearance leaves room for
    the disc plus half a diagonal cell, so a straight move between two
    neighbouring free points is collision-free."""
    g = _geo(m)
    need = RADIUS + cell * math.sqrt(2) / 2 + 1e-6
    nx, ny = int(g.width / cell) + 1, int(g.height / cell) + 1
    free = {}

    def is_free(i, j):
        if (i, j) not in free:
            free[(i, j)] = g.clearance((i * cell, j * cell)) >= need
        return free[(i, j)]

    (sx, sy), (gx, gy) = g.start, g.goal
    starts = [(i, j) for i in range(nx) for j in range(ny)
              if math.hypot(i * cell - sx, j * cell - sy) <= cell and is_free(i, j)]
    todo, seen = list(starts), set(starts)
    while todo:
        i, j = todo.pop()
        if math.hypot(i * cell - gx, j * cell - gy) <= goal_radius:
            return True
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                q = (i + di, j + dj)
                if q not in seen and 0 <= q[0] < nx and 0 <= q[1] < ny and is_free(*q):
                    seen.add(q)
                    todo.append(q)
    return False


def ray_distance(m, origin, angle):
    """Distance along a ray from origin (outside every obstacle) to the
    first obstacle or wall, solved in closed form."""
    return _geo(m).ray_distance(origin, angle)


def expected_ranges(m, pose, origin="surface"):
    """The noiseless sensor model: per beam, the distance from origin
    ("surface", what the geometry cases run it2sim with, or "centre") to
    the first obstacle or wall, clipped to [0, RANGE]."""
    return _geo(m).ranges(pose, origin, RANGE)
