#include "app/it2_app.h"

#include <string.h>

#include "common/it2_math.h"
#include "it2_err.h"
#include "params/it2_blob.h"
#include "robot/it2_drive.h"
#include "robot/it2_state.h"

void it2_app_cfg_default(struct it2_app_cfg *cfg)
{
    cfg->learn = 1;
    cfg->explore = 1;
    cfg->frame_timeout_ms = 5000u;
    it2_reward_cfg_default(&cfg->reward);
    it2_detour_cfg_default(&cfg->detour);
    it2_shield_cfg_default(&cfg->shield);
    cfg->select_best = 0;
    cfg->eval_random = 0;
    cfg->detour_train = 0;
}

/* The random evaluations' stream before it2_app_setup reseeds it. */
#define IT2_APP_EVAL_SEED 0x5eed5eedu

void it2_app_init(struct it2_app *app, const struct it2_agent *agent,
                  const struct it2_app_cfg *cfg)
{
    memset(app, 0, sizeof *app);
    app->agent = *agent;
    app->cfg = *cfg;
    app->step = -1;
    app->newest_episode = INT32_MIN;
    app->newest_step = INT32_MIN;
    it2_detour_init(&app->detour, &cfg->detour);
    it2_shield_init(&app->shield, &cfg->shield);
    it2_select_init(&app->select);
    it2_rng_seed(&app->eval_rng, IT2_APP_EVAL_SEED);
}

static enum it2_outcome it2_frame_outcome(const struct hal_frame *f)
{
    if (f->collision) {
        return IT2_OUTCOME_COLLISION;
    }
    if (f->goal_reached) {
        return IT2_OUTCOME_GOAL;
    }
    return f->timeout ? IT2_OUTCOME_TIMEOUT : IT2_OUTCOME_NONE;
}

/* Where a frame stands against the newest one seen: 1 for one no newer
 * (a repeat or a delayed frame: stale), else it becomes the newest. A
 * frame that skips steps is counted here; it starts afresh because it
 * does not continue the previous one. */
static int it2_frame_stale(struct it2_app *app, const struct hal_frame *f)
{
    int32_t e = app->newest_episode, s = app->newest_step;
    if (f->episode < e || (f->episode == e && f->step <= s)) {
        if (f->episode == e && f->step == s) {
            app->input.repeats++;
        } else {
            app->input.backwards++;
        }
        return 1;
    }
    if (f->step != 0 && !(f->episode == e && f->step - 1 == s)) {
        app->input.gaps++;
    }
    app->newest_episode = f->episode;
    app->newest_step = f->step;
    return 0;
}

/* A frame that does not follow the previous one (new episode, or a gap),
 * or whose goal distance moved further than the robot can, starts afresh:
 * no transition spans it. */
static int it2_frame_continues(struct it2_app *app, const struct hal_frame *f)
{
    if (!(f->step > 0 && f->episode == app->episode && f->step - 1 == app->step)) {
        return 0;
    }
    float jump = f->goal_dist_m - app->d_goal_prev;
    if (jump > IT2_APP_GOAL_JUMP_M || jump < -IT2_APP_GOAL_JUMP_M) {
        app->input.jumps++;
        return 0;
    }
    return 1;
}

static void it2_command_stop(struct hal_command *cmd)
{
    cmd->left_mps = 0.0f;
    cmd->right_mps = 0.0f;
    cmd->action = -1;
}

/* The network state of a frame; IT2_E_RANGE for one that cannot be
 * trusted (NaN, infinite or negative ranges, bad D, goal or bearing),
 * counted under its first reason; repaired readings are counted too. */
static int it2_frame_state(struct it2_app *app, const struct hal_frame *f,
                           float x[IT2_N_IN])
{
    struct it2_app_input *in = &app->input;
    unsigned flags;
    int err = it2_state_read(f->ranges_m, f->range_max_m, f->goal_angle_rad, x, &flags);
    if (flags & IT2_SCAN_BAD_D) {
        in->bad_d++;
    } else if (flags & IT2_SCAN_BAD_RANGE) {
        in->bad_range++;
    } else if (flags & IT2_SCAN_BAD_ANGLE) {
        in->bad_angle++;
    } else if (!(it2_isfinite(f->goal_dist_m) && f->goal_dist_m >= 0.0f)) {
        in->bad_goal++;
        err = IT2_E_RANGE;
    } else {
        in->clamped += (flags & IT2_SCAN_CLAMPED) != 0u;
        in->wrapped += (flags & IT2_SCAN_WRAPPED) != 0u;
    }
    return err;
}

