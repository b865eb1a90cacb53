"""Imports of the optional extras (matplotlib, numpy, scipy, ...) that a
module needs only once it runs: `it2 X --help` must work in a venv without
them. A missing one stands as Missing, which raises the original
ModuleNotFoundError on first use; `it2` turns that into one line naming
the make target that installs it."""


class Missing:
    def __init__(self, error):
        self._error = error

    def __getattr__(self, name):
        raise self._error

    def __call__(self, *args, **kwargs):
        raise self._error


def need(*modules):
    """Raise the ModuleNotFoundError of the first of modules that is Missing."""
    for m in modules:
        if isinstance(m, Missing):
            raise m._error
