"""Software-in-the-loop tests of it2sim: a scripted controller drives the
simulator over LCM on small maps (tests/sil/maps/).

Prints CMocka-like summary lines so scripts/run-tests counts each case.
Usage: run_sil.py [-j N] [SUBSTRING...]   (run only cases whose name holds one)
"""
import math
import os
import re
import subprocess
import sys
import time

from runner import case, main, near, port
from silkit import (BEAMS, DT, MAPS, RADIUS, RANGE, ROOT, Cmd, beam_angle, check_map,
                    clearance, expected_ranges, load, run_sim, solvable, wheels)


def test_map(name):
    return os.path.join(MAPS, name)


def no_errors(run):
    assert run.returncode == 0, "exit %s, stderr: %s" % (run.returncode, run.stderr)
    assert "error" not in run.stderr, run.stderr


def straight(v):
    return lambda f: Cmd(*wheels(v, 0.0))


# --- episodes, collisions, goals ----------------------------------------

@case
def test_collision_with_wall_sets_flag_ends_episode_and_resets_to_start():
    m = load(test_map("wall-ahead.json"))  # facing the x = 0 wall, surface 2.833 m away
    run = run_sim(test_map("wall-ahead.json"), port(), straight(1.0),
                  ["--episodes", "1", "--quiet"], out=True)
    no_errors(run)
    ep0 = run.episode_frames(0)
    # 0.1 m per step: 28 steps leave 0.033 m, the 29th touches.
    assert [f.step for f in ep0] == list(range(30)), [f.step for f in ep0]
    assert all(not (f.collision or f.goal_reached or f.timeout) for f in ep0[:-1])
    last = ep0[-1]
    assert (last.collision, last.goal_reached, last.timeout) == (1, 0, 0)
    hit = run.pose_for(last.seq)
    assert -0.02 <= hit.x_m - RADIUS < 0.0, "stopped at the colliding sub-step: x=%g" % hit.x_m
    kinds = [(e.kind, e.episode, e.steps) for e in run.events]
    assert kinds[:3] == [(0, 0, 0), (2, 0, 29), (0, 1, 0)], kinds
    first = run.episode_frames(1)[0]
    p = run.pose_for(first.seq)
    assert first.step == 0 and not first.collision
    near(p.x_m, m["start"]["x"], 1e-5, "reset x")
    near(p.y_m, m["start"]["y"], 1e-5, "reset y")
    assert run.out["episodes"][0]["outcome"] == "collision"
    assert run.out["episodes"][0]["steps"] == 29


@case
def test_fast_robot_does_not_pass_through_a_thin_wall():
    # 0.5 m per step against a 0.1 m wall at x = 3: sub-steps catch it.
    run = run_sim(test_map("thin-wall.json"), port(), straight(5.0),
                  ["--episodes", "0", "--quiet"])
    no_errors(run)
    last = run.episode_frames(0)[-1]
    assert last.collision == 1, "no collision flagged"
    p = run.pose_for(last.seq)
    # stopped at the first overlapping sub-step (0.02 m each), before the face at x = 2.95
    assert 2.95 - RADIUS < p.x_m <= 2.95 - RADIUS + 0.021, p.x_m


def steer_to_goal(f):
    """Turns on the spot toward the goal (at most 30 deg a step), then drives."""
    if abs(f.goal_angle_rad) > 1e-3:
        turn = max(-math.radians(30), min(math.radians(30), f.goal_angle_rad))
        return Cmd(*wheels(0.0, turn / DT))
    return Cmd(*wheels(1.0, 0.0))


