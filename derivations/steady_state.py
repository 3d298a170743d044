"""Steady state of a sampled loop: final values, system type, error constants.

* :func:`final_value` -- ``lim_{k->oo} f(k) = lim_{z->1} (z - 1) F(z)``, the
  final-value theorem, *with its condition checked*: every pole of
  ``(z - 1) F(z)`` strictly inside the unit circle (exact Jury/Schur test,
  :func:`~derivations.is_schur_stable`; for a parameter the exact stable set
  of :func:`~derivations.stable_interval`, returned as a ``Piecewise``).
* :func:`system_type` and :func:`error_constants` -- the number of poles of
  the loop gain ``L(z)`` at ``z = 1`` and the static error constants
  ``Kp = lim L``, ``Kv = lim (z - 1) L / (T z)``,
  ``Ka = lim (z - 1)^2 L / (T z)^2``.
* :func:`steady_state_error` -- ``e(oo)`` of unity feedback to a sampled
  step ``1``, ramp ``t`` or parabola ``t^2/2`` (``1/(1 + Kp)``, ``1/Kv``,
  ``1/Ka``), after checking that the loop is (internally) stable.
* :func:`disturbance_offset` -- the steady output under a constant
  disturbance at the plant input (a load torque).
* :func:`response` -- the exact response of ``H(z)`` to a step, a ramp, an
  impulse or any rational ``R(z)``.

References: Ogata, *Discrete-Time Control Systems*, 2nd ed., §2-3 (final
value theorem) and §4-4 (transient and steady-state response analysis: static position,
velocity and acceleration error constants); Franklin--Powell--Workman,
*Digital Control of Dynamic Systems*, 3rd ed. (system type).
"""

from __future__ import annotations

from typing import NamedTuple

import sympy as sp

from . import _checks
from ._constants import abstract_constants
from ._fraction import split_fraction
from .closed_loop import characteristic_polynomial
from .errors import InvalidArgumentError, NotExactError
from .inverse_z import inverse_z
from .stability import is_schur_stable, stable_interval

__all__ = [
    "ErrorConstants",
    "disturbance_offset",
    "error_constants",
    "final_value",
    "response",
    "steady_state_error",
    "system_type",
]

_INPUTS = ("step", "ramp", "parabola")


class ErrorConstants(NamedTuple):
    """Static error constants of a loop gain (``sympy.oo`` when infinite)."""

    Kp: sp.Expr
    Kv: sp.Expr
    Ka: sp.Expr


def _lowest_terms(F, z, name):
    """``(fraction, consts)``: ``F`` in lowest terms with its constants as generators."""
    (Fa,), consts = abstract_constants([F], variables={z})
    num, den = sp.fraction(sp.together(Fa))
    if not (num.is_polynomial(z) and den.is_polynomial(z)):
        raise InvalidArgumentError(
            f"{name} = {_checks.shorten(F)} is not a rational function of {z}"
        )
    return split_fraction(num, den, z), consts


def _order_at_one(fraction, z) -> int:
    """Poles minus zeros of the fraction at ``z = 1`` (its numerator and factors are coprime)."""
    poles = sum(m for f, m in fraction.factors if f.as_expr() == z - 1)
    if poles:
        return poles
    zeros, num = 0, fraction.numerator
    while not num.is_zero and num.eval(1) == 0:
        num, zeros = sp.Poly(sp.quo(num, sp.Poly(z - 1, z)), z), zeros + 1
    return -zeros


