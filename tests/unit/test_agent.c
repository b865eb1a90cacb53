/* The Q-learning agent and its policy, over a linear stub model. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>

#include "agent/it2_agent.h"
#include "agent/it2_policy.h"
#include "it2_err.h"
#include "stub_model.h"

static const float x0[IT2_N_IN] = {0.5f, 0.2f, 0.9f, -0.3f};
static const float x1[IT2_N_IN] = {0.4f, 0.3f, 0.8f, 0.1f};

static void agent_decaying(struct it2_agent *ag, struct stub_model *m,
                           const float b[IT2_N_OUT], int sarsa, float decay)
{
    struct it2_model model;
    struct it2_agent_cfg cfg;
    stub_model_init(m, b, &model);
    it2_agent_cfg_default(&cfg);
    cfg.sarsa = (uint8_t)sarsa;
    cfg.rate_decay = decay;
    it2_agent_init(ag, &model, &cfg, 1234u);
}

static void agent_with(struct it2_agent *ag, struct stub_model *m,
                       const float b[IT2_N_OUT], int sarsa)
{
    agent_decaying(ag, m, b, sarsa, IT2_RATE_DECAY_EPISODES);
}

/* n episodes of two steps each, learning or not. */
static void run_episodes(struct it2_agent *ag, int n, int learn)
{
    unsigned a;
    for (int i = 0; i < n; i++) {
        it2_agent_step(ag, x0, 0.0f, learn, 1, &a);
        it2_agent_end(ag, x1, 0.3f, 1, learn);
    }
}

static void test_greedy_picks_the_largest_q(void **state)
{
    const float q[IT2_N_OUT] = {0.1f, -2.0f, 0.7f, 0.69f, 0.0f};
    assert_int_equal(it2_policy_greedy(q), 2);
}

static void test_greedy_ties_go_to_the_lowest_index(void **state)
{
    const float q[IT2_N_OUT] = {0.1f, 0.5f, 0.2f, 0.5f, 0.5f};
    assert_int_equal(it2_policy_greedy(q), 1);
}

static void test_egreedy_frequencies_match_085_greedy(void **state)
{
    const float q[IT2_N_OUT] = {0.0f, 0.0f, 0.0f, 1.0f, 0.0f};
    struct it2_rng rng;
    it2_rng_seed(&rng, 99u);
    int count[IT2_N_OUT] = {0};
    const int n = 200000;
    for (int i = 0; i < n; i++) {
        count[it2_policy_egreedy(q, 0.15f, &rng)]++;
    }
    /* epsilon 0.15: greedy 0.85 + 0.15 / 5 = 0.88; every other action 0.03 */
    for (int a = 0; a < IT2_N_OUT; a++) {
        double p = (a == 3) ? 0.88 : 0.03;
        double sd = sqrt(p * (1.0 - p) / n);
        assert_true(fabs((double)count[a] / n - p) < 5.0 * sd);
    }
}

static void test_egreedy_with_epsilon_zero_never_explores(void **state)
{
    const float q[IT2_N_OUT] = {0.0f, 2.0f, 0.0f, 1.0f, 0.0f};
    struct it2_rng rng;
    it2_rng_seed(&rng, 5u);
    for (int i = 0; i < 10000; i++) {
        assert_int_equal(it2_policy_egreedy(q, 0.0f, &rng), 1);
    }
}

static void test_same_seed_gives_the_same_action_sequence(void **state)
{
    struct it2_agent a, b;
    struct stub_model ma, mb;
    agent_with(&a, &ma, NULL, 0);
    agent_with(&b, &mb, NULL, 0);
    int differs_from_constant = 0;
    unsigned first = 99;
    for (int i = 0; i < 500; i++) {
        const float *x = (i % 2) ? x1 : x0;
        unsigned ua, ub;
        assert_int_equal(it2_agent_step(&a, x, 0.01f * (float)(i % 7), 1, 1, &ua), IT2_OK);
        assert_int_equal(it2_agent_step(&b, x, 0.01f * (float)(i % 7), 1, 1, &ub), IT2_OK);
        assert_int_equal(ua, ub);
        if (first == 99) {
            first = ua;
        }
        differs_from_constant |= ua != first;
    }
    assert_true(differs_from_constant);
}

static void test_first_step_of_an_episode_does_not_learn(void **state)
{
    struct it2_agent ag;
    struct stub_model m;
    unsigned a;
    agent_with(&ag, &m, NULL, 0);
    it2_agent_step(&ag, x0, 1.0f, 1, 1, &a);
    assert_int_equal(m.n_updates, 0);
}

