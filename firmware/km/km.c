/* Interval weighted centroid: Karnik-Mendel, Enhanced KM and EIASC (km.h).
 *
 * One routine solves both ends. The left end is a minimisation over the
 * switch point k (the first k rules in ascending c take hi, the rest lo);
 * the right end of (c, lo, hi) is minus the left end of the mirrored
 * problem (-c, order read backwards), whose switch point k' is n - r.
 * Negation is exact, so both ends share one proof and one set of tests.
 *
 * Every variant keeps running sums a = sum f c and b = sum f of the
 * current vertex and moves the switch point one rule at a time, updating
 * the sums in O(1) per rule crossed. Nothing is stored per rule. See
 * docs/km.md for the theorem the stopping rules rest on and for why each
 * decision is taken on the vertex it is taken on (float conditioning).
 */
#include "km/km.h"

#include <float.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* The sums are recomputed afresh when removing a rule's firing leaves the
 * denominator below this fraction of its peak: each subtraction leaves an
 * error of an ulp of the peak, a large relative error of a denominator
 * that has collapsed (tiny firings next to big ones). At 1/8 at most 3 bits
 * are lost; in nearly every call the refresh never runs. */
#define KM_REFRESH_FRACTION 0.125f

/* Rounding operations a running sum may have been through, per rule: the
 * whole-box pass, the first walk, the walk back. A bound, not an estimate;
 * it only decides when the exact-sign test km_gap_sign is worth its O(n). */
#define KM_ERR_OPS_PER_RULE 4.0f

/* Speed (docs/performance.md): each end is one specialised copy of the
 * walks, inlined with the mirror's step and sign as constants, so the
 * sign multiplications and the view's indirections fold away; the rare
 * O(n) fallbacks stay out of line and take the view by value, so that its
 * address never escapes and its fields stay in registers. */
#if defined(__GNUC__)
#define KM_HOT static inline __attribute__((always_inline))
#define KM_COLD static __attribute__((noinline))
/* KM_SHARED: inlined into each copy of the walks, or (IT2_KM_SPECIALISED
 * 0) one copy for all, for the images' flash. */
#if IT2_KM_SPECIALISED
#define KM_SHARED KM_HOT
#else
#define KM_SHARED static __attribute__((noinline))
#endif
#else
#define KM_HOT static inline
#define KM_COLD static
#define KM_SHARED static
#endif

/* Whole-box sums, in rule index order. */
struct km_sums {
    float slc;  /* sum lo c */
    float sl;   /* sum lo */
    float shc;  /* sum hi c */
    float sh;   /* sum hi */
    float shac; /* sum hi |c|: bounds |a| of every vertex */
};

/* The rules in ascending order of sgn * c: position p is rule
 * ord[p * step]. */
struct km_view {
    const float *c;
    const float *lo;
    const float *hi;
    const km_idx_t *ord;
    ptrdiff_t step; /* +1, or -1 for the mirrored (right-end) problem */
    float sgn;      /* +1, or -1 for the mirrored problem */
    size_t n;
    float err_a;    /* bound on the rounding error of a running a */
    float err_b;    /* bound on the rounding error of a running b */
    float ref;      /* the consequents are read as c - ref (km_ref) */
};

/* A vertex of the firing box and its sums. */
struct km_state {
    size_t k;   /* the first k positions take hi, the rest lo */
    float a;    /* sum f c (c signed by sgn) */
    float b;    /* sum f */
    float peak; /* largest b since a and b were last summed afresh */
};

/* Own test rather than it2_isfinite: this file then needs no other object
 * of the firmware. Infinity and NaN are the only floats with x - x != 0. */
KM_HOT int km_finite(float x)
{
    return x - x == 0.0f;
}

/* |x| by clearing the sign bit: one AND, no branch. Differs from
 * x < 0 ? -x : x only at -0, which both of its uses (a product added to a
 * non-negative sum) turn into the same bits. */
KM_HOT float km_abs(float x)
{
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    u &= 0x7fffffffu;
    memcpy(&x, &u, sizeof x);
    return x;
}

KM_HOT size_t km_rule(const struct km_view *v, size_t p)
{
    return v->ord[(ptrdiff_t)p * v->step];
}

/* Consequent of rule i as the view sees it: shifted by ref (an exact
 * subtraction, km_ref) and signed. With ref the constant 0 of the
 * unshifted copies, c - 0 is c for every float and folds away. */
