"""Sizes of the MCU image against its budgets.

  it2 mcu size --elf ELF --ci-dir DIR [--text-max N --ram-max N
                 --stack-max N --whole-stack-max N] [--loop NAME]
                 [--indirect CALLER=T+T,...] [--no-auto]
                 [--print-indirect] [--quiet]

text (flash: .text + .ARM.exidx + .data load image), data, bss, noinit
(RAM the startup code leaves alone; static RAM is data + bss + noinit),
and the worst-case stack from the call graph GCC writes with
-fcallgraph-info=su (*.ci, one frame size per function) summed along the
deepest path, for
  - the control step: main's frame + the control loop (--loop, default
    it2_app_run) and everything below it,
  - the whole image: Reset_Handler and everything below it,
each plus the exception handlers stacked on it: every handler of the
image in IRQ_HANDLERS, each with its exception frame (the FPU's extended
frame, 108 bytes with its alignment word), all at once (the NMI of the
watchdog can preempt SysTick, which preempts the loop). Functions with
no .ci (newlib, libgcc) are read from the disassembly: push, vpush and
sub sp give their frame, bl and b.w their callees.

Indirect calls (GCC's __indirect_call) are resolved here, so that no list
of static function names has to follow the sources: a call through a
pointer may reach every function of the image whose address is taken (a
relocation other than a call or jump, in a linked input section of our
objects, the vector table aside) and whose type, read from the ELF's
DWARF, is that of a function pointer type the caller's unit knows. So a
renamed function is still found, and one of another type is not counted.
(A call through a cast to a pointer type the unit's DWARF does not have
is beyond this: name its targets with --indirect.)
--indirect CALLER=T+T instead names the targets of CALLER's calls (each
must be in the image, and CALLER must make an indirect call: a stale
name is an error, never a smaller figure); --no-auto makes a caller not
named there an error; --print-indirect prints the targets as --indirect
takes them, and exits. An indirect call in code without a .ci (library,
assembly) is an error too.

Exits 1 past a budget, 2 on an unbounded or unresolved graph (recursion,
a dynamic frame, an indirect call with no target, a stale --indirect)."""
import argparse
import os
import re
import subprocess
import sys
from it2lab.common import cli

EXC_FRAME = 108          # 26 words of FP extended frame + 1 alignment word
# Handlers that return to what they interrupted (the fault handlers end the
# run and are not counted), lowest priority first; each nests at most once.
IRQ_HANDLERS = ("SysTick_Handler", "NMI_Handler")
# Relocations that call or jump to a function: all others take its address.
CALL_RELOCS = {"R_ARM_THM_CALL", "R_ARM_THM_JUMP24", "R_ARM_THM_JUMP19",
               "R_ARM_THM_JUMP11", "R_ARM_THM_JUMP8", "R_ARM_CALL", "R_ARM_JUMP24",
               "R_ARM_PC24", "R_ARM_PLT32", "R_ARM_THM_XPC22", "R_ARM_V4BX"}
# Input sections whose references to a function are not a function pointer
# the code may call: the vector table (the hardware calls those, they are
# roots here) and what is not code or data.
NOT_POINTERS = re.compile(r"^\.(isr_vector|vectors|debug|ARM\.exidx|ARM\.extab|ARM\.attributes|comment|note)")


def fail(msg, code=2):
    print(f"error: mcu-size: {msg}", file=sys.stderr)
    sys.exit(code)


def run(cmd):
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        fail(f"{' '.join(cmd)}: {e}")


def sections(elf):
    out = {}
    for line in run(["arm-none-eabi-size", "-A", "-d", elf]).splitlines():
        f = line.split()
        if len(f) == 3 and f[1].isdigit():
            out[f[0]] = int(f[1])
    return out


def obj_stem(obj):
    """Stem of an input file of the map: "lib.a(x.o)" or "dir/x.o" -> x."""
    obj = obj[obj.find("(") + 1:-1] if obj.endswith(")") else obj
    return os.path.splitext(os.path.basename(obj))[0]


