#include "model_checks.h"

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "it2_err.h"

static const float x_mid[IT2_N_IN] = {0.2f, 0.5f, 0.9f, 0.3f};

/* Room for the largest parameters (FNN-Q's 1296 rules). */
static uint8_t saved[32768];

static void save_params(const struct it2_model *m)
{
    assert_true(m->params_size <= sizeof saved);
    memcpy(saved, m->params, m->params_size);
}

static void assert_params_unchanged(const struct it2_model *m)
{
    assert_memory_equal(saved, m->params, m->params_size);
}

int update_towards(const struct it2_model *m, const float x[IT2_N_IN],
                   unsigned a, float target, float *td_error)
{
    const struct it2_transition t = {x, a, target, 0.0f, 0.0f, 0, 0};
    return m->update(m->net, &t, td_error);
}

static float q_at(const struct it2_model *m, const float x[IT2_N_IN], unsigned a)
{
    float q[IT2_N_OUT];
    assert_int_equal(m->forward(m->net, x, q), IT2_OK);
    return q[a];
}

void check_non_finite_targets_are_refused(const struct it2_model *m,
                                          const uint32_t *refused)
{
    float e;
    uint32_t before = *refused;
    save_params(m);
    assert_int_equal(update_towards(m, x_mid, 0, NAN, &e), IT2_E_RANGE);
    assert_int_equal(update_towards(m, x_mid, IT2_N_OUT - 1, INFINITY, &e), IT2_E_RANGE);
    assert_params_unchanged(m);
    assert_int_equal(*refused - before, 2);
}

void check_non_finite_input_is_refused(const struct it2_model *m,
                                       const uint32_t *refused,
                                       const float x[IT2_N_IN])
{
    float q[IT2_N_OUT], e = 1.0f;
    uint32_t before = *refused;
    save_params(m);
    assert_int_equal(m->forward(m->net, x, q), IT2_E_RANGE);
    assert_int_equal(update_towards(m, x, 0, 0.1f, &e), IT2_E_RANGE);
    assert_true(e == 0.0f);
    assert_params_unchanged(m);
    assert_int_equal(*refused - before, 1);
}

void check_binding(const struct it2_model *m, enum it2_algo algo,
                   const void *net, const void *params, unsigned params_size,
                   unsigned a, float delta)
{
    float q[IT2_N_OUT], e;
    assert_int_equal(m->algo, algo);
    assert_ptr_equal(m->net, net);
    assert_ptr_equal(m->params, params);
    assert_int_equal(m->params_size, params_size);
    assert_non_null(m->params_written);
    m->params_written(m->net);
    assert_int_equal(m->forward(m->net, x_mid, q), IT2_OK);
    assert_int_equal(update_towards(m, x_mid, a, q[a] + delta, &e), IT2_OK);
    assert_true(e == delta);
    float moved = q_at(m, x_mid, a) - q[a];
    assert_true(delta > 0.0f ? moved > 0.0f : moved < 0.0f);
}

int update_reduces_error(const struct it2_model *m, const float x[IT2_N_IN],
                         unsigned a, float target)
{
    float e, before = target - q_at(m, x, a);
    assert_int_equal(update_towards(m, x, a, target, &e), IT2_OK);
    assert_true(e == before);
    float after = target - q_at(m, x, a);
    return after * after < before * before;
}
