"""SIL cases of the simulator's uncertainties: beam dropout (--dropout P),
wheel-speed errors (--actuator-noise F) and how they sit beside the range
noise (--noise F): each from a stream of its own, so turning one on leaves
the others' draws as they were, and off (0) changes nothing."""
import json
import os
import subprocess

from silkit import (BEAMS, IT2SIM, MAPS, RANGE, ROOT, WHEEL_BASE, Cmd, expected_ranges,
                    load, port, run_sim, wheels)

ROOM = os.path.join(MAPS, "beams-room.json")  # every beam hits a wall within D
LANE = os.path.join(MAPS, "lane.json")        # open ahead for 4 m
DEFAULT = os.path.join(ROOT, "maps", "default.json")


def ok(run):
    assert run.returncode == 0, "exit %s, stderr: %s" % (run.returncode, run.stderr)
    assert "error" not in run.stderr, run.stderr


def standing_ranges(args, steps=20):
    """Every frame's ranges (from the surface) of a robot told to stand
    still in the room, but the terminal and done frames."""
    run = run_sim(ROOM, port(), None, ["--episodes", "0", "--max-steps", str(steps), "--quiet",
                                       "--range-origin", "surface"] + args)
    ok(run)
    return [list(f.ranges_m) for f in run.unique_frames()[:-1]]


def driven_poses(args, v=1.0, steps=20):
    """(x, y, theta, v, omega) after each move of a blind controller that
    commands v m/s on both wheels, whatever it sees, along the lane."""
    run = run_sim(LANE, port(), lambda f: Cmd(*wheels(v, 0.0)),
                  ["--episodes", "0", "--max-steps", str(steps), "--quiet"] + args)
    ok(run)
    poses = [run.pose_for(f.seq) for f in run.unique_frames() if f.step > 0 and not f.done]
    return [(p.x_m, p.y_m, p.theta_rad, p.v_mps, p.omega_radps) for p in poses]


# --- dropout ---------------------------------------------------------------

def test_dropout_1_reads_every_beam_at_exactly_d():
    frames = standing_ranges(["--dropout", "1"])
    assert frames and all(r == RANGE for f in frames for r in f), frames[0]


def test_dropout_reads_either_d_or_the_true_range_about_p_of_the_time():
    want = expected_ranges(load(ROOM), (6.0, 2.0, 0.0))
    assert max(want) < RANGE - 0.1, "a beam that reads D anyway tells nothing"
    frames = standing_ranges(["--dropout", "0.3"])
    readings = [(f[i], want[i]) for f in frames for i in range(BEAMS)]
    dropped = sum(1 for r, _ in readings if r == RANGE)
    assert all(r == RANGE or abs(r - w) < 2e-4 for r, w in readings), readings
    # 300 readings at p = 0.3: 90 expected, sd 7.9; 4 sd either side.
    assert 58 <= dropped <= 122, dropped


def test_dropout_0_gives_the_bytes_of_no_dropout():
    assert standing_ranges(["--noise", "0.05", "--dropout", "0"]) == \
        standing_ranges(["--noise", "0.05"])


def test_dropout_leaves_the_range_noise_of_the_other_beams_as_it_was():
    noisy = standing_ranges(["--noise", "0.05", "--seed", "4"])
    both = standing_ranges(["--noise", "0.05", "--dropout", "0.3", "--seed", "4"])
    kept = [(a, b) for fa, fb in zip(noisy, both) for a, b in zip(fa, fb) if b != RANGE]
    assert len(kept) > 100, len(kept)
    assert all(a == b for a, b in kept), "dropout shifted the noise draws"


def test_a_dropped_beam_reads_exactly_d_also_where_the_noise_went_past_it():
    # From the centre every beam sees 2..4.5 m: noise of +-40 % reads up to 6.3 m.
    args = ["--noise", "0.4", "--range-origin", "centre", "--seed", "2"]
    noisy = standing_ranges(args)
    both = standing_ranges(args + ["--dropout", "0.5"])
    pairs = [(a, b) for fa, fb in zip(noisy, both) for a, b in zip(fa, fb)]
    assert all(b in (a, RANGE) for a, b in pairs), "a reading neither kept nor D"
    assert any(a > RANGE and b == RANGE for a, b in pairs), "no reading past D was dropped"
    assert any(a > RANGE and b == a for a, b in pairs), "the noise no longer reaches past D"


# --- actuator noise --------------------------------------------------------

def test_actuator_noise_0_drives_the_commanded_path_byte_for_byte():
    assert driven_poses(["--actuator-noise", "0"]) == driven_poses([])


