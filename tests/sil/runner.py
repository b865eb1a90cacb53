"""The case registry and the runner of the SIL suite: prints CMocka-like
summary lines so scripts/run-tests counts each case.
Usage (through a suite): SUITE [-j N] [SUBSTRING...]
"""
import os
import sys
import threading

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import cmocka_runner  # noqa: E402
from it2lab.common import lcm_url  # noqa: E402
from cmocka_runner import near  # noqa: E402,F401  (run_sil takes it from here)

CASES = []
case = cmocka_runner.collector(CASES)
# A fresh block of ports per run: two runs of this suite at once (two
# engineers' `make test`) must not hear each other, and LCM's multicast
# sockets are told apart by port alone. IT2_SIL_PORT fixes the base. The
# blocks stay below Linux's ephemeral ports (32768 up), which any process's
# socket may hold and so fail LCM's bind ("Address already in use").
_BLOCKS = (lcm_url.PORT_HIGH + 1 - lcm_url.PORT_LOW) // 100
PORT_BASE = int(os.environ.get("IT2_SIL_PORT") or
                lcm_url.PORT_LOW + int.from_bytes(os.urandom(2), "little") % _BLOCKS * 100)
_ports = iter(range(PORT_BASE, PORT_BASE + 100))
_port_lock = threading.Lock()


def port():
    with _port_lock:
        return next(_ports)


def main(argv):
    print("(SIL: LCM ports from %d)" % PORT_BASE)
    return cmocka_runner.main(CASES, argv, jobs=4)
