"""Unity negative feedback around a controller and a plant in z.

``H(z) = C(z) G(z) / (1 + C(z) G(z))``; with ``C G = N/D`` in lowest terms the
input-output characteristic polynomial is ``D + N`` (Ogata, *Discrete-Time
Control Systems*, 2nd ed., §3-5).

**Internal stability.**  A mode of ``C`` or ``G`` that cancels in the product
``C G`` is invisible in ``H`` but still in the loop (Franklin--Powell--Workman,
*Digital Control of Dynamic Systems*, 3rd ed.; Åström--Wittenmark,
*Computer-Controlled Systems*, 3rd ed., on internal stability).  The polynomial of the whole
loop is ``D_C D_G + N_C N_G = c(z) (D + N)`` with ``c`` the cancelled common
factors.  :func:`characteristic_polynomial` returns ``D + N`` times the
cancelled factors that are *not provably* strictly inside the unit circle
(decided exactly by :func:`~derivations.is_schur_stable`; a factor whose
coefficients hold parameters counts as not proved) and warns
(:class:`~derivations.errors.InternalStabilityWarning`).  A stable
cancellation (``|a| < 1``) is harmless and dropped, so loops without an
unstable or marginal cancellation get exactly the input-output polynomial
as before.  ``internal=False`` asks for the input-output polynomial ``D + N``
always.  Cancellation is found in the ring of the constants' generators, so
it does not depend on how a constant is spelled (``E``, ``exp(1)``,
``1/exp(-1)``).

**Regimes.**  A ``Piecewise`` plant or controller (from
:func:`~derivations.zoh_discretize` with a symbolic damping ratio) is
handled branch by branch: the result is a ``Piecewise`` with the same
conditions.
"""

from __future__ import annotations

import warnings

import sympy as sp

from . import _checks
from ._constants import abstract_constants
from ._fraction import split_cancelling
from .errors import IllPosedLoopError, InternalStabilityWarning, InvalidArgumentError

__all__ = ["closed_loop", "characteristic_polynomial", "difference_equation"]


def _by_branch(build, C, G, z):
    """``build(C, G, z)`` branch by branch when ``C`` or ``G`` is a ``Piecewise``; else None."""
    if isinstance(C, sp.Piecewise):
        return sp.Piecewise(*((build(expr, G, z), cond) for expr, cond in C.args))
    if isinstance(G, sp.Piecewise):
        return sp.Piecewise(*((build(C, expr, z), cond) for expr, cond in G.args))
    return None


def _hidden_modes(cancelled, z, consts) -> sp.Expr:
    """Product of the cancelled factors not proved to lie strictly inside the unit circle."""
    from .stability import is_schur_stable  # noqa: PLC0415  (stability imports this module)

    hidden = sp.Integer(1)
    for factor, multiplicity in cancelled:
        coeffs = [consts.restore(c) for c in factor.all_coeffs()]
        if any(c.free_symbols for c in coeffs) or not is_schur_stable(coeffs):
            hidden *= factor.as_expr() ** multiplicity
    return hidden


def _loop_parts(C, G, z):
    """``(z, N, D, constants, hidden)``: ``C G = N / D`` in lowest terms, constants abstracted.

    Exponentials and other non-rational constants are generators while the
    common factors are cancelled (factor by factor, never ``sp.cancel`` on
    ``exp`` atoms, which rescales by such factors as ``180 e^{26/5}``).
    ``hidden`` is the product of the cancelled factors that are not provably
    Schur-stable (in the generators), 1 if none.
    """
    z = _checks.as_symbol(z, "z")
    C, G = _checks.transfer_functions(z, C=C, G=G)  # expressions, python-control, (num, den)
    (Ca, Ga), consts = abstract_constants([C, G], variables={z})
    num, den = (sp.Mul(*parts) for parts in zip(*(sp.fraction(sp.together(e)) for e in (Ca, Ga))))
    if not (num.is_polynomial(z) and den.is_polynomial(z)):
        raise InvalidArgumentError(f"C*G = {C * G} is not a rational function of {z}")
    fraction, cancelled = split_cancelling(num, den, z)
    if fraction.numerator.is_zero:
        raise InvalidArgumentError("the loop gain C*G is zero: there is no feedback loop")
    denominator = sp.Poly(sp.expand(fraction.denominator_expr()), z)
    if sp.expand(consts.restore(denominator.as_expr() + fraction.numerator.as_expr())) == 0:
        raise IllPosedLoopError(
            f"the loop is ill-posed: 1 + C*G = 1 + ({C})*({G}) is identically zero "
            "(no closed loop exists)"
        )
    hidden = _hidden_modes(cancelled, z, consts)
    return z, fraction.numerator, denominator, consts, hidden


def _warn_hidden(hidden, consts, kept: bool) -> None:
    if hidden == 1:
        return
    what = (
        "it is kept in the characteristic polynomial"
        if kept
        else "the input-output result does not show it (the loop is not internally stable "
        "unless that mode is)"
    )
    warnings.warn(
        f"the mode(s) {consts.restore(sp.factor(hidden))} = 0, not proved strictly inside the "
        f"unit circle, cancel between the controller and the plant: {what}",
        InternalStabilityWarning,
        stacklevel=3,
    )


def _leading_factor(poly: sp.Poly, consts) -> sp.Expr:
    """The leading coefficient when it is a rational number or a product of symbols, else 1.

    Dividing by a sum such as ``1 + 2K`` (a biproper loop) would turn a
    polynomial in the gain into a rational function of it; dividing by a
    transcendental constant would only make the coefficients longer.
    """
    lc = poly.LC()  # never zero: the leading coefficient of a Poly
    if lc.free_symbols & consts.symbols or any(isinstance(f, sp.Add) for f in sp.Mul.make_args(lc)):
        return sp.S.One
    return lc


