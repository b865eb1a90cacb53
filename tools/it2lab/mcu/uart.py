"""The UART protocol between the MCU image and the PIL bridge, read at
import from its one definition, hal/mcu/proto/uart.msg (the firmware's C
codec is generated from the same file by scripts/uartgen.py).

  VERSION, SYNC, MAX_PAYLOAD, RX_MAX   the framing constants
  HELLO, CONFIG, FRAME, ...            each message: a Message
  MESSAGES, BY_ID                      name -> Message, id -> Message
  CFG                                  each `bits` set: CFG.LOAD, CFG.SAVE
  frame(msg, payload)                  the bytes on the wire
  Receiver                             bytes -> whole checked frames

A Message has .id, .name, .sender ("mcu" or "bridge"), .fields (the fixed
ones, in order), .tail (the name of a closing `bytes` field, or None),
.size (bytes of the fixed fields), .tail_max, .struct (a struct.Struct of
the fixed fields) and:

  pack(values=None, **kw)   the payload; each field from kw, else from
                            values (a mapping, or an object's attributes:
                            an LCM message); arrays as sequences, the tail
                            as bytes
  unpack(payload)           a namedtuple of every field (arrays as tuples,
                            the tail as bytes); UartError for a payload of
                            another length

load(path) parses another schema file (SchemaError names file and line).
"""
import collections
import collections.abc
import os
import re
import struct
import zlib

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                     "..", "..", ".."))
SCHEMA = os.path.join(REPO, "hal", "mcu", "proto", "uart.msg")

# schema type -> (struct code, bytes, C type)
TYPES = {
    "u8": ("B", 1, "uint8_t"), "i8": ("b", 1, "int8_t"),
    "u16": ("H", 2, "uint16_t"), "i16": ("h", 2, "int16_t"),
    "u32": ("I", 4, "uint32_t"), "i32": ("i", 4, "int32_t"),
    "u64": ("Q", 8, "uint64_t"), "i64": ("q", 8, "int64_t"),
    "f32": ("f", 4, "float"),
}
SENDERS = ("mcu", "bridge")
SETTINGS = ("version", "sync", "max_payload", "rx_max", "crc")

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*$")
_FIELD = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[([A-Za-z0-9_]+)\])?$")
_DEFINE = re.compile(r"\s*#\s*define\s+([A-Za-z_][A-Za-z0-9_]*)\s+([0-9]+)\b")


class SchemaError(ValueError):
    """The schema file (or a header it imports) is not what this reads."""


class UartError(ValueError):
    """A payload or a value that does not fit its message."""


class Field:
    """One fixed field: name, type (u8 ... f32), count (None: a scalar),
    count_name (the imported name it came from, if any), bits, comment."""

    def __init__(self, name, type_, count, count_name, bits, comment):
        self.name, self.type, self.count, self.count_name = name, type_, count, count_name
        self.bits, self.comment = bits, comment
        self.code, self.width, self.c_type = TYPES[type_]

    @property
    def size(self):
        return self.width * (self.count or 1)


