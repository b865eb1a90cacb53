/* Cost of the control step on the Cortex-M4F, for `make size`: the real
 * control loop (it2_app_run) over a HAL of its own that makes up frames
 * (training episodes, greedy evaluation ones, then a greedy one that makes
 * no progress towards a blocked goal, so the detour layer stalls, looks
 * for gaps and follows a boundary) and times each step
 * from frame delivered to command written, on the board clock. Run
 * under QEMU -icount shift=0 the clock counts executed instructions (one
 * per nanosecond of virtual time); a calibration loop checks that.
 * Also times one forward pass and one learning step alone, and reads the
 * stack high-water mark. All of it for IT2FNN-Q, then for StreamQ (keys
 * prefixed sq_). Prints "bench: key value" lines. */
#include <string.h>

#include "app/it2_app.h"
#include "app/it2_models.h"
#include "board.h"
#include "common/it2_rng.h"
#include "hal.h"
#include "it2_err.h"
#include "mcu_harness.h"
#include "mcu_stack.h"
#include "semihost.h"

int main(void);

#define TRAIN_STEPS 400
#define EVAL_STEPS 100
#define EPISODE_STEPS 50
/* Twice the layer's stall: half a stall of policy alone, half of gap
 * checks beside the policy, then a stall's worth of following. */
#define STALL_STEPS ((int32_t)(2 * IT2_DETOUR_STALL_STEPS))
#define STALL_FIRST (TRAIN_STEPS + EVAL_STEPS)

struct timing {
    uint32_t n;
    uint64_t sum;
    uint32_t min, max;
};

static struct it2_rng frame_rng;
static int32_t next_seq;
static uint64_t t_frame;
static uint8_t t_eval, t_stall;
static struct timing train, eval, eval_stall;
static uint32_t stall_detour; /* of those, steps the detour layer drove */
static struct it2_app app;

static void timing_add(struct timing *t, uint32_t ticks)
{
    if (t->n == 0 || ticks < t->min) {
        t->min = ticks;
    }
    if (ticks > t->max) {
        t->max = ticks;
    }
    t->sum += ticks;
    t->n++;
}

int hal_init(void)
{
    board_init();
    it2_rng_seed(&frame_rng, 99u);
    return IT2_OK;
}

void hal_deinit(void)
{
}

void hal_motors_stop(void)
{
}

uint64_t hal_time_us(void)
{
    return board_clock_ticks() / (board_clock_hz() / 1000000u);
}

int hal_params_store(const void *blob, size_t n)
{
    (void)blob;
    (void)n;
    return IT2_E_IO;
}

int hal_params_load(void *buf, size_t cap, size_t *n)
{
    (void)buf;
    (void)cap;
    (void)n;
    return IT2_E_NODATA;
}

int hal_params_write(size_t total, size_t off, const void *piece, size_t n)
{
    (void)total;
    (void)off;
    (void)piece;
    (void)n;
    return IT2_E_IO;
}

int hal_params_read(unsigned copy, size_t off, void *piece, size_t n, size_t *total)
{
    (void)copy;
    (void)off;
    (void)piece;
    (void)n;
    (void)total;
    return IT2_E_NODATA;
}

void hal_log(const char *msg, int32_t value)
{
    harness_put("bench: log ");
    harness_put(msg);
    harness_put(" ");
    harness_put_i32(value);
    harness_eol();
}

/* Episodes of EPISODE_STEPS frames ending in a timeout, every obstacle
 * within sensor range so the speed law and the reward have work; then
 * one greedy episode of STALL_STEPS at a constant goal distance, the goal
 * straight ahead behind a wall 1 m off. */
int hal_frame_read(struct hal_frame *f, uint32_t timeout_ms)
{
    int32_t i = next_seq++;
    int stall = i >= STALL_FIRST;
    (void)timeout_ms;
    memset(f, 0, sizeof *f);
    f->seq = i;
    f->utime = (int64_t)i * 100000;
    f->episode = stall ? STALL_FIRST / EPISODE_STEPS : i / EPISODE_STEPS;
    f->step = stall ? i - STALL_FIRST : i % EPISODE_STEPS;
    f->done = i >= STALL_FIRST + STALL_STEPS;
    f->eval = i >= TRAIN_STEPS;
    f->timeout = f->step == (stall ? STALL_STEPS : EPISODE_STEPS) - 1;
    for (int b = 0; b < HAL_BEAMS; b++) {
        int wall = stall && b >= HAL_BEAMS / 2 - 2 && b <= HAL_BEAMS / 2 + 2;
        f->ranges_m[b] = wall ? 1.0f : it2_rng_range(&frame_rng, 0.3f, 4.9f);
    }
    f->range_max_m = ((float)HAL_RANGE_MAX_M);
    f->goal_dist_m = stall ? 8.0f : 12.0f - 0.15f * (float)f->step;
    f->goal_angle_rad = stall ? 0.0f : it2_rng_range(&frame_rng, -3.1f, 3.1f);
    t_eval = f->eval;
    t_stall = (uint8_t)stall;
    t_frame = board_clock_ticks();
    return IT2_OK;
}

