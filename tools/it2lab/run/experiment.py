"""Run one training experiment: N training episodes then one greedy
evaluation run, the simulator and the controller as two processes on an
LCM URL of their own, or in one process. Prints a progress line per
episode; writes DIR/result.json.

  it2 run --map FILE --algo NAME --episodes N --seed S --out DIR
                   [--transport lcm|inproc] [--lcm URL] [--quiet] [--dry-run]
                   [--params-in FILE] [controller options] [simulator options]

--transport lcm (the default) runs `it2sim` and `it2nav run` over LCM, where
lcm-spy, it2 watch and lcm-logger see the run. --transport inproc runs
build/host/it2inproc: the same firmware and simulator code bound in one
process (hal/inproc), about ten times faster, with nothing on the bus. The
same seed and settings give the same "episodes", "eval" and "evals" on
both; result.json records the transport ("transport", beside "config":
it changes no result), and the config_id leaves it out, so runs of both
compare as one setting.

Every other option is handed on as it is: to the controller (`it2nav run`;
`it2nav config --list-options` lists them) or to the simulator (`it2sim
--list-options`: --noise, --range-origin, ...). This script keeps none of
their defaults or range checks: it asks both programs for the resolved
settings first (`it2nav config`, `it2sim --print-config`), so a bad option
or a bad map ends here with the programs' own one-line error and exit 2,
before anything starts and before anything is written.

result.json records what produced it: `config` (the resolved settings of
both programs), `map_sha256`, `version` (the build's `git describe`) and
`config_id`, a short hash of everything but the seed that identifies the
settings (with --params-in, the parameters' SHA-256 is one of them,
`params_sha256`). Same seed and settings, same bytes.

Every run over LCM is authenticated (docs/reliability.md, "Security"):
this script draws a 32-byte key from the OS for the run, writes it to a
file only the user may read (mode 0600, in a private temporary directory)
and hands its path to both programs (--key-file), which sign every
message with it and drop any message without its tag; the file is removed
when the run ends, also on an error or an interrupt. The key is never on a
command line. result.json records "authenticated" (beside "transport"):
true for LCM runs, and for in-process ones, which have no bus to forge on.

--params-in FILE starts the network from parameters saved by an earlier run
(DIR/params.bin); with --episodes 0 the run is the greedy evaluation of
those parameters alone.

result.json's "complete" is false when the run was cut short: the
controller fell silent (killed, hung) and the simulator ended the episode
as "aborted" (exit status 3). result.json then holds what was done: the
training episodes completed, "eval" null unless the greedy run finished,
and "aborted" (the episode cut short); one line says so, and the status is 3.

Exit status: 0 done, 1 a run failed, 2 bad usage, option or map, 3 the run
is incomplete (result.json written with "complete": false).
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys

from it2lab.common import atomic, cli, lcm_url, lcmwire, paths, provenance

ROOT = paths.ROOT
BUILD = paths.BUILD
SIM = paths.IT2SIM_BIN
CTL = paths.IT2NAV_BIN
INPROC = os.path.join(BUILD, "it2inproc")
TRANSPORTS = ("lcm", "inproc")
# Options this script owns and hands on itself.
OWN = ("map", "algo", "episodes", "seed", "out", "transport", "lcm", "quiet", "verbose",
       "dry-run", "params-in")


def fail(msg, status=1):
    print(f"error: experiment: {msg}", file=sys.stderr)
    sys.exit(status)


def program_options(exe, *args):
    """The run options a program takes, as it lists them."""
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"{exe} {' '.join(args)}: {p.stderr.strip() or 'failed'}")
    return json.loads(p.stdout)


def add_passthrough(p, own):
    """Add every run option the two programs list (but those in own) to
    the parser p, as text, with no default: returns {name: (who, takes)}."""
    for exe in (SIM, CTL):
        if not os.access(exe, os.X_OK):
            fail(f"{exe}: not built (run `make host`)")
    routes = {}
    for who, opts in (("controller", program_options(CTL, "config", "--list-options")),
                      ("simulator", program_options(SIM, "--list-options"))):
        g = p.add_argument_group(f"{who} options (handed on)")
        for o in opts:
            if o["name"] in own or o["name"] in routes:
                continue
            routes[o["name"]] = (who, o["takes_value"])
            dest = "pass_" + o["name"].replace("-", "_")
            if o["takes_value"]:
                g.add_argument("--" + o["name"], dest=dest, metavar=o["metavar"], help=o["help"])
            else:
                g.add_argument("--" + o["name"], dest=dest, action="store_true", help=o["help"])
    return routes


def split_args(a, routes):
    """The arguments for the controller and for the simulator: the seed to
    both, then every handed-on option given to its program."""
    a.ctl_args, a.sim_args = ["--algo", a.algo, "--seed", a.seed], ["--seed", a.seed,
                                                                   "--episodes", a.episodes]
    for name, (who, takes) in routes.items():
        v = getattr(a, "pass_" + name.replace("-", "_"))
        if v is None or v is False:
            continue
        args = ["--" + name] + ([v] if takes else [])
        (a.ctl_args if who == "controller" else a.sim_args).extend(args)
    # A run of no training episode is the greedy run alone: its config says
    # that nothing learned or explored (the greedy run does neither anyway).
    if a.episodes.strip() == "0":
        a.ctl_args += [o for o in ("--no-learn", "--no-explore") if o not in a.ctl_args]


def parse_args(argv):
    p = cli.Parser("it2 run", __doc__,
                   epilog="Options are checked by the programs they go to.")
    p.add_argument("--map", required=True, help="map file (JSON)")
    p.add_argument("--algo", required=True, help="it2fnn-q, fnn-q, fnn-q81 or bp-q")
    p.add_argument("--episodes", required=True, help="training episodes before the greedy run")
    p.add_argument("--seed", required=True, help="seed of the network, exploration and noise")
    p.add_argument("--out", required=True, help="directory of result.json")
    p.add_argument("--transport", choices=TRANSPORTS, default="lcm",
                   help="lcm (default): two processes over LCM, seen on the bus; "
                        "inproc: one process, same results, no bus")
    p.add_argument("--lcm", help="LCM URL (default: a private one); --transport lcm only")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.add_argument("--verbose", action="store_true",
                   help="the controller's counters line even on a clean run")
    p.add_argument("--dry-run", action="store_true",
                   help="print the resolved config and config_id as JSON; run nothing")
    p.add_argument("--params-in", metavar="FILE",
                   help="start from these parameters (an earlier run's params.bin)")
    routes = add_passthrough(p, OWN)
    a = p.parse_args(argv)
    if a.lcm and a.transport != "lcm":
        p.error("--lcm needs --transport lcm")
    split_args(a, routes)
    return a


def refusal(stderr, prog):
    """A program's refusal of an option or map as the user's command's own
    line: "error: it2sim: --episodes ..." becomes "error: it2 run: --episodes
    ...", its hints at the program's --help left out."""
    lines = [l for l in stderr.splitlines() if l.startswith("error: ")]
    if not lines:
        return stderr
    why = re.sub(r"^error: (it2sim|it2nav \w+): ", "", lines[0])
    return "error: %s: %s\n" % (prog, why)


