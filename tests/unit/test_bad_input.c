/* Bad frames mixed into a real learning run: the real IT2FNN-Q through
 * the control loop and the fake HAL, in a scripted world (a disc robot in
 * a walled 10 x 10 m arena, a goal; ranges, bearing and distance from its
 * pose, moved by the wheel speeds it is sent). Every kind of bad frame of
 * docs/design.md, "Bad input", is injected at random; the loop must count
 * each, learn nothing from any, keep its parameters finite, and still
 * learn to reach the goal. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "app/it2_app.h"
#include "app/it2_setup.h"
#include "beams.h"
#include "hal_fake.h"
#include "it2_err.h"

#define PI_F 3.14159265f
#define ARENA_M 10.0f
#define D_M ((float)HAL_RANGE_MAX_M)
#define RADIUS_M ((float)HAL_ROBOT_RADIUS_M)
#define MAX_STEPS 150
#define TRAIN_EPISODES 400
#define EVAL_EPISODES 40
#define MAX_EPISODES (TRAIN_EPISODES + 3 * EVAL_EPISODES)

/* ---- a small PRNG of the test's own (xorshift32) ---- */

static uint32_t rng_next(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return *s = x;
}

static float rng_unit(uint32_t *s)
{
    return (float)(rng_next(s) >> 8) / 16777216.0f;
}

static float rng_range(uint32_t *s, float lo, float hi)
{
    return lo + (hi - lo) * rng_unit(s);
}

/* ---- the world ---- */

struct world {
    float x, y, heading;   /* pose: metres, radians */
    float gx, gy;          /* goal */
    int32_t episode, step;
    uint8_t collision, goal_reached, timeout;
};

static float wrap(float a)
{
    while (a > PI_F) {
        a -= 2.0f * PI_F;
    }
    while (a <= -PI_F) {
        a += 2.0f * PI_F;
    }
    return a;
}

static void world_start(struct world *w, uint32_t *rng)
{
    w->x = rng_range(rng, 1.5f, 8.5f);
    w->y = rng_range(rng, 1.5f, 8.5f);
    do {
        w->gx = rng_range(rng, 1.5f, 8.5f);
        w->gy = rng_range(rng, 1.5f, 8.5f);
    } while (hypotf(w->gx - w->x, w->gy - w->y) < 3.0f);
    w->heading = rng_range(rng, -PI_F, PI_F);
    w->step = 0;
    w->collision = w->goal_reached = w->timeout = 0;
}

/* Distance from the centre along a ray to the arena's walls, at most D. */
static float ray(const struct world *w, float angle)
{
    float c = cosf(angle), s = sinf(angle), t = D_M;
    if (c > 1e-6f) {
        t = fminf(t, (ARENA_M - w->x) / c);
    } else if (c < -1e-6f) {
        t = fminf(t, -w->x / c);
    }
    if (s > 1e-6f) {
        t = fminf(t, (ARENA_M - w->y) / s);
    } else if (s < -1e-6f) {
        t = fminf(t, -w->y / s);
    }
    return t;
}

static struct hal_frame world_frame(const struct world *w, int32_t seq, int eval)
{
    struct hal_frame f;
    memset(&f, 0, sizeof f);
    f.seq = seq;
    f.utime = 100000 * (int64_t)seq;
    f.episode = w->episode;
    f.step = w->step;
    for (int i = 0; i < HAL_BEAMS; i++) {
        float beam = (float)beam_angle_rad(i);
        f.ranges_m[i] = ray(w, w->heading + beam);
    }
    f.range_max_m = D_M;
    f.goal_dist_m = hypotf(w->gx - w->x, w->gy - w->y);
    f.goal_angle_rad = wrap(atan2f(w->gy - w->y, w->gx - w->x) - w->heading);
    f.eval = (uint8_t)eval;
    f.collision = w->collision;
    f.goal_reached = w->goal_reached;
    f.timeout = w->timeout;
    return f;
}

static int world_ended(const struct world *w)
{
    return w->collision || w->goal_reached || w->timeout;
}

