/* The networks the agent can run, by name, in static storage (one of each
 * kind). Builds with IT2_WITH_BASELINES == 0 carry IT2FNN-Q alone. */
#ifndef IT2_MODELS_H
#define IT2_MODELS_H

#include <stdint.h>

#include "agent/it2_model.h"
#include "params/it2_blob.h"

/* Initialise the network called name ("it2fnn-q", "fnn-q", "bp-q") from
 * seed and bind model to it. IT2_E_INVAL for a name this build lacks. */
int it2_models_create(const char *name, uint32_t seed, struct it2_model *model);

/* Room for the parameter blob of any network in this build, in bytes;
 * it2_models.c checks at compile time that each one fits. FNN-Q's
 * 1296 x 5 weights (25.3 KiB) are the largest. */
#define IT2_MODELS_MAX_BLOB 32768u

#endif /* IT2_MODELS_H */