def _limit_at_one(F, z, name="F") -> sp.Expr:
    """``lim_{z->1} F(z)`` of a rational ``F``: exact, ``oo`` (in modulus) at a pole.

    Factors ``z - 1`` are divided out of numerator and denominator while both
    vanish at 1 (polynomial division over the constants' generators: no
    factoring).  A value at 1 that is zero only through a relation the
    generators do not know (certified numerically, not structurally) is
    refused rather than guessed.
    """
    (Fa,), consts = abstract_constants([F], variables={z})
    num, den = sp.fraction(sp.together(Fa))
    if not (num.is_polynomial(z) and den.is_polynomial(z)):
        raise InvalidArgumentError(
            f"{name} = {_checks.shorten(F)} is not a rational function of {z}"
        )
    N, D = sp.Poly(sp.expand(num), z), sp.Poly(sp.expand(den), z)
    if N.is_zero:
        return sp.Integer(0)
    one = sp.Poly(z - 1, z)
    while sp.expand(D.eval(1)) == 0:
        if sp.expand(N.eval(1)) != 0:
            _certainly_nonzero(N.eval(1), consts, F)
            return sp.oo
        N, D = N.quo(one), D.quo(one)
    d1, n1 = D.eval(1), N.eval(1)
    _certainly_nonzero(d1, consts, F)
    return consts.restore(sp.cancel(n1 / d1))


def _certainly_nonzero(value, consts, F) -> None:
    """Refuse a constant value at 1 not proved nonzero (with parameters: generic, nonzero)."""
    if consts.restore(value).free_symbols:
        return  # a polynomial in the parameters, not identically zero: the generic value
    if consts.is_nonzero(value) is not True:
        raise NotExactError(
            f"cannot prove that {_checks.shorten(consts.restore(value))} (a value at z = 1 of "
            f"{_checks.shorten(F)}) is nonzero, which decides the limit; simplify the constants "
            "(e.g. sp.nsimplify) or substitute numbers"
        )


def _stability_condition(poly: sp.Expr, z: sp.Symbol, what: str, param=None, prefer=()):
    """``sympy.true`` or a condition on a parameter for all roots of ``poly`` in ``|z| < 1``.

    Raises :class:`InvalidArgumentError` if no value makes it hold, and
    :class:`NotExactError` if it cannot be decided exactly.
    """
    poly = sp.expand(poly)
    symbols = sorted(poly.free_symbols - {z}, key=str)
    if not symbols:
        coeffs = sp.Poly(poly, z).all_coeffs()
        if len(coeffs) == 1 or is_schur_stable(coeffs):
            return sp.true
        raise InvalidArgumentError(
            f"{what}: {_checks.shorten(sp.factor(poly))} = 0 has a root on or outside the unit circle"
        )
    preferred = sorted(set(prefer) & set(symbols), key=str)
    candidates = (
        [param] if param is not None else preferred + [s for s in symbols if s not in preferred]
    )
    failures = []
    for sym in candidates:
        try:
            stable = stable_interval(poly, z, sym)
        except (InvalidArgumentError, NotExactError) as exc:
            failures.append(str(exc))
            continue
        if stable == sp.S.EmptySet:
            raise InvalidArgumentError(
                f"{what}: {_checks.shorten(poly)} = 0 has a root on or outside the unit circle "
                f"for every {sym}"
            )
        return stable.as_relational(sym) if stable != sp.S.Reals else sp.true
    raise NotExactError(
        f"{what} needs every root of {_checks.shorten(poly)} = 0 inside the unit circle, which "
        "cannot be decided exactly for these symbols"
        + (f" ({failures[0]})" if failures else "")
        + "; substitute numbers for all symbols but one (or pass param=)"
    )


def _conditional(value, condition):
    return value if condition == sp.true else sp.Piecewise((value, condition))


