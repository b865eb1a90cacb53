/* libFuzzer target: type reduction (firmware/km) on any rule count
 * 1..KM_MAX_RULES and any floats, against the brute-force references of
 * tests/unit/support/km_brute.c.
 *
 * Input: byte 0 flags (bits 0-1 the algorithm, 3 = an unknown one; bits
 * 2-3 how floats are read; bit 4 firings as given, not made 0 <= lo <= hi;
 * bits 5-7 the permutation km_sort starts from), bytes 1-2 the rule count
 * (0 and KM_MAX_RULES + 1 test the refusal), then c, lo, hi per rule,
 * 4 bytes each. The count is cut to what the input holds.
 *
 * Properties (docs/km.md, km.h):
 *   - km_sort leaves a permutation with c ascending through it;
 *   - km_interval returns only its documented codes, and *out is untouched
 *     on any error; INVAL for n or algo out of range; RANGE whenever an
 *     input is NaN or infinite; NOFIRE exactly when every hi is zero (inputs
 *     in the contract 0 <= lo <= hi, finite); RANGE for such inputs only
 *     when the sums may overflow; NOCONV only where n + 2 > KM_MAX_ITER
 *     (a step of KM or EKM that does not stop moves the switch point);
 *   - accepted: y_l <= y_r, both finite, switch points 0..n; and where
 *     every nonzero |c|, lo, hi lies in [2^-58, 2^58] (no product or sum
 *     leaves float's normal range) both ends agree with brute force over
 *     every vertex (n <= 8) or the exact switch scan (n > 8; by prefix
 *     sums past 24 rules) within docs/km.md's 1e-5 max(|y|, max |c|)
 *     (4 n FLT_EPSILON past 21 rules), and so do the vertices the
 *     returned switch points name. */
#include <float.h>
#include <math.h>

#include "fuzz.h"
#include "km/km.h"
#include "support/km_brute.h"

/* docs/km.md's accuracy, 1e-5 of max(|y|, max |c|), is what the random
 * tests measure; the rounding of float sums over n rules grows with n, so
 * past 21 rules the bound is km.c's own 4 n FLT_EPSILON (seen: KM and EKM
 * 1.43e-5 at n = 300, tests/fuzz/km/findings/). */
#define KM_TOL 1e-5
#define KM_TOL_N(n) (4.0 * (double)(n) * (double)FLT_EPSILON > KM_TOL ? \
                     4.0 * (double)(n) * (double)FLT_EPSILON : KM_TOL)
#ifndef SCAN_MAX
#define SCAN_MAX 24 /* km_brute_scan up to this n, prefix sums past it */
#endif
#define SCALE_EXP 58 /* well-scaled magnitudes: [2^-58, 2^58] */

static float c[KM_MAX_RULES + 1], lo[KM_MAX_RULES + 1], hi[KM_MAX_RULES + 1];
static km_idx_t order[KM_MAX_RULES + 1];

/* A float in mode m: 0 raw bits; 1 sign and mantissa kept, the exponent
 * folded into [-58, 58] (exponent field 0 gives 0); 2 a multiple of 1/256
 * in [-128, 128); 3 one of seven values -1.5 .. 1.5 (ties). */
static float read_float(struct fuzz_in *in, unsigned m)
{
    uint32_t u = fuzz_u32(in);
    float f;

    switch (m) {
    case 0:
        memcpy(&f, &u, sizeof f);
        return f;
    case 1: {
        uint32_t e = (u >> 23) & 0xffu;
        if (e == 0u) {
            return (u >> 31) ? -0.0f : 0.0f;
        }
        /* unbiased e - 127 kept when in [-58, 58], else folded into it */
        e = (e + 2u * (2u * SCALE_EXP + 1u) - (127u - SCALE_EXP)) % (2u * SCALE_EXP + 1u) +
            (127u - SCALE_EXP);
        u = (u & 0x807fffffu) | (e << 23);
        memcpy(&f, &u, sizeof f);
        return f;
    }
    case 2:
        return (float)(int16_t)(u & 0xffffu) / 256.0f;
    default:
        return 0.5f * (float)((int)(u % 7u) - 3);
    }
}

static int well_scaled(float x)
{
    float a = fabsf(x);
    return a == 0.0f || (a >= ldexpf(1.0f, -SCALE_EXP) && a <= ldexpf(1.0f, SCALE_EXP));
}

