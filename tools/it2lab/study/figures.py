"""The paper's figures from a sweep directory (it2 sweep), drawn with
matplotlib's Agg backend:

  fig6_steps.png    steps per training episode (median, interquartile band)
  fig7_time.png     simulated time per training episode (same)
  fig8_paths.png    greedy paths on each map, no noise
  fig9_paths_noise.png  the same with sensor noise
  fig10_reward.png  normalised cumulative reward per episode, 3 algorithms
  table2.md         greedy steps per algorithm (the rows of DIR/summary.csv)

Runs of one map x algorithm x noise with different settings (config_id,
tools/it2lab/study/sweep.py) are never drawn together: with more than one
config_id in such a cell, choose_configs refuses unless the caller names
the one to take (it2 figures --config-id). Fig. 10 and Table 2 compare
algorithms only when their runs share a setting (skipped otherwise), and
a figure whose runs differ from the defaults says how in its title.
"""
import argparse
import math
import os
import re
import shutil
import sys

from it2lab.common import algos, cli, geometry
from it2lab.common.extras import Missing, need
from it2lab.study import stats, sweep

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib import patches
except ModuleNotFoundError as e:    # `it2 figures --help` without the paper extra
    plt = np = patches = Missing(e)

LABEL = algos.LABEL
COLOR = algos.COLOR
OUTCOME_COLOR = {"goal": "tab:blue", "collision": "tab:red", "timeout": "0.55"}
PNG_META = {"Software": None}   # no version string: same data, same bytes


_label = algos.label


def _save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=110, metadata=PNG_META)
    plt.close(fig)
    return path


def _cell_name(cell):
    return "%s/%s/%s" % (cell[0], cell[1], sweep.noise_label(cell[2]))


def choose_configs(runs, chosen=()):
    """The runs to draw: in a map x algorithm x noise cell with runs of
    several config_ids, those of the one chosen id. UsageError (one line,
    naming the ids) when a chosen id has no runs or a cell is left with
    more than one."""
    chosen = set(chosen)
    cells = {}
    for r in runs:
        cells.setdefault((r["map"], r["algo"], r["noise"]), {})[r["config_id"]] = r["settings"]
    unknown = sorted(chosen - {cid for ids in cells.values() for cid in ids})
    if unknown:
        raise sweep.UsageError("--config-id %s: no runs of that config_id (there are: %s)" % (
            ", ".join(unknown), ", ".join(sorted({c for ids in cells.values() for c in ids}))))
    keep = {}
    for cell, ids in cells.items():
        picked = {c: s for c, s in ids.items() if c in chosen} or ids
        keep[cell] = picked
    mixed = [(cell, ids) for cell, ids in sorted(keep.items(), key=lambda kv: (
        kv[0][0], sweep.algo_rank(kv[0][1]), kv[0][2])) if len(ids) > 1]
    if mixed:
        cell, ids = mixed[0]
        raise sweep.UsageError("%s has runs of %d settings: %s; choose one with --config-id ID%s" % (
            _cell_name(cell), len(ids),
            ", ".join("%s (%s)" % (c, ids[c] or "defaults")
                      for c in sorted(ids, key=lambda c: (ids[c], c))),
            " (%d more cells like it)" % (len(mixed) - 1) if len(mixed) > 1 else ""))
    return [r for r in runs if r["config_id"] in keep[(r["map"], r["algo"], r["noise"])]]


def _settings_note(runs):
    """" [what differs from the defaults]" when the runs' settings do, else ""."""
    diff = sorted({r["settings"] for r in runs} - {""})
    return " [%s]" % "; ".join(diff) if diff else ""


def _select(runs, key=None, algo=None, noise=None):
    return [r for r in runs if (key is None or r["map"] == key)
            and (algo is None or r["algo"] == algo)
            and (noise is None or r["noise"] == noise)]


def _episode_matrix(runs, field):
    """seeds x episodes array of one episode field, cut to the shortest run."""
    n = min(len(r["result"]["episodes"]) for r in runs)
    return np.array([[e[field] for e in r["result"]["episodes"][:n]] for r in runs], dtype=float)


