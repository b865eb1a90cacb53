/* Float32 exp, tanh and sqrt, so every target computes the same bits.
 * exp: Cody-Waite reduction x = k ln2 + r, |r| <= ln2/2, then a degree-7
 * Taylor polynomial (truncation error < 6e-9 relative, below float's ulp). */
#include "common/it2_math.h"

#include <stdint.h>
#include <string.h>

#define IT2_LOG2E 1.44269504f
#define IT2_LN2_HI 0.693145751953125f     /* 12 significant bits: k * HI exact */
#define IT2_LN2_LO 1.42860676533018e-06f
#define IT2_EXP_MAX 88.7228317f           /* largest x with a finite result */
#define IT2_EXP_MIN (-103.972076f)        /* below this e^x rounds to 0 */

static float it2_pow2i(int k)
{
    uint32_t u = (uint32_t)(k + 127) << 23;  /* k in -126..127 */
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* p * 2^k for k in -150..128, in two normal-range steps where needed. */
static float it2_ldexpf(float p, int k)
{
    if (k > 127) {
        return p * it2_pow2i(127) * it2_pow2i(k - 127);
    }
    if (k < -126) {
        return p * it2_pow2i(k + 64) * it2_pow2i(-64);
    }
    return p * it2_pow2i(k);
}

/* e^r - 1 for |r| <= ln2/2, without the cancellation of exp(r) - 1. */
static float it2_expm1_reduced(float r)
{
    float p = 1.0f / 5040.0f;
    p = p * r + 1.0f / 720.0f;
    p = p * r + 1.0f / 120.0f;
    p = p * r + 1.0f / 24.0f;
    p = p * r + 1.0f / 6.0f;
    p = p * r + 0.5f;
    p = p * r + 1.0f;
    return p * r;
}

float it2_expf(float x)
{
    if (x != x) {
        return x;
    }
    if (x > IT2_EXP_MAX) {
        return it2_pow2i(127) * 2.0f; /* +inf */
    }
    if (x < IT2_EXP_MIN) {
        return 0.0f;
    }
    float kf = x * IT2_LOG2E;
    int k = (int)(kf < 0.0f ? kf - 0.5f : kf + 0.5f);
    float fk = (float)k;
    float r = (x - fk * IT2_LN2_HI) - fk * IT2_LN2_LO;
    return it2_ldexpf(1.0f + it2_expm1_reduced(r), k);
}

static float it2_expm1f(float x)
{
    if (x > -0.34f && x < 0.34f) {
        return it2_expm1_reduced(x);
    }
    return it2_expf(x) - 1.0f;
}

float it2_tanhf(float x)
{
    if (x != x) {
        return x;
    }
    float a = x < 0.0f ? -x : x;
    float t = 1.0f;
    if (a < 9.0f) {
        float e = it2_expm1f(2.0f * a);
        t = e / (e + 2.0f);
    }
    return x < 0.0f ? -t : t;
}

void it2_sincosf(float x, float *s, float *c)
{
    /* Horner in x^2, highest term first: the same operations on every
     * target, so host and MCU agree to the bit. */
    float x2 = x * x;
    float ps = 1.0f / 39916800.0f; /* 1/11! */
    ps = ps * -x2 + 1.0f / 362880.0f;
    ps = ps * -x2 + 1.0f / 5040.0f;
    ps = ps * -x2 + 1.0f / 120.0f;
    ps = ps * -x2 + 1.0f / 6.0f;
    ps = ps * -x2 + 1.0f;
    float pc = 1.0f / 479001600.0f; /* 1/12! */
    pc = pc * -x2 + 1.0f / 3628800.0f;
    pc = pc * -x2 + 1.0f / 40320.0f;
    pc = pc * -x2 + 1.0f / 720.0f;
    pc = pc * -x2 + 1.0f / 24.0f;
    pc = pc * -x2 + 0.5f;
    pc = pc * -x2 + 1.0f;
    *s = x * ps;
    *c = pc;
}

float it2_sqrtf(float x)
{
    if (!(x >= 1.17549435e-38f && x <= 3.40282347e38f)) {
        return x;
    }
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    uint32_t half = 0x1fbd1df5u + (u >> 1); /* halves the exponent: within 4 % of the root */
    float y;
    memcpy(&y, &half, sizeof y);
    for (unsigned k = 0; k < 3u; k++) {
        y = 0.5f * (y + x / y);
    }
    return y;
}
