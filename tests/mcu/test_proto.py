"""it2 mcu bridge against hal/mcu/mcu_proto.c, byte for byte.

  test_proto.py --vectors PROTO_VECTORS [SUBSTRING...]

PROTO_VECTORS (tests/mcu/proto_vectors.c, built for the host) prints sample
HELLO, FRAME, PARAMS, PARAMS_ACK, READY, COMMAND, stop COMMAND and BYE
messages as the firmware's code puts them on the wire, with the values they
carry. Both ways for each: the
bridge's receiver and decoders read the C bytes back to those values, and
the bridge's encoder (its frame function and payload layouts) builds the
same bytes from those values. The bridge's layouts and ids are
it2lab.mcu.uart's (hal/mcu/proto/uart.msg); tests/mcu/test_uart.py checks
that codec and the error codes on their own. it2 mcu bridge is imported as a module (importlib), its
main not run. Needs the venv's lcm and the generated types on PYTHONPATH.
Prints CMocka-like lines so scripts/run-tests counts each case.
"""
import importlib
import os
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "lib"))
import cmocka_runner  # noqa: E402
from it2nav import sensor_frame_t  # noqa: E402

CASES = []
VECTORS = {}     # name -> (wire bytes, {field: value})
ORDER = []       # names in the order printed
ARGS = {}
case = cmocka_runner.collector(CASES)


def load_bridge():
    return importlib.import_module("it2lab.mcu.bridge")


def value(text):
    """An integer, a C99 %a float, or a comma-separated list of them."""
    if "," in text:
        return [value(t) for t in text.split(",")]
    try:
        return int(text)
    except ValueError:
        return float.fromhex(text)


def vectors():
    if not VECTORS:
        p = subprocess.run([ARGS["vectors"]], capture_output=True, text=True, timeout=30)
        assert p.returncode == 0, "%s exited %d: %s" % (ARGS["vectors"], p.returncode, p.stderr)
        for line in p.stdout.splitlines():
            name, wire, *fields = line.split(" ")
            VECTORS[name] = (bytes.fromhex(wire), dict(f.split("=", 1) for f in fields))
            ORDER.append(name)
        for name, (wire, fields) in VECTORS.items():
            VECTORS[name] = (wire, {k: value(v) for k, v in fields.items()})
    return VECTORS


def bits(x):
    return struct.pack("<f", x)


def same(what, got, want):
    """Equal, floats as float32 bits (so -0.0 differs from 0.0)."""
    if isinstance(want, list):
        assert isinstance(got, (list, tuple)) and len(got) == len(want), \
            "%s: %r, the C side says %r" % (what, got, want)
        for i, (g, w) in enumerate(zip(got, want)):
            same("%s[%d]" % (what, i), g, w)
        return
    if isinstance(want, float):
        ok = isinstance(got, float) and bits(got) == bits(want)
    else:
        ok = got == want and not isinstance(got, float)
    assert ok, "%s: the bridge has %r, the firmware's code %r" % (what, got, want)


def received(name, kind):
    """The bridge's receiver on the C bytes: the payload of its one frame."""
    wire, _ = vectors()[name]
    rx = BRIDGE.Receiver()
    got = rx.feed(wire)
    assert rx.corrupt == 0, "%s: the bridge's receiver drops the C frame (bad CRC or length)" % name
    assert len(got) == 1, "%s: the bridge's receiver finds %d frames in one" % (name, len(got))
    same("%s type" % name, got[0][0], kind)
    return got[0][1]


def encoded(name, kind, payload):
    wire, _ = vectors()[name]
    got = BRIDGE.encode(kind, payload)
    assert got == wire, "%s: the bridge encodes\n  %s\nthe firmware's code\n  %s" % (
        name, got.hex(), wire.hex())


@case
def test_hello_the_bridge_reads_and_writes_the_firmwares_bytes():
    _, want = vectors()["HELLO"]
    version, rx_max = BRIDGE.hello_fields(received("HELLO", BRIDGE.HELLO))
    same("HELLO version", version, want["version"])
    same("HELLO rx_max", rx_max, want["rx_max"])
    encoded("HELLO", BRIDGE.HELLO, BRIDGE.HELLO_FMT.pack(want["version"], want["rx_max"]))


FRAME_FIELDS = ("utime", "seq", "episode", "step", "ranges_m", "range_max_m", "goal_dist_m",
                "goal_angle_rad", "eval", "collision", "goal_reached", "timeout", "done")


