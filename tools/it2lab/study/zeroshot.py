"""Zero-shot study: train one policy per seed across generated maps
(it2 curriculum), then evaluate each greedily, learning off, on maps it
has never seen: held-out generated maps (it2 mapgen seeds below
1,000,000; curriculum maps are 1,000,000 + 1000 S + i) and shipped maps.

  it2 zeroshot --algo NAME --seeds 1-4 --out DIR [--train-maps N]
                 [--episodes-per-map E] [--eval-maps 1-50]
                 [--shipped maps/default.json,...] [--jobs N]
                 [--transport inproc|lcm] [--eval-arg ARG]...
                 [--trap none|u|dead-end|gap|mixed]
                 [controller and simulator options]
  it2 zeroshot paths DIR --out PNG [--max N]

Every other option (e.g. --detour-stall 0) is it2 run's and goes
to every training run (through it2 curriculum) and every evaluation;
--eval-arg ARG (repeatable) goes to the evaluations only. --trap (it2
mapgen's) puts a trap on every generated map, training and held-out
alike; the held-out maps are then gen-<seed>-<trap>. Layout of DIR:

  DIR/study.json                       the settings (one study per DIR)
  DIR/maps/<map>/map.json, shortest.json   evaluation maps, it2 planner's path
  DIR/seed<S>/curriculum/              it2 curriculum --out (params.bin, result.json)
  DIR/seed<S>/eval/<map>/result.json   it2 run --episodes 0 --params-in
  DIR/summary.json, DIR/summary.md     per policy and overall

<map> is gen-<seed> for a generated map, the file name without .json for a
shipped one. Resumable: a curriculum whose result.json has the maps and
episodes asked for and whose params.bin has the recorded SHA-256 is kept;
an evaluation whose result.json is complete and names that params_sha256
and the map's map_sha256 is kept; anything else is run (again). --jobs runs
at once (2). The options are checked by `it2 run --dry-run` before
anything runs. Exit status: 0 every run done, 1 some run failed (the
summary counts what is there), 2 bad usage or option, or DIR holds a study
of other settings.

`paths DIR` draws the greedy paths of DIR's runs not at the goal (at most
--max, 12, in policy and map order), each on its map with it2 planner's
shortest path dashed; it needs the paper extra (matplotlib).
"""
import argparse
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys

from it2lab.common import algos, atomic, cli, paths, provenance
from it2lab.study import mapgen, stats, sweep

HELD_OUT_BELOW = 1000000       # it2 curriculum's map seeds start here
SHIPPED = "maps/default.json,maps/corridor.json,maps/cluttered.json"
OUTCOMES = ("goal", "collision", "timeout")
RUN_TIMEOUT_S = 3600
RESUMES = True                 # it2 (cli.py): an interrupted run says it resumes


class UsageError(Exception):
    pass


