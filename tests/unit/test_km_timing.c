/* Time of km_sort and km_interval on the robot's hot path: 81 rules, 5
 * outputs, firings of the spec's initial IT2 Gaussian sets along a smooth
 * input trajectory, consequents that drift a little per step so the kept
 * order is nearly sorted. Prints ns per call (no assertion on time: hosts
 * differ); asserts every result against the exact switch scan.
 * Run alone: build/host/tests/test_km_timing */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "km/km.h"
#include "support/km_brute.h"

#define T_RULES 81
#define T_OUT 5
#define T_STEPS 64   /* one period of the periodic trajectory */
#define T_ROUNDS 40  /* periods per timed run */
#define T_RUNS 25    /* timed runs; the fastest is reported */

struct t_step {
    float lo[T_RULES];
    float hi[T_RULES];
    float c[T_OUT][T_RULES];
    km_idx_t order[T_OUT][T_RULES]; /* after km_sort on this step */
};

static struct t_step t_steps[T_STEPS];

/* Spec layer 2: upper and lower grade of an uncertain-centre Gaussian. */
static void t_grade(float m1, float m2, float sg, float x, float *lo,
                    float *hi)
{
    float n1 = expf(-(x - m1) * (x - m1) / (2.0f * sg * sg));
    float n2 = expf(-(x - m2) * (x - m2) / (2.0f * sg * sg));

    *hi = x < m1 ? n1 : x > m2 ? n2 : 1.0f;
    *lo = x <= 0.5f * (m1 + m2) ? n2 : n1;
}

/* Firing of the 81 product rules at x, with the spec's initial sets. */
static void t_firing(const float x[4], float *lo, float *hi)
{
    static const float dist[3][3] = {
        { 0.00f, 0.08f, 0.12f }, { 0.30f, 0.40f, 0.15f },
        { 0.85f, 1.00f, 0.20f } };
    static const float goal[3][3] = {
        { -0.55f, -0.45f, 0.25f }, { -0.05f, 0.05f, 0.20f },
        { 0.45f, 0.55f, 0.25f } };
    float gl[4][3], gh[4][3];

    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 3; j++) {
            const float *s = i < 3 ? dist[j] : goal[j];
            t_grade(s[0], s[1], s[2], x[i], &gl[i][j], &gh[i][j]);
        }
    }
    for (int r = 0; r < T_RULES; r++) {
        int j[4] = { r / 27, r / 9 % 3, r / 3 % 3, r % 3 };
        lo[r] = hi[r] = 1.0f;
        for (int i = 0; i < 4; i++) {
            lo[r] *= gl[i][j[i]];
            hi[r] *= gh[i][j[i]];
        }
    }
}

/* A periodic trajectory, so the kept order stays nearly sorted across the
 * wrap from the last step to the first. */
static void t_build(void)
{
    struct km_brute_rng g;
    float base[T_OUT][T_RULES], phase[T_OUT][T_RULES];
    km_idx_t order[T_OUT][T_RULES];

    km_brute_seed(&g, 42);
    for (int k = 0; k < T_OUT; k++) {
        for (int r = 0; r < T_RULES; r++) {
            base[k][r] = (float)(0.02 * km_brute_unit(&g) - 0.01);
            phase[k][r] = (float)(6.283185307 * km_brute_unit(&g));
        }
        km_order_init(order[k], T_RULES);
    }
    for (int pass = 0; pass < 2; pass++) { /* the second pass starts warm */
        for (int s = 0; s < T_STEPS; s++) {
            struct t_step *t = &t_steps[s];
            float w = (float)(6.283185307 * s / T_STEPS);
            float x[4] = { 0.5f + 0.45f * sinf(w), 0.5f + 0.45f * cosf(2 * w),
                           0.5f + 0.45f * sinf(3 * w + 1.0f),
                           0.95f * sinf(w + 0.5f) };
            t_firing(x, t->lo, t->hi);
            for (int k = 0; k < T_OUT; k++) {
                for (int r = 0; r < T_RULES; r++) {
                    t->c[k][r] = base[k][r] + 5e-4f * sinf(w + phase[k][r]);
                }
                km_sort(t->c[k], order[k], T_RULES);
                memcpy(t->order[k], order[k], sizeof order[k]);
            }
        }
    }
}

