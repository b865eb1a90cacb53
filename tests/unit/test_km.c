/* km_interval: every algorithm against references computed in double from
 * the same float inputs (brute force over the 2^n vertices of the firing
 * box, or the exact n + 1 switch scan), never against another algorithm.
 * Each behaviour runs once per algorithm; the test name starts with it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "km/km.h"
#include "support/km_brute.h"

/* docs/km.md: |y - y_ref| <= KM_TOL * max(|y_ref|, max_i |c_i|). */
#define KM_TOL 1e-5

/* Random cases per randomised test (KM_TEST_CASES in the environment
 * overrides the count of the brute-force test); n is drawn in
 * 1..KM_RANDOM_MAX_N. */
#define KM_RANDOM_CASES 3000
#define KM_RANDOM_MAX_N 12

static const enum km_algo km_algos[] = { KM_ALGO_KM, KM_ALGO_EKM,
                                         KM_ALGO_EIASC };

static struct km_brute_case km_case;
static struct km_brute_case km_case2;

static enum km_algo km_algo_of(void **state)
{
    return *(const enum km_algo *)*state;
}

static void km_print_case(const struct km_brute_case *k)
{
    print_message("case n=%zu:", k->n);
    for (size_t i = 0; i < k->n; i++) {
        print_message(" (c=%.9g lo=%.9g hi=%.9g)", (double)k->c[i],
                      (double)k->lo[i], (double)k->hi[i]);
    }
    print_message("\n");
}

static struct km_result km_solve(enum km_algo algo,
                                 const struct km_brute_case *k)
{
    struct km_result r;
    int err = km_interval(algo, k->c, k->lo, k->hi, k->order, k->n, &r);

    if (err != IT2_OK) {
        km_print_case(k);
    }
    assert_int_equal(err, IT2_OK);
    return r;
}

/* Both ends within KM_TOL of the given reference. */
static void km_check_ends(const struct km_brute_case *k,
                          const struct km_result *r, double yl, double yr)
{
    double el = km_brute_err((double)r->y_l, yl, k->c, k->n);
    double er = km_brute_err((double)r->y_r, yr, k->c, k->n);

    if (!(el <= KM_TOL && er <= KM_TOL)) {
        km_print_case(k);
        print_message("got [%.9g, %.9g], want [%.17g, %.17g]\n",
                      (double)r->y_l, (double)r->y_r, yl, yr);
    }
    assert_true(el <= KM_TOL);
    assert_true(er <= KM_TOL);
}

/* Returns the larger relative error of the two ends. */
static double km_check_brute(enum km_algo algo, const struct km_brute_case *k)
{
    double yl, yr, el, er;
    struct km_result r = km_solve(algo, k);

    assert_true(km_brute_vertices(k->c, k->lo, k->hi, k->n, &yl, &yr) > 0);
    km_check_ends(k, &r, yl, yr);
    el = km_brute_err((double)r.y_l, yl, k->c, k->n);
    er = km_brute_err((double)r.y_r, yr, k->c, k->n);
    return el > er ? el : er;
}

static void km_random(struct km_brute_rng *g, enum km_brute_kind kind)
{
    size_t n = 1 + km_brute_below(g, KM_RANDOM_MAX_N);
    km_brute_random_case(g, n, kind, &km_case);
}

static void matches_brute_force_on_random_cases(void **state)
{
    struct km_brute_rng g;
    const char *env = getenv("KM_TEST_CASES");
    long cases = env ? atol(env) : KM_RANDOM_CASES;
    double worst = 0.0;

    km_brute_seed(&g, 1);
    for (long t = 0; t < cases; t++) {
        double e;
        km_random(&g, (enum km_brute_kind)(t % 5));
        e = km_check_brute(km_algo_of(state), &km_case);
        worst = e > worst ? e : worst;
    }
    printf("worst relative error %.3g over %ld cases\n", worst, cases);
}

