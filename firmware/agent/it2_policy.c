#include "agent/it2_policy.h"

unsigned it2_policy_greedy(const float q[IT2_N_OUT])
{
    unsigned best = 0;
    for (unsigned a = 1; a < IT2_N_OUT; a++) {
        if (q[a] > q[best]) {
            best = a;
        }
    }
    return best;
}

unsigned it2_policy_egreedy(const float q[IT2_N_OUT], float greedy_prob,
                            struct it2_rng *rng)
{
    if (it2_rng_uniform(rng) < greedy_prob) {
        return it2_policy_greedy(q);
    }
    return (unsigned)it2_rng_below(rng, IT2_N_OUT);
}