def resolve(a, check_params=True, prog="it2 run"):
    """Both programs' resolved settings (their own checks: exit 2 with
    their one line on a bad option or map, said as prog's), the map's hash,
    the version. With check_params, the controller also checks that
    --params-in's file fits the run."""
    out = {}
    given = check_params and getattr(a, "params_in", None)
    params = ["--params-in", a.params_in] if given else []
    for who, cmd in (("controller", [CTL, "config", *params, *a.ctl_args]),
                     ("simulator", [SIM, "--map", a.map, "--print-config", *a.sim_args])):
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.stderr.write(refusal(p.stderr, prog))
            sys.exit(2)
        out[who] = json.loads(p.stdout)
    map_sha = provenance.file_sha256(a.map)
    versions = sorted({out[w].pop("version") for w in out})
    settings = {"config": out, "map_sha256": map_sha}
    keyed = {"config": provenance.without_seeds(out), "map_sha256": map_sha}
    if getattr(a, "params_in", None):
        try:
            settings["params_sha256"] = provenance.file_sha256(a.params_in)
        except OSError as e:
            fail(f"--params-in: {a.params_in}: {e.strerror}", 2)
        keyed["params_sha256"] = settings["params_sha256"]
    settings["config_id"] = provenance.config_id(keyed)
    settings["version"] = " / ".join(versions)
    # Beside config, which holds the programs' settings: it changes no result.
    settings["transport"] = getattr(a, "transport", "lcm")
    # LCM runs sign every message with the run's key; an in-process run has
    # no bus, so nothing outside the process can reach it.
    settings["authenticated"] = True
    return settings


def progress(proc, quiet):
    """Hand on the progress lines of proc (the simulator's side), unless
    quiet; its exit status."""
    for line in proc.stdout:
        if not quiet:
            print(line, end="", flush=True)
    return proc.wait()


def run(a):
    os.makedirs(a.out, exist_ok=True)
    if a.transport == "inproc":
        return run_inproc(a)
    with lcmwire.key_file() as (key_path, _key):
        return run_lcm(a, key_path)


