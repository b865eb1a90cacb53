#include "app/it2_options.h"

#include <string.h>

#include "app/it2_models.h"
#include "common/it2_math.h"
#include "it2_err.h"

#define IT2_OPT_AT(field) ((uint16_t)offsetof(struct it2_run_cfg, field))
/* name, key and help: see IT2_WITH_OPTION_TEXT */
#if IT2_WITH_OPTION_TEXT
#define IT2_OPT_TEXT(name, key, help) name, key, help
#else
#define IT2_OPT_TEXT(name, key, help) "", "", ""
#endif

/* The order is the wire order of the MCU's CONFIG message: append new
 * options at the end of their group and bump MCU_PROTO_VERSION. */
const struct it2_option it2_options[] = {
    { IT2_OPT_TEXT("algo", "algo", "network: it2fnn-q, fnn-q, fnn-q81, bp-q or stream-q (it2fnn-q)"),
      IT2_OPT_AT(algo), IT2_OPT_ALGO, 0, 0.0f, 0.0f },
    { IT2_OPT_TEXT("seed", "seed", "initial weights and exploration (1)"),
      IT2_OPT_AT(seed), IT2_OPT_U32, 0, 0.0f, 4294967295.0f },
    { IT2_OPT_TEXT("epsilon", "agent.epsilon",
      "exploration: probability of a random action (0.15)"),
      IT2_OPT_AT(agent.epsilon), IT2_OPT_F32, 0, 0.0f, 1.0f },
    { IT2_OPT_TEXT("gamma", "agent.gamma", "discount of the Q-learning target (0.9)"),
      IT2_OPT_AT(agent.gamma), IT2_OPT_F32, 0, 0.0f, 1.0f },
    { IT2_OPT_TEXT("sarsa", "agent.sarsa",
      "bootstrap from the next action taken (SARSA), not the best"),
      IT2_OPT_AT(agent.sarsa), IT2_OPT_SET, 1, 0.0f, 1.0f },
    { IT2_OPT_TEXT("rate-decay", "agent.rate_decay",
      "learning rates x 1 / (1 + k / N) after k episodes; 0: constant (10)"),
      IT2_OPT_AT(agent.rate_decay), IT2_OPT_F32, 0, 0.0f, 1e6f },
    { IT2_OPT_TEXT("schedule-start", "agent.schedule_start",
      "the rate schedule starts as if N learning episodes were done (0)"),
      IT2_OPT_AT(agent.schedule_start), IT2_OPT_U32, 0, 0.0f, 4294967295.0f },
    { IT2_OPT_TEXT("no-learn", "learn", "no learning in training episodes"),
      IT2_OPT_AT(app.learn), IT2_OPT_SET, 0, 0.0f, 1.0f },
    { IT2_OPT_TEXT("no-explore", "explore", "greedy actions in training episodes too"),
      IT2_OPT_AT(app.explore), IT2_OPT_SET, 0, 0.0f, 1.0f },
    { IT2_OPT_TEXT("timeout", "frame_timeout_ms",
      "seconds without a frame before the peer is lost (5)"),
      IT2_OPT_AT(app.frame_timeout_ms), IT2_OPT_MS, 0, 1.0f, 86400000.0f },
    { IT2_OPT_TEXT("k-goal", "reward.k_goal", "weight of the approach term (0.09)"),
      IT2_OPT_AT(app.reward.k_goal), IT2_OPT_F32, 0, 0.0f, 100.0f },
    { IT2_OPT_TEXT("k-obs", "reward.k_obs", "weight of the obstacle term (0.09)"),
      IT2_OPT_AT(app.reward.k_obs), IT2_OPT_F32, 0, 0.0f, 100.0f },
    { IT2_OPT_TEXT("r-end", "reward.r_end", "reward at the goal (0.3)"),
      IT2_OPT_AT(app.reward.r_end), IT2_OPT_F32, 0, 0.0f, 100.0f },
    { IT2_OPT_TEXT("r-collision", "reward.r_collision", "penalty of a collision (0.3)"),
      IT2_OPT_AT(app.reward.r_collision), IT2_OPT_F32, 0, 0.0f, 100.0f },
    { IT2_OPT_TEXT("d-safe", "reward.d_safe",
      "metres: nearer to an obstacle is penalised (0.5)"),
      IT2_OPT_AT(app.reward.d_safe), IT2_OPT_F32, 0, 0.01f, 5.0f },
    { IT2_OPT_TEXT("approach-per-metre", "reward.per_metre",
      "approach term per metre the speed law allowed"),
      IT2_OPT_AT(app.reward.per_metre), IT2_OPT_SET, 1, 0.0f, 1.0f },
    { IT2_OPT_TEXT("approach-per-max-step", "reward.per_metre",
      "approach term per beta dt metres (the default)"),
      IT2_OPT_AT(app.reward.per_metre), IT2_OPT_SET, 0, 0.0f, 1.0f },
    { IT2_OPT_TEXT("detour-stall", "detour.stall_steps",
      "follow a boundary after N steps without progress; 0: off (100)"),
      IT2_OPT_AT(app.detour.stall_steps), IT2_OPT_U16, 0, 0.0f, 65535.0f },
    { IT2_OPT_TEXT("detour-progress", "detour.progress_m",
      "metres a new best goal distance must gain to count as progress (0.1)"),
      IT2_OPT_AT(app.detour.progress_m), IT2_OPT_F32, 0, 0.0f, 5.0f },
    { IT2_OPT_TEXT("detour-follow", "detour.follow_m",
      "metres kept from the followed boundary (0.7)"),
      IT2_OPT_AT(app.detour.follow_m), IT2_OPT_F32, 0, 0.21f, 5.0f },
    { IT2_OPT_TEXT("detour-hit", "detour.hit_m",
      "metres: follow at once nearer than this (0.3)"),
      IT2_OPT_AT(app.detour.hit_m), IT2_OPT_F32, 0, 0.0f, 5.0f },
    { IT2_OPT_TEXT("shield-margin", "shield.margin_m",
      
          "safety shield: clearance in metres the next move must keep; 0: off (0.1)"),
      IT2_OPT_AT(app.shield.margin_m), IT2_OPT_F32, 0, 0.0f, 2.0f },
    { IT2_OPT_TEXT("select-best", "select_best",
      
          "final evaluation and saved parameters from the best periodic evaluation (off)"),
      IT2_OPT_AT(app.select_best), IT2_OPT_SET, 1, 0.0f, 1.0f },
    { IT2_OPT_TEXT("no-select-best", "select_best",
      "the last training episode's parameters (the default)"),
      IT2_OPT_AT(app.select_best), IT2_OPT_SET, 0, 0.0f, 1.0f },
    { IT2_OPT_TEXT("random-eval", "eval_random",
      
          "evaluations act uniformly at random through the shield: the learning-speed floor"),
      IT2_OPT_AT(app.eval_random), IT2_OPT_SET, 1, 0.0f, 1.0f },
    { IT2_OPT_TEXT("detour-train", "detour_train",
      "the detour layer drives training episodes too; the agent learns from its moves (off)"),
      IT2_OPT_AT(app.detour_train), IT2_OPT_SET, 1, 0.0f, 1.0f },
};

