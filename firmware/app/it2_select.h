/* Policy selection (docs/model.md, "Policy selection"): the parameters of
 * the best periodic greedy evaluation seen, kept so that the final
 * evaluation and the saved parameters are the best policy found rather
 * than whatever the last training episode left. Best: reached the goal,
 * then fewer steps; a tie keeps the earlier; an evaluation that did not
 * reach the goal is never kept. One snapshot per build, in static storage
 * sized at compile time for the largest network the build carries; none
 * in a build with IT2_WITH_SELECT 0 (the MCU image). */
#ifndef IT2_SELECT_H
#define IT2_SELECT_H

#include <stdint.h>

#include "agent/it2_model.h"

struct it2_select {
    uint8_t have;      /* a snapshot is held */
    int32_t steps;     /* steps its evaluation took to the goal */
    int32_t episode;   /* the frames' episode index of that evaluation */
};

/* Bytes of the snapshot storage: the largest parameter block of the
 * networks in this build (0 without IT2_WITH_SELECT). */
unsigned it2_select_capacity(void);

/* No snapshot held. */
void it2_select_init(struct it2_select *sel);

/* A periodic evaluation of m's current parameters ended: goal (1 if it
 * reached the goal) after steps steps, in the frames' episode `episode`.
 * Copies the parameters when they beat the snapshot held. Returns 1 when
 * it took them, 0 when not, IT2_E_NOMEM when m's parameters do not fit
 * the storage (nothing held changes; always, without IT2_WITH_SELECT). */
int it2_select_offer(struct it2_select *sel, const struct it2_model *m, int goal,
                     int32_t steps, int32_t episode);

/* Put the snapshot's parameters back into m. IT2_OK, or IT2_E_NODATA
 * when none is held (m keeps its own). */
int it2_select_restore(const struct it2_select *sel, struct it2_model *m);

#endif /* IT2_SELECT_H */
