"""The exact set of parameter values for which a polynomial is Schur-stable.

Method (D-decomposition): as the parameter moves, a root can cross the unit
circle only at ``z = 1``, at ``z = -1``, or as a complex pair -- where the
w-plane polynomial's Hurwitz determinant ``Delta_{n-1}`` vanishes (Orlando's
formula) -- or when the degree drops.  The real zeros of those boundary
polynomials cut the real line into open intervals on which stability cannot
change; one exact Jury test per interval (and per boundary point) decides it.
Other symbols may enter only through the product ``param * M`` with ``M`` a
monomial of positive symbols (``g T`` in the report); the problem is solved in
``x = param * M`` and mapped back.

References: Ogata, *Discrete-Time Control Systems*, 2nd ed., §4-3 (Jury test,
w-plane + Routh); Gantmacher, *The Theory of Matrices* II, ch. XV (Orlando's
formula ``Delta_{n-1} = (-1)^{n(n-1)/2} a_0^{n-1} prod_{i<j} (w_i + w_j)``).
"""

from __future__ import annotations

from fractions import Fraction

import mpmath
import sympy as sp

from . import _checks
from .bilinear import bilinear
from .jury import next_jury_row
from .routh import hurwitz_matrix

__all__ = ["stable_interval", "is_schur_stable"]

_DIGITS = 50


def _jury_fraction(coeffs: list[Fraction]) -> bool:
    """Exact Jury test on rational coefficients (highest power first)."""
    while coeffs and coeffs[0] == 0:
        coeffs = coeffs[1:]
    if not coeffs:
        return False
    if coeffs[0] < 0:
        coeffs = [-c for c in coeffs]
    n = len(coeffs) - 1
    if n == 0:
        return True
    p1 = sum(coeffs)
    pm1 = sum(c * (-1) ** (n - i) for i, c in enumerate(coeffs))
    if not (abs(coeffs[-1]) < coeffs[0] and p1 > 0 and (-1) ** n * pm1 > 0):
        return False
    row = coeffs
    while len(row) > 3:
        row = next_jury_row(row)
        if not abs(row[-1]) > abs(row[0]):
            return False
    return True


def is_schur_stable(coefficients) -> bool:
    """Whether all roots of the polynomial lie strictly inside the unit circle.

    Rational coefficients are decided exactly (Jury test in ``Fraction``);
    other real numbers through roots computed with 50 significant digits.

    Examples
    --------
    >>> import sympy as sp
    >>> is_schur_stable([1, -1, sp.Rational(1, 2)]), is_schur_stable([1, -1, 1])
    (True, False)
    """
    coefficients = [
        sp.nsimplify(c) if isinstance(c, float) else sp.sympify(c) for c in coefficients
    ]
    if all(c.is_Rational for c in coefficients):
        return _jury_fraction([Fraction(int(c.p), int(c.q)) for c in coefficients])
    with mpmath.workdps(_DIGITS):
        values = [mpmath.mpf(sp.N(c, _DIGITS)) for c in coefficients]
        while values and values[0] == 0:
            values = values[1:]
        if len(values) <= 1:
            return bool(values)
        roots = mpmath.polyroots(values, maxsteps=400, extraprec=4 * _DIGITS)
        return max(abs(r) for r in roots) < 1 - mpmath.mpf(10) ** (20 - _DIGITS)


def _scaling(poly: sp.Expr, z: sp.Symbol, param: sp.Symbol, others: list[sp.Symbol]):
    """Monomial ``M`` of the other symbols with ``P(z, x/M)`` free of them, or None."""
    P = sp.Poly(poly, z, param, *others)
    if P.free_symbols_in_domain:
        return None
    terms = P.terms()
    ref_k, ref_v = terms[0][0][1], terms[0][0][2:]
    exponent = None
    for monom, _ in terms[1:]:
        k, v = monom[1], monom[2:]
        if k == ref_k:
            if v != ref_v:
                return None
            continue
        e = tuple(sp.Rational(a - b, k - ref_k) for a, b in zip(ref_v, v))
        if exponent is None:
            exponent = e
        elif e != exponent:
            return None
    if exponent is None:
        exponent = (0,) * len(others)
    # param = x * M0 with M0 = prod s^e  ->  x = param / M0
    return sp.Mul(*(s**-e for s, e in zip(others, exponent)))


