"""Instructions per control step, by function, on the Cortex-M4F: the
bench of `make size` (tests/mcu/bench.c) run once more in QEMU with its
translation and execution log, every executed instruction counted to the
function it belongs to.

  it2 mcu profile --elf build/mcu/tests/bench.elf --qemu "QEMU COMMAND" [--top N]

QEMU (7.2 has no instruction-count plugin installed here) logs each
translated block's instructions (-d in_asm) and, with chaining off
(-d exec,nochain), every execution of a block; a block's count times its
executions, summed per function symbol of the ELF (inlined code counts to
the function it was inlined into). A step is what the bench times: from
the bench's hal_frame_read to its hal_command_write; the frame's
generation (hal_frame_read, it2_rng_range) is inside that span here, not
in the bench's figure. Steps are split as the bench prints them: its
training steps, then its greedy ones. The log is read through a pipe,
never stored (about 300 MB per run)."""
import argparse
import bisect
import collections
import os
import shlex
import subprocess
import sys
import tempfile
import threading
from it2lab.common import cli


def fail(msg):
    print(f"error: mcu-profile: {msg}", file=sys.stderr)
    sys.exit(1)


def symbols(elf):
    out = subprocess.run(["arm-none-eabi-nm", "-n", elf], capture_output=True, text=True)
    if out.returncode != 0:
        fail(f"arm-none-eabi-nm {elf}: {out.stderr.strip()}")
    syms = sorted((int(f[0], 16) & ~1, f[2]) for f in
                  (line.split() for line in out.stdout.splitlines())
                  if len(f) == 3 and f[1] in "tTwW")
    return syms


def profile(log, syms, start, stop):
    """Per frame, a Counter of instructions by function."""
    addrs = [a for a, _ in syms]
    name_of = {}
    block_len, pending, in_block, n = {}, None, False, 0
    frames, cur = [], None
    for line in log:
        if line.startswith("IN:"):
            in_block, n = True, 0
            continue
        if in_block:
            if line.startswith("0x"):
                n += 1
                continue
            if not line.strip():
                in_block, pending = False, n
            continue
        if not line.startswith("Trace"):
            continue
        f = line.split()
        host, pc = f[2], int(f[3].split("/")[1], 16)
        if pending is not None:
            block_len[host], pending = pending, None
        if pc == start:
            cur = collections.Counter()
            frames.append(cur)
        elif pc == stop:
            cur = None
        if cur is not None:
            fn = name_of.get(pc)
            if fn is None:
                i = bisect.bisect_right(addrs, pc) - 1
                fn = name_of[pc] = syms[i][1] if i >= 0 else "?"
            cur[fn] += block_len.get(host, 1)
    return frames


def report(title, frames, top):
    total = collections.Counter()
    for c in frames:
        total.update(c)
    all_ins = sum(total.values())
    if not frames:
        return
    print(f"{title}: {len(frames)} steps, {all_ins / len(frames):.0f} instructions per step")
    for fn, ins in total.most_common(top):
        print(f"  {fn:28s} {ins / len(frames):9.0f}  {100 * ins / all_ins:5.1f} %")


def main(argv):
    p = cli.Parser("it2 mcu profile", __doc__)
    p.add_argument("--elf", required=True, help="the bench image (build/mcu/tests/bench.elf)")
    p.add_argument("--qemu", required=True, help="QEMU command line without -kernel")
    p.add_argument("--top", type=int, default=16, help="functions listed per kind of step")
    a = p.parse_args(argv)
    syms = symbols(a.elf)
    addr = {name: at for at, name in syms}
    for name in ("hal_frame_read", "hal_command_write"):
        if name not in addr:
            fail(f"{a.elf}: no {name}: not the bench image")
    with tempfile.TemporaryDirectory() as tmp:
        fifo = os.path.join(tmp, "log")
        os.mkfifo(fifo)
        cmd = shlex.split(a.qemu) + ["-icount", "shift=0", "-d", "in_asm,exec,nochain",
                                     "-D", fifo, "-kernel", a.elf]
        qemu = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
        out = []
        reader = threading.Thread(target=lambda: out.extend(qemu.stdout))
        reader.start()
        with open(fifo, errors="replace") as log:
            frames = profile(log, syms, addr["hal_frame_read"], addr["hal_command_write"])
        reader.join()
        if qemu.wait() != 0:
            fail(f"{' '.join(cmd)}: exit status {qemu.returncode}")
    steps = {f[1]: int(f[3]) for f in (line.split() for line in out)
             if len(f) > 3 and f[0] == "bench:" and f[2] == "steps"}
    if "train" not in steps or "eval" not in steps:
        fail("the bench printed no step counts (did it run?)")
    n_train, n_eval = steps["train"], steps["eval"]
    if len(frames) < n_train + n_eval:
        fail(f"{len(frames)} frames logged, the bench timed {n_train + n_eval}")
    print("instructions per step by function (QEMU -icount shift=0, in_asm/exec log;"
          " the frame's generation included)")
    report("control step, training", frames[:n_train], a.top)
    report("control step, greedy", frames[n_train:n_train + n_eval], a.top)
