/* The firmware's own float32 exp and tanh, and its PRNG. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "common/it2_math.h"
#include "common/it2_rng.h"

static double ulps(float got, double want)
{
    float w = (float)want;
    float next = nextafterf(w, INFINITY);
    double ulp = (double)next - (double)w;
    if (ulp == 0.0) {
        ulp = 1e-45;
    }
    return fabs((double)got - want) / ulp;
}

static void test_expf_within_2_ulp_over_the_normal_range(void **state)
{
    double worst = 0.0;
    for (int i = 0; i <= 200000; i++) {
        float x = -87.0f + 175.0f * (float)i / 200000.0f;
        double u = ulps(it2_expf(x), exp((double)x));
        if (u > worst) {
            worst = u;
        }
    }
    assert_true(worst <= 2.0);
}

static void test_expf_is_exact_at_zero_and_saturates(void **state)
{
    assert_true(it2_expf(0.0f) == 1.0f);
    assert_true(isinf(it2_expf(89.0f)));
    assert_true(it2_expf(-104.0f) == 0.0f);
    assert_true(isnan(it2_expf(NAN)));
    assert_true(it2_expf(-100.0f) > 0.0f); /* subnormal, not flushed */
}

static void test_tanhf_is_accurate_odd_and_saturating(void **state)
{
    for (int i = 0; i <= 20000; i++) {
        float x = -10.0f + 20.0f * (float)i / 20000.0f;
        double want = tanh((double)x);
        double err = fabs((double)it2_tanhf(x) - want);
        assert_true(err <= 3e-7 * fabs(want) + 1e-30);
        assert_true(it2_tanhf(-x) == -it2_tanhf(x));
    }
    assert_true(it2_tanhf(1e-6f) > 0.0f);
    assert_true(it2_tanhf(20.0f) == 1.0f);
}

static void test_sincosf_within_3e7_on_the_half_circle(void **state)
{
    (void)state;
    double worst = 0.0;
    for (int i = -10000; i <= 10000; i++) {
        float x = (float)(1.5707963267948966 * i / 10000.0), s, c;
        it2_sincosf(x, &s, &c);
        double es = fabs((double)s - sin((double)x)), ec = fabs((double)c - cos((double)x));
        worst = es > worst ? es : worst;
        worst = ec > worst ? ec : worst;
    }
    assert_true(worst < 3e-7);
    float s, c;
    it2_sincosf(0.0f, &s, &c);
    assert_true(s == 0.0f && c == 1.0f);
}

static void test_sqrtf_within_1_ulp_over_the_normal_floats(void **state)
{
    (void)state;
    /* 2^-126 to 2^127 in 200,000 geometric steps, plus the powers of 4 */
    for (int i = 0; i <= 200000; i++) {
        float x = (float)ldexp(1.0 + (i % 1000) / 1000.0, -126 + i * 253 / 200000);
        double want = sqrt((double)x), got = (double)it2_sqrtf(x);
        assert_true(fabs(got - want) <= ldexp(want, -23));
    }
    assert_true(it2_sqrtf(4.0f) == 2.0f && it2_sqrtf(0.25f) == 0.5f);
}

static void test_sqrtf_passes_zero_and_inf_through(void **state)
{
    (void)state;
    assert_true(it2_sqrtf(0.0f) == 0.0f);
    assert_true(it2_sqrtf(INFINITY) == INFINITY);
}

static void test_isfinite_rejects_nan_and_inf(void **state)
{
    assert_true(it2_isfinite(1.0f));
    assert_true(it2_isfinite(-3.4e38f));
    assert_false(it2_isfinite(NAN));
    assert_false(it2_isfinite(INFINITY));
    assert_false(it2_isfinite(-INFINITY));
}

static void test_rng_same_seed_same_sequence(void **state)
{
    struct it2_rng a, b;
    it2_rng_seed(&a, 42u);
    it2_rng_seed(&b, 42u);
    for (int i = 0; i < 1000; i++) {
        assert_int_equal(it2_rng_next(&a), it2_rng_next(&b));
    }
}

static void test_rng_different_seeds_differ(void **state)
{
    struct it2_rng a, b;
    it2_rng_seed(&a, 1u);
    it2_rng_seed(&b, 2u);
    int same = 0;
    for (int i = 0; i < 100; i++) {
        same += it2_rng_next(&a) == it2_rng_next(&b);
    }
    assert_true(same < 3);
}

static void test_rng_seed_zero_is_valid(void **state)
{
    struct it2_rng r;
    it2_rng_seed(&r, 0u);
    uint32_t or_all = 0;
    for (int i = 0; i < 16; i++) {
        or_all |= it2_rng_next(&r);
    }
    assert_true(or_all != 0u);
}

static void test_rng_uniform_in_unit_interval_with_mean_half(void **state)
{
    struct it2_rng r;
    it2_rng_seed(&r, 7u);
    double sum = 0.0;
    const int n = 100000;
    for (int i = 0; i < n; i++) {
        float u = it2_rng_uniform(&r);
        assert_true(u >= 0.0f && u < 1.0f);
        sum += u;
    }
    assert_true(fabs(sum / n - 0.5) < 0.005);
}

static void test_rng_below_covers_every_value_evenly(void **state)
{
    struct it2_rng r;
    it2_rng_seed(&r, 9u);
    int count[5] = {0};
    const int n = 50000;
    for (int i = 0; i < n; i++) {
        uint32_t v = it2_rng_below(&r, 5u);
        assert_true(v < 5u);
        count[v]++;
    }
    for (int k = 0; k < 5; k++) {
        assert_true(abs(count[k] - n / 5) < 400); /* ~4.5 sigma */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_expf_within_2_ulp_over_the_normal_range),
        cmocka_unit_test(test_expf_is_exact_at_zero_and_saturates),
        cmocka_unit_test(test_tanhf_is_accurate_odd_and_saturating),
        cmocka_unit_test(test_sincosf_within_3e7_on_the_half_circle),
        cmocka_unit_test(test_sqrtf_within_1_ulp_over_the_normal_floats),
        cmocka_unit_test(test_sqrtf_passes_zero_and_inf_through),
        cmocka_unit_test(test_isfinite_rejects_nan_and_inf),
        cmocka_unit_test(test_rng_same_seed_same_sequence),
        cmocka_unit_test(test_rng_different_seeds_differ),
        cmocka_unit_test(test_rng_seed_zero_is_valid),
        cmocka_unit_test(test_rng_uniform_in_unit_interval_with_mean_half),
        cmocka_unit_test(test_rng_below_covers_every_value_evenly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
