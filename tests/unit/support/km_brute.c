/* References for the type-reduction tests (km_brute.h). */
#include "support/km_brute.h"

#include <math.h>
#include <stdlib.h>

size_t km_brute_vertices(const float *c, const float *lo, const float *hi,
                         size_t n, double *yl, double *yr)
{
    double mn = INFINITY, mx = -INFINITY;
    size_t used = 0;

    if (n > KM_BRUTE_MAX_N) {
        return 0;
    }
    for (uint32_t mask = 0; mask < (1u << n); mask++) {
        double a = 0.0, b = 0.0;
        for (size_t i = 0; i < n; i++) {
            double f = (mask >> i) & 1u ? (double)hi[i] : (double)lo[i];
            a += f * (double)c[i];
            b += f;
        }
        if (b == 0.0) {
            continue;
        }
        used++;
        if (a / b < mn) {
            mn = a / b;
        }
        if (a / b > mx) {
            mx = a / b;
        }
    }
    if (used > 0) {
        *yl = mn;
        *yr = mx;
    }
    return used;
}

static const float *km_brute_sort_key;

static int km_brute_cmp(const void *pa, const void *pb)
{
    km_idx_t a = *(const km_idx_t *)pa, b = *(const km_idx_t *)pb;
    float ca = km_brute_sort_key[a], cb = km_brute_sort_key[b];

    if (ca != cb) {
        return ca < cb ? -1 : 1;
    }
    return a < b ? -1 : a > b;
}

void km_brute_order(const float *c, km_idx_t *order, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        order[i] = (km_idx_t)i;
    }
    km_brute_sort_key = c;
    qsort(order, n, sizeof order[0], km_brute_cmp);
}

/* first_hi: 1 if the first s rules take hi (left end), 0 if they take lo. */
static double km_brute_at(const float *c, const float *lo, const float *hi,
                          const km_idx_t *order, size_t n, size_t s,
                          int first_hi)
{
    double a = 0.0, b = 0.0;

    for (size_t p = 0; p < n; p++) {
        size_t i = order[p];
        int take_hi = (p < s) == (first_hi != 0);
        double f = take_hi ? (double)hi[i] : (double)lo[i];
        a += f * (double)c[i];
        b += f;
    }
    return b == 0.0 ? NAN : a / b;
}

double km_brute_left_at(const float *c, const float *lo, const float *hi,
                        const km_idx_t *order, size_t n, size_t l)
{
    return km_brute_at(c, lo, hi, order, n, l, 1);
}

double km_brute_right_at(const float *c, const float *lo, const float *hi,
                         const km_idx_t *order, size_t n, size_t r)
{
    return km_brute_at(c, lo, hi, order, n, r, 0);
}

size_t km_brute_scan(const float *c, const float *lo, const float *hi,
                     size_t n, double *yl, double *yr)
{
    km_idx_t *order = malloc(n * sizeof *order + 1);
    double mn = INFINITY, mx = -INFINITY;
    size_t used = 0;

    km_brute_order(c, order, n);
    for (size_t s = 0; s <= n; s++) {
        double l = km_brute_left_at(c, lo, hi, order, n, s);
        double r = km_brute_right_at(c, lo, hi, order, n, s);
        if (!isnan(l)) {
            used++;
            mn = l < mn ? l : mn;
        }
        if (!isnan(r)) {
            mx = r > mx ? r : mx;
        }
    }
    free(order);
    if (used > 0) {
        *yl = mn;
        *yr = mx;
    }
    return used;
}

double km_brute_err(double y, double ref, const float *c, size_t n)
{
    double scale = fabs(ref);

    for (size_t i = 0; i < n; i++) {
        if (fabs((double)c[i]) > scale) {
            scale = fabs((double)c[i]);
        }
    }
    if (scale == 0.0) {
        return y == ref ? 0.0 : INFINITY;
    }
    return fabs(y - ref) / scale;
}

void km_brute_seed(struct km_brute_rng *g, uint64_t seed)
{
    g->s = seed;
}

uint64_t km_brute_next(struct km_brute_rng *g)
{
    uint64_t z = (g->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double km_brute_unit(struct km_brute_rng *g)
{
    return (double)(km_brute_next(g) >> 11) * 0x1.0p-53;
}

size_t km_brute_below(struct km_brute_rng *g, size_t n)
{
    return (size_t)(km_brute_unit(g) * (double)n);
}

static float km_brute_consequent(struct km_brute_rng *g, double scale,
                                 int ties)
{
    if (ties) {
        return (float)(scale * (double)((int)km_brute_below(g, 3) - 1));
    }
    return (float)(scale * (2.0 * km_brute_unit(g) - 1.0));
}

/* One firing interval; mode picks zero, tiny, type-1, lo zero or general. */
static void km_brute_firing(struct km_brute_rng *g, size_t mode, float *lo,
                            float *hi)
{
    double h = km_brute_unit(g);

    switch (mode) {
    case 0: /* never fires */
        *lo = 0.0f;
        *hi = 0.0f;
        return;
    case 1: /* 1e-7 */
        h = 1e-7 * (0.5 + km_brute_unit(g));
        break;
    case 2: /* type-1 */
        *lo = *hi = (float)h;
        return;
    case 3:
        *lo = 0.0f;
        *hi = (float)h;
        return;
    default:
        break;
    }
    *hi = (float)h;
    *lo = (float)(h * km_brute_unit(g));
}

void km_brute_random_case(struct km_brute_rng *g, size_t n,
                          enum km_brute_kind kind, struct km_brute_case *k)
{
    /* consequents over 1e-2 .. 1e2, so the error scale matters */
    double scale = pow(10.0, 4.0 * km_brute_unit(g) - 2.0);
    int ties = kind == KM_BRUTE_TIES || km_brute_below(g, 4) == 0;
    int fired = 0;

    k->n = n;
    for (size_t i = 0; i < n; i++) {
        size_t mode;
        k->c[i] = km_brute_consequent(g, scale, ties && km_brute_below(g, 4));
        switch (kind) {
        case KM_BRUTE_TYPE1: mode = 2; break;
        case KM_BRUTE_TINY: mode = 1; break;
        case KM_BRUTE_LO_ZERO: mode = km_brute_below(g, 5) ? 3 : 0; break;
        default: mode = km_brute_below(g, 8); break;
        }
        km_brute_firing(g, mode, &k->lo[i], &k->hi[i]);
        fired |= k->hi[i] > 0.0f;
    }
    if (!fired) {
        size_t i = km_brute_below(g, n);
        k->hi[i] = (float)(0.5 + 0.5 * km_brute_unit(g));
        k->lo[i] = kind == KM_BRUTE_LO_ZERO ? 0.0f : k->hi[i] * 0.5f;
        if (kind == KM_BRUTE_TYPE1) {
            k->lo[i] = k->hi[i];
        }
    }
    km_brute_order(k->c, k->order, n);
}