def characteristic_polynomial(C, G, z, *, internal: bool = True):
    """Characteristic polynomial of the loop ``1 + C(z) G(z) = 0``.

    Parameters
    ----------
    C, G : Expr
        Controller and plant pulse transfer functions (a ``Piecewise`` is
        handled branch by branch).
    z : Symbol
    internal : bool
        True (default): ``D + N`` times every mode that cancels between ``C``
        and ``G`` and is not provably strictly inside the unit circle, with an
        :class:`~derivations.errors.InternalStabilityWarning` -- so
        :func:`~derivations.stable_interval` never calls an internally
        unstable loop stable.  False: the input-output polynomial ``D + N``
        of ``C G = N/D`` in lowest terms.  Both are identical unless an
        unstable or marginal mode cancels.

    Returns
    -------
    Expr
        Monic in ``z`` when the leading coefficient is a number or a product
        of symbols; otherwise (a biproper loop, whose leading coefficient
        holds the gain, as ``1 + 2K``) left as is so that it stays a
        polynomial in the gain.  Its roots are the closed-loop poles.

    See Also
    --------
    closed_loop : The closed-loop transfer function itself.
    stable_interval : The parameter values for which its roots are inside the unit circle.
    jury_conditions : The Jury test on it.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> characteristic_polynomial(g, T/(z**2 - z), z)   # the report's loop
    T*g + z**2 - z
    >>> import warnings; K = sp.Symbol('K')
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     characteristic_polynomial(K*(z - 2)/(z - 1), 1/(z - 2), z)   # hidden pole z = 2
    K*z - 2*K + z**2 - 3*z + 2
    >>> characteristic_polynomial(K*(z - 2)/(z - 1), 1/(z - 2), z, internal=False)
    K + z - 1
    """
    branched = _by_branch(
        lambda c, g, v: characteristic_polynomial(c, g, v, internal=internal),
        C,
        G,
        z,
    )
    if branched is not None:
        return branched
    z, num, den, consts, hidden = _loop_parts(C, G, z)
    poly = sp.Poly(den.as_expr() + num.as_expr(), z)
    if poly.degree() < 1 and (not internal or hidden == 1):
        raise InvalidArgumentError(
            f"the loop C*G = {C * G} gives a constant characteristic polynomial"
        )
    if internal and hidden != 1:
        _warn_hidden(hidden, consts, kept=True)
        poly = sp.Poly(poly.as_expr() * hidden, z)
    return consts.restore(sp.expand(poly.as_expr() / _leading_factor(poly, consts)))


def closed_loop(C, G, z):
    """Closed-loop pulse transfer function ``C G / (1 + C G)``.

    This is the input-output map: a mode that cancels between ``C`` and
    ``G`` does not appear; if it is not provably stable an
    :class:`~derivations.errors.InternalStabilityWarning` says so (decide
    stability with :func:`characteristic_polynomial`).  A ``Piecewise``
    ``C`` or ``G`` gives a ``Piecewise`` with the same conditions.

    See Also
    --------
    characteristic_polynomial : Its denominator.
    zoh_discretize : The pulse transfer function of a continuous plant.
    difference_equation : The recursion it stands for.
    step_response : Its exact step response.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> closed_loop(g, T/(z**2 - z), z)                  # the report's eq. (4)
    T*g/(T*g + z**2 - z)
    >>> K = sp.Symbol('K')
    >>> characteristic_polynomial(K, (2*z - 1)/(z - sp.Rational(1, 3)), z)  # biproper
    6*K*z - 3*K + 3*z - 1
    """
    branched = _by_branch(closed_loop, C, G, z)
    if branched is not None:
        return branched
    z, num, den, consts, hidden = _loop_parts(C, G, z)
    _warn_hidden(hidden, consts, kept=False)
    total = sp.Poly(den.as_expr() + num.as_expr(), z)
    lc = _leading_factor(total, consts)
    return consts.restore(sp.expand(num.as_expr() / lc)) / consts.restore(
        sp.expand(total.as_expr() / lc)
    )


def difference_equation(H, z, k, y=sp.Function("y"), u=sp.Function("u")):
    """The difference equation ``y(k) = ...`` realising ``Y/U = H(z)``.

    ``H = (b_0 z^m + ...) / (z^n + a_1 z^{n-1} + ...)`` becomes
    ``y(k) = -a_1 y(k-1) - ... + b_0 u(k-n+m) + ...`` (shift form).

    See Also
    --------
    closed_loop : The transfer function to write as a recursion.
    evaluate_sequence : Numbers of a sequence, to check the recursion.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); k = sp.Symbol('k', integer=True)
    >>> g, T = sp.symbols('g T', positive=True)
    >>> difference_equation(g*T/(z**2 - z + g*T), z, k)
    Eq(y(k), T*g*u(k - 2) - T*g*y(k - 2) + y(k - 1))
    """
    z = _checks.as_symbol(z, "z")
    k = _checks.as_symbol(k, "k")
    num, den = _checks.as_rational_function(_checks.transfer_function(H, z, "H"), z, "H")
    if num.degree() > den.degree():
        raise InvalidArgumentError(
            f"H = {H} is improper: the difference equation would not be causal"
        )
    n, lc = den.degree(), den.LC()
    rhs = -sp.Add(*(c / lc * y(k - (n - i)) for (i,), c in den.terms() if i < n))
    rhs += sp.Add(*(c / lc * u(k - (n - i)) for (i,), c in num.terms()))
    return sp.Eq(y(k), rhs)
