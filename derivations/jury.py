"""The Jury stability test, directly in z.

For ``P(z) = a_0 z^n + a_1 z^{n-1} + ... + a_n`` with ``a_0 > 0``, all roots lie
strictly inside the unit circle iff (Ogata, *Discrete-Time Control Systems*,
2nd ed., §4-3, Jury stability test):

1. ``|a_n| < a_0``;
2. ``P(1) > 0``;
3. ``(-1)^n P(-1) > 0``;
4. ``|b_{n-1}| > |b_0|, |c_{n-2}| > |c_0|, ..., |q_2| > |q_0|`` for the rows of
   the Jury table, ``b_k = a_n a_{k+1} - a_0 a_{n-1-k}`` and so on.
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from ._typing import ExprLike
from .errors import InvalidArgumentError

__all__ = ["jury_table", "jury_conditions", "next_jury_row"]


def _descending(poly, z, name="poly"):
    p = _checks.as_polynomial(_checks.exact(poly, name), z, name)
    coeffs = p.all_coeffs()  # a_0 ... a_n
    if any(c.has(sp.I) or c.is_extended_real is False for c in coeffs):
        raise InvalidArgumentError(
            f"{name} = {p.as_expr()} has complex coefficients: Jury's conditions are for real "
            "ones; is_schur_stable decides a complex polynomial with numbers (Schur-Cohn)"
        )
    lead = coeffs[0]
    if lead.is_negative:
        coeffs = [-c for c in coeffs]
    elif not lead.is_positive:
        raise InvalidArgumentError(
            f"the leading coefficient {lead} of {p.as_expr()} must have a known sign "
            f"for the Jury test; declare its symbols positive"
        )
    return p, coeffs


def next_jury_row(row: list) -> list:
    """One Jury reduction: ``x_m x_{k+1} - x_0 x_{m-1-k}`` for k < m.

    Plain arithmetic, so it serves SymPy expressions and ``Fraction`` alike.

    Examples
    --------
    >>> next_jury_row([1, -1, 0, 0.25])
    [-0.25, 1.0, -0.9375]
    """
    m = len(row) - 1
    return [row[m] * row[k + 1] - row[0] * row[m - 1 - k] for k in range(m)]


def jury_table(poly: ExprLike, z: sp.Symbol) -> list[list[sp.Expr]]:
    """The reduced rows of the Jury table: ``[a_0..a_n], [b_0..b_{n-1}], ..., [q_0, q_1, q_2]``.

    Entry ``k`` of each list carries subscript ``k``.  With ``x`` a row of
    length ``m + 1`` the next row is ``x_m x_{k+1} - x_0 x_{m-1-k}``, i.e.
    ``b_k = det [[a_n, a_{n-1-k}], [a_0, a_{k+1}]]`` (Ogata's table prints each
    row forwards and backwards).

    See Also
    --------
    jury_conditions : The stability conditions read from the table.
    routh_array : The w-plane alternative.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z')
    >>> jury_table(z**3 - z**2 + sp.Rational(1, 4), z)
    [[1, -1, 0, 1/4], [-1/4, 1, -15/16]]
    """
    _, row = _descending(poly, z)
    rows = [row]
    while len(row) > 3:
        row = [sp.expand(entry) for entry in next_jury_row(row)]
        rows.append(row)
    return rows


def jury_conditions(poly: ExprLike, z: sp.Symbol) -> list[sp.Basic]:
    """Jury's necessary and sufficient conditions for all roots in ``|z| < 1``.

    Parameters
    ----------
    poly : Expr
        Polynomial in ``z`` of degree >= 1; its leading coefficient must have a
        known sign.
    z : Symbol

    Returns
    -------
    list of Relational
        ``n + 1`` strict inequalities, left unevaluated so that each can be
        read; ``sp.simplify`` decides those fixed by assumptions.

    See Also
    --------
    jury_table : The table they are read from.
    stable_interval : The exact set of parameter values that meets them.
    hurwitz_conditions : The same question through the w-plane.

    Notes
    -----
    Ogata, *Discrete-Time Control Systems*, 2nd ed., Prentice Hall 1995, §4-3.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> jury_conditions(z**2 - z + g*T, z)      # the report's loop: 0 < gT < 1
    [T*g < 1, T*g > 0, T*g + 2 > 0]
    >>> [sp.simplify(c) for c in _]
    [T*g < 1, True, True]
    """
    p, a = _descending(poly, z)
    n = len(a) - 1
    P = sp.Poly(a, z)
    conditions = [
        sp.StrictLessThan(sp.Abs(a[n]), a[0], evaluate=False),
        sp.StrictGreaterThan(sp.factor(P.eval(1)), 0, evaluate=False),
        sp.StrictGreaterThan(sp.factor((-1) ** n * P.eval(-1)), 0, evaluate=False),
    ]
    for row in jury_table(p.as_expr(), z)[1:]:
        conditions.append(
            sp.StrictGreaterThan(
                sp.Abs(sp.factor(row[-1])), sp.Abs(sp.factor(row[0])), evaluate=False
            )
        )
    return conditions
