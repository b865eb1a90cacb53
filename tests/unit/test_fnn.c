/* The type-1 FNN-Q and FNN-Q81 baselines: initial sets, firing, the
 * weighted average, its gradient against a double-precision reference, and
 * the learning step with its floor and refusals. The size-independent
 * behaviours run for both sizes (the name of the FNN-Q81 run ends in
 * "(fnn-q81)"). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <float.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "net/fnn.h"
#include "net/it2_set.h"
#include "net/it2fnn.h"
#include "model_checks.h"
#include "net_fd.h"

#define MAX_PARAMS (2 * IT2_N_IN * FNN_SETS + FNN_RULES)
#define N_SET_PARAMS (2 * IT2_N_IN * net.sets) /* of the network in test */
#define N_PARAMS (N_SET_PARAMS + net.rules)
#define DIAGONAL (FNN_RULE_BASE == IT2_RULES_DIAGONAL)

/* 26 KiB of weights: static, reinitialised by every test. */
static struct fnn net;
static struct fnn_grad grad;
static double theta[MAX_PARAMS], gtheta[MAX_PARAMS], fd[MAX_PARAMS];
static enum it2_algo algo; /* the size in test, set by the test's setup */

static int as_fnn_q(void **state)
{
    (void)state;
    algo = IT2_ALGO_FNN_Q;
    return 0;
}

static int as_fnn_q81(void **state)
{
    (void)state;
    algo = IT2_ALGO_FNN_Q81;
    return 0;
}

static void init(uint32_t seed)
{
    struct it2_rng rng;
    it2_rng_seed(&rng, seed);
    assert_int_equal(fnn_init(&net, algo, &rng), IT2_OK);
}

static void randomise(struct it2_rng *rng)
{
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < net.sets; j++) {
            net.p.sets[i][j].c += it2_rng_range(rng, -0.05f, 0.05f);
            net.p.sets[i][j].sigma = it2_rng_range(rng, 0.08f, 0.3f);
        }
    }
    for (size_t k = 0; k < IT2_N_OUT; k++)
        for (size_t r = 0; r < net.rules; r++)
            net.p.w[k][r] = it2_rng_range(rng, -1.0f, 1.0f);
}

static void random_x(struct it2_rng *rng, float x[IT2_N_IN])
{
    for (size_t i = 0; i < IT2_N_IN - 1; i++)
        x[i] = it2_rng_uniform(rng);
    x[IT2_N_IN - 1] = it2_rng_range(rng, -1.0f, 1.0f);
}

/* theta of output k, and a gradient, in the layout of net_fd.h. */
static void pack(unsigned k, const struct fnn_grad *g)
{
    size_t n = 0;
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < net.sets; j++) {
            gtheta[n] = g->sets[i][j].c;
            theta[n++] = net.p.sets[i][j].c;
            gtheta[n] = g->sets[i][j].sigma;
            theta[n++] = net.p.sets[i][j].sigma;
        }
    }
    for (size_t r = 0; r < net.rules; r++) {
        gtheta[n] = g->w[r];
        theta[n++] = net.p.w[k][r];
    }
}

static struct net_fd_fuzzy ctx_at(const float x[IT2_N_IN])
{
    struct net_fd_fuzzy c = {net.sets, DIAGONAL, {0}};
    for (size_t i = 0; i < IT2_N_IN; i++)
        c.x[i] = x[i];
    return c;
}

static float q_of(const float x[IT2_N_IN], unsigned k)
{
    float q[IT2_N_OUT];
    assert_int_equal(fnn_forward(&net, x, q), IT2_OK);
    return q[k];
}

/* The network from init, seen through the agent's interface. */
static struct it2_model model_of_net(void)
{
    struct it2_model m;
    fnn_model(&net, &m);
    return m;
}

