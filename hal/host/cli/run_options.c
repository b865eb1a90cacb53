#define _POSIX_C_SOURCE 200809L
#include "run_options.h"

#include <stdlib.h>
#include <string.h>

#include "app/it2_models.h"
#include "app/it2_options.h"
#include "it2_config.h"
#include "km/km.h"
#include "net/it2_rates.h"
#include "net/it2_streamq.h"
#include "net/mlp.h"
#include "it2nav_version.h"

/* Host options: name, value placeholder (NULL: a switch), help. */
struct host_opt {
    const char *name;
    const char *metavar;
    const char *help;
};

static const struct host_opt host_opts[] = {
    { "lcm", "URL", "LCM provider (default: LCM's own)" },
    { "params-in", "FILE", "start from the parameters in FILE" },
    { "params-out", "FILE", "save the parameters to FILE after the run" },
    { "wire", NULL, "print the MCU's CONFIG payload in hex instead of JSON" },
    { "key-file", "FILE", "the run's 32-byte key (mode 0600): sign and check every message" },
    { "insecure", NULL, "no key: unauthenticated messages, anyone on the bus can drive" },
    { "verbose", NULL, "print the counters line even when only frames and updates moved" },
};

#define N_HOST_OPTS (sizeof host_opts / sizeof host_opts[0])

/* 1 if name is one of the comma-separated words of list. */
static int in_list(const char *list, const char *name)
{
    size_t n = strlen(name);
    for (const char *p = list; p && *p;) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if (len == n && !strncmp(p, name, n)) {
            return 1;
        }
        p = end ? end + 1 : NULL;
    }
    return 0;
}

static const char *type_metavar(const struct it2_option *opt)
{
    switch ((enum it2_opt_type)opt->type) {
    case IT2_OPT_F32:
        return "X";
    case IT2_OPT_U32:
    case IT2_OPT_U16:
        return "N";
    case IT2_OPT_MS:
        return "S";
    case IT2_OPT_ALGO:
        return "NAME";
    default:
        return NULL;
    }
}

void run_opts_usage(FILE *to, const char *command, const char *extra)
{
    fprintf(to, "usage: it2nav %s [options]\n\n", command);
    for (size_t i = 0; i < N_HOST_OPTS; i++) {
        const struct host_opt *h = &host_opts[i];
        if (in_list(extra, h->name)) {
            fprintf(to, "  --%s%s%-*s %s\n", h->name, h->metavar ? " " : "",
                    (int)(24 - strlen(h->name) - (h->metavar ? 1 : 0)),
                    h->metavar ? h->metavar : "", h->help);
        }
    }
    for (unsigned i = 0; i < it2_options_count; i++) {
        const struct it2_option *opt = &it2_options[i];
        const char *mv = type_metavar(opt);
        fprintf(to, "  --%s%s%-*s %s\n", opt->name, mv ? " " : "",
                (int)(24 - strlen(opt->name) - (mv ? 1 : 0)), mv ? mv : "", opt->help);
    }
    fputs("\nRanges are checked; docs/model.md defines every quantity.\n", to);
}

void run_opts_list(FILE *to)
{
    fputc('[', to);
    for (unsigned i = 0; i < it2_options_count; i++) {
        const struct it2_option *opt = &it2_options[i];
        const char *mv = type_metavar(opt);
        fprintf(to, "%s{\"name\": \"%s\", \"metavar\": \"%s\", \"takes_value\": %s, "
                "\"help\": \"%s\"}", i ? ", " : "", opt->name, mv ? mv : "",
                mv ? "true" : "false", opt->help);
    }
    fputs("]\n", to);
}

static int option_error(const char *command, const struct it2_option *opt, const char *value)
{
    if (opt->type == IT2_OPT_ALGO) {
        fprintf(stderr, "error: it2nav %s: --%s: unknown algorithm '%s' (it2fnn-q, fnn-q, fnn-q81, bp-q, stream-q)\n",
                command, opt->name, value);
    } else if (opt->type == IT2_OPT_U32 || opt->type == IT2_OPT_U16) {
        /* The table's bounds are floats: UINT32_MAX reads back one larger. */
        double hi = (double)opt->hi >= 4294967295.0 ? 4294967295.0 : (double)opt->hi;
        fprintf(stderr, "error: it2nav %s: --%s: '%s' is not an integer in [%.0f, %.0f]\n",
                command, opt->name, value, (double)opt->lo, hi);
    } else if (opt->type == IT2_OPT_MS) {
        fprintf(stderr, "error: it2nav %s: --%s: '%s' is not a number of seconds in [%g, %g]\n",
                command, opt->name, value, (double)opt->lo / 1000.0, (double)opt->hi / 1000.0);
    } else {
        fprintf(stderr, "error: it2nav %s: --%s: '%s' is not a number in [%g, %g]\n",
                command, opt->name, value, (double)opt->lo, (double)opt->hi);
    }
    return -1;
}

