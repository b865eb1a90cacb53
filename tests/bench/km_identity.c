/* Bit-identity of firmware/km against a reference revision of it
 * (`make bench-km-identity KM_REF=<rev>`, docs/performance.md): the same
 * cases through both, every algorithm, and every output word compared:
 * return code, y_l and y_r as bit patterns, both switch points. The
 * reference is compiled with its public names prefixed (ref_), so both
 * link into one program. Cases: the unit tests' random generator over every
 * kind (ties, type-1, 1e-7 firings, every lo zero, mixtures) at 1 .. 24, 81,
 * 128 and 1024 rules, in random index order through a sorted order, some
 * scaled by powers of two to the ends of float's range or past it, some
 * with a NaN, n = 0 and an unknown algorithm, and the bench's presorted
 * cases. Exit 1 on the first difference, which it prints.
 * --clustered-may-differ (against a revision from before km.c summed
 * clustered consequents relative to one of them, docs/km.md): a case
 * whose sorted consequents' ends share a sign within 2^21 floats may
 * differ; ours must then be OK and within the clustered bound of the
 * exact switch scan. Such differences are counted and printed.
 *   km_identity [cases per size] [--clustered-may-differ] */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "km/km.h"
#include "km_brute.h"

int ref_km_interval(enum km_algo algo, const float *c, const float *lo,
                    const float *hi, const km_idx_t *order, size_t n,
                    struct km_result *out);

static unsigned long long k_compared, k_clustered_calls, k_clustered_differ;
static int k_clustered_may_differ;

/* km.c's km_clustered, from the sorted ends' bits. */
static int k_clustered(const struct km_brute_case *k)
{
    uint32_t u0, u1;

    if (k->n < 1) {
        return 0;
    }
    memcpy(&u0, &k->c[k->order[0]], sizeof u0);
    memcpy(&u1, &k->c[k->order[k->n - 1]], sizeof u1);
    return ((u0 ^ u1) & 0x80000000u) == 0u && u1 - u0 + 0x200000u <= 0x400000u;
}

/* docs/km.md, clustered consequents: |y - y_ref| <= max(1e-5, 4 n eps)
 * (c_max - c_min) + eps |y_ref|. */
static int k_within_cluster_bound(const struct km_brute_case *k,
                                  const struct km_result *a)
{
    double yl, yr, tol = 4.0 * (double)k->n * (double)FLT_EPSILON;
    double w = (double)k->c[k->order[k->n - 1]] - (double)k->c[k->order[0]];

    tol = tol > 1e-5 ? tol : 1e-5;
    if (km_brute_scan(k->c, k->lo, k->hi, k->n, &yl, &yr) == 0) {
        return 0;
    }
    return fabs((double)a->y_l - yl) <= tol * w + (double)FLT_EPSILON * fabs(yl) &&
           fabs((double)a->y_r - yr) <= tol * w + (double)FLT_EPSILON * fabs(yr);
}

static int k_same(const struct km_brute_case *k, enum km_algo algo)
{
    struct km_result a, b;
    int ea, eb;

    memset(&a, 0x5a, sizeof a);
    memset(&b, 0x5a, sizeof b);
    ea = km_interval(algo, k->c, k->lo, k->hi, k->order, k->n, &a);
    eb = ref_km_interval(algo, k->c, k->lo, k->hi, k->order, k->n, &b);
    k_compared++;
    k_clustered_calls += (unsigned long long)k_clustered(k);
    if ((ea != eb || memcmp(&a, &b, sizeof a) != 0) && k_clustered_may_differ &&
        k_clustered(k) && ea == IT2_OK && k_within_cluster_bound(k, &a)) {
        k_clustered_differ++;
        return 1;
    }
    if (ea != eb || memcmp(&a, &b, sizeof a) != 0) {
        printf("DIFFERENT: algo %d n %zu: ours %d [%.9g, %.9g] l %u r %u, "
               "reference %d [%.9g, %.9g] l %u r %u\n", (int)algo, k->n, ea,
               (double)a.y_l, (double)a.y_r, (unsigned)a.l, (unsigned)a.r, eb,
               (double)b.y_l, (double)b.y_r, (unsigned)b.l, (unsigned)b.r);
        return 0;
    }
    return 1;
}

static void k_scale(struct km_brute_case *k, float fc, float ff)
{
    for (size_t i = 0; i < k->n; i++) {
        k->c[i] *= fc;
        k->lo[i] *= ff;
        k->hi[i] *= ff;
    }
}

int main(int argc, char **argv)
{
    static const size_t sizes[] = { 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12,
                                    13, 14, 15, 16, 17, 20, 24, 81, 128,
                                    1024 };
    static struct km_brute_case k, t;
    long per = 20000;
    struct km_brute_rng g;

    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--clustered-may-differ") == 0) {
            k_clustered_may_differ = 1;
        } else {
            per = atol(argv[i]);
        }
    }

    km_brute_seed(&g, 20261214u);
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        size_t n = sizes[si];
        long cases = n >= 128 ? per / 20 + 1 : per;
        for (long m = 0; m < cases; m++) {
            enum km_brute_kind kind = (enum km_brute_kind)(m % 5);
            km_brute_random_case(&g, n, kind, &k);
            switch (m % 7) {
            case 1: k_scale(&k, 0x1p-60f, 1.0f); break;
            case 2: k_scale(&k, 1.0f, 0x1p-60f); break;
            case 3: k_scale(&k, 0x1p60f, 0x1p40f); break;
            case 5: k_scale(&k, 0x1p100f, 0x1p30f); break; /* overflows */
            case 6: k.hi[(size_t)m % n] = (float)NAN; break;
            case 4: /* presorted, the identity order (from a copy of the
                     * whole case: permuted in place, it is not sorted) */
                t = k;
                for (size_t i = 0; i < n; i++) {
                    k.c[i] = t.c[t.order[i]];
                    k.lo[i] = t.lo[t.order[i]];
                    k.hi[i] = t.hi[t.order[i]];
                }
                km_order_init(k.order, n);
                break;
            default: break;
            }
            for (int a = 0; a < 3; a++) {
                if (!k_same(&k, (enum km_algo)a)) {
                    return 1;
                }
            }
        }
    }
    /* Arguments out of range. */
    k.n = 0;
    for (int a = 0; a < 4; a++) {
        if (!k_same(&k, (enum km_algo)a)) {
            return 1;
        }
    }
    /* The bench's cases: presorted, c in [-1, 1), hi in [0.05, 1). */
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        size_t n = sizes[si];
        for (long m = 0; m < per / 4; m++) {
            k.n = n;
            for (size_t i = 0; i < n; i++) {
                k.c[i] = (float)(2.0 * km_brute_unit(&g) - 1.0);
                k.hi[i] = (float)(0.05 + 0.95 * km_brute_unit(&g));
                k.lo[i] = k.hi[i] * (float)km_brute_unit(&g);
            }
            km_brute_order(k.c, k.order, n);
            for (int a = 0; a < 3; a++) {
                if (!k_same(&k, (enum km_algo)a)) {
                    return 1;
                }
            }
        }
    }
    if (k_clustered_may_differ) {
        printf("km_identity: %llu calls, every word identical to the reference but "
               "%llu of the %llu on clustered consequents, each within the clustered "
               "bound of the exact scan\n", k_compared, k_clustered_differ,
               k_clustered_calls);
        return 0;
    }
    printf("km_identity: %llu calls, every word identical to the "
           "reference\n", k_compared);
    return 0;
}
