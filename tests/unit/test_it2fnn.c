/* The interval type-2 fuzzy neural network: initial parameters, firing,
 * type reduction, the gradient through the KM switch points against a
 * double-precision reference, and the learning step with its constraints
 * and refusals. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <float.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "net/it2fnn.h"
#include "model_checks.h"
#include "net_fd.h"

#define N_SET_PARAMS (3 * IT2_N_IN * IT2_SETS)
#define N_PARAMS (N_SET_PARAMS + IT2_RULES)
#define DIAGONAL (IT2_RULE_BASE == IT2_RULES_DIAGONAL)

/* The type reducers this build has: EIASC, and KM and EKM unless built
 * with KM_WITH_ITERATIVE 0, as the MCU's images are. */
static const enum km_algo built_algos[] = {
    KM_ALGO_EIASC,
#if KM_WITH_ITERATIVE
    KM_ALGO_EKM, KM_ALGO_KM,
#endif
};
#define N_BUILT_ALGOS (sizeof built_algos / sizeof built_algos[0])

/* The networks are large for a test's stack; one per test, reinitialised. */
static struct it2fnn net;

static void init(uint32_t seed)
{
    struct it2_rng rng;
    it2_rng_seed(&rng, seed);
    it2fnn_init(&net, &rng);
}

/* Move every set and weight off its initial value, so the KM switch
 * points and the membership branches vary from case to case. */
static void randomise(struct it2_rng *rng)
{
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < IT2_SETS; j++) {
            struct it2_set *s = &net.p.sets[i][j];
            float c = 0.5f * (s->m1 + s->m2);
            s->m1 = c + it2_rng_range(rng, -0.08f, 0.0f);
            s->m2 = c + it2_rng_range(rng, 0.0f, 0.08f);
            s->sigma = it2_rng_range(rng, 0.08f, 0.3f);
        }
    }
    for (size_t k = 0; k < IT2_N_OUT; k++)
        for (size_t r = 0; r < IT2_RULES; r++)
            net.p.w[k][r] = it2_rng_range(rng, -1.0f, 1.0f);
    it2fnn_params_written(&net);
}

static void random_x(struct it2_rng *rng, float x[IT2_N_IN])
{
    for (size_t i = 0; i < IT2_N_IN - 1; i++)
        x[i] = it2_rng_uniform(rng);
    x[IT2_N_IN - 1] = it2_rng_range(rng, -1.0f, 1.0f);
}

/* theta of output k in the layout of net_fd.h. */
static void pack(unsigned k, double t[N_PARAMS])
{
    size_t n = 0;
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < IT2_SETS; j++) {
            t[n++] = net.p.sets[i][j].m1;
            t[n++] = net.p.sets[i][j].m2;
            t[n++] = net.p.sets[i][j].sigma;
        }
    }
    for (size_t r = 0; r < IT2_RULES; r++)
        t[n++] = net.p.w[k][r];
}

static void pack_grad(const struct it2fnn_grad *g, double t[N_PARAMS])
{
    size_t n = 0;
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < IT2_SETS; j++) {
            t[n++] = g->sets[i][j].m1;
            t[n++] = g->sets[i][j].m2;
            t[n++] = g->sets[i][j].sigma;
        }
    }
    for (size_t r = 0; r < IT2_RULES; r++)
        t[n++] = g->w[r];
}

static struct net_fd_fuzzy ctx_at(const float x[IT2_N_IN])
{
    struct net_fd_fuzzy c = {IT2_SETS, DIAGONAL, {0}};
    for (size_t i = 0; i < IT2_N_IN; i++)
        c.x[i] = x[i];
    return c;
}

static float q_of(const float x[IT2_N_IN], unsigned k)
{
    float q[IT2_N_OUT];
    assert_int_equal(it2fnn_forward(&net, x, q), IT2_OK);
    return q[k];
}

/* The network from init, seen through the agent's interface. */
static struct it2_model model_of_net(void)
{
    struct it2_model m;
    it2fnn_model(&net, &m);
    return m;
}

