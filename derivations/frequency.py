"""Frequency response and stability margins of a sampled loop, exact.

On the unit circle ``z = e^{i theta}`` (``theta = omega T``) every quantity
of a loop ``L = N/D`` with real coefficients is a polynomial in
``x = cos theta``: with ``N(z) D(1/z) = sum_m s_m z^m``,

* ``Re N(z) conj D(z) = sum_m s_m T_|m|(x)`` (Chebyshev ``T``),
* ``Im N(z) conj D(z) = sin theta sum_{m>0} (s_m - s_-m) U_{m-1}(x)``,
* ``|N|^2`` and ``|D|^2`` likewise.

So the phase crossovers (``Im L = 0``, ``Re L < 0``) and the gain
crossovers (``|N|^2 = |D|^2``) are real roots in ``[-1, 1]`` of polynomials
in ``x`` -- the same polynomials python-control's ``margin`` solves in
``z`` -- and each margin follows in closed form from its crossover.  Roots
are exact (rational, radicals, ``cos(k pi/n)`` when a factor is the minimal
polynomial of one, else ``CRootOf``) when the coefficients are rational;
with transcendental coefficients (``exp(-T/tau)`` with numbers) every result
is a 40-digit ``Float``: the loop is solved with its coefficients rounded to
70 and to 100 digits (each real root proved by a sign change in interval
arithmetic) and the two answers must agree to 10^-35, else
:class:`NotExactError` (:func:`twice_rounded`).  A symbolic positive gain
``c`` (``g T`` in the report) is put through when ``L = c L0(z)`` with
``L0`` free of symbols.

References: Franklin, Powell & Workman, *Digital Control of Dynamic
Systems*, 3rd ed., ch. 7 (frequency response design in z); Ogata,
*Discrete-Time Control Systems*, 2nd ed., ch. 4 (frequency response of
sampled systems).
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath
import sympy as sp

from . import _checks
from ._constants import abstract_constants, certified_polynomial_signs, certified_sign
from .errors import InvalidArgumentError, InvalidTypeError, NotExactError

__all__ = ["Margins", "frequency_response", "margins"]

#: digits of certified numeric roots (each proved within 10^-45 by a sign change)
_DIGITS = 40

_X = sp.Dummy("x", real=True)
_THETA = sp.Dummy("theta", real=True)


@dataclass(frozen=True)
class Margins:
    """Stability margins of a sampled loop (see :func:`margins` for the conventions).

    Attributes
    ----------
    gain_margin : Expr
        ``1/|L|`` at the chosen phase crossover [-] (a factor, not dB); ``oo`` if none.
    phase_margin : Expr
        ``180 + arg L`` at the chosen gain crossover [deg], in ``(-180, 180]``; ``oo`` if none.
    phase_crossover : Expr
        Frequency of the chosen phase crossover [rad/s]; ``nan`` if none.
    gain_crossover : Expr
        Frequency of the chosen gain crossover [rad/s]; ``nan`` if none.
    delay_margin : Expr
        Smallest extra delay that puts a closed-loop pole on the unit circle
        [s]; ``oo`` if there is no gain crossover.
    delay_margin_samples : Expr
        The same in sampling periods [samples] (not necessarily whole).
    phase_crossovers : tuple
        Every phase-crossover frequency in ``[0, pi/T]`` [rad/s], ascending.
    gain_crossovers : tuple
        Every gain-crossover frequency in ``(0, pi/T]`` [rad/s], ascending.
    """

    gain_margin: sp.Expr
    phase_margin: sp.Expr
    phase_crossover: sp.Expr
    gain_crossover: sp.Expr
    delay_margin: sp.Expr
    delay_margin_samples: sp.Expr
    phase_crossovers: tuple = ()
    gain_crossovers: tuple = ()


def _omega_symbol(omega) -> sp.Symbol:
    if omega is None:
        return sp.Symbol("omega", positive=True)
    omega = _checks.as_symbol(omega, "omega")
    if not omega.is_positive:
        raise InvalidArgumentError(
            f"omega = {omega} must be declared positive: sp.Symbol('{omega}', positive=True)"
        )
    return omega


def _loop(L, z):
    """``(N, D)`` as Polys in ``z`` with exact coefficients; L proper and nonzero."""
    z = _checks.as_symbol(z, "z")
    L = _checks.exact(L, "L")
    # cancel with exp(-1/10) and the like as generators (sp.cancel on them runs for minutes)
    try:
        (abstract,), consts = abstract_constants([L], variables={z})
    except (InvalidArgumentError, InvalidTypeError):
        raise InvalidArgumentError(f"L = {L} is not a rational function of {z}") from None
    N, D = _checks.as_rational_function(abstract, z, "L")
    if consts.values:
        N, D = (sp.Poly([consts.restore(c) for c in P.all_coeffs()], z) for P in (N, D))
    if N.is_zero:
        raise InvalidArgumentError("L is zero: there is no loop")
    if N.degree() > D.degree():
        raise InvalidArgumentError(f"L = {L} is improper: no causal sampled loop has it")
    if any(c.has(sp.I) for c in N.all_coeffs() + D.all_coeffs()):
        raise InvalidArgumentError(f"L = {L} has complex coefficients; margins need real ones")
    return z, L, N, D


def frequency_response(L, z, T, omega=None) -> sp.Expr:
    """The exact frequency response ``L(e^{i omega T})`` of a pulse transfer function.

    Parameters
    ----------
    L : Expr
        A rational function of ``z`` (any other symbols stay symbols).
    z : Symbol
    T : Expr
        The sampling period [s], a positive number or a symbol declared positive.
    omega : Symbol, optional
        The angular frequency [rad/s]; a symbol declared positive.  Default
        ``sp.Symbol('omega', positive=True)`` (equal to any symbol built the
        same way, so the caller can substitute into the result).

    Returns
    -------
    Expr
        ``L`` with ``z = exp(i omega T)``; periodic in ``omega`` with period
        ``2 pi/T``, conjugate-symmetric about ``omega = pi/T`` (Nyquist).

    See Also
    --------
    margins : Gain, phase and delay margins from it.
    root_locus_features : The same loop's root locus.

    Notes
    -----
    Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, ch. 7.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> w = sp.Symbol('omega', positive=True)
    >>> H = frequency_response(g*T/(z*(z - 1)), z, T, w)
    >>> H
    T*g*exp(-I*T*omega)/(exp(I*T*omega) - 1)
    >>> sp.simplify(sp.expand_complex(H.subs(w, sp.pi/(3*T))))   # at the phase crossover
    -T*g
    """
    z = _checks.as_symbol(z, "z")
    T = _checks.check_period(_checks.exact(T, "T"))
    omega = _omega_symbol(omega)
    L = _checks.exact(L, "L")
    _checks.as_rational_function(L, z, "L")
    return L.subs(z, sp.exp(sp.I * omega * T))


# -- polynomials in x = cos(theta) ------------------------------------------------


def _correlation(p: list, q: list) -> dict:
    """``{m: sum_{j - k = m} p_j q_k}`` for coefficient lists lowest power first."""
    out: dict = {}
    for j, a in enumerate(p):
        if a == 0:
            continue
        for k, b in enumerate(q):
            if b != 0:
                out[j - k] = out.get(j - k, 0) + a * b
    return out


@dataclass(frozen=True)
class _OnCircle:
    """``N conj D = A + i sin(theta) B``, ``F = |N|^2``, ``E = |D|^2`` in ``x = cos theta``.

    ``A_trig``, ``E_trig``: ``A`` and ``E`` as cosine sums in ``theta``, which
    SymPy reduces at ``theta = k pi/n`` (a power sum in ``cos(pi/7)`` it would not).
    """

    A: sp.Expr
    B: sp.Expr
    F: sp.Expr
    E: sp.Expr
    A_trig: sp.Expr
    E_trig: sp.Expr

    def at(self, which: str, x) -> sp.Expr:
        if isinstance(x, sp.cos) and which in "AE":
            return getattr(self, which + "_trig").subs(_THETA, x.args[0])
        return getattr(self, which).subs(_X, x)


def _cos_polynomials(N: sp.Poly, D: sp.Poly) -> _OnCircle:
    """The loop on the unit circle as polynomials in ``x = cos theta`` (see :class:`_OnCircle`)."""
    n = list(reversed(N.all_coeffs()))
    d = list(reversed(D.all_coeffs()))
    cross = _correlation(n, d)

    def even(corr):
        return sp.expand(sum(c * sp.chebyshevt_poly(abs(m), _X) for m, c in corr.items()))

    def even_trig(corr):
        return sum(c * sp.cos(abs(m) * _THETA) for m, c in corr.items())

    A = even(cross)
    B = sp.expand(
        sum(
            (cross.get(m, 0) - cross.get(-m, 0)) * sp.chebyshevu_poly(m - 1, _X)
            for m in {abs(m) for m in cross}
            if m > 0
        )
    )
    Ed = _correlation(d, d)
    return _OnCircle(A, B, even(_correlation(n, n)), even(Ed), even_trig(cross), even_trig(Ed))


# -- exact or certified real roots in [-1, 1] -----------------------------------


def _cos_of_rational_pi(f: sp.Poly):
    """Roots of an irreducible rational ``f`` as ``cos(2 pi k/n)`` if ``f`` is their minimal polynomial.

    With ``x = (w + 1/w)/2`` the polynomial ``w^m f(x)`` (``m = deg f``) is, up to
    a constant, the cyclotomic polynomial ``Phi_n(w)`` exactly when the roots
    of ``f`` are the ``cos(2 pi k/n)``, ``gcd(k, n) = 1``: a comparison of
    coefficients (``minimal_polynomial`` of each candidate cosine costs 20 ms).
    """
    m = f.degree()
    if m > 12:
        return None
    w = sp.Dummy("w")
    lifted = sp.Poly(sp.expand(w**m * f.as_expr().subs(_X, (w + 1 / w) / 2)), w).monic()
    for n in range(3, 8 * m + 8):
        if sp.totient(n) != 2 * m:
            continue
        if lifted.all_coeffs() == sp.Poly(sp.cyclotomic_poly(n, w), w).all_coeffs():
            return [
                sp.cos(2 * sp.pi * sp.Rational(k, n))
                for k in range(1, (n + 1) // 2)
                if sp.igcd(k, n) == 1
            ]
    return None


def _certified_roots(coeffs: list) -> list:
    """Real roots of a polynomial with real constant coefficients, 40 digits, each proved.

    All roots at 60 digits (mpmath); a real one is kept when the polynomial
    changes sign, in interval arithmetic, across ``r -+ 10^-45``.
    """
    with mpmath.workdps(_DIGITS + 20):
        values = [mpmath.mpmathify(sp.N(c, _DIGITS + 40)) for c in coeffs]
        found = mpmath.polyroots(values, maxsteps=400, extraprec=8 * _DIGITS)
        real = [
            sp.Rational(mpmath.nstr(mpmath.re(r), _DIGITS + 15, strip_zeros=False))
            for r in found
            if abs(mpmath.im(r)) <= mpmath.mpf(10) ** -25
        ]
    points = []
    for r in real:
        eps = sp.Rational(1, 10**45) * max(1, abs(r))
        points += [r - eps, r + eps]
    signs = certified_polynomial_signs(coeffs, points)
    out = []
    for i, r in enumerate(real):
        below, above = signs[2 * i], signs[2 * i + 1]
        if below is None or above is None or below * above > 0:
            raise NotExactError(
                f"cannot certify the real root near {sp.N(r, 12)} of a polynomial with "
                "transcendental coefficients (a double root?); give L with rational "
                "coefficients (then the roots are exact) or evaluate numerically with "
                "python-control (margin, root_locus_map)"
            )
        out.append(sp.Float(r, _DIGITS))
    return out


def _real_roots(R: sp.Expr) -> list:
    """Distinct real roots of ``R(x)`` (constant coefficients), exact where possible."""
    R = sp.expand(R)
    if R == 0 or not R.has(_X):
        return []
    roots = []
    if all(c.is_Rational for c in sp.Poly(R, _X).all_coeffs()):
        for f, _ in sp.factor_list(R, _X)[1]:
            f = sp.Poly(f, _X)
            if f.degree() <= 2:
                roots += [r for r in sp.roots(f, _X) if r.is_real]
            else:
                cosines = _cos_of_rational_pi(f)
                roots += cosines if cosines is not None else f.real_roots()
        return roots
    poly = sp.Poly(R, _X)  # transcendental coefficients: certified numbers (exact forms run long)
    return _certified_roots(poly.all_coeffs())


#: below this a quantity computed from rounded coefficients counts as zero
_ROUNDED_ZERO = sp.Float(10) ** -40


def sign_of(expr) -> int | None:
    """The sign of a real constant: proved for exact ones (:func:`certified_sign`).

    With rounded coefficients (``Float``, see :func:`twice_rounded`) a value
    below 10^-40 is 0: rounding moves an exact pole at ``z = 1`` off the
    circle by 10^-70, and the comparison of two roundings checks the rest.
    """
    expr = _checks.basic(expr)
    if expr.has(sp.Float):
        value = sp.N(expr, 60).as_real_imag()[0]
        if abs(value) < _ROUNDED_ZERO:
            return 0
        return 1 if value > 0 else -1
    return certified_sign(expr)


def _within(x, low_open: bool, high_open: bool) -> bool:
    """Whether the constant ``x`` lies in [-1, 1] (ends open as asked), proved."""
    lo, hi = sign_of(x + 1), sign_of(1 - x)
    if lo is None or hi is None:
        raise NotExactError(
            f"cannot decide whether cos(omega T) = {x} lies in [-1, 1]; evaluate with python-control"
        )
    return (lo > 0 or (lo == 0 and not low_open)) and (hi > 0 or (hi == 0 and not high_open))


def _theta(x) -> sp.Expr:
    if isinstance(x, sp.Float):
        with mpmath.workdps(_DIGITS + 10):
            return sp.Float(mpmath.acos(mpmath.mpf(str(x))), _DIGITS)
    return sp.acos(x)


def _value(expr) -> sp.Expr:
    """A constant result: algebraic ones tidied, others (floats, ``exp(-1/2)``) 40-digit floats.

    Exact forms in transcendental constants run to pages (and ``radsimp``
    on them to minutes), so those are returned as certified numbers.  A
    ``Piecewise`` is tidied branch by branch (sympy 1.13's ``radsimp`` does not
    take its conditions).
    """
    if expr.has(sp.Piecewise):
        expr = sp.piecewise_fold(expr)  # a Piecewise times 1/T: one Piecewise
        if isinstance(expr, sp.Piecewise):
            return sp.Piecewise(*((_value(e), c) for e, c in expr.args))
    if expr.has(sp.Float) or not _algebraic(expr):
        free = expr.free_symbols
        if free:  # a numeric factor times a symbolic gain: round the numbers only
            return expr.xreplace({a: _float40(a) for a in expr.atoms(sp.Float)})
        return _float40(expr)
    return expr if expr.has(sp.CRootOf) else sp.radsimp(expr)


def _float40(expr) -> sp.Float:
    return sp.Float(sp.N(expr, _DIGITS + 10).as_real_imag()[0], _DIGITS)


def _algebraic(expr) -> bool:
    """Whether ``expr`` holds only rationals, radicals, ``cos``/``sin`` of rational pi, ``CRootOf``."""
    if expr.has(sp.exp, sp.log, sp.E, sp.Float):
        return False
    return all((f.args[0] / sp.pi).is_Rational for f in expr.atoms(sp.cos, sp.sin))


def _numeric(expr) -> sp.Float:
    """A real constant at 50 digits (a radical of a casus irreducibilis leaves a 1e-250 i)."""
    return sp.N(expr, 50).as_real_imag()[0]


# -- the margins ------------------------------------------------------------------


def _split_gain(L, z):
    """``(c, L0)`` with ``L = c L0``, ``c`` a positive expression of the symbols, ``L0`` numeric."""
    free = L.free_symbols - {z}
    if not free:
        return sp.Integer(1), L
    L0 = L.subs({s: 1 for s in free})
    c = sp.factor(sp.cancel(L / L0))
    if z in c.free_symbols or L0 == 0:
        c = None
    if c is None or c.is_positive is not True:
        raise NotExactError(
            f"margins with symbols need L = c*L0(z), c a positive gain (such as g*T) and L0 "
            f"free of symbols; L = {L} is not of that form: substitute numbers for "
            f"{', '.join(sorted(map(str, free)))}"
        )
    return c, L0


def real_axis_points(loop: _OnCircle):
    """``(x, E(x))`` for each distinct ``x = cos(theta)`` in [-1, 1] where ``Im L`` vanishes.

    The real roots of ``B`` and the ends ``x = +-1``, each once, skipping
    those where ``E = |D|^2`` (or ``|N|^2``) is not positive (a pole on the
    circle).  Nothing when ``B`` vanishes identically (``L`` real on the whole
    circle: python-control finds no crossing there either).
    """
    if sp.expand(loop.B) == 0:
        return
    seen: list = []
    for x in _real_roots(loop.B) + [sp.Integer(1), sp.Integer(-1)]:
        if not _within(x, False, False):
            continue
        key = _numeric(x)
        if any(abs(key - k) < sp.Float(10) ** -35 for k in seen):
            continue
        seen.append(key)
        e = loop.at("E", x)
        if sign_of(e) == 1:
            yield x, e


def _phase_crossings(loop: _OnCircle):
    """``(x, A(x), E(x))`` of every phase crossover of ``L0`` with theta in [0, pi]."""
    out: list = []
    for x, e in real_axis_points(loop):
        a = loop.at("A", x)
        if sign_of(a) == -1:
            out.append((x, a, e))
    return out


def _tidy(expr) -> sp.Expr:
    """A trigonometric constant in a shorter form (``fu``), when that is cheap."""
    if expr.has(sp.Float) or not expr.has(sp.cos, sp.sin) or not _algebraic(expr):
        return _value(expr)
    shorter = sp.fu(expr)
    return shorter if sp.count_ops(shorter) <= sp.count_ops(expr) else expr


def _linear_factors(P: sp.Poly):
    """``(|lead|, roots with multiplicity)`` if ``P`` splits into rational linear factors, else None."""
    coeffs = P.all_coeffs()
    if not all(c.is_Rational for c in coeffs):
        return None
    lead, factors = sp.factor_list(P.as_expr(), *P.gens)
    roots = []
    for f, r in factors:
        f = sp.Poly(f, *P.gens)
        if f.degree() != 1:
            return None
        a, b = f.all_coeffs()
        lead *= a**r
        roots.append((-b / a, r))
    return abs(lead), roots


def _distance(p, theta) -> sp.Expr:
    """``|e^{i theta} - p|`` for rational ``p``, theta in [0, pi]: half angles at p = +-1."""
    if p == 1:
        return 2 * sp.sin(theta / 2)
    if p == -1:
        return 2 * sp.cos(theta / 2)
    if p == 0:
        return sp.Integer(1)
    return sp.sqrt(1 - 2 * p * sp.cos(theta) + p**2)


def _modulus_ratio(N: sp.Poly, D: sp.Poly, x):
    """``|D/N|`` at ``z = e^{i theta}``, ``cos theta = x``, as a product of distances, or None.

    Only when ``theta`` is a rational multiple of pi and both polynomials
    split into rational linear factors; at a phase crossover this is the
    gain ``-E/A`` (``L`` real and negative there, so ``Re N conj D = -|N||D|``),
    in the short form ``2 sin(pi/14)`` where ``-E/A`` reads
    ``(2 - 2 cos(pi/7))/(2 cos(3 pi/7))`` and SymPy's ``fu`` needs 0.2 s to
    shorten it.
    """
    theta = _theta(x)
    if isinstance(theta, sp.Float) or not (theta / sp.pi).is_Rational:
        return None
    split = [_linear_factors(P) for P in (N, D)]
    if None in split:
        return None
    (n_lead, n_roots), (d_lead, d_roots) = split
    value = d_lead / n_lead
    for p, r in d_roots:
        value *= _distance(p, theta) ** r
    for p, r in n_roots:
        value /= _distance(p, theta) ** r
    return value


def _crossing_gain(N: sp.Poly, D: sp.Poly, x, a, e):
    """``(gain, short)``: ``-E/A`` at a phase crossover, shortened; ``short``: without ``fu``."""
    distances = _modulus_ratio(N, D, x)
    if distances is None:
        return _tidy(-e / a), False
    raw = -e / a
    if not raw.has(sp.cos, sp.sin) and _algebraic(raw):
        return min((_value(raw), distances), key=sp.count_ops), True
    return distances, True


def _gain_margin(c, loop: _OnCircle, T, N: sp.Poly, D: sp.Poly):
    """Gain margin and phase crossover: ``G_i / c`` chosen as python-control does."""
    found = _phase_crossings(loop)
    if not found:
        return sp.oo, sp.nan, ()
    rows = [(_crossing_gain(N, D, x, a, e), x) for x, a, e in found]
    gains = sorted(((G, x) for (G, _), x in rows), key=lambda item: _numeric(item[0]))
    short = all(flag for (_, flag), _ in rows)
    freqs = tuple(sorted((_value(_theta(x) / T) for _, x in gains), key=_numeric))
    if c.is_number:
        best = min(gains, key=lambda item: abs(sp.log(_numeric(item[0]) / _numeric(c))))
        return _value(best[0] / c), _value(_theta(best[1]) / T), freqs
    # symbolic c: |log(G_i/c)| is smallest for the G_i nearest c; the breaks are sqrt(G_i G_j)
    pieces_gm, pieces_w = [], []
    for i, (G, x) in enumerate(gains):
        if i + 1 < len(gains):
            middle = sp.sqrt(G * gains[i + 1][0])
            cond = c < (middle if short else _tidy(middle))
        else:
            cond = True
        pieces_gm.append((G / c, cond))
        pieces_w.append((_theta(x) / T, cond))
    return sp.Piecewise(*pieces_gm), sp.Piecewise(*pieces_w), freqs


def _phase_at(x, loop: _OnCircle) -> sp.Expr:
    """``arg(-L)`` [rad] at ``cos(theta) = x`` (theta in [0, pi]): python-control's ``PM``."""
    sin = sp.sqrt(1 - x**2)
    im, re = -sin * loop.at("B", x), -loop.at("A", x)
    if not x.has(sp.Float) and not loop.A.has(sp.Float):
        im, re = sp.factor(im), sp.factor(re)
    return sp.atan2(im, re)


