"""Record the LCM traffic of a run with lcm-logger.

  it2 log --out FILE [--lcm URL] -- EXPERIMENT-ARGS...
      start lcm-logger, run `it2 run EXPERIMENT-ARGS --lcm URL`
      (URL: a private one unless given), stop the logger when it ends
  it2 log --out FILE [--lcm URL] [--seconds S] [--map MAP]
      record whatever runs on URL (default LCM's) until Ctrl-C or S seconds

Records with build/host/it2-record (tools/it2lab/viz/record.c: lcm-logger's file
format, an unbounded queue, so a busy machine costs memory, not messages),
or with --lcm-logger the stock lcm-logger. Writes FILE (an LCM log:
lcm-logplayer, it2 replay, it2 render read it) and FILE.json beside it
(the map, the URL, the command), then prints one summary line, which counts
the frames missing from the log. Exits with the experiment's status.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import time
from urllib.parse import urlparse

from it2lab.common import cli, lcm_url, paths
from it2lab.viz import runlog

TOOL = "log"


def udp_port(url):
    u = urlparse(url)
    return u.port if u.scheme == "udpm" else None


def bound(pid, port):
    """True once process pid has a UDP socket bound to port: lcm-logger
    binds its receive socket when it subscribes, so it hears from then on."""
    try:
        inodes = set()
        for fd in os.listdir("/proc/%d/fd" % pid):
            link = os.readlink("/proc/%d/fd/%s" % (pid, fd))
            if link.startswith("socket:["):
                inodes.add(link[8:-1])
        for table in ("/proc/net/udp", "/proc/net/udp6"):
            with open(table) as f:
                next(f)
                for line in f:
                    cols = line.split()
                    if int(cols[1].split(":")[1], 16) == port and cols[9] in inodes:
                        return True
    except OSError:
        pass
    return False


def recorder_cmd(url, out, stock):
    if stock:
        exe = paths.native_bin("lcm-logger")
        if exe is None:
            paths.fail(TOOL, "lcm-logger not found in %s: run `make lcm`" % paths.VENV)
        return [exe, "-q", "-f", "--lcm-url=" + url, out]
    exe = os.path.join(paths.BUILD, "it2-record")
    if not os.access(exe, os.X_OK):
        paths.fail(TOOL, "%s: not built (run `make viz`), or give --lcm-logger" % exe)
    return [exe, "--lcm-url", url, out]


def start_logger(url, out, stock):
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    cmd = recorder_cmd(lcm_url.listen_url(url), out, stock)
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    port = udp_port(url)
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline:
        if p.poll() is not None:
            paths.fail(TOOL, "%s exited with status %d: %s" % (
                os.path.basename(cmd[0]), p.returncode, p.stderr.read().strip()))
        if port is None or bound(p.pid, port):
            break
        time.sleep(0.02)
    else:
        stop_logger(p)
        paths.fail(TOOL, "%s did not subscribe to %s within 5 s" % (os.path.basename(cmd[0]), url))
    time.sleep(0.1)  # the group join follows the bind
    return p


def settle(path, quiet_s=0.3, limit_s=3.0):
    """Wait until the log stops growing: the last messages of a run are
    still in flight, and lcm-logger writes every 100 ms."""
    last, since, t0 = -1, time.monotonic(), time.monotonic()
    while time.monotonic() - t0 < limit_s:
        size = os.path.getsize(path) if os.path.exists(path) else 0
        if size != last:
            last, since = size, time.monotonic()
        elif time.monotonic() - since >= quiet_s:
            return
        time.sleep(0.05)


def stop_logger(p):
    """SIGINT, as Ctrl-C would; returns its stderr (errors, or it2-record's
    summary line)."""
    if p.poll() is None:
        p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        p.kill()
        _, err = p.communicate()
    return err or ""


def option(args, name):
    for i, a in enumerate(args):
        if a == name and i + 1 < len(args):
            return args[i + 1]
        if a.startswith(name + "="):
            return a.split("=", 1)[1]
    return None


def missing_frames(run):
    """Frames of the run absent from the log: seq counts every frame from 0."""
    seqs = sorted(p[0] for e in run.ordered() for p in e.poses)
    return (seqs[-1] + 1 - len(seqs)) if seqs else 0


def summary(out):
    run = runlog.read(out)
    eps = run.ordered()
    counts = ", ".join("%s %d" % kv for kv in sorted(run.counts.items()))
    ev = run.eval_episode()
    tail = "eval %s" % (ev.outcome or "cut short") if ev else "no eval episode"
    lost = missing_frames(run)
    return "%s: %d messages (%s), %d episodes, %s, done frame %s%s" % (
        out, sum(run.counts.values()), counts or "none", len(eps), tail,
        "yes" if run.done else "no",
        ", %d frames MISSING" % lost if lost else ", no frame missing")


def interrupted(*_):
    """SIGTERM ends a recording as Ctrl-C does: the log is closed properly."""
    raise KeyboardInterrupt


def main(argv):
    if "--" in argv:
        i = argv.index("--")
        argv, exp_args = argv[:i], argv[i + 1:]
    else:
        exp_args = None
    ap = cli.Parser("it2 log", __doc__)
    ap.add_argument("--out", required=True, help="log file to write")
    ap.add_argument("--lcm", help="LCM URL to record")
    ap.add_argument("--seconds", type=float, help="stop after S seconds (no experiment)")
    ap.add_argument("--map", help="map to note beside the log (no experiment)")
    ap.add_argument("--lcm-logger", action="store_true",
                    help="record with LCM's lcm-logger instead of it2-record (it may drop"
                         " messages when the machine is busy)")
    a = ap.parse_args(argv)
    if exp_args is not None and not exp_args:
        ap.error("nothing after --: give the experiment's arguments")
    if exp_args is not None and option(exp_args, "--lcm"):
        ap.error("give --lcm before --, not to the experiment")
    url = a.lcm or (lcm_url.private_url() if exp_args else lcm_url.DEFAULT_URL)

    signal.signal(signal.SIGTERM, interrupted)
    meta = {"lcm_url": url, "map": a.map or (option(exp_args, "--map") if exp_args else None)}
    logger = start_logger(url, a.out, a.lcm_logger)
    status = 0
    try:
        if exp_args:
            meta["experiment"] = exp_args + ["--lcm", url]
            cmd = paths.it2("run") + meta["experiment"]
            try:
                status = subprocess.call(cmd)
                settle(a.out)
            except KeyboardInterrupt:
                status = 130
        else:
            print("log: recording %s into %s (Ctrl-C stops)" % (url, a.out), flush=True)
            try:
                if a.seconds is not None:
                    time.sleep(a.seconds)
                else:
                    logger.wait()
            except KeyboardInterrupt:
                pass
    finally:
        err = stop_logger(logger)
    if logger.returncode != 0:
        print(err.strip(), file=sys.stderr)
        paths.fail(TOOL, "the recorder exited with status %d" % logger.returncode)
    with open(a.out + ".json", "w") as f:
        json.dump(meta, f, indent=1)
        f.write("\n")
    if not os.path.exists(a.out):
        paths.fail(TOOL, "%s: the recorder wrote nothing" % a.out)
    print("log: " + summary(a.out), flush=True)
    return status
