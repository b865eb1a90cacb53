"""Smoke tests of the paper-reproduction tooling (it2 planner, it2 sweep,
it2 figures, it2 zeroshot, tools/it2lab/study/): the planner against hand-computed lengths, an
independent clearance check and a grid search; the statistics against
printed tables; the summary on made-up results whose answers are worked out
here (settings kept apart by config_id); a real sweep (2 algorithms x 2
seeds x 2 noise levels x 3 episodes on tests/paper/maps/small.json) through
resume, summarize and figures; and two sweeps into one directory, at the
defaults and with --k-obs 0.05, which never mix (runs, summary rows,
figures), resume, and refuse a bad option or map with one line.
The Ray engine of it2 sweep: its sweep's summary the same bytes as the
local engine's, a resume that submits nothing, a cluster at an --address
whose worker is another build (nothing kept).
A pytest suite (build/host/tests/paper-tests).
"""
import csv
import heapq
import io
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

import pytest

from it2lab.common import geometry, robot
from it2lab.study import mapgen, planner, stats, sweep

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
IT2 = [sys.executable, "-m", "it2lab"]     # `it2`, in this interpreter
SMALL_MAP = os.path.join(ROOT, "tests", "paper", "maps", "small.json")
SHIPPED = sorted(os.path.join(ROOT, "maps", f) for f in os.listdir(os.path.join(ROOT, "maps")))
R, RHO = robot.ROBOT_RADIUS_M, robot.GOAL_RADIUS_M   # hal.h's robot block
TMP = tempfile.mkdtemp(prefix="paper-tests-")


