/* The safety shield: vetoes the moves the beams say would come too near,
 * and only those. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>

#include "beams.h"
#include "nav/it2_shield.h"

#define D ((float)HAL_RANGE_MAX_M)
#define DEG (3.14159265358979 / 180.0)
/* Actions in the order of IT2_ACTION_DEG. */
enum { LEFT30, LEFT15, STRAIGHT, RIGHT15, RIGHT30 };

static const float q_flat[IT2_N_OUT] = { 0.0f, 0.0f, 0.0f, 0.0f, 0.0f };

static void open_space(float r[HAL_BEAMS])
{
    for (int i = 0; i < HAL_BEAMS; i++) {
        r[i] = D;
    }
}

static struct it2_shield shield(float margin)
{
    struct it2_shield sh;
    struct it2_shield_cfg cfg = { margin };
    it2_shield_init(&sh, &cfg);
    return sh;
}

static void test_off_it_passes_every_action(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.0f);
    float r[HAL_BEAMS];
    open_space(r);
    r[7] = 0.21f; /* a wall touching the front */
    for (unsigned a = 0; a < IT2_N_OUT; a++) {
        assert_int_equal(it2_shield_filter(&sh, r, D, 2.0f, q_flat, a), a);
    }
    assert_int_equal(sh.vetoes, 0);
}

static void test_in_open_space_it_passes_every_action(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.1f);
    float r[HAL_BEAMS];
    open_space(r);
    for (unsigned a = 0; a < IT2_N_OUT; a++) {
        assert_int_equal(it2_shield_filter(&sh, r, D, 2.0f, q_flat, a), a);
    }
    assert_int_equal(sh.vetoes, 0);
}

/* One obstacle point at 0.35 m, beam 2 (64 deg right); 0.1 m a step.
 * Turning 30 deg right ends 0.295 m from it, inside 0.2 + 0.1; 15 deg right
 * ends 0.307 m away, straight 0.320 m. */
static void one_point_right(float r[HAL_BEAMS])
{
    open_space(r);
    r[2] = 0.35f;
}

static void test_a_move_into_the_margin_is_vetoed_for_the_best_admissible_q(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.1f);
    float r[HAL_BEAMS];
    one_point_right(r);
    const float q[IT2_N_OUT] = { 0.0f, 0.0f, 0.5f, 1.0f, 2.0f };
    assert_int_equal(it2_shield_filter(&sh, r, D, 1.0f, q, RIGHT30), RIGHT15);
    assert_int_equal(sh.vetoes, 1);
}

/* Straight ahead at 2 m/s (0.2 m a step) ends 0.295 m from a point 0.495 m
 * ahead: inside 0.2 + 0.1, though the point is beyond the margin now. */
static void test_a_point_a_step_and_a_margin_ahead_still_vetoes_the_step_onto_it(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.1f);
    float r[HAL_BEAMS];
    open_space(r);
    r[HAL_BEAMS / 2] = 0.495f;
    const float q[IT2_N_OUT] = { 0.0f, 0.0f, 1.0f, 0.0f, 0.0f };
    assert_int_not_equal(it2_shield_filter(&sh, r, D, 2.0f, q, STRAIGHT), STRAIGHT);
    assert_int_equal(sh.vetoes, 1);
}

static void test_a_move_that_keeps_the_margin_passes(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.1f);
    float r[HAL_BEAMS];
    one_point_right(r);
    assert_int_equal(it2_shield_filter(&sh, r, D, 1.0f, q_flat, RIGHT15), RIGHT15);
    assert_int_equal(it2_shield_filter(&sh, r, D, 1.0f, q_flat, STRAIGHT), STRAIGHT);
    assert_int_equal(sh.vetoes, 0);
}

static void test_a_slower_robot_may_turn_where_a_fast_one_may_not(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.1f);
    float r[HAL_BEAMS];
    one_point_right(r);
    /* 2 cm a step: the turn ends 0.339 m from the point */
    assert_int_equal(it2_shield_filter(&sh, r, D, 0.2f, q_flat, RIGHT30), RIGHT30);
}

/* Already inside the margin: a move that gets no nearer is allowed, one
 * that closes in is not. Point abeam on the right, 0.25 m. */
static void test_inside_the_margin_only_moves_that_close_in_are_vetoed(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.1f);
    float r[HAL_BEAMS];
    open_space(r);
    r[0] = 0.25f;
    assert_int_equal(it2_shield_filter(&sh, r, D, 1.0f, q_flat, LEFT30), LEFT30);
    assert_int_equal(it2_shield_filter(&sh, r, D, 1.0f, q_flat, STRAIGHT), STRAIGHT);
    assert_int_not_equal(it2_shield_filter(&sh, r, D, 1.0f, q_flat, RIGHT30), RIGHT30);
}

