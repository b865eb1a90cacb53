#include "app/it2_setup.h"

#include "app/it2_models.h"
#include "it2_err.h"

/* The exploration stream must not repeat the weight-init stream. */
#define IT2_EXPLORE_SEED_MIX 0xa5a5a5a5u

void it2_run_cfg_default(struct it2_run_cfg *cfg)
{
    struct it2_app_cfg app;
    it2_app_cfg_default(&app);
    cfg->algo = "it2fnn-q";
    cfg->seed = 1u;
    cfg->greedy_prob = IT2_GREEDY_PROB;
    cfg->sarsa = 0;
    cfg->rate_decay = IT2_RATE_DECAY_EPISODES;
    cfg->learn = app.learn;
    cfg->explore = app.explore;
    cfg->frame_timeout_ms = app.frame_timeout_ms;
    cfg->reward = app.reward;
    cfg->detour = app.detour;
}

int it2_app_setup(struct it2_app *app, const struct it2_run_cfg *cfg)
{
    if (!(cfg->greedy_prob >= 0.0f && cfg->greedy_prob <= 1.0f) ||
        !(cfg->rate_decay >= 0.0f) || cfg->frame_timeout_ms == 0u) {
        return IT2_E_INVAL;
    }
    struct it2_model model;
    int err = it2_models_create(cfg->algo, cfg->seed, &model);
    if (err < 0) {
        return err;
    }
    struct it2_agent_cfg acfg;
    it2_agent_cfg_default(&acfg);
    acfg.greedy_prob = cfg->greedy_prob;
    acfg.sarsa = cfg->sarsa;
    acfg.rate_decay = cfg->rate_decay;
    struct it2_agent agent;
    it2_agent_init(&agent, &model, &acfg, cfg->seed ^ IT2_EXPLORE_SEED_MIX);
    struct it2_app_cfg appcfg;
    appcfg.learn = cfg->learn;
    appcfg.explore = cfg->explore;
    appcfg.frame_timeout_ms = cfg->frame_timeout_ms;
    appcfg.reward = cfg->reward;
    appcfg.detour = cfg->detour;
    it2_app_init(app, &agent, &appcfg);
    return IT2_OK;
}
