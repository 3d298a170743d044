"""Laurent coefficients of a rational function at the roots of one denominator factor.

For ``R(x) = N(x) / (lead * prod_j q_j(x)^{m_j})`` and a root ``p`` of the
factor ``q = q_i`` (multiplicity ``m``), the partial-fraction expansion has
the terms ``a_j / (x - p)^j``, j = 1..m, with ``a_j`` the Taylor coefficient
of order ``m - j`` of ``(x - p)^m R(x)`` at ``p`` (Ogata, *Discrete-Time
Control Systems*, 2nd ed., §2-5, the residue method).  Here the
computation is done once for *every* root of ``q`` at the same time: ``p``
is a symbol ``P`` subject to ``q(P) = 0``, so each ``a_j`` comes back as a
polynomial in ``P`` of degree below ``deg q`` with coefficients in the field
of the parameters (Q(g, T, e^{-T/tau}, ...)).  Substituting a root gives its
coefficient; summing over the roots (``RootSum``) gives the whole factor's
contribution without solving ``q``.

Method: write ``x = P + h``.  Then ``(x - p)^m R = N(P+h) / (D(P+h)
Q(P+h)^m)`` with ``D`` the other factors and ``Q(x) = q(x)/(x - P)`` (exact
synthetic division), and the coefficients of ``h^0 .. h^{m-1}`` follow by
power-series division in ``K[P]/(q(P))``; the one inverse needed, of
``D(P) q'(P)^m``, exists because the roots of ``q`` are simple and not
roots of ``D``.
"""

from __future__ import annotations

import sympy as sp

from ._checks import basic

__all__ = ["local_coefficients"]


def _reduce(expr_poly: sp.Poly, modulus: sp.Poly) -> sp.Poly:
    return expr_poly.rem(modulus) if expr_poly.degree() >= modulus.degree() else expr_poly


def _taylor_at(poly_z: sp.Poly, P: sp.Symbol, order: int, modulus: sp.Poly, field):
    """Taylor coefficients ``poly^(r)(P)/r!`` (r < order) of a polynomial in x, reduced mod q(P)."""
    out = []
    current = poly_z
    for r in range(order):
        value = sp.Poly(current.as_expr().subs(current.gen, P), P, domain=field)
        out.append(_reduce(value, modulus) * sp.Rational(1, sp.factorial(r)))
        if r + 1 < order:
            current = current.diff(current.gen)
    return out


def _quotient_taylor(q: sp.Poly, P: sp.Symbol, order: int, modulus: sp.Poly, field):
    """Taylor coefficients at x = P of ``Q(x) = q(x)/(x - P)`` (a polynomial in x and P)."""
    a = q.all_coeffs()  # highest first: a_0 x^n + ... + a_n
    n = len(a) - 1
    # synthetic division: c_0 = a_0, c_i = a_i + P c_{i-1}; Q = sum c_i x^(n-1-i)
    c = [sp.Poly(a[0], P, domain=field)]
    for i in range(1, n):
        c.append(
            _reduce(sp.Poly(a[i], P, domain=field) + c[-1] * sp.Poly(P, P, domain=field), modulus)
        )
    out = []
    for r in range(order):
        total = sp.Poly(0, P, domain=field)
        for i, ci in enumerate(c):
            power = (
                n - 1 - i
            )  # x^power; its r-th Taylor coefficient at P is binom(power, r) P^(power-r)
            if power >= r:
                term = ci * sp.Poly(sp.binomial(power, r) * P ** (power - r), P, domain=field)
                total += term
        out.append(_reduce(total, modulus))
    return out


def _series_mul(a, b, order, modulus):
    out = []
    for n in range(order):
        total = a[0] * 0
        for i in range(n + 1):
            total += a[i] * b[n - i]
        out.append(_reduce(total, modulus))
    return out


def _series_inverse(a, order, modulus):
    inv0 = a[0].invert(modulus)
    out = [inv0]
    for n in range(1, order):
        total = a[0] * 0
        for i in range(1, n + 1):
            total += a[i] * out[n - i]
        out.append(_reduce(-total * inv0, modulus))
    return out


def local_coefficients(
    numerator: sp.Poly, lead, factors, index: int, P: sp.Symbol, field, reduce: bool = True
):
    """``[a_1, ..., a_m]`` at the roots of ``factors[index]``, as polynomials in ``P``.

    Parameters
    ----------
    numerator : Poly in x
    lead : Expr
        Constant factor of the denominator.
    factors : sequence of (Poly, int)
        Monic denominator factors in x with multiplicities; their roots must
        be simple and distinct from factor to factor.
    index : int
        Which factor's roots.
    P : Symbol
        Stands for a root of ``factors[index]``.
    field : Domain
        A field holding every coefficient (e.g. ``QQ.frac_field(g, T)``).
    reduce : bool
        True: polynomials in P of degree below ``deg q`` (one inversion
        modulo ``q``, cheap over Q).  False: rational functions of P, no
        inversion -- the choice for a sum over the roots with many
        parameters, where the inversion would cost more than it saves.

    Examples
    --------
    >>> import sympy as sp
    >>> x, P = sp.symbols('x P')
    >>> q = sp.Poly(x**2 + 1, x)                       # R = 1/(x^2 + 1): residue 1/(2P)
    >>> [c.as_expr() for c in local_coefficients(sp.Poly(1, x), 1, [(q, 1)], 0, P, sp.QQ)]
    [-P/2]
    """
    q, m = factors[index]
    if not reduce:
        return _unreduced(numerator, lead, factors, index, P)
    modulus = sp.Poly(q.as_expr().subs(q.gen, P), P, domain=field)
    num = _taylor_at(numerator.set_domain(field), P, m, modulus, field)
    den = [sp.Poly(basic(lead), P, domain=field)] + [sp.Poly(0, P, domain=field)] * (m - 1)
    for j, (f, mult) in enumerate(factors):
        if j == index:
            continue
        power = sp.Poly(f.as_expr() ** mult, f.gen, domain=field)
        den = _series_mul(den, _taylor_at(power, P, m, modulus, field), m, modulus)
    local = _quotient_taylor(q.set_domain(field), P, m, modulus, field)
    for _ in range(m):
        den = _series_mul(den, local, m, modulus)
    series = _series_mul(num, _series_inverse(den, m, modulus), m, modulus)
    return [series[m - j] for j in range(1, m + 1)]


def _unreduced(numerator, lead, factors, index, P):
    """The coefficients as rational functions of P (no modular inversion)."""
    q, m = factors[index]
    x = q.gen
    h = sp.Dummy("h")
    quotient = sp.quo(q.as_expr(), x - P, x)  # exact: q(x)/(x - P), a polynomial in x, P
    rest = sp.Mul(*(f.as_expr() ** mult for j, (f, mult) in enumerate(factors) if j != index))
    local = (numerator.as_expr() / (lead * rest * quotient**m)).subs(x, P + h)
    if m == 1:
        return [sp.cancel(local.subs(h, 0))]
    series = sp.series(local, h, 0, m).removeO()
    return [sp.cancel(series.coeff(h, m - j)) for j in range(1, m + 1)]
