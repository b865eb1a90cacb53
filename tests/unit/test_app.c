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

static void test_each_rejection_is_counted_under_its_first_reason(void **state)
{
    struct hal_command c;
    struct hal_frame f = frame(0, 0, 0);
    f.range_max_m = 0.0f;
    f.ranges_m[2] = NAN; /* D comes first */
    assert_int_equal(it2_app_step(&app, &f, &c), IT2_E_RANGE);
    f = frame(1, 0, 1);
    f.ranges_m[2] = -0.5f;
    f.goal_dist_m = NAN; /* the range comes first */
    assert_int_equal(it2_app_step(&app, &f, &c), IT2_E_RANGE);
    f = frame(2, 0, 2);
    f.goal_angle_rad = INFINITY;
    assert_int_equal(it2_app_step(&app, &f, &c), IT2_E_RANGE);
    f = frame(3, 0, 3);
    f.goal_dist_m = -INFINITY;
    assert_int_equal(it2_app_step(&app, &f, &c), IT2_E_RANGE);
    assert_int_equal(app.input.bad_d, 1);
    assert_int_equal(app.input.bad_range, 1);
    assert_int_equal(app.input.bad_angle, 1);
    assert_int_equal(app.input.bad_goal, 1);
    assert_int_equal(app.bad_frames, 4);
    assert_int_equal(app.input.frames, 4);
    assert_int_equal(app.input.gaps, 0);
}

static void test_a_range_above_d_is_counted_and_the_frame_learned_from(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f1 = frame(1, 0, 1);
    struct hal_command c;
    f1.ranges_m[7] = 5.3f;
    it2_app_step(&app, &f0, &c);
    assert_int_equal(it2_app_step(&app, &f1, &c), IT2_OK);
    assert_true(c.action >= 0);
    assert_int_equal(model_store.n_updates, 1);
    assert_int_equal(app.input.clamped, 1);
    assert_int_equal(app.bad_frames, 0);
}

static void test_a_wrapped_bearing_is_counted_and_steers_as_its_wrapped_value(void **state)
{
    struct hal_frame f = frame(0, 0, 0), g = frame(1, 0, 1);
    struct hal_command c;
    g.goal_angle_rad = 0.1f - 2.0f * 3.14159265f;
    it2_app_step(&app, &f, &c);
    assert_int_equal(it2_app_step(&app, &g, &c), IT2_OK);
    assert_float_equal(model_store.last_x[3], 0.1f / 3.14159265f, 1e-5f);
    assert_int_equal(model_store.n_updates, 1);
    assert_int_equal(app.input.wrapped, 1);
}

static void test_a_goal_distance_jump_starts_afresh_and_is_counted(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f1 = frame(1, 0, 1), f2 = frame(2, 0, 2);
    struct hal_command c;
    f1.goal_dist_m = 1e30f; /* finite, but no robot moves that far in a step */
    it2_app_step(&app, &f0, &c);
    assert_int_equal(it2_app_step(&app, &f1, &c), IT2_OK);
    assert_float_equal(c.reward, 0.0f, 0.0f);
    assert_true(c.action >= 0);
    it2_app_step(&app, &f2, &c); /* and back: no transition spans it either */
    assert_float_equal(c.reward, 0.0f, 0.0f);
    assert_int_equal(model_store.n_updates, 0);
    assert_int_equal(app.input.jumps, 2);
}

static void test_a_repeated_step_is_answered_and_learns_nothing(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f1 = frame(1, 0, 1), again = frame(2, 0, 1);
    struct hal_command c;
    it2_app_step(&app, &f0, &c);
    it2_app_step(&app, &f1, &c);
    assert_int_equal(model_store.n_updates, 1);
    assert_int_equal(it2_app_step(&app, &again, &c), IT2_OK);
    assert_int_equal(c.seq, 2);
    assert_true(c.action >= 0);
    assert_int_equal(model_store.n_updates, 1);
    assert_int_equal(app.input.repeats, 1);
}

static void test_the_frame_after_a_repeat_learns_nothing(void **state)
{
    /* which answer to step 1 the world obeyed is unknown */
    struct hal_frame f0 = frame(0, 0, 0), f1 = frame(1, 0, 1), again = frame(2, 0, 1);
    struct hal_frame f2 = frame(3, 0, 2), f3 = frame(4, 0, 3);
    struct hal_command c;
    it2_app_step(&app, &f0, &c);
    it2_app_step(&app, &f1, &c);
    it2_app_step(&app, &again, &c);
    it2_app_step(&app, &f2, &c);
    assert_int_equal(model_store.n_updates, 1);
    assert_float_equal(c.reward, 0.0f, 0.0f);
    it2_app_step(&app, &f3, &c);
    assert_int_equal(model_store.n_updates, 2);
    assert_int_equal(app.input.gaps, 0);
}

