/* The control loop against the fake HAL, over a linear stub model. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "app/it2_app.h"
#include "hal_fake.h"
#include "it2_err.h"
#include "params/it2_blob.h"
#include "stub_model.h"

static struct stub_model model_store;
static struct it2_app app;

static int setup(void **state)
{
    static const float b[IT2_N_OUT] = {0.0f, 0.0f, 0.5f, 0.0f, 0.0f};
    struct it2_model model;
    struct it2_agent agent;
    struct it2_agent_cfg acfg;
    struct it2_app_cfg cfg;
    hal_fake_reset();
    stub_model_init(&model_store, b, &model);
    it2_agent_cfg_default(&acfg);
    it2_agent_init(&agent, &model, &acfg, 7u);
    it2_app_cfg_default(&cfg);
    it2_app_init(&app, &agent, &cfg);
    return 0;
}

static struct hal_frame frame(int32_t seq, int32_t episode, int32_t step)
{
    struct hal_frame f;
    memset(&f, 0, sizeof f);
    f.seq = seq;
    f.utime = 100000 * (int64_t)seq;
    f.episode = episode;
    f.step = step;
    for (int i = 0; i < HAL_BEAMS; i++) {
        f.ranges_m[i] = 2.5f;
    }
    f.range_max_m = 5.0f;
    f.goal_dist_m = 8.0f - 0.2f * (float)step;
    f.goal_angle_rad = 0.1f;
    return f;
}

static void test_each_frame_gets_one_command_with_its_seq(void **state)
{
    for (int s = 0; s < 5; s++) {
        struct hal_frame f = frame(s, 0, s);
        hal_fake_push_frame(&f);
    }
    struct hal_frame done = frame(5, 0, 5);
    done.done = 1;
    hal_fake_push_frame(&done);
    assert_int_equal(it2_app_run(&app), IT2_OK);
    assert_int_equal(hal_fake_command_count(), 5);
    for (size_t i = 0; i < 5; i++) {
        assert_int_equal(hal_fake_command(i)->seq, (int32_t)i);
        assert_true(hal_fake_command(i)->utime == (int64_t)i * 100000);
    }
}

static void test_command_drives_by_the_speed_law(void **state)
{
    struct hal_frame f = frame(0, 0, 0);
    struct hal_command c;
    app.cfg.explore = 0;
    assert_int_equal(it2_app_step(&app, &f, &c), IT2_OK);
    assert_int_equal(c.action, 2); /* the stub's greedy action: straight */
    assert_float_equal(c.left_mps, 1.0f, 1e-6f); /* 2 m/s * 2.5 / 5 */
    assert_float_equal(c.right_mps, 1.0f, 1e-6f);
    assert_float_equal(c.q[2], 0.5f, 1e-6f);
}

static void test_transitions_are_learned_with_the_shaped_reward(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f1 = frame(1, 0, 1);
    struct hal_command c;
    it2_app_step(&app, &f0, &c);
    it2_app_step(&app, &f1, &c);
    assert_int_equal(model_store.n_updates, 1);
    assert_float_equal(c.reward, 0.09f, 1e-6f); /* 0.2 m closer in one step */
}

static void test_collision_ends_the_episode_and_stops_the_wheels(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f1 = frame(1, 0, 1);
    struct hal_command c;
    f1.collision = 1;
    it2_app_step(&app, &f0, &c);
    it2_app_step(&app, &f1, &c);
    assert_float_equal(c.reward, -0.3f, 0.0f);
    assert_float_equal(model_store.last_target, -0.3f, 0.0f);
    assert_int_equal(c.action, -1);
    assert_float_equal(c.left_mps, 0.0f, 0.0f);
    assert_float_equal(c.right_mps, 0.0f, 0.0f);
}

static void test_eval_frames_neither_learn_nor_explore(void **state)
{
    struct hal_command c;
    for (int s = 0; s < 40; s++) {
        struct hal_frame f = frame(s, 3, s);
        f.eval = 1;
        it2_app_step(&app, &f, &c);
        assert_int_equal(c.action, 2);
    }
    assert_int_equal(model_store.n_updates, 0);
}

static void test_gap_in_steps_starts_afresh_without_learning(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f5 = frame(1, 0, 5);
    struct hal_command c;
    it2_app_step(&app, &f0, &c);
    it2_app_step(&app, &f5, &c);
    assert_int_equal(model_store.n_updates, 0);
    assert_float_equal(c.reward, 0.0f, 0.0f);
}

static void test_nan_range_stops_the_motors_and_logs_one_line(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f1 = frame(1, 0, 1), done = frame(2, 0, 2);
    f1.ranges_m[4] = NAN;
    done.done = 1;
    hal_fake_push_frame(&f0);
    hal_fake_push_frame(&f1);
    hal_fake_push_frame(&done);
    assert_int_equal(it2_app_run(&app), IT2_OK);
    assert_int_equal(hal_fake_command_count(), 2);
    const struct hal_command *c = hal_fake_command(1);
    assert_int_equal(c->seq, 1);
    assert_int_equal(c->action, -1);
    assert_float_equal(c->left_mps, 0.0f, 0.0f);
    assert_int_equal(hal_fake_log_count(), 1);
    assert_int_equal(hal_fake_last_log_value(), 1);
    assert_int_equal(model_store.n_updates, 0);
    assert_int_equal(app.bad_frames, 1);
}

