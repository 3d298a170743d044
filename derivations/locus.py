"""Features of the root locus in z of the loop ``K L(z)``, exact.

The closed-loop poles are the roots of ``D(z) + K N(z)`` (``L = N/D``) as the
gain ``K`` runs over ``(0, oo)``.  On the locus ``K = -D(z)/N(z)``, so

* a *breakaway* or *break-in* point is a real root of ``dK/dz = 0``, i.e.
  of ``D'N - DN'``, with ``K > 0`` there -- breakaway where ``K`` has a
  local maximum along the real axis (two branches leave it), break-in where
  it has a minimum;
* a *unit-circle crossing* is ``z = e^{+-i theta}`` with ``-D/N`` real and
  positive there: ``Im D conj N = sin(theta) B(cos theta) = 0``, the
  polynomials of :mod:`derivations.frequency` with ``D`` and ``N`` swapped;
* ``n - m`` branches go to infinity along *asymptotes* at angles
  ``(2k + 1) pi/(n - m)`` from the *centroid* ``(sum p - sum q)/(n - m)``
  (read off the coefficients: no roots needed);
* the *departure* angle at a pole ``p`` of multiplicity ``r`` is
  ``(pi + arg N(p) - arg D^(r)(p) + 2 pi k)/r``, the *arrival* angle at a
  zero ``q`` of multiplicity ``r`` is ``(pi + arg D(q) - arg N^(r)(q) + 2 pi k)/r``
  (the angle condition near ``p`` or ``q``; for a simple pole this is
  ``180 deg + sum arg(p - q_i) - sum_{k != j} arg(p - p_k)``).

Every number is exact (rational, radicals, ``cos(k pi/n)``, ``CRootOf``) when
the coefficients are rational; with transcendental coefficients every
number is a 40-digit ``Float`` checked by two roundings of the coefficients
(:func:`derivations.frequency.twice_rounded`).

References: Ogata, *Discrete-Time Control Systems*, 2nd ed., ch. 4 (root
locus in the z-plane); Franklin, Powell & Workman, *Digital Control of
Dynamic Systems*, 3rd ed., ch. 7.
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath
import sympy as sp

from . import _checks
from ._root_separation import certified_simple_roots
from .errors import NotExactError
from .frequency import (
    _X,
    _algebraic,
    _cos_polynomials,
    _loop,
    _numeric,
    _real_roots,
    _split_gain,
    _tidy,
    _value,
    agree,
    real_axis_points,
    sign_of,
    twice_rounded,
)

__all__ = ["LocusFeatures", "root_locus_features"]

_DIGITS = 40


@dataclass(frozen=True)
class LocusFeatures:
    """Features of the root locus of ``K L(z)``, K > 0 (see :func:`root_locus_features`).

    Attributes
    ----------
    breakaway : tuple of (z, K)
        Real points where two branches leave the real axis, with their gain.
    break_in : tuple of (z, K)
        Real points where two branches join the real axis, with their gain.
    unit_circle : tuple of (theta, K)
        Crossings of the unit circle at ``z = e^{+-i theta}``, theta in
        ``[0, pi]`` [rad], with the gain there; ascending in K.  The smallest
        such K is the upper end of the stable gains when the open loop is stable
        from K = 0.
    asymptote_angles : tuple
        Angles [rad] of the ``n - m`` asymptotes, in ``(0, 2 pi)``.
    centroid : Expr or None
        Where the asymptotes meet (None when ``n = m``).
    departure : tuple of (pole, angles)
        Departure angles [rad] in ``(-pi, pi]`` at each complex pole (upper half-plane;
        the conjugate's are the negatives).
    arrival : tuple of (zero, angles)
        Arrival angles [rad] in ``(-pi, pi]`` at each complex zero (upper half-plane).
    """

    breakaway: tuple
    break_in: tuple
    unit_circle: tuple
    asymptote_angles: tuple
    centroid: sp.Expr | None
    departure: tuple
    arrival: tuple


def _sorted(values):
    return sorted(values, key=lambda v: _numeric(v[0] if isinstance(v, tuple) else v))


def _poly_roots(P: sp.Poly, z) -> list[tuple[sp.Expr, int]]:
    """Roots of ``P`` with multiplicities: exact, or certified 40-digit numbers."""
    if P.degree() < 1:
        return []
    coeffs = P.all_coeffs()
    if all(c.is_Rational for c in coeffs):
        out = []
        for f, r in sp.factor_list(P.as_expr(), z)[1]:
            f = sp.Poly(f, z)
            found = sp.roots(f, z) if f.degree() <= 2 else {}
            if sum(found.values()) != f.degree():
                found = {root: 1 for root in f.all_roots()}
            out += [(root, r * mult) for root, mult in found.items()]
        return out
    (power,), P = P.terms_gcd()
    P = sp.Poly(P, z)
    zero = [(sp.Integer(0), power)] if power else []
    if P.degree() < 1:
        return zero
    coeffs = P.all_coeffs()
    if not certified_simple_roots(coeffs):
        raise NotExactError(
            f"cannot certify the roots of {P.as_expr()} (repeated roots?); give the loop "
            "rational coefficients, or use numpy.roots / python-control's root_locus_map"
        )
    with mpmath.workdps(_DIGITS + 20):
        values = [mpmath.mpmathify(sp.N(c, _DIGITS + 40)) for c in coeffs]
        found = mpmath.polyroots(values, maxsteps=400, extraprec=8 * _DIGITS)
        out = []
        for r in found:
            re, im = mpmath.re(r), mpmath.im(r)
            if abs(im) <= mpmath.mpf(10) ** -30 * max(1, abs(re)):  # real coefficients
                im = 0
            out.append(
                (
                    sp.Float(str(re), _DIGITS) + sp.I * sp.Float(str(im), _DIGITS)
                    if im
                    else sp.Float(str(re), _DIGITS),
                    1,
                )
            )
        return zero + out


def _angle(w) -> sp.Expr:
    """``arg w`` in ``(-pi, pi]``, exact."""
    re, im = sp.expand_complex(w).as_real_imag()
    if re.has(sp.Float) or im.has(sp.Float):
        with mpmath.workdps(_DIGITS + 10):
            value = mpmath.atan2(mpmath.mpf(str(sp.N(im, 50))), mpmath.mpf(str(sp.N(re, 50))))
            return sp.Float(str(value), _DIGITS)
    return sp.atan2(sp.radsimp(im), sp.radsimp(re))


def _wrap(angle) -> sp.Expr:
    """An angle in ``(-pi, pi]``."""
    value = _numeric(angle)
    turns = sp.ceiling((value - sp.pi.evalf(50)) / (2 * sp.pi.evalf(50)))
    out = angle - 2 * sp.pi * turns
    return sp.Float(sp.N(out, _DIGITS + 10), _DIGITS) if out.has(sp.Float) else out


def _end_angles(roots, here: sp.Poly, other: sp.Poly, z):
    """Departure (poles: here = D, other = N) or arrival (zeros: here = N, other = D) angles."""
    out = []
    for root, r in roots:
        im = sp.im(root) if not root.is_real else 0
        if root.is_real or (im != 0 and _numeric(im) <= 0):
            continue
        deriv = here.diff(z, r) if r > 1 else here.diff(z)
        a = sp.expand(other.as_expr().subs(z, root))
        b = sp.expand(deriv.as_expr().subs(z, root))
        base = sp.pi + _angle(a) - _angle(b)
        angles = tuple(_wrap((base + 2 * sp.pi * k) / r) for k in range(r))
        out.append((root, angles))
    return tuple(out)


def root_locus_features(L, z) -> LocusFeatures:
    """Breakaway and break-in points, unit-circle crossings, asymptotes and end angles of ``K L(z)``.

    Parameters
    ----------
    L : Expr
        The loop without its gain: the closed-loop poles are the roots of
        ``D(z) + K N(z)``, ``L = N/D``, for ``K > 0``.  Proper, real
        coefficients (numbers, ``exp(-1/2)``, ...).  Symbols may enter only
        through a positive factor ``c`` (``L = c L0(z)``, e.g. ``T/(z (z - 1))``
        with ``T`` positive); the gains returned are then values of ``K``
        that hold ``c`` (``1/(4 T)``).
    z : Symbol

    Returns
    -------
    LocusFeatures

    Raises
    ------
    NotExactError
        Symbols other than a positive factor; roots that cannot be certified.

    See Also
    --------
    margins : The margins of the same loop.
    stable_interval : The stable gains.

    Notes
    -----
    Ogata, *Discrete-Time Control Systems*, 2nd ed., ch. 4 (root-locus rules in
    z, which are those of the s-plane; the stability boundary is the unit circle);
    Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, ch. 7.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z')
    >>> f = root_locus_features(1/(z*(z - 1)), z)      # the report's loop: K = gT
    >>> f.breakaway, f.unit_circle
    (((1/2, 1/4),), ((pi/3, 1),))
    >>> f.asymptote_angles, f.centroid
    ((pi/2, 3*pi/2), 1/2)
    """
    c, L0 = _split_gain(_checks.exact(L, "L"), _checks.as_symbol(z, "z"))
    z, _, N, D = _loop(L0, z)
    return twice_rounded(lambda N, D: _features(c, N, D, z), N, D, z, _same_features)


def _same_features(a: LocusFeatures, b: LocusFeatures) -> bool:
    return all(agree(getattr(a, f), getattr(b, f)) for f in a.__dataclass_fields__)


def _features(c, N: sp.Poly, D: sp.Poly, z) -> LocusFeatures:
    # breakaway / break-in: roots of D'N - DN' with K = -D/N > 0
    W = D.diff(z) * N - D * N.diff(z)
    # at a root of W, K'' = -W'/N^2 (K = -D/N, K' = -W/N^2): its sign is that of -W'
    W1 = W.diff(z)
    breakaway: list = []
    break_in: list = []
    for x in _real_roots(W.as_expr().subs(z, _X)):
        n_at = N.eval(x)
        if sign_of(n_at) in (0, None):
            continue
        gain = -D.eval(x) / n_at
        gain = sp.radsimp(sp.expand(gain)) if _algebraic(gain) else _value(gain)
        curvature = sign_of(-W1.eval(x))
        if sign_of(gain) != 1:
            continue
        (breakaway if curvature == -1 else break_in).append((x, gain / c))
    # unit-circle crossings: Im D conj N = 0 with K = -D/N > 0
    loop = _cos_polynomials(D, N)
    crossings = []
    for x, e in real_axis_points(loop):  # e = |N|^2
        gain = -loop.at("A", x) / e
        gain = (
            _float_value(gain)
            if gain.has(sp.Float)
            else _tidy(sp.expand(gain))
            if _algebraic(gain)
            else _value(gain)
        )
        if sign_of(gain) == 1:
            theta = sp.acos(x) if not x.has(sp.Float) else _float_value(sp.acos(x))
            crossings.append((theta, gain / c))
    crossings.sort(key=lambda item: _numeric(item[1].subs({s: 1 for s in c.free_symbols})))
    # asymptotes and centroid from the coefficients
    n, m = D.degree(), N.degree()
    dc, nc = D.all_coeffs(), N.all_coeffs()
    if n > m:
        angles = tuple(sp.pi * (2 * k + 1) / (n - m) for k in range(n - m))
        poles_sum = -dc[1] / dc[0] if n >= 1 else 0
        zeros_sum = -nc[1] / nc[0] if m >= 1 else 0
        centroid = _value((poles_sum - zeros_sum) / (n - m))
    else:
        angles, centroid = (), None
    return LocusFeatures(
        breakaway=tuple(_sorted(breakaway)),
        break_in=tuple(_sorted(break_in)),
        unit_circle=tuple(crossings),
        asymptote_angles=angles,
        centroid=centroid,
        departure=_end_angles(_poly_roots(D, z), D, N, z),
        arrival=_end_angles(_poly_roots(N, z), N, D, z),
    )


def _float_value(expr) -> sp.Float:
    return sp.Float(_numeric(expr), _DIGITS)


def _float(expr, z, x) -> sp.Float:
    return _float_value(expr.subs(z, x))