def fig_per_episode(runs, field, ylabel, title, out_dir, name):
    """Median and interquartile band of one field over seeds, per episode
    (dotted: the median over the episodes that reached the goal only),
    above the share of seeds whose episode ended at the goal, in a
    collision or by timeout."""
    data = _episode_matrix(runs, field)
    x = np.arange(data.shape[1])
    q1, med, q3 = np.percentile(data, [25, 50, 75], axis=0)
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7.5, 5.2), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 1.3]})
    ax.fill_between(x, q1, q3, color="tab:blue", alpha=0.25, linewidth=0,
                    label="interquartile range")
    ax.plot(x, med, color="tab:blue", linewidth=1.4, label="median over %d seeds" % len(runs))
    goal = np.array([[e["outcome"] == "goal" for e in r["result"]["episodes"][:data.shape[1]]]
                     for r in runs])
    at_goal = [np.median(data[goal[:, i], i]) if goal[:, i].any() else np.nan
               for i in range(data.shape[1])]
    ax.plot(x, at_goal, color="black", linewidth=0.9, linestyle=":",
            label="median over the seeds whose episode reached the goal")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    n = data.shape[1]
    shares = {o: np.array([sum(r["result"]["episodes"][i]["outcome"] == o for r in runs)
                           for i in range(n)], dtype=float) / len(runs)
              for o in ("goal", "collision", "timeout")}
    bx.stackplot(x, shares["goal"], shares["collision"], shares["timeout"],
                 colors=[OUTCOME_COLOR[o] for o in ("goal", "collision", "timeout")],
                 labels=["goal", "collision", "timeout"], alpha=0.8)
    bx.set_ylim(0, 1)
    bx.set_ylabel("share of seeds")
    bx.set_xlabel("training episode")
    bx.legend(loc="lower right", fontsize=7, ncol=3)
    fig.tight_layout()
    return _save(fig, out_dir, name)


def draw_map(ax, m):
    ax.add_patch(patches.Polygon([(0, 0), (m.width, 0), (m.width, m.height), (0, m.height)],
                              closed=True, fill=False, edgecolor="black", linewidth=1.5))
    for o in m.obstacles:
        if isinstance(o, geometry.Circle):
            ax.add_patch(patches.Circle(o.centre, o.r, facecolor="0.35", edgecolor="black"))
        else:
            ax.add_patch(patches.Polygon(o.points, closed=True, facecolor="0.35", edgecolor="black"))
    sx, sy = m.start
    ax.plot([sx], [sy], marker="o", color="tab:green", markersize=6, zorder=5)
    ax.annotate("", xy=(sx + 0.5 * math.cos(m.start_theta), sy + 0.5 * math.sin(m.start_theta)),
                xytext=(sx, sy), arrowprops={"arrowstyle": "->", "color": "tab:green"}, zorder=5)
    ax.add_patch(patches.Circle(m.goal, geometry.GOAL_RADIUS, facecolor="gold",
                             edgecolor="darkgoldenrod", zorder=4))
    ax.set_xlim(-0.2, m.width + 0.2)
    ax.set_ylim(-0.2, m.height + 0.2)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=7)


