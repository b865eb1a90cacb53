/* StreamQ(lambda), the 4-H-H-5 perceptron with LayerNorm trained by ObGD:
 * its pieces (LayerNorm, Welford, sparse initial weights), the gradient
 * its traces hold, how the traces decay and are cut, ObGD's bound on the
 * step, and the refusals every network has. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <float.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "net/it2_streamq.h"
#include "model_checks.h"

#define H IT2_STREAMQ_HIDDEN
#define GAMMA 0.9f

static struct it2_streamq net, before, probe;

static void init(uint32_t seed)
{
    struct it2_rng rng;
    it2_rng_seed(&rng, seed);
    it2_streamq_init(&net, &rng);
}

static void random_x(struct it2_rng *rng, float x[IT2_N_IN])
{
    for (size_t i = 0; i < IT2_N_IN - 1; i++)
        x[i] = it2_rng_uniform(rng);
    x[IT2_N_IN - 1] = it2_rng_range(rng, -1.0f, 1.0f);
}

static struct it2_transition transition(const float *x, unsigned a, float r, float next)
{
    struct it2_transition t = {x, a, r, GAMMA, next, 0, 0};
    return t;
}

static int step(const float *x, unsigned a, float r, float next, float *delta)
{
    const struct it2_transition t = transition(x, a, r, next);
    return it2_streamq_update(&net, &t, delta);
}

/* Some steps on random transitions, so that statistics, weights and
 * traces are those of a network in use, not its initial ones. */
static void warm_up(int n, uint32_t seed)
{
    struct it2_rng rng;
    float x[IT2_N_IN], e;
    it2_rng_seed(&rng, seed);
    for (int i = 0; i < n; i++) {
        random_x(&rng, x);
        assert_int_equal(step(x, (unsigned)i % IT2_N_OUT, it2_rng_range(&rng, -0.3f, 0.3f),
                              0.0f, &e), IT2_OK);
    }
}

static float q_of(const struct it2_streamq *n, const float x[IT2_N_IN], unsigned a)
{
    float q[IT2_N_OUT];
    assert_int_equal(it2_streamq_forward(n, x, q), IT2_OK);
    return q[a];
}

#define N_W (sizeof(struct it2_streamq_layers) / sizeof(float))

static float *flat(struct it2_streamq_layers *l)
{
    return &l->w1[0][0];
}

/* ---- the pieces ----------------------------------------------------- */

static void test_layer_norm_output_has_mean_0_and_variance_1(void **state)
{
    struct it2_rng rng;
    float u[H], y[H];
    it2_rng_seed(&rng, 3u);
    for (int trial = 0; trial < 20; trial++) {
        for (size_t i = 0; i < H; i++)
            u[i] = it2_rng_range(&rng, -5.0f, 5.0f) + 2.0f;
        double su = 0.0, su2 = 0.0;
        for (size_t i = 0; i < H; i++)
            su += u[i];
        for (size_t i = 0; i < H; i++)
            su2 += (u[i] - su / H) * (u[i] - su / H);
        float s = it2_streamq_layer_norm(u, y, H);
        double m = 0.0, v = 0.0;
        for (size_t i = 0; i < H; i++)
            m += y[i];
        m /= H;
        for (size_t i = 0; i < H; i++)
            v += (y[i] - m) * (y[i] - m);
        v /= H;
        assert_true(fabs(m) < 1e-6);
        /* var / (var + eps): 1 within eps over the variance */
        assert_true(fabs(v - 1.0) < 1e-5);
        assert_true(fabs(s - 1.0 / sqrt(su2 / H + IT2_STREAMQ_LN_EPS)) < 1e-5 * s);
    }
}

static void test_welford_gives_the_direct_mean_and_sample_variance(void **state)
{
    struct it2_rng rng;
    float v[200], mean = 0.0f, m2 = 0.0f;
    it2_rng_seed(&rng, 5u);
    for (int n = 0; n < 200; n++) {
        v[n] = it2_rng_range(&rng, -1.0f, 3.0f);
        it2_streamq_welford((float)(n + 1), &mean, &m2, v[n]);
    }
    double sum = 0.0, ss = 0.0;
    for (int n = 0; n < 200; n++)
        sum += v[n];
    for (int n = 0; n < 200; n++)
        ss += (v[n] - sum / 200) * (v[n] - sum / 200);
    assert_true(fabs(mean - sum / 200) < 1e-5);
    assert_true(fabs(it2_streamq_variance(200.0f, m2) - ss / 199) < 1e-5);
}

