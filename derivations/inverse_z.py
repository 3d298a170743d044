"""Exact inverse z-transform of a rational function.

Method (Ogata, *Discrete-Time Control Systems*, 2nd ed., §2-5): expand
``F(z)/z`` in partial fractions.  A term ``A/(z-p)^j`` of ``F(z)/z`` is the
term ``A z/(z-p)^j`` of ``F(z)``, whose inverse is
``A * binomial(k, j-1) * p^(k-j+1)`` for every ``k >= 0``; a term ``B/z^j``
(a pole at the origin, from computation delay or a proper-but-not-strictly
proper ``F``) is the finite term ``B * delta(k - j + 1)``.

The coefficients ``A`` are computed once per denominator factor for all of
its roots (:mod:`derivations._laurent`), as polynomials in a root ``p``.
Each factor's contribution is then written

* with explicit roots: real roots as geometric terms, complex-conjugate
  pairs ``p = rho e^{i phi}`` in real form
  ``2 binomial(k, j-1) rho^(k-j+1) (Re A cos((k-j+1)phi) - Im A sin((k-j+1)phi))``,
  the roots of a factor with complex coefficients as they are; or
* as a sum over its roots, ``RootSum(q, p -> sum_j A_j(p) binomial(k, j-1)
  p^(k-j+1))``, exact for any degree and any coefficients (symbolic,
  transcendental, complex) without solving ``q``.

``form`` chooses (see :mod:`derivations._poles`).  When the pole structure
depends on parameters the result is a ``Piecewise`` over every regime
(:mod:`derivations._regimes`).  Constants such as ``exp(-1/2)`` are
generators during the algebra (:mod:`derivations._constants`), so plants
with time constants take milliseconds, not minutes.
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from ._constants import abstract_constants
from ._fraction import has_complex_coefficients, split_fraction
from ._laurent import local_coefficients
from ._poles import FORMS
from ._regimes import by_pole_structure
from ._root_values import real_imag_at, value_at
from ._typing import ExprLike
from .errors import InvalidArgumentError

__all__ = ["inverse_z", "tidy"]


def _binomial_poly(k: sp.Symbol, n: int) -> sp.Expr:
    """``binomial(k, n)`` as a polynomial in ``k`` (zero at k = 0..n-1)."""
    return sp.expand(sp.ff(k, n) / sp.factorial(n))


def _angle(re: sp.Expr, im: sp.Expr, consts) -> sp.Expr:
    """Argument of ``re + i im`` for ``im > 0``, in (0, pi)."""
    sign = consts.sign(re)
    if sign == 0:
        return sp.pi / 2
    if sign == 1:
        return sp.atan(sp.cancel(im / re))
    if sign == -1:
        return sp.pi + sp.atan(sp.cancel(im / re))
    return sp.atan2(im, re)


def tidy(expr: sp.Expr) -> sp.Expr:
    """Cheap, exact tidying of a coefficient (no numeric approximation)."""
    expr = sp.cancel(expr)
    if expr.has(sp.CRootOf):
        return expr
    if expr.has(sp.Pow):
        expr = sp.radsimp(expr)
    return sp.factor(expr) if expr.free_symbols else expr


def _geometric(a: sp.Expr, root: sp.Expr, j: int, k: sp.Symbol) -> sp.Expr:
    if root == 0:
        return a * sp.KroneckerDelta(k, j - 1)
    return a * _binomial_poly(k, j - 1) * root ** (k - j + 1)


def _sequence(fraction, roots, k, consts) -> sp.Expr:
    """``f(k)`` from the partial fractions of ``fraction`` = F(z)/z, one structure."""
    field = fraction.field()
    P = sp.Dummy("p")
    terms = []
    for index, ((q, _), how) in enumerate(zip(fraction.factors, roots)):
        if how.summed:
            # reduced (a polynomial in the root) for a few plain parameters; with
            # constants as generators the modular inversion costs more than it saves
            symbols = fraction.domain_symbols()
            reduce = len(symbols) <= 2 and not (symbols & consts.symbols)
            coeffs = local_coefficients(
                fraction.numerator, fraction.lead, fraction.factors, index, P, field, reduce
            )
            body = sp.Add(
                *(
                    (sp.expand(c.as_expr()) if reduce else c)
                    * _binomial_poly(k, j - 1)
                    * P ** (k - j + 1)
                    for j, c in enumerate(coeffs, start=1)
                )
            )
            terms.append(sp.RootSum(sp.Poly(q.as_expr().subs(q.gen, P), P), sp.Lambda(P, body)))
            continue
        coeffs = local_coefficients(
            fraction.numerator, fraction.lead, fraction.factors, index, P, field
        )
        for root in how.real + how.complex:
            for j, c in enumerate(coeffs, start=1):
                terms.append(_geometric(tidy(value_at(c, root)), root, j, k))
        for u, v in how.pairs:
            rho = sp.sqrt(u**2 + v**2)
            phi = _angle(u, v, consts)
            for j, c in enumerate(coeffs, start=1):
                re_a, im_a = (tidy(x) for x in real_imag_at(c, u, v))
                shift = k - j + 1
                terms.append(
                    2
                    * _binomial_poly(k, j - 1)
                    * rho**shift
                    * (re_a * sp.cos(phi * shift) - im_a * sp.sin(phi * shift))
                )
    return sp.Add(*terms)


def inverse_z(F: ExprLike, z: sp.Symbol, k: sp.Symbol, form: str = "auto") -> sp.Expr:
    r"""Closed form of the sequence whose z-transform is the rational ``F(z)``.

    Parameters
    ----------
    F : Expr
        A proper rational function of ``z`` (``F(z) = sum_k f(k) z^{-k}``);
        coefficients may hold parameters, constants such as ``exp(-1/2)``
        or ``exp(-T/tau)``, and complex numbers.
    z : Symbol
        The transform variable.
    k : Symbol
        The sample index of the result (declare it ``integer=True,
        nonnegative=True`` for the tidiest output).
    form : {"auto", "radicals", "roots"}
        How each denominator factor's roots are written:
        ``"radicals"`` explicitly (radicals, or ``CRootOf`` for numeric
        rational factors of degree >= 3; refused for a factor of degree >= 3
        with symbolic or transcendental coefficients); ``"roots"`` as a sum
        over the roots of every factor of degree >= 2 (``RootSum``, no
        solving, any degree); ``"auto"``: explicit for factors of degree
        <= 2 and numeric rational factors up to degree 3, summed otherwise.

    Returns
    -------
    Expr
        ``f(k)``, valid for every integer ``k >= 0``: geometric, polynomial
        times geometric (repeated poles), ``rho^k (A cos k phi + B sin k phi)``
        (complex pairs of real inputs), ``RootSum`` terms, and
        ``KroneckerDelta`` terms (poles at ``z = 0``).  If the pole structure
        depends on parameters, a ``Piecewise`` over every regime, with no
        ``nan`` or ``zoo`` at the boundaries.  Evaluate a ``RootSum`` at any
        precision with :func:`derivations.evaluate_sequence`.

    Raises
    ------
    ValueError
        If ``F`` is not rational in ``z`` or is improper (no causal sequence
        has an improper z-transform), if a regime's condition cannot be
        solved (the message names it), or ``form="radicals"`` is impossible.

    See Also
    --------
    step_response : The inverse z-transform of a closed loop's response to a step.
    evaluate_sequence : Numbers of the sequence it returns.
    difference_equation : The recursion the sequence satisfies.

    Notes
    -----
    Partial fractions of ``F(z)/z``: Ogata, *Discrete-Time Control Systems*,
    2nd ed., Prentice Hall 1995, §2-5.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); k = sp.Symbol('k', integer=True, nonnegative=True)
    >>> inverse_z(z / (z - sp.Rational(1, 2)), z, k)
    (1/2)**k
    >>> inverse_z(1 / (z - 1)**2, z, k)   # one-sample-delayed ramp, minus delta
    k + KroneckerDelta(0, k) - 1
    >>> inverse_z(z / (z - sp.I), z, k)   # complex coefficients: i^k
    I**k
    >>> g, T = sp.symbols('g T', positive=True)
    >>> f = inverse_z(g*T / (z**2 - z + g*T), z, k)
    >>> [c for _, c in f.args]
    [Eq(T, 1/(4*g)), T*g < 1/4, True]
    >>> f = inverse_z(g*T / (z**3 - z**2 + g*T), z, k)   # two samples of delay: a cubic
    >>> f.args[-1][0].has(sp.RootSum), f.args[0][1]
    (True, Eq(T, 4/(27*g)))
    """
    z = _checks.as_symbol(z, "z")
    k = _checks.as_symbol(k, "k")
    if k == z:
        raise InvalidArgumentError(f"k must be a symbol other than z = {z}")
    F = _checks.transfer_function(F, z, "F")
    if form not in FORMS:
        raise InvalidArgumentError(
            f"form must be one of {', '.join(map(repr, FORMS))}, got {form!r}"
        )
    if k in F.free_symbols:
        raise InvalidArgumentError(f"F = {F} contains the sample index {k}")
    _checks.check_contains(F, z, "F")
    (F,), restore = _checks.real_symbols([F], exclude={z})  # parameters are real
    (F_abstract,), consts = abstract_constants([F], variables={z})
    num, den = sp.fraction(sp.together(F_abstract))
    if not (num.is_polynomial(z) and den.is_polynomial(z)):
        raise InvalidArgumentError(f"F = {F} is not a rational function of {z}")
    fraction = split_fraction(num, den, z)
    if fraction.numerator.is_zero:
        return sp.Integer(0)
    if fraction.numerator.degree() > fraction.degree:
        raise InvalidArgumentError(
            f"F = {F} is improper (numerator degree {fraction.numerator.degree()} > denominator "
            f"degree {fraction.degree} in {z}): it is not the z-transform of a causal sequence"
        )
    complex_coefficients = has_complex_coefficients(fraction)
    over_z = split_fraction(fraction.numerator.as_expr(), fraction.denominator_expr() * z, z)
    result = by_pole_structure(
        lambda frac, roots: _sequence(frac, roots, k, consts),
        over_z,
        consts,
        form=form,
        complex_coefficients=complex_coefficients,
    )
    return consts.restore(result).xreplace(restore.mapping)
