/* The options table: every option reaches the run (through it2_app_setup),
 * ranges are enforced in one place, and the wire form round-trips. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "app/it2_app.h"
#include "app/it2_models.h"
#include "app/it2_options.h"
#include "app/it2_setup.h"
#include "it2_err.h"

/* Where each option must land, read by member access, not by the table's
 * offsets: a wrong offset, type or a field setup forgets all fail here. */
static int observed(const struct it2_app *app, const char *name, float *out)
{
    const struct it2_agent_cfg *ag = &app->agent.cfg;
    const struct it2_app_cfg *c = &app->cfg;
    const struct {
        const char *name;
        float value;
    } map[] = {
        { "algo", (float)app->agent.model.algo },
        { "epsilon", ag->epsilon },
        { "gamma", ag->gamma },
        { "sarsa", (float)ag->sarsa },
        { "rate-decay", ag->rate_decay },
        { "schedule-start", (float)ag->schedule_start },
        { "schedule-start", (float)app->agent.episodes },
        { "no-learn", (float)c->learn },
        { "no-explore", (float)c->explore },
        { "timeout", (float)c->frame_timeout_ms },
        { "k-goal", c->reward.k_goal },
        { "k-obs", c->reward.k_obs },
        { "r-end", c->reward.r_end },
        { "r-collision", c->reward.r_collision },
        { "d-safe", c->reward.d_safe },
        { "approach-per-metre", (float)c->reward.per_metre },
        { "approach-per-max-step", (float)c->reward.per_metre },
        { "detour-stall", (float)c->detour.stall_steps },
        { "detour-progress", c->detour.progress_m },
        { "detour-follow", c->detour.follow_m },
        { "detour-hit", c->detour.hit_m },
        { "shield-margin", c->shield.margin_m },
        { "select-best", (float)c->select_best },
        { "no-select-best", (float)c->select_best },
        { "random-eval", (float)c->eval_random },
        { "detour-train", (float)c->detour_train },
        /* the detour layer and the shield copy their configuration once more */
        { "detour-stall", (float)app->detour.cfg.stall_steps },
        { "shield-margin", app->shield.cfg.margin_m },
    };
    int found = 0;
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++) {
        if (!strcmp(map[i].name, name)) {
            if (found && map[i].value != *out) {
                return -1;
            }
            *out = map[i].value;
            found = 1;
        }
    }
    return found ? 0 : -1;
}

/* A value of opt that differs from the default, as text, and as the
 * number the run must see. */
static const char *value_for(const struct it2_option *opt, char *buf, size_t cap, float *expect)
{
    switch ((enum it2_opt_type)opt->type) {
    case IT2_OPT_ALGO:
        *expect = (float)IT2_ALGO_BP_Q;
        return "bp-q";
    case IT2_OPT_SET:
        *expect = (float)opt->value;
        return NULL;
    case IT2_OPT_MS:
        *expect = 2500.0f;
        return "2.5";
    case IT2_OPT_U16:
    case IT2_OPT_U32:
        *expect = 77.0f;
        return "77";
    default:
        snprintf(buf, cap, "%.6g", (double)(opt->lo + 0.37f * (opt->hi - opt->lo)));
        *expect = (float)strtod(buf, NULL);
        return buf;
    }
}

static void test_every_option_reaches_the_running_app(void **state)
{
    (void)state;
    for (unsigned i = 0; i < it2_options_count; i++) {
        const struct it2_option *opt = &it2_options[i];
        if (!strcmp(opt->name, "seed")) {
            continue; /* its own test below */
        }
        struct it2_run_cfg cfg;
        it2_run_cfg_default(&cfg);
        if (opt->type == IT2_OPT_SET) {
            /* start from the other value, so setting it shows */
            ((uint8_t *)&cfg)[opt->offset] = (uint8_t)!opt->value;
        }
        char buf[32];
        float expect = 0.0f, got = -1.0f;
        const char *text = value_for(opt, buf, sizeof buf, &expect);
        assert_int_equal(it2_option_parse(opt, text, &cfg), IT2_OK);
        static struct it2_app app;
        assert_int_equal(it2_app_setup(&app, &cfg), IT2_OK);
        if (observed(&app, opt->name, &got) < 0) {
            fail_msg("option --%s: not seen in the app (or seen twice, differently)", opt->name);
        }
        if (got != expect) {
            fail_msg("option --%s: the app has %g, the option said %g", opt->name,
                     (double)got, (double)expect);
        }
    }
}

