#include "run_app.h"

#include <string.h>

#include "app/it2_models.h"
#include "hal_host.h"
#include "it2_err.h"

static uint8_t run_blob[IT2_MODELS_MAX_BLOB];

int run_app_load(struct it2_app *app, const char *path)
{
    hal_host_store_configure(path, "it2nav");
    return it2_app_load(app, run_blob, sizeof run_blob);
}

int run_app_params(struct it2_app *app, const char *path, int save, const char *who)
{
    int err;
    if (save) {
        hal_host_store_configure(path, "it2nav");
        err = it2_app_save(app, run_blob, sizeof run_blob);
    } else {
        err = run_app_load(app, path);
    }
    if (err < 0) {
        fprintf(stderr, "error: %s: %s: cannot %s parameters (%s)\n", who, path,
                save ? "save" : "load", it2_strerror(err));
    }
    return err;
}

/* Counters that count the work itself, not something that went wrong
 * (a controller claims the run once it hears it). */
static int counts_work(const char *name)
{
    return !strcmp(name, "frames") || !strcmp(name, "updates") ||
           !strcmp(name, "host_frames") || !strcmp(name, "host_claims");
}

void run_app_counters(FILE *to, const struct it2_app *app, const char *const *host_names,
                      const uint32_t *host_values, unsigned n_host, int verbose)
{
    enum { MAX = 48 };
    const char *names[MAX];
    uint32_t values[MAX];
    unsigned n = it2_app_counters(app, names, values, MAX);
    n = n < MAX ? n : MAX;
    for (unsigned i = 0; i < n_host && n < MAX; i++, n++) {
        names[n] = host_names[i];
        values[n] = host_values[i];
    }
    int unusual = 0;
    for (unsigned i = 0; i < n; i++) {
        unusual |= values[i] != 0u && !counts_work(names[i]);
    }
    if (!verbose && !unusual) {
        return;
    }
    fprintf(to, "it2nav: counters:");
    for (unsigned i = 0; i < n; i++) {
        fprintf(to, " %s=%lu", names[i], (unsigned long)values[i]);
    }
    fputc('\n', to);
}
