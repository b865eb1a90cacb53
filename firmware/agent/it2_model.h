/* The one interface the Q-learning agent sees over its three function
 * approximators (IT2FNN, type-1 FNN, MLP), so the control loop does not
 * know which it runs. Each network implements these two calls. */
#ifndef IT2_MODEL_H
#define IT2_MODEL_H

#include "it2_algo.h"
#include "it2_config.h"

struct it2_model {
    enum it2_algo algo; /* which network, also the kind of its blob */
    void *net;         /* the network these calls act on */
    void *params;      /* its learned parameters, one plain struct */
    unsigned params_size; /* bytes of *params */

    /* Q value of every action in state x (network inputs, normalised).
     * Returns IT2_OK or a negative error; q is then left unspecified. */
    int (*forward)(void *net, const float x[IT2_N_IN], float q[IT2_N_OUT]);

    /* One gradient step on E = (target - Q(x, a))^2 / 2 for output a only.
     * Writes the TD error target - Q(x, a) (before the step) to *td_error.
     * A step that would make any parameter non-finite is refused: the
     * parameters keep their old values, the network counts the error and
     * the call returns IT2_E_RANGE. */
    int (*update)(void *net, const float x[IT2_N_IN], unsigned a,
                  float target, float *td_error);

    /* Set every learning rate to `scale` (in (0, 1]) times the network's
     * default. The agent's schedule calls it between episodes, never in
     * the control step. */
    void (*scale_rates)(void *net, float scale);

    /* *params were written from outside these calls (a parameter load, a
     * restore): the network drops what it derived from them and kept
     * between calls. Whoever writes *params calls it before the next
     * forward or update. */
    void (*params_written)(void *net);
};

#endif /* IT2_MODEL_H */
