/* Float32 elementary functions carried by the firmware itself, so the host
 * and the microcontroller compute the same bits (glibc and newlib differ in
 * their last ulp). Built with -ffp-contract=off everywhere. */
#ifndef IT2_MATH_H
#define IT2_MATH_H

/* e^x, within 2 ulp over the float range; 0 below -103.97, +inf above 88.72,
 * NaN for NaN. */
float it2_expf(float x);

/* tanh(x) from it2_expf; exact sign, saturates to +-1 for |x| > 9. */
float it2_tanhf(float x);

/* 1 if x is neither infinite nor NaN, else 0. */
int it2_isfinite(float x);

#endif /* IT2_MATH_H */
