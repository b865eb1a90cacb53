/* The algorithms, one identifier each. The command line's --algo names,
 * the parameter blob's kind field and the UART CONFIG's algo byte all
 * carry this number, so a blob or a config can never name a network by
 * a code another part reads differently. */
#ifndef IT2_ALGO_H
#define IT2_ALGO_H

enum it2_algo {
    IT2_ALGO_IT2FNN_Q = 1, /* "it2fnn-q": the interval type-2 FNN */
    IT2_ALGO_FNN_Q = 2,    /* "fnn-q": the type-1 FNN baseline */
    IT2_ALGO_BP_Q = 3,     /* "bp-q": the MLP baseline */
    IT2_ALGO_FNN_Q81 = 4,  /* "fnn-q81": the type-1 FNN on the IT2FNN's sets */
    IT2_ALGO_STREAM_Q = 5, /* "stream-q": StreamQ(lambda), an MLP with ObGD */
};

#define IT2_ALGO_COUNT 5

#endif /* IT2_ALGO_H */
