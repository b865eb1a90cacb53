"""The experiment sweep (algorithms x seeds x maps x noise, in parallel,
resumable) and its summary. Layout of a sweep directory DIR:

  DIR/<map>/map.json                           copy of the map file run
  DIR/<map>/shortest.json                      it2 planner's path for it
  DIR/<map>/<algo>/noise<F>/<id>/config.json   the settings of the runs below
  DIR/<map>/<algo>/noise<F>/<id>/seed<S>/result.json   one it2 run run
  DIR/<map>/<algo>/noise<F>/<id>/seed<S>/run.log       its stdout and stderr
  DIR/runs.csv  DIR/summary.csv  DIR/summary.md   written by summarize

<map> is the map file's name without .json; <F> the noise as %g; <id> the
config_id of it2 run: a 12-hex hash of every resolved setting of
both programs but the seed (algorithm, noise, episodes, reward constants,
every --experiment-arg, ...) and of the map's bytes. Runs of different
settings therefore never share a directory, and a second sweep into the
same DIR with other --experiment-arg's gets config directories of its own.

Before it runs anything, the sweep asks `it2 run --dry-run` for the
config_id of every map x algorithm x noise cell (the seed does not change
it) and for the defaults of every map x algorithm (the same map, algorithm
and episodes, no other option); a bad option or map ends the sweep there
with the programs' one line and exit 2. config.json holds the cell's
resolved config, its defaults, the config_id, the map's hash, the version
and the arguments. A run is done when its result.json parses, has the
episode count asked for and carries the expected config_id; any other is
run again.

The summary groups runs by map x algorithm x noise x config_id: every row
names its config_id and its settings, the resolved settings that differ
from the defaults (a comma-separated list of name=value, the controller's
first; algorithm, noise and seed have columns of their own and are left
out; a name that both programs have is prefixed with controller. or
simulator.; empty, "defaults" in the Markdown, when nothing differs; "?"
without config.json). Rows are sorted by map, algorithm (IT2FNN-Q, FNN-Q,
BP-Q), noise, settings, config_id. The reward normalisation takes its
range over the runs of one map, noise level and setting (the config less
algorithm, noise and seed): every algorithm of one sweep, never the runs of
another setting. seed<S> directories directly under noise<F> (the layout
before config ids) and results whose config_id is not their directory's
are ignored and counted. Definitions of every other summary column:
docs/results.md.
"""
import concurrent.futures
import csv
import io
import json
import math
import os
import re
import subprocess
import sys
import threading
import time

import argparse

from it2lab.common import algos, atomic, cli, geometry, paths
from it2lab.study import engines, planner, stats

ROOT = paths.ROOT
# `it2 run` in this interpreter; IT2_EXPERIMENT names another program that
# takes its arguments (a test's stand-in for a checkout of another build).
EXPERIMENT = [os.environ["IT2_EXPERIMENT"]] if os.environ.get("IT2_EXPERIMENT") else paths.it2("run")
EXPERIMENT_NAME = os.environ.get("IT2_EXPERIMENT") or "it2 run"
ALGO_ORDER = algos.ORDER
PATH_RATIO_TARGET = 1.2
RESUMES = True                 # it2 (cli.py): an interrupted run says it resumes
RUN_TIMEOUT_S = 3600
CONFIG_ID_RE = re.compile(r"[0-9a-f]{12}")
# Settings with columns of their own: left out of the settings column and
# of the setting a reward range is taken over. The type-1 FNN's sizes go
# with the algorithm (fnn-q81's 81 rules, every other run FNN-Q's 1296), so
# that fnn-q81 shares one range with the other algorithms of its setting.
OWN_COLUMNS = {("controller", "algo"), ("controller", "seed"),
               ("simulator", "seed"), ("simulator", "noise"),
               ("controller", "constants.fnn.sets_per_input"),
               ("controller", "constants.fnn.rules")}


class UsageError(Exception):
    pass


# ---------------------------------------------------------------- naming

def parse_seeds(spec):
    """'1-30' or '1,3,5-7' -> sorted distinct ints."""
    seeds = set()
    for part in spec.split(","):
        part = part.strip()
        try:
            if "-" in part[1:]:
                i = part.index("-", 1)
                a, b = int(part[:i]), int(part[i + 1:])
                if b < a:
                    raise ValueError
                seeds.update(range(a, b + 1))
            else:
                seeds.add(int(part))
        except ValueError:
            raise UsageError(f"--seeds: bad range {part!r} (e.g. 1-30 or 1,3,5-7)")
    if any(not 0 <= s <= 0xFFFFFFFF for s in seeds):
        raise UsageError("--seeds: a seed must fit 32 bits")
    return sorted(seeds)


def parse_noise(spec):
    out = set()
    for part in spec.split(","):
        try:
            f = float(part)
        except ValueError:
            raise UsageError(f"--noise: {part!r} is not a number")
        if not 0.0 <= f < 1.0:
            raise UsageError(f"--noise: {part} is not in [0, 1)")
        out.add(f)
    return sorted(out)