def check_frame(name):
    _, want = vectors()[name]
    f = BRIDGE.FRAME_FMT.unpack(received(name, BRIDGE.FRAME))
    n = len(want["ranges_m"])
    got = dict(zip(FRAME_FIELDS[:4], f[:4]), ranges_m=list(f[4:4 + n]),
               **dict(zip(FRAME_FIELDS[5:], f[4 + n:])))
    assert len(f) == 4 + n + 8, "%s: the bridge's FRAME layout has %d fields" % (name, len(f))
    for k in FRAME_FIELDS:
        same("%s %s" % (name, k), got[k], want[k])
    m = sensor_frame_t()
    for k in FRAME_FIELDS:
        setattr(m, k, want[k])
    encoded(name, BRIDGE.FRAME, BRIDGE.frame_payload(m))


@case
def test_frame_the_bridge_writes_the_firmwares_bytes_and_reads_them_back():
    check_frame("FRAME")


@case
def test_frame_with_every_field_apart_keeps_every_field_in_its_place():
    check_frame("FRAME_FIELDS")


@case
def test_params_the_bridge_writes_the_firmwares_bytes():
    _, want = vectors()["PARAMS"]
    payload = BRIDGE.params_piece(want["total"], want["off"], bytes(want["data"]))
    same("PARAMS payload", list(received("PARAMS", BRIDGE.PARAMS)), list(payload))
    encoded("PARAMS", BRIDGE.PARAMS, payload)


@case
def test_params_ack_the_bridge_reads_and_writes_the_firmwares_bytes():
    _, want = vectors()["PARAMS_ACK"]
    result, taken = BRIDGE.ack_fields(received("PARAMS_ACK", BRIDGE.PARAMS_ACK))
    same("PARAMS_ACK result", result, want["result"])
    same("PARAMS_ACK taken", taken, want["taken"])
    encoded("PARAMS_ACK", BRIDGE.PARAMS_ACK, BRIDGE.ACK_FMT.pack(want["result"], want["taken"]))


@case
def test_ready_the_bridge_reads_and_writes_the_firmwares_bytes():
    _, want = vectors()["READY"]
    result, params = BRIDGE.ready_fields(received("READY", BRIDGE.READY))
    same("READY result", result, want["result"])
    same("READY params", params, want["params"])
    encoded("READY", BRIDGE.READY, BRIDGE.READY_FMT.pack(want["result"], want["params"]))


COMMAND_FIELDS = ("utime", "seq", "left_mps", "right_mps", "action", "q", "reward", "errors")


def check_command(name):
    _, want = vectors()[name]
    m = BRIDGE.command_message(received(name, BRIDGE.COMMAND))
    for k in COMMAND_FIELDS:
        same("%s %s" % (name, k), list(m.q) if k == "q" else getattr(m, k), want[k])
    encoded(name, BRIDGE.COMMAND, BRIDGE.COMMAND_FMT.pack(
        want["utime"], want["seq"], want["left_mps"], want["right_mps"], want["action"],
        *want["q"], want["reward"], want["errors"]))


@case
def test_command_the_bridge_reads_and_writes_the_firmwares_bytes():
    check_command("COMMAND")


@case
def test_stop_command_the_bridge_reads_and_writes_the_firmwares_bytes():
    check_command("STOP")


@case
def test_bye_the_bridge_reads_and_writes_the_firmwares_bytes():
    _, want = vectors()["BYE"]
    got = BRIDGE.bye_report(received("BYE", BRIDGE.BYE))
    same("BYE fields", sorted(got), sorted(want))
    for k in ("result",) + BRIDGE.BYE_FIELDS:
        same("BYE %s" % k, got[k], want[k])
    encoded("BYE", BRIDGE.BYE, BRIDGE.BYE_FMT.pack(want["result"],
                                                 *[want[k] for k in BRIDGE.BYE_FIELDS]))


@case
def test_the_bridge_reads_the_whole_stream_in_order_byte_by_byte():
    v = vectors()
    stream = b"".join(v[n][0] for n in ORDER)
    rx = BRIDGE.Receiver()
    got = []
    for i in range(len(stream)):
        got += rx.feed(stream[i:i + 1])
    assert rx.corrupt == 0, "%d frames dropped" % rx.corrupt
    same("frames read", [g[1] for g in got], [v[n][0][4:-4] for n in ORDER])


@case
def test_the_bridge_speaks_the_firmwares_protocol_version():
    _, want = vectors()["HELLO"]
    same("PROTO_VERSION of it2 mcu bridge (MCU_PROTO_VERSION in hal/mcu/mcu_proto.h)",
         BRIDGE.PROTO_VERSION, want["version"])


def main(argv):
    global BRIDGE
    if argv[:1] != ["--vectors"] or len(argv) < 2:
        print("usage: test_proto.py --vectors PROTO_VECTORS [SUBSTRING...]", file=sys.stderr)
        return 2
    ARGS["vectors"] = argv[1]
    BRIDGE = load_bridge()
    return cmocka_runner.main(CASES, argv[2:])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
