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

import math
import numbers
from fractions import Fraction

import mpmath
import sympy as sp

from . import _checks, _circle_crossings
from ._constants import (
    _interval,
    _Unsupported,
    abstract_constants,
    certified_polynomial_signs,
    certified_sign,
    interval_precision,
)
from ._symbolic_stability import symbolic_stable_set
from .bilinear import bilinear
from .errors import InvalidArgumentError, InvalidTypeError, NotExactError
from .jury import next_jury_row
from .routh import hurwitz_matrix

__all__ = ["stable_interval", "is_schur_stable"]

_DIGITS = 50
#: the largest degree in z for which stable_interval computes the exact stable set
MAX_DEGREE = 20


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
    # integers, each row divided by its content: the entries of a Jury row are
    # determinants whose size doubles row by row (z^25 + 1/2 took minutes)
    scale = math.lcm(*(c.denominator for c in coeffs))
    row = [int(c * scale) for c in coeffs]
    while len(row) > 3:
        row = next_jury_row(row)
        content = math.gcd(*row)
        if content > 1:
            row = [c // content for c in row]
        if not abs(row[-1]) > abs(row[0]):
            return False
    return True


def _as_number(value, index: int) -> sp.Expr:
    """One coefficient as an exact SymPy number (floats read as the decimals they print)."""
    if (
        isinstance(value, str)
        or not isinstance(value, (numbers.Number, sp.Basic))
        or isinstance(value, bool)
    ):
        raise InvalidTypeError(
            f"coefficients[{index}] must be a number or a SymPy number, got "
            f"{type(value).__name__}: {value!r} (strings are never evaluated)"
        )
    number = _checks.exact(value, f"coefficients[{index}]")
    if number.free_symbols:
        raise InvalidArgumentError(
            f"coefficients[{index}] = {number} holds symbols; substitute numbers "
            "(or use stable_interval for a parameter)"
        )
    return number


def _schur_cohn(coeffs: list[sp.Expr]) -> bool:
    """Schur--Cohn reduction with certified signs (any real or complex constants).

    ``p(z) = a_n z^n + ... + a_0`` has all roots in ``|z| < 1`` iff
    ``|a_0| < |a_n|`` and ``(conj(a_n) p(z) - a_0 p~(z))/z`` does, with
    ``p~(z) = z^n conj(p(1/conj z))`` (Schur 1917; Jury's table is this
    recursion for real coefficients).  A sign that cannot be proved
    positive means a root on or outside the circle.
    """
    a = list(coeffs)  # highest power first
    while len(a) > 1:
        lead, last = a[0], a[-1]
        margin = sp.expand(lead * sp.conjugate(lead) - last * sp.conjugate(last))
        if certified_sign(margin) != 1:
            return False
        reflected = [sp.conjugate(c) for c in reversed(a)]
        reduced = [sp.expand(sp.conjugate(lead) * x - last * y) for x, y in zip(a, reflected)]
        a = reduced[:-1]  # the constant term cancels: divide by z
    return True


def _interval_schur(coeffs: list[sp.Expr]) -> bool | None:
    """Schur--Cohn (= Jury) for real constant coefficients, in interval arithmetic.

    Each coefficient is enclosed in an interval (mpmath ``iv``) and the
    reduction runs on the enclosures, so every margin ``a_n^2 - a_0^2`` is
    enclosed too: the answer is proved when each margin's enclosure is
    positive (stable) or one is negative (not stable).  The precision is
    doubled from 128 up to 2048 bits; None if still undecided (a root
    within about 10^-600 of the circle) or if a constant cannot be enclosed.
    """
    bits = 128
    while bits <= 2048:
        with interval_precision(bits) as iv:
            try:
                a = [_interval(c, iv) for c in coeffs]
            except _Unsupported:
                return None
            decided = _circle_crossings.interval_jury(a)
            if decided is not None:
                return decided
        bits *= 2
    return None


def is_schur_stable(coefficients) -> bool:
    """Whether all roots of the polynomial lie strictly inside the unit circle.

    ``coefficients`` are numbers, highest power first: integers, fractions,
    floats (read as the decimals they print), or exact SymPy numbers such as
    ``exp(-1/2)`` or ``1 + I``.  Rational coefficients are decided by the Jury
    test in exact ``Fraction`` arithmetic; others by the Schur--Cohn
    recursion, each sign proved by interval arithmetic.  Strings are refused,
    never evaluated.

    See Also
    --------
    stable_interval : The parameter values for which a polynomial is Schur stable.
    jury_conditions : The conditions as expressions.

    Examples
    --------
    >>> import sympy as sp
    >>> is_schur_stable([1, -1, sp.Rational(1, 2)]), is_schur_stable([1, -1, 1])
    (True, False)
    >>> is_schur_stable([1, -1, sp.exp(-1)]), is_schur_stable([1, sp.I / 2])
    (True, True)
    """
    if isinstance(coefficients, (str, bytes)) or not hasattr(coefficients, "__iter__"):
        raise InvalidTypeError(
            f"coefficients must be a sequence of numbers, got {type(coefficients).__name__}"
        )
    values = [_as_number(c, i) for i, c in enumerate(coefficients)]
    while values and values[0] == 0:
        values = values[1:]
    if not values:
        raise InvalidArgumentError("the polynomial is zero: it has no roots to test")
    if all(c.is_Rational for c in values):
        return _jury_fraction([Fraction(int(c.p), int(c.q)) for c in values])
    if not any(c.has(sp.I) for c in values):
        decided = _interval_schur(values)
        if decided is not None:
            return decided
    return _schur_cohn(values)


def _scaling(poly: sp.Expr, z: sp.Symbol, param: sp.Symbol, others: list[sp.Symbol], constants=()):
    """Monomial ``M`` of the other symbols with ``P(z, x/M)`` free of them, or None."""
    P = sp.Poly(poly, z, param, *others)
    if P.free_symbols_in_domain - set(constants):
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


def _determinant(M) -> object:
    """Determinant of a square DomainMatrix over a polynomial ring, division-free.

    Berkowitz's characteristic polynomial, whose constant term is
    ``(-1)^n det M``: fraction-free elimination divides multivariate
    polynomials, which sympy does slowly when the parameter is not the first
    generator (a 4 x 4 Hurwitz minor in K and two exponentials: 0.03 s
    against minutes).
    """
    n = M.shape[0]
    constant = M.charpoly()[-1]
    return constant if n % 2 == 0 else -constant


def _boundary_polynomials(
    P: sp.Expr, z: sp.Symbol, x: sp.Symbol, complex_boundary: bool = True
) -> list[sp.Expr]:
    """P(1), P(-1), the leading coefficient and (unless not wanted) the Hurwitz minor, in x."""
    poly = sp.Poly(P, z)
    n = poly.degree()
    boundaries = [poly.eval(1), poly.eval(-1), poly.LC()]
    if complex_boundary and n >= 2 and sp.expand(poly.eval(-1)) != 0:  # else a root at z = -1
        w = sp.Dummy("w")
        Q = bilinear(P, z, w)
        if sp.Poly(Q, w).degree() == n:
            minor = hurwitz_matrix(Q, w)[: n - 1, : n - 1].to_DM()  # polynomial ring
            boundaries.append(minor.domain.to_sympy(_determinant(minor)))
    return [sp.expand(b) for b in boundaries]


def _certified_real_roots(f: sp.Poly, consts) -> list[sp.Expr]:
    """Real roots of a factor with transcendental coefficients, to 40 digits, each proved.

    mpmath finds all roots at 60 digits; a real one is kept when the factor
    changes sign, in interval arithmetic, across ``r ± 10^-45`` -- so a real
    root lies within 10^-45 of the returned 40-digit number.
    """
    values = [consts.restore(c) for c in f.all_coeffs()]
    with mpmath.workdps(_DIGITS + 10):
        coeffs = [mpmath.mpmathify(sp.N(c, _DIGITS + 30)) for c in values]
        found = [
            mpmath.mpc(r) for r in mpmath.polyroots(coeffs, maxsteps=400, extraprec=8 * _DIGITS)
        ]
        real = [
            sp.Rational(mpmath.nstr(r.real, _DIGITS, strip_zeros=False))
            for r in found
            if abs(r.imag) <= mpmath.mpf(10) ** -20 * max(1, abs(r.real))
        ]
    restored = sp.Add(*(c * _X**i for i, c in enumerate(reversed(values))))
    roots = []
    points = []
    for centre in real:
        eps = sp.Rational(1, 10**45) * max(1, abs(centre))
        points += [centre - eps, centre + eps]
    signs = certified_polynomial_signs(values, points)
    signs = [
        sign if sign is not None else certified_sign(restored.subs(_X, point))
        for sign, point in zip(signs, points)
    ]
    for i, centre in enumerate(real):
        below, above = signs[2 * i], signs[2 * i + 1]
        if below is None or above is None or below * above >= 0:
            raise InvalidArgumentError(
                f"cannot certify the stability boundary near {sp.N(centre, 12)} "
                f"(a root of {consts.restore(f.as_expr())} = 0 that may be repeated); "
                "substitute simpler numbers"
            )
        roots.append(sp.Float(centre, 40))
    return roots


_X = sp.Dummy("x")


def _factors_in(expr: sp.Expr, x: sp.Symbol) -> list[sp.Poly]:
    """Factors of ``expr`` in ``x`` worth having exactly, cheaply.

    Rational coefficients: the full factorisation.  Coefficients in the
    constant generators: factored only up to degree 2 in ``x`` (where the
    roots are then exact); above that, multivariate factoring and gcds in the
    generators take minutes (a quartic in K over two exponentials: 229 s for
    one gcd), so only the powers of ``x`` are split off and the rest goes to
    certified numeric roots.
    """
    poly = sp.Poly(expr, x)
    if poly.degree() == 1:
        return [poly]  # factoring a linear polynomial over the generators only costs time
    if poly.domain.is_ZZ or poly.domain.is_QQ or poly.degree() <= 2:
        return [sp.Poly(f, x) for f, _ in sp.factor_list(expr, x)[1]]
    (power,), rest = poly.terms_gcd()
    return ([sp.Poly(x, x)] if power else []) + [rest]


def _real_roots(expr: sp.Expr, x: sp.Symbol, consts) -> list[sp.Expr]:
    """Real roots of a boundary polynomial in x, exact where possible.

    Factors of degree <= 2 give exact roots (rational functions and square
    roots of the constants); rational factors of higher degree ``CRootOf``;
    others certified 40-digit numbers (:func:`_certified_real_roots`).
    """
    if not expr.has(x):
        return []
    roots = []
    for f in _factors_in(expr, x):
        factor = f.as_expr()
        if f.degree() < 1:
            continue
        if f.degree() == 1:
            a, b = f.all_coeffs()
            roots.append(sp.cancel(-b / a))
        elif f.degree() == 2:
            a, b, c = f.all_coeffs()
            disc = sp.expand(b**2 - 4 * a * c)
            sign = consts.sign(disc)
            if sign is None:
                raise InvalidArgumentError(
                    f"cannot decide the sign of the discriminant of the stability boundary "
                    f"{consts.restore(factor)} = 0; substitute numbers for its symbols"
                )
            if sign >= 0:
                root = sp.sqrt(disc)
                roots += [(-b + root) / (2 * a), (-b - root) / (2 * a)]
        elif f.domain.is_ZZ or f.domain.is_QQ:
            roots.extend(f.real_roots())
        else:
            roots.extend(_certified_real_roots(f, consts))
    return roots


def _stable_set_in_x(P: sp.Expr, z: sp.Symbol, x: sp.Symbol, consts) -> sp.Set:
    # high degree with transcendental constants: the crossings of the circle
    # certified numerically instead of the Hurwitz determinant (minutes in sympy)
    split = _circle_crossings.split(P, z, x, consts)
    if split is not None:

        def stable_at(value):  # coefficients A + value B, never the whole P substituted
            decided = _circle_crossings.schur_at(split, value)
            if decided is not None:
                return decided
            coeffs = [a + value * b for a, b in zip(split.a_exact, split.b_exact)][::-1]
            if all(c == 0 for c in coeffs):
                return False
            return is_schur_stable(coeffs)

    else:

        def stable_at(value):
            coeffs = sp.Poly(P.subs(x, value), z).all_coeffs()
            if all(c == 0 for c in coeffs):
                return False
            return is_schur_stable([consts.restore(c) for c in coeffs])

    candidates = {}
    if split is None:
        for b in _boundary_polynomials(P, z, x):
            for r in _real_roots(b, x, consts):
                value = consts.restore(r)
                candidates[sp.N(value, _DIGITS)] = value
    else:  # P(1), P(-1), the leading coefficient, then the circle, from the coefficients
        crossings = _circle_crossings.crossings(split.a_exact, split.b_exact)
        for value in split.boundary_roots(consts) + crossings:
            candidates[sp.N(value, _DIGITS)] = value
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
    # On a root of P(1), P(-1) or the Hurwitz determinant a root lies on the
    # unit circle (or two sum to zero in the w-plane); where the leading
    # coefficient vanishes a root has gone to infinity (for a loop, 1 + C G
    # is ill-posed there).  Boundary points are therefore never stable.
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
        The parameter to solve for (it ranges over all reals).  ``poly`` is
        read as of its degree ``n`` in ``z``: where the leading coefficient
        vanishes a root is at infinity, so such values are never stable.

    Returns
    -------
    Set
        A union of open intervals, e.g.
        ``Interval.open(0, 1/T)`` for the report's loop.  Endpoints are exact:
        rationals, radicals, or ``CRootOf``.

    Raises
    ------
    InvalidArgumentError
        If ``poly`` is not a polynomial in ``z`` and ``param``, or other symbols
        enter otherwise than through ``param * M``; or if ``param`` is
        declared integer (the set is over the reals: intersect it with
        ``sp.S.Integers`` yourself, e.g. ``stable_interval(...).intersect(
        sp.S.Integers)`` for a numeric set).

    See Also
    --------
    characteristic_polynomial : The polynomial of a closed loop.
    jury_conditions : The z-plane conditions.
    hurwitz_conditions : The w-plane conditions.
    is_schur_stable : The test for numeric coefficients.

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

    A ``Piecewise`` polynomial (one per regime of a symbolic plant
    parameter, from :func:`~derivations.characteristic_polynomial`) gives a
    ``Piecewise`` of sets with the same conditions.
    """
    z = _checks.as_symbol(z, "z")
    param = _checks.as_symbol(param, "param")
    if param == z:
        raise InvalidArgumentError(f"param must be a symbol other than z = {z}")
    if param.is_integer:
        raise InvalidArgumentError(
            f"param {param} is declared integer, but the stable set is computed over the "
            f"reals: declare {param} without integer=True and intersect the result with "
            "sp.S.Integers"
        )
    if isinstance(poly, sp.Piecewise):  # one polynomial per regime (a symbolic damping ratio)
        return sp.Piecewise(*((stable_interval(p, z, param), cond) for p, cond in poly.args))
    P = _checks.exact(poly, "poly")
    P = sp.expand(P)  # not Poly: it rewrites exp(-1/10) as exp(1/10)^-1 (more generators)
    degree = _checks.check_polynomial(P, z, "poly", expanded=True)
    if degree > MAX_DEGREE:
        raise NotExactError(
            f"poly has degree {degree} in {z}: the exact stable set is computed up to degree "
            f"{MAX_DEGREE} (beyond it the boundary polynomials take minutes); decide given "
            "values with is_schur_stable, which takes any degree, or sweep numerically"
        )
    if P.has(sp.I):
        raise InvalidArgumentError(
            f"poly = {P} has complex coefficients; stable_interval needs real ones "
            "(is_schur_stable decides a complex polynomial with numbers)"
        )
    try:
        (P,), consts = abstract_constants([P], variables={z, param})
    except ValueError as exc:
        raise InvalidArgumentError(
            f"poly = {P} is not a polynomial in the parameter {param} (and in {z}): {exc}"
        ) from None
    if not P.is_polynomial(param):
        raise InvalidArgumentError(
            f"poly = {consts.restore(P)} is not a polynomial in the parameter {param}"
        )
    if any(v.free_symbols for v in consts.values.values()):
        # a symbolic time constant: e^(-T/tau) in the coefficients
        return symbolic_stable_set(P, z, param, consts)
    others = sorted(P.free_symbols - {z, param} - consts.symbols, key=str)
    x = sp.Dummy("x", real=True)
    if param not in P.free_symbols:
        if others:
            raise InvalidArgumentError(
                f"poly = {consts.restore(P)} does not contain {param}; it depends on {others}"
            )
        coeffs = [consts.restore(c) for c in sp.Poly(P, z).all_coeffs()]
        return sp.S.Reals if is_schur_stable(coeffs) else sp.S.EmptySet
    if others:
        M = _scaling(P, z, param, others, consts.symbols)
        if M is None:
            raise InvalidArgumentError(
                f"poly = {consts.restore(P)} depends on {', '.join(map(str, others))} other than "
                f"through {param} times a monomial; substitute numbers for them"
            )
        not_positive = [s for s in M.free_symbols if not s.is_positive]
        if not_positive:
            raise InvalidArgumentError(
                f"solving in x = {param}*{M} needs {', '.join(map(str, not_positive))} "
                f"declared positive (sp.Symbol(..., positive=True))"
            )
        # x = param*M; the remaining factor is a positive monomial: drop it
        Px = sp.fraction(sp.together(sp.expand(P.subs(param, x / M))))[0]
        Px = sp.expand(sp.cancel(Px / _common_monomial(sp.expand(Px), others)))
    else:
        M, Px = sp.Integer(1), P.subs(param, x)
    if Px.free_symbols - {z, x} - consts.symbols:
        raise InvalidArgumentError(f"poly = {consts.restore(P)}: could not eliminate {others}")
    return _scale_set(_stable_set_in_x(Px, z, x, consts), 1 / M)


def _common_monomial(expr: sp.Expr, symbols) -> sp.Expr:
    poly = sp.Poly(expr, *symbols)
    lowest = [min(m[i] for m, _ in poly.terms()) for i in range(len(symbols))]
    return sp.Mul(*(s**e for s, e in zip(symbols, lowest)))