def noise_label(f):
    return "noise%g" % f


def map_key(path):
    base = os.path.basename(path)
    return base[:-5] if base.endswith(".json") else base


algo_rank = algos.rank


def config_dir(out, key, algo, noise, config_id):
    return os.path.join(out, key, algo, noise_label(noise), config_id)


def run_dir(out, key, algo, noise, config_id, seed):
    return os.path.join(config_dir(out, key, algo, noise, config_id), "seed%d" % seed)


def load_result(path, episodes=None, config_id=None):
    """The parsed result.json, or None when absent, partial, of another
    episode count or (config_id given) of other settings."""
    try:
        with open(path) as f:
            r = json.load(f)
    except (OSError, ValueError):
        return None
    if not isinstance(r, dict) or not isinstance(r.get("episodes"), list):
        return None
    if not isinstance(r.get("eval"), dict) or "first_goal_episode" not in r:
        return None
    if episodes is not None and len(r["episodes"]) != episodes:
        return None
    if config_id is not None and r.get("config_id") != config_id:
        return None
    return r


# ---------------------------------------------------------------- settings

def _flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flatten(v, prefix + k + "."))
        else:
            out[prefix + k] = v
    return out


def _flat_config(config):
    """{(program, dotted name): value} of a resolved config."""
    return {(who, k): v for who in ("controller", "simulator")
            for k, v in _flatten((config or {}).get(who) or {}).items()}


def _value(v):
    return v if isinstance(v, str) else json.dumps(v, sort_keys=True, separators=(",", ":"))


def settings_text(config, defaults):
    """What config sets differently from defaults: "name=value, ..." (the
    controller's settings first, each program's by name; a name both
    programs have is prefixed with its program), "" when nothing differs,
    "?" when either is unknown. Algorithm, noise and seed are left out."""
    if not isinstance(config, dict) or not isinstance(defaults, dict):
        return "?"
    a, b = _flat_config(config), _flat_config(defaults)
    names = {}
    for who, k in set(a) | set(b):
        names.setdefault(k, set()).add(who)
    parts = []
    for who, k in sorted(set(a) | set(b), key=lambda x: (x[0] != "controller", x[1])):
        if (who, k) in OWN_COLUMNS or ((who, k) in a and (who, k) in b
                                       and a[(who, k)] == b[(who, k)]):
            continue
        label = who + "." + k if len(names[k]) > 1 else k
        parts.append("%s=%s" % (label, _value(a[(who, k)]) if (who, k) in a else "(none)"))
    return ", ".join(parts)


def setting_key(result):
    """The setting of a run less algorithm, noise and seed (canonical JSON):
    the same for every algorithm and noise level of one sweep."""
    flat = {"%s.%s" % wk: v for wk, v in _flat_config(result.get("config")).items()
            if wk not in OWN_COLUMNS}
    return json.dumps(flat, sort_keys=True, separators=(",", ":"))


