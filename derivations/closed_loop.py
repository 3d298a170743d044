"""Unity negative feedback around a controller and a plant in z.

``H(z) = C(z) G(z) / (1 + C(z) G(z))``; with ``C G = N/D`` in lowest terms the
characteristic polynomial is ``D + N`` (Ogata, *Discrete-Time Control
Systems*, 2nd ed., §3-5).
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from ._constants import abstract_constants
from ._fraction import split_fraction
from .errors import IllPosedLoopError, InvalidArgumentError

__all__ = ["closed_loop", "characteristic_polynomial", "difference_equation"]


def _loop_parts(C, G, z):
    """``(z, N, D, constants)``: ``C G = N / D`` in lowest terms, constants abstracted.

    Exponentials and other non-rational constants are generators while the
    common factors are cancelled (factor by factor, never ``sp.cancel`` on
    ``exp`` atoms, which rescales by such factors as ``180 e^{26/5}``).
    """
    z = _checks.as_symbol(z, "z")
    C, G = _checks.transfer_functions(z, C=C, G=G)  # expressions, python-control, (num, den)
    (Ca, Ga), consts = abstract_constants([C, G], variables={z})
    num, den = (sp.Mul(*parts) for parts in zip(*(sp.fraction(sp.together(e)) for e in (Ca, Ga))))
    if not (num.is_polynomial(z) and den.is_polynomial(z)):
        raise InvalidArgumentError(f"C*G = {C * G} is not a rational function of {z}")
    fraction = split_fraction(num, den, z)
    if fraction.numerator.is_zero:
        raise InvalidArgumentError("the loop gain C*G is zero: there is no feedback loop")
    denominator = sp.Poly(sp.expand(fraction.denominator_expr()), z)
    if sp.expand(consts.restore(denominator.as_expr() + fraction.numerator.as_expr())) == 0:
        raise IllPosedLoopError(
            f"the loop is ill-posed: 1 + C*G = 1 + ({C})*({G}) is identically zero "
            "(no closed loop exists)"
        )
    return z, fraction.numerator, denominator, consts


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


def characteristic_polynomial(C, G, z):
    """Characteristic polynomial ``D(z) + N(z)`` of ``1 + C(z) G(z) = 0``.

    Normalised to be monic in ``z`` when the leading coefficient is a number
    or a product of symbols; otherwise (a biproper loop, whose leading
    coefficient holds the gain, as ``1 + 2K``) it is left as ``D + N`` so that
    it stays a polynomial in the gain.  Its roots are the closed-loop poles.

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
    """
    z, num, den, consts = _loop_parts(C, G, z)
    poly = sp.Poly(den.as_expr() + num.as_expr(), z)
    if poly.degree() < 1:
        raise InvalidArgumentError(
            f"the loop C*G = {C * G} gives a constant characteristic polynomial"
        )
    return consts.restore(sp.expand(poly.as_expr() / _leading_factor(poly, consts)))


def closed_loop(C, G, z):
    """Closed-loop pulse transfer function ``C G / (1 + C G)``.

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
    z, num, den, consts = _loop_parts(C, G, z)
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