def parse_args(argv):
    p = cli.Parser("it2 zeroshot", __doc__, allow_abbrev=False)
    p.add_argument("--algo", required=True, choices=algos.ORDER)
    p.add_argument("--seeds", required=True, help="training seeds, 1-4 or 1,3 (0..999)")
    p.add_argument("--out", required=True)
    p.add_argument("--train-maps", type=int, default=10, metavar="N",
                   help="generated maps per curriculum (10)")
    p.add_argument("--episodes-per-map", type=int, default=10, metavar="E",
                   help="training episodes on each (10)")
    p.add_argument("--eval-maps", default="1-50",
                   help="held-out it2 mapgen seeds, below 1,000,000 (1-50; '' for none)")
    p.add_argument("--shipped", default=SHIPPED,
                   help="comma-separated map files also evaluated ('' for none)")
    p.add_argument("--transport", choices=("inproc", "lcm"), default="inproc",
                   help="it2 run's for every run: inproc (default) or lcm; changes "
                        "no result, so a study may be resumed with the other")
    p.add_argument("--jobs", type=int, default=2, help="runs at once (2)")
    p.add_argument("--eval-arg", action="append", default=[], metavar="ARG",
                   help="passed to the evaluations only, e.g. --eval-arg=--noise --eval-arg=0.05")
    p.add_argument("--trap", choices=mapgen.TRAP_CHOICES, default="none",
                   help="it2 mapgen's, for every generated map (training and held-out)")
    a, a.args = p.parse_known_args(argv)
    if a.train_maps < 1 or a.episodes_per_map < 1:
        p.error("--train-maps and --episodes-per-map must be at least 1")
    if a.jobs < 1:
        p.error("--jobs must be at least 1")
    try:
        a.seeds = sweep.parse_seeds(a.seeds)
        a.eval_seeds = sweep.parse_seeds(a.eval_maps) if a.eval_maps.strip() else []
    except sweep.UsageError as e:
        p.error(str(e).replace("--seeds", "--seeds/--eval-maps"))
    if any(s > 999 for s in a.seeds):
        p.error("--seeds: a training seed must be in 0..999 (it2 curriculum)")
    if any(s >= HELD_OUT_BELOW for s in a.eval_seeds):
        p.error("--eval-maps: held-out map seeds must be below 1,000,000 "
                "(the curriculum trains on 1,000,000 and up)")
    a.shipped = [x for x in a.shipped.split(",") if x]
    for i, m in enumerate(a.shipped):
        if not os.path.isfile(m) and os.path.isfile(os.path.join(sweep.ROOT, m)):
            a.shipped[i] = os.path.join(sweep.ROOT, m)    # the checkout's maps/, from elsewhere
        elif not os.path.isfile(m):
            p.error(f"--shipped: {m}: no such map file")
    if not a.eval_seeds and not a.shipped:
        p.error("nothing to evaluate (--eval-maps and --shipped both empty)")
    return a


def settings_of(a):
    s = {"algo": a.algo, "train_maps": a.train_maps, "episodes_per_map": a.episodes_per_map,
         "args": a.args, "eval_args": a.eval_arg}
    if a.trap != "none":     # a study without traps keeps the settings it had
        s["trap"] = a.trap
    return s


def write_json(path, doc):
    atomic.write_json(path, doc, indent=1, sort_keys=True)


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def claim_dir(a):
    """DIR/study.json, or UsageError when DIR holds a study of other settings."""
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "study.json")
    mine = settings_of(a)
    have = read_json(path)
    if have is not None and have != mine:
        raise UsageError(f"{path}: DIR holds a study of other settings ({json.dumps(have)}); "
                         "use another --out")
    write_json(path, mine)


def check_options(a):
    """it2 run --dry-run with the options: its one line and exit 2 on a bad one."""
    probe = a.shipped[0] if a.shipped else os.path.join(sweep.ROOT, "maps", "default.json")
    cmd = sweep.EXPERIMENT + ["--dry-run", "--map", probe, "--algo", a.algo,
           "--episodes", "0", "--seed", str(a.seeds[0]), "--out", os.devnull,
           *a.args, *a.eval_arg]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise UsageError(p.stderr.strip().splitlines()[-1] if p.stderr.strip()
                         else "it2 run --dry-run failed")


# ---------------------------------------------------------------- maps

def prepare_maps(a, pool):
    """[(key, kind)] of the evaluation maps, each in DIR/maps/<key>/ with its
    shortest path; generated ones drawn by it2 mapgen when absent."""
    maps_dir = os.path.join(a.out, "maps")
    keys = []
    for path in a.shipped:
        keys.append((sweep.prepare_map(maps_dir, path), "shipped"))

    def gen(seed):
        key = mapgen.map_name(seed, a.trap)
        d = os.path.join(maps_dir, key)
        mpath = os.path.join(d, "map.json")
        if not os.path.exists(mpath):
            os.makedirs(d, exist_ok=True)
            p = subprocess.run(paths.it2("mapgen") + ["--seed", str(seed), "--trap", a.trap,
                                "--out", mpath], capture_output=True, text=True)
            if p.returncode != 0:
                raise UsageError(p.stderr.strip() or f"mapgen --seed {seed} failed")
        sweep.shortest_json(maps_dir, key)
        return key

    gens = list(pool.map(gen, a.eval_seeds))
    return [(k, "generated") for k in gens] + keys


# ---------------------------------------------------------------- runs

def curriculum_dir(a, seed):
    return os.path.join(a.out, "seed%d" % seed, "curriculum")


