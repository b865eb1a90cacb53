"""The checks every it2nav LCM message carries, for Python readers and
writers (hal/lcmtypes/sensor_frame_t.lcm defines them; hal/host/hal_host.c
and sim/link.cpp are the C and C++ sides):

- `run_id`: the run's nonce, drawn by the simulator from the OS;
- `tag`: the 8 bytes before the crc, the first 8 bytes of
  HMAC-SHA-256(key, data[:-12]) with the run's 32-byte key (all 0 from a
  program run with --insecure); readers need no key;
- `crc`: the last field, CRC-32 (zlib's crc32) of every byte of the LCM
  encoding before it (the 8-byte fingerprint and the tag included),
  big-endian;
- the pairing of a run with one controller: the simulator's first frame
  (seq 0, ctl_id 0) calls for a controller; a controller claims it with a
  motor_command_t whose `claim` is 1 and `ctl_id` its own nonce; the
  simulator takes the first claim and puts that ctl_id in every later frame.

Needs the generated `it2nav` types on sys.path (build/host/gen/py)."""
import collections
import contextlib
import hashlib
import hmac
import os
import shutil
import stat
import struct
import tempfile
import zlib

_sizes = {}

KEY_BYTES = 32
TAG_BYTES = 8
NO_TAG = bytes(TAG_BYTES)


def new_id():
    """A random 64-bit id from the OS, as LCM's int64 (never 0)."""
    while True:
        v = struct.unpack("<q", os.urandom(8))[0]
        if v != 0:
            return v


def crc_of(data):
    """The CRC the message in data should carry (unsigned)."""
    return zlib.crc32(data[:-4]) & 0xFFFFFFFF


def crc_ok(data):
    return len(data) >= 12 and crc_of(data) == struct.unpack(">I", data[-4:])[0]


def tag_of(key, data):
    """The tag the message in data (whole, its tag and crc included) should
    carry under key: HMAC-SHA-256 of the bytes before the tag, truncated."""
    return hmac.new(key, data[:-(TAG_BYTES + 4)], hashlib.sha256).digest()[:TAG_BYTES]


def tag_ok(key, data):
    return len(data) >= 8 + TAG_BYTES + 4 and hmac.compare_digest(
        tag_of(key, data), data[-(TAG_BYTES + 4):-4])


def seal(msg, key=None):
    """msg's bytes with its tag (under key; all 0 without one) and crc set
    (msg.tag and msg.crc are set too)."""
    msg.tag, msg.crc = NO_TAG, 0
    data = msg.encode()
    if key is not None:
        msg.tag = tag_of(key, data)
        data = data[:-(TAG_BYTES + 4)] + msg.tag + data[-4:]
    crc = crc_of(data)
    msg.crc = crc - (1 << 32) if crc >= 1 << 31 else crc
    return data[:-4] + struct.pack(">I", crc)


def reseal(data, key=None):
    """data (a whole message's bytes) with its tag and crc recomputed."""
    data = bytes(data)
    tag = tag_of(key, data) if key is not None else NO_TAG
    data = data[:-(TAG_BYTES + 4)] + tag + data[-4:]
    return data[:-4] + struct.pack(">I", crc_of(data))


def size_of(cls):
    """The encoded size of an it2nav type (all are of fixed size)."""
    if cls not in _sizes:
        m = cls()
        m.tag = NO_TAG   # the generated default is b"", which encodes short
        _sizes[cls] = len(m.encode())
    return _sizes[cls]


class Dropped(Exception):
    """A message that is not one: .reason is "undecodable", "bad_crc" or
    "bad_tag"."""

    def __init__(self, reason):
        super().__init__(reason)
        self.reason = reason


def open_msg(cls, data, key=None):
    """data decoded as cls when it is exactly one whole message of that type
    with a matching crc and, given a key, a matching tag; raises Dropped
    otherwise. Without a key the tag is not checked (a reader's view)."""
    data = bytes(data)
    if len(data) != size_of(cls):
        raise Dropped("undecodable")
    try:
        msg = cls.decode(data)
    except (ValueError, struct.error):
        raise Dropped("undecodable")
    if not crc_ok(data):
        raise Dropped("bad_crc")
    if key is not None and not tag_ok(key, data):
        raise Dropped("bad_tag")
    return msg