def kept_sections(map_path):
    """{input file (as the map names it): {section}} of every non-empty
    input section linked, and the (object stem, function) of the .text.*
    ones."""
    text = open(map_path).read()
    start = text.find("Linker script and memory map")
    if start < 0:
        fail(f"{map_path}: not a GNU ld map file")
    inputs, kept = {}, set()
    pat = re.compile(r"^ (\.\S+)\s+0x[0-9a-f]+\s+0x([0-9a-f]+)\s+(\S+)$", re.M)
    for m in pat.finditer(text, start):
        if int(m.group(2), 16) == 0:
            continue
        sec, obj = m.group(1), m.group(3)
        inputs.setdefault(obj, set()).add(sec)
        if sec.startswith(".text."):
            fn = re.sub(r"^(startup|unlikely|hot|exit)\.", "", sec[len(".text."):])
            kept.add((obj_stem(obj), fn))
    return inputs, kept


def readelf_objects(path):
    """{member or file: (relocations [(section, type, symbol)],
    symbols {name: (type, bind, ndx)})} of an object or an archive."""
    out, cur, sec = {}, None, None
    for line in run(["arm-none-eabi-readelf", "-rsW", path]).splitlines():
        if line.startswith("File: "):
            cur = out.setdefault(line[len("File: "):].strip(), ([], {}))
            continue
        if cur is None:
            cur = out.setdefault(path, ([], {}))
        m = re.match(r"^Relocation section '([^']+)'", line)
        if m:
            sec = re.sub(r"^\.rela?", "", m.group(1))
            continue
        if line.startswith("Symbol table"):
            sec = None
            continue
        f = line.split()
        if sec is not None and len(f) >= 5 and re.fullmatch(r"[0-9a-f]{8}", f[0]):
            cur[0].append((sec, f[2], f[4]))
        elif sec is None and len(f) >= 8 and f[0].endswith(":") and f[0][:-1].isdigit():
            cur[1][f[7]] = (f[3], f[4], f[6])
    return out


def elf_functions(elf):
    """Names of the ELF's function symbols (its constant data may sit in
    .text too, where the disassembly shows it as code)."""
    out = set()
    for line in run(["arm-none-eabi-readelf", "-sW", elf]).splitlines():
        f = line.split()
        if len(f) >= 8 and f[0].endswith(":") and f[3] == "FUNC":
            out.add(f[7])
    return out


def linked_file(path, map_path):
    """An input file named in the map, relative to the directory the link
    ran in: this one, or one above the map's."""
    if os.path.isabs(path) or os.path.exists(path):
        return path
    d = os.path.dirname(os.path.abspath(map_path))
    while True:
        if os.path.exists(os.path.join(d, path)):
            return os.path.join(d, path)
        if os.path.dirname(d) == d:
            fail(f"{path}: linked (says {map_path}) but not found: run from the directory the link ran in")
        d = os.path.dirname(d)


def address_taken(inputs, ci_stems, functions, map_path):
    """(object stem, name, local?) of every function whose address a
    linked input section of our objects takes, the vector table aside."""
    by_path = {}
    for obj, secs in inputs.items():
        if obj_stem(obj) not in ci_stems:
            continue  # newlib, libgcc: no .ci, their pointers are their own
        path = obj[:obj.find("(")] if obj.endswith(")") else obj
        by_path.setdefault(path, {})[obj] = secs
    taken = set()
    for path, objs in sorted(by_path.items()):
        found = linked_file(path, map_path)
        for name, (relocs, syms) in readelf_objects(found).items():
            if found != path and name.startswith(found):
                name = path + name[len(found):]
            secs = objs.get(name, objs.get(path))
            if secs is None:
                continue
            stem = obj_stem(name)
            for sec, rtype, sym in relocs:
                if sec not in secs or NOT_POINTERS.match(sec) or rtype in CALL_RELOCS:
                    continue
                if sym.startswith(".text."):  # a section symbol: the function in it
                    taken.add((stem, sym[len(".text."):], True))
                    continue
                styp, bind, ndx = syms.get(sym, ("NOTYPE", "GLOBAL", "UND"))
                if bind == "LOCAL":
                    if styp == "FUNC":
                        taken.add((stem, sym, True))
                elif sym in functions:
                    taken.add((stem, sym, False))
    return taken


