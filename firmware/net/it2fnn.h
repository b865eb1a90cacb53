/* Interval type-2 fuzzy neural network (shared/spec/model.md, "IT2FNN"):
 * IT2_N_IN inputs, IT2_SETS uncertain-centre Gaussian sets per input shared
 * by every rule that uses them, IT2_RULES product rules, Karnik-Mendel type
 * reduction per output, Q = (y_l + y_r) / 2. */
#ifndef IT2FNN_H
#define IT2FNN_H

#include <stdint.h>

#include "it2_config.h"
#include "km/km.h"
#include "net/it2_set.h"
#include "common/it2_rng.h"
#include "agent/it2_model.h"

/* Learning rates and constraints (paper: eta_w 0.5, eta_xi 0.2, eta_sigma 0.1). */
struct it2fnn_rates {
    float w;          /* consequent weights */
    float centre;     /* m1 and m2 of every set */
    float sigma;      /* spread of every set */
    float sigma_min;  /* spreads never go below this (spec: 0.05) */
};

/* Parameters: everything that is learned and persisted. */
struct it2fnn_params {
    struct it2_set sets[IT2_N_IN][IT2_SETS];
    float w[IT2_N_OUT][IT2_RULES];   /* consequent of rule r for output k */
};

struct it2fnn {
    struct it2fnn_params p;
    struct it2fnn_rates rates;
    enum km_algo km_algo;
    /* Working state, derived from p; kept between steps for speed. */
    km_idx_t order[IT2_N_OUT][IT2_RULES]; /* w[k] ascending through order[k] */
    uint32_t refused;                     /* updates refused as non-finite */
};

/* Gradient of one output Q_k with respect to every parameter. */
struct it2fnn_grad {
    float w[IT2_RULES];                /* dQ_k / dw[k][r]; other outputs 0 */
    struct it2_set sets[IT2_N_IN][IT2_SETS]; /* dQ_k / d(m1, m2, sigma) */
};

/* Expertise sets (docs/model.md), weights uniform in +-0.01 from rng,
 * the spec's learning rates, EIASC type reduction. */
void it2fnn_init(struct it2fnn *net, struct it2_rng *rng);

/* Q of every output at x. */
int it2fnn_forward(struct it2fnn *net, const float x[IT2_N_IN],
                   float q[IT2_N_OUT]);

/* Q_k at x and its exact gradient (through the KM switch points). */
int it2fnn_gradient(struct it2fnn *net, const float x[IT2_N_IN], unsigned k,
                    float *q, struct it2fnn_grad *g);

/* it2_model update: one gradient step on output a towards target. */
int it2fnn_update(void *net, const float x[IT2_N_IN], unsigned a,
                  float target, float *td_error);

/* Bind net to the agent's model interface. */
void it2fnn_model(struct it2fnn *net, struct it2_model *model);

#endif /* IT2FNN_H */