class KeyFileError(Exception):
    """A key file refused: str() is the reason, one line."""


def read_key_file(path):
    """The 32-byte key in path, as it2sim and it2nav run read theirs:
    refused (KeyFileError) when group or others may read it or it is not
    exactly 32 bytes."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    except OSError as e:
        raise KeyFileError("%s: %s" % (path, e.strerror))
    try:
        st = os.fstat(fd)
        if st.st_mode & (stat.S_IRWXG | stat.S_IRWXO):
            raise KeyFileError("%s: readable by others (mode %03o): chmod 600 it"
                               % (path, st.st_mode & 0o777))
        data = os.read(fd, KEY_BYTES + 1)
    finally:
        os.close(fd)
    if len(data) != KEY_BYTES:
        raise KeyFileError("%s: not a key: %s bytes, not %d"
                           % (path, len(data) if len(data) <= KEY_BYTES else "more than %d"
                              % KEY_BYTES, KEY_BYTES))
    return data


@contextlib.contextmanager
def key_file(prefix="it2-key-"):
    """A new run key: 32 random bytes from the OS in a file only the user
    may read (mode 0600, created with O_EXCL in a private directory, 0700),
    for it2sim, it2nav run and it2 mcu bridge --key-file. Yields (path,
    key); the file and its directory are removed on leaving, whatever the
    cause."""
    d = tempfile.mkdtemp(prefix=prefix)
    try:
        path = os.path.join(d, "key")
        key = os.urandom(KEY_BYTES)
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0),
                     0o600)
        try:
            os.write(fd, key)
        finally:
            os.close(fd)
        yield path, key
    finally:
        shutil.rmtree(d, ignore_errors=True)


class Pairing:
    """The controller's side of the pairing, as hal/host does it: claim the
    first run that calls for a controller, then take only that run's frames
    addressed to us. take(frame) returns "ours", "claim" (publish
    claim_for(frame)), or None (not ours: counted in .counts)."""

    def __init__(self, ctl_id=None, key=None):
        self.ctl_id = ctl_id or new_id()
        self.key = key               # signs what stamp() makes; None: all-0 tags
        self.run_id = 0
        self.state = "free"          # "claiming", "paired"
        self.let_go = 0
        self.counts = collections.Counter()

    def take(self, f):
        if self.state != "free" and f.run_id == self.run_id:
            if f.ctl_id == self.ctl_id:
                self.state = "paired"
                return "ours"
            if f.ctl_id == 0:
                if f.seq != 0:
                    self.counts["bad_seq"] += 1   # only the call names no controller
                    return None
                if self.state == "claiming":
                    return "claim"       # called again: the claim was lost
                self.counts["stale"] += 1
                return None
            if self.state == "claiming" and f.seq > 0:
                # the run went on with another controller (a copy of the
                # call naming another proves nothing)
                self.let_go, self.run_id, self.state = self.run_id, 0, "free"
            self.counts["wrong_run"] += 1
            return None
        if (self.state == "free" and f.ctl_id == 0 and f.seq == 0 and not f.done
                and f.run_id != self.let_go):
            self.run_id, self.state = f.run_id, "claiming"
            return "claim"
        self.counts["wrong_run"] += 1
        return None

    def stamp(self, cmd):
        """cmd's bytes as this controller sends them: run id, ctl_id, tag, crc."""
        cmd.run_id, cmd.ctl_id = self.run_id, self.ctl_id
        return seal(cmd, self.key)

    def claim_for(self, f, cls):
        """The claim answering frame f (a cls, i.e. motor_command_t)."""
        m = cls()
        m.utime, m.seq, m.action, m.q, m.claim = f.utime, f.seq, -1, [0.0] * len(m.q), 1
        return self.stamp(m)