static void switch_points_reproduce_both_ends(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 2);
    for (int t = 0; t < KM_RANDOM_CASES; t++) {
        double yl, yr, al, ar;
        struct km_result r;

        km_random(&g, (enum km_brute_kind)(t % 5));
        r = km_solve(km_algo_of(state), &km_case);
        assert_true(r.l <= km_case.n && r.r <= km_case.n);
        km_brute_vertices(km_case.c, km_case.lo, km_case.hi, km_case.n, &yl,
                          &yr);
        al = km_brute_left_at(km_case.c, km_case.lo, km_case.hi,
                              km_case.order, km_case.n, r.l);
        ar = km_brute_right_at(km_case.c, km_case.lo, km_case.hi,
                               km_case.order, km_case.n, r.r);
        assert_true(km_brute_err(al, yl, km_case.c, km_case.n) <= KM_TOL);
        assert_true(km_brute_err(ar, yr, km_case.c, km_case.n) <= KM_TOL);
    }
}

static void left_end_never_exceeds_right_end(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 3);
    for (int t = 0; t < KM_RANDOM_CASES; t++) {
        struct km_result r;
        km_random(&g, (enum km_brute_kind)(t % 5));
        r = km_solve(km_algo_of(state), &km_case);
        assert_true(r.y_l <= r.y_r);
    }
}

/* The same rules under a random relabelling give the same interval. */
static void result_does_not_depend_on_rule_numbering(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 4);
    for (int t = 0; t < 500; t++) {
        double yl, yr;
        struct km_result r;
        size_t n = 1 + km_brute_below(&g, KM_RANDOM_MAX_N);

        km_brute_random_case(&g, n, KM_BRUTE_MIXED, &km_case);
        km_brute_vertices(km_case.c, km_case.lo, km_case.hi, n, &yl, &yr);
        km_case2.n = n;
        for (size_t i = 0; i < n; i++) {
            km_case2.c[i] = km_case.c[n - 1 - i];
            km_case2.lo[i] = km_case.lo[n - 1 - i];
            km_case2.hi[i] = km_case.hi[n - 1 - i];
        }
        km_brute_order(km_case2.c, km_case2.order, n);
        r = km_solve(km_algo_of(state), &km_case2);
        km_check_ends(&km_case2, &r, yl, yr);
    }
}

static void handles_tied_consequents(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 5);
    for (int t = 0; t < 1000; t++) {
        km_random(&g, KM_BRUTE_TIES);
        km_check_brute(km_algo_of(state), &km_case);
    }
}

static void equal_bounds_give_the_weighted_average(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 6);
    for (int t = 0; t < 1000; t++) {
        double a = 0.0, b = 0.0;
        struct km_result r;

        km_random(&g, KM_BRUTE_TYPE1);
        for (size_t i = 0; i < km_case.n; i++) {
            a += (double)km_case.hi[i] * (double)km_case.c[i];
            b += (double)km_case.hi[i];
        }
        r = km_solve(km_algo_of(state), &km_case);
        km_check_ends(&km_case, &r, a / b, a / b);
    }
}

/* Rules with hi = 0 change nothing: same interval as without them. */
static void ignores_rules_that_never_fire(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 7);
    for (int t = 0; t < 1000; t++) {
        double yl, yr;
        struct km_result r;
        size_t n = 1 + km_brute_below(&g, 8), m = n;

        km_brute_random_case(&g, n, KM_BRUTE_MIXED, &km_case);
        km_brute_vertices(km_case.c, km_case.lo, km_case.hi, n, &yl, &yr);
        km_case2 = km_case;
        while (m < n + 4) {
            size_t at = km_brute_below(&g, m + 1);
            memmove(&km_case2.c[at + 1], &km_case2.c[at], (m - at) * 4);
            memmove(&km_case2.lo[at + 1], &km_case2.lo[at], (m - at) * 4);
            memmove(&km_case2.hi[at + 1], &km_case2.hi[at], (m - at) * 4);
            km_case2.c[at] = (float)(100.0 * (km_brute_unit(&g) - 0.5));
            km_case2.lo[at] = 0.0f;
            km_case2.hi[at] = 0.0f;
            m++;
        }
        km_case2.n = m;
        km_brute_order(km_case2.c, km_case2.order, m);
        r = km_solve(km_algo_of(state), &km_case2);
        km_check_ends(&km_case2, &r, yl, yr);
    }
}