def load_config(path):
    """config.json of a config directory, or None."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) else None


def _first_error_line(text):
    """The one line to show of a program's stderr: its error line (argparse
    prints usage first), without the leading "error: "."""
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    errs = [ln for ln in lines if "error" in ln] or lines or ["failed"]
    line = errs[-1]
    if line.startswith("error: "):
        return line[len("error: "):]
    return re.sub(r"^(\S+): error: ", r"\1: ", line)


def dry_run(args):
    """it2 run --dry-run with args: its JSON ({"config",
    "config_id", "map_sha256", "version"}); UsageError with the programs'
    one line when it refuses."""
    cmd = EXPERIMENT + list(args) + ["--seed", "0", "--out", os.devnull, "--dry-run"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, stdin=subprocess.DEVNULL,
                           timeout=120)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise UsageError(f"{EXPERIMENT_NAME} --dry-run: {e}")
    if p.returncode != 0:
        raise UsageError(_first_error_line(p.stderr))
    try:
        doc = json.loads(p.stdout)
        if not CONFIG_ID_RE.fullmatch(doc["config_id"]) or not isinstance(doc["config"], dict):
            raise ValueError
    except (ValueError, KeyError, TypeError):
        raise UsageError(f"{EXPERIMENT_NAME} --dry-run: no config_id in its output")
    return doc


# ---------------------------------------------------------------- maps

def check_map(out, path):
    """The map's key; UsageError when DIR already holds another map of that
    name. Writes nothing."""
    if not os.path.isfile(path):
        raise UsageError(f"--maps: {path}: no such map file")
    key = map_key(path)
    copy = os.path.join(out, key, "map.json")
    if os.path.exists(copy):
        with open(path) as f, open(copy) as g:
            if f.read() != g.read():
                raise UsageError(f"{copy} differs from {path}: another map of the same "
                                 "file name, or the map changed (use another --out)")
    return key


def prepare_map(out, path):
    """Copy the map into DIR/<map>/map.json and plan its shortest path."""
    key = check_map(out, path)
    d = os.path.join(out, key)
    os.makedirs(d, exist_ok=True)
    copy = os.path.join(d, "map.json")
    if not os.path.exists(copy):
        with open(path) as f:
            _write_atomic(copy, f.read())
    shortest_json(out, key)
    return key


def shortest_json(out, key):
    """DIR/<map>/shortest.json, planned when absent; None without a map."""
    path = os.path.join(out, key, "shortest.json")
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        pass
    mpath = os.path.join(out, key, "map.json")
    if not os.path.exists(mpath):
        return None
    m = geometry.load_map(mpath)
    p = planner.plan(m)
    doc = {"map": mpath, "radius_m": geometry.ROBOT_RADIUS, "goal_radius_m": geometry.GOAL_RADIUS,
           "length_m": None if p is None else round(p.length_m, 6),
           "straight_m": round(math.dist(m.start, m.goal) - geometry.GOAL_RADIUS, 6),
           "path": [] if p is None else [[round(x, 6), round(y, 6)] for x, y in p.path]}
    _write_atomic(path, json.dumps(doc, separators=(", ", ": ")) + "\n")
    return doc


_write_atomic = atomic.write


# ---------------------------------------------------------------- running

class Cell:
    """One map x algorithm x noise of a sweep: its arguments to
    it2 run and, after resolve(), its config_id and settings."""

    def __init__(self, map_path, key, algo, noise, episodes, sarsa, extra=()):
        self.map_path, self.key, self.algo, self.noise = map_path, key, algo, noise
        self.episodes = episodes
        self.base_args = ["--map", map_path, "--algo", algo, "--episodes", str(episodes)]
        self.args = self.base_args + ["--noise", repr(noise)] + (["--sarsa"] if sarsa else []) \
            + list(extra)
        self.config_id = self.doc = self.defaults = None

    def name(self):
        return "%s/%s/%s" % (self.key, self.algo, noise_label(self.noise))

    def dir(self, out):
        return config_dir(out, self.key, self.algo, self.noise, self.config_id)

    def config_json(self):
        """config.json: the settings of every run of this config directory."""
        return {"config_id": self.config_id, "map_sha256": self.doc["map_sha256"],
                "version": self.doc["version"], "experiment_args": self.args,
                "config": _no_seed(self.doc["config"]), "defaults": _no_seed(self.defaults)}


def _no_seed(config):
    return {who: {k: v for k, v in c.items() if k != "seed"} for who, c in config.items()}


def resolve_cells(cells, jobs=1):
    """Each cell's config_id and defaults from it2 run --dry-run
    (one call per cell, one per map x algorithm for the defaults), in
    parallel. UsageError with the first refusal, in cell order."""
    calls = {}
    for c in cells:
        calls.setdefault(tuple(c.args), None)
        calls.setdefault(tuple(c.base_args), None)

    def ask(args):
        try:
            return dry_run(args)
        except UsageError as e:
            return e

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        answers = dict(zip(calls, pool.map(ask, calls)))
    for c in cells:
        for args in (tuple(c.args), tuple(c.base_args)):
            if isinstance(answers[args], UsageError):
                raise answers[args]
        c.doc = answers[tuple(c.args)]
        c.config_id = c.doc["config_id"]
        c.defaults = answers[tuple(c.base_args)]["config"]
    return cells


def write_config(out, cell):
    """DIR/.../<config_id>/config.json, when absent or not this cell's."""
    path = os.path.join(cell.dir(out), "config.json")
    old = load_config(path)
    if old is not None and old.get("config_id") == cell.config_id and "defaults" in old:
        return path
    os.makedirs(cell.dir(out), exist_ok=True)
    _write_atomic(path, json.dumps(cell.config_json(), sort_keys=True, indent=1) + "\n")
    return path


class Job:
    def __init__(self, out, cell, seed):
        self.cell, self.seed = cell, seed
        self.episodes, self.config_id = cell.episodes, cell.config_id
        self.dir = run_dir(out, cell.key, cell.algo, cell.noise, cell.config_id, seed)

    def name(self):
        return "%s/%s/seed%d" % (self.cell.name(), self.config_id, self.seed)

    def command(self):
        return EXPERIMENT + self.cell.args + ["--seed", str(self.seed), "--out", self.dir,
                                                "--quiet"]

    def load(self):
        return load_result(os.path.join(self.dir, "result.json"), self.episodes, self.config_id)


def _run_job(job):
    """Run one experiment (one retry); returns (result or None, seconds, note)."""
    os.makedirs(job.dir, exist_ok=True)
    t0 = time.monotonic()
    note = ""
    for attempt in (1, 2):
        with open(os.path.join(job.dir, "run.log"), "w" if attempt == 1 else "a") as log:
            try:
                rc = subprocess.run(job.command(), stdout=log, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, timeout=RUN_TIMEOUT_S).returncode
            except subprocess.TimeoutExpired:
                rc = "timeout"
        r = job.load() if rc == 0 else None
        if r is not None:
            return r, time.monotonic() - t0, note
        if rc == 0:
            got = load_result(os.path.join(job.dir, "result.json"))
            rc = "0, but config_id %s, expected %s" % (
                got.get("config_id") if got else None, job.config_id)
        note = f"attempt {attempt} failed (status {rc})"
    return None, time.monotonic() - t0, note