static void test_qlearning_target_bootstraps_from_the_max_q(void **state)
{
    const float b[IT2_N_OUT] = {0.1f, 0.4f, -0.2f, 0.3f, 0.0f};
    struct it2_agent ag;
    struct stub_model m;
    unsigned a0, a1;
    agent_with(&ag, &m, b, 0);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a0);
    it2_agent_step(&ag, x1, 0.25f, 1, 0, &a1);
    assert_int_equal(m.n_updates, 1);
    assert_int_equal(m.last_action, a0);
    assert_float_equal(m.last_target, 0.25f + 0.9f * 0.4f, 1e-6f);
    assert_float_equal(m.last_x[3], x0[3], 0.0f);
}

static void test_sarsa_target_bootstraps_from_the_action_taken(void **state)
{
    const float b[IT2_N_OUT] = {0.1f, 0.4f, -0.2f, 0.3f, 0.0f};
    struct it2_agent ag;
    struct stub_model m;
    unsigned a0, a1 = 0;
    agent_with(&ag, &m, b, 1);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a0);
    /* Explore until the action taken is not the greedy one. */
    for (int i = 0; i < 200; i++) {
        it2_agent_reset(&ag);
        m.n_updates = 0;
        it2_agent_step(&ag, x0, 0.0f, 1, 0, &a0);
        it2_agent_step(&ag, x1, 0.25f, 1, 1, &a1);
        if (a1 != 1) {
            break;
        }
    }
    assert_true(a1 != 1);
    float q_next = m.b[a1];
    assert_float_equal(m.last_target, 0.25f + 0.9f * q_next, 1e-6f);
}

static void test_terminal_step_target_is_the_reward_alone(void **state)
{
    const float b[IT2_N_OUT] = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
    struct it2_agent ag;
    struct stub_model m;
    unsigned a;
    agent_with(&ag, &m, b, 0);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    assert_int_equal(it2_agent_end(&ag, x1, -0.3f, 1, 1), IT2_OK);
    assert_float_equal(m.last_target, -0.3f, 0.0f);
    assert_false(ag.has_prev);
}

static void test_timeout_bootstraps_from_the_last_state(void **state)
{
    const float b[IT2_N_OUT] = {0.5f, 0.2f, 0.1f, 0.0f, 0.6f};
    struct it2_agent ag;
    struct stub_model m;
    unsigned a;
    agent_with(&ag, &m, b, 0);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    it2_agent_end(&ag, x1, 0.05f, 0, 1);
    assert_float_equal(m.last_target, 0.05f + 0.9f * 0.6f, 1e-6f);
}

static void test_a_greedy_action_is_not_marked_explored(void **state)
{
    const float b[IT2_N_OUT] = {0.1f, 0.4f, -0.2f, 0.3f, 0.0f};
    struct it2_agent ag;
    struct stub_model m;
    unsigned a;
    agent_with(&ag, &m, b, 0);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    it2_agent_step(&ag, x1, 0.0f, 1, 0, &a);
    assert_int_equal(m.n_updates, 1);
    assert_int_equal(m.last_explored, 0);
    assert_int_equal(m.last_end, 0);
}

static void test_an_exploratory_action_marks_its_transition_explored(void **state)
{
    const float b[IT2_N_OUT] = {0.1f, 0.4f, -0.2f, 0.3f, 0.0f};
    struct it2_agent ag;
    struct stub_model m;
    unsigned a = 1;
    agent_with(&ag, &m, b, 0);
    /* Explore until the action taken is not the greedy one (1). */
    for (int i = 0; i < 200 && a == 1; i++) {
        it2_agent_reset(&ag);
        it2_agent_step(&ag, x0, 0.0f, 1, 1, &a);
    }
    assert_true(a != 1);
    it2_agent_step(&ag, x1, 0.0f, 1, 0, &a);
    assert_int_equal(m.last_explored, 1);
}

static void test_a_replaced_action_is_explored_unless_it_is_the_greedy_one(void **state)
{
    const float b[IT2_N_OUT] = {0.1f, 0.4f, -0.2f, 0.3f, 0.0f};
    struct it2_agent ag;
    struct stub_model m;
    unsigned a;
    agent_with(&ag, &m, b, 0);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    it2_agent_override(&ag, 3u);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    assert_int_equal(m.last_action, 3u);
    assert_int_equal(m.last_explored, 1);
    it2_agent_override(&ag, 1u);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    assert_int_equal(m.last_action, 1u);
    assert_int_equal(m.last_explored, 0);
}

static void test_the_last_transition_of_an_episode_is_marked_its_end(void **state)
{
    struct it2_agent ag;
    struct stub_model m;
    unsigned a;
    agent_with(&ag, &m, NULL, 0);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    it2_agent_end(&ag, x1, 0.05f, 0, 1);
    assert_int_equal(m.last_end, 1);
    assert_float_equal(m.last_reward, 0.05f, 0.0f);
}

