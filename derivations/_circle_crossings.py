"""Where the roots of ``A(z) + x B(z)`` cross the unit circle away from z = +-1, certified.

The exact route to these crossings (:func:`derivations.stable_interval`)
takes the Hurwitz determinant ``Delta_{n-1}`` of the w-plane polynomial and
its real roots in ``x``.  With transcendental coefficients (the ZOH of a
plant with time constants: ``exp(-T/tau)`` in every coefficient) that
determinant grows with the degree until sympy needs minutes for it (degree
5: 80 s; degree 7: no answer in 9 minutes).  For a characteristic polynomial
affine in the parameter there is a short certified route instead
(D-decomposition along the circle, Ogata, *Discrete-Time Control Systems*,
2nd ed., §4-3; Gryazina--Polyak, *Automatica* 42 (2006)):

``A(e^{i theta}) + x B(e^{i theta}) = 0`` with ``x`` real means
``Im[A(e^{i theta}) B(e^{-i theta})] = 0``.  With real coefficients that
imaginary part is ``sum_m d_m sin(m theta) = sin(theta) Q(cos theta)``, where
``Q(c) = sum_m d_m U_{m-1}(c)`` (Chebyshev polynomials of the second kind) is
a polynomial of degree ``< n``.  Each root ``c`` of ``Q`` in ``(-1, 1)`` gives
one crossing, at ``x = -Re[A(z) / B(z)]``, ``z = c + i sqrt(1 - c^2)``.

Every root is found by mpmath at 80 digits and then proved: ``Q`` is
enclosed in interval arithmetic (each coefficient of ``A`` and ``B`` enclosed
from its exact expression) and must change sign across ``c +- 10^-45``.  A
root that cannot be proved so (a double root: the locus touching the circle)
is refused with :class:`~derivations.errors.NotExactError`, never dropped.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mpmath
import sympy as sp

from ._constants import _interval, _Unsupported, interval_precision
from .errors import NotExactError

__all__ = ["Split", "crossings", "interval_jury", "schur_at", "split"]

#: the certified route is taken from this degree in z on (below it the exact route is fast)
MIN_DEGREE = 5
_DIGITS = 40  # digits of each returned crossing
_WORK = 90  # working digits for the roots
_EPS = sp.Rational(1, 10**45)  # half-width of the sign-change bracket, relative


def _split(P: sp.Expr, z: sp.Symbol, x: sp.Symbol, consts):
    """``(a, b)``: coefficient lists (lowest power first) with ``P = A(z) + x B(z)``, or None.

    One ``Poly`` over QQ in ``z``, ``x`` and every generator (building a Poly
    whose domain holds the generators costs seconds at degree 8).
    """
    gens = sorted(consts.symbols, key=str)
    poly = sp.Poly(P, z, x, *gens)
    if poly.degree(x) != 1:
        return None
    n = poly.degree(z)
    a: list[list[sp.Expr]] = [[] for _ in range(n + 1)]
    b: list[list[sp.Expr]] = [[] for _ in range(n + 1)]
    for (i, j, *rest), c in poly.terms():
        (a if j == 0 else b)[i].append(c * sp.Mul(*(g**e for g, e in zip(gens, rest))))
    return [sp.Add(*t) for t in a], [sp.Add(*t) for t in b]


@dataclass(frozen=True)
class Split:
    """``P = A(z) + x B(z)``: coefficients lowest power first, abstract and exact."""

    a: list  # in the generators of ``consts``
    b: list
    a_exact: list  # constants put back
    b_exact: list
    _enclosures: dict = field(default_factory=dict, compare=False)  # bits -> (a, b) intervals

    def enclosures(self, bits: int, iv):
        """The coefficients enclosed in intervals at ``bits`` (computed once per precision)."""
        if bits not in self._enclosures:
            self._enclosures[bits] = (
                [_interval(c, iv) for c in self.a_exact],
                [_interval(c, iv) for c in self.b_exact],
            )
        return self._enclosures[bits]

    def boundary_roots(self, consts) -> list[sp.Expr]:
        """The real values of ``x`` where ``P(1)``, ``P(-1)`` or the leading coefficient vanish.

        Each is ``-c_0 / c_1`` of a linear polynomial in ``x``, exact: a
        rational number when ``c_1`` divides ``c_0`` in the generators (the
        ZOH's ``P(1)``: minus the inverse DC gain), else the quotient as it is
        (``sp.cancel`` of such quotients costs seconds and shortens nothing).
        """
        gens = sorted(consts.symbols, key=str)
        a, b = self.a, self.b
        pairs = [
            (sp.Add(*a), sp.Add(*b)),
            (
                sp.Add(*(c * (-1) ** i for i, c in enumerate(a))),
                sp.Add(*(c * (-1) ** i for i, c in enumerate(b))),
            ),
            (a[-1], b[-1]),
        ]
        roots = []
        for c0, c1 in pairs:
            c1 = sp.expand(c1)
            if c1 == 0:
                continue  # no root in x (or the boundary holds for every x)
            c0 = sp.expand(c0)
            num, den = sp.Poly(-c0, *gens, domain="QQ"), sp.Poly(c1, *gens, domain="QQ")
            quotient, remainder = sp.div(num, den)
            if remainder.is_zero:
                roots.append(consts.restore(quotient.as_expr()))
            else:
                roots.append(consts.restore(-c0) / consts.restore(c1))
        return roots


def split(P: sp.Expr, z: sp.Symbol, x: sp.Symbol, consts) -> Split | None:
    """``P = sum a_i z^i + x sum b_i z^i`` as a :class:`Split`; or None.

    None when the certified route does not apply: no transcendental constant,
    a symbolic one, degree below :data:`MIN_DEGREE` in ``z``, or ``P`` not
    affine in ``x``.
    """
    if not consts.values or any(v.free_symbols for v in consts.values.values()):
        return None
    parts = _split(P, z, x, consts)
    if parts is None or len(parts[0]) - 1 < MIN_DEGREE:
        return None
    a, b = parts
    return Split(a, b, [consts.restore(c) for c in a], [consts.restore(c) for c in b])


def schur_at(split: Split, value) -> bool | None:
    """Whether ``A + value B`` is Schur-stable, by the Schur--Cohn (Jury) reduction on enclosures.

    The coefficients' enclosures are shared by every ``value`` (one walk of
    each exact coefficient per precision).  True or False when proved at up
    to 1024 bits; None when undecided or a constant cannot be enclosed.
    """
    bits = 128
    while bits <= 1024:
        with interval_precision(bits) as iv:
            try:
                a, b = split.enclosures(bits, iv)
            except _Unsupported:
                return None
            v = _interval(value, iv)  # a rational sample of stable_interval
            coeffs = [p + v * q for p, q in zip(a, b)][::-1]  # highest power first
            while coeffs and coeffs[0].a == 0 and coeffs[0].b == 0:
                coeffs = coeffs[1:]
            if not coeffs or (coeffs[0].a <= 0 <= coeffs[0].b):
                return None  # the leading coefficient may vanish: leave it to the exact test
            decided = interval_jury(coeffs)
            if decided is not None:
                return decided
        bits *= 2
    return None


def interval_jury(coeffs: list) -> bool | None:
    """The Jury (Schur--Cohn) reduction on interval coefficients (highest power first).

    True when every margin ``a_n^2 - a_0^2`` is proved positive, False when
    one is proved negative, None when an enclosure holds zero (more bits
    may decide it).
    """
    if coeffs[0].b < 0:
        coeffs = [-c for c in coeffs]
    while len(coeffs) > 1:
        margin = coeffs[0] * coeffs[0] - coeffs[-1] * coeffs[-1]
        if margin.b < 0:
            return False
        if not margin.a > 0:
            return None
        lead, last = coeffs[0], coeffs[-1]
        coeffs = [lead * p - last * q for p, q in zip(coeffs, reversed(coeffs))][:-1]
    return True


def _chebyshev_u(m: int) -> list[int]:
    """Coefficients of ``U_m`` (lowest power first), integers."""
    u_prev, u = [1], [0, 2]  # U_0, U_1
    if m == 0:
        return u_prev
    for _ in range(m - 1):
        nxt = [0] + [2 * c for c in u]
        for i, c in enumerate(u_prev):
            nxt[i] -= c
        u_prev, u = u, nxt
    return u


def _q_coefficients(a, b):
    """Power-basis coefficients of ``Q`` (lowest first) from the coefficient lists ``a``, ``b``.

    Works on any ring whose elements support ``+``, ``-`` and ``*`` (mpf or iv.mpf).
    """
    n = len(a) - 1
    zero = a[0] * 0
    d = {}
    for j, aj in enumerate(a):
        for k, bk in enumerate(b):
            m = j - k
            if m == 0:
                continue
            term = aj * bk
            if m > 0:
                d[m] = d.get(m, zero) + term
            else:
                d[-m] = d.get(-m, zero) - term
    q = [zero] * max(n, 1)
    for m, dm in d.items():
        for i, c in enumerate(_chebyshev_u(m - 1)):
            if c:
                q[i] = q[i] + dm * c
    return q


def _horner(coeffs, c):
    value = coeffs[-1] * 0
    for q in reversed(coeffs):
        value = value * c + q
    return value


def crossings(a_exact: list, b_exact: list) -> list[sp.Float]:
    """The values of ``x`` at which a root of ``A + x B`` crosses the circle at ``z != +-1``.

    ``a_exact``, ``b_exact`` are the exact coefficients (lowest power first),
    as :func:`split` returns them.

    Each is a 40-digit number within ``10^-40`` (relative) of the true value.

    Raises
    ------
    NotExactError
        If a crossing cannot be proved (a double root of ``Q``, or a root
        that mpmath cannot separate).
    """
    with mpmath.workdps(_WORK):
        a = [mpmath.mpf(sp.N(c, _WORK + 10)) for c in a_exact]
        b = [mpmath.mpf(sp.N(c, _WORK + 10)) for c in b_exact]
        q = _q_coefficients(a, b)
        while len(q) > 1 and q[-1] == 0:
            q.pop()
        scale = max(abs(c) for c in q)
        if scale == 0 or len(q) == 1:
            return []  # Im[A conj B] == 0 on the circle: no isolated crossing
        try:
            roots = mpmath.polyroots(list(reversed(q)), maxsteps=500, extraprec=4 * _WORK)
        except mpmath.libmp.NoConvergence:
            raise NotExactError(
                "the unit-circle crossings of the characteristic polynomial could not be "
                "separated numerically; substitute simpler numbers for its constants"
            ) from None
        candidates = []
        for r in roots:
            r = mpmath.mpc(r)
            if abs(r.imag) > mpmath.mpf(10) ** -30 * max(1, abs(r.real)):
                if abs(r.imag) < mpmath.mpf(10) ** -12 and abs(r.real) < 1:
                    raise NotExactError(
                        f"a near-double crossing of the unit circle at cos(theta) = "
                        f"{mpmath.nstr(r.real, 12)} cannot be certified; substitute simpler "
                        "numbers for the plant's constants"
                    )
                continue
            if -1 < r.real < 1:
                candidates.append(sp.Rational(mpmath.nstr(r.real, _WORK - 10, strip_zeros=False)))
    _certify(a_exact, b_exact, candidates)
    out = []
    with mpmath.workdps(_WORK):
        for c in candidates:
            cm = mpmath.mpf(sp.N(c, _WORK))
            zc = mpmath.mpc(cm, mpmath.sqrt(1 - cm * cm))
            bz = mpmath.polyval(list(reversed(b)), zc)
            if abs(bz) < mpmath.mpf(10) ** (-_WORK // 2):
                continue  # A and B vanish together there: no finite crossing gain
            value = -(mpmath.polyval(list(reversed(a)), zc) / bz).real
            out.append(sp.Float(mpmath.nstr(value, _DIGITS + 5), _DIGITS))
    return out


def _certify(a_exact, b_exact, candidates) -> None:
    """Prove a sign change of ``Q`` across each candidate, in interval arithmetic."""
    if not candidates:
        return
    bits = 256
    while bits <= 2048:
        with interval_precision(bits) as iv:
            try:
                a = [_interval(c, iv) for c in a_exact]
                b = [_interval(c, iv) for c in b_exact]
            except _Unsupported:
                raise NotExactError(
                    "a coefficient of the characteristic polynomial cannot be enclosed in "
                    "interval arithmetic, so its unit-circle crossings cannot be certified"
                ) from None
            q = _q_coefficients(a, b)
            undecided = False
            for c in candidates:
                eps = _EPS * max(1, abs(c))
                lo = _horner(q, _interval(c - eps, iv))
                hi = _horner(q, _interval(c + eps, iv))
                if lo.a > 0 or lo.b < 0:
                    if (hi.a > 0 or hi.b < 0) and (lo.a > 0) == (hi.a > 0):
                        raise NotExactError(
                            f"the locus touches the unit circle at cos(theta) = "
                            f"{sp.N(c, 12)} without crossing it (a double root), or two "
                            "crossings lie too close to separate; substitute simpler numbers"
                        )
                    if not (hi.a > 0 or hi.b < 0):
                        undecided = True
                else:
                    undecided = True
            if not undecided:
                return
        bits *= 2
    raise NotExactError(
        "the unit-circle crossings of the characteristic polynomial could not be certified "
        "within 2048 bits; substitute simpler numbers for its constants"
    )
