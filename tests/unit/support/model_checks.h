/* Behaviours every network behind the it2_model interface must have,
 * written once for the IT2FNN, FNN and MLP tests. Each check fails the
 * calling test through cmocka's assertions; `refused` is the network's
 * own refusal counter, which the interface does not expose. */
#ifndef MODEL_CHECKS_H
#define MODEL_CHECKS_H

#include <stdint.h>

#include "agent/it2_model.h"

/* m's update on a transition from x by a whose target is target (r =
 * target, nothing to bootstrap, not explored, not an episode's end). */
int update_towards(const struct it2_model *m, const float x[IT2_N_IN],
                   unsigned a, float target, float *td_error);

/* Updates towards a NaN and an infinite target are refused: the
 * parameters stay as they were and two refusals are counted. */
void check_non_finite_targets_are_refused(const struct it2_model *m,
                                          const uint32_t *refused);

/* An input x with a non-finite component: forward and update return
 * IT2_E_RANGE, the TD error reads 0, the parameters stay, one refusal. */
void check_non_finite_input_is_refused(const struct it2_model *m,
                                       const uint32_t *refused,
                                       const float x[IT2_N_IN]);

/* The binding names the network and its parameters; forward gives Q, and
 * an update towards Q(x, a) + delta reports delta and moves Q that way. */
void check_binding(const struct it2_model *m, enum it2_algo algo,
                   const void *net, const void *params, unsigned params_size,
                   unsigned a, float delta);

/* One update at x towards target: the TD error it reports is target - Q
 * before the step; returns 1 if (target - Q(x, a))^2 went down. */
int update_reduces_error(const struct it2_model *m, const float x[IT2_N_IN],
                         unsigned a, float target);

#endif /* MODEL_CHECKS_H */