static void test_variance_is_1_below_two_samples(void **state)
{
    float mean = 0.0f, m2 = 0.0f;
    assert_float_equal(it2_streamq_variance(0.0f, m2), 1.0f, 0.0f);
    it2_streamq_welford(1.0f, &mean, &m2, 0.7f);
    assert_float_equal(mean, 0.7f, 0.0f);
    assert_float_equal(it2_streamq_variance(1.0f, m2), 1.0f, 0.0f);
}

/* Zeros in each of nout rows of nin weights; each must be `zeros`, the
 * others within +-1/sqrt(nin). */
static void check_sparse_rows(const float *w, unsigned nout, unsigned nin, unsigned zeros)
{
    const double bound = 1.0 / sqrt(nin);
    for (unsigned j = 0; j < nout; j++) {
        unsigned z = 0;
        for (unsigned i = 0; i < nin; i++) {
            float v = w[(size_t)j * nin + i];
            z += v == 0.0f;
            assert_true(fabs(v) <= bound);
        }
        assert_int_equal(z, zeros);
    }
}

static void test_sparse_init_zeroes_nine_tenths_of_each_units_inputs_but_one(void **state)
{
    init(1u);
    /* ceil(0.9 * 4) = 4 inputs would leave a unit constant: 3 */
    check_sparse_rows(&net.p.w.w1[0][0], H, IT2_N_IN, IT2_N_IN - 1);
    /* ceil(0.9 * 13) = 12 */
    check_sparse_rows(&net.p.w.w2[0][0], H, H, (9u * H + 9u) / 10u);
    check_sparse_rows(&net.p.w.w3[0][0], IT2_N_OUT, H, (9u * H + 9u) / 10u);
    for (size_t j = 0; j < H; j++)
        assert_true(net.p.w.b1[j] == 0.0f && net.p.w.b2[j] == 0.0f);
    for (size_t k = 0; k < IT2_N_OUT; k++)
        assert_true(net.p.w.b3[k] == 0.0f);
}

static void test_sparse_init_spreads_the_kept_inputs_over_all_of_them(void **state)
{
    unsigned kept[IT2_N_IN] = {0};
    for (uint32_t seed = 1; seed <= 20; seed++) {
        init(seed);
        for (size_t j = 0; j < H; j++)
            for (size_t i = 0; i < IT2_N_IN; i++)
                kept[i] += net.p.w.w1[j][i] != 0.0f;
    }
    /* 260 kept weights over 4 inputs: each input about 65 times */
    for (size_t i = 0; i < IT2_N_IN; i++)
        assert_true(kept[i] > 40u && kept[i] < 90u);
}

/* ---- the input and reward normalisers -------------------------------- */

static void test_input_statistics_are_the_mean_and_variance_of_the_states_learned_from(void **state)
{
    struct it2_rng rng;
    float xs[100][IT2_N_IN], e;
    init(2u);
    it2_rng_seed(&rng, 9u);
    for (int n = 0; n < 100; n++) {
        random_x(&rng, xs[n]);
        assert_int_equal(step(xs[n], 0, 0.0f, 0.0f, &e), IT2_OK);
    }
    assert_float_equal(net.p.x_count, 100.0f, 0.0f);
    for (size_t i = 0; i < IT2_N_IN; i++) {
        double sum = 0.0, ss = 0.0;
        for (int n = 0; n < 100; n++)
            sum += xs[n][i];
        for (int n = 0; n < 100; n++)
            ss += (xs[n][i] - sum / 100) * (xs[n][i] - sum / 100);
        assert_true(fabs(net.p.x_mean[i] - sum / 100) < 1e-5);
        assert_true(fabs(it2_streamq_variance(net.p.x_count, net.p.x_m2[i]) - ss / 99) < 1e-5);
        assert_true(fabs(net.x_inv_std[i] - 1.0 / sqrt(ss / 99 + 1e-8)) < 1e-4 * net.x_inv_std[i]);
    }
}