/* One control period at the commanded wheel speeds. */
static void world_move(struct world *w, float left, float right)
{
    float v = 0.5f * (left + right);
    float omega = (right - left) / (float)HAL_WHEEL_BASE_M;
    w->heading = wrap(w->heading + omega * (float)HAL_DT_S);
    w->x += v * cosf(w->heading) * (float)HAL_DT_S;
    w->y += v * sinf(w->heading) * (float)HAL_DT_S;
    w->step++;
    w->collision = w->x < RADIUS_M || w->x > ARENA_M - RADIUS_M ||
                   w->y < RADIUS_M || w->y > ARENA_M - RADIUS_M;
    w->goal_reached = !w->collision &&
                      hypotf(w->gx - w->x, w->gy - w->y) < (float)HAL_GOAL_RADIUS_M;
    w->timeout = !w->collision && !w->goal_reached && w->step >= MAX_STEPS;
}

/* ---- the controller, one frame at a time through the fake HAL ---- */

static struct it2_app app;
static int32_t next_seq;

static void setup_controller(uint32_t seed)
{
    struct it2_run_cfg cfg;
    it2_run_cfg_default(&cfg);
    cfg.seed = seed;
    assert_int_equal(it2_app_setup(&app, &cfg), IT2_OK);
    next_seq = 0;
}

/* Answer f as `it2nav run` would: read it, answer it, see the peer done. */
static struct hal_command answer(const struct hal_frame *f, unsigned *logs)
{
    struct hal_frame done;
    memset(&done, 0, sizeof done);
    done.seq = f->seq + 1;
    done.done = 1;
    hal_fake_reset();
    hal_fake_push_frame(f);
    hal_fake_push_frame(&done);
    assert_int_equal(it2_app_run(&app), IT2_OK);
    assert_int_equal(hal_fake_command_count(), 1);
    *logs = hal_fake_log_count();
    return *hal_fake_command(0);
}

/* ---- the bad frames ---- */

enum kind {
    K_NAN_RANGE, K_INF_RANGE, K_NEG_RANGE, K_BAD_D, K_BAD_ANGLE, K_BAD_GOAL,
    K_ABOVE_D, K_WRAPPED, K_GOAL_JUMP, K_REPEAT, K_OLD, K_DROP, K_KINDS,
    K_CLEAN = K_KINDS
};

/* What a delivered frame is to the loop. */
enum class { C_CLEAN, C_REJECTED, C_JUMP, C_STALE };

struct tally {
    uint32_t injected[K_KINDS];
    uint32_t delivered, updates_expected;
};

/* Corrupt the world's frame f the way kind says (a kind that changes a
 * value); returns how the loop must take it. */
static enum class corrupt(struct hal_frame *f, enum kind kind, uint32_t *rng)
{
    static const float bad_d[] = {NAN, 0.0f, -5.0f, INFINITY};
    static const float bad_angle[] = {NAN, INFINITY, -INFINITY, 1e6f};
    static const float bad_goal[] = {NAN, INFINITY, -1.0f, -1e-3f};
    unsigned beam = rng_next(rng) % HAL_BEAMS, pick = rng_next(rng) % 4u;
    switch (kind) {
    case K_NAN_RANGE: f->ranges_m[beam] = NAN; return C_REJECTED;
    case K_INF_RANGE: f->ranges_m[beam] = (pick & 1u) ? INFINITY : -INFINITY; return C_REJECTED;
    case K_NEG_RANGE: f->ranges_m[beam] = -rng_range(rng, 1e-3f, 3.0f); return C_REJECTED;
    case K_BAD_D: f->range_max_m = bad_d[pick]; return C_REJECTED;
    case K_BAD_ANGLE: f->goal_angle_rad = bad_angle[pick]; return C_REJECTED;
    case K_BAD_GOAL: f->goal_dist_m = bad_goal[pick]; return C_REJECTED;
    case K_ABOVE_D: f->ranges_m[beam] = D_M * rng_range(rng, 1.0001f, 1.5f); return C_CLEAN;
    case K_WRAPPED: f->goal_angle_rad += 2.0f * PI_F * (float)((int)pick - 2 + ((int)pick >= 2));
        return C_CLEAN;
    case K_GOAL_JUMP: f->goal_dist_m = (pick & 1u) ? 1e30f : f->goal_dist_m + 50.0f; return C_JUMP;
    default: return C_CLEAN;
    }
}

