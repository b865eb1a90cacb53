/* it2inproc: a run of the firmware against the simulator in one process,
 * bound by hal/inproc: the run `it2sim` and `it2nav run` make over LCM,
 * with the same record, at the speed of their compute.
 *
 *   it2inproc SIMULATOR-OPTIONS -- CONTROLLER-OPTIONS
 *
 * SIMULATOR-OPTIONS are it2sim's (`it2sim --help`: --map FILE, --seed N,
 * --episodes N, --out FILE, --noise F, ...; --lcm and --peer-timeout have
 * nothing to do here). CONTROLLER-OPTIONS are `it2nav run`'s but --lcm
 * (`it2nav run --help`), --params-in and --params-out among them. The
 * progress lines go to stdout as it2sim prints them, the counters line to
 * stderr as `it2nav run` prints it.
 *
 * Exit status: 0 done, 1 a failure (parameters, the record), 2 bad usage,
 * option or map. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_models.h"
#include "app/it2_setup.h"
#include "hal.h"
#include "hal_inproc.h"
#include "it2_err.h"
#include "it2sim.h"
#include "run_app.h"
#include "run_options.h"

#define WHO "it2inproc"

static int usage(FILE *to, int status)
{
    fprintf(to, "usage: " WHO " SIMULATOR-OPTIONS -- CONTROLLER-OPTIONS\n"
            "  (it2sim --help and it2nav run --help list them)\n"
            "exit status: 0 done, 1 a failure (parameters, the record), 2 bad usage, "
            "option or map\n");
    return status;
}

static int split_at_dashes(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--") == 0) {
            return i;
        }
    }
    return -1;
}

/* The firmware's loop over the simulator's run, then the record. */
static int run(struct it2_app *app, it2sim_handle *sim, const struct run_opts *o)
{
    hal_inproc_attach(sim);
    if (hal_init() < 0) {
        return 1;
    }
    int err = it2_app_run(app);
    hal_deinit();
    run_app_counters(stderr, app, NULL, NULL, 0u, o->verbose);
    if (err < 0) {
        fprintf(stderr, "error: " WHO ": control loop stopped (%s)\n", it2_strerror(err));
        return 1;
    }
    if (o->params_out && run_app_params(app, o->params_out, 1, WHO) < 0) {
        return 1;
    }
    if (it2sim_run_write(sim, NULL) < 0) {
        fprintf(stderr, "error: " WHO ": cannot write the simulator's record: %s\n",
                strerror(errno));
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        return usage(stdout, 0);
    }
    int k = split_at_dashes(argc, argv);
    if (k < 0) {
        return usage(stderr, 2);
    }
    /* The controller's options are `it2nav run`'s, and its errors say so. */
    char run_word[] = "run";
    argv[k] = run_word;
    struct run_opts o;
    int r = run_opts_parse(argc - k, argv + k, "params-in,params-out,verbose", &o);
    if (r != 0) {
        return r > 0 ? 0 : 2;
    }
    static struct it2_app app;
    if (it2_app_setup(&app, &o.run) < 0) {
        fprintf(stderr, "error: " WHO ": --algo: '%s' is not in this build\n",
                it2_algo_name((enum it2_algo)o.run.algo));
        return 2;
    }
    if (o.params_in && run_app_params(&app, o.params_in, 0, WHO) < 0) {
        return 1;
    }
    char err[512];
    it2sim_handle *sim = it2sim_create(k - 1, (const char *const *)(argv + 1), err, sizeof err);
    if (!sim) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    int status = run(&app, sim, &o);
    it2sim_destroy(sim);
    return status;
}
