/* Interval type-2 fuzzy neural network (it2fnn.h). */
#include <stddef.h>

#include "common/it2_math.h"
#include "params/it2_blob.h"
#include "net/it2_rules.h"
#include "net/it2fnn.h"

#define IN_GOAL (IT2_N_IN - 1) /* the goal angle; the others are distances */
#define N_GRADES (IT2_N_IN * IT2_SETS)

/* it2_isfinite, inlined: x - x is 0 exactly when x is finite (NaN for an
 * infinity or a NaN), the same answer as its exponent test. */
static int finite(float x)
{
    return x - x == 0.0f;
}

/* |x| by its sign bit (one instruction where the compiler knows it). */
#if defined(__GNUC__)
#define abs_of(x) __builtin_fabsf(x)
#else
static float abs_of(float x)
{
    return x < 0.0f ? -x : x;
}
#endif

/* Kept out of line to bound the stack (see learn); inlined where the
 * caller's loop keeps the arguments in registers (grade_grads). */
#if defined(__GNUC__)
#define IT2_NOINLINE __attribute__((noinline))
#define IT2_INLINE static inline __attribute__((always_inline))
#else
#define IT2_NOINLINE
#define IT2_INLINE static inline
#endif

/* The rule base, chosen here once so the hot path has no branch on it. */
#if IT2_RULE_BASE == IT2_RULES_GRID
/* it2_rules_grid's loops with the set count a constant, so that they
 * unroll and vectorise here: the same products in the same places, so the
 * same bits (the library's copy takes k at run time, in another unit). */
static void fire_rules(const float *mu, float *f)
{
    size_t n = 1;

    f[0] = 1.0f;
    /* Unrolled over the inputs, so that each level's n is a constant. */
#if defined(__GNUC__)
#pragma GCC unroll 8
#endif
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = IT2_SETS; j-- > 0;) {
            /* In a local: the grades are not the firings, but the compiler
             * must assume they may be and would load m_j per product. */
            const float m_j = mu[i * IT2_SETS + j];
            float *out = f + j * n;
#if defined(__GNUC__)
#pragma GCC unroll 3
#endif
            for (size_t p = 0; p < n; p++)
                out[p] = f[p] * m_j;
        }
        n *= IT2_SETS;
    }
}
#if IT2_N_IN != 4 /* four inputs: grade_grads indexes the grades itself */
/* it2_rules_grid_sets in 32-bit arithmetic (r < IT2_RULES), where each
 * constant division is a multiply and a shift. */
static void rule_sets(size_t r, size_t sets[IT2_N_IN])
{
    unsigned u = (unsigned)r;

    for (size_t i = 0; i < IT2_N_IN; i++) {
        sets[i] = u % IT2_SETS;
        u /= IT2_SETS;
    }
}
#endif
#elif IT2_RULE_BASE == IT2_RULES_DIAGONAL
static void fire_rules(const float *mu, float *f)
{
    it2_rules_diagonal(mu, IT2_SETS, f);
}
static void rule_sets(size_t r, size_t sets[IT2_N_IN])
{
    it2_rules_diagonal_sets(r, IT2_SETS, sets);
}
#else
#error "IT2_RULE_BASE must be IT2_RULES_GRID or IT2_RULES_DIAGONAL"
#endif

#if IT2_SETS == IT2_EXPERT_SETS
static void expert_sets(struct it2_set *s, int goal)
{
    for (unsigned j = 0; j < IT2_SETS; j++)
        it2_set_expert(goal, j, &s[j]);
}
#else
/* No table for this many sets: spread them evenly over the input range,
 * centres uncertain by a tenth of the spacing, sigma half the spacing. */
static void expert_sets(struct it2_set *s, int goal)
{
    float lo = goal ? -1.0f : 0.0f, span = 1.0f - lo;
    float d = IT2_SETS > 1 ? span / (float)(IT2_SETS - 1) : span;

    for (size_t j = 0; j < IT2_SETS; j++) {
        float c = IT2_SETS > 1 ? lo + d * (float)j : lo + 0.5f * span;
        s[j].m1 = c - 0.05f * d;
        s[j].m2 = c + 0.05f * d;
        s[j].sigma = 0.5f * d;
    }
}
#endif

