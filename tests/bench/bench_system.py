#!/usr/bin/env python3
"""Whole-program rows of `make bench` (docs/performance.md), in one run:

  mcu     instructions per control step on the Cortex-M4F, from `make size`'s
          QEMU bench (--mcu FILE: it2 mcu bench's --json);
  run     `make run`'s wall time, built and warm (the median of --reps);
  pil     `make pil`'s run: ms per control step of the firmware in QEMU and
          of the same run on the host (it2 pil's and it2 run's
          wall time over their frames), both taken here;
  sweep   wall time of `make sweep`, the paper's 330 runs (it2 sweep, its
          default --transport inproc, --jobs 2, into a fresh directory),
          once; --no-sweep leaves it out.

    bench_system.py --mcu FILE --json FILE [--reps R] [--no-sweep]
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_loop import experiment  # noqa: E402  (a timed it2 run run)


def timed(cmd, **kw):
    """(wall seconds, stdout + stderr) of cmd run from the root; exits on failure."""
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=1800, **kw)
    dt = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit("error: bench_system: %s exited %d:\n%s%s" % (" ".join(cmd), p.returncode,
                                                              p.stdout, p.stderr))
    return dt, p.stdout + p.stderr


def spread(values):
    return {"median": statistics.median(values), "min": min(values), "max": max(values),
            "reps": len(values)}


def mcu_rows(path):
    with open(path) as f:
        ins = json.load(f)["instructions"]
    return [{"section": "mcu", "name": k, "unit": "instructions", **ins[k]}
            for k in ("train", "eval") if k in ins]


def run_row(reps):
    make = ["make", "--no-print-directory"]
    timed(make + ["run"])  # built and warm before the timed ones
    return {"section": "wall", "name": "make_run", "unit": "s",
            **spread([timed(make + ["run"])[0] for _ in range(reps)])}


def pil_row():
    with tempfile.TemporaryDirectory() as d:
        dt, out = timed(["make", "--no-print-directory", "pil", "PIL_DIR=" + d])
        m = re.search(r"(\d+) steps in ([0-9.]+) s \(([0-9.]+) ms per step\)", out)
        if not m:
            sys.exit("error: bench_system: no 'ms per step' in make pil's output:\n" + out)
    # make pil's host run again (default map, seed 1, 3 episodes, no
    # noise), timed: make pil itself times only the MCU's.
    host_frames, host_dt = experiment(3)
    host_ms = 1000.0 * host_dt / host_frames
    return {"section": "wall", "name": "pil", "unit": "ms_per_step", "median": float(m.group(3)),
            "steps": int(m.group(1)), "host_ms_per_step": host_ms, "make_pil_s": dt}


def paper_sweep_row():
    """`make sweep`: the paper's runs (3 algorithms x 30 seeds x 2 noise levels
    on the default map, IT2FNN-Q x 30 seeds on five more maps), into a fresh
    directory, at the sweep's default transport."""
    d = tempfile.mkdtemp(prefix="it2-bench-paper-")
    try:
        dt, _ = timed(["make", "--no-print-directory", "sweep", "SWEEP_DIR=" + d, "JOBS=2"])
        runs = sum(1 for _, _, files in os.walk(d) for f in files if f == "result.json")
    finally:
        shutil.rmtree(d, ignore_errors=True)
    return {"section": "wall", "name": "sweep_paper", "unit": "s", "median": dt, "runs": runs,
            "transport": "inproc"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mcu", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--no-sweep", action="store_true")
    a = ap.parse_args()
    rows = mcu_rows(a.mcu) + [run_row(a.reps), pil_row()]
    if not a.no_sweep:
        rows.append(paper_sweep_row())
    with open(a.json, "w") as f:
        json.dump({"rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
