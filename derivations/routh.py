"""Routh array and Hurwitz determinants of a polynomial.

For ``Q(w) = a_0 w^n + a_1 w^{n-1} + ... + a_n`` with ``a_0 > 0`` every root
has a negative real part iff the first column of the Routh array is positive,
equivalently iff all leading principal minors of the Hurwitz matrix
``H_ij = a_{2j-i}`` are positive (Ogata, *Modern Control Engineering*, §5-6;
*Discrete-Time Control Systems*, 2nd ed., §4-3 for use in the w-plane).
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from ._typing import ExprLike
from .errors import InvalidArgumentError

__all__ = ["routh_array", "hurwitz_matrix", "hurwitz_minors", "hurwitz_conditions"]


def _coefficients(poly, w):
    p = _checks.as_polynomial(_checks.exact(poly, "poly"), w, "poly")
    return p.all_coeffs()


def routh_array(
    poly: ExprLike, w: sp.Symbol, epsilon: sp.Symbol = sp.Symbol("epsilon", positive=True)
) -> list[list[sp.Expr]]:
    """The Routh array, one list per row ``w^n, w^{n-1}, ..., w^0``.

    Entries are built with the usual cross-multiplication rule.  A zero first
    entry in an otherwise non-zero row is replaced by ``epsilon`` (a small
    positive symbol: take the limit ``epsilon -> 0+``); a row of zeros is
    replaced by the derivative of the auxiliary polynomial of the row above.

    See Also
    --------
    bilinear : The z-to-w mapping that gives the polynomial.
    hurwitz_conditions : The conditions without the array's divisions.
    jury_table : The z-plane table.

    Examples
    --------
    >>> import sympy as sp
    >>> w = sp.Symbol('w'); g, T = sp.symbols('g T', positive=True)
    >>> routh_array(T*g*w**2 + (2 - 2*T*g)*w + 2 + T*g, w)
    [[T*g, T*g + 2], [-2*T*g + 2, 0], [T*g + 2, 0]]
    """
    epsilon = _checks.as_expr(epsilon, "epsilon")
    if not (epsilon.is_positive and (epsilon.is_Symbol or epsilon.is_number)):
        raise InvalidArgumentError(
            f"epsilon must be a positive Symbol (the limit epsilon -> 0+ is taken by the "
            f"caller) or a positive number, got {epsilon}"
        )
    a = _coefficients(poly, w)
    n = len(a) - 1
    width = n // 2 + 1
    rows = [a[0::2] + [0] * (width - len(a[0::2])), a[1::2] + [0] * (width - len(a[1::2]))]
    for i in range(2, n + 1):
        above, top = rows[-1], rows[-2]
        if all(sp.simplify(x) == 0 for x in above):
            aux_degree = n - i + 2  # the auxiliary polynomial is built from row `top`
            derivative = [sp.expand(c * (aux_degree - 2 * j)) for j, c in enumerate(top)]
            above = derivative[:width] + [0] * (width - len(derivative[:width]))
            rows[-1] = above
        if sp.simplify(above[0]) == 0:
            above = [epsilon] + above[1:]
            rows[-1] = above
        new = [
            sp.cancel((above[0] * top[j + 1] - top[0] * above[j + 1]) / above[0])
            for j in range(width - 1)
        ] + [0]
        rows.append(new)
    return rows[: n + 1]


def hurwitz_matrix(poly: ExprLike, w: sp.Symbol) -> sp.Matrix:
    """The ``n x n`` Hurwitz matrix ``H_ij = a_{2j-i}`` (1-based, a_k = 0 outside 0..n).

    See Also
    --------
    hurwitz_minors : Its leading principal minors.
    hurwitz_conditions : The stability conditions.

    Examples
    --------
    >>> import sympy as sp
    >>> w = sp.Symbol('w'); g, T = sp.symbols('g T', positive=True)
    >>> hurwitz_matrix(T*g*w**2 + (2 - 2*T*g)*w + 2 + T*g, w)
    Matrix([
    [-2*T*g + 2,       0],
    [       T*g, T*g + 2]])
    """
    a = _coefficients(poly, w)
    n = len(a) - 1

    def coeff(k):
        return a[k] if 0 <= k <= n else 0

    return sp.Matrix(n, n, lambda i, j: coeff(2 * (j + 1) - (i + 1)))


def hurwitz_minors(poly: ExprLike, w: sp.Symbol) -> list[sp.Expr]:
    """Leading principal minors ``Delta_1 .. Delta_n`` of the Hurwitz matrix, factored.

    See Also
    --------
    hurwitz_matrix : The matrix they are taken from.
    hurwitz_conditions : The stability conditions they give.

    Examples
    --------
    >>> import sympy as sp
    >>> w = sp.Symbol('w'); g, T = sp.symbols('g T', positive=True)
    >>> hurwitz_minors(T*g*w**2 + (2 - 2*T*g)*w + 2 + T*g, w)   # not g < 2/T
    [-2*(T*g - 1), -2*(T*g - 1)*(T*g + 2)]
    """
    H = hurwitz_matrix(poly, w)
    return [sp.factor(H[:i, :i].det(method="bareiss")) for i in range(1, H.rows + 1)]


def hurwitz_conditions(poly: ExprLike, w: sp.Symbol) -> list[sp.Basic]:
    """Hurwitz conditions as relationals: every coefficient and minor positive.

    The conditions are those of ``a_0 > 0``: a polynomial whose leading
    coefficient is known to be negative is first multiplied by -1 (same
    roots).  When the sign of ``a_0`` is unknown the conditions include
    ``a_0 > 0`` and so describe that case only.

    See Also
    --------
    bilinear : The z-to-w mapping.
    hurwitz_minors : The minors they are built on.
    routh_array : The Routh array of the same polynomial.
    stable_interval : The exact set of parameter values that meets them.

    Examples
    --------
    >>> import sympy as sp
    >>> w = sp.Symbol('w'); x = sp.Symbol('x', positive=True)
    >>> hurwitz_conditions(x*w**2 + (2 - 2*x)*w + 2 + x, w)
    [True, x < 1, True, -2*(x - 1) > 0, -2*(x - 1)*(x + 2) > 0]
    >>> hurwitz_conditions(-w**2 - 3*w - 2, w)   # normalised: a_0 = -1 < 0
    [True, True, True, True, True]
    """
    p = _checks.as_polynomial(_checks.exact(poly, "poly"), w, "poly")
    if p.LC().is_negative:
        p = -p  # the same roots; the Hurwitz conditions are stated for a_0 > 0
    a = p.all_coeffs()
    return [sp.simplify(c > 0) for c in a] + [d > 0 for d in hurwitz_minors(p.as_expr(), w)]