static void test_init_sets_follow_the_spec(void **state)
{
    init(1u);
    for (size_t i = 0; i < IT2_N_IN; i++) {
        int goal = i == IT2_N_IN - 1;
        for (unsigned j = 0; j < net.sets; j++) {
            const struct fnn_set *s = &net.p.sets[i][j];
#if FNN_SETS == 3
            /* the midpoints of the IT2 expertise sets' centres */
            struct it2_set e;
            it2_set_expert(goal, j, &e);
            assert_true(fabsf(s->c - 0.5f * (e.m1 + e.m2)) <= 1e-7f);
            assert_true(s->sigma == e.sigma);
#else
            /* 6 sets: 0, 0.2, .., 1 sigma 0.1; -1, -0.6, .., 1 sigma 0.2 */
            double lo = goal ? -1.0 : 0.0, d = (1.0 - lo) / (FNN_SETS - 1);
            assert_true(fabs(s->c - (lo + d * j)) <= 1e-6);
            assert_true(fabs(s->sigma - 0.5 * d) <= 1e-7);
#endif
        }
    }
#if FNN_SETS == 6
    assert_true(fabsf(net.p.sets[0][1].c - 0.2f) < 1e-6f && net.p.sets[0][1].sigma == 0.1f);
    assert_true(fabsf(net.p.sets[3][1].c + 0.6f) < 1e-6f && net.p.sets[3][5].c == 1.0f);
#endif
}

/* FNN-Q81 is the IT2FNN made type-1: each of its initial sets is the
 * IT2FNN's initial set of the same input and index with the uncertain
 * centre [m1, m2] replaced by its midpoint, the same sigma. */
static void test_q81_sets_are_the_it2fnn_sets_with_a_crisp_centre(void **state)
{
    static struct it2fnn it2;
    struct it2_rng rng;
    it2_rng_seed(&rng, 1u);
    it2fnn_init(&it2, &rng);
    init(1u);
    assert_int_equal(net.sets, IT2_SETS);
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < IT2_SETS; j++) {
            const struct it2_set *e = &it2.p.sets[i][j];
            const struct fnn_set *s = &net.p.sets[i][j];
            assert_true(fabsf(s->c - 0.5f * (e->m1 + e->m2)) <= 1e-6f);
            assert_true(s->sigma == e->sigma);
        }
    }
}

static void test_q81_has_the_it2fnn_rule_count(void **state)
{
    init(1u);
    assert_int_equal(net.rules, FNN_Q81_RULES);
#if FNN_RULE_BASE == IT2_RULE_BASE
    assert_int_equal(net.rules, IT2_RULES);
#endif
#if IT2_SETS == 3 && FNN_RULE_BASE == IT2_RULES_GRID
    assert_int_equal(net.rules, 81);
#endif
}

/* FNN-Q81 lives in FNN-Q's storage: what it does not use starts at 0 and
 * stays 0 through learning, so its blob holds nothing of another run. */
static void test_q81_leaves_the_storage_it_does_not_use_at_zero(void **state)
{
    struct it2_rng rng;
    float x[IT2_N_IN], e;
    it2_rng_seed(&rng, 16u);
    init(16u);
    for (int t = 0; t < 20; t++) {
        random_x(&rng, x);
        (void)fnn_update(&net, x, (unsigned)t % IT2_N_OUT, 1.0f, &e);
    }
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = net.sets; j < FNN_SETS; j++) {
            assert_true(net.p.sets[i][j].c == 0.0f && net.p.sets[i][j].sigma == 0.0f);
        }
    }
    for (size_t k = 0; k < IT2_N_OUT; k++) {
        for (size_t r = net.rules; r < FNN_RULES; r++) {
            assert_true(net.p.w[k][r] == 0.0f);
        }
    }
    assert_true(net.p.w[0][0] != 0.0f); /* and what it uses did learn */
}

static void test_init_of_another_algorithm_is_invalid_and_changes_nothing(void **state)
{
    static struct fnn before;
    struct it2_rng rng;
    it2_rng_seed(&rng, 17u);
    init(17u);
    before = net;
    assert_int_equal(fnn_init(&net, IT2_ALGO_BP_Q, &rng), IT2_E_INVAL);
    assert_int_equal(fnn_init(&net, IT2_ALGO_IT2FNN_Q, &rng), IT2_E_INVAL);
    assert_memory_equal(&before, &net, sizeof net);
}

