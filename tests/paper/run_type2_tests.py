#!/usr/bin/env python3
"""Tests of the type-2 study's statistics and tool (tools/it2lab/study/type2.py,
it2 type2): every interval and p-value against an answer worked
out here by other means (the closed form, the hypergeometric terms, the
normal approximation written out), then the tool on a made-up sweep
directory whose cells are counted by hand.
Prints CMocka-like lines so scripts/run-tests counts each case.

  run_type2_tests.py [SUBSTRING...]    run the cases whose name contains one
"""
import hashlib
import json
import math
import os
import subprocess
import sys
import tempfile
from statistics import NormalDist

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
IT2 = [sys.executable, "-m", "it2lab"]     # `it2`, in this interpreter
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import cmocka_runner  # noqa: E402
from it2lab.study import sweep, type2  # noqa: E402

TMP = tempfile.mkdtemp(prefix="type2-tests-")
CASES = []
case = cmocka_runner.collector(CASES)
near = cmocka_runner.near


# ------------------------------------------------------------- statistics

@case
def test_wilson_interval_of_7_of_10_is_the_closed_form():
    z = 1.959963984540054
    den = 10 + z * z
    centre, half = (7 + z * z / 2) / den, z / den * math.sqrt(7 * 3 / 10 + z * z / 4)
    k, rate, lo, hi = type2.cell_summary([{"success": i < 7, "collisions": 0, "reward": 0.0,
                                           "steps": 1 if i < 7 else None}
                                          for i in range(10)])["success"]
    assert (k, rate) == (7, 0.7)
    near(lo, centre - half, 1e-12, "lo")
    near(hi, centre + half, 1e-12, "hi")
    near(lo, 0.3968, 1e-4, "lo against the printed 0.3968")
    near(hi, 0.8922, 1e-4, "hi against the printed 0.8922")


@case
def test_fisher_exact_of_the_tea_tasting_table_is_34_over_70():
    # 3/4 against 1/4, margins 4: tables with 0, 1, 3, 4 of the first row's
    # successes are as likely or less than the one seen: (1 + 16 + 16 + 1) / 70.
    near(type2.fisher_p(3, 4, 1, 4), 34 / 70, 1e-12, "p")


@case
def test_fisher_exact_of_10_of_10_against_5_of_10_is_both_extreme_tables():
    both = 2 * math.comb(15, 10) * math.comb(5, 0) / math.comb(20, 10)
    near(type2.fisher_p(10, 10, 5, 10), both, 1e-12, "p")
    assert type2.fisher_p(5, 10, 5, 10) == 1.0


@case
def test_mann_whitney_of_two_separated_samples_of_3_is_the_exact_2_over_20():
    # U = 0: of the C(6, 3) = 20 equally likely rankings, one as extreme each way.
    near(type2.mann_whitney_p([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]), 2 / 20, 1e-12, "p")


@case
def test_mann_whitney_with_ties_is_the_normal_approximation_written_out():
    xs = [0, 1, 1, 2, 3, 3, 3, 5, 8, 9, 9, 12]
    ys = [2, 3, 5, 5, 7, 9, 10, 12, 12, 14, 15, 20]
    n1, n2 = len(xs), len(ys)
    pooled = sorted(xs + ys)
    rank = {}
    for v in set(pooled):
        first = pooled.index(v) + 1
        count = pooled.count(v)
        rank[v] = first + (count - 1) / 2
    u1 = sum(rank[x] for x in xs) - n1 * (n1 + 1) / 2
    u = max(u1, n1 * n2 - u1)
    n = n1 + n2
    ties = sum(pooled.count(v) ** 3 - pooled.count(v) for v in set(pooled))
    sd = math.sqrt(n1 * n2 / 12 * ((n + 1) - ties / (n * (n - 1))))
    z = (u - n1 * n2 / 2 - 0.5) / sd   # with the continuity correction
    want = 2 * (1 - NormalDist().cdf(z))
    near(type2.mann_whitney_p(xs, ys), want, 1e-9, "p")
    assert want < 0.05