def _boundary_polynomials(P: sp.Expr, z: sp.Symbol, x: sp.Symbol) -> list[sp.Expr]:
    poly = sp.Poly(P, z)
    n = poly.degree()
    boundaries = [poly.eval(1), poly.eval(-1), poly.LC()]
    if n >= 2:
        w = sp.Dummy("w")
        Q = bilinear(P, z, w)
        if sp.Poly(Q, w).degree() == n:
            minor = hurwitz_matrix(Q, w)[: n - 1, : n - 1].to_DM()  # polynomial ring
            boundaries.append(minor.domain.to_sympy(minor.det()))
    return [sp.expand(b) for b in boundaries]


def _real_roots(expr: sp.Expr, x: sp.Symbol) -> list[sp.Expr]:
    """Exact real roots of a polynomial in x (radicals up to degree 2, CRootOf above)."""
    if not expr.has(x):
        return []
    roots = []
    for factor, _ in sp.factor_list(expr, x)[1]:
        f = sp.Poly(factor, x)
        if f.degree() < 1:
            continue
        if f.degree() <= 2 or not (f.domain.is_ZZ or f.domain.is_QQ):
            found = sp.roots(f, x)
            if sum(found.values()) != f.degree():
                raise ValueError(
                    f"the stability boundary {factor} = 0 has no closed-form roots; "
                    f"use rational coefficients"
                )
            roots.extend(
                r for r in found if abs(sp.im(sp.N(r, _DIGITS))) < sp.Float(10) ** (10 - _DIGITS)
            )
        else:
            roots.extend(f.real_roots())
    return roots


def _stable_set_in_x(P: sp.Expr, z: sp.Symbol, x: sp.Symbol) -> sp.Set:
    def stable_at(value):
        coeffs = sp.Poly(P.subs(x, value), z).all_coeffs()
        return any(c != 0 for c in coeffs) and is_schur_stable(coeffs)

    candidates = {}
    for b in _boundary_polynomials(P, z, x):
        for r in _real_roots(b, x):
            candidates[sp.N(r, _DIGITS)] = r
    keys = sorted(candidates)
    merged: list[tuple[sp.Float, sp.Expr]] = []
    for key in keys:  # drop duplicates that differ only in representation
        if merged and abs(key - merged[-1][0]) < sp.Float(10) ** (10 - _DIGITS):
            continue
        merged.append((key, candidates[key]))
    if not merged:
        return sp.S.Reals if stable_at(0) else sp.S.EmptySet
    pieces = []
    bounds = [(None, None)] + merged + [(None, None)]
    for (lo_key, lo), (hi_key, hi) in zip(bounds[:-1], bounds[1:]):
        if lo is None:
            sample = sp.floor(hi_key) - 1
        elif hi is None:
            sample = sp.ceiling(lo_key) + 1
        else:
            sample = sp.nsimplify(
                (lo_key + hi_key) / 2, rational=True, tolerance=(hi_key - lo_key) / 8
            )
        if stable_at(sample):
            pieces.append(
                sp.Interval.open(lo if lo is not None else -sp.oo, hi if hi is not None else sp.oo)
            )
    for _, value in merged:
        if stable_at(value):
            pieces.append(sp.FiniteSet(value))
    return sp.Union(*pieces) if pieces else sp.S.EmptySet


