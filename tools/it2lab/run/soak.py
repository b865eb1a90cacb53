"""Soak: one long run of the simulator and the controller (at least
--steps control steps: many short episodes of --max-steps), watching the
memory of both processes; then the saved parameters checked finite.

  it2 soak [--steps N] [--max-steps M] [--map FILE] [--seed S] [--noise F]
             [--out DIR] [--sim EXE] [--ctl EXE]

Memory is read from /proc/PID/status (VmRSS, and VmHWM, the peak): at the
start (once 1 % of the episodes, at least 10, are done, so that start-up
allocations are behind) and at the end (the last training episode). It is
flat when the end is within SLACK_KIB of the start for the controller,
which keeps no per-step or per-episode data, and within SLACK_KIB plus
64 B per episode for the simulator, whose run record keeps 32 B per
training episode (sim/record.hpp; a std::vector may hold twice that).

The parameters (--params-out) are read as the blob of
firmware/params/it2_blob.h: magic, length and CRC-32 checked, every
payload float finite.

Prints one summary line; writes DIR/soak.json. Exit status: 0 the run
completed, memory flat and parameters finite; 1 otherwise; 2 bad usage.
"""
import argparse
import json
import math
import os
import re
import struct
import subprocess
import time
import zlib

from it2lab.common import cli, lcm_url, lcmwire, paths

SLACK_KIB = 256
SIM_RECORD_B = 64          # per training episode, see the docstring
BLOB_MAGIC = 0x50325449    # "IT2P", firmware/params/it2_blob.h
BLOB_HEADER, BLOB_TRAILER = 16, 4
COUNTERS = re.compile(r"^it2nav: counters:((?: \w+=\d+)+)$", re.M)


def parse_args(argv):
    p = cli.Parser("it2 soak", __doc__)
    p.add_argument("--steps", type=int, default=1000000, help="control steps, at least")
    p.add_argument("--max-steps", type=int, default=100, help="episode limit (it2sim)")
    p.add_argument("--map", default=paths.DEFAULT_MAP)
    p.add_argument("--seed", default="1")
    p.add_argument("--noise", default="0.05")
    p.add_argument("--out", default=os.path.join(paths.ROOT, "build", "soak"))
    p.add_argument("--sim", default=paths.IT2SIM_BIN)
    p.add_argument("--ctl", default=paths.IT2NAV_BIN)
    a = p.parse_args(argv)
    if a.steps < 1 or a.max_steps < 1:
        p.error("--steps and --max-steps must be positive")
    return a


def memory(pid):
    """VmRSS and VmHWM of pid in KiB, or None once it has gone."""
    try:
        with open("/proc/%d/status" % pid) as f:
            text = f.read()
    except OSError:
        return None
    got = {}
    for key in ("VmRSS", "VmHWM", "RssAnon", "RssFile"):
        m = re.search(r"^%s:\s+(\d+) kB$" % key, text, re.M)
        if not m:
            return None
        got[key] = int(m.group(1))
    return got