static int host_option(const char *name, const char *value, struct run_opts *o)
{
    if (!strcmp(name, "lcm")) {
        o->lcm_url = value;
    } else if (!strcmp(name, "params-in")) {
        o->params_in = value;
    } else if (!strcmp(name, "params-out")) {
        o->params_out = value;
    } else if (!strcmp(name, "key-file")) {
        o->key_file = value;
    } else if (!strcmp(name, "insecure")) {
        o->insecure = 1;
    } else if (!strcmp(name, "verbose")) {
        o->verbose = 1;
    } else {
        o->wire = 1;
    }
    return 0;
}

static const struct host_opt *find_host(const char *extra, const char *name)
{
    for (size_t i = 0; i < N_HOST_OPTS; i++) {
        if (!strcmp(host_opts[i].name, name) && in_list(extra, name)) {
            return &host_opts[i];
        }
    }
    return NULL;
}

int run_opts_parse(int argc, char **argv, const char *extra, struct run_opts *o)
{
    const char *cmd = argv[0];
    memset(o, 0, sizeof *o);
    it2_run_cfg_default(&o->run);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            run_opts_usage(stdout, cmd, extra);
            return 1;
        }
        if (strncmp(a, "--", 2) != 0) {
            fprintf(stderr, "error: it2nav %s: '%s': not an option (try --help)\n", cmd, a);
            return -1;
        }
        /* --name value, or --name=value */
        char name[64];
        const char *eq = strchr(a + 2, '=');
        size_t len = eq ? (size_t)(eq - (a + 2)) : strlen(a + 2);
        if (len >= sizeof name) {
            len = sizeof name - 1;
        }
        memcpy(name, a + 2, len);
        name[len] = '\0';
        const struct host_opt *h = find_host(extra, name);
        const struct it2_option *opt = h ? NULL : it2_option_find(name);
        if (!h && !opt) {
            fprintf(stderr, "error: it2nav %s: --%s: unknown option (try --help)\n", cmd, name);
            return -1;
        }
        int takes = h ? h->metavar != NULL : opt->type != IT2_OPT_SET;
        const char *value = eq ? eq + 1 : NULL;
        if (takes && !value) {
            if (i + 1 >= argc) {
                fprintf(stderr, "error: it2nav %s: --%s: needs a value\n", cmd, name);
                return -1;
            }
            value = argv[++i];
        } else if (!takes && value) {
            fprintf(stderr, "error: it2nav %s: --%s: takes no value\n", cmd, name);
            return -1;
        }
        if (h) {
            host_option(name, value, o);
        } else if (it2_option_parse(opt, value, &o->run) < 0) {
            return option_error(cmd, opt, value);
        }
    }
    return 0;
}

/* ---- the resolved config as JSON ---- */

/* The shortest %g text that reads back as the same float; whole numbers
 * without an exponent. */
static void put_f32(FILE *to, float v)
{
    char buf[32];
    if (v == (float)(long)v && v > -1e7f && v < 1e7f) {
        fprintf(to, "%ld", (long)v);
        return;
    }
    for (int p = 1; p <= 9; p++) {
        snprintf(buf, sizeof buf, "%.*g", p, (double)v);
        if (strtof(buf, NULL) == v) {
            break;
        }
    }
    fputs(buf, to);
}

static void put_key(FILE *to, int *first, const char *key)
{
    fprintf(to, "%s\"%s\": ", *first ? "" : ", ", key);
    *first = 0;
}

static void put_f32s(FILE *to, const float *v, unsigned n)
{
    fputc('[', to);
    for (unsigned i = 0; i < n; i++) {
        if (i) {
            fputs(", ", to);
        }
        put_f32(to, v[i]);
    }
    fputc(']', to);
}

static const char *rule_base_name(int base)
{
    return base == IT2_RULES_GRID ? "grid" : "diagonal";
}

static const char *reducer_name(int algo)
{
    return algo == KM_ALGO_KM ? "km" : algo == KM_ALGO_EKM ? "ekm" : "eiasc";
}

static void put_sets(FILE *to, const float sets[IT2_SETS][3])
{
    fputc('[', to);
    for (unsigned s = 0; s < IT2_SETS; s++) {
        fputs(s ? ", " : "", to);
        put_f32s(to, sets[s], 3);
    }
    fputc(']', to);
}

