"""The type-2 study: do interval type-2 sets absorb uncertainty better than
type-1 ones? Reads a sweep directory (it2 sweep) whose runs differ by
algorithm, map, seed and one simulator uncertainty at a time (--noise,
--actuator-noise, --dropout), and writes per cell and per pair of
algorithms:

  cell = map x uncertainty (kind, level) x algorithm, over its seeds:
    greedy success k/n, Wilson 95 % interval;
    training collisions per run, cumulative training reward (the sum of
    the training episodes' rewards, not normalised: every algorithm is
    paid by the same reward), greedy steps of the successful runs: mean
    and Student-t 95 % interval.
  pair = two algorithms at one map x uncertainty:
    Fisher's exact test (two-sided) on greedy success; Mann-Whitney U
    (two-sided) on collisions, reward and steps; each p-value also Holm-
    adjusted over its whole family (one metric, every map x uncertainty x
    pair of the study), so "significant" holds for the study as a whole.

A run with every uncertainty at 0 is level 0 of every kind. Runs with two
uncertainties on at once, or of other settings than the study's (any
other option changed), are refused: UsageError naming them.
"""
import argparse
import csv
import io
import math
import os
import sys

from it2lab.common import algos, cli
from it2lab.common.extras import Missing, need
from it2lab.study import stats, sweep

try:
    from scipy import stats as sps
except ModuleNotFoundError as e:    # `it2 type2 --help` without the paper extra
    sps = Missing(e)

# (simulator config key, label, the option that sets it)
KINDS = (("noise", "range noise", "--noise"),
         ("actuator_noise", "actuator noise", "--actuator-noise"),
         ("dropout", "beam dropout", "--dropout"))
KIND_KEYS = tuple(k for k, _, _ in KINDS)
KIND_LABEL = {k: label for k, label, _ in KINDS}
ALGO_ORDER = algos.ORDER
LABEL = algos.LABEL
COLOR = algos.COLOR
METRICS = ("success", "collisions", "reward", "steps")
ALPHA = 0.05


def algo_rank(algo):
    return ALGO_ORDER.index(algo) if algo in ALGO_ORDER else len(ALGO_ORDER)


def uncertainty(sim):
    """(kind, level) of a simulator config: ("none", 0.0) with all at 0;
    None with more than one on."""
    on = [(k, float(sim.get(k, 0.0))) for k in KIND_KEYS if float(sim.get(k, 0.0)) > 0.0]
    if not on:
        return ("none", 0.0)
    return on[0] if len(on) == 1 else None


def _rest(config):
    """The settings but those the study varies (algorithm, seeds, the
    uncertainties), as a hashable key."""
    flat = {}
    for section, values in sorted(config.items()):
        for k, v in sorted(values.items()):
            if k in ("seed", "algo") or (section == "simulator" and k in KIND_KEYS):
                continue
            flat["%s.%s" % (section, k)] = repr(v)
    return tuple(sorted(flat.items()))


def run_values(result):
    """The four measures of one run."""
    eps = result["episodes"]
    ev = result["eval"] or {}
    goal = ev.get("outcome") == "goal"
    return {"success": goal,
            "collisions": sum(e["outcome"] == "collision" for e in eps),
            "reward": math.fsum(e["reward"] for e in eps),
            "steps": ev.get("steps") if goal else None}


def load_runs(out):
    """[{map, algo, kind, level, seed, values}] of every complete run under
    the sweep directory out."""
    runs, _ = sweep.collect(out)
    rests, mixed, rows = {}, [], []
    for r in runs:
        res = r["result"]
        # The controller's options differ between algorithms (algo-specific
        # constants live under "constants"); compare the rest per algorithm.
        rests.setdefault(r["algo"], set()).add(_rest(res["config"]))
        u = uncertainty(res["config"]["simulator"])
        if u is None:
            mixed.append("%s/%s seed %d" % (r["map"], r["algo"], r["seed"]))
            continue
        rows.append({"map": r["map"], "algo": r["algo"], "kind": u[0], "level": u[1],
                     "seed": r["seed"], "values": run_values(res)})
    if mixed:
        raise sweep.UsageError("%d runs with more than one uncertainty on (%s%s)" % (
            len(mixed), mixed[0], ", ..." if len(mixed) > 1 else ""))
    several = sorted(a for a, s in rests.items() if len(s) > 1)
    if several:
        raise sweep.UsageError("%s: runs of more than one setting besides the uncertainty "
                               "(give a directory of one study)" % ", ".join(several))
    return rows