static void test_init_weights_are_uniform_within_a_hundredth(void **state)
{
    double sum = 0.0;
    float lo = 1.0f, hi = -1.0f;
    init(2u);
    for (size_t k = 0; k < IT2_N_OUT; k++) {
        for (size_t r = 0; r < net.rules; r++) {
            float w = net.p.w[k][r];
            assert_true(w >= -0.01f && w <= 0.01f);
            lo = fminf(lo, w);
            hi = fmaxf(hi, w);
            sum += w;
        }
    }
    /* n draws spread over the range (each end within 10/n of it: missed
     * with probability e^-5) and centre on 0 (5 sd of the mean). */
    const double n = (double)(IT2_N_OUT * net.rules);
    assert_true(lo < -0.01 * (1.0 - 10.0 / n) && hi > 0.01 * (1.0 - 10.0 / n));
    assert_true(fabs(sum / n) < 5 * 0.01 / sqrt(3.0 * n));
    assert_true(net.rates.w == 0.5f && net.rates.centre == 0.2f);
    assert_true(net.rates.sigma == 0.1f && net.rates.sigma_min == 0.05f);
    assert_int_equal(net.refused, 0);
}

static void test_same_seed_gives_identical_parameters(void **state)
{
    static struct fnn_params first;
    init(42u);
    first = net.p;
    init(42u);
    assert_memory_equal(&first, &net.p, sizeof first);
    init(43u);
    assert_memory_not_equal(&first.w, &net.p.w, sizeof first.w);
}

static void test_firing_is_the_product_of_the_rule_sets(void **state)
{
    struct it2_rng rng;
    float x[IT2_N_IN];
    double sum = 0.0;
    it2_rng_seed(&rng, 3u);
    init(3u);
    random_x(&rng, x);
    assert_int_equal(fnn_fire(&net, x), IT2_OK);
    for (size_t r = 0; r < net.rules; r++) {
        double f = 1.0;
        for (size_t i = 0; i < IT2_N_IN; i++) {
            const struct fnn_set *s =
                &net.p.sets[i][net_fd_rule_set(r, net.sets, DIAGONAL, i)];
            float g = it2_gauss(s->c, s->sigma, x[i]);
            f *= g < FNN_GRADE_MIN ? 0.0f : g;
        }
        /* three float products (< 1.8e-7 relative), subnormals absolute */
        assert_true(fabs(net.fire[r] - f) <= 2e-7 * f + FLT_MIN);
        sum += f;
    }
    assert_true(fabs(net.fire_sum - sum) <= 1e-5 * sum);
}

static void test_grades_below_the_cut_count_as_zero(void **state)
{
    /* set 0 of input 0 (centre c, sigma s): x 7 sigma away grades 2e-11 */
    float x[IT2_N_IN] = {0.0f, 0.5f, 0.5f, 0.0f}, q[IT2_N_OUT];
    init(3u);
    const struct fnn_set *s = &net.p.sets[0][0];
    x[0] = s->c + 7.0f * s->sigma;
    assert_true(it2_gauss(s->c, s->sigma, x[0]) > 0.0f);
    assert_int_equal(fnn_forward(&net, x, q), IT2_OK);
    assert_true(net.grade[0] == 0.0f);
    x[0] = s->c + 6.0f * s->sigma; /* 1.5e-8: kept */
    assert_int_equal(fnn_forward(&net, x, q), IT2_OK);
    assert_true(net.grade[0] == it2_gauss(s->c, s->sigma, x[0]));
}

static void test_q_is_the_firing_weighted_average_of_the_weights(void **state)
{
    struct it2_rng rng;
    it2_rng_seed(&rng, 4u);
    for (int c = 0; c < 6; c++) {
        float x[IT2_N_IN], q[IT2_N_OUT];
        init(4u + (uint32_t)c);
        randomise(&rng);
        random_x(&rng, x);
        assert_int_equal(fnn_forward(&net, x, q), IT2_OK);
        for (unsigned k = 0; k < IT2_N_OUT; k++) {
            struct net_fd_fuzzy ctx = ctx_at(x);
            pack(k, &grad);
            assert_true(fabs(q[k] - net_fd_fnn_q(theta, &ctx, NULL)) < 2e-6);
        }
    }
}