def _wrap_positive(angle):
    """``angle`` in [0, 2 pi) (for the delay margin)."""
    value = _numeric(angle)
    return angle + 2 * sp.pi if value < 0 else angle


def margins(L, z, T) -> Margins:
    """Gain, phase and delay margins of the sampled loop ``L(z)``, exact.

    Parameters
    ----------
    L : Expr
        The loop transfer function ``C(z) G(z)``, proper, real coefficients
        (numbers, ``exp(-1/2)``, ...).  Symbols may enter only through a
        positive gain: ``L = c L0(z)`` with ``L0`` free of symbols and
        ``c`` positive (``g*T`` with ``g, T`` declared positive).
    z : Symbol
    T : Expr
        The sampling period [s] (a positive number or symbol).

    Returns
    -------
    Margins
        Exact expressions (``sqrt``, ``acos``, ``atan2``, ``cos(pi/7)``,
        ``CRootOf``) for rational coefficients; 40-digit ``Float``s, checked
        by two roundings of the coefficients (module docstring), for
        transcendental ones; ``Piecewise`` in ``c`` when ``c`` is symbolic.

    Raises
    ------
    NotExactError
        Symbols other than a positive gain; a symbolic gain whose gain
        crossover is a root of a polynomial of degree > 1 in ``cos(omega T)``
        (substitute numbers); a crossover that cannot be certified.

    See Also
    --------
    frequency_response : The loop on the unit circle.
    stable_interval : The stable gains; the gain margin is its bound over the gain.
    root_locus_features : Where the locus crosses the circle.

    Notes
    -----
    Conventions (those of python-control's ``margin``/``stability_margins``):

    * A *phase crossover* is a frequency ``omega`` in ``[0, pi/T]`` where
      ``L(e^{i omega T})`` is real and negative; the gain margin there is
      ``1/|L|``.  Of several, the one with ``|log GM|`` smallest (the gain
      change nearest to either side of 1) is returned, as python-control
      does; none gives ``oo`` (frequency ``nan``).  python-control leaves out
      ``omega = pi/T`` (it keeps angles in ``[0, pi)``); this module keeps the
      Nyquist frequency, where a crossing is as real as any other.
    * A *gain crossover* is an ``omega`` in ``(0, pi/T]`` with ``|L| = 1``;
      the phase margin there is ``arg(-L)`` = ``180 + arg L`` wrapped to
      ``(-180, 180]`` degrees.  Of several, the smallest ``|PM|``; none
      gives ``oo``.
    * The *delay margin* is ``min_i PM_i / omega_i`` over the gain
      crossovers, each ``PM_i`` taken in ``[0, 360)`` degrees: the extra
      delay at which ``e^{-i omega tau} L`` first passes through -1.  It is
      meaningful when the closed loop is stable.  In samples: divided by ``T``.
    * A loop real on the whole circle (``Im L`` identically 0) has no phase
      crossover, and an all-pass loop (``|L|`` identically 1) no gain
      crossover, as in python-control.

    For proportional control ``L = K G`` the gain margin is
    ``K_max / K``, ``K_max`` the upper end of :func:`stable_interval`.

    Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, ch. 7
    (gain and phase margins in z); Ogata, *Discrete-Time Control Systems*,
    2nd ed., ch. 4.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> m = margins(g*T/(z*(z - 1)), z, T)      # the report's loop, one sample of delay
    >>> m.gain_margin, m.phase_crossover
    (1/(T*g), pi/(3*T))
    >>> m = margins(sp.Rational(1, 20)/(z**2 - z), z, sp.Rational(1, 10))
    >>> m.gain_margin, m.phase_crossover, sp.N(m.phase_margin, 6), sp.N(m.gain_crossover, 6)
    (20, 10*pi/3, 85.7024, 0.500052)
    """
    T = _checks.check_period(_checks.exact(T, "T"))
    c, L0 = _split_gain(_checks.exact(L, "L"), _checks.as_symbol(z, "z"))
    z, _, N0, D0 = _loop(L0, z)
    return twice_rounded(lambda N, D: _margins(c, N, D, T), N0, D0, z, _same_margins)