@case
def test_turning_toward_the_goal_and_driving_reaches_it():
    run = run_sim(test_map("goal-north.json"), port(), steer_to_goal,
                  ["--episodes", "1", "--quiet"], out=True)
    no_errors(run)
    for ep in (0, 1):
        last = run.episode_frames(ep)[-1]
        assert (last.collision, last.goal_reached, last.timeout) == (0, 1, 0)
        assert last.goal_dist_m <= 0.3 + 1e-6, last.goal_dist_m
    # 90 deg = 3 turns of 30 deg, then 2.635 m at 0.1 m a step (27 steps)
    assert run.out["episodes"][0] == {"index": 0, "outcome": "goal", "steps": 30,
                                      "reward": 0, "sim_time_s": 3}, run.out["episodes"][0]
    assert run.out["first_goal_episode"] == 0
    goal_events = [e for e in run.events if e.kind == 1]
    assert [(e.episode, e.eval, e.steps) for e in goal_events] == [(0, 0, 30), (1, 1, 30)]


@case
def test_episode_times_out_at_max_steps():
    run = run_sim(test_map("lane.json"), port(), None,
                  ["--episodes", "1", "--max-steps", "5", "--quiet"], out=True)
    no_errors(run)
    ep0 = run.episode_frames(0)
    assert [f.step for f in ep0] == [0, 1, 2, 3, 4, 5]
    assert (ep0[-1].collision, ep0[-1].goal_reached, ep0[-1].timeout) == (0, 0, 1)
    assert [(e.kind, e.steps) for e in run.events if e.episode == 0] == [(0, 0), (3, 5)]
    near(run.events[1].sim_time_s, 0.5, 1e-6, "sim_time_s")
    assert run.out["episodes"][0]["outcome"] == "timeout"


@case
def test_episode_reward_sums_the_rewards_answering_frames_1_to_steps():
    # The answer to step 0 carries no transition's reward: 100 must not count.
    def policy(f):
        return Cmd(0.0, 0.0, reward=100.0 if f.step == 0 else 0.25 * f.step)
    run = run_sim(test_map("lane.json"), port(), policy,
                  ["--episodes", "2", "--max-steps", "4", "--quiet"], out=True)
    no_errors(run)
    want = 0.25 * (1 + 2 + 3 + 4)
    ends = [e for e in run.events if e.kind != 0]
    assert len(ends) == 3
    for e in ends:
        near(e.reward, want, 1e-6, "event reward")
    for ep in run.out["episodes"]:
        near(ep["reward"], want, 1e-6, "--out reward")


# --- sensors ------------------------------------------------------------

def first_frame(map_name, origin="surface"):
    """The first frame on map_name; the geometry cases measure from the
    body surface, which keeps a beam's range apart from the centre's."""
    run = run_sim(test_map(map_name), port(), None,
                  ["--episodes", "0", "--max-steps", "1", "--quiet", "--range-origin", origin])
    no_errors(run)
    return run, run.unique_frames()[0]


@case
def test_front_beam_reads_the_wall_distance_minus_the_radius():
    _, f = first_frame("beams-room.json")  # centre 4 m from the x = 10 wall
    near(f.ranges_m[7], 4.0 - RADIUS, 1e-4, "front beam")
    near(f.ranges_m[0], 2.0 - RADIUS, 1e-4, "right beam")
    near(f.ranges_m[14], 2.0 - RADIUS, 1e-4, "left beam")
    near(f.range_max_m, RANGE, 0, "range_max_m")


@case
def test_range_origin_centre_reads_the_wall_distance_from_the_centre():
    _, f = first_frame("beams-room.json", "centre")
    near(f.ranges_m[7], 4.0, 1e-4, "front beam")
    near(f.ranges_m[0], 2.0, 1e-4, "right beam")


@case
def test_ranges_are_measured_from_the_centre_by_default():
    run = run_sim(test_map("beams-room.json"), port(), None,
                  ["--episodes", "0", "--max-steps", "1", "--quiet"])
    no_errors(run)
    near(run.unique_frames()[0].ranges_m[7], 4.0, 1e-4, "front beam")


