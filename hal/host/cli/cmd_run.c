/* `it2nav run`: the controller on the host. The firmware's control loop,
 * bound to the simulator over LCM by hal/host. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_models.h"
#include "app/it2_setup.h"
#include "hal.h"
#include "hal_host.h"
#include "it2_err.h"

struct run_opts {
    const char *lcm_url;
    const char *params_in;
    const char *params_out;
    double timeout_s;
    struct it2_run_cfg run;   /* what the firmware is given */
};

static void run_usage(FILE *to)
{
    fprintf(to,
        "usage: it2nav run [--lcm URL] [--algo it2fnn-q|fnn-q|bp-q] [--seed N]\n"
        "                  [--sarsa] [--no-learn] [--epsilon P] [--rate-decay N]\n"
        "                  [--timeout S]\n"
        "                  [--params-in FILE] [--params-out FILE]\n"
        "                  [--k-goal K] [--k-obs K] [--r-end R] [--r-collision R]\n"
        "                  [--d-safe M]\n"
        "                  [--approach-per-metre | --approach-per-max-step]\n"
        "                  [--detour-stall N] [--detour-follow M] [--detour-hit M]\n"
        "  --epsilon P   probability of the greedy action (paper: 0.85)\n"
        "  --rate-decay N  learning rates times 1 / (1 + k / N) after k episodes;\n"
        "                0: the paper's constant rates (default 10)\n"
        "  --k-goal, --k-obs, --r-end, --r-collision, --d-safe\n"
        "                reward constants (docs/model.md)\n"
        "  --detour-stall N  follow a boundary after N steps without progress\n"
        "                towards the goal (0: off, the default); --detour-follow M\n"
        "                keeps M metres from it (0.7), by a fixed wall-following rule;\n"
        "                --detour-hit M follows at once nearer than M metres (0.3)\n"
        "  --timeout S   seconds without a frame before the simulator counts as lost (5)\n");
}

static int parse_number(const char *opt, const char *s, double lo, double hi, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !(v >= lo && v <= hi)) {
        fprintf(stderr, "error: it2nav run: %s: '%s' is not a number in [%g, %g]\n", opt, s, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_float(const char *opt, const char *s, double lo, double hi, float *out)
{
    double v;
    if (parse_number(opt, s, lo, hi, &v) < 0) {
        return -1;
    }
    *out = (float)v;
    return 0;
}

static int run_parse(int argc, char **argv, struct run_opts *o)
{
    double seed = 1.0;
    struct it2_run_cfg *r = &o->run;
    *o = (struct run_opts){ NULL, NULL, NULL, 5.0, { 0 } };
    it2_run_cfg_default(r);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int takes = 1, bad = 0;
        if (!strcmp(a, "--sarsa")) {
            r->sarsa = 1, takes = 0;
        } else if (!strcmp(a, "--approach-per-metre")) {
            r->reward.per_metre = 1, takes = 0;
        } else if (!strcmp(a, "--approach-per-max-step")) {
            r->reward.per_metre = 0, takes = 0;
        } else if (!strcmp(a, "--no-learn")) {
            r->learn = 0, takes = 0;
        } else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            run_usage(stdout);
            exit(0);
        } else if (!v) {
            bad = 1;
        } else if (!strcmp(a, "--lcm")) {
            o->lcm_url = v;
        } else if (!strcmp(a, "--algo")) {
            r->algo = v;
        } else if (!strcmp(a, "--params-in")) {
            o->params_in = v;
        } else if (!strcmp(a, "--params-out")) {
            o->params_out = v;
        } else if (!strcmp(a, "--seed")) {
            bad = parse_number(a, v, 0.0, 4294967295.0, &seed);
        } else if (!strcmp(a, "--epsilon")) {
            bad = parse_float(a, v, 0.0, 1.0, &r->greedy_prob);
        } else if (!strcmp(a, "--rate-decay")) {
            bad = parse_float(a, v, 0.0, 1e6, &r->rate_decay);
        } else if (!strcmp(a, "--detour-stall")) {
            double n = 0.0;
            bad = parse_number(a, v, 0.0, 65535.0, &n);
            r->detour.stall_steps = (uint16_t)n;
        } else if (!strcmp(a, "--detour-follow")) {
            bad = parse_float(a, v, 0.21, 5.0, &r->detour.follow_m);
        } else if (!strcmp(a, "--detour-hit")) {
            bad = parse_float(a, v, 0.0, 5.0, &r->detour.hit_m);
        } else if (!strcmp(a, "--k-goal")) {
            bad = parse_float(a, v, 0.0, 100.0, &r->reward.k_goal);
        } else if (!strcmp(a, "--k-obs")) {
            bad = parse_float(a, v, 0.0, 100.0, &r->reward.k_obs);
        } else if (!strcmp(a, "--r-end")) {
            bad = parse_float(a, v, 0.0, 100.0, &r->reward.r_end);
        } else if (!strcmp(a, "--r-collision")) {
            bad = parse_float(a, v, 0.0, 100.0, &r->reward.r_collision);
        } else if (!strcmp(a, "--d-safe")) {
            bad = parse_float(a, v, 0.01, 5.0, &r->reward.d_safe);
        } else if (!strcmp(a, "--timeout")) {
            bad = parse_number(a, v, 0.001, 86400.0, &o->timeout_s);
        } else {
            bad = 1;
        }
        if (bad > 0) { /* < 0: the value's parser has said what was wrong */
            fprintf(stderr, "error: it2nav run: bad or incomplete option '%s'\n", a);
        }
        if (bad) {
            run_usage(stderr);
            return -1;
        }
        i += takes;
    }
    r->seed = (uint32_t)seed;
    r->frame_timeout_ms = (uint32_t)(o->timeout_s * 1000.0);
    return 0;
}

static uint8_t run_blob[IT2_MODELS_MAX_BLOB];

static int run_params(struct it2_app *app, const char *path, int save)
{
    struct hal_host_cfg hc = { NULL, path, "it2nav" };
    hal_host_configure(&hc);
    int err = save ? it2_app_save(app, run_blob, sizeof run_blob)
                   : it2_app_load(app, run_blob, sizeof run_blob);
    if (err < 0) {
        fprintf(stderr, "error: it2nav run: %s: cannot %s parameters (%s)\n", path,
                save ? "save" : "load", it2_strerror(err));
    }
    return err;
}

int cmd_run(int argc, char **argv)
{
    struct run_opts o;
    static struct it2_app app;
    if (run_parse(argc, argv, &o) < 0) {
        return 2;
    }
    if (it2_app_setup(&app, &o.run) < 0) {
        fprintf(stderr, "error: it2nav run: --algo: unknown algorithm '%s'\n", o.run.algo);
        return 2;
    }
    if (o.params_in && run_params(&app, o.params_in, 0) < 0) {
        return 1;
    }
    struct hal_host_cfg hc = { o.lcm_url, NULL, "it2nav" };
    hal_host_configure(&hc);
    if (hal_init() < 0) {
        return 1;
    }
    int err = it2_app_run(&app);
    hal_deinit();
    if (err == IT2_E_TIMEOUT) {
        fprintf(stderr, "error: it2nav run: no sensor frame within %g s on %s: "
                "motors stopped (is the simulator running?)\n",
                o.timeout_s, o.lcm_url ? o.lcm_url : "the default LCM URL");
        return 3;
    }
    if (err < 0) {
        fprintf(stderr, "error: it2nav run: control loop stopped (%s)\n", it2_strerror(err));
        return 1;
    }
    if (o.params_out && run_params(&app, o.params_out, 1) < 0) {
        return 1;
    }
    return 0;
}
