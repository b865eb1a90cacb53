/* Rule bases: the documented grid index and the firing products. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>

#include "common/it2_rng.h"
#include "net/it2_rules.h"

#define MAX_K 6
#define MAX_RULES (MAX_K * MAX_K * MAX_K * MAX_K)

static void random_grades(float *mu, size_t n, uint32_t seed)
{
    struct it2_rng rng;
    it2_rng_seed(&rng, seed);
    for (size_t m = 0; m < n; m++)
        mu[m] = it2_rng_uniform(&rng);
}

static void test_grid_rule_index_has_input_0_least_significant(void **state)
{
    const size_t k = 3;
    for (size_t r = 0; r < k * k * k * k; r++) {
        size_t s[IT2_N_IN];
        it2_rules_grid_sets(r, k, s);
        for (size_t i = 0; i < IT2_N_IN; i++)
            assert_true(s[i] < k);
        assert_int_equal(s[0] + k * s[1] + k * k * s[2] + k * k * k * s[3], r);
    }
}

static void test_grid_firing_is_the_product_of_the_indexed_grades(void **state)
{
    const size_t ks[] = {3, 6};
    for (size_t t = 0; t < 2; t++) {
        size_t k = ks[t], n = k * k * k * k;
        float mu[IT2_N_IN * MAX_K], f[MAX_RULES];
        random_grades(mu, IT2_N_IN * k, 7u + (uint32_t)t);
        it2_rules_grid(mu, k, f);
        for (size_t j0 = 0; j0 < k; j0++)
            for (size_t j1 = 0; j1 < k; j1++)
                for (size_t j2 = 0; j2 < k; j2++)
                    for (size_t j3 = 0; j3 < k; j3++) {
                        size_t r = j0 + k * (j1 + k * (j2 + k * j3));
                        double want = (double)mu[j0] * mu[k + j1] *
                                      mu[2 * k + j2] * mu[3 * k + j3];
                        assert_true(r < n);
                        /* three float products: < 3 half-ulps */
                        assert_true(fabs(f[r] - want) <= 2e-7 * want);
                    }
    }
}

static void test_diagonal_rule_j_uses_set_j_of_every_input(void **state)
{
    const size_t k = 3;
    float mu[IT2_N_IN * 3], f[3];
    random_grades(mu, IT2_N_IN * k, 11u);
    it2_rules_diagonal(mu, k, f);
    for (size_t j = 0; j < k; j++) {
        size_t s[IT2_N_IN];
        double want = (double)mu[j] * mu[k + j] * mu[2 * k + j] * mu[3 * k + j];
        it2_rules_diagonal_sets(j, k, s);
        for (size_t i = 0; i < IT2_N_IN; i++)
            assert_int_equal(s[i], j);
        assert_true(fabs(f[j] - want) <= 2e-7 * want);
    }
}

static void test_others_is_the_product_of_every_other_input_grade(void **state)
{
    const size_t k = 3, sets[IT2_N_IN] = {2, 0, 1, 2};
    float mu[IT2_N_IN * 3], o[IT2_N_IN];
    random_grades(mu, IT2_N_IN * k, 13u);
    mu[1 * k + 0] = 0.0f; /* a zero grade: no division may be involved */
    it2_rules_others(mu, k, sets, o);
    for (size_t i = 0; i < IT2_N_IN; i++) {
        double want = 1.0;
        for (size_t m = 0; m < IT2_N_IN; m++)
            if (m != i)
                want *= mu[m * k + sets[m]];
        assert_true(fabs(o[i] - want) <= 2e-7 * want);
    }
    assert_true(o[1] > 0.0f && o[0] == 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_rule_index_has_input_0_least_significant),
        cmocka_unit_test(test_grid_firing_is_the_product_of_the_indexed_grades),
        cmocka_unit_test(test_diagonal_rule_j_uses_set_j_of_every_input),
        cmocka_unit_test(test_others_is_the_product_of_every_other_input_grade),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
