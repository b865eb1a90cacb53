"""A forger on a run's LCM URL: it knows the message format, copies the
run id, the controller id and the seq of what it hears, computes the CRC,
and has no key: its tags are random bytes.

  --claim    claims every call for a controller it hears (seq 0, ctl_id 0)
             with a ctl_id of its own, and answers every frame of that run
             with a command of the frame's seq, run id and ctl_id (the
             paired controller's, once there is one), both wheels at 1 m/s
  --frames   for every frame of the run it hears, publishes a frame of the
             next seq, the same ids, the beams all 0.05 m and the goal
             reached: a frame the controller would act on if it took it

  forger.py --lcm URL (--claim | --frames) [--stats FILE]

Prints "forger: ready" once subscribed, "forger: claimed" after its first
claim; runs until SIGTERM or SIGINT, then writes what it published (by
kind) to --stats as JSON.
"""
import argparse
import collections
import json
import os
import signal
import struct

import lcm
from it2nav import motor_command_t, sensor_frame_t

from it2lab.common import lcmwire  # noqa: E402


class Forger:
    def __init__(self, url, claim, frames):
        self.lc = lcm.LCM(url)
        self.claim, self.frames = claim, frames
        self.ctl_id = lcmwire.new_id()
        self.run_id = None
        self.sent = collections.Counter()
        self.ours = set()                 # the bytes we published: not heard as genuine
        self.lc.subscribe("IT2_SENSORS", self.on_frame).set_queue_capacity(10000)

    def publish(self, channel, msg, kind):
        data = lcmwire.seal(msg)          # ids copied; no key: a tag of random bytes
        data = data[:-12] + os.urandom(lcmwire.TAG_BYTES) + data[-4:]
        data = data[:-4] + struct.pack(">I", lcmwire.crc_of(data))   # the CRC right
        self.ours.add(data)
        self.lc.publish(channel, data)
        self.sent[kind] += 1

    def on_frame(self, _channel, data):
        data = bytes(data)
        if data in self.ours:
            return
        try:
            f = lcmwire.open_msg(sensor_frame_t, data)   # a reader's view: no key
        except lcmwire.Dropped:
            return
        if self.run_id is None:
            self.run_id = f.run_id
        if f.run_id != self.run_id or f.done:
            return
        if self.claim:
            self.command(f)
        if self.frames:
            g = sensor_frame_t.decode(data)
            g.seq, g.step = f.seq + 1, f.step + 1
            g.ranges_m = [0.05] * 15
            g.goal_dist_m, g.goal_reached = 0.1, 1
            self.publish("IT2_SENSORS", g, "frame")

    def command(self, f):
        m = motor_command_t()
        m.utime, m.seq, m.run_id = f.utime, f.seq, f.run_id
        m.q, m.action = [0.0] * 5, 2
        if f.ctl_id == 0:
            m.ctl_id, m.claim = self.ctl_id, 1
            self.publish("IT2_MOTORS", m, "claim")
            if self.sent["claim"] == 1:
                print("forger: claimed", flush=True)
            return
        m.ctl_id = f.ctl_id               # whoever the run is paired with
        m.left_mps = m.right_mps = 1.0
        self.publish("IT2_MOTORS", m, "command")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--lcm", required=True)
    p.add_argument("--claim", action="store_true")
    p.add_argument("--frames", action="store_true")
    p.add_argument("--stats")
    a = p.parse_args()
    if not (a.claim or a.frames):
        p.error("--claim or --frames")
    f = Forger(a.lcm, a.claim, a.frames)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    print("forger: ready", flush=True)
    while not stop:
        try:
            f.lc.handle_timeout(50)
        except OSError:      # the signal interrupting the wait (its handler runs next)
            pass
    if a.stats:
        with open(a.stats, "w") as out:
            json.dump({"run_id": f.run_id, "ctl_id": f.ctl_id, "sent": dict(f.sent)}, out)


if __name__ == "__main__":
    main()