void it2fnn_init(struct it2fnn *net, struct it2_rng *rng)
{
    for (size_t i = 0; i < IT2_N_IN; i++)
        expert_sets(net->p.sets[i], i == IN_GOAL);
    for (size_t k = 0; k < IT2_N_OUT; k++) {
        for (size_t r = 0; r < IT2_RULES; r++)
            net->p.w[k][r] = it2_rng_range(rng, -0.01f, 0.01f);
        km_order_init(net->order[k], IT2_RULES);
    }
    net->sorted = 0;
    net->rates = (struct it2_rates)IT2_RATES_DEFAULT;
    net->km_algo = IT2_TYPE_REDUCER;
    for (size_t m = 0; m < N_GRADES; m++)
        net->grade_lo[m] = net->grade_hi[m] = 0.0f;
    for (size_t r = 0; r < IT2_RULES; r++)
        net->fire_lo[r] = net->fire_hi[r] = 0.0f;
    net->refused = 0;
}

int it2fnn_fire(struct it2fnn *net, const float x[IT2_N_IN])
{
    for (size_t i = 0; i < IT2_N_IN; i++) {
        if (!it2_isfinite(x[i]))
            return IT2_E_RANGE;
        for (size_t j = 0; j < IT2_SETS; j++) {
            struct it2_grade g;
            it2_set_grade(&net->p.sets[i][j], x[i], &g);
            net->grade_lo[i * IT2_SETS + j] = g.lo;
            net->grade_hi[i * IT2_SETS + j] = g.hi;
        }
    }
    fire_rules(net->grade_lo, net->fire_lo);
    fire_rules(net->grade_hi, net->fire_hi);
    return IT2_OK;
}

/* net->sorted has a bit per output. */
typedef char it2fnn_outputs_fit_sorted[IT2_N_OUT <= 32 ? 1 : -1];

void it2fnn_params_written(struct it2fnn *net)
{
    net->sorted = 0;
}

/* order[k] sorted for w[k]. The weights change only in a learning step
 * (one output's) or from outside (it2fnn_params_written): a greedy step
 * sorts nothing, a training step one output. A sort of a sorted order
 * changes nothing, so skipping it leaves every result as it was. */
static void sort_output(struct it2fnn *net, size_t k)
{
    uint32_t bit = (uint32_t)1 << k;

    if (!(net->sorted & bit)) {
        km_sort(net->p.w[k], net->order[k], IT2_RULES);
        net->sorted |= bit;
    }
}

/* Interval [y_l, y_r] of output k over the last firing. */
static int reduce(struct it2fnn *net, size_t k, struct km_result *res)
{
    sort_output(net, k);
    return km_interval(net->km_algo, net->p.w[k], net->fire_lo,
                       net->fire_hi, net->order[k], IT2_RULES, res);
}

int it2fnn_forward(struct it2fnn *net, const float x[IT2_N_IN],
                   float q[IT2_N_OUT])
{
    struct km_firing fired;
    float slc[IT2_N_OUT];
    int err = it2fnn_fire(net, x);

    /* The outputs share the firing, so its sums are formed once, and each
     * output's sum lo w in one pass over the firing. */
    if (err == IT2_OK) {
        km_firing_sums(net->fire_lo, net->fire_hi, IT2_RULES, &fired);
        km_firing_dots(net->p.w[0], IT2_RULES, IT2_N_OUT, net->fire_lo,
                       IT2_RULES, slc);
    }
    for (size_t k = 0; err == IT2_OK && k < IT2_N_OUT; k++) {
        struct km_result res;
        sort_output(net, k);
        err = km_interval_dotted(net->km_algo, net->p.w[k], net->fire_lo,
                                 net->fire_hi, net->order[k], IT2_RULES,
                                 &fired, slc[k], &res);
        /* Halves first: the mean of two finite floats stays finite (the
         * sum of two ends near FLT_MAX would not); the same bits else. */
        if (err == IT2_OK)
            q[k] = 0.5f * res.y_l + 0.5f * res.y_r;
    }
    return err;
}

/* What the backward pass of one output needs from its forward pass. Rule
 * order[p] takes part in y_l with its upper firing when p < l, else its
 * lower one, and in y_r with its lower firing when p < r, else its upper. */
struct bwd {
    size_t k;               /* the output */
    const float *w;         /* w[k] */
    const km_idx_t *order;  /* order[k], w ascending */
    float y_l, y_r;         /* the interval */
    float a_l, a_r;         /* 0.5 / S_l, 0.5 / S_r: the firing sums, with
                               the 1/2 of Q = (y_l + y_r) / 2 folded in */
    size_t l, r;            /* switch points */
};