def eval_dir(a, seed, key):
    return os.path.join(a.out, "seed%d" % seed, "eval", key)


def curriculum_done(a, seed):
    """The curriculum's result.json when complete for these settings, else None."""
    d = curriculum_dir(a, seed)
    r = read_json(os.path.join(d, "result.json"))
    if not isinstance(r, dict) or r.get("algo") != a.algo or r.get("seed") != seed:
        return None
    maps = r.get("maps")
    if not isinstance(maps, list) or len(maps) != a.train_maps:
        return None
    if any(len(m.get("episodes", [])) != a.episodes_per_map for m in maps):
        return None
    try:
        if provenance.file_sha256(os.path.join(d, "params.bin")) != r.get("params_sha256"):
            return None
    except OSError:
        return None
    return r


def eval_done(a, seed, key, params_sha):
    r = sweep.load_result(os.path.join(eval_dir(a, seed, key), "result.json"), episodes=0)
    if r is None or not r.get("complete") or r.get("params_sha256") != params_sha:
        return None
    mpath = os.path.join(a.out, "maps", key, "map.json")
    if r.get("map_sha256") != provenance.file_sha256(mpath):
        return None
    return r


def run_logged(cmd, out_dir):
    """Run cmd, its output in out_dir/run.log; the exit status."""
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "run.log"), "w") as log:
        log.write("$ " + " ".join(cmd) + "\n")
        log.flush()
        try:
            return subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT,
                                  stdin=subprocess.DEVNULL, timeout=RUN_TIMEOUT_S).returncode
        except subprocess.TimeoutExpired:
            log.write(f"error: it2 zeroshot: run took more than {RUN_TIMEOUT_S} s\n")
            return "timeout"


def train(a, seed):
    d = curriculum_dir(a, seed)
    shutil.rmtree(d, ignore_errors=True)     # a partial curriculum starts again
    log_dir = os.path.dirname(d)
    cmd = paths.it2("curriculum") + ["--algo", a.algo, "--seed", str(seed),
           "--out", d, "--maps", str(a.train_maps), "--episodes-per-map",
           str(a.episodes_per_map), "--quiet", "--transport", a.transport,
           "--trap", a.trap, *a.args]
    rc = run_logged(cmd, log_dir)
    return rc == 0 and curriculum_done(a, seed) is not None


def evaluate(a, seed, key):
    d = eval_dir(a, seed, key)
    cmd = sweep.EXPERIMENT + ["--map", os.path.join(a.out, "maps", key, "map.json"),
           "--algo", a.algo, "--episodes", "0", "--seed", str(seed), "--params-in",
           os.path.join(curriculum_dir(a, seed), "params.bin"), "--out", d, "--quiet",
           "--transport", a.transport, *a.args, *a.eval_arg]
    return run_logged(cmd, d) == 0


def run_study(a, maps, pool, out=sys.stdout):
    """Train what is not done, evaluate what is not done; False when a run failed."""
    trains = [s for s in a.seeds if curriculum_done(a, s) is None]
    evals_todo = {}
    for s in a.seeds:
        r = curriculum_done(a, s)
        evals_todo[s] = [k for k, _ in maps
                         if r is None or eval_done(a, s, k, r["params_sha256"]) is None]
    n_eval = sum(len(v) for v in evals_todo.values())
    print(f"zeroshot: {a.algo}, {len(a.seeds)} polic{'y' if len(a.seeds) == 1 else 'ies'} x "
          f"{len(maps)} maps: {len(trains)} curricula and {n_eval} evaluations to run "
          f"({len(a.seeds) - len(trains)} curricula done)", flush=True)
    ok = True
    pending = {}
    for s in a.seeds:
        if s in trains:
            pending[pool.submit(train, a, s)] = ("train", s, None)
        else:
            for k in evals_todo[s]:
                pending[pool.submit(evaluate, a, s, k)] = ("eval", s, k)
    left = dict(evals_todo)
    while pending:
        done, _ = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
        for f in done:
            what, s, k = pending.pop(f)
            good = f.result()
            if what == "train":
                if not good:
                    ok = False
                    print(f"seed {s}: curriculum FAILED (see "
                          f"{os.path.join(a.out, 'seed%d' % s, 'run.log')})", flush=True)
                    continue
                r = curriculum_done(a, s)
                g = sum(m["eval"]["outcome"] == "goal" for m in r["maps"])
                print(f"seed {s}: curriculum done ({a.train_maps} maps x {a.episodes_per_map} "
                      f"episodes, greedy at the goal on {g}/{a.train_maps} training maps)",
                      flush=True)
                for k2 in evals_todo[s]:
                    pending[pool.submit(evaluate, a, s, k2)] = ("eval", s, k2)
                continue
            if not good:
                ok = False
                print(f"seed {s}: evaluation on {k} FAILED (see "
                      f"{os.path.join(eval_dir(a, s, k), 'run.log')})", flush=True)
            left[s] = [x for x in left[s] if x != k]
            if not left[s]:
                print(f"seed {s}: evaluations done", flush=True)
    return ok


