"""The firmware's learners against deep RL on the same maps, seeds and
environment-step budgets (docs/results.md, "Deep RL").

  it2 compare firmware --out DIR [--algos it2fnn-q,fnn-q81,bp-q]
        [--seeds 1-10] [--jobs 2]
  it2 compare report --drl DIR --firmware DIR --out DIR

firmware: on each shipped map, it2 run --transport inproc with
--episodes 1500 --eval-every 5 per algorithm and seed (a greedy evaluation
every 5 training episodes, the curve in environment steps: the training
steps done before each); across generated maps, it2 curriculum (10 maps,
10 and 100 episodes each: the 1 x and 10 x budgets) and the greedy run of
its parameters on each shipped map. Resumable.

report: per map, algorithm and budget (1 x = 26,000 environment steps,
IT2FNN-Q's 100 training episodes on the default map; 10 x), over the seeds:
greedy success at the budget (Wilson 95 % interval), Fisher's exact test
against IT2FNN-Q, collisions in training and in greedy runs, the path
against the shortest (it2 planner), the steps until the greedy policy
first reached the goal, wall and CPU time, parameters, bytes and flops per
step. Writes DIR/comparison.md, DIR/comparison.json and DIR/curves.png.
"""
import argparse
import concurrent.futures
import json
import math
import os
import resource
import subprocess
import time

from it2lab.common import algos, cli, paths
from it2lab.study.stats import mean_ci, median_ci, wilson
from it2lab.study.sweep import parse_seeds

ROOT = paths.ROOT

SHIPPED = ("default", "cluttered", "corridor")
UNIT_STEPS = 26000
BUDGETS = (1, 10)
DRL_BUDGETS = BUDGETS + (100,)  # 100 x: deep RL on the default map only
EPISODES = 1500
EVAL_EVERY = 5
COLOR = algos.COLOR
LABEL = algos.LABEL


def timed_run(cmd, log):
    """(status, wall s, cpu s of the children) of cmd, output to log."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    with open(log, "w") as f:
        rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, cwd=ROOT).returncode
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return rc, time.monotonic() - t0, cpu


def firmware_jobs(a):
    exp = paths.it2("run")
    cur = paths.it2("curriculum")
    for algo in a.algos:
        for seed in a.seeds:
            for m in SHIPPED:
                out = os.path.join(a.out, algo, m, "seed%d" % seed)
                yield out, [[*exp, "--map", os.path.join(ROOT, "maps", m + ".json"), "--algo", algo,
                             "--episodes", str(EPISODES), "--eval-every", str(EVAL_EVERY),
                             "--seed", str(seed), "--transport", "inproc", "--quiet",
                             "--out", out]]
            for budget in BUDGETS:
                out = os.path.join(a.out, algo, "mapgen", "%dx" % budget, "seed%d" % seed)
                cmds = [[*cur, "--algo", algo, "--seed", str(seed), "--maps", "10",
                         "--episodes-per-map", str(10 * budget), "--transport", "inproc",
                         "--quiet", "--out", os.path.join(out, "curriculum")]]
                for m in SHIPPED:
                    cmds.append([*exp, "--map", os.path.join(ROOT, "maps", m + ".json"), "--algo",
                                 algo, "--episodes", "0", "--seed", str(seed), "--params-in",
                                 os.path.join(out, "curriculum", "params.bin"), "--transport",
                                 "inproc", "--quiet", "--out", os.path.join(out, "eval", m)])
                yield out, cmds


def firmware(a):
    todo = [(out, cmds) for out, cmds in firmware_jobs(a)
            if not os.path.exists(os.path.join(out, "timing.json"))]
    print("firmware: %d runs to do" % len(todo), flush=True)

    def one(job):
        out, cmds = job
        os.makedirs(out, exist_ok=True)
        wall = cpu = 0.0
        for i, cmd in enumerate(cmds):
            rc, w, c = timed_run(cmd, os.path.join(out, "run%d.log" % i))
            if rc != 0:
                return out, rc
            wall, cpu = wall + w, cpu + c
        with open(os.path.join(out, "timing.json"), "w") as f:
            json.dump({"wall_s": round(wall, 3), "cpu_s": round(cpu, 3)}, f)
        return out, 0

    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for out, rc in pool.map(one, todo):
            print("%s: %s" % (os.path.relpath(out, a.out), "done" if rc == 0 else "failed (%d)" % rc),
                  flush=True)


# ---------------------------------------------------------------- report

def read(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def shortest(m):
    """it2 planner's shortest path on a shipped map, metres."""
    p = subprocess.run(paths.it2("planner", os.path.join(ROOT, "maps", m + ".json")), capture_output=True, text=True,
                       check=True)
    return float(p.stdout.split()[0])


