"""Exact zero-order-hold (ZOH) pulse transfer function of a continuous plant.

``G(z) = (1 - z^-1) Z[G(s)/s] z^-delay``: the hold turns each sample into a
step of one period, so the sampled response to a sample is the difference of
two sampled step responses (Ogata, *Discrete-Time Control Systems*, 2nd ed.,
§3-3).  ``Z[F(s)]`` of the sampled inverse Laplace transform is the sum of the
residues of ``F(s) z / (z - e^{sT})`` at the poles of ``F`` (Ogata §2-4).  At a
pole ``p`` of order ``m`` the residue is ``sum_j g_j h_{m-1-j}`` with ``g_j``
the Taylor coefficients of ``(s-p)^m F(s)`` and
``h_n = T^n/n! (A d/dA)^n [z/(z - A)]`` at ``A = e^{pT}``.  A conjugate pair
is added in one piece, so the result has real coefficients.
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from ._laurent import placeholder_roots, pole_coefficients, tidy
from ._regimes import by_pole_structure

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


def _pair_contribution(
    numerator: sp.Expr, m: int, A: sp.Symbol, z: sp.Symbol, u: sp.Expr, v: sp.Expr, T: sp.Expr
) -> tuple[sp.Expr, sp.Expr]:
    """Real numerator and denominator of R_p + conj(R_p) for p = u + i v.

    ``numerator`` is ``Np(z)`` of ``R_p = Np / (z - A)^m``, in the real
    placeholders E = e^{uT}, C = cos(vT), S = sin(vT) and the imaginary unit.
    """
    E, C, S = sp.Dummy("E", positive=True), sp.Dummy("C", real=True), sp.Dummy("S", real=True)
    a, a_bar = E * (C + sp.I * S), E * (C - sp.I * S)
    product = sp.expand(numerator.subs(A, a) * (z - a_bar) ** m)
    re_part = sp.expand(product + product.subs(sp.I, -sp.I))  # 2 Re, coefficientwise
    re_part = sp.Poly(re_part, S).rem(sp.Poly(S**2 + C**2 - 1, S)).as_expr()
    values = {E: sp.exp(u * T), C: sp.cos(v * T), S: sp.sin(v * T)}
    quadratic = z**2 - 2 * sp.exp(u * T) * sp.cos(v * T) * z + sp.exp(2 * u * T)
    return sp.collect(sp.expand(re_part.subs(values)), z), quadratic**m


def _zoh_strictly_proper(args, lead, poles, s, z, T):
    """(1 - 1/z) Z[F(s)] for F = args[0]/args[1] with the given poles."""
    numerator, denominator = args
    roots, values = placeholder_roots(poles)
    A = sp.Dummy("A")
    pieces = []  # (numerator in z, denominator in z)
    for index, root in enumerate(roots):
        if root.conjugate:
            continue
        pole = poles[root.pole_index]
        m = root.order
        g = pole_coefficients(
            numerator, sp.Poly(denominator, s), lead, poles, roots, values, index, s, tidy
        )
        kernels = _hold_kernels(A, z, T, m)
        if pole.pair:
            num = z * sp.Add(
                *((g[j][0] + sp.I * g[j][1]) * kernels[m - 1 - j] * (z - A) ** j for j in range(m))
            )
            pieces.append(_pair_contribution(num, m, A, z, pole.re, pole.im, T))
        else:
            a = sp.exp(pole.value * T)
            num = z * sp.Add(*(g[j][0] * kernels[m - 1 - j] * (z - A) ** j for j in range(m)))
            pieces.append((sp.expand(num.subs(A, a)), (z - a) ** m))
    total_num = sp.Add(*(n * sp.Mul(*(d for _, d in pieces if d is not den)) for n, den in pieces))
    # multiply by (z - 1)/z: z divides every piece, and (z - 1)^m is one of them
    total_num = sp.expand(sp.cancel(total_num / z))
    factors = []
    for _, d in pieces:
        base, power = d.as_base_exp()
        if base == z - 1:
            power -= 1
        if power:
            factors.append(base**power)
    return total_num, factors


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

    def compute(args, lead, poles):
        remainder, _, feedthrough = args
        if sp.expand(remainder) == 0:
            return feedthrough / z**total_delay
        n, factors = _zoh_strictly_proper(args[:2], lead, poles, s, z, T)
        return _assemble(n, factors, feedthrough, total_delay, z)

    (remainder, denominator, feedthrough), restore = _checks.real_symbols(
        [remainder, sp.expand(den.as_expr() * s), feedthrough], exclude={s}
    )
    result = by_pole_structure(
        compute, [remainder, denominator, feedthrough], lambda args: sp.Poly(args[1], s), s
    )
    return result.xreplace(restore.mapping)
