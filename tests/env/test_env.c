/* The learning environment's C API (env/it2env.h), on the shipped default
 * map: what Python's It2Nav-v0 stands on, here also under the sanitizers
 * (make test-asan), which cannot load it into Python. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "it2env.h"

/* The shipped map, its path baked in by the build (mk/env.mk). */
#define MAP TEST_MAP

static it2env *open_env(int argc, const char *const argv[])
{
    char err[256];
    it2env *env = it2env_create(argc, argv, err, sizeof err);
    if (!env) {
        fail_msg("it2env_create: %s", err);
    }
    return env;
}

static it2env *open_default(void)
{
    const char *argv[] = { "--map", MAP, "--noise", "0.05" };
    return open_env(4, argv);
}

static void test_a_missing_map_is_refused_with_its_name(void **state)
{
    (void)state;
    const char *argv[] = { "--map", "maps/missing.json" };
    char err[256] = "";
    assert_null(it2env_create(2, argv, err, sizeof err));
    assert_non_null(strstr(err, "maps/missing.json"));
}

static void test_an_agents_option_is_refused_and_named(void **state)
{
    (void)state;
    const char *argv[] = { "--map", MAP, "--epsilon", "0.1" };
    char err[256] = "";
    assert_null(it2env_create(4, argv, err, sizeof err));
    assert_non_null(strstr(err, "--epsilon"));
}

static void test_a_step_before_reset_or_out_of_range_is_refused(void **state)
{
    (void)state;
    it2env *env = open_default();
    float obs[IT2ENV_OBS], r;
    uint8_t term, trunc;
    assert_int_equal(it2env_step(env, 2, obs, &r, &term, &trunc, NULL), -1);
    assert_int_equal(it2env_reset(env, 1, obs, NULL), 0);
    assert_int_equal(it2env_step(env, 5, obs, &r, &term, &trunc, NULL), -1);
    assert_int_equal(it2env_step(env, -1, obs, &r, &term, &trunc, NULL), -1);
    assert_int_equal(it2env_step(env, 2, obs, &r, &term, &trunc, NULL), 0);
    it2env_destroy(env);
}

static void test_ranges_are_capped_at_the_sensor_range(void **state)
{
    (void)state;
    it2env *env = open_default();
    float obs[IT2ENV_OBS];
    struct it2env_info info;
    assert_int_equal(it2env_reset(env, 3, obs, &info), 0);
    for (int i = 0; i < 15; i++) {
        assert_true(obs[i] >= 0.0f && obs[i] <= 5.0f);
    }
    assert_true(obs[15] > 0.0f);
    assert_int_equal(info.action, -1);
    assert_int_equal(info.step, 0);
    it2env_destroy(env);
}

static void test_the_same_seed_gives_the_same_observations(void **state)
{
    (void)state;
    it2env *a = open_default(), *b = open_default();
    float oa[IT2ENV_OBS], ob[IT2ENV_OBS], ra, rb;
    uint8_t ta, tb, ua, ub;
    assert_int_equal(it2env_reset(a, 9, oa, NULL), 0);
    assert_int_equal(it2env_reset(b, 9, ob, NULL), 0);
    assert_memory_equal(oa, ob, sizeof oa);
    for (int k = 0; k < 200; k++) {
        int32_t act = (int32_t)(k % 5);
        if (it2env_step(a, act, oa, &ra, &ta, &ua, NULL) < 0) {
            break;
        }
        assert_int_equal(it2env_step(b, act, ob, &rb, &tb, &ub, NULL), 0);
        assert_memory_equal(oa, ob, sizeof oa);
        assert_memory_equal(&ra, &rb, sizeof ra);
        if (ta || ua) {
            break;
        }
    }
    it2env_destroy(a);
    it2env_destroy(b);
}

static void test_a_collision_terminates_with_the_collision_penalty(void **state)
{
    (void)state;
    const char *argv[] = { "--map", MAP, "--shield-margin", "0" };
    it2env *env = open_env(4, argv);
    float obs[IT2ENV_OBS], r = 0.0f;
    uint8_t term = 0, trunc = 0;
    struct it2env_info info;
    assert_int_equal(it2env_reset(env, 1, obs, NULL), 0);
    for (int k = 0; k < 2000 && !term && !trunc; k++) {
        assert_int_equal(it2env_step(env, 2, obs, &r, &term, &trunc, &info), 0); /* straight on */
    }
    assert_true(term && !trunc && info.collision);
    assert_true(r < 0.0f);
    /* Ended: no step until a reset. */
    assert_int_equal(it2env_step(env, 2, obs, &r, &term, &trunc, NULL), -1);
    assert_int_equal(it2env_reset(env, 1, obs, NULL), 0);
    it2env_destroy(env);
}

static void test_the_shield_keeps_the_same_drive_off_the_obstacle(void **state)
{
    (void)state;
    const char *argv[] = { "--map", MAP };
    it2env *env = open_env(2, argv);
    float obs[IT2ENV_OBS], r;
    uint8_t term = 0, trunc = 0;
    struct it2env_info info;
    int shielded = 0;
    assert_int_equal(it2env_reset(env, 1, obs, NULL), 0);
    for (int k = 0; k < 2000 && !term && !trunc; k++) {
        assert_int_equal(it2env_step(env, 2, obs, &r, &term, &trunc, &info), 0);
        shielded |= info.shielded;
        assert_false(info.collision);
    }
    assert_true(shielded);
    it2env_destroy(env);
}

static void test_step_many_steps_each_env_as_step_does(void **state)
{
    (void)state;
    enum { N = 4, STEPS = 150 };
    it2env *many[N], *one[N];
    uint64_t seeds[N];
    float obs_many[N][IT2ENV_OBS], obs_one[IT2ENV_OBS];
    for (int i = 0; i < N; i++) {
        many[i] = open_default();
        one[i] = open_default();
        seeds[i] = 100u + (uint64_t)i;
        assert_int_equal(it2env_reset(one[i], seeds[i], obs_one, NULL), 0);
    }
    assert_int_equal(it2env_reset_many(many, N, seeds, obs_many), 0);
    int ended[N] = { 0 };
    for (int k = 0; k < STEPS; k++) {
        int32_t actions[N];
        float rew[N];
        uint8_t term[N], trunc[N];
        for (int i = 0; i < N; i++) {
            actions[i] = (int32_t)((k + i) % 5);
        }
        assert_int_equal(it2env_step_many(many, N, actions, 2, obs_many, rew, term, trunc), 0);
        for (int i = 0; i < N; i++) {
            if (ended[i]) {
                continue;
            }
            float r;
            uint8_t t, u;
            assert_int_equal(it2env_step(one[i], actions[i], obs_one, &r, &t, &u, NULL), 0);
            assert_memory_equal(obs_one, obs_many[i], sizeof obs_one);
            assert_memory_equal(&r, &rew[i], sizeof r);
            ended[i] = t || u;
        }
    }
    for (int i = 0; i < N; i++) {
        it2env_destroy(many[i]);
        it2env_destroy(one[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_missing_map_is_refused_with_its_name),
        cmocka_unit_test(test_an_agents_option_is_refused_and_named),
        cmocka_unit_test(test_a_step_before_reset_or_out_of_range_is_refused),
        cmocka_unit_test(test_ranges_are_capped_at_the_sensor_range),
        cmocka_unit_test(test_the_same_seed_gives_the_same_observations),
        cmocka_unit_test(test_a_collision_terminates_with_the_collision_penalty),
        cmocka_unit_test(test_the_shield_keeps_the_same_drive_off_the_obstacle),
        cmocka_unit_test(test_step_many_steps_each_env_as_step_does),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