@case
def test_bad_range_origin_is_a_usage_error():
    from silkit import IT2SIM
    p = subprocess.run([IT2SIM, "--map", "maps/default.json", "--range-origin", "top"],
                       capture_output=True, text=True, timeout=10)
    assert p.returncode == 2 and "--range-origin needs surface or centre" in p.stderr, p.stderr


@case
def test_every_beam_matches_geometry_computed_by_hand():
    for name in ("beams-room.json", "beams-heading.json", "beams-shapes.json"):
        m = load(test_map(name))
        _, f = first_frame(name)
        want = expected_ranges(m, (m["start"]["x"], m["start"]["y"], m["start"].get("theta", 0)))
        for i in range(BEAMS):
            near(f.ranges_m[i], want[i], 2e-4, "%s beam %d" % (name, i))


@case
def test_beams_are_relative_to_the_heading_rightmost_first():
    _, f = first_frame("beams-heading.json")  # at (1, 3) facing +y in a 4 x 10 room
    near(f.ranges_m[0], 4.0 - 1.0 - RADIUS, 1e-4, "beam 0 points at +x")
    near(f.ranges_m[14], 1.0 - RADIUS, 1e-4, "beam 14 points at -x")
    near(f.ranges_m[7], RANGE, 1e-6, "front beam is clipped to D")


@case
def test_ranges_of_obstacles_are_measured_from_the_body_surface():
    _, f = first_frame("beams-shapes.json")  # circle r 0.5 centred 2 m ahead
    near(f.ranges_m[7], 2.0 - 0.5 - RADIUS, 1e-4, "front beam to the circle")
    near(f.ranges_m[14], 2.0 - 0.2 - RADIUS, 1e-4, "left beam to the box face at y = 6.8")
    near(f.ranges_m[0], 5.0 - RADIUS, 1e-4, "right beam to the wall")


@case
def test_goal_distance_and_bearing_are_relative_to_the_body():
    m = load(test_map("beams-heading.json"))
    _, f = first_frame("beams-heading.json")
    dx, dy = m["goal"]["x"] - m["start"]["x"], m["goal"]["y"] - m["start"]["y"]
    near(f.goal_dist_m, math.hypot(dx, dy), 1e-5, "goal_dist_m")
    want = math.atan2(dy, dx) - m["start"]["theta"]  # goal ahead and to the right
    near(f.goal_angle_rad, want, 1e-5, "goal_angle_rad")
    assert f.goal_angle_rad < 0


@case
def test_noise_stays_within_the_fraction_and_varies():
    m = load(test_map("beams-room.json"))
    want = expected_ranges(m, (6.0, 2.0, 0.0))
    run = run_sim(test_map("beams-room.json"), port(), None,
                  ["--episodes", "0", "--max-steps", "20", "--noise", "0.05", "--quiet",
                   "--range-origin", "surface"])
    no_errors(run)
    frames = run.unique_frames()[:-1]  # the robot stands still: same true ranges
    ratios = [f.ranges_m[i] / want[i] for f in frames for i in range(BEAMS)]
    assert all(0.95 - 1e-6 <= r <= 1.05 + 1e-6 for r in ratios), (min(ratios), max(ratios))
    assert max(ratios) - min(ratios) > 0.05, "noise too small to be uniform in +-5 %"


# --- kinematics ---------------------------------------------------------

@case
def test_plus_30_deg_action_turns_the_body_30_deg_along_the_exact_arc():
    v, omega = 0.4, math.radians(30) / DT
    run = run_sim(test_map("beams-room.json"), port(), lambda f: Cmd(*wheels(v, omega)),
                  ["--episodes", "0", "--max-steps", "2", "--quiet"])
    no_errors(run)
    frames = run.unique_frames()
    p0, p1, p2 = (run.pose_for(f.seq) for f in frames[:3])
    near(p1.theta_rad - p0.theta_rad, math.radians(30), 1e-5, "turn in one step")
    near(p2.theta_rad - p1.theta_rad, math.radians(30), 1e-5, "turn in the next step")
    r = v / omega
    near(p1.x_m, p0.x_m + r * math.sin(math.radians(30)), 1e-5, "arc x")
    near(p1.y_m, p0.y_m + r * (1 - math.cos(math.radians(30))), 1e-5, "arc y")
    near(p1.v_mps, v, 1e-6, "v_mps")
    near(p1.omega_radps, omega, 1e-4, "omega_radps")