static void test_init_sets_are_the_expertise_sets(void **state)
{
    init(1u);
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (unsigned j = 0; j < IT2_SETS && IT2_SETS == IT2_EXPERT_SETS; j++) {
            struct it2_set e;
            it2_set_expert(i == IT2_N_IN - 1, j, &e);
            assert_memory_equal(&net.p.sets[i][j], &e, sizeof e);
        }
    }
    /* Spot checks against the spec table itself. */
    assert_true(net.p.sets[0][0].m2 == 0.08f && net.p.sets[1][2].m1 == 0.85f);
    assert_true(net.p.sets[3][0].m1 == -0.55f && net.p.sets[3][2].sigma == 0.25f);
}

static void test_init_weights_are_uniform_within_a_hundredth(void **state)
{
    double sum = 0.0;
    float lo = 1.0f, hi = -1.0f;
    init(2u);
    for (size_t k = 0; k < IT2_N_OUT; k++) {
        for (size_t r = 0; r < IT2_RULES; r++) {
            float w = net.p.w[k][r];
            assert_true(w >= -0.01f && w <= 0.01f);
            lo = fminf(lo, w);
            hi = fmaxf(hi, w);
            sum += w;
        }
    }
    /* n draws spread over the range (each end within 10/n of it: missed
     * with probability e^-5) and centre on 0 (5 sd of the mean). */
    const double n = IT2_N_OUT * IT2_RULES;
    assert_true(lo < -0.01 * (1.0 - 10.0 / n) && hi > 0.01 * (1.0 - 10.0 / n));
    assert_true(fabs(sum / n) < 5 * 0.01 / sqrt(3.0 * n));
}

static void test_init_sets_the_spec_rates_and_clears_the_counter(void **state)
{
    init(3u);
    assert_true(net.rates.w == 0.5f && net.rates.centre == 0.2f);
    assert_true(net.rates.sigma == 0.1f && net.rates.sigma_min == 0.05f);
    assert_int_equal(net.refused, 0);
}

static void test_same_seed_gives_identical_parameters(void **state)
{
    static struct it2fnn_params first;
    init(42u);
    first = net.p;
    init(42u);
    assert_memory_equal(&first, &net.p, sizeof first);
    init(43u);
    assert_memory_not_equal(&first.w, &net.p.w, sizeof first.w);
}

static void test_firing_interval_is_the_product_of_the_rule_sets(void **state)
{
    struct it2_rng rng;
    float x[IT2_N_IN];
    it2_rng_seed(&rng, 5u);
    init(5u);
    randomise(&rng);
    random_x(&rng, x);
    assert_int_equal(it2fnn_fire(&net, x), IT2_OK);
    for (size_t r = 0; r < IT2_RULES; r++) {
        double lo = 1.0, hi = 1.0;
        for (size_t i = 0; i < IT2_N_IN; i++) {
            struct it2_grade g;
            size_t j = net_fd_rule_set(r, IT2_SETS, DIAGONAL, i);
            it2_set_grade(&net.p.sets[i][j], x[i], &g);
            lo *= g.lo;
            hi *= g.hi;
        }
        /* three float products (< 1.8e-7 relative), subnormals absolute */
        assert_true(fabs(net.fire_lo[r] - lo) <= 2e-7 * lo + FLT_MIN);
        assert_true(fabs(net.fire_hi[r] - hi) <= 2e-7 * hi + FLT_MIN);
        assert_true(net.fire_lo[r] <= net.fire_hi[r]);
    }
}

