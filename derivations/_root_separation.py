"""Proof that a polynomial with real constant coefficients has only simple roots.

Used where a discriminant would otherwise be expanded symbolically over the
constant generators (minutes for a quintic in two exponentials) only to be
shown nonzero.  The proof is Smith's inclusion theorem (B. T. Smith,
*Error bounds for zeros of a polynomial based upon Gerschgorin's theorems*,
J. ACM 17, 1970): for ``p`` of degree ``n`` and distinct approximations
``x_i`` of its roots, every root lies in the union of the discs

    ``|z - x_i| <= n |p(x_i)| / |a_n prod_{j != i} (x_i - x_j)|``,

and a connected component made of ``m`` discs holds exactly ``m`` roots.
Pairwise disjoint discs therefore hold one root each: the roots are simple.
``p(x_i)`` and the products are enclosed in interval arithmetic (mpmath
``iv``), so the answer ``True`` is a proof; ``False`` only means "not
proved".
"""

from __future__ import annotations

import mpmath
import sympy as sp

from ._checks import as_expr
from ._constants import _interval, _Unsupported, interval_precision

__all__ = ["certified_simple_roots"]

_BITS = (256, 1024)


def _mul(a, b):
    """Product of two complex intervals given as (re, im) pairs."""
    return (a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0])


def _abs_bounds(a, iv):
    """Enclosure of |a| for a complex interval a = (re, im)."""
    return iv.sqrt(a[0] ** 2 + a[1] ** 2)


def _point(x, iv):
    return (iv.mpf(x.real), iv.mpf(x.imag))


def _proved(coefficients, bits) -> bool:
    try:
        with interval_precision(bits) as iv, mpmath.workprec(bits):
            return _separated(coefficients, bits, iv)
    except (_Unsupported, ZeroDivisionError, ValueError, mpmath.libmp.NoConvergence):
        return False


def _separated(coefficients, bits, iv) -> bool:
    """Smith's discs around the roots at ``bits`` are pairwise disjoint (see module doc)."""
    values = [sp.N(c, int(bits * 0.30103) + 10) for c in coefficients]
    roots = mpmath.polyroots([mpmath.mpmathify(v) for v in values], maxsteps=200, extraprec=bits)
    roots = [mpmath.mpc(r) for r in roots]
    enclosed = [_interval(c, iv) for c in coefficients]
    n = len(roots)
    points = [_point(r, iv) for r in roots]
    lead = abs(enclosed[0])
    if lead.a <= 0:
        return False
    radii = []
    for i, x in enumerate(points):
        value = (iv.mpf(0), iv.mpf(0))
        for a in enclosed:  # Horner
            value = _mul(value, x)
            value = (value[0] + a, value[1])
        product = (iv.mpf(1), iv.mpf(0))
        for j, y in enumerate(points):
            if j != i:
                product = _mul(product, (x[0] - y[0], x[1] - y[1]))
        spread = _abs_bounds(product, iv)
        if spread.a <= 0:
            return False
        radii.append(n * _abs_bounds(value, iv).b / (lead.a * spread.a))
    for i in range(n):
        for j in range(i + 1, n):
            gap = _abs_bounds((points[i][0] - points[j][0], points[i][1] - points[j][1]), iv)
            if not gap.a > radii[i] + radii[j]:
                return False
    return True


def certified_simple_roots(coefficients) -> bool:
    """True when the polynomial (coefficients highest first, real constants) provably has simple roots.

    ``False`` means not proved (a repeated root, constants interval
    arithmetic cannot enclose, or roots too close to separate at 1024 bits).

    Examples
    --------
    >>> import sympy as sp
    >>> certified_simple_roots([1, -1 - sp.exp(-1), sp.exp(-1)])   # roots 1, e^-1
    True
    >>> certified_simple_roots([1, -2, 1])                         # (z - 1)^2
    False
    """
    coefficients = [as_expr(c, f"coefficients[{i}]") for i, c in enumerate(coefficients)]
    if len(coefficients) < 3:
        return len(coefficients) == 2 and coefficients[0] != 0
    if any(c.free_symbols or c.has(sp.I) for c in coefficients):
        return False
    return any(_proved(coefficients, bits) for bits in _BITS)