static int is_doc_error(int err)
{
    return err == IT2_E_INVAL || err == IT2_E_RANGE || err == IT2_E_NOFIRE ||
           err == IT2_E_NOCONV;
}

/* km_brute_scan's n + 1 switch configurations per end in O(n): the sums
 * of each from a prefix and a suffix sum in double over km_brute_order's
 * order, each summed on its own (a difference of two prefix sums would
 * lose the small terms next to a large one). The O(n^2) scan would take
 * most of the run time at hundreds of rules. */
static size_t scan_prefix(size_t n, double *yl, double *yr)
{
    static km_idx_t ord[KM_MAX_RULES];
    /* p*: over positions < k; s*: over positions >= k */
    static double phc[KM_MAX_RULES + 1], ph[KM_MAX_RULES + 1];
    static double plc[KM_MAX_RULES + 1], pl[KM_MAX_RULES + 1];
    static double shc[KM_MAX_RULES + 1], sh[KM_MAX_RULES + 1];
    static double slc[KM_MAX_RULES + 1], sl[KM_MAX_RULES + 1];
    double mn = INFINITY, mx = -INFINITY;
    size_t used = 0;

    km_brute_order(c, ord, n);
    phc[0] = ph[0] = plc[0] = pl[0] = 0.0;
    for (size_t p = 0; p < n; p++) {
        size_t i = ord[p];
        phc[p + 1] = phc[p] + (double)hi[i] * (double)c[i];
        ph[p + 1] = ph[p] + (double)hi[i];
        plc[p + 1] = plc[p] + (double)lo[i] * (double)c[i];
        pl[p + 1] = pl[p] + (double)lo[i];
    }
    shc[n] = sh[n] = slc[n] = sl[n] = 0.0;
    for (size_t p = n; p-- > 0;) {
        size_t i = ord[p];
        shc[p] = shc[p + 1] + (double)hi[i] * (double)c[i];
        sh[p] = sh[p + 1] + (double)hi[i];
        slc[p] = slc[p + 1] + (double)lo[i] * (double)c[i];
        sl[p] = sl[p + 1] + (double)lo[i];
    }
    for (size_t k = 0; k <= n; k++) {
        /* left: the first k take hi; right: the first k take lo */
        double al = phc[k] + slc[k], bl = ph[k] + sl[k];
        double ar = plc[k] + shc[k], br = pl[k] + sh[k];
        if (bl > 0.0) {
            used++;
            mn = al / bl < mn ? al / bl : mn;
        }
        if (br > 0.0) {
            mx = ar / br > mx ? ar / br : mx;
        }
    }
    if (used > 0) {
        *yl = mn;
        *yr = mx;
    }
    return used;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct fuzz_in in = { data, size };
    uint8_t flags = fuzz_u8(&in);
    unsigned algo = flags & 3u;
    unsigned fmode = (flags >> 2) & 3u;
    int raw_firing = fmode == 0 && (flags & 0x10u);
    unsigned start = flags >> 5;
    size_t n = fuzz_u16(&in) % (KM_MAX_RULES + 2u);
    size_t fit = in.n / 12u;
    struct km_result res, sentinel;
    int finite = 1, contract = 1, scaled = 1, fired = 0;
    double max_c = 0.0, sum_hc = 0.0, sum_h = 0.0;
    int err;

    if (n >= 1 && n <= KM_MAX_RULES && n > fit) {
        n = fit;
        if (n == 0) {
            return 0;
        }
    }
    size_t m = n <= KM_MAX_RULES ? n : 0; /* rules read */
    for (size_t i = 0; i < m; i++) {
        c[i] = read_float(&in, fmode);
        lo[i] = read_float(&in, fmode);
        hi[i] = read_float(&in, fmode);
        if (!raw_firing && fuzz_finite(lo[i]) && fuzz_finite(hi[i])) {
            float a = fabsf(lo[i]), b = fabsf(hi[i]);
            lo[i] = a < b ? a : b;
            hi[i] = a < b ? b : a;
        }
        finite &= fuzz_finite(c[i]) && fuzz_finite(lo[i]) && fuzz_finite(hi[i]);
        contract &= lo[i] >= 0.0f && lo[i] <= hi[i];
        scaled &= well_scaled(c[i]) && well_scaled(lo[i]) && well_scaled(hi[i]);
        fired |= hi[i] > 0.0f;
    }
    contract &= finite;

    /* The order the firmware keeps is repaired by km_sort from wherever it
     * was: start from the identity, reversed, or rotated. */
    for (size_t i = 0; i < m; i++) {
        size_t j = start == 0 ? i : start == 1 ? m - 1 - i : (i + start * 37u) % m;
        order[i] = (km_idx_t)j;
    }
    km_sort(c, order, m);
    {
        static uint8_t seen[KM_MAX_RULES + 1];
        memset(seen, 0, m);
        for (size_t p = 0; p < m; p++) {
            FUZZ_CHECK(order[p] < m && !seen[order[p]], "not a permutation at %zu", p);
            seen[order[p]] = 1;
            if (finite && p > 0) {
                FUZZ_CHECK(c[order[p - 1]] <= c[order[p]], "km_sort: not ascending at %zu", p);
            }
        }
    }

    memset(&sentinel, 0xA5, sizeof sentinel);
    res = sentinel;
    err = km_interval((enum km_algo)algo, c, lo, hi, order, n, &res);

    FUZZ_CHECK(err == IT2_OK || is_doc_error(err), "undocumented result %d", err);
    if (err != IT2_OK) {
        FUZZ_CHECK(memcmp(&res, &sentinel, sizeof res) == 0, "*out written on error %d", err);
    }
    if (algo == 3u || n == 0 || n > KM_MAX_RULES) {
        FUZZ_CHECK(err == IT2_E_INVAL, "n %zu algo %u: %d, not INVAL", n, algo, err);
        return 0;
    }
    if (!finite) {
        FUZZ_CHECK(err == IT2_E_RANGE, "non-finite input: %d, not RANGE", err);
        return 0;
    }
    if (!contract) {
        /* Outside the contract: any documented code; an answer is ordered. */
        if (err == IT2_OK) {
            FUZZ_CHECK(res.l <= n && res.r <= n, "switch points %u %u of %zu",
                       (unsigned)res.l, (unsigned)res.r, n);
        }
        return 0;
    }

    for (size_t i = 0; i < n; i++) {
        max_c = fabs((double)c[i]) > max_c ? fabs((double)c[i]) : max_c;
        sum_hc += (double)hi[i] * fabs((double)c[i]);
        sum_h += (double)hi[i];
    }
    /* Every KM or EKM step that does not stop moves the switch point, one
     * way after the first (docs/km.md): at most n + 2 steps per end, so
     * NOCONV means a broken invariant unless a build lowers KM_MAX_ITER
     * (seen before the bound was KM_MAX_RULES + 2: n = 230 took 129 to 256
     * steps; tests/fuzz/km/crashes-fixed/). */
    FUZZ_CHECK(err != IT2_E_NOCONV || n + 2 > KM_MAX_ITER,
               "KM_MAX_ITER hit with n %zu < KM_MAX_ITER (algo %u)", n, algo);
    FUZZ_CHECK((err == IT2_E_NOFIRE) == !fired, "NOFIRE %d with a rule fired %d", err, fired);
    if (err == IT2_E_RANGE) {
        double lim = (double)FLT_MAX / 8.0;
        FUZZ_CHECK(max_c > lim || sum_hc > lim || sum_h > lim,
                   "RANGE without overflow: max|c| %g, sum hi|c| %g, sum hi %g",
                   max_c, sum_hc, sum_h);
        return 0;
    }
    if (err != IT2_OK) {
        return 0;
    }
    FUZZ_CHECK(fuzz_finite(res.y_l) && fuzz_finite(res.y_r), "y %g %g not finite",
               (double)res.y_l, (double)res.y_r);
    FUZZ_CHECK(res.y_l <= res.y_r, "y_l %.9g > y_r %.9g", (double)res.y_l, (double)res.y_r);
    FUZZ_CHECK(res.l <= n && res.r <= n, "switch points %u %u of %zu", (unsigned)res.l,
               (unsigned)res.r, n);
    if (!scaled) {
        return 0;
    }

    double yl, yr;
    size_t used = n <= 8    ? km_brute_vertices(c, lo, hi, n, &yl, &yr)
                  : n <= SCAN_MAX ? km_brute_scan(c, lo, hi, n, &yl, &yr)
                            : scan_prefix(n, &yl, &yr);
    FUZZ_CHECK(used > 0, "brute force found no fired vertex");
    double el = km_brute_err((double)res.y_l, yl, c, n);
    double er = km_brute_err((double)res.y_r, yr, c, n);
    FUZZ_CHECK(el <= KM_TOL_N(n) && er <= KM_TOL_N(n),
               "algo %u n %zu: y_l %.9g (ref %.9g, err %.3g), y_r %.9g (ref %.9g, err %.3g)",
               algo, n, (double)res.y_l, yl, el, (double)res.y_r, yr, er);
    double vl = km_brute_left_at(c, lo, hi, order, n, res.l);
    double vr = km_brute_right_at(c, lo, hi, order, n, res.r);
    FUZZ_CHECK(!isnan(vl) && km_brute_err(vl, yl, c, n) <= KM_TOL_N(n),
               "algo %u n %zu: switch point l=%u names a vertex at %.9g, y_l %.9g", algo, n,
               (unsigned)res.l, vl, yl);
    FUZZ_CHECK(!isnan(vr) && km_brute_err(vr, yr, c, n) <= KM_TOL_N(n),
               "algo %u n %zu: switch point r=%u names a vertex at %.9g, y_r %.9g", algo, n,
               (unsigned)res.r, vr, yr);
    return 0;
}

