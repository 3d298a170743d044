"""The report's loop ``x/(z^d (z - 1))``, ``x = g T``: margins in closed form, admissible poles.

On the unit circle ``z = e^{i theta}``, ``0 < theta <= pi``,

    e^{i theta} - 1 = 2 sin(theta/2) e^{i (pi + theta)/2},

so ``|L| = x / (2 sin(theta/2))`` and ``arg L = -d theta - (pi + theta)/2``.
Hence, for ``0 < x <= 2``,

* the first *phase crossover* (``arg L = -pi``) is at ``theta = pi/(2d + 1)``
  and the gain margin there is ``2 sin(pi/(2(2d + 1)))/x``;
* the *gain crossover* (``|L| = 1``) is at ``theta = 2 asin(x/2)``, with phase
  margin ``pi/2 - (2d + 1) asin(x/2)`` [rad];
* the *delay margin* (the extra delay, in samples, that moves the gain
  crossover's phase to -pi) is ``PM/theta_gc = pi/(4 asin(x/2)) - (2d + 1)/2``.

The delay margin is zero exactly at the stable bound ``x = 2 sin(pi/(2(2d+1)))``
(:func:`~derivations.servo_loop.delay.gain_bound_closed_form`): each sample of
delay uses up one sample of the delay-free loop's margin.  :func:`report_margins`
derives these with SymPy from the two conditions; the tests compare them with
the general :func:`~derivations.frequency.margins`.

:func:`admissible_pole_region` turns an overshoot and a settling time into the
z-plane region that Franklin, Powell & Workman draw (*Digital Control of
Dynamic Systems*, 3rd ed., ch. 7.2; Ogata, *Discrete-Time Control Systems*,
2nd ed., ch. 4): damping ratio at least ``zeta_min`` and pole radius at most
``band^(T/T_s)``; :func:`report_admissible_gains` finds the gains ``x`` whose
closed-loop poles all lie in it.
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath
import numpy as np
import sympy as sp

from .. import _checks
from ..errors import InvalidArgumentError
from .pole_behaviour import damping_and_natural_frequency

__all__ = [
    "ReportMargins",
    "report_margins",
    "PoleRegion",
    "admissible_pole_region",
    "report_admissible_gains",
]


@dataclass(frozen=True)
class ReportMargins:
    """Margins of ``x/(z^d (z - 1))`` as functions of ``x = gT`` (valid for ``0 < x <= 2``).

    Attributes
    ----------
    gain_margin : Expr
        ``|L|^{-1}`` at the first phase crossover [-] (a factor, not dB).
    phase_crossover : Expr
        ``omega T`` of the first phase crossover [rad per sample].
    gain_crossover : Expr
        ``omega T`` of the gain crossover [rad per sample].
    phase_margin : Expr
        ``180 deg + arg L`` at the gain crossover, in radians [rad].
    delay_margin : Expr
        Extra delay that makes the loop marginally stable [samples].
    """

    gain_margin: sp.Expr
    phase_crossover: sp.Expr
    gain_crossover: sp.Expr
    phase_margin: sp.Expr
    delay_margin: sp.Expr


def report_margins(d, x) -> ReportMargins:
    """Closed-form margins of the report's loop ``x/(z^d (z - 1))`` against ``x = gT``.

    Parameters
    ----------
    d : int
        Samples of computation delay (0 for none, 1 in the report).
    x : Expr
        The loop gain ``g T`` [-]: a symbol declared positive, or a number in
        ``(0, 2]`` (above 2 there is no gain crossover).

    Returns
    -------
    ReportMargins
        Derived from ``|e^{i theta} - 1| = 2 sin(theta/2)`` and
        ``arg(e^{i theta} - 1) = (pi + theta)/2`` on ``0 < theta <= pi``.

    See Also
    --------
    derivations.frequency.margins : The same margins for any loop.
    derivations.servo_loop.delay.gain_bound_closed_form : Where the delay margin is zero.

    Notes
    -----
    Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed.,
    ch. 7 (margins in z); Ogata, *Discrete-Time Control Systems*, 2nd ed., ch. 4.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol('x', positive=True)
    >>> m = report_margins(1, x)
    >>> m.gain_margin, m.phase_crossover, m.phase_margin
    (1/x, pi/3, -3*asin(x/2) + pi/2)
    >>> m.delay_margin
    -3/2 + pi/(4*asin(x/2))
    """
    d = _checks.check_delay(d, "d")
    x = _checks.exact(x, "x")
    if x.is_number and not (0 < x <= 2):
        raise InvalidArgumentError(f"x = gT must lie in (0, 2] for a gain crossover, got {x}")
    if not x.is_number and x.is_positive is not True:
        raise InvalidArgumentError(f"x = {x} must be declared positive")
    theta = sp.Symbol("theta", positive=True)
    modulus = x / (2 * sp.sin(theta / 2))  # |L(e^{i theta})|
    phase = -d * theta - (sp.pi + theta) / 2  # arg L(e^{i theta})
    (theta_pc,) = sp.solve(sp.Eq(phase, -sp.pi), theta)
    gain_margin = sp.simplify(1 / modulus.subs(theta, theta_pc))
    theta_gc = 2 * sp.asin(x / 2)
    assert sp.simplify(modulus.subs(theta, theta_gc) - 1) == 0
    phase_margin = sp.expand(sp.pi + phase.subs(theta, theta_gc))
    return ReportMargins(
        gain_margin=gain_margin,
        phase_crossover=theta_pc,
        gain_crossover=theta_gc,
        phase_margin=phase_margin,
        delay_margin=sp.expand(phase_margin / theta_gc),
    )


@dataclass(frozen=True)
class PoleRegion:
    """Where closed-loop poles give an overshoot and a settling time (see :func:`admissible_pole_region`).

    Attributes
    ----------
    zeta_min : Expr
        Smallest damping ratio [-].
    radius : Expr
        Largest pole radius ``|z|`` [-].
    overshoot : Expr
        The overshoot asked for, as a fraction [-].
    settling_time : Expr
        The settling time asked for [s].
    period : Expr
        The sampling period T [s].
    """

    zeta_min: sp.Expr
    radius: sp.Expr
    overshoot: sp.Expr
    settling_time: sp.Expr
    period: sp.Expr

    def contains(self, pole) -> bool:
        """Whether the z-plane ``pole`` lies in the region (``|z| <= radius`` and ``zeta >= zeta_min``)."""
        p = complex(pole)
        if abs(p) > float(self.radius) * (1 + 1e-12):
            return False
        if p.imag == 0 and p.real > 0:
            return True  # a positive real pole: no oscillation (zeta = 1)
        if p == 0:
            return True
        zeta, _ = damping_and_natural_frequency(p, float(self.period))
        return zeta >= float(self.zeta_min) * (1 - 1e-12)


#: the settling band of the course (5 %)
_BAND = sp.Rational(1, 20)


def admissible_pole_region(overshoot, settling_time, T, band=_BAND) -> PoleRegion:
    """The z-plane region of poles for at most ``overshoot`` and settling within ``settling_time``.

    Parameters
    ----------
    overshoot : Expr
        Largest overshoot as a fraction (``1/10`` for 10 %), ``0 < overshoot < 1``.
    settling_time : Expr
        Settling time [s] to the band, positive.
    T : Expr
        Sampling period [s].
    band : Expr
        The settling band (default 5 %).

    Returns
    -------
    PoleRegion
        ``zeta_min = -ln M / sqrt(pi^2 + ln^2 M)`` (the overshoot of the
        continuous second-order step response without zeros) and
        ``radius = band^(T/T_s)`` (the envelope ``|p|^k`` below ``band`` at
        ``k = T_s/T``).  Both are guides, not guarantees: a zero or a third
        pole changes the overshoot, and the residues change the settling.

    Notes
    -----
    Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed.,
    ch. 7.2 (specifications in the z-plane).

    Examples
    --------
    >>> import sympy as sp
    >>> r = admissible_pole_region(sp.Rational(1, 10), 2, sp.Rational(1, 10))
    >>> sp.N(r.zeta_min, 4), sp.N(r.radius, 4)
    (0.5912, 0.8609)
    """
    M = _checks.exact(overshoot, "overshoot")
    Ts = _checks.exact(settling_time, "settling_time")
    T = _checks.check_period(_checks.exact(T, "T"))
    band = _checks.exact(band, "band")
    if M.is_number and not (0 < M < 1):
        raise InvalidArgumentError(f"overshoot must be a fraction in (0, 1), got {M}")
    if Ts.is_number and not Ts > 0:
        raise InvalidArgumentError(f"settling_time must be positive, got {Ts}")
    if band.is_number and not (0 < band < 1):
        raise InvalidArgumentError(f"band must lie in (0, 1), got {band}")
    zeta_min = -sp.log(M) / sp.sqrt(sp.pi**2 + sp.log(M) ** 2)
    return PoleRegion(zeta_min, band ** (T / Ts), M, Ts, T)


def _poles(d: int, x: float) -> np.ndarray:
    coeffs = np.zeros(d + 2)
    coeffs[0], coeffs[1] = 1.0, -1.0
    coeffs[-1] += x
    return np.roots(coeffs)


def report_admissible_gains(d, region: PoleRegion, *, samples: int = 4000) -> list:
    """Intervals ``(low, high)`` of ``x = gT`` in (0, 2) whose closed-loop poles all lie in ``region``.

    The poles of ``z^d (z - 1) + x`` (numpy) are tested on a grid of ``samples``
    gains; each end of an interval is then refined by bisection to 1e-12.
    Numbers (floats), not exact: the region's boundary is transcendental.

    Examples
    --------
    >>> import sympy as sp
    >>> r = admissible_pole_region(sp.Rational(1, 10), 2, sp.Rational(1, 10))
    >>> [(round(a, 4), round(b, 4)) for a, b in report_admissible_gains(1, r)]
    [(0.1198, 0.39)]
    """
    d = _checks.check_delay(d, "d")
    if not isinstance(region, PoleRegion):
        raise InvalidArgumentError("region must be a PoleRegion (admissible_pole_region)")

    def inside(x: float) -> bool:
        return all(region.contains(p) for p in _poles(d, x))

    grid = np.linspace(0, 2, samples + 1)[1:-1]
    flags = [inside(float(x)) for x in grid]
    intervals, start = [], None
    for i, flag in enumerate(flags):
        if flag and start is None:
            start = i
        if start is not None and (not flag or i == len(flags) - 1):
            end = i - 1 if not flag else i
            low = _edge(inside, grid[start - 1] if start else 0.0, grid[start], rising=True)
            high = (
                _edge(inside, grid[end], grid[end + 1], rising=False)
                if end + 1 < len(grid)
                else float(grid[end])
            )
            intervals.append((low, high))
            start = None
    return intervals


def _edge(inside, a: float, b: float, *, rising: bool) -> float:
    """The boundary between ``a`` and ``b`` where ``inside`` changes, by bisection."""
    a, b = mpmath.mpf(a), mpmath.mpf(b)
    for _ in range(60):
        mid = (a + b) / 2
        if inside(float(mid)) == rising:
            b = mid
        else:
            a = mid
        if b - a < 1e-13:
            break
    return float((a + b) / 2)