static void test_rewards_are_scaled_by_the_deviation_of_the_discounted_return(void **state)
{
    const float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f};
    const float r[3] = {0.3f, -0.1f, 0.2f};
    float e;
    init(4u);
    /* returns G = 0.3, 0.9 * 0.3 - 0.1 = 0.17, 0.9 * 0.17 + 0.2 = 0.353 */
    double g[3] = {0.3, 0.17, 0.353}, mean = (g[0] + g[1] + g[2]) / 3, ss = 0.0;
    for (int n = 0; n < 3; n++)
        ss += (g[n] - mean) * (g[n] - mean);
    for (int n = 0; n < 2; n++)
        assert_int_equal(step(x, 1, r[n], 0.0f, &e), IT2_OK);
    float q = q_of(&net, x, 1);
    /* the third step's statistics are those forward sees: x is the same */
    assert_int_equal(step(x, 1, r[2], 0.0f, &e), IT2_OK);
    double want = r[2] / sqrt(ss / 2 + 1e-8) - q;
    assert_true(fabs(e - want) < 1e-4 * fabs(want) + 1e-5);
}

/* ---- the gradient and the traces -------------------------------------- */

/* probe: the weights of `before` seen through the statistics of net (the
 * ones its last update folded in and stepped under). */
static void probe_before_with_the_statistics_of_net(void)
{
    probe = before;
    probe.p.x_count = net.p.x_count;
    memcpy(probe.p.x_mean, net.p.x_mean, sizeof probe.p.x_mean);
    memcpy(probe.p.x_m2, net.p.x_m2, sizeof probe.p.x_m2);
    it2_streamq_params_written(&probe);
}

static void test_a_first_update_traces_the_gradient_of_q_of_its_action(void **state)
{
    const float x[IT2_N_IN] = {0.3f, 0.6f, 0.8f, -0.4f};
    const unsigned a = 2;
    float e;
    init(6u);
    warm_up(30, 7u);
    memset(&net.z, 0, sizeof net.z);
    before = net;
    assert_int_equal(step(x, a, 0.1f, 0.0f, &e), IT2_OK);
    probe_before_with_the_statistics_of_net();
    float *w = flat(&probe.p.w), *z = flat(&net.z);
    size_t checked = 0;
    for (size_t i = 0; i < N_W; i++) {
        const float h = 1e-3f;
        float w0 = w[i];
        w[i] = w0 + h;
        float up = q_of(&probe, x, a);
        w[i] = w0 - h;
        float down = q_of(&probe, x, a);
        w[i] = w0;
        double fd = ((double)up - down) / (2.0 * h);
        assert_true(fabs(z[i] - fd) < 5e-3 + 1e-2 * fabs(fd));
        checked += z[i] != 0.0f;
    }
    assert_true(checked > N_W / 4); /* the gradient is not trivially zero */
}

static void test_traces_decay_by_gamma_lambda_then_add_the_new_gradient(void **state)
{
    const float x0[IT2_N_IN] = {0.3f, 0.6f, 0.8f, -0.4f}, x1[IT2_N_IN] = {0.7f, 0.2f, 0.4f, 0.5f};
    float e;
    init(8u);
    warm_up(20, 3u);
    assert_int_equal(step(x0, 1, 0.05f, 0.2f, &e), IT2_OK);
    before = net;
    /* the same second step from zero traces gives its gradient alone */
    probe = net;
    memset(&probe.z, 0, sizeof probe.z);
    const struct it2_transition t = transition(x1, 3, 0.02f, 0.1f);
    assert_int_equal(it2_streamq_update(&net, &t, &e), IT2_OK);
    assert_int_equal(it2_streamq_update(&probe, &t, &e), IT2_OK);
    const float *z0 = flat(&before.z), *z = flat(&net.z), *g = flat(&probe.z);
    size_t decayed = 0;
    for (size_t i = 0; i < N_W; i++) {
        float want = GAMMA * IT2_STREAMQ_LAMBDA * z0[i] + g[i];
        assert_true(fabsf(z[i] - want) <= 1e-6f * (1.0f + fabsf(want)));
        decayed += z0[i] != 0.0f;
    }
    assert_true(decayed > N_W / 4);
}