KM_HOT float km_cv(const struct km_view *v, size_t i)
{
    return v->sgn * (v->c[i] - v->ref);
}

/* a and b of the vertex with switch point k, summed afresh. */
KM_COLD void km_sums_at(struct km_view view, size_t k, float *a, float *b)
{
    const struct km_view *v = &view;
    float sa = 0.0f;
    float sb = 0.0f;

    for (size_t p = 0; p < v->n; p++) {
        size_t i = km_rule(v, p);
        float f = p < k ? v->hi[i] : v->lo[i];
        sa += km_cv(v, i) * f;
        sb += f;
    }
    *a = sa;
    *b = sb;
}

/* Sign of sum f (c - cs) over the vertex with switch point k, each term
 * formed before summing, so rules at cs (the one being decided and any
 * tied with it) add exactly nothing however large their firing. */
KM_COLD int km_gap_sign(struct km_view view, size_t k, float cs)
{
    const struct km_view *v = &view;
    float g = 0.0f;

    for (size_t p = 0; p < v->n; p++) {
        size_t i = km_rule(v, p);
        float f = p < k ? v->hi[i] : v->lo[i];
        g += f * (km_cv(v, i) - cs);
    }
    return (g > 0.0f) - (g < 0.0f);
}

/* Smallest switch point whose vertex has a nonzero denominator. Only a box
 * with every lo zero has vertices without firing: those where no rule
 * taking hi fires. */
KM_COLD size_t km_first_fired(struct km_view view)
{
    const struct km_view *v = &view;
    size_t p = 0;

    while (p + 1 < v->n && !(v->hi[km_rule(v, p)] > 0.0f)) {
        p++;
    }
    return p + 1;
}

KM_HOT size_t km_first_valid(const struct km_view *v, float sl)
{
    return sl > 0.0f ? 0 : km_first_fired(*v);
}

/* Give the rules below position k0 their upper firing. */
KM_HOT void km_walk_to(const struct km_view *v, struct km_state *s,
                       size_t k0)
{
    float a = s->a, b = s->b;

    for (size_t k = s->k; k < k0; k++) {
        size_t i = km_rule(v, k);
        float d = v->hi[i] - v->lo[i];
        a += km_cv(v, i) * d;
        b += d;
    }
    s->a = a;
    s->b = b;
    s->k = k0 > s->k ? k0 : s->k;
    if (b > s->peak) {
        s->peak = b;
    }
}

/* Give the next rules their upper firing while c_k < y. On locals: the
 * compiler must assume the input arrays may alias *s. */
KM_HOT void km_walk_up(const struct km_view *v, struct km_state *s, float y)
{
    float a = s->a, b = s->b;
    size_t k = s->k;

    while (k < v->n) {
        size_t i = km_rule(v, k);
        float ck = km_cv(v, i);
        float d;
        if (!(ck < y)) {
            break;
        }
        d = v->hi[i] - v->lo[i];
        a += ck * d;
        b += d;
        k++;
    }
    s->a = a;
    s->b = b;
    s->k = k;
    if (b > s->peak) {
        s->peak = b;
    }
}

/* Sign of c_{k-1} - y(k-1) from the vertex k-1 whose sums are a1, b1:
 * the running gap where it is clear of its rounding bound, else exact. */
KM_HOT int km_gap_lower(const struct km_view *v, size_t k1, float ck,
                        float a1, float b1)
{
    float gap = a1 - ck * b1;
    float err = v->err_a + km_abs(ck) * v->err_b;

    if (gap < -err) {
        return -1;
    }
    if (gap > err) {
        return 1;
    }
    return km_gap_sign(*v, k1, ck);
}

/* Walk k down from *s while c_{k-1} > y (KM's step), or for one rule
 * whatever y says if the step has not moved yet (the stopping test), each
 * rule moved only if giving it its lower firing lowers the centroid. That
 * is decided on the vertex where the rule takes lo: deciding on y(k), as
 * plain KM does, or on a running a - c b that still holds big firings at
 * c_{k-1}, is ill-conditioned: the centroids of the two vertices can differ
 * by the rounding times b(k) / b(k-1), without bound (docs/km.md). Returns
 * 1 if k moved. */