def _scale_set(S: sp.Set, factor: sp.Expr) -> sp.Set:
    """{x * factor : x in S} for a positive factor."""
    if factor == 1:
        return S
    if isinstance(S, sp.Union):
        return sp.Union(*(_scale_set(a, factor) for a in S.args))
    if isinstance(S, sp.Interval):
        return sp.Interval(S.start * factor, S.end * factor, S.left_open, S.right_open)
    if isinstance(S, sp.FiniteSet):
        return sp.FiniteSet(*(a * factor for a in S))
    return S  # Reals, EmptySet


def stable_interval(poly, z, param):
    """Exact set of ``param`` values for which every root of ``poly`` has ``|z| < 1``.

    Parameters
    ----------
    poly : Expr
        Characteristic polynomial in ``z`` whose coefficients are polynomials
        in ``param``.  Other symbols may appear only through ``param * M``
        with ``M`` a monomial of positive symbols (as ``g*T``); numbers may be
        any exact reals.
    z : Symbol
    param : Symbol
        The parameter to solve for (it ranges over all reals).

    Returns
    -------
    Set
        A union of open intervals (and isolated points, if any), e.g.
        ``Interval.open(0, 1/T)`` for the report's loop.  Endpoints are exact:
        rationals, radicals, or ``CRootOf``.

    Raises
    ------
    ValueError
        If ``poly`` is not a polynomial in ``z`` and ``param``, or other symbols
        enter otherwise than through ``param * M``.

    Notes
    -----
    D-decomposition with the Jury test (Ogata, *Discrete-Time Control
    Systems*, 2nd ed., §4-3) and Orlando's formula for ``Delta_{n-1}``.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> stable_interval(z**2 - z + g*T, z, g)        # the report's eq. (5)
    Interval.open(0, 1/T)
    >>> stable_interval(z - 1 + g*T, z, g)           # without the delay: 2/T
    Interval.open(0, 2/T)
    >>> stable_interval(z**3 - z**2 + g*T, z, g)     # two samples of delay
    Interval.open(0, (-1/2 + sqrt(5)/2)/T)
    """
    z = _checks.as_symbol(z, "z")
    param = _checks.as_symbol(param, "param")
    P = _checks.as_polynomial(_checks.exact(poly, "poly"), z, "poly").as_expr()
    if not P.is_polynomial(param):
        raise ValueError(f"poly = {P} is not a polynomial in the parameter {param}")
    others = sorted(P.free_symbols - {z, param}, key=str)
    x = sp.Dummy("x", real=True)
    if param not in P.free_symbols:
        if others:
            raise ValueError(f"poly = {P} does not contain {param}; it depends on {others}")
        return sp.S.Reals if is_schur_stable(sp.Poly(P, z).all_coeffs()) else sp.S.EmptySet
    if others:
        M = _scaling(P, z, param, others)
        if M is None:
            raise ValueError(
                f"poly = {P} depends on {', '.join(map(str, others))} other than through "
                f"{param} times a monomial; substitute numbers for them"
            )
        not_positive = [s for s in M.free_symbols if not s.is_positive]
        if not_positive:
            raise ValueError(
                f"solving in x = {param}*{M} needs {', '.join(map(str, not_positive))} "
                f"declared positive (sp.Symbol(..., positive=True))"
            )
        # x = param*M; the remaining factor is a positive monomial: drop it
        Px = sp.fraction(sp.together(sp.expand(P.subs(param, x / M))))[0]
        Px = sp.expand(sp.cancel(Px / _common_monomial(sp.expand(Px), others)))
    else:
        M, Px = sp.Integer(1), P.subs(param, x)
    if Px.free_symbols - {z, x}:
        raise ValueError(f"poly = {P}: could not eliminate {others}")
    return _scale_set(_stable_set_in_x(Px, z, x), 1 / M)


def _common_monomial(expr: sp.Expr, symbols) -> sp.Expr:
    poly = sp.Poly(expr, *symbols)
    lowest = [min(m[i] for m, _ in poly.terms()) for i in range(len(symbols))]
    return sp.Mul(*(s**e for s, e in zip(symbols, lowest)))