def final_value(F, z, *, param=None):
    """``lim_{k->oo} f(k)`` of the sequence with z-transform ``F``, when it exists.

    The final-value theorem ``lim f(k) = lim_{z->1} (z - 1) F(z)`` holds
    when every pole of ``(z - 1) F(z)`` lies strictly inside the unit
    circle; this is checked exactly first.

    Parameters
    ----------
    F : Expr
        A rational function of ``z`` (coefficients may hold one parameter
        and constants such as ``exp(-1/2)``; other symbols only through
        ``param * M`` as in :func:`~derivations.stable_interval`).
    z : Symbol
    param : Symbol, optional
        The parameter the condition is solved for (default: the first
        symbol for which it can be).

    Returns
    -------
    Expr
        The final value; if the condition depends on a parameter,
        ``Piecewise((value, condition))`` -- undefined (no limit) elsewhere.

    Raises
    ------
    InvalidArgumentError
        If ``(z - 1) F`` has a pole on or outside the unit circle (for every
        value of the parameter): the sequence has no limit.
    NotExactError
        If the condition cannot be decided exactly.

    See Also
    --------
    steady_state_error : The error of a loop to a step, ramp or parabola.
    response : The whole response, not only its limit.
    is_schur_stable : The condition it checks.

    Notes
    -----
    Ogata, *Discrete-Time Control Systems*, 2nd ed., §2-3 (final value theorem).

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> final_value(z / (z - 1) * sp.Rational(1, 2) / (z - sp.Rational(1, 2)), z)
    1
    >>> final_value(g*T / (z**2 - z + g*T) * z / (z - 1), z, param=g)   # the report's loop
    Piecewise((1, g < 1/T))
    """
    z = _checks.as_symbol(z, "z")
    F = _checks.exact(F, "F")
    if param is not None:
        param = _checks.as_symbol(param, "param")
    fraction, consts = _lowest_terms(F * (z - 1), z, "(z - 1)*F")
    if fraction.numerator.is_zero:
        return sp.Integer(0)
    poles = consts.restore(sp.expand(sp.Mul(*(f.as_expr() ** m for f, m in fraction.factors))))
    condition = _stability_condition(
        poles, z, "the final-value theorem does not apply ((z - 1) F has a pole there)", param
    )
    return _conditional(_limit_at_one(F * (z - 1), z), condition)


def system_type(L, z) -> int:
    """The type of a loop: the number of poles of the loop gain ``L(z)`` at ``z = 1``.

    Poles are counted after cancellation (a zero at ``z = 1`` cancels a
    pole), for generic values of the parameters.

    See Also
    --------
    error_constants : The error constants of the loop.
    steady_state_error : The error it implies.

    Notes
    -----
    Franklin--Powell--Workman, *Digital Control of Dynamic Systems*, 3rd
    ed.; Ogata, *Discrete-Time Control Systems*, 2nd ed., §4-4.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> system_type(g*T / (z*(z - 1)), z), system_type(1 / (z - sp.Rational(1, 2)), z)
    (1, 0)
    """
    z = _checks.as_symbol(z, "z")
    L = _checks.exact(L, "L")
    fraction, _ = _lowest_terms(L, z, "L")
    if fraction.numerator.is_zero:
        raise InvalidArgumentError("the loop gain L is zero: there is no loop")
    return max(_order_at_one(fraction, z), 0)


def error_constants(L, z, T) -> ErrorConstants:
    """Static position, velocity and acceleration error constants of ``L(z)``.

    ``Kp = lim_{z->1} L(z)``, ``Kv = lim (z - 1) L(z) / (T z)``,
    ``Ka = lim (z - 1)^2 L(z) / (T z)^2`` (``sympy.oo`` when infinite:
    ``Kp`` for a loop of type >= 1, ``Kv`` for type >= 2, ``Ka`` for type >= 3).

    See Also
    --------
    system_type : The number of integrators in the loop.
    steady_state_error : The error these constants give.

    Notes
    -----
    Ogata, *Discrete-Time Control Systems*, 2nd ed., §4-4 (with
    ``(1 - z^-1)/T = (z - 1)/(T z)``).

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> error_constants(g*T / (z*(z - 1)), z, T)        # the report's loop
    ErrorConstants(Kp=oo, Kv=g, Ka=0)
    """
    z = _checks.as_symbol(z, "z")
    L = _checks.exact(L, "L")
    T = _checks.exact(T, "T")
    _checks.check_contains(L, z, "L")
    kp = _limit_at_one(L, z, "L")
    kv = _limit_at_one(L * (z - 1) / (T * z), z, "L")
    ka = _limit_at_one(L * (z - 1) ** 2 / (T * z) ** 2, z, "L")
    return ErrorConstants(kp, kv, ka)


