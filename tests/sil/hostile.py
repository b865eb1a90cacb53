"""A hostile publisher on a run's LCM URL: for every genuine IT2_SENSORS
and IT2_MOTORS message of the run it hears (the first run id seen), it
publishes a damaged copy, the kind of damage taking turns:

  flip        1 to 3 bits flipped anywhere
  truncate    cut short
  pad         1 to 16 bytes added
  other_run   another run id (CRC recomputed: a whole message of another run)
  other_ctl   another controller id (CRC recomputed)
  bad_crc     the right run id, the CRC off
  seq_ahead   seq + 2^29 (CRC recomputed): the forged frame of the issue

and, with each, 0 to 200 random bytes on one of the four channels in turn.
It has no key: what it recomputes carries no tag (all 0), so a keyed run
counts those as bad_tag.

--replay instead publishes, for every genuine message it hears on any of
the four channels, the run's own message heard --lag messages earlier on
that channel, byte for byte: signed with the run's key, and stale.

  hostile.py --lcm URL [--stats FILE] [--seed N] [--replay [--lag K]]

Prints "hostile: ready" once subscribed; runs until SIGTERM or SIGINT, then
writes what it published (by kind and channel) to --stats as JSON.
"""
import argparse
import collections
import json
import os
import random
import signal
import struct

import lcm
from it2nav import motor_command_t, sensor_frame_t

from it2lab.common import lcmwire  # noqa: E402

KINDS = ("flip", "truncate", "pad", "other_run", "other_ctl", "bad_crc", "seq_ahead")
CHANNELS = {"IT2_SENSORS": sensor_frame_t, "IT2_MOTORS": motor_command_t}
ALL_CHANNELS = ("IT2_SENSORS", "IT2_MOTORS", "IT2_POSE", "IT2_EPISODE")
SEQ_AHEAD = 1 << 29   # 536870912


def damage(kind, cls, data, rng, forged):
    """A damaged copy of the genuine message data (bytes) of type cls; the
    controller ids it makes up go into the set forged."""
    if kind == "flip":
        out = bytearray(data)
        for _ in range(rng.randint(1, 3)):
            bit = rng.randrange(8 * len(out))
            out[bit // 8] ^= 1 << (bit % 8)
        return bytes(out)
    if kind == "truncate":
        return data[:rng.randrange(len(data))]
    if kind == "pad":
        return data + os.urandom(rng.randint(1, 16))
    if kind == "bad_crc":
        return data[:-4] + struct.pack(">I", struct.unpack(">I", data[-4:])[0]
                                       ^ rng.randint(1, 0xFFFFFFFF))
    m = cls.decode(data)
    if kind == "other_run":
        m.run_id = lcmwire.new_id()
    elif kind == "other_ctl":
        m.ctl_id = lcmwire.new_id()
        forged.add(m.ctl_id)
    elif kind == "seq_ahead":
        m.seq = (m.seq + SEQ_AHEAD) & 0x7FFFFFFF
    return lcmwire.seal(m)


class Hostile:
    def __init__(self, url, seed):
        self.lc = lcm.LCM(url)
        self.rng = random.Random(seed)
        self.run_id = None
        self.turn = 0
        self.sent = collections.Counter()
        self.heard = 0
        self.forged = set()             # controller ids of our own copies
        for ch in CHANNELS:
            self.lc.subscribe(ch, self.on_message).set_queue_capacity(10000)

    def on_message(self, channel, data):
        cls = CHANNELS[channel]
        try:
            m = lcmwire.open_msg(cls, data)
        except lcmwire.Dropped:
            return                      # damaged: ours, or someone else's
        if self.run_id is None and channel == "IT2_SENSORS":
            self.run_id = m.run_id
        if m.run_id != self.run_id or abs(m.seq) >= SEQ_AHEAD or m.ctl_id in self.forged:
            return                      # not the run's, or our own forgery
        self.heard += 1
        kind = KINDS[self.turn % len(KINDS)]
        self.lc.publish(channel, damage(kind, cls, bytes(data), self.rng, self.forged))
        self.sent[kind + " " + channel] += 1
        junk_ch = ALL_CHANNELS[self.turn % len(ALL_CHANNELS)]
        self.lc.publish(junk_ch, os.urandom(self.rng.randint(0, 200)))
        self.sent["random " + junk_ch] += 1
        self.turn += 1


class Replayer:
    """Republishes the run's own messages, late and unchanged."""

    def __init__(self, url, lag):
        self.lc = lcm.LCM(url)
        self.lag = lag
        self.run_id = None
        self.heard = 0
        self.past = {ch: collections.deque() for ch in ALL_CHANNELS}
        self.replayed = set()         # what we published: not heard as genuine
        self.sent = collections.Counter()
        for ch in ALL_CHANNELS:
            self.lc.subscribe(ch, self.on_message).set_queue_capacity(10000)

    def on_message(self, channel, data):
        data = bytes(data)
        if data in self.replayed:
            return
        self.heard += 1
        past = self.past[channel]
        past.append(data)
        if len(past) > self.lag:
            old = past.popleft()
            self.replayed.add(old)
            self.lc.publish(channel, old)
            self.sent["replay " + channel] += 1


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--lcm", required=True)
    p.add_argument("--stats")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--replay", action="store_true",
                   help="republish the run's own messages, --lag messages late")
    p.add_argument("--lag", type=int, default=3)
    a = p.parse_args()
    h = Replayer(a.lcm, a.lag) if a.replay else Hostile(a.lcm, a.seed)
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    print("hostile: ready", flush=True)
    errors = 0
    while not stop:
        try:
            h.lc.handle_timeout(50)
            errors = 0
        except OSError:      # the signal interrupting the wait (its handler runs next)
            errors += 1
            if errors > 10:
                raise
    if a.stats:
        with open(a.stats, "w") as f:
            json.dump({"heard": h.heard, "run_id": h.run_id, "sent": dict(h.sent)}, f, indent=1)


if __name__ == "__main__":
    main()
