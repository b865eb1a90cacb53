"""The messages' tag and CRC, three implementations against one reference:
hal/host (hal_host_seal, C), it2sim (sim/link.cpp's Signer, C++) and
tools/it2lab/common/lcmwire.py (Python), each against Python's hmac and zlib on
fixed vectors (hal/lcmtypes/sensor_frame_t.lcm defines the bytes):

    tag = HMAC-SHA-256(key, data[0 : n - 12])[0 : 8]     in data[n - 12 : n - 4]
    crc = CRC-32(data[0 : n - 4]), big-endian            in data[n - 4 : n]

without a key (--insecure) the tag is 8 zero bytes.

  pytest tests/consts/check_tags.py --c C_PROBE --sim SIM_PROBE [-k WORDS]

C_PROBE (tests/consts/tag_probe.c) is linked with hal/host's objects,
SIM_PROBE (tests/consts/tag_probe_sim.cpp) with the simulator's. Needs the
generated LCM types on PYTHONPATH.
"""
import hashlib
import hmac
import os
import struct
import subprocess
import zlib

from it2nav import episode_event_t, motor_command_t, robot_pose_t, sensor_frame_t

from it2lab.common import lcmwire

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ARGS = {}  # REQUIRED's values (tests/conftest.py)
REQUIRED = {"c": "--c C_PROBE", "sim": "--sim SIM_PROBE"}
KEYS = [bytes(range(32)), b"\xff" * 32, bytes(32), hashlib.sha256(b"it2nav").digest()]


def reference(key, data):
    """data sealed as the definition says, computed here from hmac and zlib."""
    body = data[:-12]
    tag = hmac.new(key, body, hashlib.sha256).digest()[:8] if key is not None else bytes(8)
    return body + tag + struct.pack(">I", zlib.crc32(body + tag) & 0xFFFFFFFF)


def messages():
    """One message of each type with every field set, and raw byte strings
    of the lengths around SHA-256's 64-byte block."""
    f = sensor_frame_t()
    f.utime, f.seq, f.episode, f.step, f.eval = 123456789, 42, 3, 7, 2
    f.ranges_m = [0.25 * i for i in range(15)]
    f.range_max_m, f.goal_dist_m, f.goal_angle_rad = 5.0, 3.5, -1.25
    f.collision, f.goal_reached, f.timeout, f.done = 1, 0, 0, 0
    f.run_id, f.ctl_id = -0x123456789ABCDEF, 0x0FEDCBA987654321
    c = motor_command_t()
    c.utime, c.seq, c.left_mps, c.right_mps, c.action = 99, 41, 0.5, -0.5, 3
    c.q, c.reward, c.errors = [0.1, -0.2, 0.3, -0.4, 0.5], -0.01, 2
    c.run_id, c.ctl_id, c.claim = 7, -8, 1
    p = robot_pose_t()
    p.utime, p.seq, p.episode, p.step = 5, 6, 7, 8
    p.x_m, p.y_m, p.theta_rad, p.v_mps, p.omega_radps, p.run_id = 1.5, 2.5, 3.0, 0.4, -0.2, 11
    e = episode_event_t()
    e.utime, e.seq, e.kind, e.episode, e.eval, e.steps = 1, 2, 1, 4, 0, 238
    e.reward, e.sim_time_s, e.run_id = 3.1, 23.8, -1
    out = [("sensor_frame_t", lcmwire.seal(f)), ("motor_command_t", lcmwire.seal(c)),
           ("robot_pose_t", lcmwire.seal(p)), ("episode_event_t", lcmwire.seal(e))]
    for n in (20, 75, 76, 77, 139, 140, 141, 200):   # body 8..188 bytes: one, two, three blocks
        out.append(("raw%d" % n, bytes((i * 37 + n) & 0xFF for i in range(n))))
    return out


def vectors():
    return [(k, name, data) for k in KEYS + [None] for name, data in messages()]


def probe(exe, vecs):
    lines = "".join("%s %s\n" % (k.hex() if k is not None else "-", d.hex()) for k, _, d in vecs)
    p = subprocess.run([exe], input=lines, capture_output=True, text=True, timeout=30)
    assert p.returncode == 0, (exe, p.returncode, p.stderr)
    out = [bytes.fromhex(l) for l in p.stdout.split()]
    assert len(out) == len(vecs), (len(out), len(vecs))
    return out


def check(got, vecs, who):
    for (k, name, data), g in zip(vecs, got):
        want = reference(k, data)
        assert g == want, "%s: %s under key %s: %s, not %s" % (
            who, name, k.hex()[:8] if k else "-", g[-12:].hex(), want[-12:].hex())


def test_the_reference_is_pinned_on_a_known_vector():
    # Key 00..1f, message 00..27: the tag is the first 8 bytes of
    # `openssl dgst -sha256 -mac HMAC -macopt hexkey:000102..1f` of bytes
    # 00..1b (b1c705e7f6b9ed41f934...), the crc zlib's of the 36 before it.
    got = reference(bytes(range(32)), bytes(range(40)))
    assert got[:28] == bytes(range(28)), got[:28].hex()
    assert got[28:].hex() == "b1c705e7f6b9ed41" "153edb3e", got[28:].hex()


def test_hal_host_seals_as_pythons_hmac():
    vecs = vectors()
    check(probe(ARGS["c"], vecs), vecs, "hal/host")


def test_the_simulators_link_seals_as_pythons_hmac():
    vecs = vectors()
    check(probe(ARGS["sim"], vecs), vecs, "sim/link.cpp")


def test_lcmwire_seals_as_pythons_hmac():
    vecs = vectors()
    check([lcmwire.reseal(d, k) for k, _, d in vecs], vecs, "lcmwire.reseal")
    for k, name, data in vecs:
        assert lcmwire.tag_ok(k, reference(k, data)) if k is not None else True, name
        assert lcmwire.crc_ok(reference(k, data)), name


def test_a_tag_checks_only_under_its_own_key():
    for name, data in messages():
        sealed = reference(KEYS[0], data)
        assert lcmwire.tag_ok(KEYS[0], sealed), name
        assert not any(lcmwire.tag_ok(k, sealed) for k in KEYS[1:]), name