static int traces_are_zero(const struct it2_streamq *n)
{
    static const struct it2_streamq_layers zero;
    return !memcmp(&n->z, &zero, sizeof zero);
}

static void test_an_exploratory_action_clears_the_traces_after_its_step(void **state)
{
    const float x[IT2_N_IN] = {0.3f, 0.6f, 0.8f, -0.4f};
    float e;
    init(10u);
    warm_up(20, 5u);
    assert_false(traces_are_zero(&net));
    before = net;
    struct it2_transition t = transition(x, 4, 0.2f, 0.0f);
    t.explored = 1;
    assert_int_equal(it2_streamq_update(&net, &t, &e), IT2_OK);
    assert_true(traces_are_zero(&net));
    assert_memory_not_equal(&net.p.w, &before.p.w, sizeof net.p.w); /* it stepped */
}

static void test_an_episode_end_clears_the_traces_and_the_return(void **state)
{
    const float x[IT2_N_IN] = {0.3f, 0.6f, 0.8f, -0.4f};
    float e;
    init(11u);
    warm_up(20, 6u);
    assert_true(net.ret != 0.0f);
    struct it2_transition t = transition(x, 0, 0.3f, 0.0f);
    t.end = 1;
    assert_int_equal(it2_streamq_update(&net, &t, &e), IT2_OK);
    assert_true(traces_are_zero(&net));
    assert_float_equal(net.ret, 0.0f, 0.0f);
}

static void test_a_greedy_step_within_an_episode_keeps_its_traces(void **state)
{
    const float x[IT2_N_IN] = {0.3f, 0.6f, 0.8f, -0.4f};
    float e;
    init(12u);
    assert_int_equal(step(x, 0, 0.3f, 0.1f, &e), IT2_OK);
    assert_false(traces_are_zero(&net));
}

/* ---- ObGD ---------------------------------------------------------- */

/* One step on a sample whose target is fixed (next = 0) from a network in
 * use, traces and all: the TD error before (*e) and after (*after) it,
 * both under the statistics the step ran with, and the first-order change
 * a plain step of alpha = 1 along the same traces would have made,
 * relative to delta (z . g: above 1 it overshoots). */
static void step_on_one_sample(int n, struct it2_rng *rng, float *e, float *after, double *plain)
{
    float x[IT2_N_IN];
    init(100u + (uint32_t)n % 7u);
    warm_up(1 + n % 40, (uint32_t)n);
    random_x(rng, x);
    unsigned a = it2_rng_below(rng, IT2_N_OUT);
    /* rewards up to 100: targets far beyond the reward scale too */
    float r = it2_rng_range(rng, -1.0f, 1.0f) * (n % 3 == 0 ? 100.0f : 1.0f);
    const struct it2_transition t = transition(x, a, r, 0.0f);
    before = net;
    assert_int_equal(it2_streamq_update(&net, &t, e), IT2_OK);
    probe_before_with_the_statistics_of_net();
    *after = *e - (q_of(&net, x, a) - q_of(&probe, x, a));
    /* the gradient g: the same step from zero traces */
    struct it2_streamq g = before;
    float e0;
    memset(&g.z, 0, sizeof g.z);
    assert_int_equal(it2_streamq_update(&g, &t, &e0), IT2_OK);
    *plain = 0.0;
    for (size_t i = 0; i < N_W; i++)
        *plain += (double)flat(&net.z)[i] * flat(&g.z)[i];
}

#define OBGD_SAMPLES 3000

/* The paper's claim for ObGD: one step on a sample moves Q(s, a) towards
 * the sample's target, not past it. Over 3000 samples |delta| never grows;
 * a plain step along the same traces would have overshot on every one
 * (measured: all 3000). */
static void test_an_obgd_step_never_grows_the_td_error_of_its_sample(void **state)
{
    struct it2_rng rng;
    float e, after;
    double plain;
    int plain_overshoots = 0;
    it2_rng_seed(&rng, 21u);
    for (int n = 0; n < OBGD_SAMPLES; n++) {
        step_on_one_sample(n, &rng, &e, &after, &plain);
        assert_true(fabsf(after) <= fabsf(e));
        plain_overshoots += plain > 1.0;
    }
    assert_true(plain_overshoots > OBGD_SAMPLES / 20);
}

