"""A model of the real servo loop, as the measured runs show it.

The report's analysis uses the ideal loop gT/(z^2 - z + gT).  The hardware
differs from it in scale and in three nonlinearities, all visible in the
logged samples (see :mod:`derivations.lab.identification`):

* the controller computes ``u = g * K_c * e`` volts from the error ``e`` in
  degrees (``K_c`` is the controller's voltage per degree, 1/36 V/deg);
* the motor turns at ``K_m`` degrees per second per volt (the plant is
  ``K_m / s``, so its ZOH pulse transfer function is ``K_m T/(z - 1)``);
* the voltage computed from the sample at ``kT`` is applied ``d`` samples
  later (the computation delay, d = 1);
* the applied voltage is clipped to ``[u_min, u_max]`` (actuator saturation)
  and rounded to the output's resolution (``voltage_step``);
* the angle is read in steps of ``angle_step`` degrees (the encoder).

So the loop gain that the report's g stands for is ``g K_c K_m`` [1/s], and
the small-signal closed loop is ``g K_c K_m T / (z^{d+1} - z^d + g K_c K_m T)``.

Examples
--------
>>> model = ServoModel(volts_per_degree=1/36, motor_rate=60.0, voltage_step=0.01)
>>> round(model.loop_gain(1.0), 4)
1.6667
>>> round(model.stable_gain_bound(0.5), 4)   # 1/(K_c K_m T) for d = 1
1.2
>>> sim = simulate(model, gain=1.0, period=0.1, reference=60, duration=0.3)
>>> sim.time.tolist(), sim.voltage.tolist()
([0.0, 0.1, 0.2, 0.3], [0.0, 1.67, 1.67, 1.39])
"""

from __future__ import annotations

import math
import numbers
from array import array
from dataclasses import dataclass, field, replace

import numpy as np

from .._checks import check_delay
from ..errors import InvalidArgumentError, InvalidTypeError
from ..servo_loop.delay import gain_bound_closed_form

__all__ = ["ServoModel", "SimulatedRun", "simulate", "simulate_run", "MAX_SIMULATION_STEPS"]