class Message:
    def __init__(self, name, id_, sender, c_struct, c_header, comment, line):
        self.name, self.id, self.sender = name, id_, sender
        self.c_struct, self.c_header, self.comment, self.line = c_struct, c_header, comment, line
        self.fields, self.tail, self.tail_comment = [], None, ""
        self.struct = self.size = self.tail_max = self._tuple = None

    def _finish(self, rx_max, max_payload):
        self.struct = struct.Struct("<" + "".join(
            "%d%s" % (f.count, f.code) if f.count else f.code for f in self.fields))
        self.size = self.struct.size
        room = rx_max if self.sender == "bridge" else max_payload
        self.tail_max = room - self.size if self.tail else 0
        names = [f.name for f in self.fields] + ([self.tail] if self.tail else [])
        self._tuple = collections.namedtuple(self.name.title().replace("_", ""), names)

    def __repr__(self):
        return "<uart message %s 0x%02x>" % (self.name, self.id)

    def pack(self, values=None, **kw):
        def get(name):
            if name in kw:
                return kw[name]
            if isinstance(values, collections.abc.Mapping) and name in values:
                return values[name]
            if values is not None and hasattr(values, name):
                return getattr(values, name)
            raise UartError("%s: no value for field %s" % (self.name, name))

        flat = []
        for f in self.fields:
            v = get(f.name)
            if f.count:
                v = list(v)
                if len(v) != f.count:
                    raise UartError("%s.%s: %d values, not %d" % (self.name, f.name, len(v), f.count))
                flat += v
            else:
                flat.append(v)
        try:
            head = self.struct.pack(*flat)
        except struct.error as e:
            raise UartError("%s: %s" % (self.name, e)) from None
        if not self.tail:
            return head
        tail = bytes(get(self.tail))
        if len(tail) > self.tail_max:
            raise UartError("%s.%s: %d bytes, at most %d" % (self.name, self.tail, len(tail),
                                                             self.tail_max))
        return head + tail

    def unpack(self, payload):
        n = len(payload)
        if n != self.size and not (self.tail and self.size <= n <= self.size + self.tail_max):
            raise UartError("%s: a payload of %d bytes, not %s" % (
                self.name, n, "%d" % self.size if not self.tail
                else "%d..%d" % (self.size, self.size + self.tail_max)))
        flat = self.struct.unpack_from(payload)
        out, i = [], 0
        for f in self.fields:
            if f.count:
                out.append(tuple(flat[i:i + f.count]))
                i += f.count
            else:
                out.append(flat[i])
                i += 1
        if self.tail:
            out.append(bytes(payload[self.size:]))
        return self._tuple(*out)


class Bits:
    """A `bits` set: each flag as an attribute, and .values (name -> value)."""

    def __init__(self, name, comment):
        self.name, self.comment, self.values, self.comments = name, comment, {}, {}

    def __getattr__(self, flag):
        try:
            return self.__dict__["values"][flag]
        except KeyError:
            raise AttributeError("no flag %s in bits %s" % (flag, self.__dict__["name"])) from None


class Schema:
    """A parsed schema: the settings, imports (name -> int, header of each),
    bits (name -> Bits) and messages (in file order)."""

    def __init__(self, path):
        self.path = path
        self.version = self.sync = self.max_payload = self.rx_max = self.crc = None
        self.imports, self.import_headers, self.bits, self.messages = {}, {}, {}, []

    @property
    def by_name(self):
        return {m.name: m for m in self.messages}

    @property
    def by_id(self):
        return {m.id: m for m in self.messages}


def _int(text, fail, what):
    try:
        return int(text, 0)
    except ValueError:
        fail("%s %r is not an integer" % (what, text))


