#include "agent/it2_agent.h"

#include <string.h>

#include "agent/it2_policy.h"
#include "it2_err.h"

void it2_agent_cfg_default(struct it2_agent_cfg *cfg)
{
    cfg->gamma = IT2_GAMMA;
    cfg->epsilon = IT2_EPSILON;
    cfg->sarsa = 0;
    cfg->rate_decay = IT2_RATE_DECAY_EPISODES;
    cfg->schedule_start = 0u;
}

/* Rates that fall as 1/k satisfy the conditions under which Q-learning
 * settles (sum infinite, sum of squares finite); with constant rates the
 * greedy policy after any episode is a fresh draw from the last few
 * episodes' updates (docs/model.md, "Learning-rate schedule"). */
static void it2_agent_scale(struct it2_agent *ag)
{
    if (ag->cfg.rate_decay > 0.0f) {
        float k = (float)ag->episodes;
        ag->model.scale_rates(ag->model.net, 1.0f / (1.0f + k / ag->cfg.rate_decay));
    }
}

void it2_agent_init(struct it2_agent *ag, const struct it2_model *model,
                    const struct it2_agent_cfg *cfg, uint32_t seed)
{
    memset(ag, 0, sizeof *ag);
    ag->model = *model;
    ag->cfg = *cfg;
    it2_rng_seed(&ag->rng, seed);
    ag->episodes = cfg->schedule_start;
    if (ag->episodes > 0u) {
        it2_agent_scale(ag);
    }
}

void it2_agent_reset(struct it2_agent *ag)
{
    ag->has_prev = 0;
}

/* ag->q is still Q at the state where the replaced action was chosen. */
void it2_agent_override(struct it2_agent *ag, unsigned a)
{
    ag->pending.a = a;
    ag->pending.explored = a != it2_policy_greedy(ag->q);
}

static float it2_max_q(const float q[IT2_N_OUT])
{
    return q[it2_policy_greedy(q)];
}

/* One copy for both callers: inlined twice it took the MCU image past its
 * flash budget. */
#if defined(__GNUC__)
#define IT2_AGENT_NOINLINE __attribute__((noinline))
#else
#define IT2_AGENT_NOINLINE
#endif

/* Step on the pending transition, which got reward and bootstraps from
 * next. A refusal leaves the model as it was; it is counted, and the
 * robot goes on. */
static IT2_AGENT_NOINLINE void it2_agent_learn(struct it2_agent *ag, float reward, float next,
                            int end)
{
    struct it2_transition *t = &ag->pending;
    /* x is set here, not with the action: the agent may have been copied
     * since (it2_app_init takes it by value). */
    t->x = ag->x_prev;
    t->reward = reward;
    t->gamma = ag->cfg.gamma;
    t->next = next;
    t->end = (uint8_t)(end != 0);
    int err = ag->model.update(ag->model.net, t, &ag->td_error);
    if (err == IT2_OK) {
        ag->updates++;
    } else {
        ag->refused++;
    }
}

int it2_agent_step(struct it2_agent *ag, const float x[IT2_N_IN],
                   float reward, int learn, int explore, unsigned *action)
{
    int err = ag->model.forward(ag->model.net, x, ag->q);
    if (err < 0) {
        return err;
    }
    unsigned greedy = it2_policy_greedy(ag->q);
    unsigned a = explore ? it2_policy_egreedy(ag->q, ag->cfg.epsilon, &ag->rng)
                         : greedy;
    if (learn && ag->has_prev) {
        float next = ag->cfg.sarsa ? ag->q[a] : ag->q[greedy];
        it2_agent_learn(ag, reward, next, 0);
    }
    memcpy(ag->x_prev, x, sizeof ag->x_prev);
    ag->pending.a = a;
    ag->pending.explored = a != greedy;
    ag->has_prev = 1;
    *action = a;
    return IT2_OK;
}

static void it2_agent_schedule(struct it2_agent *ag)
{
    ag->episodes++;
    it2_agent_scale(ag);
}

int it2_agent_end(struct it2_agent *ag, const float x[IT2_N_IN], float reward,
                  int terminal, int learn)
{
    int err = ag->model.forward(ag->model.net, x, ag->q);
    if (err == IT2_OK && learn && ag->has_prev) {
        /* SARSA has no next action at a timeout: bootstrap from the
         * greedy one, as Q-learning does. */
        float next = terminal ? 0.0f : it2_max_q(ag->q);
        it2_agent_learn(ag, reward, next, 1);
    }
    if (learn) {
        it2_agent_schedule(ag);
    }
    ag->has_prev = 0;
    return err;
}
