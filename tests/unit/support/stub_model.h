/* A linear Q model for agent and loop tests: Q_k(x) = b_k + sum_i w_ki x_i,
 * trained by plain gradient steps, and recording what it was asked. */
#ifndef STUB_MODEL_H
#define STUB_MODEL_H

#include "agent/it2_model.h"

struct stub_model {
    float b[IT2_N_OUT];
    float w[IT2_N_OUT][IT2_N_IN];
    float rate;
    int refuse;            /* 1: every update returns IT2_E_RANGE */
    unsigned n_updates;    /* update calls */
    unsigned last_action;  /* the last update's transition */
    float last_target;     /* its r + gamma next */
    float last_reward;
    int last_explored;
    int last_end;
    float last_x[IT2_N_IN];
    unsigned n_scales;     /* scale_rates calls */
    float last_scale;      /* argument of the last one */
    unsigned n_written;    /* params_written calls */
};

/* Biases b (may be NULL for zeros), zero weights, rate 0.1. */
void stub_model_init(struct stub_model *m, const float b[IT2_N_OUT],
                     struct it2_model *model);

#endif
