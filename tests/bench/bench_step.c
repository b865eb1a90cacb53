/* Control-step rows of `make bench` (docs/performance.md): one forward
 * pass at x and one learning update at the previous x, as it2_agent does
 * per frame, for each agent; with the step's float operations counted from
 * the code (the derivation is in docs/performance.md) at the branches the
 * same steps take, so that time per flop can be printed. */
#include "bench.h"

#include <math.h>
#include <string.h>

#include "common/it2_rng.h"
#include "km/km.h"
#include "net/it2fnn.h"
#if BENCH_BASELINES
#include "net/fnn.h"
#include "net/mlp.h"
#endif

#define B_STEPS 256 /* one period of the input trajectory */

/* float operations of it2_expf: 11 mul + 10 add (common/it2_math.c). */
#define B_EXP_FLOPS 21.0

static float b_x[B_STEPS][IT2_N_IN];

/* A periodic trajectory through the input space, as a robot's state moves
 * smoothly from frame to frame. */
static void b_trajectory(void)
{
    for (int t = 0; t < B_STEPS; t++) {
        double w = 6.283185307179586 * t / B_STEPS;
        b_x[t][0] = (float)(0.5 + 0.45 * sin(w));
        b_x[t][1] = (float)(0.5 + 0.45 * cos(2.0 * w));
        b_x[t][2] = (float)(0.5 + 0.45 * sin(3.0 * w + 1.0));
        b_x[t][3] = (float)(0.95 * sin(w + 0.5));
    }
}

/* One control step t: Q at x_t (which picks the bootstrap target), then
 * the update of Q(x_{t-1}, a_{t-1}) towards r + gamma max Q(x_t). */
static double b_step_once(struct it2_model *m, long t)
{
    const float *x = b_x[t % B_STEPS];
    const float *xp = b_x[(t + B_STEPS - 1) % B_STEPS];
    float q[IT2_N_OUT], mx, e = 0.0f;

    m->forward(m->net, x, q);
    mx = q[0];
    for (unsigned k = 1; k < IT2_N_OUT; k++) {
        mx = q[k] > mx ? q[k] : mx;
    }
    const struct it2_transition tr = {
        xp, (unsigned)((t + B_STEPS - 1) % IT2_N_OUT), 0.01f, IT2_GAMMA, mx, 0, 0,
    };
    m->update(m->net, &tr, &e);
    return (double)e;
}

/* ---- float operations per step, from the code ------------------------ */

/* EIASC, one end that crosses k of n rules: per position reached the
 * consequent's sign (1 mul) and the stop test a <= c b (1 mul); per rule
 * crossed d = hi - lo, a += c d, b += d (4); y = a / b; the rounding bound
 * of km_end (4 mul). */
static double b_eiasc_end(size_t k, size_t n)
{
    return 2.0 * (double)(k + (k < n)) + 4.0 * (double)k + 1.0 + 4.0;
}

/* km_interval (EIASC) of one output at switch points l, r: the all-lower
 * sums (1 mul + 3 add per rule, 3 to combine), both ends, q = (l + r) / 2. */
static double b_eiasc(size_t l, size_t r, size_t n)
{
    return 4.0 * (double)n + 3.0 + b_eiasc_end(l, n) +
           b_eiasc_end(n - r, n) + 2.0;
}

/* km_interval_fired (EIASC), one output of a forward pass: sum lo c alone
 * (1 mul + 1 add per rule, 1 to combine), both ends, q; the firing sums
 * km_firing_sums forms once per pass (2 add per rule, 2 to combine) are
 * counted by the caller. */
static double b_eiasc_fired(size_t l, size_t r, size_t n)
{
    return 2.0 * (double)n + 1.0 + b_eiasc_end(l, n) +
           b_eiasc_end(n - r, n) + 2.0;
}

/* Sets whose core [m1, m2] does not hold x: their upper grade is a
 * Gaussian (the lower grade always is). */
static double b_it2_outside(const struct it2fnn *net, const float *x)
{
    double out = 0.0;
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < IT2_SETS; j++) {
            const struct it2_set *s = &net->p.sets[i][j];
            out += (x[i] < s->m1 || x[i] > s->m2) ? 1.0 : 0.0;
        }
    }
    return out;
}

