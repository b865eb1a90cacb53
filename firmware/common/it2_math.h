/* Float32 elementary functions carried by the firmware itself, so the host
 * and the microcontroller compute the same bits (glibc and newlib differ in
 * their last ulp). Built with -ffp-contract=off everywhere. */
#ifndef IT2_MATH_H
#define IT2_MATH_H

#include <stdint.h>
#include <string.h>

/* pi and the degree, in float32: one definition for the angles of the
 * beams, the actions, the bearing and the shield's sweeps. */
#define IT2_PI 3.14159265f
#define IT2_DEG_TO_RAD 0.0174532925f

/* e^x, within 2 ulp over the float range; 0 below -103.97, +inf above 88.72,
 * NaN for NaN. */
float it2_expf(float x);

/* tanh(x) from it2_expf; exact sign, saturates to +-1 for |x| > 9. */
float it2_tanhf(float x);

/* sin x and cos x for |x| <= pi/2 (Taylor series to x^11 and x^12: within
 * 2e-7 of the true values there); for the fixed angles of the beams and
 * the actions, not a general sine. */
void it2_sincosf(float x, float *s, float *c);

/* The square root of x for normal x > 0 (Newton's iteration from an
 * exponent-halving guess), within 1 ulp; x itself for 0, +inf, NaN,
 * negative or subnormal x (the callers pass sums of squares of metres). */
float it2_sqrtf(float x);

/* 1 if x is neither infinite nor NaN, else 0. Inline: the control step
 * tests every input and range with it. */
static inline int it2_isfinite(float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    return (u & 0x7f800000u) != 0x7f800000u;
}

#endif /* IT2_MATH_H */