/* Nor, but in a few samples in a thousand, does it change the sign of the
 * TD error (measured: 1 of 3000; without the bound, 2976): ObGD bounds the
 * first-order change, which LayerNorm's curvature can outrun. */
static void test_an_obgd_step_rarely_flips_the_sign_of_the_td_error_of_its_sample(void **state)
{
    struct it2_rng rng;
    float e, after;
    double plain;
    int flips = 0;
    it2_rng_seed(&rng, 21u);
    for (int n = 0; n < OBGD_SAMPLES; n++) {
        step_on_one_sample(n, &rng, &e, &after, &plain);
        flips += e * after < 0.0f;
    }
    assert_true(flips <= OBGD_SAMPLES / 200);
}

static void test_an_obgd_step_moves_no_weight_by_more_than_one_over_kappa(void **state)
{
    const float x[IT2_N_IN] = {0.3f, 0.6f, 0.8f, -0.4f};
    float e;
    init(13u);
    warm_up(10, 2u);
    before = net;
    assert_int_equal(step(x, 1, 1e6f, 0.0f, &e), IT2_OK);
    const float *w0 = flat(&before.p.w), *w1 = flat(&net.p.w);
    float moved = 0.0f;
    for (size_t i = 0; i < N_W; i++)
        moved = fmaxf(moved, fabsf(w1[i] - w0[i]));
    assert_true(moved > 0.0f);
    assert_true(moved <= 1.0f / IT2_STREAMQ_KAPPA);
}

static void test_scale_rates_scales_the_step_size(void **state)
{
    struct it2_model m;
    init(1u);
    it2_streamq_model(&net, &m);
    m.scale_rates(m.net, 0.25f);
    assert_float_equal(net.alpha, 0.25f * IT2_STREAMQ_ALPHA, 0.0f);
}

/* ---- determinism and refusals ------------------------------------------- */

static void test_the_same_seed_gives_the_same_weights_and_steps(void **state)
{
    init(42u);
    warm_up(50, 8u);
    before = net;
    init(42u);
    warm_up(50, 8u);
    assert_memory_equal(&net.p, &before.p, sizeof net.p);
    assert_memory_equal(&net.z, &before.z, sizeof net.z);
}

static void test_different_seeds_give_different_weights(void **state)
{
    init(42u);
    before = net;
    init(43u);
    assert_memory_not_equal(&net.p.w, &before.p.w, sizeof net.p.w);
}

static void test_non_finite_targets_are_refused(void **state)
{
    struct it2_model m;
    init(1u);
    warm_up(10, 1u);
    it2_streamq_model(&net, &m);
    check_non_finite_targets_are_refused(&m, &net.refused);
}

static void test_non_finite_input_is_refused(void **state)
{
    struct it2_model m;
    const float x[IT2_N_IN] = {0.2f, NAN, 0.9f, 0.3f};
    init(1u);
    it2_streamq_model(&net, &m);
    check_non_finite_input_is_refused(&m, &net.refused, x);
}

static void test_a_refused_step_leaves_weights_statistics_and_traces_as_they_were(void **state)
{
    const float x[IT2_N_IN] = {0.3f, 0.6f, 0.8f, -0.4f};
    float e;
    init(14u);
    assert_int_equal(step(x, 0, 0.1f, 0.2f, &e), IT2_OK);
    assert_false(traces_are_zero(&net));
    before = net;
    assert_int_equal(step(x, 2, 0.1f, INFINITY, &e), IT2_E_RANGE);
    assert_memory_equal(&net.p, &before.p, sizeof net.p);
    assert_memory_equal(&net.z, &before.z, sizeof net.z);
    assert_float_equal(net.ret, before.ret, 0.0f);
    assert_int_equal(net.refused, before.refused + 1u);
}

static void test_a_step_whose_trace_norm_overflows_is_refused(void **state)
{
    const float x[IT2_N_IN] = {0.3f, 0.6f, 0.8f, -0.4f};
    float e;
    init(15u);
    float *z = flat(&net.z);
    for (size_t i = 0; i < N_W; i++)
        z[i] = 3e38f;
    before = net;
    assert_int_equal(step(x, 2, 0.1f, 0.0f, &e), IT2_E_RANGE);
    assert_memory_equal(&net.p, &before.p, sizeof net.p);
    assert_memory_equal(&net.z, &before.z, sizeof net.z);
}

