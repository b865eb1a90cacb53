"""Run Python test cases and report them as CMocka 1.1.5 does, so that
scripts/run-tests counts every case of a suite, not the suite as one test.

  main(cases, argv, jobs=1, retry=(), finish=None) -> exit status
  case = collector(CASES)   a decorator adding (name, function) to CASES
  near(a, b, tol, what)     assert |a - b| <= tol, naming what differs

cases: (name, function) pairs; argv: [-j N] [SUBSTRING...] picks the cases
whose name holds a substring; a case raising one of `retry` runs once
more; finish(failed_names) runs after the summary (cleanup, hints).
"""
import sys
import time
import traceback
from concurrent.futures import ThreadPoolExecutor


def collector(cases):
    def case(fn):
        cases.append((fn.__name__, fn))
        return fn
    return case


def near(a, b, tol, what=""):
    assert abs(a - b) <= tol, "%s: %r is not within %g of %r" % (what, a, tol, b)


def _run_case(item, retry):
    name, fn = item
    t0 = time.monotonic()
    notes = []
    try:
        try:
            fn()
        except retry as e:
            notes.append("[  RETRY   ] %s: %s" % (name, e))
            fn()
        return name, notes, None, time.monotonic() - t0
    except Exception:  # a failed case must not stop the others
        return name, notes, traceback.format_exc(), time.monotonic() - t0


def main(cases, argv, jobs=1, retry=(), finish=None):
    if argv[:1] == ["-j"]:
        jobs, argv = int(argv[1]), argv[2:]
    chosen = [c for c in cases if not argv or any(a in c[0] for a in argv)]
    print("[==========] Running %d test(s)." % len(chosen), flush=True)
    failed = []
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        for name, notes, err, secs in pool.map(lambda c: _run_case(c, retry), chosen):
            print("[ RUN      ] %s" % name)
            for line in notes:
                print(line)
            if err:
                print(err, end="")
                print("[  FAILED  ] %s (%.2f s)" % (name, secs))
                failed.append(name)
            else:
                print("[       OK ] %s (%.2f s)" % (name, secs))
            sys.stdout.flush()
    print("[==========] %d test(s) run." % len(chosen))
    print("[  PASSED  ] %d test(s)." % (len(chosen) - len(failed)))
    if failed:
        print("[  FAILED  ] %d test(s), listed below:" % len(failed))
        for name in failed:
            print("[  FAILED  ] %s" % name)
    if finish:
        finish(failed)
    sys.stdout.flush()
    return 1 if failed else 0
