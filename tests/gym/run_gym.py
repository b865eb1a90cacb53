"""The Gymnasium environment It2Nav-v0 (tools/it2lab/gym.py): Gymnasium's
own checker, determinism, the vector, and the firmware's reward along an
episode the firmware drove over LCM.

Prints CMocka-like summary lines so scripts/run-tests counts each case.
Usage: run_gym.py [-j N] [SUBSTRING...]
"""
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "lib"))
import cmocka_runner  # noqa: E402
import gymnasium  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402

import it2lab.gym as it2gym  # noqa: E402

MAPS = os.path.join(ROOT, "maps")
CASES = []
case = cmocka_runner.collector(CASES)


def rollout(env, seed, actions):
    """Observations and rewards of the actions from reset(seed)."""
    obs, _ = env.reset(seed=seed)
    seen, rewards = [obs], []
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        seen.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return np.array(seen), np.array(rewards)


# --- the API -------------------------------------------------------------

@case
def test_gymnasium_check_env_passes():
    env = gymnasium.make("It2Nav-v0", map=os.path.join(MAPS, "cluttered.json"), noise=0.05)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


@case
def test_spaces_are_the_17_readings_and_the_five_actions():
    env = gymnasium.make("It2Nav-v0")
    assert env.observation_space.shape == (17,) and env.observation_space.dtype == np.float32
    assert env.action_space == gymnasium.spaces.Discrete(5)
    obs, info = env.reset(seed=1)
    assert env.observation_space.contains(obs), obs
    assert obs[:15].max() <= 5.0 and obs[15] > 0.0
    assert info["state"].shape == (4,) and info["action"] == -1 and info["step"] == 0
    env.close()


@case
def test_the_same_seed_and_actions_give_the_same_observations_bit_for_bit():
    rng = np.random.default_rng(5)
    actions = rng.integers(0, 5, size=400)
    a = gymnasium.make("It2Nav-v0", noise=0.05, actuator_noise=0.1, dropout=0.1)
    b = gymnasium.make("It2Nav-v0", noise=0.05, actuator_noise=0.1, dropout=0.1)
    oa, ra = rollout(a, 17, actions)
    ob, rb = rollout(b, 17, actions)
    assert oa.tobytes() == ob.tobytes() and ra.tobytes() == rb.tobytes()
    oc, _ = rollout(a, 18, actions)   # another seed: other noise
    assert oc[0].tobytes() != oa[0].tobytes()
    od, _ = rollout(a, 17, actions)   # the first seed again, after other episodes
    assert od.tobytes() == oa.tobytes()


@case
def test_a_collision_terminates_and_the_step_limit_truncates():
    env = gymnasium.make("It2Nav-v0", shield_margin=0.0, max_steps=2000)
    env.reset(seed=1)
    for _ in range(2000):   # straight on, unshielded: into the first obstacle
        obs, r, term, trunc, info = env.step(2)
        if term or trunc:
            break
    r_collision = env.unwrapped.config["env"]["reward.r_collision"]
    assert term and not trunc and r == np.float32(-r_collision), (term, trunc, r)
    env = gymnasium.make("It2Nav-v0", max_steps=30)
    env.reset(seed=1)
    for k in range(30):
        obs, r, term, trunc, info = env.step(0 if k % 2 else 4)   # weaving on the spot
    assert trunc and not term and info["step"] == 30


@case
def test_the_shield_replaces_an_action_that_would_hit_and_says_so():
    env = gymnasium.make("It2Nav-v0")
    env.reset(seed=1)
    shielded = False
    for _ in range(2000):   # straight on, as above, but shielded
        obs, r, term, trunc, info = env.step(2)
        shielded |= info["shielded"]
        if term or trunc:
            break
    assert shielded, "the shield never acted"
    assert not (term and r < 0.0), "the shield let a collision through"


@case
def test_a_bad_option_or_action_is_refused_with_one_line():
    try:
        gymnasium.make("It2Nav-v0", map=os.path.join(MAPS, "missing.json"))
        raise AssertionError("a missing map was accepted")
    except (ValueError, OSError) as e:
        assert "missing.json" in str(e), e
    try:
        it2gym.It2NavEnv(args=("--epsilon", "0.1"))
        raise AssertionError("an agent's option was accepted")
    except ValueError as e:
        assert "--epsilon" in str(e) and "\n" not in str(e), e
    env = it2gym.It2NavEnv()
    env.reset(seed=1)
    try:
        env.step(5)
        raise AssertionError("action 5 was accepted")
    except RuntimeError as e:
        assert "out of 0..4" in str(e), e