static void test_q_is_the_midpoint_of_the_km_interval(void **state)
{
    struct it2_rng rng;
    float x[IT2_N_IN], q[IT2_N_OUT];
    it2_rng_seed(&rng, 6u);
    init(6u);
    randomise(&rng);
    random_x(&rng, x);
    assert_int_equal(it2fnn_forward(&net, x, q), IT2_OK);
    for (unsigned k = 0; k < IT2_N_OUT; k++) {
        km_idx_t order[IT2_RULES];
        struct km_result res;
        km_order_init(order, IT2_RULES);
        km_sort(net.p.w[k], order, IT2_RULES);
        /* KM where the build has it: another algorithm than the network's. */
        assert_int_equal(km_interval(built_algos[N_BUILT_ALGOS - 1], net.p.w[k], net.fire_lo,
                                     net.fire_hi, order, IT2_RULES, &res), 0);
        assert_true(res.y_l < res.y_r);
        assert_true(fabsf(q[k] - 0.5f * (res.y_l + res.y_r)) <= 1e-6f);
    }
}

static void test_q_matches_the_double_reference(void **state)
{
    struct it2_rng rng;
    it2_rng_seed(&rng, 7u);
    for (int c = 0; c < 20; c++) {
        float x[IT2_N_IN], q[IT2_N_OUT];
        double t[N_PARAMS];
        init(7u + (uint32_t)c);
        randomise(&rng);
        random_x(&rng, x);
        assert_int_equal(it2fnn_forward(&net, x, q), IT2_OK);
        for (unsigned k = 0; k < IT2_N_OUT; k++) {
            struct net_fd_fuzzy ctx = ctx_at(x);
            pack(k, t);
            /* |Q| <= 1; float rounding of 81-term sums: ~1e-7 measured. */
            assert_true(fabs(q[k] - net_fd_it2_q(t, &ctx, NULL)) < 2e-6);
        }
    }
}

/* Gradient tolerance, from the float32 error of the sums that make each
 * component (u = 2^-24): a set component is sum_r (w_r - y) f_r / S times
 * d log(mu)/d theta, whose terms add up to at most 2 max|w| L, with
 * L = |x - c| / sigma^2 for a centre and (x - c)^2 / sigma^3 for a spread
 * (c the farther centre); a weight component is f / S <= 1. Each is
 * computed to a few u of that, plus a few u of the largest component of
 * its group. Measured worst over 400 cases in each configuration of
 * mk/net.mk: 2.1 u (grid), 4.7 u (diagonal). Central differences in
 * double, h = 1e-6: ~1e-9. */
#define GRAD_K 32.0
#define U32 (FLT_EPSILON / 2)
/* Below this largest firing the point lies far from every rule: every
 * firing is exp(-z^2 / 2) with z large, and float32 carries z^2 u relative
 * error in it. Such cases are skipped (and counted). */
#define FIRE_MIN 1e-3f

/* max |x - c| / sigma^2 (p = 0, 1) or (x - c)^2 / sigma^3 (p = 2) over
 * both centres of set j of input i; 1 for a weight. */
static double term_scale(size_t n, const float x[IT2_N_IN], unsigned k)
{
    if (n >= N_SET_PARAMS) {
        return 1.0;
    }
    const struct it2_set *s = &net.p.sets[n / 3 / IT2_SETS][n / 3 % IT2_SETS];
    double xi = x[n / 3 / IT2_SETS], sg = s->sigma, w = 0.0;
    double dx = fmax(fabs(xi - s->m1), fabs(xi - s->m2));
    for (size_t r = 0; r < IT2_RULES; r++)
        w = fmax(w, fabs(net.p.w[k][r]));
    return w * (n % 3 == 2 ? dx * dx / (sg * sg * sg) : dx / (sg * sg));
}

/* Check the gradient of output k at x; counts the parameters checked and
 * those skipped (a switch point or branch within +-h). Returns 0 when the
 * whole case is skipped (nothing fires). */