static void keeps_precision_with_tiny_firings(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 8);
    for (int t = 0; t < 1000; t++) {
        km_random(&g, KM_BRUTE_TINY);
        km_check_brute(km_algo_of(state), &km_case);
    }
}

static void handles_every_lower_firing_zero(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 9);
    for (int t = 0; t < 1000; t++) {
        km_random(&g, KM_BRUTE_LO_ZERO);
        km_check_brute(km_algo_of(state), &km_case);
    }
}

/* Rules with tiny firings at low c and big upper firings above them: the
 * left end lives on the tiny ones, so walking there removes almost all of
 * the denominator. */
static void keeps_precision_when_the_denominator_collapses(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 10);
    for (int t = 0; t < 200; t++) {
        size_t n = 4 + km_brute_below(&g, 9), low = 1 + km_brute_below(&g, 3);
        km_case.n = n;
        for (size_t i = 0; i < n; i++) {
            double u = km_brute_unit(&g);
            if (i < low) {
                km_case.c[i] = (float)(-1.0 - u);
                km_case.hi[i] = (float)(1e-7 * (1.0 + u));
                km_case.lo[i] = km_case.hi[i] * 0.25f;
            } else if (i + low >= n) {
                km_case.c[i] = (float)(1.0 + u);
                km_case.hi[i] = (float)(1e-7 * (1.0 + u));
                km_case.lo[i] = km_case.hi[i] * 0.25f;
            } else {
                km_case.c[i] = (float)(u - 0.5);
                km_case.hi[i] = (float)(0.5 + u);
                km_case.lo[i] = 0.0f;
            }
        }
        km_brute_order(km_case.c, km_case.order, n);
        km_check_brute(km_algo_of(state), &km_case);
    }
}

static void equal_consequents_give_that_consequent(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 11);
    for (int t = 0; t < 500; t++) {
        float c0 = (float)(200.0 * km_brute_unit(&g) - 100.0);
        struct km_result r;

        km_random(&g, (enum km_brute_kind)(t % 5));
        for (size_t i = 0; i < km_case.n; i++) {
            km_case.c[i] = c0;
        }
        km_brute_order(km_case.c, km_case.order, km_case.n);
        r = km_solve(km_algo_of(state), &km_case);
        km_check_ends(&km_case, &r, (double)c0, (double)c0);
    }
}

static void single_rule_gives_its_consequent(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 12);
    for (int t = 0; t < 500; t++) {
        struct km_result r;
        km_brute_random_case(&g, 1, (enum km_brute_kind)(t % 5), &km_case);
        r = km_solve(km_algo_of(state), &km_case);
        km_check_ends(&km_case, &r, (double)km_case.c[0],
                      (double)km_case.c[0]);
        assert_true(r.l <= 1 && r.r <= 1);
    }
}

static void km_check_scan(enum km_algo algo, size_t n, uint64_t seed,
                          int cases)
{
    struct km_brute_rng g;
    double worst = 0.0;

    km_brute_seed(&g, seed);
    for (int t = 0; t < cases; t++) {
        double yl, yr, el, er;
        struct km_result r;

        km_brute_random_case(&g, n, (enum km_brute_kind)(t % 5), &km_case);
        r = km_solve(algo, &km_case);
        assert_true(km_brute_scan(km_case.c, km_case.lo, km_case.hi, n, &yl,
                                  &yr) > 0);
        km_check_ends(&km_case, &r, yl, yr);
        el = km_brute_err((double)r.y_l, yl, km_case.c, n);
        er = km_brute_err((double)r.y_r, yr, km_case.c, n);
        worst = el > worst ? el : worst;
        worst = er > worst ? er : worst;
    }
    printf("worst relative error %.3g over %d cases of %zu rules\n", worst,
           cases, n);
}