def settings_of(rows):
    """Every (kind, level) of the study, level 0 ("none") first."""
    return sorted({(r["kind"], r["level"]) for r in rows},
                  key=lambda u: (u[0] != "none", KIND_KEYS.index(u[0]) if u[0] in KIND_KEYS
                                 else -1, u[1]))


def cell_summary(values):
    """Summary of the runs of one cell (their run_values)."""
    n = len(values)
    k = sum(v["success"] for v in values)
    return {"n": n, "success": (k,) + stats.wilson(k, n),
            "collisions": stats.mean_ci([v["collisions"] for v in values]),
            "reward": stats.mean_ci([v["reward"] for v in values]),
            "steps": stats.mean_ci([v["steps"] for v in values if v["success"]])}


def fisher_p(k1, n1, k2, n2):
    """Two-sided p of Fisher's exact test on k1/n1 against k2/n2."""
    return float(sps.fisher_exact([[k1, n1 - k1], [k2, n2 - k2]],
                                  alternative="two-sided").pvalue)


def mann_whitney_p(xs, ys):
    """Two-sided p of the Mann-Whitney U test; None when a side is empty;
    1 when every value is one and the same (no evidence of a difference)."""
    if not xs or not ys:
        return None
    if len(set(xs) | set(ys)) == 1:
        return 1.0
    return float(sps.mannwhitneyu(xs, ys, alternative="two-sided").pvalue)


def holm(ps):
    """Holm-Bonferroni adjusted p-values of ps (None kept as None), in order."""
    idx = sorted((i for i, p in enumerate(ps) if p is not None), key=lambda i: ps[i])
    m = len(idx)
    out = [None] * len(ps)
    running = 0.0
    for rank, i in enumerate(idx):
        running = max(running, min(1.0, (m - rank) * ps[i]))
        out[i] = running
    return out


def pair_tests(a_values, b_values):
    """Raw p-values of one pair: {metric: p}."""
    ka, kb = sum(v["success"] for v in a_values), sum(v["success"] for v in b_values)
    return {"success": fisher_p(ka, len(a_values), kb, len(b_values)),
            "collisions": mann_whitney_p([v["collisions"] for v in a_values],
                                         [v["collisions"] for v in b_values]),
            "reward": mann_whitney_p([v["reward"] for v in a_values],
                                     [v["reward"] for v in b_values]),
            "steps": mann_whitney_p([v["steps"] for v in a_values if v["success"]],
                                    [v["steps"] for v in b_values if v["success"]])}


def analyse(rows):
    """(cells, pairs): cells {(map, kind, level, algo): cell_summary};
    pairs [{map, kind, level, a, b, p: {metric: p}, holm: {metric: p}}]
    in the order of maps, settings, then pairs of ALGO_ORDER."""
    groups = {}
    for r in rows:
        groups.setdefault((r["map"], r["kind"], r["level"], r["algo"]), []).append(r["values"])
    cells = {k: cell_summary(v) for k, v in groups.items()}
    pairs = []
    for m in sorted({r["map"] for r in rows}):
        for kind, level in settings_of(rows):
            algos = sorted({a for (mm, kk, ll, a) in groups if (mm, kk, ll) == (m, kind, level)},
                           key=lambda a: (algo_rank(a), a))
            for i, a in enumerate(algos):
                for b in algos[i + 1:]:
                    pairs.append({"map": m, "kind": kind, "level": level, "a": a, "b": b,
                                  "p": pair_tests(groups[(m, kind, level, a)],
                                                  groups[(m, kind, level, b)])})
    for metric in METRICS:
        adj = holm([p["p"][metric] for p in pairs])
        for p, q in zip(pairs, adj):
            p.setdefault("holm", {})[metric] = q
    return cells, pairs


# ---------------------------------------------------------------- tables

def setting_name(kind, level):
    return "none" if kind == "none" else "%s %g %%" % (KIND_LABEL[kind], 100 * level)


def _ci(mci, fmt):
    n, mean, lo, hi = mci
    if mean is None:
        return "-"
    if lo is None:
        return fmt % mean
    return (fmt + " [" + fmt + ", " + fmt + "]") % (mean, lo, hi)


def _p(p, q):
    if p is None:
        return "-"
    mark = " *" if q is not None and q < ALPHA else ""
    return "%.3g (%.3g)%s" % (p, q, mark)


