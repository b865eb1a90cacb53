/* Static storage of the networks: the only place the firmware keeps them. */
#include "app/it2_models.h"

#include <string.h>

#include "common/it2_rng.h"
#include "it2_err.h"
#include "net/it2_streamq.h"
#include "net/it2fnn.h"
#include "params/it2_blob.h"
#if IT2_WITH_BASELINES
#include "net/fnn.h"
#include "net/mlp.h"
#endif

/* IT2FNN-Q's or StreamQ's: one run has one, and the MCU image, which
 * carries both, has RAM for one. */
static union {
    struct it2fnn it2fnn;
    struct it2_streamq streamq;
} it2_store;
/* C99 static assertion: a negative array size fails the build. */
#define IT2_FITS_BLOB(t) typedef char t##_fits_blob[IT2_BLOB_SIZE(sizeof(struct t)) <= IT2_MODELS_MAX_BLOB ? 1 : -1]
IT2_FITS_BLOB(it2fnn_params);
IT2_FITS_BLOB(it2_streamq_params);

#if IT2_WITH_BASELINES
IT2_FITS_BLOB(fnn_params);
IT2_FITS_BLOB(mlp_params);
static struct fnn fnn_store; /* FNN-Q's or FNN-Q81's: one run has one */
static struct mlp mlp_store;
#endif

static const char *const it2_algo_names[IT2_ALGO_COUNT + 1] = {
    NULL, "it2fnn-q", "fnn-q", "bp-q", "fnn-q81", "stream-q",
};

const char *it2_algo_name(enum it2_algo algo)
{
    unsigned i = (unsigned)algo;
    return i <= IT2_ALGO_COUNT ? it2_algo_names[i] : NULL;
}

enum it2_algo it2_algo_from_name(const char *name)
{
    for (unsigned i = 1; i <= IT2_ALGO_COUNT; i++) {
        if (!strcmp(name, it2_algo_names[i])) {
            return (enum it2_algo)i;
        }
    }
    return (enum it2_algo)0;
}

int it2_models_create(enum it2_algo algo, uint32_t seed, struct it2_model *model)
{
    struct it2_rng rng;
    it2_rng_seed(&rng, seed);
    if (algo == IT2_ALGO_IT2FNN_Q) {
        it2fnn_init(&it2_store.it2fnn, &rng);
        it2fnn_model(&it2_store.it2fnn, model);
        return IT2_OK;
    }
    if (algo == IT2_ALGO_STREAM_Q) {
        it2_streamq_init(&it2_store.streamq, &rng);
        it2_streamq_model(&it2_store.streamq, model);
        return IT2_OK;
    }
#if IT2_WITH_BASELINES
    if (algo == IT2_ALGO_FNN_Q || algo == IT2_ALGO_FNN_Q81) {
        (void)fnn_init(&fnn_store, algo, &rng); /* IT2_OK for these two */
        fnn_model(&fnn_store, model);
        return IT2_OK;
    }
    if (algo == IT2_ALGO_BP_Q) {
        mlp_init(&mlp_store, &rng);
        mlp_model(&mlp_store, model);
        return IT2_OK;
    }
#endif
    return IT2_E_INVAL;
}