static void matches_the_switch_scan_at_81_rules(void **state)
{
    km_check_scan(km_algo_of(state), 81, 13, 300);
}

static void matches_the_switch_scan_at_max_rules(void **state)
{
    km_check_scan(km_algo_of(state), KM_MAX_RULES, 14, 10);
}

/* The caller's use: consequents drift, the order is kept and re-sorted. */
static void matches_brute_force_on_an_order_kept_between_calls(void **state)
{
    struct km_brute_rng g;
    km_idx_t order[KM_RANDOM_MAX_N];
    size_t n = KM_RANDOM_MAX_N;

    km_brute_seed(&g, 15);
    km_brute_random_case(&g, n, KM_BRUTE_MIXED, &km_case);
    km_order_init(order, n);
    for (int t = 0; t < 500; t++) {
        for (size_t i = 0; i < n; i++) {
            km_case.c[i] += (float)(0.2 * (km_brute_unit(&g) - 0.5));
        }
        km_sort(km_case.c, order, n);
        memcpy(km_case.order, order, sizeof order);
        km_check_brute(km_algo_of(state), &km_case);
    }
}

static void returns_nofire_when_no_upper_firing_is_positive(void **state)
{
    struct km_brute_rng g;

    km_brute_seed(&g, 16);
    for (size_t n = 1; n <= 20; n++) {
        struct km_result r;
        km_brute_random_case(&g, n, KM_BRUTE_MIXED, &km_case);
        memset(km_case.lo, 0, sizeof km_case.lo);
        memset(km_case.hi, 0, sizeof km_case.hi);
        assert_int_equal(km_interval(km_algo_of(state), km_case.c, km_case.lo,
                                     km_case.hi, km_case.order, n, &r),
                         IT2_E_NOFIRE);
    }
}

static void rejects_a_rule_count_out_of_range(void **state)
{
    struct km_result r;

    km_brute_random_case(&(struct km_brute_rng){ 17 }, 4, KM_BRUTE_MIXED,
                         &km_case);
    assert_int_equal(km_interval(km_algo_of(state), km_case.c, km_case.lo,
                                 km_case.hi, km_case.order, 0, &r),
                     IT2_E_INVAL);
    assert_int_equal(km_interval(km_algo_of(state), km_case.c, km_case.lo,
                                 km_case.hi, km_case.order, KM_MAX_RULES + 1,
                                 &r),
                     IT2_E_INVAL);
}

static void leaves_the_result_untouched_on_error(void **state)
{
    struct km_result r = { 1.5f, 2.5f, 3, 4 };

    km_brute_random_case(&(struct km_brute_rng){ 18 }, 4, KM_BRUTE_MIXED,
                         &km_case);
    memset(km_case.hi, 0, sizeof km_case.hi);
    memset(km_case.lo, 0, sizeof km_case.lo);
    assert_int_not_equal(km_interval(km_algo_of(state), km_case.c,
                                     km_case.lo, km_case.hi, km_case.order,
                                     4, &r),
                         IT2_OK);
    assert_true(r.y_l == 1.5f && r.y_r == 2.5f && r.l == 3 && r.r == 4);
}

/* Consequents a factor 3 apart are not clustered (km.c sums them as
 * they are), and 1e38 + 3e38 overflows. */
static void reports_range_when_the_sums_overflow(void **state)
{
    struct km_result r;
    float c[2] = { 1e38f, 3e38f }, lo[2] = { 1.0f, 1.0f },
          hi[2] = { 1.0f, 1.0f };
    km_idx_t order[2] = { 0, 1 };

    assert_int_equal(km_interval(km_algo_of(state), c, lo, hi, order, 2, &r),
                     IT2_E_RANGE);
}

/* Outside the contract (rule 1's lower firing above its upper) the two
 * ends come out far apart in the wrong order, and their mean would
 * overflow: refused, where it once returned -inf for both ends. */
