"""Processor-in-the-loop bridge: the firmware's UART0 (a unix socket that
QEMU serves) on one side, the simulator's LCM channels on the other.

  it2 mcu bridge --socket PATH --lcm URL --config HEX [--stats FILE]
                   [--eth PATH] [--params FILE] [--corrupt-every N] [--save-params]

--eth PATH is the unix socket of QEMU's `-netdev stream` on the board's
Ethernet controller (mps2-an386: LAN9118): every message to the firmware
goes there as one packet (QEMU's stream framing, a 4-byte big-endian
length, then a 14-byte Ethernet header of ethertype 0x88B5, the message's
length in 2 bytes little-endian, since the network pads a packet to 60
bytes, and the message's bytes as on the UART), and the firmware reads them as UART
bytes (hal/mcu/boards/mps2-an386/eth.c). QEMU's CMSDK UART takes one
byte per turn of its main loop; the controller takes the packet in one.
The firmware's answers come on the UART either way.

--config is the run's settings in the wire form of the firmware's options
table, as `it2nav config --wire [run options]` prints it: the bridge sends
it as it is, so the MCU runs with exactly the settings the host would.

--params FILE is a parameter blob saved by a host run (its params.bin):
the bridge uploads it before CONFIG, in PARAMS pieces of the largest
payload the firmware's HELLO says it takes (less their 8-byte head),
each answered with PARAMS_ACK (sent again after --ack-timeout without
one, and from wherever the answer says the next piece goes), and sets
CONFIG's load flag: the firmware stores the blob in a flash slot, checks
its CRC, and runs from it or refuses the run. A refusal is one line on
stderr (why, from the firmware's error code) and exit status 3.

Waits for the firmware's HELLO, uploads --params, sends CONFIG (flags,
then --config), waits for READY (the firmware's answer to it), prints
"pil-bridge: ready" on stdout, then forwards every IT2_SENSORS frame
(repeats included: the firmware answers those from its cache) to the UART
and every COMMAND from the UART to IT2_MOTORS, until the firmware reports
BYE at the end of the run or the socket closes. A HELLO after READY is
the firmware started again with nothing kept of the run (a power loss:
the resume record in .noinit is gone, so it waits for CONFIG): the bridge
uploads --params and sends CONFIG again (counted, "restarts"), and the
frames the simulator repeats meanwhile carry the run on. UART frames that fail
their CRC or do not decode are dropped and counted, never fatal. The
wire format is hal/mcu/mcu_proto.h's.

On the LCM side the bridge is the run's controller, as hal/host is
(docs/simulator.md, "Run id, controller id, tag, CRC"): it claims the first run
that calls for a controller, forwards only that run's frames addressed to
it, whole, with a matching CRC and the next seq or a repeat of the last,
and publishes every COMMAND with the run id, its own ctl_id and the CRC.
With --key-file (the run's key, as it2sim's: it2 pil makes one per run)
it signs every command with the key's tag and drops every frame without
it (bad_tag) before anything else sees it; --insecure runs without one
(one line says so); one of the two is required. The UART link to the
firmware is point to point and unchanged.
What it drops is counted in --stats ("lcm_dropped") and in its last line.

--corrupt-every N injects line faults: one bit flipped in every Nth frame
sent to the firmware (which must drop it), and every Nth answer to a frame
from it dropped as if its CRC had failed (stop commands are never dropped). The simulator then repeats the frame
after 0.2 s, so a run with faults must still match one without.

Exit status: 0 when the firmware ended its run with result 0, 3 when it
refused the run (the parameters did not load), 1 otherwise.
Needs the venv's lcm module and the generated types (`make lcm-types`)."""
import argparse
import collections
import json
import select
import socket
import struct
import sys
import time

import lcm
from it2nav import motor_command_t, sensor_frame_t

from it2lab.common import cli, lcmwire, robot  # (robot: hal.h's beams, actions)
from it2lab.mcu import errors, uart

# Every layout, id and constant of the wire is hal/mcu/proto/uart.msg's,
# through it2lab.mcu.uart (the firmware's C codecs are generated from the
# same file); tests/mcu/test_uart.py and test_proto.py hold both to the
# firmware's bytes.
PROTO_VERSION, SYNC, MAX_PAYLOAD = uart.VERSION, uart.SYNC, uart.MAX_PAYLOAD
HELLO, CONFIG, FRAME, COMMAND, LOG, BYE, PARAMS, PARAMS_ACK, READY = (
    uart.MESSAGES[n].id for n in ("HELLO", "CONFIG", "FRAME", "COMMAND", "LOG", "BYE",
                                  "PARAMS", "PARAMS_ACK", "READY"))
