"""SIL cases of the controller (`it2nav run`): a scripted simulator sends
frames over LCM and checks the answers, the safe stops and the error lines.
And a short training run of the real pair through it2 run."""
import hashlib
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

import lcm
from it2nav import motor_command_t, sensor_frame_t

from silkit import ROOT, lcm_url, lcmwire, port

IT2NAV = os.environ.get("IT2NAV_BIN", os.path.join(ROOT, "build", "host", "it2nav"))
EXPERIMENT = [sys.executable, "-m", "it2lab", "run"]   # `it2 run`
HERE = os.path.dirname(os.path.abspath(__file__))


class ScriptedSim:
    """Plays the simulator's side of the lockstep against a real controller:
    its own run id, the pairing (the first frame calls for a controller and
    the first claim wins), the run's key (a 0600 file handed to it2nav run
    --key-file, as it2 run does; key=False: --insecure), the tag
    and the CRC, as it2sim does."""

    def __init__(self, args=(), key=True):
        self.url = lcm_url(port())
        self.lc = lcm.LCM(self.url)
        self.answers = []                   # (motor_command_t, raw bytes), claims left out
        self.claims = []
        self.rejected = []                  # bytes failing their size, CRC or tag
        self.run_id = lcmwire.new_id()
        self.ctl_id = 0                     # the controller the run is paired with
        self.lc.subscribe("IT2_MOTORS", self._on_cmd)
        self.tmp = tempfile.TemporaryDirectory()
        self.err_path = os.path.join(self.tmp.name, "stderr")
        self.err = open(self.err_path, "w+")
        self.key, auth = None, ["--insecure"]
        if key:
            self.key = os.urandom(lcmwire.KEY_BYTES)
            key_path = os.path.join(self.tmp.name, "key")
            fd = os.open(key_path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
            os.write(fd, self.key)
            os.close(fd)
            auth = ["--key-file", key_path]
        self.proc = subprocess.Popen([IT2NAV, "run", "--lcm", self.url] + auth + list(args),
                                     stdout=subprocess.DEVNULL, stderr=self.err)

    def _on_cmd(self, _channel, data):
        try:
            cmd = lcmwire.open_msg(motor_command_t, data, self.key)
        except lcmwire.Dropped:
            self.rejected.append(bytes(data))
            return
        if cmd.claim:
            self.claims.append(cmd)
            if self.ctl_id == 0 and cmd.run_id == self.run_id:
                self.ctl_id = cmd.ctl_id
            return
        self.answers.append((cmd, bytes(data)))

    def seal(self, frame, run_id=None, ctl_id=None, unsigned=False):
        """frame's bytes as this simulator sends them (unsigned: as a forger
        without the key would, the ids and the CRC right, no tag)."""
        frame.run_id = self.run_id if run_id is None else run_id
        frame.ctl_id = self.ctl_id if ctl_id is None else ctl_id
        return lcmwire.seal(frame, None if unsigned else self.key)

    def publish(self, frame, **ids):
        self.lc.publish("IT2_SENSORS", self.seal(frame, **ids))

    @staticmethod
    def make(seq, episode=0, step=0, ranges=None, goal=5.0, angle=0.1, **flags):
        f = sensor_frame_t()
        f.utime, f.seq, f.episode, f.step = seq * 100000, seq, episode, step
        f.ranges_m = list(ranges) if ranges is not None else [2.5] * 15
        f.range_max_m, f.goal_dist_m, f.goal_angle_rad = 5.0, goal, angle
        f.eval = flags.get("eval", 0)
        f.collision = flags.get("collision", 0)
        f.goal_reached = flags.get("goal_reached", 0)
        f.timeout = flags.get("timeout", 0)
        f.done = flags.get("done", 0)
        return f

    def exchange(self, frame, wait=5.0):
        """Publish frame (again every 0.2 s, as the simulator does) until
        its answer arrives; returns (command, bytes)."""
        t0 = time.monotonic()
        while time.monotonic() - t0 < wait:
            paired = self.ctl_id
            self.publish(frame)
            t1 = time.monotonic()
            while time.monotonic() - t1 < 0.2 and self.ctl_id == paired:
                self.lc.handle_timeout(20)
                for cmd, raw in self.answers:
                    if cmd.seq == frame.seq and cmd.ctl_id == self.ctl_id != 0:
                        return cmd, raw
        raise AssertionError("no answer to frame %d within %g s" % (frame.seq, wait))

    def listen(self, secs):
        t0 = time.monotonic()
        while time.monotonic() - t0 < secs:
            self.lc.handle_timeout(20)

    def finish(self, seq, timeout=10.0):
        done = self.make(seq, done=1)
        for _ in range(3):
            self.publish(done)
        return self.wait(timeout)

    def wait(self, timeout=10.0):
        try:
            rc = self.proc.wait(timeout=timeout)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
                self.proc.wait()
        self.err.seek(0)
        self.stderr = self.err.read()
        self.err.close()
        self.tmp.cleanup()
        return rc


def drive(sim, n, start=0):
    """n frames of one episode approaching the goal; returns the answers."""
    return [sim.exchange(sim.make(start + s, step=s, goal=5.0 - 0.1 * s))[0] for s in range(n)]


def test_controller_answers_every_frame_once_with_its_seq():
    sim = ScriptedSim(["--seed", "3"])
    cmds = drive(sim, 20)
    assert [c.seq for c in cmds] == list(range(20))
    for c in cmds:
        assert c.utime == c.seq * 100000
        assert 0 <= c.action <= 4 and all(math.isfinite(q) for q in c.q)
    assert sim.finish(20) == 0, sim.stderr


def test_controller_drives_by_the_speed_law_and_the_action_angle():
    sim = ScriptedSim()
    cmd, _ = sim.exchange(sim.make(0, ranges=[1.0] * 15))
    v = (cmd.left_mps + cmd.right_mps) / 2
    omega = (cmd.right_mps - cmd.left_mps) / 0.4
    assert abs(v - 2.0 * 1.0 / 5.0) < 1e-6, v
    angle = [30, 15, 0, -15, -30][cmd.action]
    assert abs(omega * 0.1 - math.radians(angle)) < 1e-5, (omega, cmd.action)
    assert sim.finish(1) == 0


def test_repeated_frame_is_answered_with_the_same_bytes():
    sim = ScriptedSim()
    drive(sim, 3)
    f = sim.make(3, step=3, goal=4.7)
    _, first = sim.exchange(f)
    n = len(sim.answers)
    sim.publish(f)
    sim.listen(0.5)
    repeats = [raw for cmd, raw in sim.answers[n:] if cmd.seq == 3]
    assert repeats == [first], "%d repeats" % len(repeats)
    assert sim.finish(4) == 0


def test_nan_range_stops_the_motors_names_the_frame_and_the_loop_goes_on():
    sim = ScriptedSim()
    drive(sim, 2)
    bad = [2.5] * 15
    bad[6] = float("nan")
    cmd, _ = sim.exchange(sim.make(2, step=2, ranges=bad))
    assert (cmd.left_mps, cmd.right_mps, cmd.action) == (0.0, 0.0, -1)
    neg = [2.5] * 15
    neg[0] = -1.0
    cmd, _ = sim.exchange(sim.make(3, step=3, ranges=neg))
    assert cmd.action == -1
    cmd, _ = sim.exchange(sim.make(4, step=0))
    assert cmd.action >= 0
    assert sim.finish(5) == 0
    lines = [l for l in sim.stderr.splitlines() if "bad sensor frame" in l]
    assert len(lines) == 2 and lines[0].endswith("seq (2)"), sim.stderr


def test_undecodable_frames_are_dropped_reported_once_and_the_loop_goes_on():
    sim = ScriptedSim()
    drive(sim, 1)
    good = sim.seal(sim.make(1, step=1, goal=4.9))
    for junk in (b"\x00" * 7, good[:-5], b"\xff" * len(good)):
        sim.lc.publish("IT2_SENSORS", junk)
    sim.listen(0.3)
    cmd, _ = sim.exchange(sim.make(1, step=1, goal=4.9))
    assert cmd.action >= 0
    assert sim.finish(2) == 0
    lines = [l for l in sim.stderr.splitlines() if "does not decode" in l]
    assert len(lines) == 1, sim.stderr


def test_controller_stops_the_motors_and_exits_3_when_the_simulator_vanishes():
    sim = ScriptedSim(["--timeout", "1"])
    drive(sim, 5)
    t0 = time.monotonic()
    while sim.proc.poll() is None and time.monotonic() - t0 < 5:
        sim.lc.handle_timeout(50)
    sim.listen(0.2)
    rc = sim.wait()
    assert rc == 3, (rc, sim.stderr)
    assert "no sensor frame within 1 s" in sim.stderr and "motors stopped" in sim.stderr, sim.stderr
    stops = [c for c, _ in sim.answers if c.seq == -1]
    assert stops and all(c.left_mps == 0.0 and c.right_mps == 0.0 for c in stops)


def test_controller_with_no_simulator_at_all_exits_3():
    sim = ScriptedSim(["--timeout", "0.5"])
    rc = sim.wait()
    assert rc == 3 and sim.stderr.count("\n") <= 3, (rc, sim.stderr)


def test_unknown_algorithm_is_a_usage_error():
    p = subprocess.run([IT2NAV, "run", "--algo", "sarsa-lambda"], capture_output=True,
                       text=True, timeout=10)
    assert p.returncode == 2 and "unknown algorithm 'sarsa-lambda'" in p.stderr, p.stderr


def test_saved_parameters_reload_and_a_corrupt_file_is_refused():
    with tempfile.TemporaryDirectory() as tmp:
        params = os.path.join(tmp, "p.bin")
        sim = ScriptedSim(["--params-out", params])
        drive(sim, 10)
        assert sim.finish(10) == 0, sim.stderr
        blob = open(params, "rb").read()
        assert len(blob) == 16 + 4 * (12 * 3 + 5 * 81) + 4, len(blob)
        sim = ScriptedSim(["--params-in", params])
        assert sim.exchange(sim.make(0))[0].action >= 0
        assert sim.finish(1) == 0, sim.stderr
        bad = bytearray(blob)
        bad[100] ^= 0x40
        open(params, "wb").write(bad)
        p = subprocess.run([IT2NAV, "run", "--insecure", "--params-in", params, "--timeout",
                            "0.5"],
                           capture_output=True, text=True, timeout=10)
        assert p.returncode == 1, (p.returncode, p.stderr)
        assert "%s: cannot load parameters (corrupt data)" % params in p.stderr, p.stderr


def experiment(out, seed=4, algo="it2fnn-q", noise="0.05", extra=()):
    """A 3-episode run; a --map in extra replaces the default map."""
    return subprocess.run([*EXPERIMENT, "--map", os.path.join(ROOT, "maps", "default.json"),
                           "--algo", algo, "--episodes", "3", "--seed", str(seed),
                           "--noise", noise, "--out", out, "--quiet", *extra],
                          capture_output=True, text=True, timeout=120)


def test_short_training_run_writes_a_valid_result():
    with tempfile.TemporaryDirectory() as tmp:
        p = experiment(tmp)
        assert p.returncode == 0, p.stderr
        r = json.load(open(os.path.join(tmp, "result.json")))
        assert list(r) == ["map", "algo", "seed", "noise", "episodes",
                           "first_goal_episode", "eval", "complete", "evals",
                           "greedy_goal_episode", "config", "map_sha256",
                           "config_id", "version", "transport", "authenticated"], list(r)
        assert r["complete"] is True
        assert r["algo"] == "it2fnn-q" and r["seed"] == 4 and r["noise"] == 0.05
        assert [e["index"] for e in r["episodes"]] == [0, 1, 2]
        for e in r["episodes"]:
            assert e["outcome"] in ("goal", "collision", "timeout")
            assert 1 <= e["steps"] <= 2000 and abs(e["sim_time_s"] - 0.1 * e["steps"]) < 1e-6
        goals = [e["index"] for e in r["episodes"] if e["outcome"] == "goal"]
        assert r["first_goal_episode"] == (goals[0] if goals else None)
        ev = r["eval"]
        assert ev["outcome"] in ("goal", "collision", "timeout")
        assert len(ev["path"]) == ev["steps"] + 1 and ev["path_length_m"] >= 0.0
        assert ev["min_clearance_m"] >= 0.0


def test_a_clean_run_prints_no_counters_line_unless_verbose():
    with tempfile.TemporaryDirectory() as tmp:
        for transport in ("lcm", "inproc"):
            # noise 0: noisy ranges past the sensor's reach are clamped, and counted
            quiet = experiment(tmp, noise="0", extra=("--transport", transport))
            loud = experiment(tmp, noise="0", extra=("--transport", transport, "--verbose"))
            assert quiet.returncode == 0 and loud.returncode == 0, (quiet.stderr, loud.stderr)
            assert "counters:" not in quiet.stderr, (transport, quiet.stderr)
            lines = [l for l in loud.stderr.splitlines() if l.startswith("it2nav: counters:")]
            assert len(lines) == 1 and " frames=" in lines[0], (transport, loud.stderr)


def test_result_records_the_resolved_settings_map_hash_and_version():
    with tempfile.TemporaryDirectory() as tmp:
        p = experiment(tmp, extra=("--k-obs", "0.05", "--range-origin", "surface"))
        assert p.returncode == 0, p.stderr
        r = json.load(open(os.path.join(tmp, "result.json")))
        ctl, sim = r["config"]["controller"], r["config"]["simulator"]
        # the option given, and the defaults nobody gave, resolved
        assert ctl["reward.k_obs"] == 0.05 and ctl["reward.k_goal"] == 0.09, ctl
        assert ctl["agent.epsilon"] == 0.15 and ctl["algo"] == "it2fnn-q"
        assert ctl["constants"]["it2fnn.rules"] == 81
        assert sim["range_origin"] == "surface" and sim["noise"] == 0.05, sim
        assert sim["max_steps"] == 2000 and sim["constants"]["range_max_m"] == 5.0
        with open(os.path.join(ROOT, "maps", "default.json"), "rb") as f:
            assert r["map_sha256"] == hashlib.sha256(f.read()).hexdigest()
        assert re.fullmatch(r"[0-9a-f]{12}", r["config_id"]), r["config_id"]
        assert r["version"] and "None" not in r["version"]


def test_config_id_names_the_settings_not_the_seed():
    def dry(*args):
        p = subprocess.run([*EXPERIMENT, "--map", os.path.join(ROOT, "maps", "default.json"),
                            "--algo", "it2fnn-q", "--episodes", "3", "--out", "/nonexistent",
                            "--dry-run", *args], capture_output=True, text=True, timeout=30)
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout)["config_id"]
    base = dry("--seed", "1")
    assert dry("--seed", "2") == base
    assert dry("--seed", "1", "--k-obs", "0.05") != base
    assert dry("--seed", "1", "--noise", "0.05") != base
    assert dry("--seed", "1", "--k-obs", "0.09") == base  # the default, given