static void refuses_an_overflowing_end_from_firings_lo_above_hi(void **state)
{
    struct km_result r = { 7.0f, 7.0f, 0, 0 };
    float c[2] = { -3e38f, 3e38f }, lo[2] = { 1e-6f, 0.1f },
          hi[2] = { 1e-6f, 0.0f };
    km_idx_t order[2] = { 0, 1 };

    assert_int_equal(km_interval(km_algo_of(state), c, lo, hi, order, 2, &r),
                     IT2_E_RANGE);
    assert_true(r.y_l == 7.0f && r.y_r == 7.0f);
}

/* Clustered consequents are summed relative to one of them: near the top
 * of float's range their sums need not overflow, and equal ones give
 * exactly their value. */
static void clustered_consequents_near_the_float_limit_do_not_overflow(void **state)
{
    struct km_result r;
    float c[3] = { 3e38f, 3e38f, 3.1e38f }, lo[3] = { 1.0f, 0.5f, 0.25f },
          hi[3] = { 1.0f, 1.0f, 1.0f };
    km_idx_t order[3] = { 0, 1, 2 };

    assert_int_equal(km_interval(km_algo_of(state), c, lo, hi, order, 2, &r),
                     IT2_OK);
    assert_true(r.y_l == 3e38f && r.y_r == 3e38f);
    assert_int_equal(km_interval(km_algo_of(state), c, lo, hi, order, 3, &r),
                     IT2_OK);
    assert_true(r.y_l >= 3e38f && r.y_l < r.y_r && r.y_r <= 3.1e38f);
}

/* Consequents clustered at centre +- spread: the error bound relative to
 * the spread, docs/km.md "Clustered consequents". */
struct km_cluster {
    double centre, spread;
};

static const struct km_cluster km_clusters[] = {
    { 5.0, 3e-4 },    { -5.0, 3e-4 }, { 1000.0, 1e-2 }, { 0.1, 1e-6 },
    { -70.0, 0.5 },   { 3e-3, 2e-7 }, { 4.0, 3e-4 },    { 1e30, 1e25 },
    { 1.0, 0.1 },     { -2.0, 0.25 },
};

/* |y - y_ref| <= max(1e-5, 4 n FLT_EPSILON) (c_max - c_min)
 *                + FLT_EPSILON |y_ref|: the error of sums of terms of the
 * size of the spread, and the rounding of the final shift back. */
static double km_cluster_err(double y, double ref, double bound_scale, size_t n)
{
    double tol = 4.0 * (double)n * (double)FLT_EPSILON;
    double bound = (tol > KM_TOL ? tol : KM_TOL) * bound_scale +
                   (double)FLT_EPSILON * fabs(ref);
    return fabs(y - ref) / bound;
}

/* |y - ref| less the rounding of ref to float (half its spacing), for the
 * report: with a spread of a few floats, that rounding is most of it. */
static double km_beyond_rounding(double y, double ref)
{
    int e;
    double half;

    (void)frexp(ref, &e);
    half = ldexp(1.0, e - 25);
    return fmax(0.0, fabs(y - ref) - half);
}

