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
from ._checks import basic, shorten
from ._constants import abstract_constants, exp_of
from ._fraction import has_complex_coefficients, split_fraction
from ._laurent import local_coefficients
from ._regimes import by_pole_structure
from ._root_values import real_imag_at, value_at
from .errors import InvalidArgumentError, NotExactError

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


def _split_delay(G: sp.Expr, s: sp.Symbol, T: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Separate a transport delay ``exp(-L s)``: the rational part and ``L/T``."""
    exps = [e for e in G.atoms(sp.exp) if s in e.free_symbols]
    if not exps:
        return G, sp.Integer(0)
    rational = G
    samples = sp.Integer(0)
    for e in exps:
        exponent = sp.expand(e.args[0])
        coeff = exponent.coeff(s)
        if sp.simplify(exponent - coeff * s) != 0 or s in coeff.free_symbols:
            raise InvalidArgumentError(f"G contains {e}, which is not a transport delay exp(-L*s)")
        n = sp.simplify(-coeff / T)
        if n.is_negative or coeff.is_positive:
            raise InvalidArgumentError(
                f"G contains {e}, a time advance (negative delay L = {shorten(-coeff)}): "
                "the plant is not causal and has no pulse transfer function"
            )
        rational = rational.subs(e, 1)
        samples += n
    if sp.simplify(G - rational * sp.exp(-samples * T * s)) != 0:
        raise InvalidArgumentError(
            f"the delay in G = {G} must be a factor exp(-L*s) of the whole plant"
        )
    return rational, samples


def _whole_and_fraction(samples: sp.Expr, fraction, T: sp.Expr) -> tuple[int, sp.Expr]:
    """``L/T = d + lam``: the whole samples ``d`` and the fraction ``0 <= lam < 1``.

    A number is split by ``floor``; a symbolic ``L/T`` must be ``d + fraction``
    with ``fraction`` the symbol the caller declared to lie in ``[0, 1)``.
    """
    if fraction is None and samples.is_number:
        d = int(sp.floor(samples))
        return d, samples - d  # exact: floats were read as decimals at the door
    rest = sp.simplify(samples - fraction) if fraction is not None else None
    if rest is None or not (rest.is_integer and rest.is_nonnegative):
        hint = (
            f"L/T - {fraction} = {rest} is not a whole number"
            if fraction is not None
            else f"L/T = {shorten(samples)} is not a number"
        )
        raise InvalidArgumentError(
            f"cannot split the delay exp(-L*s), L = {shorten(samples * T)}, into whole samples "
            f"and a fraction ({hint}): the modified z-transform needs L = (d + lam)*T with a "
            "whole d >= 0 and 0 <= lam < 1; write L so and pass delay_fraction=lam"
        )
    return int(rest), fraction


def _check_fraction(fraction):
    """``delay_fraction``: None or a real symbol (its range [0, 1) is the caller's statement)."""
    if fraction is None:
        return None
    fraction = _checks.as_symbol(fraction, "delay_fraction")
    if fraction.is_real is False or fraction.is_negative:
        raise InvalidArgumentError(
            f"delay_fraction = {fraction} must be a real symbol with 0 <= {fraction} < 1"
        )
    return fraction


def _shifted_coefficients(a: list, base: sp.Expr, shift: sp.Expr, T: sp.Expr) -> list:
    """Laurent coefficients of ``F(s) e^{shift s T}`` at a pole from those of ``F``.

    ``a[j-1]`` is the coefficient of ``(s - p)^-j`` (j = 1..m) and ``base`` is
    ``e^{shift p T}``; with ``e^{shift s T} = base sum_l (shift T)^l/l! (s-p)^l``
    the new coefficient of ``(s - p)^-(l+1)`` is
    ``base sum_{j >= l} a[j] (shift T)^(j-l)/(j-l)!``.  The residues of
    ``F(s) e^{shift s T} z/(z - e^{sT})`` are then those of the unshifted
    sum with these coefficients: the modified z-transform reuses every kernel.
    """
    m = len(a)
    return [
        base * sp.Add(*(a[j] * (shift * T) ** (j - l) / sp.factorial(j - l) for j in range(l, m)))
        for l in range(m)
    ]


def _to_poly(expr, gens, J, domain) -> sp.Poly:
    """``expr`` as a polynomial in ``gens`` over ``domain``, with ``I`` written as the generator J."""
    return sp.Poly(basic(expr).xreplace({sp.I: J}), *gens, domain=domain)


def _reduce_i(p: sp.Poly, i_squared: sp.Poly) -> sp.Poly:
    """``p`` modulo J^2 + 1 (J, the imaginary unit, is the first generator)."""
    return p.rem(i_squared) if p.degree(0) >= 2 else p


def _piece_numerator(a, m, value, kernels, gens, J, i_squared):
    """``z sum_j a_j Q_{j-1}(value, z) (z - value)^{m-j}`` as a polynomial (J for i)."""
    z, domain = gens[1], i_squared.domain
    A_value = _to_poly(value, gens, J, domain)
    z_poly = sp.Poly(z, *gens, domain=domain)
    total = sp.Poly(0, *gens, domain=domain)
    for j in range(1, m + 1):
        kernel = sp.Poly(0, *gens, domain=domain)
        for (pa, pz), c in kernels[j - 1].terms():
            kernel += _reduce_i(A_value**pa, i_squared) * z_poly**pz * c
        term = _to_poly(a[j - 1], gens, J, domain) * _reduce_i(kernel, i_squared)
        if m - j:
            term *= _reduce_i((z_poly - A_value) ** (m - j), i_squared)
        total += _reduce_i(term, i_squared)
    return _reduce_i(total * z_poly, i_squared)


def _zoh_strictly_proper(fraction, roots, z, T, consts, shift=None):
    """(1 - 1/z) Z[F(s)]: numerator (a Poly in z and the generators) and denominator factors.

    With ``shift = mu`` it is ``(1 - 1/z) sum_n f((n + mu) T) z^-n`` instead
    (the modified z-transform, Åström--Wittenmark §2.3; residues of
    ``F(s) e^{mu s T} z/(z - e^{sT})``), see :func:`_shifted_coefficients`.

    Pieces are summed in polynomial arithmetic over Q, the generators as
    variables and the imaginary unit as a variable J reduced by J^2 = -1:
    far faster than expanding expressions.  A conjugate pair contributes
    ``2 Re[N_p(z) (z - conj a)^m] / (z^2 - 2 E C z + E^2)^m`` with
    ``a = E (C + i S)``, reduced by ``S^2 = 1 - C^2``.
    """
    field = fraction.field()
    P = sp.Dummy("p")
    exponents = []
    for how in roots:
        if how.summed:
            raise _symbolic_factor_error(fraction, consts)
        exponents += [r * T for r in how.real + how.complex] + [u * T for u, _ in how.pairs]
    if shift is not None:
        exponents += [shift * e for e in exponents]
    consts.add_exponents([consts.restore(e) for e in exponents])
    items = []  # (a_j list, value of e^{pT}, m, (E, C, S) for a pair or None)
    for index, ((_, m), how) in enumerate(zip(fraction.factors, roots)):
        coeffs = local_coefficients(
            fraction.numerator, fraction.lead, fraction.factors, index, P, field
        )
        for root in how.real + how.complex:
            a = [consts.abstract(sp.expand(value_at(c, root))) for c in coeffs]
            if shift is not None:
                base = consts.abstract(exp_of(shift * consts.restore(root) * T))
                a = _shifted_coefficients(a, base, shift, T)
            items.append((a, consts.abstract(exp_of(consts.restore(root) * T)), m, None))
        for u, v in how.pairs:
            a = [
                consts.abstract(sp.expand(re)) + sp.I * consts.abstract(sp.expand(im))
                for re, im in (real_imag_at(c, u, v) for c in coeffs)
            ]
            u0, v0 = consts.restore(u), consts.restore(v)
            E = consts.abstract(exp_of(u0 * T))
            C = consts.abstract(sp.cos(v0 * T))
            S = consts.abstract(sp.sin(v0 * T))
            if shift is not None:
                base = consts.abstract(exp_of(shift * u0 * T)) * (
                    consts.abstract(sp.cos(shift * v0 * T))
                    + sp.I * consts.abstract(sp.sin(shift * v0 * T))
                )
                a = _shifted_coefficients(a, base, shift, T)
            items.append((a, E * (C + sp.I * S), m, (E, C, S)))
    J = sp.Dummy("J")
    symbols = set()
    for a, value, _, _ in items:
        for e in [*a, value]:
            symbols |= basic(e).free_symbols
    symbols |= basic(T).free_symbols
    symbols -= {z}
    # generators are ring variables (fast); parameters live in the coefficient
    # field, since residues divide by them -- and so do generators if they must
    generators = sorted(symbols & consts.symbols, key=str)
    params = sorted(symbols - consts.symbols, key=str)
    try:
        return _sum_pieces(items, z, T, J, generators, params)
    except sp.PolynomialError:
        return _sum_pieces(items, z, T, J, [], generators + params)


def _sum_pieces(items, z, T, J, generators, params):
    domain = sp.QQ.frac_field(*params) if params else sp.QQ
    gens = [J, z] + generators
    A = sp.Dummy("A")
    i_squared = sp.Poly(J**2 + 1, *gens, domain=domain)
    kernels = {m: [sp.Poly(k, A, z) for k in _hold_kernels(A, z, T, m)] for _, _, m, _ in items}
    z_poly = sp.Poly(z, *gens, domain=domain)
    pieces = []  # (numerator Poly, denominator Poly, base expression, power)
    for a, value, m, pair in items:
        if pair is None:
            num = _piece_numerator(a, m, value, kernels[m], gens, J, i_squared)
            base = _to_poly(z - value, gens, J, domain)
            pieces.append((num, _reduce_i(base**m, i_squared), z - value, m))
            continue
        E, C, S = pair
        conj = _to_poly(z - E * (C - sp.I * S), gens, J, domain) ** m
        product = _piece_numerator(a, m, value, kernels[m], gens, J, i_squared) * conj
        real = 2 * _reduce_i(product, i_squared).eval(J, 0)  # 2 Re: the J-free part
        if S in real.gens and C in real.gens:  # reduce by S^2 = 1 - C^2
            order = [S] + [g for g in real.gens if g != S]
            real = sp.Poly(real.as_expr(), *order, domain=domain)
            real = real.rem(sp.Poly(S**2 + C**2 - 1, *order, domain=domain))
        quadratic = z**2 - 2 * E * C * z + E**2
        num = _to_poly(real.as_expr(), gens, J, domain)
        pieces.append((num, _to_poly(quadratic, gens, J, domain) ** m, quadratic, m))
    total = sp.Poly(0, *gens, domain=domain)
    for i, (num, _, _, _) in enumerate(pieces):
        term = num
        for j, (_, den, _, _) in enumerate(pieces):
            if j != i:
                term *= den
        total += term
    # multiply by (z - 1)/z: z divides every piece; (z - 1) cancels against the
    # pole of F at s = 0 when there is one (there is none if G(0) = 0)
    total = _divide_by_z(total, z)
    factors, cancelled = [], False
    for _, _, base, power in pieces:
        if base == z - 1 and not cancelled:
            power, cancelled = power - 1, True
        if power:
            factors.append(base**power)
    if not cancelled:
        total *= z_poly - 1
    return _coefficients_in_z(total, J, z), factors


def _divide_by_z(total: sp.Poly, z) -> sp.Poly:
    """``total / z`` by lowering the power of z in each term (z divides every term).

    The same as ``total.exquo(z)``, which runs the general multivariate
    division: seconds for a quintic with a fractional delay, here milliseconds.
    """
    iz = total.gens.index(z)
    terms = {}
    for monom, c in total.terms():
        if monom[iz] == 0:
            raise AssertionError("z does not divide the summed numerator")  # pragma: no cover
        terms[monom[:iz] + (monom[iz] - 1,) + monom[iz + 1 :]] = c
    if not terms:
        return total
    return sp.Poly.from_dict(terms, *total.gens, domain=total.domain)


def _coefficients_in_z(total: sp.Poly, J, z) -> dict:
    """``{power of z: coefficient expression}`` of the summed numerator (J -> I)."""
    gens = total.gens
    iz = gens.index(z)
    groups: dict = {}
    for monom, c in total.terms():
        groups.setdefault(monom[iz], {})[monom[:iz] + monom[iz + 1 :]] = c
    rest = gens[:iz] + gens[iz + 1 :]
    out = {}
    for power, terms in groups.items():
        coefficient = sp.Poly.from_dict(terms, *rest, domain=total.domain)
        out[power] = (coefficient, coefficient.as_expr().xreplace({J: sp.I}))
    return out


#: the documented range: exact ZOH of numeric plants with irreducible factors
#: up to this degree (order 6 takes about 2 s; degree 8 would take minutes)
MAX_IRREDUCIBLE_DEGREE = 6
MAX_ORDER = 10


def _check_size(fraction, consts) -> None:
    order = fraction.degree
    biggest = max((f.degree() for f, _ in fraction.factors), default=0)
    if order > MAX_ORDER or biggest > MAX_IRREDUCIBLE_DEGREE:
        shown = next(
            consts.restore(f.as_expr()) for f, _ in fraction.factors if f.degree() == biggest
        )
        raise InvalidArgumentError(
            f"the plant is beyond the exact range of zoh_discretize (order <= {MAX_ORDER}, "
            f"irreducible factors of degree <= {MAX_IRREDUCIBLE_DEGREE}; here order {order} with "
            f"the factor {shorten(shown)} of degree {biggest}): the exact result would take "
            "minutes. Use control.c2d on numbers, or split the plant into smaller factors"
        )


#: a fractional delay doubles the exponential generators: irreducible factors of
#: degree 5 take about 10 s, degree 6 close to a minute, so they are refused
MAX_FRACTIONAL_IRREDUCIBLE_DEGREE = 5


def _check_fractional_size(fraction, consts) -> None:
    biggest = max((f.degree() for f, _ in fraction.factors), default=0)
    if biggest > MAX_FRACTIONAL_IRREDUCIBLE_DEGREE:
        shown = next(
            consts.restore(f.as_expr()) for f, _ in fraction.factors if f.degree() == biggest
        )
        raise NotExactError(
            f"a fractional delay with the irreducible factor {shorten(shown)} of degree "
            f"{biggest} (> {MAX_FRACTIONAL_IRREDUCIBLE_DEGREE}) would take minutes exactly. "
            "Choose T so that L/T is a whole number (the ordinary ZOH handles degree 6), "
            "or sample numerically: derivations.statespace.zoh_state_space gives Phi, "
            "Gamma0, Gamma1 for numbers, scipy.linalg.expm for floats"
        )


def _symbolic_factor_error(fraction, consts) -> NotExactError:
    big = [consts.restore(f.as_expr()) for f, _ in fraction.factors if f.degree() >= 3]
    return NotExactError(
        f"the plant's denominator has the factor {big[0] if big else '?'} of degree >= 3 "
        "with symbolic or irrational coefficients: its poles have no closed form, so "
        "neither has e^(pT); substitute rational numbers for its coefficients"
    )


#: coefficients with more terms than this are left expanded: factoring them
#: costs seconds and does not make them readable
_FACTOR_LIMIT = 60


def _tidy_coefficient(c: sp.Expr) -> sp.Expr:
    c = sp.powsimp(sp.expand(c))
    return sp.factor(c) if c.free_symbols else c


def _assemble(
    num: dict,
    den_factors: list[sp.Expr],
    feedthrough: sp.Expr,
    delay: int,
    z: sp.Symbol,
    factor_limit: int = _FACTOR_LIMIT,
) -> sp.Expr:
    """``(feedthrough + num/den) / z^delay`` with a factored, monic denominator.

    ``num`` maps powers of z to (Poly, expression) coefficients; the
    denominator factors are monic in z.  Small coefficients are tidied
    (factored), so e.g. ``K/(s(tau s + 1))`` reads
    ``(c1 z + c0) / ((z - 1)(z - e^{-T/tau}))``; long ones stay expanded.
    """
    den = sp.Mul(*den_factors)
    coefficients = {power: expr for power, (_, expr) in num.items()}
    if feedthrough != 0:
        for (power,), c in sp.Poly(den, z).terms():
            coefficients[power] = coefficients.get(power, 0) + feedthrough * c
    sizes = {power: len(poly.terms()) for power, (poly, _) in num.items()}
    numerator = sp.Add(
        *(
            (_tidy_coefficient(c) if sizes.get(power, 0) <= factor_limit else c) * z**power
            for power, c in coefficients.items()
        )
    )
    if numerator == 0:
        return sp.Integer(0)
    return numerator / (den * z**delay)


def zoh_discretize(G, s, z, T, delay=0, *, delay_fraction=None):
    r"""Exact ZOH pulse transfer function ``(1 - z^-1) Z[G(s)/s] z^-delay``.

    Parameters
    ----------
    G : Expr
        A proper rational function of ``s`` (any poles: at zero, repeated,
        complex; a direct feed-through term; symbolic coefficients), optionally
        times a transport delay ``exp(-L*s)``, any ``L >= 0``.  With
        ``L = (d + lam) T``, ``d`` whole and ``0 < lam < 1``, the result is the
        modified z-transform ``z^-(d+1) (1 - z^-1) sum_n f((n + 1 - lam) T) z^-n``
        of the step response ``f`` (Åström--Wittenmark, *Computer-Controlled
        Systems*, 3rd ed., §2.3; Franklin--Powell--Workman §4.3.4).
    s, z : Symbol
        Laplace and z-transform variables.
    T : Expr
        Sampling period: a positive number or a symbol declared positive.
    delay : int
        Extra whole samples of delay (e.g. one sample of computation delay).
    delay_fraction : Symbol, optional
        For a symbolic ``L``: the symbol ``lam`` with ``L = (d + lam) T``;
        passing it states ``0 <= lam < 1`` (SymPy has no assumption for
        that range).  A plant with a direct feed-through gets a
        ``Piecewise`` with its own branch at ``lam = 0``.  Numeric ``L/T``
        needs no keyword: it is split by ``floor``.

    Returns
    -------
    Expr
        ``N(z)/D(z)`` with real coefficients and ``D`` monic; a ``Piecewise``
        if the plant's pole structure depends on its symbols.

    Raises
    ------
    ValueError
        ``T <= 0``, a negative delay, an improper or non-rational ``G``, a
        symbolic delay ``exp(-L s)`` not written ``L = (d + lam) T`` with
        ``delay_fraction=lam``, non-finite numbers.
    TypeError
        A non-integer ``delay`` or arguments that are not SymPy objects.
    NotExactError
        A fractional delay with an irreducible factor of degree 6 (exact,
        it would take minutes; the message names the alternatives).

    See Also
    --------
    closed_loop : The closed loop of a controller and this plant.
    characteristic_polynomial : Its denominator, for the stability tests.
    to_control : The same plant as a python-control TransferFunction.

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
    >>> zoh_discretize(sp.exp(-s/20)/s, s, z, sp.Rational(1, 10))  # half a sample
    (z/20 + 1/20)/(z*(z - 1))
    """
    s = _checks.as_symbol(s, "s")
    z = _checks.as_symbol(z, "z")
    T = _checks.check_period(_checks.exact(T, "T"))
    delay = _checks.check_delay(delay)
    if z == s:
        raise InvalidArgumentError(
            f"z and s are the same symbol {s}: the plant's variable and the pulse "
            "transfer function's must differ"
        )
    fraction_symbol = _check_fraction(delay_fraction)
    G = _checks.transfer_function(G, s, "G", continuous=True)
    if z in G.free_symbols:
        raise InvalidArgumentError(f"G = {G} contains {z}; it must be a function of {s} only")
    _checks.check_contains(G, s, "G")
    G, samples = _split_delay(G, s, T)
    transport, fraction = _whole_and_fraction(samples, fraction_symbol, T)
    num, den = _checks.as_rational_function(G, s, "G")
    if num.degree() > den.degree():
        raise InvalidArgumentError(
            f"G = {G} is improper (numerator degree {num.degree()} > denominator degree "
            f"{den.degree()}): a ZOH plant must be proper"
        )
    feedthrough = num.LC() / den.LC() if num.degree() == den.degree() and not num.is_zero else 0
    remainder = sp.expand(num.as_expr() - feedthrough * den.as_expr())

    total_delay = delay + transport
    if fraction != 0:
        if feedthrough != 0 and not fraction.is_number:
            # lam = 0 is the ordinary ZOH: D u(k) rather than D u(k - 1)
            at_zero = _zoh_rational(remainder, den, feedthrough, s, z, T, total_delay)
            at_fraction = _fractional_zoh(
                remainder, den, feedthrough, s, z, T, total_delay, fraction
            )
            return sp.Piecewise((at_zero, sp.Eq(fraction, 0)), (at_fraction, True))
        return _fractional_zoh(remainder, den, feedthrough, s, z, T, total_delay, fraction)
    return _zoh_rational(remainder, den, feedthrough, s, z, T, total_delay)


def _fractional_zoh(remainder, den, feedthrough, s, z, T, total_delay, fraction):
    """ZOH with the delay ``(total_delay + fraction) T``, ``0 < fraction < 1``.

    The sample ``k`` of the step response is ``f(kT - fraction T)``, zero at
    ``k = 0``: one more whole sample and the shift ``1 - fraction``; the
    feed-through ``D`` arrives one sample late, ``D z^-1``.
    """
    return _zoh_rational(remainder, den, feedthrough, s, z, T, total_delay + 1, shift=1 - fraction)


def _zoh_rational(remainder, den, feedthrough, s, z, T, total_delay, shift=None):
    """``feedthrough + (1 - z^-1) Z_shift[remainder/(den s)]`` over ``z^total_delay``."""
    exprs = [remainder, sp.expand(den.as_expr() * s), feedthrough]
    if shift is not None:
        exprs.append(shift)
    exprs, restore = _checks.real_symbols(exprs, exclude={s})
    if shift is not None:
        shift = exprs.pop()
    (remainder, denominator, feedthrough), consts = abstract_constants(exprs, variables={s})
    if sp.expand(remainder) == 0:
        return (consts.restore(feedthrough) / z**total_delay).xreplace(restore.mapping)
    fraction = split_fraction(remainder, denominator, s)
    _check_size(fraction, consts)
    if shift is not None:
        _check_fractional_size(fraction, consts)

    def compute(frac, roots):
        n, factors = _zoh_strictly_proper(frac, roots, z, T, consts, shift=shift)
        # a shift doubles the generators (e^{mu p T}): factor only short coefficients
        limit = _FACTOR_LIMIT if shift is None else _FACTOR_LIMIT // 6
        return _assemble(n, factors, feedthrough, total_delay, z, limit)

    try:
        result = by_pole_structure(
            compute,
            fraction,
            consts,
            form="radicals",  # e^{pT} needs every pole explicitly (CRootOf at worst)
            complex_coefficients=has_complex_coefficients(fraction),
        )
    except NotExactError:  # a factor of degree >= 3 without explicit roots
        raise _symbolic_factor_error(fraction, consts) from None
    result = consts.restore(result)
    return result.xreplace(restore.mapping)
