"""lcm-spy with the it2nav types on its classpath, so every IT2_* channel
shows decoded (double-click a row for the fields).

  it2 spy [--lcm URL] [lcm-spy options...]

Default URL: LCM's own (udpm://239.255.76.67:7667?ttl=0), where `make run
LCM_URL=...`, `make log WATCH=1` and `it2 replay` publish. IT2_VENV and
IT2_TYPES_JAR override where the wheel and the types' jar are. `make spy`
builds the jar first; this command only checks it is there.
Exit status: lcm-spy's; 1 when lcm-spy, the jar, java or a display is missing.
"""
import argparse
import os
import shutil

from it2lab.common import cli, lcm_url, paths

TYPES_JAR = os.environ.get("IT2_TYPES_JAR") or os.path.join(paths.BUILD, "gen", "java",
                                                              "it2nav_types.jar")


def main(argv):
    p = cli.Parser("it2 spy", __doc__)
    p.add_argument("--lcm", default=lcm_url.DEFAULT_URL, help="LCM URL (default %(default)s)")
    a, rest = p.parse_known_args(argv)
    spy = paths.native_bin("lcm-spy")
    if spy is None:
        paths.fail("spy", "lcm-spy not found under %s: run `make lcm`" % paths.VENV)
    if not os.path.isfile(TYPES_JAR):
        paths.fail("spy", "%s missing: run `make spy` (builds it; needs a JDK)" % TYPES_JAR)
    if shutil.which("java") is None:
        paths.fail("spy", "java not found: run `scripts/deps.sh viz`")
    if not os.environ.get("DISPLAY"):
        paths.fail("spy", "no DISPLAY: run under X (or xvfb-run)")
    print("spy: %s (types: %s)" % (a.lcm, TYPES_JAR), flush=True)
    cp = os.environ.get("CLASSPATH")
    os.environ["CLASSPATH"] = TYPES_JAR + (":" + cp if cp else "")
    # exec, and lcm-spy execs java: this pid is the JVM, a signal to it stops the spy.
    os.execv(spy, [spy, "--lcm-url=" + a.lcm] + rest)