static void clustered_consequents_keep_the_width_within_the_bound(void **state)
{
    /* From two rules: one has no spread, and is not shifted
     * (single_rule_gives_its_consequent). */
    static const size_t sizes[] = { 2, 3, 5, 8, 12, 81, 128, 1024 };
    struct km_brute_rng g;
    enum km_algo algo = km_algo_of(state);
    double worst = 0.0, worst_spread = 0.0;

    km_brute_seed(&g, 31);
    for (size_t ci = 0; ci < sizeof km_clusters / sizeof km_clusters[0]; ci++) {
        for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
            size_t n = sizes[si];
            int cases = n > 128 ? 4 : n > 12 ? 20 : 100;
            if (n > KM_MAX_RULES) {
                continue; /* a build for fewer rules (the MCU's) */
            }
            for (int t = 0; t < cases; t++) {
                double yl, yr, w, el, er, cmin = INFINITY, cmax = -INFINITY;
                struct km_result r;

                km_brute_random_case(&g, n, (enum km_brute_kind)(t % 5), &km_case);
                for (size_t i = 0; i < n; i++) {
                    double u = 2.0 * km_brute_unit(&g) - 1.0;
                    km_case.c[i] = (float)(km_clusters[ci].centre + km_clusters[ci].spread * u);
                    cmin = fmin(cmin, (double)km_case.c[i]);
                    cmax = fmax(cmax, (double)km_case.c[i]);
                }
                km_brute_order(km_case.c, km_case.order, n);
                r = km_solve(algo, &km_case);
                if (n <= KM_BRUTE_MAX_N) {
                    assert_true(km_brute_vertices(km_case.c, km_case.lo, km_case.hi, n, &yl,
                                                  &yr) > 0);
                } else {
                    assert_true(km_brute_scan(km_case.c, km_case.lo, km_case.hi, n, &yl,
                                              &yr) > 0);
                }
                w = cmax - cmin;
                el = km_cluster_err((double)r.y_l, yl, w, n);
                er = km_cluster_err((double)r.y_r, yr, w, n);
                if (!(el <= 1.0 && er <= 1.0)) {
                    km_print_case(&km_case);
                    print_message("centre %g spread %g n %zu: got [%.9g, %.9g], want "
                                  "[%.17g, %.17g], %.3g and %.3g of the bound\n",
                                  km_clusters[ci].centre, km_clusters[ci].spread, n,
                                  (double)r.y_l, (double)r.y_r, yl, yr, el, er);
                }
                assert_true(el <= 1.0);
                assert_true(er <= 1.0);
                assert_true(r.y_l <= r.y_r);
                worst = fmax(worst, fmax(el, er));
                if (w > 0.0) {
                    worst_spread = fmax(worst_spread,
                                        fmax(km_beyond_rounding((double)r.y_l, yl),
                                             km_beyond_rounding((double)r.y_r, yr)) / w);
                }
            }
        }
    }
    printf("clustered: worst error %.3g of the bound; beyond the rounding to float, %.3g of the spread\n", worst,
           worst_spread);
}

/* km_interval_fired and km_interval_dotted are km_interval bit for bit on
 * clustered consequents too (their shifted path), rows scaled as in
 * dotted_rows_are_km_interval_bit_for_bit. */
static void fired_and_dotted_are_km_interval_bit_for_bit_when_clustered(void **state);

static void reports_range_for_a_nan_input(void **state)
{
    struct km_result r;
    float c[2] = { 1.0f, 2.0f }, lo[2] = { NAN, 0.5f },
          hi[2] = { 1.0f, 1.0f };
    km_idx_t order[2] = { 0, 1 };

    assert_int_equal(km_interval(km_algo_of(state), c, lo, hi, order, 2, &r),
                     IT2_E_RANGE);
}

static void rejects_an_unknown_algorithm(void **state)
{
    struct km_result r;

    (void)state;
    km_brute_random_case(&(struct km_brute_rng){ 19 }, 4, KM_BRUTE_MIXED,
                         &km_case);
    assert_int_equal(km_interval((enum km_algo)3, km_case.c, km_case.lo,
                                 km_case.hi, km_case.order, 4, &r),
                     IT2_E_INVAL);
}

/* km_interval_fired with the firing sums of km_firing_sums is km_interval
 * bit for bit: return code, both ends' bit patterns, both switch points;
 * on every kind of random case and on the error cases (NaN, no firing). */
