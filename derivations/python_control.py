"""Exact pulse transfer functions to and from python-control.

:func:`to_control` turns an exact ``H(z)`` (after substituting numbers for
its parameters) into ``control.TransferFunction(num, den, dt=T)``, so that
python-control's simulations and plots can be used on a derived result;
:func:`from_control` turns a discrete-time SISO transfer function back into
an exact SymPy rational function and its sampling period, reading every
float as the decimal it prints as (``0.1`` -> ``1/10``), as everywhere in
servo-z.  python-control is an optional dependency (``pip install
'servo-z[control]'``), imported only when these functions run.

Every public function that takes a transfer function also takes a
python-control ``TransferFunction`` directly (see
:func:`derivations._checks.transfer_function`); :func:`from_control` is for
getting the exact expression and its ``dt`` out.
"""

from __future__ import annotations

import math
import sys as _sys
from fractions import Fraction
from typing import NamedTuple

import sympy as sp

from . import _checks
from .errors import InvalidArgumentError, InvalidTypeError

__all__ = ["to_control", "from_control", "ControlTransferFunction"]


class ControlTransferFunction(NamedTuple):
    """What :func:`from_control` returns: the exact ``H(z)`` and its sampling period."""

    expr: sp.Expr  #: the exact rational function of z
    dt: sp.Expr  #: the sampling period, exact (``0.1`` -> ``1/10``)


def _double(value: sp.Expr, what: str) -> float:
    """``value`` as a float64 that keeps it: no overflow, no underflow, no imaginary part."""
    number = sp.N(value, 30)
    re, im = number.as_real_imag()
    if im != 0:
        raise InvalidArgumentError(
            f"{what} = {sp.N(value, 6)} is complex; python-control needs real coefficients"
        )
    result = float(re)
    if not math.isfinite(result):
        raise InvalidArgumentError(
            f"{what} = {sp.N(value, 6)} overflows float64 (beyond {_sys.float_info.max:.3g}); "
            "rescale the units (time, gain) so the coefficients are representable"
        )
    if re != 0 and abs(result) < _sys.float_info.min:
        raise InvalidArgumentError(
            f"{what} = {sp.N(value, 6)} underflows float64 (below {_sys.float_info.min:.3g}, "
            "it would become 0 or lose its digits); rescale the units (time, gain)"
        )
    return result


def to_control(H, z, T, subs=None, name=None):
    """``control.TransferFunction`` of the exact pulse transfer function ``H(z)``.

    Parameters
    ----------
    H : Expr or transfer function
        A rational function of ``z`` (or any form
        :func:`~derivations._checks.transfer_function` reads: a sampled
        python-control system, whose ``dt`` must equal ``T``, or ``(num,
        den)`` coefficients); any other symbol must get a value in ``subs``.
        Constants such as ``exp(-1/2)`` are evaluated to double precision.
    z : Symbol
    T : number
        The sampling period [s], > 0 (the transfer function's ``dt``).
    subs : dict, optional
        Values for the parameters of ``H``, keyed by the symbols themselves
        (strings are refused, never evaluated).
    name : str, optional
        The system's name (python-control numbers unnamed systems
        ``sys[N]``, which changes from run to run).

    Returns
    -------
    control.TransferFunction

    Raises
    ------
    InvalidArgumentError
        A coefficient (after dividing by the leading one of the denominator)
        or ``T`` that float64 cannot hold: it would overflow to inf or
        underflow to 0, or it is complex.
    MissingDependencyError
        python-control is not installed (``pip install 'servo-z[control]'``).

    See Also
    --------
    from_control : The way back.
    zoh_discretize : The pulse transfer function to convert.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> sys = to_control(g*T/(z**2 - z + g*T), z, 0.1, subs={g: 5, T: 0.1}, name="loop")
    >>> sys.dt, sys.den[0][0].tolist()
    (0.1, [1.0, -1.0, 0.5])
    """
    control = _checks.optional_import("control", "control", "to_control")
    z = _checks.as_symbol(z, "z")
    T = _checks.check_period(_checks.exact(T, "T"))
    if not T.is_number:
        raise InvalidArgumentError(f"T = {T} must be a number: it is the system's dt")
    if name is not None and not isinstance(name, str):
        raise InvalidTypeError(f"name must be a str or None, got {type(name).__name__}")
    H = _checks.transfer_function(H, z, "H", period=T)
    subs = _checks.substitutions(subs)
    if subs:
        H = H.subs(subs)
    free = H.free_symbols - {z}
    if free:
        raise InvalidArgumentError(
            f"H depends on {', '.join(sorted(map(str, free)))}: give their values in subs"
            + _checks.namesake_hint(free, subs)
        )
    _checks.check_finite(H, "H after subs")
    if not H.is_rational_function(z):
        raise InvalidArgumentError(f"H = {H} is not a rational function of {z}")
    num, den = sp.fraction(sp.cancel(sp.together(H)))
    N, D = sp.Poly(num, z), sp.Poly(den, z)
    if D.is_zero:
        raise InvalidArgumentError(f"H = {H} has a zero denominator")
    if N.degree() > D.degree():
        raise InvalidArgumentError(f"H = {H} is improper: no causal discrete-time system has it")
    lead = D.LC()
    n, m = N.degree(), D.degree()
    num_c = [
        _double(c / lead, f"H's numerator coefficient of z^{n - i}")
        for i, c in enumerate(N.all_coeffs())
    ]
    den_c = [
        _double(c / lead, f"H's denominator coefficient of z^{m - i}")
        for i, c in enumerate(D.all_coeffs())
    ]
    dt = _double(T, "T")
    try:
        return control.tf(num_c, den_c, dt, name=name)
    except ValueError as exc:  # python-control's own rules, e.g. on the name
        raise InvalidArgumentError(f"python-control refuses name = {name!r}: {exc}") from None