@case
def test_mann_whitney_of_one_constant_value_on_both_sides_is_1_and_of_an_empty_side_none():
    assert type2.mann_whitney_p([100, 100], [100, 100, 100]) == 1.0
    assert type2.mann_whitney_p([], [1, 2]) is None


@case
def test_holm_multiplies_by_the_number_left_and_never_lets_p_fall_with_rank():
    # sorted 0.005, 0.01, 0.03, 0.04 -> 4x, 3x, 2x (0.06), 1x (0.04, held at 0.06)
    got = type2.holm([0.01, 0.04, None, 0.03, 0.005])
    want = [0.03, 0.06, None, 0.06, 0.02]
    for g, w in zip(got, want):
        assert (g is None) == (w is None), (got, want)
        if w is not None:
            near(g, w, 1e-12, "holm")
    assert type2.holm([0.5, 0.9]) == [1.0, 1.0]


@case
def test_uncertainty_names_the_one_option_on_and_refuses_two():
    assert type2.uncertainty({"noise": 0.0, "actuator_noise": 0.0, "dropout": 0.0}) == ("none", 0.0)
    assert type2.uncertainty({"noise": 0.0, "actuator_noise": 0.2, "dropout": 0.0}) == \
        ("actuator_noise", 0.2)
    assert type2.uncertainty({"noise": 0.05}) == ("noise", 0.05)
    assert type2.uncertainty({"noise": 0.05, "dropout": 0.1}) is None


# ------------------------------------------------------------- made-up study

def fake_run(out, key, algo, sim, seed, outcomes, rewards, ev_outcome, ev_steps, extra=None):
    cid = hashlib.sha256(json.dumps([algo, sim, extra], sort_keys=True).encode()).hexdigest()[:12]
    d = sweep.run_dir(out, key, algo, sim["noise"], cid, seed)
    os.makedirs(d, exist_ok=True)
    sim = dict(sim, seed=seed, episodes=len(outcomes))
    ctl = {"algo": algo, "seed": seed, "agent.epsilon": extra or 0.15}
    eps = [{"index": i, "outcome": o, "steps": 10, "reward": r, "sim_time_s": 1.0}
           for i, (o, r) in enumerate(zip(outcomes, rewards))]
    doc = {"map": key, "algo": algo, "seed": seed, "noise": sim["noise"], "episodes": eps,
           "first_goal_episode": None, "complete": True,
           "eval": {"outcome": ev_outcome, "steps": ev_steps, "sim_time_s": ev_steps / 10,
                    "path_length_m": 1.0, "min_clearance_m": 0.1, "path": []},
           "config": {"controller": ctl, "simulator": sim}, "config_id": cid}
    with open(os.path.join(d, "result.json"), "w") as f:
        json.dump(doc, f)


NONE = {"noise": 0.0, "actuator_noise": 0.0, "dropout": 0.0}
NOISE10 = dict(NONE, noise=0.1)
DROP20 = dict(NONE, dropout=0.2)


def fake_study(out):
    """2 algorithms x 3 seeds x (nothing on, noise 10 %, dropout 20 %) on map m."""
    for sim in (NONE, NOISE10, DROP20):
        for seed in (1, 2, 3):
            # it2fnn-q: goal in 100 + seed steps but seed 3 under dropout;
            # 1 collision a run, rewards 1 + seed, 2.
            ok = not (sim is DROP20 and seed == 3)
            fake_run(out, "m", "it2fnn-q", sim, seed, ["collision", "goal"], [1.0 + seed, 2.0],
                     "goal" if ok else "collision", 100 + seed if ok else 40)
            # bp-q: seed 1 alone reaches the goal (300 steps); 2 collisions, rewards -1 - seed, -1.
            fake_run(out, "m", "bp-q", sim, seed, ["collision", "collision"], [-1.0 - seed, -1.0],
                     "goal" if seed == 1 else "timeout", 300 if seed == 1 else 2000)


def study(out):
    rows = type2.load_runs(out)
    return rows, type2.analyse(rows)


