/* StreamQ(lambda) with ObGD (it2_streamq.h). */
#include <stddef.h>
#include <string.h>

#include "common/it2_math.h"
#include "net/it2_streamq.h"

#define SQ_H IT2_STREAMQ_HIDDEN

/* The layer loops are kept out of line: each runs for three layers, and
 * three inlined copies would take the MCU image past its flash budget. */
#if defined(__GNUC__)
#define IT2_STREAMQ_NOINLINE __attribute__((noinline))
#define sq_abs(x) __builtin_fabsf(x)
#else
#define IT2_STREAMQ_NOINLINE
static float sq_abs(float x)
{
    return x < 0.0f ? -x : x;
}
#endif

static float leak(float y)
{
    return y > 0.0f ? y : IT2_STREAMQ_LEAK * y;
}

/* The LayerNorm output y of a = leak(y): exact above 0, within an ulp
 * below (1 / IT2_STREAMQ_LEAK is not a float's exact inverse of it). */
static float unleak(float a)
{
    return a > 0.0f ? a : a * (1.0f / IT2_STREAMQ_LEAK);
}

/* d leak(y) / dy, from a = leak(y), which has y's sign. */
static float leak_slope(float a)
{
    return a > 0.0f ? 1.0f : IT2_STREAMQ_LEAK;
}

/* Each row of the nout x nin matrix w uniform in +-1/sqrt(nin), then
 * IT2_STREAMQ_ZEROS(nin) of its entries, a random choice, set to 0. */
static void sparse_fill(float *w, unsigned nout, unsigned nin, struct it2_rng *rng)
{
    const float bound = 1.0f / it2_sqrtf((float)nin);
    unsigned idx[SQ_H > IT2_N_IN ? SQ_H : IT2_N_IN];

    for (unsigned j = 0; j < nout; j++) {
        float *row = w + (size_t)j * nin;
        for (unsigned i = 0; i < nin; i++) {
            row[i] = it2_rng_range(rng, -bound, bound);
            idx[i] = i;
        }
        /* The first IT2_STREAMQ_ZEROS(nin) of a partial Fisher-Yates
         * shuffle: a uniform choice of that many distinct inputs. */
        for (unsigned k = 0; k < IT2_STREAMQ_ZEROS(nin); k++) {
            unsigned r = k + (unsigned)it2_rng_below(rng, nin - k);
            unsigned t = idx[k];
            idx[k] = idx[r];
            idx[r] = t;
            row[idx[k]] = 0.0f;
        }
    }
}

static IT2_STREAMQ_NOINLINE void derive_input_scale(const float *m2, float count,
                                                    float inv_std[IT2_N_IN])
{
    for (unsigned i = 0; i < IT2_N_IN; i++) {
        float var = it2_streamq_variance(count, m2[i]);
        inv_std[i] = 1.0f / it2_sqrtf(var + IT2_STREAMQ_NORM_EPS);
    }
}

void it2_streamq_init(struct it2_streamq *net, struct it2_rng *rng)
{
    memset(net, 0, sizeof *net);
    sparse_fill(&net->p.w.w1[0][0], SQ_H, IT2_N_IN, rng);
    sparse_fill(&net->p.w.w2[0][0], SQ_H, SQ_H, rng);
    sparse_fill(&net->p.w.w3[0][0], IT2_N_OUT, SQ_H, rng);
    derive_input_scale(net->p.x_m2, net->p.x_count, net->x_inv_std);
    net->alpha = IT2_STREAMQ_ALPHA;
}

IT2_STREAMQ_NOINLINE void it2_streamq_welford(float count, float *mean, float *m2, float v)
{
    float before = *mean;
    *mean = before + (v - before) / count;
    *m2 += (v - before) * (v - *mean);
}

float it2_streamq_variance(float count, float m2)
{
    return count < 2.0f ? 1.0f : m2 / (count - 1.0f);
}

