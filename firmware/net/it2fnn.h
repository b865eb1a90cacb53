/* Interval type-2 fuzzy neural network (docs/model.md, "IT2FNN"):
 * IT2_N_IN inputs, IT2_SETS uncertain-centre Gaussian sets per input shared
 * by every rule that uses them, IT2_RULES product rules (it2_rules.h gives
 * the rule indexing), Karnik-Mendel type reduction per output,
 * Q = (y_l + y_r) / 2. docs/model.md has the derivation of the gradient. */
#ifndef IT2FNN_H
#define IT2FNN_H

#include <stdint.h>

#include "it2_config.h"
#include "it2_err.h"
#include "km/km.h"
#include "net/it2_set.h"
#include "net/it2_rates.h"
#include "common/it2_rng.h"
#include "agent/it2_model.h"

/* Parameters: everything that is learned and persisted, floats only (no
 * padding), so the block can be copied as a blob. */
struct it2fnn_params {
    struct it2_set sets[IT2_N_IN][IT2_SETS]; /* set j of input i */
    float w[IT2_N_OUT][IT2_RULES];   /* consequent of rule r for output k */
};

struct it2fnn {
    struct it2fnn_params p;
    struct it2_rates rates;
    enum km_algo km_algo;   /* any: all three give the same interval */
    /* Working state, derived from p; kept between steps for speed and so
     * that no rule-sized array lives on the stack. */
    km_idx_t order[IT2_N_OUT][IT2_RULES]; /* w[k] ascending through order[k] */
    uint32_t sorted;           /* bit k: order[k] is sorted for w[k] as it is */
    float grade_lo[IT2_N_IN * IT2_SETS]; /* grades of set j of input i at */
    float grade_hi[IT2_N_IN * IT2_SETS]; /*   [i * IT2_SETS + j], last x */
    float fire_lo[IT2_RULES];  /* firing interval of each rule at the last */
    float fire_hi[IT2_RULES];  /*   x fired (it2fnn_fire), 0 <= lo <= hi */
    uint32_t refused;          /* updates refused as non-finite */
};

/* Gradient of one output Q_k with respect to every parameter. */
struct it2fnn_grad {
    float w[IT2_RULES];                /* dQ_k / dw[k][r]; other outputs 0 */
    struct it2_set sets[IT2_N_IN][IT2_SETS]; /* dQ_k / d(m1, m2, sigma) */
};

/* Expertise sets (docs/model.md), weights uniform in [-0.01, 0.01) drawn
 * from rng in the order w[0][0], w[0][1], .., the spec's learning rates,
 * EIASC type reduction, identity sort orders (none sorted), refused = 0. */
void it2fnn_init(struct it2fnn *net, struct it2_rng *rng);

/* Grades of every set and firing interval of every rule at x into
 * net->grade_lo/hi and net->fire_lo/hi.
 * x: network inputs (distances / D in [0, 1], goal angle / pi in [-1, 1];
 * any finite value works). Returns IT2_OK, or IT2_E_RANGE if an x is not
 * finite. */
int it2fnn_fire(struct it2fnn *net, const float x[IT2_N_IN]);

/* Tell net that net->p was written from outside its calls: every order[k]
 * is sorted afresh at its next use. (The model interface's params_written.) */
void it2fnn_params_written(struct it2fnn *net);

/* Q of every output at x. Fires the rules and sorts every order[k] whose
 * w[k] changed since its last sort.
 * Returns IT2_OK; IT2_E_RANGE for a non-finite x (or weights so large
 * that the type reduction's sums overflow); IT2_E_NOFIRE when no rule
 * fires at all (x far outside every set); q is then unspecified. */
int it2fnn_forward(struct it2fnn *net, const float x[IT2_N_IN],
                   float q[IT2_N_OUT]);

/* Q_k at x (k < IT2_N_OUT) into *q and its exact gradient into *g: through
 * the KM switch points, summed over the rules that share a set. At a
 * switch point or a membership branch boundary it is a one-sided
 * derivative. Returns as it2fnn_forward, or IT2_E_INVAL for k out of range. */
int it2fnn_gradient(struct it2fnn *net, const float x[IT2_N_IN], unsigned k,
                    float *q, struct it2fnn_grad *g);

/* One gradient step on E = e^2 / 2, e = target - Q_a(x), for output a:
 * theta += eta * e * dQ_a/dtheta for w[a][*] and every set, then
 * it2_set_constrain on every set. Writes e (before the step) to *td_error,
 * 0 when Q could not be computed.
 * Refused when e or any stepped parameter would not be finite (a
 * non-finite x or target, or a step too large): the parameters keep their
 * old values, net->refused is incremented, returns IT2_E_RANGE. Otherwise
 * IT2_OK; IT2_E_NOFIRE (nothing changed, not counted); IT2_E_INVAL for a
 * out of range. Stack: no rule-sized array (docs/model.md, Sizes). */
int it2fnn_update(struct it2fnn *net, const float x[IT2_N_IN], unsigned a,
                  float target, float *td_error);

/* Bind net to the agent's model interface: its calls and its parameters
 * (params = &net->p, a blob of that kind) under the name "it2fnn-q". */
void it2fnn_model(struct it2fnn *net, struct it2_model *model);

#endif /* IT2FNN_H */