def check_blob(path):
    """(number of floats, all finite, why not) of a parameter blob."""
    with open(path, "rb") as f:
        blob = f.read()
    if len(blob) < BLOB_HEADER + BLOB_TRAILER:
        return 0, False, "shorter than a header"
    magic, _version, _kind, _shape, n = struct.unpack_from("<IHHII", blob, 0)
    if magic != BLOB_MAGIC or BLOB_HEADER + n + BLOB_TRAILER != len(blob) or n % 4:
        return 0, False, "bad magic or length"
    (crc,) = struct.unpack_from("<I", blob, len(blob) - BLOB_TRAILER)
    if zlib.crc32(blob[:-BLOB_TRAILER]) != crc:
        return 0, False, "bad CRC-32"
    floats = struct.unpack_from("<%df" % (n // 4), blob, BLOB_HEADER)
    bad = sum(1 for v in floats if not math.isfinite(v))
    return len(floats), bad == 0, "%d not finite" % bad if bad else ""


def run(a):
    os.makedirs(a.out, exist_ok=True)
    # every episode is max-steps moves and its terminal frame unless it
    # ends sooner: 5 % more episodes than that needs, then counted
    episodes = math.ceil(a.steps * 1.05 / (a.max_steps + 1))
    warm = max(10, episodes // 100)
    url = lcm_url.private_url()
    params = os.path.join(a.out, "params.bin")
    if os.path.exists(params):
        os.remove(params)
    ctl_cmd = [a.ctl, "run", "--lcm", url, "--key-file", a.key_file, "--seed", a.seed,
               "--params-out", params, "--verbose"]
    sim_cmd = [a.sim, "--map", a.map, "--lcm", url, "--key-file", a.key_file,
               "--episodes", str(episodes),
               "--max-steps", str(a.max_steps), "--seed", a.seed, "--noise", a.noise,
               "--out", os.path.join(a.out, "sim.json")]
    ctl_err = open(os.path.join(a.out, "it2nav.stderr"), "w+")
    t0 = time.monotonic()
    ctl = subprocess.Popen(ctl_cmd, stderr=ctl_err)
    sim = subprocess.Popen(sim_cmd, stdout=subprocess.PIPE, text=True)
    procs = {"it2sim": sim.pid, "it2nav": ctl.pid}
    start, end, peak = {}, {}, {k: 0 for k in procs}
    series = []              # (episode, VmRSS of each), every 5 % of the run
    every = max(1, episodes // 20)
    done_episodes = 0
    try:
        for line in sim.stdout:
            if not line.startswith("episode"):
                continue
            done_episodes += 1
            sample = done_episodes in (1, warm, episodes) or done_episodes % every == 0
            if not sample and (done_episodes < warm or done_episodes % 10):
                continue
            row = {"episode": done_episodes}
            for name, pid in procs.items():
                m = memory(pid)
                if m:
                    peak[name] = max(peak[name], m["VmRSS"])
                    row[name] = {"VmRSS": m["VmRSS"], "RssAnon": m["RssAnon"]}
                    if done_episodes == warm:
                        start[name] = m
                    if done_episodes >= warm:
                        end[name] = m
            if sample:
                series.append(row)
        sim_rc = sim.wait()
        ctl_rc = ctl.wait(timeout=30)
    finally:
        for p in (sim, ctl):
            if p.poll() is None:
                p.kill()
                p.wait()
    wall = time.monotonic() - t0
    ctl_err.seek(0)
    stderr = ctl_err.read()
    ctl_err.close()
    found = COUNTERS.findall(stderr)
    counters = {k: int(v) for k, v in (kv.split("=") for kv in found[-1].split())} \
        if found else {}
    n_floats, finite, why = check_blob(params) if os.path.exists(params) else \
        (0, False, "no parameters saved")
    steps = counters.get("frames", 0)
    slack = {"it2nav": SLACK_KIB, "it2sim": SLACK_KIB + SIM_RECORD_B * episodes // 1024}
    flat = {k: bool(start.get(k) and end.get(k)) and
            end[k]["VmRSS"] - start[k]["VmRSS"] <= slack[k] and
            end[k]["VmHWM"] - start[k]["VmHWM"] <= slack[k] for k in procs}
    problems = []
    if sim_rc != 0 or ctl_rc != 0:
        problems.append("exit status: it2sim %s, it2nav %s" % (sim_rc, ctl_rc))
    if steps < a.steps:
        problems.append("%d control steps, fewer than %d" % (steps, a.steps))
    for k in procs:
        if not flat[k]:
            s, e = start.get(k) or {}, end.get(k) or {}
            problems.append("%s: VmRSS grew %s KiB, VmHWM %s KiB, more than the %d KiB allowed" % (
                k, e.get("VmRSS", 0) - s.get("VmRSS", 0), e.get("VmHWM", 0) - s.get("VmHWM", 0),
                slack[k]))
    if not finite:
        problems.append("parameters: " + why)
    report = {
        "command": {"it2sim": sim_cmd, "it2nav": ctl_cmd},
        "episodes": episodes, "max_steps": a.max_steps, "steps": steps,
        "wall_s": round(wall, 1), "steps_per_s": round(steps / wall) if wall > 0 else None,
        "memory_kib": {k: {"start": start.get(k), "end": end.get(k), "max_rss": peak[k],
                           "slack": slack[k], "flat": flat[k]} for k in procs},
        "memory_start_episode": warm,
        "memory_series_kib": series,
        "params": {"path": params, "floats": n_floats, "finite": finite},
        "counters": counters,
        "ok": not problems, "problems": problems,
    }
    with open(os.path.join(a.out, "soak.json"), "w") as f:
        json.dump(report, f, indent=1)
        f.write("\n")

    def mem(k):
        s, e = start.get(k) or {}, end.get(k) or {}
        return "%s VmRSS %s -> %s KiB (VmHWM %s -> %s)" % (
            k, s.get("VmRSS"), e.get("VmRSS"), s.get("VmHWM"), e.get("VmHWM"))
    print("soak: %d control steps in %d episodes, %.0f s (%s steps/s); %s; %s; "
          "%d parameters %s; %s" % (
              steps, episodes, wall, report["steps_per_s"], mem("it2sim"), mem("it2nav"),
              n_floats, "finite" if finite else "NOT finite", "ok" if not problems
              else "FAILED: " + "; ".join(problems)))
    return 0 if not problems else 1


def main(argv):
    a = parse_args(argv)
    with lcmwire.key_file() as (a.key_file, _key):   # the run's key, as it2 run's
        return run(a)
