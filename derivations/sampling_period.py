"""The stable range of the sampling period itself, certified.

With a time constant in the plant the period ``T`` sits inside
exponentials: the characteristic polynomial of ``K/(s (tau s + 1))`` under P
control holds ``e^{-T/tau}`` next to powers of ``T``.  Its stable set in ``T``
is then not a set of roots of polynomials, and :func:`stable_interval`
(which solves for a parameter entering polynomially) does not apply.

:func:`stable_sampling_periods` decides it with proofs instead of samples:

* Jury's conditions (Ogata, *Discrete-Time Control Systems*, 2nd ed., §4-3)
  on the generic polynomial, written as ``f_i(T) > 0`` (each ``|a| < b`` as
  ``b - a > 0`` and ``b + a > 0``, each ``|b| > |c|`` as ``b^2 - c^2 > 0``);
  all hold iff every root lies in ``|z| < 1``;
* every zero of every ``f_i`` in the search range isolated in interval
  arithmetic (mpmath's ``iv``): a subinterval where the enclosure of ``f_i``
  excludes 0 holds no zero; one where the enclosure of ``f_i'`` excludes 0 holds
  at most one, and exactly one when the certified signs at its ends differ
  (intermediate value theorem); that bracket is then halved to the
  tolerance;
* near ``T = 0``, where the loop degenerates (every pole tends to ``z = 1``
  and the ``f_i`` vanish), Taylor's theorem with the Lagrange remainder:
  with ``m`` the order of the first derivative not zero at 0 (decided
  exactly), ``f(T)/T^m`` lies in ``f^(m)(0)/m! + [0, eps] f^(m+1)([0, eps])/(m+1)!``
  on ``(0, eps]``; when that excludes 0 the sign is proved there;
* between the brackets the answer is read off each ``f_i`` at one rational
  point (certified sign).

A polynomial in ``T`` without exponentials goes to :func:`stable_interval`
and its endpoints are exact.
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath
import sympy as sp

from . import _checks
from ._constants import _interval, _Unsupported, interval_precision
from .errors import InvalidArgumentError, NotExactError
from .jury import jury_conditions
from .stability import stable_interval

__all__ = ["CertifiedEndpoint", "StablePeriods", "stable_sampling_periods"]

_TAYLOR_ORDER = 12  # highest order of the first nonzero derivative at T = 0
_MAX_SPLITS = 200_000  # subintervals examined before giving up
DEFAULT_TOLERANCE = sp.Rational(1, 10**12)


@dataclass(frozen=True)
class CertifiedEndpoint:
    """An endpoint known to lie in ``[low, high]`` (``low == high``: exact)."""

    low: sp.Expr
    high: sp.Expr

    @property
    def value(self) -> sp.Expr:
        """The midpoint of the enclosure (the endpoint itself when exact)."""
        return self.low if self.low == self.high else (self.low + self.high) / 2

    @property
    def exact(self) -> bool:
        """Whether the endpoint is known exactly."""
        return self.low == self.high

    def __float__(self) -> float:
        return float(self.value)


@dataclass(frozen=True)
class StablePeriods:
    """The stable periods in the search range ``(lower, upper]``.

    Attributes
    ----------
    intervals : tuple of (CertifiedEndpoint, CertifiedEndpoint)
        The stable open intervals, in increasing order.  An endpoint equal to
        the search bound ``upper`` means "stable up to the end of the search",
        not that the loop turns unstable there.
    lower, upper : Expr
        The search range.
    conditions : tuple of Expr
        The functions ``f_i(T)``; stable iff all are positive.
    tolerance : Expr
        Largest width of an endpoint's enclosure.
    """

    intervals: tuple
    lower: sp.Expr
    upper: sp.Expr
    conditions: tuple
    tolerance: sp.Expr

    def as_set(self) -> sp.Set:
        """The union of ``Interval.open(start.value, end.value)``."""
        return sp.Union(*(sp.Interval.open(a.value, b.value) for a, b in self.intervals))

    def contains(self, T_value) -> bool | None:
        """True/False when ``T_value`` is certainly in or out; None inside an enclosure."""
        t = _checks.exact(T_value, "T_value")
        if not (self.lower < t <= self.upper):
            return None
        for a, b in self.intervals:
            if a.low <= t <= a.high or b.low <= t <= b.high:
                return None if not (t == b.high == self.upper) else True
            if a.high < t < b.low:
                return True
        return False


# --- interval evaluation of f(T) ---------------------------------------------


def _enclose(expr, T, X, iv, cache):
    """Enclosure of ``expr`` for ``T`` in the interval ``X``."""
    if expr == T:
        return X
    hit = cache.get(expr)
    if hit is not None:
        return hit
    if not expr.has(T):
        value = _interval(expr, iv)
    elif expr.is_Add:
        value = iv.mpf(0)
        for a in expr.args:
            value += _enclose(a, T, X, iv, cache)
    elif expr.is_Mul:
        value = iv.mpf(1)
        for a in expr.args:
            value *= _enclose(a, T, X, iv, cache)
    elif expr.is_Pow and expr.exp.is_Integer:
        base = _enclose(expr.base, T, X, iv, cache)
        n = int(expr.exp)
        value = base**n if n >= 0 else 1 / base ** (-n)
    elif isinstance(expr, sp.exp):
        value = iv.exp(_enclose(expr.args[0], T, X, iv, cache))
    else:
        raise _Unsupported(expr)
    cache[expr] = value
    return value


class _Function:
    """``f(T)`` and its derivative, enclosed on intervals at a fixed precision."""

    def __init__(self, expr, T, bits):
        self.expr, self.T, self.bits = expr, T, bits
        self.slope = sp.diff(expr, T)

    def enclose(self, expr, low, high):
        with interval_precision(self.bits) as iv:
            X = iv.mpf([_mpf(low, iv), _mpf(high, iv)]) if low != high else _mpf(low, iv)
            try:
                return _enclose(expr, self.T, X, iv, {})
            except ZeroDivisionError:
                return None

    def sign(self, expr, low, high) -> int | None:
        value = self.enclose(expr, low, high)
        if value is None:
            return None
        if value.a > 0:
            return 1
        if value.b < 0:
            return -1
        return None

    def point_sign(self, t) -> int | None:
        """Certified sign of ``f(t)``; precision raised to 4096 bits before giving up."""
        bits = self.bits
        while bits <= 4096:
            with interval_precision(bits) as iv:
                value = _enclose(self.expr, self.T, _mpf(t, iv), iv, {})
            if value.a > 0:
                return 1
            if value.b < 0:
                return -1
            bits *= 2
        return None


def _mpf(r, iv):
    r = sp.Rational(r)
    return iv.mpf(int(r.p)) / iv.mpf(int(r.q))


def _taylor_start(f: sp.Expr, T: sp.Symbol, fn: _Function, upper) -> tuple[sp.Expr, int]:
    """``(eps, sign)``: ``f`` has the sign ``sign`` on ``(0, eps]``, proved by Taylor."""
    derivative, m = f, 0
    while True:
        c = sp.simplify(derivative.subs(T, 0))
        if c != 0:
            break
        m += 1
        if m > _TAYLOR_ORDER:
            raise NotExactError(
                f"the condition {_checks.shorten(f)} vanishes to order > {_TAYLOR_ORDER} at "
                "T = 0 (or identically): give lower > 0"
            )
        derivative = sp.diff(derivative, T)
    from ._constants import certified_sign  # noqa: PLC0415

    sign = certified_sign(c)
    if sign is None or sign == 0:  # pragma: no cover  (c is a nonzero exact constant)
        raise NotExactError(f"the sign of {c} at T = 0 could not be proved")
    leading = c / sp.factorial(m)
    remainder = sp.diff(derivative, T) / sp.factorial(m + 1)
    eps = sp.Rational(upper)
    for _ in range(200):
        with interval_precision(fn.bits) as iv:
            R = fn.enclose(remainder, 0, eps)
            if R is not None:
                total = _interval(leading, iv) + R * iv.mpf([0, _mpf(eps, iv)])
                if total.a > 0 or total.b < 0:
                    return eps, sign
        eps /= 2
    raise NotExactError(  # pragma: no cover
        f"could not prove the sign of {_checks.shorten(f)} near T = 0"
    )


def _zeros(fn: _Function, low, high, tolerance, budget) -> list[tuple]:
    """Brackets ``(a, b)``, ``b - a <= tolerance``, each holding exactly one zero of ``f``."""
    found, stack = [], [(low, high)]
    while stack:
        budget[0] += 1
        if budget[0] > _MAX_SPLITS:
            raise NotExactError(
                "too many subintervals: a condition touches zero without crossing (a double "
                "root) or the range is too wide; narrow the search range"
            )
        a, b = stack.pop()
        if fn.sign(fn.expr, a, b) is not None:
            continue
        if fn.sign(fn.slope, a, b) is not None:
            sa, sb = fn.point_sign(a), fn.point_sign(b)
            if sa is not None and sb is not None:
                if sa != sb:
                    found.append(_refine(fn, a, b, sa, tolerance))
                continue
        if b - a < tolerance / 2**20:
            raise NotExactError(
                f"a condition has a zero of even order (or several) near T = {float(a):.15g}: "
                "its sign change cannot be certified"
            )
        mid = (a + b) / 2
        stack += [(mid, b), (a, mid)]
    return sorted(found)


def _refine(fn, a, b, sa, tolerance) -> tuple:
    while b - a > tolerance:
        mid = (a + b) / 2
        s = fn.point_sign(mid)
        if s is None:  # the zero is at mid to 4096 bits: try beside it
            mid = a + (b - a) * sp.Rational(17, 32)
            s = fn.point_sign(mid)
            if s is None:  # pragma: no cover
                break
        a, b = (mid, b) if s == sa else (a, mid)
    return (a, b)


def _functions(P: sp.Expr, z: sp.Symbol) -> list[sp.Expr]:
    """Jury's conditions of ``P`` as expressions that must all be positive."""
    poly = sp.Poly(P, z)
    n = poly.degree()
    a = sp.symbols(f"a0:{n + 1}", real=True)
    generic = sp.Add(*(c * z ** (n - i) for i, c in enumerate(a)))
    lead = sp.Symbol("lead", positive=True)
    generic = generic.subs(a[0], lead)
    values = dict(zip((lead, *a[1:]), poly.all_coeffs()))
    out = []
    for c in jury_conditions(generic, z):
        if isinstance(c, sp.StrictLessThan):
            small, big = c.lhs, c.rhs
        else:
            big, small = c.lhs, c.rhs
        if isinstance(small, sp.Abs) and isinstance(big, sp.Abs):
            parts = [big.args[0] ** 2 - small.args[0] ** 2]
        elif isinstance(small, sp.Abs):
            parts = [big - small.args[0], big + small.args[0]]
        else:
            parts = [big - small]
        out += [sp.expand(e.subs(values)) for e in parts]
    return out


