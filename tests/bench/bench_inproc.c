/* The in-process loop's rows of `make bench` (docs/performance.md): the
 * firmware (IT2FNN-Q, training) against the simulator library on the
 * default map, one process, bound by hal/inproc, and its compute bound.
 *
 *   loop      frames per second of it2_app_run over the whole run (the
 *             episodes, then the greedy run), setup left out;
 *   firmware  ns per frame of it2_app_step alone, on the same frames
 *             replayed (the network learns the same: same frames, same
 *             seed);
 *   sim       ns per frame of the simulator alone, answered with the same
 *             commands replayed (so it moves the same way);
 *   bound     1e9 / (firmware + sim): the loop's rate if the binding cost
 *             nothing.
 *
 *   bench_inproc --map FILE --episodes N --reps R --json FILE
 *
 * Each repetition times each part once over the whole run; the rows are
 * the repetitions' median and range. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_setup.h"
#include "bench.h"
#include "hal_inproc.h"
#include "it2sim.h"

struct recording {
    struct hal_frame *frames;
    struct hal_command *commands;
    size_t n, cap;
};

static it2sim_handle *open_sim(const char *map, const char *episodes)
{
    const char *argv[] = { "--map", map, "--episodes", episodes, "--seed", "1", "--quiet" };
    char err[256];
    it2sim_handle *sim = it2sim_create(7, argv, err, sizeof err);
    if (!sim) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    return sim;
}

static void setup_app(struct it2_app *app)
{
    struct it2_run_cfg cfg;
    it2_run_cfg_default(&cfg);
    if (it2_app_setup(app, &cfg) < 0) {
        fprintf(stderr, "error: bench_inproc: it2_app_setup failed\n");
        exit(1);
    }
}

/* The run's frames and the firmware's answers, for the replays. */
static void record(const char *map, const char *episodes, struct recording *r)
{
    static struct it2_app app;
    setup_app(&app);
    it2sim_handle *sim = open_sim(map, episodes);
    r->n = 0;
    for (;;) {
        if (r->n == r->cap) {
            r->cap = r->cap ? 2 * r->cap : 65536;
            r->frames = realloc(r->frames, r->cap * sizeof *r->frames);
            r->commands = realloc(r->commands, r->cap * sizeof *r->commands);
            if (!r->frames || !r->commands) {
                fprintf(stderr, "error: bench_inproc: out of memory\n");
                exit(1);
            }
        }
        struct hal_frame *f = &r->frames[r->n];
        it2sim_run_frame(sim, f, NULL);
        if (f->done) {
            break;
        }
        it2_app_step(&app, f, &r->commands[r->n]);
        it2sim_run_answer(sim, &r->commands[r->n]);
        r->n++;
    }
    it2sim_destroy(sim);
}

static double time_loop(const char *map, const char *episodes)
{
    static struct it2_app app;
    setup_app(&app);
    it2sim_handle *sim = open_sim(map, episodes);
    hal_inproc_attach(sim);
    hal_init();
    double t0 = bench_now_ns();
    int err = it2_app_run(&app);
    double dt = bench_now_ns() - t0;
    hal_deinit();
    it2sim_destroy(sim);
    if (err < 0) {
        fprintf(stderr, "error: bench_inproc: the loop stopped (%d)\n", err);
        exit(1);
    }
    bench_sink((double)app.input.frames);
    return dt;
}

static double time_firmware(const struct recording *r)
{
    static struct it2_app app;
    setup_app(&app);
    struct hal_command cmd;
    double t0 = bench_now_ns();
    for (size_t i = 0; i < r->n; i++) {
        it2_app_step(&app, &r->frames[i], &cmd);
    }
    double dt = bench_now_ns() - t0;
    bench_sink((double)cmd.q[0]);
    return dt;
}