/* The sorted positions fall in three runs between the switch points, each
 * taking one firing array at each end: before min(l, r) hi at y_l and lo
 * at y_r, from max(l, r) on lo and hi; between them lo at both ends
 * (l < r) or hi at both. A loop over the runs in order visits the rules
 * as a loop over p does, without the two tests per rule. */
struct run {
    size_t p0, p1;          /* positions p0 .. p1 - 1 */
    const float *f_l, *f_r; /* the firings y_l and y_r take there */
};

/* Run k (0, 1, 2) of switch points l and r; one at a time, so that it
 * can stay in registers. */
static struct run run_of(const struct it2fnn *net, size_t l, size_t r,
                         size_t k)
{
    size_t lo = l < r ? l : r, hi = l < r ? r : l;
    const float *mid = l < r ? net->fire_lo : net->fire_hi;

    if (k == 0)
        return (struct run){ 0, lo, net->fire_hi, net->fire_lo };
    if (k == 1)
        return (struct run){ lo, hi, mid, mid };
    return (struct run){ hi, IT2_RULES, net->fire_lo, net->fire_hi };
}

/* Fire at x, reduce output k and fill b. Returns as it2fnn_forward. */
static int forward_one(struct it2fnn *net, const float x[IT2_N_IN],
                       size_t k, float *q, struct bwd *b)
{
    struct km_result res;
    float s_l = 0.0f, s_r = 0.0f;
    int err = it2fnn_fire(net, x);

    if (err == IT2_OK)
        err = reduce(net, k, &res);
    if (err < 0)
        return err;
    b->k = k;
    b->w = net->p.w[k];
    b->order = net->order[k];
    b->l = res.l;
    b->r = res.r;
    for (size_t n = 0; n < 3; n++) {
        struct run u = run_of(net, b->l, b->r, n);
        for (size_t p = u.p0; p < u.p1; p++) {
            size_t rule = b->order[p];
            s_l += u.f_l[rule];
            s_r += u.f_r[rule];
        }
    }
    /* KM answers with every upper firing > 0 somewhere, yet the firings
     * one end uses may all have underflowed: no gradient there. */
    if (!(s_l > 0.0f) || !(s_r > 0.0f))
        return IT2_E_NOFIRE;
    b->y_l = res.y_l;
    b->y_r = res.y_r;
    b->a_l = 0.5f / s_l;
    b->a_r = 0.5f / s_r;
    *q = 0.5f * res.y_l + 0.5f * res.y_r; /* as it2fnn_forward */
    return IT2_OK;
}

/* dQ/dw of the rule in sorted position p: (f_l / S_l + f_r / S_r) / 2. */
static float weight_grad(const struct it2fnn *net, const struct bwd *b,
                         size_t p)
{
    size_t rule = b->order[p];
    float f_l = p < b->l ? net->fire_hi[rule] : net->fire_lo[rule];
    float f_r = p < b->r ? net->fire_lo[rule] : net->fire_hi[rule];

    return f_l * b->a_l + f_r * b->a_r;
}

/* dQ/d(lower firing) and dQ/d(upper firing) of the rule in sorted
 * position p, from dy/df = (w - y) / S at each end. */
static void firing_grad(const struct bwd *b, size_t p, float *g_lo,
                        float *g_hi)
{
    float w = b->w[b->order[p]];
    float d_l = (w - b->y_l) * b->a_l;
    float d_r = (w - b->y_r) * b->a_r;

    *g_lo = (p < b->l ? 0.0f : d_l) + (p < b->r ? d_r : 0.0f);
    *g_hi = (p < b->l ? d_l : 0.0f) + (p < b->r ? 0.0f : d_r);
}

/* dQ/dmu of every lower and upper grade at the last firing, summed over
 * the rules that share each set (product rule through the firings):
 * grade m's at g[2m] (lower) and g[2m + 1] (upper). The rest is room for
 * the stepped sets that replace them (stepped_sets), so that the update
 * forms each once and no second buffer is on the stack. */
struct grade_grads {
    float g[3 * N_GRADES];
};
#define GG_LO(gg, m) ((gg)->g[2 * (m)])
#define GG_HI(gg, m) ((gg)->g[2 * (m) + 1])

static void grade_grads_zero(struct grade_grads *gg)
{
    for (size_t m = 0; m < 2 * N_GRADES; m++)
        gg->g[m] = 0.0f;
}

