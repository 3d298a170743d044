"""Why an unstable loop with a saturating actuator oscillates at a bounded amplitude.

Above the stability bound the linear loop's poles leave the unit circle and
the error grows -- until the voltage saturates.  A saturating element passes
a sinusoid of amplitude A with the lower *describing function* gain

    N(A) = (2/π) [asin(a/A) + (a/A) sqrt(1 - (a/A)^2)],   A > a,

where ``a`` is the error at which the voltage reaches its limit.  The
oscillation settles where the reduced loop gain puts the poles back on the
unit circle: at the phase crossover ``ω T = π/(2d+1)`` of the delayed
integrator loop ``K T / (z^d (z - 1))`` (period ``2(2d+1)`` samples: 6 for
d = 1), with ``N(A) K T = 2 sin(π/(2(2d+1)))``.  This is the first-harmonic
approximation; the sampled angle sees the sinusoid at 2(2d+1) points per
period, so its extreme samples lie between ``A cos(π/(2(2d+1)))`` and A.

Reference: J.-J. E. Slotine and W. Li, *Applied Nonlinear Control*,
ch. 5 (describing functions; saturation, eq. 5.21); Ogata, *Discrete-Time
Control Systems*, 2nd ed., sec. 4-3 (stability boundary in the z-plane).

Examples
--------
>>> round(float(saturation_describing_function(2.0, 1.0)), 4)
0.609
>>> from derivations.lab.servo_model import ServoModel
>>> lc = predicted_limit_cycle(ServoModel(motor_rate=60, voltage_limits=(-5, 5)), 2.1, 0.5)
>>> lc.period_samples, round(lc.error_amplitude, 1)
(6, 183.8)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidArgumentError

__all__ = ["saturation_describing_function", "LimitCycle", "predicted_limit_cycle"]


def saturation_describing_function(amplitude, limit):
    """N(A) of a unit-slope saturation at ``±limit`` (1 for A <= limit)."""
    amplitude = np.asarray(amplitude, dtype=float)
    if np.any(amplitude <= 0) or limit <= 0:
        raise InvalidArgumentError("amplitude and limit must be positive")
    ratio = np.minimum(limit / amplitude, 1.0)
    return (2 / np.pi) * (np.arcsin(ratio) + ratio * np.sqrt(1 - ratio**2))


@dataclass(frozen=True)
class LimitCycle:
    """A predicted oscillation: its period and the error's amplitude [deg]."""

    period_samples: int
    period_seconds: float
    error_amplitude: float
    saturation_error: float
    describing_gain: float
    sampled_amplitude_range: tuple[float, float]


def predicted_limit_cycle(model, gain: float, period: float) -> LimitCycle | None:
    """First-harmonic prediction of the bounded oscillation, or None if stable.

    ``model`` is a :class:`~derivations.lab.servo_model.ServoModel`; the limits
    are taken as symmetric at the smaller of ``|u_min|`` and ``u_max``.
    """
    d = model.delay
    boundary = 2 * math.sin(math.pi / (2 * (2 * d + 1)))
    kt = model.loop_gain(gain) * period
    if kt <= boundary:
        return None
    lo, hi = model.voltage_limits
    u_lim = min(-lo, hi)
    if not math.isfinite(u_lim):
        return None  # no saturation: the oscillation grows without bound
    from scipy.optimize import brentq  # noqa: PLC0415  (scipy only when solving)

    a = u_lim / (gain * model.volts_per_degree)
    target = boundary / kt
    amplitude = brentq(lambda x: float(saturation_describing_function(x, a)) - target, a, 1e6 * a)
    n = 2 * (2 * d + 1)
    return LimitCycle(
        period_samples=n,
        period_seconds=n * period,
        error_amplitude=amplitude,
        saturation_error=a,
        describing_gain=target,
        sampled_amplitude_range=(amplitude * math.cos(math.pi / n), amplitude),
    )
