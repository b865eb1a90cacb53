#!/usr/bin/env python3
"""Checks of `build/host/it2nav km` (docs/km.md, "Command line").

Every interval is compared with an exact reference computed here in double
from the float32 values the command parses: the minimum and maximum over the
n + 1 switch configurations of each end of the rules in ascending c, which
is the exact interval by the Karnik-Mendel switch point theorem (any n, no
2^n brute force). Tolerance: |y - ref| <= 1e-5 * max(|ref|, max |c_i|).
Also the error lines, blank lines and exit statuses. Python 3 stdlib only.
Prints one line per check; exits 1 if any failed.
"""
import math
import os
import random
import re
import struct
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("IT2NAV_BIN", os.path.join(ROOT, "build", "host", "it2nav"))
ALGOS = ("km", "ekm", "eiasc")
TOL = 1e-5


def km_max_rules():
    with open(os.path.join(ROOT, "firmware", "it2_config.h")) as f:
        m = re.search(r"#define KM_MAX_RULES (\d+)", f.read())
    return int(m.group(1))


MAX_N = km_max_rules()
failures = []
checks = [0]


def check(name, ok, detail=""):
    checks[0] += 1
    print("%s %s%s" % ("ok  " if ok else "FAIL", name, "" if ok else ": " + detail))
    if not ok:
        failures.append(name)


def run(args, stdin):
    p = subprocess.run([BIN] + args, input=stdin.encode(), capture_output=True, timeout=60)
    return p.returncode, p.stdout.decode(), p.stderr.decode()


def f32(x):
    return struct.unpack("f", struct.pack("f", x))[0]


def text(x):
    """A float32 value printed so that strtod then (float) gives it back."""
    return "%.9g" % x


def reference(c, lo, hi):
    """Exact [y_l, y_r] in double; None when no rule fires."""
    order = sorted(range(len(c)), key=lambda i: (c[i], i))
    cs = [c[i] for i in order]
    ls = [lo[i] for i in order]
    hs = [hi[i] for i in order]
    n = len(c)
    ends = []
    for first, rest in ((hs, ls), (ls, hs)):
        # prefix sums of the first k rules at `first`, suffix sums at `rest`
        pa = [0.0] * (n + 1)
        pb = [0.0] * (n + 1)
        for k in range(n):
            pa[k + 1] = pa[k] + first[k] * cs[k]
            pb[k + 1] = pb[k] + first[k]
        sa = [0.0] * (n + 1)
        sb = [0.0] * (n + 1)
        for k in range(n - 1, -1, -1):
            sa[k] = sa[k + 1] + rest[k] * cs[k]
            sb[k] = sb[k + 1] + rest[k]
        ys = [(pa[k] + sa[k]) / (pb[k] + sb[k]) for k in range(n + 1) if pb[k] + sb[k] > 0]
        ends.append(ys)
    if not ends[0]:
        return None
    return min(ends[0]), max(ends[1])


def random_case(rng, n):
    scale = 10 ** rng.uniform(-2, 2)
    ties = rng.random() < 0.25
    c, lo, hi = [], [], []
    for _ in range(n):
        if ties and rng.random() < 0.75:
            c.append(f32(scale * rng.choice((-1.0, 0.0, 1.0))))
        else:
            c.append(f32(scale * rng.uniform(-1, 1)))
        kind = rng.randrange(8)
        h = rng.random()
        if kind == 0:
            l = h = 0.0
        elif kind == 1:
            h = 1e-7 * (0.5 + rng.random())
            l = h * rng.random()
        elif kind == 2:
            l = h
        elif kind == 3:
            l = 0.0
        else:
            l = h * rng.random()
        hi.append(f32(h))
        lo.append(f32(min(f32(l), f32(h))))
    if not any(h > 0 for h in hi):
        hi[0] = 0.75
    return c, lo, hi


def case_line(c, lo, hi):
    return " ".join([str(len(c))] + [text(x) for x in c + lo + hi])


def close(y, ref, c):
    scale = max(abs(ref), max(abs(x) for x in c))
    return abs(y - ref) <= TOL * scale if scale > 0 else y == ref