#if IT2_RULE_BASE == IT2_RULES_GRID && IT2_N_IN == 4
/* The grid with four inputs, written out (the hot loop of the update):
 * rule u uses set u % K of input 0, (u / K) % K of input 1, and so on.
 * Each grade's gradient gains g times the product of the rule's other
 * grades, formed as it2_rules_others forms them (prefix times suffix,
 * x * 1 exact): [(m3 m2) m1, m0 (m3 m2), (m0 m1) m3, (m0 m1) m2], 6
 * products not 12. */
IT2_INLINE void add_rule(const float *mu, float *acc, const size_t m[IT2_N_IN],
                         float g)
{
    float m0 = mu[m[0]], m1 = mu[m[1]], m2 = mu[m[2]], m3 = mu[m[3]];
    float p01 = m0 * m1, p32 = m3 * m2;

    acc[2 * m[0]] += g * (p32 * m1);
    acc[2 * m[1]] += g * (m0 * p32);
    acc[2 * m[2]] += g * (p01 * m3);
    acc[2 * m[3]] += g * (p01 * m2);
}

/* Rules are visited in sorted order, as every accumulator's sum must be
 * (that order fixes its bits). A firing gradient of zero adds +-0 times
 * finite grades to each of its sums, which leaves them as they are (a
 * sum that starts at +0 never becomes -0), so it is skipped: the upper
 * firing's is zero for every rule between the switch points l and r. */
static void grade_grads(const struct it2fnn *net, const struct bwd *b,
                        struct grade_grads *gg)
{
    grade_grads_zero(gg);
    for (size_t p = 0; p < IT2_RULES; p++) {
        /* The digits from three constant divisions (each a multiply). */
        unsigned u = b->order[p], q1 = u / IT2_SETS, q2 = q1 / IT2_SETS,
                 q3 = q2 / IT2_SETS;
        size_t m[IT2_N_IN];
        float g_lo, g_hi;

        m[0] = u - q1 * IT2_SETS;
        m[1] = IT2_SETS + q1 - q2 * IT2_SETS;
        m[2] = 2 * IT2_SETS + q2 - q3 * IT2_SETS;
        m[3] = 3 * IT2_SETS + q3;
        firing_grad(b, p, &g_lo, &g_hi);
        if (g_lo != 0.0f)
            add_rule(net->grade_lo, &GG_LO(gg, 0), m, g_lo);
        if (g_hi != 0.0f)
            add_rule(net->grade_hi, &GG_HI(gg, 0), m, g_hi);
    }
}
#else
static void grade_grads(const struct it2fnn *net, const struct bwd *b,
                        struct grade_grads *gg)
{
    grade_grads_zero(gg);
    for (size_t p = 0; p < IT2_RULES; p++) {
        size_t sets[IT2_N_IN];
        float o_lo[IT2_N_IN], o_hi[IT2_N_IN], g_lo, g_hi;

        firing_grad(b, p, &g_lo, &g_hi);
        rule_sets(b->order[p], sets);
        it2_rules_others(net->grade_lo, IT2_SETS, sets, o_lo);
        it2_rules_others(net->grade_hi, IT2_SETS, sets, o_hi);
        for (size_t i = 0; i < IT2_N_IN; i++) {
            GG_LO(gg, i * IT2_SETS + sets[i]) += g_lo * o_lo[i];
            GG_HI(gg, i * IT2_SETS + sets[i]) += g_hi * o_hi[i];
        }
    }
}
#endif

/* it2_gauss_deriv's derivatives of the Gaussian N(m, sigma; x) whose value
 * n the firing already computed: the same operations after the exp. */
static void gauss_deriv_at(float n, float m, float sigma, float x, float *d_m,
                           float *d_sigma)
{
    float z = (x - m) / sigma;
    float dm = n * z / sigma; /* dN/dm = N (x - m) / sigma^2 */

    *d_m = dm;
    *d_sigma = dm * z; /* dN/dsigma = N (x - m)^2 / sigma^3 */
}

/* it2_set_grade_deriv of set s at the x of the last firing, from that
 * firing's grades g_lo, g_hi: the same branches and operations, without
 * its two exps (it2_gauss and it2_gauss_deriv form the same exponent, so
 * the firing holds the bits it would compute). Valid while s is the set
 * that fired: apply_step reads a set's gradient before it steps it. */
