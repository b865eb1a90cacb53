"""SIL cases of message authentication (docs/reliability.md, "Security"):
a forger on the run's URL that knows the format, copies the ids and the
seq and computes the CRC, but has no key, drives nothing; the run's own
signed messages replayed change nothing; the key never appears on a
command line; key files others may read, or of the wrong size, are
refused; without a key a program starts only with --insecure, and says so."""
import json
import os
import signal
import stat
import subprocess
import sys
import tempfile
import time

from bus_cases import (DEFAULT_MAP, HOSTILE, LANE, children, cmdline, controller_drops,
                       experiment, quiet_result, result, same_run, write_key)
from ctl_cases import IT2NAV, ScriptedSim, drive
from runner import case, port
from silkit import IT2SIM, ROOT, lcm_url, lcmwire, run_sim
from it2nav import sensor_frame_t

FORGER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "forger.py")
PIL_BRIDGE = [sys.executable, "-m", "it2lab", "mcu", "bridge"]


class Forger:
    """tests/sil/forger.py on url, until stop()."""

    def __init__(self, url, mode, tmp):
        self.stats_path = os.path.join(tmp, "forger.json")
        self.proc = subprocess.Popen([sys.executable, FORGER, "--lcm", url, mode,
                                      "--stats", self.stats_path],
                                     stdout=subprocess.PIPE, text=True)
        assert self.proc.stdout.readline().strip() == "forger: ready"

    def wait_for(self, line):
        got = self.proc.stdout.readline().strip()
        assert got == line, got

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        self.proc.wait(timeout=10)
        with open(self.stats_path) as f:
            return json.load(f)["sent"]


def keyed_pair(tmp, url, key, seed=3, episodes=10, before_controller=None, ctl_args=()):
    """it2sim and `it2nav run` with it2 run's arguments for the
    seed (--noise 0.05, it2fnn-q) and the key file key (None: both
    --insecure), the controller started after before_controller() returns.
    Returns (sim.json, the simulator's status, the controller's status and
    stderr)."""
    auth = ["--key-file", key] if key else ["--insecure"]
    out = os.path.join(tmp, "sim.json")
    sim = subprocess.Popen([IT2SIM, "--map", DEFAULT_MAP, "--lcm", url, *auth, "--seed",
                            str(seed), "--episodes", str(episodes), "--noise", "0.05",
                            "--quiet", "--out", out], stderr=subprocess.PIPE, text=True)
    try:
        if before_controller:
            before_controller()
        ctl = subprocess.run([IT2NAV, "run", "--lcm", url, *auth, "--algo", "it2fnn-q",
                              "--seed", str(seed), *ctl_args], capture_output=True, text=True,
                             timeout=120)
        sim_rc = sim.wait(timeout=120)
    finally:
        if sim.poll() is None:
            sim.kill()
            sim.wait()
    with open(out) as f:
        return json.load(f), sim_rc, ctl.returncode, ctl.stderr


# --- forgers -------------------------------------------------------------

@case
def test_a_forger_that_claims_first_and_commands_drives_nothing_and_every_forgery_is_bad_tag():
    url = lcm_url(port())
    with tempfile.TemporaryDirectory() as tmp:
        quiet = quiet_result(3)
        forger = Forger(url, "--claim", tmp)
        try:
            sim, sim_rc, ctl_rc, ctl_err = keyed_pair(
                tmp, url, write_key(os.path.join(tmp, "key")),
                before_controller=lambda: forger.wait_for("forger: claimed"))
        finally:
            sent = forger.stop()
        assert sim_rc == 0 and ctl_rc == 0, ctl_err
        same_run(sim, quiet, "a forger on the bus")
        assert sent["claim"] >= 1 and sent.get("command", 0) > 100, sent
        d = sim["dropped"]
        forged = sent["claim"] + sent["command"]
        # Each forgery that reached the simulator fails its tag and nothing
        # else: every claim (all sent before the run paired), the commands
        # but those a forger lagging on a loaded machine sends after the run.
        assert sent["claim"] + min(100, sent["command"]) <= d["bad_tag"] <= forged, (d, sent)
        assert {k: v for k, v in d.items() if k != "bad_tag"} == dict.fromkeys(
            ("undecodable", "bad_crc", "wrong_run", "other_controller", "unexpected_seq"), 0), d