def check_cases(name, algo, cases):
    stdin = "".join(case_line(*k) + "\n" for k in cases)
    rc, out, err = run(["km", "--algo", algo], stdin)
    lines = out.splitlines()
    ok = rc == 0 and err == "" and len(lines) == len(cases)
    detail = "rc=%d, %d lines for %d cases, stderr %r" % (rc, len(lines), len(cases), err[:200])
    if ok:
        for k, line in zip(cases, lines):
            yl, yr = (float(t) for t in line.split())
            ref = reference(*k)
            if not (close(yl, ref[0], k[0]) and close(yr, ref[1], k[0]) and yl <= yr):
                ok = False
                detail = "got %r, want [%.17g, %.17g] for %s" % (line, ref[0], ref[1], case_line(*k)[:300])
                break
    check(name, ok, detail)


def test_intervals():
    rng = random.Random(1)
    small = [random_case(rng, rng.randint(1, 12)) for _ in range(400)]
    mid = [random_case(rng, 81) for _ in range(40)]
    big = [random_case(rng, MAX_N) for _ in range(6)]
    for algo in ALGOS:
        check_cases("%s matches the exact reference on 400 random cases, N 1..12" % algo, algo, small)
        check_cases("%s matches the exact reference on 40 random cases, N 81" % algo, algo, mid)
        check_cases("%s matches the exact reference on 6 random cases, N %d" % (algo, MAX_N), algo, big)


def scaled(case, sc, sf):
    c, lo, hi = case
    return ([f32(x * sc) for x in c], [f32(x * sf) for x in lo], [f32(x * sf) for x in hi])


def test_extreme_magnitudes():
    """Consequents and firings near the ends of the float range: the sums
    would overflow or go subnormal unless the command rescales them."""
    rng = random.Random(3)
    cases = []
    while len(cases) < 300:
        sc = 10 ** rng.choice((-36, -30, 30, 36))
        sf = 10 ** rng.choice((-30, -20, 0, 20, 36))
        k = scaled(random_case(rng, rng.choice((1, 2, 5, 12, 81))), sc, sf)
        if any(h > 0 for h in k[2]):
            cases.append(k)
    for algo in ALGOS:
        check_cases("%s matches the reference with |c| and firings near 1e36 and 1e-36" % algo, algo, cases)
    rc, out, err = run(["km"], "2 3e38 -3e38 1 1 1 1\n2 3e38 3e38 1 1 1 1\n")
    want = "0 0\n%.9g %.9g\n" % (f32(3e38), f32(3e38))
    check("consequents at 3e38 do not overflow", rc == 0 and out == want, "rc=%d out=%r err=%r" % (rc, out, err))


def test_default_algo_and_format():
    rc, out, err = run(["km"], "1 0.1 0.5 1\n")
    want = "%.9g %.9g\n" % (f32(0.1), f32(0.1))
    check("default algorithm prints y_l y_r with %.9g", rc == 0 and out == want and err == "",
          "rc=%d out=%r want %r" % (rc, out, want))
    rc, out, err = run(["km", "--algo=ekm"], "2 1 3 1 1 1 1")
    check("--algo=NAME works and a last line without newline is read",
          rc == 0 and out == "2 2\n", "rc=%d out=%r" % (rc, out))
    rc, out, err = run(["km"], "2 1 3 0 0 1 1\r\n")
    check("a CRLF line ending is white space", rc == 0 and out == "1 3\n", "rc=%d out=%r" % (rc, out))


def test_empty_and_blank():
    rc, out, err = run(["km"], "")
    check("empty input prints nothing and exits 0", rc == 0 and out == "" and err == "",
          "rc=%d out=%r err=%r" % (rc, out, err))
    rc, out, err = run(["km"], "\n   \n\t\n")
    check("blank lines only print nothing and exit 0", rc == 0 and out == "" and err == "",
          "rc=%d out=%r err=%r" % (rc, out, err))
    rc, out, err = run(["km"], "1 2 1 1\n\n  \n1 x 1 1\n1 5 0 1\n")
    check("blank lines are skipped but counted for line numbers",
          rc == 1 and out == "2 2\nerror\n5 5\n" and err.startswith("error: line 4: "),
          "rc=%d out=%r err=%r" % (rc, out, err))


