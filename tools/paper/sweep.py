"""The experiment sweep (algorithms x seeds x maps x noise, in parallel,
resumable) and its summary. Layout of a sweep directory DIR:

  DIR/<map>/map.json                           copy of the map file run
  DIR/<map>/shortest.json                      tools/planner's path for it
  DIR/<map>/<algo>/noise<F>/seed<S>/result.json   one tools/experiment run
  DIR/<map>/<algo>/noise<F>/seed<S>/run.log       its stdout and stderr
  DIR/runs.csv  DIR/summary.csv  DIR/summary.md   written by summarize

<map> is the map file's name without .json; <F> the noise as %g.
Definitions of every summary column: docs/results.md.
"""
import concurrent.futures
import csv
import io
import json
import math
import os
import subprocess
import sys
import threading
import time

from . import geometry, planner, stats

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXPERIMENT = os.environ.get("IT2_EXPERIMENT", os.path.join(ROOT, "tools", "experiment"))
ALGO_ORDER = ("it2fnn-q", "fnn-q", "bp-q")
PATH_RATIO_TARGET = 1.2
RUN_TIMEOUT_S = 3600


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


def algo_rank(algo):
    return (ALGO_ORDER.index(algo), algo) if algo in ALGO_ORDER else (len(ALGO_ORDER), algo)


def run_dir(out, key, algo, noise, seed):
    return os.path.join(out, key, algo, noise_label(noise), "seed%d" % seed)


def load_result(path, episodes=None):
    """The parsed result.json, or None when absent, partial or of another
    episode count."""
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
    return r


# ---------------------------------------------------------------- maps

def prepare_map(out, path):
    """Copy the map into DIR/<map>/map.json and plan its shortest path."""
    key = map_key(path)
    d = os.path.join(out, key)
    os.makedirs(d, exist_ok=True)
    with open(path) as f:
        text = f.read()
    copy = os.path.join(d, "map.json")
    if os.path.exists(copy):
        with open(copy) as f:
            if f.read() != text:
                raise UsageError(f"{copy} differs from {path}: another map of the same "
                                 "file name, or the map changed (use another --out)")
    else:
        _write_atomic(copy, text)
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


def _write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


# ---------------------------------------------------------------- running

class Job:
    def __init__(self, out, map_path, key, algo, noise, seed, episodes, sarsa, extra=()):
        self.map_path, self.key, self.algo = map_path, key, algo
        self.noise, self.seed, self.episodes, self.sarsa = noise, seed, episodes, sarsa
        self.extra = list(extra)
        self.dir = run_dir(out, key, algo, noise, seed)

    def name(self):
        return "%s/%s/%s/seed%d" % (self.key, self.algo, noise_label(self.noise), self.seed)

    def command(self):
        cmd = [EXPERIMENT, "--map", self.map_path, "--algo", self.algo,
               "--episodes", str(self.episodes), "--seed", str(self.seed),
               "--noise", repr(self.noise), "--out", self.dir, "--quiet"]
        return cmd + (["--sarsa"] if self.sarsa else []) + self.extra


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
        r = load_result(os.path.join(job.dir, "result.json"), job.episodes) if rc == 0 else None
        if r is not None:
            return r, time.monotonic() - t0, note
        note = f"attempt {attempt} failed (status {rc})"
    return None, time.monotonic() - t0, note


def _describe(r):
    ev = r["eval"]
    fg = r["first_goal_episode"]
    return "eval %s in %d steps, first goal at episode %s" % (
        ev["outcome"], ev["steps"], "none" if fg is None else fg)


def run_sweep(a, out=sys.stdout):
    """Run every missing run of the sweep a (parsed options), then summarize.
    Returns the number of runs that failed."""
    os.makedirs(a.out, exist_ok=True)
    keys = {}
    for path in a.maps:
        if not os.path.isfile(path):
            raise UsageError(f"--maps: {path}: no such map file")
        key = prepare_map(a.out, path)
        if key in keys and keys[key] != path:
            raise UsageError(f"--maps: {keys[key]} and {path} share the name {key}")
        keys[key] = path
    jobs = [Job(a.out, path, key, algo, noise, seed, a.episodes, a.sarsa,
                getattr(a, "experiment_arg", ()))
            for key, path in sorted(keys.items())
            for algo in sorted(a.algos, key=algo_rank)
            for noise in a.noise
            for seed in a.seeds]
    total = len(jobs)
    width = len(str(total))
    lock = threading.Lock()
    done = [0]
    failed = []

    def report(job, text):
        with lock:
            done[0] += 1
            print("[%*d/%d] %s: %s" % (width, done[0], total, job.name(), text), file=out, flush=True)

    todo = []
    for job in jobs:
        r = load_result(os.path.join(job.dir, "result.json"), job.episodes)
        if r is not None:
            report(job, "done before (%s)" % _describe(r))
        else:
            todo.append(job)

    def work(job):
        r, secs, note = _run_job(job)
        if r is None:
            failed.append(job)
            report(job, "FAILED, %s (log: %s)" % (note, os.path.join(job.dir, "run.log")))
        else:
            report(job, "%s (%.1f s%s)" % (_describe(r), secs, ", after a retry" if note else ""))

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        list(pool.map(work, todo))
    summarize(a.out, out)
    if failed:
        print("error: sweep: %d of %d runs failed" % (len(failed), total), file=sys.stderr)
    return len(failed)