static int check_gradient(unsigned k, const float x[IT2_N_IN],
                          size_t *checked, size_t *skipped)
{
    struct it2fnn_grad g;
    struct net_fd_fuzzy ctx = ctx_at(x);
    double t[N_PARAMS], gt[N_PARAMS], d[N_PARAMS], max_s = 0.0, max_w = 0.0;
    int smooth[N_PARAMS];
    float q, fire = 0.0f;

    assert_int_equal(it2fnn_gradient(&net, x, k, &q, &g), IT2_OK);
    assert_true(q == q_of(x, k));
    for (size_t r = 0; r < IT2_RULES; r++)
        fire = fmaxf(fire, net.fire_hi[r]);
    if (fire < FIRE_MIN)
        return 0;
    pack(k, t);
    pack_grad(&g, gt);
    for (size_t i = 0; i < N_PARAMS; i++) {
        smooth[i] = net_fd_central(net_fd_it2_q, &ctx, t, i, 1e-6, &d[i]);
        if (i < N_SET_PARAMS)
            max_s = fmax(max_s, fabs(d[i]));
        else
            max_w = fmax(max_w, fabs(d[i]));
    }
    for (size_t i = 0; i < N_PARAMS; i++) {
        if (!smooth[i]) {
            (*skipped)++;
            continue;
        }
        (*checked)++;
        double group = i < N_SET_PARAMS ? max_s : max_w;
        assert_true(fabs(gt[i] - d[i]) <=
                    GRAD_K * U32 * (term_scale(i, x, k) + group));
    }
    return 1;
}

static void test_gradient_matches_central_differences_in_double(void **state)
{
    struct it2_rng rng;
    size_t checked = 0, skipped = 0;
    int cases = 0;
    it2_rng_seed(&rng, 8u);
    for (int c = 0; cases < 30 && c < 300; c++) {
        float x[IT2_N_IN];
        init(100u + (uint32_t)c);
        randomise(&rng);
        random_x(&rng, x);
        cases += check_gradient((unsigned)c % IT2_N_OUT, x, &checked, &skipped);
    }
    /* the check is not vacuous */
    assert_int_equal(cases, 30);
    assert_true(checked > 20 * skipped);
}

static void test_gradient_matches_at_the_initial_parameters(void **state)
{
    struct it2_rng rng;
    size_t checked = 0, skipped = 0;
    int cases = 0;
    it2_rng_seed(&rng, 9u);
    init(9u);
    for (int c = 0; cases < 10 && c < 100; c++) {
        float x[IT2_N_IN];
        random_x(&rng, x);
        cases += check_gradient((unsigned)c % IT2_N_OUT, x, &checked, &skipped);
    }
    assert_int_equal(cases, 10);
    assert_true(checked > 20 * skipped);
}

static void test_gradient_is_the_same_with_every_km_algorithm(void **state)
{
    static struct it2fnn_grad g[N_BUILT_ALGOS];
    struct it2_rng rng;
    float x[IT2_N_IN], q[N_BUILT_ALGOS];
    it2_rng_seed(&rng, 10u);
    init(10u);
    randomise(&rng);
    random_x(&rng, x);
    for (size_t a = 0; a < N_BUILT_ALGOS; a++) {
        net.km_algo = built_algos[a];
        assert_int_equal(it2fnn_gradient(&net, x, 2, &q[a], &g[a]), IT2_OK);
    }
    for (size_t a = 1; a < N_BUILT_ALGOS; a++) {
        double ga[N_PARAMS], g0[N_PARAMS];
        pack_grad(&g[0], g0);
        pack_grad(&g[a], ga);
        assert_true(fabsf(q[a] - q[0]) <= 1e-6f);
        for (size_t i = 0; i < N_PARAMS; i++)
            assert_true(fabs(ga[i] - g0[i]) <= 1e-5 * (1.0 + fabs(g0[i])));
    }
}

static void test_km_and_ekm_are_refused_in_a_build_without_them(void **state)
{
    struct it2_rng rng;
    float x[IT2_N_IN], q[IT2_N_OUT];
    struct km_result r;
    int want = KM_WITH_ITERATIVE ? IT2_OK : IT2_E_INVAL;
    it2_rng_seed(&rng, 12u);
    init(12u);
    randomise(&rng);
    random_x(&rng, x);
    assert_int_equal(it2fnn_forward(&net, x, q), IT2_OK);
    assert_int_equal(km_interval(KM_ALGO_KM, net.p.w[0], net.fire_lo, net.fire_hi,
                                 net.order[0], IT2_RULES, &r), want);
    assert_int_equal(km_interval(KM_ALGO_EKM, net.p.w[0], net.fire_lo, net.fire_hi,
                                 net.order[0], IT2_RULES, &r), want);
    assert_int_equal(km_interval(KM_ALGO_EIASC, net.p.w[0], net.fire_lo, net.fire_hi,
                                 net.order[0], IT2_RULES, &r), IT2_OK);
}

