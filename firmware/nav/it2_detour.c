#include "nav/it2_detour.h"

#include "common/it2_math.h"
#include "robot/it2_drive.h"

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
/* Half the width the robot needs through a gap, from its centre; the free
 * space a gap must show beyond its edges is the whole width. */
#define IT2_DETOUR_KEEP_M ((float)HAL_ROBOT_RADIUS_M + IT2_DETOUR_GAP_CLEAR_M)

static const float it2_detour_action_deg[IT2_N_OUT] = IT2_ACTION_DEG;

/* The gap rule's beams: the frame's, and one just beyond each end of the
 * fan (entries 0 and HAL_BEAMS + 1) standing for an edge point met there
 * earlier (IT2_DETOUR_BEHIND_*). */
#define IT2_DETOUR_SCAN (HAL_BEAMS + 2u)
#define IT2_DETOUR_SPACING_RAD \
    ((float)HAL_BEAM_FAN_DEG * IT2_DEG_TO_RAD / (float)(HAL_BEAMS - 1))
/* its cosine, to the a^6 term (a = 0.22 rad: within 2e-10), folded by the
 * compiler */
#define IT2_DETOUR_SPACING_A2 (IT2_DETOUR_SPACING_RAD * IT2_DETOUR_SPACING_RAD)
#define IT2_DETOUR_SPACING_COS \
    (1.0f - IT2_DETOUR_SPACING_A2 / 2.0f * \
                (1.0f - IT2_DETOUR_SPACING_A2 / 12.0f * (1.0f - IT2_DETOUR_SPACING_A2 / 30.0f)))

/* its sine, to the a^5 term, folded likewise */
#define IT2_DETOUR_SPACING_SIN \
    (IT2_DETOUR_SPACING_RAD * \
     (1.0f - IT2_DETOUR_SPACING_A2 / 6.0f * (1.0f - IT2_DETOUR_SPACING_A2 / 20.0f)))

/* A frame's beams as the gap rule reads them: ranges capped at D, how far
 * along each the robot's centre can go (keep short of what it hit), and
 * the directions of beams 1 .. HAL_BEAMS (entry i: beam i - 1; the ends'
 * are never read: an end's edge is put on its neighbour's, as every edge
 * is). */
struct it2_detour_scan {
    float r[IT2_DETOUR_SCAN];
    float free[IT2_DETOUR_SCAN];
    const float *c;
    const float *s;
};
#define IT2_DETOUR_C(sc, i) ((sc)->c[(i) - 1u])
#define IT2_DETOUR_S(sc, i) ((sc)->s[(i) - 1u])

static void it2_detour_scan(const struct it2_detour *dt, const float ranges[HAL_BEAMS],
                            const float behind[2], float range_max, float keep_m,
                            struct it2_detour_scan *sc)
{
    sc->c = dt->beam_c;
    sc->s = dt->beam_s;
    for (unsigned i = 0; i < IT2_DETOUR_SCAN; i++) {
        float r = i == 0u ? behind[IT2_DETOUR_BEHIND_RIGHT]
                  : i == HAL_BEAMS + 1u ? behind[IT2_DETOUR_BEHIND_LEFT]
                                        : ranges[i - 1u];
        sc->r[i] = r < range_max ? r : range_max;
        sc->free[i] = sc->r[i] < range_max ? sc->r[i] - keep_m : sc->r[i];
    }
}

void it2_detour_cfg_default(struct it2_detour_cfg *cfg)
{
    cfg->stall_steps = IT2_DETOUR_STALL_STEPS;
    cfg->progress_m = IT2_DETOUR_PROGRESS_M;
    cfg->follow_m = IT2_DETOUR_FOLLOW_M;
    cfg->hit_m = IT2_DETOUR_HIT_M;
}

void it2_detour_init(struct it2_detour *dt, const struct it2_detour_cfg *cfg)
{
    const float step = IT2_DETOUR_SPACING_RAD;
    dt->cfg = *cfg;
    /* kept rather than made each step: a step's rules read them often */
    for (unsigned i = 0; i < HAL_BEAMS; i++) {
        float a = (float)i * step - 0.5f * (float)(HAL_BEAMS - 1) * step;
        it2_sincosf(a, &dt->beam_s[i], &dt->beam_c[i]);
    }
    it2_detour_reset(dt, 0.0f);
}

