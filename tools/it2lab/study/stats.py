"""Small-sample statistics without scipy: Student's t quantile (through the
regularised incomplete beta function, solved by bisection), the t interval
of a mean, and the Wilson score interval of a proportion."""
import math
from statistics import NormalDist

Z975 = NormalDist().inv_cdf(0.975)   # 1.959964...


def _betacf(a, b, x):
    """Continued fraction of the incomplete beta function (modified Lentz)."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 500):
        m2 = 2 * m
        for num in (m * (b - m) * x / ((qam + m2) * (a + m2)),
                    -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))):
            d = 1.0 + num * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + num / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return h


def betainc(a, b, x):
    """Regularised incomplete beta I_x(a, b), 0 <= x <= 1."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    ln = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
          + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(ln) * _betacf(a, b, x) / a
    return 1.0 - math.exp(ln) * _betacf(b, a, 1.0 - x) / b


def t_cdf(t, df):
    """P(T <= t) for Student's t with df degrees of freedom."""
    tail = 0.5 * betainc(df / 2.0, 0.5, df / (df + t * t))
    return 1.0 - tail if t >= 0.0 else tail


def t_quantile(p, df):
    """The t with P(T <= t) = p, for 0.5 <= p < 1 (bisection to 1e-12)."""
    lo, hi = 0.0, 1.0
    while t_cdf(hi, df) < p:
        hi *= 2.0
    while hi - lo > 1e-12 * max(1.0, hi):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, df) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def mean_ci(xs, level=0.95):
    """(n, mean, lo, hi) of the t interval; mean None without data, lo/hi
    None with fewer than two values."""
    n = len(xs)
    if n == 0:
        return 0, None, None, None
    mean = math.fsum(xs) / n
    if n < 2:
        return n, mean, None, None
    sd = math.sqrt(math.fsum((x - mean) ** 2 for x in xs) / (n - 1))
    half = t_quantile(0.5 + level / 2.0, n - 1) * sd / math.sqrt(n)
    return n, mean, mean - half, mean + half


def wilson(k, n, z=Z975):
    """(rate, lo, hi) of the Wilson score interval; None for n = 0."""
    if n == 0:
        return None, None, None
    den = n + z * z
    centre = (k + z * z / 2.0) / den
    half = z / den * math.sqrt(k * (n - k) / n + z * z / 4.0)
    lo = 0.0 if k == 0 else max(0.0, centre - half)
    hi = 1.0 if k == n else min(1.0, centre + half)
    return k / n, lo, hi


def quantiles(v):
    """Median, quartiles (linear interpolation between order statistics),
    range and count of repeated measurements, as make bench reports them."""
    v = sorted(v)
    n = len(v)

    def q(p):
        pos = p * (n - 1)
        i = int(pos)
        f = pos - i
        return v[i] + f * (v[i + 1] - v[i]) if i + 1 < n else v[-1]

    return {"median": q(0.5), "q1": q(0.25), "q3": q(0.75),
            "min": v[0], "max": v[-1], "reps": n}


def median_ci(xs, level=0.95):
    """(n, median, lo, hi) of xs, which may hold math.inf (a run that never
    got there): the median, and the distribution-free interval of the
    order statistics x_(k), x_(n+1-k) with the largest k whose binomial
    tail P(Bin(n, 1/2) < k) stays within (1 - level) / 2; lo/hi None when
    n is too small for one. A median or bound of inf is reported as it is."""
    ys = sorted(xs)
    n = len(ys)
    if n == 0:
        return 0, None, None, None
    mid = ys[(n - 1) // 2] if n % 2 else 0.5 * (ys[n // 2 - 1] + ys[n // 2])
    tail, k, below = (1.0 - level) / 2.0, 0, 0.0
    while k < n:
        below += math.comb(n, k) / 2.0 ** n  # P(Bin(n, 1/2) <= k), i.e. < k + 1
        if below > tail:
            break
        k += 1
    if k == 0:
        return n, mid, None, None
    return n, mid, ys[k - 1], ys[n - k]