@case
def test_bad_wheel_speeds_are_a_stop_reported_once():
    def policy(f):
        if f.step in (1, 2):
            return Cmd(float("nan"), 20.0)
        return Cmd(1.0, 1.0)
    run = run_sim(test_map("lane.json"), port(), policy,
                  ["--episodes", "0", "--max-steps", "4", "--quiet"])
    no_errors(run)
    xs = [run.pose_for(f.seq).x_m for f in run.unique_frames()[:5]]
    near(xs[2] - xs[1], 0.0, 1e-9, "stopped on the first bad command")
    near(xs[3] - xs[2], 0.0, 1e-9, "stopped on the second bad command")
    near(xs[1] - xs[0], 0.1, 1e-5, "moved on a good command")
    assert run.stderr.count("wheel speeds") == 1, run.stderr
    assert "2 bad wheel speed" in run.stderr, run.stderr


@case
def test_undecodable_commands_are_dropped_and_reported_once():
    def noise(lc, f):
        lc.publish("IT2_MOTORS", b"not a motor command")
    run = run_sim(test_map("lane.json"), port(), straight(1.0),
                  ["--episodes", "0", "--max-steps", "3", "--quiet"], extra=noise)
    no_errors(run)
    assert len(run.unique_frames()) == 5  # steps 0..3 and the done frame
    assert run.stderr.count("no motor_command_t") == 1, run.stderr
    assert "4 undecodable" in run.stderr, run.stderr


@case
def test_commands_for_other_seqs_are_ignored():
    # A wrong-seq command to drive comes first; the right one says stop.
    def policy(f):
        return [Cmd(1.0, 1.0, seq=f.seq + 1000), Cmd(1.0, 1.0, seq=f.seq - 1), Cmd(0.0, 0.0)]
    run = run_sim(test_map("lane.json"), port(), policy,
                  ["--episodes", "0", "--max-steps", "3", "--quiet"])
    no_errors(run)
    xs = {round(run.pose_for(f.seq).x_m, 6) for f in run.unique_frames()}
    assert xs == {1.0}, xs


# --- the lockstep protocol ----------------------------------------------

@case
def test_seq_rises_by_one_and_utime_counts_simulated_steps():
    run = run_sim(test_map("lane.json"), port(), straight(1.0),
                  ["--episodes", "2", "--max-steps", "3", "--quiet"])
    no_errors(run)
    frames = run.unique_frames()
    assert [f.seq for f in frames] == list(range(len(frames)))
    moves, want = 0, []
    for f in frames:
        if f.step > 0 and not f.done:
            moves += 1
        want.append(moves * 100000)
    assert [f.utime for f in frames] == want
    assert {p.seq for p in run.poses} == {f.seq for f in frames}, "a pose with every frame"


@case
def test_eval_episode_is_flagged_and_followed_by_three_done_frames():
    run = run_sim(test_map("lane.json"), port(), straight(1.0),
                  ["--episodes", "2", "--max-steps", "3", "--quiet"])
    no_errors(run)
    frames = [f for f in run.unique_frames() if not f.done]
    assert [f.episode for f in frames if f.eval] == [2] * 4
    assert all(not f.eval for f in frames if f.episode < 2)
    done = [f for f in run.frames if f.done]
    assert len(done) == 3 and len({f.seq for f in done}) == 1, [f.seq for f in done]
    assert done[0].seq == frames[-1].seq + 1
    assert [(e.kind, e.episode, e.eval) for e in run.events][-2:] == [(0, 2, 1), (3, 2, 1)]