def dwarf_types(elf):
    """From the ELF's DWARF: {(unit stem, function): signature} and
    {unit stem: {signature of each function pointer type in the unit}}.
    A signature is "(param,...)->return" with typedefs and qualifiers
    dropped (so it matches more, never fewer); None when unprototyped."""
    dies, cus = {}, []
    stack = []
    head = re.compile(r"^\s*<(\d+)><([0-9a-f]+)>: Abbrev Number: \d+ \((\w+)\)")
    attr = re.compile(r"^\s*<[0-9a-f]+>\s+DW_AT_(\w+)\s*: (.*)$")
    cur = None
    for line in run(["arm-none-eabi-readelf", "--debug-dump=info", elf]).splitlines():
        m = head.match(line)
        if m:
            depth, off, tag = int(m.group(1)), int(m.group(2), 16), m.group(3)
            cur = [tag, {}, []]
            dies[off] = cur
            if depth == 0:
                cus.append([None, []])
            elif len(stack) >= depth:
                stack[depth - 1][2].append(off)
            del stack[depth:]
            stack.append(cur)
            if cus:
                cus[-1][1].append(off)
            continue
        if "Abbrev Number: 0" in line:
            cur = None
            continue
        m = attr.match(line)
        if m and cur is not None:
            cur[1][m.group(1)] = m.group(2).strip()
            if cur[0] == "DW_TAG_compile_unit" and m.group(1) == "name":
                cus[-1][0] = os.path.splitext(os.path.basename(strval(m.group(2))))[0]

    def ref(die, key):
        m = re.match(r"<0x([0-9a-f]+)>", die[1].get(key, ""))
        return int(m.group(1), 16) if m else None

    def tsig(off, depth=0):
        if off is None:
            return "void"
        die = dies.get(off)
        if die is None or depth > 32:
            return "?"
        tag = die[0]
        if tag in ("DW_TAG_typedef", "DW_TAG_const_type", "DW_TAG_volatile_type",
                   "DW_TAG_restrict_type", "DW_TAG_atomic_type"):
            return tsig(ref(die, "type"), depth + 1)
        if tag in ("DW_TAG_pointer_type", "DW_TAG_array_type"):
            return tsig(ref(die, "type"), depth + 1) + "*"
        if tag == "DW_TAG_base_type":
            return strval(die[1].get("name", "?"))
        if tag in ("DW_TAG_structure_type", "DW_TAG_union_type", "DW_TAG_enumeration_type"):
            return tag[len("DW_TAG_"):-len("_type")] + " " + strval(die[1].get("name", "?"))
        if tag == "DW_TAG_subroutine_type":
            return str(fsig(die, depth + 1))
        return "?"

    def fsig(die, depth=0):
        if "prototyped" not in die[1]:
            return None
        params = []
        for c in die[2]:
            if dies[c][0] == "DW_TAG_formal_parameter":
                params.append(tsig(ref(dies[c], "type"), depth))
            elif dies[c][0] == "DW_TAG_unspecified_parameters":
                params.append("...")
        return "(" + ",".join(params) + ")->" + tsig(ref(die, "type"), depth)

    funcs, pointers = {}, {}
    for name, offs in cus:
        types = pointers.setdefault(name, set())
        for off in offs:
            die = dies[off]
            if die[0] == "DW_TAG_subroutine_type":
                types.add(fsig(die))
            elif die[0] == "DW_TAG_subprogram" and "name" in die[1]:
                key = (name, strval(die[1]["name"]))
                if key not in funcs or "declaration" not in die[1]:
                    funcs[key] = fsig(die)
    return funcs, pointers


def strval(v):
    """A DWARF string attribute as readelf prints it, without its form."""
    return re.sub(r"^\([^)]*\): ", "", v.strip())


def node_key(title, stem):
    """(object stem, function) of a .ci title: "path/file.c:fn" for a
    static function, plain "fn" for a global one (defined in stem)."""
    if ":" in title:
        path, fn = title.rsplit(":", 1)
        return (os.path.splitext(os.path.basename(path))[0], fn)
    return (stem, title)


def read_ci(ci_dir):
    """{(stem, fn): [frame bytes, dynamic?, [callee titles]]}"""
    graph = {}
    node = re.compile(r'node: \{ title: "([^"]+)" label: "[^"]*\\n[^"]*\\n(\d+) bytes \(([^)]*)\)"')
    edge = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
    for root, _, files in os.walk(ci_dir):
        for f in files:
            if not f.endswith(".ci"):
                continue
            stem = f[:-3]
            text = open(os.path.join(root, f)).read()
            for m in node.finditer(text):
                graph[node_key(m.group(1), stem)] = [int(m.group(2)), "dynamic" in m.group(3), []]
            for m in edge.finditer(text):
                key = node_key(m.group(1), stem)
                if key in graph:
                    graph[key][2].append(m.group(2))
    return graph


