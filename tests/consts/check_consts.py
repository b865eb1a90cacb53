"""One source of truth: every consumer of the robot's constants against
hal.h's robot block, as it2lab.common.robot reads it.

  pytest tests/consts/check_consts.py --fw FW_PROBE --sim SIM_PROBE [-k WORDS]

FW_PROBE (tests/consts/fw_consts.c) prints what the firmware sees, compiled
as the firmware is; SIM_PROBE (tests/consts/sim_consts.cpp) what the
simulator sees, compiled with its headers and linked with its objects. The
Python consumers (it2lab.common.geometry, it2lab.study, it2lab.viz,
it2 mcu bridge, tests/sil/silkit.py) are imported and compared. Exact
equality throughout: the probes print doubles with 17 digits, floats in %a hex.
Needs the venv (it2lab, lcm and the generated types: silkit and the
bridge import them).
"""
import importlib.util
import math
import os
import re
import struct
import subprocess
import tempfile

from it2lab.common import geometry, robot

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ARGS = {}  # REQUIRED's values (tests/conftest.py)
REQUIRED = {"fw": "--fw FW_PROBE", "sim": "--sim SIM_PROBE"}
PROBES = {}


def f32(x):
    """x rounded to float32, as the firmware's (float) conversion does."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def probe(which):
    """{name: text} of what probe `which` prints, run once."""
    if which not in PROBES:
        path = ARGS[which]
        p = subprocess.run([path], capture_output=True, text=True, timeout=30)
        assert p.returncode == 0, "%s exited %d: %s" % (path, p.returncode, p.stderr)
        out = {}
        for line in p.stdout.splitlines():
            name, value = line.rsplit(" ", 1)
            assert name not in out, "%s prints %s twice" % (path, name)
            out[name] = value
        PROBES[which] = out
    return PROBES[which]


def same(what, got, want):
    assert type(got) is type(want) and got == want, \
        "%s is %r, hal.h's robot block (tools/it2lab/common/robot.py) says %r" % (what, got, want)


# --- the one definition itself -------------------------------------------

def test_the_robot_block_of_hal_h_holds_every_constant_once():
    same("the names of the block", sorted(robot.VALUES), sorted(robot.FIELDS))
    for name, kind in robot.FIELDS.items():
        same("HAL_%s's type" % name, type(robot.VALUES[name]), kind)
    same("beams in the three sectors", 3 * robot.BEAMS_PER_SECTOR, robot.BEAMS)
    same("the rightmost beam", robot.beam_angle(0), -robot.BEAM_FAN_DEG / 2 * math.pi / 180)


def parse_block(body):
    """robot.parse of a copy of hal.h whose robot block is replaced by body
    (lines between the markers): the values, or the HalBlockError text."""
    with open(robot.HAL_H) as f:
        text = f.read()
    b = text.index("\n", text.index(robot.BEGIN))
    e = text.rindex("\n", 0, text.index(robot.END))
    head = text[:b + 1]
    lines = head.count("\n")
    with tempfile.NamedTemporaryFile("w", suffix=".h", delete=False) as f:
        f.write(head + body + text[e:])
        path = f.name
    try:
        return robot.parse(path), path, lines
    except robot.HalBlockError as err:
        return str(err), path, lines
    finally:
        os.unlink(path)


def current_block():
    with open(robot.HAL_H) as f:
        text = f.read()
    b = text.index("\n", text.index(robot.BEGIN))
    e = text.rindex("\n", 0, text.index(robot.END))
    return text[b + 1:e]


def test_the_parser_reads_an_unchanged_block_as_the_module_does():
    got, _, _ = parse_block(current_block())
    same("the block reparsed", got, robot.VALUES)


def test_the_parser_refuses_anything_unexpected_naming_the_file_and_line():
    block = current_block()
    lines = block.split("\n")
    at = next(i for i, s in enumerate(lines) if s.startswith("#define HAL_ROBOT_RADIUS_M"))
    bad = {
        "a suffixed literal": "#define HAL_ROBOT_RADIUS_M 0.2f",
        "an expression": "#define HAL_ROBOT_RADIUS_M (0.1 + 0.1)",
        "an exponent": "#define HAL_ROBOT_RADIUS_M 2e-1",
        "a statement": "int robot_radius = 2;",
        "an unknown name": "#define HAL_ROBOT_MASS_KG 3.0",
        "a conditional": "#ifndef HAL_ROBOT_RADIUS_M",
    }
    for what, line in bad.items():
        body = "\n".join(lines[:at] + [line] + lines[at + 1:])
        err, path, first = parse_block(body)
        assert isinstance(err, str), "%s was accepted: %r" % (what, line)
        want = "%s:%d:" % (path, first + at + 1)
        assert want in err, "%s: the error does not name %s: %s" % (what, want, err)
    err, path, first = parse_block("\n".join(lines[:at] + lines[at + 1:]))
    assert isinstance(err, str) and "missing HAL_ROBOT_RADIUS_M" in err and path in err, err
    err, path, first = parse_block("\n".join(lines[:at + 1] + lines[at:]))
    assert isinstance(err, str) and "%s:%d:" % (path, first + at + 2) in err and "twice" in err, err
    beams = next(i for i, s in enumerate(lines) if s.startswith("#define HAL_BEAMS "))
    body = "\n".join(lines[:beams] + ["#define HAL_BEAMS 15.0"] + lines[beams + 1:])
    err, path, first = parse_block(body)
    assert isinstance(err, str) and "integer" in err and "%s:%d:" % (path, first + beams + 1) in err, err
    missing = os.path.join(tempfile.gettempdir(), "it2-no-such-hal.h")
    try:
        robot.parse(missing)
        raise AssertionError("a missing file was accepted")
    except robot.HalBlockError as e:
        assert missing in str(e), str(e)


# --- C and C++ ------------------------------------------------------------

def test_the_firmware_sees_the_robot_block():
    fw = probe("fw")
    for name, want in robot.VALUES.items():
        got = fw.pop("HAL_" + name)
        same("the firmware's HAL_" + name, type(want)(got), want)
    same("the firmware's IT2_DT_S (float)", float.fromhex(fw.pop("IT2_DT_S")), f32(robot.DT_S))
    same("the firmware's IT2_WHEEL_BASE_M (float)", float.fromhex(fw.pop("IT2_WHEEL_BASE_M")),
         f32(robot.WHEEL_BASE_M))
    same("the firmware's IT2_N_OUT", int(fw.pop("IT2_N_OUT")), robot.ACTIONS)
    same("the firmware's IT2_ACTION_DEG entries", int(fw.pop("IT2_ACTION_DEG_COUNT")), robot.ACTIONS)
    same("ranges_m of struct hal_frame", int(fw.pop("HAL_FRAME_RANGES")), robot.BEAMS)
    same("q of struct hal_command", int(fw.pop("HAL_COMMAND_Q")), robot.ACTIONS)
    assert not fw, "the firmware probe prints names this test does not check: %s" % sorted(fw)


def test_the_simulator_sees_the_robot_block():
    sim = dict(probe("sim"))
    same("it2sim's Robot::kRadius", float(sim.pop("Robot::kRadius")), robot.ROBOT_RADIUS_M)
    same("it2sim's Robot::kWheelBase", float(sim.pop("Robot::kWheelBase")), robot.WHEEL_BASE_M)
    same("it2sim's RangeSensor::kRange", float(sim.pop("RangeSensor::kRange")), robot.RANGE_MAX_M)
    same("it2sim's RangeSensor::kBeams", int(sim.pop("RangeSensor::kBeams")), robot.BEAMS)
    for i in range(robot.BEAMS):
        same("it2sim's RangeSensor::beam_angle(%d)" % i,
             float(sim.pop("RangeSensor::beam_angle(%d)" % i)), robot.beam_angle(i))
    same("it2sim's Simulation::kDt", float(sim.pop("Simulation::kDt")), robot.DT_S)
    same("it2sim's Simulation::kGoalRadius", float(sim.pop("Simulation::kGoalRadius")),
         robot.GOAL_RADIUS_M)
    same("it2sim's Simulation::kDtMicros", int(sim.pop("Simulation::kDtMicros")),
         int(round(robot.DT_S * 1e6)))
    assert not sim, "the simulator probe prints names this test does not check: %s" % sorted(sim)


# --- Python ---------------------------------------------------------------

def same_beams(what, fn):
    for i in range(robot.BEAMS):
        same("%s(%d)" % (what, i), fn(i), robot.beam_angle(i))


def test_the_geometry_module_uses_the_robot_block():
    same("geometry.ROBOT_RADIUS", geometry.ROBOT_RADIUS, robot.ROBOT_RADIUS_M)
    same("geometry.GOAL_RADIUS", geometry.GOAL_RADIUS, robot.GOAL_RADIUS_M)
    same("geometry.BEAMS", geometry.BEAMS, robot.BEAMS)
    same("geometry.RANGE_MAX", geometry.RANGE_MAX, robot.RANGE_MAX_M)
    same_beams("geometry.beam_angle", geometry.beam_angle)
    same("geometry.origin_offset('surface')", geometry.origin_offset("surface"), robot.ROBOT_RADIUS_M)
    same("geometry.origin_offset('centre')", geometry.origin_offset("centre"), 0.0)
    ends = list(geometry.beam_ends(0.0, 0.0, 0.0, [1.0] * robot.BEAMS))
    same("beams drawn", len(ends), robot.BEAMS)
    same("the front beam's end from the centre (default origin)",
         ends[robot.BEAMS // 2][0], 1.0)


def test_the_paper_tools_use_the_robot_block():
    from it2lab.study import planner, sweep
    same("geometry.ROBOT_RADIUS", geometry.ROBOT_RADIUS, robot.ROBOT_RADIUS_M)
    same("geometry.GOAL_RADIUS", geometry.GOAL_RADIUS, robot.GOAL_RADIUS_M)
    assert sweep.geometry is geometry and planner.Polygon is geometry.Polygon, \
        "a study module keeps a geometry of its own instead of it2lab.common.geometry"
    defaults = planner.plan.__defaults__
    same("planner.plan's default radii", defaults, (robot.ROBOT_RADIUS_M, robot.GOAL_RADIUS_M))


def test_the_viewers_use_the_robot_block():
    from it2lab.viz import world
    same("viz.world.RADIUS", world.RADIUS, robot.ROBOT_RADIUS_M)
    same("viz.world.GOAL_RADIUS", world.GOAL_RADIUS, robot.GOAL_RADIUS_M)
    same("viz.world.BEAMS", world.BEAMS, robot.BEAMS)
    same("viz.world.RANGE_MAX", world.RANGE_MAX, robot.RANGE_MAX_M)
    same_beams("viz.world.beam_angle", world.beam_angle)
    assert world.beam_ends is geometry.beam_ends and world.box_corners is geometry.box_corners, \
        "tools/it2lab/viz/world.py keeps its own beam or box geometry"


def test_the_sil_kit_uses_the_robot_block():
    spec = importlib.util.spec_from_file_location("silkit", os.path.join(ROOT, "tests", "sil",
                                                                         "silkit.py"))
    silkit = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(silkit)
    same("silkit.RADIUS", silkit.RADIUS, robot.ROBOT_RADIUS_M)
    same("silkit.WHEEL_BASE", silkit.WHEEL_BASE, robot.WHEEL_BASE_M)
    same("silkit.DT", silkit.DT, robot.DT_S)
    same("silkit.RANGE", silkit.RANGE, robot.RANGE_MAX_M)
    same("silkit.BEAMS", silkit.BEAMS, robot.BEAMS)
    same("silkit.GOAL_RADIUS", silkit.GOAL_RADIUS, robot.GOAL_RADIUS_M)
    same_beams("silkit.beam_angle", silkit.beam_angle)
    same("silkit.solvable's default goal radius", silkit.solvable.__defaults__[1],
         robot.GOAL_RADIUS_M)
    left, right = silkit.wheels(0.0, 1.0)
    same("silkit.wheels' track", right - left, robot.WHEEL_BASE_M)


def test_the_pil_bridge_frames_carry_the_robot_blocks_beams_and_actions():
    bridge = importlib.import_module("it2lab.mcu.bridge")
    same("the bridge's FRAME payload bytes", bridge.FRAME_FMT.size, 8 + 3 * 4 + 4 * robot.BEAMS + 3 * 4 + 5)
    same("the bridge's COMMAND payload bytes", bridge.COMMAND_FMT.size,
         8 + 4 + 2 * 4 + 4 + 4 * robot.ACTIONS + 4 + 4)


def test_the_lcm_types_carry_the_robot_blocks_beams_and_actions():
    # hal/lcmtypes/*.lcm cannot include hal.h: their array sizes are checked here
    from it2nav import motor_command_t, sensor_frame_t
    same("sensor_frame_t.N_RANGES", sensor_frame_t.N_RANGES, robot.BEAMS)
    same("ranges_m of a new sensor_frame_t", len(sensor_frame_t().ranges_m), robot.BEAMS)
    same("q of a new motor_command_t", len(motor_command_t().q), robot.ACTIONS)


COPY = re.compile(r"^\s*((ROBOT_)?RADIUS(_M)?|GOAL_RADIUS(_M)?|(N_)?BEAMS|RANGE(_MAX)?(_M)?|"
                  r"DT(_S)?|WHEEL_BASE(_M)?|(N_)?ACTIONS|BEAM_FAN(_DEG)?|R|RHO)\b"
                  r"(\s*,\s*\w+)*\s*=\s*[-+(]?[0-9.]")


def python_sources():
    for top in ("tools", "tests"):
        for d, _, files in os.walk(os.path.join(ROOT, top)):
            if os.path.join(ROOT, "tests", "consts") == d:
                continue
            for name in files:
                path = os.path.join(d, name)
                if name.endswith(".py"):
                    yield path
                elif "." not in name and os.access(path, os.X_OK):
                    with open(path, "rb") as f:
                        if b"python" in f.readline():
                            yield path


def test_no_python_source_keeps_a_copy_of_a_robot_constant():
    found = []
    for path in python_sources():
        with open(path, encoding="utf-8", errors="replace") as f:
            for n, line in enumerate(f, 1):
                if COPY.match(line):
                    found.append("%s:%d: %s" % (os.path.relpath(path, ROOT), n, line.strip()))
    assert not found, "copies of hal.h's robot constants (import it2lab.common.robot):\n  " + \
        "\n  ".join(found)