static void test_no_step_ends_two_updates_when_frames_go_back_and_forth(void **state)
{
    /* steps 0 1 2 3, then 1 delivered late and 3 again, then 4 5: the
     * transitions into 1, 2, 3 and 5 are learned, once each (4 follows a
     * stale frame) */
    static const int32_t steps[] = {0, 1, 2, 3, 1, 3, 4, 5};
    static const unsigned updates[] = {0, 1, 2, 3, 3, 3, 3, 4};
    struct hal_command c;
    for (int i = 0; i < 8; i++) {
        struct hal_frame f = frame(i, 0, steps[i]);
        assert_int_equal(it2_app_step(&app, &f, &c), IT2_OK);
        assert_int_equal(model_store.n_updates, updates[i]);
    }
    assert_int_equal(app.input.backwards, 1);
    assert_int_equal(app.input.repeats, 1);
    assert_int_equal(app.input.gaps, 0);
}

static void test_a_frame_of_an_earlier_episode_is_stale(void **state)
{
    struct hal_frame f0 = frame(0, 1, 0), old = frame(1, 0, 37), f1 = frame(2, 1, 1);
    struct hal_command c;
    old.collision = 1; /* a delayed end of the last episode ends nothing now */
    it2_app_step(&app, &f0, &c);
    assert_int_equal(it2_app_step(&app, &old, &c), IT2_OK);
    assert_true(c.action >= 0);
    it2_app_step(&app, &f1, &c);
    assert_int_equal(model_store.n_updates, 0);
    assert_int_equal(app.agent.episodes, 0);
    assert_int_equal(app.input.backwards, 1);
}

static void test_a_dropped_frame_is_counted_as_a_gap(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f2 = frame(1, 0, 2), f3 = frame(2, 0, 3);
    struct hal_command c;
    it2_app_step(&app, &f0, &c);
    it2_app_step(&app, &f2, &c);
    it2_app_step(&app, &f3, &c); /* follows the frame after the gap */
    assert_int_equal(model_store.n_updates, 1);
    assert_int_equal(app.input.gaps, 1);
}

static void test_a_new_episode_at_step_0_is_no_gap(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f1 = frame(1, 0, 1), g0 = frame(2, 1, 0);
    struct hal_command c;
    f1.timeout = 1;
    it2_app_step(&app, &f0, &c);
    it2_app_step(&app, &f1, &c);
    it2_app_step(&app, &g0, &c);
    assert_int_equal(app.input.gaps + app.input.repeats + app.input.backwards, 0);
}

static void test_the_frame_after_a_rejected_one_starts_afresh_and_is_no_gap(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), f1 = frame(1, 0, 1), f2 = frame(2, 0, 2);
    struct hal_command c;
    f1.range_max_m = NAN;
    it2_app_step(&app, &f0, &c);
    it2_app_step(&app, &f1, &c);
    it2_app_step(&app, &f2, &c);
    assert_int_equal(model_store.n_updates, 0);
    assert_float_equal(c.reward, 0.0f, 0.0f);
    assert_int_equal(app.input.gaps, 0);
}

static void test_a_rejected_repeat_counts_as_both(void **state)
{
    struct hal_frame f0 = frame(0, 0, 0), again = frame(1, 0, 0);
    struct hal_command c;
    again.ranges_m[0] = NAN;
    it2_app_step(&app, &f0, &c);
    assert_int_equal(it2_app_step(&app, &again, &c), IT2_E_RANGE);
    assert_int_equal(app.input.repeats, 1);
    assert_int_equal(app.input.bad_range, 1);
}