static size_t b_grid_muls(size_t k)
{
    size_t m = 0, p = 1;
    for (size_t i = 0; i < IT2_N_IN; i++) {
        p *= k;
        m += p;
    }
    return m;
}

/* it2fnn_fire: per set the midpoint (2) and one Gaussian (sub, div, 2 mul,
 * exp) for the lower grade, one more for the upper grade outside the core;
 * the grid products for lower and upper firings. */
static double b_it2_fire(double outside)
{
    double gauss = 4.0 + B_EXP_FLOPS;
    return 2.0 * IT2_N_IN * IT2_SETS +
           gauss * ((double)(IT2_N_IN * IT2_SETS) + outside) +
           2.0 * (double)b_grid_muls(IT2_SETS);
}

/* Switch points EIASC finds for every output of net at x (a copy fires). */
static void b_it2_switch(const struct it2fnn *net, const float *x,
                         size_t l[IT2_N_OUT], size_t r[IT2_N_OUT])
{
    static struct it2fnn c;
    float q[IT2_N_OUT];

    c = *net;
    it2fnn_forward(&c, x, q);
    for (size_t k = 0; k < IT2_N_OUT; k++) {
        struct km_result res;
        km_interval(KM_ALGO_EIASC, c.p.w[k], c.fire_lo, c.fire_hi,
                    c.order[k], IT2_RULES, &res);
        l[k] = res.l;
        r[k] = res.r;
    }
}

/* Flops of one IT2FNN-Q step (forward at x, update of output a at xp),
 * as it2fnn.c computes it (docs/performance.md has the derivation). */
static double b_it2_step_flops(const struct it2fnn *net, const float *x,
                               const float *xp, unsigned a)
{
    size_t l[IT2_N_OUT], r[IT2_N_OUT];
    double n = IT2_RULES, f = 0.0, out;
    /* gauss_deriv_at: z (sub, div), dm (mul, div), ds (mul); the Gaussian
     * itself comes from the firing */
    double gd = 5.0;

    /* forward at x: fire, the firing sums, then sort (no flops) and
     * reduce each output */
    b_it2_switch(net, x, l, r);
    f += b_it2_fire(b_it2_outside(net, x)) + 2.0 * n + 2.0;
    for (size_t k = 0; k < IT2_N_OUT; k++) {
        f += b_eiasc_fired(l[k], r[k], IT2_RULES);
    }
    /* update at xp: forward_one (fire, one reduction, the two firing sums,
     * two reciprocals), e = target - q */
    b_it2_switch(net, xp, l, r);
    out = b_it2_outside(net, xp);
    f += b_it2_fire(out) + b_eiasc(l[a], r[a], IT2_RULES) + 2.0 * n + 2.0 +
         1.0;
    /* grade_grads, per rule: firing_grad (6); per firing gradient that is
     * not zero (the upper one is between the switch points, the lower one
     * between r and l) the other grades' products (6) and 4 accumulations
     * (mul + add) */
    f += 6.0 * n +
         14.0 * (2.0 * n - (double)(l[a] > r[a] ? l[a] - r[a] : r[a] - l[a]));
    /* stepped_sets, once: per set the grade derivatives (midpoint 2, the
     * lower grade's, the upper grade's outside the core), set_grad (9),
     * the stepped set (9) */
    f += (double)(IT2_N_IN * IT2_SETS) * (2.0 + gd + 18.0) + gd * out;
    /* step_is_finite: ew (1), the weights' bound (sum |w|, n adds; a_l +
     * a_r, times |ew|, plus: 3); apply_step: ew (1), per rule weight_grad
     * and w + ew g (5) */
    f += 1.0 + n + 3.0 + 1.0 + 5.0 * n;
    return f;
}

#if BENCH_BASELINES
/* Flops of one FNN-Q step: fnn_fire is 24 Gaussians, the grid products,
 * the firing sum and its reciprocal; an output is a dot product and a
 * division. The update fires again, one output, e; grade_grads per rule
 * (w - q, it2_rules_others 12, 8 accumulations) and 24 scalings; twice
 * (check, step) ew, per rule w + ew f / S (3), per set the derivatives of
 * a grade that was not cut (gauss + 3), 2 for the gradient, 6 stepped. */
