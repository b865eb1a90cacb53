"""The options of the consts suites: the probes they run."""


def pytest_addoption(parser):
    group = parser.getgroup("it2nav consts")
    group.addoption("--fw", metavar="FW_PROBE", help="check_consts.py: what the firmware sees")
    group.addoption("--sim", metavar="SIM_PROBE", help="what the simulator sees (both suites)")
    group.addoption("--c", metavar="C_PROBE", help="check_tags.py: hal/host's tag and CRC")
