/* Multilayer perceptron, the BP-Q baseline (mlp.h). */
#include <stddef.h>

#include "common/it2_math.h"
#include "params/it2_blob.h"
#include "net/mlp.h"

/* sqrt(n) for n >= 1 by Newton's iteration from above, which decreases
 * monotonically to the root: the same bits on every target, no libm. */
static float newton_sqrt(float n)
{
    float s = n;

    for (int i = 0; i < 64; i++) {
        float next = 0.5f * (s + n / s);
        if (!(next < s))
            break;
        s = next;
    }
    return s;
}

static void fill(float *v, size_t n, float bound, struct it2_rng *rng)
{
    for (size_t i = 0; i < n; i++)
        v[i] = it2_rng_range(rng, -bound, bound);
}

void mlp_init(struct mlp *net, struct it2_rng *rng)
{
    float b_in = 1.0f / newton_sqrt((float)IT2_N_IN);
    float b_hid = 1.0f / newton_sqrt((float)MLP_HIDDEN);

    fill(&net->p.w1[0][0], MLP_HIDDEN * IT2_N_IN, b_in, rng);
    fill(net->p.b1, MLP_HIDDEN, b_in, rng);
    fill(&net->p.w2[0][0], IT2_N_OUT * MLP_HIDDEN, b_hid, rng);
    fill(net->p.b2, IT2_N_OUT, b_hid, rng);
    net->rate = MLP_ETA;
    net->refused = 0;
}

/* Hidden activations at x. Returns IT2_E_RANGE for a non-finite x. */
static int hidden(const struct mlp *net, const float x[IT2_N_IN],
                  float h[MLP_HIDDEN])
{
    for (size_t i = 0; i < IT2_N_IN; i++)
        if (!it2_isfinite(x[i]))
            return IT2_E_RANGE;
    for (size_t j = 0; j < MLP_HIDDEN; j++) {
        float z = net->p.b1[j];
        for (size_t i = 0; i < IT2_N_IN; i++)
            z += net->p.w1[j][i] * x[i];
        h[j] = it2_tanhf(z);
    }
    return IT2_OK;
}

static float output(const struct mlp *net, const float h[MLP_HIDDEN],
                    size_t k)
{
    float q = net->p.b2[k];

    for (size_t j = 0; j < MLP_HIDDEN; j++)
        q += net->p.w2[k][j] * h[j];
    return q;
}

int mlp_forward(const struct mlp *net, const float x[IT2_N_IN],
                float q[IT2_N_OUT])
{
    float h[MLP_HIDDEN];
    int err = hidden(net, x, h), ok = 1;

    if (err < 0)
        return err;
    for (size_t k = 0; k < IT2_N_OUT; k++) {
        q[k] = output(net, h, k);
        ok &= it2_isfinite(q[k]);
    }
    return ok ? IT2_OK : IT2_E_RANGE;
}

/* dQ_k/dz_j of hidden unit j: w2[k][j] (1 - h_j^2). */
static float hidden_grad(const struct mlp *net, const float h[MLP_HIDDEN],
                         size_t k, size_t j)
{
    return net->p.w2[k][j] * (1.0f - h[j] * h[j]);
}

int mlp_gradient(const struct mlp *net, const float x[IT2_N_IN], unsigned k,
                 float *q, struct mlp_params *g)
{
    float h[MLP_HIDDEN];
    int err;

    if (k >= IT2_N_OUT)
        return IT2_E_INVAL;
    err = hidden(net, x, h);
    if (err < 0)
        return err;
    *q = output(net, h, k);
    for (size_t j = 0; j < MLP_HIDDEN; j++) {
        float d = hidden_grad(net, h, k, j);
        for (size_t i = 0; i < IT2_N_IN; i++)
            g->w1[j][i] = d * x[i];
        g->b1[j] = d;
    }
    for (size_t o = 0; o < IT2_N_OUT; o++) {
        for (size_t j = 0; j < MLP_HIDDEN; j++)
            g->w2[o][j] = o == k ? h[j] : 0.0f;
        g->b2[o] = o == k ? 1.0f : 0.0f;
    }
    return it2_isfinite(*q) ? IT2_OK : IT2_E_RANGE;
}

/* 1 if every parameter stays finite after the step ea = rate * e. */
static int step_is_finite(const struct mlp *net, const float x[IT2_N_IN],
                          const float h[MLP_HIDDEN], size_t a, float ea)
{
    int ok = it2_isfinite(net->p.b2[a] + ea);

    for (size_t j = 0; j < MLP_HIDDEN; j++) {
        float d = ea * hidden_grad(net, h, a, j);
        ok &= it2_isfinite(net->p.w2[a][j] + ea * h[j]);
        ok &= it2_isfinite(net->p.b1[j] + d);
        for (size_t i = 0; i < IT2_N_IN; i++)
            ok &= it2_isfinite(net->p.w1[j][i] + d * x[i]);
    }
    return ok;
}

static void apply_step(struct mlp *net, const float x[IT2_N_IN],
                       const float h[MLP_HIDDEN], size_t a, float ea)
{
    for (size_t j = 0; j < MLP_HIDDEN; j++) {
        /* The hidden gradient reads w2 before this step changes it. */
        float d = ea * hidden_grad(net, h, a, j);
        net->p.w2[a][j] += ea * h[j];
        net->p.b1[j] += d;
        for (size_t i = 0; i < IT2_N_IN; i++)
            net->p.w1[j][i] += d * x[i];
    }
    net->p.b2[a] += ea;
}

/* Count and report a refused step; the parameters are untouched. */
static int refuse(struct mlp *net)
{
    net->refused++;
    return IT2_E_RANGE;
}

int mlp_update(struct mlp *net, const float x[IT2_N_IN], unsigned a,
               float target, float *td_error)
{
    float h[MLP_HIDDEN], e, ea;

    *td_error = 0.0f;
    if (a >= IT2_N_OUT)
        return IT2_E_INVAL;
    if (hidden(net, x, h) < 0)
        return refuse(net); /* a non-finite x: e would not be finite */
    e = target - output(net, h, a);
    *td_error = e;
    ea = net->rate * e;
    if (!it2_isfinite(e) || !step_is_finite(net, x, h, a, ea))
        return refuse(net);
    apply_step(net, x, h, a, ea);
    return IT2_OK;
}

static int model_forward(void *net, const float x[IT2_N_IN],
                         float q[IT2_N_OUT])
{
    return mlp_forward(net, x, q);
}

/* Traces and episodes are not this network's: the target is all it needs. */
static int model_update(void *net, const struct it2_transition *t,
                        float *td_error)
{
    return mlp_update(net, t->x, t->a, it2_transition_target(t), td_error);
}

static void model_scale_rates(void *net, float scale)
{
    ((struct mlp *)net)->rate = MLP_ETA * scale;
}

/* Nothing is derived from the parameters between calls. */
static void model_params_written(void *net)
{
    (void)net;
}

void mlp_model(struct mlp *net, struct it2_model *model)
{
    model->algo = IT2_ALGO_BP_Q;
    model->net = net;
    model->forward = model_forward;
    model->update = model_update;
    model->scale_rates = model_scale_rates;
    model->params_written = model_params_written;
    model->params = &net->p;
    model->params_size = sizeof net->p;
}
