"""Deep RL on It2Nav-v0: Stable-Baselines3's DQN and PPO trained on the
environment the firmware's learners face, with greedy evaluations along
the way, written as result.json in the form of the project's other runs
(docs/results.md, "Deep RL"). Needs build/venv-drl (`make drl`).

  build/venv-drl/bin/it2 drl run --algo dqn|ppo [--setting default|tuned]
        --map FILE [--maps-from-mapgen N] --seed S --steps N [--eval-every K] --out DIR
  build/venv-drl/bin/it2 drl study --out DIR [--jobs 2] [--budgets 1:1-10,10:1-5]
        [--settings default,tuned] [--maps default,cluttered,corridor,mapgen]

run: one training run. Every --eval-every environment steps (and at the
end) the policy acts greedily (deterministic=True) for one episode on
each evaluation map; each is recorded with its outcome, steps and path
length. --maps-from-mapgen N trains across N generated maps (it2 mapgen
seeds 1,000,000 + 1000 S + i, as it2 curriculum), switching map every
10 episodes, and evaluates on the shipped maps: zero-shot.

result.json: {"algo", "setting", "seed", "steps", "maps", "evals": [{"steps",
"map", "outcome", "episode_steps", "path_length_m"}...], "training":
{"episodes", "goals", "collisions", "timeouts"}, "greedy_goal_steps": {map:
first eval step at the goal}, "wall_s", "cpu_s", "model": {"params",
"actor_params", "bytes", "flops_per_step"}, "config", "config_id",
"version", "versions"}. The config_id hashes everything but the seed.
"""
import argparse
import hashlib
import json
import math
import os
import subprocess
import time

from it2lab.common.extras import Missing

try:
    import numpy as np
except ModuleNotFoundError as e:    # `it2 drl --help` without the drl extra
    np = Missing(e)

from it2lab.common import atomic, cli
from it2lab.common.paths import ROOT, it2
from it2lab.study.sweep import parse_seeds

SHIPPED = ("default", "cluttered", "corridor")
MAP_SEED_BASE = 1_000_000
EPISODES_PER_MAP = 10

# One documented tuned setting each: rl-baselines3-zoo's hyperparameters
# for LunarLander-v2 (8 observations, 4 discrete actions, sparse terminal
# rewards: the task nearest this one in the zoo), as the zoo gives them.
SETTINGS = {
    ("dqn", "default"): {},
    ("dqn", "tuned"): {"learning_rate": 6.3e-4, "batch_size": 128, "buffer_size": 50000,
                       "learning_starts": 0, "gamma": 0.99, "target_update_interval": 250,
                       "train_freq": 4, "gradient_steps": -1, "exploration_fraction": 0.12,
                       "exploration_final_eps": 0.1, "policy_kwargs": {"net_arch": [256, 256]}},
    ("ppo", "default"): {},
    ("ppo", "tuned"): {"n_steps": 1024, "batch_size": 64, "gae_lambda": 0.98, "gamma": 0.999,
                       "n_epochs": 4, "ent_coef": 0.01},
}


def git_version():
    try:
        return subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"],
                              capture_output=True, text=True).stdout.strip() or "unknown"
    except OSError:
        return "unknown"


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def write_json(path, doc):
    atomic.write_json(path, doc)


def generated_maps(out, seed, n):
    """it2 mapgen's maps for a zero-shot run's training, as it2 curriculum draws them."""
    os.makedirs(out, exist_ok=True)
    paths = []
    for i in range(n):
        s = MAP_SEED_BASE + 1000 * seed + i
        path = os.path.join(out, "gen-%d.json" % s)
        if not os.path.exists(path):
            subprocess.run(it2("mapgen", "--seed", str(s), "--out", path), check=True, capture_output=True)
        paths.append(path)
    return paths