def _describe(r):
    ev = r["eval"]
    fg = r["first_goal_episode"]
    return "eval %s in %d steps, first goal at episode %s" % (
        ev["outcome"], ev["steps"], "none" if fg is None else fg)


def run_sweep(a, out=sys.stdout):
    """Run every missing run of the sweep a (parsed options), then summarize.
    Every cell's settings are resolved first (it2 run --dry-run):
    UsageError, with nothing written, on a bad option or map, or (--engine
    ray) when Ray cannot start or reach its cluster. Returns the number of
    runs that failed."""
    keys = {}
    for path in a.maps:
        key = check_map(a.out, path)
        if key in keys and keys[key] != path:
            raise UsageError(f"--maps: {keys[key]} and {path} share the name {key}")
        keys[key] = path
    # The transport changes no result and no config_id: runs of either count.
    extra = list(getattr(a, "experiment_arg", ())) + ["--transport",
                                                      getattr(a, "transport", "inproc")]
    cells = [Cell(path, key, algo, noise, a.episodes, a.sarsa, extra)
             for key, path in sorted(keys.items())
             for algo in sorted(a.algos, key=algo_rank)
             for noise in a.noise]
    resolve_cells(cells, getattr(a, "jobs", 1))
    jobs = [Job(a.out, c, seed) for c in cells for seed in a.seeds]
    before = {id(job): job.load() for job in jobs}
    todo = [job for job in jobs if before[id(job)] is None]
    engine = None
    if getattr(a, "engine", "local") == "ray" and todo:
        engine = engines.RayEngine(address=getattr(a, "address", None), jobs=a.jobs,
                                   jobs_given=getattr(a, "jobs_given", True), root=ROOT,
                                   timeout_s=RUN_TIMEOUT_S)
        try:
            engine.start()
        except engines.EngineError as e:
            raise UsageError(str(e))
    try:
        return _run_jobs(a, cells, keys, jobs, before, todo, engine, out)
    finally:
        if engine is not None:
            engine.stop()


def _run_jobs(a, cells, keys, jobs, before, todo, engine, out):
    os.makedirs(a.out, exist_ok=True)
    for path in keys.values():
        prepare_map(a.out, path)
    for c in cells:
        write_config(a.out, c)
        print("config %s: %s, %s" % (c.config_id, c.name(),
                                     settings_text(c.doc["config"], c.defaults) or "defaults"),
              file=out, flush=True)
    total = len(jobs)
    width = len(str(total))
    lock = threading.Lock()
    done = [0]
    failed = []

    def report(job, text):
        with lock:
            done[0] += 1
            print("[%*d/%d] %s: %s" % (width, done[0], total, job.name(), text), file=out, flush=True)

    for job in jobs:
        if before[id(job)] is not None:
            report(job, "done before (%s)" % _describe(before[id(job)]))

    def finish(job, r, secs, note, where=None):
        on = ", %s" % where if where else ""
        if r is None:
            failed.append(job)
            report(job, "FAILED, %s%s (log: %s)" % (note, on, os.path.join(job.dir, "run.log")))
        else:
            report(job, "%s (%.1f s%s%s)" % (_describe(r), secs, ", after a retry" if note else "",
                                            on))

    if engine is not None:
        print(engine.status, file=out, flush=True)
        engine.run(todo, finish, load_result)
        print("ray: %d task%s submitted for %d runs" % (
            engine.submitted, "" if engine.submitted == 1 else "s", len(todo)), file=out, flush=True)
    else:
        if getattr(a, "engine", "local") == "ray":
            print("ray: nothing to submit (%d runs done before)" % total, file=out, flush=True)

        def work(job):
            finish(job, *_run_job(job))

        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
            list(pool.map(work, todo))
    summarize(a.out, out, full=a.full)
    if failed:
        print("error: it2 sweep: %d of %d runs failed" % (len(failed), total), file=sys.stderr)
    return len(failed)


# ---------------------------------------------------------------- summary

SKIPPED = (("partial", "partial runs"),
           ("mismatch", "runs whose config_id is not their directory's"),
           ("old_layout", "runs outside a config directory (the layout before config ids)"))


