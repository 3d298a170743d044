"""Shared symbols and independent reference implementations for the tests.

Nothing here calls into ``derivations``: the references (power-series
recursion, numpy roots, python-control) share no code with the library.
"""

from __future__ import annotations

import os

import numpy as np
import sympy as sp
from hypothesis import HealthCheck, settings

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


def series_coefficients(F, var, n):
    """First n coefficients f(0..n-1) of F(var) = sum f(k) var^-k, by recursion.

    F = N/D: D(z) Y(z) = N(z) read as a difference equation in z^-1.
    """
    num, den = sp.fraction(sp.cancel(sp.together(F)))
    N = sp.Poly(num, var)
    D = sp.Poly(den, var)
    nd = D.degree()
    a = D.all_coeffs()  # z^nd ... z^0  ->  w^0 ... w^nd with w = 1/z
    b = [0] * (nd + 1)
    for (i,), c in N.terms():
        b[nd - i] = c
    out = []
    for m in range(n):
        acc = (b[m] if m < len(b) else 0) - sum(a[j] * out[m - j] for j in range(1, min(m, nd) + 1))
        out.append(sp.nsimplify(acc / a[0]) if isinstance(acc, float) else sp.expand(acc / a[0]))
    return out


def root_moduli(coefficients):
    """Largest root modulus by numpy (an independent check)."""
    c = np.array([complex(sp.N(x)) for x in coefficients])
    while len(c) and c[0] == 0:
        c = c[1:]
    if len(c) <= 1:
        return 0.0
    return float(np.max(np.abs(np.roots(c))))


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
