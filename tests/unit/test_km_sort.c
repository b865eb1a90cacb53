/* km_order_init and km_sort: the consequent order the caller keeps between
 * calls. The references (km_brute_order) use qsort, not km_sort. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <string.h>

#include "km/km.h"
#include "support/km_brute.h"

#define T_N 200

static float t_c[T_N];
static km_idx_t t_order[T_N + 1];
static km_idx_t t_ref[T_N];

static void t_random(struct km_brute_rng *g, size_t n, int ties)
{
    for (size_t i = 0; i < n; i++) {
        t_c[i] = ties ? (float)km_brute_below(g, 5)
                      : (float)(2.0 * km_brute_unit(g) - 1.0);
    }
}

static void t_shuffle(struct km_brute_rng *g, km_idx_t *order, size_t n)
{
    for (size_t i = n; i > 1; i--) {
        size_t j = km_brute_below(g, i);
        km_idx_t t = order[i - 1];
        order[i - 1] = order[j];
        order[j] = t;
    }
}

static void order_init_gives_the_identity(void **state)
{
    (void)state;
    memset(t_order, 0xff, sizeof t_order);
    km_order_init(t_order, T_N);
    for (size_t i = 0; i < T_N; i++) {
        assert_int_equal(t_order[i], i);
    }
}

static void sort_orders_random_consequents_ascending(void **state)
{
    struct km_brute_rng g;

    (void)state;
    km_brute_seed(&g, 1);
    for (int t = 0; t < 200; t++) {
        size_t n = 1 + km_brute_below(&g, T_N);
        t_random(&g, n, t % 2);
        km_order_init(t_order, n);
        t_shuffle(&g, t_order, n);
        km_sort(t_c, t_order, n);
        for (size_t i = 1; i < n; i++) {
            assert_true(t_c[t_order[i - 1]] <= t_c[t_order[i]]);
        }
    }
}

static void sort_keeps_a_permutation(void **state)
{
    struct km_brute_rng g;

    (void)state;
    km_brute_seed(&g, 2);
    for (int t = 0; t < 200; t++) {
        size_t n = 1 + km_brute_below(&g, T_N);
        unsigned char seen[T_N] = { 0 };
        t_random(&g, n, t % 2);
        km_order_init(t_order, n);
        t_shuffle(&g, t_order, n);
        km_sort(t_c, t_order, n);
        for (size_t i = 0; i < n; i++) {
            assert_true(t_order[i] < n);
            assert_false(seen[t_order[i]]);
            seen[t_order[i]] = 1;
        }
    }
}

/* From the identity, ties keep index order: exactly the stable reference. */
static void sort_keeps_tied_rules_in_their_previous_order(void **state)
{
    struct km_brute_rng g;

    (void)state;
    km_brute_seed(&g, 3);
    for (int t = 0; t < 200; t++) {
        size_t n = 1 + km_brute_below(&g, T_N);
        t_random(&g, n, 1);
        km_order_init(t_order, n);
        km_sort(t_c, t_order, n);
        km_brute_order(t_c, t_ref, n);
        assert_memory_equal(t_order, t_ref, n * sizeof t_order[0]);
    }
}

/* From a shuffled order, tied rules keep the shuffled relative order. */
static void sort_keeps_the_relative_order_of_ties_from_any_start(void **state)
{
    struct km_brute_rng g;

    (void)state;
    km_brute_seed(&g, 4);
    for (int t = 0; t < 200; t++) {
        size_t n = 2 + km_brute_below(&g, T_N - 1);
        size_t rank[T_N];
        t_random(&g, n, 1);
        km_order_init(t_order, n);
        t_shuffle(&g, t_order, n);
        for (size_t i = 0; i < n; i++) {
            rank[t_order[i]] = i;
        }
        km_sort(t_c, t_order, n);
        for (size_t i = 1; i < n; i++) {
            if (t_c[t_order[i - 1]] == t_c[t_order[i]]) {
                assert_true(rank[t_order[i - 1]] < rank[t_order[i]]);
            }
        }
    }
}

static void sort_leaves_a_sorted_order_unchanged(void **state)
{
    struct km_brute_rng g;

    (void)state;
    km_brute_seed(&g, 5);
    t_random(&g, T_N, 0);
    km_brute_order(t_c, t_ref, T_N);
    memcpy(t_order, t_ref, sizeof t_ref);
    km_sort(t_c, t_order, T_N);
    assert_memory_equal(t_order, t_ref, sizeof t_ref);
}

static void sort_reverses_a_descending_input(void **state)
{
    (void)state;
    for (size_t i = 0; i < T_N; i++) {
        t_c[i] = (float)(T_N - i) * 0.5f - 7.0f;
    }
    km_order_init(t_order, T_N);
    km_sort(t_c, t_order, T_N);
    for (size_t i = 0; i < T_N; i++) {
        assert_int_equal(t_order[i], T_N - 1 - i);
    }
}

/* The caller's case: an order kept from the previous step, consequents
 * moved a little since. */
static void sort_repairs_a_nearly_sorted_order(void **state)
{
    struct km_brute_rng g;

    (void)state;
    km_brute_seed(&g, 6);
    t_random(&g, T_N, 0);
    km_order_init(t_order, T_N);
    km_sort(t_c, t_order, T_N);
    for (int step = 0; step < 100; step++) {
        for (size_t i = 0; i < T_N; i++) {
            t_c[i] += (float)(0.02 * (km_brute_unit(&g) - 0.5));
        }
        km_sort(t_c, t_order, T_N);
        km_brute_order(t_c, t_ref, T_N);
        for (size_t i = 0; i < T_N; i++) {
            assert_true(t_c[t_order[i]] == t_c[t_ref[i]]);
        }
    }
}

static void sort_of_zero_or_one_rule_changes_nothing(void **state)
{
    (void)state;
    t_c[0] = 1.0f;
    t_order[0] = 0;
    t_order[1] = 7;
    km_sort(t_c, t_order, 0);
    km_sort(t_c, t_order, 1);
    assert_int_equal(t_order[0], 0);
    assert_int_equal(t_order[1], 7);
}

static void sort_touches_only_the_first_n_entries(void **state)
{
    struct km_brute_rng g;

    (void)state;
    km_brute_seed(&g, 7);
    t_random(&g, T_N, 0);
    km_order_init(t_order, T_N);
    t_order[T_N] = 0xAB;
    t_shuffle(&g, t_order, T_N);
    km_sort(t_c, t_order, T_N);
    assert_int_equal(t_order[T_N], 0xAB);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(order_init_gives_the_identity),
        cmocka_unit_test(sort_orders_random_consequents_ascending),
        cmocka_unit_test(sort_keeps_a_permutation),
        cmocka_unit_test(sort_keeps_tied_rules_in_their_previous_order),
        cmocka_unit_test(sort_keeps_the_relative_order_of_ties_from_any_start),
        cmocka_unit_test(sort_leaves_a_sorted_order_unchanged),
        cmocka_unit_test(sort_reverses_a_descending_input),
        cmocka_unit_test(sort_repairs_a_nearly_sorted_order),
        cmocka_unit_test(sort_of_zero_or_one_rule_changes_nothing),
        cmocka_unit_test(sort_touches_only_the_first_n_entries),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