def tool(name, *args, timeout=120):
    p = subprocess.run(IT2 + [name] + list(args),
                       capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    return p.returncode, p.stdout, p.stderr


def write_map(name, doc):
    path = os.path.join(TMP, name + ".json")
    doc = dict({"name": name, "start": {"x": 1.0, "y": 2.0}, "goal": {"x": 9.0, "y": 2.0}}, **doc)
    with open(path, "w") as f:
        json.dump(doc, f)
    return path


def close(a, b, rel, what):
    assert abs(a - b) <= rel * abs(b), "%s: %.9g, expected %.9g (rel. tol. %g)" % (what, a, b, rel)


# ------------------------------------------------------------- planner

def clearance(m, p):
    """Test-local distance from p to the nearest obstacle or wall: boxes in
    their own frame, circles by centre, triangles/polygons by edges."""
    best = min(p[0], p[1], m["width"] - p[0], m["height"] - p[1])
    for o in m["obstacles"]:
        if o["type"] == "circle":
            d = math.hypot(p[0] - o["x"], p[1] - o["y"]) - o["r"]
        elif o["type"] == "box":
            c, s = math.cos(-o.get("angle", 0.0)), math.sin(-o.get("angle", 0.0))
            x, y = p[0] - o["x"], p[1] - o["y"]
            lx, ly = abs(c * x - s * y) - o["w"] / 2, abs(s * x + c * y) - o["h"] / 2
            d = math.hypot(max(lx, 0.0), max(ly, 0.0)) if max(lx, ly) > 0 else 0.0
        else:
            pts = o["points"]
            n = len(pts)
            signs = set()
            d = math.inf
            for i in range(n):
                a, b = pts[i], pts[(i + 1) % n]
                signs.add((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0)
                d = min(d, geometry.point_segment_distance(p, a, b))
            d = 0.0 if len(signs) == 1 else d
        best = min(best, d)
    return best


def check_path(map_path, result):
    """The path starts at the start, ends within the goal radius, keeps the
    disc clear (arcs are drawn as chords that cut in by at most 1e-5 m)
    and its polyline is as long as the reported length."""
    with open(map_path) as f:
        m = json.load(f)
    path = result["path"]
    assert path[0] == [m["start"]["x"], m["start"]["y"]], "path starts at %s" % path[0]
    g = (m["goal"]["x"], m["goal"]["y"])
    assert math.dist(path[-1], g) <= RHO + 1e-5, "path ends %.6f m from the goal" % math.dist(path[-1], g)
    total = 0.0
    for a, b in zip(path, path[1:]):
        L = math.dist(a, b)
        total += L
        k = max(1, int(L / 0.005))
        for i in range(k + 1):
            p = (a[0] + (b[0] - a[0]) * i / k, a[1] + (b[1] - a[1]) * i / k)
            c = clearance(m, p)
            assert c >= R - 2e-5, "%s: the disc at (%.4f, %.4f) has %.6f m clearance" % (
                map_path, p[0], p[1], c)
    close(total, result["length_m"], 1e-4, "polyline length")


def plan_json(map_path):
    out = os.path.join(TMP, os.path.basename(map_path) + ".plan.json")
    rc, so, se = tool("planner", map_path, "--json", out)
    assert rc == 0, "planner exit %d: %s" % (rc, se)
    with open(out) as f:
        doc = json.load(f)
    assert so.strip() == "%.6f m" % doc["length_m"], "printed %r" % so
    return doc


def test_mapgen_same_seed_same_bytes_and_the_simulator_and_planner_accept_it():
    a, b = os.path.join(TMP, "gen-a.json"), os.path.join(TMP, "gen-b.json")
    for path in (a, b):
        rc, out, err = tool("mapgen", "--seed", "11", "--out", path)
        assert rc == 0, err
        assert "obstacles, shortest path" in out, out
    assert open(a, "rb").read() == open(b, "rb").read()
    doc = json.load(open(a))
    kinds = {o["type"] for o in doc["obstacles"]}
    assert doc["name"] == "gen-11" and len(doc["obstacles"]) >= 3, doc
    sim = os.path.join(ROOT, "build", "host", "it2sim")
    p = subprocess.run([sim, "--map", a, "--check"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert planner.plan(geometry.load_map(a)) is not None
    rc, _, _ = tool("mapgen", "--seed", "12", "--out", b)
    assert rc == 0 and open(a, "rb").read() != open(b, "rb").read()
    assert kinds <= {"box", "circle", "polygon"}


def test_mapgen_draws_boxes_circles_and_polygons_over_seeds_at_varied_density():
    kinds, densities = set(), []
    for seed in range(1, 7):
        path = os.path.join(TMP, "gen-%d.json" % seed)
        rc, _, err = tool("mapgen", "--seed", str(seed), "--out", path)
        assert rc == 0, err
        doc = json.load(open(path))
        kinds |= {o["type"] for o in doc["obstacles"]}
        densities.append(len(doc["obstacles"]) / (doc["width"] * doc["height"]))
    assert kinds == {"box", "circle", "polygon"}, kinds
    assert max(densities) > 1.5 * min(densities), densities


def test_mapgen_without_a_trap_draws_the_map_it_drew_before_the_option():
    a, b = os.path.join(TMP, "gen-none-a.json"), os.path.join(TMP, "gen-none-b.json")
    assert tool("mapgen", "--seed", "11", "--out", a)[0] == 0
    assert tool("mapgen", "--seed", "11", "--trap", "none", "--out", b)[0] == 0
    assert open(a, "rb").read() == open(b, "rb").read()


def test_mapgen_puts_each_trap_across_the_straight_way_and_keeps_the_map_solvable():
    sim = os.path.join(ROOT, "build", "host", "it2sim")
    for trap in ("u", "dead-end", "gap", "mixed"):
        for seed in (1, 2, 3):
            path = os.path.join(TMP, "gen-%d-%s.json" % (seed, trap))
            rc, _, err = tool("mapgen", "--seed", str(seed), "--trap", trap, "--out", path)
            assert rc == 0, err
            doc = json.load(open(path))
            assert doc["name"] == "gen-%d-%s" % (seed, trap), doc["name"]
            start = (doc["start"]["x"], doc["start"]["y"])
            goal = (doc["goal"]["x"], doc["goal"]["y"])
            assert mapgen.blocks(doc["obstacles"], start, goal), (trap, seed)
            p = subprocess.run([sim, "--map", path, "--check"], capture_output=True, text=True)
            assert p.returncode == 0, p.stderr
            assert planner.plan(geometry.load_map(path)) is not None, (trap, seed)


def test_curriculum_trains_one_network_over_generated_maps_then_evaluates_it_zero_shot():
    out = os.path.join(TMP, "curriculum")
    rc, stdout, err = tool("curriculum", "--algo", "it2fnn-q", "--seed", "2", "--out", out,
                           "--maps", "2", "--episodes-per-map", "2", "--quiet")
    assert rc == 0, err
    r = json.load(open(os.path.join(out, "result.json")))
    seeds = [m["seed"] for m in r["maps"]]
    assert seeds == [1002000, 1002001], seeds
    assert all(len(m["episodes"]) == 2 for m in r["maps"])
    params = os.path.join(out, "params.bin")
    with open(params, "rb") as f:
        blob = f.read()
    assert blob[:4] == b"IT2P" and r["params_sha256"] == __import__("hashlib").sha256(blob).hexdigest()
    # the last map's run started its schedule after the first map's episodes
    last = json.load(open(os.path.join(out, "runs", "01", "result.json")))
    assert last["config"]["controller"]["agent.schedule_start"] == 2
    assert "params_sha256" in last
    held_out = os.path.join(TMP, "held-out.json")
    assert tool("mapgen", "--seed", "7", "--out", held_out)[0] == 0
    rc, _, err = tool("run", "--map", held_out, "--algo", "it2fnn-q", "--episodes", "0",
                      "--seed", "1", "--params-in", params, "--out", os.path.join(TMP, "zs"),
                      "--quiet")
    assert rc == 0, err
    zs = json.load(open(os.path.join(TMP, "zs", "result.json")))
    assert zs["episodes"] == [] and zs["eval"]["outcome"] in ("goal", "collision", "timeout")


ZS = os.path.join(TMP, "zeroshot")
ZS_ARGS = ["--algo", "it2fnn-q", "--seeds", "1", "--out", ZS, "--train-maps", "2",
           "--episodes-per-map", "2", "--eval-maps", "1-2", "--shipped", "maps/default.json"]
ZS_MAPS = ("gen-1", "gen-2", "default")
ZS_LOCK = threading.Lock()


def zeroshot_once():
    """The study of ZS_ARGS, run once: its stdout the first time, else None."""
    with ZS_LOCK:
        if not os.path.exists(os.path.join(ZS, "summary.json")):
            rc, so, se = tool("zeroshot", *ZS_ARGS, timeout=600)
            assert rc == 0, "zeroshot exit %d\n%s%s" % (rc, so, se)
            return so
    return None


def test_zeroshot_trains_a_curriculum_per_seed_and_evaluates_it_on_every_map():
    so = zeroshot_once()
    if so is not None:
        assert "1 curricula and 3 evaluations to run" in so, so
    cur = json.load(open(os.path.join(ZS, "seed1", "curriculum", "result.json")))
    assert [m["seed"] for m in cur["maps"]] == [1001000, 1001001]
    assert all(len(m["episodes"]) == 2 for m in cur["maps"])
    for key in ZS_MAPS:
        r = sweep.load_result(os.path.join(ZS, "seed1", "eval", key, "result.json"), episodes=0)
        assert r is not None and r["complete"], key
        assert r["params_sha256"] == cur["params_sha256"], key
        m = os.path.join(ZS, "maps", key, "map.json")
        assert r["map_sha256"] == __import__("hashlib").sha256(open(m, "rb").read()).hexdigest()
        assert os.path.exists(os.path.join(ZS, "maps", key, "shortest.json")), key
    held = json.load(open(os.path.join(ZS, "maps", "gen-1", "map.json")))
    assert held["name"] == "gen-1"


def test_zeroshot_summary_counts_every_evaluation_with_its_interval_and_provenance():
    zeroshot_once()
    doc = json.load(open(os.path.join(ZS, "summary.json")))
    assert doc["command"][:2] == ["it2", "zeroshot"] and doc["settings"]["train_maps"] == 2
    (p,) = doc["policies"]
    assert p["training"]["episodes"] == 4 and p["training"]["config"]["curriculum"]["maps"] == 2
    assert [e["map"] for e in p["evals"]] == list(ZS_MAPS)
    outcomes = [json.load(open(os.path.join(ZS, "seed1", "eval", k, "result.json")))["eval"]["outcome"]
                for k in ZS_MAPS]
    g = doc["overall"]["generated"]
    assert g["runs"] == 2 and g["goal"] == outcomes[:2].count("goal")
    assert g["collisions"] == outcomes[:2].count("collision")
    assert g["timeouts"] == outcomes[:2].count("timeout")
    assert (g["goal_rate"], g["goal_lo"], g["goal_hi"]) == stats.wilson(g["goal"], 2)
    assert doc["overall"]["shipped"]["default"]["goal"] == (outcomes[2] == "goal")
    for e in p["evals"]:
        assert len(e["params_sha256"]) == 64 and len(e["map_sha256"]) == 64 and e["config_id"]
        if e["outcome"] == "goal":
            assert math.isclose(e["path_ratio"], e["path_length_m"] / e["shortest_m"], rel_tol=1e-5)
    md = open(os.path.join(ZS, "summary.md")).read()
    assert "| seed 1 | %s |" % p["params_sha256"][:12] in md and "| **all 1** |" in md, md


def test_zeroshot_run_again_runs_nothing_and_rewrites_the_same_summary():
    zeroshot_once()
    with ZS_LOCK:
        before = mtimes(ZS)
        summary = open(os.path.join(ZS, "summary.json")).read()
        rc, so, se = tool("zeroshot", *ZS_ARGS)
        assert rc == 0, se
        assert "0 curricula and 0 evaluations to run (1 curricula done)" in so, so
        assert mtimes(ZS) == before, "a finished run was run again"
        assert open(os.path.join(ZS, "summary.json")).read() == summary


def test_zeroshot_evaluates_again_only_a_partial_evaluation():
    zeroshot_once()
    with ZS_LOCK:
        cut = os.path.join(ZS, "seed1", "eval", "gen-2", "result.json")
        text = open(cut).read()
        with open(cut, "w") as f:
            f.write(text[:len(text) // 2])
        before = mtimes(ZS)
        rc, so, se = tool("zeroshot", *ZS_ARGS)
        assert rc == 0, se
        assert "0 curricula and 1 evaluations to run" in so, so
        after = mtimes(ZS)
        changed = sorted(k for k in after if after[k] != before.get(k))
        assert changed == [os.path.join("seed1", "eval", "gen-2", "result.json")], changed
        assert open(cut).read() == text, "the same run gives the same bytes"


def test_zeroshot_paths_draws_one_panel_per_run_not_at_the_goal():
    zeroshot_once()
    copy = os.path.join(TMP, "zs-paths")
    with ZS_LOCK:
        shutil.copytree(ZS, copy)
    doc = json.load(open(os.path.join(copy, "summary.json")))
    for e in doc["policies"][0]["evals"][:2]:    # as if two runs had timed out
        e["outcome"], e["steps"] = "timeout", 2000
    with open(os.path.join(copy, "summary.json"), "w") as f:
        json.dump(doc, f)
    png = os.path.join(TMP, "zs-paths.png")
    rc, so, se = tool("zeroshot", "paths", copy, "--out", png)
    assert rc == 0, se
    assert "2 paths drawn" in so, so
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_zeroshot_refuses_a_bad_option_and_other_settings_in_its_dir_before_any_run():
    out = os.path.join(TMP, "zs-bad")
    rc, so, se = tool("zeroshot", "--algo", "it2fnn-q", "--seeds", "1", "--out", out,
                      "--no-such-option", "3")
    assert rc == 2 and len(se.strip().splitlines()) == 1 and "no-such-option" in se, (rc, se)
    assert not os.path.exists(out), "wrote before refusing"
    zeroshot_once()
    with ZS_LOCK:
        before = mtimes(ZS)
        rc, so, se = tool("zeroshot", *ZS_ARGS[:-4], "--train-maps", "3", *ZS_ARGS[-4:])
    assert rc == 2 and "other settings" in se and len(se.strip().splitlines()) == 1, (rc, se)
    assert mtimes(ZS) == before
    rc, _, se = tool("zeroshot", "--algo", "it2fnn-q", "--seeds", "1", "--out", out,
                     "--eval-maps", "1000000")
    assert rc == 2 and "below 1,000,000" in se, (rc, se)


def test_mapgen_refuses_a_bad_size_with_exit_2():
    rc, _, err = tool("mapgen", "--seed", "1", "--out", os.path.join(TMP, "x.json"), "--width", "1")
    assert rc == 2 and "--width" in err, (rc, err)


def test_planner_open_map_length_is_straight_line_minus_goal_radius():
    path = write_map("open", {"width": 10.0, "height": 8.0, "goal": {"x": 8.0, "y": 6.5},
                              "obstacles": []})
    doc = plan_json(path)
    close(doc["length_m"], math.hypot(7.0, 4.5) - RHO, 1e-6, "length")
    check_path(path, doc)


def test_planner_one_box_length_matches_hand_computation():
    # Around the top of a 1 x 1 box at (5, 2): tangent from the start to the
    # corner circle at (4.5, 2.5) (radius r), its arc, the top edge pushed
    # out by r, and the mirror image down to the goal disc.
    path = write_map("box", {"width": 10.0, "height": 4.0,
                             "obstacles": [{"type": "box", "x": 5.0, "y": 2.0, "w": 1.0, "h": 1.0}]})
    d = math.hypot(3.5, 0.5)
    turn = math.atan2(0.5, 3.5) + math.asin(R / d)
    hand = 2 * math.sqrt(d * d - R * R) + 2 * R * turn + 1.0 - RHO
    doc = plan_json(path)
    close(doc["length_m"], hand, 0.01, "length (brief: within 1 %)")
    close(doc["length_m"], hand, 1e-6, "length (exact planner)")
    check_path(path, doc)


def test_planner_one_circle_length_matches_hand_computation():
    # Tangents from start and goal to the circle grown by r, and the arc
    # between the two tangent points.
    path = write_map("circle", {"width": 10.0, "height": 4.0,
                                "obstacles": [{"type": "circle", "x": 5.0, "y": 2.0, "r": 0.5}]})
    Rg, d = 0.5 + R, 4.0
    hand = 2 * math.sqrt(d * d - Rg * Rg) + Rg * (math.pi - 2 * math.acos(Rg / d)) - RHO
    doc = plan_json(path)
    close(doc["length_m"], hand, 1e-6, "length")
    check_path(path, doc)


def test_planner_leaves_an_arc_that_a_neighbour_blocks():
    # A thin post from the top wall to 0.3 m above the circle: both tangent
    # points of the way over the grown circle (the shorter way from a start
    # 0.3 m above the axis) are free, the arc between them is not; so the
    # path goes under the circle.
    path = write_map("blocked-arc", {"width": 10.0, "height": 4.0, "start": {"x": 3.5, "y": 2.3},
                                     "goal": {"x": 7.0, "y": 2.0}, "obstacles": [
                                         {"type": "circle", "x": 5.0, "y": 2.0, "r": 0.5},
                                         {"type": "box", "x": 5.0, "y": 3.4, "w": 0.05, "h": 1.2}]})
    Rg, dS, dG = 0.5 + R, math.hypot(1.5, 0.3), 2.0
    below = 2 * math.pi - math.atan2(0.3, -1.5)     # from C->S round the bottom to C->G
    turn = below - math.acos(Rg / dS) - math.acos(Rg / dG)
    hand = math.sqrt(dS * dS - Rg * Rg) + math.sqrt(dG * dG - Rg * Rg) + Rg * turn - RHO
    doc = plan_json(path)
    close(doc["length_m"], hand, 1e-6, "length")
    check_path(path, doc)


def test_planner_ends_on_an_arc_where_an_obstacle_covers_the_goal():
    # The grown circle (radius 0.55 about (8.5, 2)) covers the goal point
    # (9, 2): the path runs along its arc to where the arc meets the goal
    # disc (law of cosines), after the tangent from the start.
    path = write_map("covered", {"width": 10.0, "height": 4.0,
                                 "obstacles": [{"type": "circle", "x": 8.5, "y": 2.0, "r": 0.35}]})
    Rg, d, D = 0.35 + R, 7.5, 0.5
    meet = math.acos((D * D + Rg * Rg - RHO * RHO) / (2 * Rg * D))
    touch = math.pi - math.acos(Rg / d)
    hand = math.sqrt(d * d - Rg * Rg) + Rg * (touch - meet)
    doc = plan_json(path)
    close(doc["length_m"], hand, 1e-6, "length")
    check_path(path, doc)


def test_planner_takes_a_gap_exactly_as_wide_as_the_disc():
    # Two boxes leave a gap of 0.4 m + 1 mm on the straight line: the disc
    # passes, so the length is the straight line.
    path = write_map("gap", {"width": 10.0, "height": 4.0, "obstacles": [
        {"type": "box", "x": 5.0, "y": 0.9, "w": 0.4, "h": 1.8 - 0.0005 * 2},
        {"type": "box", "x": 5.0, "y": 3.1, "w": 0.4, "h": 1.8 - 0.0005 * 2}]})
    doc = plan_json(path)
    close(doc["length_m"], 8.0 - RHO, 1e-6, "length")
    check_path(path, doc)


def test_planner_reports_no_path_when_a_wall_cuts_off_the_goal():
    path = write_map("walled", {"width": 10.0, "height": 4.0, "obstacles": [
        {"type": "box", "x": 5.0, "y": 2.0, "w": 0.2, "h": 3.7}]})
    rc, so, se = tool("planner", path)
    assert rc == 1 and "no collision-free path" in se, "exit %d, stderr %r" % (rc, se)


def test_planner_refuses_a_missing_map_with_status_2():
    rc, so, se = tool("planner", os.path.join(TMP, "nope.json"))
    assert rc == 2 and se.startswith("error: it2 planner:"), "exit %d, stderr %r" % (rc, se)


def test_the_old_tool_paths_run_it2_from_any_directory():
    a, b = os.path.join(TMP, "shim-a.json"), os.path.join(TMP, "shim-b.json")
    assert tool("mapgen", "--seed", "21", "--out", a)[0] == 0
    p = subprocess.run([os.path.join(ROOT, "tools", "mapgen"), "--seed", "21", "--out", b],
                       capture_output=True, text=True, timeout=120, cwd=TMP)
    assert p.returncode == 0, p.stderr
    with open(a, "rb") as fa, open(b, "rb") as fb:
        assert fa.read() == fb.read(), "tools/mapgen and it2 mapgen wrote different maps"
    for name, sub in (("experiment", "run"), ("sweep", "sweep"), ("curriculum", "curriculum"),
                      ("zeroshot", "zeroshot"), ("pil", "pil")):
        p = subprocess.run([os.path.join(ROOT, "tools", name), "--help"], capture_output=True,
                           text=True, timeout=60, cwd=TMP)
        assert p.returncode == 0 and p.stdout.startswith("usage: it2 %s" % sub), \
            "tools/%s --help: exit %d, %r" % (name, p.returncode, (p.stdout + p.stderr)[:200])


def test_it2_lists_every_subcommand_with_one_line_each():
    p = subprocess.run(IT2 + ["--help"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    names = [line.strip().split("  ")[0] for line in p.stdout.splitlines() if line.startswith("  ")]
    for name in ("run", "sweep", "zeroshot", "curriculum", "learning-speed", "type2", "mapgen",
                 "planner", "map check", "figures", "watch", "spy", "log", "replay", "render",
                 "pil", "soak", "mcap", "foxglove", "mcu size", "mcu profile", "mcu bench",
                 "mcu bridge", "drl", "compare"):
        assert name in names, "%s missing from `it2 --help`:\n%s" % (name, p.stdout)


def test_map_check_says_ok_for_every_shipped_map():
    for path in SHIPPED:
        rc, so, se = tool("map", "check", path)
        assert (rc, so) == (0, "ok\n"), "%s: exit %d, stdout %r, stderr %r" % (path, rc, so, se)


def test_map_check_names_the_map_whose_goal_the_disc_cannot_reach():
    path = write_map("walled-check", {"width": 10.0, "height": 4.0, "obstacles": [
        {"type": "box", "x": 5.0, "y": 2.0, "w": 0.2, "h": 3.7}]})
    rc, so, se = tool("map", "check", path)
    assert rc == 1 and so == "", "exit %d, stdout %r" % (rc, so)
    assert se.count("\n") == 1 and se.startswith("error: map check: %s: " % path) and \
        "not reachable" in se, se


def test_map_check_passes_on_the_simulators_verdict_on_a_malformed_map():
    path = write_map("no-width", {"height": 4.0, "obstacles": []})
    rc, so, se = tool("map", "check", path)
    assert rc == 2 and so == "", "exit %d, stdout %r" % (rc, so)
    assert se.count("\n") == 1 and se.startswith("error: map check: %s: " % path) and \
        "width" in se, se


def test_fnn_q81_runs_share_the_setting_of_the_other_algorithms():
    def result(algo, sets, rules):
        constants = {"fnn.sets_per_input": sets, "fnn.rules": rules, "it2fnn.rules": 81}
        return {"config": {"controller": {"algo": algo, "seed": 1, "agent.gamma": 0.9,
                                          "constants": constants},
                           "simulator": {"seed": 1, "noise": 0.0}}}
    base = sweep.setting_key(result("it2fnn-q", 6, 1296))
    assert sweep.setting_key(result("fnn-q81", 3, 81)) == base
    other = result("fnn-q81", 3, 81)
    other["config"]["controller"]["constants"]["it2fnn.rules"] = 256
    assert sweep.setting_key(other) != base  # another build's constant still counts


def test_planner_paths_on_shipped_maps_keep_the_disc_clear():
    for path in SHIPPED + [SMALL_MAP]:
        check_path(path, plan_json(path))


def grid_length(m, h):
    """16-connected A* on an h grid over cells whose disc clears everything
    by r + h sqrt(5) / 2 (half the longest move, so every move is
    collision-free): an upper bound of the shortest path. Measured 1 to 5 %
    above the exact length on the shipped maps (16-connectivity alone costs up
    to 2.7 %, the margin's detours the rest)."""
    nx, ny = int(m.width / h) + 1, int(m.height / h) + 1
    free = [[m.clearance((i * h, j * h)) >= R + h * math.sqrt(5.0) / 2 for j in range(ny)]
            for i in range(nx)]
    s = (round(m.start[0] / h), round(m.start[1] / h))
    snap = math.dist((s[0] * h, s[1] * h), m.start)
    g = m.goal
    dist = {s: 0.0}
    heap = [(0.0, 0.0, s)]
    steps = [(dx, dy, math.hypot(dx, dy) * h) for dx in range(-2, 3) for dy in range(-2, 3)
             if math.gcd(dx, dy) == 1]
    while heap:
        _, d, c = heapq.heappop(heap)
        if d > dist[c]:
            continue
        if math.dist((c[0] * h, c[1] * h), g) <= RHO:
            return d + snap
        for dx, dy, L in steps:
            n = (c[0] + dx, c[1] + dy)
            if 0 <= n[0] < nx and 0 <= n[1] < ny and free[n[0]][n[1]] and d + L < dist.get(n, math.inf):
                dist[n] = d + L
                est = max(0.0, math.dist((n[0] * h, n[1] * h), g) - RHO)
                heapq.heappush(heap, (d + L + est, d + L, n))
    return None


def test_planner_length_lies_just_below_a_16_connected_grid_search():
    for name in ("default", "u-trap"):
        m = geometry.load_map(os.path.join(ROOT, "maps", name + ".json"))
        exact = planner.plan(m).length_m
        grid = grid_length(m, 0.05)
        assert grid is not None, "%s: grid search found no path" % name
        assert exact <= grid + 0.05, "%s: exact %.4f m above the grid's %.4f m" % (name, exact, grid)
        assert exact >= grid / 1.08, "%s: exact %.4f m far below the grid's %.4f m" % (name, exact, grid)


# ------------------------------------------------------------- statistics

def test_t_quantile_matches_the_printed_table():
    table = {1: 12.706, 2: 4.303, 5: 2.571, 10: 2.228, 29: 2.045, 30: 2.042, 120: 1.980}
    for df, t in table.items():
        assert abs(stats.t_quantile(0.975, df) - t) < 6e-4, "df %d: %.5f" % (df, stats.t_quantile(0.975, df))


def test_t_cdf_inverts_t_quantile():
    for df in (1, 3, 7, 19, 60):
        for p in (0.6, 0.9, 0.975, 0.995):
            assert abs(stats.t_cdf(stats.t_quantile(p, df), df) - p) < 1e-9, (df, p)


def test_mean_ci_uses_the_t_quantile_of_n_minus_1_degrees():
    xs = [2, 4, 4, 4, 5, 5, 7, 9]
    n, mean, lo, hi = stats.mean_ci(xs)
    half = 2.365 * math.sqrt(32 / 7) / math.sqrt(8)    # t(0.975, 7) = 2.365
    assert n == 8 and mean == 5.0
    assert abs(lo - (5 - half)) < 1e-3 and abs(hi - (5 + half)) < 1e-3, (lo, hi)
    assert stats.mean_ci([3.0]) == (1, 3.0, None, None)
    assert stats.mean_ci([]) == (0, None, None, None)


def test_wilson_interval_matches_the_closed_form_and_its_symmetry():
    rate, lo, hi = stats.wilson(0, 10)
    assert rate == 0.0 and lo == 0.0 and abs(hi - 3.8415 / 13.8415) < 1e-4, hi   # z^2 / (n + z^2)
    for k in range(11):
        r, lo, hi = stats.wilson(k, 10)
        r2, lo2, hi2 = stats.wilson(10 - k, 10)
        assert lo <= r <= hi and abs(lo - (1 - hi2)) < 1e-12, (k, lo, hi2)
    assert stats.wilson(0, 0) == (None, None, None)


# ------------------------------------------------------------- summary on made-up runs

FAKE_IDS = {"it2fnn-q": "00000000000a", "bp-q": "00000000000b"}   # made-up config ids


def fake_config(algo, noise, **controller):
    """A made-up resolved config: the defaults are k_obs 0.09, d_safe 0.5."""
    ctl = {"algo": algo, "seed": 1, "reward.k_obs": 0.09, "reward.d_safe": 0.5,
           "constants": {"beams": 15}}
    ctl.update(controller)
    return {"controller": ctl, "simulator": {"seed": 1, "noise": noise, "episodes": 3,
                                             "constants": {"beams": 15}}}


def fake_run(out, key, algo, noise, seed, rewards, outcomes, fg, ev_outcome, ev_steps, ev_len,
             cid=None, config=None, result_cid=None):
    cid = cid or FAKE_IDS[algo]
    d = sweep.run_dir(out, key, algo, noise, cid, seed)
    os.makedirs(d, exist_ok=True)
    eps = [{"index": i, "outcome": o, "steps": 10 + i, "reward": r, "sim_time_s": (10 + i) / 10}
           for i, (r, o) in enumerate(zip(rewards, outcomes))]
    config = config or fake_config(algo, noise)
    doc = {"map": key, "algo": algo, "seed": seed, "noise": noise, "episodes": eps,
           "first_goal_episode": fg,
           "eval": {"outcome": ev_outcome, "steps": ev_steps, "sim_time_s": ev_steps / 10,
                    "path_length_m": ev_len, "min_clearance_m": 0.3, "path": [[0, 0], [1, 1]]},
           "config": config, "config_id": result_cid or cid}
    with open(os.path.join(d, "result.json"), "w") as f:
        json.dump(doc, f)
    with open(os.path.join(os.path.dirname(d), "config.json"), "w") as f:
        json.dump({"config_id": cid, "config": config, "defaults": fake_config(algo, 0.0)}, f)


def fake_sweep(out, order=1):
    os.makedirs(os.path.join(out, "m"), exist_ok=True)
    with open(os.path.join(out, "m", "shortest.json"), "w") as f:
        json.dump({"length_m": 10.0, "path": []}, f)
    runs = [("it2fnn-q", 1, [-2.0, 0.0, 2.0], ["collision", "timeout", "goal"], 2, "goal", 100, 11.0),
            ("it2fnn-q", 2, [-1.0, 1.0, 1.0], ["collision", "goal", "goal"], 1, "goal", 140, 13.0),
            ("it2fnn-q", 3, [0.0, 0.0, 0.0], ["timeout", "timeout", "timeout"], None, "collision", 50, 4.0),
            ("bp-q", 1, [-2.0, -2.0, -2.0], ["collision", "collision", "collision"], None, "timeout", 2000, 90.0)]
    for algo, seed, rw, oc, fg, eo, es, el in runs[::order]:
        fake_run(out, "m", algo, 0.0, seed, rw, oc, fg, eo, es, el)


def summary_groups(out):
    with open(os.devnull, "w") as null:
        metrics, groups = sweep.summarize(out, null)
    return {m["algo"] + str(m["seed"]): m for m in metrics}, {k[1]: g for k, g in groups}


def test_summary_treats_a_null_first_goal_as_missing_and_counts_it():
    out = os.path.join(TMP, "fake1")
    fake_sweep(out)
    _, g = summary_groups(out)
    n, mean, lo, hi = g["it2fnn-q"]["first_goal"]
    assert (n, mean, g["it2fnn-q"]["first_goal_never"]) == (2, 1.5, 1), (n, mean)
    assert g["bp-q"]["first_goal"][:2] == (0, None) and g["bp-q"]["first_goal_never"] == 1


def test_summary_normalises_rewards_by_the_range_of_the_map():
    out = os.path.join(TMP, "fake2")
    fake_sweep(out)
    runs, _ = summary_groups(out)
    # every reward of the map lies in [-2, 2]: (r + 2) / 4 summed over episodes
    for key, rewards in (("it2fnn-q1", [-2, 0, 2]), ("it2fnn-q2", [-1, 1, 1]),
                         ("it2fnn-q3", [0, 0, 0]), ("bp-q1", [-2, -2, -2])):
        want = sum((r + 2) / 4 for r in rewards)
        assert abs(runs[key]["cum_norm_reward"] - want) < 1e-12, (key, runs[key]["cum_norm_reward"])
        assert abs(runs[key]["mean_reward"] - sum(rewards) / 3) < 1e-12, key


def test_summary_greedy_steps_and_path_ratio_count_successful_evals_only():
    out = os.path.join(TMP, "fake3")
    fake_sweep(out)
    runs, g = summary_groups(out)
    it2 = g["it2fnn-q"]
    assert it2["eval_success"][:2] == (2, 2 / 3), it2["eval_success"]
    assert it2["eval_steps"][:2] == (2, 120.0), it2["eval_steps"]
    assert abs(it2["path_ratio"][1] - 1.2) < 1e-12 and it2["path_ratio_within"] == 1
    assert runs["it2fnn-q3"]["path_ratio"] is None
    assert it2["train_collisions"][1] == 2 / 3 and g["bp-q"]["train_collisions"][1] == 3


def test_summary_files_do_not_depend_on_the_order_runs_were_written():
    a, b = os.path.join(TMP, "fake4a"), os.path.join(TMP, "fake4b")
    fake_sweep(a, 1)
    fake_sweep(b, -1)
    summary_groups(a)
    summary_groups(b)
    summary_groups(a)
    for name in ("summary.csv", "summary.md", "runs.csv"):
        with open(os.path.join(a, name)) as fa, open(os.path.join(b, name)) as fb:
            assert fa.read() == fb.read(), name


def test_summary_ignores_a_partial_run():
    out = os.path.join(TMP, "fake5")
    fake_sweep(out)
    d = sweep.run_dir(out, "m", "bp-q", 0.0, FAKE_IDS["bp-q"], 2)
    os.makedirs(d)
    with open(os.path.join(d, "result.json"), "w") as f:
        f.write('{"map": "m", "episodes": [')
    _, g = summary_groups(out)
    assert g["bp-q"]["runs"] == 1


def test_summary_ignores_runs_of_another_config_id_and_of_the_old_layout():
    out = os.path.join(TMP, "fake6")
    fake_sweep(out)
    one = ([0.0] * 3, ["goal"] * 3, 0, "goal", 10, 10.0)
    fake_run(out, "m", "bp-q", 0.0, 5, *one, result_cid="00000000000f")   # not its directory's
    old = os.path.join(out, "m", "bp-q", "noise0", "seed7")           # seed<S> under noise<F>
    shutil.copytree(sweep.run_dir(out, "m", "bp-q", 0.0, FAKE_IDS["bp-q"], 1), old)
    buf = io.StringIO()
    metrics, groups = sweep.summarize(out, buf)
    assert [m["seed"] for m in metrics if m["algo"] == "bp-q"] == [1], metrics
    last = buf.getvalue().splitlines()[-1]
    assert "4 runs in 2 groups" in last and "1 runs whose config_id is not their directory's" in last \
        and "1 runs outside a config directory" in last, last


def test_summary_keeps_settings_apart_in_rows_and_reward_ranges():
    # it2fnn-q seed 1 again with k_obs 0.05 (config id ...c): its own row,
    # named by what differs from the defaults, and its own reward range
    # ([-4, 4], its own episodes only), which leaves the defaults' rows as
    # they were ([-2, 2] over both algorithms).
    out = os.path.join(TMP, "fake7")
    fake_sweep(out)
    summary_groups(out)
    base = {}
    for name in ("summary.csv", "runs.csv"):
        with open(os.path.join(out, name)) as f:
            base[name] = f.read()
    fake_run(out, "m", "it2fnn-q", 0.0, 1, [-4.0, 0.0, 4.0], ["collision", "goal", "goal"], 1,
             "goal", 90, 10.5, cid="00000000000c", config=fake_config("it2fnn-q", 0.0, **{
                 "reward.k_obs": 0.05, "constants": {"beams": 16}}))
    with open(os.devnull, "w") as null:
        metrics, groups = sweep.summarize(out, null)
    keys = [k for k, _ in groups]
    assert keys == [("m", "it2fnn-q", 0.0, "00000000000a"), ("m", "it2fnn-q", 0.0, "00000000000c"),
                    ("m", "bp-q", 0.0, "00000000000b")], keys
    settings = [g["settings"] for _, g in groups]
    assert settings == ["", "controller.constants.beams=16, reward.k_obs=0.05", ""], settings
    new = [m for m in metrics if m["config_id"] == "00000000000c"]
    assert len(new) == 1 and abs(new[0]["cum_norm_reward"] - (0 + 0.5 + 1)) < 1e-12, new
    with open(os.path.join(out, "summary.csv")) as f:
        rows = f.read().splitlines()
    old = base["summary.csv"].splitlines()
    assert rows[0] == old[0] and rows[1] == old[1] and rows[3] == old[2], (rows, old)
    assert rows[2].startswith('m,it2fnn-q,0,00000000000c,"controller.constants.beams=16, '
                              'reward.k_obs=0.05",1,'), rows[2]
    with open(os.path.join(out, "summary.md")) as f:
        md = f.read()
    assert "| m | it2fnn-q | 0 | 00000000000a | defaults | 3 |" in md, md
    with open(os.path.join(out, "runs.csv")) as f:
        runs = f.read().splitlines()
    assert [r for r in runs if "00000000000c" not in r] == base["runs.csv"].splitlines(), runs


def test_the_printed_summary_is_the_compact_table_and_full_prints_summary_md():
    out = os.path.join(TMP, "fake8")
    fake_sweep(out)
    compact, full = io.StringIO(), io.StringIO()
    sweep.summarize(out, compact)
    sweep.summarize(out, full, full=True)
    head = compact.getvalue().splitlines()[0]
    assert head == ("| map | algo | noise | config | settings | runs | greedy success | "
                    "greedy steps | path ratio | ratio <= 1.2 | training collisions |"), head
    with open(os.path.join(out, "summary.md")) as f:
        md = f.read()
    assert full.getvalue().startswith(md) and not compact.getvalue().startswith(md)
    assert "cum. norm. reward" in md and "cum. norm. reward" not in compact.getvalue()


def test_a_summary_cell_of_fewer_than_3_values_shows_the_mean_without_a_t_interval():
    out = os.path.join(TMP, "fake9")
    fake_sweep(out)
    buf = io.StringIO()
    sweep.summarize(out, buf)
    row = [r for r in buf.getvalue().splitlines() if "| it2fnn-q |" in r][0].split(" | ")
    # 2 of 3 greedy runs succeeded: steps and path ratio of 2 values, no
    # interval; training collisions over all 3 runs keep theirs
    assert row[7:9] == ["120", "1.200"], row
    assert row[10].startswith("0.7 [") and row[10].endswith("] |"), row


def test_seed_lists_take_ranges_and_lists_and_refuse_the_rest():
    assert sweep.parse_seeds("1-3,5,7-8") == [1, 2, 3, 5, 7, 8]
    assert sweep.parse_seeds("2,2,1") == [1, 2]
    for bad in ("3-1", "x", "1-", ""):
        try:
            sweep.parse_seeds(bad)
        except sweep.UsageError:
            continue
        raise AssertionError("accepted %r" % bad)


# ------------------------------------------------------------- real sweep

SWEEP = os.path.join(TMP, "sweep")
SWEEP_ARGS = ["--algos", "it2fnn-q,bp-q", "--seeds", "1-2", "--maps", SMALL_MAP,
              "--episodes", "3", "--noise", "0,0.05", "--jobs", "2", "--out", SWEEP]
CELLS = [(a, n) for a in ("it2fnn-q", "bp-q") for n in ("0", "0.05")]
SWEEP_LOCK = threading.Lock()
_IDS = {}


def dry_id(algo, noise, *extra):
    """The config_id it2 run --dry-run gives a run of the small
    map, 3 episodes, with these options (any seed)."""
    k = (algo, noise) + extra
    if k not in _IDS:
        p = subprocess.run(IT2 + ["run", "--map", SMALL_MAP,
                            "--algo", algo, "--episodes", "3", "--seed", "9", "--out", TMP,
                            "--noise", noise, "--dry-run"] + list(extra),
                           capture_output=True, text=True, timeout=60, cwd=ROOT)
        assert p.returncode == 0, p.stderr
        _IDS[k] = json.loads(p.stdout)["config_id"]
    return _IDS[k]


def run_names():
    """small/<algo>/noise<F>/<config_id>/seed<S> of every run of SWEEP_ARGS."""
    return ["small/%s/noise%s/%s/seed%d" % (a, n, dry_id(a, n), s) for a, n in CELLS for s in (1, 2)]


SWEEP_STDOUT = []   # the first sweep's output, for whichever case asks first


def sweep_once():
    """The stdout of the one sweep into SWEEP, whichever case runs it."""
    with SWEEP_LOCK:
        if not SWEEP_STDOUT:
            rc, so, se = tool("sweep", *SWEEP_ARGS)
            assert rc == 0, "sweep exit %d\n%s%s" % (rc, so, se)
            SWEEP_STDOUT.append(so)
    return SWEEP_STDOUT[0]


def mtimes(root):
    """{path: mtime_ns} of every result.json under root."""
    out = {}
    for d, _, files in os.walk(root):
        if "result.json" in files:
            path = os.path.join(d, "result.json")
            out[os.path.relpath(path, root)] = os.stat(path).st_mtime_ns
    return out


def test_sweep_writes_one_result_per_run_in_the_tree_and_a_summary():
    so = sweep_once()
    names = run_names()
    assert len(set(dry_id(a, n) for a, n in CELLS)) == 4, "a config_id per cell"
    for name in names:
        r = sweep.load_result(os.path.join(SWEEP, name, "result.json"), 3)
        assert r is not None, "no complete %s/result.json" % name
        assert r["seed"] == int(name[-1]) and r["algo"] == name.split("/")[1]
        assert r["config_id"] == name.split("/")[3], (name, r["config_id"])
    for a, n in CELLS:
        cell = os.path.join(SWEEP, "small", a, "noise" + n)
        assert os.listdir(cell) == [dry_id(a, n)], (cell, os.listdir(cell))
        with open(os.path.join(cell, dry_id(a, n), "config.json")) as f:
            conf = json.load(f)
        assert conf["config_id"] == dry_id(a, n) and conf["config"]["controller"]["algo"] == a
    progress = [ln for ln in so.splitlines() if ln.startswith("[")]
    assert len(progress) == 8, "%d progress lines:\n%s" % (len(progress), so)
    assert sorted(ln.split()[1][:-1] for ln in progress) == sorted(names), progress
    with open(os.path.join(SWEEP, "summary.csv")) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4, rows     # 2 algorithms x 2 noise levels
    assert [(r["algo"], r["noise"], r["config_id"], r["settings"]) for r in rows] == \
        [(a, n, dry_id(a, n), "") for a, n in CELLS], rows
    assert os.path.exists(os.path.join(SWEEP, "small", "shortest.json"))


def test_sweep_skips_complete_runs_and_reruns_a_partial_one():
    sweep_once()
    names = run_names()
    with SWEEP_LOCK:
        cut = os.path.join(SWEEP, names[1], "result.json")
        with open(cut) as f:
            text = f.read()
        with open(cut, "w") as f:
            f.write(text[:len(text) // 2])
        # a complete result of other settings is not done either
        other = os.path.join(SWEEP, names[6], "result.json")
        with open(other) as f:
            doc = json.load(f)
        doc["config_id"] = "0123456789ab"
        with open(other, "w") as f:
            json.dump(doc, f)
        before = {n: os.stat(os.path.join(SWEEP, n, "result.json")).st_mtime_ns for n in names}
        time.sleep(0.01)
        rc, so, se = tool("sweep", *SWEEP_ARGS)
    assert rc == 0, se
    assert so.count("done before") == 6, so
    for n in names:
        changed = os.stat(os.path.join(SWEEP, n, "result.json")).st_mtime_ns != before[n]
        assert changed == (n in (names[1], names[6])), "%s changed: %s" % (n, changed)
    assert sweep.load_result(cut, 3, dry_id("it2fnn-q", "0")) is not None
    assert sweep.load_result(other, 3, dry_id("bp-q", "0.05")) is not None


# Two sweeps into one directory: A at the defaults, B with k_obs 0.05.
MIX = os.path.join(TMP, "mix")
MIX_ARGS = ["--algos", "it2fnn-q", "--seeds", "1-2", "--maps", SMALL_MAP, "--episodes", "3",
            "--noise", "0", "--jobs", "2", "--out", MIX]
KOBS = ["--experiment-arg=--k-obs", "--experiment-arg=0.05"]
MIX_LOCK = threading.Lock()
_MIX = {}


def mix_once():
    """Sweep A, then B into the same MIX: their outputs and the result
    mtimes between."""
    with MIX_LOCK:
        if not _MIX:
            rc, so, se = tool("sweep", *MIX_ARGS)
            assert rc == 0, "sweep A exit %d\n%s%s" % (rc, so, se)
            _MIX["a"], _MIX["after_a"] = so, mtimes(MIX)
            time.sleep(0.01)
            rc, so, se = tool("sweep", *MIX_ARGS, *KOBS)
            assert rc == 0, "sweep B exit %d\n%s%s" % (rc, so, se)
            _MIX["b"], _MIX["after_b"] = so, mtimes(MIX)
    return _MIX


def mix_summary():
    with open(os.path.join(MIX, "summary.csv")) as f:
        return {r["config_id"]: r for r in csv.DictReader(f)}


def test_sweeps_of_other_experiment_args_into_one_dir_never_mix():
    m = mix_once()
    ida, idb = dry_id("it2fnn-q", "0"), dry_id("it2fnn-q", "0", "--k-obs", "0.05")
    assert ida != idb
    cell = os.path.join(MIX, "small", "it2fnn-q", "noise0")
    assert sorted(os.listdir(cell)) == sorted([ida, idb]), os.listdir(cell)
    for cid, k_obs in ((ida, 0.09), (idb, 0.05)):
        for seed in (1, 2):
            r = sweep.load_result(os.path.join(cell, cid, "seed%d" % seed, "result.json"), 3, cid)
            assert r is not None, (cid, seed)
            assert r["config"]["controller"]["reward.k_obs"] == k_obs, (cid, r["config"])
    # B ran both of its runs (none "done before"), into its own directory,
    # and left A's results alone
    progress = [ln for ln in m["b"].splitlines() if ln.startswith("[")]
    assert len(progress) == 2 and all(("/%s/seed" % idb) in ln and "done before" not in ln
                                      for ln in progress), m["b"]
    a_files = {p: t for p, t in m["after_a"].items()}
    assert sorted(a_files) == ["small/it2fnn-q/noise0/%s/seed%d/result.json" % (ida, s)
                               for s in (1, 2)], a_files
    assert all(m["after_b"][p] == t for p, t in a_files.items()), "sweep B touched A's results"
    assert len(m["after_b"]) == 4, m["after_b"]
    rows = mix_summary()
    assert sorted(rows) == sorted([ida, idb]) and all(r["runs"] == "2" for r in rows.values()), rows


def test_summary_names_what_differs_from_the_defaults():
    m = mix_once()
    ida, idb = dry_id("it2fnn-q", "0"), dry_id("it2fnn-q", "0", "--k-obs", "0.05")
    rows = mix_summary()
    assert rows[ida]["settings"] == "" and rows[idb]["settings"] == "reward.k_obs=0.05", rows
    with open(os.path.join(MIX, "summary.md")) as f:
        md = f.read().splitlines()
    assert md[2].startswith("| small | it2fnn-q | 0 | %s | defaults | 2 |" % ida), md
    assert md[3].startswith("| small | it2fnn-q | 0 | %s | reward.k_obs=0.05 | 2 |" % idb), md
    assert "config %s: small/it2fnn-q/noise0, reward.k_obs=0.05" % idb in m["b"].splitlines(), m["b"]
    assert "config %s: small/it2fnn-q/noise0, defaults" % ida in m["a"].splitlines(), m["a"]


def test_sweep_run_again_resumes_and_runs_nothing_new():
    m = mix_once()
    with open(os.path.join(MIX, "summary.md")) as f:
        md = f.read()
    for extra in ([], KOBS):
        with MIX_LOCK:
            rc, so, se = tool("sweep", *MIX_ARGS, *extra)
        assert rc == 0, se
        progress = [ln for ln in so.splitlines() if ln.startswith("[")]
        assert len(progress) == 2 and all("done before" in ln for ln in progress), so
    assert mtimes(MIX) == m["after_b"], "a finished run was run again"
    with open(os.path.join(MIX, "summary.md")) as f:
        assert f.read() == md


def test_sweep_refuses_a_bad_experiment_arg_or_map_with_one_line_before_any_run():
    bad_map = os.path.join(TMP, "unnamed.json")
    with open(bad_map, "w") as f:
        f.write('{"width": 4.0}')
    for extra, maps, want in (
            (["--experiment-arg=--k-obs", "--experiment-arg=abc"], SMALL_MAP, "--k-obs: 'abc'"),
            (["--experiment-arg=--no-such-option"], SMALL_MAP, "--no-such-option"),
            ([], bad_map, "unnamed.json")):
        out = os.path.join(TMP, "bad-arg")
        rc, so, se = tool("sweep", "--algos", "it2fnn-q,bp-q", "--seeds", "1-2", "--maps", maps,
                          "--episodes", "3", "--out", out, *extra)
        lines = se.splitlines()
        assert rc == 2 and len(lines) == 1 and lines[0].startswith("error: it2 sweep: ") \
            and want in lines[0], (rc, se)
        assert so == "" and not os.path.exists(out), (so, "%s exists" % out)


def test_an_interrupted_sweep_says_in_one_line_that_it_resumes_and_keeps_its_finished_runs():
    out = os.path.join(TMP, "interrupted")
    p = subprocess.Popen(IT2 + ["sweep", "--algos", "it2fnn-q", "--seeds", "1-40", "--maps", SMALL_MAP,
                                "--episodes", "3", "--jobs", "1", "--out", out],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT,
                         # a job started in the background ignores SIGINT: give ^C back
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    first = p.stdout.readline()
    while first and not first.startswith("["):  # the config lines, then one run finished
        first = p.stdout.readline()
    p.send_signal(signal.SIGINT)  # as ^C
    so, se = p.communicate(timeout=60)
    assert first.startswith("[") and p.returncode == 130, (first, p.returncode, se)
    assert se.splitlines()[-1] == "error: it2 sweep: interrupted (run it again to resume)", se
    assert "Traceback" not in se, se
    rc, so, se = tool("sweep", "--algos", "it2fnn-q", "--seeds", "1", "--maps", SMALL_MAP,
                      "--episodes", "3", "--jobs", "1", "--out", out)
    assert rc == 0 and "done before" in so, (rc, so, se)


def test_sweep_refuses_an_unknown_algorithm_with_status_2():
    rc, so, se = tool("sweep", "--algos", "dqn", "--seeds", "1", "--maps", SMALL_MAP,
                      "--out", os.path.join(TMP, "bad"))
    assert rc == 2 and "unknown dqn" in se, se


def test_summarize_again_gives_the_same_bytes():
    sweep_once()
    with open(os.path.join(SWEEP, "summary.md")) as f:
        first = f.read()
    rc, so, se = tool("sweep", "summarize", SWEEP)
    assert rc == 0, se
    with open(os.path.join(SWEEP, "summary.md")) as f:
        assert f.read() == first
    rc, so, se = tool("sweep", "summarize", SWEEP, "--full")
    assert rc == 0 and so.startswith(first), se


def test_figures_writes_every_figure_and_table2_and_copies_cited_pngs():
    sweep_once()
    out, docs = os.path.join(TMP, "figs"), os.path.join(TMP, "docs")
    os.makedirs(docs, exist_ok=True)
    with open(os.path.join(docs, "r.md"), "w") as f:
        f.write("![a](img/fig8_paths.png) ![b](img/fig10_reward.png) ![c](img/none.png)\n")
    rc, so, se = tool("figures", SWEEP, "--out", out, "--map", "small",
                      "--docs", os.path.join(docs, "r.md"))
    assert rc == 0, so + se
    for name in ("fig6_steps.png", "fig7_time.png", "fig8_paths.png", "fig9_paths_noise.png",
                 "fig10_reward.png"):
        with open(os.path.join(out, name), "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", name
    with open(os.path.join(out, "table2.md")) as f:
        t2 = f.read().splitlines()
    assert len(t2) == 4 and t2[2].startswith("| IT2FNN-Q |") and t2[3].startswith("| BP-Q |"), t2
    assert sorted(os.listdir(os.path.join(docs, "img"))) == ["fig10_reward.png", "fig8_paths.png"]
    assert "img/none.png" in so


def test_figures_refuse_a_cell_of_two_config_ids_unless_one_is_chosen():
    mix_once()
    ida, idb = dry_id("it2fnn-q", "0"), dry_id("it2fnn-q", "0", "--k-obs", "0.05")
    out = os.path.join(TMP, "figs-mix")
    rc, so, se = tool("figures", MIX, "--out", out, "--map", "small")
    lines = se.splitlines()
    assert rc == 2 and len(lines) == 1 and ida in lines[0] and idb in lines[0] \
        and "--config-id" in lines[0], (rc, se)
    assert not os.path.exists(out)
    rc, so, se = tool("figures", MIX, "--out", out, "--map", "small", "--config-id", idb)
    assert rc == 0, so + se
    with open(os.path.join(out, "table2.md")) as f:
        t2 = f.read().splitlines()
    rows = mix_summary()
    assert len(t2) == 3 and t2[2].startswith("| IT2FNN-Q | %s/2 |" % rows[idb]["eval_success"]), t2
    rc, so, se = tool("figures", MIX, "--out", out, "--config-id", "0123456789ab")
    assert rc == 2 and "0123456789ab" in se, se


# ------------------------------------------------------------- the Ray engine

# One sweep (1 algorithm x 2 seeds x the small map x 2 episodes) through
# --engine ray (a local Ray instance of 2 CPUs) and through --engine local
# into other directories; then the Ray one again (resumes, submits
# nothing); then a cluster at an --address whose worker runs a build of
# another version (its results are not kept).
RAY_ARGS = ["--algos", "it2fnn-q", "--seeds", "1-2", "--maps", SMALL_MAP, "--episodes", "2",
            "--noise", "0", "--jobs", "2"]
RAY_DIR, RAY_LOCAL_DIR = os.path.join(TMP, "ray"), os.path.join(TMP, "ray-local")
RAY_LOCK = threading.Lock()
_RAY = {}
# A test's own Ray instance: loopback only, a token of its own (nothing in
# ~/.ray), no usage report.
RAY_ENV = {"RAY_USAGE_STATS_ENABLED": "0", "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",
           "RAY_AUTH_MODE": "token", "RAY_AUTH_TOKEN": os.urandom(32).hex()}


def timed_tool(name, *args, env=None, timeout=300):
    t0 = time.monotonic()
    p = subprocess.run(IT2 + [name] + list(args),
                       capture_output=True, text=True, timeout=timeout, cwd=ROOT,
                       env=dict(os.environ, **(env or {})))
    return p.returncode, p.stdout, p.stderr, time.monotonic() - t0


RAY_HEAD = r"""
import logging, os, sys
import ray
for attempt in (1, 2):      # as tools/it2lab/study/engines.py: Ray's 30 s for its raylet
    try:
        ray.init(address="local", num_cpus=2, num_gpus=0, include_dashboard=False,
                 logging_level=logging.WARNING, log_to_driver=False,
                 object_store_memory=128 << 20, _temp_dir=sys.argv[1])
        break
    except Exception:
        ray.shutdown()
        if attempt == 2:
            raise
print(ray.get_runtime_context().gcs_address, flush=True)
sys.stdin.read()
ray.shutdown()
"""

OTHER_BUILD = r"""#!/bin/sh
# it2 run of a checkout built at another version: the real run,
# then its result.json says so.
"%s" -m it2lab run "$@" || exit $?
for a in "$@"; do [ "$prev" = --out ] && out=$a; prev=$a; done
exec "%s" -c 'import json, sys; p = sys.argv[1]; d = json.load(open(p)); d["version"] = "other-build"; json.dump(d, open(p, "w"), separators=(", ", ": "))' "$out/result.json"
"""


_HEAD = {}
OTHER_ROOT = os.path.join(TMP, "other-build")


HEAD_LOCK = threading.Lock()
_HEAD_CLOSED = []


def ray_head():
    """A Ray cluster of one node, started apart from any sweep (as `ray
    start --head` would be), whose worker has IT2_ROOT at a checkout of
    another version (OTHER_BUILD): a Popen, stopped by closing its stdin."""
    with HEAD_LOCK:
        return _ray_head()


def _ray_head():
    assert not _HEAD_CLOSED, "the suite is over"
    if not _HEAD:
        os.makedirs(os.path.join(OTHER_ROOT, "tools"), exist_ok=True)
        exp = os.path.join(OTHER_ROOT, "tools", "experiment")
        with open(exp, "w") as f:
            f.write(OTHER_BUILD % (sys.executable, sys.executable))
        os.chmod(exp, 0o755)
        _HEAD["temp"] = tempfile.mkdtemp(prefix="it2-rayhead-", dir="/tmp")
        _HEAD["proc"] = subprocess.Popen(
            [sys.executable, "-c", RAY_HEAD, _HEAD["temp"]], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            env=dict(os.environ, IT2_ROOT=OTHER_ROOT, **RAY_ENV))
    return _HEAD["proc"]


def stop_ray_head(last=False):
    with HEAD_LOCK:
        _stop_ray_head()
        if last:
            _HEAD_CLOSED.append(True)


def _stop_ray_head():
    if _HEAD:
        _HEAD["proc"].stdin.close()
        try:
            _HEAD["proc"].wait(timeout=60)
        except subprocess.TimeoutExpired:
            _HEAD["proc"].kill()
            _HEAD["proc"].wait()
        shutil.rmtree(_HEAD["temp"], ignore_errors=True)
        _HEAD.clear()


def ray_once():
    with RAY_LOCK:
        if not _RAY:
            rc, so, se, secs = timed_tool("sweep", *RAY_ARGS, "--engine", "ray", "--out", RAY_DIR)
            assert rc == 0, "ray sweep exit %d\n%s%s" % (rc, so, se)
            _RAY.update(ray_out=so, ray_err=se, ray_s=secs, ray_mtimes=mtimes(RAY_DIR))
            rc, so, se, secs = timed_tool("sweep", *RAY_ARGS, "--out", RAY_LOCAL_DIR)
            assert rc == 0, "local sweep exit %d\n%s%s" % (rc, so, se)
            _RAY.update(local_out=so, local_s=secs)
    return _RAY


def files_under(root, name):
    out = {}
    for d, _, files in os.walk(root):
        if name in files:
            with open(os.path.join(d, name), "rb") as f:
                out[os.path.relpath(d, root)] = f.read()
    return out


def test_ray_engine_sweep_gives_the_local_engines_summary_bytes():
    m = ray_once()
    for name in ("summary.md", "summary.csv", "runs.csv"):
        with open(os.path.join(RAY_DIR, name), "rb") as a, \
                open(os.path.join(RAY_LOCAL_DIR, name), "rb") as b:
            assert a.read() == b.read(), "%s differs between --engine ray and local" % name
    # every file of a run came back where the local engine writes it, the
    # same bytes (result.json, sim.json, params.bin; run.log has the node)
    cid = dry_id("it2fnn-q", "0", "--episodes", "2")
    for name in ("result.json", "sim.json", "params.bin"):
        got, want = files_under(RAY_DIR, name), files_under(RAY_LOCAL_DIR, name)
        assert sorted(got) == ["small/it2fnn-q/noise0/%s/seed%d" % (cid, s) for s in (1, 2)], got
        assert got == want, "%s differs between the engines" % name
    lines = m["ray_out"].splitlines()
    head = [ln for ln in lines if ln.startswith("ray ")]
    assert len(head) == 1 and head[0].startswith("ray 2.60.0: local instance, 1 node, 2 CPUs"), lines
    assert "ray: 2 tasks submitted for 2 runs" in lines, lines
    progress = [ln for ln in lines if ln.startswith("[")]
    assert len(progress) == 2 and all(", 127.0.0.1 (" in ln for ln in progress), progress
    for log in files_under(RAY_DIR, "run.log").values():
        tail = log.decode().splitlines()[-1]
        assert tail.startswith("sweep: ray attempt 1 on node 127.0.0.1") and "status 0" in tail, tail
    assert "Token authentication" not in m["ray_err"], m["ray_err"]
    print("# --engine ray %.1f s (%s), --engine local %.1f s" % (
        m["ray_s"], head[0].split("(")[-1].rstrip(")"), m["local_s"]))


def test_ray_engine_run_again_resumes_and_submits_nothing():
    m = ray_once()
    with open(os.path.join(RAY_DIR, "summary.md"), "rb") as f:
        md = f.read()
    with RAY_LOCK:
        rc, so, se, secs = timed_tool("sweep", *RAY_ARGS, "--engine", "ray", "--out", RAY_DIR)
    assert rc == 0, se
    lines = so.splitlines()
    progress = [ln for ln in lines if ln.startswith("[")]
    assert len(progress) == 2 and all("done before" in ln for ln in progress), so
    assert "ray: nothing to submit (2 runs done before)" in lines, so
    assert not any(ln.startswith("ray 2.") for ln in lines), "Ray was started: %s" % so
    assert mtimes(RAY_DIR) == m["ray_mtimes"], "a finished run was run again"
    with open(os.path.join(RAY_DIR, "summary.md"), "rb") as f:
        assert f.read() == md


def test_ray_engine_on_a_cluster_at_an_address_keeps_no_result_of_another_build():
    # The cluster of ray_head(): each run fails twice and keeps nothing but
    # its log and result.other-version.json; the cluster outlives the sweep.
    head = ray_head()
    out = os.path.join(TMP, "ray-other")
    try:
        address = head.stdout.readline().strip()
        assert address.startswith("127.0.0.1:"), (address, head.stderr.read() if head.poll() else "")
        rc, so, se, secs = timed_tool("sweep", *RAY_ARGS, "--seeds", "1", "--engine", "ray",
                                      "--address", address, "--out", out, env=RAY_ENV)
        assert head.poll() is None, "the sweep ended the cluster it was given"
    finally:
        stop_ray_head()
    lines = so.splitlines()
    assert rc == 1 and "error: it2 sweep: 1 of 1 runs failed" in se, (rc, so, se)
    assert any(ln.startswith("ray 2.60.0: cluster at %s, 1 node" % address) for ln in lines), so
    assert "ray: 2 tasks submitted for 1 runs" in lines, so
    progress = [ln for ln in lines if ln.startswith("[")]
    assert len(progress) == 1 and "FAILED, attempt 2 failed (status 0, but version other-build" \
        in progress[0], progress
    cid = dry_id("it2fnn-q", "0", "--episodes", "2")
    run = os.path.join(out, "small", "it2fnn-q", "noise0", cid, "seed1")
    assert sorted(os.listdir(run)) == ["result.other-version.json", "run.log"], os.listdir(run)
    with open(os.path.join(run, "run.log")) as f:
        log = f.read()
    assert log.count("sweep: ray attempt") == 2 and log.count("version other-build") == 4, log
    with open(os.path.join(out, "summary.csv")) as f:
        assert len(f.read().splitlines()) == 1, "a run of another build in the summary"


def test_sweep_refuses_an_address_without_the_ray_engine():
    rc, so, se = tool("sweep", *RAY_ARGS, "--address", "127.0.0.1:6379",
                      "--out", os.path.join(TMP, "no-engine"))
    assert rc == 2 and "--address needs --engine ray" in se, (rc, se)
    assert not os.path.exists(os.path.join(TMP, "no-engine"))


# ------------------------------------------------------------- the run

@pytest.fixture(scope="session", autouse=True)
def _suite(request):
    """Starts the Ray sweeps (ray_once), then the cluster of the --address
    case (ray_head), in the background when a Ray case is chosen: Ray's
    start is mostly waiting, so it overlaps the other cases instead of
    adding to them, and the two Ray starts do not overlap each other. A
    failure there is the case's to report (it runs ray_once again). After
    the suite: the cluster stopped, the suite's files removed."""
    if any("ray_engine" in item.name for item in request.session.items):
        def run():
            try:
                ray_once()
            except Exception:  # noqa: BLE001 - reported by the case
                pass
            try:
                ray_head()
            except AssertionError:   # the cases were done first
                pass
        threading.Thread(target=run, daemon=True).start()
    yield
    stop_ray_head(last=True)
    shutil.rmtree(TMP, ignore_errors=True)
