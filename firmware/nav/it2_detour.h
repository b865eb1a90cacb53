/* Boundary following for maps that need a detour away from the goal (a
 * U-shaped trap, a wall with one gap): on by default in greedy runs
 * (it2_app.c; docs/results.md, "Detours"); it takes over only while the robot's disc cannot go straight
 * at the goal, so on an open map the policy drives alone.
 *
 * The learned policy is reactive: it heads for the goal and avoids what
 * its sectors see, so a trap whose way out leads away from the goal holds
 * it. This layer is the other half of a Bug planner around that policy.
 * "Free": the robot's disc (radius plus IT2_DETOUR_GAP_CLEAR_M) can go
 * straight at the goal, the goal within the fan, keeping clear of every
 * obstacle point the beams saw (a disc's reach, not a ray's). When the
 * robot has not come closer to the goal than its best for stall_steps
 * steps and the goal is not free as far as the beams see, or it comes
 * within hit_m of an obstacle and the goal is not free within 2 follow_m
 * (Bug's hit point), it follows the boundary with a fixed rule (keep
 * follow_m from it on one side: the side that takes it round the end of
 * the obstacle across the goal's way nearer by way of that end,
 * TangentBug's |x - O| + |O - goal|; but a follow that starts no nearer
 * the goal, by progress_m, than where the episode's last follow met its
 * boundary goes the other way round: the last one's way led back). It
 * leaves once the goal is free within 2 follow_m and either it is closer
 * to the goal than where it met the boundary (Bug) or the free way
 * reaches a point nearer the goal than its best (TangentBug), and then
 * drives straight at the goal while the way stays open within 2 follow_m
 * (TangentBug's motion to the goal); then the policy acts again. While it
 * follows, or while the policy has made no progress for half a stall with
 * the goal blocked close ahead, and the goal is not free
 * within 2 follow_m, a gap the beams show passable (wider than the disc)
 * through which the robot can reach a point nearer the goal than its best
 * is steered through; a follow ends once through it, the stall count
 * restarted. A gap a follow steers for that a later frame, short of it,
 * no longer shows (its edges, put on the beams inside them, too close
 * together at that range or angle) is steered on for while its aim point
 * lies more than a beam spacing inside the fan and the beam nearest it
 * reads beyond it; else the follow goes on. The obstacle point
 * each end beam of the fan hit last, and the aim point beyond a gap, are
 * kept for a few steps by dead reckoning from the actions driven
 * (it2_detour_drove), so a gap passed abeam, its near edge just behind the
 * fan, is seen, and a robot in a gap drives on until past it. Needs no map
 * and no pose: the beams, goal distance and bearing (docs/model.md,
 * "Detour layer"). */
#ifndef IT2_DETOUR_H
#define IT2_DETOUR_H

#include <stdint.h>

#include "it2_config.h"

struct it2_detour_cfg {
    uint16_t stall_steps; /* steps without progress before following; 0: off */
    float progress_m;     /* a new best goal distance must beat the old by this */
    float follow_m;       /* range kept from the boundary (from the centre), m */
    float hit_m;          /* nearer than this to an obstacle: follow at once, m */
};

/* IT2_DETOUR_* (stall_steps IT2_DETOUR_STALL_STEPS; 0 would be off). */
void it2_detour_cfg_default(struct it2_detour_cfg *cfg);

struct it2_detour {
    struct it2_detour_cfg cfg;
    float d_best;         /* closest to the goal this episode, metres */
    float d_hit;          /* goal distance where the boundary was met */
    uint16_t stalled;     /* steps since d_best last improved */
    uint8_t lost;         /* steps since the boundary was last in reach */
    int8_t side;          /* 0: the policy acts; +1 boundary kept on the left, -1 right */
    uint8_t through;      /* a detour steering for a gap: 1 short of it, 2 in it */
    uint8_t homing;       /* 1: a detour ended, straight at the goal while the way is free */
    uint8_t behind_seen;  /* bit k: mark k (IT2_DETOUR_BEHIND_*) holds a point */
    int8_t last_side;     /* side of the episode's last follow; 0: none yet */
    /* Points kept in the robot frame (metres, x forward, y left) and
     * carried by it2_detour_drove: [IT2_DETOUR_BEHIND_*] the point each
     * end beam of the fan hit last, [IT2_DETOUR_AIM] the aim point of the
     * gap steered for (it2_gap). */
    float mark_x[3];
    float mark_y[3];
    /* Each beam's direction in the robot frame (x forward, y left). */
    float beam_c[HAL_BEAMS];
    float beam_s[HAL_BEAMS];
};

/* The ends of the fan: beam 0 (rightmost) and beam HAL_BEAMS - 1. */
#define IT2_DETOUR_BEHIND_RIGHT 0u
#define IT2_DETOUR_BEHIND_LEFT 1u
#define IT2_DETOUR_AIM 2u

/* A gap between two obstacle points the beams saw, in the robot frame
 * (metres, x forward, y left): aim_x, aim_y lie beyond its middle. */
struct it2_gap {
    float aim_x;
    float aim_y;
    int inside;   /* 1: the robot's centre lies within the disc on its edges */
};

/* Configure and start an episode at goal distance 0. */
void it2_detour_init(struct it2_detour *dt, const struct it2_detour_cfg *cfg);

/* A new episode starts at goal distance d_goal: the policy acts. */
void it2_detour_reset(struct it2_detour *dt, float d_goal);

/* Of the passable gaps (dt: the beams' directions) in ranges (the frame's beams, metres from the
 * centre, capped at range_max) and behind (the ranges of an obstacle point
 * just beyond each end of the fan, [IT2_DETOUR_BEHIND_RIGHT] and
 * [IT2_DETOUR_BEHIND_LEFT], each counted as a beam one spacing further
 * round; range_max: none), the one through which the beams show a
 * point the robot's centre can reach (keep_m short of what a beam hit)
 * nearest the goal (at gx, gy in the robot frame), if that point is
 * nearer than reach_m: 1 and *gap, else 0. A gap: beams a and b
 * (b >= a + 3) saw obstacle points; each edge, put on the beam next to it
 * inside at its range (the narrowest the opening can be), lies at least
 * 2 keep_m from the other; every beam between reaches 2 keep_m beyond
 * both edges' ranges. The robot is inside it when nearer the edges'
 * middle than half their distance. Its aim point lies beyond the edges'
 * middle by half their distance. */
int it2_detour_gap(const struct it2_detour *dt, const float ranges[HAL_BEAMS],
                   const float behind[2], float range_max, float keep_m, float gx, float gy,
                   float reach_m, struct it2_gap *gap);

/* One step with the frame's beams (metres from the centre), the network
 * state x (sectors / D, bearing / pi, see it2_state.h), the sensor range
 * D, the goal distance and the smallest range d_min (it2_scan_min), all
 * metres: update the mode; the boundary followed is on the side whose
 * sector is nearer (on a tie, the side away from the goal); while
 * following a boundary or steering through a gap write the action index
 * (0..IT2_N_OUT-1, the order of IT2_ACTION_DEG) and return 1, else return
 * 0 and leave *action alone. Always 0 when the layer is off. */
int it2_detour_step(struct it2_detour *dt, const float ranges[HAL_BEAMS],
                    const float x[IT2_N_IN], float range_max, float d_goal,
                    float d_min, unsigned *action);

/* The robot drove action `action` over a path of step_m metres: carry the
 * points remembered (beyond the fan, beyond the gap) into the frame it
 * ends in. */
void it2_detour_drove(struct it2_detour *dt, unsigned action, float step_m);

#endif /* IT2_DETOUR_H */
