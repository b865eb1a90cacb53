/* The environment is the control loop's world-facing half without its
 * agent: the same calls it2_app_step makes (it2_state_read, it2_reward,
 * it2_shield_filter, it2_drive) on the frames the simulator library
 * serves, so nothing of the firmware's model is written again here. */
#define _POSIX_C_SOURCE 200809L
#include "it2env.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "agent/it2_reward.h"
#include "app/it2_options.h"
#include "app/it2_setup.h"
#include "hal.h"
#include "it2sim.h"
#include "nav/it2_shield.h"
#include "robot/it2_drive.h"
#include "robot/it2_state.h"

#define ENV_MAX_ARGS 64
#define ENV_CONFIG_CAP 4096

struct it2env {
    it2sim_handle *sim;
    struct it2_reward_cfg reward;
    struct it2_shield shield;
    struct hal_frame frame;   /* the newest */
    float d_min;              /* its smallest range */
    int started;              /* reset since created */
    int ended;                /* the newest frame ended the episode */
    int reset_due;            /* it2env_step_many: reset at the next step */
    uint64_t seed;            /* the last reset's */
    char config[ENV_CONFIG_CAP];
};

static void env_error(char *err, size_t cap, const char *fmt, const char *what)
{
    if (err && cap > 0) {
        snprintf(err, cap, fmt, what);
    }
}

/* The firmware's options that are the world's, not an agent's. */
static int env_option(const struct it2_option *opt)
{
    return strncmp(opt->key, "reward.", 7) == 0 || strncmp(opt->key, "shield.", 7) == 0;
}

/* Split argv: the reward and shield options into cfg, the rest (in order)
 * to sim_argv. -1 with the error line in err. */
static int env_parse(int argc, const char *const argv[], struct it2_run_cfg *cfg,
                     const char **sim_argv, int *sim_argc, char *err, size_t cap)
{
    *sim_argc = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const struct it2_option *opt = strncmp(a, "--", 2) == 0 ? it2_option_find(a + 2) : NULL;
        if (!opt) {
            if (*sim_argc >= ENV_MAX_ARGS) {
                env_error(err, cap, "error: it2env: more than 64 simulator arguments%s", "");
                return -1;
            }
            sim_argv[(*sim_argc)++] = a;
            continue;
        }
        if (!env_option(opt)) {
            env_error(err, cap, "error: it2env: %s: an agent's option, not the environment's", a);
            return -1;
        }
        const char *value = NULL;
        if (opt->type != IT2_OPT_SET) {
            if (i + 1 >= argc) {
                env_error(err, cap, "error: it2env: %s: needs a value", a);
                return -1;
            }
            value = argv[++i];
        }
        if (it2_option_parse(opt, value, cfg) < 0) {
            env_error(err, cap, "error: it2env: %s: value out of range (it2nav run --help)", a);
            return -1;
        }
    }
    return 0;
}

static void env_config(struct it2env *env)
{
    const struct it2_reward_cfg *r = &env->reward;
    snprintf(env->config, sizeof env->config,
             "{\"simulator\": %s, \"env\": {\"reward.k_goal\": %.9g, \"reward.k_obs\": %.9g, "
             "\"reward.r_end\": %.9g, \"reward.r_collision\": %.9g, \"reward.d_safe\": %.9g, "
             "\"reward.per_metre\": %d, \"shield.margin_m\": %.9g}}",
             it2sim_config_json(env->sim), (double)r->k_goal, (double)r->k_obs,
             (double)r->r_end, (double)r->r_collision, (double)r->d_safe, r->per_metre,
             (double)env->shield.cfg.margin_m);
}