def test_a_bad_option_or_map_stops_before_anything_starts():
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out")
        for args, said in ((("--epsilon", "2"), "--epsilon"),
                           (("--noise", "-1"), "--noise"),
                           (("--map", os.path.join(HERE, "maps", "bad", "width-zero.json")),
                            "width-zero.json: width")):
            p = experiment(out, extra=args)
            assert p.returncode == 2, (args, p.returncode, p.stderr)
            assert len(p.stderr.strip().splitlines()) <= 2 and said in p.stderr, p.stderr
            assert not os.path.exists(out), args


def test_params_of_another_algorithm_stop_the_run_before_it_starts_naming_both_kinds():
    with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
        assert experiment(a, 5, noise="0", extra=("--transport", "inproc")).returncode == 0
        out = os.path.join(b, "out")
        p = experiment(out, 5, algo="fnn-q", extra=(
            "--episodes", "0", "--params-in", os.path.join(a, "params.bin")))
        assert p.returncode == 2, (p.returncode, p.stderr)
        lines = p.stderr.strip().splitlines()
        assert len(lines) == 1 and "holds it2fnn-q" in lines[0] and "needs fnn-q" in lines[0], lines
        assert not os.path.exists(out)


def test_episodes_0_with_params_in_is_the_greedy_run_of_those_parameters():
    with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
        assert experiment(a, 5, noise="0").returncode == 0
        trained = json.load(open(os.path.join(a, "result.json")))
        params = os.path.join(a, "params.bin")
        p = experiment(b, 5, noise="0", extra=("--episodes", "0", "--params-in", params))
        assert p.returncode == 0, p.stderr
        r = json.load(open(os.path.join(b, "result.json")))
        assert r["episodes"] == [] and r["eval"] == trained["eval"]
        ctl = r["config"]["controller"]
        assert (ctl["learn"], ctl["explore"]) == (0, 0), "a greedy-only run says it did not learn"
        with open(params, "rb") as f:
            assert r["params_sha256"] == hashlib.sha256(f.read()).hexdigest()
        assert r["config_id"] != trained["config_id"]