/* Seeds: random cases of km_brute_random_case (each kind, 1 to 81 and 300
 * rules, each algorithm), in the well-scaled reading (mode 1 keeps a
 * float whose exponent is in range as it is), and the tricky case of
 * docs/km.md (a decision within an ulp on the wrong vertex). */
static size_t km_seed(uint8_t *buf, unsigned flags, const float *sc, const float *sl,
                      const float *sh, size_t n)
{
    size_t p = 0;
    buf[p++] = (uint8_t)flags;
    buf[p++] = (uint8_t)n;
    buf[p++] = (uint8_t)(n >> 8);
    for (size_t i = 0; i < n; i++) {
        const float *v[3] = { &sc[i], &sl[i], &sh[i] };
        for (int k = 0; k < 3; k++) {
            memcpy(buf + p, v[k], 4);
            p += 4;
        }
    }
    return p;
}

int LLVMFuzzerInitialize(int *argc, char ***argv);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *dir = getenv("FUZZ_WRITE_SEEDS");
    static struct km_brute_case k;
    static uint8_t buf[3 + 12 * KM_MAX_RULES];
    static const size_t sizes[] = { 1, 2, 3, 5, 8, 12, 81, 300 };
    struct km_brute_rng g;
    char name[64];
    int count = 0;

    (void)argc;
    (void)argv;
    if (dir == NULL) {
        return 0;
    }
    km_brute_seed(&g, 20260101u);
    for (unsigned kind = 0; kind <= KM_BRUTE_LO_ZERO; kind++) {
        for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
            unsigned algo = (unsigned)(count % 3);
            km_brute_random_case(&g, sizes[s], (enum km_brute_kind)kind, &k);
            snprintf(name, sizeof name, "case-kind%u-n%zu-algo%u", kind, sizes[s], algo);
            fuzz_write_seed(dir, name, buf, km_seed(buf, algo | 4u, k.c, k.lo, k.hi, sizes[s]));
            count++;
        }
    }
    {
        const float tc[3] = { 0.0f, 3.5367043f, 10.371437f };
        const float tl[3] = { 5.3e-8f, 0.0f, 4.1e-8f };
        const float th[3] = { 9.2e-8f, 0.675f, 1.4e-7f };
        for (unsigned algo = 0; algo < 3; algo++) {
            snprintf(name, sizeof name, "docs-km-ulp-algo%u", algo);
            fuzz_write_seed(dir, name, buf, km_seed(buf, algo | 4u, tc, tl, th, 3));
        }
        /* the same case read as raw floats, every lo zero, and a NaN */
        fuzz_write_seed(dir, "raw-ulp", buf, km_seed(buf, 0u, tc, tl, th, 3));
        const float zl[3] = { 0.0f, 0.0f, 0.0f };
        fuzz_write_seed(dir, "lo-zero", buf, km_seed(buf, 1u | 4u, tc, zl, th, 3));
        const float nc[3] = { 0.0f, NAN, 1.0f };
        fuzz_write_seed(dir, "nan", buf, km_seed(buf, 2u, nc, tl, th, 3));
        fuzz_write_seed(dir, "nofire", buf, km_seed(buf, 2u | 4u, tc, zl, zl, 3));
    }
    exit(0);
}