static void test_negative_goal_distance_is_a_bad_frame(void **state)
{
    struct hal_frame f = frame(0, 0, 0);
    struct hal_command c;
    f.goal_dist_m = -1.0f;
    assert_int_equal(it2_app_step(&app, &f, &c), IT2_E_RANGE);
    assert_int_equal(c.action, -1);
}

static void test_lost_peer_stops_the_motors_and_reports(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0);
    hal_fake_push_frame(&f0);
    assert_int_equal(it2_app_run(&app), IT2_E_TIMEOUT);
    assert_true(hal_fake_stop_count() >= 1);
    assert_int_equal(hal_fake_log_count(), 1);
    assert_int_equal(hal_fake_last_log_value(), IT2_E_TIMEOUT);
}

static void test_corrupt_message_is_skipped_and_the_loop_goes_on(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), done = frame(1, 0, 1);
    done.done = 1;
    hal_fake_push_error(IT2_E_CORRUPT);
    hal_fake_push_frame(&f0);
    hal_fake_push_frame(&done);
    assert_int_equal(it2_app_run(&app), IT2_OK);
    assert_int_equal(hal_fake_command_count(), 1);
}

static void test_saved_parameters_load_back(void **state)
{
    static uint8_t buf[IT2_BLOB_SIZE(sizeof model_store.b + sizeof model_store.w)];
    model_store.b[1] = 0.75f;
    assert_int_equal(it2_app_save(&app, buf, sizeof buf), IT2_OK);
    model_store.b[1] = 0.0f;
    assert_int_equal(it2_app_load(&app, buf, sizeof buf), IT2_OK);
    assert_float_equal(model_store.b[1], 0.75f, 0.0f);
}

static void test_corrupt_stored_parameters_are_refused_and_kept(void **state)
{
    static uint8_t buf[IT2_BLOB_SIZE(sizeof model_store.b + sizeof model_store.w)];
    size_t n;
    model_store.b[1] = 0.75f;
    it2_app_save(&app, buf, sizeof buf);
    hal_fake_params(&n)[20] ^= 1u;
    model_store.b[1] = -0.5f;
    assert_int_equal(it2_app_load(&app, buf, sizeof buf), IT2_E_CORRUPT);
    assert_float_equal(model_store.b[1], -0.5f, 0.0f);
}

static void test_nothing_stored_loads_as_no_data(void **state)
{
    static uint8_t buf[64];
    assert_int_equal(it2_app_load(&app, buf, sizeof buf), IT2_E_NODATA);
}

static void test_following_a_boundary_drives_by_its_rule_and_learns_nothing(void **state)
{
    struct it2_app_cfg cfg = app.cfg;
    struct it2_agent agent = app.agent;
    cfg.explore = 0;
    cfg.detour.stall_steps = 3;
    it2_app_init(&app, &agent, &cfg);
    struct hal_command c;
    for (int s = 0; s < 6; s++) {
        struct hal_frame f = frame(s, 0, s);
        f.goal_dist_m = 8.0f;         /* no progress */
        for (int i = 0; i < 5; i++) {
            f.ranges_m[i] = 1.0f;     /* the right sector: a boundary too far */
        }
        assert_int_equal(it2_app_step(&app, &f, &c), IT2_OK);
        /* the stub's policy goes straight; from the third step the goal on
         * the left (0.1 rad) has the layer keep the boundary on the right
         * and turn 15 deg towards it */
        assert_int_equal(c.action, s < 2 ? 2 : 3);
    }
    assert_int_equal(model_store.n_updates, 1);
}

#define T(f) cmocka_unit_test_setup(f, setup)
int main(void)
{
    const struct CMUnitTest tests[] = {
        T(test_each_frame_gets_one_command_with_its_seq),
        T(test_command_drives_by_the_speed_law),
        T(test_transitions_are_learned_with_the_shaped_reward),
        T(test_collision_ends_the_episode_and_stops_the_wheels),
        T(test_eval_frames_neither_learn_nor_explore),
        T(test_gap_in_steps_starts_afresh_without_learning),
        T(test_nan_range_stops_the_motors_and_logs_one_line),
        T(test_negative_goal_distance_is_a_bad_frame),
        T(test_lost_peer_stops_the_motors_and_reports),
        T(test_corrupt_message_is_skipped_and_the_loop_goes_on),
        T(test_saved_parameters_load_back),
        T(test_corrupt_stored_parameters_are_refused_and_kept),
        T(test_nothing_stored_loads_as_no_data),
        T(test_following_a_boundary_drives_by_its_rule_and_learns_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