KM_HOT int km_walk_down(const struct km_view *v, struct km_state *s,
                        size_t kmin, float y, int moved)
{
    float a = s->a, b = s->b, peak = s->peak;
    size_t k = s->k;

    while (k > kmin) {
        size_t i = km_rule(v, k - 1);
        float ck = km_cv(v, i);
        float d = v->hi[i] - v->lo[i];
        float a1 = a - ck * d;
        float b1 = b - d;
        float peak1 = peak;

        if (!(ck > y) && moved) {
            break;
        }
        if (!(b1 >= peak * KM_REFRESH_FRACTION)) {
            km_sums_at(*v, k - 1, &a1, &b1);
            peak1 = b1;
        }
        if (km_gap_lower(v, k - 1, ck, a1, b1) >= 0) {
            break;
        }
        a = a1;
        b = b1;
        peak = peak1;
        k--;
        moved = 1;
    }
    s->a = a;
    s->b = b;
    s->peak = peak;
    s->k = k;
    return moved;
}

/* KM and EKM iterations from the vertex in *s: y = a / b, then k moves to
 * the nearest switch point consistent with y (c_{k-1} <= y <= c_k), until
 * it no longer moves. Once y comes from a vertex it can only fall
 * (docs/km.md), so after the first step k only moves down and every step
 * that does not stop lowers k: rounding cannot make it cycle. The first
 * step may also move up: KM's start, decided on the midpoint centroid
 * rather than on a vertex, may stop short by a rounding. */
KM_HOT int km_iterate(const struct km_view *v, struct km_state *s,
                      size_t kmin, float *y)
{
    for (int it = 0; it < KM_MAX_ITER; it++) {
        float yk = s->a / s->b;
        size_t k = s->k;

        if (it == 0) {
            km_walk_up(v, s, yk);
        }
        if (!km_walk_down(v, s, kmin, yk, s->k != k)) {
            *y = yk;
            return IT2_OK;
        }
    }
    return IT2_E_NOCONV;
}

/* EIASC: from all-lo, give rules their upper firing in ascending c until
 * the centroid no longer exceeds the next consequent. Each test is taken
 * on the vertex where the rule in question takes lo, and the sums only
 * grow, so no test is ill-conditioned. Bounded by n. The hot loop of the
 * default algorithm, so written out on locals. A vertex without firing
 * has no centroid to test and is crossed (only a box with every lo zero
 * has any). fired (a constant): the caller has sum lo > 0, so b > 0 from
 * the start and stays so, rounding being monotone, even where lo exceeds
 * hi by a rounding (docs/km.md, "Two copies of the walks"): the hot copy
 * need not test it per rule. */
KM_HOT void km_eiasc(const struct km_view *v, struct km_state *s, float *y,
                     int fired)
{
    const km_idx_t *q = v->ord;
    float a = s->a;
    float b = s->b;
    size_t k = 0;

    for (; k < v->n; k++, q += v->step) {
        size_t i = *q;
        float ck = km_cv(v, i);
        float d;
        if ((fired || b > 0.0f) && a <= ck * b) {
            break;
        }
        d = v->hi[i] - v->lo[i];
        a += ck * d;
        b += d;
    }
    s->k = k;
    s->a = a;
    s->b = b;
    *y = a / b;
}

/* KM and EKM on two rules, their usual flow written out: the switch point
 * goes to 1 (KM: the midpoint centroid lies between the consequents; EKM:
 * its start), the centroid there keeps it, and the stop test on the rule
 * below is clear of its rounding bound without a refresh. These are the
 * walks' operations and tests in their order, so the same bits; on any
 * other flow it returns 0, having changed nothing, and the walks run from
 * the start. At two rules the walks' loop and bookkeeping are most of the
 * call (docs/performance.md). */
KM_HOT int km_two(const struct km_view *v, enum km_algo algo, float a0,
                  float sl0, float y0, float *y)
{
    size_t i0 = km_rule(v, 0), i1 = km_rule(v, 1);
    float c0 = km_cv(v, i0), c1 = km_cv(v, i1);
    float d0, a, b, peak, yk, a1, b1, gap, err;

    if (!(sl0 > 0.0f) ||
        (algo == KM_ALGO_KM && (!(c0 < y0) || c1 < y0))) {
        return 0;
    }
    d0 = v->hi[i0] - v->lo[i0];
    a = a0 + c0 * d0;
    b = sl0 + d0;
    peak = b > sl0 ? b : sl0;
    yk = a / b;
    if (c1 < yk) {
        return 0;
    }
    a1 = a - c0 * d0;
    b1 = b - d0;
    if (!(b1 >= peak * KM_REFRESH_FRACTION)) {
        return 0;
    }
    gap = a1 - c0 * b1;
    err = v->err_a + km_abs(c0) * v->err_b;
    if (gap < -err || !(gap > err)) {
        return 0;
    }
    *y = yk;
    return 1;
}

