"""The options of the UART suites: the firmware's vectors, the compiler."""


def pytest_addoption(parser):
    group = parser.getgroup("it2nav uart")
    group.addoption("--vectors", metavar="PROTO_VECTORS",
                    help="tests/mcu/proto_vectors.c built for the host")
    group.addoption("--cc", metavar="CC", help="test_uart.py: the C compiler of the schema checks")
