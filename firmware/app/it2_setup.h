/* One way to build a run from its options, shared by every target, so the
 * host controller and the microcontroller image take the same decisions
 * for the same seed. */
#ifndef IT2_SETUP_H
#define IT2_SETUP_H

#include <stdint.h>

#include "app/it2_app.h"

struct it2_run_cfg {
    const char *algo;            /* "it2fnn-q", "fnn-q" or "bp-q" */
    uint32_t seed;               /* initial weights and exploration */
    float greedy_prob;           /* paper's epsilon, 0..1 */
    uint8_t sarsa;               /* 1: SARSA, 0: Q-learning */
    float rate_decay;            /* learning-rate schedule, episodes (0: constant) */
    uint8_t learn;               /* 1: learn in training episodes */
    uint8_t explore;             /* 1: epsilon-greedy in training episodes */
    uint32_t frame_timeout_ms;   /* peer lost after this long */
    struct it2_reward_cfg reward;
    struct it2_detour_cfg detour;
};

/* IT2FNN-Q, seed 1, the paper's constants, learning and exploring. */
void it2_run_cfg_default(struct it2_run_cfg *cfg);

/* Initialise the network (from seed), the agent (exploration from a stream
 * derived from seed, never the weights' own) and the loop.
 * IT2_E_INVAL for an algorithm this build lacks or an option out of range. */
int it2_app_setup(struct it2_app *app, const struct it2_run_cfg *cfg);

#endif /* IT2_SETUP_H */
