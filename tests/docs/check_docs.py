"""Checks of README.md and docs/*.md against the repository they describe.

  commands   every `it2 ...`, `make ...` and `build/host/PROG ...` shown in a
             code block or in backticks exists: `it2 SUB [SUB2] --help` and
             `build/host/PROG [SUB] --help` exit 0, a make target is in
             `make -pn`'s database or the `## ` help list (make targets are
             never run)
  files      every repository path in backticks, in a code block or in a
             relative link exists (build/ is not checked: it is made)
  figures    every figure of the README's results table appears, as written,
             in the section of docs/results.md or docs/performance.md that
             its row links to
  words      docs/*.md total under 30,000 words, docs/results.md under 8,000

Prints CMocka-like summary lines, one case per check, so tools/run-tests
counts each; a failure names the document, the line and the problem, one
line each.
Usage: check_docs.py [--it2 PATH] [--root DIR] [SUBSTRING...]
  --it2 PATH  the `it2` command to ask for --help (default build/venv/bin/it2)
  --root DIR  the repository (default: two levels above this file)
"""
import glob
import os
import re
import shlex
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import cmocka_runner  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
IT2 = None   # set in main: the it2 command, relative to ROOT unless absolute

TOTAL_WORDS_MAX = 30000
RESULTS_WORDS_MAX = 8000
REPO_DIRS = ("maps", "docs", "tools", "firmware", "hal", "sim", "tests", "env", "scripts")
# A word where the docs put a value of the reader's: MAP, DIR, <map>, ...
PLACEHOLDER = re.compile(r"[A-Z]{2,}|<|>|\.\.\.|\$|\*\*")
HELP_TIMEOUT_S = 60

CASES = []
case = cmocka_runner.collector(CASES)


class Doc:
    """One Markdown file: its lines, which are code, and its inline spans."""

    def __init__(self, path):
        self.path = path
        self.name = os.path.relpath(path, ROOT)
        with open(path, encoding="utf-8") as f:
            self.lines = f.read().split("\n")

    def code_lines(self):
        """(line number, text) of every line of a fenced or indented code block."""
        fence = None
        prev_blank = True
        in_indented = False
        for i, line in enumerate(self.lines, 1):
            stripped = line.strip()
            if fence:
                if stripped.startswith(fence):
                    fence = None
                else:
                    yield i, line
                continue
            if stripped.startswith("```") or stripped.startswith("~~~"):
                fence = stripped[:3]
                in_indented = False
                continue
            if line.startswith("    ") and (prev_blank or in_indented) and stripped \
                    and not stripped.startswith(("- ", "* ", "|")):
                in_indented = True
                yield i, line
            elif stripped:
                in_indented = False
            prev_blank = not stripped
        if fence:
            yield from ()

    def spans(self):
        """(line number, text) of every `backtick` span outside code blocks."""
        code = {i for i, _ in self.code_lines()}
        for i, line in enumerate(self.lines, 1):
            if i in code:
                continue
            for m in re.finditer(r"(`+)(.+?)\1", line):
                yield i, m.group(2).strip()

    def links(self):
        """(line number, target) of every Markdown link or image."""
        for i, line in enumerate(self.lines, 1):
            for m in re.finditer(r"\]\(([^)\s]+)\)", line):
                yield i, m.group(1)


