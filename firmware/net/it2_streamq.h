/* StreamQ(lambda), streaming deep Q-learning with the ObGD optimiser
 * (Elsayed, Vasan and Mahmood 2024, "Streaming Deep Reinforcement
 * Learning Finally Works"; docs/model.md, "StreamQ"): a 4-H-H-5
 * perceptron, each hidden layer LayerNorm (no affine) then leaky ReLU,
 * sparse initial weights, inputs normalised by their running mean and
 * variance, rewards scaled by the running deviation of the return,
 * eligibility traces, and a step size that ObGD bounds so that one update
 * does not overshoot its own TD error. */
#ifndef IT2_STREAMQ_H
#define IT2_STREAMQ_H

#include <stdint.h>

#include "it2_config.h"
#include "it2_err.h"
#include "common/it2_rng.h"
#include "agent/it2_model.h"

/* The paper's defaults (its stream_q.py): step size alpha, ObGD's
 * overshoot margin kappa, trace decay lambda (the traces decay by gamma
 * lambda, gamma the agent's). */
#define IT2_STREAMQ_ALPHA 1.0f
#define IT2_STREAMQ_KAPPA 2.0f
#define IT2_STREAMQ_LAMBDA 0.8f
/* Slope of the leaky ReLU below 0 and LayerNorm's variance floor (both
 * PyTorch's defaults, which the reference uses), and the floor added to
 * the variances of the running normalisers (the reference's). */
#define IT2_STREAMQ_LEAK 0.01f
#define IT2_STREAMQ_LN_EPS 1e-5f
#define IT2_STREAMQ_NORM_EPS 1e-8f

/* Input weights zeroed per unit of a layer with n inputs: the reference's
 * ceil(0.9 n), but at most n - 1, so that no unit starts as a constant
 * (with 4 inputs ceil(3.6) is all of them, and LayerNorm over equal
 * units has no direction to learn in but its 1 / sqrt(eps) gain). */
#define IT2_STREAMQ_ZEROS(n) ((9u * (n) + 9u) / 10u < (n) ? (9u * (n) + 9u) / 10u : (n) - 1u)

/* Weights and biases, and the traces in the same shape. Layer 1 maps the
 * normalised inputs to H units, layer 2 H to H, layer 3 H to the outputs:
 * u_j = sum_i w[j][i] in_i + b[j]. */
struct it2_streamq_layers {
    float w1[IT2_STREAMQ_HIDDEN][IT2_N_IN];
    float b1[IT2_STREAMQ_HIDDEN];
    float w2[IT2_STREAMQ_HIDDEN][IT2_STREAMQ_HIDDEN];
    float b2[IT2_STREAMQ_HIDDEN];
    float w3[IT2_N_OUT][IT2_STREAMQ_HIDDEN];
    float b3[IT2_N_OUT];
};

/* Parameters: everything learned and persisted, floats only. The
 * normalisers' statistics belong here: a saved policy reads its inputs
 * through them. Counts are floats (exact to 2^24 samples). */
struct it2_streamq_params {
    struct it2_streamq_layers w;
    float x_count;            /* states folded into the input statistics */
    float x_mean[IT2_N_IN];   /* their running mean */
    float x_m2[IT2_N_IN];     /* their sum of squared deviations (Welford) */
    float g_count;            /* returns folded into the reward scale */
    float g_mean;
    float g_m2;
};

/* What one forward pass leaves for the step: the normalised inputs, each
 * hidden layer's output after the leaky ReLU and its LayerNorm scale
 * (the LayerNorm outputs are read back from the ReLU's, so a pass keeps
 * one vector per layer). */
struct it2_streamq_pass {
    float xn[IT2_N_IN];
    float a1[IT2_STREAMQ_HIDDEN];
    float a2[IT2_STREAMQ_HIDDEN];
    float s1, s2;
};

/* The working memory of one update: its pass, then dQ(s, a)/du of the
 * pre-activations u of each layer. */
struct it2_streamq_work {
    struct it2_streamq_pass ps;
    float d1[IT2_STREAMQ_HIDDEN];
    float d2[IT2_STREAMQ_HIDDEN];
    float d3[IT2_N_OUT];
};

struct it2_streamq {
    struct it2_streamq_params p;
    struct it2_streamq_layers z;  /* eligibility traces of dQ(s, a)/dw */
    struct it2_streamq_work work; /* an update's, here rather than on the
                                     stack: the MCU's control step has 1 KiB */
    float x_inv_std[IT2_N_IN];    /* 1 / sqrt(var + eps) of p's input
                                     statistics, derived */
    float ret;                    /* discounted return of the episode so far */
    float alpha;                  /* step size, IT2_STREAMQ_ALPHA scaled */
    uint32_t refused;             /* updates refused as non-finite */
};

/* Sparse initial weights: each unit's row uniform in +-1/sqrt(fan_in)
 * (LeCun), then IT2_STREAMQ_ZEROS(fan_in) of its entries, chosen from rng,
 * set to 0; biases 0; layers drawn in the order of struct
 * it2_streamq_layers. No statistics yet (variance 1), traces 0, alpha
 * IT2_STREAMQ_ALPHA, refused 0. */
void it2_streamq_init(struct it2_streamq *net, struct it2_rng *rng);

/* Q of every output at x, through the input statistics as they are.
 * Returns IT2_OK, or IT2_E_RANGE for a non-finite x or output. */
int it2_streamq_forward(const struct it2_streamq *net, const float x[IT2_N_IN],
                        float q[IT2_N_OUT]);

/* One StreamQ(lambda) step on transition t:
 *   fold x into the input statistics and gamma G + r into the return's
 *   (G, the episode's discounted return so far); r' = r / sqrt(var_G +
 *   eps); delta = r' + gamma next - Q(x, a) with x normalised by the new
 *   statistics; z = gamma lambda z + dQ(x, a)/dw;
 *   w += alpha_eff delta z, alpha_eff = alpha / max(1, alpha kappa
 *   max(|delta|, 1) ||z||_1) (ObGD);
 *   then z = 0 if t->explored or t->end, and G = 0 if t->end.
 * Writes delta to *td_error (0 when Q could not be computed). Refused when
 * delta or ||z||_1 would not be finite: weights, statistics and traces
 * unchanged (the cut of traces and return after an exploratory action or
 * an episode's end still happens), net->refused incremented, IT2_E_RANGE.
 * Otherwise IT2_OK, or IT2_E_INVAL for t->a out of range. */
int it2_streamq_update(struct it2_streamq *net, const struct it2_transition *t,
                       float *td_error);

/* *params were written from outside (a load): derive the input scale
 * again and clear the traces and the return. */
void it2_streamq_params_written(struct it2_streamq *net);

/* y = (u - mean u) / sqrt(var u + IT2_STREAMQ_LN_EPS) over n > 0 units,
 * var the mean squared deviation (LayerNorm without its affine map).
 * Returns the scale 1 / sqrt(var u + eps). y may be u. */
float it2_streamq_layer_norm(const float *u, float *y, unsigned n);

/* Fold sample v into a running mean and sum of squared deviations m2
 * (Welford); count is the number of samples including v. */
void it2_streamq_welford(float count, float *mean, float *m2, float v);

/* The sample variance of count samples with m2 (1 below two samples, as
 * the reference has it). */
float it2_streamq_variance(float count, float m2);

/* Bind net to the agent's model interface (params = &net->p, a blob of
 * kind IT2_ALGO_STREAM_Q) under the name "stream-q". */
void it2_streamq_model(struct it2_streamq *net, struct it2_model *model);

#endif /* IT2_STREAMQ_H */