static void test_update_reduces_the_squared_error_at_that_input(void **state)
{
    struct it2_model m = model_of_net();
    struct it2_rng rng;
    it2_rng_seed(&rng, 11u);
    for (int c = 0; c < 40; c++) {
        float x[IT2_N_IN];
        unsigned a = (unsigned)c % IT2_N_OUT;
        init(200u + (uint32_t)c);
        random_x(&rng, x);
        float target = q_of(x, a) + it2_rng_range(&rng, -0.5f, 0.5f);
        assert_true(update_reduces_error(&m, x, a, target));
    }
}

/* Scale the rates so that the first-order change of Q_a at x is half the
 * error: a step that size must reduce the error, for any parameters. */
static void rates_for_half_step(const float x[IT2_N_IN], unsigned a)
{
    struct it2fnn_grad g;
    double gw = 0.0, gc = 0.0, gs = 0.0;
    float q;
    assert_int_equal(it2fnn_gradient(&net, x, a, &q, &g), IT2_OK);
    for (size_t r = 0; r < IT2_RULES; r++)
        gw += (double)g.w[r] * g.w[r];
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < IT2_SETS; j++) {
            const struct it2_set *d = &g.sets[i][j];
            gc += (double)d->m1 * d->m1 + (double)d->m2 * d->m2;
            gs += (double)d->sigma * d->sigma;
        }
    }
    double scale = 0.5 / (net.rates.w * gw + net.rates.centre * gc +
                          net.rates.sigma * gs);
    net.rates.w *= (float)scale;
    net.rates.centre *= (float)scale;
    net.rates.sigma *= (float)scale;
}

/* With weights of order 1 the spec's set rates can overshoot (eta |dQ|^2
 * > 2 at some inputs, docs/model.md); a step in the linear regime must
 * still go downhill in every parameter group. */
static void test_update_in_the_linear_regime_reduces_the_error_anywhere(
    void **state)
{
    struct it2_model m = model_of_net();
    struct it2_rng rng;
    it2_rng_seed(&rng, 12u);
    for (int c = 0; c < 40; c++) {
        float x[IT2_N_IN];
        unsigned a = (unsigned)c % IT2_N_OUT;
        init(300u + (uint32_t)c);
        randomise(&rng);
        random_x(&rng, x);
        rates_for_half_step(x, a);
        float target = q_of(x, a) + it2_rng_range(&rng, -0.5f, 0.5f);
        assert_true(update_reduces_error(&m, x, a, target));
    }
}

static void test_update_moves_only_the_weights_of_the_taken_output(void **state)
{
    static struct it2fnn_params old;
    float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f}, e;
    init(12u);
    old = net.p;
    assert_int_equal(it2fnn_update(&net, x, 3, 0.2f, &e), IT2_OK);
    for (unsigned k = 0; k < IT2_N_OUT; k++) {
        int same = !memcmp(old.w[k], net.p.w[k], sizeof old.w[k]);
        assert_true(same == (k != 3));
    }
    assert_memory_not_equal(&old.sets, &net.p.sets, sizeof old.sets);
}

