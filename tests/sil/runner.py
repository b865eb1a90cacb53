"""The case registry and the runner of the SIL suite: prints CMocka-like
summary lines so tools/run-tests counts each case.
Usage (through a suite): SUITE [-j N] [SUBSTRING...]
"""
import os
import sys
import threading
import time
import traceback
from concurrent.futures import ThreadPoolExecutor

CASES = []
# A fresh block of ports per run: two runs of this suite at once (two
# engineers' `make test`) must not hear each other, and LCM's multicast
# sockets are told apart by port alone. IT2_SIL_PORT fixes the base.
PORT_BASE = int(os.environ.get("IT2_SIL_PORT") or
                20000 + int.from_bytes(os.urandom(2), "little") % 400 * 100)
_ports = iter(range(PORT_BASE, PORT_BASE + 100))
_port_lock = threading.Lock()


def port():
    with _port_lock:
        return next(_ports)


def case(fn):
    CASES.append((fn.__name__, fn))
    return fn


def run_case(item):
    name, fn = item
    t0 = time.monotonic()
    try:
        fn()
        return name, None, time.monotonic() - t0
    except Exception:  # a failed case must not stop the others
        return name, traceback.format_exc(), time.monotonic() - t0


def main(argv):
    jobs = 4
    if argv[:1] == ["-j"]:
        jobs, argv = int(argv[1]), argv[2:]
    cases = [c for c in CASES if not argv or any(a in c[0] for a in argv)]
    print("[==========] Running %d test(s) (LCM ports from %d)." % (len(cases), PORT_BASE),
          flush=True)
    failed = []
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for name, err, secs in pool.map(run_case, cases):
            print("[ RUN      ] %s" % name)
            if err:
                print(err, end="")
                print("[  FAILED  ] %s (%.2f s)" % (name, secs))
                failed.append(name)
            else:
                print("[       OK ] %s (%.2f s)" % (name, secs))
            sys.stdout.flush()
    print("[==========] %d test(s) run." % len(cases))
    print("[  PASSED  ] %d test(s)." % (len(cases) - len(failed)))
    if failed:
        print("[  FAILED  ] %d test(s), listed below:" % len(failed))
        for name in failed:
            print("[  FAILED  ] %s" % name)
    return 1 if failed else 0


