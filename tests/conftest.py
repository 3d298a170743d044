"""Shared symbols, the hypothesis profile and notebook fixtures for the tests.

The independent references (power-series recursion, state-space ZOH,
bisection, numpy roots, python-control) are in ``references.py``; conftest
re-exports the two oldest for the tests that import them from here.
"""

from __future__ import annotations

import os

import sympy as sp
from hypothesis import HealthCheck, settings
from references import max_root_modulus, series_coefficients  # noqa: F401  (re-exported)

settings.register_profile(
    "servo-z",
    deadline=None,
    max_examples=int(os.environ.get("SERVO_Z_EXAMPLES", "30")),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    derandomize=True,
    print_blob=True,
)
settings.load_profile("servo-z")

s, z, w = sp.symbols("s z w")
k = sp.Symbol("k", integer=True, nonnegative=True)
g, T = sp.symbols("g T", positive=True)


def make_notebook(path, *sources, title="# Test notebook"):
    """Write a notebook with a title cell and one code cell per source; return the path."""
    import nbformat
    from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

    nb = new_notebook(cells=[new_markdown_cell(title)] + [new_code_cell(src) for src in sources])
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nbformat.write(nb, path)
    return path


def pytest_collection_modifyitems(config, items):
    """Mark nbval's notebook cells ``slow``: ``make check`` leaves them out."""
    import pytest

    for item in items:
        if str(item.fspath).endswith(".ipynb"):
            item.add_marker(pytest.mark.slow)