@case
def test_without_a_key_the_same_forger_takes_the_run():
    # What the key prevents: both programs --insecure, the forger claims
    # first and drives; the real controller never gets a frame of its own.
    url = lcm_url(port())
    with tempfile.TemporaryDirectory() as tmp:
        forger = Forger(url, "--claim", tmp)
        try:
            sim, sim_rc, ctl_rc, ctl_err = keyed_pair(
                tmp, url, None, episodes=1, ctl_args=["--timeout", "2"],
                before_controller=lambda: forger.wait_for("forger: claimed"))
        finally:
            sent = forger.stop()
        assert sim_rc == 0 and sim["complete"], sim
        assert ctl_rc == 3 and "no sensor frame within 2 s" in ctl_err, (ctl_rc, ctl_err)
        assert sent["command"] > 0 and sim["dropped"]["bad_tag"] == 0, (sent, sim["dropped"])


@case
def test_an_unsigned_call_for_a_controller_is_never_claimed():
    sim = ScriptedSim(["--timeout", "5"])
    call = sim.make(0)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 1.0:
        sim.lc.publish("IT2_SENSORS", sim.seal(call, unsigned=True))
        sim.listen(0.1)
    assert sim.claims == [], sim.claims
    cmd, _ = sim.exchange(call)             # the signed call: claimed, then answered
    assert len(sim.claims) >= 1 and cmd.action >= 0
    assert sim.finish(1) == 0, sim.stderr
    m = controller_drops(sim.stderr)
    assert m["bad_tag"] >= 5 and m["wrong_run"] == m["bad_crc"] == 0, m


@case
def test_forged_frames_to_the_controller_are_dropped_counted_and_never_acted_on():
    sim = ScriptedSim()
    drive(sim, 3)
    nan = [float("nan")] * 15    # a frame the firmware would answer with a stop
    forged = [sim.seal(sim.make(3, step=3, ranges=nan), unsigned=True),
              sim.seal(sim.make(3, step=3, goal_reached=1), unsigned=True),
              sim.seal(sim.make(3, step=3, done=1), unsigned=True)]
    bad = bytearray(sim.seal(sim.make(3, step=3, ranges=nan)))
    bad[-12] ^= 1                                   # the run's tag, one bit off
    bad[-4:] = lcmwire.crc_of(bytes(bad)).to_bytes(4, "big")
    for data in forged + [bytes(bad)]:
        sim.lc.publish("IT2_SENSORS", data)
    sim.listen(0.3)
    assert [c.seq for c, _ in sim.answers if c.seq not in (0, 1, 2)] == []
    cmd, _ = sim.exchange(sim.make(3, step=3, goal=4.7))
    assert cmd.action >= 0, "the firmware saw a forged frame"
    assert sim.finish(4) == 0, sim.stderr
    assert ("it2nav: dropped sensor frames: 0 undecodable, 0 wrong run id, 0 bad CRC, "
            "0 unexpected seq, 4 bad tag") in sim.stderr.splitlines(), sim.stderr


@case
def test_a_forger_of_frames_on_a_real_run_changes_nothing_and_the_controller_counts_it():
    url = lcm_url(port())
    with tempfile.TemporaryDirectory() as tmp:
        quiet = quiet_result(3)
        forger = Forger(url, "--frames", tmp)
        try:
            p = experiment(os.path.join(tmp, "run"), episodes=10, url=url)
        finally:
            sent = forger.stop()
        assert p.returncode == 0, p.stderr
        same_run(result(os.path.join(tmp, "run")), quiet, "forged frames")
        d = controller_drops(p.stderr)
        # Every forgery that reached it while it ran, and nothing else: a
        # forger lagging on a loaded machine sends some after the run.
        assert min(100, sent["frame"]) <= d["bad_tag"] <= sent["frame"], (d, sent)
        assert d["undecodable"] == d["wrong_run"] == d["bad_crc"] == 0, d
        assert d["unexpected_seq"] <= 3, d   # a resend overtaken, at most