/* Gradient tolerance as for the IT2FNN (test_it2fnn.c): K u times the
 * size of the terms summed, max|w| L for a set component (L = |x - c| /
 * sigma^2 or (x - c)^2 / sigma^3), 1 for a weight, plus the largest
 * component of the group. Measured worst over 60 cases in each
 * configuration of mk/net.mk: 3.9 u (6 sets), 4.2 u (3 sets), 2.2 u
 * (diagonal). */
#define GRAD_K 32.0
#define U32 (FLT_EPSILON / 2)
#define FIRE_MIN 1e-3f /* below: far from every rule, skipped (see IT2FNN) */

static double term_scale(size_t n, const float x[IT2_N_IN], unsigned k)
{
    if (n >= N_SET_PARAMS)
        return 1.0;
    const struct fnn_set *s = &net.p.sets[n / 2 / net.sets][n / 2 % net.sets];
    double dx = fabs(x[n / 2 / net.sets] - s->c), sg = s->sigma, w = 0.0;
    for (size_t r = 0; r < net.rules; r++)
        w = fmax(w, fabs(net.p.w[k][r]));
    return w * (n % 2 ? dx * dx / (sg * sg * sg) : dx / (sg * sg));
}

/* Check the gradient of output k at x; 0 when the case is skipped. */
static int check_gradient(unsigned k, const float x[IT2_N_IN])
{
    struct net_fd_fuzzy ctx = ctx_at(x);
    double max_s = 0.0, max_w = 0.0;
    float q, fire = 0.0f;

    assert_int_equal(fnn_gradient(&net, x, k, &q, &grad), IT2_OK);
    assert_true(q == q_of(x, k));
    for (size_t r = 0; r < net.rules; r++)
        fire = fmaxf(fire, net.fire[r]);
    if (fire < FIRE_MIN)
        return 0;
    pack(k, &grad);
    for (size_t i = 0; i < N_PARAMS; i++) {
        /* smooth everywhere: no switch points in a type-1 network */
        assert_true(net_fd_central(net_fd_fnn_q, &ctx, theta, i, 1e-6, &fd[i]));
        if (i < N_SET_PARAMS)
            max_s = fmax(max_s, fabs(fd[i]));
        else
            max_w = fmax(max_w, fabs(fd[i]));
    }
    assert_true(max_s > 0.0 && max_w > 0.0);
    for (size_t i = 0; i < N_PARAMS; i++) {
        double group = i < N_SET_PARAMS ? max_s : max_w;
        assert_true(fabs(gtheta[i] - fd[i]) <=
                    GRAD_K * U32 * (term_scale(i, x, k) + group));
    }
    return 1;
}

static void test_gradient_matches_central_differences_in_double(void **state)
{
    struct it2_rng rng;
    int cases = 0;
    it2_rng_seed(&rng, 5u);
    for (int c = 0; cases < 4 && c < 40; c++) {
        float x[IT2_N_IN];
        init(50u + (uint32_t)c);
        if (c % 2)
            randomise(&rng);
        random_x(&rng, x);
        cases += check_gradient((unsigned)c % IT2_N_OUT, x);
    }
    assert_int_equal(cases, 4); /* the check is not vacuous */
}


static void test_update_reduces_the_squared_error_at_that_input(void **state)
{
    struct it2_model m = model_of_net();
    struct it2_rng rng;
    it2_rng_seed(&rng, 6u);
    for (int c = 0; c < 20; c++) {
        float x[IT2_N_IN];
        unsigned a = (unsigned)c % IT2_N_OUT;
        init(60u + (uint32_t)c);
        random_x(&rng, x);
        assert_true(update_reduces_error(&m, x, a, q_of(x, a) + it2_rng_range(&rng, -0.5f, 0.5f)));
    }
}

/* Scale the rates so that the first-order change of Q_a at x is half the
 * error: a step that size must reduce the error, for any parameters. */
