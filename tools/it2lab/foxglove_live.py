"""A running or replayed run, live in Foxglove: the run's LCM traffic
served over the Foxglove WebSocket protocol (foxglove-sdk's server), on
the channels of it2lab.mcap_export (docs/viewers.md).

  it2 foxglove --map MAP [--lcm URL] [--port 8765]
        [--host 127.0.0.1] [--range-origin centre|surface]

Open Foxglove, "Open connection", ws://HOST:PORT (docs/foxglove-layout.json
lays out the map, the robot, the beams and the Q values). Time stamps are
the wall clock's: a live view. The map is sent again every second, for a
viewer that connects late. Each frame, pose and command is sent once (a
resend is dropped); a new run on the URL follows on. Ctrl-C or SIGTERM
stops it. Exit status: 0, 1 when LCM or the port cannot be opened, 2 on
bad usage.
"""
import argparse
import os
import signal
import sys
import time

from it2lab import mcap_export as mx
from it2lab.common import cli

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"


class Live:
    def __init__(self, channels):
        self.ch = channels
        self.frames = {}     # seq -> frame of the current run, for its command
        self.run_id = None
        self.last = {"IT2_SENSORS": -1, "IT2_POSE": -1, "IT2_MOTORS": -1, "IT2_EPISODE": -1}

    def fresh(self, channel, m):
        """True the first time a message of the current run is seen."""
        run = getattr(m, "run_id", None)
        if channel != "IT2_MOTORS" and run != self.run_id:
            self.run_id = run
            self.frames.clear()
            self.last = {k: -1 for k in self.last}
        if run != self.run_id or m.seq <= self.last[channel]:
            return False
        self.last[channel] = m.seq
        return True

    def take(self, channel, m):
        now = time.time_ns()
        if channel == "IT2_SENSORS" and not m.done:
            self.frames[m.seq] = m
            if len(self.frames) > 64:
                self.frames.pop(min(self.frames))
            self.ch.log_frame(m, now)
        elif channel == "IT2_POSE":
            self.ch.log_pose(m, now)
        elif channel == "IT2_MOTORS" and not m.claim and m.seq >= 0:
            self.ch.log_command(m, self.frames.get(m.seq), now)
        elif channel == "IT2_EPISODE":
            self.ch.log_event(m, now)


def main(argv):
    ap = cli.Parser("it2 foxglove", __doc__)
    ap.add_argument("--map", required=True)
    ap.add_argument("--lcm", default=DEFAULT_URL, help="LCM URL (default: LCM's)")
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=8765)
    ap.add_argument("--range-origin", choices=("centre", "surface"), default="centre")
    a = ap.parse_args(argv)
    import foxglove
    import lcm
    from it2nav import episode_event_t, motor_command_t, robot_pose_t, sensor_frame_t
    types = {"IT2_SENSORS": sensor_frame_t, "IT2_POSE": robot_pose_t,
             "IT2_MOTORS": motor_command_t, "IT2_EPISODE": episode_event_t}
    try:
        m = mx.geometry.load_map(a.map)
        lc = lcm.LCM(a.lcm)
    except (OSError, ValueError, RuntimeError) as e:
        print("error: foxglove_live: %s" % e, file=sys.stderr)
        return 1
    ctx = foxglove.Context()
    try:
        server = foxglove.start_server(name="it2nav", host=a.host, port=a.port, context=ctx)
    except Exception as e:  # noqa: BLE001  (the SDK raises its own for a busy port)
        print("error: foxglove_live: cannot serve on %s:%d: %s" % (a.host, a.port, e),
              file=sys.stderr)
        return 1
    live = Live(mx.Channels(ctx, a.range_origin))

    def on(channel, data):
        try:
            msg = mx.lcmwire.open_msg(types[channel], data)
        except mx.lcmwire.Dropped:
            return
        if live.fresh(channel, msg):
            live.take(channel, msg)

    for ch in types:
        lc.subscribe(ch, on)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    print("foxglove_live: serving %s on ws://%s:%d" % (a.lcm, a.host, server.port), flush=True)
    next_map = 0.0
    try:
        while not stop:
            if time.monotonic() >= next_map:
                live.ch.log_map(m, time.time_ns())
                next_map = time.monotonic() + 1.0
            lc.handle_timeout(100)
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0
