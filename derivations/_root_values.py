"""A polynomial's value at a pole: as it is, or split into real and imaginary parts.

Used by the inverse z-transform and the ZOH, which both write each pole's
contribution from the partial-fraction numerator evaluated at that pole.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["real_imag_at", "value_at"]


def value_at(poly: sp.Poly, root: sp.Expr) -> sp.Expr:
    """``poly(root)`` for a polynomial in P (the reduced coefficient)."""
    return sp.Add(*(c * root**i for (i,), c in poly.terms()))


def real_imag_at(poly: sp.Poly, u: sp.Expr, v: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Real and imaginary parts of ``poly(u + i v)`` for real u, v."""
    re_sum: list[sp.Expr] = []
    im_sum: list[sp.Expr] = []
    for (i,), c in poly.terms():
        for j in range(i + 1):  # binomial expansion of (u + i v)^i
            term = c * sp.binomial(i, j) * u ** (i - j) * v**j * (-1) ** (j // 2)
            (re_sum if j % 2 == 0 else im_sum).append(term)
    return sp.Add(*re_sum), sp.Add(*im_sum)