@case
def test_the_runs_own_signed_messages_replayed_change_nothing():
    url = lcm_url(port())
    with tempfile.TemporaryDirectory() as tmp:
        quiet = quiet_result(3)
        stats = os.path.join(tmp, "replay.json")
        h = subprocess.Popen([sys.executable, HOSTILE, "--lcm", url, "--replay", "--stats", stats],
                             stdout=subprocess.PIPE, text=True)
        try:
            assert h.stdout.readline().strip() == "hostile: ready"
            p = experiment(os.path.join(tmp, "run"), episodes=10, url=url)
        finally:
            h.send_signal(signal.SIGTERM)
            h.wait(timeout=10)
        assert p.returncode == 0, p.stderr
        same_run(result(os.path.join(tmp, "run")), quiet, "replayed messages")
        sent = json.load(open(stats))["sent"]
        assert sent.get("replay IT2_SENSORS", 0) > 100 and sent.get("replay IT2_MOTORS", 0) > 100
        # Their tags are right: the run id and seq rules are what stop them.
        ctl = controller_drops(p.stderr)
        assert ctl["bad_tag"] == 0 and ctl["unexpected_seq"] > 100, ctl
        with open(os.path.join(tmp, "run", "sim.json")) as f:
            assert json.load(f)["dropped"]["bad_tag"] == 0


# --- the key ------------------------------------------------------------

def run_children(exp, timeout=30.0):
    """The two programs it2 run started, once both are there."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        kids = [c for c in children(exp.pid) if len(cmdline(c)) > 1]
        if len(kids) == 2:
            return kids
        time.sleep(0.02)
    raise AssertionError("it2 run started no two programs")


def key_path_of(argv):
    return argv[argv.index(b"--key-file") + 1].decode()


@case
def test_the_key_is_in_a_private_file_never_on_a_command_line_and_gone_after_the_run():
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        exp = experiment(out, episodes=10, wait=False, extra=["--quiet"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        try:
            kids = run_children(exp)
            argvs = {pid: cmdline(pid) for pid in kids + [exp.pid]}
            paths = {key_path_of(argvs[pid]) for pid in kids}
            assert len(paths) == 1, argvs
            path = paths.pop()
            st, dst = os.stat(path), os.stat(os.path.dirname(path))
            with open(path, "rb") as f:
                key = f.read()
        finally:
            err = exp.communicate(timeout=120)[1]
        assert exp.returncode == 0, err
        assert stat.S_IMODE(st.st_mode) == 0o600 and stat.S_IMODE(dst.st_mode) == 0o700, \
            (oct(st.st_mode), oct(dst.st_mode))
        assert len(key) == 32
        for pid, argv in argvs.items():
            line = b" ".join(argv)
            assert key not in line and key.hex().encode() not in line.lower(), (pid, argv)
        assert not os.path.exists(os.path.dirname(path)), "the key outlived the run"
        assert result(out)["authenticated"] is True


@case
def test_an_interrupted_run_removes_its_key():
    with tempfile.TemporaryDirectory() as tmp:
        exp = experiment(os.path.join(tmp, "run"), episodes=200, wait=False, extra=["--quiet"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        kids = run_children(exp)
        path = key_path_of(cmdline(kids[0]))
        assert os.path.exists(path)
        exp.send_signal(signal.SIGTERM)
        err = exp.communicate(timeout=30)[1]
        assert exp.returncode != 0, err
        assert not os.path.exists(os.path.dirname(path)), "the key outlived the run"
        for pid in kids:
            assert not os.path.exists("/proc/%d/cmdline" % pid) or cmdline(pid) == [b""], pid


def programs(url):
    """Each program that takes a key, as (name, argv before the key
    options): the simulator, the controller, the MCU's bridge."""
    return [("it2sim", [IT2SIM, "--map", LANE, "--lcm", url, "--episodes", "0",
                        "--max-steps", "1", "--peer-timeout", "0.2", "--quiet"]),
            ("it2nav run", [IT2NAV, "run", "--lcm", url, "--timeout", "0.2"]),
            ("pil-bridge", [*PIL_BRIDGE, "--socket", "/nonexistent",
                            "--lcm", url, "--config", "00", "--connect-timeout", "0.2"])]


