#include "run_app.h"

#include "app/it2_models.h"
#include "hal_host.h"
#include "it2_err.h"

static uint8_t run_blob[IT2_MODELS_MAX_BLOB];

int run_app_params(struct it2_app *app, const char *path, int save, const char *who)
{
    hal_host_store_configure(path, "it2nav");
    int err = save ? it2_app_save(app, run_blob, sizeof run_blob)
                   : it2_app_load(app, run_blob, sizeof run_blob);
    if (err < 0) {
        fprintf(stderr, "error: %s: %s: cannot %s parameters (%s)\n", who, path,
                save ? "save" : "load", it2_strerror(err));
    }
    return err;
}

void run_app_counters(FILE *to, const struct it2_app *app)
{
    const char *names[32];
    uint32_t values[32];
    unsigned n = it2_app_counters(app, names, values, 32u);
    fprintf(to, "it2nav: counters:");
    for (unsigned i = 0; i < n && i < 32u; i++) {
        fprintf(to, " %s=%lu", names[i], (unsigned long)values[i]);
    }
}
