/* Type reduction of an interval type-2 fuzzy system: the interval weighted
 * centroid [y_l, y_r] of n rules with consequents c_i and firing intervals
 * [lo_i, hi_i].
 *
 * All three algorithms (Karnik-Mendel, Enhanced KM, EIASC) return the same
 * interval: the exact minimum and maximum of sum(f c) / sum(f) over every
 * f in the firing box. They work on the rules in ascending order of c,
 * given as a permutation that the caller keeps between calls (km_sort), so a
 * network whose consequents move a little per step re-sorts in O(n).
 */
#ifndef KM_H
#define KM_H

#include <stddef.h>
#include <stdint.h>

#include "it2_config.h"
#include "it2_err.h"

/* Index into a rule list; the narrowest type that holds KM_MAX_RULES. */
#if KM_MAX_RULES <= 255
typedef uint8_t km_idx_t;
#else
typedef uint16_t km_idx_t;
#endif

enum km_algo {
    KM_ALGO_KM = 0,    /* Karnik-Mendel iterations */
    KM_ALGO_EKM = 1,   /* Enhanced KM (Wu and Mendel 2009) */
    KM_ALGO_EIASC = 2, /* Enhanced iterative algorithm with stop condition */
};

/* Switch points count rules in ascending order of c: y_l takes the upper
 * firing of the first `l` rules and the lower firing of the rest; y_r takes
 * the lower firing of the first `r` rules and the upper firing of the rest.
 * These are the firings the gradient of y_l and y_r must use. */
struct km_result {
    float y_l;         /* left end of the centroid interval */
    float y_r;         /* right end, y_l <= y_r */
    km_idx_t l;        /* left switch point, 0..n */
    km_idx_t r;        /* right switch point, 0..n */
};

/* Sort `order` (a permutation of 0..n-1) so that c[order[i]] ascends.
 * Insertion sort: O(n) when the previous order is nearly right. Ties keep
 * their previous relative order, so the result is deterministic. */
void km_sort(const float *c, km_idx_t *order, size_t n);

/* Set `order` to the identity permutation 0..n-1. */
void km_order_init(km_idx_t *order, size_t n);

/* Interval centroid of n rules (1 <= n <= KM_MAX_RULES).
 * c: consequents; lo, hi: firing bounds with 0 <= lo_i <= hi_i, all finite;
 * order: c sorted ascending through it (km_sort).
 * Returns IT2_OK; IT2_E_NOFIRE when every hi_i is zero; IT2_E_INVAL for
 * n out of range, a NULL pointer or an unknown algo (KM and EKM too when
 * built with KM_WITH_ITERATIVE 0, it2_config.h); IT2_E_RANGE when an
 * input is NaN or infinite or the sums overflow float (firings outside
 * 0 <= lo <= hi give some finite interval or RANGE, never an infinite
 * end); IT2_E_NOCONV only
 * if KM or EKM hits KM_MAX_ITER, which n + 2 steps never reach unless the
 * build lowers it (EIASC takes at most n steps per end). On error *out is
 * left untouched. Accuracy: |y - y_exact| <= max(1e-5, 4 n FLT_EPSILON)
 * max(|y_exact|, max |c_i|) as tested; consequents clustered far from 0
 * (sorted ends of one sign within 2^21 floats) are summed relative to one
 * of them, to max(1e-5, 4 n FLT_EPSILON) (c_max - c_min) + FLT_EPSILON
 * |y_exact| (docs/km.md). Reads c, lo, hi, order only; no state; a few
 * hundred bytes of stack at most. */
int km_interval(enum km_algo algo, const float *c, const float *lo,
                const float *hi, const km_idx_t *order, size_t n,
                struct km_result *out);

/* The sums of the firings alone, which every output of one firing shares:
 * EIASC's pass over all rules forms them beside sum lo c. */
struct km_firing {
    float sl; /* sum lo */
    float sh; /* sum hi */
};

/* km_firing_sums of lo and hi, n rules, into *f, for km_interval_fired. */
void km_firing_sums(const float *lo, const float *hi, size_t n,
                    struct km_firing *f);

/* km_interval, bit for bit (result and return code), given f =
 * km_firing_sums(lo, hi, n): for EIASC its pass then forms sum lo c alone,
 * so a network reducing several outputs of one firing sums the firings
 * once. Other algorithms ignore f. IT2_E_INVAL also for f NULL. */
int km_interval_fired(enum km_algo algo, const float *c, const float *lo,
                      const float *hi, const km_idx_t *order, size_t n,
                      const struct km_firing *f, struct km_result *out);

/* sum lo c of m rows of consequents of one firing, row j at c + j * stride
 * (n rules each), into slc[j], each as km_interval_fired's pass forms it:
 * a network reducing m outputs reads each lo once. */
void km_firing_dots(const float *c, size_t stride, size_t m, const float *lo,
                    size_t n, float *slc);

/* km_interval_fired, bit for bit, with its pass over the rules done:
 * slc = km_firing_dots' sum for c. Other algorithms ignore f and slc. */
int km_interval_dotted(enum km_algo algo, const float *c, const float *lo,
                       const float *hi, const km_idx_t *order, size_t n,
                       const struct km_firing *f, float slc,
                       struct km_result *out);

#endif /* KM_H */