static double time_sim(const char *map, const char *episodes, const struct recording *r)
{
    it2sim_handle *sim = open_sim(map, episodes);
    struct hal_frame f;
    double t0 = bench_now_ns();
    for (size_t i = 0; i < r->n; i++) {
        it2sim_run_frame(sim, &f, NULL);
        it2sim_run_answer(sim, &r->commands[i]);
    }
    it2sim_run_frame(sim, &f, NULL);
    double dt = bench_now_ns() - t0;
    bench_sink((double)f.goal_dist_m);
    it2sim_destroy(sim);
    return dt;
}

int main(int argc, char **argv)
{
    const char *map = "maps/default.json", *episodes = "50", *json = NULL;
    int reps = 5;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--map")) {
            map = argv[i + 1];
        } else if (!strcmp(argv[i], "--episodes")) {
            episodes = argv[i + 1];
        } else if (!strcmp(argv[i], "--reps")) {
            reps = atoi(argv[i + 1]);
        } else if (!strcmp(argv[i], "--json")) {
            json = argv[i + 1];
        }
    }
    if (reps < 1 || reps > BENCH_REPS_MAX) {
        fprintf(stderr, "usage: bench_inproc --map FILE --episodes N --reps R --json FILE\n");
        return 2;
    }
    bench_set_reps(reps);
    struct recording r = { 0 };
    record(map, episodes, &r);
    double loop[BENCH_REPS_MAX], fw[BENCH_REPS_MAX], sim[BENCH_REPS_MAX], bound[BENCH_REPS_MAX];
    double ratio[BENCH_REPS_MAX];
    for (int k = 0; k < reps; k++) {
        double l = time_loop(map, episodes);
        double f = time_firmware(&r);
        double s = time_sim(map, episodes, &r);
        /* A frame of the loop is one answered frame; the done frame is not. */
        loop[k] = 1e9 * (double)r.n / l;
        fw[k] = f / (double)r.n;
        sim[k] = s / (double)r.n;
        bound[k] = 1e9 / (fw[k] + sim[k]);
        ratio[k] = loop[k] / bound[k];
    }
    struct bench_stats sl, sf, ss, sb, sr;
    bench_stats_of(loop, reps, &sl);
    bench_stats_of(fw, reps, &sf);
    bench_stats_of(sim, reps, &ss);
    bench_stats_of(bound, reps, &sb);
    bench_stats_of(ratio, reps, &sr);
    printf("in-process loop, IT2FNN-Q training, %s, %s episodes, %zu frames (median [min, max] of %d):\n",
           map, episodes, r.n, reps);
    printf("  loop frames/s        %9.0f [%9.0f, %9.0f]\n", sl.med, sl.min, sl.max);
    printf("  firmware ns/frame    %9.0f [%9.0f, %9.0f]\n", sf.med, sf.min, sf.max);
    printf("  simulator ns/frame   %9.0f [%9.0f, %9.0f]\n", ss.med, ss.min, ss.max);
    printf("  bound frames/s       %9.0f [%9.0f, %9.0f]\n", sb.med, sb.min, sb.max);
    printf("  loop / bound         %9.3f [%9.3f, %9.3f]\n", sr.med, sr.min, sr.max);
    if (json) {
        FILE *out = fopen(json, "w");
        if (!out) {
            perror(json);
            return 1;
        }
        char extra[64];
        snprintf(extra, sizeof extra, ", \"frames\": %zu", r.n);
        bench_json_open(out);
        bench_json_row("inproc", "loop", 0, "per_s", &sl, extra);
        bench_json_row("inproc", "firmware_step", 0, "ns", &sf, extra);
        bench_json_row("inproc", "sim_step", 0, "ns", &ss, extra);
        bench_json_row("inproc", "bound", 0, "per_s", &sb, extra);
        bench_json_row("inproc", "loop_over_bound", 0, "ratio", &sr, extra);
        bench_json_close(); /* closes out */
    }
    free(r.frames);
    free(r.commands);
    return 0;
}