float it2_streamq_layer_norm(const float *u, float *y, unsigned n)
{
    float mean = 0.0f, var = 0.0f, s;

    for (unsigned i = 0; i < n; i++)
        mean += u[i];
    mean /= (float)n;
    for (unsigned i = 0; i < n; i++)
        var += (u[i] - mean) * (u[i] - mean);
    var /= (float)n;
    s = 1.0f / it2_sqrtf(var + IT2_STREAMQ_LN_EPS);
    for (unsigned i = 0; i < n; i++)
        y[i] = (u[i] - mean) * s;
    return s;
}

/* out = w in + b for the nout x nin matrix w. */
static IT2_STREAMQ_NOINLINE void dense(const float *w, const float *b, const float *in, float *out,
                  unsigned nout, unsigned nin)
{
    for (unsigned j = 0; j < nout; j++) {
        const float *row = w + (size_t)j * nin;
        float u = b[j];
        for (unsigned i = 0; i < nin; i++)
            u += row[i] * in[i];
        out[j] = u;
    }
}

/* a = leak(LN(w in + b)) of a hidden layer with nin inputs; returns LN's
 * scale. */
static IT2_STREAMQ_NOINLINE float hidden(const float *w, const float *b, const float *in,
                                         float a[SQ_H], unsigned nin)
{
    float s;

    dense(w, b, in, a, SQ_H, nin);
    s = it2_streamq_layer_norm(a, a, SQ_H);
    for (unsigned j = 0; j < SQ_H; j++)
        a[j] = leak(a[j]);
    return s;
}

/* The hidden layers and outputs from ps->xn. */
static void pass_from(const struct it2_streamq_layers *w, struct it2_streamq_pass *ps,
                      float q[IT2_N_OUT])
{
    ps->s1 = hidden(&w->w1[0][0], w->b1, ps->xn, ps->a1, IT2_N_IN);
    ps->s2 = hidden(&w->w2[0][0], w->b2, ps->a1, ps->a2, SQ_H);
    dense(&w->w3[0][0], w->b3, ps->a2, q, IT2_N_OUT, SQ_H);
}

static IT2_STREAMQ_NOINLINE int finite_input(const float x[IT2_N_IN])
{
    int ok = 1;
    for (unsigned i = 0; i < IT2_N_IN; i++)
        ok &= it2_isfinite(x[i]);
    return ok;
}

static void normalise(const float x[IT2_N_IN], const float mean[IT2_N_IN],
                      const float inv_std[IT2_N_IN], float xn[IT2_N_IN])
{
    for (unsigned i = 0; i < IT2_N_IN; i++)
        xn[i] = (x[i] - mean[i]) * inv_std[i];
}

int it2_streamq_forward(const struct it2_streamq *net, const float x[IT2_N_IN],
                        float q[IT2_N_OUT])
{
    struct it2_streamq_pass ps;
    int ok = 1;

    if (!finite_input(x))
        return IT2_E_RANGE;
    normalise(x, net->p.x_mean, net->x_inv_std, ps.xn);
    pass_from(&net->p.w, &ps, q);
    for (unsigned k = 0; k < IT2_N_OUT; k++)
        ok &= it2_isfinite(q[k]);
    return ok ? IT2_OK : IT2_E_RANGE;
}

/* LayerNorm's backward pass in place: d holds dQ/dy of y = LN(u), with y
 * read back from a = leak(y) and s LN's scale; it gets dQ/du =
 * s (d - mean d - y mean(d y)). */
static void ln_backward(float *d, const float *a, float s, unsigned n)
{
    float md = 0.0f, mdy = 0.0f;

    for (unsigned i = 0; i < n; i++) {
        md += d[i];
        mdy += d[i] * unleak(a[i]);
    }
    md /= (float)n;
    mdy /= (float)n;
    for (unsigned i = 0; i < n; i++)
        d[i] = s * (d[i] - md - unleak(a[i]) * mdy);
}