# ---------------------------------------------------------------- summary

def eval_record(a, seed, key, shortest_m, params_sha):
    r = eval_done(a, seed, key, params_sha) if params_sha else None
    if r is None:
        return {"map": key, "outcome": None}
    ev = r["eval"]
    length = ev.get("path_length_m")
    goal = ev.get("outcome") == "goal"
    return {"map": key, "outcome": ev.get("outcome"), "steps": ev.get("steps"),
            "path_length_m": length, "shortest_m": shortest_m,
            "path_ratio": round(length / shortest_m, 6) if goal and shortest_m and length else None,
            "min_clearance_m": ev.get("min_clearance_m"), "config_id": r["config_id"],
            "map_sha256": r["map_sha256"], "params_sha256": r["params_sha256"],
            "version": r["version"]}


def tally(evals):
    """Goal rate (Wilson), collisions, timeouts, path ratio (t interval) of runs."""
    done = [e for e in evals if e["outcome"] is not None]
    k = sum(e["outcome"] == "goal" for e in done)
    rate, lo, hi = stats.wilson(k, len(done))
    ratios = [e["path_ratio"] for e in done if e["path_ratio"] is not None]
    pn, pm, pl, ph = stats.mean_ci(ratios)
    return {"runs": len(done), "missing": len(evals) - len(done), "goal": k,
            "goal_rate": rate, "goal_lo": lo, "goal_hi": hi,
            "collisions": sum(e["outcome"] == "collision" for e in done),
            "timeouts": sum(e["outcome"] == "timeout" for e in done),
            "other": sum(e["outcome"] not in OUTCOMES for e in done),
            "path_ratio_n": pn, "path_ratio_mean": pm, "path_ratio_lo": pl,
            "path_ratio_hi": ph}


def training_record(r):
    eps = [e for m in r["maps"] for e in m["episodes"]]
    return {"episodes": len(eps), "goals": sum(e["outcome"] == "goal" for e in eps),
            "collisions": sum(e["outcome"] == "collision" for e in eps),
            "timeouts": sum(e["outcome"] == "timeout" for e in eps),
            "greedy_goals_on_training_maps": sum(m["eval"]["outcome"] == "goal" for m in r["maps"]),
            "config": r["config"], "config_id": r["config_id"], "version": r["version"]}


def summarize(a, maps, argv):
    shortest = {k: (sweep.shortest_json(os.path.join(a.out, "maps"), k) or {}).get("length_m")
                for k, _ in maps}
    gen = [k for k, kind in maps if kind == "generated"]
    shipped = [k for k, kind in maps if kind == "shipped"]
    policies, all_evals = [], []
    for s in a.seeds:
        r = curriculum_done(a, s)
        psha = r["params_sha256"] if r else None
        evals = [eval_record(a, s, k, shortest[k], psha) for k, _ in maps]
        for e in evals:
            e["seed"] = s
        all_evals += evals
        policies.append({
            "seed": s, "params_sha256": psha, "training": training_record(r) if r else None,
            "generated": tally([e for e in evals if e["map"] in gen]),
            "shipped": {k: tally([e for e in evals if e["map"] == k]) for k in shipped},
            "evals": evals})
    overall = {"generated": tally([e for e in all_evals if e["map"] in gen]),
               "shipped": {k: tally([e for e in all_evals if e["map"] == k]) for k in shipped},
               "all": tally(all_evals),
               "training_collisions": sum(p["training"]["collisions"] for p in policies
                                          if p["training"])}
    versions = sorted({e["version"] for e in all_evals if e.get("version")} |
                      {p["training"]["version"] for p in policies if p["training"]})
    maps_doc = [{"map": k, "kind": kind, "shortest_m": shortest[k],
                 "map_sha256": provenance.file_sha256(os.path.join(a.out, "maps", k, "map.json"))}
                for k, kind in maps]
    doc = {"command": ["it2", "zeroshot", *argv], "settings": settings_of(a), "seeds": a.seeds,
           "eval_map_seeds": a.eval_seeds, "maps": maps_doc, "versions": versions,
           "policies": policies, "overall": overall}
    write_json(os.path.join(a.out, "summary.json"), doc)
    md = markdown(doc, gen, shipped)
    atomic.write(os.path.join(a.out, "summary.md"), md)
    return doc, md