static void fired_is_km_interval_bit_for_bit(void **state)
{
    struct km_brute_rng g;
    enum km_algo algo = km_algo_of(state);

    km_brute_seed(&g, 23);
    for (int t = 0; t < KM_RANDOM_CASES + 2; t++) {
        struct km_firing f;
        struct km_result a, b;
        int ea, eb;

        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        km_random(&g, (enum km_brute_kind)(t % 5));
        if (t == KM_RANDOM_CASES) {
            km_case.lo[0] = NAN;
        } else if (t == KM_RANDOM_CASES + 1) {
            for (size_t i = 0; i < km_case.n; i++) {
                km_case.lo[i] = km_case.hi[i] = 0.0f;
            }
        }
        km_firing_sums(km_case.lo, km_case.hi, km_case.n, &f);
        ea = km_interval(algo, km_case.c, km_case.lo, km_case.hi,
                         km_case.order, km_case.n, &a);
        eb = km_interval_fired(algo, km_case.c, km_case.lo, km_case.hi,
                               km_case.order, km_case.n, &f, &b);
        assert_int_equal(ea, eb);
        assert_memory_equal(&a, &b, sizeof a);
    }
}

/* Rows of consequents that km_firing_dots sums at once: more than one
 * block of five and a remainder, each row a positive multiple of the
 * case's c, so the case's order sorts every row. */
#define KM_DOT_TEST_ROWS 7
static const float km_dot_scale[KM_DOT_TEST_ROWS] = { 1.0f, 0.5f, 2.0f, 3.25f, 1e-3f, 7.0f, 0.9f };
static float km_dot_rows[KM_DOT_TEST_ROWS][KM_MAX_RULES];

/* km_interval_dotted with each row's sum from km_firing_dots is
 * km_interval bit for bit, row by row, on every kind of random case. */
static void dotted_rows_are_km_interval_bit_for_bit(void **state)
{
    struct km_brute_rng g;
    enum km_algo algo = km_algo_of(state);

    km_brute_seed(&g, 29);
    for (int t = 0; t < KM_RANDOM_CASES; t++) {
        struct km_firing f;
        float slc[KM_DOT_TEST_ROWS];

        km_random(&g, (enum km_brute_kind)(t % 5));
        for (size_t j = 0; j < KM_DOT_TEST_ROWS; j++) {
            for (size_t i = 0; i < km_case.n; i++) {
                km_dot_rows[j][i] = km_dot_scale[j] * km_case.c[i];
            }
        }
        km_firing_sums(km_case.lo, km_case.hi, km_case.n, &f);
        km_firing_dots(km_dot_rows[0], KM_MAX_RULES, KM_DOT_TEST_ROWS, km_case.lo, km_case.n,
                       slc);
        for (size_t j = 0; j < KM_DOT_TEST_ROWS; j++) {
            struct km_result a, b;
            memset(&a, 0, sizeof a);
            memset(&b, 0, sizeof b);
            int ea = km_interval(algo, km_dot_rows[j], km_case.lo, km_case.hi, km_case.order,
                                 km_case.n, &a);
            int eb = km_interval_dotted(algo, km_dot_rows[j], km_case.lo, km_case.hi,
                                        km_case.order, km_case.n, &f, slc[j], &b);
            assert_int_equal(ea, eb);
            assert_memory_equal(&a, &b, sizeof a);
        }
    }
}