@case
def test_a_dropped_answer_is_recovered_by_the_resend():
    ignored = []

    def policy(f):
        if not ignored:
            ignored.append(time.monotonic())
            return None  # as if the command was lost
        return Cmd(*wheels(1.0, 0.0))
    run = run_sim(test_map("lane.json"), port(), policy,
                  ["--episodes", "0", "--max-steps", "3", "--quiet"])
    no_errors(run)
    zero = [i for i, f in enumerate(run.frames) if f.seq == 0]
    assert len(zero) >= 2, "frame 0 was not republished"
    assert run.raw_frames[zero[0]] == run.raw_frames[zero[1]], "the resend differs"
    assert [f.step for f in run.unique_frames()] == [0, 1, 2, 3, 3]


@case
def test_repeated_answers_do_not_move_the_robot_twice():
    def policy(f):
        return [Cmd(*wheels(1.0, 0.0))] * 3  # the same answer three times
    run = run_sim(test_map("lane.json"), port(), policy,
                  ["--episodes", "0", "--max-steps", "3", "--quiet"])
    no_errors(run)
    xs = [run.pose_for(f.seq).x_m for f in run.unique_frames()[:4]]
    for a, b in zip(xs, xs[1:]):
        near(b - a, 0.1, 1e-5, "one step per frame")


@case
def test_silent_controller_makes_the_sim_exit_3_with_its_error_line():
    run = run_sim(test_map("lane.json"), port(), lambda f: Cmd() if f.seq < 5 else None,
                  ["--episodes", "3", "--max-steps", "3", "--peer-timeout", "1", "--quiet"],
                  out=True)
    assert run.returncode == 3, (run.returncode, run.stderr)
    line = "error: it2sim: no motor command for frame 5 within 1 s (is the controller running?)"
    assert line in run.stderr.splitlines(), run.stderr
    assert 0.9 <= run.elapsed < 3.0, run.elapsed
    assert run.out["complete"] is False and run.out["eval"] is None
    assert [e["index"] for e in run.out["episodes"]] == [0], run.out["episodes"]


@case
def test_realtime_paces_one_step_per_dt():
    run = run_sim(test_map("lane.json"), port(), None,
                  ["--episodes", "0", "--max-steps", "5", "--realtime", "--quiet"])
    no_errors(run)
    assert run.elapsed >= 0.5, run.elapsed  # 5 moves of 0.1 s


# --- --out --------------------------------------------------------------

@case
def test_out_records_the_eval_path_length_and_clearance():
    m = load(test_map("lane.json"))  # 2 m wide lane: the centre line is 0.8 m clear
    run = run_sim(test_map("lane.json"), port(), steer_to_goal,
                  ["--episodes", "0", "--quiet"], out=True)
    no_errors(run)
    ev = run.out["eval"]
    assert ev["outcome"] == "goal", ev["outcome"]
    assert len(ev["path"]) == ev["steps"] + 1
    assert ev["path"][0] == [m["start"]["x"], m["start"]["y"]]
    near(ev["path_length_m"], sum(math.dist(a, b) for a, b in zip(ev["path"], ev["path"][1:])),
         1e-4, "path length")
    near(ev["min_clearance_m"], min(clearance(m, p) for p in ev["path"]) - RADIUS, 1e-4,
         "min clearance")
    near(ev["min_clearance_m"], 0.8, 1e-5, "min clearance")
    assert run.out["map"] == test_map("lane.json") and run.out["complete"] is True


def wall_follower(f):
    """Turns away from the nearer side, so the path depends on the ranges."""
    right, left = min(f.ranges_m[:5]), min(f.ranges_m[10:])
    omega = max(-3.0, min(3.0, 2.0 * (right - left)))
    return Cmd(*wheels(0.6, omega), reward=f.ranges_m[7])


