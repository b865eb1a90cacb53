/* Type-1 fuzzy neural network, the FNN-Q and FNN-Q81 baselines
 * (docs/model.md, "Baselines"): the IT2FNN with type-1 Gaussian sets and no
 * type reduction, Q_k = sum_r f_r w_kr / sum_r f_r, product rules indexed
 * as in it2_rules.h. FNN-Q has FNN_SETS sets per input (FNN_RULES rules),
 * FNN-Q81 the IT2FNN's FNN_Q81_SETS (FNN_Q81_RULES); fnn_init picks one, and
 * both use the storage of the larger. Same learning rates and refusal rule
 * as the IT2FNN. Host only in the default configuration (1296 rules, 26 KiB
 * of weights). */
#ifndef FNN_H
#define FNN_H

#include <stddef.h>
#include <stdint.h>

#include "it2_config.h"
#include "it2_algo.h"
#include "it2_err.h"
#include "net/it2_rates.h"
#include "common/it2_rng.h"
#include "agent/it2_model.h"

/* Grades below this count as 0: a product of four grades then stays a
 * normal float (>= 1e-36 > FLT_MIN), where subnormal firings made a host
 * update 5x slower (x86 assists) for no change in Q above 1e-9 relative.
 * The Gaussian is thus cut at |x - c| > 6.4 sigma. */
#define FNN_GRADE_MIN 1e-9f

/* A type-1 Gaussian set N(c, sigma; x). */
struct fnn_set {
    float c;      /* centre, normalised input units */
    float sigma;  /* spread, >= the rates' sigma_min */
};

/* Parameters: everything that is learned and persisted, floats only; sets
 * j < net->sets and rules r < net->rules are in use, the rest stay 0. */
struct fnn_params {
    struct fnn_set sets[IT2_N_IN][FNN_SETS]; /* set j of input i */
    float w[IT2_N_OUT][FNN_RULES];  /* consequent of rule r for output k */
};

struct fnn {
    struct fnn_params p;
    struct it2_rates rates;
    enum it2_algo algo; /* IT2_ALGO_FNN_Q or IT2_ALGO_FNN_Q81 */
    size_t sets;        /* sets per input of algo, <= FNN_SETS */
    size_t rules;       /* rules of algo, <= FNN_RULES */
    /* Working state of the last x fired (fnn_fire). */
    float grade[IT2_N_IN * FNN_SETS]; /* set j of input i at [i*sets+j] */
    float fire[FNN_RULES];            /* firing of each rule, 0..1 */
    float fire_sum;                   /* sum of fire, > 0 after a forward */
    float fire_inv;                   /* 1 / fire_sum */
    uint32_t refused;                 /* updates refused as non-finite */
};

/* Gradient of one output Q_k with respect to every parameter in use. */
struct fnn_grad {
    float w[FNN_RULES];                      /* dQ_k / dw[k][r] */
    struct fnn_set sets[IT2_N_IN][FNN_SETS]; /* dQ_k / d(c, sigma) */
};

/* The network of algo (IT2_ALGO_FNN_Q or IT2_ALGO_FNN_Q81) with its sets
 * per input: IT2_EXPERT_SETS (3) sets are the type-1 counterparts of the
 * IT2FNN's expertise sets, centre the midpoint of m1 and m2, same sigma;
 * other counts are evenly spaced, sigma half the spacing (FNN-Q's 6: the
 * spec's distance centres 0, 0.2, .., 1 sigma 0.1, goal centres -1, -0.6,
 * .., 1 sigma 0.2). Weights uniform in [-0.01, 0.01) from rng in the order
 * w[0][0], w[0][1], .., the IT2FNN's rates, refused = 0, the unused
 * storage 0. Returns IT2_OK, or IT2_E_INVAL (net untouched) for another
 * algo. */
int fnn_init(struct fnn *net, enum it2_algo algo, struct it2_rng *rng);

/* Grades (cut below FNN_GRADE_MIN) and rule firings at x into
 * net->grade, fire, fire_sum, fire_inv.
 * Returns IT2_OK; IT2_E_RANGE for a non-finite x; IT2_E_NOFIRE when every
 * firing is 0 (x far outside every set). */
int fnn_fire(struct fnn *net, const float x[IT2_N_IN]);

/* Q of every output at x. Returns as fnn_fire. */
int fnn_forward(struct fnn *net, const float x[IT2_N_IN], float q[IT2_N_OUT]);

/* Q_k at x (k < IT2_N_OUT) into *q and its exact gradient into *g.
 * Returns as fnn_fire, or IT2_E_INVAL for k out of range. */
int fnn_gradient(struct fnn *net, const float x[IT2_N_IN], unsigned k,
                 float *q, struct fnn_grad *g);

/* One gradient step on E = e^2 / 2, e = target - Q_a(x), for output a:
 * theta += eta * e * dQ_a/dtheta for w[a][*] and every set, then spreads
 * raised to the floor. Writes e (before the step) to *td_error, 0 when Q
 * could not be computed. Refused when e or any stepped parameter would not
 * be finite: parameters unchanged, net->refused incremented, IT2_E_RANGE.
 * Otherwise IT2_OK; IT2_E_NOFIRE (nothing changed, not counted);
 * IT2_E_INVAL for a out of range. */
int fnn_update(struct fnn *net, const float x[IT2_N_IN], unsigned a,
               float target, float *td_error);

/* Bind net to the agent's model interface: its calls and its parameters
 * (params = &net->p, all of it, a blob of kind net->algo). */
void fnn_model(struct fnn *net, struct it2_model *model);

#endif /* FNN_H */