BAD_LINES = [
    ("too few numbers", "2 1 2 0.5 0.5 1"),
    ("too many numbers", "1 1 0.5 1 7"),
    ("a non-number", "2 1 two 0.5 0.5 1 1"),
    ("nan", "1 nan 0.5 1"),
    ("inf", "1 1 0.5 inf"),
    ("a value beyond float", "1 1e39 0.5 1"),
    ("N = 0", "0"),
    ("N above KM_MAX_RULES", "%d 1 1 1" % (MAX_N + 1)),
    ("a negative N", "-1 1 1 1"),
    ("a non-integer N", "1.5 1 1 1"),
    ("lo > hi", "2 1 2 0.5 0.9 1 0.8"),
    ("a negative lo", "2 1 2 -0.1 0.5 1 1"),
    ("a negative hi", "1 1 0 -1"),
    ("every hi zero", "3 1 2 3 0 0 0 0 0 0"),
    ("trailing garbage", "1 1 0.5 1 x"),
    ("garbage glued to a number", "1 1 0.5 1x"),
]


def test_bad_lines():
    for what, bad in BAD_LINES:
        stdin = "1 4 1 1\n" + bad + "\n2 1 3 1 1 1 1\n"
        rc, out, err = run(["km"], stdin)
        ok = rc == 1 and out == "4 4\nerror\n2 2\n" and re.fullmatch(r"error: line 2: .+\n", err)
        check("%s is an error line; the rest is still processed; exit 1" % what, bool(ok),
              "rc=%d out=%r err=%r" % (rc, out, err))
    rc, out, err = run(["km"], "".join(b + "\n" for _, b in BAD_LINES))
    n = len(BAD_LINES)
    want_err = ["error: line %d: " % (i + 1) for i in range(n)]
    got_err = err.splitlines()
    check("every bad line gets its own error and line number",
          rc == 1 and out == "error\n" * n and len(got_err) == n
          and all(g.startswith(w) for g, w in zip(got_err, want_err)),
          "rc=%d out=%r err=%r" % (rc, out, err))


def test_long_line():
    rng = random.Random(2)
    c, lo, hi = random_case(rng, MAX_N)
    line = " ".join([str(MAX_N)] + ["%.17g" % x for x in c + lo + hi])
    rc, out, err = run(["km"], line + "\n")
    ref = reference(c, lo, hi)
    ok = rc == 0 and len(out.split()) == 2
    if ok:
        yl, yr = (float(t) for t in out.split())
        ok = close(yl, ref[0], c) and close(yr, ref[1], c)
    check("a line of %d rules at 17 digits (%d bytes) is read whole" % (MAX_N, len(line)), ok,
          "rc=%d out=%r err=%r" % (rc, out[:100], err[:200]))


def test_usage():
    for args, what in ((["km", "--bogus"], "an unknown option"),
                       (["km", "--algo", "fast"], "an unknown algorithm"),
                       (["km", "--algo"], "--algo without a value"),
                       (["km", "extra"], "a positional argument")):
        rc, out, err = run(args, "1 1 1 1\n")
        check("%s prints usage on stderr and exits 2" % what,
              rc == 2 and out == "" and "usage: it2nav km" in err, "rc=%d out=%r err=%r" % (rc, out, err))
    rc, out, err = run(["km", "--help"], "")
    check("km --help prints usage on stdout and exits 0",
          rc == 0 and "usage: it2nav km" in out, "rc=%d" % rc)
    rc, out, err = run(["nosuch"], "")
    check("an unknown command exits 2", rc == 2 and "usage: it2nav" in err, "rc=%d err=%r" % (rc, err))
    rc, out, err = run([], "")
    check("no command exits 2", rc == 2 and "usage: it2nav" in err, "rc=%d err=%r" % (rc, err))


def main():
    if not os.access(BIN, os.X_OK):
        print("error: %s: not built (make host)" % BIN, file=sys.stderr)
        return 1
    test_intervals()
    test_extreme_magnitudes()
    test_default_algo_and_format()
    test_empty_and_blank()
    test_bad_lines()
    test_long_line()
    test_usage()
    print("%d checks, %d failed" % (checks[0], len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