/* Left end of the problem seen through v: *y and its switch point *k.
 * sl0, a0: the all-lo vertex's sums (a0 signed by the view); y0: KM's
 * start, the centroid of the box's midpoint firing (signed); k_ekm: EKM's
 * starting switch point. */
KM_HOT int km_side(const struct km_view *v, enum km_algo algo, float a0,
                   float sl0, float y0, size_t k_ekm, int fired, float *y,
                   size_t *k)
{
    struct km_state s = { 0, a0, sl0, sl0 };
    int err = IT2_OK;

    if (algo == KM_ALGO_EIASC || !KM_WITH_ITERATIVE) {
        km_eiasc(v, &s, y, fired);
    } else if (v->n == 2 && km_two(v, algo, a0, sl0, y0, y)) {
        s.k = 1;
    } else {
        size_t kmin = km_first_valid(v, sl0);
        if (algo == KM_ALGO_KM) {
            km_walk_up(v, &s, y0);
            km_walk_to(v, &s, kmin);
        } else {
            km_walk_to(v, &s, k_ekm > kmin ? k_ekm : kmin);
        }
        err = km_iterate(v, &s, kmin, y);
    }
    *k = s.k;
    return err;
}

/* KM and EKM start from the midpoint and bound their rounding: every
 * whole-box sum, of the consequents read as c - ref (km_ref; ref is the
 * constant 0 unless shifted, and c - 0 folds to c). Two interleaved
 * partial sums halve the add latency chain of this pass. */
KM_HOT void km_sum_all(const float *c, float ref, const float *lo,
                       const float *hi, size_t n, struct km_sums *t)
{
    float slc0 = 0.0f, sl0 = 0.0f, shc0 = 0.0f, sh0 = 0.0f, sa0 = 0.0f;
    float slc1 = 0.0f, sl1 = 0.0f, shc1 = 0.0f, sh1 = 0.0f, sa1 = 0.0f;
    size_t i = 0;

    for (; i + 1 < n; i += 2) {
        float c0 = c[i] - ref, c1 = c[i + 1] - ref;
        slc0 += lo[i] * c0;
        sl0 += lo[i];
        shc0 += hi[i] * c0;
        sh0 += hi[i];
        sa0 += hi[i] * km_abs(c0);
        slc1 += lo[i + 1] * c1;
        sl1 += lo[i + 1];
        shc1 += hi[i + 1] * c1;
        sh1 += hi[i + 1];
        sa1 += hi[i + 1] * km_abs(c1);
    }
    if (i < n) {
        float c0 = c[i] - ref;
        slc0 += lo[i] * c0;
        sl0 += lo[i];
        shc0 += hi[i] * c0;
        sh0 += hi[i];
        sa0 += hi[i] * km_abs(c0);
    }
    t->slc = slc0 + slc1;
    t->sl = sl0 + sl1;
    t->shc = shc0 + shc1;
    t->sh = sh0 + sh1;
    t->shac = sa0 + sa1;
}

/* Every sum finite, without a branch per sum: x - x is 0 for a finite x
 * and NaN otherwise, and a NaN survives the additions. */
KM_HOT int km_sums_finite(const struct km_sums *t)
{
    return (t->slc - t->slc) + (t->sl - t->sl) + (t->shc - t->shc) +
               (t->sh - t->sh) + (t->shac - t->shac) == 0.0f;
}

/* One end of the interval: the left end (mirror 0) or, as minus the left
 * end of the mirrored problem, the right end (mirror 1). y0 is KM's start
 * for the left end; the mirror's is -y0 (the walks only compare it). */
