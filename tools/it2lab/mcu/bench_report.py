"""Turn the bench's "bench: ..." lines (tests/mcu/bench.c, run under QEMU
-icount shift=0) into instructions and time per control step.

  it2 mcu bench --hz 168000000 build/mcu/bench.txt [--json FILE]

Under -icount shift=0 QEMU executes one instruction per nanosecond of
virtual time, so ticks * 1e9 / clock_hz is an instruction count; the
bench's calibration loop (a known number of instructions) checks it. The
time at --hz assumes one instruction per cycle: a lower bound on a real
Cortex-M4 (VDIV 14 cycles, loads 2, taken branches 2-4, flash wait
states), not a measurement of one."""
import argparse
import json
import sys
from it2lab.common import cli


def main(argv):
    p = cli.Parser("it2 mcu bench", __doc__)
    p.add_argument("--hz", type=float, required=True, help="clock to convert to")
    p.add_argument("--json", help="also write the instruction counts here (make bench reads them)")
    p.add_argument("--budget", action="append", default=[], metavar="KEY=N",
                   help="fail when the mean instructions of a step (train, eval, ...) exceed N")
    p.add_argument("file")
    a = p.parse_args(argv)
    kv, timings = {}, {}
    for line in open(a.file):
        f = line.split()
        if len(f) < 3 or f[0] != "bench:":
            continue
        if len(f) == 3:
            kv[f[1]] = int(f[2])
        else:
            timings[f[1]] = {f[i]: int(f[i + 1]) for i in range(2, len(f) - 1, 2)}
    try:
        ns_per_tick = 1e9 / kv["clock_hz"]
        cal = kv["calibration_ticks"] * ns_per_tick / kv["calibration_instructions"]
    except KeyError as e:
        print(f"error: it2 mcu bench: {a.file}: no {e} line (did the bench run?)", file=sys.stderr)
        sys.exit(1)
    for run in ("run_result", "sq_run_result"):
        if kv.get(run, 1) != 0:
            print(f"error: it2 mcu bench: the bench's control loop failed ({run} {kv.get(run)})",
                  file=sys.stderr)
            sys.exit(1)
    if not 0.999 < cal < 1.001:
        print(f"error: it2 mcu bench: {cal:.4f} ns per instruction, not 1: run QEMU with -icount shift=0",
              file=sys.stderr)
        sys.exit(1)
    print(f"instructions per call (QEMU -icount shift=0; calibration {cal:.5f} ns/instruction;"
          f" one clock tick = {ns_per_tick:.0f} instructions), and at {a.hz / 1e6:.0f} MHz, 1 instruction/cycle:")
    names = {
        "train": "control step, training (choose + learn)",
        "eval": "control step, greedy evaluation",
        "eval_stall": "control step, greedy, no progress (detour)",
        "forward": "IT2FNN forward pass (5 outputs)",
        "update": "IT2FNN learning step (one output)",
        "sq_train": "stream-q control step, training",
        "sq_eval": "stream-q control step, greedy evaluation",
        "sq_eval_stall": "stream-q control step, greedy, no progress",
        "sq_forward": "StreamQ forward pass (5 outputs)",
        "sq_update": "StreamQ learning step (ObGD, traces)",
    }
    counts = {}
    for key, label in names.items():
        t = timings.get(key)
        if not t:
            continue
        ins = {k: t[f"ticks_{k}"] * ns_per_tick for k in ("min", "mean", "max")}
        counts[key] = dict(ins, steps=t["steps"])
        us = {k: v / a.hz * 1e6 for k, v in ins.items()}
        driven = kv.get(f"{key}_detour")
        print(f"  {label:42s} n={t['steps']:4d}  mean {ins['mean']:8.0f} ({us['mean']:6.1f} us)"
              f"  min {ins['min']:8.0f}  max {ins['max']:8.0f} ({us['max']:6.1f} us)"
              + ("" if driven is None else f"; the layer drove {driven}"))
    loop_steps = sum(timings[k]["steps"] for k in ("train", "eval", "eval_stall") if k in timings)
    print(f"  stack high-water mark, painted, after {loop_steps}"
          f" control steps: {kv['stack_used']} B of {kv['stack_reserved']} B reserved;"
          f" updates {kv['updates']}, refused {kv['refused']};"
          f" stream-q updates {kv['sq_updates']}, refused {kv['sq_refused']}")
    over = []
    for b in a.budget:
        key, _, limit = b.partition("=")
        if key not in counts:
            print(f"error: it2 mcu bench: --budget {b}: no {key} timing", file=sys.stderr)
            sys.exit(1)
        mean, limit = counts[key]["mean"], float(limit)
        print(f"  budget: {names[key]}, mean {mean:.0f} <= {limit:.0f} instructions: "
              f"{'met' if mean <= limit else 'OVER'}")
        if mean > limit:
            over.append(key)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"instructions": counts, "ns_per_tick": ns_per_tick}, f, indent=1)
    if over:
        print(f"error: it2 mcu bench: over budget: {', '.join(over)}", file=sys.stderr)
        sys.exit(1)
