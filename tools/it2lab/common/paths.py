"""Where the checkout, its build and its programs are. Every tool asks here,
so each has one name: ROOT, BUILD (IT2_BUILD overrides), VENV (IT2_VENV),
the controller IT2NAV_BIN (IT2NAV_BIN overrides) and the simulator
IT2SIM_BIN. Standard library only."""
import os
import sys

# The package is installed editable (tools/ is on the venv's path), so the
# checkout is where this file is: tools/it2lab/common/ is three levels down.
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
MAPS = os.path.join(ROOT, "maps")
DEFAULT_MAP = os.path.join(MAPS, "default.json")
BUILD = os.environ.get("IT2_BUILD") or os.path.join(ROOT, "build", "host")
VENV = os.environ.get("IT2_VENV") or os.path.join(ROOT, "build", "venv")
IT2NAV_BIN = os.environ.get("IT2NAV_BIN") or os.path.join(BUILD, "it2nav")
IT2SIM_BIN = os.path.join(BUILD, "it2sim")


def it2(*sub):
    """The command line of `it2 SUB...` in this interpreter (the one the
    package is installed in), for a tool that runs another as a process."""
    return [sys.executable, "-m", "it2lab", *sub]


def fail(tool, msg, status=1):
    """One line on stderr naming the tool, then exit."""
    print("error: %s: %s" % (tool, msg), file=sys.stderr)
    sys.exit(status)


def native_bin(name):
    """Path of an LCM program shipped in the wheel (site-packages/bin/NAME):
    the native one, not the venv/bin Python wrapper, so a signal sent to it
    reaches the program itself."""
    lib = os.path.join(VENV, "lib")
    for d in sorted(os.listdir(lib)) if os.path.isdir(lib) else []:
        p = os.path.join(lib, d, "site-packages", "bin", name)
        if os.access(p, os.X_OK):
            return p
    return None
