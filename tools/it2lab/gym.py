"""It2Nav-v0: the it2nav robot as a Gymnasium environment (docs/gym.md).

The world is the simulator library and the firmware's own action set,
speed law, reward and safety shield, in build/host/libit2env.so (make gym),
called through ctypes: no process is started and nothing goes over LCM.

  import gymnasium, it2lab.gym
  env = gymnasium.make("It2Nav-v0", map="maps/default.json")
  obs, info = env.reset(seed=1)
  obs, reward, terminated, truncated, info = env.step(2)   # 2: straight on

Observation: Box(17,) float32, the 15 ranges (metres from the centre,
capped at the sensor range D = 5 m), the goal distance (metres) and the
goal bearing (radians, left positive). Action: Discrete(5), the
firmware's actions from the sharpest left turn (0) to the sharpest right
(4). Reward: the firmware's it2_reward. terminated at the goal or a
collision; truncated at max_steps (2000), the firmware's timeout.

info: "state" (the firmware's 4 network inputs at the frame), "d_min" (the
smallest range), "pose" (x, y, theta), "step", "action" (the action driven:
the shield may replace the one asked for), "shielded", "goal" and
"collision" (what the move ended in).

reset(seed=S) starts the noise streams from S itself, as `it2 run
--seed S` starts its first episode; reset() draws the next seed from the
environment's generator. Same seed and actions, same observations, bit for
bit.
"""
import ctypes
import json
import math
import os

import numpy as np
import gymnasium
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from it2lab.common import paths, robot   # hal.h's robot block: the beams, the actions, D

ROOT = paths.ROOT
LIB = os.environ.get("IT2_ENV_LIB", os.path.join(paths.BUILD, "libit2env.so"))
DEFAULT_MAP = paths.DEFAULT_MAP

N_OBS = robot.BEAMS + 2   # env/it2env.h's IT2ENV_OBS: the ranges, goal distance, bearing
N_ACTIONS = robot.ACTIONS
N_STATE = 4               # IT2ENV_STATE: the firmware's network inputs


class Info(ctypes.Structure):
    _fields_ = [("state", ctypes.c_float * N_STATE), ("d_min_m", ctypes.c_float),
                ("x_m", ctypes.c_float), ("y_m", ctypes.c_float), ("theta_rad", ctypes.c_float),
                ("step", ctypes.c_int32), ("action", ctypes.c_int32), ("shielded", ctypes.c_uint8),
                ("goal", ctypes.c_uint8), ("collision", ctypes.c_uint8)]


_lib = None


def library():
    """libit2env.so, loaded once, its calls typed."""
    global _lib
    if _lib is None:
        if not os.path.exists(LIB):
            raise gymnasium.error.DependencyNotInstalled(f"{LIB}: not built (run `make gym`)")
        lib = ctypes.CDLL(LIB)
        P, F, U8 = ctypes.c_void_p, ctypes.POINTER(ctypes.c_float), ctypes.POINTER(ctypes.c_uint8)
        lib.it2env_create.restype = P
        lib.it2env_create.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_char_p),
                                      ctypes.c_char_p, ctypes.c_size_t]
        lib.it2env_destroy.argtypes = [P]
        lib.it2env_config_json.restype = ctypes.c_char_p
        lib.it2env_config_json.argtypes = [P]
        lib.it2env_reset.argtypes = [P, ctypes.c_uint64, F, ctypes.POINTER(Info)]
        lib.it2env_step.argtypes = [P, ctypes.c_int32, F, F, U8, U8, ctypes.POINTER(Info)]
        lib.it2env_reset_many.argtypes = [ctypes.POINTER(P), ctypes.c_size_t,
                                          ctypes.POINTER(ctypes.c_uint64), F]
        lib.it2env_step_many.argtypes = [ctypes.POINTER(P), ctypes.c_size_t,
                                         ctypes.POINTER(ctypes.c_int32), ctypes.c_uint, F, F, U8,
                                         U8]
        _lib = lib
    return _lib


def env_args(map, max_steps, noise, actuator_noise, dropout, range_origin, shield_margin,
             reward, args):
    """The C environment's argv: it2sim's options and the firmware's reward
    and shield options (env/it2env.h)."""
    argv = ["--map", map, "--max-steps", str(max_steps), "--noise", repr(float(noise)),
            "--actuator-noise", repr(float(actuator_noise)), "--dropout", repr(float(dropout)),
            "--range-origin", range_origin]
    if shield_margin is not None:
        argv += ["--shield-margin", repr(float(shield_margin))]
    for name, value in (reward or {}).items():
        argv += ["--" + name.replace("_", "-"), repr(float(value))]
    return argv + [str(a) for a in args]


def create(argv):
    lib = library()
    arr = (ctypes.c_char_p * len(argv))(*[a.encode() for a in argv])
    err = ctypes.create_string_buffer(512)
    h = lib.it2env_create(len(argv), arr, err, len(err))
    if not h:
        raise ValueError(err.value.decode() or "it2env_create failed")
    return h


def observation_space(map_path):
    with open(map_path) as f:
        m = json.load(f)
    diagonal = math.hypot(float(m["width"]), float(m["height"]))
    low = np.array([0.0] * robot.BEAMS + [0.0, -math.pi], dtype=np.float32)
    high = np.array([robot.RANGE_MAX_M] * robot.BEAMS + [diagonal, math.pi], dtype=np.float32)
    return spaces.Box(low, high, dtype=np.float32)


def _f(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_float))


def _u8(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_uint8))


