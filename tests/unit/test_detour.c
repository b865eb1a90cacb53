/* Boundary following for detours (firmware/nav/it2_detour.h). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "nav/it2_detour.h"

#define D 5.0f
enum { LEFT30 = 0, LEFT15 = 1, STRAIGHT = 2, RIGHT15 = 3, RIGHT30 = 4 };

static struct it2_detour detour_on(uint16_t stall)
{
    struct it2_detour_cfg cfg;
    struct it2_detour dt;
    it2_detour_cfg_default(&cfg);
    cfg.stall_steps = stall;
    cfg.progress_m = 0.1f;
    cfg.follow_m = 0.7f;
    cfg.hit_m = 0.3f;
    it2_detour_init(&dt, &cfg);
    it2_detour_reset(&dt, 6.0f);
    return dt;
}

/* State with sector ranges in metres and the goal bearing / pi. */
static void state(float left, float front, float right, float bearing, float x[IT2_N_IN])
{
    x[0] = left / D;
    x[1] = front / D;
    x[2] = right / D;
    x[3] = bearing;
}

/* One step of the layer on state x, the smallest range being its
 * nearest sector's (as it2_scan_min gives it). */
static int step(struct it2_detour *dt, const float x[IT2_N_IN], float d_goal, unsigned *a)
{
    float near = x[0] < x[2] ? x[0] : x[2];
    float d_min = (near < x[1] ? near : x[1]) * D;
    return it2_detour_step(dt, x, D, d_goal, d_min, a);
}

/* Steps at a constant goal distance until the layer takes over; the count. */
static int steps_to_follow(struct it2_detour *dt, const float x[IT2_N_IN], int limit)
{
    unsigned a;
    for (int n = 1; n <= limit; n++) {
        if (step(dt, x, 6.0f, &a)) {
            return n;
        }
    }
    return 0;
}

/* A layer that has just started following, the boundary on its left. */
static struct it2_detour following_left(float x[IT2_N_IN])
{
    struct it2_detour dt = detour_on(5u);
    state(0.7f, 2.0f, 5.0f, -0.3f, x);
    assert_int_equal(steps_to_follow(&dt, x, 10), 5);
    return dt;
}

static void test_off_by_default_never_takes_over(void **state_)
{
    struct it2_detour_cfg cfg;
    struct it2_detour dt;
    float x[IT2_N_IN];
    unsigned a = 99u;
    it2_detour_cfg_default(&cfg);
    assert_int_equal(cfg.stall_steps, 0);
    it2_detour_init(&dt, &cfg);
    state(0.5f, 0.5f, 0.5f, 0.0f, x);
    for (int i = 0; i < 1000; i++) {
        assert_int_equal(step(&dt, x, 6.0f, &a), 0);
    }
    assert_int_equal(a, 99u);
}

static void test_follows_after_stall_steps_without_progress(void **state_)
{
    struct it2_detour dt = detour_on(20u);
    float x[IT2_N_IN];
    state(0.6f, 2.0f, 5.0f, 0.0f, x);
    assert_int_equal(steps_to_follow(&dt, x, 100), 20);
}

static void test_progress_towards_the_goal_postpones_following(void **state_)
{
    struct it2_detour dt = detour_on(20u);
    float x[IT2_N_IN];
    unsigned a;
    state(0.6f, 2.0f, 5.0f, 0.0f, x);
    for (int i = 0; i < 200; i++) {
        assert_int_equal(step(&dt, x, 6.0f - 0.11f * (float)i, &a), 0);
    }
}

static void test_creeping_closer_by_less_than_progress_counts_as_stalled(void **state_)
{
    struct it2_detour dt = detour_on(20u);
    float x[IT2_N_IN];
    unsigned a;
    int n = 0;
    state(0.6f, 2.0f, 5.0f, 0.0f, x);
    while (!step(&dt, x, 6.0f - 0.004f * (float)n, &a) && n < 100) {
        n++;
    }
    assert_int_equal(n, 19); /* 0.076 m in 19 steps: no new best by 0.1 m */
}

static void test_the_nearer_side_is_the_boundary_followed(void **state_)
{
    struct it2_detour dt = detour_on(5u);
    float x[IT2_N_IN];
    state(5.0f, 2.0f, 0.7f, -0.3f, x);
    steps_to_follow(&dt, x, 10);
    assert_int_equal(dt.side, -1);
    dt = following_left(x);
    assert_int_equal(dt.side, 1);
}

static void test_on_a_tie_the_robot_turns_the_way_the_goal_lies(void **state_)
{
    struct it2_detour dt = detour_on(5u);
    float x[IT2_N_IN];
    state(1.5f, 0.9f, 1.5f, 0.3f, x); /* goal on the left: boundary kept right */
    steps_to_follow(&dt, x, 10);
    assert_int_equal(dt.side, -1);
    dt = detour_on(5u);
    state(1.5f, 0.9f, 1.5f, -0.3f, x);
    steps_to_follow(&dt, x, 10);
    assert_int_equal(dt.side, 1);
}