def _header_defines(path, names, fail):
    """{name: value} of `#define NAME <decimal>` lines of a header."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        fail("cannot read %s: %s" % (path, e.strerror))
    found = {}
    for line in text.split("\n"):
        m = _DEFINE.match(line)
        if m and m.group(1) in names:
            if m.group(1) in found:
                fail("%s defines %s twice" % (path, m.group(1)))
            found[m.group(1)] = int(m.group(2))
    for n in names:
        if n not in found:
            fail("%s has no `#define %s <decimal>`" % (path, n))
    return found


def load(path=SCHEMA, root=REPO):
    """Parse the schema at path; imported headers are relative to root."""
    s = Schema(path)
    msg = bits = None
    lineno = 0

    def fail(what):
        raise SchemaError("%s:%d: %s" % (path, lineno, what))

    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
    except OSError as e:
        raise SchemaError("%s: cannot read: %s" % (path, e.strerror)) from None
    last = None     # (object, attribute) an indented comment line goes on with
    for lineno, raw in enumerate(lines, 1):
        text, _, comment = raw.partition("#")
        comment = comment.strip()
        words = text.split()
        indented = raw[:1].isspace()
        if not words:
            if comment and indented and last is not None:
                obj, attr = last
                if isinstance(obj, dict):
                    obj[attr] = (obj[attr] + " " + comment).strip()
                else:
                    setattr(obj, attr, (getattr(obj, attr) + " " + comment).strip())
            elif not indented:
                last = None
            continue
        if indented and bits is not None:
            if len(words) != 2 or not _NAME.match(words[0]):
                fail("a flag is `NAME VALUE`")
            if words[0] in bits.values:
                fail("flag %s twice in bits %s" % (words[0], bits.name))
            bits.values[words[0]] = _int(words[1], fail, "flag value")
            bits.comments[words[0]] = comment
            last = (bits.comments, words[0])
            continue
        if indented and msg is not None:
            if msg.tail:
                fail("%s: a field after `bytes %s`, which ends the payload" % (msg.name, msg.tail))
            if words[0] == "bytes":
                if len(words) != 2 or not _NAME.match(words[1]):
                    fail("`bytes NAME`")
                msg.tail, msg.tail_comment = words[1], comment
                last = (msg, "tail_comment")
                continue
            if words[0] not in TYPES:
                fail("unknown type %r (one of %s, bytes)" % (words[0], ", ".join(TYPES)))
            if len(words) not in (2, 3):
                fail("a field is `TYPE NAME[COUNT] [BITS]`")
            m = _FIELD.match(words[1])
            if not m:
                fail("bad field name %r" % words[1])
            name, count_text = m.groups()
            count = count_name = None
            if count_text is not None:
                if count_text.isdigit():
                    count = int(count_text)
                elif count_text in s.imports:
                    count, count_name = s.imports[count_text], count_text
                else:
                    fail("count %s is neither a number nor imported" % count_text)
                if count < 1:
                    fail("%s: a count of %d" % (name, count))
            flag_set = words[2] if len(words) == 3 else None
            if flag_set is not None and flag_set not in s.bits:
                fail("no bits %s" % flag_set)
            if any(f.name == name for f in msg.fields):
                fail("%s: field %s twice" % (msg.name, name))
            msg.fields.append(Field(name, words[0], count, count_name, flag_set, comment))
            last = (msg.fields[-1], "comment")
            continue
        if indented:
            fail("an indented line outside a message or bits")
        if msg is not None and not (msg.fields or msg.tail):
            fail("message %s has no fields" % msg.name)
        msg = bits = None
        key = words[0]
        if key in SETTINGS:
            if getattr(s, key) is not None:
                fail("%s twice" % key)
            if key == "sync":
                if len(words) != 3:
                    fail("`sync BYTE BYTE`")
                s.sync = bytes(_int(w, fail, "sync byte") for w in words[1:])
            elif key == "crc":
                if words[1:] != ["crc32"]:
                    fail("crc: only crc32 (zlib's)")
                s.crc = "crc32"
            else:
                if len(words) != 2:
                    fail("`%s VALUE`" % key)
                setattr(s, key, _int(words[1], fail, key))
        elif key == "import":
            if len(words) < 3:
                fail("`import HEADER NAME...`")
            header = words[1]
            for n, v in _header_defines(os.path.join(root, header), words[2:], fail).items():
                s.imports[n], s.import_headers[n] = v, header
        elif key == "bits":
            if len(words) != 2 or not _NAME.match(words[1]) or words[1] in s.bits:
                fail("`bits NAME`, a new name")
            bits = s.bits[words[1]] = Bits(words[1], comment)
            last = (bits, "comment")
        elif key == "message":
            if len(words) not in (5, 7, 9) or words[3] != "from":
                fail("`message NAME ID from SENDER [as STRUCT [in HEADER]]`")
            name = words[1]
            if not _NAME.match(name) or name in s.by_name:
                fail("message name %r: not a name, or taken" % name)
            id_ = _int(words[2], fail, "message id")
            if not 0 < id_ < 256 or id_ in s.by_id:
                fail("message id 0x%02x: not 1..255, or taken" % id_)
            if words[4] not in SENDERS:
                fail("sender %r: one of %s" % (words[4], ", ".join(SENDERS)))
            c_struct, c_header = None, None
            if len(words) >= 7:
                if words[5] != "as" or not _NAME.match(words[6]):
                    fail("`as STRUCT`")
                c_struct = words[6]
            if len(words) == 9:
                if words[7] != "in":
                    fail("`in HEADER`")
                c_header = words[8]
            msg = Message(name, id_, words[4], c_struct, c_header, comment, lineno)
            s.messages.append(msg)
            last = (msg, "comment")
        else:
            fail("unknown line %r" % key)
        if key in SETTINGS or key == "import":
            last = None
    lineno = len(lines)
    if msg is not None and not (msg.fields or msg.tail):
        fail("message %s has no fields" % msg.name)
    for key in SETTINGS:
        if getattr(s, key) is None:
            fail("no %s" % key)
    if not 0 < s.rx_max <= s.max_payload < 256:
        fail("need 0 < rx_max <= max_payload < 256")
    for m in s.messages:
        m._finish(s.rx_max, s.max_payload)
        if m.tail and m.tail_max <= 0 or m.size > (s.rx_max if m.sender == "bridge"
                                                     else s.max_payload):
            lineno = m.line
            fail("message %s does not fit a payload" % m.name)
    return s


def crc(kind, payload):
    """The frame's CRC: of type, len and payload."""
    return zlib.crc32(bytes([kind, len(payload)]) + payload)


