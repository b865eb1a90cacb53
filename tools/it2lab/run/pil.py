"""Processor-in-the-loop run: the firmware ELF in QEMU, its UART0 on a
unix socket, it2 mcu bridge between that socket and the simulator's LCM
channels, N training episodes then the greedy one. Writes DIR/result.json
in it2 run's format (and DIR/mcu.json: the firmware's and the
bridge's counters); with --compare, checks that its `episodes` and `eval`
equal those of a host (SIL) result.json.

  it2 pil --elf ELF --qemu "QEMU COMMAND" --map FILE --episodes N
            --seed S --out DIR [--algo it2fnn-q|stream-q] [--compare FILE]
           [--params-in FILE]    (start from a host run's params.bin)
           [--link eth|uart]     (how the bridge's messages reach the firmware)
           [--corrupt-every N]   (line faults, see it2 mcu bridge)
           [--save-params]       (the firmware saves to its flash at the end)
           [controller options] [simulator options]

--params-in FILE deploys a policy trained on the host (it2 run's
or it2 curriculum's params.bin): the bridge uploads the blob to the
firmware's flash before CONFIG and the firmware runs from it, unchanged;
with --episodes 0 the run is the greedy evaluation of it alone, as
`it2 run --episodes 0 --params-in FILE` is on the host (compare
with that run's result.json). A blob the firmware refuses (damaged,
another network) ends the run before it starts: one line says why,
exit status 1.

--link: the firmware answers on UART0; the bridge's messages reach it
through the board's Ethernet controller (eth, the default: one packet per
message; QEMU's UART model takes one byte per turn of its main loop, so a
step costs several times as much) or on UART0 as well (uart). The bytes,
their framing and CRC are the same either way, and so is the result.

The run options are it2 run's, handed on the same way: the
controller's go to the firmware in its CONFIG message (`it2nav config
--wire`), the simulator's to it2sim, so the MCU runs with exactly the
settings a host run with the same options has, and result.json records
them (config, config_id, map_sha256, version) as it2 run does.
The image carries IT2FNN-Q and StreamQ (--algo, it2fnn-q unless told).
"""
import argparse
import json
import os
import random
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from it2lab.common import atomic, cli, lcm_url, lcmwire, paths
# `it2 run`'s code: one way to route and resolve options.
from it2lab.run import experiment

BUILD = paths.BUILD
OWN = ("map", "algo", "episodes", "seed", "out", "lcm", "quiet", "dry-run", "elf", "qemu",
       "compare", "corrupt-every", "save-params", "python", "params-in", "link")


def fail(msg):
    print(f"error: pil: {msg}", file=sys.stderr)
    sys.exit(1)


def parse_args(argv):
    p = cli.Parser("it2 pil", __doc__)
    p.add_argument("--elf", required=True)
    p.add_argument("--qemu", required=True, help="QEMU command line for the board, without -kernel")
    p.add_argument("--map", required=True)
    p.add_argument("--episodes", required=True)
    p.add_argument("--seed", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--algo", default="it2fnn-q", choices=("it2fnn-q", "stream-q"),
                   help="the network, one of the two the image carries (it2fnn-q)")
    p.add_argument("--compare", help="a host result.json that must give the same episodes and eval")
    p.add_argument("--corrupt-every", type=int, default=0, metavar="N",
                   help="inject line faults (it2 mcu bridge)")
    p.add_argument("--save-params", action="store_true",
                   help="the firmware stores its parameters in its flash at the end")
    p.add_argument("--link", choices=("eth", "uart"), default="eth",
                   help="the bridge's messages to the firmware: as Ethernet packets (fast) or on UART0")
    p.add_argument("--params-in", metavar="FILE",
                   help="upload these parameters (a host run's params.bin) and run from them")
    p.add_argument("--python", default=sys.executable, help="interpreter with lcm (the venv's)")
    p.add_argument("--quiet", action="store_true")
    routes = experiment.add_passthrough(p, OWN)
    a = p.parse_args(argv)
    experiment.split_args(a, routes)
    return a


