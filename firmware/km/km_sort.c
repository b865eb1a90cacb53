/* Consequent order for type reduction (km.h). */
#include "km/km.h"

void km_order_init(km_idx_t *order, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        order[i] = (km_idx_t)i;
    }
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
    for (size_t i = 1; i < n; i++) {
        km_idx_t v = order[i];
        float key = c[v];
        size_t j = i;

        if (!(key < last)) {
            last = key;
            continue;
        }
        do {
            order[j] = order[j - 1];
            j--;
        } while (j > 0 && c[order[j - 1]] > key);
        order[j] = v;
    }
}
