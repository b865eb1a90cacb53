/* A safety shield between the policy and the wheels: one step of lookahead
 * on what the beams see. For every action it predicts the robot disc's
 * sweep over the next control period (the exact arc of the action's
 * heading change at the speed the speed law allows) and its clearance to
 * every obstacle point the beams report. An action that would bring the
 * disc nearer than margin_m to one of them, and nearer than it already is,
 * is vetoed; then the admissible action of highest Q is taken. The policy
 * still ranks; the shield only removes what the sensors say would hit.
 *
 * With no action admissible the robot loiters. It cannot stop or back up,
 * but near obstacles the speed law makes it slow enough to turn almost in
 * place (at the sharpest turn its centre stays within 0.15 d_min), so it
 * takes the sharpest turn to the side with more clearance and keeps turning
 * until an action keeps the margin again. Taking instead the one move of
 * most clearance, again and again, lets a robot that only goes forward
 * creep into a pocket narrower than itself that its beams see through
 * (docs/results.md, "Safety shield").
 *
 * The beams see points only: an obstacle edge between two beams can hide
 * from it, which the margin covers for beams 12.9 deg apart at the ranges
 * where the robot is slow. Ranges are from the robot's centre (hal.h). */
#ifndef IT2_SHIELD_H
#define IT2_SHIELD_H

#include <stdint.h>

#include "it2_config.h"

struct it2_shield_cfg {
    float margin_m;   /* clearance the next move must keep, metres; 0: off */
};

/* IT2_SHIELD_MARGIN_M of it2_config.h (0.1 m). */
void it2_shield_cfg_default(struct it2_shield_cfg *cfg);

struct it2_shield {
    struct it2_shield_cfg cfg;
    float beam_cos[HAL_BEAMS];  /* beam directions in the robot frame, */
    float beam_sin[HAL_BEAMS];  /* x forward, y left                   */
    unsigned loiter;            /* the turn being held, IT2_N_OUT: none */
    uint32_t vetoes;            /* actions replaced so far */
};

void it2_shield_init(struct it2_shield *sh, const struct it2_shield_cfg *cfg);

/* A fresh start (new episode, or frames that do not follow): no turn held. */
void it2_shield_reset(struct it2_shield *sh);

/* The action to drive: `chosen` (0..IT2_N_OUT-1, the order of
 * IT2_ACTION_DEG) when it is admissible or the shield is off, else the
 * admissible action of highest q, else the loiter turn (above), held until
 * `chosen` keeps the margin or the turn itself does.
 * ranges: the frame's beams, metres from the centre; range_max: D; speed:
 * the speed law's v for this frame, m/s. Counts a replacement in vetoes. */
unsigned it2_shield_filter(struct it2_shield *sh, const float ranges[HAL_BEAMS],
                           float range_max, float speed, const float q[IT2_N_OUT],
                           unsigned chosen);

#endif /* IT2_SHIELD_H */
