/* The networks the agent can run, by name, in static storage (one of each
 * kind, but IT2FNN-Q and StreamQ share theirs). Builds with
 * IT2_WITH_BASELINES == 0 carry IT2FNN-Q and StreamQ alone. */
#ifndef IT2_MODELS_H
#define IT2_MODELS_H

#include <stdint.h>

#include "agent/it2_model.h"
#include "params/it2_blob.h"

/* Initialise the network algo from seed and bind model to it.
 * IT2_E_INVAL for an algorithm this build lacks. */
int it2_models_create(enum it2_algo algo, uint32_t seed, struct it2_model *model);

/* The command-line name of algo ("it2fnn-q", "fnn-q", "bp-q", "fnn-q81",
 * "stream-q"), or NULL for no algorithm; the same names whether or not
 * this build carries it. */
const char *it2_algo_name(enum it2_algo algo);

/* The algorithm called name, or 0 for none (this build may still lack it:
 * it2_models_create says). */
enum it2_algo it2_algo_from_name(const char *name);

/* Room for the parameter blob of any network in this build, in bytes;
 * it2_models.c checks at compile time that each one fits. FNN-Q's
 * 1296 x 5 weights (25.3 KiB) are the largest. */
#define IT2_MODELS_MAX_BLOB 32768u

#endif /* IT2_MODELS_H */