def collect(out):
    """Every complete run under DIR, sorted: dicts with map, algo, noise,
    config_id, settings, setting (setting_key), seed, result. The second
    value counts the runs left out, by SKIPPED's reasons."""
    runs = []
    skipped = {k: 0 for k, _ in SKIPPED}
    for key in sorted(os.listdir(out)) if os.path.isdir(out) else []:
        kdir = os.path.join(out, key)
        if not os.path.isdir(kdir):
            continue
        for algo in sorted(os.listdir(kdir)):
            adir = os.path.join(kdir, algo)
            if not os.path.isdir(adir):
                continue
            for nl in sorted(os.listdir(adir)):
                ndir = os.path.join(adir, nl)
                if not (nl.startswith("noise") and os.path.isdir(ndir)):
                    continue
                for cid in sorted(os.listdir(ndir)):
                    cdir = os.path.join(ndir, cid)
                    if not os.path.isdir(cdir):
                        continue
                    if cid.startswith("seed"):
                        skipped["old_layout"] += 1
                        continue
                    if not CONFIG_ID_RE.fullmatch(cid):
                        continue
                    conf = load_config(os.path.join(cdir, "config.json")) or {}
                    settings = settings_text(conf.get("config"), conf.get("defaults"))
                    for sl in sorted(os.listdir(cdir)):
                        if not sl.startswith("seed") or not os.path.isdir(os.path.join(cdir, sl)):
                            continue
                        r = load_result(os.path.join(cdir, sl, "result.json"))
                        if r is None:
                            skipped["partial"] += 1
                            continue
                        if r.get("config_id") != cid:
                            skipped["mismatch"] += 1
                            continue
                        runs.append({"map": key, "algo": algo, "noise": float(r["noise"]),
                                     "config_id": cid, "settings": settings,
                                     "setting": setting_key(r), "seed": int(r["seed"]),
                                     "result": r})
    runs.sort(key=run_order)
    return runs, skipped


def run_order(run):
    return (run["map"], algo_rank(run["algo"]), run["noise"], run["settings"], run["config_id"],
            run["seed"])


def _range_key(run):
    return (run["map"], run["noise"], run.get("setting", ""))


def reward_ranges(runs):
    """(map, noise, setting) -> (min, max) of the per-episode reward over
    every training episode of every run there (all algorithms, all seeds
    of one setting: see setting_key)."""
    out = {}
    for run in runs:
        k = _range_key(run)
        rs = [e["reward"] for e in run["result"]["episodes"]]
        if not rs:
            continue
        lo, hi = out.get(k, (math.inf, -math.inf))
        out[k] = (min(lo, min(rs)), max(hi, max(rs)))
    return out


def normalised_rewards(run, ranges):
    """Per-episode rewards mapped to [0, 1] by the (map, noise, setting) range."""
    lo, hi = ranges.get(_range_key(run), (0.0, 0.0))
    span = hi - lo
    return [0.5 if span <= 0.0 else (e["reward"] - lo) / span for e in run["result"]["episodes"]]


def run_metrics(run, ranges, shortest):
    r = run["result"]
    eps = r["episodes"]
    ev = r["eval"]
    goal = ev.get("outcome") == "goal"
    sp = shortest.get(run["map"])
    length = ev.get("path_length_m")
    ratio = length / sp if goal and sp and length is not None else None
    return {
        "map": run["map"], "algo": run["algo"], "noise": run["noise"],
        "config_id": run["config_id"], "settings": run["settings"], "seed": run["seed"],
        "episodes": len(eps),
        "first_goal_episode": r["first_goal_episode"],
        "train_goals": sum(e["outcome"] == "goal" for e in eps),
        "train_collisions": sum(e["outcome"] == "collision" for e in eps),
        "train_timeouts": sum(e["outcome"] == "timeout" for e in eps),
        "cum_norm_reward": math.fsum(normalised_rewards(run, ranges)),
        "mean_reward": math.fsum(e["reward"] for e in eps) / len(eps) if eps else None,
        "eval_outcome": ev.get("outcome"),
        "eval_steps": ev.get("steps"),
        "eval_sim_time_s": ev.get("sim_time_s"),
        "eval_path_length_m": length,
        "shortest_m": sp,
        "path_ratio": ratio,
        "eval_min_clearance_m": ev.get("min_clearance_m"),
        "evals": len(r.get("evals") or []),
        "greedy_goal_episode": r.get("greedy_goal_episode"),
    }


def group_metrics(rows):
    """Summary of the runs of one map x algo x noise x config_id."""
    n = len(rows)
    fg = [r["first_goal_episode"] for r in rows if r["first_goal_episode"] is not None]
    ok = [r for r in rows if r["eval_outcome"] == "goal"]
    ratios = [r["path_ratio"] for r in ok if r["path_ratio"] is not None]
    g = {"runs": n, "first_goal_never": n - len(fg), "settings": rows[0]["settings"]}
    g["first_goal"] = stats.mean_ci(fg)
    g["cum_norm_reward"] = stats.mean_ci([r["cum_norm_reward"] for r in rows])
    g["mean_reward"] = stats.mean_ci([r["mean_reward"] for r in rows if r["mean_reward"] is not None])
    g["eval_success"] = (len(ok),) + stats.wilson(len(ok), n)
    g["eval_steps"] = stats.mean_ci([r["eval_steps"] for r in ok])
    g["train_collisions"] = stats.mean_ci([r["train_collisions"] for r in rows])
    g["path_ratio"] = stats.mean_ci(ratios)
    g["path_ratio_within"] = sum(x <= PATH_RATIO_TARGET for x in ratios)
    # Periodic evaluations (it2sim --eval-every): a run whose greedy policy
    # never reached the goal counts as later than any that did.
    probed = [r for r in rows if r["evals"]]
    g["evals"] = sum(r["evals"] for r in probed)
    g["greedy_goal_never"] = sum(r["greedy_goal_episode"] is None for r in probed)
    g["greedy_goal"] = stats.median_ci([math.inf if r["greedy_goal_episode"] is None
                                        else r["greedy_goal_episode"] for r in probed])
    return g


