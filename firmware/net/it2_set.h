/* Interval type-2 Gaussian set with uncertain centre [m1, m2] and spread
 * sigma (shared/spec/model.md, layer 2), and its derivatives. */
#ifndef IT2_SET_H
#define IT2_SET_H

struct it2_set {
    float m1;     /* left centre, normalised input units, m1 <= m2 */
    float m2;     /* right centre */
    float sigma;  /* spread, > IT2_SIGMA_FLOOR */
};

/* Membership interval of x: upper and lower membership grades. */
struct it2_grade {
    float lo;     /* lower membership, 0..1 */
    float hi;     /* upper membership, lo..1 */
};

#endif /* IT2_SET_H */