def make_train_env(maps, seed):
    """One map, or several switched every EPISODES_PER_MAP episodes."""
    import gymnasium
    import it2lab.gym  # noqa: F401  (registers It2Nav-v0)
    from stable_baselines3.common.monitor import Monitor

    class Rotation(gymnasium.Wrapper):
        def __init__(self, envs):
            super().__init__(envs[0])
            self.envs, self.episode = envs, -1

        def reset(self, **kw):
            self.episode += 1
            self.env = self.envs[(self.episode // EPISODES_PER_MAP) % len(self.envs)]
            return self.env.reset(**kw)

    envs = [gymnasium.make("It2Nav-v0", map=m) for m in maps]
    env = envs[0] if len(envs) == 1 else Rotation(envs)
    return Monitor(env, info_keywords=("goal", "collision"))


def greedy_episode(model, env, seed):
    obs, info = env.reset(seed=seed)
    x, y = info["pose"][0], info["pose"][1]
    length, outcome = 0.0, "timeout"
    for step in range(1, 100000):
        action, _ = model.predict(obs, deterministic=True)
        obs, r, term, trunc, info = env.step(int(action))
        nx, ny = info["pose"][0], info["pose"][1]
        length += math.hypot(nx - x, ny - y)
        x, y = nx, ny
        if term or trunc:
            outcome = "goal" if info["goal"] else "collision" if info["collision"] else "timeout"
            break
    return {"outcome": outcome, "episode_steps": step, "path_length_m": round(length, 6)}


def model_size(model, algo):
    """Parameters of the whole policy, of what greedy action needs (the Q
    network; PPO's actor path), their float32 bytes and multiply-adds x 2."""
    import torch
    policy = model.policy
    total = sum(p.numel() for n, p in policy.named_parameters()
                if not n.startswith("q_net_target"))
    if algo == "dqn":
        layers = [m for m in policy.q_net.modules() if isinstance(m, torch.nn.Linear)]
    else:
        layers = ([m for m in policy.mlp_extractor.policy_net.modules()
                   if isinstance(m, torch.nn.Linear)] + [policy.action_net])
    actor = sum(m.weight.numel() + m.bias.numel() for m in layers)
    flops = sum(2 * m.in_features * m.out_features for m in layers)
    return {"params": int(total), "actor_params": int(actor), "bytes": int(4 * actor),
            "flops_per_step": int(flops), "layers": [[m.in_features, m.out_features]
                                                      for m in layers]}


def run(a):
    import gymnasium
    import stable_baselines3
    import torch
    from stable_baselines3 import DQN, PPO
    from stable_baselines3.common.callbacks import BaseCallback
    import it2lab.gym  # noqa: F401

    torch.set_num_threads(1)
    version = git_version()  # of the code that runs: the checkout may move on during a long run
    os.makedirs(a.out, exist_ok=True)
    if a.maps_from_mapgen:
        train_maps = generated_maps(os.path.join(a.out, "maps"), a.seed, a.maps_from_mapgen)
        eval_maps = [os.path.join(ROOT, "maps", m + ".json") for m in SHIPPED]
    else:
        train_maps = eval_maps = [a.map]
    env = make_train_env(train_maps, a.seed)
    eval_envs = {os.path.basename(m)[:-5]: gymnasium.make("It2Nav-v0", map=m) for m in eval_maps}
    hyper = SETTINGS[(a.algo, a.setting)]
    cls = DQN if a.algo == "dqn" else PPO
    model = cls("MlpPolicy", env, seed=a.seed, verbose=0, device="cpu", **hyper)

    evals, training = [], {"episodes": 0, "goals": 0, "collisions": 0, "timeouts": 0}

    def evaluate(steps):
        for name, e in eval_envs.items():
            ev = greedy_episode(model, e, a.seed)
            evals.append({"steps": steps, "map": name, **ev})

    class Track(BaseCallback):
        def _on_step(self):
            for info in self.locals.get("infos", ()):
                ep = info.get("episode")
                if ep is not None:
                    training["episodes"] += 1
                    training["goals"] += bool(info.get("goal"))
                    training["collisions"] += bool(info.get("collision"))
                    training["timeouts"] += not (info.get("goal") or info.get("collision"))
            if self.num_timesteps % a.eval_every == 0:
                evaluate(self.num_timesteps)
            return True

    t0, c0 = time.monotonic(), time.process_time()
    evaluate(0)
    model.learn(total_timesteps=a.steps, callback=Track())
    if not evals or evals[-1]["steps"] != a.steps:
        evaluate(a.steps)
    wall, cpu = time.monotonic() - t0, time.process_time() - c0

    first = {}
    for e in evals:
        if e["outcome"] == "goal":
            first.setdefault(e["map"], e["steps"])
    env_config = eval_envs[next(iter(eval_envs))].unwrapped.config
    config = {"algo": a.algo, "setting": a.setting, "hyperparameters": hyper,
              "steps": a.steps, "eval_every": a.eval_every,
              "maps_from_mapgen": a.maps_from_mapgen, "env": env_config,
              "maps": {os.path.basename(m): sha256(m) for m in train_maps + eval_maps}}
    result = {"algo": a.algo, "setting": a.setting, "seed": a.seed, "steps": a.steps,
              "maps": [os.path.basename(m) for m in train_maps],
              "eval_maps": list(eval_envs), "evals": evals, "training": training,
              "greedy_goal_steps": {m: first.get(m) for m in eval_envs},
              "wall_s": round(wall, 2), "cpu_s": round(cpu, 2),
              "model": model_size(model, a.algo), "config": config,
              "config_id": hashlib.sha256(json.dumps(config, sort_keys=True).encode())
              .hexdigest()[:12],
              "version": version,
              "versions": {"stable_baselines3": stable_baselines3.__version__,
                           "torch": torch.__version__, "gymnasium": gymnasium.__version__}}
    write_json(os.path.join(a.out, "result.json"), result)
    last = {e["map"]: e["outcome"] for e in evals if e["steps"] == evals[-1]["steps"]}
    print("%s %s seed %d, %d steps in %.0f s: greedy %s" % (a.algo, a.setting, a.seed, a.steps,
                                                             wall, last), flush=True)


def study(a):
    """The grid of runs, resumable: a run whose result.json parses is kept."""
    import concurrent.futures
    jobs = []
    for budget, maps, seeds in a.plan:
        for m in maps:
            for algo, setting in a.algos:
                for s in seeds:
                    name = "%s-%s/%s/%dx/seed%d" % (algo, setting, m, budget, s)
                    out = os.path.join(a.out, name)
                    if os.path.exists(os.path.join(out, "result.json")):
                        continue
                    steps = a.unit_steps * budget
                    cmd = it2("drl", "run") + ["--algo", algo,
                           "--setting", setting, "--seed", str(s), "--steps", str(steps),
                           "--eval-every", str(max(1000, steps // 50)), "--out", out]
                    cmd += (["--maps-from-mapgen", "10", "--map", "none"] if m == "mapgen"
                            else ["--map", os.path.join(ROOT, "maps", m + ".json")])
                    jobs.append((name, cmd, out))
    print("study: %d runs to do" % len(jobs), flush=True)

    def one(job):
        name, cmd, out = job
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "run.log"), "w") as log:
            rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
        return name, rc

    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for name, rc in pool.map(one, jobs):
            print("%s: %s" % (name, "done" if rc == 0 else "failed (%d)" % rc), flush=True)


def main(argv):
    p = cli.Parser("it2 drl", __doc__)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--algo", choices=("dqn", "ppo"), required=True)
    r.add_argument("--setting", choices=("default", "tuned"), default="default")
    r.add_argument("--map", required=True)
    r.add_argument("--maps-from-mapgen", type=int, default=0, metavar="N")
    r.add_argument("--seed", type=int, required=True)
    r.add_argument("--steps", type=int, required=True)
    r.add_argument("--eval-every", type=int, default=5000)
    r.add_argument("--out", required=True)
    s = sub.add_parser("study")
    s.add_argument("--out", required=True)
    s.add_argument("--jobs", type=int, default=2)
    s.add_argument("--unit-steps", type=int, default=26000,
                   help="IT2FNN-Q's budget: its 100 training episodes on the default map")
    s.add_argument("--settings", default="default", help="default, tuned or default,tuned")
    s.add_argument("--budgets", default="1:1-10,10:1-10",
                   help="multiples of --unit-steps, each with its seeds: 1:1-10,10:1-5")
    s.add_argument("--maps", default=",".join(SHIPPED + ("mapgen",)),
                   help="shipped map names and mapgen (across generated maps, zero-shot)")
    a = p.parse_args(argv)
    if a.cmd == "run":
        return run(a)
    a.algos = [(al, st) for st in a.settings.split(",") for al in ("dqn", "ppo")]
    a.plan = []
    for item in a.budgets.split(","):
        budget, _, seeds = item.partition(":")
        a.plan.append((int(budget), a.maps.split(","), parse_seeds(seeds or "1-10")))
    return study(a)