def frame(msg, payload):
    """The whole frame of payload (bytes) for msg (a Message or its id)."""
    kind = msg.id if isinstance(msg, Message) else msg
    if len(payload) > MAX_PAYLOAD:
        raise UartError("a payload of %d bytes, at most %d" % (len(payload), MAX_PAYLOAD))
    return SYNC + bytes([kind, len(payload)]) + payload + struct.pack("<I", crc(kind, payload))


class Receiver:
    """Byte stream -> whole frames, as mcu_rx_push does on the MCU:
    feed(data) returns [(type, payload)] of the frames it completed;
    .corrupt counts those dropped (bad CRC or length)."""

    def __init__(self):
        self.buf = bytearray()
        self.corrupt = 0

    def feed(self, data):
        self.buf += data
        out = []
        while True:
            i = self.buf.find(SYNC)
            if i < 0:
                del self.buf[:max(0, len(self.buf) - 1)]  # keep a trailing first sync byte
                return out
            del self.buf[:i]
            if len(self.buf) < 4:
                return out
            kind, n = self.buf[2], self.buf[3]
            if n > MAX_PAYLOAD:
                self.corrupt += 1
                del self.buf[:2]
                continue
            if len(self.buf) < 4 + n + 4:
                return out
            body = bytes(self.buf[2:4 + n])
            got, = struct.unpack_from("<I", self.buf, 4 + n)
            if zlib.crc32(body) != got:
                self.corrupt += 1
                del self.buf[:2]   # resynchronise on the next sync
                continue
            out.append((kind, body[2:]))
            del self.buf[:4 + n + 4]

    def missing(self):
        """Bytes still to come of the frame begun in the buffer (0: none
        begun, or its length not in yet)."""
        if len(self.buf) < 4 or self.buf[:2] != SYNC or self.buf[3] > MAX_PAYLOAD:
            return 0
        return max(0, 4 + self.buf[3] + 4 - len(self.buf))


SCHEMA_DATA = load()
VERSION = SCHEMA_DATA.version
SYNC = SCHEMA_DATA.sync
MAX_PAYLOAD = SCHEMA_DATA.max_payload
RX_MAX = SCHEMA_DATA.rx_max
MESSAGES = SCHEMA_DATA.by_name
BY_ID = SCHEMA_DATA.by_id
globals().update(MESSAGES)
globals().update(SCHEMA_DATA.bits)