@case
def test_study_cells_count_success_collisions_reward_and_successful_steps():
    out = os.path.join(TMP, "study")
    fake_study(out)
    rows, (cells, _) = study(out)
    assert len(rows) == 18
    it2 = cells[("m", "dropout", 0.2, "it2fnn-q")]
    assert it2["n"] == 3 and it2["success"][:2] == (2, 2 / 3)
    assert it2["collisions"][:2] == (3, 1.0)
    near(it2["reward"][1], (4 + 5 + 6) / 3, 1e-12, "reward: the sum of a run's episodes")
    assert it2["steps"][:2] == (2, 101.5), it2["steps"]   # seeds 1 and 2 only
    bp = cells[("m", "none", 0.0, "bp-q")]
    assert bp["success"][:2] == (1, 1 / 3) and bp["steps"][:3] == (1, 300.0, None)
    assert bp["reward"][1] == -4.0 and bp["collisions"][1] == 2.0


@case
def test_study_tests_every_pair_of_a_cell_and_holm_spans_the_whole_family():
    out = os.path.join(TMP, "study")
    fake_study(out)
    _, (_, pairs) = study(out)
    assert [(p["kind"], p["level"], p["a"], p["b"]) for p in pairs] == [
        ("none", 0.0, "it2fnn-q", "bp-q"), ("noise", 0.1, "it2fnn-q", "bp-q"),
        ("dropout", 0.2, "it2fnn-q", "bp-q")]
    first = pairs[0]
    near(first["p"]["success"], type2.fisher_p(3, 3, 1, 3), 1e-12, "success p")
    # three tests of one metric, all p = 0.1 (exact U, separated samples of 3): Holm 3 x 0.1.
    for p in pairs:
        near(p["p"]["reward"], 0.1, 1e-12, "reward p")
        near(p["holm"]["reward"], 0.3, 1e-12, "reward Holm")


@case
def test_runs_with_two_uncertainties_on_are_refused_with_one_line():
    out = os.path.join(TMP, "mixed")
    fake_study(out)
    fake_run(out, "m", "bp-q", dict(NONE, noise=0.1, dropout=0.1), 1, ["goal"], [1.0], "goal", 9)
    p = subprocess.run(IT2 + ["type2", out],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert p.stderr.count("\n") == 1 and "more than one uncertainty on" in p.stderr, p.stderr


@case
def test_runs_of_another_setting_besides_the_uncertainty_are_refused():
    out = os.path.join(TMP, "other")
    fake_study(out)
    fake_run(out, "m", "bp-q", NONE, 7, ["goal"], [1.0], "goal", 9, extra=0.3)
    try:
        type2.load_runs(out)
    except sweep.UsageError as e:
        assert "bp-q" in str(e) and "more than one setting" in str(e), e
    else:
        raise AssertionError("a run with another epsilon was taken into the study")


@case
def test_tool_writes_the_tables_and_a_figure():
    out = os.path.join(TMP, "tool")
    fake_study(out)
    png = os.path.join(TMP, "type2.png")
    p = subprocess.run(IT2 + ["type2", out, "--figure", png],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "| m | beam dropout 20 % | IT2FNN-Q | 3 | 2/3 0.67 [0.21, 0.94] |" in p.stdout, p.stdout
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    with open(os.path.join(out, "type2_pairs.csv")) as f:
        assert len(f.read().splitlines()) == 1 + 3


@case
def test_pairs_with_lists_only_that_algorithms_pairs_but_the_csv_keeps_every_pair():
    out = os.path.join(TMP, "pairs-with")
    fake_study(out)
    p = subprocess.run(IT2 + ["type2", out,
                        "--pairs-with", "fnn-q"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "IT2FNN-Q - BP-Q" not in p.stdout, p.stdout
    with open(os.path.join(out, "type2_pairs.csv")) as f:
        assert len(f.read().splitlines()) == 1 + 3


if __name__ == "__main__":
    sys.exit(cmocka_runner.main(CASES, sys.argv[1:]))
