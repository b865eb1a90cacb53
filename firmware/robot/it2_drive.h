/* From an action to wheel speeds: the speed law v = beta min(d_min, D) / D
 * and a heading change of the action's angle over one control period. */
#ifndef IT2_DRIVE_H
#define IT2_DRIVE_H

#include "it2_config.h"

struct it2_wheels {
    float left_mps;   /* m/s */
    float right_mps;  /* m/s */
};

/* Heading change of action a (0..IT2_N_OUT-1) in radians, left positive. */
float it2_action_angle(unsigned a);

/* The speed law: v = beta min(d_min, D) / D, m/s. */
float it2_speed(float d_min, float range_max);

/* Wheel speeds for action a at smallest range d_min (metres, >= 0) of a
 * sensor of range range_max (D, metres, > 0). */
struct it2_wheels it2_drive(unsigned a, float d_min, float range_max);

/* Where an arc of path length step_m (metres) that turns the heading by
 * theta (radians, left positive) ends, in the frame it starts from (x
 * forward, y left): on the chord at theta / 2, at step_m sinc(theta / 2). */
void it2_arc_end(float theta, float step_m, float *x, float *y);

#endif /* IT2_DRIVE_H */