# ---------------------------------------------------------------- summary

def collect(out):
    """Every complete run under DIR, sorted: dicts with key (map), algo,
    noise, seed, result. Partial runs are counted in the second value."""
    runs, partial = [], 0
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
                for sl in sorted(os.listdir(ndir)):
                    path = os.path.join(ndir, sl, "result.json")
                    if not sl.startswith("seed") or not os.path.isdir(os.path.join(ndir, sl)):
                        continue
                    r = load_result(path)
                    if r is None:
                        partial += 1
                        continue
                    runs.append({"map": key, "algo": algo, "noise": float(r["noise"]),
                                 "seed": int(r["seed"]), "result": r})
    runs.sort(key=lambda x: (x["map"], algo_rank(x["algo"]), x["noise"], x["seed"]))
    return runs, partial


def reward_ranges(runs):
    """(map, noise) -> (min, max) of the per-episode reward over every
    training episode of every run (all algorithms, all seeds) there."""
    out = {}
    for run in runs:
        k = (run["map"], run["noise"])
        rs = [e["reward"] for e in run["result"]["episodes"]]
        if not rs:
            continue
        lo, hi = out.get(k, (math.inf, -math.inf))
        out[k] = (min(lo, min(rs)), max(hi, max(rs)))
    return out


def normalised_rewards(run, ranges):
    """Per-episode rewards mapped to [0, 1] by the (map, noise) range."""
    lo, hi = ranges.get((run["map"], run["noise"]), (0.0, 0.0))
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
        "map": run["map"], "algo": run["algo"], "noise": run["noise"], "seed": run["seed"],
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
    }


def group_metrics(rows):
    """Summary of the runs of one map x algo x noise."""
    n = len(rows)
    fg = [r["first_goal_episode"] for r in rows if r["first_goal_episode"] is not None]
    ok = [r for r in rows if r["eval_outcome"] == "goal"]
    ratios = [r["path_ratio"] for r in ok if r["path_ratio"] is not None]
    g = {"runs": n, "first_goal_never": n - len(fg)}
    g["first_goal"] = stats.mean_ci(fg)
    g["cum_norm_reward"] = stats.mean_ci([r["cum_norm_reward"] for r in rows])
    g["mean_reward"] = stats.mean_ci([r["mean_reward"] for r in rows if r["mean_reward"] is not None])
    g["eval_success"] = (len(ok),) + stats.wilson(len(ok), n)
    g["eval_steps"] = stats.mean_ci([r["eval_steps"] for r in ok])
    g["train_collisions"] = stats.mean_ci([r["train_collisions"] for r in rows])
    g["path_ratio"] = stats.mean_ci(ratios)
    g["path_ratio_within"] = sum(x <= PATH_RATIO_TARGET for x in ratios)
    return g


RUN_COLUMNS = ("map", "algo", "noise", "seed", "episodes", "first_goal_episode", "train_goals",
               "train_collisions", "train_timeouts", "cum_norm_reward", "mean_reward", "eval_outcome",
               "eval_steps", "eval_sim_time_s", "eval_path_length_m", "shortest_m",
               "path_ratio", "eval_min_clearance_m")
RUN_DIGITS = {"noise": "%g", "cum_norm_reward": "%.4f", "mean_reward": "%.4f", "eval_sim_time_s": "%.1f",
              "eval_path_length_m": "%.4f", "shortest_m": "%.4f", "path_ratio": "%.4f",
              "eval_min_clearance_m": "%.4f"}

