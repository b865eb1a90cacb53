"""Train one network across generated maps, never the shipped ones: map
after map (it2 mapgen), each run of it2 run going on from the
parameters the one before saved, with the learning-rate schedule carried
on (--schedule-start). Writes DIR/params.bin (the network after the last
map) and DIR/result.json; DIR/maps/ keeps the maps, DIR/runs/ each run.

  it2 curriculum --algo NAME --seed S --out DIR [--maps N]
                   [--episodes-per-map E] [--transport inproc|lcm]
                   [controller and simulator options]

Map i (from 0) is `it2 mapgen --seed 1000000 + 1000 S + i`: training
maps never share a seed with the evaluation maps of a study that draws
its held-out maps below 1,000,000 (docs/results.md). Other options are
it2 run's and go to every run. Exit status: 0 done, 1 a run
failed, 2 bad usage.

result.json: {"algo", "seed", "maps": [{"seed", "name", "map_sha256",
"episodes": [...], "eval": {...}}, ...], "params_sha256", "config",
"config_id", "version", "transport"}; every map's own result.json is in
DIR/runs/. --transport (inproc, the default, or lcm) is it2 run's:
it changes no result and is not in the config_id.
"""
import argparse
import json
import os
import subprocess
import sys

from it2lab.common import atomic, cli, paths, provenance

MAP_SEED_BASE = 1000000


def fail(msg, status=1):
    print(f"error: curriculum: {msg}", file=sys.stderr)
    sys.exit(status)


def main(argv):
    p = cli.Parser("it2 curriculum", __doc__)
    p.add_argument("--algo", required=True)
    p.add_argument("--seed", required=True, type=int)
    p.add_argument("--out", required=True)
    p.add_argument("--maps", type=int, default=10, help="generated maps to train on (10)")
    p.add_argument("--episodes-per-map", type=int, default=10, metavar="E",
                   help="training episodes on each map (10)")
    p.add_argument("--transport", choices=("inproc", "lcm"), default="inproc",
                   help="it2 run's: inproc (default) or lcm; changes no result")
    p.add_argument("--quiet", action="store_true")
    a, passed = p.parse_known_args(argv)
    if a.maps < 1 or a.episodes_per_map < 1:
        p.error("--maps and --episodes-per-map must be at least 1")
    if not 0 <= a.seed < 1000:
        p.error("--seed must be in 0..999 (map seeds are 1,000,000 + 1000 S + i)")
    maps_dir, runs_dir = os.path.join(a.out, "maps"), os.path.join(a.out, "runs")
    os.makedirs(maps_dir, exist_ok=True)
    os.makedirs(runs_dir, exist_ok=True)

    params, record, settings = None, [], None
    for i in range(a.maps):
        map_seed = MAP_SEED_BASE + 1000 * a.seed + i
        map_path = os.path.join(maps_dir, "gen-%d.json" % map_seed)
        r = subprocess.run(paths.it2("mapgen") + ["--seed",
                            str(map_seed), "--out", map_path], capture_output=True, text=True)
        if r.returncode != 0:
            fail(r.stderr.strip() or f"mapgen --seed {map_seed} failed")
        run_dir = os.path.join(runs_dir, "%02d" % i)
        cmd = paths.it2("run") + ["--map", map_path,
               "--algo", a.algo, "--episodes", str(a.episodes_per_map), "--seed", str(a.seed),
               "--out", run_dir, "--quiet", "--transport", a.transport,
               "--schedule-start", str(i * a.episodes_per_map), *passed]
        if params:
            cmd += ["--params-in", params]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.stderr.write(r.stderr)
            sys.exit(r.returncode)
        with open(os.path.join(run_dir, "result.json")) as f:
            res = json.load(f)
        params = os.path.join(run_dir, "params.bin")
        settings = res
        record.append({"seed": map_seed, "name": "gen-%d" % map_seed,
                       "map_sha256": res["map_sha256"], "episodes": res["episodes"],
                       "eval": {k: res["eval"][k] for k in ("outcome", "steps", "path_length_m",
                                                            "min_clearance_m")}})
        if not a.quiet:
            goals = sum(e["outcome"] == "goal" for e in res["episodes"])
            print(f"map {i + 1}/{a.maps} gen-{map_seed}: {goals}/{len(res['episodes'])} "
                  f"training episodes at the goal, greedy {res['eval']['outcome']}", flush=True)

    out_params = os.path.join(a.out, "params.bin")
    with open(params, "rb") as f:
        atomic.write(out_params, f.read())
    ctl = dict(settings["config"]["controller"])
    ctl.pop("agent.schedule_start", None)
    sim = dict(settings["config"]["simulator"])
    config = {"controller": ctl, "simulator": sim,
              "curriculum": {"maps": a.maps, "episodes_per_map": a.episodes_per_map,
                             "map_seeds": [m["seed"] for m in record]}}
    result = {"algo": a.algo, "seed": a.seed, "maps": record,
              "params_sha256": provenance.file_sha256(out_params), "config": config,
              "config_id": provenance.config_id(provenance.without_seeds(config)),
              "version": settings["version"], "transport": a.transport}
    path = os.path.join(a.out, "result.json")
    atomic.write_json(path, result)
    goals = sum(m["eval"]["outcome"] == "goal" for m in record)
    print(f"curriculum: {a.maps} maps x {a.episodes_per_map} episodes; greedy at the goal on "
          f"{goals}/{a.maps} training maps; wrote {out_params} and {path}")
