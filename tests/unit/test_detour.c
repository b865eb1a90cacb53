/* Boundary following for detours (firmware/nav/it2_detour.h). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>

#include "beams.h"
#include "nav/it2_detour.h"

#define D 5.0f
static const float NONE_BEHIND[2] = { D, D }; /* no edge point beyond the fan */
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

/* Beams that read each sector's range on all five of its beams (beam 0
 * rightmost): a scan with no gap in it. */
static void sector_beams(const float x[IT2_N_IN], float ranges[HAL_BEAMS])
{
    for (int i = 0; i < HAL_BEAMS; i++) {
        int sector = i / HAL_BEAMS_PER_SECTOR; /* 0 right, 1 front, 2 left */
        ranges[i] = x[2 - sector] * D;
    }
}

/* One step of the layer on state x, the beams reading the sectors'
 * ranges and the smallest range being its nearest sector's (as
 * it2_scan_min gives it). */
static int step(struct it2_detour *dt, const float x[IT2_N_IN], float d_goal, unsigned *a)
{
    float ranges[HAL_BEAMS];
    float near = x[0] < x[2] ? x[0] : x[2];
    float d_min = (near < x[1] ? near : x[1]) * D;
    sector_beams(x, ranges);
    return it2_detour_step(dt, ranges, x, D, d_goal, d_min, a);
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

/* A layer that has just started following, the boundary on its left,
 * the goal behind on the right (outside the fan: never free). */
static struct it2_detour following_left(float x[IT2_N_IN])
{
    struct it2_detour dt = detour_on(5u);
    state(0.7f, 2.0f, 5.0f, -0.8f, x);
    assert_int_equal(steps_to_follow(&dt, x, 10), 5);
    return dt;
}

static void test_on_by_default_after_a_hundred_steps(void **state_)
{
    struct it2_detour_cfg cfg;
    it2_detour_cfg_default(&cfg);
    assert_int_equal(cfg.stall_steps, 100);
}

static void test_off_at_zero_stall_steps_never_takes_over(void **state_)
{
    struct it2_detour_cfg cfg;
    struct it2_detour dt;
    float x[IT2_N_IN];
    unsigned a = 99u;
    it2_detour_cfg_default(&cfg);
    cfg.stall_steps = 0u;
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

static void test_with_the_goal_outside_the_fan_the_nearer_side_is_the_boundary_followed(void **state_)
{
    struct it2_detour dt = detour_on(5u);
    float x[IT2_N_IN];
    state(5.0f, 2.0f, 0.7f, 0.8f, x);
    steps_to_follow(&dt, x, 10);
    assert_int_equal(dt.side, -1);
    dt = following_left(x);
    assert_int_equal(dt.side, 1);
}

static void test_the_follow_goes_round_the_end_of_the_obstacle_the_fan_shows(void **state_)
{
    struct it2_detour dt = detour_on(5u);
    float x[IT2_N_IN];
    /* the goal 54 deg right behind the right sector's boundary, which runs
     * on out of the fan; its left end meets open space at the front */
    state(5.0f, 2.0f, 0.7f, -0.3f, x);
    steps_to_follow(&dt, x, 10);
    assert_int_equal(dt.side, -1); /* round the left end: the boundary on the right */
}

static void test_with_no_end_in_sight_the_robot_turns_the_way_the_goal_lies(void **state_)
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

static void test_within_hit_range_follows_after_half_a_stall(void **state_)
{
    struct it2_detour dt = detour_on(50u);
    float x[IT2_N_IN];
    state(2.0f, 0.29f, 5.0f, 0.0f, x);
    assert_int_equal(steps_to_follow(&dt, x, 100), 25);
    assert_int_equal(dt.side, 1);
}

static void test_within_hit_range_while_gaining_on_the_goal_is_left_to_the_policy(void **state_)
{
    struct it2_detour dt = detour_on(50u);
    float x[IT2_N_IN], ranges[HAL_BEAMS];
    unsigned a;
    state(2.0f, 0.29f, 5.0f, 0.0f, x);
    sector_beams(x, ranges);
    it2_detour_reset(&dt, 20.0f);
    for (int n = 1; n < 100; n++) { /* 0.11 m closer each step */
        assert_int_equal(it2_detour_step(&dt, ranges, x, D, 20.0f - 0.11f * (float)n, 0.29f, &a), 0);
    }
}

static void test_a_stall_with_the_goal_free_is_left_to_the_policy(void **state_)
{
    struct it2_detour dt = detour_on(20u);
    float x[IT2_N_IN];
    state(0.6f, 5.0f, 5.0f, 0.0f, x); /* the goal 4 m ahead, nothing in the way */
    unsigned a = 99u;
    for (int i = 0; i < 100; i++) {
        assert_int_equal(step(&dt, x, 4.0f, &a), 0);
    }
}

static void test_just_outside_hit_range_waits_for_the_stall(void **state_)
{
    struct it2_detour dt = detour_on(50u);
    float x[IT2_N_IN];
    state(2.0f, 0.31f, 5.0f, 0.0f, x);
    assert_int_equal(steps_to_follow(&dt, x, 100), 50);
}

static void test_following_goes_on_while_the_goal_is_blocked_close_ahead(void **state_)
{
    float x[IT2_N_IN];
    unsigned a;
    struct it2_detour dt = following_left(x);
    state(0.7f, 1.0f, 5.0f, 0.0f, x); /* closer than where it met the boundary, a wall 1 m ahead */
    assert_int_equal(step(&dt, x, 5.5f, &a), 1);
    assert_int_equal(dt.side, 1);
}

static void test_stops_following_once_closer_than_where_it_met_the_boundary(void **state_)
{
    float x[IT2_N_IN];
    unsigned a;
    struct it2_detour dt = following_left(x);
    state(0.7f, 2.0f, 5.0f, 0.0f, x); /* free within 2 follow_m, blocked beyond */
    assert_int_equal(step(&dt, x, 7.7f, &a), 1);  /* away from the goal */
    assert_int_equal(step(&dt, x, 7.65f, &a), 1); /* no nearer than the best by way of it */
    assert_int_equal(step(&dt, x, 5.85f, &a), 1);
    assert_int_equal(dt.side, 0);
    assert_int_equal(a, STRAIGHT); /* on at the goal: the way is free within 2 follow_m */
}

static void test_stops_following_once_the_free_way_reaches_nearer_than_the_best(void **state_)
{
    float x[IT2_N_IN];
    unsigned a;
    struct it2_detour dt = following_left(x);
    state(0.7f, 5.0f, 5.0f, 0.0f, x); /* the goal ahead, free as far as the beams see */
    assert_int_equal(step(&dt, x, 7.5f, &a), 1); /* 2.5 m at most from it by that way */
    assert_int_equal(dt.side, 0);
    assert_int_equal(a, STRAIGHT); /* straight at the goal */
}

static void test_after_a_detour_the_policy_acts_once_the_way_is_blocked(void **state_)
{
    float x[IT2_N_IN];
    unsigned a;
    struct it2_detour dt = following_left(x);
    state(0.7f, 5.0f, 5.0f, 0.0f, x);
    assert_int_equal(step(&dt, x, 7.5f, &a), 1);
    state(0.7f, 1.0f, 5.0f, 0.0f, x);
    assert_int_equal(step(&dt, x, 7.4f, &a), 0);
    assert_int_equal(dt.homing, 0);
}

static void test_after_a_detour_it_drives_on_at_the_goal_while_the_way_is_free_within_reach(void **state_)
{
    float x[IT2_N_IN];
    unsigned a = 99u;
    struct it2_detour dt = following_left(x);
    state(0.7f, 5.0f, 5.0f, 0.0f, x);
    assert_int_equal(step(&dt, x, 7.5f, &a), 1);
    state(0.7f, 2.0f, 5.0f, 0.0f, x); /* free within 2 follow_m, blocked beyond */
    assert_int_equal(step(&dt, x, 7.4f, &a), 1);
    assert_int_equal(a, STRAIGHT);
    assert_int_equal(dt.homing, 1);
}

/* A follow with the boundary on the left that ended at 7.5 m from the goal
 * (the way there free), then the policy's, the way blocked again. */
static struct it2_detour after_a_follow_on_the_left(float x[IT2_N_IN])
{
    unsigned a;
    struct it2_detour dt = following_left(x);
    state(0.7f, 5.0f, 5.0f, 0.0f, x);
    assert_int_equal(step(&dt, x, 7.5f, &a), 1);
    assert_int_equal(dt.side, 0);
    state(0.7f, 1.0f, 5.0f, 0.0f, x);
    assert_int_equal(step(&dt, x, 7.4f, &a), 0);
    return dt;
}

static void test_a_follow_met_no_nearer_than_the_last_one_goes_the_other_way_round(void **state_)
{
    float x[IT2_N_IN];
    struct it2_detour dt = after_a_follow_on_the_left(x);
    state(0.7f, 2.0f, 5.0f, -0.8f, x); /* the boundary where the last one met it */
    assert_true(steps_to_follow(&dt, x, 10) > 0);
    assert_int_equal(dt.side, -1); /* the nearer boundary is on the left: the rule alone says 1 */
}

static void test_a_follow_met_nearer_than_the_last_one_keeps_to_the_rule(void **state_)
{
    float x[IT2_N_IN];
    unsigned a;
    int n = 0;
    struct it2_detour dt = after_a_follow_on_the_left(x);
    state(0.7f, 2.0f, 5.0f, -0.8f, x);
    while (!step(&dt, x, 5.5f, &a) && n < 10) { /* 0.5 m nearer than the last met it */
        n++;
    }
    assert_true(n < 10);
    assert_int_equal(dt.side, 1);
}

/* The action of one following step with the boundary on the left. */
static unsigned follow_left(float left, float front)
{
    struct it2_detour dt = detour_on(1u);
    float x[IT2_N_IN];
    unsigned a = 99u;
    state(left, front, 5.0f, -0.8f, x);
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
    state(0.7f, 3.0f, 5.0f, -0.8f, x);
    step(&dt, x, 6.0f, &a);
    state(5.0f, 5.0f, 5.0f, -0.8f, x);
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

/* ---- gaps ---- */

static float beam_rad(int i)
{
    return (float)beam_angle_rad(i);
}

/* A wall across the heading dist metres ahead, open between y_lo and
 * y_hi (left positive); beams through the opening or past the wall see
 * nothing. */
static void wall_ahead(float dist, float y_lo, float y_hi, float ranges[HAL_BEAMS])
{
    for (int i = 0; i < HAL_BEAMS; i++) {
        float c = cosf(beam_rad(i)), s = sinf(beam_rad(i));
        float t = c > 1e-6f ? dist / c : 2.0f * D;
        float y = t * s;
        ranges[i] = (t > D || (y > y_lo && y < y_hi)) ? D : t;
    }
}

/* A wall along the heading dist metres to the left, open between x_lo and
 * x_hi ahead. */
static void wall_left(float dist, float x_lo, float x_hi, float ranges[HAL_BEAMS])
{
    for (int i = 0; i < HAL_BEAMS; i++) {
        float c = cosf(beam_rad(i)), s = sinf(beam_rad(i));
        float t = s > 1e-6f ? dist / s : 2.0f * D;
        float x = t * c;
        ranges[i] = (t > D || (x > x_lo && x < x_hi)) ? D : t;
    }
}

static float min_range(const float ranges[HAL_BEAMS])
{
    float m = D;
    for (int i = 0; i < HAL_BEAMS; i++) {
        m = ranges[i] < m ? ranges[i] : m;
    }
    return m;
}

/* The network state of a scan: each sector's smallest range. */
static void sectors_of(const float ranges[HAL_BEAMS], float bearing, float x[IT2_N_IN])
{
    for (int s = 0; s < 3; s++) {
        float m = D;
        for (int i = s * HAL_BEAMS_PER_SECTOR; i < (s + 1) * HAL_BEAMS_PER_SECTOR; i++) {
            m = ranges[i] < m ? ranges[i] : m;
        }
        x[2 - s] = m / D;
    }
    x[3] = bearing;
}

static const float keep = 0.3f; /* robot radius 0.2 m + the shield's 0.1 m */

static void test_a_gap_wider_than_the_robot_and_its_margins_is_found(void **state_)
{
    float r[HAL_BEAMS];
    struct it2_gap gap;
    const struct it2_detour dt = detour_on(20u);
    wall_ahead(1.0f, -0.5f, 0.5f, r);
    assert_int_equal(it2_detour_gap(&dt, r, NONE_BEHIND, D, keep, 6.0f, 0.0f, 5.9f, &gap), 1);
    assert_true(gap.aim_x > 1.0f);              /* beyond the wall */
    assert_true(fabsf(gap.aim_y) < 0.15f);      /* through the opening's middle */
}

static void test_a_gap_narrower_than_the_robot_and_its_margins_is_refused(void **state_)
{
    float r[HAL_BEAMS];
    struct it2_gap gap;
    const struct it2_detour dt = detour_on(20u);
    wall_ahead(1.0f, -0.24f, 0.24f, r); /* the dead end's 0.48 m */
    assert_int_equal(it2_detour_gap(&dt, r, NONE_BEHIND, D, keep, 6.0f, 0.0f, 5.9f, &gap), 0);
}

static void test_a_concave_corner_is_no_gap(void **state_)
{
    float ahead[HAL_BEAMS], left[HAL_BEAMS], r[HAL_BEAMS];
    struct it2_gap gap;
    const struct it2_detour dt = detour_on(20u);
    wall_ahead(0.8f, 10.0f, 10.0f, ahead); /* no opening */
    wall_left(0.8f, 10.0f, 10.0f, left);
    for (int i = 0; i < HAL_BEAMS; i++) {
        r[i] = ahead[i] < left[i] ? ahead[i] : left[i];
    }
    assert_int_equal(it2_detour_gap(&dt, r, NONE_BEHIND, D, keep, 6.0f, 3.0f, 6.6f, &gap), 0);
}

static void test_a_gap_showing_nothing_nearer_the_goal_is_not_taken(void **state_)
{
    float r[HAL_BEAMS];
    struct it2_gap gap;
    const struct it2_detour dt = detour_on(20u);
    wall_ahead(1.0f, -0.5f, 0.5f, r);
    /* the goal 6 m behind: nothing seen through the gap is within 5.9 m */
    assert_int_equal(it2_detour_gap(&dt, r, NONE_BEHIND, D, keep, -6.0f, 0.0f, 5.9f, &gap), 0);
    assert_int_equal(it2_detour_gap(&dt, r, NONE_BEHIND, D, keep, -6.0f, 0.0f, 7.5f, &gap), 1);
}

static void test_following_turns_into_a_passable_gap_towards_the_goal(void **state_)
{
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a = 99u;
    struct it2_detour dt = following_left(x);
    wall_left(0.7f, 0.5f, 1.5f, r); /* the followed wall opens ahead-left */
    sectors_of(r, 0.25f, x);        /* the goal 45 deg left, beyond the wall */
    assert_int_equal(it2_detour_step(&dt, r, x, D, 6.0f, min_range(r), &a), 1);
    assert_int_equal(a, LEFT30);
    assert_int_equal(dt.through, 1);
}

static void test_following_passes_a_gap_too_narrow_for_the_robot(void **state_)
{
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a = 99u;
    struct it2_detour dt = following_left(x);
    wall_left(0.7f, 0.8f, 1.2f, r); /* 0.4 m */
    sectors_of(r, 0.25f, x);
    assert_int_equal(it2_detour_step(&dt, r, x, D, 6.0f, min_range(r), &a), 1);
    assert_int_equal(dt.through, 0);
    assert_int_equal(dt.side, 1); /* still following */
}

/* A follow that has taken the robot into the mouth of a 1 m gap ahead
 * (dt.through 2); then its edges leave the fan: nothing in sight. */
static struct it2_detour in_a_gap_out_of_sight(float r[HAL_BEAMS], float x[IT2_N_IN])
{
    unsigned a;
    struct it2_detour dt = following_left(x);
    wall_ahead(0.3f, -0.5f, 0.5f, r);
    sectors_of(r, 0.25f, x); /* the goal 45 deg left: no straight way through */
    assert_int_equal(it2_detour_step(&dt, r, x, D, 6.0f, min_range(r), &a), 1);
    assert_int_equal(dt.through, 2);
    it2_detour_drove(&dt, STRAIGHT, 0.3f);
    for (int i = 0; i < HAL_BEAMS; i++) {
        r[i] = D;
    }
    sectors_of(r, 0.0f, x);
    return dt;
}

static void test_in_a_gap_out_of_sight_it_steers_on_for_the_point_beyond(void **state_)
{
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a = 99u;
    struct it2_detour dt = in_a_gap_out_of_sight(r, x);
    assert_int_equal(it2_detour_step(&dt, r, x, D, 5.9f, D, &a), 1);
    assert_int_equal(a, STRAIGHT); /* the point beyond lies straight ahead */
    assert_int_equal(dt.side, 1);
}

static void test_past_the_point_beyond_the_gap_the_detour_ends_straight_at_the_goal(void **state_)
{
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a;
    struct it2_detour dt = in_a_gap_out_of_sight(r, x);
    it2_detour_drove(&dt, STRAIGHT, 1.2f);
    assert_int_equal(it2_detour_step(&dt, r, x, D, 5.9f, D, &a), 1);
    assert_int_equal(a, STRAIGHT); /* the goal ahead, nothing in the way */
    assert_int_equal(dt.side, 0);
    assert_int_equal(dt.through, 0);
}

static void test_a_detour_ended_through_a_gap_waits_a_whole_stall_to_follow_again(void **state_)
{
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a;
    struct it2_detour dt = in_a_gap_out_of_sight(r, x);
    for (int n = 0; n < 6; n++) { /* on through the gap, no nearer the goal */
        assert_int_equal(it2_detour_step(&dt, r, x, D, 6.0f, D, &a), 1);
        it2_detour_drove(&dt, STRAIGHT, 0.05f);
    }
    it2_detour_drove(&dt, STRAIGHT, 1.2f);
    assert_int_equal(it2_detour_step(&dt, r, x, D, 6.0f, D, &a), 1);
    assert_int_equal(dt.side, 0);
    /* beyond it, an obstacle across the goal's way: the policy's turn for
     * a whole stall, not a follow at once for the stall the gap took */
    state(2.0f, 1.0f, 2.0f, 0.0f, x);
    assert_int_equal(steps_to_follow(&dt, x, 10), 5);
}

/* One step beside the wall 0.7 m to the left, open between x_lo and x_hi
 * ahead, the goal at bearing / pi: 1 if the layer drove. */
static int step_beside_an_opening(struct it2_detour *dt, float x_lo, float x_hi, float bearing)
{
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a;
    wall_left(0.7f, x_lo, x_hi, r);
    sectors_of(r, bearing, x);
    return it2_detour_step(dt, r, x, D, 6.0f, min_range(r), &a);
}

static void test_a_gap_lost_from_short_of_it_leaves_the_follow_going(void **state_)
{
    float x[IT2_N_IN];
    unsigned a;
    struct it2_detour dt = following_left(x);
    (void)step_beside_an_opening(&dt, 0.5f, 1.5f, 0.25f);
    assert_int_equal(dt.through, 1);
    state(0.7f, 3.0f, 5.0f, 0.25f, x); /* the wall again, no gap */
    assert_int_equal(step(&dt, x, 6.0f, &a), 1);
    assert_int_equal(dt.side, 1);
    assert_int_equal(dt.through, 0);
}

static void test_a_gap_lost_from_sight_short_of_it_is_steered_on_for_while_its_way_reads_open(void **state_)
{
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a = 99u;
    struct it2_detour dt = following_left(x);
    (void)step_beside_an_opening(&dt, 0.5f, 1.5f, 0.25f);
    assert_int_equal(dt.through, 1);
    it2_detour_drove(&dt, STRAIGHT, 0.1f);
    /* the next frame shows the opening a slot only the beam towards the
     * point beyond it (61 deg left) passes: no gap in it, the way there open */
    wall_left(0.7f, 0.25f, 0.45f, r);
    sectors_of(r, 0.25f, x);
    assert_int_equal(it2_detour_step(&dt, r, x, D, 6.0f, min_range(r), &a), 1);
    assert_int_equal(a, LEFT30);
    assert_int_equal(dt.through, 1);
    assert_int_equal(dt.side, 1);
}

static void test_an_edge_just_behind_the_fan_bounds_a_gap_beside_the_robot(void **state_)
{
    float r[HAL_BEAMS];
    const float behind[2] = { D, 0.7018f }; /* the wall's end at (-0.05, 0.7) */
    struct it2_gap gap;
    const struct it2_detour dt = detour_on(20u);
    wall_left(0.7f, -0.05f, 0.95f, r); /* abeam of the opening: the left end beam sees through */
    assert_int_equal(it2_detour_gap(&dt, r, NONE_BEHIND, D, keep, 0.45f, 4.0f, 5.9f, &gap), 0);
    assert_int_equal(it2_detour_gap(&dt, r, behind, D, keep, 0.45f, 4.0f, 5.9f, &gap), 1);
    assert_true(gap.aim_y > 0.7f); /* beyond the wall */
}

/* Following the wall on the left, its end beam hitting it; the robot then
 * drives `ahead` metres straight on, and the beam sees through an opening
 * that began just ahead of the point it hit: does the gap rule steer for
 * it (dt.through)? */
static int gap_after_the_edge_passed_behind(struct it2_detour *dt, float ahead)
{
    (void)step_beside_an_opening(dt, 0.03f, 1.03f, 0.45f);
    it2_detour_drove(dt, STRAIGHT, ahead);
    assert_int_equal(step_beside_an_opening(dt, 0.03f - ahead, 1.03f - ahead, 0.45f), 1);
    return dt->through;
}

static void test_an_edge_the_end_beam_hit_stands_once_it_is_behind_the_fan(void **state_)
{
    float x[IT2_N_IN];
    struct it2_detour dt = following_left(x);
    assert_int_equal(gap_after_the_edge_passed_behind(&dt, 0.08f), 1);
}

static void test_an_edge_more_than_a_beam_spacing_behind_is_forgotten(void **state_)
{
    float x[IT2_N_IN];
    struct it2_detour dt = following_left(x);
    assert_int_equal(gap_after_the_edge_passed_behind(&dt, 0.3f), 0); /* 23 deg behind */
}

static void test_a_reset_forgets_the_edges_behind_the_fan(void **state_)
{
    float x[IT2_N_IN];
    struct it2_detour dt = following_left(x);
    (void)step_beside_an_opening(&dt, 0.03f, 1.03f, 0.45f);
    assert_int_not_equal(dt.behind_seen, 0);
    it2_detour_reset(&dt, 6.0f);
    assert_int_equal(dt.behind_seen, 0);
}

static void test_a_blocked_goal_steers_for_a_gap_after_half_a_stall(void **state_)
{
    struct it2_detour dt = detour_on(50u);
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a = 99u;
    wall_ahead(1.0f, 0.6f, 1.6f, r); /* the goal ahead behind the wall, a gap to the left */
    sectors_of(r, 0.0f, x);
    for (int i = 1; i < 25; i++) {
        assert_int_equal(it2_detour_step(&dt, r, x, D, 6.0f, min_range(r), &a), 0);
    }
    assert_int_equal(it2_detour_step(&dt, r, x, D, 6.0f, min_range(r), &a), 1);
    assert_true(a == LEFT30 || a == LEFT15);
    assert_int_equal(dt.side, 0); /* no detour under way */
}

static void test_a_goal_not_blocked_nearby_leaves_the_gap_to_the_policy(void **state_)
{
    struct it2_detour dt = detour_on(50u);
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a = 99u;
    wall_ahead(1.5f, 0.6f, 1.6f, r); /* the goal beam reads 1.5 m: beyond 2 follow_m */
    sectors_of(r, 0.0f, x);
    assert_int_equal(it2_detour_step(&dt, r, x, D, 6.0f, min_range(r), &a), 0);
    assert_int_equal(a, 99u);
}

static void test_a_beam_grazing_an_edge_is_no_way_for_the_robot(void **state_)
{
    float x[IT2_N_IN], r[HAL_BEAMS];
    unsigned a;
    struct it2_detour dt = following_left(x);
    /* a wall 1 m ahead, the goal beam alone seeing past it: a slot the
     * ray passes, the robot's disc not */
    for (int i = 0; i < HAL_BEAMS; i++) {
        r[i] = i == 7 ? D : 1.0f / cosf(beam_rad(i)) < D ? 1.0f / cosf(beam_rad(i)) : D;
    }
    sectors_of(r, 0.0f, x);
    x[0] = 0.7f / D; /* the followed wall on the left */
    assert_int_equal(it2_detour_step(&dt, r, x, D, 5.0f, 0.7f, &a), 1);
    assert_int_equal(dt.side, 1); /* not free: the follow goes on */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_on_by_default_after_a_hundred_steps),
        cmocka_unit_test(test_off_at_zero_stall_steps_never_takes_over),
        cmocka_unit_test(test_follows_after_stall_steps_without_progress),
        cmocka_unit_test(test_progress_towards_the_goal_postpones_following),
        cmocka_unit_test(test_creeping_closer_by_less_than_progress_counts_as_stalled),
        cmocka_unit_test(test_with_the_goal_outside_the_fan_the_nearer_side_is_the_boundary_followed),
        cmocka_unit_test(test_the_follow_goes_round_the_end_of_the_obstacle_the_fan_shows),
        cmocka_unit_test(test_with_no_end_in_sight_the_robot_turns_the_way_the_goal_lies),
        cmocka_unit_test(test_within_hit_range_follows_after_half_a_stall),
        cmocka_unit_test(test_within_hit_range_while_gaining_on_the_goal_is_left_to_the_policy),
        cmocka_unit_test(test_a_stall_with_the_goal_free_is_left_to_the_policy),
        cmocka_unit_test(test_just_outside_hit_range_waits_for_the_stall),
        cmocka_unit_test(test_following_goes_on_while_the_goal_is_blocked_close_ahead),
        cmocka_unit_test(test_stops_following_once_closer_than_where_it_met_the_boundary),
        cmocka_unit_test(test_stops_following_once_the_free_way_reaches_nearer_than_the_best),
        cmocka_unit_test(test_after_a_detour_the_policy_acts_once_the_way_is_blocked),
        cmocka_unit_test(test_after_a_detour_it_drives_on_at_the_goal_while_the_way_is_free_within_reach),
        cmocka_unit_test(test_a_follow_met_no_nearer_than_the_last_one_goes_the_other_way_round),
        cmocka_unit_test(test_a_follow_met_nearer_than_the_last_one_keeps_to_the_rule),
        cmocka_unit_test(test_a_beam_grazing_an_edge_is_no_way_for_the_robot),
        cmocka_unit_test(test_boundary_ahead_turns_hard_away_from_the_followed_side),
        cmocka_unit_test(test_boundary_too_far_turns_towards_it),
        cmocka_unit_test(test_boundary_too_near_turns_away_from_it),
        cmocka_unit_test(test_boundary_at_the_follow_range_goes_straight),
        cmocka_unit_test(test_lost_boundary_is_a_corner_to_turn_round_then_a_search),
        cmocka_unit_test(test_reset_hands_control_back_to_the_policy),
        cmocka_unit_test(test_a_gap_wider_than_the_robot_and_its_margins_is_found),
        cmocka_unit_test(test_a_gap_narrower_than_the_robot_and_its_margins_is_refused),
        cmocka_unit_test(test_a_concave_corner_is_no_gap),
        cmocka_unit_test(test_a_gap_showing_nothing_nearer_the_goal_is_not_taken),
        cmocka_unit_test(test_following_turns_into_a_passable_gap_towards_the_goal),
        cmocka_unit_test(test_following_passes_a_gap_too_narrow_for_the_robot),
        cmocka_unit_test(test_in_a_gap_out_of_sight_it_steers_on_for_the_point_beyond),
        cmocka_unit_test(test_past_the_point_beyond_the_gap_the_detour_ends_straight_at_the_goal),
        cmocka_unit_test(test_a_detour_ended_through_a_gap_waits_a_whole_stall_to_follow_again),
        cmocka_unit_test(test_a_gap_lost_from_short_of_it_leaves_the_follow_going),
        cmocka_unit_test(test_a_gap_lost_from_sight_short_of_it_is_steered_on_for_while_its_way_reads_open),
        cmocka_unit_test(test_an_edge_just_behind_the_fan_bounds_a_gap_beside_the_robot),
        cmocka_unit_test(test_an_edge_the_end_beam_hit_stands_once_it_is_behind_the_fan),
        cmocka_unit_test(test_an_edge_more_than_a_beam_spacing_behind_is_forgotten),
        cmocka_unit_test(test_a_reset_forgets_the_edges_behind_the_fan),
        cmocka_unit_test(test_a_blocked_goal_steers_for_a_gap_after_half_a_stall),
        cmocka_unit_test(test_a_goal_not_blocked_nearby_leaves_the_gap_to_the_policy),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
