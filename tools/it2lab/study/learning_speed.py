"""How soon the greedy policy reaches the goal, from the periodic
evaluations (it2sim --eval-every) of one or more sweep directories.

  it2 learning-speed DIR [DIR...] [--map default] [--algo A[,B]] [--png FILE]

For every map x algo x noise x config_id with evaluations: per number of
training episodes done, the fraction of runs whose evaluation then reached
the goal, and the fraction whose greedy policy had reached it by then
(greedy_goal_episode <= n); printed as a Markdown table at a few episode
counts, and drawn as two panels into --png (needs the paper extra, matplotlib). Exit status: 0,
2 when no run with evaluations is found.
"""
import argparse
import math
import sys

from it2lab.study import stats, sweep
from it2lab.common import cli

SHOWN = (1, 2, 3, 5, 10, 20, 50, 100)


def curves(runs):
    """{after_episode: (runs at the goal then, runs evaluated then)} and
    the sorted greedy_goal_episode of each run (inf: never)."""
    at = {}
    firsts = []
    for run in runs:
        r = run["result"]
        for e in r["evals"]:
            k, n = at.get(e["after_episode"], (0, 0))
            at[e["after_episode"]] = (k + (e["outcome"] == "goal"), n + 1)
        g = r.get("greedy_goal_episode")
        firsts.append(math.inf if g is None else g)
    return dict(sorted(at.items())), sorted(firsts)


def groups(dirs, map_key, algos):
    out = {}
    for d in dirs:
        runs, _ = sweep.collect(d)
        for run in runs:
            if (run["result"].get("evals") and (map_key is None or run["map"] == map_key)
                    and (not algos or run["algo"] in algos)):
                key = (run["map"], run["algo"], run["noise"], run["config_id"], run["settings"])
                out.setdefault(key, []).append(run)
    return out


def label(key):
    m, algo, noise, _, settings = key
    if "eval_random=1" in (settings or ""):
        return "%s, noise %g: random policy (%s training, %s)" % (m, noise, algo, settings)
    return "%s, %s, noise %g: %s" % (m, algo, noise, settings or "defaults")


def table(found):
    lines = ["| map | algo | noise | settings | runs | greedy goal episode | "
             + " | ".join("n=%d" % n for n in SHOWN) + " |",
             "|" + "---|" * (6 + len(SHOWN))]
    for key, runs in sorted(found.items()):
        at, firsts = curves(runs)
        _, med, lo, hi = stats.median_ci(firsts)
        fmt = lambda x: "never" if x == math.inf else "%g" % x  # noqa: E731
        cell = fmt(med) + ("" if lo is None else " [%s, %s]" % (fmt(lo), fmt(hi)))
        cols = []
        for n in SHOWN:
            k, m = at.get(n, (0, 0))
            cols.append("-" if m == 0 else "%.2f / %.2f" % (
                k / m, sum(f <= n for f in firsts) / len(firsts)))
        lines.append("| %s | %s | %g | %s | %d | %s | %s |" % (
            key[0], key[1], key[2], key[4] or "defaults", len(runs), cell, " | ".join(cols)))
    return "\n".join(lines) + "\n"


def draw(found, path):
    import matplotlib    # the paper extra; `it2` names its make target when it is missing
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8), sharex=True)
    for key, runs in sorted(found.items()):
        at, firsts = curves(runs)
        xs = list(at)
        a.plot(xs, [at[x][0] / at[x][1] for x in xs], label=label(key), lw=1.4)
        b.step(xs, [sum(f <= x for f in firsts) / len(firsts) for x in xs], where="post", lw=1.4)
    a.set_title("evaluations at the goal")
    b.set_title("greedy policy has reached the goal")
    for ax in (a, b):
        ax.set_xlabel("training episodes done")
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    a.set_ylabel("fraction of runs")
    a.set_xscale("log")
    fig.legend(loc="lower center", ncol=1, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.045 * len(found) + 0.03, 1, 1))
    fig.savefig(path, dpi=110)
    print("wrote", path)


def main(argv):
    p = cli.Parser("it2 learning-speed", __doc__)
    p.add_argument("dirs", nargs="+", metavar="DIR", help="sweep directories")
    p.add_argument("--map", default=None, help="only this map (its file name without .json)")
    p.add_argument("--algo", default="", help="only these algorithms (comma-separated)")
    p.add_argument("--png", default=None, help="draw the curves into this file")
    a = p.parse_args(argv)
    found = groups(a.dirs, a.map, [x for x in a.algo.split(",") if x])
    if not found:
        print("error: learning-speed: no run with periodic evaluations in %s" % " ".join(a.dirs),
              file=sys.stderr)
        return 2
    sys.stdout.write("fraction of runs: evaluation at the goal / greedy policy reached the "
                     "goal by then, after n training episodes\n\n" + table(found))
    if a.png:
        draw(found, a.png)
    return 0