def wire_config(a):
    """The CONFIG payload of the run's controller options, in hex."""
    p = subprocess.run([experiment.CTL, "config", "--wire", *a.ctl_args],
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.stderr.write(p.stderr)
        sys.exit(2)
    return p.stdout.strip()


def stop(proc, name, timeout=10):
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        print(f"error: pil: {name} did not stop after the run; killed", file=sys.stderr)
        return None


def show(f):
    f.seek(0)
    sys.stderr.write(f.read())


def run(a, tmp):
    sim = paths.IT2SIM_BIN
    if not os.access(sim, os.X_OK):
        fail(f"{sim}: not built (run `make host`)")
    for f in (a.elf, a.map) + ((a.params_in,) if a.params_in else ()):
        if not os.path.isfile(f):
            fail(f"{f}: no such file")
    os.makedirs(a.out, exist_ok=True)
    sock = os.path.join(tmp, "uart0.sock")
    url = lcm_url.private_url(a.seed)
    eth = os.path.join(tmp, "eth0.sock")
    qemu_cmd = shlex.split(a.qemu) + [
        "-chardev", f"socket,id=u0,path={sock},server=on,wait=on", "-serial", "chardev:u0",
        "-semihosting-config", "enable=on,target=native", "-kernel", a.elf]
    if a.link == "eth":
        qemu_cmd[-2:-2] = ["-netdev", f"stream,id=n0,server=on,addr.type=unix,addr.path={eth}",
                           "-net", "nic,netdev=n0,model=lan9118"]
    # The run's key (it2 run's kind) lives in tmp, which main
    # removes whatever happens.
    key_path = os.path.join(tmp, "key")
    fd = os.open(key_path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o600)
    try:
        os.write(fd, os.urandom(lcmwire.KEY_BYTES))
    finally:
        os.close(fd)
    bridge_cmd = [a.python, "-m", "it2lab", "mcu", "bridge", "--socket", sock,
                  "--lcm", url, "--key-file", key_path, "--config", wire_config(a),
                  "--stats", os.path.join(a.out, "mcu.json")]
    if a.link == "eth":
        bridge_cmd += ["--eth", eth]
    if a.corrupt_every:
        bridge_cmd += ["--corrupt-every", str(a.corrupt_every)]
    if a.save_params:
        bridge_cmd.append("--save-params")
    if a.params_in:
        bridge_cmd += ["--params", a.params_in]
    sim_out = os.path.join(a.out, "sim.json")
    sim_cmd = [sim, "--map", a.map, "--lcm", url, "--key-file", key_path, "--out", sim_out,
               *a.sim_args]

    # QEMU's own lines (it waits for the UART's peer, ...) only matter when it fails.
    qemu_err = open(os.path.join(tmp, "qemu.err"), "w+")
    qemu = subprocess.Popen(qemu_cmd, stdin=subprocess.DEVNULL, stderr=qemu_err)
    bridge = simulator = None
    try:
        bridge = subprocess.Popen(bridge_cmd, stdout=subprocess.PIPE, text=True)
        line = bridge.stdout.readline()
        if line.strip() != "pil-bridge: ready":
            if stop(bridge, "the bridge") == 3:
                stop(qemu, "QEMU")
                sys.exit(1)  # the firmware refused the run: the bridge said why
            show(qemu_err)
            fail("the bridge did not get the firmware configured")
        t0 = time.monotonic()
        simulator = subprocess.Popen(sim_cmd, stdout=subprocess.PIPE, text=True)
        for line in simulator.stdout:
            if not a.quiet:
                print(line, end="", flush=True)
        sim_rc = simulator.wait()
        wall = time.monotonic() - t0
        bridge_rc = stop(bridge, "the bridge")
        qemu_rc = stop(qemu, "QEMU")
    finally:
        for p in (simulator, bridge, qemu):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()
    if sim_rc != 0:
        fail(f"the simulator exited with status {sim_rc}")
    if bridge_rc != 0:
        fail(f"the bridge exited with status {bridge_rc}")
    if qemu_rc != 0:
        show(qemu_err)
        fail(f"the firmware (QEMU) exited with status {qemu_rc}")
    return sim_out, wall


def write_result(a, settings, sim_out):
    """it2 run's result.json, from the simulator's output."""
    result = experiment.result_of(settings, sim_out)
    path = os.path.join(a.out, "result.json")
    atomic.write_json(path, result)
    return path, result


def compare(result, path):
    with open(path) as f:
        host = json.load(f)
    for key in ("map", "seed", "noise", "algo", "config_id"):
        if host.get(key) != result.get(key):
            fail(f"{path} is another run: {key} {host.get(key)!r}, not {result.get(key)!r}")
    if len(host["episodes"]) != len(result["episodes"]):
        fail(f"{len(result['episodes'])} episodes on the MCU, {len(host['episodes'])} on the host")
    for h, m in zip(host["episodes"], result["episodes"]):
        if h != m:
            fail(f"episode {h['index']} differs: host {h}, MCU {m}")
    if host["eval"] != result["eval"]:
        diff = [k for k in host["eval"] if host["eval"].get(k) != (result["eval"] or {}).get(k)]
        fail(f"the greedy run differs in {', '.join(diff)}")
    print(f"pil: MCU and host agree: {len(host['episodes'])} training episodes and the greedy run "
          f"equal ({path})")


def main(argv):
    a = parse_args(argv)
    a.transport = "pil"  # the simulator over LCM, the firmware in QEMU over its UART
    signal.signal(signal.SIGTERM, experiment.on_sigterm)  # the key's directory removed
    # The board checks the parameter file itself: that is what a PIL run tests.
    settings = experiment.resolve(a, check_params=False, prog="it2 pil")
    tmp = tempfile.mkdtemp(prefix="it2pil-")
    try:
        sim_out, wall = run(a, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    path, result = write_result(a, settings, sim_out)
    steps = sum(e["steps"] for e in result["episodes"]) + (result["eval"] or {}).get("steps", 0)
    ev = result["eval"]
    print(f"pil: eval: {ev['outcome']} in {ev['steps']} steps, "
          f"{experiment.training_summary(result)}; "
          f"{steps} steps in {wall:.1f} s "
          f"({1000 * wall / max(steps, 1):.2f} ms per step); wrote {path}")
    if a.compare:
        compare(result, a.compare)