const unsigned it2_options_count = sizeof it2_options / sizeof it2_options[0];

const struct it2_option *it2_option_find(const char *name)
{
    for (unsigned i = 0; i < it2_options_count; i++) {
        if (!strcmp(it2_options[i].name, name)) {
            return &it2_options[i];
        }
    }
    return NULL;
}

int it2_option_is_home(unsigned i)
{
    for (unsigned j = 0; j < i; j++) {
        if (it2_options[j].offset == it2_options[i].offset) {
            return 0;
        }
    }
    return 1;
}

static void *it2_field(const struct it2_option *opt, struct it2_run_cfg *cfg)
{
    return (uint8_t *)cfg + opt->offset;
}

static const void *it2_cfield(const struct it2_option *opt, const struct it2_run_cfg *cfg)
{
    return (const uint8_t *)cfg + opt->offset;
}

static unsigned it2_width(enum it2_opt_type type)
{
    switch (type) {
    case IT2_OPT_F32:
    case IT2_OPT_U32:
    case IT2_OPT_MS:
        return 4u;
    case IT2_OPT_U16:
        return 2u;
    default:
        return 1u;
    }
}

/* Integers as float: exact up to 2^24, and the bounds are floats too. */
uint32_t it2_option_get_u32(const struct it2_option *opt, const struct it2_run_cfg *cfg)
{
    const void *f = it2_cfield(opt, cfg);
    switch ((enum it2_opt_type)opt->type) {
    case IT2_OPT_U32:
    case IT2_OPT_MS: {
        uint32_t v;
        memcpy(&v, f, sizeof v);
        return v;
    }
    case IT2_OPT_U16: {
        uint16_t v;
        memcpy(&v, f, sizeof v);
        return v;
    }
    case IT2_OPT_F32:
        return 0u;
    default:
        return *(const uint8_t *)f;
    }
}