static void rates_for_half_step(const float x[IT2_N_IN], unsigned a)
{
    double gw = 0.0, gc = 0.0, gs = 0.0;
    float q;
    assert_int_equal(fnn_gradient(&net, x, a, &q, &grad), IT2_OK);
    for (size_t r = 0; r < net.rules; r++)
        gw += (double)grad.w[r] * grad.w[r];
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < net.sets; j++) {
            gc += (double)grad.sets[i][j].c * grad.sets[i][j].c;
            gs += (double)grad.sets[i][j].sigma * grad.sets[i][j].sigma;
        }
    }
    double scale = 0.5 / (net.rates.w * gw + net.rates.centre * gc +
                          net.rates.sigma * gs);
    net.rates.w *= (float)scale;
    net.rates.centre *= (float)scale;
    net.rates.sigma *= (float)scale;
}

/* The spec's rates can overshoot with weights of order 1 (docs/model.md);
 * a step in the linear regime must still go downhill everywhere. */
static void test_update_in_the_linear_regime_reduces_the_error_anywhere(
    void **state)
{
    struct it2_model m = model_of_net();
    struct it2_rng rng;
    it2_rng_seed(&rng, 7u);
    for (int c = 0; c < 20; c++) {
        float x[IT2_N_IN];
        unsigned a = (unsigned)c % IT2_N_OUT;
        init(70u + (uint32_t)c);
        randomise(&rng);
        random_x(&rng, x);
        rates_for_half_step(x, a);
        assert_true(update_reduces_error(&m, x, a, q_of(x, a) + it2_rng_range(&rng, -0.5f, 0.5f)));
    }
}

static void test_update_step_is_eta_times_error_times_gradient(void **state)
{
    static struct fnn_params old;
    struct it2_rng rng;
    float x[IT2_N_IN], q, e;
    it2_rng_seed(&rng, 8u);
    init(8u);
    randomise(&rng);
    random_x(&rng, x);
    old = net.p;
    assert_int_equal(fnn_gradient(&net, x, 1, &q, &grad), IT2_OK);
    assert_int_equal(fnn_update(&net, x, 1, q + 0.1f, &e), IT2_OK);
    for (unsigned k = 0; k < IT2_N_OUT; k++) {
        for (size_t r = 0; r < net.rules; r++) {
            float want = k == 1 ? old.w[k][r] + net.rates.w * e * grad.w[r] : old.w[k][r];
            assert_true(fabsf(net.p.w[k][r] - want) <= 1e-7f);
        }
    }
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < net.sets; j++) {
            float ec = net.rates.centre * e, es = net.rates.sigma * e;
            assert_true(fabsf(net.p.sets[i][j].c - (old.sets[i][j].c + ec * grad.sets[i][j].c)) <= 1e-7f);
            assert_true(fabsf(net.p.sets[i][j].sigma - (old.sets[i][j].sigma + es * grad.sets[i][j].sigma)) <= 1e-7f);
        }
    }
}

static void test_update_raises_sigma_to_the_floor(void **state)
{
    float x[IT2_N_IN] = {0.25f, 0.45f, 0.8f, -0.3f}, q, e;
    size_t bi = 0, bj = 0;
    init(9u);
    assert_int_equal(fnn_gradient(&net, x, 0, &q, &grad), IT2_OK);
    for (size_t i = 0; i < IT2_N_IN; i++)
        for (size_t j = 0; j < net.sets; j++)
            if (fabsf(grad.sets[i][j].sigma) > fabsf(grad.sets[bi][bj].sigma)) {
                bi = i;
                bj = j;
            }
    float d = grad.sets[bi][bj].sigma, err = d > 0.0f ? -1.0f : 1.0f;
    struct fnn_set *s = &net.p.sets[bi][bj];
    net.rates.sigma = 10.0f * s->sigma / fabsf(d);
    assert_true(s->sigma + net.rates.sigma * err * d < 0.0f);
    assert_int_equal(fnn_update(&net, x, 0, q + err, &e), IT2_OK);
    assert_true(s->sigma == IT2_SIGMA_FLOOR);
}

