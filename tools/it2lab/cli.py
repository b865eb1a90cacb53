"""`it2`, the one command of it2nav's Python side: `it2 COMMAND ARGS...`.

Each command lives in its own module, imported only when it runs, so
`it2 --help` and `it2 COMMAND --help` work in a venv without the heavy
extras; a command whose extra is missing ends with one line naming the
make target that installs it (exit 2).
"""
import importlib
import sys

# name: (module, one line). A dict value is a group: `it2 NAME SUB ...`.
COMMANDS = {
    "run": ("it2lab.run.experiment", "train on a map, then the greedy evaluation: DIR/result.json"),
    "sweep": ("it2lab.study.sweep", "algorithms x seeds x maps x noise in parallel, and their summary"),
    "zeroshot": ("it2lab.study.zeroshot", "train across generated maps, evaluate on unseen ones"),
    "curriculum": ("it2lab.study.curriculum", "train one network map after map on generated maps"),
    "learning-speed": ("it2lab.study.learning_speed", "how soon the greedy policy reaches the goal"),
    "type2": ("it2lab.study.type2", "the type-2 study's tables, tests and figure from a sweep"),
    "mapgen": ("it2lab.study.mapgen", "draw a random solvable map from a seed"),
    "planner": ("it2lab.study.planner", "shortest collision-free path of the robot disc on a map"),
    "map": {
        "check": ("it2lab.study.mapcheck", "is a map file valid and its goal reachable: ok, or why not"),
    },
    "figures": ("it2lab.study.figures", "the paper's figures and Table 2 from a sweep"),
    "watch": ("it2lab.viz.watch", "a live window on a run over LCM"),
    "spy": ("it2lab.run.spy", "lcm-spy with the it2nav types decoded"),
    "log": ("it2lab.run.log", "record a run's LCM traffic into an LCM log"),
    "replay": ("it2lab.run.replay", "play an LCM log back onto LCM"),
    "render": ("it2lab.viz.render", "a PNG of a log's paths and a GIF of one episode"),
    "pil": ("it2lab.run.pil", "processor in the loop: the firmware in QEMU against the simulator"),
    "soak": ("it2lab.run.soak", "one long run: memory flat, parameters finite"),
    "mcap": ("it2lab.mcap_export", "an LCM log as Foxglove MCAP and a ROS 2 bag"),
    "foxglove": ("it2lab.foxglove_live", "serve a live or replayed run to Foxglove"),
    "mcu": {
        "size": ("it2lab.mcu.size", "the MCU image's flash, RAM, stack and cycles against budgets"),
        "profile": ("it2lab.mcu.profile", "where the MCU bench's instructions go, per function"),
        "bench": ("it2lab.mcu.bench_report", "the MCU bench's output as a table and JSON"),
        "bridge": ("it2lab.mcu.bridge", "the firmware's UART to the simulator's LCM (what `it2 pil` runs)"),
    },
    "drl": ("it2lab.drl", "the deep-RL baselines (Stable-Baselines3) on It2Nav-v0"),
    "compare": ("it2lab.compare", "the firmware's algorithms against the deep-RL ones"),
}

# A missing top-level module: what to run to get it.
INSTALL = {
    "matplotlib": "make it2", "numpy": "make it2", "PIL": "make it2", "scipy": "make it2",
    "gymnasium": "make it2", "mcap": "make it2", "foxglove": "make it2", "rosbags": "make it2",
    "lcm": "make it2", "ray": "make ray", "pyit2fls": "make bench-py",
    "stable_baselines3": "make drl, then build/venv-drl/bin/it2", "torch": "make drl, then build/venv-drl/bin/it2",
    "it2nav": "make lcm-types", "tkinter": "scripts/deps.sh viz",
}


def _listing(table, prefix):
    rows = []
    for name, v in table.items():
        if isinstance(v, dict):
            rows += _listing(v, prefix + name + " ")
        else:
            rows.append((prefix + name, v[1]))
    return rows


def usage(table=COMMANDS, prefix=""):
    rows = _listing(table, prefix)
    width = max(len(n) for n, _ in rows) + 2
    return ("usage: it2 %sCOMMAND [ARGS...]   (it2 %sCOMMAND --help: its options)\n\ncommands:\n"
            % (prefix, prefix) + "".join("  %-*s%s\n" % (width, n, h) for n, h in rows))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    table, path = COMMANDS, []
    while True:
        if not argv or argv[0] in ("-h", "--help"):
            (sys.stdout if argv else sys.stderr).write(usage(table, "".join(p + " " for p in path)))
            return 0 if argv else 2
        name = argv.pop(0)
        if name not in table:
            print("error: it2: unknown command %r (`it2 %s--help` lists them)"
                  % (" ".join(path + [name]), "".join(p + " " for p in path)), file=sys.stderr)
            return 2
        path.append(name)
        if not isinstance(table[name], dict):
            break
        table = table[name]
    module, mod = table[name][0], None
    try:
        mod = importlib.import_module(module)
        status = mod.main(argv)
    except KeyboardInterrupt:
        # a command that keeps finished work says so (RESUMES = True)
        hint = " (run it again to resume)" if getattr(mod, "RESUMES", False) else ""
        print("error: it2 %s: interrupted%s" % (" ".join(path), hint), file=sys.stderr)
        return 130
    except ModuleNotFoundError as e:
        top = (e.name or "").split(".")[0]
        if top not in INSTALL:
            raise
        print("error: it2 %s: Python module %s missing: run `%s`" % (" ".join(path), top, INSTALL[top]),
              file=sys.stderr)
        return 2
    return 0 if status is None else status
