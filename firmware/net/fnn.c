/* Type-1 fuzzy neural network, the FNN-Q and FNN-Q81 baselines (fnn.h). */
#include <stddef.h>
#include <string.h>

#include "common/it2_math.h"
#include "params/it2_blob.h"
#include "net/it2_rules.h"
#include "net/it2_set.h"
#include "net/fnn.h"

#define IN_GOAL (IT2_N_IN - 1) /* the goal angle; the others are distances */
#define N_GRADES (IT2_N_IN * FNN_SETS) /* room for the grades of either size */

/* The rule base, chosen here once so the hot path has no branch on it.
 * The gradient walks the rules in order and steps each rule's sets to the
 * next rule's, which costs no division at a set count known only at run
 * time (it2_rules_grid_sets would take 2 per input and rule). */
#if FNN_RULE_BASE == IT2_RULES_GRID
static void fire_rules(const float *mu, size_t k, float *f)
{
    it2_rules_grid(mu, k, f);
}
/* Grid rule r + 1: rule r's sets counted up by one in base k, input 0 the
 * lowest digit. */
static void next_rule_sets(size_t sets[IT2_N_IN], size_t k)
{
    for (size_t i = 0; i < IT2_N_IN && ++sets[i] == k; i++)
        sets[i] = 0;
}
#elif FNN_RULE_BASE == IT2_RULES_DIAGONAL
static void fire_rules(const float *mu, size_t k, float *f)
{
    it2_rules_diagonal(mu, k, f);
}
static void next_rule_sets(size_t sets[IT2_N_IN], size_t k)
{
    (void)k;
    for (size_t i = 0; i < IT2_N_IN; i++)
        sets[i]++;
}
#else
#error "FNN_RULE_BASE must be IT2_RULES_GRID or IT2_RULES_DIAGONAL"
#endif

#if FNN_Q81_SETS < 2
#error "the type-1 FNN needs at least 2 sets per input (IT2_SETS, FNN_SETS)"
#endif

/* The control that isolates type-2: each of the IT2FNN's expertise sets
 * of one input (goal: the goal angle) with its crisp centre. */
static void expert_counterparts(struct fnn_set s[IT2_EXPERT_SETS], int goal)
{
    for (unsigned j = 0; j < IT2_EXPERT_SETS; j++) {
        struct it2_set e;
        it2_set_expert(goal, j, &e);
        s[j].c = 0.5f * (e.m1 + e.m2);
        s[j].sigma = e.sigma;
    }
}

/* k sets evenly spaced over the input range, sigma half the spacing: for
 * 6 sets the spec's centres 0, 0.2, .., 1 (sigma 0.1) and -1, -0.6, .., 1
 * (0.2). */
static void spread_sets(struct fnn_set *s, size_t k, int goal)
{
    float lo = goal ? -1.0f : 0.0f;
    float d = (1.0f - lo) / (float)(k - 1);

    for (size_t j = 0; j < k; j++) {
        s[j].c = lo + d * (float)j;
        s[j].sigma = 0.5f * d;
    }
}

int fnn_init(struct fnn *net, enum it2_algo algo, struct it2_rng *rng)
{
    if (algo != IT2_ALGO_FNN_Q && algo != IT2_ALGO_FNN_Q81)
        return IT2_E_INVAL;
    memset(net, 0, sizeof *net);
    net->algo = algo;
    net->sets = algo == IT2_ALGO_FNN_Q ? FNN_SETS : FNN_Q81_SETS;
    net->rules = algo == IT2_ALGO_FNN_Q ? FNN_RULES : FNN_Q81_RULES;
    for (size_t i = 0; i < IT2_N_IN; i++) {
        if (net->sets == IT2_EXPERT_SETS)
            expert_counterparts(net->p.sets[i], i == IN_GOAL);
        else
            spread_sets(net->p.sets[i], net->sets, i == IN_GOAL);
    }
    for (size_t k = 0; k < IT2_N_OUT; k++)
        for (size_t r = 0; r < net->rules; r++)
            net->p.w[k][r] = it2_rng_range(rng, -0.01f, 0.01f);
    net->rates = (struct it2_rates)IT2_RATES_DEFAULT;
    return IT2_OK;
}