static double t_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int t_setup(void **state)
{
    (void)state;
    t_build();
    return 0;
}

static void t_time_interval(enum km_algo algo, const char *name)
{
    double best = INFINITY;
    volatile float sink = 0.0f;

    for (int run = 0; run < T_RUNS; run++) {
        double t0 = t_now_ns();
        for (int round = 0; round < T_ROUNDS; round++) {
            for (int s = 0; s < T_STEPS; s++) {
                const struct t_step *t = &t_steps[s];
                for (int k = 0; k < T_OUT; k++) {
                    struct km_result r;
                    km_interval(algo, t->c[k], t->lo, t->hi, t->order[k],
                                T_RULES, &r);
                    sink += r.y_l;
                }
            }
        }
        double ns = (t_now_ns() - t0) / (T_ROUNDS * T_STEPS * T_OUT);
        best = ns < best ? ns : best;
    }
    (void)sink;
    printf("km_interval %-5s n=%d nearly sorted: %7.1f ns per call, "
           "%6.2f us per forward pass (%d outputs)\n",
           name, T_RULES, best, best * T_OUT / 1000.0, T_OUT);
}

static void t_check(enum km_algo algo)
{
    for (int s = 0; s < T_STEPS; s++) {
        const struct t_step *t = &t_steps[s];
        for (int k = 0; k < T_OUT; k++) {
            struct km_result r;
            double yl, yr;
            assert_int_equal(km_interval(algo, t->c[k], t->lo, t->hi,
                                         t->order[k], T_RULES, &r),
                             IT2_OK);
            assert_true(km_brute_scan(t->c[k], t->lo, t->hi, T_RULES, &yl,
                                      &yr) > 0);
            assert_true(km_brute_err(r.y_l, yl, t->c[k], T_RULES) <= 1e-5);
            assert_true(km_brute_err(r.y_r, yr, t->c[k], T_RULES) <= 1e-5);
        }
    }
}

static void km_on_network_steps_matches_the_scan_and_is_timed(void **state)
{
    (void)state;
    t_check(KM_ALGO_KM);
    t_time_interval(KM_ALGO_KM, "km");
}

static void ekm_on_network_steps_matches_the_scan_and_is_timed(void **state)
{
    (void)state;
    t_check(KM_ALGO_EKM);
    t_time_interval(KM_ALGO_EKM, "ekm");
}

static void eiasc_on_network_steps_matches_the_scan_and_is_timed(void **state)
{
    (void)state;
    t_check(KM_ALGO_EIASC);
    t_time_interval(KM_ALGO_EIASC, "eiasc");
}

/* Re-sorting the kept order step after step: sorted at every step, and
 * timed. */
static void sort_of_a_kept_order_sorts_and_is_timed(void **state)
{
    static km_idx_t order[T_OUT][T_RULES];
    double best = INFINITY;

    (void)state;
    for (int k = 0; k < T_OUT; k++) {
        memcpy(order[k], t_steps[T_STEPS - 1].order[k], sizeof order[k]);
    }
    for (int run = 0; run < T_RUNS; run++) {
        double t0 = t_now_ns();
        for (int round = 0; round < T_ROUNDS; round++) {
            for (int s = 0; s < T_STEPS; s++) {
                for (int k = 0; k < T_OUT; k++) {
                    km_sort(t_steps[s].c[k], order[k], T_RULES);
                }
            }
        }
        double ns = (t_now_ns() - t0) / (T_ROUNDS * T_STEPS * T_OUT);
        best = ns < best ? ns : best;
    }
    for (int k = 0; k < T_OUT; k++) {
        const float *c = t_steps[T_STEPS - 1].c[k];
        for (int r = 1; r < T_RULES; r++) {
            assert_true(c[order[k][r - 1]] <= c[order[k][r]]);
        }
    }
    printf("km_sort n=%d nearly sorted: %7.1f ns per call\n", T_RULES, best);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(km_on_network_steps_matches_the_scan_and_is_timed),
        cmocka_unit_test(ekm_on_network_steps_matches_the_scan_and_is_timed),
        cmocka_unit_test(eiasc_on_network_steps_matches_the_scan_and_is_timed),
        cmocka_unit_test(sort_of_a_kept_order_sorts_and_is_timed),
    };

    return cmocka_run_group_tests(tests, t_setup, NULL);
}
