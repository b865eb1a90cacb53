/* Consequent order for type reduction (km.h). */
#include "km/km.h"

/* The scan is the sort's hot loop: inlined into it, so that `last` stays
 * in a register. */
#if defined(__GNUC__)
#define KM_SORT_HOT static inline __attribute__((always_inline))
#else
#define KM_SORT_HOT static inline
#endif

void km_order_init(km_idx_t *order, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        order[i] = (km_idx_t)i;
    }
}

/* Rules in place from position i on: the first position whose key is
 * below the largest key before it (*last), or n. The network's orders are
 * nearly always all in place, so this scan is most of every sort; two
 * rules per round halve its loop overhead. `last` follows every key that
 * is not below it, as one rule per round would, NaN included. */
KM_SORT_HOT size_t km_in_place(const float *c, const km_idx_t *order, size_t i,
                           size_t n, float *last)
{
    float l = *last;

    for (; i + 1 < n; i += 2) {
        float k0 = c[order[i]];
        float k1 = c[order[i + 1]];
        if (k0 < l) {
            break;
        }
        if (k1 < k0) {
            l = k0;
            i++;
            break;
        }
        l = k1;
    }
    if (i + 1 == n && !(c[order[i]] < l)) {
        l = c[order[i]];
        i++;
    }
    *last = l;
    return i;
}

/* Insertion sort: the network's consequents move a little per learning
 * step, so the previous order is nearly right and this runs in O(n) with
 * no work buffer. The strict comparison keeps ties in their previous
 * relative order. `last` is the largest key of the sorted prefix, so a rule
 * already in place costs one load and one comparison. */
void km_sort(const float *c, km_idx_t *order, size_t n)
{
    float last;

    if (n < 2) {
        return;
    }
    last = c[order[0]];
    for (size_t i = km_in_place(c, order, 1, n, &last); i < n;
         i = km_in_place(c, order, i + 1, n, &last)) {
        km_idx_t v = order[i];
        float key = c[v]; /* below last: moves down */
        size_t j = i;

        do {
            order[j] = order[j - 1];
            j--;
        } while (j > 0 && c[order[j - 1]] > key);
        order[j] = v;
    }
}
