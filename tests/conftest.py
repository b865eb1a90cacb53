"""What every Python suite shares: a module's required options.

A module that needs options of its suite's conftest.py names them in
REQUIRED ({key: "--option METAVAR"}) and gets their values in its ARGS
dict before its first case; a run without them fails at once with the
module's usage line.
"""
import os

import pytest


@pytest.fixture(scope="module", autouse=True)
def _required_options(request, pytestconfig):
    required = getattr(request.module, "REQUIRED", None)
    if not required:
        return
    args = request.module.ARGS
    for key, usage in required.items():
        args[key] = pytestconfig.getoption(usage.split()[0])
    if not all(args.values()):
        name = os.path.basename(request.module.__file__)
        pytest.fail("usage: %s %s" % (name, " ".join(required.values())), pytrace=False)