float it2_option_get_f32(const struct it2_option *opt, const struct it2_run_cfg *cfg)
{
    if (opt->type == IT2_OPT_F32) {
        float v;
        memcpy(&v, it2_cfield(opt, cfg), sizeof v);
        return v;
    }
    return (float)it2_option_get_u32(opt, cfg);
}

int it2_option_check(const struct it2_option *opt, const struct it2_run_cfg *cfg)
{
    switch ((enum it2_opt_type)opt->type) {
    case IT2_OPT_ALGO:
        return it2_algo_name((enum it2_algo)cfg->algo) != NULL;
    case IT2_OPT_SET:
        return it2_option_get_u32(opt, cfg) <= 1u;
    case IT2_OPT_U32:
    case IT2_OPT_MS: {
        /* Compared as integers: a float bound cannot hold 2^32 - 1. */
        uint32_t v = it2_option_get_u32(opt, cfg);
        return v >= (uint32_t)opt->lo && (opt->hi >= 4294967295.0f || v <= (uint32_t)opt->hi);
    }
    default: {
        float v = it2_option_get_f32(opt, cfg);
        return it2_isfinite(v) && v >= opt->lo && v <= opt->hi;
    }
    }
}

int it2_options_check(const struct it2_run_cfg *cfg)
{
    for (unsigned i = 0; i < it2_options_count; i++) {
        if (!it2_option_check(&it2_options[i], cfg)) {
            return IT2_E_INVAL;
        }
    }
    return IT2_OK;
}

size_t it2_options_wire_size(void)
{
    size_t n = 0;
    for (unsigned i = 0; i < it2_options_count; i++) {
        if (it2_option_is_home(i)) {
            n += it2_width((enum it2_opt_type)it2_options[i].type);
        }
    }
    return n;
}

size_t it2_options_encode(const struct it2_run_cfg *cfg, uint8_t *out, size_t cap)
{
    size_t n = it2_options_wire_size();
    if (cap < n) {
        return 0u;
    }
    uint8_t *p = out;
    for (unsigned i = 0; i < it2_options_count; i++) {
        const struct it2_option *opt = &it2_options[i];
        if (!it2_option_is_home(i)) {
            continue;
        }
        unsigned w = it2_width((enum it2_opt_type)opt->type);
        uint32_t bits;
        if (opt->type == IT2_OPT_F32) {
            float v = it2_option_get_f32(opt, cfg);
            memcpy(&bits, &v, sizeof bits);
        } else {
            bits = it2_option_get_u32(opt, cfg);
        }
        for (unsigned b = 0; b < w; b++) {
            *p++ = (uint8_t)(bits >> (8u * b));
        }
    }
    return n;
}

int it2_options_decode(const uint8_t *p, size_t n, struct it2_run_cfg *cfg)
{
    if (n != it2_options_wire_size()) {
        return IT2_E_CORRUPT;
    }
    struct it2_run_cfg next = *cfg;
    for (unsigned i = 0; i < it2_options_count; i++) {
        const struct it2_option *opt = &it2_options[i];
        if (!it2_option_is_home(i)) {
            continue;
        }
        unsigned w = it2_width((enum it2_opt_type)opt->type);
        uint32_t bits = 0;
        for (unsigned b = 0; b < w; b++) {
            bits |= (uint32_t)*p++ << (8u * b);
        }
        void *f = it2_field(opt, &next);
        if (w == 4u) {
            memcpy(f, &bits, sizeof bits);
        } else if (w == 2u) {
            uint16_t v = (uint16_t)bits;
            memcpy(f, &v, sizeof v);
        } else {
            *(uint8_t *)f = (uint8_t)bits;
        }
    }
    if (it2_options_check(&next) < 0) {
        return IT2_E_INVAL;
    }
    *cfg = next;
    return IT2_OK;
}