static void test_the_seed_decides_the_weights_and_exploration(void **state)
{
    (void)state;
    static struct it2_app a, b;
    struct it2_run_cfg cfg;
    it2_run_cfg_default(&cfg);
    assert_int_equal(it2_option_parse(it2_option_find("seed"), "77", &cfg), IT2_OK);
    assert_int_equal(cfg.seed, 77u);
    assert_int_equal(it2_app_setup(&a, &cfg), IT2_OK);
    float q77[IT2_N_OUT];
    const float x[IT2_N_IN] = { 0.5f, 0.5f, 0.5f, 0.1f };
    assert_int_equal(a.agent.model.forward(a.agent.model.net, x, q77), IT2_OK);
    cfg.seed = 1u;
    assert_int_equal(it2_app_setup(&b, &cfg), IT2_OK);
    float q1[IT2_N_OUT];
    assert_int_equal(b.agent.model.forward(b.agent.model.net, x, q1), IT2_OK);
    assert_memory_not_equal(q77, q1, sizeof q1);
    assert_memory_not_equal(&a.agent.rng, &b.agent.rng, sizeof a.agent.rng);
}

/* --algo NAME selects the network of that name, whose parameters are a
 * blob of that kind; the names and numbers are one table. */
static void test_each_algorithm_name_runs_its_network(void **state)
{
    (void)state;
    static struct it2_app app;
    static const struct { const char *name; enum it2_algo algo; } algos[] = {
        { "it2fnn-q", IT2_ALGO_IT2FNN_Q }, { "fnn-q", IT2_ALGO_FNN_Q },
        { "bp-q", IT2_ALGO_BP_Q }, { "fnn-q81", IT2_ALGO_FNN_Q81 },
        { "stream-q", IT2_ALGO_STREAM_Q },
    };
    assert_int_equal(sizeof algos / sizeof algos[0], IT2_ALGO_COUNT);
    for (size_t i = 0; i < IT2_ALGO_COUNT; i++) {
        struct it2_run_cfg cfg;
        it2_run_cfg_default(&cfg);
        assert_int_equal(it2_option_parse(it2_option_find("algo"), algos[i].name, &cfg), IT2_OK);
        assert_int_equal(cfg.algo, algos[i].algo);
        assert_string_equal(it2_algo_name(algos[i].algo), algos[i].name);
        assert_int_equal(it2_app_setup(&app, &cfg), IT2_OK);
        assert_int_equal(app.agent.model.algo, algos[i].algo);
    }
    assert_null(it2_algo_name((enum it2_algo)(IT2_ALGO_COUNT + 1)));
}

static void test_the_defaults_pass_the_range_checks(void **state)
{
    (void)state;
    struct it2_run_cfg cfg;
    it2_run_cfg_default(&cfg);
    assert_int_equal(it2_options_check(&cfg), IT2_OK);
    assert_true(cfg.agent.epsilon == 0.15f);
    assert_int_equal(cfg.algo, IT2_ALGO_IT2FNN_Q);
}

