#include "app/it2_setup.h"

#include "app/it2_models.h"
#include "app/it2_options.h"
#include "it2_err.h"

/* The exploration stream must not repeat the weight-init stream. */
#define IT2_EXPLORE_SEED_MIX 0xa5a5a5a5u
/* Nor does the random evaluations' stream repeat either. */
#define IT2_EVAL_SEED_MIX 0x3c3c3c3cu

void it2_run_cfg_default(struct it2_run_cfg *cfg)
{
    cfg->algo = IT2_ALGO_IT2FNN_Q;
    cfg->seed = 1u;
    it2_agent_cfg_default(&cfg->agent);
    it2_app_cfg_default(&cfg->app);
}

int it2_app_setup(struct it2_app *app, const struct it2_run_cfg *cfg)
{
    int err = it2_options_check(cfg);
    if (err < 0) {
        return err;
    }
    if (cfg->app.select_best && !IT2_WITH_SELECT) {
        return IT2_E_INVAL; /* a build without policy selection */
    }
    struct it2_model model;
    err = it2_models_create((enum it2_algo)cfg->algo, cfg->seed, &model);
    if (err < 0) {
        return err;
    }
    struct it2_agent agent;
    it2_agent_init(&agent, &model, &cfg->agent, cfg->seed ^ IT2_EXPLORE_SEED_MIX);
    it2_app_init(app, &agent, &cfg->app);
    it2_rng_seed(&app->eval_rng, cfg->seed ^ IT2_EVAL_SEED_MIX);
    return IT2_OK;
}