static void grade_deriv(const struct it2_set *s, float x, float g_lo,
                        float g_hi, struct it2_grade_deriv *d)
{
    float mid = 0.5f * (s->m1 + s->m2);
    float dm, ds;

    d->hi.m1 = d->hi.m2 = d->hi.sigma = 0.0f;
    if (x < s->m1)
        gauss_deriv_at(g_hi, s->m1, s->sigma, x, &d->hi.m1, &d->hi.sigma);
    else if (x > s->m2)
        gauss_deriv_at(g_hi, s->m2, s->sigma, x, &d->hi.m2, &d->hi.sigma);
    if (x <= mid) {
        gauss_deriv_at(g_lo, s->m2, s->sigma, x, &dm, &ds);
        d->lo.m1 = 0.0f;
        d->lo.m2 = dm;
    } else {
        gauss_deriv_at(g_lo, s->m1, s->sigma, x, &dm, &ds);
        d->lo.m1 = dm;
        d->lo.m2 = 0.0f;
    }
    d->lo.sigma = ds;
}

/* dQ/d(m1, m2, sigma) of set j of input i: its grade gradients a_lo,
 * a_hi through the membership branch that x selects. */
static void set_grad(const struct it2fnn *net, const float x[IT2_N_IN],
                     float a_lo, float a_hi, size_t i, size_t j,
                     struct it2_set *g)
{
    struct it2_grade_deriv d;
    size_t m = i * IT2_SETS + j;

    grade_deriv(&net->p.sets[i][j], x[i], net->grade_lo[m], net->grade_hi[m],
                &d);
    g->m1 = a_lo * d.lo.m1 + a_hi * d.hi.m1;
    g->m2 = a_lo * d.lo.m2 + a_hi * d.hi.m2;
    g->sigma = a_lo * d.lo.sigma + a_hi * d.hi.sigma;
}

int it2fnn_gradient(struct it2fnn *net, const float x[IT2_N_IN], unsigned k,
                    float *q, struct it2fnn_grad *g)
{
    struct bwd b;
    struct grade_grads gg;
    int err;

    if (k >= IT2_N_OUT)
        return IT2_E_INVAL;
    err = forward_one(net, x, k, q, &b);
    if (err < 0)
        return err;
    for (size_t p = 0; p < IT2_RULES; p++)
        g->w[b.order[p]] = weight_grad(net, &b, p);
    grade_grads(net, &b, &gg);
    for (size_t i = 0; i < IT2_N_IN; i++)
        for (size_t j = 0; j < IT2_SETS; j++)
            set_grad(net, x, GG_LO(&gg, i * IT2_SETS + j),
                     GG_HI(&gg, i * IT2_SETS + j), i, j, &g->sets[i][j]);
    return IT2_OK;
}

/* Every set after the step of error e, unconstrained, over the grade
 * gradients in gg: set m's m1, m2, sigma at g[3m], g[3m + 1], g[3m + 2].
 * From the last set down, each float a set overwrites holds a gradient of
 * a set already stepped or its own (read first): floor(3m / 2) >= m. */
static void stepped_sets(const struct it2fnn *net, const float x[IT2_N_IN],
                         struct grade_grads *gg, float e)
{
    for (size_t m = N_GRADES; m-- > 0;) {
        const struct it2_set *s = &net->p.sets[m / IT2_SETS][m % IT2_SETS];
        struct it2_set g;

        set_grad(net, x, GG_LO(gg, m), GG_HI(gg, m), m / IT2_SETS,
                 m % IT2_SETS, &g);
        gg->g[3 * m] = s->m1 + net->rates.centre * e * g.m1;
        gg->g[3 * m + 1] = s->m2 + net->rates.centre * e * g.m2;
        gg->g[3 * m + 2] = s->sigma + net->rates.sigma * e * g.sigma;
    }
}

/* 1 if every weight w + ew g stays finite, g = weight_grad. Firings are
 * in [0, 1], so with rounding monotone |g| <= a_l + a_r and
 * |w + ew g| <= sum |w| + |ew| (a_l + a_r), each side rounded as the
 * step rounds it: when that bound is finite so is every stepped weight,
 * and the exact test (every weight_grad formed, as the step forms it) is
 * needed only past it. A NaN weight makes the bound NaN, never finite. */
