"""SIL cases of bad input to the controller (`it2nav run`): a scripted
simulator sends bad readings, repeated, delayed and dropped frames over
LCM; the answers must stop the motors where docs/design.md ("Bad input")
says so, and the one counters line at the end must count every kind and
every learning update."""
import math
import re

from ctl_cases import ScriptedSim

COUNTERS = re.compile(r"^it2nav: counters:((?: \w+=\d+)+)$", re.M)


def counters(stderr):
    lines = COUNTERS.findall(stderr)
    assert len(lines) == 1, "want one counters line: %r" % stderr
    return {k: int(v) for k, v in (kv.split("=") for kv in lines[0].split())}


def stopped(cmd):
    return (cmd.left_mps, cmd.right_mps, cmd.action) == (0.0, 0.0, -1)


def goal_at(step):
    return 8.0 - 0.05 * step


def with_range(beam, value):
    r = [2.5] * 15
    r[beam] = value
    return {"ranges": r}


# (name, what it changes in a frame, counter it adds to, rejected?)
BAD = [
    ("nan range", with_range(6, float("nan")), "bad_range", True),
    ("infinite range", with_range(0, float("inf")), "bad_range", True),
    ("negative range", with_range(14, -0.3), "bad_range", True),
    ("zero D", {"range_max": 0.0}, "bad_d", True),
    ("nan D", {"range_max": float("nan")}, "bad_d", True),
    ("nan bearing", {"angle": float("nan")}, "bad_angle", True),
    ("infinite bearing", {"angle": float("-inf")}, "bad_angle", True),
    ("bearing of 1e6 rad", {"angle": 1e6}, "bad_angle", True),
    ("nan goal distance", {"goal": float("nan")}, "bad_goal", True),
    ("negative goal distance", {"goal": -1.0}, "bad_goal", True),
    ("range above D", with_range(7, 5.4), "clamped", False),
    ("bearing past pi", {"angle": 0.1 + 2 * math.pi}, "wrapped", False),
    ("goal distance jump", {"goal": 1e30}, "jumps", False),
]


def frame(sim, seq, step, change=None):
    change = dict(change or {})
    d = change.pop("range_max", 5.0)
    f = sim.make(seq, step=step, goal=change.pop("goal", goal_at(step)), **change)
    f.range_max_m = d
    return f


def test_input_of_every_bad_kind_is_stopped_or_repaired_and_counted():
    sim = ScriptedSim(["--seed", "5"])
    seq, step = 0, 0
    want = {}
    updates, prev_clean = 0, False
    for name, change, counter, rejected in BAD:
        # two good frames, then the bad one; updates by the rule: a clean
        # frame that continues a clean one
        for _ in range(2):
            cmd, _ = sim.exchange(frame(sim, seq, step))
            assert cmd.action >= 0, name
            updates += prev_clean and step > 0
            prev_clean = True
            seq, step = seq + 1, step + 1
        cmd, _ = sim.exchange(frame(sim, seq, step, change))
        if rejected:
            assert stopped(cmd), (name, cmd.left_mps, cmd.right_mps, cmd.action)
        else:
            assert cmd.action >= 0 and all(math.isfinite(q) for q in cmd.q), name
        clean = not rejected and counter != "jumps"
        updates += clean and prev_clean
        prev_clean = clean
        want[counter] = want.get(counter, 0) + (2 if counter == "jumps" else 1)
        seq, step = seq + 1, step + 1
    cmd, _ = sim.exchange(frame(sim, seq, step))  # back from the jump
    assert sim.finish(seq + 1) == 0, sim.stderr
    got = counters(sim.stderr)
    for k in ("bad_range", "bad_d", "bad_angle", "bad_goal", "clamped", "wrapped", "jumps"):
        assert got[k] == want[k], (k, got[k], want[k], sim.stderr)
    assert got["rejected"] == sum(1 for b in BAD if b[3]), got
    assert got["frames"] == seq + 1 and got["gaps"] == 0, got
    assert got["updates"] == updates and got["refused"] == 0, (got, updates)
    assert sim.stderr.count("bad sensor frame") == got["rejected"], sim.stderr
    assert sim.stderr.rstrip().splitlines()[-1].startswith("it2nav: counters:"), sim.stderr


def test_input_repeated_delayed_and_dropped_frames_never_learn_twice():
    sim = ScriptedSim(["--seed", "5"])
    # (step, what the firmware must make of it): a repeat of step 3 under a
    # new seq, step 2 delivered late, step 8 dropped
    script = [0, 1, 2, 3, 3, 4, 5, 2, 6, 7, 9, 10]
    learns = [0, 1, 1, 1, 0, 0, 1, 0, 0, 1, 0, 1]
    answers = []
    for seq, step in enumerate(script):
        cmd, raw = sim.exchange(frame(sim, seq, step))
        answers.append(raw)
        assert cmd.action >= 0, (seq, step)  # stale frames are answered, not stopped
    last = len(script) - 1
    # the same seq again, and a seq older than the last: the host binding
    # answers the first from its cache and drops the second
    n = len(sim.answers)
    for _ in range(3):
        sim.publish(frame(sim, last, script[last]))
    sim.publish(frame(sim, 4, 11))
    sim.listen(0.5)
    again = [raw for cmd, raw in sim.answers[n:]]
    assert again and all(raw == answers[last] for raw in again), len(again)
    assert sim.finish(last + 1) == 0, sim.stderr
    got = counters(sim.stderr)
    assert got["frames"] == len(script), got
    assert (got["repeats"], got["backwards"], got["gaps"]) == (1, 1, 1), got
    assert got["updates"] == sum(learns), (got, sum(learns))
    assert got["rejected"] == 0 and got["refused"] == 0, got
    assert got["host_repeats"] >= 3 and got["host_stale"] >= 1, got
    assert got["host_frames"] == len(script) + 1, got  # and the done frame