@case
def test_the_vector_steps_each_env_as_the_single_env_does():
    n, steps = 6, 300
    rng = np.random.default_rng(3)
    actions = rng.integers(0, 5, size=(steps, n))
    vec = gymnasium.make_vec("It2Nav-v0", num_envs=n, vectorization_mode="vector_entry_point",
                             noise=0.05, threads=2)
    obs, _ = vec.reset(seed=40)
    history = [obs]
    done = np.zeros(n, dtype=bool)
    ended_at = [None] * n
    for t in range(steps):
        obs, r, term, trunc, _ = vec.step(actions[t])
        history.append(obs)
        for i in range(n):
            if (term[i] or trunc[i]) and ended_at[i] is None:
                ended_at[i] = t + 1
        done |= term | trunc
    history = np.array(history)
    single = gymnasium.make("It2Nav-v0", noise=0.05)
    for i in range(n):
        o, _ = rollout(single, 40 + i, actions[:, i])
        k = len(o) if ended_at[i] is None else ended_at[i] + 1
        assert history[:k, i].tobytes() == o[:k].tobytes(), i
    vec.close()


@case
def test_the_vector_resets_an_ended_env_on_the_next_step():
    vec = it2gym.It2NavVectorEnv(num_envs=2, threads=1, shield_margin=0.0)
    start, _ = vec.reset(seed=1)
    for _ in range(2000):
        obs, r, term, trunc, _ = vec.step(np.array([2, 1]))
        if term[0]:
            break
    assert term[0]
    obs, r, term, trunc, _ = vec.step(np.array([2, 1]))
    assert r[0] == 0.0 and not term[0] and not trunc[0]
    assert obs[0, 15] == start[0, 15], "env 0 is not back at the start"
    vec.close()


# --- the firmware's reward -------------------------------------------------

def firmware_episode(seed, log):
    """Episode 0 of a run of the firmware against it2sim over LCM
    (it2 run), recorded by it2 log (it2-record: it drops
    nothing) into log: the frames in seq order and {seq: command} of the
    commands answering them."""
    import lcm
    from it2nav import motor_command_t, sensor_frame_t
    subprocess.run([sys.executable, "-m", "it2lab", "log", "--out", log, "--",
                    "--map", os.path.join(MAPS, "default.json"), "--algo", "it2fnn-q",
                    "--episodes", "1", "--seed", str(seed), "--quiet",
                    "--out", os.path.dirname(log)], check=True, capture_output=True, timeout=120)
    frames, commands = {}, {}
    for e in lcm.EventLog(log, "r"):
        if e.channel == "IT2_SENSORS":
            f = sensor_frame_t.decode(e.data)
            frames.setdefault(f.seq, f)
        elif e.channel == "IT2_MOTORS":
            m = motor_command_t.decode(e.data)
            if not m.claim and m.seq >= 0:
                commands.setdefault(m.seq, m)
    episode = sorted((f for f in frames.values() if f.episode == 0), key=lambda f: f.seq)
    return episode, commands


@case
def test_the_reward_is_the_firmwares_along_an_episode_the_firmware_drove():
    seed = 3
    with tempfile.TemporaryDirectory() as tmp:
        frames, commands = firmware_episode(seed, os.path.join(tmp, "run.lcmlog"))
    assert len(frames) > 20 and frames[0].step == 0, len(frames)
    assert all(f.seq in commands for f in frames), "a frame without its command"
    # The firmware's actions are already through its shield: replay them as they are.
    env = gymnasium.make("It2Nav-v0", shield_margin=0.0)
    obs, _ = env.reset(seed=seed)
    capped = np.minimum(np.array(frames[0].ranges_m, dtype=np.float32), 5.0)
    assert obs[:15].tobytes() == capped.tobytes()
    for prev, f in zip(frames, frames[1:]):
        obs, r, term, trunc, _ = env.step(commands[prev.seq].action)
        assert np.float32(r) == np.float32(commands[f.seq].reward), (f.step, r,
                                                                     commands[f.seq].reward)
        assert obs[15] == np.float32(f.goal_dist_m) and obs[16] == np.float32(f.goal_angle_rad)
        assert term == bool(f.collision or f.goal_reached)
    assert term or trunc, "the firmware's episode ended, the environment's did not"


def main(argv):
    return cmocka_runner.main(CASES, argv, jobs=2)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