def _reference(input, z, T):
    """``R(z)`` of the sampled unit step, ramp ``t`` and parabola ``t^2/2``."""
    if input == "step":
        return z / (z - 1)
    if input == "ramp":
        return T * z / (z - 1) ** 2
    if input == "parabola":
        return T**2 * z * (z + 1) / (2 * (z - 1) ** 3)
    raise InvalidArgumentError(
        f"input must be one of {', '.join(map(repr, _INPUTS))}, got {input!r}"
    )


def steady_state_error(C, G, z, T, input: str = "step", *, param=None):
    """``lim e(k)`` of unity feedback ``e = r - y`` to a sampled step, ramp or parabola.

    The loop's internal stability is checked first (the characteristic
    polynomial of :func:`~derivations.characteristic_polynomial`, which
    keeps unstable cancelled modes), exactly; then
    ``e(oo) = lim (z - 1) R(z) / (1 + C G)`` -- ``1/(1 + Kp)`` for the step
    ``1``, ``1/Kv`` for the ramp ``t`` and ``1/Ka`` for the parabola
    ``t^2/2`` (Ogata §4-4).

    Parameters
    ----------
    C, G : Expr
        Controller and plant pulse transfer functions.
    z : Symbol
    T : Expr
        The sampling period (scales the ramp ``R(z) = T z/(z - 1)^2`` and the
        parabola ``T^2 z (z + 1)/(2 (z - 1)^3)``).
    input : {"step", "ramp", "parabola"}
    param : Symbol, optional
        Parameter to solve the stability condition for (default: a symbol
        of ``C`` if possible, see :func:`final_value`).

    Returns
    -------
    Expr
        The steady error (``sympy.oo`` when it grows without bound: a ramp
        into a type-0 loop); a ``Piecewise((value, condition))`` when
        stability depends on a parameter.

    Raises
    ------
    InvalidArgumentError
        If the closed loop is unstable (for every parameter value).

    See Also
    --------
    error_constants : Kp, Kv and Ka.
    final_value : The theorem it applies.
    disturbance_offset : The offset under a load torque.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> G = T / (z*(z - 1))                               # the report's plant, d = 1
    >>> steady_state_error(g, G, z, T, "step"), steady_state_error(g, G, z, T, "ramp")
    (Piecewise((0, g < 1/T)), Piecewise((1/g, g < 1/T)))
    """
    z = _checks.as_symbol(z, "z")
    C = _checks.exact(C, "C")
    G = _checks.exact(G, "G")
    T = _checks.exact(T, "T")
    if param is not None:
        param = _checks.as_symbol(param, "param")
    R = _reference(input, z, T)
    condition = _stability_condition(
        characteristic_polynomial(C, G, z),
        z,
        "the closed loop is not stable",
        param,
        prefer=C.free_symbols,
    )
    return _conditional(_limit_at_one((z - 1) * R / (1 + C * G), z, "E"), condition)