static void test_coming_within_hit_range_follows_at_once(void **state_)
{
    struct it2_detour dt = detour_on(50u);
    float x[IT2_N_IN];
    state(2.0f, 0.29f, 5.0f, 0.0f, x);
    assert_int_equal(steps_to_follow(&dt, x, 100), 1);
    assert_int_equal(dt.side, 1);
}

static void test_just_outside_hit_range_waits_for_the_stall(void **state_)
{
    struct it2_detour dt = detour_on(50u);
    float x[IT2_N_IN];
    state(2.0f, 0.31f, 5.0f, 0.0f, x);
    assert_int_equal(steps_to_follow(&dt, x, 100), 50);
}

static void test_stops_following_once_closer_than_where_it_met_the_boundary(void **state_)
{
    float x[IT2_N_IN];
    unsigned a;
    struct it2_detour dt = following_left(x);
    assert_int_equal(step(&dt, x, 7.5f, &a), 1);  /* away from the goal */
    assert_int_equal(step(&dt, x, 5.95f, &a), 1); /* not by 0.1 m */
    assert_int_equal(step(&dt, x, 5.85f, &a), 0);
}

/* The action of one following step with the boundary on the left. */
static unsigned follow_left(float left, float front)
{
    struct it2_detour dt = detour_on(1u);
    float x[IT2_N_IN];
    unsigned a = 99u;
    state(left, front, 5.0f, -0.3f, x);
    assert_int_equal(step(&dt, x, 6.0f, &a), 1);
    return a;
}

static void test_boundary_ahead_turns_hard_away_from_the_followed_side(void **state_)
{
    assert_int_equal(follow_left(0.7f, 0.75f), RIGHT30);
}

static void test_boundary_too_far_turns_towards_it(void **state_)
{
    assert_int_equal(follow_left(1.0f, 3.0f), LEFT15);
}

static void test_boundary_too_near_turns_away_from_it(void **state_)
{
    assert_int_equal(follow_left(0.5f, 3.0f), RIGHT15);
}

static void test_boundary_at_the_follow_range_goes_straight(void **state_)
{
    assert_int_equal(follow_left(0.75f, 3.0f), STRAIGHT);
}

static void test_lost_boundary_is_a_corner_to_turn_round_then_a_search(void **state_)
{
    struct it2_detour dt = detour_on(1u);
    float x[IT2_N_IN];
    unsigned a;
    state(0.7f, 3.0f, 5.0f, -0.3f, x);
    step(&dt, x, 6.0f, &a);
    state(5.0f, 5.0f, 5.0f, -0.3f, x);
    for (int i = 0; i < 6; i++) {
        assert_int_equal(step(&dt, x, 6.0f, &a), 1);
        assert_int_equal(a, LEFT30);
    }
    assert_int_equal(step(&dt, x, 6.0f, &a), 1);
    assert_int_equal(a, STRAIGHT);
}

static void test_reset_hands_control_back_to_the_policy(void **state_)
{
    float x[IT2_N_IN];
    unsigned a;
    struct it2_detour dt = following_left(x);
    it2_detour_reset(&dt, 6.0f);
    assert_int_equal(dt.side, 0);
    assert_int_equal(step(&dt, x, 6.0f, &a), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_off_by_default_never_takes_over),
        cmocka_unit_test(test_follows_after_stall_steps_without_progress),
        cmocka_unit_test(test_progress_towards_the_goal_postpones_following),
        cmocka_unit_test(test_creeping_closer_by_less_than_progress_counts_as_stalled),
        cmocka_unit_test(test_the_nearer_side_is_the_boundary_followed),
        cmocka_unit_test(test_on_a_tie_the_robot_turns_the_way_the_goal_lies),
        cmocka_unit_test(test_coming_within_hit_range_follows_at_once),
        cmocka_unit_test(test_just_outside_hit_range_waits_for_the_stall),
        cmocka_unit_test(test_stops_following_once_closer_than_where_it_met_the_boundary),
        cmocka_unit_test(test_boundary_ahead_turns_hard_away_from_the_followed_side),
        cmocka_unit_test(test_boundary_too_far_turns_towards_it),
        cmocka_unit_test(test_boundary_too_near_turns_away_from_it),
        cmocka_unit_test(test_boundary_at_the_follow_range_goes_straight),
        cmocka_unit_test(test_lost_boundary_is_a_corner_to_turn_round_then_a_search),
        cmocka_unit_test(test_reset_hands_control_back_to_the_policy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
