/* The one interface the Q-learning agent sees over its function
 * approximators (IT2FNN, type-1 FNN, MLP, StreamQ), so the control loop
 * does not know which it runs. Each network implements these calls. */
#ifndef IT2_MODEL_H
#define IT2_MODEL_H

#include <stdint.h>

#include "it2_algo.h"
#include "it2_config.h"

/* One transition s, a -> r, s' as the agent learns from it. Most networks
 * need only its target; a network with eligibility traces also needs to
 * know where the trace of past steps stops following the greedy policy
 * (explored) or the episode (end), and one that scales rewards needs r
 * apart from the bootstrap value. */
struct it2_transition {
    const float *x;   /* s: network inputs, IT2_N_IN of them */
    unsigned a;       /* the action driven in s */
    float reward;     /* r */
    float gamma;      /* discount of next */
    float next;       /* bootstrap value at s' (max_a' Q(s', a'), or Q(s', a')
                         for SARSA); 0 when s' is terminal */
    uint8_t explored; /* a was not the greedy action in s (exploration, or
                         a safety layer's replacement) */
    uint8_t end;      /* s' ends the episode (goal, collision or timeout) */
};

/* The Q-learning target r + gamma next of t. */
static inline float it2_transition_target(const struct it2_transition *t)
{
    return t->reward + t->gamma * t->next;
}

struct it2_model {
    enum it2_algo algo; /* which network, also the kind of its blob */
    void *net;         /* the network these calls act on */
    void *params;      /* its learned parameters, one plain struct */
    unsigned params_size; /* bytes of *params */

    /* Q value of every action in state x (network inputs, normalised).
     * Returns IT2_OK or a negative error; q is then left unspecified. */
    int (*forward)(void *net, const float x[IT2_N_IN], float q[IT2_N_OUT]);

    /* One learning step on transition t for output t->a only (for most
     * networks a gradient step on E = (target - Q(x, a))^2 / 2, target =
     * it2_transition_target(t)). Writes the TD error target - Q(x, a)
     * (before the step, in the network's own reward units) to *td_error.
     * A step that would make any parameter non-finite is refused: the
     * parameters keep their old values, the network counts the error and
     * the call returns IT2_E_RANGE. */
    int (*update)(void *net, const struct it2_transition *t, float *td_error);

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