@case
def test_same_seed_gives_identical_out_bytes_with_noise_on():
    args = ["--episodes", "3", "--max-steps", "150", "--noise", "0.05", "--quiet"]
    a = run_sim(os.path.join(ROOT, "maps", "default.json"), port(), wall_follower,
                args + ["--seed", "7"], out=True)
    b = run_sim(os.path.join(ROOT, "maps", "default.json"), port(), wall_follower,
                args + ["--seed", "7"], out=True)
    c = run_sim(os.path.join(ROOT, "maps", "default.json"), port(), wall_follower,
                args + ["--seed", "8"], out=True)
    for r in (a, b, c):
        no_errors(r)
    assert a.out_bytes == b.out_bytes, "same seed, different --out"
    assert a.out_bytes != c.out_bytes, "the seed does not reach the noise"


@case
def test_progress_line_per_episode_unless_quiet():
    run = run_sim(test_map("lane.json"), port(), None, ["--episodes", "2", "--max-steps", "2"])
    no_errors(run)
    lines = run.stdout.splitlines()
    assert len(lines) == 3, lines
    assert re.match(r"episode +0: timeout +steps +2 +reward +0\.000 +success 0/1 \(0\.0%\)",
                    lines[0]), lines[0]
    assert lines[2].startswith("eval: timeout"), lines[2]


# --- maps ---------------------------------------------------------------

BAD_MAPS = {
    # file: (field or line, words of the reason)
    "malformed.json": ("line 3", "syntax error"),
    "trailing-comma.json": ("line 5", "syntax error"),
    "empty.json": ("line 1", "unexpected end of input"),
    "top-level-array.json": ("top level", "expected an object"),
    "huge-number.json": ("line 1", "not finite"),
    "number-beyond-float.json": ("start.theta", "is beyond +-1e+06"),
    "unknown-key.json": ("colour", "unknown key"),
    "unknown-key-start.json": ("start.heading", "unknown key"),
    "unknown-key-obstacle.json": ("obstacles[0].r", "unknown key"),
    "missing-name.json": ("name", "missing"),
    "missing-width.json": ("width", "missing"),
    "missing-start.json": ("start", "missing"),
    "missing-goal.json": ("goal", "missing"),
    "missing-goal-y.json": ("goal.y", "missing"),
    "missing-obstacles.json": ("obstacles", "missing"),
    "missing-box-h.json": ("obstacles[0].h", "missing"),
    "missing-type.json": ("obstacles[0].type", "missing"),
    "unknown-type.json": ("obstacles[0].type", "unknown obstacle type"),
    "width-string.json": ("width", "expected a number"),
    "width-bool.json": ("width", "expected a number"),
    "start-x-null.json": ("start.x", "expected a number"),
    "start-theta-string.json": ("start.theta", "expected a number"),
    "obstacles-object.json": ("obstacles", "expected an array"),
    "obstacle-not-object.json": ("obstacles[0]", "expected an object"),
    "point-not-pair.json": ("obstacles[0].points[1]", "expected [x, y]"),
    "point-string.json": ("obstacles[0].points[2][1]", "expected a number"),
    "width-zero.json": ("width", "must be positive"),
    "height-negative.json": ("height", "must be positive"),
    "world-too-big.json": ("width", "larger than"),
    "box-negative-w.json": ("obstacles[0].w", "must be positive"),
    "circle-zero-r.json": ("obstacles[0].r", "must be positive"),
    "polygon-nonconvex.json": ("obstacles[0].points", "not convex"),
    "polygon-self-intersecting.json": ("obstacles[0].points", "self-intersecting"),
    "polygon-pentagram.json": ("obstacles[0].points", "self-intersecting"),
    "polygon-too-many.json": ("obstacles[0].points", "9 points"),
    "polygon-too-few.json": ("obstacles[0].points", "2 points"),
    "polygon-collinear.json": ("obstacles[0].points", "collinear"),
    "polygon-duplicate-point.json": ("obstacles[0].points", "closer than"),
    "polygon-tiny-area.json": ("obstacles[0].points", "below 1e-06 m^2"),
    "start-in-obstacle.json": ("start", "overlaps obstacles[0]"),
    "start-disc-overlaps-obstacle.json": ("start", "overlaps obstacles[0]"),
    "start-disc-overlaps-wall.json": ("start", "overlaps a wall"),
    "start-outside.json": ("start", "outside the world"),
    "goal-outside.json": ("goal", "outside the world"),
    "goal-in-obstacle.json": ("goal", "inside obstacles[0]"),
    "goal-at-start.json": ("goal", "within the goal radius"),
}
BAD_DIR = os.path.join(MAPS, "bad")


