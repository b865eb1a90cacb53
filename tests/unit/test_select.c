/* Policy selection: which periodic evaluation's parameters are kept, that
 * they come back bit for bit, and how the control loop offers and restores
 * them; random evaluations. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "app/it2_app.h"
#include "app/it2_models.h"
#include "app/it2_select.h"
#include "hal_fake.h"
#include "it2_err.h"
#include "stub_model.h"

static struct stub_model model_store;
static struct it2_model model;
static struct it2_select sel;
static struct it2_app app;

static int setup(void **state)
{
    static const float b[IT2_N_OUT] = {0.0f, 0.0f, 0.5f, 0.0f, 0.0f};
    struct it2_agent agent;
    struct it2_agent_cfg acfg;
    struct it2_app_cfg cfg;
    hal_fake_reset();
    stub_model_init(&model_store, b, &model);
    it2_select_init(&sel);
    it2_agent_cfg_default(&acfg);
    it2_agent_init(&agent, &model, &acfg, 7u);
    it2_app_cfg_default(&cfg);
    cfg.select_best = 1;
    it2_app_init(&app, &agent, &cfg);
    return 0;
}

/* Training changes the parameters: here, by hand. */
static void set_bias(float v)
{
    model_store.b[0] = v;
}

static void test_an_evaluation_at_the_goal_is_kept(void **state)
{
    set_bias(1.0f);
    assert_int_equal(it2_select_offer(&sel, &model, 1, 300, 4), 1);
    set_bias(2.0f);
    assert_int_equal(it2_select_restore(&sel, &model), IT2_OK);
    assert_true(model_store.b[0] == 1.0f);
    assert_int_equal(sel.steps, 300);
    assert_int_equal(sel.episode, 4);
}

static void test_a_restore_tells_the_model_its_parameters_were_written(void **state)
{
    assert_int_equal(it2_select_restore(&sel, &model), IT2_E_NODATA);
    assert_int_equal(model_store.n_written, 0);
    set_bias(1.0f);
    it2_select_offer(&sel, &model, 1, 300, 4);
    assert_int_equal(it2_select_restore(&sel, &model), IT2_OK);
    assert_int_equal(model_store.n_written, 1);
}

static void test_an_evaluation_short_of_the_goal_is_never_kept(void **state)
{
    set_bias(1.0f);
    assert_int_equal(it2_select_offer(&sel, &model, 0, 20, 1), 0);
    set_bias(2.0f);
    assert_int_equal(it2_select_restore(&sel, &model), IT2_E_NODATA);
    assert_true(model_store.b[0] == 2.0f);
}

static void test_fewer_steps_to_the_goal_replace_the_snapshot(void **state)
{
    set_bias(1.0f);
    it2_select_offer(&sel, &model, 1, 300, 1);
    set_bias(2.0f);
    assert_int_equal(it2_select_offer(&sel, &model, 1, 299, 2), 1);
    set_bias(3.0f);
    it2_select_restore(&sel, &model);
    assert_true(model_store.b[0] == 2.0f);
}

static void test_a_tie_or_more_steps_keep_the_earlier(void **state)
{
    set_bias(1.0f);
    it2_select_offer(&sel, &model, 1, 300, 1);
    set_bias(2.0f);
    assert_int_equal(it2_select_offer(&sel, &model, 1, 300, 2), 0);
    assert_int_equal(it2_select_offer(&sel, &model, 1, 301, 3), 0);
    assert_int_equal(it2_select_offer(&sel, &model, 0, 10, 4), 0);
    it2_select_restore(&sel, &model);
    assert_true(model_store.b[0] == 1.0f);
    assert_int_equal(sel.episode, 1);
}

static void test_restore_gives_back_every_parameter_bit_for_bit(void **state)
{
    for (int k = 0; k < IT2_N_OUT; k++) {
        for (int i = 0; i < IT2_N_IN; i++) {
            model_store.w[k][i] = 0.1f * (float)(k * IT2_N_IN + i) - 0.7f;
        }
    }
    struct stub_model kept = model_store;
    it2_select_offer(&sel, &model, 1, 50, 0);
    memset(model_store.w, 0xff, sizeof model_store.w); /* NaNs */
    memset(model_store.b, 0, sizeof model_store.b);
    it2_select_restore(&sel, &model);
    assert_memory_equal(model_store.b, kept.b, sizeof kept.b);
    assert_memory_equal(model_store.w, kept.w, sizeof kept.w);
}

static void test_every_network_of_the_build_fits_the_snapshot(void **state)
{
    int built = 0;
    for (unsigned a = 1; a <= IT2_ALGO_COUNT; a++) {
        struct it2_model m;
        if (it2_models_create((enum it2_algo)a, 1u, &m) != IT2_OK) {
            continue; /* not in this build */
        }
        built++;
        assert_true(m.params_size <= it2_select_capacity());
        it2_select_init(&sel);
        assert_int_equal(it2_select_offer(&sel, &m, 1, 10, 0), 1);
    }
    assert_true(built >= 1);
}

static void test_parameters_larger_than_the_storage_are_refused(void **state)
{
    struct it2_model big = model;
    big.params_size = it2_select_capacity() + 4u;
    assert_int_equal(it2_select_offer(&sel, &big, 1, 10, 0), IT2_E_NOMEM);
    assert_int_equal(sel.have, 0);
}

