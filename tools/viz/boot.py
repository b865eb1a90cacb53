"""Put a tool into the project's venv and on the generated LCM types,
using only the standard library, before anything else is imported.

The tools are run from a shell as `tools/render ...`, whose python3 may
lack lcm and matplotlib: then the process re-executes itself with the venv's
interpreter. IT2_VENV and IT2_LCM_PY override where those live (the make
rules pass them).
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VENV = os.environ.get("IT2_VENV") or os.path.join(ROOT, "build", "venv")
LCM_PY = os.environ.get("IT2_LCM_PY") or os.path.join(ROOT, "build", "host", "gen", "py")
# LCM's own default URL: a fixed, well-known place to watch a run.
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"


def fail(tool, msg, status=1):
    print("error: %s: %s" % (tool, msg), file=sys.stderr)
    sys.exit(status)


def enter_venv(tool):
    """Re-exec under the venv's python unless already there; then put the
    generated types on sys.path. Exits with a one-line error when the venv
    or the types are missing."""
    venv_py = os.path.join(VENV, "bin", "python")
    if os.path.realpath(sys.prefix) != os.path.realpath(VENV):
        if not os.access(venv_py, os.X_OK):
            fail(tool, "%s missing: run `make viz` first" % venv_py)
        os.execv(venv_py, [venv_py] + sys.argv)
    if not os.path.isdir(os.path.join(LCM_PY, "it2nav")):
        fail(tool, "%s/it2nav missing: run `make lcm-types` (or `make viz`)" % LCM_PY)
    if LCM_PY not in sys.path:
        sys.path.insert(0, LCM_PY)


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


# Kernel receive buffer a listener asks for: the default (~208 KiB, ~200
# packets at loopback truesize) overflows in a few ms of stall at lockstep
# pace. The kernel caps it at net.core.rmem_max.
RECV_BUF = 8 * 1024 * 1024


def listen_url(url):
    """url with a larger receive buffer for a listener (udpm:// only, and
    only when the URL does not choose one)."""
    if not url.startswith("udpm://") or "recv_buf_size=" in url:
        return url
    return url + ("&" if "?" in url else "?") + "recv_buf_size=%d" % RECV_BUF
