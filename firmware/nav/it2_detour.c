#include "nav/it2_detour.h"

/* Indices into IT2_ACTION_DEG {+30, +15, 0, -15, -30}: turn towards the
 * side s = +1 (left) by TURN(s, 2) (30 deg) or TURN(s, 1) (15 deg). */
#define IT2_ACT_STRAIGHT 2u
#define IT2_TURN(s, k) ((s) > 0 ? IT2_ACT_STRAIGHT - (k) : IT2_ACT_STRAIGHT + (k))
/* The band around follow_m inside which the robot goes straight, metres;
 * beyond twice follow_m the boundary is out of reach: for this many steps
 * that is a convex corner to turn round (30 deg a step, half a turn), then
 * the robot goes straight on until it meets a boundary again. */
#define IT2_DETOUR_BAND_M 0.1f
#define IT2_DETOUR_CORNER_STEPS 6u

void it2_detour_cfg_default(struct it2_detour_cfg *cfg)
{
    cfg->stall_steps = IT2_DETOUR_STALL_STEPS;
    cfg->progress_m = IT2_DETOUR_PROGRESS_M;
    cfg->follow_m = IT2_DETOUR_FOLLOW_M;
    cfg->hit_m = IT2_DETOUR_HIT_M;
}

void it2_detour_init(struct it2_detour *dt, const struct it2_detour_cfg *cfg)
{
    dt->cfg = *cfg;
    it2_detour_reset(dt, 0.0f);
}

void it2_detour_reset(struct it2_detour *dt, float d_goal)
{
    dt->d_best = d_goal;
    dt->d_hit = d_goal;
    dt->stalled = 0;
    dt->lost = IT2_DETOUR_CORNER_STEPS; /* no boundary met yet: search, no corner */
    dt->side = 0;
}

/* Keep the nearer boundary on its side; on a tie turn the way the goal
 * lies, the boundary then on the other side. */
static int8_t it2_detour_side(const float x[IT2_N_IN])
{
    if (x[0] != x[2]) {
        return x[0] < x[2] ? 1 : -1;
    }
    return x[3] >= 0.0f ? -1 : 1;
}

/* Start following after a stall or a near hit, stop once closer to the
 * goal than where the boundary was met. */
static void it2_detour_mode(struct it2_detour *dt, const float x[IT2_N_IN],
                            float d_goal, float d_min)
{
    if (d_goal < dt->d_best - dt->cfg.progress_m) {
        dt->d_best = d_goal;
        dt->stalled = 0;
    } else if (dt->stalled < UINT16_MAX) {
        dt->stalled++;
    }
    if (dt->side == 0 && (dt->stalled >= dt->cfg.stall_steps || d_min < dt->cfg.hit_m)) {
        dt->side = it2_detour_side(x);
        dt->d_hit = d_goal;
        dt->stalled = 0;
        dt->lost = IT2_DETOUR_CORNER_STEPS; /* as at reset */
    } else if (dt->side != 0 && d_goal < dt->d_hit - dt->cfg.progress_m) {
        dt->side = 0;
        dt->stalled = 0;
    }
}

/* Keep the boundary follow_m away on side s: away from a wall ahead or
 * too near, towards it when too far, round a corner when it is lost. */
static unsigned it2_detour_follow(struct it2_detour *dt, float near_m,
                                  float ahead_m)
{
    int s = dt->side, away = -dt->side;
    float f = dt->cfg.follow_m;
    int out_of_reach = near_m > 2.0f * f;
    if (out_of_reach) {
        dt->lost = dt->lost < UINT8_MAX ? (uint8_t)(dt->lost + 1u) : UINT8_MAX;
    } else {
        dt->lost = 0;
    }
    if (ahead_m < f + IT2_DETOUR_BAND_M) {
        return IT2_TURN(away, 2u);
    }
    if (out_of_reach) {
        return dt->lost <= IT2_DETOUR_CORNER_STEPS ? IT2_TURN(s, 2u) : IT2_ACT_STRAIGHT;
    }
    if (near_m > f + IT2_DETOUR_BAND_M) {
        return IT2_TURN(s, 1u);
    }
    return near_m < f - IT2_DETOUR_BAND_M ? IT2_TURN(away, 1u) : IT2_ACT_STRAIGHT;
}

int it2_detour_step(struct it2_detour *dt, const float x[IT2_N_IN],
                    float range_max, float d_goal, float d_min, unsigned *action)
{
    if (dt->cfg.stall_steps == 0u) {
        return 0;
    }
    it2_detour_mode(dt, x, d_goal, d_min);
    if (dt->side == 0) {
        return 0;
    }
    float near_m = (dt->side > 0 ? x[0] : x[2]) * range_max;
    *action = it2_detour_follow(dt, near_m, x[1] * range_max);
    return 1;
}