CFG_LOAD, CFG_SAVE = uart.CFG.LOAD, uart.CFG.SAVE
HELLO_FMT, ACK_FMT, READY_FMT = (uart.MESSAGES[n].struct for n in ("HELLO", "PARAMS_ACK", "READY"))
PARAMS_HEAD = uart.MESSAGES["PARAMS"].struct     # total, off; then the piece
FRAME_FMT, COMMAND_FMT, BYE_FMT = (uart.MESSAGES[n].struct for n in ("FRAME", "COMMAND", "BYE"))
BYE_FIELDS = tuple(f.name for f in uart.MESSAGES["BYE"].fields[1:])  # after the result
REST_TIMEOUT = 0.05  # s for the rest of a message begun: the firmware sends it whole
# --eth: broadcast to, from a locally administered address, ethertype 0x88B5.
ETH_HEAD = b"\xff" * 6 + b"\x02\x00\x00\x00\x00\x01" + b"\x88\xb5"
encode = uart.frame
Receiver = uart.Receiver


def log(msg):
    print(f"pil-bridge: {msg}", file=sys.stderr, flush=True)


def hello_fields(payload):
    """(version, rx_max) of a HELLO payload."""
    return HELLO_FMT.unpack(payload)


def params_piece(total, off, piece):
    """A PARAMS payload: bytes [off, off + len(piece)) of a blob of total."""
    return PARAMS_HEAD.pack(total, off) + piece


def ack_fields(payload):
    """(result, bytes taken) of a PARAMS_ACK payload."""
    return ACK_FMT.unpack(payload)


def ready_fields(payload):
    """(result, params) of a READY payload."""
    return READY_FMT.unpack(payload)


class Refused(Exception):
    """The firmware refused the run (READY with an error)."""


def bye_report(payload):
    """A BYE payload as {"result": ..., every BYE_FIELDS name: ...}."""
    f = BYE_FMT.unpack(payload)
    return {"result": f[0], **dict(zip(BYE_FIELDS, f[1:]))}


def frame_payload(m):
    return FRAME_FMT.pack(m.utime, m.seq, m.episode, m.step, *m.ranges_m,
                          m.range_max_m, m.goal_dist_m, m.goal_angle_rad,
                          m.eval & 0xFF, m.collision & 0xFF, m.goal_reached & 0xFF,
                          m.timeout & 0xFF, m.done & 0xFF)


def command_message(payload):
    f = COMMAND_FMT.unpack(payload)
    m = motor_command_t()
    m.utime, m.seq, m.left_mps, m.right_mps, m.action = f[:5]
    m.q = list(f[5:10])
    m.reward, m.errors = f[10], f[11]
    return m


def connect(path, deadline):
    while True:
        s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            s.connect(path)
            return s
        except OSError:
            s.close()
            if time.monotonic() > deadline:
                raise
            time.sleep(0.02)


