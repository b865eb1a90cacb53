/* `it2nav config [options]`: the settings a run with these options would
 * use, resolved (defaults filled in, ranges checked), as one JSON line;
 * with --wire, the MCU's CONFIG payload that carries them, in hex; with
 * --params-in, also whether that parameter file fits the run. Starts
 * nothing: tools check a run's options with it before they start one.
 * `it2nav config --list-options`: the options table as JSON, for tools
 * that pass options on (tools/experiment). */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_models.h"
#include "app/it2_options.h"
#include "app/it2_setup.h"
#include "it2_err.h"
#include "params/it2_blob.h"
#include "run_app.h"
#include "run_options.h"

/* "fnn-q (layout 1, shape 0x...)" of a blob header, into out. */
static void describe(const uint8_t h[IT2_BLOB_HEADER], char *out, size_t cap)
{
    struct it2_blob_fields b;
    it2_blob_header_fields(h, &b);
    const char *name = b.kind < IT2_ALGO_COUNT ? it2_algo_name((enum it2_algo)b.kind) : "unknown";
    snprintf(out, cap, "%s (kind %lu, layout %lu, shape 0x%08lx, %lu bytes)", name,
             (unsigned long)b.kind, (unsigned long)b.version, (unsigned long)b.shape,
             (unsigned long)b.length);
}

/* Whether the file's parameters would load into a run of o: 0, or 2 after
 * one line naming the file and why (for another kind or shape, both). */
static int check_params(const struct run_opts *o)
{
    static struct it2_app app;
    if (it2_app_setup(&app, &o->run) < 0) {
        fprintf(stderr, "error: it2nav config: --algo: '%s' is not in this build\n",
                it2_algo_name((enum it2_algo)o->run.algo));
        return 2;
    }
    uint8_t have[IT2_BLOB_HEADER] = { 0 };
    FILE *f = fopen(o->params_in, "rb");
    if (!f) {
        fprintf(stderr, "error: it2nav config: --params-in: %s: %s\n", o->params_in,
                strerror(errno));
        return 2;
    }
    size_t n = fread(have, 1, sizeof have, f);
    fclose(f);
    int err = run_app_load(&app, o->params_in);
    if (err == IT2_E_VERSION && n == sizeof have) {
        const struct it2_model *m = &app.agent.model;
        uint8_t want[IT2_BLOB_HEADER];
        it2_blob_header(m->algo, m->params_size, want);
        char a[96], b[96];
        describe(have, a, sizeof a);
        describe(want, b, sizeof b);
        fprintf(stderr, "error: it2nav config: --params-in: %s holds %s; this run needs %s\n",
                o->params_in, a, b);
    } else if (err < 0) {
        fprintf(stderr, "error: it2nav config: --params-in: %s: cannot load parameters (%s)\n",
                o->params_in, it2_strerror(err));
    }
    return err < 0 ? 2 : 0;
}

int cmd_config(int argc, char **argv)
{
    struct run_opts o;
    if (argc == 2 && !strcmp(argv[1], "--list-options")) {
        run_opts_list(stdout);
        return 0;
    }
    int r = run_opts_parse(argc, argv, "wire,params-in", &o);
    if (r != 0) {
        return r > 0 ? 0 : 2;
    }
    if (o.params_in && check_params(&o) != 0) {
        return 2;
    }
    if (!o.wire) {
        run_cfg_print_json(stdout, &o.run);
        return 0;
    }
    uint8_t buf[256];
    size_t n = it2_options_encode(&o.run, buf, sizeof buf);
    for (size_t i = 0; i < n; i++) {
        printf("%02x", buf[i]);
    }
    putchar('\n');
    return n > 0 ? 0 : 1;
}