/* Choose (and learn from the transition into x), or end the episode. */
static int it2_app_act(struct it2_app *app, const struct hal_frame *f,
                       const float x[IT2_N_IN], float reward,
                       enum it2_outcome outcome, float d_min,
                       struct hal_command *cmd)
{
    int learn = app->cfg.learn && !f->eval;
    if (outcome != IT2_OUTCOME_NONE) {
        return it2_agent_end(&app->agent, x, reward,
                             outcome != IT2_OUTCOME_TIMEOUT, learn);
    }
    unsigned a = 0;
    int err = IT2_OK;
    /* The detour layer drives greedy runs, and training episodes only with
     * cfg.detour_train: by default training is the policy's alone, so where
     * no greedy run needs a detour the learned policy, and its greedy path,
     * are those without the layer. Random evaluations are the
     * learning-speed floor: random actions alone. */
    int greedy = f->eval && !app->cfg.eval_random;
    int layer = greedy || (!f->eval && app->cfg.detour_train);
    if (layer && it2_detour_step(&app->detour, f->ranges_m, x, f->range_max_m, f->goal_dist_m,
                                 d_min, &a)) {
        if (greedy) {
            it2_agent_reset(&app->agent); /* a greedy run learns nothing */
        } else {
            /* The detour's move a is the transition's action: Q-learning's
             * target takes the best next action, so it learns off-policy. */
            unsigned policy;
            err = it2_agent_step(&app->agent, x, reward, learn, 0, &policy);
            it2_agent_override(&app->agent, a);
        }
    } else {
        int explore = app->cfg.explore && !f->eval;
        err = it2_agent_step(&app->agent, x, reward, learn, explore, &a);
        if (err == IT2_OK && f->eval && app->cfg.eval_random) {
            a = (unsigned)it2_rng_below(&app->eval_rng, IT2_N_OUT);
            it2_agent_override(&app->agent, a);
        }
    }
    if (err == IT2_OK) {
        /* The shield has the last word over policy and detour alike; what
         * it drives is what the pending transition learns from. */
        unsigned safe = it2_shield_filter(&app->shield, f->ranges_m, f->range_max_m,
                                          it2_speed(d_min, f->range_max_m), app->agent.q, a);
        if (safe != a) {
            it2_agent_override(&app->agent, safe);
            a = safe;
        }
        it2_detour_drove(&app->detour, a, it2_speed(d_min, f->range_max_m) * IT2_DT_S);
        struct it2_wheels w = it2_drive(a, d_min, f->range_max_m);
        cmd->left_mps = w.left_mps;
        cmd->right_mps = w.right_mps;
        cmd->action = (int32_t)a;
    }
    return err;
}

/* Policy selection: a periodic evaluation that ends offers its
 * parameters; the final evaluation starts from the best one offered. No
 * learning happens in evaluations, so restoring at each of its fresh
 * starts gives the same parameters. */
static void it2_app_select(struct it2_app *app, const struct hal_frame *f, int continues,
                           enum it2_outcome outcome)
{
    if (!app->cfg.select_best) {
        return;
    }
    if (f->eval == IT2_EVAL_PERIODIC && outcome != IT2_OUTCOME_NONE) {
        (void)it2_select_offer(&app->select, &app->agent.model,
                               outcome == IT2_OUTCOME_GOAL, f->step, f->episode);
    } else if (f->eval == IT2_EVAL_FINAL && !continues) {
        (void)it2_select_restore(&app->select, &app->agent.model);
    }
}

int it2_app_step(struct it2_app *app, const struct hal_frame *f,
                 struct hal_command *cmd)
{
    memset(cmd, 0, sizeof *cmd);
    cmd->seq = f->seq;
    cmd->utime = f->utime;
    it2_command_stop(cmd);
    app->input.frames++;