def docs():
    paths = [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
    return [Doc(p) for p in paths if os.path.exists(p)]


def report(problems, what):
    """Fail with every problem, one line each, under a count."""
    assert not problems, "%d %s:\n%s" % (len(problems), what, "\n".join(problems))


# --- commands -------------------------------------------------------------

def commands(doc):
    """(line, command) of every it2/make/build/host command the doc shows:
    in a code block any such line, in backticks any with arguments (a bare
    `build/host/it2sim` names a file; `make run` and `it2 run` are commands).
    Chains (&&, ;, |) are split; VAR=value prefixes dropped."""
    found = []
    for i, text in doc.code_lines():
        found.append((i, text.split(" #", 1)[0].strip(), True))
    found += [(i, text, False) for i, text in doc.spans()]
    out = []
    for i, text, in_block in found:
        if text.startswith("$ "):
            text = text[2:]
        for part in re.split(r"\s*(?:&&|\|\||;|\|)\s*", text):
            part = re.sub(r"^(?:[A-Z_][A-Z0-9_]*=\S*\s+)+", "", part.strip()).rstrip("\\ ")
            m = re.match(r"(it2|make|build/host/\S+)( |$)", part)
            if not m:
                continue
            prog = m.group(1)
            if prog.startswith("build/host/"):
                if re.search(r"\.[a-z]+$|/$|^build/host/gen", prog):
                    continue                       # a library, a directory, generated code
                if not in_block and " " not in part:
                    continue
            out.append((i, part))
    return out


def split_args(text):
    try:
        return shlex.split(text)
    except ValueError:                            # an unclosed quote in a doc's line
        return text.split()


def is_word(tok):
    return re.fullmatch(r"[a-z][a-z0-9-]*", tok) is not None


def run_help(argv):
    try:
        p = subprocess.run(argv + ["--help"], cwd=ROOT, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=HELP_TIMEOUT_S)
    except FileNotFoundError:
        return "not found"
    except PermissionError:
        return "not executable"
    except subprocess.TimeoutExpired:
        return "no exit within %d s" % HELP_TIMEOUT_S
    if p.returncode != 0:
        last = p.stdout.decode("utf-8", "replace").strip().split("\n")[-1][:120]
        return "exit %d (%s)" % (p.returncode, last)
    return None


_make_targets = None


def make_targets():
    """Every target of the Makefile's database and of `make help`'s list."""
    global _make_targets
    if _make_targets is None:
        env = dict(os.environ)
        for k in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL"):
            env.pop(k, None)
        p = subprocess.run(["make", "-pn", "--no-print-directory", "help"], cwd=ROOT, env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, timeout=120)
        names = set()
        for line in p.stdout.decode("utf-8", "replace").split("\n"):
            m = re.match(r"^([^\s#:=][^:=]*?):(?!=)", line)
            if m:
                names.update(m.group(1).split())
        for mk in [os.path.join(ROOT, "Makefile")] + glob.glob(os.path.join(ROOT, "mk", "*.mk")):
            with open(mk, encoding="utf-8") as f:
                for line in f:
                    m = re.match(r"^([a-zA-Z_-]+):.*## ", line)
                    if m:
                        names.add(m.group(1))
        _make_targets = names
    return _make_targets


def check_command(text, cache):
    """None when the command exists, else what is wrong."""
    toks = split_args(text)
    if toks[0] == "make":
        targets = [t for t in toks[1:] if not t.startswith("-") and "=" not in t
                   and not PLACEHOLDER.search(t)]
        missing = [t for t in targets if t not in make_targets()]
        return ("no make target %s" % ", ".join(missing)) if missing else None
    if toks[0] == "it2":
        argv = [IT2]
        # the subcommand and, when the next word is a plain word, its own
        # (`it2 mcu size`); a word that is an argument falls back below
        for t in toks[1:3]:
            if not is_word(t):
                break
            argv.append(t)
        exe = IT2 if os.path.isabs(IT2) else os.path.join(ROOT, IT2)
        if not os.path.exists(exe):
            return "%s: not found (`make it2` installs it)" % IT2
    else:
        argv = [toks[0]] + ([toks[1]] if len(toks) > 1 and is_word(toks[1]) else [])
        if PLACEHOLDER.search(toks[0]):
            return None
        exe = os.path.join(ROOT, toks[0])
        if not os.path.exists(exe):
            return "%s: not built (`make test-build` builds every program)" % toks[0]
    key = tuple(argv)
    if key not in cache:
        cache[key] = run_help(list(argv))
        if cache[key] and len(argv) > (2 if toks[0] == "it2" else 1):
            # a second word that is an argument, not a subcommand
            if run_help(list(argv[:-1])) is None:
                cache[key] = None
    err = cache[key]
    return ("`%s --help`: %s" % (" ".join(argv), err)) if err else None


@case
def test_every_command_shown_in_the_docs_exists():
    cache = {}
    problems = []
    for doc in docs():
        for line, text in commands(doc):
            err = check_command(text, cache)
            if err:
                problems.append("%s:%d: `%s`: %s" % (doc.name, line, text[:60], err))
    report(problems, "commands that do not exist")


# --- files ----------------------------------------------------------------

def path_tokens(text):
    if text.startswith(("error:", "warning:")):    # a message shown, not a reference
        return
    for tok in re.split(r"[\s,=;()'\"]+", text):
        tok = tok.lstrip("[").split("#", 1)[0].rstrip(".:")
        if "[" not in tok:
            tok = tok.rstrip("]")
        if tok.startswith("./"):
            tok = tok[2:]
        if tok.split("/", 1)[0] in REPO_DIRS and "/" in tok:
            yield tok


def path_exists(rel):
    rel = re.sub(r":\d+$", "", rel)            # file:line
    full = os.path.join(ROOT, rel)
    if any(c in rel for c in "*?["):
        return bool(glob.glob(full))
    m = re.search(r"\{([^}]*)\}", rel)         # it2_state.{h,c}
    if m:
        return all(path_exists(rel[:m.start()] + alt + rel[m.end():])
                   for alt in m.group(1).split(","))
    return os.path.exists(full)


@case
def test_every_repository_file_the_docs_name_exists():
    problems = []
    for doc in docs():
        seen = set()
        texts = list(doc.spans()) + list(doc.code_lines())
        for line, text in texts:
            for tok in path_tokens(text):
                if PLACEHOLDER.search(tok) or (line, tok) in seen:
                    continue
                seen.add((line, tok))
                if not path_exists(tok):
                    problems.append("%s:%d: %s: no such file" % (doc.name, line, tok))
        for line, target in doc.links():
            if re.match(r"[a-z]+:", target) or target.startswith("#"):
                continue
            rel = os.path.normpath(os.path.join(os.path.dirname(doc.name), target.split("#", 1)[0]))
            if rel.startswith("build" + os.sep) or PLACEHOLDER.search(rel):
                continue
            if not path_exists(rel):
                problems.append("%s:%d: link %s: no such file" % (doc.name, line, target))
    report(problems, "missing files")


# --- figures --------------------------------------------------------------

FIGURE = re.compile(r"\d+(?:[.,/]\d+)*")


def slug(heading):
    """GitHub's anchor of a heading."""
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def sections(doc):
    """anchor -> text of the section (heading to the next of its level or higher)."""
    heads = []
    for i, line in enumerate(doc.lines):
        m = re.match(r"^(#+)\s+(.*)", line)
        if m:
            heads.append((i, len(m.group(1)), slug(m.group(2))))
    out = {}
    for k, (i, level, anchor) in enumerate(heads):
        end = len(doc.lines)
        for j, lv, _ in heads[k + 1:]:
            if lv <= level:
                end = j
                break
        out[anchor] = "\n".join(doc.lines[i:end])
    return out


def results_table(readme):
    """(line, figure cell, link target) of each row of the README's table
    whose header has a `measured` column and a `where` column."""
    rows = []
    cols = None
    for i, line in enumerate(readme.lines, 1):
        if not line.startswith("|"):
            cols = None
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cols is None:
            low = [c.lower() for c in cells]
            if "measured" in low and "where" in low:
                cols = (low.index("measured"), low.index("where"))
            else:
                cols = ()
            continue
        if not cols or set(line) <= set("|-: "):
            continue
        m = re.search(r"\]\(([^)]+)\)", cells[cols[1]])
        rows.append((i, cells[cols[0]], m.group(1) if m else None))
    return rows


@case
def test_every_figure_of_the_readme_table_is_in_the_section_it_links():
    readme = Doc(os.path.join(ROOT, "README.md"))
    rows = results_table(readme)
    problems = [] if rows else ["README.md: no table with `measured` and `where` columns"]
    cache = {}
    for line, cell, target in rows:
        if not target:
            problems.append("README.md:%d: the row links to no section" % line)
            continue
        path, _, anchor = target.partition("#")
        if os.path.normpath(path) not in ("docs/results.md", "docs/performance.md"):
            problems.append("README.md:%d: links %s, not docs/results.md or docs/performance.md"
                            % (line, path))
            continue
        if path not in cache:
            cache[path] = sections(Doc(os.path.join(ROOT, path)))
        text = cache[path].get(anchor)
        if text is None:
            problems.append("README.md:%d: %s has no section #%s" % (line, path, anchor))
            continue
        figures = FIGURE.findall(cell.replace("`", "").replace("*", ""))
        if not figures:
            problems.append("README.md:%d: no figure in the measured cell" % line)
        for fig in figures:
            if not re.search(r"(?<![\d.,/])%s(?![\d/]|[.,]\d)" % re.escape(fig), text):
                problems.append("README.md:%d: %s is not in %s#%s" % (line, fig, path, anchor))
    report(problems, "figures not found where they link")


# --- words ----------------------------------------------------------------

@case
def test_the_docs_stay_within_their_word_counts():
    counts = {d.name: sum(len(line.split()) for line in d.lines)
              for d in docs() if d.name.startswith("docs" + os.sep)}
    total = sum(counts.values())
    results = counts.get(os.path.join("docs", "results.md"), 0)
    print("[  WORDS   ] docs/*.md %d (limit %d), docs/results.md %d (limit %d)"
          % (total, TOTAL_WORDS_MAX, results, RESULTS_WORDS_MAX))
    problems = []
    if total >= TOTAL_WORDS_MAX:
        big = sorted(counts.items(), key=lambda kv: -kv[1])[:3]
        problems.append("docs/*.md: %d words, over %d (largest: %s)"
                        % (total, TOTAL_WORDS_MAX, ", ".join("%s %d" % kv for kv in big)))
    if results >= RESULTS_WORDS_MAX:
        problems.append("docs/results.md: %d words, over %d" % (results, RESULTS_WORDS_MAX))
    report(problems, "word limits exceeded")


def main(argv):
    global IT2, ROOT
    IT2 = os.path.join("build", "venv", "bin", "it2")
    rest = []
    it = iter(argv)
    for a in it:
        if a in ("--it2", "--root"):
            v = next(it, None)
            if v is None:
                print("error: check_docs.py: %s needs a value" % a, file=sys.stderr)
                return 2
            if a == "--it2":
                IT2 = v
            else:
                ROOT = os.path.abspath(v)
        else:
            rest.append(a)
    return cmocka_runner.main(CASES, rest)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
