"""The UART protocol's one definition (hal/mcu/proto/uart.msg) as the C
and the Python sides have it, and the firmware's error codes as Python
reads them.

  pytest tests/mcu/test_uart.py --vectors PROTO_VECTORS --cc CC [-k WORDS]

PROTO_VECTORS (tests/mcu/proto_vectors.c, built for the host) prints
sample messages as the firmware's code puts them on the wire, with the
value of every field. For each message of the schema, both ways: the
Python codec (tools/it2lab/mcu/uart.py) reads the C bytes back to those
values, and builds the same bytes from them. CC compiles what the schema
generates (scripts/uartgen.py) against the firmware's headers: a schema
and a struct that disagree must not build; and probes of it2_err.h, for
tools/it2lab/mcu/errors.py. Runs in any Python 3 with pytest, without
the venv (PYTHONPATH=tools).
"""
import os
import shlex
import subprocess
import sys
import tempfile

import protovectors  # beside this file

from it2lab.mcu import errors, uart  # PYTHONPATH=tools

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
ARGS = {}  # REQUIRED's values (tests/conftest.py)
REQUIRED = {"vectors": "--vectors PROTO_VECTORS", "cc": "--cc CC"}


def vectors():
    return protovectors.read(ARGS["vectors"])


same = protovectors.same


def c_values(msg, printed):
    """The printed fields as the codec takes them: the tail as bytes."""
    out = dict(printed)
    if msg.tail in out:
        t = out[msg.tail]
        out[msg.tail] = bytes(t if isinstance(t, list) else [t])
    return out


def check_message(msg):
    seen = [v for v in vectors() if v[1][2:3] == bytes([msg.id])]
    assert seen, "no sample %s from the C side: add one to tests/mcu/proto_vectors.c" % msg.name
    for name, wire, printed in seen:
        rx = uart.Receiver()
        got = rx.feed(wire)
        assert rx.corrupt == 0 and len(got) == 1, \
            "%s: the Python receiver takes %d frames, drops %d" % (name, len(got), rx.corrupt)
        kind, payload = got[0]
        want = c_values(msg, printed)
        names = [f.name for f in msg.fields] + ([msg.tail] if msg.tail else [])
        same("%s's fields (the schema's, as C prints them)" % name, sorted(want), sorted(names))
        fields = msg.unpack(payload)._asdict()
        for k in names:
            same("%s %s" % (name, k), fields[k], want[k])
        built = uart.frame(msg, msg.pack(want))
        assert built == wire, "%s: Python builds\n  %s\nthe firmware's code\n  %s" % (
            name, built.hex(), wire.hex())


def message_case(msg):
    def fn():
        check_message(msg)
    fn.__name__ = "test_%s_c_and_python_read_and_write_the_same_bytes" % msg.name.lower()
    return fn


# One case per message, under its own name (pytest collects the module's names).
for _m in uart.MESSAGES.values():
    _case = message_case(_m)
    globals()[_case.__name__] = _case


def test_the_python_receiver_reads_the_c_stream_byte_by_byte_in_order():
    v = vectors()
    stream = b"".join(w for _, w, _ in v)
    rx = uart.Receiver()
    got = []
    for i in range(len(stream)):
        got += rx.feed(stream[i:i + 1])
    assert rx.corrupt == 0, "%d frames dropped" % rx.corrupt
    same("frames read", [list(p) for _, p in got], [list(w[4:-4]) for _, w, _ in v])


def test_the_python_receiver_drops_a_frame_with_one_bit_flipped_and_reads_the_next():
    v = vectors()
    bad = bytearray(v[0][1])
    bad[6] ^= 0x04
    rx = uart.Receiver()
    got = rx.feed(bytes(bad) + v[1][1])
    same("frames dropped", rx.corrupt, 1)
    same("frames read", [list(p) for _, p in got], [list(v[1][1][4:-4])])


# ---- the C side of the schema, compiled ----

def cc(*args):
    return shlex.split(ARGS["cc"]) + list(args)


def generate(schema_text, out):
    """scripts/uartgen.py on schema_text; (returncode, stderr)."""
    path = os.path.join(out, "uart.msg")
    with open(path, "w") as f:
        f.write(schema_text)
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "uartgen.py"),
                        "--schema", path, "--out", out, "--root", ROOT],
                       capture_output=True, text=True, timeout=60,
                       env=dict(os.environ, PYTHONPATH=os.path.join(ROOT, "tools")))
    return p.returncode, p.stderr


def build(out):
    """Compile what generate() wrote as the firmware would: (returncode, stderr)."""
    p = subprocess.run(cc("-std=c99", "-Wall", "-Wextra", "-Werror", "-Wconversion",
                          "-I" + out, "-I" + os.path.join(ROOT, "firmware"),
                          "-I" + os.path.join(ROOT, "hal", "include"), "-fsyntax-only",
                          os.path.join(out, "mcu_uart.c")),
                       capture_output=True, text=True, timeout=60)
    return p.returncode, p.stderr


def schema_text():
    with open(uart.SCHEMA) as f:
        return f.read()


def changed(old, new):
    text = schema_text()
    assert text.count(old) == 1, "the schema has %r %d times" % (old, text.count(old))
    return text.replace(old, new)


def test_the_schema_as_it_is_generates_code_that_builds():
    with tempfile.TemporaryDirectory() as d:
        r, err = generate(schema_text(), d)
        assert r == 0, err
        r, err = build(d)
        assert r == 0, "the generated mcu_uart.c does not build:\n" + err