RUN_COLUMNS = ("map", "algo", "noise", "config_id", "settings", "seed", "episodes",
               "first_goal_episode", "train_goals", "train_collisions", "train_timeouts",
               "cum_norm_reward", "mean_reward", "eval_outcome",
               "eval_steps", "eval_sim_time_s", "eval_path_length_m", "shortest_m",
               "path_ratio", "eval_min_clearance_m")
RUN_DIGITS = {"noise": "%g", "cum_norm_reward": "%.4f", "mean_reward": "%.4f", "eval_sim_time_s": "%.1f",
              "eval_path_length_m": "%.4f", "shortest_m": "%.4f", "path_ratio": "%.4f",
              "eval_min_clearance_m": "%.4f"}

SUMMARY_COLUMNS = (
    "map", "algo", "noise", "config_id", "settings", "runs",
    "first_goal_n", "first_goal_never", "first_goal_mean", "first_goal_lo", "first_goal_hi",
    "cum_norm_reward_mean", "cum_norm_reward_lo", "cum_norm_reward_hi",
    "mean_reward_mean", "mean_reward_lo", "mean_reward_hi",
    "eval_success", "eval_success_rate", "eval_success_lo", "eval_success_hi",
    "eval_steps_n", "eval_steps_mean", "eval_steps_lo", "eval_steps_hi",
    "train_collisions_mean", "train_collisions_lo", "train_collisions_hi",
    "path_ratio_n", "path_ratio_mean", "path_ratio_lo", "path_ratio_hi", "path_ratio_within_1.2")


def _f(x, fmt="%.3f"):
    return "" if x is None else fmt % x


def summary_rows(groups):
    rows = []
    for (key, algo, noise, cid), g in groups:
        fn, fm, flo, fhi = g["first_goal"]
        _, cm, clo, chi = g["cum_norm_reward"]
        _, rm, rlo, rhi = g["mean_reward"]
        k, rate, slo, shi = g["eval_success"]
        sn, sm, sl, sh = g["eval_steps"]
        _, tm, tl, th = g["train_collisions"]
        pn, pm, pl, ph = g["path_ratio"]
        rows.append([key, algo, "%g" % noise, cid, g["settings"], str(g["runs"]),
                     str(fn), str(g["first_goal_never"]), _f(fm, "%.2f"), _f(flo, "%.2f"), _f(fhi, "%.2f"),
                     _f(cm), _f(clo), _f(chi), _f(rm), _f(rlo), _f(rhi),
                     str(k), _f(rate), _f(slo), _f(shi),
                     str(sn), _f(sm, "%.1f"), _f(sl, "%.1f"), _f(sh, "%.1f"),
                     _f(tm, "%.2f"), _f(tl, "%.2f"), _f(th, "%.2f"),
                     str(pn), _f(pm), _f(pl), _f(ph), str(g["path_ratio_within"])])
    return rows


def _md(text):
    return text.replace("|", "\\|")


def summary_markdown(groups):
    """Every column: DIR/summary.md, and the printed table with --full."""
    head = ("| map | algo | noise | config | settings | runs | first goal episode | never reached | "
            "cum. norm. reward | mean episode reward | greedy success | greedy steps (successful) | "
            "training collisions | path ratio (successful) | ratio <= 1.2 |")
    lines = [head, "|" + "---|" * 15]
    for (key, algo, noise, cid), g in groups:
        fn = g["first_goal"][0]
        sn = g["eval_steps"][0]
        pn = g["path_ratio"][0]
        lines.append("| %s | %s | %g | %s | %s | %d | %s | %d | %s | %s | %s | %s | %s | %s | %s |" % (
            key, algo, noise, cid, _md(g["settings"] or "defaults"), g["runs"],
            stats.mean_ci_text(g["first_goal"], "%.1f") + (" (n=%d)" % fn if fn else ""),
            g["first_goal_never"],
            stats.mean_ci_text(g["cum_norm_reward"], "%.1f"),
            stats.mean_ci_text(g["mean_reward"], "%.2f"),
            _success_cell(g),
            stats.mean_ci_text(g["eval_steps"], "%.0f") + (" (n=%d)" % sn if sn else ""),
            stats.mean_ci_text(g["train_collisions"], "%.1f"),
            stats.mean_ci_text(g["path_ratio"], "%.3f") + (" (n=%d)" % pn if pn else ""),
            "%d/%d" % (g["path_ratio_within"], pn)))
    return "\n".join(lines) + "\n"


def _success_cell(g):
    k, rate, slo, shi = g["eval_success"]
    return "%d/%d %s" % (k, g["runs"], stats.interval_text(rate, slo, shi, "%.2f"))


