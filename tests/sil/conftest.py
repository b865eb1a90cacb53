"""The SIL suite's run: one block of LCM ports shared by its workers."""
import os

import silkit


def pytest_configure(config):
    # The first process only: a worker finds the block in its environment.
    if not hasattr(config, "workerinput"):
        config._it2_sil_ports = silkit.claim_ports()


def pytest_report_header(config):
    return "SIL: LCM ports from %s" % os.environ["IT2_SIL_PORT"]


def pytest_unconfigure(config):
    ports = getattr(config, "_it2_sil_ports", None)
    if ports:
        os.unlink(ports[1])