def test_fnn_q81_trains_and_records_its_81_rules_and_blob_kind():
    with tempfile.TemporaryDirectory() as tmp:
        p = experiment(tmp, algo="fnn-q81")
        assert p.returncode == 0, p.stderr
        r = json.load(open(os.path.join(tmp, "result.json")))
        assert r["algo"] == "fnn-q81" and r["complete"] is True
        assert [e["index"] for e in r["episodes"]] == [0, 1, 2]
        assert r["eval"]["outcome"] in ("goal", "collision", "timeout")
        ctl = r["config"]["controller"]
        assert ctl["algo"] == "fnn-q81"
        assert ctl["constants"]["fnn.sets_per_input"] == 3, ctl["constants"]
        assert ctl["constants"]["fnn.rules"] == 81, ctl["constants"]
        with open(os.path.join(tmp, "params.bin"), "rb") as f:
            blob = f.read()
        # the blob's kind (uint16 at offset 6) is fnn-q81's algo id, 4
        assert blob[:4] == b"IT2P" and int.from_bytes(blob[6:8], "little") == 4


def test_stream_q_trains_and_records_its_constants_and_blob_kind():
    with tempfile.TemporaryDirectory() as tmp:
        p = experiment(tmp, algo="stream-q")
        assert p.returncode == 0, p.stderr
        r = json.load(open(os.path.join(tmp, "result.json")))
        assert r["algo"] == "stream-q" and r["complete"] is True
        assert [e["index"] for e in r["episodes"]] == [0, 1, 2]
        ctl = r["config"]["controller"]
        assert ctl["algo"] == "stream-q"
        assert ctl["constants"]["streamq.hidden"] == 13, ctl["constants"]
        assert ctl["constants"]["streamq.lambda"] == 0.8, ctl["constants"]
        with open(os.path.join(tmp, "params.bin"), "rb") as f:
            blob = f.read()
        # the blob's kind (uint16 at offset 6) is stream-q's algo id, 5
        assert blob[:4] == b"IT2P" and int.from_bytes(blob[6:8], "little") == 5