static double b_fnn_step_flops(const struct fnn *net, const float *x,
                               const float *xp)
{
    static struct fnn c;
    double n = FNN_RULES, sets = IT2_N_IN * FNN_SETS, gauss = 4.0 + B_EXP_FLOPS;
    double fire = sets * gauss + (double)b_grid_muls(FNN_SETS) + n + 1.0;
    double live = 0.0;
    float q[IT2_N_OUT];

    c = *net;
    fnn_forward(&c, xp, q);
    for (size_t m = 0; m < IT2_N_IN * FNN_SETS; m++) {
        live += c.grade[m] > 0.0f ? 1.0 : 0.0;
    }
    (void)x;
    return fire + IT2_N_OUT * (2.0 * n + 1.0) + fire + (2.0 * n + 1.0) +
           1.0 + 21.0 * n + sets +
           2.0 * (1.0 + 3.0 * n + sets * 8.0 + live * (gauss + 3.0));
}

/* tanh of it2_math.c at z: 2a (1), expm1 by the polynomial (13) near 0 or
 * by exp - 1 (22), e / (e + 2) (2); nothing past |z| >= 9. */
static double b_tanh_flops(float z)
{
    float a = z < 0.0f ? -z : z;
    if (!(a < 9.0f)) {
        return 0.0;
    }
    return 1.0 + (2.0f * a < 0.34f ? 13.0 : B_EXP_FLOPS + 1.0) + 2.0;
}

/* Flops of one BP-Q step: hidden layer (4 mul + 4 add + tanh per unit),
 * 5 outputs of 16 mul + 16 add; the update recomputes the hidden layer and
 * one output, e and rate e, then check and step: b2 (1), per unit the
 * hidden gradient (3), its scaling (1), w2 (2), b1 (1), w1 (8). */
static double b_mlp_step_flops(const struct mlp *net, const float *x,
                               const float *xp)
{
    double f = 0.0, h = MLP_HIDDEN;
    for (int pass = 0; pass < 2; pass++) {
        const float *v = pass ? xp : x;
        for (size_t j = 0; j < MLP_HIDDEN; j++) {
            float z = net->p.b1[j];
            for (size_t i = 0; i < IT2_N_IN; i++) {
                z += net->p.w1[j][i] * v[i];
            }
            f += 8.0 + b_tanh_flops(z);
        }
    }
    return f + IT2_N_OUT * 32.0 + 32.0 + 2.0 + 2.0 * (1.0 + 15.0 * h);
}
#endif

/* ---- timing ---------------------------------------------------------- */

enum b_agent { B_IT2, B_FNN, B_MLP };

struct b_model {
    enum b_agent kind;
    struct it2_model m;
};

static struct it2fnn b_it2_net;
#if BENCH_BASELINES
static struct fnn b_fnn_net;
static struct mlp b_mlp_net;
#endif

static void b_create(enum b_agent kind, struct b_model *b)
{
    struct it2_rng rng;

    it2_rng_seed(&rng, 1u);
    b->kind = kind;
    if (kind == B_IT2) {
        it2fnn_init(&b_it2_net, &rng);
        it2fnn_model(&b_it2_net, &b->m);
    }
#if BENCH_BASELINES
    else if (kind == B_FNN) {
        fnn_init(&b_fnn_net, IT2_ALGO_FNN_Q, &rng);
        fnn_model(&b_fnn_net, &b->m);
    } else {
        mlp_init(&b_mlp_net, &rng);
        mlp_model(&b_mlp_net, &b->m);
    }
#endif
}

static double b_flops_at(const struct b_model *b, long t)
{
    const float *x = b_x[t % B_STEPS];
    const float *xp = b_x[(t + B_STEPS - 1) % B_STEPS];
    unsigned a = (unsigned)((t + B_STEPS - 1) % IT2_N_OUT);

    if (b->kind == B_IT2) {
        return b_it2_step_flops(b->m.net, x, xp, a);
    }
#if BENCH_BASELINES
    if (b->kind == B_FNN) {
        return b_fnn_step_flops(b->m.net, x, xp);
    }
    return b_mlp_step_flops(b->m.net, x, xp);
#else
    return 0.0;
#endif
}

