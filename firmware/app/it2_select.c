#include "app/it2_select.h"

#include <string.h>

#include "it2_err.h"
#include "net/it2fnn.h"
#if IT2_WITH_BASELINES
#include "net/fnn.h"
#include "net/mlp.h"
#endif

#if IT2_WITH_SELECT
/* Room for the parameters of any network of the build, aligned as they
 * are; one snapshot, as the firmware runs one network at a time. */
union it2_select_store {
    struct it2fnn_params it2fnn;
#if IT2_WITH_BASELINES
    struct fnn_params fnn;
    struct mlp_params mlp;
#endif
};

static union it2_select_store it2_select_store;
#endif

unsigned it2_select_capacity(void)
{
#if IT2_WITH_SELECT
    return (unsigned)sizeof it2_select_store;
#else
    return 0u;
#endif
}

void it2_select_init(struct it2_select *sel)
{
    memset(sel, 0, sizeof *sel);
}

#if IT2_WITH_SELECT
static int it2_select_better(const struct it2_select *sel, int goal, int32_t steps)
{
    return goal && (!sel->have || steps < sel->steps);
}

int it2_select_offer(struct it2_select *sel, const struct it2_model *m, int goal,
                     int32_t steps, int32_t episode)
{
    if (m->params_size > sizeof it2_select_store) {
        return IT2_E_NOMEM;
    }
    if (!it2_select_better(sel, goal, steps)) {
        return 0;
    }
    memcpy(&it2_select_store, m->params, m->params_size);
    sel->have = 1;
    sel->steps = steps;
    sel->episode = episode;
    return 1;
}

int it2_select_restore(const struct it2_select *sel, struct it2_model *m)
{
    if (!sel->have) {
        return IT2_E_NODATA;
    }
    memcpy(m->params, &it2_select_store, m->params_size);
    m->params_written(m->net);
    return IT2_OK;
}
#else
/* Without the storage nothing is ever held. */
int it2_select_offer(struct it2_select *sel, const struct it2_model *m, int goal,
                     int32_t steps, int32_t episode)
{
    (void)sel;
    (void)m;
    (void)goal;
    (void)steps;
    (void)episode;
    return IT2_E_NOMEM;
}

int it2_select_restore(const struct it2_select *sel, struct it2_model *m)
{
    (void)sel;
    (void)m;
    return IT2_E_NODATA;
}
#endif