@dataclass(frozen=True)
class ServoModel:
    """Parameters of the hardware loop; see :mod:`derivations.lab.servo_model`.

    Set ``voltage_step`` or ``angle_step`` to 0 and the limits to infinity
    for the ideal linear loop.
    """

    volts_per_degree: float = 1 / 36
    motor_rate: float = 60.0
    delay: int = 1
    voltage_limits: tuple[float, float] = (-math.inf, math.inf)
    voltage_step: float = 0.0
    angle_step: float = 0.0

    def __post_init__(self):
        check_delay(self.delay)
        for name in ("volts_per_degree", "motor_rate"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InvalidArgumentError(
                    f"{name} must be a positive finite number, got {value!r}"
                )
        for name in ("voltage_step", "angle_step"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise InvalidArgumentError(f"{name} must be a finite number >= 0, got {value!r}")
        lo, hi = self.voltage_limits
        if not lo < 0 < hi:
            raise InvalidArgumentError(
                f"voltage_limits must satisfy u_min < 0 < u_max, got {self.voltage_limits!r}"
            )

    def loop_gain(self, gain: float) -> float:
        """The hardware's loop gain ``g K_c K_m`` [1/s] for the report's gain g."""
        return gain * self.volts_per_degree * self.motor_rate

    def stable_gain_bound(self, period: float) -> float:
        """Largest stable g at sampling period T (small signals, no saturation).

        The report's bound on g T is ``2 sin(pi/(2(2d+1)))`` (1 for d = 1),
        divided here by ``K_c K_m``.
        """
        if not (math.isfinite(period) and period > 0):
            raise InvalidArgumentError(f"the period T must be a positive number, got {period!r}")
        bound = float(gain_bound_closed_form(self.delay, 1)) / period
        return bound / (self.volts_per_degree * self.motor_rate)

    def linear(self) -> ServoModel:
        """The same model without saturation and quantisation."""
        return replace(self, voltage_limits=(-math.inf, math.inf), voltage_step=0.0, angle_step=0.0)


@dataclass(frozen=True, eq=False)
class SimulatedRun:
    """Samples of a simulated run at the logged times (s, V, deg)."""

    time: np.ndarray
    voltage: np.ndarray
    angle: np.ndarray
    model: ServoModel = field(repr=False)
    gain: float = 0.0
    period: float = 0.0


#: Most controller samples one simulation may take (two float arrays of this length).
MAX_SIMULATION_STEPS = 10_000_000


def _real(value, name: str, *, positive: bool = False) -> float:
    """``value`` as a finite float, else ``TypeError``/``ValueError`` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidTypeError(
            f"{name} must be a real number, got {type(value).__name__}: {value!r}"
        )
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number) or (positive and number <= 0):
        kind = "a positive finite number" if positive else "a finite number"
        raise InvalidArgumentError(f"{name} must be {kind}, got {value!r}")
    return number


def _rounder(step: float):
    """``x -> round(step * round(x / step), 12)``, memoised on the integer count."""
    cache: dict = {}

    def quantise(x):
        n = round(x / step)
        q = cache.get(n)
        if q is None:
            q = cache[n] = round(step * n, 12)
        return q

    return quantise


def _samples(model, gain, period, reference, n, initial_angle, noise):
    """Measured angle θ_m(k) and applied voltage u(k), k = 0..n-1 (see :func:`simulate`).

    A plain loop on Python floats.  Without noise, once θ stops changing and
    the last d + 1 readings agree, every later sample repeats (the loop is
    at rest, as the voltage rounding leaves it); the rest is then filled in.
    """
    d = model.delay
    kc = gain * model.volts_per_degree
    lo, hi = model.voltage_limits
    increment = model.motor_rate * period
    q_angle = _rounder(model.angle_step) if model.angle_step else None
    q_volt = _rounder(model.voltage_step) if model.voltage_step else None
    measured = array("d", bytes(8 * n))
    applied = array("d", bytes(8 * n))
    theta = float(initial_angle)
    rest = n
    for k in range(n):
        reading = theta + noise[k] if noise is not None else theta
        m = q_angle(reading) if q_angle is not None else reading
        measured[k] = m
        if k < d:
            continue
        u = kc * (reference - measured[k - d])
        if q_volt is not None:
            u = q_volt(u)
        u = min(max(u, lo), hi)
        applied[k] = u
        moved = theta + increment * u
        if moved == theta and noise is None and all(measured[j] == m for j in range(k - d, k)):
            rest = k + 1
            break
        theta = moved
    angle = np.frombuffer(measured, dtype=float)
    voltage = np.frombuffer(applied, dtype=float)
    if rest < n:
        angle[rest:] = measured[rest - 1]
        voltage[rest:] = applied[rest - 1]
    return angle, voltage


def simulate(
    model: ServoModel,
    gain: float,
    period: float,
    reference: float,
    duration: float,
    log_interval: float | None = None,
    initial_angle: float = 0.0,
    angle_noise: float = 0.0,
    rng: np.random.Generator | None = None,
) -> SimulatedRun:
    """Simulate a step of ``reference`` degrees by plain recursion.

    At each sample k the controller reads the quantised angle ``θ_m(k)``,
    and the voltage ``u(k) = sat(round(g K_c (r - θ_m(k - d))))`` is applied
    over ``[kT, (k+1)T)`` (zero before the first computed value), so that
    ``θ(k+1) = θ(k) + K_m T u(k)``.  Returns ``u(k)`` and ``θ_m(k)`` at the
    logged times ``0, log_interval, ...`` up to ``duration``.

    ``angle_noise`` adds Gaussian sensor noise of that standard deviation
    [deg] to each reading before it is quantised (``rng`` makes it
    reproducible); the default is noise-free.

    Raises ``ValueError`` for a non-finite or out-of-range argument and for
    more than ``MAX_SIMULATION_STEPS`` samples.

    >>> sim = simulate(ServoModel(motor_rate=36.0), 1.0, 0.5, 1.0, 2.0)
    >>> sim.angle.tolist()        # the ideal loop g T/(z^2 - z + g T), g T = 1/2
    [0.0, 0.0, 0.5, 1.0, 1.25]
    """
    if not isinstance(model, ServoModel):
        raise InvalidTypeError(f"model must be a ServoModel, got {type(model).__name__}")
    gain = _real(gain, "gain")
    period = _real(period, "period", positive=True)
    reference = _real(reference, "reference")
    duration = _real(duration, "duration", positive=True)
    initial_angle = _real(initial_angle, "initial_angle")
    angle_noise = _real(angle_noise, "angle_noise")
    if angle_noise < 0:
        raise InvalidArgumentError(f"angle_noise must be a finite number >= 0, got {angle_noise!r}")
    log_interval = (
        period if log_interval is None else _real(log_interval, "log_interval", positive=True)
    )
    ratio = log_interval / period
    every = round(ratio)
    if every < 1 or abs(ratio - every) > 1e-6:
        raise InvalidArgumentError(
            f"log_interval {log_interval:g} s is not a whole multiple of the period {period:g} s"
        )
    steps = duration / period
    if steps + 1 > MAX_SIMULATION_STEPS:
        raise InvalidArgumentError(
            f"duration {duration:g} s at period {period:g} s is {steps + 1:.3g} samples; "
            f"simulate() takes at most {MAX_SIMULATION_STEPS:.0e} "
            f"(about {MAX_SIMULATION_STEPS * 24 / 1e6:.0f} MB): shorten the duration"
        )
    n = int(round(steps)) + 1
    noise = None
    if angle_noise:
        noise = (rng if rng is not None else np.random.default_rng(0)).normal(0.0, angle_noise, n)
    measured, applied = _samples(model, gain, period, reference, n, initial_angle, noise)
    idx = np.arange(0, n, every)
    return SimulatedRun(
        time=np.round(idx * period, 12),
        voltage=applied[idx],
        angle=measured[idx],
        model=model,
        gain=gain,
        period=period,
    )


def simulate_run(model: ServoModel, run) -> SimulatedRun:
    """Simulate the conditions of a measured :class:`~derivations.lab.runs.Run`."""
    if not isinstance(model, ServoModel):
        raise InvalidTypeError(f"model must be a ServoModel, got {type(model).__name__}")
    if not all(hasattr(run, a) for a in ("time", "period", "gain", "reference", "name")):
        raise InvalidTypeError(
            f"run must be a Run (from load_run or bundled_runs), got {type(run).__name__}"
        )
    duration = float(run.time[-1] - run.time[0])
    steps = duration / run.period + 1
    if steps > MAX_SIMULATION_STEPS:
        raise InvalidArgumentError(
            f"run {run.name}: {duration:g} s at T = {run.period:g} s is {steps:.3g} controller "
            f"samples; the simulation takes at most {MAX_SIMULATION_STEPS:.0e}: analyse a "
            "shorter part of the run"
        )
    sim = simulate(
        model,
        run.gain,
        run.period,
        run.reference,
        duration,
        run.log_interval,
        initial_angle=float(run.angle[0]),
    )
    return replace(sim, time=sim.time + run.time[0])