def refused(argv):
    p = subprocess.run(argv, capture_output=True, text=True, timeout=20)
    assert p.returncode == 2 and p.stderr.count("\n") == 1, (argv, p.returncode, p.stderr)
    return p.stderr


@case
def test_a_program_without_key_file_or_insecure_refuses_to_start():
    for name, argv in programs(lcm_url(port())):
        err = refused(argv)
        assert "no key: pass --key-file FILE" in err and "--insecure" in err, (name, err)


@case
def test_a_key_file_group_or_others_may_read_is_refused():
    url = lcm_url(port())    # refused before either opens it
    with tempfile.TemporaryDirectory() as tmp:
        for mode in (0o640, 0o604, 0o660):
            key = write_key(os.path.join(tmp, "key%o" % mode), mode=mode)
            for name, argv in programs(url):
                err = refused(argv + ["--key-file", key])
                assert "readable by others (mode %03o)" % mode in err, (name, err)


@case
def test_a_key_file_not_of_exactly_32_bytes_is_refused():
    url = lcm_url(port())    # refused before either opens it
    with tempfile.TemporaryDirectory() as tmp:
        for n, said in ((0, "0 bytes"), (31, "31 bytes"), (33, "more than 32 bytes")):
            key = write_key(os.path.join(tmp, "key%d" % n), key=os.urandom(n))
            for name, argv in programs(url):
                err = refused(argv + ["--key-file", key])
                assert "not a key: %s, not 32" % said in err, (name, n, err)


@case
def test_insecure_says_so_in_one_line():
    for name, argv in programs(lcm_url(port())):
        p = subprocess.run(argv + ["--insecure"], capture_output=True, text=True, timeout=20)
        said = [l for l in p.stderr.splitlines() if "--insecure" in l]
        assert len(said) == 1 and "not authenticated" in said[0], (name, p.stderr)
        assert "no key" not in p.stderr, (name, p.stderr)


# --- readers ------------------------------------------------------------

@case
def test_readers_without_the_key_decode_every_message_of_a_keyed_run():
    raw = []
    run = run_sim(LANE, port(), None, ["--episodes", "1", "--max-steps", "3", "--quiet"])
    assert run.returncode == 0, run.stderr
    assert run.rejected == [] and run.key is not None
    for data in run.raw_frames:
        f = lcmwire.open_msg(sensor_frame_t, data)          # no key: a reader
        assert f.tag != lcmwire.NO_TAG and lcmwire.tag_ok(run.key, data)
        raw.append(f)
    assert len(raw) == len(run.frames) > 3
    assert all(p.tag != lcmwire.NO_TAG for p in run.poses), "an unsigned pose"


@case
def test_an_insecure_run_sends_all_zero_tags_and_checks_none():
    run = run_sim(LANE, port(), None, ["--episodes", "0", "--max-steps", "3", "--quiet"],
                  out=True, key=False)
    assert run.returncode == 0, run.stderr
    assert run.frames and all(f.tag == lcmwire.NO_TAG for f in run.frames)
    assert run.out["dropped"]["bad_tag"] == 0
    assert run.stderr.count("not authenticated") == 1, run.stderr


@case
def test_inproc_runs_record_authenticated_true():
    with tempfile.TemporaryDirectory() as tmp:
        p = experiment(tmp, episodes=1, extra=["--transport", "inproc"])
        assert p.returncode == 0, p.stderr
        r = result(tmp)
        assert r["transport"] == "inproc" and r["authenticated"] is True, r
        assert "authenticated" not in json.dumps(r["config"])
