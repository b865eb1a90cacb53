/* References and random cases for the type-reduction tests (test_km*.c).
 * Every reference is computed in double from the float inputs the code
 * under test sees, and none shares code with firmware/km. */
#ifndef KM_BRUTE_H
#define KM_BRUTE_H

#include <stddef.h>
#include <stdint.h>

#include "km/km.h"

/* Largest n km_brute_vertices accepts (2^n vertices). */
#define KM_BRUTE_MAX_N 16

/* Min and max of sum f c / sum f over every vertex of the firing box
 * (f_i in {lo_i, hi_i}), skipping vertices with sum f == 0. Returns the
 * number of vertices used; 0 (and *yl, *yr untouched) when none fired. */
size_t km_brute_vertices(const float *c, const float *lo, const float *hi,
                         size_t n, double *yl, double *yr);

/* The same interval from the n + 1 switch configurations of each end, an
 * exact reference for any n by the switch point theorem (O(n^2), own stable
 * sort). Returns the configurations used, 0 when none fired. */
size_t km_brute_scan(const float *c, const float *lo, const float *hi,
                     size_t n, double *yl, double *yr);

/* Centroid of the vertex a left switch point l names: the first l rules of
 * order take hi, the rest lo. NaN when that vertex has no firing. */
double km_brute_left_at(const float *c, const float *lo, const float *hi,
                        const km_idx_t *order, size_t n, size_t l);

/* Centroid for a right switch point r: the first r rules take lo, the rest
 * hi. NaN when that vertex has no firing. */
double km_brute_right_at(const float *c, const float *lo, const float *hi,
                         const km_idx_t *order, size_t n, size_t r);

/* The relative error of docs/km.md: |y - ref| / max(|ref|, max_i |c_i|),
 * and 0 when that scale is 0 and y == ref. */
double km_brute_err(double y, double ref, const float *c, size_t n);

/* Stable ascending order of c built without km_sort. */
void km_brute_order(const float *c, km_idx_t *order, size_t n);

/* Seeded test generator (splitmix64): the same seed, the same cases. */
struct km_brute_rng {
    uint64_t s;
};
void km_brute_seed(struct km_brute_rng *g, uint64_t seed);
uint64_t km_brute_next(struct km_brute_rng *g);
double km_brute_unit(struct km_brute_rng *g);          /* [0, 1) */
size_t km_brute_below(struct km_brute_rng *g, size_t n); /* [0, n), n >= 1 */

/* One case; capacity KM_MAX_RULES. */
struct km_brute_case {
    size_t n;
    float c[KM_MAX_RULES];
    float lo[KM_MAX_RULES];
    float hi[KM_MAX_RULES];
    km_idx_t order[KM_MAX_RULES]; /* ascending c (km_brute_order) */
};

/* What km_brute_random_case draws. */
enum km_brute_kind {
    KM_BRUTE_MIXED = 0,  /* a mixture of everything below, per rule */
    KM_BRUTE_TIES,       /* consequents from three values */
    KM_BRUTE_TYPE1,      /* lo == hi */
    KM_BRUTE_TINY,       /* every firing near 1e-7 */
    KM_BRUTE_LO_ZERO,    /* every lo zero */
};

/* A random case of n rules in random index order: mixed-sign consequents
 * over a random scale, some ties, firings with zeros and 1e-7s; at least one
 * hi > 0. Fills order. */
void km_brute_random_case(struct km_brute_rng *g, size_t n,
                          enum km_brute_kind kind, struct km_brute_case *k);

#endif /* KM_BRUTE_H */
