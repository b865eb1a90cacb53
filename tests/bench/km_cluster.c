/* Error of km_interval on clustered consequents, the working tree's and a
 * reference revision's side by side (`make bench-km-cluster KM_REF=<rev>`,
 * docs/km.md "Clustered consequents"): n rules with consequents drawn
 * uniformly in centre +- spread and the unit tests' random firings, against
 * the exact switch scan in double; per algorithm, the worst |y - y_ref| of
 * either end and that error as a fraction of the interval's width.
 *   km_cluster [centre spread n cases]   (default 5 3e-4 1024 20) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "km/km.h"
#include "km_brute.h"

int ref_km_interval(enum km_algo algo, const float *c, const float *lo,
                    const float *hi, const km_idx_t *order, size_t n,
                    struct km_result *out);

typedef int (*km_fn)(enum km_algo, const float *, const float *, const float *,
                     const km_idx_t *, size_t, struct km_result *);

static struct km_brute_case k;

static int k_measure(km_fn f, enum km_algo algo, double centre, double spread, size_t n,
                     int cases, double *worst, double *worst_width)
{
    struct km_brute_rng g;

    *worst = 0.0;
    *worst_width = 0.0;
    km_brute_seed(&g, 99);
    for (int t = 0; t < cases; t++) {
        double yl, yr, e;
        struct km_result r;

        km_brute_random_case(&g, n, KM_BRUTE_MIXED, &k);
        for (size_t i = 0; i < n; i++) {
            k.c[i] = (float)(centre + spread * (2.0 * km_brute_unit(&g) - 1.0));
        }
        km_brute_order(k.c, k.order, n);
        if (f(algo, k.c, k.lo, k.hi, k.order, n, &r) != IT2_OK ||
            km_brute_scan(k.c, k.lo, k.hi, n, &yl, &yr) == 0) {
            return 0;
        }
        e = fmax(fabs((double)r.y_l - yl), fabs((double)r.y_r - yr));
        *worst = fmax(*worst, e);
        if (yr > yl) {
            *worst_width = fmax(*worst_width, e / (yr - yl));
        }
    }
    return 1;
}

int main(int argc, char **argv)
{
    static const char *const names[] = { "KM", "EKM", "EIASC" };
    double centre = argc > 1 ? atof(argv[1]) : 5.0;
    double spread = argc > 2 ? atof(argv[2]) : 3e-4;
    size_t n = argc > 3 ? (size_t)atol(argv[3]) : 1024;
    int cases = argc > 4 ? atoi(argv[4]) : 20;

    if (n < 1 || n > KM_MAX_RULES || cases < 1) {
        fprintf(stderr, "km_cluster: n in 1..%d, cases >= 1\n", KM_MAX_RULES);
        return 2;
    }
    printf("%zu rules at %g +- %g, %d cases: worst |y - y_ref|, and of the width\n", n,
           centre, spread, cases);
    for (int a = 0; a < 3; a++) {
        double e0, w0, e1, w1;
        if (!k_measure(km_interval, (enum km_algo)a, centre, spread, n, cases, &e0, &w0) ||
            !k_measure(ref_km_interval, (enum km_algo)a, centre, spread, n, cases, &e1, &w1)) {
            printf("%-5s: a call failed\n", names[a]);
            return 1;
        }
        printf("%-5s  tree %.3g (%.3g %%)   reference %.3g (%.3g %%)\n", names[a], e0,
               100.0 * w0, e1, 100.0 * w1);
    }
    return 0;
}
