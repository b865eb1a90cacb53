"""The options of the docs check."""
import os


def pytest_addoption(parser):
    group = parser.getgroup("it2nav docs")
    group.addoption("--it2", metavar="PATH", default=os.path.join("build", "venv", "bin", "it2"),
                    help="the it2 command to ask for --help (default build/venv/bin/it2)")
    group.addoption("--root", metavar="DIR",
                    help="the repository (default: two levels above check_docs.py)")