void it2_detour_reset(struct it2_detour *dt, float d_goal)
{
    dt->d_best = d_goal;
    dt->d_hit = d_goal;
    dt->stalled = 0;
    dt->lost = IT2_DETOUR_CORNER_STEPS; /* no boundary met yet: search, no corner */
    dt->side = 0;
    dt->through = 0;
    dt->homing = 0;
    dt->behind_seen = 0;
    dt->last_side = 0;
    for (unsigned k = 0; k < 3u; k++) {
        dt->mark_x[k] = 0.0f;
        dt->mark_y[k] = 0.0f;
    }
}

static void it2_detour_progress(struct it2_detour *dt, float d_goal)
{
    if (d_goal < dt->d_best - dt->cfg.progress_m) {
        dt->d_best = d_goal;
        dt->stalled = 0;
    } else if (dt->stalled < UINT16_MAX) {
        dt->stalled++;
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

/* Every beam strictly between a and b reaches depth_m beyond both: free
 * space behind the opening (a concave corner shows none). */
static int it2_detour_deep(const float r[HAL_BEAMS], unsigned a, unsigned b, float depth_m)
{
    float beyond = (r[a] > r[b] ? r[a] : r[b]) + depth_m;
    for (unsigned i = a + 1u; i < b; i++) {
        if (!(r[i] >= beyond)) {
            return 0;
        }
    }
    return 1;
}

/* Squared distance from the goal (gx, gy) to the nearest point the
 * robot's centre can reach along a beam between a and b beyond the line
 * from e along w (the points TangentBug reaches for). */
static float it2_detour_reach2(const struct it2_detour_scan *sc, unsigned a, unsigned b,
                               const float e[2], float wx, float wy, float gx, float gy)
{
    float best = 3.4e38f, ew = e[0] * wy - e[1] * wx;
    for (unsigned i = a + 1u; i < b; i++) {
        float c = IT2_DETOUR_C(sc, i), s = IT2_DETOUR_S(sc, i);
        float uw = c * wy - s * wx;
        float t0 = uw != 0.0f ? ew / uw : 0.0f; /* where the beam crosses the line */
        float t = gx * c + gy * s;
        t = t < t0 ? t0 : t;
        t = t > sc->free[i] ? sc->free[i] : t;
        float dx = gx - t * c, dy = gy - t * s, d2 = dx * dx + dy * dy;
        best = d2 < best ? d2 : best;
    }
    return best;
}

/* The gap bounded by beams a and b, if passable: its aim point and how
 * near the goal one sees through it. Each edge is put on the beam next to
 * it inside at the range measured: the narrowest the opening can be with
 * its edges at those ranges. */
static int it2_detour_pair(const struct it2_detour_scan *sc, unsigned a, unsigned b,
                           float keep_m, float gx, float gy, float *reach2,
                           struct it2_gap *gap)
{
    const float *r = sc->r;
    float e[2] = { r[a] * IT2_DETOUR_C(sc, a + 1u), r[a] * IT2_DETOUR_S(sc, a + 1u) };
    float wx = r[b] * IT2_DETOUR_C(sc, b - 1u) - e[0], wy = r[b] * IT2_DETOUR_S(sc, b - 1u) - e[1];
    /* a quarter turn clockwise: away from the robot, which sees a to b
     * counter-clockwise */
    const float n[2] = { wy, -wx };
    if (wx * wx + wy * wy < 4.0f * keep_m * keep_m ||
        !it2_detour_deep(r, a, b, 2.0f * keep_m)) {
        return 0;
    }
    *reach2 = it2_detour_reach2(sc, a, b, e, wx, wy, gx, gy);
    float mx = e[0] + 0.5f * wx, my = e[1] + 0.5f * wy;
    gap->aim_x = mx + 0.5f * n[0];
    gap->aim_y = my + 0.5f * n[1];
    gap->inside = mx * mx + my * my <= 0.25f * (wx * wx + wy * wy);
    return 1;
}

static int it2_detour_gap_of(const struct it2_detour_scan *sc, float range_max, float keep_m,
                             float gx, float gy, float reach_m, struct it2_gap *gap)
{
    struct it2_gap g;
    float best = reach_m * reach_m, d2;
    int found = 0;
    /* two free beams at least: one alone says nothing of the width */
    for (unsigned a = 0; a + 3u < IT2_DETOUR_SCAN; a++) {
        /* a beam between short of a's range and the depth (it2_detour_deep)
         * bounds no gap from a with any b beyond it */
        const float deep = sc->r[a] + 2.0f * keep_m;
        if (!(sc->r[a + 1u] >= deep)) {
            continue;
        }
        for (unsigned b = a + 3u; b < IT2_DETOUR_SCAN; b++) {
            if (!(sc->r[b - 1u] >= deep)) {
                break;
            }
            if (!(sc->r[a] < range_max && sc->r[b] < range_max) ||
                !it2_detour_pair(sc, a, b, keep_m, gx, gy, &d2, &g)) {
                continue;
            }
            if (d2 < best) {
                best = d2;
                *gap = g;
                found = 1;
            }
        }
    }
    return found;
}

int it2_detour_gap(const struct it2_detour *dt, const float ranges[HAL_BEAMS],
                   const float behind[2], float range_max, float keep_m, float gx, float gy,
                   float reach_m, struct it2_gap *gap)
{
    struct it2_detour_scan sc;
    it2_detour_scan(dt, ranges, behind, range_max, keep_m, &sc);
    return it2_detour_gap_of(&sc, range_max, keep_m, gx, gy, reach_m, gap);
}

/* The range of the point fan end k's beam hit, or of the one it hit last
 * while that point lies within a beam spacing beyond it, carried by
 * it2_detour_drove: an edge of an opening the robot passes abeam, which
 * the beams alone would show with no edge on that side. range_max: none. */
static float it2_detour_behind(struct it2_detour *dt, unsigned k,
                               const float ranges[HAL_BEAMS], float range_max)
{
    const unsigned end = k == IT2_DETOUR_BEHIND_RIGHT ? 0u : HAL_BEAMS - 1u;
    const uint8_t bit = (uint8_t)(1u << k);
    const float s = dt->beam_s[end], c = dt->beam_c[end];
    if (ranges[end] < range_max) {
        dt->mark_x[k] = ranges[end] * c;
        dt->mark_y[k] = ranges[end] * s;
        dt->behind_seen |= bit;
        return range_max;
    }
    float x = dt->mark_x[k], y = dt->mark_y[k];
    float r = it2_sqrtf(x * x + y * y);
    float out = k == IT2_DETOUR_BEHIND_RIGHT ? x * s - y * c : y * c - x * s;
    int beyond_one_spacing = x * c + y * s < IT2_DETOUR_SPACING_COS * r;
    if (!(dt->behind_seen & bit) || out < 0.0f || beyond_one_spacing || !(r < range_max)) {
        dt->behind_seen &= (uint8_t)~bit;
        return range_max;
    }
    return r;
}

void it2_detour_drove(struct it2_detour *dt, unsigned action, float step_m)
{
    if (dt->cfg.stall_steps == 0u || (dt->behind_seen == 0u && dt->through == 0u)) {
        return;
    }
    float theta = it2_action_angle(action), tx, ty, s, c;
    it2_arc_end(theta, step_m, &tx, &ty);
    it2_sincosf(theta, &s, &c);
    for (unsigned k = 0; k < 3u; k++) {
        float dx = dt->mark_x[k] - tx, dy = dt->mark_y[k] - ty;
        dt->mark_x[k] = c * dx + s * dy;
        dt->mark_y[k] = c * dy - s * dx;
    }
}

/* How far the robot's centre can go from where it is along the unit
 * direction (ux, uy), up to len_m, keeping keep_m from every obstacle
 * point a beam saw: a disc's reach, not a ray's, so a beam that grazes an
 * edge does not count as a way past it. */
static float it2_detour_clear_of(float hx, float hy, float ux, float uy, float keep_m,
                                 float t)
{
    float along = hx * ux + hy * uy, lat = hx * uy - hy * ux;
    float lat2 = lat * lat, k2 = keep_m * keep_m;
    if (along > 0.0f && lat2 < k2) {
        float stop = along - it2_sqrtf(k2 - lat2);
        t = stop < t ? stop : t;
    }
    return t > 0.0f ? t : 0.0f;
}

static float it2_detour_clear(const struct it2_detour_scan *sc, float ux, float uy,
                              float keep_m, float len_m)
{
    float t = len_m;
    for (unsigned i = 1u; i <= HAL_BEAMS; i++) {
        if (sc->free[i] < sc->r[i]) { /* the beam hit something */
            t = it2_detour_clear_of(sc->r[i] * IT2_DETOUR_C(sc, i), sc->r[i] * IT2_DETOUR_S(sc, i), ux, uy,
                                    keep_m, t);
        }
    }
    return t;
}

/* The goal in the robot frame from its distance and bearing / pi. */
static void it2_detour_goal(float d_goal, float bearing, float *gx, float *gy)
{
    float b = bearing * IT2_PI, flip = 1.0f, s, c;
    if (b > 0.5f * IT2_PI) {
        b -= IT2_PI;
        flip = -1.0f;
    } else if (b < -0.5f * IT2_PI) {
        b += IT2_PI;
        flip = -1.0f;
    }
    it2_sincosf(b, &s, &c);
    *gx = flip * d_goal * c;
    *gy = flip * d_goal * s;
}

/* The goal lies within the fan and the beam nearest it ends short of the
 * goal, within the range where the follower counts a boundary in reach. */
static int it2_detour_blocked(const struct it2_detour *dt, const float ranges[HAL_BEAMS],
                              float bearing, float d_goal)
{
    if (bearing < -0.5f || bearing > 0.5f) {
        return 0;
    }
    unsigned i = (unsigned)((bearing + 0.5f) * (float)(HAL_BEAMS - 1) + 0.5f);
    float reach = 2.0f * dt->cfg.follow_m;
    return ranges[i] < (d_goal < reach ? d_goal : reach);
}

/* The action heading most nearly at (x, y). */
static unsigned it2_detour_aim(float x, float y)
{
    unsigned best = IT2_ACT_STRAIGHT;
    float best_dot = x; /* straight on: heading change 0 */
    for (unsigned a = 0; a < IT2_N_OUT; a++) {
        float s, c;
        it2_sincosf(it2_detour_action_deg[a] * IT2_DEG_TO_RAD, &s, &c);
        float dot = c * x + s * y;
        if (dot > best_dot) {
            best_dot = dot;
            best = a;
        }
    }
    return best;
}

/* What one frame shows of the way to the goal, made once per step and only
 * when a rule reads it: the beams as the gap rule reads them, the goal in
 * the robot frame, and how far the robot's disc can go straight at it
 * (0 when the goal lies outside the fan, where the beams show nothing). */
struct it2_detour_view {
    struct it2_detour_scan sc;
    float gx;
    float gy;
    float clear;
};

static void it2_detour_view(struct it2_detour_view *v, const struct it2_detour *dt,
                            const float ranges[HAL_BEAMS],
                            const float behind[2], float bearing, float range_max,
                            float d_goal)
{
    it2_detour_scan(dt, ranges, behind, range_max, IT2_DETOUR_KEEP_M, &v->sc);
    it2_detour_goal(d_goal, bearing, &v->gx, &v->gy);
    v->clear = 0.0f;
    if (bearing >= -0.5f && bearing <= 0.5f && d_goal > 0.0f) {
        float len = d_goal < range_max ? d_goal : range_max;
        float ux = v->gx / d_goal, uy = v->gy / d_goal;
        v->clear = it2_detour_clear(&v->sc, ux, uy, IT2_DETOUR_KEEP_M, len);
        /* the edges remembered behind the fan count as obstacle points too */
        for (unsigned k = 0; k < 2u; k++) {
            if (behind[k] < range_max) {
                v->clear = it2_detour_clear_of(dt->mark_x[k], dt->mark_y[k], ux, uy,
                                               IT2_DETOUR_KEEP_M, v->clear);
            }
        }
    }
}

/* The disc can go straight at the goal for len_m, or all the way. */
static int it2_detour_free(const struct it2_detour_view *v, float d_goal, float len_m)
{
    return v->clear >= (d_goal < len_m ? d_goal : len_m);
}

/* The end of the obstacle across the goal's way, walking the beams from
 * the goal's towards one end of the fan (dir +1: left, -1: right) until
 * one shows free space beyond, by the robot's width: TangentBug's |x - O|
 * + |O - goal| for the last obstacle point O, plus range_max when the fan
 * ends first (the obstacle may go on). A negative value: the goal's beam
 * hit nothing. */
static float it2_detour_end_cost(const struct it2_detour_view *v, unsigned ig, int dir,
                                 float range_max)
{
    const struct it2_detour_scan *sc = &v->sc;
    if (!(sc->r[ig] < range_max)) {
        return -1.0f;
    }
    unsigned i = ig, last = dir > 0 ? HAL_BEAMS : 1u;
    float extra = range_max;
    while (i != last) {
        unsigned j = dir > 0 ? i + 1u : i - 1u;
        if (!(sc->r[j] < range_max) || sc->r[j] > sc->r[i] + 2.0f * IT2_DETOUR_KEEP_M) {
            extra = 0.0f;
            break;
        }
        i = j;
    }
    float ox = sc->r[i] * IT2_DETOUR_C(sc, i), oy = sc->r[i] * IT2_DETOUR_S(sc, i);
    float dx = v->gx - ox, dy = v->gy - oy;
    return sc->r[i] + it2_sqrtf(dx * dx + dy * dy) + extra;
}

/* The side to keep the boundary on when a follow starts: round the end of
 * the obstacle across the goal's way that the beams show nearer by way of
 * it (going round the left end keeps the boundary on the right); when the
 * goal's beam hit nothing or both ends cost the same, the nearer boundary
 * on its side, on a tie the robot turning the way the goal lies. */
static int8_t it2_detour_side(const struct it2_detour_view *v, const float x[IT2_N_IN],
                              float range_max)
{
    float bearing = x[3];
    if (bearing >= -0.5f && bearing <= 0.5f) {
        unsigned ig = 1u + (unsigned)((bearing + 0.5f) * (float)(HAL_BEAMS - 1) + 0.5f);
        float left = it2_detour_end_cost(v, ig, 1, range_max);
        float right = it2_detour_end_cost(v, ig, -1, range_max);
        if (left >= 0.0f && left != right) {
            return left < right ? -1 : 1;
        }
    }
    if (x[0] != x[2]) {
        return x[0] < x[2] ? 1 : -1;
    }
    return bearing >= 0.0f ? -1 : 1;
}

/* Start following after a stall or a near hit while the disc cannot go
 * straight at the goal (near a boundary, within the follower's reach; after
 * a stall, within the beams' range); stop once the way at the goal is free
 * within the follower's reach and either the robot is closer to the goal
 * than where it met the boundary (Bug) or the free way reaches a point
 * nearer the goal than the best so far (TangentBug). */
static void it2_detour_mode(struct it2_detour *dt, const struct it2_detour_view *v,
                            const float x[IT2_N_IN], float range_max, float d_goal,
                            float d_min)
{
    const float reach = 2.0f * dt->cfg.follow_m, p = dt->cfg.progress_m;
    if (dt->side == 0) {
        int stall = dt->stalled >= dt->cfg.stall_steps && !it2_detour_free(v, d_goal, range_max);
        /* a near hit counts only once the policy has stalled for half a
         * stall: going round an obstacle on an open map it passes near
         * boundaries while it still gains on the goal */
        int hit = d_min < dt->cfg.hit_m && dt->stalled >= dt->cfg.stall_steps / 2u &&
                  !it2_detour_free(v, d_goal, reach);
        if (stall || hit) {
            dt->side = it2_detour_side(v, x, range_max);
            /* no nearer the goal than where the last follow met its
             * boundary: that way led back here, so go round the other */
            if (dt->last_side != 0 && !(d_goal < dt->d_hit - p)) {
                dt->side = (int8_t)-dt->last_side;
            }
            dt->last_side = dt->side;
            dt->d_hit = d_goal;
            dt->stalled = 0;
            dt->lost = IT2_DETOUR_CORNER_STEPS; /* as at reset */
        }
    } else if (it2_detour_free(v, d_goal, reach) &&
               (d_goal < dt->d_hit - p || d_goal - v->clear < dt->d_best - p)) {
        dt->side = 0;
        dt->stalled = 0;
        dt->homing = 1;
    }
}

/* (x, y) lies more than a beam spacing inside the fan and the beam
 * nearest its direction reads beyond it: the way to a gap's aim point
 * still open, though the frame shows the gap no longer (its edges, put on
 * the beams inside them, too close together at this range or angle).
 * Nearer the fan's ends a gap passing abeam is the edge memory's to show. */
static int it2_detour_way_open(const struct it2_detour_view *v, float x, float y)
{
    const struct it2_detour_scan *sc = &v->sc;
    float best = -2.0f, r = 0.0f, len = it2_sqrtf(x * x + y * y);
    if (!(x > IT2_DETOUR_SPACING_SIN * len)) {
        return 0;
    }
    for (unsigned i = 1u; i <= HAL_BEAMS; i++) {
        float dot = IT2_DETOUR_C(sc, i) * x + IT2_DETOUR_S(sc, i) * y;
        if (dot > best) {
            best = dot;
            r = sc->r[i];
        }
    }
    return r >= len;
}

/* A passable gap through which a point nearer the goal than the best so
 * far is seen, while a detour is under way or the goal is blocked: steer
 * for it (1, *action set). */
static int it2_detour_gap_step(struct it2_detour *dt, const struct it2_detour_view *v,
                               float range_max, unsigned *action)
{
    struct it2_gap gap;
    float reach = dt->d_best - dt->cfg.progress_m;
    if (!(reach > 0.0f) ||
        !it2_detour_gap_of(&v->sc, range_max, IT2_DETOUR_KEEP_M, v->gx, v->gy, reach, &gap)) {
        return 0;
    }
    *action = it2_detour_aim(gap.aim_x, gap.aim_y);
    if (dt->side != 0) {
        dt->through = (dt->through == 2u || gap.inside) ? 2u : 1u;
        dt->mark_x[IT2_DETOUR_AIM] = gap.aim_x;
        dt->mark_y[IT2_DETOUR_AIM] = gap.aim_y;
    }
    return 1;
}

int it2_detour_step(struct it2_detour *dt, const float ranges[HAL_BEAMS],
                    const float x[IT2_N_IN], float range_max, float d_goal,
                    float d_min, unsigned *action)
{
    if (dt->cfg.stall_steps == 0u) {
        return 0;
    }
    it2_detour_progress(dt, d_goal);
    float behind[2]; /* [IT2_DETOUR_BEHIND_*] */
    for (unsigned k = 0; k < 2u; k++) {
        behind[k] = it2_detour_behind(dt, k, ranges, range_max);
    }
    int blocked = it2_detour_blocked(dt, ranges, x[3], d_goal);
    if (dt->side == 0 && !dt->homing && dt->stalled < dt->cfg.stall_steps / 2u) {
        return 0; /* the policy acts, and no rule needs the frame read further */
    }
    struct it2_detour_view v;
    it2_detour_view(&v, dt, ranges, behind, x[3], range_max, d_goal);
    /* a gap while following, or when the policy has made no progress
     * towards a blocked goal for half a stall: an open map's policy,
     * going round what blocks the goal, is left alone */
    int wants_gap = dt->side != 0 || (blocked && dt->stalled >= dt->cfg.stall_steps / 2u);
    if (wants_gap && !it2_detour_free(&v, d_goal, 2.0f * dt->cfg.follow_m) &&
        it2_detour_gap_step(dt, &v, range_max, action)) {
        return 1;
    }
    const float aim_x = dt->mark_x[IT2_DETOUR_AIM], aim_y = dt->mark_y[IT2_DETOUR_AIM];
    if (dt->through != 0u && aim_x > 0.0f &&
        (dt->through == 2u || it2_detour_way_open(&v, aim_x, aim_y))) {
        /* in the gap, its edges abeam beyond the fan, or short of it while
         * the way there reads open: on for the point beyond it, where it
         * was last seen */
        *action = it2_detour_aim(aim_x, aim_y);
        return 1;
    }
    if (dt->through == 2u) {
        dt->side = 0; /* past the point beyond the gap it was in: through, the detour is over */
        dt->stalled = 0;
        dt->homing = 1;
    }
    dt->through = 0; /* lost from short of it: the follow goes on */
    it2_detour_mode(dt, &v, x, range_max, d_goal, d_min);
    if (dt->side == 0 && dt->homing) {
        /* TangentBug's motion to the goal after a detour: straight at it
         * while the disc's way there is free within the reach the detour
         * ended on (a way free as far as the beams see would hand a robot
         * leaving through a gap, an obstacle beyond it, straight back to
         * the policy that the trap held) */
        if (it2_detour_free(&v, d_goal, 2.0f * dt->cfg.follow_m)) {
            *action = it2_detour_aim(v.gx, v.gy);
            return 1;
        }
        dt->homing = 0;
    }
    if (dt->side == 0) {
        return 0;
    }
    float near_m = (dt->side > 0 ? x[0] : x[2]) * range_max;
    *action = it2_detour_follow(dt, near_m, x[1] * range_max);
    return 1;
}