def disturbance_offset(C, G, z, *, disturbance_path=None, magnitude=1, param=None):
    """Steady output ``y(oo)`` of the loop under a constant disturbance at the plant input.

    A load torque ``w`` adds to the held control input of the plant: the
    plant sees ``u + w``.  A constant ``w`` is itself piecewise constant,
    so its sampled effect is exact through the ZOH pulse transfer function:
    ``Y(z) = G_w(z) W(z) / (1 + C(z) G(z))`` with ``W = w z/(z - 1)``.

    Parameters
    ----------
    C : Expr
        Controller.
    G : Expr
        The plant as the loop sees it, including computation delay
        (``zoh_discretize(G_s, s, z, T, delay=d)``).
    z : Symbol
    disturbance_path : Expr, optional
        ``G_w(z)``: the ZOH pulse transfer function from the disturbance to
        the output, *without* the computation delay (the torque acts on the
        motor at once): ``zoh_discretize(G_s, s, z, T)``.  Default ``G``
        (right when there is no delay).  For a disturbance entering
        elsewhere, the discretisation of that path.
    magnitude : Expr
        ``w`` (default 1).
    param : Symbol, optional
        Parameter to solve the stability condition for.

    Returns
    -------
    Expr
        ``y(oo)``; the steady error to a zero reference is ``-y(oo)``.  A
        ``Piecewise((value, condition))`` when stability depends on a
        parameter.  For the servo ``1/s`` under proportional control ``g``
        it is ``w/g``: the disturbance enters before the integrator, so a
        type-1 loop does not reject it (an integrator in ``C`` does).

    See Also
    --------
    steady_state_error : The error to a reference input.
    final_value : The final-value theorem it rests on.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> disturbance_offset(g, T / (z*(z - 1)), z, disturbance_path=T / (z - 1))
    Piecewise((1/g, g < 1/T))
    """
    z = _checks.as_symbol(z, "z")
    C = _checks.exact(C, "C")
    G = _checks.exact(G, "G")
    Gw = G if disturbance_path is None else _checks.exact(disturbance_path, "disturbance_path")
    w = _checks.exact(magnitude, "magnitude")
    if param is not None:
        param = _checks.as_symbol(param, "param")
    condition = _stability_condition(
        characteristic_polynomial(C, G, z),
        z,
        "the closed loop is not stable",
        param,
        prefer=C.free_symbols,
    )
    return _conditional(_limit_at_one(w * z * Gw / (1 + C * G), z, "Y"), condition)


def response(H, z, k, input="step", *, form: str = "auto"):
    """Exact response ``y(k)`` of ``H(z)`` to a standard input or any rational ``R(z)``.

    Parameters
    ----------
    H : Expr
        A pulse transfer function.
    z, k : Symbol
    input : {"step", "ramp", "impulse"} or Expr
        ``"step"``: ``1(k)``, ``R = z/(z - 1)``; ``"ramp"``: ``r(k) = k``,
        ``R = z/(z - 1)^2`` (the sampled ramp ``t`` is ``T`` times it);
        ``"impulse"``: ``delta(k)``, ``R = 1``; an expression: ``R(z)``
        itself (a proper rational function of ``z``).
    form : {"auto", "radicals", "roots"}
        As for :func:`~derivations.inverse_z`.

    Returns
    -------
    Expr
        ``y(k)`` for every ``k >= 0``, a ``Piecewise`` over the regimes when
        the pole structure depends on parameters (see
        :func:`~derivations.inverse_z`).

    See Also
    --------
    step_response : The step response alone.
    inverse_z : The inverse z-transform it uses.
    final_value : Its limit.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); k = sp.Symbol('k', integer=True, nonnegative=True)
    >>> H = sp.Rational(1, 2) / (z - sp.Rational(1, 2))
    >>> response(H, z, k, "ramp")
    k - 2 + 2/2**k
    >>> response(H, z, k, z / (z + 1))              # an alternating input
    -(-1)**k/3 + 1/(3*2**k)
    """
    z = _checks.as_symbol(z, "z")
    H = _checks.exact(H, "H")
    _checks.check_contains(H, z, "H")
    if isinstance(input, str):
        table = {"step": z / (z - 1), "ramp": z / (z - 1) ** 2, "impulse": sp.Integer(1)}
        if input not in table:
            raise InvalidArgumentError(
                f"input must be 'step', 'ramp', 'impulse' or a rational R(z), got {input!r}"
            )
        R = table[input]
    else:
        R = _checks.exact(input, "input")
        _checks.check_contains(R, z, "input")
    return inverse_z(H * R, z, k, form=form)
