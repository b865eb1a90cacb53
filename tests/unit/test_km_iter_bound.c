/* The iteration bound of KM and EKM: with KM_MAX_ITER forced to 1 for this
 * binary (km.c is compiled into it), hitting the bound must report
 * IT2_E_NOCONV, never return an unconverged interval, and EIASC, bounded by
 * n instead, must not be affected. */
#define KM_MAX_ITER 1
#include "../../firmware/km/km.c"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "support/km_brute.h"

#define T_CASES 200
#define T_N 81

static struct km_brute_case t_case;

/* Counts the cases that hit the bound; every other case must be exact. */
static int t_run(enum km_algo algo, uint64_t seed)
{
    struct km_brute_rng g;
    int noconv = 0;

    km_brute_seed(&g, seed);
    for (int t = 0; t < T_CASES; t++) {
        struct km_result r;
        double yl, yr;
        int err;

        km_brute_random_case(&g, T_N, KM_BRUTE_MIXED, &t_case);
        err = km_interval(algo, t_case.c, t_case.lo, t_case.hi, t_case.order,
                          T_N, &r);
        if (err == IT2_E_NOCONV) {
            noconv++;
            continue;
        }
        assert_int_equal(err, IT2_OK);
        km_brute_scan(t_case.c, t_case.lo, t_case.hi, T_N, &yl, &yr);
        assert_true(km_brute_err(r.y_l, yl, t_case.c, T_N) <= 1e-5);
        assert_true(km_brute_err(r.y_r, yr, t_case.c, T_N) <= 1e-5);
    }
    return noconv;
}

static void km_reports_noconv_when_it_hits_the_bound(void **state)
{
    (void)state;
    assert_true(t_run(KM_ALGO_KM, 1) > 0);
}

static void ekm_reports_noconv_when_it_hits_the_bound(void **state)
{
    (void)state;
    assert_true(t_run(KM_ALGO_EKM, 2) > 0);
}

static void eiasc_is_not_limited_by_the_iteration_bound(void **state)
{
    (void)state;
    assert_int_equal(t_run(KM_ALGO_EIASC, 3), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(km_reports_noconv_when_it_hits_the_bound),
        cmocka_unit_test(ekm_reports_noconv_when_it_hits_the_bound),
        cmocka_unit_test(eiasc_is_not_limited_by_the_iteration_bound),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