static void test_counters_are_listed_by_name(void **state)
{
    const char *names[32];
    uint32_t values[32];
    struct hal_frame f = frame(0, 0, 0);
    struct hal_command c;
    f.ranges_m[0] = -1.0f;
    it2_app_step(&app, &f, &c);
    unsigned n = it2_app_counters(&app, names, values, 32u);
    assert_int_equal(n, 14u);
    assert_string_equal(names[0], "frames");
    assert_int_equal(values[0], 1u);
    assert_string_equal(names[1], "rejected");
    assert_int_equal(values[1], 1u);
    assert_string_equal(names[3], "bad_range");
    assert_int_equal(values[3], 1u);
    assert_string_equal(names[13], "refused");
    assert_int_equal(it2_app_counters(&app, names, values, 2u), 14u); /* cap kept */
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

static void test_a_load_tells_the_model_its_parameters_were_written(void **state)
{
    static uint8_t buf[IT2_BLOB_SIZE(sizeof model_store.b + sizeof model_store.w)];
    assert_int_equal(it2_app_save(&app, buf, sizeof buf), IT2_OK);
    assert_int_equal(model_store.n_written, 0);
    assert_int_equal(it2_app_load(&app, buf, sizeof buf), IT2_OK);
    assert_int_equal(model_store.n_written, 1);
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

/* Six frames of no progress, a boundary right and ahead across the
 * goal's way, the layer's stall at stall steps (0: off); the actions
 * driven. */
static void stalled_at_a_boundary_after(uint16_t stall, int eval, int32_t actions[6])
{
    struct it2_app_cfg cfg = app.cfg;
    struct it2_agent agent = app.agent;
    cfg.explore = 0;
    cfg.detour.stall_steps = stall;
    it2_app_init(&app, &agent, &cfg);
    struct hal_command c;
    for (int s = 0; s < 6; s++) {
        struct hal_frame f = frame(s, 0, s);
        f.eval = (uint8_t)eval;
        f.goal_dist_m = 8.0f;         /* no progress */
        for (int i = 0; i < 10; i++) {
            f.ranges_m[i] = 1.0f;
        }
        assert_int_equal(it2_app_step(&app, &f, &c), IT2_OK);
        actions[s] = c.action;
    }
}

static void stalled_at_a_boundary(int eval, int32_t actions[6])
{
    stalled_at_a_boundary_after(3u, eval, actions);
}

static void test_in_a_greedy_run_following_a_boundary_drives_by_its_rule(void **state)
{
    int32_t a[6];
    stalled_at_a_boundary(1, a);
    /* the stub's policy goes straight; from the third step the layer goes
     * round the boundary's open end on the left, keeps it on the right and
     * turns 15 deg towards it (too far) */
    for (int s = 0; s < 6; s++) {
        assert_int_equal(a[s], s < 2 ? 2 : 3);
    }
}

static void test_a_random_evaluation_acts_as_with_the_layer_off(void **state)
{
    int32_t on[6], off[6];
    app.cfg.eval_random = 1;
    stalled_at_a_boundary_after(3u, 1, on);
    stalled_at_a_boundary_after(0u, 1, off);
    for (int s = 0; s < 6; s++) {
        assert_int_equal(on[s], off[s]);
    }
}

static void test_in_training_the_policy_drives_and_learns_where_the_layer_would_follow(void **state)
{
    int32_t a[6];
    stalled_at_a_boundary(0, a);
    for (int s = 0; s < 6; s++) {
        assert_int_equal(a[s], 2);
    }
    assert_int_equal(model_store.n_updates, 5); /* every transition after the first frame */
}

static void test_with_detour_train_the_layer_drives_training_and_its_moves_are_learned(void **state)
{
    int32_t a[6];
    app.cfg.detour_train = 1;
    stalled_at_a_boundary(0, a);
    for (int s = 0; s < 6; s++) {
        assert_int_equal(a[s], s < 2 ? 2 : 3); /* as in the greedy run */
    }
    assert_int_equal(model_store.n_updates, 5);
    assert_int_equal(model_store.last_action, 3); /* the layer's, not the policy's 2 */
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
        T(test_each_rejection_is_counted_under_its_first_reason),
        T(test_a_range_above_d_is_counted_and_the_frame_learned_from),
        T(test_a_wrapped_bearing_is_counted_and_steers_as_its_wrapped_value),
        T(test_a_goal_distance_jump_starts_afresh_and_is_counted),
        T(test_a_repeated_step_is_answered_and_learns_nothing),
        T(test_the_frame_after_a_repeat_learns_nothing),
        T(test_no_step_ends_two_updates_when_frames_go_back_and_forth),
        T(test_a_frame_of_an_earlier_episode_is_stale),
        T(test_a_dropped_frame_is_counted_as_a_gap),
        T(test_a_new_episode_at_step_0_is_no_gap),
        T(test_the_frame_after_a_rejected_one_starts_afresh_and_is_no_gap),
        T(test_a_rejected_repeat_counts_as_both),
        T(test_counters_are_listed_by_name),
        T(test_lost_peer_stops_the_motors_and_reports),
        T(test_corrupt_message_is_skipped_and_the_loop_goes_on),
        T(test_saved_parameters_load_back),
        T(test_a_load_tells_the_model_its_parameters_were_written),
        T(test_corrupt_stored_parameters_are_refused_and_kept),
        T(test_nothing_stored_loads_as_no_data),
        T(test_in_a_greedy_run_following_a_boundary_drives_by_its_rule),
        T(test_in_training_the_policy_drives_and_learns_where_the_layer_would_follow),
        T(test_a_random_evaluation_acts_as_with_the_layer_off),
        T(test_with_detour_train_the_layer_drives_training_and_its_moves_are_learned),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