/* The parameters are a block of floats (docs/model.md, "Code"). */
static int params_finite(void)
{
    const struct it2_model *m = &app.agent.model;
    const float *p = (const float *)m->params;
    for (size_t i = 0; i < m->params_size / sizeof(float); i++) {
        if (!isfinite(p[i])) {
            return 0;
        }
    }
    return 1;
}

static uint8_t updated[MAX_EPISODES][MAX_STEPS + 1];

struct run {
    struct world w;
    uint32_t rng;            /* starts and goals */
    uint32_t bad_rng;        /* what is injected, and when */
    float p_inject;          /* chance of a bad frame at each world frame */
    struct tally t;
    struct hal_frame history[8];
    unsigned n_history;
    enum class prev_class;
    struct hal_frame prev;
};

/* Deliver one frame; check the update it may cause against the rule (one
 * update for a clean frame that continues a clean one, none otherwise) and
 * that no (episode, step) ends two updates. */
static struct hal_command deliver(struct run *r, const struct hal_frame *f, enum class cls)
{
    uint32_t before = app.agent.updates;
    unsigned logs;
    struct hal_command c = answer(f, &logs);
    uint32_t delta = app.agent.updates - before;
    int expect = cls == C_CLEAN && r->prev_class == C_CLEAN && !f->eval && f->step > 0 &&
                 f->episode == r->prev.episode && f->step == r->prev.step + 1;
    assert_int_equal(delta, (uint32_t)expect);
    assert_int_equal(logs, cls == C_REJECTED ? 1u : 0u);
    if (cls == C_REJECTED) {
        assert_int_equal(c.action, -1);
        assert_true(c.left_mps == 0.0f && c.right_mps == 0.0f);
    } else if (!f->collision && !f->goal_reached && !f->timeout) {
        assert_true(c.action >= 0 && c.action < HAL_ACTIONS);
    }
    if (delta) {
        assert_int_equal(updated[f->episode][f->step], 0);
        updated[f->episode][f->step] = 1;
    }
    r->t.delivered++;
    r->t.updates_expected += (uint32_t)expect;
    r->prev_class = cls;
    r->prev = *f;
    return c;
}

/* One episode; returns 1 when the goal was reached. */
static int run_episode(struct run *r, int eval)
{
    unsigned cooldown = 2;
    float left = 0.0f, right = 0.0f;
    world_start(&r->w, &r->rng);
    for (;;) {
        struct hal_frame f = world_frame(&r->w, next_seq++, eval);
        int ended = world_ended(&r->w);
        enum kind kind = K_CLEAN;
        if (cooldown == 0 && rng_unit(&r->bad_rng) < r->p_inject) {
            kind = (enum kind)(rng_next(&r->bad_rng) % K_KINDS);
            /* a jump is counted twice only if the frames on both sides of
             * it continue; a dropped end of episode would be no gap */
            if ((kind == K_GOAL_JUMP && (f.step == 0 || ended)) ||
                (kind == K_DROP && ended) || (kind == K_OLD && r->n_history == 0)) {
                kind = K_CLEAN;
            }
        }
        if (kind != K_CLEAN) {
            r->t.injected[kind]++;
            cooldown = 2;
        } else if (cooldown > 0) {
            cooldown--;
        }
        if (kind != K_DROP) {
            struct hal_frame sent = f;
            enum class cls = corrupt(&sent, kind, &r->bad_rng);
            struct hal_command c = deliver(r, &sent, cls);
            left = c.left_mps;
            right = c.right_mps;
            if (kind == K_REPEAT) {
                struct hal_frame again = f;
                again.seq = next_seq++;
                deliver(r, &again, C_STALE);
            } else if (kind == K_OLD) {
                struct hal_frame old = r->history[rng_next(&r->bad_rng) % r->n_history];
                old.seq = next_seq++;
                deliver(r, &old, C_STALE);
            }
        } /* a dropped frame: the world holds the last wheel speeds */
        if (r->n_history < 8) {
            r->history[r->n_history++] = f;
        } else {
            memmove(r->history, r->history + 1, 7 * sizeof f);
            r->history[7] = f;
        }
        if (ended) {
            r->w.episode++;
            return f.goal_reached;
        }
        world_move(&r->w, left, right);
    }
}