    int stale = it2_frame_stale(app, f);
    float x[IT2_N_IN];
    int err = it2_frame_state(app, f, x);
    if (err < 0) {
        app->bad_frames++;
        app->step = -1;
        it2_agent_reset(&app->agent);
        cmd->errors = (int32_t)app->agent.refused;
        return err;
    }

    int continues = !stale && it2_frame_continues(app, f);
    if (!continues) {
        it2_agent_reset(&app->agent);
        it2_detour_reset(&app->detour, f->goal_dist_m);
        it2_shield_reset(&app->shield);
    }
    float d_min = it2_scan_min(f->ranges_m, f->range_max_m);
    enum it2_outcome outcome = continues ? it2_frame_outcome(f) : IT2_OUTCOME_NONE;
    float reward = continues ? it2_reward(&app->cfg.reward, app->d_goal_prev,
                                          f->goal_dist_m, app->d_min_prev,
                                          d_min, f->range_max_m, outcome)
                             : 0.0f;
    it2_app_select(app, f, continues, outcome);
    err = it2_app_act(app, f, x, reward, outcome, d_min, cmd);
    if (stale) {
        /* Which answer to this (episode, step) the world obeyed is not
         * known, and its transition may have been learned already: none
         * starts here. */
        it2_agent_reset(&app->agent);
    }

    memcpy(cmd->q, app->agent.q, sizeof cmd->q);
    cmd->reward = reward;
    cmd->errors = (int32_t)app->agent.refused;
    app->d_goal_prev = f->goal_dist_m;
    app->d_min_prev = d_min;
    app->episode = f->episode;
    app->step = stale ? -1 : f->step;
    return err;
}

unsigned it2_app_counters(const struct it2_app *app, const char *names[],
                          uint32_t values[], unsigned cap)
{
    const struct it2_app_input *in = &app->input;
    static const char *const n[] = {
        "frames", "rejected", "bad_d", "bad_range", "bad_angle", "bad_goal",
        "clamped", "wrapped", "jumps", "gaps", "repeats", "backwards",
        "updates", "refused",
    };
    const uint32_t v[] = {
        in->frames, app->bad_frames, in->bad_d, in->bad_range, in->bad_angle,
        in->bad_goal, in->clamped, in->wrapped, in->jumps, in->gaps,
        in->repeats, in->backwards, app->agent.updates, app->agent.refused,
    };
    unsigned count = (unsigned)(sizeof v / sizeof v[0]);
    for (unsigned i = 0; i < count && i < cap; i++) {
        names[i] = n[i];
        values[i] = v[i];
    }
    return count;
}

int it2_app_run(struct it2_app *app)
{
    struct hal_frame frame;
    struct hal_command cmd;
    for (;;) {
        int err = hal_frame_read(&frame, app->cfg.frame_timeout_ms);
        if (err == IT2_E_CORRUPT) {
            continue; /* dropped and counted by the binding */
        }
        if (err < 0) {
            hal_motors_stop();
            hal_log("no frame from the simulator: motors stopped", err);
            return err;
        }
        if (frame.done) {
            hal_motors_stop();
            return IT2_OK;
        }
        if (it2_app_step(app, &frame, &cmd) == IT2_E_RANGE) {
            hal_log("bad sensor frame (NaN, infinite or negative value, bad D or bearing): "
                    "motors stopped; seq",
                    frame.seq);
        }
        err = hal_command_write(&cmd);
        if (err < 0) {
            hal_motors_stop();
            hal_log("cannot send the motor command: motors stopped", err);
            return err;
        }
    }
}

int it2_app_save(const struct it2_app *app, uint8_t *buf, size_t cap)
{
    const struct it2_model *m = &app->agent.model;
    return it2_blob_save(m->algo, m->params, m->params_size, buf, cap);
}

int it2_app_load(struct it2_app *app, uint8_t *buf, size_t cap)
{
    const struct it2_model *m = &app->agent.model;
    int err = it2_blob_load(m->algo, m->params, m->params_size, buf, cap);

    m->params_written(m->net); /* after a refusal too: one sort more */
    return err;
}