def firmware_points(run_dir):
    """A shipped-map run as {budget: point}, point the greedy policy at the
    last periodic evaluation within the budget, with the training to it."""
    r = read(os.path.join(run_dir, "result.json"))
    t = read(os.path.join(run_dir, "timing.json"))
    if not r or not t:
        return None
    cum = [0]
    for e in r["episodes"]:
        cum.append(cum[-1] + e["steps"])
    total = cum[-1] + sum(e["steps"] for e in r["evals"]) + r["eval"]["steps"]
    curve = [(cum[e["after_episode"]], e) for e in r["evals"]]
    first = next((s for s, e in curve if e["outcome"] == "goal"), None)
    points = {}
    for b in BUDGETS:
        limit = UNIT_STEPS * b
        within = [(s, e) for s, e in curve if s <= limit]
        if not within:
            continue
        s, e = within[-1]
        done = [x for x, c in zip(r["episodes"], cum[1:]) if c <= limit]
        frames = sum(x["steps"] for x in done) + sum(ev["steps"] for st, ev in within)
        share = frames / total if total else 0.0
        points[b] = {"steps": s, "outcome": e["outcome"], "path_length_m": e["path_length_m"],
                     "train_collisions": sum(x["outcome"] == "collision" for x in done),
                     "train_episodes": len(done),
                     "greedy_collisions": sum(ev["outcome"] == "collision" for _, ev in within),
                     "first_goal_steps": first if first is not None and first <= limit else None,
                     "wall_s": t["wall_s"] * share, "cpu_s": t["cpu_s"] * share}
    return points, [(s, e["outcome"] == "goal") for s, e in curve]


def firmware_mapgen(run_dir, m):
    """The greedy run on shipped map m of a curriculum's parameters."""
    r = read(os.path.join(run_dir, "eval", m, "result.json"))
    c = read(os.path.join(run_dir, "curriculum", "result.json"))
    t = read(os.path.join(run_dir, "timing.json"))
    if not r or not c or not t:
        return None
    eps = [e for mp in c["maps"] for e in mp["episodes"]]
    return {"steps": sum(e["steps"] for e in eps), "outcome": r["eval"]["outcome"],
            "path_length_m": r["eval"]["path_length_m"],
            "train_collisions": sum(e["outcome"] == "collision" for e in eps),
            "train_episodes": len(eps), "greedy_collisions": int(r["eval"]["outcome"] == "collision"),
            "first_goal_steps": None, "wall_s": t["wall_s"], "cpu_s": t["cpu_s"]}


def drl_point(r, m):
    evals = [e for e in r["evals"] if e["map"] == m]
    last = evals[-1]
    return {"steps": last["steps"], "outcome": last["outcome"],
            "path_length_m": last["path_length_m"],
            "train_collisions": r["training"]["collisions"],
            "train_episodes": r["training"]["episodes"],
            "greedy_collisions": sum(e["outcome"] == "collision" for e in evals),
            "first_goal_steps": r["greedy_goal_steps"].get(m), "wall_s": r["wall_s"],
            "cpu_s": r["cpu_s"]}


def fisher_p(k1, n1, k2, n2):
    """Two-sided Fisher exact test of k1/n1 against k2/n2."""
    def logc(n, k):
        return math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1)
    K, N = k1 + k2, n1 + n2

    def prob(x):
        return math.exp(logc(n1, x) + logc(n2, K - x) - logc(N, K))
    p0 = prob(k1)
    lo, hi = max(0, K - n2), min(K, n1)
    return min(1.0, sum(prob(x) for x in range(lo, hi + 1) if prob(x) <= p0 * (1 + 1e-9)))