def cells_markdown(cells, rows):
    lines = ["| map | uncertainty | algo | runs | greedy success | training collisions | "
             "cumulative reward | greedy steps (successful) |", "|" + "---|" * 8]
    for m in sorted({r["map"] for r in rows}):
        for kind, level in settings_of(rows):
            for algo in sorted({a for (mm, kk, ll, a) in cells if (mm, kk, ll) == (m, kind, level)},
                               key=lambda a: (algo_rank(a), a)):
                c = cells[(m, kind, level, algo)]
                k, rate, lo, hi = c["success"]
                sn = c["steps"][0]
                lines.append("| %s | %s | %s | %d | %d/%d %.2f [%.2f, %.2f] | %s | %s | %s |" % (
                    m, setting_name(kind, level), LABEL.get(algo, algo), c["n"], k, c["n"], rate,
                    lo, hi, _ci(c["collisions"], "%.1f"), _ci(c["reward"], "%.1f"),
                    _ci(c["steps"], "%.0f") + (" (n=%d)" % sn if sn else "")))
    return "\n".join(lines) + "\n"


def pairs_markdown(pairs, cells, only_with=None):
    """One row per pair (those with algorithm only_with, when given)."""
    lines = ["| map | uncertainty | pair | success | p success | p collisions | p reward | "
             "p steps |", "|" + "---|" * 8]
    for p in pairs:
        if only_with and only_with not in (p["a"], p["b"]):
            continue
        ca = cells[(p["map"], p["kind"], p["level"], p["a"])]
        cb = cells[(p["map"], p["kind"], p["level"], p["b"])]
        lines.append("| %s | %s | %s - %s | %d/%d - %d/%d | %s | %s | %s | %s |" % (
            p["map"], setting_name(p["kind"], p["level"]), LABEL.get(p["a"], p["a"]),
            LABEL.get(p["b"], p["b"]), ca["success"][0], ca["n"], cb["success"][0], cb["n"],
            *(_p(p["p"][m], p["holm"][m]) for m in METRICS)))
    return "\n".join(lines) + "\n"


CELL_COLUMNS = ("map", "kind", "level", "algo", "runs", "success", "success_rate", "success_lo",
                "success_hi", "collisions_mean", "collisions_lo", "collisions_hi",
                "reward_mean", "reward_lo", "reward_hi", "steps_n", "steps_mean", "steps_lo",
                "steps_hi")
PAIR_COLUMNS = ("map", "kind", "level", "a", "b") + tuple(
    "%s_%s" % (m, w) for m in METRICS for w in ("p", "holm"))


def _f(x):
    return "" if x is None else "%.6g" % x


def cells_csv(cells):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CELL_COLUMNS)
    for (m, kind, level, algo), c in sorted(cells.items(), key=lambda kv: (
            kv[0][0], kv[0][1] != "none", kv[0][1], kv[0][2], algo_rank(kv[0][3]))):
        k, rate, lo, hi = c["success"]
        w.writerow([m, kind, "%g" % level, algo, c["n"], k, _f(rate), _f(lo), _f(hi),
                    *map(_f, c["collisions"][1:]), *map(_f, c["reward"][1:]),
                    c["steps"][0], *map(_f, c["steps"][1:])])
    return buf.getvalue()


def pairs_csv(pairs):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(PAIR_COLUMNS)
    for p in pairs:
        w.writerow([p["map"], p["kind"], "%g" % p["level"], p["a"], p["b"],
                    *(_f(p[w_][m]) for m in METRICS for w_ in ("p", "holm"))])
    return buf.getvalue()


# ---------------------------------------------------------------- figure