/* A wall x = wall_x across the front, turned by tilt_deg (positive: its
 * right end nearer). */
static void wall_ahead(float r[HAL_BEAMS], double wall_x, double tilt_deg)
{
    open_space(r);
    for (int i = 0; i < HAL_BEAMS; i++) {
        double a = beam_angle_rad(i);
        double c = cos(a + tilt_deg * DEG);
        if (c > 0.1) {
            r[i] = (float)(wall_x * cos(tilt_deg * DEG) / c);
        }
    }
}

/* A wall across the front at 0.25 m, its right end farther: every move
 * closes in, so the robot loiters: the sharpest turn, to the right. */
static void test_with_nothing_admissible_it_turns_sharply_to_the_side_with_more_room(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.1f);
    float r[HAL_BEAMS];
    wall_ahead(r, 0.25, -20.0);
    const float q[IT2_N_OUT] = { 0.0f, 0.0f, 9.0f, 0.0f, 0.0f };
    assert_int_equal(it2_shield_filter(&sh, r, D, 0.5f, q, STRAIGHT), RIGHT30);
    assert_int_equal(sh.vetoes, 1);
    wall_ahead(r, 0.25, 20.0);
    it2_shield_reset(&sh);
    assert_int_equal(it2_shield_filter(&sh, r, D, 0.5f, q, STRAIGHT), LEFT30);
}

/* Once loitering, a move that merely gets no nearer is not enough to end
 * it: only the chosen action keeping the margin is. The point abeam on the
 * right at 0.25 m leaves STRAIGHT admissible by "no nearer" alone. */
static void test_the_loiter_turn_is_held_until_the_chosen_move_keeps_the_margin(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.1f);
    float r[HAL_BEAMS];
    wall_ahead(r, 0.25, -20.0);
    assert_int_equal(it2_shield_filter(&sh, r, D, 0.5f, q_flat, STRAIGHT), RIGHT30);
    open_space(r);
    r[0] = 0.25f;
    r[1] = 0.26f;
    assert_int_equal(it2_shield_filter(&sh, r, D, 0.5f, q_flat, STRAIGHT), RIGHT30);
    assert_int_equal(sh.vetoes, 2);
    open_space(r);
    r[7] = 1.0f;
    assert_int_equal(it2_shield_filter(&sh, r, D, 0.5f, q_flat, STRAIGHT), STRAIGHT);
    assert_int_equal(sh.loiter, IT2_N_OUT);
}

static void test_a_reset_drops_the_held_turn(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.1f);
    float r[HAL_BEAMS];
    wall_ahead(r, 0.25, -20.0);
    assert_int_equal(it2_shield_filter(&sh, r, D, 0.5f, q_flat, STRAIGHT), RIGHT30);
    it2_shield_reset(&sh);
    open_space(r);
    r[0] = 0.25f;
    assert_int_equal(it2_shield_filter(&sh, r, D, 0.5f, q_flat, STRAIGHT), STRAIGHT);
}

static void test_beams_that_saw_nothing_are_no_obstacle(void **state)
{
    (void)state;
    struct it2_shield sh = shield(0.5f);
    float r[HAL_BEAMS];
    open_space(r);
    r[7] = D + 1.0f; /* noise past D: still nothing seen */
    assert_int_equal(it2_shield_filter(&sh, r, D, 2.0f, q_flat, STRAIGHT), STRAIGHT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_off_it_passes_every_action),
        cmocka_unit_test(test_in_open_space_it_passes_every_action),
        cmocka_unit_test(test_a_move_into_the_margin_is_vetoed_for_the_best_admissible_q),
        cmocka_unit_test(test_a_point_a_step_and_a_margin_ahead_still_vetoes_the_step_onto_it),
        cmocka_unit_test(test_a_move_that_keeps_the_margin_passes),
        cmocka_unit_test(test_a_slower_robot_may_turn_where_a_fast_one_may_not),
        cmocka_unit_test(test_inside_the_margin_only_moves_that_close_in_are_vetoed),
        cmocka_unit_test(test_with_nothing_admissible_it_turns_sharply_to_the_side_with_more_room),
        cmocka_unit_test(test_the_loiter_turn_is_held_until_the_chosen_move_keeps_the_margin),
        cmocka_unit_test(test_a_reset_drops_the_held_turn),
        cmocka_unit_test(test_beams_that_saw_nothing_are_no_obstacle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