static void test_no_update_when_learning_is_off(void **state)
{
    struct it2_agent ag;
    struct stub_model m;
    unsigned a;
    agent_with(&ag, &m, NULL, 0);
    for (int i = 0; i < 10; i++) {
        it2_agent_step(&ag, (i % 2) ? x1 : x0, 1.0f, 0, 1, &a);
    }
    it2_agent_end(&ag, x0, 1.0f, 1, 0);
    assert_int_equal(m.n_updates, 0);
}

static void test_update_reduces_the_td_error_of_its_transition(void **state)
{
    struct it2_agent ag;
    struct stub_model m;
    unsigned a;
    agent_with(&ag, &m, NULL, 0);
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    it2_agent_end(&ag, x1, 0.3f, 1, 1);
    float before = ag.td_error;
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    it2_agent_end(&ag, x1, 0.3f, 1, 1);
    assert_true(fabsf(ag.td_error) < fabsf(before));
}

static void test_refused_update_is_counted_and_the_robot_goes_on(void **state)
{
    struct it2_agent ag;
    struct stub_model m;
    unsigned a;
    agent_with(&ag, &m, NULL, 0);
    m.refuse = 1;
    it2_agent_step(&ag, x0, 0.0f, 1, 0, &a);
    assert_int_equal(it2_agent_step(&ag, x1, 0.1f, 1, 0, &a), IT2_OK);
    assert_int_equal(ag.refused, 1);
    assert_int_equal(ag.updates, 0);
}

static void test_rates_fall_as_one_over_one_plus_episodes_over_decay(void **state)
{
    struct it2_agent ag;
    struct stub_model m;
    agent_decaying(&ag, &m, NULL, 0, 10.0f);
    run_episodes(&ag, 5, 1);
    assert_int_equal(ag.episodes, 5);
    assert_int_equal(m.n_scales, 5);
    assert_float_equal(m.last_scale, 1.0f / 1.5f, 1e-7f);
    run_episodes(&ag, 25, 1);
    assert_float_equal(m.last_scale, 1.0f / 4.0f, 1e-7f);
}

static void test_zero_decay_keeps_the_rates_constant(void **state)
{
    struct it2_agent ag;
    struct stub_model m;
    agent_decaying(&ag, &m, NULL, 0, 0.0f);
    run_episodes(&ag, 7, 1);
    assert_int_equal(ag.episodes, 7);
    assert_int_equal(m.n_scales, 0);
}

static void test_episodes_without_learning_do_not_advance_the_schedule(void **state)
{
    struct it2_agent ag;
    struct stub_model m;
    agent_decaying(&ag, &m, NULL, 0, 10.0f);
    run_episodes(&ag, 3, 0);
    assert_int_equal(ag.episodes, 0);
    assert_int_equal(m.n_scales, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_greedy_picks_the_largest_q),
        cmocka_unit_test(test_greedy_ties_go_to_the_lowest_index),
        cmocka_unit_test(test_egreedy_frequencies_match_085_greedy),
        cmocka_unit_test(test_egreedy_with_epsilon_zero_never_explores),
        cmocka_unit_test(test_same_seed_gives_the_same_action_sequence),
        cmocka_unit_test(test_first_step_of_an_episode_does_not_learn),
        cmocka_unit_test(test_qlearning_target_bootstraps_from_the_max_q),
        cmocka_unit_test(test_sarsa_target_bootstraps_from_the_action_taken),
        cmocka_unit_test(test_terminal_step_target_is_the_reward_alone),
        cmocka_unit_test(test_timeout_bootstraps_from_the_last_state),
        cmocka_unit_test(test_a_greedy_action_is_not_marked_explored),
        cmocka_unit_test(test_an_exploratory_action_marks_its_transition_explored),
        cmocka_unit_test(test_a_replaced_action_is_explored_unless_it_is_the_greedy_one),
        cmocka_unit_test(test_the_last_transition_of_an_episode_is_marked_its_end),
        cmocka_unit_test(test_no_update_when_learning_is_off),
        cmocka_unit_test(test_update_reduces_the_td_error_of_its_transition),
        cmocka_unit_test(test_refused_update_is_counted_and_the_robot_goes_on),
        cmocka_unit_test(test_rates_fall_as_one_over_one_plus_episodes_over_decay),
        cmocka_unit_test(test_zero_decay_keeps_the_rates_constant),
        cmocka_unit_test(test_episodes_without_learning_do_not_advance_the_schedule),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