SUMMARY_COLUMNS = (
    "map", "algo", "noise", "runs",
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
    for (key, algo, noise), g in groups:
        fn, fm, flo, fhi = g["first_goal"]
        _, cm, clo, chi = g["cum_norm_reward"]
        _, rm, rlo, rhi = g["mean_reward"]
        k, rate, slo, shi = g["eval_success"]
        sn, sm, sl, sh = g["eval_steps"]
        _, tm, tl, th = g["train_collisions"]
        pn, pm, pl, ph = g["path_ratio"]
        rows.append([key, algo, "%g" % noise, str(g["runs"]),
                     str(fn), str(g["first_goal_never"]), _f(fm, "%.2f"), _f(flo, "%.2f"), _f(fhi, "%.2f"),
                     _f(cm), _f(clo), _f(chi), _f(rm), _f(rlo), _f(rhi),
                     str(k), _f(rate), _f(slo), _f(shi),
                     str(sn), _f(sm, "%.1f"), _f(sl, "%.1f"), _f(sh, "%.1f"),
                     _f(tm, "%.2f"), _f(tl, "%.2f"), _f(th, "%.2f"),
                     str(pn), _f(pm), _f(pl), _f(ph), str(g["path_ratio_within"])])
    return rows


def _cell(mean, lo, hi, fmt):
    if mean is None:
        return "-"
    if lo is None:
        return fmt % mean
    return (fmt + " [" + fmt + ", " + fmt + "]") % (mean, lo, hi)


def summary_markdown(groups):
    head = ("| map | algo | noise | runs | first goal episode | never reached | "
            "cum. norm. reward | mean episode reward | greedy success | greedy steps (successful) | "
            "training collisions | path ratio (successful) | ratio <= 1.2 |")
    lines = [head, "|" + "---|" * 13]
    for (key, algo, noise), g in groups:
        fn, fm, flo, fhi = g["first_goal"]
        k, rate, slo, shi = g["eval_success"]
        sn, sm, sl, sh = g["eval_steps"]
        pn = g["path_ratio"][0]
        lines.append("| %s | %s | %g | %d | %s | %d | %s | %s | %s | %s | %s | %s | %s |" % (
            key, algo, noise, g["runs"],
            _cell(fm, flo, fhi, "%.1f") + (" (n=%d)" % fn if fn else ""),
            g["first_goal_never"],
            _cell(*g["cum_norm_reward"][1:], "%.1f"),
            _cell(*g["mean_reward"][1:], "%.2f"),
            "%d/%d %s" % (k, g["runs"], _cell(rate, slo, shi, "%.2f")),
            _cell(sm, sl, sh, "%.0f") + (" (n=%d)" % sn if sn else ""),
            _cell(*g["train_collisions"][1:], "%.1f"),
            _cell(*g["path_ratio"][1:], "%.3f") + (" (n=%d)" % pn if pn else ""),
            "%d/%d" % (g["path_ratio_within"], pn)))
    return "\n".join(lines) + "\n"


def _csv(rows, header):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


def analyse(out):
    """(per-run metrics, [((map, algo, noise), group metrics)], partial count)."""
    runs, partial = collect(out)
    ranges = reward_ranges(runs)
    shortest = {}
    for key in sorted({r["map"] for r in runs}):
        doc = shortest_json(out, key)
        shortest[key] = None if doc is None else doc.get("length_m")
    metrics = [run_metrics(r, ranges, shortest) for r in runs]
    groups = {}
    for m in metrics:
        groups.setdefault((m["map"], m["algo"], m["noise"]), []).append(m)
    ordered = sorted(groups.items(), key=lambda kv: (kv[0][0], algo_rank(kv[0][1]), kv[0][2]))
    return metrics, [(k, group_metrics(v)) for k, v in ordered], partial


def summarize(out, stream=sys.stdout):
    """Write DIR/runs.csv, summary.csv and summary.md; print the Markdown."""
    if not os.path.isdir(out):
        raise UsageError(f"{out}: no such sweep directory")
    metrics, groups, partial = analyse(out)
    runs_rows = [[("" if m[c] is None else RUN_DIGITS.get(c, "%s") % m[c]) for c in RUN_COLUMNS]
                 for m in metrics]
    _write_atomic(os.path.join(out, "runs.csv"), _csv(runs_rows, RUN_COLUMNS))
    _write_atomic(os.path.join(out, "summary.csv"), _csv(summary_rows(groups), SUMMARY_COLUMNS))
    md = summary_markdown(groups)
    _write_atomic(os.path.join(out, "summary.md"), md)
    print(md, end="", file=stream)
    print("summary: %d runs in %d groups -> %s, %s, %s%s" % (
        len(metrics), len(groups), os.path.join(out, "summary.md"),
        os.path.join(out, "summary.csv"), os.path.join(out, "runs.csv"),
        "; %d partial runs ignored" % partial if partial else ""), file=stream)
    return metrics, groups
