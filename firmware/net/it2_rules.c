/* Rule bases of the fuzzy networks (it2_rules.h). */
#include "net/it2_rules.h"

void it2_rules_grid(const float *mu, size_t k, float *f)
{
    size_t n = 1; /* rules over the inputs done so far */

    f[0] = 1.0f;
    for (size_t i = 0; i < IT2_N_IN; i++) {
        const float *m = mu + i * k;
        /* Set 0 last: its products overwrite the prefix f[0..n) in place,
         * which the other sets read. */
        for (size_t j = k; j-- > 0;) {
            float *out = f + j * n;
            for (size_t p = 0; p < n; p++)
                out[p] = f[p] * m[j];
        }
        n *= k;
    }
}

void it2_rules_diagonal(const float *mu, size_t k, float *f)
{
    for (size_t j = 0; j < k; j++) {
        float prod = mu[j];
        for (size_t i = 1; i < IT2_N_IN; i++)
            prod *= mu[i * k + j];
        f[j] = prod;
    }
}

void it2_rules_others(const float *mu, size_t k, const size_t sets[IT2_N_IN],
                      float others[IT2_N_IN])
{
    float pre = 1.0f, suf = 1.0f;

    for (size_t i = 0; i < IT2_N_IN; i++) {
        others[i] = pre;
        pre *= mu[i * k + sets[i]];
    }
    for (size_t i = IT2_N_IN; i-- > 0;) {
        others[i] *= suf;
        suf *= mu[i * k + sets[i]];
    }
}
