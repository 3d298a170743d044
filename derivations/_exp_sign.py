"""Signs of exponential polynomials in one positive variable, proved by calculus.

Stability conditions of a plant with a time constant hold expressions such
as ``u (1 + e^{-u}) - 2 (1 - e^{-u})`` (u = T/tau > 0).  SymPy's assumptions
cannot tell their sign; the argument of a textbook can: such an ``f`` is
positive on ``(0, oo)`` if ``f(0+) >= 0`` and ``f' > 0`` there, and the same
question is asked of ``f'`` -- here ``f(0) = 0``, ``f'(0) = 0``,
``f'' = u e^{-u} > 0``.  :func:`sign_for_positive` tries exactly that, a few
derivatives deep, after splitting ``f`` into factors and dropping factors of
known sign (``e^{-u}``, powers of ``u``).  It answers only with a proof; None
means "not proved", never a guess.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["sign_for_positive"]

_DEPTH = 5


def _known(expr) -> int | None:
    if expr.is_positive:
        return 1
    if expr.is_negative:
        return -1
    if expr.is_zero:
        return 0
    return None


def _at_zero(expr, u) -> sp.Expr | None:
    try:
        value = sp.limit(expr, u, 0, "+")
    except (NotImplementedError, ValueError):  # pragma: no cover
        return None
    return value if value.is_finite else None


def _monotone_sign(expr, u, depth) -> int | None:
    """Sign of ``expr`` on u > 0 from its value at 0+ and the sign of its derivative."""
    if depth == 0:
        return None
    start = _at_zero(expr, u)
    if start is None:
        return None
    s0 = _known(start)
    if s0 is None:
        return None
    slope = sign_for_positive(sp.diff(expr, u), u, depth - 1)
    if slope is None or slope == 0:
        return None
    if s0 == 0 or s0 == slope:  # starts at 0 (or on the right side) and moves away
        return slope
    return None


def sign_for_positive(expr, u: sp.Symbol, depth: int = _DEPTH) -> int | None:
    """+1 or -1 if ``expr`` has that sign for every ``u > 0`` (proved), else None.

    ``u`` must be a positive symbol; ``expr`` may hold ``exp(±u)`` and
    polynomials in u.

    Examples
    --------
    >>> import sympy as sp
    >>> u = sp.Symbol('u', positive=True)
    >>> sign_for_positive(u*(1 + sp.exp(-u)) - 2*(1 - sp.exp(-u)), u)
    1
    >>> sign_for_positive(1 - sp.exp(-u)*(1 + u), u), sign_for_positive(sp.sin(u), u)
    (1, None)
    """
    expr = sp.factor(sp.powsimp(sp.expand(expr)))
    return _sign(expr, u, depth)


def _sign(expr, u, depth) -> int | None:
    known = _known(expr)
    if known is not None:
        return known
    if expr.is_Mul:
        total = 1
        for factor in expr.args:
            sign = _sign(factor, u, depth)
            if sign is None:
                return None
            total *= sign
        return total
    if expr.is_Pow and expr.exp.is_Integer:
        sign = _sign(expr.base, u, depth)
        if sign is None:
            return None
        return sign ** int(expr.exp) if sign else (0 if expr.exp > 0 else None)
    return _monotone_sign(expr, u, depth)
