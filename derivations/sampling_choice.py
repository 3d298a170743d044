"""Choosing the sampling period: rules of thumb, aliasing, quantisation.

* Rise time: 4 to 10 samples per rise time of the closed loop
  (Åström--Wittenmark, *Computer-Controlled Systems*, 3rd ed., §7.3,
  ``N_r = t_r / T``); :func:`period_from_rise_time`.
* Crossover: ``omega_c T`` between 0.15 and 0.5 (Åström--Wittenmark §8.2,
  the hold adds a phase lag of ``omega_c T / 2``: 4 to 14 degrees);
  :func:`period_from_crossover`.
* Aliasing: a sinusoid of frequency ``f`` sampled at ``f_s = 1/T`` is seen
  at ``|f - k f_s|`` with ``k`` the nearest whole number to ``f/f_s``
  (Franklin--Powell--Workman, *Digital Control of Dynamic Systems*, 3rd
  ed., §5.2); :func:`alias_frequency`.
* Quantisation: with a sensor resolution ``q`` (one encoder count) and a
  proportional gain ``g`` the controller's output moves in steps of
  ``g q``; a set-point step smaller than ``q`` is not seen at all, and in
  the report's loop a one-count error moves the output by ``g T q`` per
  sample (FPW §13.1); :func:`quantisation_limits`.

All results are exact for exact input (rationals, symbols).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import _checks
from .errors import InvalidArgumentError

__all__ = [
    "QuantisationLimits",
    "alias_frequency",
    "period_from_crossover",
    "period_from_rise_time",
    "quantisation_limits",
]


def _positive(value, name: str) -> sp.Expr:
    value = _checks.exact(value, name)
    if value.is_positive is False or (value.is_number and not value.is_positive):
        raise InvalidArgumentError(f"{name} must be positive, got {value}")
    return value


def period_from_rise_time(rise_time, samples=(4, 10)) -> tuple[sp.Expr, sp.Expr]:
    """``(t_r / N_max, t_r / N_min)``: the range of ``T`` giving ``N`` samples per rise time.

    See Also
    --------
    period_from_crossover : The rule from the crossover frequency.
    alias_frequency : Where a disturbance appears when sampled.

    Examples
    --------
    >>> import sympy as sp
    >>> period_from_rise_time(sp.Rational(1, 2))
    (1/20, 1/8)
    """
    rise_time = _positive(rise_time, "rise_time")
    low, high = (_positive(n, "samples") for n in samples)
    if not low < high:
        raise InvalidArgumentError(f"samples must be (fewest, most), got {samples}")
    return rise_time / high, rise_time / low


#: Åström--Wittenmark's range of omega_c T
CROSSOVER_PRODUCT = (sp.Rational(15, 100), sp.Rational(1, 2))


def period_from_crossover(omega_c, product=CROSSOVER_PRODUCT) -> tuple[sp.Expr, sp.Expr]:
    """``(0.15/omega_c, 0.5/omega_c)``: the range of ``T`` for ``omega_c T`` in ``product``.

    See Also
    --------
    period_from_rise_time : The rule from the rise time.
    margins : The crossover frequency of a loop.

    Examples
    --------
    >>> period_from_crossover(10)
    (3/200, 1/20)
    """
    omega_c = _positive(omega_c, "omega_c")
    low, high = (_positive(v, "product") for v in product)
    return low / omega_c, high / omega_c


def alias_frequency(frequency, T) -> sp.Expr:
    """Frequency (same unit as ``1/T``) at which a sinusoid of ``frequency`` appears when sampled.

    ``|f - k/T|``, ``k = round(f T)``: between 0 and the Nyquist frequency ``1/(2T)``.

    See Also
    --------
    period_from_rise_time : A period from the loop's rise time.
    quantisation_limits : What the sensor's resolution allows at a period.

    Examples
    --------
    >>> import sympy as sp
    >>> alias_frequency(45, sp.Rational(1, 50))     # 45 Hz at 50 Hz sampling: seen at 5 Hz
    5
    >>> alias_frequency(50, sp.Rational(1, 50))     # at the sampling frequency: a constant
    0
    """
    frequency = _checks.exact(frequency, "frequency")
    if frequency.is_number and frequency.is_negative:
        frequency = -frequency
    T = _checks.check_period(_checks.exact(T, "T"))
    k = sp.floor(frequency * T + sp.Rational(1, 2))
    if not k.is_number:
        raise InvalidArgumentError(
            "alias_frequency needs numbers: which alias band a symbolic frequency falls in "
            "depends on its value"
        )
    return sp.Abs(frequency - k / T)


@dataclass(frozen=True)
class QuantisationLimits:
    """What a resolution ``q`` and a gain ``g`` allow (see the module notes).

    ``smallest_step``: the smallest set-point change the loop can see (``q``);
    ``control_quantum``: the smallest change of the control signal (``g q``);
    ``output_per_sample``: the report's loop, ``T/(z - 1)`` plant: how far a
    one-count error moves the output in one sample (``g T q``).
    """

    smallest_step: sp.Expr
    control_quantum: sp.Expr
    output_per_sample: sp.Expr


def quantisation_limits(resolution, gain, T) -> QuantisationLimits:
    """The quantisation limits of the report's loop for sensor resolution ``q`` and gain ``g``.

    See Also
    --------
    alias_frequency : Sampling a sinusoidal disturbance.
    period_from_rise_time : A period from the rise time.

    Examples
    --------
    >>> import sympy as sp
    >>> quantisation_limits(sp.Rational(1, 4), 5, sp.Rational(1, 100))
    QuantisationLimits(smallest_step=1/4, control_quantum=5/4, output_per_sample=1/80)
    """
    q = _positive(resolution, "resolution")
    g = _positive(gain, "gain")
    T = _checks.check_period(_checks.exact(T, "T"))
    return QuantisationLimits(q, g * q, g * T * q)