static void test_update_step_is_eta_times_error_times_gradient(void **state)
{
    struct it2fnn_grad g;
    struct it2_rng rng;
    float x[IT2_N_IN], q, e;
    it2_rng_seed(&rng, 13u);
    init(13u);
    randomise(&rng);
    random_x(&rng, x);
    static struct it2fnn_params old;
    old = net.p;
    assert_int_equal(it2fnn_gradient(&net, x, 1, &q, &g), IT2_OK);
    assert_int_equal(it2fnn_update(&net, x, 1, q + 0.1f, &e), IT2_OK);
    for (size_t r = 0; r < IT2_RULES; r++) {
        float want = old.w[1][r] + net.rates.w * e * g.w[r];
        assert_true(fabsf(net.p.w[1][r] - want) <= 1e-7f);
    }
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < IT2_SETS; j++) {
            float ec = net.rates.centre * e, es = net.rates.sigma * e;
            assert_true(fabsf(net.p.sets[i][j].m1 - (old.sets[i][j].m1 + ec * g.sets[i][j].m1)) <= 1e-7f);
            assert_true(fabsf(net.p.sets[i][j].m2 - (old.sets[i][j].m2 + ec * g.sets[i][j].m2)) <= 1e-7f);
            assert_true(fabsf(net.p.sets[i][j].sigma - (old.sets[i][j].sigma + es * g.sets[i][j].sigma)) <= 1e-7f);
        }
    }
}

/* The set whose field (0: m1 - m2, 1: sigma) has the largest |gradient|. */
static struct it2_set *steepest(const struct it2fnn_grad *g, int field,
                                const struct it2_set **grad)
{
    size_t bi = 0, bj = 0;
    float best = -1.0f;
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < IT2_SETS; j++) {
            const struct it2_set *d = &g->sets[i][j];
            float v = fabsf(field ? d->sigma : d->m1 - d->m2);
            if (v > best) {
                best = v;
                bi = i;
                bj = j;
            }
        }
    }
    *grad = &g->sets[bi][bj];
    return &net.p.sets[bi][bj];
}

static void test_update_raises_sigma_to_the_floor(void **state)
{
    struct it2fnn_grad g;
    const struct it2_set *d;
    float x[IT2_N_IN] = {0.25f, 0.45f, 0.8f, -0.3f}, q, e;
    init(14u);
    assert_int_equal(it2fnn_gradient(&net, x, 0, &q, &g), IT2_OK);
    struct it2_set *s = steepest(&g, 1, &d);
    /* An error whose step drives that sigma far below the floor. */
    float err = d->sigma > 0.0f ? -1.0f : 1.0f;
    net.rates.sigma = 10.0f * s->sigma / fabsf(d->sigma);
    assert_true(s->sigma + net.rates.sigma * err * d->sigma < 0.0f);
    assert_int_equal(it2fnn_update(&net, x, 0, q + err, &e), IT2_OK);
    assert_true(s->sigma == IT2_SIGMA_FLOOR);
    for (size_t i = 0; i < IT2_N_IN; i++)
        for (size_t j = 0; j < IT2_SETS; j++)
            assert_true(net.p.sets[i][j].sigma >= IT2_SIGMA_FLOOR);
}

static void test_update_merges_centres_that_cross_into_their_mean(void **state)
{
    struct it2fnn_grad g;
    const struct it2_set *d;
    float x[IT2_N_IN] = {0.25f, 0.45f, 0.8f, -0.3f}, q, e;
    init(15u);
    assert_int_equal(it2fnn_gradient(&net, x, 4, &q, &g), IT2_OK);
    struct it2_set *s = steepest(&g, 0, &d);
    float err = d->m1 - d->m2 > 0.0f ? 1.0f : -1.0f;
    net.rates.centre = 10.0f * (s->m2 - s->m1) / fabsf(d->m1 - d->m2);
    float ec = net.rates.centre * err;
    float m1 = s->m1 + ec * d->m1, m2 = s->m2 + ec * d->m2;
    assert_true(m1 > m2);
    assert_int_equal(it2fnn_update(&net, x, 4, q + err, &e), IT2_OK);
    assert_true(s->m1 == s->m2);
    assert_true(fabsf(s->m1 - 0.5f * (m1 + m2)) <= 1e-6f * (1.0f + fabsf(m1)));
}

static void test_non_finite_target_is_refused_and_counted(void **state)
{
    init(16u);
    struct it2_model m = model_of_net();
    check_non_finite_targets_are_refused(&m, &net.refused);
}

