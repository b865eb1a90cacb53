/* Online Q-learning (or SARSA) over any it2_model: one gradient step per
 * control step on the action taken (docs/model.md, "Q-learning"). */
#ifndef IT2_AGENT_H
#define IT2_AGENT_H

#include <stdint.h>

#include "it2_config.h"
#include "agent/it2_model.h"
#include "common/it2_rng.h"

struct it2_agent_cfg {
    float gamma;        /* discount, 0..1 (paper 0.9) */
    float epsilon;      /* exploration: probability of a random action, 0..1;
                           greedy with 1 - epsilon (paper: 0.85 greedy) */
    uint8_t sarsa;      /* 1: bootstrap from the action taken next (SARSA) */
    float rate_decay;   /* episodes: after k learning episodes the rates are
                           1 / (1 + k / rate_decay) of the network's; 0:
                           constant rates (the paper) */
    uint32_t schedule_start; /* learning episodes the schedule counts as done
                                at the start: a run that goes on from saved
                                parameters (a curriculum) keeps its rates */
};

/* Defaults from it2_config.h: gamma 0.9, epsilon 0.15, Q-learning, rate
 * decay IT2_RATE_DECAY_EPISODES. */
void it2_agent_cfg_default(struct it2_agent_cfg *cfg);

struct it2_agent {
    struct it2_model model;
    struct it2_agent_cfg cfg;
    struct it2_rng rng;            /* exploration stream */
    float x_prev[IT2_N_IN];        /* state of the pending transition */
    struct it2_transition pending; /* its action, whether it was explored;
                                      the rest filled in when it is learned
                                      from. Here, not on the stack: the
                                      MCU's control step has 1 KiB */
    uint8_t has_prev;              /* a transition waits for its reward */
    float q[IT2_N_OUT];            /* Q at the last state observed */
    float td_error;                /* TD error of the last update */
    uint32_t updates;              /* gradient steps taken */
    uint32_t refused;              /* steps the model refused (non-finite) */
    uint32_t episodes;             /* episodes ended while learning */
};

/* Bind the agent to a model; seed its exploration stream. */
void it2_agent_init(struct it2_agent *ag, const struct it2_model *model,
                    const struct it2_agent_cfg *cfg, uint32_t seed);

/* Forget the pending transition (a new episode starts). */
void it2_agent_reset(struct it2_agent *ag);

/* The action chosen by the last it2_agent_step was replaced by a (a safety
 * layer's): the pending transition is the one actually driven, explored
 * unless a is the greedy action. */
void it2_agent_override(struct it2_agent *ag, unsigned a);

/* A non-terminal state x was reached with `reward` for the pending
 * transition. learn: update on that transition; explore: epsilon-greedy,
 * else greedy. Writes the chosen action. The action is chosen on the
 * parameters before the update (the same Q gives target and choice).
 * An update the model refuses is counted in `refused`, not returned.
 * Returns IT2_OK, or the forward pass's error (no action is chosen). */
int it2_agent_step(struct it2_agent *ag, const float x[IT2_N_IN],
                   float reward, int learn, int explore, unsigned *action);

/* The episode ended in state x with `reward`. terminal (goal, collision):
 * target = reward; otherwise (timeout) bootstrap from x. Clears the
 * pending transition; a learning episode counts towards the rate
 * schedule. Returns IT2_OK or the forward pass's error. */
int it2_agent_end(struct it2_agent *ag, const float x[IT2_N_IN], float reward,
                  int terminal, int learn);

#endif /* IT2_AGENT_H */