KM_HOT int km_end(enum km_algo algo, const float *c, const float *lo,
                  const float *hi, const km_idx_t *order, size_t n,
                  const struct km_sums *t, float err_a, float err_b,
                  float y0, float ref, int mirror, int fired, float *y,
                  size_t *k)
{
    struct km_view v = { c, lo, hi, order, 1, 1.0f, n, err_a, err_b, ref };
    /* EKM's starting points: n / 2.4 for the left end, n / 1.7 for the
     * right end, rounded; the mirror counts from the other end. */
    size_t k_ekm = (5u * n + 6u) / 12u;
    float a0 = t->slc;
    int err;

    if (mirror) {
        v.ord = order + (n - 1);
        v.step = -1;
        v.sgn = -1.0f;
        a0 = -t->slc;
        y0 = -y0;
        k_ekm = n - (10u * n + 8u) / 17u;
    }
    err = km_side(&v, algo, a0, t->sl, y0, k_ekm, fired, y, k);
    if (mirror) {
        *y = -*y;
        *k = n - *k;
    }
    return err;
}

/* Both ends by km_end with nothing constant: one copy of the walks, for
 * the calls off the hot path (km_shifted). */
KM_COLD int km_end_any(enum km_algo algo, const float *c, const float *lo,
                       const float *hi, const km_idx_t *order, size_t n,
                       const struct km_sums *t, float err_a, float err_b,
                       float y0, float ref, float *yl, size_t *l, float *yr,
                       size_t *r)
{
    int err = IT2_OK;

    for (int mirror = 0; mirror < 2 && err >= 0; mirror++) {
        err = km_end(algo, c, lo, hi, order, n, t, err_a, err_b, y0, ref,
                     mirror, 0, mirror ? yr : yl, mirror ? r : l);
    }
    return err;
}

/* The ends into *out, shifted back by ref. KM_SHARED: one copy for
 * the hot and the generic reduction in the images (a call per
 * reduction). */
KM_SHARED int km_finish(float yl, float yr, size_t l, size_t r, float ref,
                        struct km_result *out)
{
    /* Both ends of a (near) point interval are the same average summed in
     * two orders; keep y_l <= y_r against the last-ulp difference. Only
     * firings outside 0 <= lo <= hi put the ends far apart in this order,
     * and then yr - yl may overflow: refused, never an infinite end. */
    if (yl > yr) {
        yl = yl + 0.5f * (yr - yl);
        yr = yl;
    }
    /* Shifted back: one rounding each, monotone, so y_l <= y_r stays. Not
     * when unshifted, where y + 0 would turn a -0 end into +0. */
    if (ref != 0.0f) {
        yl += ref;
        yr += ref;
    }
    /* One test for an overflow in the walks, in the mean above or in the
     * shift: each keeps an infinity or NaN one (x + inf, inf - inf). */
    if (!km_finite(yl) || !km_finite(yr)) {
        return IT2_E_RANGE;
    }
    out->y_l = yl;
    out->y_r = yr;
    out->l = (km_idx_t)l;
    out->r = (km_idx_t)r;
    return IT2_OK;
}

/* km_interval from the whole-box sums t, past the pass that formed them,
 * of the consequents read as c - ref; ref is added back to both ends.
 * hot (a constant): both ends inlined and specialised, ref 0 and, for
 * EIASC, sum lo > 0 (km_eiasc's fired); else km_end_any. */
KM_HOT int km_reduce(enum km_algo algo, const float *c, const float *lo,
                     const float *hi, const km_idx_t *order, size_t n,
                     const struct km_sums *t, float ref, int hot,
                     struct km_result *out)
{
    float yl, yr, tol, err_a, err_b, y0;
    size_t l, r;
    int err;

    /* A NaN or infinity anywhere reaches a sum (0 * inf is NaN); an
     * overflow in the walks reaches y, checked below. */
    if (!km_sums_finite(t)) {
        return IT2_E_RANGE;
    }
    if (!(t->sh > 0.0f)) {
        return IT2_E_NOFIRE;
    }
    /* Shared by both ends: the rounding bounds of the running sums (the
     * mirror's sums have the same magnitudes) and KM's start. */
    tol = KM_ERR_OPS_PER_RULE * (float)n * FLT_EPSILON;
    err_a = tol * t->shac;
    err_b = tol * t->sh;
    y0 = algo == KM_ALGO_KM ? (t->slc + t->shc) / (t->sl + t->sh) : 0.0f;
    if (hot) {
        err = km_end(algo, c, lo, hi, order, n, t, err_a, err_b, y0, 0.0f, 0,
                     1, &yl, &l);
        if (err < 0) {
            return err;
        }
        err = km_end(algo, c, lo, hi, order, n, t, err_a, err_b, y0, 0.0f, 1,
                     1, &yr, &r);
    } else {
        err = km_end_any(algo, c, lo, hi, order, n, t, err_a, err_b, y0, ref,
                         &yl, &l, &yr, &r);
    }
    if (err < 0) {
        return err;
    }
    return km_finish(yl, yr, l, r, ref, out);
}