it2env *it2env_create(int argc, const char *const argv[], char *err, size_t cap)
{
    /* Only the world's fields are read: the reward and the shield. */
    struct it2_run_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    it2_reward_cfg_default(&cfg.app.reward);
    it2_shield_cfg_default(&cfg.app.shield);
    const char *sim_argv[ENV_MAX_ARGS];
    int sim_argc = 0;
    if (env_parse(argc, argv, &cfg, sim_argv, &sim_argc, err, cap) < 0) {
        return NULL;
    }
    it2env *env = calloc(1, sizeof *env);
    if (!env) {
        env_error(err, cap, "error: it2env: out of memory%s", "");
        return NULL;
    }
    env->sim = it2sim_create(sim_argc, sim_argv, err, cap);
    if (!env->sim) {
        free(env);
        return NULL;
    }
    env->reward = cfg.app.reward;
    it2_shield_init(&env->shield, &cfg.app.shield);
    env_config(env);
    return env;
}

void it2env_destroy(it2env *env)
{
    if (env) {
        it2sim_destroy(env->sim);
        free(env);
    }
}

const char *it2env_config_json(const it2env *env)
{
    return env ? env->config : NULL;
}

/* The observation and the info of the newest frame. */
static void env_observe(const struct it2env *env, float obs[IT2ENV_OBS],
                        struct it2env_info *info)
{
    const struct hal_frame *f = &env->frame;
    for (unsigned i = 0; i < HAL_BEAMS; i++) {
        obs[i] = f->ranges_m[i] < f->range_max_m ? f->ranges_m[i] : f->range_max_m;
    }
    obs[HAL_BEAMS] = f->goal_dist_m;
    obs[HAL_BEAMS + 1] = f->goal_angle_rad;
    if (!info) {
        return;
    }
    unsigned flags;
    if (it2_state_read(f->ranges_m, f->range_max_m, f->goal_angle_rad, info->state, &flags) < 0) {
        memset(info->state, 0, sizeof info->state);
    }
    struct it2sim_pose pose;
    it2sim_get_pose(env->sim, &pose);
    info->d_min_m = env->d_min;
    info->x_m = pose.x_m;
    info->y_m = pose.y_m;
    info->theta_rad = pose.theta_rad;
    info->step = f->step;
    info->goal = f->goal_reached;
    info->collision = f->collision;
}

int it2env_reset(it2env *env, uint64_t seed, float obs[IT2ENV_OBS], struct it2env_info *info)
{
    if (!env || it2sim_reset(env->sim, seed, &env->frame) < 0) {
        return -1;
    }
    env->d_min = it2_scan_min(env->frame.ranges_m, env->frame.range_max_m);
    env->started = 1;
    env->ended = 0;
    env->reset_due = 0;
    env->seed = seed;
    it2_shield_reset(&env->shield);
    env_observe(env, obs, info);
    if (info) {
        info->action = -1;
        info->shielded = 0;
    }
    return 0;
}

/* The admissible action nearest in angle to the one asked for: the
 * shield ranks by Q, and the nearest turn is what an agent asking for a
 * would rank next. Actions are in the order of their angles. */
static unsigned env_shield(struct it2env *env, unsigned a)
{
    float rank[IT2ENV_ACTIONS];
    for (unsigned b = 0; b < IT2ENV_ACTIONS; b++) {
        rank[b] = -(float)(b > a ? b - a : a - b);
    }
    const struct hal_frame *f = &env->frame;
    return it2_shield_filter(&env->shield, f->ranges_m, f->range_max_m,
                             it2_speed(env->d_min, f->range_max_m), rank, a);
}