/* ---- Through the control loop ---- */

static struct hal_frame frame(int32_t episode, int32_t step, uint8_t eval)
{
    static int32_t seq;
    struct hal_frame f;
    memset(&f, 0, sizeof f);
    f.seq = seq++;
    f.episode = episode;
    f.step = step;
    f.eval = eval;
    for (int i = 0; i < HAL_BEAMS; i++) {
        f.ranges_m[i] = 2.5f;
    }
    f.range_max_m = 5.0f;
    f.goal_dist_m = 8.0f - 0.2f * (float)step;
    f.goal_angle_rad = 0.1f;
    return f;
}

/* An episode of `steps` moves ending at the goal (or not), all frames
 * marked eval. */
static void episode(int32_t index, int32_t steps, uint8_t eval, int goal)
{
    struct hal_command c;
    for (int32_t s = 0; s <= steps; s++) {
        struct hal_frame f = frame(index, s, eval);
        if (s == steps) {
            f.goal_reached = (uint8_t)goal;
            f.timeout = (uint8_t)!goal;
        }
        it2_app_step(&app, &f, &c);
    }
}

/* The first frame of the final evaluation, as episode `index`. */
static void start_final_evaluation(int32_t index)
{
    struct hal_frame f = frame(index, 0, IT2_EVAL_FINAL);
    struct hal_command c;
    it2_app_step(&app, &f, &c);
}

static void test_the_final_evaluation_starts_from_the_best_periodic_one(void **state)
{
    set_bias(1.0f);
    episode(0, 30, IT2_EVAL_PERIODIC, 1);
    set_bias(2.0f);
    episode(1, 20, IT2_EVAL_PERIODIC, 1);
    set_bias(3.0f);
    episode(2, 10, IT2_EVAL_PERIODIC, 0);
    set_bias(4.0f);
    start_final_evaluation(3);
    assert_true(model_store.b[0] == 2.0f);
    assert_int_equal(app.select.episode, 1);
}

static void test_without_selection_the_final_evaluation_keeps_the_last_parameters(void **state)
{
    app.cfg.select_best = 0;
    set_bias(1.0f);
    episode(0, 30, IT2_EVAL_PERIODIC, 1);
    set_bias(4.0f);
    start_final_evaluation(1);
    assert_true(model_store.b[0] == 4.0f);
    assert_int_equal(app.select.have, 0);
}

static void test_the_final_evaluation_keeps_the_last_parameters_when_none_reached_the_goal(void **state)
{
    set_bias(1.0f);
    episode(0, 30, IT2_EVAL_PERIODIC, 0);
    set_bias(4.0f);
    start_final_evaluation(1);
    assert_true(model_store.b[0] == 4.0f);
}

static void test_periodic_evaluations_neither_learn_nor_draw_from_the_exploration_stream(void **state)
{
    struct it2_rng before = app.agent.rng;
    episode(0, 40, IT2_EVAL_PERIODIC, 1);
    assert_int_equal(model_store.n_updates, 0);
    assert_int_equal(app.agent.episodes, 0);
    assert_memory_equal(&app.agent.rng, &before, sizeof before);
}

static void test_random_evaluations_take_every_action_and_leave_the_exploration_stream(void **state)
{
    app.cfg.eval_random = 1;
    app.cfg.shield.margin_m = 0.0f;
    it2_shield_init(&app.shield, &app.cfg.shield);
    struct it2_rng before = app.agent.rng;
    unsigned seen[IT2_N_OUT] = {0};
    struct hal_command c;
    for (int32_t s = 0; s < 200; s++) {
        struct hal_frame f = frame(0, s, IT2_EVAL_PERIODIC);
        f.goal_dist_m = 5.0f;
        assert_int_equal(it2_app_step(&app, &f, &c), IT2_OK);
        seen[c.action]++;
    }
    for (int k = 0; k < IT2_N_OUT; k++) {
        assert_true(seen[k] > 10u); /* the stub's greedy action is 2 alone */
    }
    assert_int_equal(model_store.n_updates, 0);
    assert_memory_equal(&app.agent.rng, &before, sizeof before);
}

#define T(f) cmocka_unit_test_setup(f, setup)
int main(void)
{
    const struct CMUnitTest tests[] = {
        T(test_an_evaluation_at_the_goal_is_kept),
        T(test_a_restore_tells_the_model_its_parameters_were_written),
        T(test_an_evaluation_short_of_the_goal_is_never_kept),
        T(test_fewer_steps_to_the_goal_replace_the_snapshot),
        T(test_a_tie_or_more_steps_keep_the_earlier),
        T(test_restore_gives_back_every_parameter_bit_for_bit),
        T(test_every_network_of_the_build_fits_the_snapshot),
        T(test_parameters_larger_than_the_storage_are_refused),
        T(test_the_final_evaluation_starts_from_the_best_periodic_one),
        T(test_without_selection_the_final_evaluation_keeps_the_last_parameters),
        T(test_the_final_evaluation_keeps_the_last_parameters_when_none_reached_the_goal),
        T(test_periodic_evaluations_neither_learn_nor_draw_from_the_exploration_stream),
        T(test_random_evaluations_take_every_action_and_leave_the_exploration_stream),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
