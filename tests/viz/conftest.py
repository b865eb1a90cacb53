"""The viz suite's run: a case whose random port another process held
(vizkit.PortCollision) runs once more, on fresh URLs; the suite's files
are kept when a case failed."""
import shutil

import pytest

from vizkit import TMP, PortCollision


@pytest.hookimpl(tryfirst=True)
def pytest_pyfunc_call(pyfuncitem):
    args = {name: pyfuncitem.funcargs[name] for name in pyfuncitem._fixtureinfo.argnames}
    try:
        pyfuncitem.obj(**args)
    except PortCollision as e:
        print("retry: %s: %s" % (pyfuncitem.name, e))
        pyfuncitem.obj(**args)
    return True


def pytest_sessionfinish(session):
    if session.testsfailed:
        print("\nlogs, screenshots and images kept in %s" % TMP)
    else:
        shutil.rmtree(TMP, ignore_errors=True)
