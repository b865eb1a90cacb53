#include "agent/it2_reward.h"

#include "it2_config.h"

void it2_reward_cfg_default(struct it2_reward_cfg *cfg)
{
    cfg->k_goal = IT2_K_GOAL;
    cfg->k_obs = IT2_K_OBS;
    cfg->r_end = IT2_R_END;
    cfg->d_safe = IT2_D_SAFE_M;
    cfg->beta = IT2_BETA_MPS;
    cfg->dt = IT2_DT_S;
}

float it2_reward(const struct it2_reward_cfg *cfg, float d_goal_prev,
                 float d_goal, float d_min, enum it2_outcome outcome)
{
    if (outcome == IT2_OUTCOME_GOAL) {
        return cfg->r_end;
    }
    if (outcome == IT2_OUTCOME_COLLISION) {
        return -cfg->r_end;
    }
    float approach = (d_goal_prev - d_goal) / (cfg->beta * cfg->dt);
    float near = (cfg->d_safe - d_min) / cfg->d_safe;
    if (near < 0.0f) {
        near = 0.0f;
    }
    return cfg->k_goal * approach - cfg->k_obs * near;
}
