"""The sample UART messages tests/mcu/proto_vectors.c prints, as the two
Python suites of the UART (test_uart.py, test_proto.py) read them, and
their one comparison: floats as float32 bits, so -0.0 differs from 0.0."""
import struct
import subprocess

_READ = {}     # program -> [(name, wire bytes, {field: value})], read once


def value(text):
    """An integer, a C99 %a float, or a comma-separated list of them."""
    if "," in text:
        return [value(t) for t in text.split(",")]
    try:
        return int(text)
    except ValueError:
        return float.fromhex(text)


def read(program):
    """[(name, wire bytes, {field: value})] in the order printed."""
    if program not in _READ:
        p = subprocess.run([program], capture_output=True, text=True, timeout=30)
        assert p.returncode == 0, "%s exited %d: %s" % (program, p.returncode, p.stderr)
        rows = []
        for line in p.stdout.splitlines():
            name, wire, *fields = line.split(" ")
            rows.append((name, bytes.fromhex(wire),
                         {k: value(v) for k, v in (f.split("=", 1) for f in fields)}))
        _READ[program] = rows
    return _READ[program]


def bits(x):
    return struct.pack("<f", x)


def same(what, got, want, mine="Python"):
    """got (mine's) equals want (the C side's), element by element."""
    if isinstance(want, (list, tuple)):
        assert isinstance(got, (list, tuple)) and len(got) == len(want), \
            "%s: %s has %r, C %r" % (what, mine, got, want)
        for i, (g, w) in enumerate(zip(got, want)):
            same("%s[%d]" % (what, i), g, w, mine)
        return
    if isinstance(want, float):
        ok = isinstance(got, float) and bits(got) == bits(want)
    else:
        ok = got == want and not isinstance(got, float)
    assert ok, "%s: %s has %r, C %r" % (what, mine, got, want)