def bad_map_case(name, where, reason):
    def fn():
        path = os.path.join(BAD_DIR, name)
        rc, out, err = check_map(path)
        assert rc == 2, "exit %d for %s" % (rc, name)
        lines = err.splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: %s: %s: " % (path, where)), lines
        assert reason in lines[0], lines[0]
        assert out == ""
    fn.__name__ = "test_bad_map_%s_is_refused" % name[:-5].replace("-", "_")
    return fn


for _name, (_where, _reason) in BAD_MAPS.items():
    case(bad_map_case(_name, _where, _reason))


@case
def test_every_bad_map_file_has_a_case():
    files = {f for f in os.listdir(BAD_DIR) if f.endswith(".json")}
    assert files == set(BAD_MAPS), files.symmetric_difference(BAD_MAPS)


@case
def test_missing_map_file_is_refused():
    rc, _, err = check_map("no/such/map.json")
    assert rc == 2 and err.startswith("error: no/such/map.json: cannot open"), (rc, err)


@case
def test_bad_map_stops_a_run_before_lcm():
    run = run_sim(os.path.join(BAD_DIR, "missing-goal.json"), port(), None, ["--episodes", "1"])
    assert run.returncode == 2 and run.frames == [], (run.returncode, len(run.frames))


@case
def test_unknown_option_is_a_usage_error():
    import subprocess
    from silkit import IT2SIM
    p = subprocess.run([IT2SIM, "--map", "maps/default.json", "--frobnicate"],
                       capture_output=True, text=True, timeout=10)
    assert p.returncode == 2 and "unknown argument: --frobnicate" in p.stderr, p.stderr


SHIPPED = sorted(f for f in os.listdir(os.path.join(ROOT, "maps")) if f.endswith(".json"))


def shipped_case(name):
    def fn():
        path = os.path.join(ROOT, "maps", name)
        rc, out, err = check_map(path)
        assert rc == 0 and err == "" and ": ok: " in out, (rc, out, err)
        assert solvable(load(path)), "no collision-free path for a disc of radius 0.2"
    fn.__name__ = "test_shipped_map_%s_loads_and_is_solvable" % name[:-5].replace("-", "_")
    return fn


for _name in SHIPPED:
    case(shipped_case(_name))


@case
def test_the_paper_maps_are_shipped():
    want = {"default.json", "corridor.json", "cluttered.json", "u-trap.json", "narrow-gap.json"}
    assert want <= set(SHIPPED), want - set(SHIPPED)


# --- the controller's cases, then the runner ----------------------------

import ctl_cases  # noqa: E402,F401  (registers its cases)
import input_cases  # noqa: E402,F401  (registers its cases)
import bus_cases  # noqa: E402,F401  (the shared bus: run id, CRC, hostile publisher)
import uncertainty_cases  # noqa: E402,F401  (--dropout, --actuator-noise beside --noise)
import select_cases  # noqa: E402,F401  (periodic evaluations, policy selection)
import auth_cases  # noqa: E402,F401  (message authentication: forgers, replays, the key)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