static void test_a_value_outside_its_range_is_refused_and_changes_nothing(void **state)
{
    (void)state;
    const char *bad[][2] = {
        { "epsilon", "1.5" }, { "epsilon", "-0.1" }, { "epsilon", "nan" },
        { "epsilon", "0.1x" }, { "epsilon", "" }, { "d-safe", "0" },
        { "detour-stall", "65536" }, { "detour-stall", "2.5" }, { "seed", "-1" },
        { "seed", "4294967296" }, { "timeout", "0" }, { "algo", "q-learning" },
        { "k-obs", "inf" }, { "detour-follow", "0.2" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        struct it2_run_cfg cfg, before;
        it2_run_cfg_default(&cfg);
        before = cfg;
        const struct it2_option *opt = it2_option_find(bad[i][0]);
        assert_non_null(opt);
        if (it2_option_parse(opt, bad[i][1], &cfg) != IT2_E_INVAL) {
            fail_msg("--%s %s was accepted", bad[i][0], bad[i][1]);
        }
        assert_memory_equal(&cfg, &before, sizeof cfg);
    }
}

static void test_the_bounds_themselves_are_accepted(void **state)
{
    (void)state;
    struct it2_run_cfg cfg;
    it2_run_cfg_default(&cfg);
    assert_int_equal(it2_option_parse(it2_option_find("seed"), "4294967295", &cfg), IT2_OK);
    assert_int_equal(cfg.seed, 4294967295u);
    assert_int_equal(it2_option_parse(it2_option_find("epsilon"), "1", &cfg), IT2_OK);
    assert_int_equal(it2_option_parse(it2_option_find("detour-stall"), "65535", &cfg), IT2_OK);
    assert_int_equal(cfg.app.detour.stall_steps, 65535u);
    assert_int_equal(it2_option_parse(it2_option_find("timeout"), "0.001", &cfg), IT2_OK);
    assert_int_equal(cfg.app.frame_timeout_ms, 1u);
}

static void test_setup_refuses_a_config_out_of_range(void **state)
{
    (void)state;
    static struct it2_app app;
    struct it2_run_cfg cfg;
    it2_run_cfg_default(&cfg);
    cfg.agent.epsilon = 2.0f;
    assert_int_equal(it2_app_setup(&app, &cfg), IT2_E_INVAL);
    it2_run_cfg_default(&cfg);
    cfg.algo = 9u;
    assert_int_equal(it2_app_setup(&app, &cfg), IT2_E_INVAL);
    it2_run_cfg_default(&cfg);
    cfg.app.frame_timeout_ms = 0u;
    assert_int_equal(it2_app_setup(&app, &cfg), IT2_E_INVAL);
}

static void test_every_field_survives_the_wire(void **state)
{
    (void)state;
    struct it2_run_cfg cfg, back;
    it2_run_cfg_default(&cfg);
    for (unsigned i = 0; i < it2_options_count; i++) {
        const struct it2_option *opt = &it2_options[i];
        char buf[32];
        float expect;
        if (it2_option_is_home(i) && opt->type != IT2_OPT_SET) {
            assert_int_equal(it2_option_parse(opt, value_for(opt, buf, sizeof buf, &expect), &cfg),
                             IT2_OK);
        }
    }
    cfg.agent.sarsa = 1u;
    uint8_t wire[128];
    size_t n = it2_options_encode(&cfg, wire, sizeof wire);
    assert_int_equal(n, it2_options_wire_size());
    it2_run_cfg_default(&back);
    assert_int_equal(it2_options_decode(wire, n, &back), IT2_OK);
    for (unsigned i = 0; i < it2_options_count; i++) {
        assert_true(it2_option_get_f32(&it2_options[i], &back) ==
                    it2_option_get_f32(&it2_options[i], &cfg));
    }
}

static void test_a_wire_form_of_another_length_or_out_of_range_is_refused(void **state)
{
    (void)state;
    struct it2_run_cfg cfg, out, before;
    it2_run_cfg_default(&cfg);
    it2_run_cfg_default(&out);
    before = out;
    uint8_t wire[128];
    size_t n = it2_options_encode(&cfg, wire, sizeof wire);
    assert_int_equal(it2_options_decode(wire, n - 1, &out), IT2_E_CORRUPT);
    assert_int_equal(it2_options_decode(wire, n + 1, &out), IT2_E_CORRUPT);
    wire[0] = 0x7f; /* the algo byte comes first */
    assert_int_equal(it2_options_decode(wire, n, &out), IT2_E_INVAL);
    assert_memory_equal(&out, &before, sizeof out);
    assert_int_equal(it2_options_encode(&cfg, wire, n - 1), 0u);
}

static void test_option_names_are_unique(void **state)
{
    (void)state;
    for (unsigned i = 0; i < it2_options_count; i++) {
        assert_ptr_equal(it2_option_find(it2_options[i].name), &it2_options[i]);
    }
    assert_null(it2_option_find("greedy"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_option_reaches_the_running_app),
        cmocka_unit_test(test_the_seed_decides_the_weights_and_exploration),
        cmocka_unit_test(test_each_algorithm_name_runs_its_network),
        cmocka_unit_test(test_the_defaults_pass_the_range_checks),
        cmocka_unit_test(test_a_value_outside_its_range_is_refused_and_changes_nothing),
        cmocka_unit_test(test_the_bounds_themselves_are_accepted),
        cmocka_unit_test(test_setup_refuses_a_config_out_of_range),
        cmocka_unit_test(test_every_field_survives_the_wire),
        cmocka_unit_test(test_a_wire_form_of_another_length_or_out_of_range_is_refused),
        cmocka_unit_test(test_option_names_are_unique),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