def _margins(c, N0, D0, T) -> Margins:
    loop = _cos_polynomials(N0, D0)
    gm, wpc, phase_freqs = _gain_margin(c, loop, T, N0, D0)
    pm, wgc, dm, gain_freqs = _phase_margin(c, loop, T)
    return Margins(
        gain_margin=gm,
        phase_margin=pm,
        phase_crossover=wpc,
        gain_crossover=wgc,
        delay_margin=dm,
        delay_margin_samples=_value(dm / T) if dm is not sp.oo else sp.oo,
        phase_crossovers=phase_freqs,
        gain_crossovers=gain_freqs,
    )


#: the two precisions [digits] of a loop with transcendental coefficients
_ROUNDINGS = (70, 100)


def twice_rounded(compute, N: sp.Poly, D: sp.Poly, z, same):
    """``compute(N, D)``: exact for rational coefficients; else run at two roundings, compared.

    Exact algebra on ``exp(-1/2)``-type coefficients runs for seconds to
    minutes; their values at 70 and at 100 digits give the same answers to
    well beyond 40 digits unless the problem is ill-conditioned, which the
    comparison (``same``: agreement to 10^-35) detects -- then
    :class:`NotExactError`.  The second result is returned.
    """
    coefficients = N.all_coeffs() + D.all_coeffs()
    if all(c.is_Rational for c in coefficients):
        return compute(N, D)
    results = []
    for digits in _ROUNDINGS:

        def rounded(P, digits=digits):
            return sp.Poly([sp.Float(sp.N(c, digits + 10), digits) for c in P.all_coeffs()], z)

        results.append(compute(rounded(N), rounded(D)))
    if not same(*results):
        raise NotExactError(
            "the result with coefficients rounded to 70 and to 100 digits differ beyond "
            "10^-35 (an ill-conditioned loop); give rational coefficients for an exact answer"
        )
    return results[-1]