int fnn_fire(struct fnn *net, const float x[IT2_N_IN])
{
    float sum = 0.0f;

    for (size_t i = 0; i < IT2_N_IN; i++) {
        if (!it2_isfinite(x[i]))
            return IT2_E_RANGE;
        for (size_t j = 0; j < net->sets; j++) {
            const struct fnn_set *s = &net->p.sets[i][j];
            float g = it2_gauss(s->c, s->sigma, x[i]);
            net->grade[i * net->sets + j] = g < FNN_GRADE_MIN ? 0.0f : g;
        }
    }
    fire_rules(net->grade, net->sets, net->fire);
    for (size_t r = 0; r < net->rules; r++)
        sum += net->fire[r];
    net->fire_sum = sum;
    net->fire_inv = sum > 0.0f ? 1.0f / sum : 0.0f;
    return sum > 0.0f ? IT2_OK : IT2_E_NOFIRE;
}

/* Q_k over the last firing. */
static float output(const struct fnn *net, size_t k)
{
    const float *w = net->p.w[k];
    float dot = 0.0f;

    for (size_t r = 0; r < net->rules; r++)
        dot += net->fire[r] * w[r];
    return dot / net->fire_sum;
}

int fnn_forward(struct fnn *net, const float x[IT2_N_IN], float q[IT2_N_OUT])
{
    int err = fnn_fire(net, x);

    if (err < 0)
        return err;
    for (size_t k = 0; k < IT2_N_OUT; k++)
        q[k] = output(net, k);
    return IT2_OK;
}

/* dQ_k/dmu of every grade at the last firing: sum over the rules using
 * it of (w_r - Q) / S times the grades of the rule's other sets. */
static void grade_grads(const struct fnn *net, size_t k, float q,
                        float acc[N_GRADES])
{
    const float *w = net->p.w[k];
    const size_t k_sets = net->sets, n_grades = IT2_N_IN * k_sets;
    size_t sets[IT2_N_IN] = {0}; /* rule 0's */

    for (size_t m = 0; m < n_grades; m++)
        acc[m] = 0.0f;
    for (size_t r = 0; r < net->rules; r++) {
        float others[IT2_N_IN], d = w[r] - q;

        it2_rules_others(net->grade, k_sets, sets, others);
        for (size_t i = 0; i < IT2_N_IN; i++)
            acc[i * k_sets + sets[i]] += d * others[i];
        next_rule_sets(sets, k_sets);
    }
    for (size_t m = 0; m < n_grades; m++)
        acc[m] *= net->fire_inv;
}

/* dQ/d(c, sigma) of set j of input i from its grade gradient; 0 where
 * the grade was cut to 0 (the network is flat in that set there). */
static void set_grad(const struct fnn *net, const float x[IT2_N_IN],
                     const float acc[N_GRADES], size_t i, size_t j,
                     struct fnn_set *g)
{
    const struct fnn_set *s = &net->p.sets[i][j];
    size_t m = i * net->sets + j;
    float d_c = 0.0f, d_sigma = 0.0f, a = acc[m];

    if (net->grade[m] > 0.0f)
        (void)it2_gauss_deriv(s->c, s->sigma, x[i], &d_c, &d_sigma);
    g->c = a * d_c;
    g->sigma = a * d_sigma;
}

int fnn_gradient(struct fnn *net, const float x[IT2_N_IN], unsigned k,
                 float *q, struct fnn_grad *g)
{
    float acc[N_GRADES];
    int err;

    if (k >= IT2_N_OUT)
        return IT2_E_INVAL;
    err = fnn_fire(net, x);
    if (err < 0)
        return err;
    *q = output(net, k);
    for (size_t r = 0; r < net->rules; r++)
        g->w[r] = net->fire[r] * net->fire_inv;
    grade_grads(net, k, *q, acc);
    for (size_t i = 0; i < IT2_N_IN; i++)
        for (size_t j = 0; j < net->sets; j++)
            set_grad(net, x, acc, i, j, &g->sets[i][j]);
    return IT2_OK;
}

