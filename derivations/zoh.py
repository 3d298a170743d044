"""Exact zero-order-hold (ZOH) pulse transfer function of a continuous plant.

``G(z) = (1 - z^-1) Z[G(s)/s] z^-delay``: the hold turns each sample into a
step of one period, so the sampled response to a sample is the difference of
two sampled step responses (Ogata, *Discrete-Time Control Systems*, 2nd ed.,
§3-3).  ``Z[F(s)]`` of the sampled inverse Laplace transform is the sum of the
residues of ``F(s) z / (z - e^{sT})`` at the poles of ``F`` (Ogata §2-4).  At a
pole ``p`` of order ``m`` the residue is ``sum_j g_j h_{m-1-j}`` with ``g_j``
the Taylor coefficients of ``(s-p)^m F(s)`` and
``h_n = T^n/n! (A d/dA)^n [z/(z - A)]`` at ``A = e^{pT}``.  A conjugate pair
is added in one piece, so the result has real coefficients; a plant with
complex coefficients keeps every pole as it is.  The Laurent coefficients
come from :mod:`derivations._laurent`, once per factor of the plant's
denominator; while the pieces are summed, every constant (``exp(pT)``,
``cos(vT)``, a ``CRootOf``) is a generator (:mod:`derivations._constants`),
so numeric plants of order 6 take a second, not minutes.
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from ._constants import abstract_constants
from ._fraction import split_fraction
from ._laurent import local_coefficients
from ._regimes import by_pole_structure
from .inverse_z import _field, _real_imag_at, _value_at, has_complex_coefficients

__all__ = ["zoh_discretize"]


def _hold_kernels(A: sp.Symbol, z: sp.Symbol, T: sp.Expr, count: int) -> list[sp.Expr]:
    """``h_n(A) = T^n/n! (A d/dA)^n [z/(z-A)]`` for n < count, as ``Q_n`` with
    ``h_n = z Q_n / (z - A)^(n+1)`` (``Q_n`` a polynomial in A, z)."""
    kernels = []
    h = z / (z - A)
    for n in range(count):
        kernels.append(sp.expand(sp.cancel(h * (z - A) ** (n + 1) / z) * T**n / sp.factorial(n)))
        h = sp.cancel(A * sp.diff(h, A))
    return kernels


def _split_delay(G: sp.Expr, s: sp.Symbol, T: sp.Expr) -> tuple[sp.Expr, int]:
    """Separate a transport delay ``exp(-L s)`` (L a whole number of periods)."""
    exps = [e for e in G.atoms(sp.exp) if s in e.free_symbols]
    if not exps:
        return G, 0
    rational = G
    samples = 0
    for e in exps:
        exponent = sp.expand(e.args[0])
        coeff = exponent.coeff(s)
        if sp.simplify(exponent - coeff * s) != 0 or s in coeff.free_symbols:
            raise ValueError(f"G contains {e}, which is not a transport delay exp(-L*s)")
        n = sp.simplify(-coeff / T)
        if not (n.is_integer and n.is_nonnegative):
            raise ValueError(
                f"G contains the delay {e}: L/T = {n} is not a whole number of samples. "
                f"A fractional delay needs the modified z-transform, which "
                f"zoh_discretize does not implement; split L = (n + m) T with an "
                f"integer n and approximate, or choose T so that L/T is an integer"
            )
        rational = rational.subs(e, 1)
        samples += int(n)
    if sp.simplify(G - rational * sp.exp(-samples * T * s)) != 0:
        raise ValueError(f"the delay in G = {G} must be a factor exp(-L*s) of the whole plant")
    return rational, samples


def _pair_contribution(numerator, m, A, z, E, C, S):
    """Real numerator and denominator of R_p + conj(R_p) for p = u + i v.

    ``numerator`` is ``Np(z)`` of ``R_p = Np / (z - A)^m`` with ``A = E (C +
    i S)``; E = e^{uT}, C = cos(vT), S = sin(vT) are generators, and
    ``C^2 + S^2 = 1`` is used to keep the result small.
    """
    a, a_bar = E * (C + sp.I * S), E * (C - sp.I * S)
    product = sp.expand(numerator.subs(A, a) * (z - a_bar) ** m)
    re_part = sp.expand(product + product.subs(sp.I, -sp.I))  # 2 Re, coefficientwise
    re_part = sp.Poly(re_part, S).rem(sp.Poly(S**2 + C**2 - 1, S)).as_expr()
    quadratic = z**2 - 2 * E * C * z + E**2
    return sp.collect(sp.expand(re_part), z), quadratic**m


def _zoh_pieces(fraction, roots, z, T, consts):
    """Pieces (numerator, denominator) of ``Z[F(s)]``, one per real root or pair."""
    field = _field(fraction)
    P, A = sp.Dummy("p"), sp.Dummy("A")
    exponents = []
    for how in roots:
        if how.summed:
            raise ValueError("summed")
        exponents += [r * T for r in how.real + how.complex] + [u * T for u, _ in how.pairs]
    consts.add_exponents([consts.restore(e) for e in exponents])
    pieces = []
    for index, ((_, m), how) in enumerate(zip(fraction.factors, roots)):
        coeffs = local_coefficients(
            fraction.numerator, fraction.lead, fraction.factors, index, P, field
        )
        kernels = _hold_kernels(A, z, T, m)
        for root in how.real + how.complex:
            a = [consts.abstract(sp.expand(_value_at(c, root))) for c in coeffs]
            value = consts.abstract(sp.exp(consts.restore(root) * T))
            num = z * sp.Add(*(a[j - 1] * kernels[j - 1] * (z - A) ** (m - j) for j in range(1, m + 1)))
            pieces.append((sp.expand(num.subs(A, value)), (z - value) ** m))
        for u, v in how.pairs:
            parts = [_real_imag_at(c, u, v) for c in coeffs]
            a = [consts.abstract(sp.expand(re)) + sp.I * consts.abstract(sp.expand(im)) for re, im in parts]
            num = z * sp.Add(*(a[j - 1] * kernels[j - 1] * (z - A) ** (m - j) for j in range(1, m + 1)))
            u0, v0 = consts.restore(u), consts.restore(v)
            E = consts.abstract(sp.exp(u0 * T))
            C = consts.abstract(sp.cos(v0 * T))
            S = consts.abstract(sp.sin(v0 * T))
            pieces.append(_pair_contribution(num, m, A, z, E, C, S))
    return pieces


def _zoh_strictly_proper(fraction, roots, z, T, consts):
    """(1 - 1/z) Z[F(s)]: numerator and denominator factors in z (generators kept)."""
    pieces = _zoh_pieces(fraction, roots, z, T, consts)
    total_num = sp.Add(
        *(n * sp.Mul(*(d for _, d in pieces if d is not den)) for n, den in pieces)
    )
    # multiply by (z - 1)/z: z divides every piece; (z - 1) cancels against the
    # pole of F at s = 0 when there is one (there is none if G(0) = 0)
    total_num = sp.expand(sp.cancel(total_num / z))
    factors, cancelled = [], False
    for _, d in pieces:
        base, power = d.as_base_exp()
        if base == z - 1 and not cancelled:
            power, cancelled = power - 1, True
        if power:
            factors.append(base**power)
    if not cancelled:
        total_num = sp.expand(total_num * (z - 1))
    return total_num, factors


def _symbolic_factor_error(fraction, consts) -> ValueError:
    big = [consts.restore(f.as_expr()) for f, _ in fraction.factors if f.degree() >= 3]
    return ValueError(
        f"the plant's denominator has the factor {big[0] if big else '?'} of degree >= 3 "
        "with symbolic or irrational coefficients: its poles have no closed form, so "
        "neither has e^(pT); substitute rational numbers for its coefficients"
    )


def _tidy_coefficient(c: sp.Expr) -> sp.Expr:
    c = sp.powsimp(sp.expand(c))
    return sp.factor(c) if c.free_symbols else c


def _assemble(
    num: sp.Expr, den_factors: list[sp.Expr], feedthrough: sp.Expr, delay: int, z: sp.Symbol
) -> sp.Expr:
    """``(feedthrough + num/den) / z^delay`` with a factored, monic denominator.

    ``den_factors`` are monic in z; the numerator is collected in z with each
    coefficient tidied, so e.g. ``K/(s(tau s + 1))`` reads
    ``(c1 z + c0) / ((z - 1)(z - e^{-T/tau}))``.
    """
    den = sp.Mul(*den_factors)
    num = sp.Poly(sp.expand(num + feedthrough * sp.expand(den)), z)
    if num.is_zero:
        return sp.Integer(0)
    numerator = sp.Add(*(_tidy_coefficient(c) * z**i for (i,), c in num.terms()))
    return numerator / (den * z**delay)


def zoh_discretize(G, s, z, T, delay=0):
    r"""Exact ZOH pulse transfer function ``(1 - z^-1) Z[G(s)/s] z^-delay``.

    Parameters
    ----------
    G : Expr
        A proper rational function of ``s`` (any poles: at zero, repeated,
        complex; a direct feed-through term; symbolic coefficients), optionally
        times a transport delay ``exp(-L*s)`` with ``L`` a whole number of
        periods.
    s, z : Symbol
        Laplace and z-transform variables.
    T : Expr
        Sampling period: a positive number or a symbol declared positive.
    delay : int
        Extra whole samples of delay (e.g. one sample of computation delay).

    Returns
    -------
    Expr
        ``N(z)/D(z)`` with real coefficients and ``D`` monic; a ``Piecewise``
        if the plant's pole structure depends on its symbols.

    Raises
    ------
    ValueError
        ``T <= 0``, a negative delay, an improper or non-rational ``G``, a
        delay ``exp(-L s)`` with ``L/T`` not a whole number (that needs the
        modified z-transform, which is not implemented), non-finite numbers.
    TypeError
        A non-integer ``delay`` or arguments that are not SymPy objects.

    Notes
    -----
    Ogata, *Discrete-Time Control Systems*, 2nd ed., Prentice Hall 1995,
    §3-3 (pulse transfer function of a ZOH and plant) and §2-4 (residues).

    Examples
    --------
    >>> import sympy as sp
    >>> s, z = sp.symbols('s z'); T = sp.Symbol('T', positive=True)
    >>> zoh_discretize(1/s, s, z, T)                 # the report's eq. (2)
    T/(z - 1)
    >>> zoh_discretize(1/s, s, z, T, delay=1)        # eq. (3): T/(z^2 - z)
    T/(z*(z - 1))
    >>> zoh_discretize(1/(s + 1), s, z, sp.log(2))   # pole e^{-T} = 1/2
    1/(2*(z - 1/2))
    """
    s = _checks.as_symbol(s, "s")
    z = _checks.as_symbol(z, "z")
    T = _checks.check_period(_checks.exact(T, "T"))
    delay = _checks.check_delay(delay)
    G = _checks.exact(G, "G")
    if z in G.free_symbols:
        raise ValueError(f"G = {G} contains {z}; it must be a function of {s} only")
    G, transport = _split_delay(G, s, T)
    num, den = _checks.as_rational_function(G, s, "G")
    if num.degree() > den.degree():
        raise ValueError(
            f"G = {G} is improper (numerator degree {num.degree()} > denominator degree "
            f"{den.degree()}): a ZOH plant must be proper"
        )
    feedthrough = num.LC() / den.LC() if num.degree() == den.degree() and not num.is_zero else 0
    remainder = sp.expand(num.as_expr() - feedthrough * den.as_expr())

    total_delay = delay + transport
    (remainder, denominator, feedthrough), restore = _checks.real_symbols(
        [remainder, sp.expand(den.as_expr() * s), feedthrough], exclude={s}
    )
    (remainder, denominator, feedthrough), consts = abstract_constants(
        [remainder, denominator, feedthrough], variables={s}
    )
    if sp.expand(remainder) == 0:
        return (consts.restore(feedthrough) / z**total_delay).xreplace(restore.mapping)
    fraction = split_fraction(remainder, denominator, s)

    def compute(frac, roots):
        try:
            n, factors = _zoh_strictly_proper(frac, roots, z, T, consts)
        except ValueError as exc:
            if str(exc) != "summed":
                raise
            raise _symbolic_factor_error(frac, consts) from None
        return _assemble(n, factors, feedthrough, total_delay, z)

    try:
        result = by_pole_structure(
            compute,
            fraction,
            consts,
            form="auto",
            complex_coefficients=has_complex_coefficients(fraction),
        )
    except ValueError as exc:
        if "form='roots'" in str(exc):
            raise _symbolic_factor_error(fraction, consts) from None
        raise
    result = consts.restore(result)
    return result.xreplace(restore.mapping)
