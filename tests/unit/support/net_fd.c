/* Double-precision references and central differences (net_fd.h). */
#include "net_fd.h"

#include <math.h>
#include <string.h>

static double gauss(double m, double sigma, double x)
{
    double z = (x - m) / sigma;
    return exp(-0.5 * z * z);
}

void net_fd_it2_grade(double m1, double m2, double sigma, double x,
                      double *lo, double *hi, int *branch)
{
    int up = x < m1 ? 0 : x > m2 ? 2 : 1;
    int low = x <= 0.5 * (m1 + m2) ? 0 : 1;

    *hi = up == 0 ? gauss(m1, sigma, x) : up == 2 ? gauss(m2, sigma, x) : 1.0;
    *lo = low == 0 ? gauss(m2, sigma, x) : gauss(m1, sigma, x);
    if (branch)
        *branch = 3 * up + low;
}

size_t net_fd_rules(size_t k, int diagonal)
{
    size_t n = 1;

    if (diagonal)
        return k;
    for (size_t i = 0; i < NET_FD_N_IN; i++)
        n *= k;
    return n;
}

size_t net_fd_rule_set(size_t r, size_t k, int diagonal, size_t i)
{
    if (diagonal)
        return r;
    for (size_t d = 0; d < i; d++)
        r /= k;
    return r % k;
}

static void sig_put(struct net_fd_sig *sig, int v)
{
    if (sig && sig->n < NET_FD_SIG_MAX)
        sig->b[sig->n++] = (unsigned char)v;
}

/* Rule firings from per-set grades g[i * k + j]. */
static void fire(const double *g, const struct net_fd_fuzzy *c, size_t n,
                 double *f)
{
    for (size_t r = 0; r < n; r++) {
        f[r] = 1.0;
        for (size_t i = 0; i < NET_FD_N_IN; i++)
            f[r] *= g[i * c->k + net_fd_rule_set(r, c->k, c->diagonal, i)];
    }
}

/* Extreme of sum(f w) / sum(f) over the firing box: every rule in
 * ascending w takes its `first` firing before switch point L and its
 * `rest` firing after; the extreme over every L = 0..n (sign -1: the
 * minimum, +1: the maximum). Sums updated one rule per L. */
static double extreme(const double *w, const size_t *ord, size_t n,
                      const double *first, const double *rest, double sign)
{
    double num = 0.0, den = 0.0, best = 0.0;
    int have = 0;

    for (size_t p = 0; p < n; p++) {
        num += rest[ord[p]] * w[ord[p]];
        den += rest[ord[p]];
    }
    for (size_t L = 0;; L++) {
        if (den > 0.0 && (!have || sign * (num / den) > sign * best)) {
            best = num / den;
            have = 1;
        }
        if (L == n)
            return best;
        num += (first[ord[L]] - rest[ord[L]]) * w[ord[L]];
        den += first[ord[L]] - rest[ord[L]];
    }
}

void net_fd_it2_interval(const double *theta, const struct net_fd_fuzzy *c,
                         double *y_l, double *y_r, struct net_fd_sig *sig)
{
    size_t n = net_fd_rules(c->k, c->diagonal), ord[NET_FD_MAX_RULES] = {0};
    double glo[NET_FD_N_IN * NET_FD_MAX_SETS], ghi[NET_FD_N_IN * NET_FD_MAX_SETS];
    double lo[NET_FD_MAX_RULES], hi[NET_FD_MAX_RULES];
    const double *w = theta + 3 * NET_FD_N_IN * c->k;

    if (sig)
        sig->n = 0;
    for (size_t i = 0; i < NET_FD_N_IN; i++) {
        for (size_t j = 0; j < c->k; j++) {
            const double *s = theta + 3 * (i * c->k + j);
            int br;
            net_fd_it2_grade(s[0], s[1], s[2], c->x[i], &glo[i * c->k + j],
                             &ghi[i * c->k + j], &br);
            sig_put(sig, br);
        }
    }
    fire(glo, c, n, lo);
    fire(ghi, c, n, hi);
    for (size_t r = 0; r < n; r++)
        ord[r] = r;
    for (size_t r = 1; r < n; r++) { /* insertion sort by w */
        size_t p = r, o = ord[r];
        for (; p > 0 && w[ord[p - 1]] > w[o]; p--)
            ord[p] = ord[p - 1];
        ord[p] = o;
    }
    *y_l = extreme(w, ord, n, hi, lo, -1.0);
    *y_r = extreme(w, ord, n, lo, hi, +1.0);
    /* The smooth piece: which rules take which bound at each end. */
    for (size_t r = 0; r < n; r++)
        sig_put(sig, (w[r] < *y_l) | (w[r] < *y_r) << 1);
}

double net_fd_it2_q(const double *theta, const void *ctx,
                    struct net_fd_sig *sig)
{
    double y_l, y_r;

    net_fd_it2_interval(theta, ctx, &y_l, &y_r, sig);
    return 0.5 * (y_l + y_r);
}

double net_fd_fnn_q(const double *theta, const void *ctx,
                    struct net_fd_sig *sig)
{
    const struct net_fd_fuzzy *c = ctx;
    size_t n = net_fd_rules(c->k, c->diagonal);
    double g[NET_FD_N_IN * NET_FD_MAX_SETS], f[NET_FD_MAX_RULES];
    double num = 0.0, den = 0.0;
    const double *w = theta + 2 * NET_FD_N_IN * c->k;

    if (sig)
        sig->n = 0;
    for (size_t m = 0; m < NET_FD_N_IN * c->k; m++)
        g[m] = gauss(theta[2 * m], theta[2 * m + 1], c->x[m / c->k]);
    fire(g, c, n, f);
    for (size_t r = 0; r < n; r++) {
        num += f[r] * w[r];
        den += f[r];
    }
    return num / den;
}

double net_fd_mlp_q(const double *theta, const void *ctx,
                    struct net_fd_sig *sig)
{
    const struct net_fd_mlp *c = ctx;
    const double *w1 = theta, *b1 = w1 + c->hidden * NET_FD_N_IN;
    const double *w2 = b1 + c->hidden, *b2 = w2 + c->out * c->hidden;
    double q = b2[c->k];

    if (sig)
        sig->n = 0;
    for (size_t h = 0; h < c->hidden; h++) {
        double z = b1[h];
        for (size_t i = 0; i < NET_FD_N_IN; i++)
            z += w1[h * NET_FD_N_IN + i] * c->x[i];
        q += w2[c->k * c->hidden + h] * tanh(z);
    }
    return q;
}

int net_fd_central(net_fd_fn f, const void *ctx, double *theta, size_t i,
                   double h, double *d)
{
    static struct net_fd_sig s0, sp, sm; /* large: kept off the stack */
    double t = theta[i], fp, fm;

    (void)f(theta, ctx, &s0);
    theta[i] = t + h;
    fp = f(theta, ctx, &sp);
    theta[i] = t - h;
    fm = f(theta, ctx, &sm);
    theta[i] = t;
    *d = (fp - fm) / (2.0 * h);
    return s0.n == sp.n && s0.n == sm.n &&
           memcmp(s0.b, sp.b, s0.n) == 0 && memcmp(s0.b, sm.b, s0.n) == 0;
}