def compact_markdown(groups):
    """The printed table by default: what a user compares first (the
    greedy run's success, steps and path, the training's collisions)."""
    lines = ["| map | algo | noise | config | settings | runs | greedy success | "
             "greedy steps | path ratio | ratio <= 1.2 | training collisions |",
             "|" + "---|" * 11]
    for (key, algo, noise, cid), g in groups:
        lines.append("| %s | %s | %g | %s | %s | %d | %s | %s | %s | %d/%d | %s |" % (
            key, algo, noise, cid, _md(g["settings"] or "defaults"), g["runs"],
            _success_cell(g),
            stats.mean_ci_text(g["eval_steps"], "%.0f"),
            stats.mean_ci_text(g["path_ratio"], "%.3f"),
            g["path_ratio_within"], g["path_ratio"][0],
            stats.mean_ci_text(g["train_collisions"], "%.1f")))
    return "\n".join(lines) + "\n"


def _episode(x):
    return "never" if x == math.inf else "%g" % x


def learning_markdown(groups):
    """The table of the groups with periodic evaluations, or ""."""
    probed = [(k, g) for k, g in groups if g["evals"]]
    if not probed:
        return ""
    lines = ["", "Periodic greedy evaluations (it2sim --eval-every): the training episodes "
             "done before the first one that reached the goal, median [95% interval], "
             "over the runs.", "",
             "| map | algo | noise | config | settings | runs | evaluations | "
             "greedy goal episode | never reached |", "|" + "---|" * 9]
    for (key, algo, noise, cid), g in probed:
        n, med, lo, hi = g["greedy_goal"]
        cell = _episode(med) + ("" if lo is None else " [%s, %s]" % (_episode(lo), _episode(hi)))
        lines.append("| %s | %s | %g | %s | %s | %d | %d | %s | %d |" % (
            key, algo, noise, cid, _md(g["settings"] or "defaults"), n, g["evals"], cell,
            g["greedy_goal_never"]))
    return "\n".join(lines) + "\n"


def _csv(rows, header):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


def analyse(out):
    """(per-run metrics, [((map, algo, noise, config_id), group metrics)],
    {reason: count} of the runs left out)."""
    runs, skipped = collect(out)
    ranges = reward_ranges(runs)
    shortest = {}
    for key in sorted({r["map"] for r in runs}):
        doc = shortest_json(out, key)
        shortest[key] = None if doc is None else doc.get("length_m")
    metrics = [run_metrics(r, ranges, shortest) for r in runs]
    groups = {}
    for m in metrics:
        groups.setdefault((m["map"], m["algo"], m["noise"], m["config_id"]), []).append(m)
    ordered = sorted(groups.items(), key=lambda kv: (kv[0][0], algo_rank(kv[0][1]), kv[0][2],
                                                     kv[1][0]["settings"], kv[0][3]))
    return metrics, [(k, group_metrics(v)) for k, v in ordered], skipped


def summarize(out, stream=sys.stdout, full=False):
    """Write DIR/runs.csv, summary.csv and summary.md (every column); print
    the compact table, or with full the whole of summary.md."""
    if not os.path.isdir(out):
        raise UsageError(f"{out}: no such sweep directory")
    metrics, groups, skipped = analyse(out)
    runs_rows = [[("" if m[c] is None else RUN_DIGITS.get(c, "%s") % m[c]) for c in RUN_COLUMNS]
                 for m in metrics]
    _write_atomic(os.path.join(out, "runs.csv"), _csv(runs_rows, RUN_COLUMNS))
    _write_atomic(os.path.join(out, "summary.csv"), _csv(summary_rows(groups), SUMMARY_COLUMNS))
    md = summary_markdown(groups) + learning_markdown(groups)
    _write_atomic(os.path.join(out, "summary.md"), md)
    print(md if full else compact_markdown(groups) + learning_markdown(groups), end="", file=stream)
    print("summary: %d runs in %d groups -> %s (every column%s), %s, %s%s" % (
        len(metrics), len(groups), os.path.join(out, "summary.md"),
        "" if full else "; --full prints them",
        os.path.join(out, "summary.csv"), os.path.join(out, "runs.csv"),
        "".join("; %d %s ignored" % (skipped[k], what) for k, what in SKIPPED if skipped[k])),
        file=stream)
    return metrics, groups


# ---------------------------------------------------------------- the command

