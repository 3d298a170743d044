"""Design insight for the report's loop: decay rate and step metrics against gT.

For ``H(z) = x / (z^{d+1} - z^d + x)`` with ``x = gT`` the step response in
samples depends on x alone, so rise time, settling time and overshoot (in
samples) are functions of x, and in seconds they scale with T.

* :func:`spectral_radius` -- the largest pole modulus, which sets the decay
  ``ρ^k`` of the transient.  For d = 1 it is ``(1 + sqrt(1 - 4x))/2`` up to
  x = 1/4 and ``sqrt(x)`` above: smallest (1/2) at the repeated pole x = 1/4;
* :func:`ideal_step` -- the step response by the difference equation;
* :func:`metrics_against_gain` -- :func:`~derivations.metrics.step_metrics`
  over a sweep of x.

Reference: Ogata, *Discrete-Time Control Systems*, 2nd ed., sec. 4-3 and 4-4
(transient response and pole location in the z-plane).

Examples
--------
>>> round(spectral_radius(0.25), 12), round(spectral_radius(0.81), 12)
(0.5, 0.9)
>>> ideal_step(0.5, 5).tolist()
[0.0, 0.0, 0.5, 1.0, 1.25, 1.25]
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import MAX_SAMPLES, check_count, check_delay, finite_real
from ..errors import InvalidArgumentError, InvalidTypeError
from ..metrics import step_metrics

__all__ = ["loop_poles", "spectral_radius", "ideal_step", "metrics_against_gain"]


def loop_poles(x: float, delay: int = 1) -> np.ndarray:
    """Poles of the loop, the roots of ``z^{d+1} - z^d + x`` (numeric).

    For ``d = 0`` the polynomial is ``z - 1 + x``: the single pole ``1 - x``.

    >>> loop_poles(0.7, delay=0), loop_poles(1.5, delay=0)
    (array([0.3]), array([-0.5]))
    """
    x = finite_real(x, "x")
    d = check_delay(delay)
    coeffs = np.zeros(d + 2)
    coeffs[0] = 1.0
    coeffs[1] -= 1.0
    coeffs[-1] += x  # for d = 0 the constant term is -1 + x (the same entry)
    with np.errstate(all="ignore"):
        roots = np.roots(coeffs)
    if not np.all(np.isfinite(roots)):
        raise InvalidArgumentError(
            f"x = {x:g} is too large for the poles in float64 (they overflow); use "
            "stable_interval or sympy for such gains"
        )
    return roots


def spectral_radius(x: float, delay: int = 1) -> float:
    """Largest pole modulus of ``z^{d+1} - z^d + x`` (numeric roots)."""
    return float(np.max(np.abs(loop_poles(x, delay))))


def ideal_step(x: float, n: int, delay: int = 1, r: float = 1.0) -> np.ndarray:
    """``θ(0..n)`` of the unit-gain loop: ``θ(k+1) = θ(k) + x (r - θ(k-d))``, k >= d.

    This is the report's difference equation ``θ(k+2) = θ(k+1) - gT θ(k)
    + gT r`` for d = 1, written as the loop computes it.  ``n`` is at most
    :data:`~derivations._checks.MAX_SAMPLES`; an unstable loop whose response
    overflows float64 within ``n`` samples is refused, not filled with inf.
    """
    x = finite_real(x, "x")
    r = finite_real(r, "r")
    n = check_count(n, "n", maximum=MAX_SAMPLES)
    d = check_delay(delay)
    y = np.zeros(n + 1)
    with np.errstate(all="ignore"):
        for k in range(n):
            e = r - y[k - d] if k >= d else 0.0  # nothing computed before k = d
            y[k + 1] = y[k] + x * e
    if not np.all(np.isfinite(y)):
        first = int(np.argmin(np.isfinite(y)))
        raise InvalidArgumentError(
            f"the response overflows float64 at sample {first} (x = {x:g}, the loop is "
            f"unstable): ask for fewer samples than n = {n}"
        )
    return y


def metrics_against_gain(xs, n: int = 400, delay: int = 1, band: float = 0.05) -> dict:
    """Rise time, settling time [samples] and overshoot [%] for each x = gT.

    Returns a dict of arrays (NaN where the response did not settle or rise
    within ``n`` samples) plus the spectral radius.
    """
    if isinstance(xs, (str, bytes)) or not hasattr(xs, "__iter__"):
        raise InvalidTypeError(f"xs must be a sequence of numbers, got {type(xs).__name__}")
    xs = np.array([finite_real(x, f"xs[{i}]") for i, x in enumerate(np.ravel(xs).tolist())])
    if len(xs) > MAX_SAMPLES:
        raise InvalidArgumentError(f"xs holds {len(xs)} values, beyond the limit of {MAX_SAMPLES}")
    n = check_count(n, "n", minimum=1, maximum=MAX_SAMPLES)
    out = {k: np.full(len(xs), math.nan) for k in ("rise", "settling", "overshoot", "radius")}
    k = np.arange(n + 1)
    for i, x in enumerate(xs):
        m = step_metrics(k, ideal_step(x, n, delay), 1.0, band)
        for key, value in (("rise", m.rise_time), ("settling", m.settling_time)):
            if isinstance(value, (int, float)):
                out[key][i] = value
        out["overshoot"][i] = m.overshoot_percent
        out["radius"][i] = spectral_radius(x, delay)
    return out