/* The algorithms built run from this one to EIASC: all three, or EIASC
 * alone (KM_WITH_ITERATIVE 0). */
#define KM_FIRST_ALGO ((unsigned)(KM_WITH_ITERATIVE ? KM_ALGO_KM : KM_ALGO_EIASC))

/* One branch for every argument check: | rather than ||. */
KM_HOT int km_args_bad(enum km_algo algo, const float *c, const float *lo,
                       const float *hi, const km_idx_t *order, size_t n,
                       const struct km_result *out)
{
    return (c == NULL) | (lo == NULL) | (hi == NULL) | (order == NULL) |
           (out == NULL) | (n - 1u >= KM_MAX_RULES) |
           ((unsigned)algo - KM_FIRST_ALGO > (unsigned)KM_ALGO_EIASC - KM_FIRST_ALGO);
}

/* Clustered consequents are summed relative to a reference c_ref of
 * theirs, when both ends of the sorted consequents have one sign and lie
 * within this many floats of each other (the distance of their bit
 * patterns): then max |c| <= 1.29 min |c|, and c - c_ref keeps the terms
 * of the sums at the size of the spread. Otherwise the spread is at least
 * 0.133 min |c| (or the signs differ, and max |c| <= the spread), so
 * unshifted terms are within 8.6 spreads: docs/km.md, "Clustered
 * consequents". */
#define KM_SHIFT_ULPS 0x200000u

/* km_clustered: c[order[0]] and c[order[n - 1]] share a sign and are
 * within KM_SHIFT_ULPS floats; km_ref: the reference c_ref then,
 * c[order[n / 2]] (a middle one), else 0 for none. Then every c_i and c_ref are multiples of the
 * float spacing u at the smaller end, at most 2^22 u apart (the range
 * spans at most two binades), so c_i - c_ref is a float: the subtraction
 * is exact, and the shifted problem is an ordinary one with the same order
 * and ties, to which every decision and bound applies unchanged. The
 * result moves exactly with c, so only the final y + c_ref rounds. Read
 * from the bits (two loads, integer tests), since every call pays it. A
 * NaN or infinity may pass: it reaches a sum, RANGE as unshifted. */
KM_HOT int km_clustered(const float *c, const km_idx_t *order, size_t n)
{
    uint32_t u0, u1;

    memcpy(&u0, &c[order[0]], sizeof u0);
    memcpy(&u1, &c[order[n - 1]], sizeof u1);
    /* Sign-magnitude bits: same sign, and |u1 - u0| <= KM_SHIFT_ULPS as
     * one unsigned comparison (the difference wraps for negatives). */
    return ((u0 ^ u1) & 0x80000000u) == 0u &&
           u1 - u0 + KM_SHIFT_ULPS <= 2u * KM_SHIFT_ULPS;
}

KM_HOT float km_ref(const float *c, const km_idx_t *order, size_t n)
{
    /* One rule is not shifted: its centroid is c within a rounding either
     * way, and unshifted KM keeps the switch point of that tie (0 or 1)
     * that the golden vectors hold. */
    return n > 1 && km_clustered(c, order, n) ? c[order[n / 2]] : 0.0f;
}

/* sum lo (c - ref) of one row, in km_firing_dots' order and association
 * (even and odd rules apart, the last of an odd n with the even ones, the
 * two added last). ref is 0 but on the shifted path (km_shifted), and
 * c - 0 is c. Out of line, one copy: none of its callers is the
 * network's hot path (km_firing_dots runs it past five rows only). */
KM_COLD void km_dots_row(const float *c, float ref, const float *lo, size_t n,
                        float *slc)
{
    float even = 0.0f, odd = 0.0f;
    size_t i = 0;

    for (; i + 1 < n; i += 2) {
        even += lo[i] * (c[i] - ref);
        odd += lo[i + 1] * (c[i + 1] - ref);
    }
    if (i < n) {
        even += lo[i] * (c[i] - ref);
    }
    *slc = even + odd;
}