/* dQ_a/du of the pre-activations u of layer 2 (d2) and layer 1 (d1). */
static void backward(const struct it2_streamq_layers *w, const struct it2_streamq_pass *ps,
                     unsigned a, float d2[SQ_H], float d1[SQ_H])
{
    for (unsigned i = 0; i < SQ_H; i++)
        d2[i] = w->w3[a][i] * leak_slope(ps->a2[i]);
    ln_backward(d2, ps->a2, ps->s2, SQ_H);
    for (unsigned i = 0; i < SQ_H; i++) {
        float g = 0.0f;
        for (unsigned j = 0; j < SQ_H; j++)
            g += w->w2[j][i] * d2[j];
        d1[i] = g * leak_slope(ps->a1[i]);
    }
    ln_backward(d1, ps->a1, ps->s1, SQ_H);
}

/* One layer's gradient is the outer product d in^T (biases: d), so the
 * trace passes make it entry by entry and never hold it. */

/* Sum of |decay z + g| over one layer's weights and biases. */
static IT2_STREAMQ_NOINLINE float trace_norm(const float *z, const float *zb, const float *d,
                                              const float *in, unsigned nout, unsigned nin,
                                              float decay)
{
    float sum = 0.0f;

    for (unsigned j = 0; j < nout; j++) {
        const float *zr = z + (size_t)j * nin;
        for (unsigned i = 0; i < nin; i++)
            sum += sq_abs(decay * zr[i] + d[j] * in[i]);
        sum += sq_abs(decay * zb[j] + d[j]);
    }
    return sum;
}

/* z = decay z + g, w += step z over one layer. */
static IT2_STREAMQ_NOINLINE void trace_step(float *w, float *b, float *z, float *zb,
                                             const float *d, const float *in, unsigned nout,
                                             unsigned nin, float decay, float step)
{
    for (unsigned j = 0; j < nout; j++) {
        float *wr = w + (size_t)j * nin, *zr = z + (size_t)j * nin;
        for (unsigned i = 0; i < nin; i++) {
            zr[i] = decay * zr[i] + d[j] * in[i];
            wr[i] += step * zr[i];
        }
        zb[j] = decay * zb[j] + d[j];
        b[j] += step * zb[j];
    }
}

/* The traces of the step that follows, cut where they would carry credit
 * past an action the greedy policy did not take or past the episode. */
static IT2_STREAMQ_NOINLINE void cut(struct it2_streamq *net, const struct it2_transition *t)
{
    if (t->explored || t->end)
        memset(&net->z, 0, sizeof net->z);
    if (t->end)
        net->ret = 0.0f;
}

static int refuse(struct it2_streamq *net, const struct it2_transition *t)
{
    cut(net, t);
    net->refused++;
    return IT2_E_RANGE;
}

/* The input statistics with x folded in (Welford), into the normalised
 * inputs xn; with commit, into the statistics and the input scale too.
 * The same operations both times, and forward's, so the step sees the
 * statistics it leaves bit for bit. */
static void fold_inputs(struct it2_streamq *net, const float x[IT2_N_IN], float xn[IT2_N_IN],
                        int commit)
{
    const float count = net->p.x_count + 1.0f;

    for (unsigned i = 0; i < IT2_N_IN; i++) {
        float mean = net->p.x_mean[i], m2 = net->p.x_m2[i];
        it2_streamq_welford(count, &mean, &m2, x[i]);
        float inv_std = 1.0f / it2_sqrtf(it2_streamq_variance(count, m2) + IT2_STREAMQ_NORM_EPS);
        xn[i] = (x[i] - mean) * inv_std;
        if (commit) {
            net->p.x_mean[i] = mean;
            net->p.x_m2[i] = m2;
            net->x_inv_std[i] = inv_std;
        }
    }
    if (commit)
        net->p.x_count = count;
}

