/* it2env: the robot as a learning environment, one episode at a time
 * (Gymnasium's reset and step), for agents outside the firmware: the
 * simulator library (sim/include/it2sim.h) under the firmware's own
 * action set, speed law, reward and safety shield, so an agent trained
 * here faces exactly what IT2FNN-Q faces. tools/it2lab/gym.py wraps it
 * as It2Nav-v0 (docs/gym.md).
 *
 * Observation (IT2ENV_OBS floats): the 15 ranges (metres from the centre,
 * capped at D as the firmware reads them), the goal distance (metres) and
 * the goal bearing (radians, (-pi, pi], left positive). Action: 0..4, the
 * firmware's (docs/model.md, "Actions"). Reward: it2_reward of the move.
 * An episode ends at the goal or a collision (terminated) or at the step
 * limit (truncated, the firmware's timeout: a shaped reward, no terminal).
 *
 * Not thread-safe; handles are independent, so threads may step
 * different ones (it2env_step_many does). Calls return 0, or -1 on
 * misuse (a step before reset or after the end, an action out of range). */
#ifndef IT2ENV_H
#define IT2ENV_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define IT2ENV_OBS 17     /* HAL_BEAMS ranges, goal distance, goal bearing */
#define IT2ENV_ACTIONS 5  /* HAL_ACTIONS */
#define IT2ENV_STATE 4    /* IT2_N_IN: the firmware's normalised state */

typedef struct it2env it2env;

/* What a step did beyond the observation. */
struct it2env_info {
    float state[IT2ENV_STATE]; /* the firmware's network input at the frame:
                                  [s_left, s_front, s_right] / D, s_goal / pi */
    float d_min_m;             /* smallest range */
    float x_m, y_m, theta_rad; /* pose, world frame */
    int32_t step;              /* steps into the episode */
    int32_t action;            /* the action driven (after the shield); -1 at reset */
    uint8_t shielded;          /* 1: the shield replaced the action asked for */
    uint8_t goal;              /* the move reached the goal */
    uint8_t collision;         /* the move touched an obstacle or wall */
};

/* A new environment. argv: it2sim's options ({"--map", FILE, "--noise",
 * "0.05", "--max-steps", "2000", ...}; not the modes, no program name) and
 * the firmware's reward and shield options (--k-goal, --k-obs, --r-end,
 * --r-collision, --d-safe, --approach-per-metre, --shield-margin M, 0
 * turning the shield off). NULL on a bad option or map, with one line in
 * err (cap bytes). */
it2env *it2env_create(int argc, const char *const argv[], char *err, size_t cap);

void it2env_destroy(it2env *env);

/* The simulator's resolved settings (it2sim --print-config) and the
 * environment's own, as one line of JSON; valid until destroyed. */
const char *it2env_config_json(const it2env *env);

/* A new episode from the map's start, its noise streams started from seed
 * (the streams a run with --seed seed gives its first episode). */
int it2env_reset(it2env *env, uint64_t seed, float obs[IT2ENV_OBS], struct it2env_info *info);

/* Drive action for one control period. */
int it2env_step(it2env *env, int32_t action, float obs[IT2ENV_OBS], float *reward,
                uint8_t *terminated, uint8_t *truncated, struct it2env_info *info);

/* One step of each of n environments (a vector of them), spread over
 * threads (at most `threads`; 1 steps them here), each reset after it
 * ends, from the next of its own seeds: env i's k-th automatic reset uses
 * seeds[i] + k + 1 (it2env_reset_many gave seeds[i]). obs gets the
 * observation after the reset, as Gymnasium's same-step autoreset does;
 * the last observation of an ended episode is dropped. Returns 0, or -1
 * when any step failed (that env's row is left as it was). */
int it2env_step_many(it2env *const envs[], size_t n, const int32_t actions[], unsigned threads,
                     float obs[][IT2ENV_OBS], float rewards[], uint8_t terminated[],
                     uint8_t truncated[]);

/* it2env_reset of each of n environments, env i from seeds[i]. */
int it2env_reset_many(it2env *const envs[], size_t n, const uint64_t seeds[],
                      float obs[][IT2ENV_OBS]);

#ifdef __cplusplus
}
#endif

#endif /* IT2ENV_H */
