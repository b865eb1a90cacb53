/* Rule bases of the fuzzy networks: which set of each input a rule uses,
 * and its firing strength as the product of those sets' grades.
 *
 * Grades are laid out mu[i * k + j] for set j of input i (k sets per input).
 * Grid: k^IT2_N_IN rules, rule r uses set j_i of input i where
 *   r = j_0 + j_1 k + j_2 k^2 + j_3 k^3
 * (input 0, s_left, is the least significant digit). Diagonal: k rules,
 * rule j uses set j of every input. A network picks one at compile time. */
#ifndef IT2_RULES_H
#define IT2_RULES_H

#include <stddef.h>

#include "it2_config.h"

/* Firing of every grid rule: f[r] = prod_i mu[i * k + j_i(r)].
 * f holds k^IT2_N_IN floats; it is built one input at a time (k + k^2 +
 * .. + k^IT2_N_IN multiplications). */
void it2_rules_grid(const float *mu, size_t k, float *f);

/* Firing of every diagonal rule: f[j] = prod_i mu[i * k + j], k floats. */
void it2_rules_diagonal(const float *mu, size_t k, float *f);

/* The set of each input that grid rule r (0 <= r < k^IT2_N_IN) uses.
 * Inline so that a constant k turns the divisions into multiplications. */
static inline void it2_rules_grid_sets(size_t r, size_t k,
                                       size_t sets[IT2_N_IN])
{
    for (size_t i = 0; i < IT2_N_IN; i++) {
        sets[i] = r % k;
        r /= k;
    }
}

/* The set of each input that diagonal rule r uses: r for every input. */
static inline void it2_rules_diagonal_sets(size_t r, size_t k,
                                           size_t sets[IT2_N_IN])
{
    (void)k;
    for (size_t i = 0; i < IT2_N_IN; i++)
        sets[i] = r;
}

/* For a rule using sets[i] of input i: others[i] = product of the grades
 * of the rule's sets of every input but i, i.e. d f_r / d mu[i][sets[i]].
 * Made of prefix and suffix products, so a zero grade divides nothing. */
void it2_rules_others(const float *mu, size_t k, const size_t sets[IT2_N_IN],
                      float others[IT2_N_IN]);

#endif /* IT2_RULES_H */