USAGE = """Run algorithms x seeds x maps (x noise) through it2 run in
parallel, each run in one process (--transport inproc, the default) or
over a private LCM URL of its own (--transport lcm), and summarize them.

  it2 sweep --algos it2fnn-q,fnn-q,bp-q --seeds 1-30 --maps maps/default.json[,...]
              --episodes 100 [--noise 0,0.05] [--sarsa] [--experiment-arg ARG]...
              [--transport inproc|lcm] [--jobs N] [--engine local|ray [--address HOST:PORT]] --out DIR
  it2 sweep summarize DIR [--full]

Runs are kept apart by their settings: DIR/<map>/<algo>/noise<F>/<id>/
seed<S>/result.json, <id> the config_id that `it2 run --dry-run`
gives for the cell's options (all but the seed: --episodes, --sarsa, every
--experiment-arg, ...), asked for every cell before anything runs (a bad
option or map: exit 2 with the programs' one line). Resumable: a run whose
result.json parses with the episode count and the config_id asked for is
skipped; any other is rerun. A second sweep into DIR with other options
gets config directories and summary rows of its own.

One line per cell (its config_id and what it sets apart from the defaults),
one progress line per finished run; summarize (also run at the end) prints
the compact table (greedy success, steps, path ratio, training
collisions; --full: every column) and writes
DIR/summary.md, DIR/summary.csv and DIR/runs.csv, one row per map x algo x
noise x config_id (the module it2lab.study.sweep describes the layout, the config_id
and settings columns; docs/results.md every other column). Exit status:
0 all runs done, 1 some run failed, 2 bad usage, option or map.

--engine local (the default) runs the experiments here, --jobs at once.
--engine ray runs each as a task on the Ray cluster at --address (`ray
start --head` on a head node), or without --address on a local Ray
instance of --jobs CPUs started for the sweep; the results come back into
DIR, the summary is the same bytes as the local engine's, and runs done
before are never submitted (it2lab.study.engines; docs/tools.md,
"Sweeps on a cluster"). Ray lives in build/venv (`make ray`): without it,
--engine ray ends with one line saying so (exit 2).
"""


def ray_interpreter(argv):
    """With --engine ray: Ray importable here (`make ray`), else the
    EngineError that says what to do."""
    import importlib.util
    if importlib.util.find_spec("ray") is None:   # not imported: engines sets its env first
        engines.import_ray()    # raises EngineError with what to do


def parse_run(argv):
    p = cli.Parser("it2 sweep", USAGE)
    p.add_argument("--algos", required=True, help="comma-separated: it2fnn-q,fnn-q,fnn-q81,bp-q,stream-q")
    p.add_argument("--seeds", required=True, help="1-30 or 1,3,5-7")
    p.add_argument("--maps", required=True, help="comma-separated map files")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--noise", default="0", help="comma-separated fractions, e.g. 0,0.05")
    p.add_argument("--sarsa", action="store_true")
    p.add_argument("--experiment-arg", action="append", default=[], metavar="ARG",
                   help="passed to every `it2 run`, e.g. "
                        "--experiment-arg=--range-origin --experiment-arg=centre")
    p.add_argument("--transport", choices=("inproc", "lcm"), default="inproc",
                   help="inproc (default): each run in one process; lcm: the simulator and "
                        "the controller over LCM (results the same, 10x slower)")
    p.add_argument("--jobs", type=int, default=None,
                   help="runs at once (default: all cores; with --engine ray: the local "
                        "instance's CPUs, or at most N tasks in flight on a cluster)")
    p.add_argument("--engine", choices=engines.ENGINES, default="local",
                   help="local (default): a process pool here; ray: tasks on a Ray cluster")
    p.add_argument("--address", metavar="HOST:PORT",
                   help="with --engine ray: the cluster's address (else a local Ray instance)")
    p.add_argument("--out", required=True)
    p.add_argument("--full", action="store_true",
                   help="print every column of the summary (DIR/summary.md always has them)")
    a = p.parse_args(argv)
    a.jobs_given = a.jobs is not None
    if a.jobs is None:
        a.jobs = os.cpu_count() or 1
    if a.address is not None and a.engine != "ray":
        p.error("--address needs --engine ray")
    a.algos = [x for x in a.algos.split(",") if x]
    bad = [x for x in a.algos if x not in ALGO_ORDER]
    if bad or not a.algos:
        p.error("--algos: unknown %s (choose from %s)" % (",".join(bad) or "none",
                                                           ",".join(ALGO_ORDER)))
    a.maps = [x for x in a.maps.split(",") if x]
    if a.episodes < 1:
        p.error("--episodes must be at least 1")
    if a.jobs < 1:
        p.error("--jobs must be at least 1")
    try:
        a.seeds = parse_seeds(a.seeds)
        a.noise = parse_noise(a.noise)
    except UsageError as e:
        p.error(str(e))
    return a


def main(argv):
    try:
        if argv[:1] == ["summarize"]:
            p = cli.Parser("it2 sweep summarize", "Summarize the sweep directory DIR: write "
                           "DIR/summary.md, summary.csv and runs.csv; print the compact table.")
            p.add_argument("dir", metavar="DIR")
            p.add_argument("--full", action="store_true",
                           help="print every column (DIR/summary.md always has them)")
            a = p.parse_args(argv[1:])
            summarize(a.dir, full=a.full)
            return 0
        if argv[:1] == ["run"]:
            argv = argv[1:]
        a = parse_run(argv)
        if a.engine == "ray":
            ray_interpreter(argv)
        return 1 if run_sweep(a) else 0
    except (UsageError, engines.EngineError) as e:
        print(f"error: it2 sweep: {e}", file=sys.stderr)
        return 2
