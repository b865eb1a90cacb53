#include "stub_model.h"

#include <string.h>

#include "it2_err.h"
#include "params/it2_blob.h"

static int stub_forward(void *net, const float x[IT2_N_IN], float q[IT2_N_OUT])
{
    struct stub_model *m = net;
    for (unsigned k = 0; k < IT2_N_OUT; k++) {
        q[k] = m->b[k];
        for (unsigned i = 0; i < IT2_N_IN; i++) {
            q[k] += m->w[k][i] * x[i];
        }
    }
    return IT2_OK;
}

static int stub_update(void *net, const struct it2_transition *t, float *td_error)
{
    struct stub_model *m = net;
    const float *x = t->x;
    unsigned a = t->a;
    float target = it2_transition_target(t);
    float q[IT2_N_OUT];
    stub_forward(net, x, q);
    m->n_updates++;
    m->last_action = a;
    m->last_target = target;
    m->last_reward = t->reward;
    m->last_explored = t->explored;
    m->last_end = t->end;
    memcpy(m->last_x, x, sizeof m->last_x);
    *td_error = target - q[a];
    if (m->refuse) {
        return IT2_E_RANGE;
    }
    m->b[a] += m->rate * *td_error;
    for (unsigned i = 0; i < IT2_N_IN; i++) {
        m->w[a][i] += m->rate * *td_error * x[i];
    }
    return IT2_OK;
}

static void stub_params_written(void *net)
{
    ((struct stub_model *)net)->n_written++;
}

static void stub_scale_rates(void *net, float scale)
{
    struct stub_model *m = net;
    m->n_scales++;
    m->last_scale = scale;
}

void stub_model_init(struct stub_model *m, const float b[IT2_N_OUT],
                     struct it2_model *model)
{
    memset(m, 0, sizeof *m);
    if (b) {
        memcpy(m->b, b, sizeof m->b);
    }
    m->rate = 0.1f;
    model->net = m;
    model->params = m->b;
    model->params_size = sizeof m->b + sizeof m->w;
    model->algo = IT2_ALGO_BP_Q; /* any kind: the blob tests need one */
    model->forward = stub_forward;
    model->update = stub_update;
    model->scale_rates = stub_scale_rates;
    model->params_written = stub_params_written;
}
