"""Runs in the standard viewers: an LCM log converted to Foxglove's MCAP
and to a ROS 2 bag (it2 mcap), each read back with its own
reader (mcap, rosbags), and the live server (it2 foxglove) seen
by a WebSocket client.

Prints CMocka-like summary lines so scripts/run-tests counts each case.
Usage: run_viewers.py [SUBSTRING...]
"""
import base64
import json
import math
import os
import socket
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "lib"))
import cmocka_runner  # noqa: E402
from it2lab.common import geometry, lcm_url  # noqa: E402
from it2lab import mcap_export as mx  # noqa: E402

MAP = os.path.join(ROOT, "maps", "default.json")
TMP = tempfile.mkdtemp(prefix="it2-viewers-")
LOG = os.path.join(TMP, "run.lcmlog")
CASES = []
case = cmocka_runner.collector(CASES)


def recorded():
    """A short run (2 training episodes and the greedy one) recorded once."""
    if not os.path.exists(LOG):
        subprocess.run([sys.executable, "-m", "it2lab", "log", "--out", LOG, "--",
                        "--map", MAP, "--algo", "it2fnn-q", "--episodes", "2", "--seed", "1",
                        "--quiet", "--out", os.path.join(TMP, "run")],
                       check=True, capture_output=True, timeout=120)
    return LOG


def converted():
    out, bag = os.path.join(TMP, "run.mcap"), os.path.join(TMP, "bag")
    if not os.path.exists(out):
        p = subprocess.run([sys.executable, "-m", "it2lab", "mcap", recorded(), "--out", out,
                            "--ros2", bag], capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, p.stderr
    return out, bag


def read_mcap(path):
    from mcap.reader import make_reader
    with open(path, "rb") as f:
        r = make_reader(f)
        names = {c.topic: r.get_summary().schemas[c.schema_id].name
                 for c in r.get_summary().channels.values()}
        msgs = [(ch.topic, m.log_time, m.data) for _, ch, m in r.iter_messages(log_time_order=False)]
    return names, msgs


@case
def test_the_mcap_file_has_foxgloves_schemas_on_the_five_topics():
    names, _ = read_mcap(converted()[0])
    assert names == {"/scan": "foxglove.LaserScan", "/tf": "foxglove.FrameTransforms",
                     "/map": "foxglove.SceneUpdate", "/it2/command": "it2nav.Command",
                     "/it2/episode": "it2nav.Episode"}, names


@case
def test_no_frame_pose_command_or_event_of_the_log_is_lost():
    run = mx.read_log(recorded())
    _, msgs = read_mcap(converted()[0])
    counts = {}
    for topic, _, _ in msgs:
        counts[topic] = counts.get(topic, 0) + 1
    assert counts["/scan"] == len(run.frames) > 100, (counts, len(run.frames))
    assert counts["/tf"] == len(run.poses) == len(run.frames)
    assert counts["/it2/command"] == len(run.commands) == len(run.frames)
    assert counts["/it2/episode"] == len(run.events) == 6      # 3 episodes, start and end
    assert counts["/map"] == 1


@case
def test_timestamps_never_go_back():
    _, msgs = read_mcap(converted()[0])
    times = [t for topic, t, _ in msgs]    # in file order
    assert all(a <= b for a, b in zip(times, times[1:]))


@case
def test_beam_end_points_are_where_the_geometry_module_puts_the_obstacles():
    run = mx.read_log(recorded())
    m = geometry.load_map(MAP)
    checked = 0
    for seq in sorted(run.frames)[::37]:
        f, p = run.frames[seq], run.poses[seq]
        expect = m.ranges((p.x_m, p.y_m, p.theta_rad))
        ends = geometry.beam_ends(p.x_m, p.y_m, p.theta_rad, mx.scan_ranges(f, "centre"))
        for i, (x, y, hit) in enumerate(ends):
            d = math.hypot(x - p.x_m, y - p.y_m)
            assert abs(d - expect[i]) < 2e-3, (seq, i, d, expect[i])
            checked += 1
    assert checked > 100, checked


@case
def test_the_ros2_bag_reads_back_with_rosbags_and_its_types():
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_HUMBLE)
    run = mx.read_log(recorded())
    with Reader(converted()[1]) as bag:
        types = {c.topic: (c.msgtype, c.msgcount) for c in bag.connections}
        assert types == {"/scan": ("sensor_msgs/msg/LaserScan", len(run.frames)),
                         "/cmd_vel": ("geometry_msgs/msg/Twist", len(run.commands)),
                         "/odom": ("nav_msgs/msg/Odometry", len(run.poses)),
                         "/tf": ("tf2_msgs/msg/TFMessage", len(run.poses))}, types
        conn = [c for c in bag.connections if c.topic == "/scan"]
        _, t, raw = next(bag.messages(connections=conn))
        scan = ts.deserialize_cdr(raw, "sensor_msgs/msg/LaserScan")
        assert len(scan.ranges) == 15 and abs(scan.angle_min + math.pi / 2) < 1e-6
        assert scan.header.frame_id == "base_link"