class It2NavEnv(gymnasium.Env):
    """One robot on one map. Options: map (a map file), max_steps, noise,
    actuator_noise, dropout and range_origin (the simulator's), shield_margin
    (metres; 0 turns the shield off; None: the firmware's 0.1), reward (a dict
    of the firmware's reward settings, e.g. {"k_obs": 0.05}), args (more
    options, as on it2sim's command line)."""

    metadata = {"render_modes": []}

    def __init__(self, map=DEFAULT_MAP, max_steps=2000, noise=0.0, actuator_noise=0.0,
                 dropout=0.0, range_origin="centre", shield_margin=None, reward=None, args=()):
        self._lib = library()
        self._h = None
        self._h = create(env_args(map, max_steps, noise, actuator_noise, dropout, range_origin,
                                  shield_margin, reward, args))
        self.config = json.loads(self._lib.it2env_config_json(self._h).decode())
        self.observation_space = observation_space(map)
        self.action_space = spaces.Discrete(N_ACTIONS)
        self._info = Info()
        self._reward = np.zeros(1, dtype=np.float32)
        self._flags = np.zeros(2, dtype=np.uint8)

    def _info_dict(self):
        i = self._info
        return {"state": np.array(i.state, dtype=np.float32), "d_min": i.d_min_m,
                "pose": (i.x_m, i.y_m, i.theta_rad), "step": i.step, "action": i.action,
                "shielded": bool(i.shielded), "goal": bool(i.goal),
                "collision": bool(i.collision)}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        episode_seed = seed if seed is not None else int(self.np_random.integers(0, 2**63))
        obs = np.empty(N_OBS, dtype=np.float32)
        if self._lib.it2env_reset(self._h, episode_seed, _f(obs), ctypes.byref(self._info)) != 0:
            raise RuntimeError("it2env_reset failed")
        return obs, self._info_dict()

    def step(self, action):
        obs = np.empty(N_OBS, dtype=np.float32)
        f = self._flags
        if self._lib.it2env_step(self._h, int(action), _f(obs), _f(self._reward), _u8(f[0:]),
                                 _u8(f[1:]), ctypes.byref(self._info)) != 0:
            raise RuntimeError("it2env_step: action %r out of 0..4, or a step after the episode "
                               "ended without reset()" % (action,))
        return obs, float(self._reward[0]), bool(f[0]), bool(f[1]), self._info_dict()

    def close(self):
        if self._h:
            self._lib.it2env_destroy(self._h)
            self._h = None

    def __del__(self):
        self.close()


class It2NavVectorEnv(VectorEnv):
    """num_envs robots stepped together in C, over `threads` threads (one
    call per step for all of them), with Gymnasium's next-step autoreset: the
    step after an episode ends resets it (reward 0, neither flag set).
    reset(seed=S) seeds env i with S + i; each automatic reset seeds from
    the seed before it (env/it2env.h). No per-step info."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs=8, threads=2, map=DEFAULT_MAP, max_steps=2000, noise=0.0,
                 actuator_noise=0.0, dropout=0.0, range_origin="centre", shield_margin=None,
                 reward=None, args=()):
        self._lib = library()
        argv = env_args(map, max_steps, noise, actuator_noise, dropout, range_origin,
                        shield_margin, reward, args)
        self._handles = []
        self._handles = [create(argv) for _ in range(num_envs)]
        self._arr = (ctypes.c_void_p * num_envs)(*self._handles)
        self.num_envs, self.threads = num_envs, threads
        self.single_observation_space = observation_space(map)
        self.single_action_space = spaces.Discrete(N_ACTIONS)
        self.observation_space = gymnasium.vector.utils.batch_space(
            self.single_observation_space, num_envs)
        self.action_space = gymnasium.vector.utils.batch_space(self.single_action_space, num_envs)
        self._rewards = np.zeros(num_envs, dtype=np.float32)
        self._term = np.zeros(num_envs, dtype=np.uint8)
        self._trunc = np.zeros(num_envs, dtype=np.uint8)
        self._rng = np.random.default_rng()

    def reset(self, *, seed=None, options=None):
        if seed is None:
            seeds = self._rng.integers(0, 2**63, size=self.num_envs, dtype=np.uint64)
        elif isinstance(seed, int):
            self._rng = np.random.default_rng(seed)
            seeds = np.arange(seed, seed + self.num_envs, dtype=np.uint64)
        else:
            seeds = np.asarray(seed, dtype=np.uint64)
        obs = np.empty((self.num_envs, N_OBS), dtype=np.float32)
        seeds = np.ascontiguousarray(seeds)
        if self._lib.it2env_reset_many(self._arr, self.num_envs,
                                       seeds.ctypes.data_as(ctypes.POINTER(ctypes.c_uint64)),
                                       _f(obs)) != 0:
            raise RuntimeError("it2env_reset_many failed")
        return obs, {}

    def step(self, actions):
        a = np.ascontiguousarray(actions, dtype=np.int32)
        obs = np.empty((self.num_envs, N_OBS), dtype=np.float32)
        if self._lib.it2env_step_many(self._arr, self.num_envs,
                                      a.ctypes.data_as(ctypes.POINTER(ctypes.c_int32)),
                                      self.threads, _f(obs), _f(self._rewards), _u8(self._term),
                                      _u8(self._trunc)) != 0:
            raise RuntimeError("it2env_step_many: an action out of 0..4, or no reset() first")
        return (obs, self._rewards.copy(), self._term.astype(bool), self._trunc.astype(bool), {})

    def close_extras(self, **kwargs):
        for h in self._handles:
            self._lib.it2env_destroy(h)
        self._handles = []


gymnasium.register(id="It2Nav-v0", entry_point="it2lab.gym:It2NavEnv",
                   vector_entry_point="it2lab.gym:It2NavVectorEnv")