def refused(text, check):
    with tempfile.TemporaryDirectory() as d:
        r, err = generate(text, d)
        assert r == 0, err
        r, err = build(d)
        assert r != 0, "a schema that disagrees with the struct builds"
        assert check in err, "the build fails, but not naming %s:\n%s" % (check, err)


def test_a_field_out_of_the_structs_order_fails_the_build_naming_it():
    refused(changed("    i32 seq\n    i32 episode\n", "    i32 episode\n    i32 seq\n"),
            "hal_frame_episode_at_8")


def test_a_field_of_another_type_fails_the_build_naming_it():
    refused(changed("    f32 reward\n", "    i32 reward\n"), "hal_command_reward_is_int32_t")


def test_an_array_of_another_count_fails_the_build_naming_it():
    refused(changed("    f32 q[HAL_ACTIONS]\n", "    f32 q[4]\n"), "hal_command_q_is_16_bytes")


def test_a_field_the_struct_lacks_fails_the_build():
    refused(changed("    u8 done\n", "    u8 done\n    u8 extra\n"), "extra")


def test_a_schema_error_is_one_line_naming_the_file_and_line():
    text = changed("    u32 rx_max ", "    u24 rx_max ")
    line = text[:text.index("u24")].count("\n") + 1
    with tempfile.TemporaryDirectory() as d:
        r, err = generate(text, d)
        assert r != 0, "a schema with type u24 generates"
        lines = err.strip().split("\n")
        assert len(lines) == 1 and ("uart.msg:%d:" % line) in lines[0] and "u24" in lines[0], \
            "not one line naming uart.msg:%d and u24: %r" % (line, err)


def test_a_value_that_does_not_fit_its_field_is_refused_naming_it():
    try:
        uart.HELLO.pack(version=uart.VERSION, rx_max=-1)
    except uart.UartError as e:
        assert "HELLO" in str(e), str(e)
    else:
        raise AssertionError("HELLO packs rx_max -1 into a u32")
    try:
        uart.FRAME.pack(dict(uart.FRAME.unpack(bytes(uart.FRAME.size))._asdict(), ranges_m=[0.0]))
    except uart.UartError as e:
        assert "ranges_m" in str(e), str(e)
    else:
        raise AssertionError("FRAME packs one range for %d beams" % uart.FRAME.fields[4].count)


def test_a_payload_of_another_length_is_refused():
    for msg, n in ((uart.COMMAND, uart.COMMAND.size - 1), (uart.BYE, uart.BYE.size + 1),
                   (uart.PARAMS, uart.PARAMS.size + uart.PARAMS.tail_max + 1)):
        try:
            msg.unpack(bytes(n))
        except uart.UartError as e:
            assert msg.name in str(e), str(e)
        else:
            raise AssertionError("%s unpacks %d bytes" % (msg.name, n))


# ---- error codes ----

def probe(body, extra=()):
    """Output of a C program of body, built with the firmware's it2_err.h."""
    with tempfile.TemporaryDirectory() as d:
        src, exe = os.path.join(d, "probe.c"), os.path.join(d, "probe")
        with open(src, "w") as f:
            f.write('#include <stdio.h>\n#include <string.h>\n#include "it2_err.h"\n'
                    "int main(void)\n{\n%s\n    return 0;\n}\n" % body)
        p = subprocess.run(cc("-std=c99", "-Wall", "-Werror", "-I" + os.path.join(ROOT, "firmware"),
                              src, *extra, "-o", exe), capture_output=True, text=True, timeout=60)
        assert p.returncode == 0, "the probe does not build:\n" + p.stderr
        p = subprocess.run([exe], capture_output=True, text=True, timeout=30)
        assert p.returncode == 0, "the probe exited %d" % p.returncode
        return p.stdout


def test_every_error_name_python_reads_has_the_firmwares_value():
    out = probe("\n".join('    printf("%s %%d\\n", (int)%s);' % (n, n) for n in errors.CODES))
    got = dict((n, int(v)) for n, v in (l.split() for l in out.splitlines()))
    same("the codes", sorted(got.items()), sorted(errors.CODES.items()))


def test_every_code_the_firmware_knows_python_reads():
    # it2_strerror names every code the firmware has: those are the enum.
    out = probe('    for (int v = -1024; v <= 0; v++) {\n'
                '        if (strcmp(it2_strerror(v), "unknown error") != 0) printf("%d\\n", v);\n'
                '    }', [os.path.join(ROOT, "firmware", "common", "it2_strerror.c")])
    same("the values", sorted(int(v) for v in out.split()), sorted(errors.CODES.values()))


def test_every_code_the_bridge_explains_is_a_firmware_code():
    for name, why in errors.REFUSED.items():
        assert name in errors.CODES, "REFUSED explains %s, which it2_err.h lacks" % name
        assert why, "%s has no explanation" % name
        same("why_refused(%s)" % name, errors.why_refused(errors.CODES[name]), (why, name))
    same("why_refused of a code it2_err.h lacks", errors.why_refused(-3), ("error", "IT2_E_?"))


def test_a_header_of_another_shape_is_one_line_naming_the_file_and_line():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "it2_err.h")
        with open(path, "w") as f:
            f.write("enum it2_err {\n    IT2_OK = 0,\n    IT2_E_IO = -5 + 1,\n};\n")
        try:
            errors.parse(path)
        except errors.ErrHeaderError as e:
            assert ("%s:3:" % path) in str(e) and "\n" not in str(e), str(e)
        else:
            raise AssertionError("errors.parse reads IT2_E_IO = -5 + 1")