/* Any algorithm, ref = km_ref (0 for none): the whole-box sums and
 * the walks of c - ref, the result shifted back. One out-of-line copy,
 * generic in everything: clustered consequents, EIASC on a box with
 * every lo zero, and with IT2_KM_SPECIALISED 0 km_interval's EIASC (the
 * flash of the images, which have one such call per learning step, on
 * the training path). With ref
 * 0 it gives the hot path's bits: c - 0 is c, and b > 0 is tested where
 * the hot copy knows it. EIASC takes its firing sums from f
 * (km_firing_sums' bits, whichever entry point). */
KM_COLD int km_shifted(enum km_algo algo, const float *c, const float *lo,
                       const float *hi, const km_idx_t *order, size_t n,
                       const struct km_firing *f, struct km_result *out)
{
    struct km_sums t;
    float ref = km_ref(c, order, n);

    if (algo == KM_ALGO_EIASC || !KM_WITH_ITERATIVE) {
        km_dots_row(c, ref, lo, n, &t.slc);
        t.sl = f->sl;
        t.sh = f->sh;
        t.shc = 0.0f;
        t.shac = 0.0f;
    } else {
        km_sum_all(c, ref, lo, hi, n, &t);
    }
    return km_reduce(algo, c, lo, hi, order, n, &t, ref, 0, out);
}

/* KM and EKM past the argument checks: the sums, then the walks. */
KM_HOT int km_iterative_on(enum km_algo algo, const float *c, const float *lo,
                           const float *hi, const km_idx_t *order, size_t n,
                           struct km_result *out)
{
    struct km_sums t;

    if (km_ref(c, order, n) != 0.0f) {
        /* KM and EKM form all their sums; the firing's go unread. */
        struct km_firing unread = { 0.0f, 0.0f };
        return km_shifted(algo, c, lo, hi, order, n, &unread, out);
    }
    km_sum_all(c, 0.0f, lo, hi, n, &t);
    return km_reduce(algo, c, lo, hi, order, n, &t, 0.0f, 1, out);
}

/* KM and EKM (and an unknown algo: INVAL), which take no firing sums.
 * IT2_KM_SPECIALISED: a copy of the walks for each, its algo a constant,
 * so that the tests of algo fold away (and EKM forms no KM start). */
static int km_iterative(enum km_algo algo, const float *c, const float *lo,
                        const float *hi, const km_idx_t *order, size_t n,
                        struct km_result *out)
{
    if (!KM_WITH_ITERATIVE || algo == KM_ALGO_EIASC ||
        km_args_bad(algo, c, lo, hi, order, n, out)) {
        return IT2_E_INVAL;
    }
    if (IT2_KM_SPECIALISED && algo == KM_ALGO_KM) {
        return km_iterative_on(KM_ALGO_KM, c, lo, hi, order, n, out);
    }
    if (IT2_KM_SPECIALISED) {
        return km_iterative_on(KM_ALGO_EKM, c, lo, hi, order, n, out);
    }
    return km_iterative_on(algo, c, lo, hi, order, n, out);
}

/* EIASC: km_firing_sums, then km_interval_fired, its specialised walks;
 * or (IT2_KM_SPECIALISED 0) km_shifted with ref 0 unless clustered: the
 * same bits, and no copy of the walks of its own (the images' flash). */
int km_interval(enum km_algo algo, const float *c, const float *lo,
                const float *hi, const km_idx_t *order, size_t n,
                struct km_result *out)
{
    struct km_firing f;

    if (algo != KM_ALGO_EIASC) {
        return km_iterative(algo, c, lo, hi, order, n, out);
    }
    if (km_args_bad(algo, c, lo, hi, order, n, out)) {
        return IT2_E_INVAL;
    }
    km_firing_sums(lo, hi, n, &f);
    if (IT2_KM_SPECIALISED) {
        return km_interval_fired(algo, c, lo, hi, order, n, &f, out);
    }
    return km_shifted(algo, c, lo, hi, order, n, &f, out);
}

/* Sums of lo and of hi, even and odd rules apart (the last of an odd n
 * with the even ones), the two added last: the association of
 * km_dots_row, so that EIASC's whole-box sums are those of one pass. */
void km_firing_sums(const float *lo, const float *hi, size_t n,
                    struct km_firing *f)
{
    float sl0 = 0.0f, sh0 = 0.0f, sl1 = 0.0f, sh1 = 0.0f;
    size_t i = 0;

    for (; i + 1 < n; i += 2) {
        sl0 += lo[i];
        sh0 += hi[i];
        sl1 += lo[i + 1];
        sh1 += hi[i + 1];
    }
    if (i < n) {
        sl0 += lo[i];
        sh0 += hi[i];
    }
    f->sl = sl0 + sl1;
    f->sh = sh0 + sh1;
}