static void test_step_too_large_is_refused_with_old_parameters(void **state)
{
    static struct it2fnn_params old;
    float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f}, e;
    init(17u);
    old = net.p;
    net.rates.w = FLT_MAX; /* eta * e overflows: e is finite, the step not */
    assert_int_equal(it2fnn_update(&net, x, 2, 1e3f, &e), IT2_E_RANGE);
    assert_true(isfinite(e) && e > 900.0f);
    assert_memory_equal(&old, &net.p, sizeof old);
    assert_int_equal(net.refused, 1);
    net.rates.w = IT2_ETA_W; /* the same target is fine at the spec's rate */
    assert_int_equal(it2fnn_update(&net, x, 2, 1e3f, &e), IT2_OK);
    assert_int_equal(net.refused, 1);
}

static void test_non_finite_input_is_refused_and_counted(void **state)
{
    const float x[IT2_N_IN] = {0.2f, NAN, 0.9f, 0.3f};
    init(18u);
    struct it2_model m = model_of_net();
    check_non_finite_input_is_refused(&m, &net.refused, x);
}

static void test_input_outside_every_set_reports_no_firing(void **state)
{
    float x[IT2_N_IN] = {0.2f, 1e4f, 0.9f, 0.3f}, q[IT2_N_OUT], e;
    init(19u);
    assert_int_equal(it2fnn_forward(&net, x, q), IT2_E_NOFIRE);
    assert_int_equal(it2fnn_update(&net, x, 0, 0.1f, &e), IT2_E_NOFIRE);
    assert_int_equal(net.refused, 0);
}

static void test_output_index_out_of_range_is_invalid(void **state)
{
    struct it2fnn_grad g;
    float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f}, q, e;
    init(20u);
    assert_int_equal(it2fnn_gradient(&net, x, IT2_N_OUT, &q, &g), IT2_E_INVAL);
    assert_int_equal(it2fnn_update(&net, x, IT2_N_OUT, 0.0f, &e), IT2_E_INVAL);
}

static void test_model_binding_calls_the_network(void **state)
{
    init(21u);
    struct it2_model m = model_of_net();
    check_binding(&m, IT2_ALGO_IT2FNN_Q, &net, &net.p, sizeof net.p, 1u, 0.5f);
}

/* Q at x of a network holding net's parameters and nothing derived from
 * them (fresh sort orders). */
static void fresh_forward(const float x[IT2_N_IN], float q[IT2_N_OUT])
{
    static struct it2fnn fresh;
    struct it2_rng rng;
    it2_rng_seed(&rng, 1u);
    it2fnn_init(&fresh, &rng);
    fresh.p = net.p;
    assert_int_equal(it2fnn_forward(&fresh, x, q), IT2_OK);
}

/* 1 if w[k] is no longer ascending through the order its last sort left. */
static int out_of_its_order(size_t k)
{
    for (size_t p = 1; p < IT2_RULES; p++)
        if (net.p.w[k][net.order[k][p]] < net.p.w[k][net.order[k][p - 1]])
            return 1;
    return 0;
}

static void test_a_learning_step_has_its_output_sorted_afresh_at_the_next_forward(void **state)
{
    struct it2_rng rng;
    float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f}, q[IT2_N_OUT], want[IT2_N_OUT], e;
    it2_rng_seed(&rng, 23u);
    init(23u);
    randomise(&rng);
    assert_int_equal(it2fnn_forward(&net, x, q), IT2_OK);
    assert_int_equal(it2fnn_update(&net, x, 2, q[2] + 50.0f, &e), IT2_OK);
    assert_true(out_of_its_order(2)); /* else this case proves nothing */
    assert_int_equal(it2fnn_forward(&net, x, q), IT2_OK);
    fresh_forward(x, want);
    assert_memory_equal(q, want, sizeof q);
}

