"""The robot and its world, read from the one definition: the robot block
of hal/include/hal.h (between `---- The robot and its world: the one
definition ----` and `---- end of the robot block ----`), which the
firmware and the simulator compile. Python keeps no copy of these numbers.

The block is parsed strictly at import: every line in it is a
`#define HAL_<NAME> <plain decimal>` (with an optional one-line comment), a
comment, or blank; every name below appears exactly once. Anything else
raises HalBlockError naming the file and the line.

  BEAMS, BEAMS_PER_SECTOR, ACTIONS       ints
  BEAM_FAN_DEG, RANGE_MAX_M, ROBOT_RADIUS_M, WHEEL_BASE_M, DT_S,
  GOAL_RADIUS_M                          floats (metres, seconds, degrees)
  beam_angle(i)                          beam i from the heading, radians
"""
import math
import os
import re

from . import paths

HAL_H = os.path.join(paths.ROOT, "hal", "include", "hal.h")
BEGIN = "---- The robot and its world: the one definition ----"
END = "---- end of the robot block ----"

# name in hal.h (after HAL_) -> Python type
FIELDS = {
    "BEAMS": int,
    "BEAMS_PER_SECTOR": int,
    "BEAM_FAN_DEG": float,
    "RANGE_MAX_M": float,
    "ROBOT_RADIUS_M": float,
    "WHEEL_BASE_M": float,
    "DT_S": float,
    "GOAL_RADIUS_M": float,
    "ACTIONS": int,
}

_DEFINE = re.compile(r"#\s*define\s+HAL_(\w+)\s+(\S+)\s*(/\*.*\*/)?\s*$")
_INT = re.compile(r"[0-9]+$")
_DECIMAL = re.compile(r"[0-9]+(\.[0-9]+)?$")


class HalBlockError(RuntimeError):
    """The robot block of hal.h is missing or not what this parser reads."""


def parse(path=HAL_H):
    """{NAME: value} of the robot block of the header at path."""
    def fail(line_no, msg):
        where = "%s:%d" % (path, line_no) if line_no else path
        raise HalBlockError("%s: robot block: %s (tools/it2lab/common/robot.py reads it)" % (where, msg))

    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
    except OSError as e:
        fail(0, "cannot read: %s" % e.strerror)
    begins = [i for i, s in enumerate(lines) if BEGIN in s]
    ends = [i for i, s in enumerate(lines) if END in s]
    if len(begins) != 1 or len(ends) != 1:
        extra = begins[1:] + ends[1:]
        fail(extra[0] + 1 if extra else 0,
             "need exactly one %r and one %r line, found %d and %d"
             % (BEGIN, END, len(begins), len(ends)))
    b, e = begins[0], ends[0]
    if e <= b:
        fail(e + 1, "the end marker comes before the begin marker (line %d)" % (b + 1))
    if not lines[b].strip().startswith("/*"):
        fail(b + 1, "the begin marker must open a comment: %r" % lines[b].strip())
    if lines[e].strip() != "/* %s */" % END:
        fail(e + 1, "the end marker must be a line of its own: /* %s */" % END)

    values = {}
    in_comment = "*/" not in lines[b]
    for i in range(b + 1, e):
        s = lines[i].strip()
        if in_comment:
            in_comment = "*/" not in s
            if "*/" in s and s.split("*/", 1)[1].strip():
                fail(i + 1, "text after the end of a comment: %r" % s)
            continue
        if not s:
            continue
        if s.startswith("/*"):
            in_comment = "*/" not in s
            if not in_comment and not s.endswith("*/"):
                fail(i + 1, "text after the end of a comment: %r" % s)
            continue
        m = _DEFINE.match(s)
        if not m:
            fail(i + 1, "not `#define HAL_<NAME> <plain decimal>`: %r" % s)
        name, literal = m.group(1), m.group(2)
        if name not in FIELDS:
            fail(i + 1, "unknown name HAL_%s (known: %s)" % (name, ", ".join(FIELDS)))
        if name in values:
            fail(i + 1, "HAL_%s defined twice" % name)
        kind = FIELDS[name]
        if not (_INT if kind is int else _DECIMAL).match(literal):
            fail(i + 1, "HAL_%s is %r: need a plain decimal %s" % (
                name, literal, "integer" if kind is int else "number"))
        values[name] = kind(literal)
    if in_comment:
        fail(e + 1, "a comment is still open at the end marker")
    missing = [n for n in FIELDS if n not in values]
    if missing:
        fail(e + 1, "missing %s" % ", ".join("HAL_" + n for n in missing))
    return values


VALUES = parse()

BEAMS = VALUES["BEAMS"]
BEAMS_PER_SECTOR = VALUES["BEAMS_PER_SECTOR"]
BEAM_FAN_DEG = VALUES["BEAM_FAN_DEG"]
RANGE_MAX_M = VALUES["RANGE_MAX_M"]
ROBOT_RADIUS_M = VALUES["ROBOT_RADIUS_M"]
WHEEL_BASE_M = VALUES["WHEEL_BASE_M"]
DT_S = VALUES["DT_S"]
GOAL_RADIUS_M = VALUES["GOAL_RADIUS_M"]
ACTIONS = VALUES["ACTIONS"]


def beam_angle(i):
    """Direction of beam i from the heading, radians: -FAN/2 (i = 0, the
    rightmost) to +FAN/2 (i = BEAMS - 1). The simulator's expression
    (RangeSensor::beam_angle), so the doubles are the same bits."""
    return (-0.5 * BEAM_FAN_DEG + i * BEAM_FAN_DEG / (BEAMS - 1)) * math.pi / 180.0
