#include "nav/it2_shield.h"

#include "common/it2_math.h"
#include "robot/it2_drive.h"

#define IT2_SHIELD_RADIUS_M ((float)HAL_ROBOT_RADIUS_M)
/* Points of an action's arc tested: the ends of 4 equal parts of the period. */
#define IT2_SHIELD_SAMPLES 4u
/* Beyond the step and the kept distance, so far past float rounding that
 * a point left out is farther than `keep` from every point of any arc. */
#define IT2_SHIELD_REACH_SLACK_M 0.01f

void it2_shield_cfg_default(struct it2_shield_cfg *cfg)
{
    cfg->margin_m = IT2_SHIELD_MARGIN_M;
}

void it2_shield_init(struct it2_shield *sh, const struct it2_shield_cfg *cfg)
{
    const float fan = (float)HAL_BEAM_FAN_DEG * IT2_DEG_TO_RAD;
    sh->cfg = *cfg;
    sh->vetoes = 0;
    it2_shield_reset(sh);
    for (unsigned i = 0; i < HAL_BEAMS; i++) {
        float a = -0.5f * fan + (float)i * fan / (float)(HAL_BEAMS - 1);
        it2_sincosf(a, &sh->beam_sin[i], &sh->beam_cos[i]);
    }
}

void it2_shield_reset(struct it2_shield *sh)
{
    sh->loiter = IT2_N_OUT;
}

/* The obstacle points the beams saw within reach, in the robot frame. */
struct it2_shield_points {
    float x[HAL_BEAMS];
    float y[HAL_BEAMS];
    unsigned n;
};

static void it2_shield_seen(const struct it2_shield *sh, const float ranges[HAL_BEAMS],
                            float range_max, float reach, struct it2_shield_points *pts)
{
    pts->n = 0;
    for (unsigned i = 0; i < HAL_BEAMS; i++) {
        if (ranges[i] < range_max && ranges[i] <= reach) { /* else saw nothing, or nothing near */
            pts->x[pts->n] = ranges[i] * sh->beam_cos[i];
            pts->y[pts->n] = ranges[i] * sh->beam_sin[i];
            pts->n++;
        }
    }
}

/* Smallest squared distance from (x, y) to an obstacle point. */
static float it2_shield_nearest2(const struct it2_shield_points *pts, float x, float y)
{
    float best = 3.4e38f;
    for (unsigned i = 0; i < pts->n; i++) {
        float dx = pts->x[i] - x;
        float dy = pts->y[i] - y;
        float d2 = dx * dx + dy * dy;
        if (d2 < best) {
            best = d2;
        }
    }
    return best;
}

/* Smallest squared distance to an obstacle point along action a's arc,
 * at the ends of IT2_SHIELD_SAMPLES equal parts of the period. */
static float it2_shield_sweep2(const struct it2_shield_points *pts, float step_m, unsigned a)
{
    float theta = it2_action_angle(a);
    float best = 3.4e38f;
    for (unsigned k = 1; k <= IT2_SHIELD_SAMPLES; k++) {
        float f = (float)k / (float)IT2_SHIELD_SAMPLES, x, y;
        it2_arc_end(f * theta, f * step_m, &x, &y);
        float d2 = it2_shield_nearest2(pts, x, y);
        if (d2 < best) {
            best = d2;
        }
    }
    return best;
}

unsigned it2_shield_filter(struct it2_shield *sh, const float ranges[HAL_BEAMS],
                           float range_max, float speed, const float q[IT2_N_OUT],
                           unsigned chosen)
{
    if (!(sh->cfg.margin_m > 0.0f)) {
        return chosen;
    }
    const float keep = IT2_SHIELD_RADIUS_M + sh->cfg.margin_m;
    const float keep2 = keep * keep;
    const float step_m = speed * IT2_DT_S;
    /* Every arc stays within step_m of the robot, so a point farther than
     * step_m + keep is farther than keep from all of it: it changes no
     * test below (each asks whether a sweep keeps `keep`, and compares
     * sweeps exactly only when they do not; the nearest point now is then
     * within reach too). Left out, it costs no distance. */
    struct it2_shield_points pts;
    it2_shield_seen(sh, ranges, range_max, step_m + keep + IT2_SHIELD_REACH_SLACK_M, &pts);
    if (pts.n == 0u) {
        sh->loiter = IT2_N_OUT;
        return chosen; /* nothing within reach */
    }
    /* The chosen action's sweep first: nearly always it is admissible
     * (keeps the margin, or at least gets no nearer) and the others' sweeps,
     * four fifths of the work, are never needed. */
    const float chosen2 = it2_shield_sweep2(&pts, step_m, chosen);
    /* A held loiter turn goes on until `chosen` keeps the margin (the
     * policy drives again) or the turn itself does (the usual choice
     * resumes). */
    if (sh->loiter < IT2_N_OUT && chosen2 < keep2 &&
        it2_shield_sweep2(&pts, step_m, sh->loiter) < keep2) {
        sh->vetoes += sh->loiter != chosen;
        return sh->loiter;
    }
    sh->loiter = IT2_N_OUT;
    const float now2 = it2_shield_nearest2(&pts, 0.0f, 0.0f);
    if (chosen2 >= keep2 || chosen2 >= now2) {
        return chosen;
    }
    float sweep2[IT2_N_OUT];
    for (unsigned a = 0; a < IT2_N_OUT; a++) {
        sweep2[a] = a == chosen ? chosen2 : it2_shield_sweep2(&pts, step_m, a);
    }
    unsigned best = IT2_N_OUT;
    for (unsigned a = 0; a < IT2_N_OUT; a++) {
        int ok = sweep2[a] >= keep2 || sweep2[a] >= now2;
        if (ok && (best == IT2_N_OUT || q[a] > q[best])) {
            best = a;
        }
    }
    sh->vetoes++;
    if (best == IT2_N_OUT) {
        best = sweep2[IT2_ACT_SHARP_LEFT] >= sweep2[IT2_ACT_SHARP_RIGHT] ? IT2_ACT_SHARP_LEFT
                                                                          : IT2_ACT_SHARP_RIGHT;
        sh->loiter = best;
    }
    return best;
}