static void test_weights_written_from_outside_are_sorted_afresh_once_the_net_is_told(void **state)
{
    struct it2_rng rng;
    float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f}, q[IT2_N_OUT], want[IT2_N_OUT];
    it2_rng_seed(&rng, 24u);
    init(24u);
    randomise(&rng);
    assert_int_equal(it2fnn_forward(&net, x, q), IT2_OK);
    for (size_t k = 0; k < IT2_N_OUT; k++)
        for (size_t r = 0; r < IT2_RULES; r++)
            net.p.w[k][r] = -net.p.w[k][r]; /* every order reversed */
    it2fnn_params_written(&net);
    assert_int_equal(it2fnn_forward(&net, x, q), IT2_OK);
    fresh_forward(x, want);
    assert_memory_equal(q, want, sizeof q);
}

static void test_scaled_rates_take_a_proportionally_smaller_step(void **state)
{
    struct it2_model m;
    float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f}, e;
    init(22u);
    it2fnn_model(&net, &m);
    struct it2fnn_params before = net.p;
    assert_int_equal(update_towards(&m, x, 2, 1.0f, &e), IT2_OK);
    struct it2fnn_params full = net.p;
    net.p = before;
    m.params_written(m.net);
    m.scale_rates(m.net, 0.25f);
    assert_float_equal(net.rates.w, 0.25f * IT2_ETA_W, 0.0f);
    assert_float_equal(net.rates.sigma_min, IT2_SIGMA_FLOOR, 0.0f);
    assert_int_equal(update_towards(&m, x, 2, 1.0f, &e), IT2_OK);
    for (unsigned r = 0; r < IT2_RULES; r++) {
        float d_full = full.w[2][r] - before.w[2][r];
        float d_quarter = net.p.w[2][r] - before.w[2][r];
        assert_float_equal(d_quarter, 0.25f * d_full, 1e-6f * fabsf(d_full) + 1e-9f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_sets_are_the_expertise_sets),
        cmocka_unit_test(test_a_learning_step_has_its_output_sorted_afresh_at_the_next_forward),
        cmocka_unit_test(test_weights_written_from_outside_are_sorted_afresh_once_the_net_is_told),
        cmocka_unit_test(test_init_weights_are_uniform_within_a_hundredth),
        cmocka_unit_test(test_init_sets_the_spec_rates_and_clears_the_counter),
        cmocka_unit_test(test_same_seed_gives_identical_parameters),
        cmocka_unit_test(test_firing_interval_is_the_product_of_the_rule_sets),
        cmocka_unit_test(test_q_is_the_midpoint_of_the_km_interval),
        cmocka_unit_test(test_q_matches_the_double_reference),
        cmocka_unit_test(test_gradient_matches_central_differences_in_double),
        cmocka_unit_test(test_gradient_matches_at_the_initial_parameters),
        cmocka_unit_test(test_gradient_is_the_same_with_every_km_algorithm),
        cmocka_unit_test(test_km_and_ekm_are_refused_in_a_build_without_them),
        cmocka_unit_test(test_update_reduces_the_squared_error_at_that_input),
        cmocka_unit_test(test_update_in_the_linear_regime_reduces_the_error_anywhere),
        cmocka_unit_test(test_update_moves_only_the_weights_of_the_taken_output),
        cmocka_unit_test(test_update_step_is_eta_times_error_times_gradient),
        cmocka_unit_test(test_update_raises_sigma_to_the_floor),
        cmocka_unit_test(test_update_merges_centres_that_cross_into_their_mean),
        cmocka_unit_test(test_non_finite_target_is_refused_and_counted),
        cmocka_unit_test(test_step_too_large_is_refused_with_old_parameters),
        cmocka_unit_test(test_non_finite_input_is_refused_and_counted),
        cmocka_unit_test(test_input_outside_every_set_reports_no_firing),
        cmocka_unit_test(test_output_index_out_of_range_is_invalid),
        cmocka_unit_test(test_model_binding_calls_the_network),
        cmocka_unit_test(test_scaled_rates_take_a_proportionally_smaller_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