def stable_sampling_periods(
    poly, z, T, upper, *, lower=0, tolerance=DEFAULT_TOLERANCE
) -> StablePeriods:
    """The periods ``T`` in ``(lower, upper]`` at which every root of ``poly`` has ``|z| < 1``.

    Parameters
    ----------
    poly : Expr
        The characteristic polynomial in ``z``; its coefficients are
        expressions in ``T`` (sums, products, integer powers, ``exp``) and
        numbers, the leading one a nonzero number (as from
        :func:`characteristic_polynomial` with numbers for every symbol but
        ``T``).
    z, T : Symbol
    upper : Expr
        The end of the search range (a positive number); nothing is claimed
        beyond it.
    lower : Expr
        Its start (default 0: the range is ``(0, upper]``).
    tolerance : Expr
        Largest width of the enclosure of an endpoint (default ``1e-12``).

    Returns
    -------
    StablePeriods
        The stable open intervals with certified endpoints; exact endpoints
        when ``poly`` is a polynomial in ``T``.

    Raises
    ------
    NotExactError
        If a condition touches zero without changing sign (a double root
        whose crossing cannot be certified), or vanishes identically.
    InvalidArgumentError
        If ``poly`` holds symbols other than ``z`` and ``T``, functions of
        ``T`` other than ``exp``, or a leading coefficient depending on ``T``.

    See Also
    --------
    stable_interval : A parameter entering polynomially, exactly.
    period_from_crossover : The rule of thumb for T.

    Notes
    -----
    Jury's test (Ogata, *Discrete-Time Control Systems*, 2nd ed., §4-3);
    the zeros isolated by interval arithmetic with the monotonicity test
    (R. E. Moore, R. B. Kearfott, M. J. Cloud, *Introduction to Interval
    Analysis*, SIAM 2009, ch. 8); Franklin--Powell--Workman, *Digital
    Control of Dynamic Systems*, 3rd ed., §11.4 on choosing T.

    Examples
    --------
    >>> import sympy as sp
    >>> from derivations import characteristic_polynomial, zoh_discretize
    >>> s, z = sp.symbols('s z'); T = sp.Symbol('T', positive=True)
    >>> G = zoh_discretize(2 / (s * (s / 10 + 1)), s, z, T, delay=1)
    >>> r = stable_sampling_periods(characteristic_polynomial(1, G, z), z, T, 2)
    >>> [(float(a), round(float(b), 9)) for a, b in r.intervals]
    [(0.0, 0.480917537)]
    >>> stable_sampling_periods(z**2 - z + 3*T, z, T, 2).intervals[0][1].value   # 1/(gT) exact
    1/3
    """
    z = _checks.as_symbol(z, "z")
    T = _checks.as_symbol(T, "T")
    upper = _checks.exact(upper, "upper")
    lower = _checks.exact(lower, "lower")
    tolerance = _checks.exact(tolerance, "tolerance")
    for name, v in (("upper", upper), ("lower", lower), ("tolerance", tolerance)):
        if not (v.is_Rational or v.is_Float):
            raise InvalidArgumentError(f"{name} must be a rational or float number, got {v}")
    if not (0 <= lower < upper) or not tolerance > 0:
        raise InvalidArgumentError(
            f"need 0 <= lower < upper and tolerance > 0, got {lower}, {upper}, {tolerance}"
        )
    lower, upper, tolerance = (sp.Rational(v) for v in (lower, upper, tolerance))
    P = sp.expand(_checks.exact(poly, "poly"))
    _checks.check_polynomial(P, z, "poly", expanded=True)
    extra = P.free_symbols - {z, T}
    if extra:
        raise InvalidArgumentError(
            f"poly holds {', '.join(sorted(map(str, extra)))} besides {z} and {T}: substitute "
            "numbers for them"
        )
    coeffs = sp.Poly(P, z).all_coeffs()
    if coeffs[0].has(T) or coeffs[0].is_zero:
        raise InvalidArgumentError(
            f"the leading coefficient {coeffs[0]} of poly must be a nonzero number"
        )
    if coeffs[0].is_negative:
        P = -P
    if P.is_polynomial(T) and not P.has(sp.exp):
        return _exact(P, z, T, lower, upper, tolerance)
    functions = _functions(P, z)
    bits = max(128, int(-mpmath.log(float(tolerance), 2)) + 96)
    budget = [0]
    brackets = []
    signs_at_start = []
    try:
        for f in functions:
            if f.is_number:
                if not f > 0:
                    return StablePeriods((), lower, upper, tuple(functions), tolerance)
                continue
            fn = _Function(f, T, bits)
            start = lower
            if lower == 0:
                start, _ = _taylor_start(f, T, fn, upper)
            brackets += _zeros(fn, sp.Rational(start), sp.Rational(upper), tolerance, budget)
            signs_at_start.append(fn)
    except _Unsupported as exc:
        raise InvalidArgumentError(
            f"poly holds {exc.args[0]}: only sums, products, integer powers and exp of {T} "
            "are supported"
        ) from None
    merged = _merge(sorted(brackets))
    cuts = [lower, *[v for br in merged for v in br], upper]
    intervals, open_start = [], None
    fns = [_Function(f, T, bits) for f in functions if not f.is_number]
    for i in range(0, len(cuts) - 1, 2):
        a, b = cuts[i], cuts[i + 1]
        t = (a + b) / 2
        signs = [fn.point_sign(t) for fn in fns]
        if None in signs:  # pragma: no cover  (no zero lies between brackets)
            raise NotExactError(f"the sign of a condition at T = {t} could not be proved")
        stable = all(s is not None and s > 0 for s in signs)
        left = CertifiedEndpoint(a, a) if i == 0 else CertifiedEndpoint(cuts[i - 1], a)
        if stable and open_start is None:
            open_start = left
        if not stable and open_start is not None:
            intervals.append((open_start, left))
            open_start = None
    if open_start is not None:
        intervals.append((open_start, CertifiedEndpoint(upper, upper)))
    return StablePeriods(tuple(intervals), lower, upper, tuple(functions), tolerance)


def _merge(brackets):
    merged = []
    for a, b in brackets:
        if merged and a <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(b, merged[-1][1]))
        else:
            merged.append((a, b))
    return merged


def _exact(P, z, T, lower, upper, tolerance) -> StablePeriods:
    t = sp.Dummy("t", real=True)
    S = stable_interval(P.subs(T, t), z, t).intersect(sp.Interval.Lopen(lower, upper))
    pieces = S.args if isinstance(S, sp.Union) else (() if S is sp.S.EmptySet else (S,))
    intervals = []
    for piece in pieces:
        if isinstance(piece, sp.Interval) and piece.measure != 0:
            intervals.append(
                (
                    CertifiedEndpoint(piece.start, piece.start),
                    CertifiedEndpoint(piece.end, piece.end),
                )
            )
    return StablePeriods(tuple(intervals), lower, upper, (), tolerance)