def disassembly(elf):
    """{fn: (frame bytes, [callees])} from objdump, for code with no .ci."""
    funcs, cur = {}, None
    head = re.compile(r"^[0-9a-f]+ <([^>]+)>:$")
    for line in run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", elf]).splitlines():
        m = head.match(line)
        if m:
            cur = funcs.setdefault(m.group(1), [0, [], None])
            continue
        if cur is None or "\t" not in line:
            continue
        ins = line.split("\t", 1)[1].strip()
        op = ins.split()[0] if ins else ""
        if op in ("push", "push.w") or (op.startswith("stmdb") and "sp!" in ins):
            regs = re.search(r"\{([^}]*)\}", ins)
            if regs:
                cur[0] += 4 * count_regs(regs.group(1))
        elif op == "vpush":
            regs = re.search(r"\{([^}]*)\}", ins)
            if regs:
                n = count_regs(regs.group(1))
                cur[0] += (8 if "d" in regs.group(1) else 4) * n
        elif op.startswith("sub") and re.match(r"sub(\.w)?\s+sp,\s*(sp,\s*)?#(\d+)", ins):
            cur[0] += int(re.match(r"sub(\.w)?\s+sp,\s*(sp,\s*)?#(\d+)", ins).group(3))
        elif op in ("bl", "b.w", "blx") and "<" in ins:
            # <fn> is a call or tail call; <fn+0x..> a branch inside a
            # function (long jumps of a big one), not a call.
            target = re.search(r"<([^>+]+)(\+0x[0-9a-f]+)?>", ins)
            if target and not target.group(2):
                cur[1].append(target.group(1))
        elif re.match(r"(blx|bx)(\.n)?\s+(r\d+|ip|sb|sl|fp)\s*$", ins) and cur[2] is None:
            cur[2] = ins  # a call through a register
    return funcs


def count_regs(spec):
    n = 0
    for part in spec.split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(re.sub(r"\D", "", b)) - int(re.sub(r"\D", "", a)) + 1
        elif part:
            n += 1
    return n