def test_same_seed_same_result_bytes_for_every_algorithm():
    for algo in ("it2fnn-q", "fnn-q", "fnn-q81", "bp-q", "stream-q"):
        with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
            assert experiment(a, 7, algo).returncode == 0
            assert experiment(b, 7, algo).returncode == 0
            ra = open(os.path.join(a, "result.json"), "rb").read()
            rb = open(os.path.join(b, "result.json"), "rb").read()
            assert ra == rb, algo


def run_on(transport, out, map_name, algo, episodes, seed, *extra):
    p = subprocess.run([*EXPERIMENT, "--map", os.path.join(ROOT, "maps", map_name + ".json"),
                        "--algo", algo, "--episodes", str(episodes), "--seed", str(seed),
                        "--out", out, "--quiet", "--transport", transport, *extra],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, (transport, p.stderr)
    with open(os.path.join(out, "result.json")) as f:
        r = json.load(f)
    with open(os.path.join(out, "params.bin"), "rb") as f:
        return r, f.read()


def same_on_both_transports(out, map_name, algo, episodes, seed, *extra):
    """The run over LCM and in one process (under out/lcm, out/inproc): the
    same episodes, evaluations and parameters, byte for byte; the
    transport recorded, the config_id the same."""
    runs = {}
    for t in ("lcm", "inproc"):
        d = os.path.join(out, t)
        runs[t] = run_on(t, d, map_name, algo, episodes, seed, *extra)
    (a, pa), (b, pb) = runs["lcm"], runs["inproc"]
    label = (map_name, algo, extra)
    for key in ("episodes", "eval", "evals", "first_goal_episode", "complete"):
        assert json.dumps(a[key]) == json.dumps(b[key]), (label, key)
    assert pa == pb, (label, "params.bin")
    assert (a["transport"], b["transport"]) == ("lcm", "inproc")
    assert a["config_id"] == b["config_id"] and a["config"] == b["config"], label


def test_both_transports_give_the_same_run_for_every_algorithm_with_noise():
    for algo, extra in (("it2fnn-q", ("--noise", "0.05", "--eval-every", "2")),
                        ("fnn-q", ("--actuator-noise", "0.1", "--dropout", "0.1")),
                        ("fnn-q81", ("--noise", "0.05", "--range-origin", "surface")),
                        ("bp-q", ("--noise", "0.05", "--sarsa")),
                        ("stream-q", ("--noise", "0.05", "--eval-every", "2"))):
        with tempfile.TemporaryDirectory() as out:
            same_on_both_transports(out, "default", algo, 4, 11, *extra)


def test_both_transports_give_the_same_run_with_the_detour_and_saved_parameters():
    with tempfile.TemporaryDirectory() as out:
        same_on_both_transports(out, "u-trap", "it2fnn-q", 5, 5, "--detour-stall", "50")
        params = os.path.join(out, "lcm", "params.bin")
        same_on_both_transports(os.path.join(out, "greedy"), "u-trap", "it2fnn-q", 0, 6,
                                "--detour-stall", "50", "--params-in", params)


def detour_map_run(out, map_name, seed, timeout, *extra):
    """10 training episodes of IT2FNN-Q on maps/<map_name>.json, then the
    greedy run."""
    p = subprocess.run([*EXPERIMENT, "--map", os.path.join(ROOT, "maps", map_name + ".json"),
                        "--algo", "it2fnn-q", "--episodes", "10", "--seed", str(seed),
                        "--out", out, "--quiet", *extra],
                       capture_output=True, text=True, timeout=timeout)
    assert p.returncode == 0, p.stderr
    return json.load(open(os.path.join(out, "result.json")))


def u_trap_run(out, *extra):
    return detour_map_run(out, "u-trap", 1, 120, *extra)


def test_with_the_detour_layer_off_the_u_trap_holds_the_greedy_robot():
    with tempfile.TemporaryDirectory() as tmp:
        r = u_trap_run(tmp, "--detour-stall", "0")
        assert r["config"]["controller"]["detour.stall_steps"] == 0
        assert r["eval"]["outcome"] != "goal", r["eval"]["outcome"]


def test_at_the_defaults_the_greedy_robot_leaves_the_u_trap():
    with tempfile.TemporaryDirectory() as tmp:
        r = u_trap_run(tmp)
        assert r["config"]["controller"]["detour.stall_steps"] == 100, r["config"]
        ev = r["eval"]
        assert ev["outcome"] == "goal", ev["outcome"]
        # out of the U and round an arm: the path leaves the band between
        # the arms (y 3.2 .. 6.8) before the goal
        assert any(y > 7.2 or y < 2.8 for _, y in ev["path"]), "never left the U's band"


def narrow_gap_run(out, *extra):
    # seed 4: one whose policy alone stays under the wall after 10
    # episodes (seeds 1, 2, 5 and 6 pass without the layer; seed 3 fails
    # with it, as 3 of 30 do after 100 episodes: docs/results.md, "Detours")
    return detour_map_run(out, "narrow-gap", 4, 180, *extra)


def test_with_the_detour_layer_off_the_narrow_gap_holds_the_greedy_robot():
    with tempfile.TemporaryDirectory() as tmp:
        r = narrow_gap_run(tmp, "--detour-stall", "0")
        assert r["eval"]["outcome"] != "goal", r["eval"]["outcome"]


def test_at_the_defaults_the_greedy_robot_passes_the_narrow_gap_inside_it():
    with tempfile.TemporaryDirectory() as tmp:
        ev = narrow_gap_run(tmp)["eval"]
        assert ev["outcome"] == "goal", ev["outcome"]
        # the wall at y 4.85 .. 5.15 is open only for x in 4.5 .. 5.5
        crossing = [x for x, y in ev["path"] if 4.85 <= y <= 5.15]
        assert crossing and all(4.5 < x < 5.5 for x in crossing), crossing[:5]