static void test_non_finite_target_is_refused_and_counted(void **state)
{
    init(10u);
    struct it2_model m = model_of_net();
    check_non_finite_targets_are_refused(&m, &net.refused);
}

static void test_step_too_large_is_refused_with_old_parameters(void **state)
{
    static struct fnn_params old;
    float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f}, e;
    init(11u);
    old = net.p;
    net.rates.centre = FLT_MAX;
    assert_int_equal(fnn_update(&net, x, 2, 1e3f, &e), IT2_E_RANGE);
    assert_true(isfinite(e));
    assert_memory_equal(&old, &net.p, sizeof old);
    assert_int_equal(net.refused, 1);
}

static void test_non_finite_input_is_refused_and_counted(void **state)
{
    const float x[IT2_N_IN] = {INFINITY, 0.5f, 0.9f, 0.3f};
    init(12u);
    struct it2_model m = model_of_net();
    check_non_finite_input_is_refused(&m, &net.refused, x);
}

static void test_input_outside_every_set_reports_no_firing(void **state)
{
    float x[IT2_N_IN] = {0.2f, -1e4f, 0.9f, 0.3f}, q[IT2_N_OUT], e;
    init(13u);
    assert_int_equal(fnn_forward(&net, x, q), IT2_E_NOFIRE);
    assert_int_equal(fnn_update(&net, x, 0, 0.1f, &e), IT2_E_NOFIRE);
    assert_int_equal(net.refused, 0);
}

static void test_output_index_out_of_range_is_invalid(void **state)
{
    float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f}, q, e;
    init(14u);
    assert_int_equal(fnn_gradient(&net, x, IT2_N_OUT, &q, &grad), IT2_E_INVAL);
    assert_int_equal(fnn_update(&net, x, IT2_N_OUT, 0.0f, &e), IT2_E_INVAL);
}

static void test_model_binding_calls_the_network(void **state)
{
    init(15u);
    struct it2_model m = model_of_net();
    check_binding(&m, algo, &net, &net.p, sizeof net.p, 4u, -0.5f);
}

/* A test of one size, or of each; the FNN-Q81 run is named apart. */
#define FNN_Q(f) cmocka_unit_test_setup(f, as_fnn_q)
#define FNN_Q81(f) { #f " (fnn-q81)", f, as_fnn_q81, NULL, NULL }
#define BOTH(f) FNN_Q(f), FNN_Q81(f)

int main(void)
{
    const struct CMUnitTest tests[] = {
        FNN_Q(test_init_sets_follow_the_spec),
        FNN_Q81(test_q81_sets_are_the_it2fnn_sets_with_a_crisp_centre),
        FNN_Q81(test_q81_has_the_it2fnn_rule_count),
        FNN_Q81(test_q81_leaves_the_storage_it_does_not_use_at_zero),
        FNN_Q(test_init_of_another_algorithm_is_invalid_and_changes_nothing),
        BOTH(test_init_weights_are_uniform_within_a_hundredth),
        BOTH(test_same_seed_gives_identical_parameters),
        BOTH(test_firing_is_the_product_of_the_rule_sets),
        BOTH(test_grades_below_the_cut_count_as_zero),
        BOTH(test_q_is_the_firing_weighted_average_of_the_weights),
        BOTH(test_gradient_matches_central_differences_in_double),
        BOTH(test_update_reduces_the_squared_error_at_that_input),
        BOTH(test_update_in_the_linear_regime_reduces_the_error_anywhere),
        BOTH(test_update_step_is_eta_times_error_times_gradient),
        BOTH(test_update_raises_sigma_to_the_floor),
        BOTH(test_non_finite_target_is_refused_and_counted),
        BOTH(test_step_too_large_is_refused_with_old_parameters),
        BOTH(test_non_finite_input_is_refused_and_counted),
        BOTH(test_input_outside_every_set_reports_no_firing),
        BOTH(test_output_index_out_of_range_is_invalid),
        BOTH(test_model_binding_calls_the_network),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
