/* In-process binding of hal.h: the firmware and the simulator library
 * (sim/include/it2sim.h) in one process, one frame per call, no
 * transport. The frames are those it2sim sends over LCM for the same
 * options and seed, so a run gives the same record either way.
 * Parameters and log lines as on the host (hal/host/hal_host_store.c). */
#ifndef HAL_INPROC_H
#define HAL_INPROC_H

#include "it2sim.h"

/* Serve the firmware sim's run; hal_init fails until a handle is set. */
void hal_inproc_attach(it2sim_handle *sim);

#endif /* HAL_INPROC_H */