class Graph:
    def __init__(self, ci, kept, dis):
        self.ci = {k: v for k, v in ci.items() if k in kept}
        self.by_name = {}
        for stem, fn in self.ci:
            self.by_name.setdefault(fn, []).append((stem, fn))
        self.dis = dis
        self.targets = {}  # caller node -> nodes its indirect calls may reach
        self.memo = {}
        self.entry_memo = {}

    def function(self, title):
        """Nodes a .ci title, a function name or STEM:NAME stands for."""
        if ":" in title:
            key = node_key(title, "")
            return [key] if key in self.ci else []
        if title in self.by_name:
            return self.by_name[title]
        if title in self.dis:
            return [("", title)]
        return []  # a builtin expanded inline, never called

    def resolve(self, caller, title):
        """Nodes a call from caller (a node) to a .ci title may reach."""
        if title == "__indirect_call":
            return self.targets[caller]
        return self.function(title)

    def indirect_callers(self):
        return sorted(n for n, v in self.ci.items() if "__indirect_call" in v[2])

    def resolve_indirect(self, named, auto, taken, funcs, pointers):
        """Targets of every indirect call: named (--indirect) or found."""
        callers = {}
        for c in self.indirect_callers():
            callers.setdefault(c[1], []).append(c)
        for caller, names in named.items():
            if caller not in callers:
                what = "is not in the image" if not self.function(caller) else "makes no indirect call"
                fail(f"--indirect {caller}=...: {caller} {what} (a stale entry?)")
            nodes = []
            for t in names:
                found = self.function(t)
                if not found:
                    fail(f"--indirect {caller}={t}: no function {t} in the image (renamed? removed?)")
                nodes += found
            for c in callers[caller]:
                self.targets[c] = sorted(set(nodes))
        taken_nodes = set()
        for stem, name, local in taken:
            if local:
                key = (stem, name)
                taken_nodes.update([key] if key in self.ci else [])
            else:
                taken_nodes.update(self.function(name))
        for c in sorted(n for ns in callers.values() for n in ns):
            if c in self.targets:
                continue
            if not auto:
                fail(f"{c[1]} makes an indirect call: name its targets with --indirect {c[1]}=F+G")
            types = pointers.get(c[0])
            cand = sorted(n for n in taken_nodes
                          if types is None or None in types or self.sig(n, funcs) in types
                          or self.sig(n, funcs) is None)
            if not cand:
                fail(f"{c[1]} makes an indirect call, but no function of a type its unit has "
                     f"pointers to has its address taken in the image: name its targets "
                     f"with --indirect {c[1]}=F+G")
            self.targets[c] = cand

    @staticmethod
    def sig(node, funcs):
        """Signature of a node's function (None: unknown, matches any)."""
        stem, name = node
        if (stem, name) in funcs:
            return funcs[(stem, name)]
        for (unit, fn), sig in funcs.items():  # declared elsewhere, no DWARF of its own
            if fn == name and sig is not None:
                return sig
        return None

    def depth(self, node, path=()):
        """(bytes, deepest path) from entering node."""
        if node in self.memo:
            return self.memo[node]
        if node in path:
            fail("recursion: " + " > ".join(n[1] for n in path + (node,)))
        stem, name = node
        if stem:
            frame, dynamic, callees = self.ci[node]
            if dynamic:
                fail(f"{name}: dynamic stack frame")
        else:
            frame, callees, register_call = self.dis[name]
            if register_call:
                fail(f"{name} (code without a .ci: library or assembly) calls through a "
                     f"register ({register_call}): its targets are unknown")
        best, best_path = 0, ()
        for c in callees:
            for target in self.resolve(node, c):
                d, p = self.depth(target, path + (node,))
                if d > best:
                    best, best_path = d, p
        self.memo[node] = (frame + best, ((name, frame),) + best_path)
        return self.memo[node]

    def entry(self, node, target, path=()):
        """(bytes on the stack when target is entered, the frames above
        it) over the call paths from node down to target; None if none."""
        key = (node, target)
        if key in self.entry_memo:
            return self.entry_memo[key]
        if node == target:
            return (0, ())
        if node in path:
            return None
        stem, name = node
        frame, callees = (self.ci[node][0], self.ci[node][2]) if stem else self.dis[name][:2]
        best = None
        for c in callees:
            for t in self.resolve(node, c):
                e = self.entry(t, target, path + (node,))
                if e is not None and (best is None or frame + e[0] > best[0]):
                    best = (frame + e[0], ((name, frame),) + e[1])
        self.entry_memo[key] = best
        return best

    def node(self, name):
        nodes = self.resolve(("", ""), name)
        if not nodes:
            fail(f"{name}: not in the image")
        return nodes[0]


def parse_indirect(spec):
    """"caller=t1+t2,caller2=t3" -> {caller: [t1, t2], caller2: [t3]}"""
    out = {}
    for item in filter(None, spec.split(",")):
        if "=" not in item:
            fail(f"--indirect {item}: want CALLER=TARGET+TARGET")
        caller, targets = item.split("=", 1)
        out[caller] = [t for t in targets.split("+") if t]
    return out


def fmt_path(path):
    return " > ".join(f"{n} {b}" for n, b in path)