class Bridge:
    def __init__(self, a):
        self.a = a
        self.rx = Receiver()
        self.pending = collections.deque()  # whole UART messages not handled yet
        self.lc = lcm.LCM(a.lcm)
        self.sock = None
        self.eth = None             # --eth: the messages to the firmware go here
        self.bye = None
        self.rx_max = 0             # the firmware's largest payload (HELLO)
        self.configuring = False    # HELLOs are the firmware waiting, not a restart
        self.restarted = False
        self.held = []              # LOG lines while configuring
        self.refused = None
        self.params = None
        if a.params:
            with open(a.params, "rb") as f:
                self.params = f.read()
        self.stats = {"frames_in": 0, "commands_out": 0, "stops": 0, "undecodable_lcm": 0,
                      "uart_corrupt": 0, "uart_bad_payload": 0, "logs": 0,
                      "injected_tx": 0, "injected_rx": 0, "params_pieces": 0,
                      "uploads": 0, "restarts": 0}
        self.tx_n = self.rx_n = 0
        self.key = a.key            # None: --insecure
        self.pairing = lcmwire.Pairing(key=self.key)
        self.last_seq = -1          # seq of the last frame forwarded
        self.lc.subscribe("IT2_SENSORS", self.on_frame)

    def lcm_drops(self):
        """What the LCM side dropped, by why (hal/host's kinds)."""
        c = self.pairing.counts
        return {"undecodable": self.stats["undecodable_lcm"], "wrong_run": c["wrong_run"],
                "bad_crc": c["bad_crc"], "unexpected_seq": c["bad_seq"],
                "bad_tag": c["bad_tag"]}

    def on_frame(self, channel, data):
        try:
            m = lcmwire.open_msg(sensor_frame_t, data, self.key)
        except lcmwire.Dropped as e:
            if e.reason in ("bad_crc", "bad_tag"):
                self.pairing.counts[e.reason] += 1
            else:
                self.stats["undecodable_lcm"] += 1
            return
        verdict = self.pairing.take(m)
        if verdict == "claim":
            self.lc.publish("IT2_MOTORS", self.pairing.claim_for(m, motor_command_t))
            return
        if verdict is None:
            return
        if m.seq != self.last_seq and m.seq != self.last_seq + 1:
            self.pairing.counts["bad_seq"] += 1  # never the simulator's: not for the firmware
            return
        self.last_seq = m.seq
        self.stats["frames_in"] += 1
        if self.bye is None:
            try:
                self.to_mcu(self.maybe_flip(encode(FRAME, frame_payload(m))))
            except OSError:
                pass  # the firmware is gone; the BYE or the EOF says why

    def maybe_flip(self, data):
        self.tx_n += 1
        n = self.a.corrupt_every
        if not n or self.tx_n % n:
            return data
        self.stats["injected_tx"] += 1
        bit = (self.tx_n * 7919) % (8 * len(data))
        data = bytearray(data)
        data[bit // 8] ^= 1 << (bit % 8)
        return bytes(data)

    def dropped(self):
        self.rx_n += 1
        n = self.a.corrupt_every
        if n and self.rx_n % n == 0:
            self.stats["injected_rx"] += 1
            return True
        return False

    def on_uart(self, kind, payload):
        if kind == COMMAND and len(payload) == COMMAND_FMT.size:
            m = command_message(payload)
            # Only answers to frames are dropped: the simulator asks again
            # for those, while a lost stop command (seq -1, the last word of
            # a run) would be a fault nobody can notice or repeat.
            if m.seq >= 0 and self.dropped():
                return
            self.stats["commands_out" if m.seq >= 0 else "stops"] += 1
            self.lc.publish("IT2_MOTORS", self.pairing.stamp(m))
        elif kind == LOG and len(payload) >= uart.MESSAGES["LOG"].size:
            self.stats["logs"] += 1
            entry = uart.MESSAGES["LOG"].unpack(payload)
            line = f"mcu: {entry.text.decode('ascii', 'replace')} ({entry.value})"
            if self.configuring:
                self.held.append(line)
            else:
                log(line)
        elif kind == BYE and len(payload) == BYE_FMT.size:
            self.bye = bye_report(payload)
        elif kind == HELLO and len(payload) == HELLO_FMT.size:
            # While configuring: repeated until CONFIG came. After READY:
            # the firmware started again and waits for CONFIG.
            self.restarted = not self.configuring
        elif kind in (PARAMS_ACK, READY) and len(payload) == 8:
            pass  # an answer that came after its wait gave up
        else:
            self.stats["uart_bad_payload"] += 1

    def read_uart(self, timeout):
        """Take what the UART has within timeout s into self.pending. A
        message begun is read to its end in one call: QEMU passes the
        firmware's bytes on one at a time, and a wake-up of this process
        per byte would cost more than the rest of the step."""
        if not select.select([self.sock], [], [], max(0.0, timeout))[0]:
            return False
        data = self.sock.recv(65536)
        if not data:
            raise ConnectionError("the firmware closed the UART")
        self.pending.extend(self.rx.feed(data))
        while self.rx.missing():
            try:  # blocks until all of it came, or REST_TIMEOUT (SO_RCVTIMEO) passed
                data = self.sock.recv(self.rx.missing(), socket.MSG_WAITALL)
            except BlockingIOError:
                break  # not coming now: the loop reads it when it does
            if not data:
                raise ConnectionError("the firmware closed the UART")
            self.pending.extend(self.rx.feed(data))
        return True

    def receive(self, want, timeout):
        """The payload of the next message of kind `want`, handling the
        others on the way; None after timeout s or once BYE came."""
        deadline = time.monotonic() + timeout
        while True:
            while self.pending:
                kind, payload = self.pending.popleft()
                if kind == want:
                    return payload
                self.on_uart(kind, payload)
            if self.bye is not None:
                return None
            if not self.read_uart(deadline - time.monotonic()):
                return None

    def to_mcu(self, message):
        """One whole message to the firmware: on the UART, or as one packet."""
        if self.eth is None:
            self.sock.sendall(message)
        else:
            self.eth.sendall(struct.pack(">I", len(ETH_HEAD) + 2 + len(message)) + ETH_HEAD
                             + struct.pack("<H", len(message)) + message)

    def send(self, kind, payload):
        self.to_mcu(encode(kind, payload))

    def upload(self):
        """--params in PARAMS pieces, each sent again until answered; the
        firmware's answer says where the next one goes. Ends at the first
        error it reports (it refuses the run at CONFIG, which says why)."""
        blob, piece = self.params, self.rx_max - PARAMS_HEAD.size
        off, sent, limit = 0, 0, 4 * (len(blob) // piece + 1) + 8
        while off < len(blob):
            if sent == limit:
                raise TimeoutError(f"the parameter upload stalls at byte {off} of {len(blob)}")
            self.send(PARAMS, params_piece(len(blob), off, blob[off:off + piece]))
            sent += 1
            ack = self.receive(PARAMS_ACK, self.a.ack_timeout)
            if ack is None:
                if self.bye is not None:
                    return
                continue
            if len(ack) != ACK_FMT.size:
                continue
            result, off = ack_fields(ack)
            if result < 0:
                break
        self.stats["params_pieces"] += sent
        self.stats["uploads"] += 1

    def configure(self):
        """Upload, CONFIG, READY: the firmware set up for the run."""
        self.configuring, self.held = True, []
        if self.params is not None:
            self.upload()
        flags = (CFG_SAVE if self.a.save_params else 0) | (CFG_LOAD if self.params else 0)
        self.send(CONFIG, bytes([flags]) + self.a.config)
        ready = self.receive(READY, self.a.connect_timeout)
        if ready is None:
            raise TimeoutError("no READY from the firmware after CONFIG"
                               + (" (it ended its run)" if self.bye else ""))
        result, params = ready_fields(ready)
        if result != 0:
            bye = self.receive(BYE, self.a.connect_timeout)  # its report, for --stats
            if bye is not None and len(bye) == BYE_FMT.size:
                self.bye = bye_report(bye)
            self.refused = {"result": result, "params": params, "mcu_log": self.held}
            raise Refused(result)
        self.configuring = False
        for line in self.held:
            log(line)

    def handshake(self):
        deadline = time.monotonic() + self.a.connect_timeout
        self.sock = connect(self.a.socket, deadline)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVTIMEO,
                             struct.pack("ll", 0, int(REST_TIMEOUT * 1e6)))
        if self.a.eth:
            self.eth = connect(self.a.eth, deadline)  # QEMU makes it once the UART is connected
        hello = self.receive(HELLO, self.a.connect_timeout)
        if hello is None:
            raise TimeoutError("no HELLO from the firmware")
        if len(hello) != HELLO_FMT.size:
            raise ValueError(f"a HELLO of {len(hello)} bytes")
        version, self.rx_max = hello_fields(hello)
        if version != PROTO_VERSION:
            raise ValueError(f"firmware speaks protocol {version}, not {PROTO_VERSION}")
        self.configure()

    def run(self):
        self.handshake()
        print("pil-bridge: ready", flush=True)
        lfd = self.lc.fileno()
        while self.bye is None:
            while self.pending and self.bye is None and not self.restarted:
                self.on_uart(*self.pending.popleft())
            if self.restarted:
                self.restarted = False
                self.stats["restarts"] += 1
                log("the firmware started again (HELLO after READY: a power loss?): "
                    + ("parameters and " if self.params else "") + "CONFIG sent again")
                self.configure()
                continue
            if self.bye is not None:
                break
            ready, _, _ = select.select([self.sock, lfd], [], [], 1.0)
            if lfd in ready:
                self.lc.handle()
            if self.sock in ready:
                try:
                    self.read_uart(0.0)
                except ConnectionError as e:
                    log(str(e))
                    break
        self.stats["uart_corrupt"] = self.rx.corrupt
        self.stats["lcm_dropped"] = self.lcm_drops()
        return self.bye


def write_stats(path, b, bye):
    with open(path, "w") as f:
        json.dump({"mcu": bye, "bridge": b.stats, **({"refused": b.refused} if b.refused else {})},
                  f, indent=1)
        f.write("\n")


def main(argv):
    p = cli.Parser("it2 mcu bridge", __doc__)
    p.add_argument("--socket", required=True, help="unix socket of QEMU's UART0")
    p.add_argument("--lcm", required=True, help="LCM URL of the simulator")
    p.add_argument("--config", required=True, type=bytes.fromhex, metavar="HEX",
                   help="the run's settings: `it2nav config --wire [run options]`")
    p.add_argument("--eth", metavar="PATH",
                   help="unix socket of QEMU's -netdev stream on the board's Ethernet controller: "
                        "the messages to the firmware go there, one per packet")
    p.add_argument("--connect-timeout", type=float, default=20.0)
    p.add_argument("--ack-timeout", type=float, default=5.0,
                   help="seconds to wait for a PARAMS_ACK before sending the piece again")
    p.add_argument("--stats", help="write the firmware's and the bridge's counters here (JSON)")
    p.add_argument("--params", metavar="FILE",
                   help="upload this parameter blob (a host run's params.bin) and run from it")
    p.add_argument("--save-params", action="store_true",
                   help="the firmware stores its parameters in its flash at the end (BYE params: the result)")
    p.add_argument("--corrupt-every", type=int, default=0, metavar="N",
                   help="flip a bit in every Nth frame to the firmware, drop every Nth command")
    p.add_argument("--key-file", metavar="FILE",
                   help="the run's 32-byte key (mode 0600): sign and check every LCM message")
    p.add_argument("--insecure", action="store_true",
                   help="no key: unauthenticated LCM messages, anyone on the bus can drive")
    a = p.parse_args(argv)
    if a.key_file and a.insecure:
        log("error: --key-file and --insecure exclude each other")
        return 2
    if not a.key_file and not a.insecure:
        log("error: no key: pass --key-file FILE (it2 pil makes one per run) or --insecure")
        return 2
    a.key = None
    if a.key_file:
        try:
            a.key = lcmwire.read_key_file(a.key_file)
        except lcmwire.KeyFileError as e:
            log(f"error: --key-file: {e}")
            return 2
    else:
        log("--insecure: messages are not authenticated; anyone on the bus can drive this run")
    try:
        b = Bridge(a)
    except OSError as e:
        log(f"error: {e.filename}: {e.strerror}")
        return 1
    try:
        bye = b.run()
    except Refused as e:
        code = e.args[0]
        what = f"the parameters in {a.params}" if a.params else "the run"
        why, name = errors.why_refused(code)
        log(f"error: the firmware refused {what}: {why} ({name}, {code}); "
            f"nothing run, the motors stopped")
        if a.stats:
            write_stats(a.stats, b, b.bye)
        return 3
    except (OSError, TimeoutError, ValueError) as e:
        log(f"error: {e}")
        return 1
    if a.stats:
        write_stats(a.stats, b, bye)
    if bye is None:
        log("error: the run ended without the firmware's report")
        return 1
    log(f"firmware: result {bye['result']}, {bye['frames']} frames, {bye['repeats']} repeats, "
        f"{bye['corrupt']} corrupt, {bye['updates']} updates, {bye['refused']} refused, "
        f"stack {bye['stack_bytes']} B, longest step {bye['step_ticks_max']} ticks "
        f"at {bye['clock_hz']} Hz; bridge: {b.stats['frames_in']} frames in, "
        f"{b.stats['commands_out']} commands out, {b.rx.corrupt} corrupt UART frames"
        + (f", injected {b.stats['injected_tx']} flipped frames and {b.stats['injected_rx']}"
           f" dropped commands" if a.corrupt_every else ""))
    d = b.lcm_drops()
    if any(d.values()):
        log("dropped sensor frames: %d undecodable, %d wrong run id, %d bad CRC, "
            "%d unexpected seq, %d bad tag" % (d["undecodable"], d["wrong_run"], d["bad_crc"],
                                               d["unexpected_seq"], d["bad_tag"]))
    return 0 if bye["result"] == 0 else 1