def representative(runs):
    """The successful run of median greedy steps (lowest seed on ties), or
    the lowest seed when none succeeded."""
    ok = sorted((r for r in runs if r["result"]["eval"]["outcome"] == "goal"),
                key=lambda r: (r["result"]["eval"]["steps"], r["seed"]))
    if ok:
        return ok[(len(ok) - 1) // 2]
    return min(runs, key=lambda r: r["seed"])


def fig_paths(runs_by_map, sweep_dir, title, out_dir, name):
    """One panel per map: every seed's greedy path (thin, by outcome), the
    representative one (thick), it2 planner's shortest path (dashed)."""
    keys = sorted(runs_by_map)
    cols = min(3, len(keys))
    rows = int(math.ceil(len(keys) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 4.2 * rows + 0.4), squeeze=False)
    for ax in axes.flat[len(keys):]:
        ax.set_visible(False)
    for ax, key in zip(axes.flat, keys):
        runs = runs_by_map[key]
        m = geometry.load_map(os.path.join(sweep_dir, key, "map.json"))
        draw_map(ax, m)
        short = sweep.shortest_json(sweep_dir, key)
        if short and short.get("path"):
            xs, ys = zip(*short["path"])
            ax.plot(xs, ys, linestyle="--", color="black", linewidth=1.0, zorder=3)
        for r in runs:
            ev = r["result"]["eval"]
            if ev.get("path"):
                xs, ys = zip(*ev["path"])
                ax.plot(xs, ys, color=OUTCOME_COLOR.get(ev["outcome"], "0.5"),
                        linewidth=0.6, alpha=0.35, zorder=2)
        rep = representative(runs)
        ev = rep["result"]["eval"]
        if ev.get("path"):
            xs, ys = zip(*ev["path"])
            ax.plot(xs, ys, color="tab:purple", linewidth=1.8, zorder=3)
        ok = sum(r["result"]["eval"]["outcome"] == "goal" for r in runs)
        ax.set_title("%s (%s): %d/%d reached\nthick: seed %d, %s in %d steps%s" % (
            key, _label(rep["algo"]), ok, len(runs), rep["seed"], ev["outcome"], ev["steps"],
            ("\n" + _settings_note(runs).strip()) if _settings_note(runs) else ""), fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, out_dir, name)


def _mean_band(data):
    """Mean and 95 % t interval per column of a seeds x episodes array."""
    n = data.shape[0]
    mean = data.mean(axis=0)
    if n < 2:
        return mean, mean, mean
    half = stats.t_quantile(0.975, n - 1) * data.std(axis=0, ddof=1) / math.sqrt(n)
    return mean, mean - half, mean + half


def fig_reward(runs, ranges, key, noise, out_dir, name):
    """Cumulative normalised reward (left) and normalised reward per episode
    (right), mean over seeds with a 95 % confidence band, per algorithm."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    algos = sorted({r["algo"] for r in runs}, key=sweep.algo_rank)
    for algo in algos:
        sel = [r for r in runs if r["algo"] == algo]
        norm = [sweep.normalised_rewards(r, ranges) for r in sel]
        n = min(len(x) for x in norm)
        per = np.array([x[:n] for x in norm])
        x = np.arange(1, n + 1)
        for axis, data in ((ax, np.cumsum(per, axis=1)), (bx, per)):
            mean, lo, hi = _mean_band(data)
            axis.fill_between(x, lo, hi, color=COLOR.get(algo), alpha=0.2, linewidth=0)
            axis.plot(x, mean, color=COLOR.get(algo), linewidth=1.3,
                      label="%s (%d seeds)" % (_label(algo), len(sel)))
    ax.set_ylabel("cumulative normalised reward")
    bx.set_ylabel("normalised reward of the episode")
    for axis in (ax, bx):
        axis.set_xlabel("training episode")
        axis.grid(alpha=0.3)
        axis.legend(loc="upper left", fontsize=8)
    fig.suptitle("%s, noise %g: mean and 95 %% confidence band over seeds%s" % (
        key, noise, _settings_note(runs)), fontsize=10)
    fig.tight_layout()
    return _save(fig, out_dir, name)


def table2(sweep_dir, key, noise, config_ids=None):
    """Markdown: greedy steps per algorithm on one map, from the rows of
    summary.csv (computed afresh: the same strings), of config_ids only
    when given."""
    _, groups, _ = sweep.analyse(sweep_dir)
    rows = [dict(zip(sweep.SUMMARY_COLUMNS, row)) for row in sweep.summary_rows(groups)]
    rows = [r for r in rows if r["map"] == key and float(r["noise"]) == noise
            and (config_ids is None or r["config_id"] in config_ids)]
    rows.sort(key=lambda r: (sweep.algo_rank(r["algo"]), r["settings"], r["config_id"]))
    lines = ["| algorithm | greedy runs at the goal | greedy steps to the goal, mean [95 % CI] "
             "| path length / shortest, mean |",
             "|---|---|---|---|"]
    for r in rows:
        steps = "-" if not r["eval_steps_mean"] else (
            r["eval_steps_mean"] + (" [%s, %s]" % (r["eval_steps_lo"], r["eval_steps_hi"])
                                    if r["eval_steps_lo"] else ""))
        lines.append("| %s | %s/%s | %s | %s |" % (
            _label(r["algo"]), r["eval_success"], r["runs"], steps, r["path_ratio_mean"] or "-"))
    return "\n".join(lines) + "\n"


def make_all(sweep_dir, out_dir, key="default", algo="it2fnn-q", noise_level=0.05,
             config_ids=()):
    """Every figure the data allows; returns the list of files written and
    the list of figures skipped, with why. config_ids: the config_id to
    take in each cell that has runs of several (choose_configs)."""
    runs, _ = sweep.collect(sweep_dir)
    if not runs:
        raise sweep.UsageError(f"{sweep_dir}: no complete runs")
    ranges = sweep.reward_ranges(runs)    # over every run, as the summary has them
    runs = choose_configs(runs, config_ids)
    os.makedirs(out_dir, exist_ok=True)
    if not _select(runs, key=key):
        key = runs[0]["map"]
    wrote, skipped = [], []
    base = _select(runs, key=key, algo=algo, noise=0.0)
    if base:
        t = "%s on %s%s: " % (_label(algo), key, _settings_note(base))
        wrote.append(fig_per_episode(base, "steps", "steps", t + "steps per training episode",
                                     out_dir, "fig6_steps.png"))
        wrote.append(fig_per_episode(base, "sim_time_s", "simulated time (s)",
                                     t + "simulated time per training episode",
                                     out_dir, "fig7_time.png"))
    else:
        skipped.append("fig6/fig7: no %s runs on %s without noise" % (algo, key))
    for noise, name, what in ((0.0, "fig8_paths.png", "no sensor noise"),
                              (noise_level, "fig9_paths_noise.png",
                               "sensor noise +-%g %%" % (100 * noise_level))):
        by_map = {k: _select(runs, key=k, algo=algo, noise=noise) or _select(runs, key=k, noise=noise)
                  for k in sorted({r["map"] for r in _select(runs, noise=noise)})}
        if by_map:
            wrote.append(fig_paths(by_map, sweep_dir, "Greedy paths after training, %s" % what,
                                   out_dir, name))
        else:
            skipped.append("%s: no runs with noise %g" % (name, noise))
    cmp_runs = _select(runs, key=key, noise=0.0)
    by_setting = {}
    for r in cmp_runs:
        by_setting.setdefault(r["setting"], set()).add("%s %s (%s)" % (
            r["algo"], r["config_id"], r["settings"] or "defaults"))
    if len(by_setting) > 1:
        skipped.append("fig10/table2: the algorithms on %s ran with different settings (%s); "
                       "choose config ids of one setting with --config-id" % (
                           key, "; ".join(sorted(", ".join(sorted(v)) for v in by_setting.values()))))
    elif cmp_runs:
        wrote.append(fig_reward(cmp_runs, ranges, key, 0.0, out_dir, "fig10_reward.png"))
        path = os.path.join(out_dir, "table2.md")
        with open(path, "w") as f:
            f.write(table2(sweep_dir, key, 0.0, {r["config_id"] for r in cmp_runs}))
        wrote.append(path)
    else:
        skipped.append("fig10/table2: no runs on %s without noise" % key)
    return wrote, skipped


def cited_images(doc_path):
    """The img/NAME.png files a Markdown document cites."""
    try:
        with open(doc_path) as f:
            text = f.read()
    except OSError:
        return []
    return sorted(set(re.findall(r"\(img/([A-Za-z0-9_.-]+\.png)\)", text)))


USAGE = """The paper's figures and Table 2 from a sweep directory (it2 sweep).

  it2 figures DIR [--out build/figures] [--map default] [--algo it2fnn-q]
                [--noise 0.05] [--config-id ID[,ID...]]...
                [--docs docs/results.md --img docs/img]

Writes fig6_steps.png, fig7_time.png (per-episode steps and simulated time,
--algo on --map, no noise), fig8_paths.png and fig9_paths_noise.png (greedy
paths on every map, no noise and --noise), fig10_reward.png (normalised
cumulative reward of every algorithm on --map) and table2.md into --out,
then copies the PNGs that --docs cites as img/NAME.png into --img.
A map x algorithm x noise with runs of several settings (config ids, see
DIR/summary.md) is never mixed: name the one to draw with --config-id
(one per such cell), else this refuses with the ids (exit 2). Fig. 10 and
Table 2 are skipped when the algorithms they compare ran with different
settings.
Needs the paper extra (matplotlib; `make figures` installs it).
"""


def main(argv):
    p = cli.Parser("it2 figures", USAGE)
    p.add_argument("dir", help="sweep directory")
    p.add_argument("--out", default=os.path.join("build", "figures"))
    p.add_argument("--map", default="default", help="map of Fig. 6, 7, 10 and Table 2")
    p.add_argument("--algo", default="it2fnn-q", help="algorithm of Fig. 6 to 9")
    p.add_argument("--noise", type=float, default=0.05, help="noise level of Fig. 9")
    p.add_argument("--config-id", action="append", default=[], metavar="ID[,ID...]",
                   help="in a cell with runs of several settings, the config_id to draw")
    p.add_argument("--docs", default=None, help="Markdown file whose img/*.png to copy")
    p.add_argument("--img", default=None, help="where to copy them (default: beside --docs)")
    a = p.parse_args(argv)
    need(plt)
    try:
        ids = [x for v in a.config_id for x in v.split(",") if x]
        wrote, skipped = make_all(a.dir, a.out, a.map, a.algo, a.noise, ids)
    except sweep.UsageError as e:
        print(f"error: figures: {e}", file=sys.stderr)
        return 2
    for path in wrote:
        print("wrote", path)
    for why in skipped:
        print("skipped", why)
    if a.docs:
        img = a.img or os.path.join(os.path.dirname(a.docs), "img")
        for name in cited_images(a.docs):
            src = os.path.join(a.out, name)
            if os.path.exists(src):
                os.makedirs(img, exist_ok=True)
                shutil.copyfile(src, os.path.join(img, name))
                print("copied", src, "->", os.path.join(img, name))
            else:
                print("note: %s cites img/%s, which no figure made" % (a.docs, name))
    return 0
