"""SIL cases of periodic evaluations (it2sim --eval-every), policy
selection (it2nav --select-best) and random evaluations (--random-eval),
through it2 run with the real pair."""
import json
import os
import subprocess
import sys
import tempfile

from runner import case
from silkit import ROOT

EXPERIMENT = [sys.executable, "-m", "it2lab", "run"]   # `it2 run`


def run(out, episodes, *extra, seed=5):
    p = subprocess.run([*EXPERIMENT, "--map", os.path.join(ROOT, "maps", "default.json"),
                        "--algo", "it2fnn-q", "--episodes", str(episodes), "--seed", str(seed),
                        "--noise", "0.05", "--out", out, "--quiet",
                        # long runs on a loaded machine: neither side gives up early
                        "--timeout", "60", "--peer-timeout", "60", *extra],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    with open(os.path.join(out, "result.json")) as f:
        return json.load(f)


def params(out):
    with open(os.path.join(out, "params.bin"), "rb") as f:
        return f.read()


@case
def test_eval_every_k_evaluates_after_every_kth_episode_and_leaves_training_byte_identical():
    errors = ("--actuator-noise", "0.1", "--dropout", "0.05")  # every stream of the simulator
    with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
        plain, probed = run(a, 7, *errors), run(b, 7, *errors, "--eval-every", "3")
        assert [e["after_episode"] for e in probed["evals"]] == [3, 6], probed["evals"]
        assert probed["episodes"] == plain["episodes"]
        assert probed["eval"] == plain["eval"]
        assert params(a) == params(b)
        assert plain["evals"] == [] and plain["greedy_goal_episode"] is None
        goals = [e["after_episode"] for e in probed["evals"] if e["outcome"] == "goal"]
        assert probed["greedy_goal_episode"] == (goals[0] if goals else None)
        for e in probed["evals"]:
            assert e["outcome"] in ("goal", "collision", "timeout") and 1 <= e["steps"] <= 2000


@case
def test_an_evaluation_does_not_depend_on_how_many_came_before():
    with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
        every = run(a, 6, "--eval-every", "1")["evals"]
        third = run(b, 6, "--eval-every", "3")["evals"]
        assert [e for e in every if e["after_episode"] % 3 == 0] == third, (every, third)


@case
def test_with_select_best_the_saved_parameters_are_the_best_evaluations():
    with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
        r = run(a, 6, "--eval-every", "1", "--select-best", seed=3)
        assert r["config"]["controller"]["select_best"] == 1
        goals = [e for e in r["evals"] if e["outcome"] == "goal"]
        assert goals, r["evals"]
        best = min(goals, key=lambda e: e["steps"])["after_episode"]  # the first of a tie
        assert best != 6, "the case needs a best evaluation before the last"
        run(b, best, seed=3)  # training is the same with or without evaluations
        assert params(a) == params(b)


@case
def test_random_evaluations_change_the_evaluations_only():
    with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
        greedy = run(a, 4, "--eval-every", "1")
        rand = run(b, 4, "--eval-every", "1", "--random-eval")
        assert rand["episodes"] == greedy["episodes"]
        assert params(a) == params(b)
        assert rand["evals"] != greedy["evals"] and rand["eval"] != greedy["eval"]


@case
def test_a_bad_eval_every_is_refused_before_anything_starts():
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out")
        p = subprocess.run([*EXPERIMENT, "--map", os.path.join(ROOT, "maps", "default.json"),
                            "--algo", "it2fnn-q", "--episodes", "3", "--seed", "1",
                            "--eval-every", "-1", "--out", out],
                           capture_output=True, text=True, timeout=60)
        assert p.returncode == 2 and "--eval-every" in p.stderr, p.stderr
        assert len(p.stderr.strip().splitlines()) <= 2 and not os.path.exists(out)