/* Mean flops per step over one period of the trajectory, counted while
 * the network learns along it as the timed runs do (then re-created). */
static double b_count(enum b_agent kind)
{
    struct b_model b;
    double f = 0.0;

    b_create(kind, &b);
    for (long t = 0; t < B_STEPS; t++) {
        f += b_flops_at(&b, t);
        b_step_once(&b.m, t);
    }
    return f / B_STEPS;
}

/* ns per step of each repetition, the fastest of BENCH_SUBRUNS runs of
 * `calls` steps (the trajectory goes on from run to run). */
static void b_time_steps(enum b_agent kind, long calls, double *ns, int reps)
{
    struct b_model b;
    long t = 0;

    b_create(kind, &b);
    for (int r = 0; r < reps; r++) {
        ns[r] = 1e300;
        for (int i = 0; i < BENCH_SUBRUNS; i++) {
            double t0 = bench_now_ns(), s = 0.0, dt;
            for (long j = 0; j < calls; j++, t++) {
                s += b_step_once(&b.m, t);
            }
            dt = (bench_now_ns() - t0) / (double)calls;
            ns[r] = dt < ns[r] ? dt : ns[r];
            bench_sink(s);
        }
    }
}

/* A step row: time per step, flops, ns per flop. */
static void b_step_row(const char *section, const char *name, long n,
                       enum b_agent kind, long calls, struct bench_stats *st,
                       double *flops)
{
    double ns[BENCH_REPS_MAX];
    char extra[128];
    int reps = bench_reps();

    b_trajectory();
    *flops = b_count(kind);
    b_time_steps(kind, calls, ns, reps);
    bench_stats_of(ns, reps, st);
    snprintf(extra, sizeof extra, ", \"flops\": %.0f, \"ns_per_flop\": %.4g",
             *flops, st->med / *flops);
    bench_json_row(section, name, n, "ns", st, extra);
}

#if BENCH_BASELINES
void bench_step(void)
{
    static const char *const names[] = { "it2fnn-q", "fnn-q", "bp-q" };
    static const enum b_agent kinds[] = { B_IT2, B_FNN, B_MLP };
    static const long calls[] = { 64, 8, 256 };

    printf("one control step (forward at x + update at the previous x), ns "
           "per step (median [min, max]):\n");
    for (int i = 0; i < 3; i++) {
        struct bench_stats st;
        double flops;
        b_step_row("step", names[i], 0, kinds[i], calls[i], &st, &flops);
        printf("  %-9s %9.0f [%7.0f, %7.0f]   %7.0f flops   %.3f ns/flop\n",
               names[i], st.med, st.min, st.max, flops, st.med / flops);
    }
}

int bench_step_loop(const char *algo, long steps)
{
    struct b_model b;
    double s = 0.0;
    enum b_agent kind = !strcmp(algo, "it2fnn-q") ? B_IT2
                        : !strcmp(algo, "fnn-q") ? B_FNN
                        : !strcmp(algo, "bp-q")  ? B_MLP : (enum b_agent)-1;

    if ((int)kind < 0) {
        return 2;
    }
    b_trajectory();
    b_create(kind, &b);
    for (long t = 0; t < steps; t++) {
        s += b_step_once(&b.m, t);
    }
    bench_sink(s);
    printf("%ld steps of %s: %.0f flops per step\n", steps, algo,
           b_count(kind));
    return 0;
}
#else
/* The IT2FNN-Q step of this build's rule count (IT2_SETS^4). */
void bench_step_rules(void)
{
    struct bench_stats st;
    double flops;
    long calls = 64L * 81 / IT2_RULES + 4;

    b_step_row("rules", "it2fnn-q", IT2_RULES, B_IT2, calls, &st, &flops);
    printf("  %d sets per input, %4d rules: %9.0f ns [%7.0f, %7.0f]   "
           "%8.0f flops   %.3f ns/flop\n", IT2_SETS, IT2_RULES, st.med,
           st.min, st.max, flops, st.med / flops);
}
#endif