def main(argv):
    p = cli.Parser("it2 mcu size", __doc__)
    p.add_argument("--elf", required=True)
    p.add_argument("--map", help="linker map (default: ELF with .map)")
    p.add_argument("--ci-dir", required=True)
    p.add_argument("--text-max", type=int)
    p.add_argument("--ram-max", type=int)
    p.add_argument("--stack-max", type=int, help="control-step stack budget")
    p.add_argument("--whole-stack-max", type=int, help="whole-image stack budget")
    p.add_argument("--loop", default="it2_app_run", help="the control loop main calls")
    p.add_argument("--indirect", default="", metavar="CALLER=T+T,...",
                   help="targets of these callers' indirect calls (T: NAME or STEM:NAME), "
                        "instead of those found")
    p.add_argument("--no-auto", action="store_true",
                   help="an indirect call of a caller --indirect does not name is an error")
    p.add_argument("--print-indirect", action="store_true",
                   help="print the targets of every indirect call as --indirect takes them, and exit")
    p.add_argument("--irq", default=" ".join(IRQ_HANDLERS), metavar="'H H ...'",
                   help="the interrupt handlers stacked on the deepest path (default: %(default)s)")
    p.add_argument("--mem", action="append", default=[], metavar="NAME=MAX:SEC+SEC",
                   help="a memory region of the chip: the sections in it, at most MAX bytes")
    p.add_argument("--quiet", action="store_true", help="print only what is over budget")
    a = p.parse_args(argv)

    sec = sections(a.elf)
    text = sec.get(".text", 0) + sec.get(".ARM.exidx", 0) + sec.get(".data", 0)
    data, bss, reserved = sec.get(".data", 0), sec.get(".bss", 0), sec.get(".stack", 0)
    noinit = sec.get(".noinit", 0)
    ram = data + bss + noinit
    map_path = a.map or os.path.splitext(a.elf)[0] + ".map"
    inputs, kept = kept_sections(map_path)
    ci = read_ci(a.ci_dir)
    g = Graph(ci, kept, disassembly(a.elf))
    named = parse_indirect(a.indirect)
    if g.indirect_callers() and not a.no_auto:
        funcs, pointers = dwarf_types(a.elf)
        taken = address_taken(inputs, {stem for stem, _ in ci}, elf_functions(a.elf), map_path)
    else:
        funcs, pointers, taken = {}, {}, set()
    g.resolve_indirect(named, not a.no_auto, taken, funcs, pointers)
    label = lambda n: f"{n[0]}:{n[1]}" if n[0] else n[1]
    if a.print_indirect:
        print(",".join(f"{c[1]}=" + "+".join(label(t) for t in g.targets[c])
                       for c in g.indirect_callers()))
        sys.exit(0)

    handlers = [g.depth(n[0]) for n in (g.resolve(("", ""), h) for h in a.irq.split()) if n]
    irq = sum(EXC_FRAME + d for d, _ in handlers)
    above = g.entry(g.node("main"), g.node(a.loop))
    if above is None:
        fail(f"main does not call {a.loop} (--loop)")
    loop, loop_path = g.depth(g.node(a.loop))
    control = above[0] + loop + irq
    whole, whole_path = g.depth(g.node("Reset_Handler"))
    whole += irq

    over = []
    if a.text_max is not None and text > a.text_max:
        over.append(f"text {text} B > {a.text_max} B")
    if a.ram_max is not None and ram > a.ram_max:
        over.append(f"static RAM (data + bss + noinit) {ram} B > {a.ram_max} B")
    if a.stack_max is not None and control > a.stack_max:
        over.append(f"control-step stack {control} B > {a.stack_max} B")
    if a.whole_stack_max is not None and whole > a.whole_stack_max:
        over.append(f"whole-image stack {whole} B > {a.whole_stack_max} B")
    regions = []
    for m in a.mem:
        try:
            name, rest = m.split("=", 1)
            cap, secs = rest.split(":", 1)
            used = sum(sec.get(s, 0) for s in secs.split("+"))
            regions.append((name, used, int(cap), secs))
        except ValueError:
            fail(f"--mem {m}: not NAME=MAX:SEC+SEC")
        if used > int(cap):
            over.append(f"{name} {used} B > {cap} B")
    if whole > reserved:
        over.append(f"worst-case stack {whole} B > the {reserved} B the linker script reserves")

    if not a.quiet:
        budget = lambda v: f"   (budget {v})" if v is not None else ""
        print(f"{a.elf}")
        print(f"  text   {text:6d} B{budget(a.text_max)}   .text + .ARM.exidx + .data image")
        print(f"  data   {data:6d} B")
        print(f"  bss    {bss:6d} B")
        print(f"  noinit {noinit:6d} B   kept across a reset")
        print(f"  static RAM (data + bss + noinit) {ram} B{budget(a.ram_max)}")
        print(f"  stack reserved {reserved} B")
        for name, used, cap, secs in regions:
            print(f"  {name} {used} B of {cap} B   {secs.replace('+', ' + ')}")
        exc = "".join(f" + exception frame {EXC_FRAME} + {fmt_path(p)}" for _, p in handlers)
        print(f"  stack, control step (static call graph) {control} B{budget(a.stack_max)}")
        print(f"    {fmt_path(above[1] + loop_path)}")
        print(f"   {exc}")
        print(f"  stack, whole image (boot, parameter load/save) {whole} B"
              f"{budget(a.whole_stack_max)}")
        print(f"    {fmt_path(whole_path)}")
        if g.targets:
            print("  indirect calls reach (address taken, of a pointer type the caller's unit has):")
            for c in g.indirect_callers():
                print(f"    {c[1]} -> {', '.join(label(t) for t in g.targets[c])}")
    for o in over:
        print(f"error: mcu-size: over budget: {o}", file=sys.stderr)
    sys.exit(1 if over else 0)