/* Not model_checks' check_binding: StreamQ's TD error is taken with x
 * folded into its statistics and the reward scaled, so it is not the
 * target less the Q that forward gave before the step. */
static void test_binding_names_the_network_and_its_parameters(void **state)
{
    const float x[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f};
    struct it2_model m;
    float q[IT2_N_OUT], e;
    init(1u);
    warm_up(20, 1u);
    it2_streamq_model(&net, &m);
    assert_int_equal(m.algo, IT2_ALGO_STREAM_Q);
    assert_ptr_equal(m.net, &net);
    assert_ptr_equal(m.params, &net.p);
    assert_int_equal(m.params_size, sizeof net.p);
    assert_int_equal(m.forward(m.net, x, q), IT2_OK);
    assert_true(q[3] == q_of(&net, x, 3));
    const struct it2_transition t = transition(x, 3, 1.0f, 0.0f);
    assert_int_equal(m.update(m.net, &t, &e), IT2_OK);
    assert_true(e > 0.0f);
    assert_true(q_of(&net, x, 3) > q[3]);
    assert_non_null(m.params_written);
}

static void test_written_parameters_give_the_same_q_as_the_network_they_came_from(void **state)
{
    const float x[IT2_N_IN] = {0.1f, 0.9f, 0.4f, -0.7f};
    init(16u);
    warm_up(60, 4u);
    before = net;
    init(17u);
    memcpy(&net.p, &before.p, sizeof net.p);
    it2_streamq_params_written(&net);
    for (unsigned a = 0; a < IT2_N_OUT; a++)
        assert_true(q_of(&net, x, a) == q_of(&before, x, a));
    assert_true(traces_are_zero(&net));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layer_norm_output_has_mean_0_and_variance_1),
        cmocka_unit_test(test_welford_gives_the_direct_mean_and_sample_variance),
        cmocka_unit_test(test_variance_is_1_below_two_samples),
        cmocka_unit_test(test_sparse_init_zeroes_nine_tenths_of_each_units_inputs_but_one),
        cmocka_unit_test(test_sparse_init_spreads_the_kept_inputs_over_all_of_them),
        cmocka_unit_test(test_input_statistics_are_the_mean_and_variance_of_the_states_learned_from),
        cmocka_unit_test(test_rewards_are_scaled_by_the_deviation_of_the_discounted_return),
        cmocka_unit_test(test_a_first_update_traces_the_gradient_of_q_of_its_action),
        cmocka_unit_test(test_traces_decay_by_gamma_lambda_then_add_the_new_gradient),
        cmocka_unit_test(test_an_exploratory_action_clears_the_traces_after_its_step),
        cmocka_unit_test(test_an_episode_end_clears_the_traces_and_the_return),
        cmocka_unit_test(test_a_greedy_step_within_an_episode_keeps_its_traces),
        cmocka_unit_test(test_an_obgd_step_never_grows_the_td_error_of_its_sample),
        cmocka_unit_test(test_an_obgd_step_rarely_flips_the_sign_of_the_td_error_of_its_sample),
        cmocka_unit_test(test_an_obgd_step_moves_no_weight_by_more_than_one_over_kappa),
        cmocka_unit_test(test_scale_rates_scales_the_step_size),
        cmocka_unit_test(test_the_same_seed_gives_the_same_weights_and_steps),
        cmocka_unit_test(test_different_seeds_give_different_weights),
        cmocka_unit_test(test_non_finite_targets_are_refused),
        cmocka_unit_test(test_non_finite_input_is_refused),
        cmocka_unit_test(test_a_refused_step_leaves_weights_statistics_and_traces_as_they_were),
        cmocka_unit_test(test_a_step_whose_trace_norm_overflows_is_refused),
        cmocka_unit_test(test_binding_names_the_network_and_its_parameters),
        cmocka_unit_test(test_written_parameters_give_the_same_q_as_the_network_they_came_from),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