int it2env_step(it2env *env, int32_t action, float obs[IT2ENV_OBS], float *reward,
                uint8_t *terminated, uint8_t *truncated, struct it2env_info *info)
{
    if (!env || !env->started || env->ended || action < 0 || action >= IT2ENV_ACTIONS) {
        return -1;
    }
    const unsigned asked = (unsigned)action;
    const unsigned a = env_shield(env, asked);
    const float d_goal_prev = env->frame.goal_dist_m;
    const float d_min_prev = env->d_min;
    const float range_max = env->frame.range_max_m;
    struct it2_wheels w = it2_drive(a, d_min_prev, range_max);
    if (it2sim_step(env->sim, w.left_mps, w.right_mps, &env->frame) < 0) {
        return -1;
    }
    const struct hal_frame *f = &env->frame;
    env->d_min = it2_scan_min(f->ranges_m, f->range_max_m);
    enum it2_outcome outcome = f->collision      ? IT2_OUTCOME_COLLISION
                               : f->goal_reached ? IT2_OUTCOME_GOAL
                               : f->timeout      ? IT2_OUTCOME_TIMEOUT
                                                 : IT2_OUTCOME_NONE;
    *reward = it2_reward(&env->reward, d_goal_prev, f->goal_dist_m, d_min_prev, env->d_min,
                         f->range_max_m, outcome);
    *terminated = f->collision || f->goal_reached;
    *truncated = !*terminated && f->timeout;
    env->ended = *terminated || *truncated;
    env_observe(env, obs, info);
    if (info) {
        info->action = (int32_t)a;
        info->shielded = a != asked;
    }
    return 0;
}

int it2env_reset_many(it2env *const envs[], size_t n, const uint64_t seeds[],
                      float obs[][IT2ENV_OBS])
{
    for (size_t i = 0; i < n; i++) {
        if (it2env_reset(envs[i], seeds[i], obs[i], NULL) < 0) {
            return -1;
        }
    }
    return 0;
}

/* splitmix64's step: the seed of an automatic reset from the one before,
 * so the environments of a vector never meet on a seed. */
static uint64_t env_next_seed(uint64_t s)
{
    uint64_t z = s + 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

struct env_batch {
    it2env *const *envs;
    const int32_t *actions;
    float (*obs)[IT2ENV_OBS];
    float *rewards;
    uint8_t *terminated;
    uint8_t *truncated;
    size_t from, to;
    int status;
};

/* Gymnasium's next-step autoreset: the step after an episode ended resets
 * it, with reward 0 and neither flag set. */
static void env_step_range(struct env_batch *b)
{
    for (size_t i = b->from; i < b->to; i++) {
        it2env *env = b->envs[i];
        int r;
        if (env && env->reset_due) {
            r = it2env_reset(env, env_next_seed(env->seed), b->obs[i], NULL);
            b->rewards[i] = 0.0f;
            b->terminated[i] = 0;
            b->truncated[i] = 0;
        } else {
            r = it2env_step(env, b->actions[i], b->obs[i], &b->rewards[i], &b->terminated[i],
                            &b->truncated[i], NULL);
            if (r == 0) {
                env->reset_due = b->terminated[i] || b->truncated[i];
            }
        }
        if (r < 0) {
            b->status = -1;
        }
    }
}

static void *env_step_thread(void *arg)
{
    env_step_range(arg);
    return NULL;
}

#define ENV_MAX_THREADS 16u

int it2env_step_many(it2env *const envs[], size_t n, const int32_t actions[], unsigned threads,
                     float obs[][IT2ENV_OBS], float rewards[], uint8_t terminated[],
                     uint8_t truncated[])
{
    if (threads < 1u) {
        threads = 1u;
    }
    if (threads > ENV_MAX_THREADS) {
        threads = ENV_MAX_THREADS;
    }
    if (threads > n) {
        threads = n > 0 ? (unsigned)n : 1u;
    }
    struct env_batch part[ENV_MAX_THREADS];
    pthread_t tid[ENV_MAX_THREADS];
    int started[ENV_MAX_THREADS] = { 0 };
    for (unsigned t = 0; t < threads; t++) {
        part[t] = (struct env_batch){ envs, actions, obs, rewards, terminated, truncated,
                                      n * t / threads, n * (t + 1) / threads, 0 };
        /* The first part runs here; a thread that cannot start runs here too. */
        started[t] = t > 0 && pthread_create(&tid[t], NULL, env_step_thread, &part[t]) == 0;
    }
    env_step_range(&part[0]);
    int status = part[0].status;
    for (unsigned t = 1; t < threads; t++) {
        if (started[t]) {
            pthread_join(tid[t], NULL);
        } else {
            env_step_range(&part[t]);
        }
        status |= part[t].status;
    }
    return status;
}