static int weights_stay_finite(const struct it2fnn *net, const struct bwd *b,
                               float ew)
{
    float sum = 0.0f;
    int ok = 1;

    for (size_t r = 0; r < IT2_RULES; r++)
        sum += abs_of(b->w[r]);
    if (finite(sum + abs_of(ew) * (b->a_l + b->a_r)))
        return 1;
    for (size_t p = 0; p < IT2_RULES; p++)
        ok &= finite(b->w[b->order[p]] + ew * weight_grad(net, b, p));
    return ok;
}

/* 1 if every parameter stays finite after the step of error e, the
 * stepped sets in gg. Weight gradients are recomputed rather than stored:
 * a rule-sized array would not fit the stack budget. */
static int step_is_finite(const struct it2fnn *net, const struct bwd *b,
                          const struct grade_grads *gg, float e)
{
    int ok = weights_stay_finite(net, b, net->rates.w * e);

    for (size_t m = 0; m < 3 * N_GRADES; m++)
        ok &= finite(gg->g[m]);
    return ok;
}

/* The step itself, the stepped sets in gg. */
static void apply_step(struct it2fnn *net, const struct bwd *b,
                       const struct grade_grads *gg, float e)
{
    float ew = net->rates.w * e;
    float *w = net->p.w[b->k];

    net->sorted &= ~((uint32_t)1 << b->k);
    /* weight_grad by runs; it reads only firings, never w: safe to write
     * as we go. */
    for (size_t n = 0; n < 3; n++) {
        struct run u = run_of(net, b->l, b->r, n);
        for (size_t p = u.p0; p < u.p1; p++) {
            size_t rule = b->order[p];
            w[rule] += ew * (u.f_l[rule] * b->a_l + u.f_r[rule] * b->a_r);
        }
    }
    for (size_t m = 0; m < N_GRADES; m++) {
        struct it2_set *s = &net->p.sets[m / IT2_SETS][m % IT2_SETS];
        s->m1 = gg->g[3 * m];
        s->m2 = gg->g[3 * m + 1];
        s->sigma = gg->g[3 * m + 2];
        it2_set_constrain(s, net->rates.sigma_min);
    }
}

/* Count and report a refused step; the parameters are untouched. */
static int refuse(struct it2fnn *net)
{
    net->refused++;
    return IT2_E_RANGE;
}

/* The step of error e after the forward pass in b; 1 if taken, 0 if it
 * would make a parameter non-finite. Out of line so that its buffers and
 * the frame that runs KM are never on the stack together. */
static IT2_NOINLINE int learn(struct it2fnn *net, const float x[IT2_N_IN],
                              const struct bwd *b, float e)
{
    struct grade_grads gg;

    grade_grads(net, b, &gg);
    stepped_sets(net, x, &gg, e);
    if (!step_is_finite(net, b, &gg, e))
        return 0;
    apply_step(net, b, &gg, e);
    return 1;
}

int it2fnn_update(struct it2fnn *net, const float x[IT2_N_IN], unsigned a,
                  float target, float *td_error)
{
    struct bwd b;
    float q, e;
    int err;

    *td_error = 0.0f;
    if (a >= IT2_N_OUT)
        return IT2_E_INVAL;
    err = forward_one(net, x, a, &q, &b);
    if (err == IT2_E_RANGE)
        return refuse(net); /* a non-finite x: e would not be finite */
    if (err < 0)
        return err;
    e = target - q;
    *td_error = e;
    if (!it2_isfinite(e) || !learn(net, x, &b, e))
        return refuse(net);
    return IT2_OK;
}

static int model_forward(void *net, const float x[IT2_N_IN],
                         float q[IT2_N_OUT])
{
    return it2fnn_forward(net, x, q);
}

/* Traces and episodes are not this network's: the target is all it needs. */
static int model_update(void *net, const struct it2_transition *t,
                        float *td_error)
{
    return it2fnn_update(net, t->x, t->a, it2_transition_target(t), td_error);
}

static void model_scale_rates(void *net, float scale)
{
    ((struct it2fnn *)net)->rates = it2_rates_scaled(scale);
}

static void model_params_written(void *net)
{
    it2fnn_params_written(net);
}

void it2fnn_model(struct it2fnn *net, struct it2_model *model)
{
    model->algo = IT2_ALGO_IT2FNN_Q;
    model->net = net;
    model->forward = model_forward;
    model->update = model_update;
    model->scale_rates = model_scale_rates;
    model->params_written = model_params_written;
    model->params = &net->p;
    model->params_size = sizeof net->p;
}