int hal_command_write(const struct hal_command *cmd)
{
    uint32_t ticks = (uint32_t)(board_clock_ticks() - t_frame);
    (void)cmd;
    timing_add(t_stall ? &eval_stall : t_eval ? &eval : &train, ticks);
    /* the layer's mode after the step: following a boundary or homing */
    stall_detour += t_stall && (app.detour.side != 0 || app.detour.homing);
    return IT2_OK;
}

static __attribute__((noinline)) void setup(enum it2_algo algo)
{
    struct it2_model model;
    struct it2_agent agent;
    struct it2_agent_cfg acfg;
    struct it2_app_cfg cfg;
    it2_models_create(algo, 1u, &model);
    it2_agent_cfg_default(&acfg);
    it2_agent_init(&agent, &model, &acfg, 1u);
    it2_app_cfg_default(&cfg);
    it2_app_init(&app, &agent, &cfg);
}

/* 2 * n instructions: subs, bne per round. */
static __attribute__((noinline)) void spin(uint32_t n)
{
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n)::"cc");
}

/* Keys of the network the bench runs: "" for IT2FNN-Q's, "sq_" for
 * StreamQ's. */
static const char *prefix = "";

static void put_kv(const char *key, uint64_t v)
{
    harness_put("bench: ");
    harness_put(prefix);
    harness_put(key);
    harness_put(" ");
    harness_put_u32((uint32_t)v);
    harness_eol();
}

static void put_timing(const char *what, const struct timing *t)
{
    harness_put("bench: ");
    harness_put(prefix);
    harness_put(what);
    harness_put(" steps ");
    harness_put_u32(t->n);
    harness_put(" ticks_min ");
    harness_put_u32(t->min);
    harness_put(" ticks_mean ");
    harness_put_u32(t->n ? (uint32_t)(t->sum / t->n) : 0u);
    harness_put(" ticks_max ");
    harness_put_u32(t->max);
    harness_eol();
}

/* Mean ticks of one model call, over 100 calls at the frames' states. */
static __attribute__((noinline)) void time_model_calls(void)
{
    struct it2_model *m = &app.agent.model;
    struct it2_rng rng;
    struct timing fwd = { 0, 0, 0, 0 }, upd = { 0, 0, 0, 0 };
    it2_rng_seed(&rng, 7u);
    for (int i = 0; i < 100; i++) {
        float x[IT2_N_IN], q[IT2_N_OUT], td;
        for (int k = 0; k < IT2_N_IN; k++) {
            x[k] = it2_rng_range(&rng, k == IT2_N_IN - 1 ? -1.0f : 0.0f, 1.0f);
        }
        uint64_t t0 = board_clock_ticks();
        m->forward(m->net, x, q);
        uint64_t t1 = board_clock_ticks();
        const struct it2_transition tr = { x, (unsigned)i % IT2_N_OUT, 0.1f, 0.0f, 0.0f, 0, 0 };
        m->update(m->net, &tr, &td);
        uint64_t t2 = board_clock_ticks();
        timing_add(&fwd, (uint32_t)(t1 - t0));
        timing_add(&upd, (uint32_t)(t2 - t1));
    }
    put_timing("forward", &fwd);
    put_timing("update", &upd);
}

/* The control loop over the same frames, then the model calls alone, of
 * network algo. */
static int bench_network(enum it2_algo algo)
{
    static const struct timing none = { 0, 0, 0, 0 };
    next_seq = 0;
    it2_rng_seed(&frame_rng, 99u);
    train = none;
    eval = none;
    eval_stall = none;
    stall_detour = 0;
    setup(algo);
    int err = it2_app_run(&app);
    put_kv("run_result", (uint32_t)err);
    put_timing("train", &train);
    put_timing("eval", &eval);
    put_timing("eval_stall", &eval_stall);
    put_kv("eval_stall_detour", stall_detour);
    put_kv("updates", app.agent.updates);
    put_kv("refused", app.agent.refused);
    time_model_calls();
    return err;
}

int main(void)
{
    hal_init();
    uint64_t t0 = board_clock_ticks();
    spin(1000000u);
    uint64_t t1 = board_clock_ticks();
    uint64_t tr0 = board_clock_ticks();
    uint64_t tr1 = board_clock_ticks();
    put_kv("clock_hz", board_clock_hz());
    put_kv("calibration_instructions", 2000000u);
    put_kv("calibration_ticks", t1 - t0);
    put_kv("clock_read_ticks", tr1 - tr0);
    int err = bench_network(IT2_ALGO_IT2FNN_Q);
    prefix = "sq_";
    err |= bench_network(IT2_ALGO_STREAM_Q);
    prefix = "";
    put_kv("stack_used", mcu_stack_used());
    put_kv("stack_reserved", mcu_stack_size());
    semihost_exit(err == IT2_OK ? 0 : 1);
}