def test_actuator_noise_scales_each_wheel_by_its_own_factor_within_the_fraction():
    moves = driven_poses(["--actuator-noise", "0.1"])
    left = [v - w * WHEEL_BASE / 2 for _, _, _, v, w in moves]
    right = [v + w * WHEEL_BASE / 2 for _, _, _, v, w in moves]
    for speeds in (left, right):
        assert all(0.9 - 1e-5 <= s <= 1.1 + 1e-5 for s in speeds), speeds
        assert max(speeds) - min(speeds) > 0.1, "factors too alike for uniform in 1 +- 0.1"
    assert any(abs(a - b) > 1e-3 for a, b in zip(left, right)), "one factor for both wheels"


def test_actuator_noise_changes_the_path():
    plain, noisy = driven_poses([]), driven_poses(["--actuator-noise", "0.1"])
    assert all(abs(p[1] - 1.0) < 1e-5 for p in plain), "the plain run is not straight"
    assert max(abs(p[1] - 1.0) for p in noisy) > 0.01, "the noisy run did not veer"


def test_actuator_noise_leaves_the_range_noise_as_it_was():
    # Standing still, the wheels turn at 0 whatever the factors: any change
    # in the ranges would be the noise stream shifted by the wheels' draws.
    assert standing_ranges(["--noise", "0.05", "--actuator-noise", "0.2"]) == \
        standing_ranges(["--noise", "0.05"])


def test_range_noise_and_dropout_leave_the_wheel_factors_as_they_were():
    # The controller is blind: the path is the wheels' draws alone.
    alone = driven_poses(["--actuator-noise", "0.1", "--seed", "9"])
    mixed = driven_poses(["--actuator-noise", "0.1", "--seed", "9", "--noise", "0.2",
                          "--dropout", "0.3"])
    assert alone == mixed


# --- the record ------------------------------------------------------------

def wall_follower(f):
    """Turns away from the nearer side, so the path depends on the ranges."""
    right, left = min(f.ranges_m[:5]), min(f.ranges_m[10:])
    omega = max(-3.0, min(3.0, 2.0 * (right - left)))
    return Cmd(*wheels(0.6, omega), reward=f.ranges_m[7])


def test_same_seed_gives_identical_out_bytes_with_every_uncertainty_on():
    args = ["--episodes", "3", "--max-steps", "150", "--noise", "0.05", "--dropout", "0.1",
            "--actuator-noise", "0.1", "--quiet"]
    a = run_sim(DEFAULT, port(), wall_follower, args + ["--seed", "7"], out=True)
    b = run_sim(DEFAULT, port(), wall_follower, args + ["--seed", "7"], out=True)
    c = run_sim(DEFAULT, port(), wall_follower, args + ["--seed", "8"], out=True)
    for r in (a, b, c):
        ok(r)
    assert a.out_bytes == b.out_bytes, "same seed, different --out"
    assert a.out_bytes != c.out_bytes, "the seed does not reach the uncertainties"
    assert (a.out["actuator_noise"], a.out["dropout"]) == (0.1, 0.1), a.out


def sim_cli(*args):
    return subprocess.run([IT2SIM, "--map", DEFAULT, *args], capture_output=True, text=True,
                          timeout=10)


def test_print_config_and_list_options_carry_both_uncertainties():
    p = sim_cli("--print-config", "--actuator-noise", "0.15", "--dropout", "0.25")
    assert p.returncode == 0, p.stderr
    c = json.loads(p.stdout)
    assert (c["actuator_noise"], c["dropout"]) == (0.15, 0.25), c
    assert (json.loads(sim_cli("--print-config").stdout)["actuator_noise"],
            json.loads(sim_cli("--print-config").stdout)["dropout"]) == (0, 0)
    names = {o["name"] for o in json.loads(sim_cli("--list-options").stdout)}
    assert {"actuator-noise", "dropout"} <= names, names


BAD_VALUES = [
    ("--actuator-noise", "1", "--actuator-noise needs a fraction 0 <= F < 1, got: 1"),
    ("--actuator-noise", "-0.1", "--actuator-noise needs a fraction 0 <= F < 1, got: -0.1"),
    ("--actuator-noise", "lots", "--actuator-noise needs a fraction 0 <= F < 1, got: lots"),
    ("--dropout", "1.5", "--dropout needs a probability 0 <= P <= 1, got: 1.5"),
    ("--dropout", "-0.2", "--dropout needs a probability 0 <= P <= 1, got: -0.2"),
    ("--dropout", "nan", "--dropout needs a probability 0 <= P <= 1, got: nan"),
]


def test_bad_uncertainty_values_are_refused_with_one_line_and_exit_2():
    for opt, value, want in BAD_VALUES:
        p = sim_cli("--print-config", opt, value)
        assert p.returncode == 2 and p.stdout == "", (opt, value, p.returncode, p.stdout)
        assert p.stderr.splitlines()[0] == "error: it2sim: " + want, p.stderr
    p = sim_cli("--dropout")
    assert p.returncode == 2 and "--dropout needs a probability" in p.stderr, p.stderr