def collect(a):
    """{(map, algo, budget): [point per seed]} and the greedy curves."""
    cells, curves = {}, {}
    if os.path.isdir(a.firmware):
        for algo in sorted(os.listdir(a.firmware)):
            for m in SHIPPED:
                d = os.path.join(a.firmware, algo, m)
                for s in sorted(os.listdir(d)) if os.path.isdir(d) else ():
                    got = firmware_points(os.path.join(d, s))
                    if not got:
                        continue
                    points, curve = got
                    for b, p in points.items():
                        cells.setdefault((m, algo, b), []).append(p)
                    curves.setdefault((m, algo), []).append(curve)
            for b in BUDGETS:
                d = os.path.join(a.firmware, algo, "mapgen", "%dx" % b)
                for s in sorted(os.listdir(d)) if os.path.isdir(d) else ():
                    for m in SHIPPED:
                        p = firmware_mapgen(os.path.join(d, s), m)
                        if p:
                            cells.setdefault(("mapgen:" + m, algo, b), []).append(p)
    if os.path.isdir(a.drl):
        for algo in sorted(os.listdir(a.drl)):
            for m in SHIPPED + ("mapgen",):
                for b in DRL_BUDGETS:
                    d = os.path.join(a.drl, algo, m, "%dx" % b)
                    for s in sorted(os.listdir(d)) if os.path.isdir(d) else ():
                        r = read(os.path.join(d, s, "result.json"))
                        if not r:
                            continue
                        for em in r["eval_maps"]:
                            key = ("mapgen:" + em) if m == "mapgen" else em
                            cells.setdefault((key, algo, b), []).append(drl_point(r, em))
                            if m != "mapgen":
                                # A run's own budget sets its schedules: one line per budget.
                                curves.setdefault((em, "%s@%dx" % (algo, b)), []).append(
                                    [(e["steps"], e["outcome"] == "goal") for e in r["evals"]
                                     if e["map"] == em])
    return cells, curves