/* The greedy policy's goal rate over the same EVAL_EPISODES scenarios. */
static unsigned evaluate(struct run *r)
{
    uint32_t keep = r->rng;
    float p = r->p_inject;
    unsigned goals = 0;
    r->rng = 0x2545f491u;
    r->p_inject = 0.0f;
    for (int e = 0; e < EVAL_EPISODES; e++) {
        goals += (unsigned)run_episode(r, 1);
    }
    r->rng = keep;
    r->p_inject = p;
    return goals;
}

static void run_init(struct run *r, float p_inject)
{
    memset(r, 0, sizeof *r);
    memset(updated, 0, sizeof updated);
    r->rng = 0x9e3779b9u;
    r->bad_rng = 0x85ebca6bu;
    r->p_inject = p_inject;
    r->prev_class = C_STALE;
    setup_controller(1u);
}

static void train(struct run *r)
{
    for (int e = 0; e < TRAIN_EPISODES; e++) {
        run_episode(r, 0);
    }
}

static uint32_t injected_total(const struct tally *t)
{
    uint32_t n = 0;
    for (int k = 0; k < K_KINDS; k++) {
        n += t->injected[k];
    }
    return n;
}

/* One run for every test below: the greedy goal rate, training among bad
 * frames, the goal rate again. deliver() checks each frame as it goes. */
static struct run bad_run;
static unsigned goals_untrained, goals_trained;

static int run_once(void **state)
{
    struct run *r = &bad_run;
    run_init(r, 0.4f);
    goals_untrained = evaluate(r);
    train(r);
    goals_trained = evaluate(r);
    return 0;
}

static void test_thousands_of_bad_frames_are_each_counted_by_kind(void **state)
{
    const struct tally *t = &bad_run.t;
    const struct it2_app_input *in = &app.input;
    const uint32_t *inj = t->injected;
    assert_true(injected_total(t) >= 3000u);
    for (int k = 0; k < K_KINDS; k++) {
        assert_true(inj[k] >= 150u); /* every kind, many times */
    }
    assert_int_equal(in->frames, t->delivered);
    assert_int_equal(in->bad_range, inj[K_NAN_RANGE] + inj[K_INF_RANGE] + inj[K_NEG_RANGE]);
    assert_int_equal(in->bad_d, inj[K_BAD_D]);
    assert_int_equal(in->bad_angle, inj[K_BAD_ANGLE]);
    assert_int_equal(in->bad_goal, inj[K_BAD_GOAL]);
    assert_int_equal(app.bad_frames, in->bad_range + in->bad_d + in->bad_angle + in->bad_goal);
    assert_int_equal(in->clamped, inj[K_ABOVE_D]);
    assert_int_equal(in->wrapped, inj[K_WRAPPED]);
    assert_int_equal(in->jumps, 2u * inj[K_GOAL_JUMP]); /* there and back */
    assert_int_equal(in->repeats, inj[K_REPEAT]);
    assert_int_equal(in->backwards, inj[K_OLD]);
    assert_int_equal(in->gaps, inj[K_DROP]);
}

static void test_no_bad_frame_is_learned_from(void **state)
{
    /* deliver() checked every frame against the rule and that no
     * (episode, step) ended two updates; the totals agree */
    assert_int_equal(app.agent.updates, bad_run.t.updates_expected);
    assert_true(app.agent.updates > 10000u);
    assert_int_equal(app.agent.refused, 0u);
}

static void test_parameters_stay_finite(void **state)
{
    assert_true(params_finite());
}

static void test_the_robot_still_learns_to_reach_the_goal(void **state)
{
    print_message("greedy goal rate %u/%d untrained, %u/%d after %d episodes with %u bad frames\n",
                  goals_untrained, EVAL_EPISODES, goals_trained, EVAL_EPISODES,
                  TRAIN_EPISODES, injected_total(&bad_run.t));
    assert_true(goals_trained >= goals_untrained + EVAL_EPISODES / 4);
    assert_true(goals_trained * 10u >= EVAL_EPISODES * 7u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thousands_of_bad_frames_are_each_counted_by_kind),
        cmocka_unit_test(test_no_bad_frame_is_learned_from),
        cmocka_unit_test(test_parameters_stay_finite),
        cmocka_unit_test(test_the_robot_still_learns_to_reach_the_goal),
    };
    return cmocka_run_group_tests(tests, run_once, NULL);
}
