#!/usr/bin/env python3
"""PyIT2FLS rows of `make bench` (docs/performance.md).

Times PyIT2FLS 0.9's KM_algorithm per interval on the cases bench_host wrote
(one per line: N, c_1..c_N, lo_1..lo_N, hi_1..hi_N, then our exact KM's
y_l y_r as %.9g), and checks that it agrees with ours on every case within
docs/km.md's measure: |y - y_ours| <= tol * max(|y_ours|, max |c|).

    bench_pyit2fls.py --cases FILE [--reps R] [--tol T] --json FILE

Exit 1 when a case disagrees (the rows are still written)."""
import argparse
import json
import os
import sys
import time

import numpy as np
import pyit2fls

from it2lab.study.stats import quantiles  # noqa: E402

SUBRUNS = 5  # bench.h's BENCH_SUBRUNS


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", required=True)
    ap.add_argument("--json", required=True)
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--tol", type=float, default=1e-5)
    a = ap.parse_args()

    by_n = {}
    with open(a.cases) as f:
        for line in f:
            v = line.split()
            if not v:
                continue
            n = int(v[0])
            x = np.array([float(t) for t in v[1:1 + 3 * n]], dtype=np.float64)
            c, lo, hi = x[:n], x[n:2 * n], x[2 * n:]
            # PyIT2FLS's layout: [y_left, y_right, f_lower, f_upper].
            iv = np.column_stack([c, c, lo, hi])
            ours = (float(v[1 + 3 * n]), float(v[2 + 3 * n]))
            by_n.setdefault(n, []).append((iv, ours, float(np.max(np.abs(c)))))

    rows, bad = [], 0
    km = pyit2fls.KM_algorithm
    print("PyIT2FLS %s KM_algorithm, us per interval (median [min, max] of "
          "%d reps, each the best of %d passes), agreement with our exact KM:" % (
              getattr(pyit2fls, "__version__", "0.9"), a.reps, SUBRUNS))
    for n in sorted(by_n):
        cases = by_n[n]
        worst = 0.0
        for iv, ours, cmax in cases:
            yl, yr = km(iv)
            for y, ref in ((yl, ours[0]), (yr, ours[1])):
                e = abs(float(y) - ref) / max(abs(ref), cmax)
                worst = max(worst, e)
                if not e <= a.tol:
                    bad += 1
        # As bench_host: each repetition is the fastest of SUBRUNS passes
        # over the cases, so that a time slice lost to another process is
        # not counted as PyIT2FLS's cost.
        ns = []
        for _ in range(a.reps):
            best = None
            for _ in range(SUBRUNS):
                t0 = time.perf_counter_ns()
                for iv, _, _ in cases:
                    km(iv)
                t = (time.perf_counter_ns() - t0) / len(cases)
                best = t if best is None or t < best else best
            ns.append(best)
        row = {"section": "km", "name": "pyit2fls", "n": n, "unit": "ns",
               "worst_rel_err_vs_km": worst, "tol": a.tol,
               "agree": worst <= a.tol, "cases": len(cases)}
        row.update(quantiles(ns))
        rows.append(row)
        print("  %4d %9.1f [%8.1f, %8.1f]   worst rel. err. %.2g (%s)" % (
            n, row["median"] / 1e3, row["min"] / 1e3, row["max"] / 1e3,
            worst, "agree" if worst <= a.tol else "DISAGREE"))
    with open(a.json, "w") as f:
        json.dump({"reps": a.reps, "rows": rows}, f, indent=1)
    if bad:
        print("error: %d ends disagree beyond %g" % (bad, a.tol),
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