int it2_streamq_update(struct it2_streamq *net, const struct it2_transition *t,
                       float *td_error)
{
    struct it2_streamq_layers *w = &net->p.w, *z = &net->z;
    struct it2_streamq_pass *ps = &net->work.ps;
    float *d1 = net->work.d1, *d2 = net->work.d2, *d3 = net->work.d3;
    const float decay = t->gamma * IT2_STREAMQ_LAMBDA;
    const float g_count = net->p.g_count + 1.0f;
    float ret, g_mean = net->p.g_mean, g_m2 = net->p.g_m2, delta, norm, bound, step;

    *td_error = 0.0f;
    if (t->a >= IT2_N_OUT)
        return IT2_E_INVAL;
    if (!finite_input(t->x))
        return refuse(net, t);
    /* The statistics with this sample in (the reference normalises after
     * folding), committed once the step is taken. */
    fold_inputs(net, t->x, ps->xn, 0);
    ret = t->gamma * net->ret + t->reward;
    it2_streamq_welford(g_count, &g_mean, &g_m2, ret);

    /* d3 holds Q until delta is known, then dQ_a/du of the outputs. */
    pass_from(w, ps, d3);
    delta = t->reward / it2_sqrtf(it2_streamq_variance(g_count, g_m2) + IT2_STREAMQ_NORM_EPS) +
            t->gamma * t->next - d3[t->a];
    if (!it2_isfinite(delta))
        return refuse(net, t);
    *td_error = delta;

    backward(w, ps, t->a, d2, d1);
    for (unsigned k = 0; k < IT2_N_OUT; k++)
        d3[k] = k == t->a ? 1.0f : 0.0f;
    norm = trace_norm(&z->w1[0][0], z->b1, d1, ps->xn, SQ_H, IT2_N_IN, decay) +
           trace_norm(&z->w2[0][0], z->b2, d2, ps->a1, SQ_H, SQ_H, decay) +
           trace_norm(&z->w3[0][0], z->b3, d3, ps->a2, IT2_N_OUT, SQ_H, decay);
    if (!it2_isfinite(norm))
        return refuse(net, t);

    /* ObGD: no weight moves by more than 1 / kappa, as alpha_eff |delta|
     * |z_i| <= alpha_eff max(|delta|, 1) ||z||_1 <= 1 / kappa; so a finite
     * delta and ||z||_1 leave every finite weight finite. */
    bound = net->alpha * IT2_STREAMQ_KAPPA * (sq_abs(delta) > 1.0f ? sq_abs(delta) : 1.0f) * norm;
    step = (bound > 1.0f ? net->alpha / bound : net->alpha) * delta;
    trace_step(&w->w1[0][0], w->b1, &z->w1[0][0], z->b1, d1, ps->xn, SQ_H, IT2_N_IN, decay, step);
    trace_step(&w->w2[0][0], w->b2, &z->w2[0][0], z->b2, d2, ps->a1, SQ_H, SQ_H, decay, step);
    trace_step(&w->w3[0][0], w->b3, &z->w3[0][0], z->b3, d3, ps->a2, IT2_N_OUT, SQ_H, decay, step);

    fold_inputs(net, t->x, ps->xn, 1);
    net->p.g_count = g_count;
    net->p.g_mean = g_mean;
    net->p.g_m2 = g_m2;
    net->ret = ret;
    cut(net, t);
    return IT2_OK;
}

void it2_streamq_params_written(struct it2_streamq *net)
{
    derive_input_scale(net->p.x_m2, net->p.x_count, net->x_inv_std);
    memset(&net->z, 0, sizeof net->z);
    net->ret = 0.0f;
}

static int model_forward(void *net, const float x[IT2_N_IN], float q[IT2_N_OUT])
{
    return it2_streamq_forward(net, x, q);
}

static int model_update(void *net, const struct it2_transition *t, float *td_error)
{
    return it2_streamq_update(net, t, td_error);
}

static void model_scale_rates(void *net, float scale)
{
    ((struct it2_streamq *)net)->alpha = IT2_STREAMQ_ALPHA * scale;
}

static void model_params_written(void *net)
{
    it2_streamq_params_written(net);
}

void it2_streamq_model(struct it2_streamq *net, struct it2_model *model)
{
    model->algo = IT2_ALGO_STREAM_Q;
    model->net = net;
    model->forward = model_forward;
    model->update = model_update;
    model->scale_rates = model_scale_rates;
    model->params_written = model_params_written;
    model->params = &net->p;
    model->params_size = sizeof net->p;
}
