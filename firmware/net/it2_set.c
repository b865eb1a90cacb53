/* Interval type-2 Gaussian sets with uncertain centre (it2_set.h). */
#include <stddef.h>

#include "common/it2_math.h"
#include "it2_config.h"
#include "net/it2_set.h"

void it2_set_expert(int goal, unsigned j, struct it2_set *s)
{
    static const struct it2_set expert[2][IT2_EXPERT_SETS] = {
        IT2_SETS_DISTANCE,
        IT2_SETS_GOAL,
    };

    *s = expert[goal != 0][j];
}

float it2_gauss(float m, float sigma, float x)
{
    float z = (x - m) / sigma;
    return it2_expf(-0.5f * z * z);
}

float it2_gauss_deriv(float m, float sigma, float x, float *d_m,
                      float *d_sigma)
{
    float z = (x - m) / sigma;
    float n = it2_expf(-0.5f * z * z);
    float dm = n * z / sigma; /* dN/dm = N (x - m) / sigma^2 */

    if (d_m != NULL)
        *d_m = dm;
    if (d_sigma != NULL)
        *d_sigma = dm * z; /* dN/dsigma = N (x - m)^2 / sigma^3 */
    return n;
}

void it2_set_grade(const struct it2_set *s, float x, struct it2_grade *g)
{
    float mid = 0.5f * (s->m1 + s->m2);

    if (x < s->m1)
        g->hi = it2_gauss(s->m1, s->sigma, x);
    else if (x > s->m2)
        g->hi = it2_gauss(s->m2, s->sigma, x);
    else
        g->hi = 1.0f;
    /* The lower grade follows the centre farther from x. */
    g->lo = it2_gauss(x <= mid ? s->m2 : s->m1, s->sigma, x);
}

void it2_set_grade_deriv(const struct it2_set *s, float x,
                         struct it2_grade *g, struct it2_grade_deriv *d)
{
    float mid = 0.5f * (s->m1 + s->m2);
    float dm, ds;

    d->hi.m1 = d->hi.m2 = d->hi.sigma = 0.0f;
    if (x < s->m1) {
        g->hi = it2_gauss_deriv(s->m1, s->sigma, x, &d->hi.m1, &d->hi.sigma);
    } else if (x > s->m2) {
        g->hi = it2_gauss_deriv(s->m2, s->sigma, x, &d->hi.m2, &d->hi.sigma);
    } else {
        g->hi = 1.0f;
    }

    if (x <= mid) {
        g->lo = it2_gauss_deriv(s->m2, s->sigma, x, &dm, &ds);
        d->lo.m1 = 0.0f;
        d->lo.m2 = dm;
    } else {
        g->lo = it2_gauss_deriv(s->m1, s->sigma, x, &dm, &ds);
        d->lo.m1 = dm;
        d->lo.m2 = 0.0f;
    }
    d->lo.sigma = ds;
}

void it2_set_constrain(struct it2_set *s, float sigma_min)
{
    if (s->m1 > s->m2) {
        /* Halves first: the mean of two finite floats stays finite. */
        float mean = 0.5f * s->m1 + 0.5f * s->m2;
        s->m1 = mean;
        s->m2 = mean;
    }
    if (!(s->sigma >= sigma_min))
        s->sigma = sigma_min;
}
