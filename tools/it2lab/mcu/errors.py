"""The firmware's error codes, read at import from firmware/it2_err.h (its
`enum it2_err`): Python keeps no copy of the values.

  CODES              name -> value ("IT2_E_IO" -> -5, "IT2_OK" -> 0)
  NAMES              value -> name
  COMMENTS           name -> the header's comment on it
  name(value)        the code's name, or "IT2_E_?" for a value it2_err.h lacks
  REFUSED            name -> why a refused parameter upload failed, as a
                     person reads it (the PIL bridge's words; every name
                     is checked against CODES at import)
  why_refused(value) (why, name) of a refusal's code

parse(path) reads another header; ErrHeaderError names the file and line.
"""
import os
import re

IT2_ERR_H = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                          "..", "..", "..", "firmware", "it2_err.h"))

_MEMBER = re.compile(r"\s*(IT2_[A-Z0-9_]+)\s*=\s*(-?[0-9]+)\s*,?\s*(?:/\*\s*(.*?)\s*\*/)?\s*$")


class ErrHeaderError(RuntimeError):
    """it2_err.h is missing, or its enum is not what this reads."""


def parse(path=IT2_ERR_H):
    """({name: value}, {name: comment}) of `enum it2_err` in the header."""
    def fail(line_no, msg):
        raise ErrHeaderError("%s:%d: enum it2_err: %s (tools/it2lab/mcu/errors.py reads it)"
                             % (path, line_no, msg))

    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
    except OSError as e:
        raise ErrHeaderError("%s: cannot read: %s" % (path, e.strerror)) from None
    starts = [i for i, s in enumerate(lines) if re.match(r"\s*enum\s+it2_err\s*\{", s)]
    if len(starts) != 1:
        fail(0, "%d of them, not one" % len(starts))
    codes, comments = {}, {}
    for i in range(starts[0] + 1, len(lines)):
        s = lines[i]
        if re.match(r"\s*\}\s*;", s):
            break
        if not s.strip():
            continue
        m = _MEMBER.match(s)
        if not m:
            fail(i + 1, "not `IT2_NAME = VALUE, /* comment */`: %r" % s.strip())
        name, value = m.group(1), int(m.group(2))
        if name in codes:
            fail(i + 1, "%s twice" % name)
        if value in codes.values():
            fail(i + 1, "%s has the value %d of another" % (name, value))
        codes[name], comments[name] = value, m.group(3) or ""
    else:
        fail(starts[0] + 1, "no end")
    if codes.get("IT2_OK") != 0:
        fail(starts[0] + 1, "no IT2_OK = 0")
    return codes, comments


CODES, COMMENTS = parse()
NAMES = {v: k for k, v in CODES.items()}

REFUSED = {
    "IT2_E_IO": "the flash failed",
    "IT2_E_NOMEM": "larger than a flash slot",
    "IT2_E_INVAL": "its pieces came out of order",
    "IT2_E_NODATA": "no whole copy reached the flash",
    "IT2_E_VERSION": "another network or layout version",
    "IT2_E_CORRUPT": "damaged: its CRC or header does not check",
}
_unknown = sorted(set(REFUSED) - set(CODES))
if _unknown:
    raise ErrHeaderError("%s: REFUSED explains %s, which %s lacks"
                         % (__file__, ", ".join(_unknown), IT2_ERR_H))


def name(value):
    return NAMES.get(value, "IT2_E_?")


def why_refused(value):
    """(why, name) of the code a refused upload ended with."""
    n = name(value)
    return REFUSED.get(n, "error"), n