/* What the build fixed. The type-1 FNN's sizes are those algo runs
 * (FNN-Q81's for fnn-q81, else FNN-Q's), so the constants of a run say
 * which network it had. */
static void put_constants(FILE *to, enum it2_algo algo)
{
    const int q81 = algo == IT2_ALGO_FNN_Q81;
    static const float actions[IT2_N_OUT] = IT2_ACTION_DEG;
    static const float sets_d[IT2_SETS][3] = IT2_SETS_DISTANCE;
    static const float sets_g[IT2_SETS][3] = IT2_SETS_GOAL;
    const struct it2_rates rates = IT2_RATES_DEFAULT;
    int first = 1;
    fputc('{', to);
    put_key(to, &first, "beta_mps"), put_f32(to, IT2_BETA_MPS);
    put_key(to, &first, "dt_s"), put_f32(to, IT2_DT_S);
    put_key(to, &first, "wheel_base_m"), put_f32(to, IT2_WHEEL_BASE_M);
    put_key(to, &first, "beams"), fprintf(to, "%d", HAL_BEAMS);
    put_key(to, &first, "beams_per_sector"), fprintf(to, "%d", HAL_BEAMS_PER_SECTOR);
    put_key(to, &first, "actions_deg"), put_f32s(to, actions, IT2_N_OUT);
    put_key(to, &first, "it2fnn.sets_per_input"), fprintf(to, "%d", IT2_SETS);
    put_key(to, &first, "it2fnn.rule_base"), fprintf(to, "\"%s\"", rule_base_name(IT2_RULE_BASE));
    put_key(to, &first, "it2fnn.rules"), fprintf(to, "%d", IT2_RULES);
    put_key(to, &first, "it2fnn.type_reducer"), fprintf(to, "\"%s\"", reducer_name(IT2_TYPE_REDUCER));
    put_key(to, &first, "it2fnn.sets_distance"), put_sets(to, sets_d);
    put_key(to, &first, "it2fnn.sets_goal"), put_sets(to, sets_g);
    put_key(to, &first, "fuzzy.rate_w"), put_f32(to, rates.w);
    put_key(to, &first, "fuzzy.rate_centre"), put_f32(to, rates.centre);
    put_key(to, &first, "fuzzy.rate_sigma"), put_f32(to, rates.sigma);
    put_key(to, &first, "fuzzy.sigma_min"), put_f32(to, rates.sigma_min);
    put_key(to, &first, "fnn.sets_per_input"), fprintf(to, "%d", q81 ? FNN_Q81_SETS : FNN_SETS);
    put_key(to, &first, "fnn.rule_base"), fprintf(to, "\"%s\"", rule_base_name(FNN_RULE_BASE));
    put_key(to, &first, "fnn.rules"), fprintf(to, "%d", q81 ? FNN_Q81_RULES : FNN_RULES);
    put_key(to, &first, "mlp.hidden"), fprintf(to, "%d", MLP_HIDDEN);
    put_key(to, &first, "mlp.rate"), put_f32(to, MLP_ETA);
    put_key(to, &first, "streamq.hidden"), fprintf(to, "%d", IT2_STREAMQ_HIDDEN);
    put_key(to, &first, "streamq.alpha"), put_f32(to, IT2_STREAMQ_ALPHA);
    put_key(to, &first, "streamq.kappa"), put_f32(to, IT2_STREAMQ_KAPPA);
    put_key(to, &first, "streamq.lambda"), put_f32(to, IT2_STREAMQ_LAMBDA);
    put_key(to, &first, "km.max_iter"), fprintf(to, "%d", KM_MAX_ITER);
    fputc('}', to);
}

void run_cfg_print_json(FILE *to, const struct it2_run_cfg *cfg)
{
    int first = 1;
    fputc('{', to);
    put_key(to, &first, "version"), fprintf(to, "\"%s\"", IT2NAV_VERSION);
    for (unsigned i = 0; i < it2_options_count; i++) {
        const struct it2_option *opt = &it2_options[i];
        if (!it2_option_is_home(i)) {
            continue;
        }
        put_key(to, &first, opt->key);
        if (opt->type == IT2_OPT_ALGO) {
            fprintf(to, "\"%s\"", it2_algo_name((enum it2_algo)cfg->algo));
        } else if (opt->type == IT2_OPT_F32) {
            put_f32(to, it2_option_get_f32(opt, cfg));
        } else {
            fprintf(to, "%lu", (unsigned long)it2_option_get_u32(opt, cfg));
        }
    }
    put_key(to, &first, "constants");
    put_constants(to, (enum it2_algo)cfg->algo);
    fputs("}\n", to);
}