/* Rows at once in km_firing_dots (km_dots_rows is written out for five):
 * each lo is loaded once for all of them, and their ten partial sums stay
 * in registers (the M4F has 32). Written as arrays, they were kept in
 * memory. */
#define KM_DOT_ROWS 5u

/* sum lo c of KM_DOT_ROWS rows, row j at c + j * stride, into slc[j]: for
 * every row km_dots_row's order and association. */
KM_HOT void km_dots_rows(const float *c, size_t stride, const float *lo, size_t n,
                         float *slc)
{
    const float *c0 = c, *c1 = c + stride, *c2 = c + 2 * stride, *c3 = c + 3 * stride,
                *c4 = c + 4 * stride;
    float e0 = 0.0f, e1 = 0.0f, e2 = 0.0f, e3 = 0.0f, e4 = 0.0f;
    float o0 = 0.0f, o1 = 0.0f, o2 = 0.0f, o3 = 0.0f, o4 = 0.0f;
    size_t i = 0;

    for (; i + 1 < n; i += 2) {
        float a = lo[i], b = lo[i + 1];
        e0 += a * c0[i];
        o0 += b * c0[i + 1];
        e1 += a * c1[i];
        o1 += b * c1[i + 1];
        e2 += a * c2[i];
        o2 += b * c2[i + 1];
        e3 += a * c3[i];
        o3 += b * c3[i + 1];
        e4 += a * c4[i];
        o4 += b * c4[i + 1];
    }
    if (i < n) {
        float a = lo[i];
        e0 += a * c0[i];
        e1 += a * c1[i];
        e2 += a * c2[i];
        e3 += a * c3[i];
        e4 += a * c4[i];
    }
    slc[0] = e0 + o0;
    slc[1] = e1 + o1;
    slc[2] = e2 + o2;
    slc[3] = e3 + o3;
    slc[4] = e4 + o4;
}

void km_firing_dots(const float *c, size_t stride, size_t m, const float *lo, size_t n,
                    float *slc)
{
    size_t j = 0;

    for (; j + KM_DOT_ROWS <= m; j += KM_DOT_ROWS) {
        km_dots_rows(c + j * stride, stride, lo, n, slc + j);
    }
    for (; j < m; j++) {
        km_dots_row(c + j * stride, 0.0f, lo, n, slc + j);
    }
}

/* EIASC's one pass over every rule with its output-independent sums taken
 * from f: sum lo c alone, in km_firing_dots' order. The rest is
 * km_interval_dotted. */
int km_interval_fired(enum km_algo algo, const float *c, const float *lo,
                      const float *hi, const km_idx_t *order, size_t n,
                      const struct km_firing *f, struct km_result *out)
{
    float slc = 0.0f;

    if (algo == KM_ALGO_EIASC && f != NULL && !km_args_bad(algo, c, lo, hi, order, n, out)) {
        km_dots_row(c, 0.0f, lo, n, &slc);
    }
    return km_interval_dotted(algo, c, lo, hi, order, n, f, slc, out);
}

/* The network's hot path: EIASC from the sums given, specialised for
 * unshifted consequents and sum lo > 0; anything else goes to km_shifted,
 * whose sum lo (c - ref) replaces slc. */
int km_interval_dotted(enum km_algo algo, const float *c, const float *lo,
                       const float *hi, const km_idx_t *order, size_t n,
                       const struct km_firing *f, float slc, struct km_result *out)
{
    struct km_sums t;

    if (f == NULL) {
        return IT2_E_INVAL;
    }
    if (algo != KM_ALGO_EIASC) {
        return km_iterative(algo, c, lo, hi, order, n, out);
    }
    if (km_args_bad(algo, c, lo, hi, order, n, out)) {
        return IT2_E_INVAL;
    }
    if (km_clustered(c, order, n) || !(f->sl > 0.0f)) {
        return km_shifted(KM_ALGO_EIASC, c, lo, hi, order, n, f, out);
    }
    t.slc = slc;
    t.sl = f->sl;
    t.sh = f->sh;
    t.shc = 0.0f;
    t.shac = 0.0f;
    return km_reduce(KM_ALGO_EIASC, c, lo, hi, order, n, &t, 0.0f, 1, out);
}
