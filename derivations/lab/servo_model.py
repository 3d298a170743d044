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
from dataclasses import dataclass, field, replace

import numpy as np

from .._checks import check_delay
from ..delay import gain_bound_closed_form

__all__ = ["ServoModel", "SimulatedRun", "simulate", "simulate_run"]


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
                raise ValueError(f"{name} must be a positive finite number, got {value!r}")
        for name in ("voltage_step", "angle_step"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
        lo, hi = self.voltage_limits
        if not lo < 0 < hi:
            raise ValueError(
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
            raise ValueError(f"the period T must be a positive number, got {period!r}")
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


def _quantise(value: float, step: float) -> float:
    return round(step * round(value / step), 12) if step else value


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

    >>> sim = simulate(ServoModel(motor_rate=36.0), 1.0, 0.5, 1.0, 2.0)
    >>> sim.angle.tolist()        # the ideal loop g T/(z^2 - z + g T), g T = 1/2
    [0.0, 0.0, 0.5, 1.0, 1.25]
    """
    for name, value in (("period", period), ("duration", duration)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive number, got {value!r}")
    log_interval = period if log_interval is None else log_interval
    every = round(log_interval / period)
    if every < 1 or abs(log_interval / period - every) > 1e-6:
        raise ValueError(
            f"log_interval {log_interval:g} s is not a whole multiple of the period {period:g} s"
        )
    n = int(round(duration / period)) + 1
    d = model.delay
    kc, step_u = gain * model.volts_per_degree, model.voltage_step
    lo, hi = model.voltage_limits
    increment = model.motor_rate * period
    theta = float(initial_angle)
    if angle_noise < 0 or not math.isfinite(angle_noise):
        raise ValueError(f"angle_noise must be a finite number >= 0, got {angle_noise!r}")
    noise = np.zeros(n)
    if angle_noise:
        noise = (rng if rng is not None else np.random.default_rng(0)).normal(0.0, angle_noise, n)
    measured = np.empty(n)
    applied = np.zeros(n)
    for k in range(n):
        measured[k] = _quantise(theta + noise[k], model.angle_step)
        if k >= d:
            u = _quantise(kc * (reference - measured[k - d]), step_u)
            applied[k] = min(max(u, lo), hi)
        theta += increment * applied[k]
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
    duration = float(run.time[-1] - run.time[0])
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