def run_lcm(a, key_path):
    """The two processes on the URL, signing with the key in key_path."""
    url = a.lcm or lcm_url.private_url(a.seed)
    sim_out = os.path.join(a.out, "sim.json")
    ctl_cmd = [CTL, "run", "--lcm", url, "--key-file", key_path,
               "--params-out", os.path.join(a.out, "params.bin"),
               *(["--params-in", a.params_in] if a.params_in else []),
               *(["--verbose"] if a.verbose else []), *a.ctl_args]
    sim_cmd = [SIM, "--map", a.map, "--lcm", url, "--key-file", key_path, "--out", sim_out,
               *a.sim_args]

    controller = subprocess.Popen(ctl_cmd)
    simulator = None
    try:
        sim_rc = progress(subprocess.Popen(sim_cmd, stdout=subprocess.PIPE, text=True), a.quiet)
        try:
            ctl_rc = controller.wait(timeout=10)
        except subprocess.TimeoutExpired:
            controller.kill()
            ctl_rc = controller.wait()
            print("error: experiment: the controller did not stop after the run", file=sys.stderr)
    finally:
        for proc in (controller, simulator):
            if proc is not None and proc.poll() is None:
                proc.kill()
                proc.wait()
    if sim_rc == 3 and os.path.exists(sim_out):
        return sim_out, False  # the controller fell silent: what was done is in sim_out
    if sim_rc != 0:
        fail(f"the simulator exited with status {sim_rc}")
    if ctl_rc != 0:
        fail(f"the controller exited with status {ctl_rc}")
    return sim_out, True


def run_inproc(a):
    """The run in one process (it2inproc): nothing can fall silent there."""
    if not os.access(INPROC, os.X_OK):
        fail(f"{INPROC}: not built (run `make host`)")
    sim_out = os.path.join(a.out, "sim.json")
    cmd = [INPROC, "--map", a.map, "--out", sim_out, *a.sim_args, "--",
           "--params-out", os.path.join(a.out, "params.bin"),
           *(["--params-in", a.params_in] if a.params_in else []),
           *(["--verbose"] if a.verbose else []), *a.ctl_args]
    rc = progress(subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True), a.quiet)
    if rc != 0:
        fail(f"it2inproc exited with status {rc}")
    return sim_out, True


def greedy_goal_episode(evals):
    """The training episodes done before the first periodic evaluation that
    reached the goal (--eval-every), or None."""
    return next((e["after_episode"] for e in evals if e["outcome"] == "goal"), None)


def result_of(settings, sim_out):
    """result.json's content: the simulator's record and the settings."""
    with open(sim_out) as f:
        sim = json.load(f)
    result = {"map": sim["map"], "algo": settings["config"]["controller"]["algo"]}
    for key in ("seed", "noise", "episodes", "first_goal_episode", "eval", "complete"):
        result[key] = sim[key]
    result["evals"] = sim["evals"]
    result["greedy_goal_episode"] = greedy_goal_episode(sim["evals"])
    if sim.get("aborted"):
        result["aborted"] = sim["aborted"]
    result.update(settings)
    return result


def training_summary(result):
    """What training did, for the run's last line."""
    first = result["first_goal_episode"]
    return (f"first goal at episode {first}" if first is not None
            else "no training episode reached the goal" if result["episodes"]
            else "no training")


def write_result(a, settings, sim_out):
    result = result_of(settings, sim_out)
    path = os.path.join(a.out, "result.json")
    atomic.write_json(path, result)
    return path, result


def on_sigterm(_sig, _frame):
    """SIGTERM as an interrupt, so the run's key file is removed on the way out."""
    raise KeyboardInterrupt


def main(argv):
    signal.signal(signal.SIGTERM, on_sigterm)
    a = parse_args(argv)
    settings = resolve(a)
    if a.dry_run:
        json.dump(settings, sys.stdout, sort_keys=True)
        sys.stdout.write("\n")
        return
    sim_out, complete = run(a)
    path, result = write_result(a, settings, sim_out)
    if not complete or not result["complete"]:
        ab = result.get("aborted") or {}
        steps = ab.get("steps")
        print(f"error: experiment: run incomplete: the controller fell silent in "
              f"{'the greedy run' if ab.get('eval') else 'episode %s' % ab.get('index')} "
              f"after {steps} step{'' if steps == 1 else 's'} ({len(result['episodes'])} "
              f"training episodes done); wrote {path} (\"complete\": false)", file=sys.stderr)
        sys.exit(3)
    ev = result["eval"]
    print(f"eval: {ev['outcome']} in {ev['steps']} steps ({ev['sim_time_s']} s), "
          f"{training_summary(result)}; wrote {path}")
