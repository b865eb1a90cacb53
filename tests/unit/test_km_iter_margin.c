/* KM_MAX_ITER (64) is a guard, not a working limit: with the bound forced
 * to 16 for this binary (km.c is compiled into it), KM and EKM still
 * converge on every random case up to KM_MAX_RULES rules. */
#define KM_MAX_ITER 16
#include "../../firmware/km/km.c"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "support/km_brute.h"

static struct km_brute_case t_case;

static void t_converges(enum km_algo algo, size_t n, int cases, uint64_t seed)
{
    struct km_brute_rng g;

    km_brute_seed(&g, seed);
    for (int t = 0; t < cases; t++) {
        struct km_result r;
        km_brute_random_case(&g, n, (enum km_brute_kind)(t % 5), &t_case);
        assert_int_equal(km_interval(algo, t_case.c, t_case.lo, t_case.hi,
                                     t_case.order, n, &r),
                         IT2_OK);
    }
}

static void km_converges_in_16_iterations_at_81_rules(void **state)
{
    (void)state;
    t_converges(KM_ALGO_KM, 81, 2000, 1);
}

static void ekm_converges_in_16_iterations_at_81_rules(void **state)
{
    (void)state;
    t_converges(KM_ALGO_EKM, 81, 2000, 2);
}

static void km_converges_in_16_iterations_at_max_rules(void **state)
{
    (void)state;
    t_converges(KM_ALGO_KM, KM_MAX_RULES, 200, 3);
}

static void ekm_converges_in_16_iterations_at_max_rules(void **state)
{
    (void)state;
    t_converges(KM_ALGO_EKM, KM_MAX_RULES, 200, 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(km_converges_in_16_iterations_at_81_rules),
        cmocka_unit_test(ekm_converges_in_16_iterations_at_81_rules),
        cmocka_unit_test(km_converges_in_16_iterations_at_max_rules),
        cmocka_unit_test(ekm_converges_in_16_iterations_at_max_rules),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