def report(a):
    cells, curves = collect(a)
    best = {m: shortest(m) for m in SHIPPED}
    rows = []
    for (m, algo, b), pts in sorted(cells.items()):
        n = len(pts)
        k = sum(p["outcome"] == "goal" for p in pts)
        rate, lo, hi = wilson(k, n)
        ref = cells.get((m, "it2fnn-q", b))
        p_val = (fisher_p(k, n, sum(p["outcome"] == "goal" for p in ref), len(ref))
                 if ref and algo != "it2fnn-q" else None)
        base = m.split(":")[-1]
        ratios = [p["path_length_m"] / best[base] for p in pts if p["outcome"] == "goal"]
        firsts = [p["first_goal_steps"] for p in pts if p["first_goal_steps"] is not None]
        rows.append({"map": m, "algo": algo, "budget": b, "seeds": n, "goals": k,
                     "rate": rate, "lo": lo, "hi": hi, "p_vs_it2fnn_q": p_val,
                     "train_collisions": sum(p["train_collisions"] for p in pts),
                     "train_episodes": sum(p["train_episodes"] for p in pts),
                     "greedy_collisions": sum(p["greedy_collisions"] for p in pts),
                     "path_ratio_median": median_ci(ratios)[1] if ratios else None,
                     "first_goal_steps_median": median_ci(firsts)[1] if firsts else None,
                     "first_goal_found": len(firsts),
                     "wall_s": mean_ci([p["wall_s"] for p in pts])[1],
                     "cpu_s": mean_ci([p["cpu_s"] for p in pts])[1]})
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "comparison.json"), "w") as f:
        json.dump({"rows": rows, "unit_steps": UNIT_STEPS}, f, indent=1)
    lines = ["| map | algorithm | budget | greedy at the goal (95 % CI) | Fisher p vs IT2FNN-Q | "
             "training collisions / episodes | greedy collisions | median path / shortest | "
             "median steps to first greedy goal (seeds) | wall s | CPU s |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %s | %d x | %d/%d (%.2f-%.2f) | %s | %d / %d | %d | %s | %s | %.1f | %.1f |" % (
            r["map"], LABEL.get(r["algo"], r["algo"]), r["budget"], r["goals"], r["seeds"],
            r["lo"], r["hi"], "-" if r["p_vs_it2fnn_q"] is None else "%.3g" % r["p_vs_it2fnn_q"],
            r["train_collisions"], r["train_episodes"], r["greedy_collisions"],
            "-" if r["path_ratio_median"] is None else "%.2f" % r["path_ratio_median"],
            "-" if r["first_goal_steps_median"] is None else "%d (%d)" % (
                r["first_goal_steps_median"], r["first_goal_found"]),
            r["wall_s"], r["cpu_s"]))
    with open(os.path.join(a.out, "comparison.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(a.out, "compact.md"), "w") as f:
        f.write(compact(rows) + "\n")
    print("\n".join(lines))
    plot(curves, os.path.join(a.out, "curves.png"))


def compact(rows):
    """One line per map and algorithm: the 1 x and 10 x budgets side by side
    (100 x, deep RL's alone, is in comparison.md)."""
    by = {}
    for r in rows:
        by.setdefault((r["map"], r["algo"]), {})[r["budget"]] = r
    order = ["it2fnn-q", "fnn-q81", "bp-q", "stream-q", "dqn-default", "ppo-default",
             "dqn-tuned", "ppo-tuned"]
    out = ["| map | algorithm | at the goal, 1 x | 10 x | Fisher p vs IT2FNN-Q (1 x; 10 x) | "
           "path / shortest (1 x) | steps to the first greedy goal (median) | CPU s per 1 x |",
           "|---|---|---|---|---|---|---|---|"]

    def cell(r):
        return "-" if r is None else "%d/%d (%.2f-%.2f)" % (r["goals"], r["seeds"], r["lo"], r["hi"])

    def pv(r):
        return "-" if r is None or r["p_vs_it2fnn_q"] is None else "%.2g" % r["p_vs_it2fnn_q"]
    for (m, algo) in sorted(by, key=lambda k: (k[0], order.index(k[1]) if k[1] in order else 99)):
        b = by[(m, algo)]
        one, ten = b.get(1), b.get(10)
        ref = one or ten
        if ref is None:
            continue
        out.append("| %s | %s | %s | %s | %s; %s | %s | %s | %s |" % (
            m, LABEL.get(algo, algo), cell(one), cell(ten), pv(one), pv(ten),
            "-" if not one or one["path_ratio_median"] is None else "%.2f" % one["path_ratio_median"],
            "-" if ref["first_goal_steps_median"] is None else "{:,}".format(
                int(ref["first_goal_steps_median"])),
            "-" if not one else "%.1f" % one["cpu_s"]))
    return "\n".join(out)


def curve_budget(key):
    """The budget a curve runs to: a deep-RL run's own ("dqn-default@100x"),
    else the firmware's largest."""
    _, _, budget = key.partition("@")
    return int(budget[:-1]) if budget else max(BUDGETS)


def plot(curves, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(SHIPPED), figsize=(15, 4.6), sharey=True)
    top = UNIT_STEPS * max(curve_budget(key) for _, key in curves)
    grid = [int(1000 * (top / 1000) ** (i / 60)) for i in range(61)]
    for ax, m in zip(axes, SHIPPED):
        for (cm, key), runs in sorted(curves.items()):
            if cm != m:
                continue
            algo, _, budget = key.partition("@")
            end = max(s for c in runs for s, _ in c)
            xs, ys = [], []
            for g in grid:
                if g > end:
                    break
                ok = [next((good for s, good in reversed(c) if s <= g), False) for c in runs]
                xs.append(g / 1000)
                ys.append(sum(ok) / len(ok))
            label = LABEL.get(algo, algo) + (" (%s run)" % budget if budget else "")
            ax.plot(xs, ys, label="%s, %d seeds" % (label, len(runs)), color=COLOR.get(algo),
                    ls="--" if budget == "1x" else "-")
        ax.axvline(UNIT_STEPS / 1000, color="grey", lw=0.8, ls=":")
        ax.set_xscale("log")
        ax.set_title(m)
        ax.set_xlabel("environment steps (thousands, log scale)")
    axes[0].set_ylabel("greedy policy at the goal (share of seeds)")
    for ax in axes:
        ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv):
    p = cli.Parser("it2 compare", __doc__)
    sub = p.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("firmware")
    f.add_argument("--out", required=True)
    f.add_argument("--algos", default="it2fnn-q,fnn-q81,bp-q")
    f.add_argument("--seeds", default="1-10")
    f.add_argument("--jobs", type=int, default=2)
    r = sub.add_parser("report")
    r.add_argument("--drl", required=True)
    r.add_argument("--firmware", required=True)
    r.add_argument("--out", required=True)
    a = p.parse_args(argv)
    if a.cmd == "firmware":
        a.algos, a.seeds = a.algos.split(","), parse_seeds(a.seeds)
        return firmware(a)
    return report(a)
