"""What every `it2` command's parser shares: its module's whole docstring as
the description, each option's default, an example and the exit statuses,
and a bad option as one line naming it (exit 2).

The example and the exit statuses are the command's section of
docs/tools.md (`### it2 NAME`), the commands' reference, so `--help` and
the docs cannot disagree. Standard library only."""
import argparse
import os
import re

from it2lab.common import paths

TOOLS_MD = os.path.join(paths.ROOT, "docs", "tools.md")


def reference(prog, path=TOOLS_MD):
    """(example, exit statuses) of `### prog` in docs/tools.md; "" for
    either that the section lacks (or when the docs are not there)."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError:
        return "", ""
    m = re.search(r"^### %s\n(.*?)(?=^#|\Z)" % re.escape(prog), text, re.S | re.M)
    if not m:
        return "", ""
    body = m.group(1)
    code = re.search(r"^```\n(.*?)^```", body, re.S | re.M)
    exits = re.search(r"^Exit status(?:es)?:\s*(.*?)(?:\n\n|\Z)", body, re.S | re.M)
    return (code.group(1).strip() if code else "",
            " ".join(exits.group(1).split()) if exits else "")


class _Formatter(argparse.RawDescriptionHelpFormatter):
    """The description as written; an option's default where it has one."""

    def _get_help_string(self, action):
        text = action.help or ""
        if (action.option_strings and "%(default)" not in text
                and action.default not in (None, False, argparse.SUPPRESS)):
            text += " (default: %(default)s)"
        return text


class Parser(argparse.ArgumentParser):
    """An `it2 NAME` parser: `Parser("it2 run", __doc__)`; a subcommand's
    parser (add_subparsers) gets its help from add_parser(help=...)."""

    def __init__(self, prog, doc="", epilog=None, **kw):
        example, exits = reference(prog)
        parts = [epilog] if epilog else []
        if example:
            parts.append("example:\n" + "\n".join("  " + line for line in example.splitlines()))
        exits = exits or "1 it failed"
        parts.append("exit status: " + ("" if exits.startswith("0 ") else "0 done; ") + exits +
                     ("" if re.search(r"\b2 ", exits) else "; 2 a bad option"))
        kw.setdefault("formatter_class", _Formatter)
        super().__init__(prog=prog, description=(doc or "").strip(),
                         epilog="\n\n".join(parts), **kw)

    def error(self, message):
        self.exit(2, "error: %s: %s (`%s --help` lists the options)\n"
                  % (self.prog, message, self.prog))
