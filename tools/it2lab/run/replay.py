"""Play an LCM log back (lcm-logplayer), so lcm-spy and it2 watch see
the run again.

  it2 replay LOG [--speed X] [--lcm URL] [--channels REGEX] [--verbose]

--speed multiplies the recorded pace (0.1 = ten times slower); --lcm is the
URL to publish on (default LCM's own, where `make spy` and `make watch`
listen). Ends when the log does; the exit status is lcm-logplayer's.
"""
import argparse
import os

from it2lab.common import cli, lcm_url, paths


def main(argv):
    ap = cli.Parser("it2 replay", __doc__)
    ap.add_argument("log")
    ap.add_argument("--speed", type=float, default=1.0, help="pace multiplier (default 1)")
    ap.add_argument("--lcm", default=lcm_url.DEFAULT_URL, help="URL to publish on (default %(default)s)")
    ap.add_argument("--channels", help="GLib regex of the channels to play (default all)")
    ap.add_argument("--verbose", action="store_true", help="print every message played")
    a = ap.parse_args(argv)
    if not a.speed > 0:
        ap.error("--speed must be positive")
    if not os.path.isfile(a.log):
        paths.fail("replay", "%s: no such log file" % a.log, 2)
    exe = paths.native_bin("lcm-logplayer")
    if exe is None:
        paths.fail("replay", "lcm-logplayer not found in %s: run `make lcm`" % paths.VENV)
    cmd = [exe, "--speed=%g" % a.speed, "--lcm-url=" + a.lcm]
    if a.channels:
        cmd.append("--regexp=" + a.channels)
    if a.verbose:
        cmd.append("--verbose")
    print("replay: %s on %s at %gx" % (a.log, a.lcm, a.speed), flush=True)
    # exec: a signal sent to this pid reaches lcm-logplayer itself.
    os.execv(exe, cmd + [a.log])
