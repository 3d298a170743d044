"""The report's loop on a motor with time constants: the bound in T/tau, and its numeric checks.

Chapter 7 runs the report's pipeline on ``K/(s(tau s + 1))`` and on a motor
with an electrical pole, ``K/(s(tau s + 1)(tau_e s + 1))``.  This module
holds what that chapter computes besides the exact pipeline itself
(:func:`~derivations.zoh_discretize`, :func:`~derivations.stable_interval`,
:func:`~derivations.step_response`):

* the exact bound rewritten in the one variable that matters,
  ``x = T/tau`` (:func:`bound_in_ratio`), in ``E = e^x`` for printing
  (:func:`in_exponential`), evaluated in high precision
  (:func:`bound_curve`), the term of the ``Min`` that is active at a point
  (:func:`active_term`), and whether a term carries a square root
  (:func:`has_square_root`);
* numeric paths that share no code with the derivation: python-control's
  ZOH discretisation of the motor (:func:`motor_c2d`), the loop's
  characteristic coefficients (:func:`loop_coefficients`), the largest pole
  modulus by numpy (:func:`largest_pole_modulus`) or by mpmath at any
  precision (:func:`pole_modulus_mp`), the bound by bisection on those
  moduli (:func:`bisect_gain_bound`), and the step response by the loop's
  difference equation in mpmath (:func:`motor_step_by_recursion`) from the
  closed-form coefficients of the ZOH pulse transfer function
  (:func:`motor_zoh_coefficients`).

References: Ogata, *Discrete-Time Control Systems*, 2nd ed., sec. 3-4 (the
pulse transfer function of a plant behind a zero-order hold) and sec. 4-3
(stability of the closed loop); Franklin, Powell and Workman, *Digital
Control of Dynamic Systems*, 3rd ed., sec. 4.3.3 (the ZOH equivalent of
``1/(s(s + a))``).

Examples
--------
>>> import sympy as sp
>>> x = sp.Symbol("x", positive=True)
>>> bound_curve([1 / x, 2 / x], x)(0.5)
2.0
>>> round(largest_pole_modulus([1.0, -1.0, 0.5]), 6)
0.707107
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import mpmath
import numpy as np
import sympy as sp

from . import _checks
from .errors import InvalidArgumentError, InvalidTypeError

__all__ = [
    "largest_pole_modulus",
    "loop_coefficients",
    "motor_c2d",
    "bisect_gain_bound",
    "has_square_root",
    "bound_in_ratio",
    "in_exponential",
    "bound_curve",
    "active_term",
    "pole_modulus_mp",
    "motor_zoh_coefficients",
    "motor_step_by_recursion",
]


def largest_pole_modulus(coefficients: Sequence[float] | np.ndarray) -> float:
    """The largest modulus of the roots of a polynomial, by numpy's companion matrix.

    Parameters
    ----------
    coefficients : sequence of float
        The coefficients, highest power first (as :func:`numpy.roots` takes them).

    Returns
    -------
    float
        ``max |root|``; below 1 for a stable loop.

    Examples
    --------
    >>> largest_pole_modulus([1.0, -1.0, 0.25])
    0.5
    """
    c = np.asarray(coefficients, dtype=float)
    if c.ndim != 1 or c.size < 2 or not np.all(np.isfinite(c)) or c[0] == 0:
        raise InvalidArgumentError(
            "coefficients must be a finite 1-D sequence of at least two numbers, "
            f"leading coefficient nonzero; got {coefficients!r}"
        )
    return float(np.max(np.abs(np.roots(c))))


def loop_coefficients(plant, gain: float, delay: int) -> np.ndarray:
    """``z^d den(z) + gain num(z)`` of a sampled python-control plant: the loop's denominator.

    The unity-feedback loop around ``gain`` times ``z^-d`` times the plant
    ``num(z)/den(z)`` has this characteristic polynomial; numpy only.

    Parameters
    ----------
    plant : control.TransferFunction
        A discrete-time SISO transfer function (e.g. from :func:`motor_c2d`).
    gain : float
        The loop gain K.
    delay : int
        Samples of computation delay d >= 0.

    Returns
    -------
    numpy.ndarray
        The coefficients, highest power first.

    Examples
    --------
    >>> import control as ct
    >>> integrator = ct.tf([0.1], [1, -1], 0.1)
    >>> loop_coefficients(integrator, 5.0, 1).tolist()
    [1.0, -1.0, 0.5]
    """
    if not isinstance(delay, int) or delay < 0:
        raise InvalidArgumentError(f"delay must be an integer >= 0, got {delay!r}")
    num, den = np.asarray(plant.num[0][0], float), np.asarray(plant.den[0][0], float)
    return np.polyadd(np.polymul(den, np.r_[1.0, np.zeros(delay)]), float(gain) * num)


def motor_c2d(tau: float, period: float, tau_e: float | None = None):
    """The ZOH discretisation of ``1/(s(tau s + 1))`` by python-control, times ``1/(tau_e s + 1)`` if given.

    An independent path to the pulse transfer function (python-control's
    own matrix exponential, in floating point), to check the exact one.

    Parameters
    ----------
    tau : float
        Mechanical time constant [s], > 0.
    period : float
        Sampling period T [s], > 0.
    tau_e : float, optional
        Electrical time constant [s], > 0.

    Returns
    -------
    control.TransferFunction
        Discrete-time, ``dt = period``.

    Examples
    --------
    >>> plant = motor_c2d(0.2, 0.1)
    >>> [round(float(c), 6) for c in plant.den[0][0]]
    [1.0, -1.606531, 0.606531]
    """
    control = _checks.optional_import("control", "control", "motor_c2d")
    for value, what in ((tau, "tau"), (period, "period"), (tau_e, "tau_e")):
        if value is not None and not (np.isfinite(value) and value > 0):
            raise InvalidArgumentError(f"{what} must be a positive number, got {value!r}")
    den = np.polymul([tau, 1, 0], [tau_e, 1]) if tau_e else [tau, 1, 0]
    return control.c2d(control.tf([1], den, name="motor"), period, "zoh", name="motor_zoh")


def bisect_gain_bound(plant, delay: int, upper: float, steps: int = 46) -> float:
    """The largest stable loop gain of ``plant`` with ``delay``, by bisection on numpy's pole moduli.

    Parameters
    ----------
    plant : control.TransferFunction
        The sampled plant (e.g. :func:`motor_c2d`).
    delay : int
        Samples of computation delay.
    upper : float
        A gain known to be unstable; the bound is searched in ``(0, upper)``.
    steps : int
        Halvings of the interval (46: about 14 significant digits).

    Returns
    -------
    float
        The gain where the largest pole modulus crosses 1.

    Examples
    --------
    >>> import control as ct
    >>> round(bisect_gain_bound(ct.tf([0.1], [1, -1], 0.1), 1, 80.0), 9)
    10.0
    """
    if largest_pole_modulus(loop_coefficients(plant, upper, delay)) <= 1:
        raise InvalidArgumentError(f"the loop is stable at upper = {upper}: give a larger bound")
    lo, hi = 0.0, float(upper)
    for _ in range(steps):
        mid = (lo + hi) / 2
        stable = largest_pole_modulus(loop_coefficients(plant, mid, delay)) < 1
        lo, hi = (mid, hi) if stable else (lo, mid)
    return (lo + hi) / 2


def has_square_root(expr: sp.Expr) -> bool:
    """Whether ``expr`` holds a square root.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", positive=True)
    >>> has_square_root(1 + sp.sqrt(x)), has_square_root(x**2)
    (True, False)
    """
    if not isinstance(expr, sp.Basic):
        raise InvalidTypeError(f"expr must be a sympy expression, got {type(expr).__name__}")
    return any(p.exp == sp.Rational(1, 2) for p in expr.atoms(sp.Pow))


def _min_terms(bound: sp.Expr) -> tuple:
    return bound.args if isinstance(bound, sp.Min) else (bound,)


def bound_in_ratio(bound: sp.Expr, T: sp.Symbol, tau: sp.Symbol, x: sp.Symbol) -> list[sp.Expr]:
    """``K_max tau`` as functions of ``x = T/tau`` alone, one per term of the bound's ``Min``.

    For the plant ``K/(s(tau s + 1))`` the stable bound ``K_max`` times
    ``tau`` depends on T and tau only through their ratio; this substitutes
    ``T = x tau`` and cancels ``tau``.

    Parameters
    ----------
    bound : Expr
        The supremum of the stable set (a ``Min`` of terms, or one term).
    T, tau, x : Symbol
        The sampling period, the time constant and the ratio's symbol.

    Returns
    -------
    list of Expr
        Each term of the ``Min`` times tau, in x only.

    Examples
    --------
    >>> import sympy as sp
    >>> T, tau, x = sp.symbols("T tau x", positive=True)
    >>> bound_in_ratio(sp.Min(2 / T, 1 / T + 1 / tau), T, tau, x)
    [2/x, (x + 1)/x]
    """
    terms = [
        sp.cancel(sp.expand_power_exp(arg.subs(T, x * tau) * tau)) for arg in _min_terms(bound)
    ]
    left = set().union(*(t.free_symbols for t in terms)) - {x}
    if left:
        raise InvalidArgumentError(
            f"the bound depends on {', '.join(sorted(map(str, left)))} besides T/tau"
        )
    return terms


def in_exponential(term: sp.Expr, x: sp.Symbol, E: sp.Symbol) -> sp.Expr:
    """``term`` written in ``x`` and ``E = e^x``: radicands collected in powers of x, factored.

    The printable form of a term of :func:`bound_in_ratio` (the same value).

    Examples
    --------
    >>> import sympy as sp
    >>> x, E = sp.symbols("x E", positive=True)
    >>> in_exponential((sp.exp(x) + 1) / (x * sp.exp(x) + x), x, E)
    1/x
    """
    in_E = term.replace(sp.exp, lambda arg: E ** sp.cancel(arg / x))
    num, den = sp.fraction(sp.together(in_E))
    num = sp.collect(sp.expand(num), x, func=sp.factor)

    def collect_radicand(root):
        parts = sp.collect(sp.expand(root.base), x, evaluate=False)
        return sp.sqrt(sp.Add(*[sp.factor(c) * m for m, c in parts.items()]))

    num = num.replace(
        lambda p: isinstance(p, sp.Pow) and p.exp == sp.Rational(1, 2), collect_radicand
    )
    return num / sp.factor(den)


def bound_curve(terms: Sequence[sp.Expr], x: sp.Symbol, dps: int = 30) -> Callable[[float], float]:
    """The function ``x -> min(terms)`` evaluated in mpmath at ``dps`` digits, returned as a float.

    The differences of exponentials in the bound cancel badly in floating
    point for small x; evaluated at 30 digits they do not.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", positive=True)
    >>> f = bound_curve([(sp.exp(x) - 1 - x) / x**2], x)
    >>> round(f(1e-9), 6)
    0.5
    """
    if not terms:
        raise InvalidArgumentError("terms is empty")
    f = sp.lambdify(x, sp.Min(*terms), "mpmath")

    def curve(value: float) -> float:
        with mpmath.workdps(dps):
            return float(f(mpmath.mpf(value)))

    return curve


def active_term(terms: Sequence[sp.Expr], x: sp.Symbol, value) -> sp.Expr:
    """The term of ``min(terms)`` that is smallest at ``x = value`` (30 digits).

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol("x", positive=True)
    >>> active_term([1 / x, x], x, 3)
    1/x
    """
    if not terms:
        raise InvalidArgumentError("terms is empty")
    return min(terms, key=lambda t: sp.N(t.subs(x, value), 30))


def pole_modulus_mp(polynomial: sp.Expr, z: sp.Symbol, K: sp.Symbol, gain, dps: int = 60):
    """The largest root modulus of ``polynomial`` at ``K = gain``, by mpmath's ``polyroots``.

    Parameters
    ----------
    polynomial : Expr
        A polynomial in ``z`` whose coefficients depend on ``K``.
    z, K : Symbol
    gain : number or mpmath.mpf
    dps : int
        Working precision in decimal digits.

    Returns
    -------
    mpmath.mpf

    Examples
    --------
    >>> import sympy as sp
    >>> z, K = sp.symbols("z K")
    >>> float(pole_modulus_mp(z**2 - z + K, z, K, sp.Rational(1, 4), dps=30))
    0.5
    """
    coeffs = sp.Poly(polynomial, z).all_coeffs()
    with mpmath.workdps(dps):
        at = sp.Float(str(gain), dps) if isinstance(gain, mpmath.mpf) else gain
        values = [mpmath.mpf(str(sp.N(c.subs(K, at), dps))) for c in coeffs]
        roots = mpmath.polyroots(values, maxsteps=200, extraprec=200)
        return max(abs(r) for r in roots)


def motor_zoh_coefficients(K, tau, period, dps: int = 40) -> tuple:
    """``(b1, b0, a)`` of ``G(z) = (b1 z + b0)/((z - 1)(z - a))``, the ZOH form of ``K/(s(tau s + 1))``.

    From the closed form (eq. (7.2) of the handouts), in mpmath:
    ``a = e^{-T/tau}``, ``b1 = K(T - tau(1 - a))``, ``b0 = K(tau(1 - a) - aT)``.

    Examples
    --------
    >>> b1, b0, a = motor_zoh_coefficients(1, 0.2, 0.1, dps=15)
    >>> round(float(b1), 6), round(float(b0), 6), round(float(a), 6)
    (0.021306, 0.018041, 0.606531)
    """
    with mpmath.workdps(dps):
        K, tau, T = (mpmath.mpf(str(v)) for v in (K, tau, period))
        if tau <= 0 or T <= 0:
            raise InvalidArgumentError("tau and period must be positive")
        a = mpmath.exp(-T / tau)
        return K * (T - tau * (1 - a)), K * (tau * (1 - a) - a * T), a


def motor_step_by_recursion(K, tau, period, samples: int, delay: int = 1, dps: int = 40) -> list:
    """Step response of the unity loop around ``z^-d K/(s(tau s + 1))`` by its difference equation.

    The coefficients come from :func:`motor_zoh_coefficients`; the loop
    ``(z^d (z - 1)(z - a) + b1 z + b0) Y(z) = (b1 z + b0) z/(z - 1)`` is run
    sample by sample in mpmath (no root, no partial fraction): an
    independent check of the exact step response.

    Returns
    -------
    list of mpmath.mpf
        ``y(0), ..., y(samples - 1)``.

    Examples
    --------
    >>> [round(float(v), 6) for v in motor_step_by_recursion(2, 0.2, 0.1, 4, dps=15)]
    [0.0, 0.0, 0.042612, 0.147152]
    """
    if not isinstance(delay, int) or delay < 0:
        raise InvalidArgumentError(f"delay must be an integer >= 0, got {delay!r}")
    with mpmath.workdps(dps):
        b1, b0, a = motor_zoh_coefficients(K, tau, period, dps)
        # characteristic polynomial z^d (z^2 - (1 + a) z + a) + b1 z + b0, highest power first
        den = [mpmath.mpf(1), -(1 + a), a] + [mpmath.mpf(0)] * delay
        den[-2] += b1
        den[-1] += b0
        num = [mpmath.mpf(0)] * (len(den) - 2) + [b1, b0]
        n = len(den) - 1
        y: list = []
        for k in range(samples):
            # sum_i den[i] y(k - i) = sum_i num[i] u(k - i), u = unit step
            acc = sum(num[i] for i in range(1, n + 1) if k - i >= 0)
            acc -= sum(den[i] * y[k - i] for i in range(1, n + 1) if k - i >= 0)
            y.append(acc)
        return y
