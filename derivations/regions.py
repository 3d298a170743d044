"""The exact stable region of a characteristic polynomial in two parameters.

For ``P(z; p, q)`` with real coefficients polynomial in ``p`` and ``q``:

* the region is Jury's conditions (Ogata, *Discrete-Time Control Systems*,
  2nd ed., §4-3) as polynomial inequalities in ``p`` and ``q``: each
  ``|a| < b`` becomes ``a < b`` and ``-a < b``, each ``|b_{n-1}| > |b_0|``
  becomes ``b_{n-1}^2 - b_0^2 > 0``;
* its boundary lies on the D-decomposition curves (Ackermann, *Robust
  Control*, ch. 2; Åström--Wittenmark §3.3): a real root crosses at
  ``P(1) = 0`` or ``P(-1) = 0``, a complex pair at ``P(e^{i theta}) = 0``,
  ``0 < theta < pi`` -- two real equations, ``sum a_k cos(k theta) = 0`` and
  ``sum a_k sin(k theta) = 0``; for ``P`` affine in ``(p, q)`` they are
  linear and give the curve ``(p(theta), q(theta))`` explicitly.

:func:`report_pi_polynomial` is the example: the report's plant with one
sample of delay, ``T/(z (z - 1))``, under the PI controller
``Kp + Ki T z/(z - 1)``; in ``p = Kp T`` and ``q = Ki T^2`` the
characteristic polynomial ``z^3 - 2 z^2 + (1 + p + q) z - p`` holds no ``T``.
The plot is :func:`derivations.presentation.region_plot.plot_stable_region`.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import _checks
from .errors import InvalidArgumentError
from .jury import jury_conditions

__all__ = ["StableRegion", "report_pi_polynomial", "stable_region"]


@dataclass(frozen=True)
class StableRegion:
    """The stable set of ``(p, q)``: conditions and D-decomposition boundaries.

    Attributes
    ----------
    parameters : tuple of Symbol
    conditions : list of Relational
        Strict polynomial inequalities in ``p, q``; all hold iff stable.
    real_boundaries : tuple of Expr
        ``P(1)`` and ``P(-1)`` (each boundary curve is ``expr = 0``).
    complex_equations : tuple of Expr
        ``Re P(e^{i theta})`` and ``Im P(e^{i theta}) / sin(theta)``, both ``= 0``.
    complex_boundary : tuple of Expr or None
        ``(p(theta), q(theta))`` when ``P`` is affine in ``(p, q)``.
    theta : Symbol
    """

    parameters: tuple
    conditions: list
    real_boundaries: tuple
    complex_equations: tuple
    complex_boundary: tuple | None
    theta: sp.Symbol

    @property
    def condition(self) -> sp.Boolean:
        """The conditions joined with ``And``."""
        return sp.And(*self.conditions)

    def contains(self, p_value, q_value) -> bool:
        """Whether ``(p, q)`` is stable, decided exactly (rational or exact numbers)."""
        p, q = self.parameters
        values = {p: _checks.exact(p_value, "p_value"), q: _checks.exact(q_value, "q_value")}
        return all(bool(c.subs(values)) for c in self.conditions)


def _split(condition: sp.Basic) -> list:
    """A Jury condition as polynomial inequalities ``expr > 0``."""
    if condition is sp.true:
        return []
    if isinstance(condition, sp.StrictLessThan):
        small, big = condition.lhs, condition.rhs
    else:
        big, small = condition.lhs, condition.rhs
    if isinstance(small, sp.Abs) and isinstance(big, sp.Abs):
        return [sp.expand(big.args[0] ** 2 - small.args[0] ** 2)]
    if isinstance(small, sp.Abs):
        return [sp.expand(big - small.args[0]), sp.expand(big + small.args[0])]
    return [sp.expand(big - small)]


def _tidy_trig(expr: sp.Expr, theta: sp.Symbol) -> sp.Expr:
    """``sin(k theta)``, ``cos(k theta)`` in powers of ``cos(theta)``, cancelled and factored."""
    expr = sp.cancel(sp.expand(sp.expand_trig(expr)))
    expr = expr.subs(sp.sin(theta) ** 2, 1 - sp.cos(theta) ** 2)
    return sp.factor(sp.cancel(sp.expand(expr)))


def stable_region(P, z, parameters, theta=None) -> StableRegion:
    """Exact stable region of ``P(z; p, q)`` in the plane of two parameters.

    Parameters
    ----------
    P : Expr
        Polynomial in ``z`` with real coefficients polynomial in ``p, q``;
        its leading coefficient must have a known sign.
    z : Symbol
    parameters : (Symbol, Symbol)
    theta : Symbol, optional
        The frequency of the complex boundary (a fresh real symbol if omitted).

    See Also
    --------
    stable_interval : One parameter instead of two.
    jury_conditions : The conditions it simplifies.
    report_pi_polynomial : The report's loop under PI control.

    Notes
    -----
    Ogata, *Discrete-Time Control Systems*, 2nd ed., §4-3 (Jury);
    D-decomposition: Åström--Wittenmark, *Computer-Controlled Systems*,
    3rd ed., §3.3.

    Examples
    --------
    >>> import sympy as sp
    >>> z, p, q = sp.symbols('z p q', real=True)
    >>> r = stable_region(z**2 + p*z + q, z, (p, q))    # the stability triangle
    >>> r.conditions
    [1 - q > 0, q + 1 > 0, p + q + 1 > 0, -p + q + 1 > 0]
    >>> r.complex_boundary
    (-2*cos(theta), 1)
    """
    z = _checks.as_symbol(z, "z")
    if not isinstance(parameters, (tuple, list)) or len(parameters) != 2:
        raise InvalidArgumentError(
            f"parameters must be two symbols (p, q), got {type(parameters).__name__}: "
            f"{_checks.shorten(repr(parameters))}"
        )
    p, q = (_checks.as_symbol(v, "parameters") for v in parameters)
    P = sp.expand(_checks.exact(P, "P"))
    poly = _checks.as_polynomial(P, z, "P")
    coeffs = poly.all_coeffs()[::-1]  # a_0 .. a_n (a_k multiplies z^k)
    for c in coeffs:
        if not _checks.basic(c).is_polynomial(p, q):
            raise InvalidArgumentError(f"the coefficient {c} of P is not a polynomial in {p}, {q}")
    raw = jury_conditions(P, z)
    conditions = []
    for c in raw:
        for expr in _split(c):
            relation = sp.StrictGreaterThan(expr, 0)
            if relation is sp.false:
                raise InvalidArgumentError(f"P = {P} is never stable ({c} fails)")
            if relation is not sp.true and relation not in conditions:
                conditions.append(relation)
    theta = theta if theta is not None else sp.Symbol("theta", real=True)
    theta = _checks.as_symbol(theta, "theta")
    real_part = sp.Add(*(a * sp.cos(k * theta) for k, a in enumerate(coeffs)))
    imag_part = sp.Add(*(a * sp.sin(k * theta) for k, a in enumerate(coeffs)))
    boundary = None
    if all(sp.Poly(c, p, q).total_degree() <= 1 for c in coeffs):
        solved = sp.solve([real_part, imag_part], [p, q], dict=True)
        if len(solved) == 1 and set(solved[0]) == {p, q}:
            boundary = tuple(_tidy_trig(solved[0][v], theta) for v in (p, q))
    return StableRegion(
        (p, q),
        conditions,
        (sp.factor(poly.eval(1)), sp.factor(poly.eval(-1))),
        (real_part, imag_part),
        boundary,
        theta,
    )


def report_pi_polynomial(z, p, q) -> sp.Expr:
    """``z^3 - 2 z^2 + (1 + p + q) z - p``: PI ``Kp + Ki T z/(z-1)`` on ``T/(z (z-1))``.

    ``p = Kp T`` and ``q = Ki T^2``: the characteristic polynomial
    ``z (z - 1)^2 + T (Kp (z - 1) + Ki T z)`` in normalised gains.

    See Also
    --------
    stable_region : Its stable (Kp T, Ki T^2) region.
    discrete_pi : The controller it holds.

    Examples
    --------
    >>> import sympy as sp
    >>> z, p, q = sp.symbols('z p q', real=True)
    >>> report_pi_polynomial(z, p, 0)        # q = 0: the report's loop times (z - 1)
    p*z - p + z**3 - 2*z**2 + z
    """
    z = _checks.as_symbol(z, "z")
    return sp.expand(z * (z - 1) ** 2 + p * (z - 1) + q * z)