static void fired_and_dotted_are_km_interval_bit_for_bit_when_clustered(void **state)
{
    struct km_brute_rng g;
    enum km_algo algo = km_algo_of(state);

    km_brute_seed(&g, 37);
    for (int t = 0; t < 1000; t++) {
        const struct km_cluster *cl = &km_clusters[(size_t)t % (sizeof km_clusters /
                                                                sizeof km_clusters[0])];
        struct km_firing f;
        float slc[KM_DOT_TEST_ROWS];

        km_random(&g, (enum km_brute_kind)(t % 5));
        for (size_t i = 0; i < km_case.n; i++) {
            km_case.c[i] = (float)(cl->centre + cl->spread * (2.0 * km_brute_unit(&g) - 1.0));
        }
        km_brute_order(km_case.c, km_case.order, km_case.n);
        for (size_t j = 0; j < KM_DOT_TEST_ROWS; j++) {
            for (size_t i = 0; i < km_case.n; i++) {
                km_dot_rows[j][i] = km_dot_scale[j] * km_case.c[i];
            }
        }
        km_firing_sums(km_case.lo, km_case.hi, km_case.n, &f);
        km_firing_dots(km_dot_rows[0], KM_MAX_RULES, KM_DOT_TEST_ROWS, km_case.lo, km_case.n,
                       slc);
        for (size_t j = 0; j < KM_DOT_TEST_ROWS; j++) {
            struct km_result a, b, d;
            int ea, eb, ed;
            memset(&a, 0, sizeof a);
            memset(&b, 0, sizeof b);
            memset(&d, 0, sizeof d);
            ea = km_interval(algo, km_dot_rows[j], km_case.lo, km_case.hi, km_case.order,
                             km_case.n, &a);
            eb = km_interval_fired(algo, km_dot_rows[j], km_case.lo, km_case.hi, km_case.order,
                                   km_case.n, &f, &b);
            ed = km_interval_dotted(algo, km_dot_rows[j], km_case.lo, km_case.hi,
                                    km_case.order, km_case.n, &f, slc[j], &d);
            assert_int_equal(ea, eb);
            assert_int_equal(ea, ed);
            assert_memory_equal(&a, &b, sizeof a);
            assert_memory_equal(&a, &d, sizeof a);
        }
    }
}

static void fired_rejects_missing_sums(void **state)
{
    struct km_result r;

    km_brute_random_case(&(struct km_brute_rng){ 19 }, 4, KM_BRUTE_MIXED,
                         &km_case);
    assert_int_equal(km_interval_fired(km_algo_of(state), km_case.c,
                                       km_case.lo, km_case.hi, km_case.order,
                                       4, NULL, &r),
                     IT2_E_INVAL);
}

#define KM_TEST_ONE(prefix, i, fn) \
    { prefix #fn, fn, NULL, NULL, (void *)&km_algos[i] }
#define KM_TEST(fn)                                                   \
    KM_TEST_ONE("km_", 0, fn), KM_TEST_ONE("ekm_", 1, fn),             \
        KM_TEST_ONE("eiasc_", 2, fn)

int main(void)
{
    const struct CMUnitTest tests[] = {
        KM_TEST(matches_brute_force_on_random_cases),
        KM_TEST(switch_points_reproduce_both_ends),
        KM_TEST(left_end_never_exceeds_right_end),
        KM_TEST(result_does_not_depend_on_rule_numbering),
        KM_TEST(handles_tied_consequents),
        KM_TEST(equal_bounds_give_the_weighted_average),
        KM_TEST(ignores_rules_that_never_fire),
        KM_TEST(keeps_precision_with_tiny_firings),
        KM_TEST(handles_every_lower_firing_zero),
        KM_TEST(keeps_precision_when_the_denominator_collapses),
        KM_TEST(equal_consequents_give_that_consequent),
        KM_TEST(single_rule_gives_its_consequent),
        KM_TEST(matches_the_switch_scan_at_81_rules),
        KM_TEST(matches_the_switch_scan_at_max_rules),
        KM_TEST(matches_brute_force_on_an_order_kept_between_calls),
        KM_TEST(returns_nofire_when_no_upper_firing_is_positive),
        KM_TEST(rejects_a_rule_count_out_of_range),
        KM_TEST(leaves_the_result_untouched_on_error),
        KM_TEST(reports_range_when_the_sums_overflow),
        KM_TEST(clustered_consequents_near_the_float_limit_do_not_overflow),
        KM_TEST(clustered_consequents_keep_the_width_within_the_bound),
        KM_TEST(reports_range_for_a_nan_input),
        KM_TEST(refuses_an_overflowing_end_from_firings_lo_above_hi),
        KM_TEST(fired_is_km_interval_bit_for_bit),
        KM_TEST(dotted_rows_are_km_interval_bit_for_bit),
        KM_TEST(fired_and_dotted_are_km_interval_bit_for_bit_when_clustered),
        KM_TEST(fired_rejects_missing_sums),
        cmocka_unit_test(rejects_an_unknown_algorithm),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