def agree(a, b) -> bool:
    """Whether two results (numbers, oo, nan, tuples of them) agree to 10^-35."""
    if isinstance(a, tuple) or isinstance(b, tuple):
        return (
            isinstance(a, tuple)
            and isinstance(b, tuple)
            and len(a) == len(b)
            and all(agree(x, y) for x, y in zip(a, b))
        )
    if a is None or b is None:
        return a is b
    a, b = _checks.basic(a), _checks.basic(b)
    if a.free_symbols or b.free_symbols:
        probe = {s: sp.Rational(1, 3) for s in a.free_symbols | b.free_symbols}
        a, b = a.subs(probe), b.subs(probe)
    if a is sp.nan or b is sp.nan or not a.is_finite or not b.is_finite:
        return a == b
    x, y = sp.N(a, 50), sp.N(b, 50)
    return bool(abs(x - y) <= sp.Float(10) ** -35 * max(1, abs(y)))


def _same_margins(a: Margins, b: Margins) -> bool:
    return all(agree(getattr(a, f), getattr(b, f)) for f in a.__dataclass_fields__)


def _phase_margin(c, loop: _OnCircle, T):
    """``(PM [deg], omega_gc, delay margin [s], all gain-crossover frequencies)``."""
    R = sp.expand(c**2 * loop.F - loop.E)
    if c.is_number:
        found = []
        for x in _real_roots(R):
            if _within(x, False, True) and sign_of(loop.at("E", x)) == 1:
                found.append(x)
        if not found:
            return sp.oo, sp.nan, sp.oo, ()
        rows = []
        for x in found:
            pm = _phase_at(x, loop)
            w = _value(_theta(x) / T)
            rows.append((pm, w, _wrap_positive(pm) / w))
        best = min(rows, key=lambda r: (abs(_numeric(r[0])), _numeric(r[1])))
        dm = min((r[2] for r in rows), key=_numeric)
        freqs = tuple(sorted((r[1] for r in rows), key=_numeric))
        return _value(best[0] * 180 / sp.pi), best[1], _value(dm), freqs
    # symbolic c: R is c^2 F(x) - E(x); exact when it is linear in x
    poly = sp.Poly(R, _X)
    if poly.degree() > 1:
        raise NotExactError(
            f"the gain crossover of a symbolic gain {c} solves a polynomial of degree "
            f"{poly.degree()} in cos(omega T); substitute numbers for {c} (then margins is "
            "exact or certified)"
        )
    if poly.degree() < 1:
        return sp.oo, sp.nan, sp.oo, ()
    a, b = poly.all_coeffs()
    x = sp.factor(-b / a)
    cond = sp.And(x >= -1, x < 1)
    if cond is sp.false:
        return sp.oo, sp.nan, sp.oo, ()
    pm = _phase_at(x, loop)
    w = sp.acos(x) / T
    pieces = lambda value, none: sp.Piecewise((value, cond), (none, True))  # noqa: E731
    return (
        pieces(pm * 180 / sp.pi, sp.oo),
        pieces(w, sp.nan),
        pieces(pm / w, sp.oo),  # PM >= 0 on the stable gains: see the docstring
        (pieces(w, sp.nan),),
    )