def figure(cells, rows, path):
    """Greedy success against the level, one line per algorithm (Wilson
    95 % bars), a panel per map (row) x uncertainty kind (column); level 0
    (nothing on) starts every line."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    maps = sorted({r["map"] for r in rows})
    algos = sorted({r["algo"] for r in rows}, key=lambda a: (algo_rank(a), a))
    kinds = [k for k in KIND_KEYS if any(r["kind"] == k for r in rows)]
    fig, axes = plt.subplots(len(maps), max(1, len(kinds)), squeeze=False,
                             figsize=(4.2 * max(1, len(kinds)), 3.3 * len(maps)), sharey=True)
    offsets = {a: (i - (len(algos) - 1) / 2) * 0.004 for i, a in enumerate(algos)}
    for i, m in enumerate(maps):
        for j, kind in enumerate(kinds):
            ax = axes[i][j]
            ns = set()
            for algo in algos:
                pts = sorted(((ll, c) for (mm, kk, ll, a), c in cells.items()
                              if mm == m and a == algo and kk in ("none", kind)),
                             key=lambda t: t[0])
                if not pts:
                    continue
                ns.update(c["n"] for _, c in pts)
                xs = [100 * (ll + offsets[algo]) for ll, _ in pts]
                ys = [c["success"][1] for _, c in pts]
                lo = [c["success"][1] - c["success"][2] for _, c in pts]
                hi = [c["success"][3] - c["success"][1] for _, c in pts]
                ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", ms=4, capsize=3, lw=1.4,
                            color=COLOR.get(algo), label=LABEL.get(algo, algo))
            n = "-" if not ns else "%d" % min(ns) if len(ns) == 1 else "%d-%d" % (min(ns), max(ns))
            ax.set_title("%s, %s (n = %s per point)" % (m, KIND_LABEL[kind], n), fontsize=10)
            ax.set_xlabel("%s (%%)" % KIND_LABEL[kind])
            ax.set_ylim(-0.03, 1.03)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_ylabel("greedy success")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=max(1, len(algos)), fontsize=9,
               frameon=False)
    fig.tight_layout(rect=(0, 0.07 if len(maps) == 1 else 0.04, 1, 1))
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)
    return path


def write(out_dir, rows, cells, pairs, pairs_with=None):
    """DIR/type2.md (its pairs table only those with algorithm pairs_with,
    when given; the CSV has every pair), type2_cells.csv, type2_pairs.csv;
    returns the Markdown."""
    md = ("### Per cell\n\n" + cells_markdown(cells, rows) +
          "\n### Pairs (p raw (Holm), * = Holm-adjusted p < 0.05)\n\n" +
          pairs_markdown(pairs, cells, pairs_with))
    for name, text in (("type2.md", md), ("type2_cells.csv", cells_csv(cells)),
                       ("type2_pairs.csv", pairs_csv(pairs))):
        with open(os.path.join(out_dir, name), "w") as f:
            f.write(text)
    return md


USAGE = """The type-2 study's tables and figure from a sweep directory (it2 sweep)
of algorithms x seeds x maps x one simulator uncertainty at a time
(--noise, --actuator-noise, --dropout; docs/results.md, "Type-2 sets under
uncertainty").

  it2 type2 DIR [--figure FILE] [--pairs-with ALGO]

Writes DIR/type2.md (per cell: greedy success with its Wilson 95 %
interval, training collisions, cumulative reward and greedy steps with
Student-t 95 % intervals; per pair of algorithms: Fisher's exact test on
success, Mann-Whitney U on the rest, raw and Holm-adjusted p-values),
DIR/type2_cells.csv and DIR/type2_pairs.csv, and prints the Markdown.
--pairs-with ALGO: the Markdown's pairs only those with ALGO (the CSV and
the Holm adjustment still cover every pair).
--figure FILE: greedy success against the level, one line per algorithm,
a panel per map x uncertainty kind (PNG). The module it2lab.study.type2 defines
every number. Needs the paper extra (scipy, matplotlib; `make figures`).
Exit status: 0 done, 2 bad usage or a directory that is not one study.
"""


def main(argv):
    p = cli.Parser("it2 type2", USAGE)
    p.add_argument("dir", help="sweep directory")
    p.add_argument("--figure", default=None, metavar="FILE", help="write the figure (PNG) here")
    p.add_argument("--pairs-with", default=None, metavar="ALGO",
                   help="list only the pairs with this algorithm in the Markdown")
    a = p.parse_args(argv)
    need(sps)
    if not os.path.isdir(a.dir):
        print(f"error: type2-study: {a.dir}: no such sweep directory", file=sys.stderr)
        return 2
    try:
        rows = load_runs(a.dir)
    except sweep.UsageError as e:
        print(f"error: type2-study: {a.dir}: {e}", file=sys.stderr)
        return 2
    if not rows:
        print(f"error: type2-study: {a.dir}: no complete runs", file=sys.stderr)
        return 2
    cells, pairs = analyse(rows)
    print(write(a.dir, rows, cells, pairs, a.pairs_with), end="")
    if a.figure:
        print("wrote", figure(cells, rows, a.figure))
    return 0
