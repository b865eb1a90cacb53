/* The control loop: frame in -> state -> agent (choose, learn) -> speed law
 * and heading change -> wheel speeds out. Knows the world only through
 * hal.h and the network only through it2_model. */
#ifndef IT2_APP_H
#define IT2_APP_H

#include <stdint.h>

#include "hal.h"
#include "agent/it2_agent.h"
#include "agent/it2_reward.h"
#include "app/it2_select.h"
#include "common/it2_rng.h"
#include "nav/it2_detour.h"
#include "nav/it2_shield.h"

struct it2_app_cfg {
    uint8_t learn;               /* 1: learn during training episodes */
    uint8_t explore;             /* 1: epsilon-greedy during training episodes */
    uint32_t frame_timeout_ms;   /* a peer silent this long is lost */
    struct it2_reward_cfg reward;
    struct it2_detour_cfg detour; /* boundary following, off by default */
    struct it2_shield_cfg shield; /* safety shield, on by default */
    uint8_t select_best;         /* 1: the final evaluation (and the saved
                                    parameters) use the best periodic one's */
    uint8_t eval_random;         /* 1: evaluations act uniformly at random
                                    (through the shield): the floor of the
                                    learning-speed measure */
    uint8_t detour_train;        /* 1: the detour layer drives training
                                    episodes too, and the agent learns
                                    from its moves (off-policy) */
};

/* Learn and explore on, a 5 s peer timeout, the spec's reward, no policy
 * selection, greedy evaluations. */
void it2_app_cfg_default(struct it2_app_cfg *cfg);

/* The centre moves at most beta dt (0.2 m) in a control step, so the goal
 * distance cannot change by more; a change of five such steps is not a
 * motion but a bad reading, and no transition spans it (one across it
 * would pay many steps' approach at once). */
#define IT2_APP_GOAL_JUMP_M (5.0f * IT2_BETA_MPS * IT2_DT_S)

/* What the loop made of its input, per kind, since it2_app_init
 * (docs/design.md, "Bad input"). A frame is counted under every kind of
 * sequence fault it has, and a rejected one under the first reason of
 * D, ranges, bearing, goal distance. */
struct it2_app_input {
    uint32_t frames;       /* frames answered */
    uint32_t bad_d;        /* rejected: D not finite, or not positive */
    uint32_t bad_range;    /* rejected: a range NaN, infinite or negative */
    uint32_t bad_angle;    /* rejected: goal bearing not finite or beyond 100 rad */
    uint32_t bad_goal;     /* rejected: goal distance NaN, infinite or negative */
    uint32_t clamped;      /* a range above D, read as D */
    uint32_t wrapped;      /* goal bearing outside (-pi, pi], wrapped into it */
    uint32_t jumps;        /* goal distance off by more than IT2_APP_GOAL_JUMP_M:
                              started afresh */
    uint32_t gaps;         /* (episode, step) past the next one: started afresh */
    uint32_t repeats;      /* (episode, step) of the newest frame again */
    uint32_t backwards;    /* (episode, step) older than the newest frame */
};

struct it2_app {
    struct it2_agent agent;
    struct it2_app_cfg cfg;
    struct it2_detour detour;
    struct it2_shield shield;
    float d_goal_prev;     /* goal distance at the previous frame, metres */
    float d_min_prev;      /* smallest range at the previous frame, metres */
    int32_t episode;       /* episode of the previous frame */
    int32_t step;          /* step of the previous frame, -1 when the next
                              frame cannot continue from it */
    int32_t newest_episode; /* the newest (episode, step) of any frame so */
    int32_t newest_step;    /* far; no transition ends at or before it */
    uint32_t bad_frames;   /* frames rejected: the sum of input.bad_* */
    struct it2_app_input input;
    struct it2_select select;  /* best periodic evaluation (cfg.select_best) */
    struct it2_rng eval_rng;   /* actions of random evaluations (cfg.eval_random),
                                  apart from the exploration stream */
};

/* Bind the loop to an agent that is already initialised. The random
 * evaluations' stream starts from a fixed seed; it2_app_setup reseeds it
 * from the run's seed. */

void it2_app_init(struct it2_app *app, const struct it2_agent *agent,
                  const struct it2_app_cfg *cfg);

/* The frames' eval field (hal_frame.eval). */
#define IT2_EVAL_NONE 0u     /* a training episode */
#define IT2_EVAL_FINAL 1u    /* the greedy run after training */
#define IT2_EVAL_PERIODIC 2u /* a greedy run between training episodes */

/* Answer one frame. On a frame that cannot be trusted the command stops the
 * motors, the pending transition is dropped, and IT2_E_RANGE is returned;
 * cmd is always a valid answer to frame->seq. A frame no newer than the
 * newest one seen (a repeat, a delayed frame) is answered as a fresh start
 * but leaves no transition pending, so no (episode, step) ends two
 * learning updates. */
int it2_app_step(struct it2_app *app, const struct hal_frame *frame,
                 struct hal_command *cmd);

/* The counters of app->input, the rejected total and the agent's updates
 * and refusals as (name, value) pairs, for a report: writes at most cap
 * pairs and returns how many there are. */
unsigned it2_app_counters(const struct it2_app *app, const char *names[],
                          uint32_t values[], unsigned cap);

/* Read frames and answer them until the peer says done (IT2_OK) or is lost
 * (its error; the motors are stopped and one line is logged). */
int it2_app_run(struct it2_app *app);

/* Save the model's parameters through the HAL as a checked blob, streamed
 * from the parameters in place (it2_blob_save): buf is scratch of at least
 * IT2_BLOB_HEADER bytes, not a copy of the blob. */
int it2_app_save(const struct it2_app *app, uint8_t *buf, size_t cap);

/* Load parameters saved by it2_app_save (it2_blob_load: the newest whole
 * copy of this kind and shape, else an older one the HAL keeps); the model
 * keeps its parameters unless one is. buf is scratch as for it2_app_save. */
int it2_app_load(struct it2_app *app, uint8_t *buf, size_t cap);

#endif /* IT2_APP_H */
