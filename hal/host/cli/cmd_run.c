/* `it2nav run`: the controller on the host. The firmware's control loop,
 * bound to the simulator over LCM by hal/host. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_models.h"
#include "app/it2_setup.h"
#include "hal.h"
#include "hal_host.h"
#include "it2_err.h"
#include "run_app.h"
#include "run_options.h"

/* The firmware's counters and what the binding kept from the bus, once,
 * on one line. */
static void run_counters(const struct it2_app *app, int verbose)
{
    static const char *const names[] = { "host_frames", "host_repeats", "host_stale",
                                         "host_corrupt", "host_claims", "host_bad_tag" };
    struct hal_host_stats hs;
    hal_host_stats(&hs);
    const uint32_t values[] = { hs.frames, hs.repeats, hs.stale, hs.corrupt, hs.claims,
                                hs.bad_tag };
    run_app_counters(stderr, app, names, values, 6u, verbose);
}

int cmd_run(int argc, char **argv)
{
    struct run_opts o;
    static struct it2_app app;
    int r = run_opts_parse(argc, argv, "lcm,params-in,params-out,key-file,insecure,verbose", &o);
    if (r != 0) {
        return r > 0 ? 0 : 2;
    }
    /* Without a key anyone on the bus can drive the robot: only on request. */
    static uint8_t key[HAL_HOST_KEY_BYTES];
    if (o.key_file && o.insecure) {
        fprintf(stderr, "error: it2nav run: --key-file and --insecure exclude each other\n");
        return 2;
    }
    if (!o.key_file && !o.insecure) {
        fprintf(stderr, "error: it2nav run: no key: pass --key-file FILE (tools/experiment "
                "makes one per run) or --insecure\n");
        return 2;
    }
    if (o.key_file && hal_host_read_key(o.key_file, key, "it2nav run") < 0) {
        return 2;
    }
    if (o.insecure) {
        fprintf(stderr, "it2nav run: --insecure: messages are not authenticated; anyone on "
                "the bus can drive this run\n");
    }
    if (it2_app_setup(&app, &o.run) < 0) {
        fprintf(stderr, "error: it2nav run: --algo: '%s' is not in this build\n",
                it2_algo_name((enum it2_algo)o.run.algo));
        return 2;
    }
    if (o.params_in && run_app_params(&app, o.params_in, 0, "it2nav run") < 0) {
        return 1;
    }
    struct hal_host_cfg hc = { o.lcm_url, NULL, "it2nav", o.key_file ? key : NULL };
    hal_host_configure(&hc);
    if (hal_init() < 0) {
        return 1;
    }
    int err = it2_app_run(&app);
    hal_deinit();
    run_counters(&app, o.verbose);
    if (err == IT2_E_TIMEOUT) {
        fprintf(stderr, "error: it2nav run: no sensor frame within %g s on %s: "
                "motors stopped (is the simulator running?)\n",
                (double)o.run.app.frame_timeout_ms / 1000.0,
                o.lcm_url ? o.lcm_url : "the default LCM URL");
        return 3;
    }
    if (err < 0) {
        fprintf(stderr, "error: it2nav run: control loop stopped (%s)\n", it2_strerror(err));
        return 1;
    }
    if (o.params_out && run_app_params(&app, o.params_out, 1, "it2nav run") < 0) {
        return 1;
    }
    return 0;
}
