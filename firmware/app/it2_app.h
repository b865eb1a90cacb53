/* The control loop: frame in -> state -> agent (choose, learn) -> speed law
 * and heading change -> wheel speeds out. Knows the world only through
 * hal.h and the network only through it2_model. */
#ifndef IT2_APP_H
#define IT2_APP_H

#include <stdint.h>

#include "hal.h"
#include "agent/it2_agent.h"
#include "agent/it2_reward.h"
#include "nav/it2_detour.h"

struct it2_app_cfg {
    uint8_t learn;               /* 1: learn during training episodes */
    uint8_t explore;             /* 1: epsilon-greedy during training episodes */
    uint32_t frame_timeout_ms;   /* a peer silent this long is lost */
    struct it2_reward_cfg reward;
    struct it2_detour_cfg detour; /* boundary following, off by default */
};

/* Learn and explore on, a 5 s peer timeout, the spec's reward. */
void it2_app_cfg_default(struct it2_app_cfg *cfg);

struct it2_app {
    struct it2_agent agent;
    struct it2_app_cfg cfg;
    struct it2_detour detour;
    float d_goal_prev;     /* goal distance at the previous frame, metres */
    float d_min_prev;      /* smallest range at the previous frame, metres */
    int32_t episode;       /* episode of the previous frame */
    int32_t step;          /* step of the previous frame, -1 before any */
    uint32_t bad_frames;   /* frames refused (NaN, negative ranges, ...) */
};

/* Bind the loop to an agent that is already initialised. */
void it2_app_init(struct it2_app *app, const struct it2_agent *agent,
                  const struct it2_app_cfg *cfg);

/* Answer one frame. On a frame that cannot be trusted the command stops the
 * motors, the pending transition is dropped, and IT2_E_RANGE is returned;
 * cmd is always a valid answer to frame->seq. */
int it2_app_step(struct it2_app *app, const struct hal_frame *frame,
                 struct hal_command *cmd);

/* Read frames and answer them until the peer says done (IT2_OK) or is lost
 * (its error; the motors are stopped and one line is logged). */
int it2_app_run(struct it2_app *app);

/* Save the model's parameters through the HAL as a checked blob. buf is
 * caller storage of at least IT2_BLOB_SIZE(params_size) bytes. */
int it2_app_save(const struct it2_app *app, uint8_t *buf, size_t cap);

/* Load parameters saved by it2_app_save; the model keeps its parameters
 * unless the blob is whole and of the same kind and shape. */
int it2_app_load(struct it2_app *app, uint8_t *buf, size_t cap);

#endif /* IT2_APP_H */