@case
def test_the_foxglove_layout_shows_only_topics_the_file_has():
    import re
    with open(os.path.join(ROOT, "docs", "foxglove-layout.json")) as f:
        layout = json.load(f)
    names, _ = read_mcap(converted()[0])
    text = json.dumps(layout["configById"])
    used = set(re.findall(r'"(/[a-z0-9_/]+)', text))
    assert used and used <= set(names), sorted(used - set(names))
    assert {"/scan", "/map", "/it2/command"} <= used


@case
def test_a_log_without_a_run_is_one_error_line_and_status_1():
    empty = os.path.join(TMP, "empty.lcmlog")
    import lcm
    log = lcm.EventLog(empty, "w", overwrite=True)
    log.write_event(0, "OTHER", b"x")
    log.close()
    p = subprocess.run([sys.executable, "-m", "it2lab", "mcap", empty, "--out",
                        os.path.join(TMP, "e.mcap"), "--map", MAP], capture_output=True, text=True)
    assert p.returncode == 1 and len(p.stderr.strip().splitlines()) == 1, (p.returncode, p.stderr)


# --- live -----------------------------------------------------------------

def ws_connect(port, timeout=10.0):
    deadline = time.monotonic() + timeout
    while True:
        try:
            s = socket.create_connection(("127.0.0.1", port), timeout=5)
            break
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.1)
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall(("GET / HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nUpgrade: websocket\r\n"
               "Connection: Upgrade\r\nSec-WebSocket-Key: %s\r\nSec-WebSocket-Version: 13\r\n"
               "Sec-WebSocket-Protocol: foxglove.sdk.v1, foxglove.websocket.v1\r\n\r\n"
               % (port, key)).encode())
    head = b""
    while b"\r\n\r\n" not in head:
        head += s.recv(1)
    assert b" 101 " in head.split(b"\r\n")[0], head
    return s


def ws_recv(s):
    def exact(n):
        b = b""
        while len(b) < n:
            chunk = s.recv(n - len(b))
            if not chunk:
                raise EOFError
            b += chunk
        return b
    b0, b1 = exact(2)
    n = b1 & 0x7f
    if n == 126:
        n = struct.unpack(">H", exact(2))[0]
    elif n == 127:
        n = struct.unpack(">Q", exact(8))[0]
    return b0 & 0x0f, exact(n)


def ws_send_text(s, text):
    data, mask = text.encode(), os.urandom(4)
    head = bytes([0x81]) + (bytes([0x80 | len(data)]) if len(data) < 126
                            else bytes([0x80 | 126]) + struct.pack(">H", len(data)))
    s.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))


@case
def test_a_websocket_client_of_the_live_server_receives_a_laser_scan():
    port = 20000 + int.from_bytes(os.urandom(2), "little") % 10000
    url = lcm_url.private_url()
    server = subprocess.Popen([sys.executable, "-m", "it2lab", "foxglove", "--map", MAP,
                               "--lcm", url, "--port", str(port)], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
    replay = None
    try:
        assert "serving" in server.stdout.readline()
        s = ws_connect(port)
        channels, sub = {}, None
        replay = subprocess.Popen([sys.executable, "-m", "it2lab", "replay",
                                   recorded(), "--lcm", url, "--speed", "4"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            op, data = ws_recv(s)
            if op == 1:
                msg = json.loads(data)
                if msg.get("op") == "advertise":
                    for c in msg["channels"]:
                        channels[c["id"]] = c
                        if c["topic"] == "/scan" and sub is None:
                            assert c["schemaName"] == "foxglove.LaserScan", c
                            sub = 7
                            ws_send_text(s, json.dumps({"op": "subscribe", "subscriptions": [
                                {"id": sub, "channelId": c["id"]}]}))
            elif op == 2 and data[0] == 1 and sub is not None:
                assert struct.unpack("<I", data[1:5])[0] == sub
                return   # a LaserScan came
        raise AssertionError("no LaserScan within 30 s (channels: %s)" % sorted(
            c["topic"] for c in channels.values()))
    finally:
        for p in (replay, server):
            if p is not None and p.poll() is None:
                p.terminate()
                p.wait(timeout=10)


def main(argv):
    import shutil
    return cmocka_runner.main(CASES, argv, finish=lambda failed: shutil.rmtree(TMP, True))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