def rate_cell(t):
    if not t["runs"]:
        return "-"
    return "%d/%d %.2f [%.2f, %.2f]" % (t["goal"], t["runs"], t["goal_rate"], t["goal_lo"],
                                        t["goal_hi"])


def ratio_cell(t):
    if not t["path_ratio_n"]:
        return "-"
    if t["path_ratio_lo"] is None:
        return "%.3f (n=1)" % t["path_ratio_mean"]
    return "%.3f [%.3f, %.3f] (n=%d)" % (t["path_ratio_mean"], t["path_ratio_lo"],
                                         t["path_ratio_hi"], t["path_ratio_n"])


def shipped_cell(t, single):
    """One policy's run on a shipped map: its outcome (and path ratio); several: k/n."""
    if not t["runs"]:
        return "-"
    if not single:
        return rate_cell(t)
    if t["goal"]:
        return "goal (%.2f x)" % t["path_ratio_mean"] if t["path_ratio_n"] else "goal"
    return "**collision**" if t["collisions"] else "timeout" if t["timeouts"] else "other"


def markdown(doc, gen, shipped):
    st = doc["settings"]
    lines = ["# Zero-shot: %s, curriculum of %d generated maps x %d episodes" % (
        st["algo"], st["train_maps"], st["episodes_per_map"]), "",
        "    " + " ".join(doc["command"]), "",
        "Held-out generated maps: %d (mapgen seeds %s); shipped: %s. Version: %s." % (
            len(gen), sweep_seeds_text(doc["eval_map_seeds"]), ", ".join(shipped) or "none",
            ", ".join(doc["versions"]) or "?"), ""]
    head = (["policy", "params", "training: goals, collisions", "generated: goal",
             "collisions", "timeouts", "path ratio (goal)"] + shipped)
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p in doc["policies"]:
        t = p["training"]
        tr = ("%d/%d, %d" % (t["goals"], t["episodes"], t["collisions"])) if t else "missing"
        g = p["generated"]
        lines.append("| " + " | ".join(
            ["seed %d" % p["seed"], (p["params_sha256"] or "-")[:12], tr, rate_cell(g),
             str(g["collisions"]), str(g["timeouts"]), ratio_cell(g)] +
            [shipped_cell(p["shipped"][k], True) for k in shipped]) + " |")
    o = doc["overall"]
    g = o["generated"]
    tc = o["training_collisions"]
    lines.append("| " + " | ".join(
        ["**all %d**" % len(doc["policies"]), "", "%d collisions" % tc, rate_cell(g),
         str(g["collisions"]), str(g["timeouts"]), ratio_cell(g)] +
        [shipped_cell(o["shipped"][k], False) for k in shipped]) + " |")
    fails = [e for p in doc["policies"] for e in p["evals"]
             if e["outcome"] is not None and e["outcome"] != "goal"]
    missing = sum(e["outcome"] is None for p in doc["policies"] for e in p["evals"])
    lines += ["", "Runs not at the goal: %d%s." % (len(fails), "" if not missing else
                                                   " (%d runs missing)" % missing)]
    if fails:
        lines += ["", "| policy | map | outcome | steps | min clearance (m) |", "|---|---|---|---|---|"]
        for e in fails:
            lines.append("| seed %d | %s | %s | %s | %s |" % (
                e["seed"], e["map"], e["outcome"], e["steps"],
                "-" if e["min_clearance_m"] is None else "%.3f" % e["min_clearance_m"]))
    return "\n".join(lines) + "\n"


