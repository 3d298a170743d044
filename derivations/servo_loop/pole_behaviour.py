"""From the poles of a sampled loop to what a student sees: settling, damping, frequency.

A z-plane pole ``p = ρ e^{iφ}`` corresponds to the continuous pole
``s = ln p / T`` (``z = e^{sT}``): ``σ = ln ρ / T``, ``ω = φ / T``, so the
natural frequency is ``ω_n = |s|`` and the damping ratio ``ζ = -σ / |s|``.
For the report's loop ``z^2 - z + x`` (``x = gT``) the poles are
``ρ e^{±iφ}`` with ``ρ = √x``, ``cos φ = 1/(2√x)`` (see
:mod:`derivations.servo_loop.unified_step`); the step error is bounded by the envelope
``ρ^k / sin φ``, which gives a settling estimate in samples.

Sources: Ogata, *Discrete-Time Control Systems*, 2nd ed., §4-2 (mapping
``z = e^{Ts}``, constant-ζ and constant-ω_n loci) and §4-3 (settling time
from the dominant pole); Franklin, Powell and Workman, *Digital Control of
Dynamic Systems*, 3rd ed., §7.2.
"""

from __future__ import annotations

import cmath
import math

from .. import _checks
from ..errors import InvalidArgumentError, InvalidTypeError

__all__ = [
    "continuous_equivalent",
    "damping_and_natural_frequency",
    "report_loop_polar",
    "settling_samples_bound",
]


def _pole(value) -> complex:
    """A pole as a Python complex: numbers (Python, numpy, SymPy) only, never strings."""
    if isinstance(value, (str, bytes, bool)) or value is None:
        raise InvalidTypeError(f"pole must be a number, got {type(value).__name__}: {value!r}")
    try:
        p = complex(value)
    except OverflowError:
        raise InvalidArgumentError(f"pole must be finite in float64, got {value!r}") from None
    except (TypeError, ValueError):
        raise InvalidTypeError(
            f"pole must be a number, got {type(value).__name__}: {value!r}"
        ) from None
    if not (math.isfinite(p.real) and math.isfinite(p.imag)):
        raise InvalidArgumentError(f"pole must be finite, got {value!r}")
    return p


def continuous_equivalent(pole, T) -> complex:
    """The continuous pole ``s = ln(p) / T`` of a z-plane pole ``p`` (principal branch).

    >>> continuous_equivalent(0.5, 0.1)
    (-6.931471805599452+0j)
    """
    T = _checks.finite_real(T, "T")
    if T <= 0:
        raise InvalidArgumentError(f"T must be positive, got {T}")
    p = _pole(pole)
    if p == 0:
        raise InvalidArgumentError("a pole at z = 0 has no continuous equivalent (s = -infinity)")
    return cmath.log(p) / T


def damping_and_natural_frequency(pole, T) -> tuple[float, float]:
    """``(ζ, ω_n)`` of the continuous equivalent of a z-plane pole.

    ``ω_n = |s|`` [rad per unit of T], ``ζ = -Re(s)/|s|``.  A pole on the
    negative real axis (``φ = π``) has no continuous equivalent of the same
    order; its ζ is computed from the principal logarithm.

    >>> zeta, wn = damping_and_natural_frequency(0.5 + 0.5j, 1.0)
    >>> round(zeta, 4), round(wn, 4)
    (0.4037, 0.8585)
    """
    s = continuous_equivalent(pole, T)
    wn = abs(s)
    if wn == 0:
        return 1.0, 0.0
    return -s.real / wn, wn


def report_loop_polar(x) -> tuple[float, complex]:
    """``(ρ, φ)`` of the poles of ``z^2 - z + x``: ``ρ = √x``, ``φ = acos(1/(2√x))``.

    ``φ`` is real for ``x > 1/4`` (complex poles ``ρ e^{±iφ}``) and
    imaginary, ``iψ``, below (real poles ``ρ e^{±ψ}``).

    >>> rho, phi = report_loop_polar(0.5)
    >>> round(rho, 6), round(phi.real, 6)
    (0.707107, 0.785398)
    """
    x = _checks.finite_real(x, "x")
    if x <= 0:
        raise InvalidArgumentError(f"x = gT must be positive, got {x}")
    rho = math.sqrt(x)
    return rho, cmath.acos(1 / (2 * rho))


def settling_samples_bound(x, band: float = 0.05) -> float:
    """Samples after which the step error of ``gT/(z^2 - z + gT)`` stays below ``band``.

    From the envelope of :func:`~derivations.servo_loop.unified_step.unified_step`:
    ``|θ(k)/r - 1| <= ρ^k / sin φ`` for complex poles (``x > 1/4``),
    ``<= p_1^{k+1} / (p_1 - p_2)`` for real poles (``x < 1/4``), and
    ``(k+1)/2^k`` at the double pole.  The exact settling sample is at most
    ``ceil`` of this bound; ``inf`` when the loop is not stable (``x >= 1``).

    >>> round(settling_samples_bound(0.3), 2), round(settling_samples_bound(0.1), 2)
    (6.46, 26.19)
    """
    x = _checks.finite_real(x, "x")
    band = _checks.finite_real(band, "band")
    if x <= 0:
        raise InvalidArgumentError(f"x = gT must be positive, got {x}")
    if not 0 < band < 1:
        raise InvalidArgumentError(f"band must be between 0 and 1, got {band}")
    if x >= 1:
        return math.inf
    if x > 0.25:
        # sin φ = sqrt(1 - 1/(4x)), written so that it stays > 0 just above x = 1/4
        sin_phi = math.sqrt(4 * x - 1) / (2 * math.sqrt(x))
        bound = math.log(band * sin_phi) / math.log(math.sqrt(x))
    elif x < 0.25:
        q = math.sqrt(1 - 4 * x)  # p1 - p2
        p2 = 2 * x / (1 + q)  # (1 - q)/2 without cancellation
        bound = math.log(band * q) / math.log1p(-p2) - 1  # log p1 = log(1 - p2)
    else:
        bound = None
    if bound is not None:
        if not math.isfinite(bound):
            raise InvalidArgumentError(
                f"x = gT = {x:g} is so small that the settling bound exceeds float64 "
                "(the poles are at 1 to double precision)"
            )
        return max(0.0, bound)
    k = 0
    while (k + 1) / 2**k > band:  # the double pole: (k + 1)/2^k decreases for k >= 1
        k += 1
    return float(k)