/* Set j of input i after the step of error e, unconstrained, into *out
 * (which may be that set itself). */
static void stepped_set(const struct fnn *net, const float x[IT2_N_IN],
                        const float acc[N_GRADES], float e, size_t i,
                        size_t j, struct fnn_set *out)
{
    const struct fnn_set *s = &net->p.sets[i][j];
    struct fnn_set g;

    set_grad(net, x, acc, i, j, &g);
    out->c = s->c + net->rates.centre * e * g.c;
    out->sigma = s->sigma + net->rates.sigma * e * g.sigma;
}

/* 1 if every parameter stays finite after the step of error e. */
static int step_is_finite(const struct fnn *net, const float x[IT2_N_IN],
                          size_t k, const float acc[N_GRADES], float e)
{
    const float *w = net->p.w[k];
    float ew = net->rates.w * e;
    int ok = 1;

    for (size_t r = 0; r < net->rules; r++)
        ok &= it2_isfinite(w[r] + ew * (net->fire[r] * net->fire_inv));
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < net->sets; j++) {
            struct fnn_set s;
            stepped_set(net, x, acc, e, i, j, &s);
            ok &= it2_isfinite(s.c) & it2_isfinite(s.sigma);
        }
    }
    return ok;
}

static void apply_step(struct fnn *net, const float x[IT2_N_IN], size_t k,
                       const float acc[N_GRADES], float e)
{
    float *w = net->p.w[k];
    float ew = net->rates.w * e;

    for (size_t r = 0; r < net->rules; r++)
        w[r] += ew * (net->fire[r] * net->fire_inv);
    for (size_t i = 0; i < IT2_N_IN; i++) {
        for (size_t j = 0; j < net->sets; j++) {
            struct fnn_set *s = &net->p.sets[i][j];
            stepped_set(net, x, acc, e, i, j, s);
            if (!(s->sigma >= net->rates.sigma_min))
                s->sigma = net->rates.sigma_min;
        }
    }
}

/* Count and report a refused step; the parameters are untouched. */
static int refuse(struct fnn *net)
{
    net->refused++;
    return IT2_E_RANGE;
}

int fnn_update(struct fnn *net, const float x[IT2_N_IN], unsigned a,
               float target, float *td_error)
{
    float acc[N_GRADES], q, e;
    int err;

    *td_error = 0.0f;
    if (a >= IT2_N_OUT)
        return IT2_E_INVAL;
    err = fnn_fire(net, x);
    if (err == IT2_E_RANGE)
        return refuse(net); /* a non-finite x: e would not be finite */
    if (err < 0)
        return err;
    q = output(net, a);
    e = target - q;
    *td_error = e;
    if (!it2_isfinite(e))
        return refuse(net);
    grade_grads(net, a, q, acc);
    if (!step_is_finite(net, x, a, acc, e))
        return refuse(net);
    apply_step(net, x, a, acc, e);
    return IT2_OK;
}

static int model_forward(void *net, const float x[IT2_N_IN],
                         float q[IT2_N_OUT])
{
    return fnn_forward(net, x, q);
}

/* Traces and episodes are not this network's: the target is all it needs. */
static int model_update(void *net, const struct it2_transition *t,
                        float *td_error)
{
    return fnn_update(net, t->x, t->a, it2_transition_target(t), td_error);
}

static void model_scale_rates(void *net, float scale)
{
    ((struct fnn *)net)->rates = it2_rates_scaled(scale);
}

/* Nothing is derived from the parameters between calls. */
static void model_params_written(void *net)
{
    (void)net;
}

void fnn_model(struct fnn *net, struct it2_model *model)
{
    model->algo = net->algo;
    model->net = net;
    model->forward = model_forward;
    model->update = model_update;
    model->scale_rates = model_scale_rates;
    model->params_written = model_params_written;
    model->params = &net->p;
    model->params_size = sizeof net->p;
}