def sweep_seeds_text(seeds):
    """[1, 2, 3, 5] -> '1-3, 5'."""
    out, i = [], 0
    while i < len(seeds):
        j = i
        while j + 1 < len(seeds) and seeds[j + 1] == seeds[j] + 1:
            j += 1
        out.append(str(seeds[i]) if i == j else "%d-%d" % (seeds[i], seeds[j]))
        i = j + 1
    return ", ".join(out) or "none"


def draw_failures(argv):
    p = argparse.ArgumentParser(prog="it2 zeroshot paths", allow_abbrev=False)
    p.add_argument("dir")
    p.add_argument("--out", required=True, help="the PNG to write")
    p.add_argument("--max", type=int, default=12, help="panels at most (12)")
    a = p.parse_args(argv)
    doc = read_json(os.path.join(a.dir, "summary.json"))
    if doc is None:
        print(f"error: it2 zeroshot: {a.dir}/summary.json: no study summary there", file=sys.stderr)
        return 2
    from it2lab.common import geometry
    from it2lab.common.extras import need
    from it2lab.study import figures
    need(figures.plt)
    plt = figures.plt
    fails = [e for q in doc["policies"] for e in q["evals"]
             if e["outcome"] not in (None, "goal")][:max(1, a.max)]
    if not fails:
        print(f"zeroshot: every run of {a.dir} is at the goal: nothing to draw")
        return 0
    cols = min(4, len(fails))
    rows = (len(fails) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.6 * rows), squeeze=False)
    for ax in axes.flat[len(fails):]:
        ax.set_visible(False)
    maps_dir = os.path.join(a.dir, "maps")
    for ax, e in zip(axes.flat, fails):
        figures.draw_map(ax, geometry.load_map(os.path.join(maps_dir, e["map"], "map.json")))
        short = sweep.shortest_json(maps_dir, e["map"])
        if short and short.get("path"):
            ax.plot(*zip(*short["path"]), linestyle="--", color="black", linewidth=1.0, zorder=3)
        r = read_json(os.path.join(eval_dir(argparse.Namespace(out=a.dir), e["seed"], e["map"]),
                                   "result.json"))
        path = (r or {}).get("eval", {}).get("path")
        if path:
            ax.plot(*zip(*path), color=figures.OUTCOME_COLOR.get(e["outcome"], "0.5"),
                    linewidth=1.4, zorder=3)
        ax.set_title("%s, policy seed %d: %s in %d steps" % (e["map"], e["seed"], e["outcome"],
                                                              e["steps"]), fontsize=8)
    st = doc["settings"]
    fig.suptitle("%s, %d maps x %d episodes%s: greedy runs not at the goal" % (
        st["algo"], st["train_maps"], st["episodes_per_map"],
        (" (" + " ".join(st["args"]) + ")") if st["args"] else ""), fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110, metadata=figures.PNG_META)
    plt.close(fig)
    print(f"zeroshot: {len(fails)} paths drawn; wrote {a.out}")
    return 0


def main(argv):
    if argv[:1] == ["paths"]:
        return draw_failures(argv[1:])
    a = parse_args(argv)
    try:
        check_options(a)
        claim_dir(a)
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            maps = prepare_maps(a, pool)
            ok = run_study(a, maps, pool)
    except (UsageError, sweep.UsageError) as e:
        print(f"error: it2 zeroshot: {e}", file=sys.stderr)
        return 2
    doc, _ = summarize(a, maps, argv)
    g, o = doc["overall"]["generated"], doc["overall"]
    ship = "; ".join("%s %d/%d" % (k, t["goal"], t["runs"]) for k, t in o["shipped"].items())
    gen = (f"generated {g['goal']}/{g['runs']} at the goal, {g['collisions']} collisions, "
           f"{g['timeouts']} timeouts; " if a.eval_seeds else "")
    print(f"zeroshot: {gen}{ship or 'no shipped maps'}; wrote {os.path.join(a.out, 'summary.md')}")
    return 0 if ok else 1