def _simplest(value: sp.Rational, tolerance: float) -> sp.Rational:
    """The simplest rational within ``tolerance * |value|`` of ``value`` (numbers only)."""
    x = Fraction(int(value.p), int(value.q))
    if x == 0:
        return sp.Integer(0)
    bound = abs(x) * Fraction(tolerance)
    limit = 1
    while limit <= 10**18:
        candidate = x.limit_denominator(limit)
        if abs(candidate - x) <= bound:
            return sp.Rational(candidate.numerator, candidate.denominator)
        limit *= 2
    return value


def from_control(sys, z, *, rationalize: float | None = None) -> ControlTransferFunction:
    """The exact ``H(z)`` and sampling period of a discrete-time SISO ``control.TransferFunction``.

    Every coefficient is read as the decimal it prints as, so a transfer
    function typed with decimals comes back exact.

    Parameters
    ----------
    sys : control.TransferFunction
        Sampled: ``dt`` a positive number (``dt=True``, unspecified, and
        continuous systems are refused).
    z : Symbol
    rationalize : float, optional
        A relative tolerance, e.g. ``1e-12``: each coefficient is replaced by
        the simplest rational within it (``0.3333333333333333`` -> ``1/3``;
        continued fractions on the number, never a string).  ``None`` keeps
        the decimals as printed.

    Returns
    -------
    ControlTransferFunction
        The named tuple ``(expr, dt)``, both exact.

    See Also
    --------
    to_control : The way there.
    closed_loop : A closed loop of what it returns.

    Examples
    --------
    >>> import control, sympy as sp
    >>> z = sp.Symbol('z')
    >>> from_control(control.tf([0.5], [1, -1, 0.5], 0.1), z)
    ControlTransferFunction(expr=1/(2*(z**2 - z + 1/2)), dt=1/10)
    >>> from_control(control.tf([1 / 3], [1, -0.5], 0.1), z, rationalize=1e-12).expr
    1/(3*(z - 1/2))
    """
    z = _checks.as_symbol(z, "z")
    if not _checks._is_from(sys, "control") or type(sys).__name__ != "TransferFunction":
        raise InvalidTypeError(f"sys must be a control.TransferFunction, got {type(sys).__name__}")
    if rationalize is not None:
        rationalize = _checks.finite_real(rationalize, "rationalize")
        if not 0 < rationalize < 1:
            raise InvalidArgumentError(
                f"rationalize must be a relative tolerance between 0 and 1, got {rationalize}"
            )
    H = _checks.transfer_function(sys, z, "sys")
    dt = _checks.exact(float(sys.dt), "sys.dt")
    N, D = (sp.Poly(part, z) for part in sp.fraction(sp.together(H)))
    lead = D.LC()
    N, D = (sp.Poly.from_list([c / lead for c in P.all_coeffs()], z) for P in (N, D))
    if rationalize is not None:
        N, D = (
            sp.Poly.from_list([_simplest(c, rationalize) for c in P.all_coeffs()], z)
            for P in (N, D)
        )
    return ControlTransferFunction(sp.factor_terms(N.as_expr()) / D.as_expr(), dt)
