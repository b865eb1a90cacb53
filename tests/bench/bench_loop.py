#!/usr/bin/env python3
"""Loop-rate rows of `make bench` (docs/performance.md), in one run:

  pingpong   the bare transport: lcm_pingpong's round trips per second with
             the encoded sizes of a sensor frame and a motor command (each
             repetition the fastest of 5 runs of 500 trips);
  sim        it2sim in lockstep with a trivial Python responder
             (tests/sil/bench.py: 10 episodes of 2000 steps), steps per
             second;
  loop       the closed loop: it2 run, it2sim and it2nav run
             (IT2FNN-Q, default map, --episodes, seed 1), frames per second
             of wall time (every training and evaluation step is a frame;
             the wall time includes starting both programs);
  steady     the same loop without its start and end: the frames and the
             wall time of that run less those of the same run with
             --episodes 0 (start, the greedy run, the results written),
             timed beside it. The ping-pong's rate, too, is taken within
             one run of its programs.

    bench_loop.py --pingpong BIN --sim BIN --json FILE [--reps R] [--episodes N]

Needs the venv's python with the generated LCM types on PYTHONPATH."""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from it2lab.common.lcm_url import private_url  # noqa: E402
from it2lab.study.stats import quantiles  # noqa: E402


def sizes():
    """Encoded sizes of a sensor frame and a motor command (fields zero)."""
    try:
        from it2lab.common import lcmwire
        from it2nav import motor_command_t, sensor_frame_t
        return lcmwire.size_of(sensor_frame_t), lcmwire.size_of(motor_command_t)
    except Exception:  # noqa: BLE001  (sizes are a detail of the row)
        return 128, 64


def experiment(episodes):
    """(frames, wall seconds) of one it2 run run."""
    with tempfile.TemporaryDirectory() as d:
        t0 = time.monotonic()
        subprocess.run([sys.executable, "-m", "it2lab", "run", "--map", "maps/default.json",
                        "--algo", "it2fnn-q", "--episodes", str(episodes), "--seed", "1",
                        "--out", d, "--quiet"], capture_output=True, text=True,
                       timeout=900, cwd=ROOT, check=True)
        dt = time.monotonic() - t0
        with open(os.path.join(d, "result.json")) as f:
            res = json.load(f)
    return sum(e["steps"] for e in res["episodes"]) + res["eval"]["steps"], dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pingpong", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--episodes", type=int, default=50)
    a = ap.parse_args()
    rows = []
    fsize, csize = sizes()

    out = subprocess.run([a.pingpong, "--url", private_url(), "--trips", "500", "--reps", str(a.reps),
                          "--size", str(fsize), "--reply-size", str(csize)],
                         capture_output=True, text=True, timeout=600, check=True).stdout
    pp = json.loads(out)
    row = {"section": "loop", "name": "lcm_pingpong", "n": 0, "unit": "per_s",
           "size": fsize, "reply_size": csize}
    row.update(quantiles(pp["trips_per_s"]))
    rows.append(row)

    sim = []
    for _ in range(a.reps):
        p = subprocess.run([sys.executable, os.path.join(ROOT, "tests/sil/bench.py"), "--sim", a.sim],
                           capture_output=True, text=True, timeout=600, cwd=ROOT)
        m = re.search(r"([0-9.]+) steps/s", p.stdout)
        if p.returncode != 0 or not m:
            sys.stderr.write(p.stdout + p.stderr)
            return 1
        sim.append(float(m.group(1)))
    row = {"section": "loop", "name": "sim_trivial_responder", "n": 0, "unit": "per_s"}
    row.update(quantiles(sim))
    rows.append(row)

    loop, steady, frames = [], [], 0
    for _ in range(a.reps):
        frames, dt = experiment(a.episodes)
        frames0, dt0 = experiment(0)
        loop.append(frames / dt)
        steady.append((frames - frames0) / (dt - dt0))
    row = {"section": "loop", "name": "closed_loop_it2fnn_q", "n": a.episodes, "unit": "per_s",
           "frames": frames}
    row.update(quantiles(loop))
    rows.append(row)
    row = {"section": "loop", "name": "closed_loop_it2fnn_q_steady", "n": a.episodes,
           "unit": "per_s", "frames": frames - frames0}
    row.update(quantiles(steady))
    rows.append(row)

    print("loop rates (median [min, max] of %d reps; per second of wall time):" % a.reps)
    for r in rows:
        print("  %-28s %8.0f [%6.0f, %6.0f]" % (r["name"], r["median"], r["min"], r["max"]))
    with open(a.json, "w") as f:
        json.dump({"reps": a.reps, "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
