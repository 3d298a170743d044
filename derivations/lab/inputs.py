"""The hardware loop under other inputs than a step: a ramp reference, a load torque.

:func:`~derivations.lab.servo_model.simulate` drives the identified model
with a constant reference.  :func:`simulate_inputs` is the same recursion
with a reference *sequence* ``r(k)`` (a ramp ``r(k) = omega k T`` for the
ramp error) and a load ``w(k)``, a disturbance at the motor expressed as
the voltage that would turn the motor as the load does (a load torque
``tau_L`` on a motor with torque constant ``k_t`` and armature resistance
``R_a`` is ``w = -R_a tau_L / k_t``; the runs do not give ``k_t`` or
``R_a``, so the load is stated in volts).  It acts on the motor directly,
after the amplifier's saturation:

    ``u(k) = sat(round(g K_c (r(k - d) - theta_m(k - d))))``,
    ``theta(k + 1) = theta(k) + K_m T (u(k) + w(k))``.

:func:`constant_voltage_segments` finds the stretches of a measured run
where the applied voltage stays at one nonzero value -- where the motor of
the ``K_m/s`` model turns at constant speed -- and the speed the angle
shows there.

Examples
--------
>>> from derivations.lab.servo_model import ServoModel
>>> model = ServoModel(volts_per_degree=1 / 36, motor_rate=36.0)     # K_c K_m = 1/s
>>> sim = simulate_inputs(model, 1.0, 0.5, [0.0, 0.5, 1.0, 1.5, 2.0, 2.5])  # ramp 1 deg/s
>>> sim.angle.tolist()                   # the ideal loop gT = 1/2 on the sampled ramp
[0.0, 0.0, 0.0, 0.25, 0.75, 1.375]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidArgumentError, InvalidTypeError
from .servo_model import MAX_SIMULATION_STEPS, ServoModel, SimulatedRun, _real, _rounder

__all__ = ["simulate_inputs", "constant_voltage_segments", "VoltageSegment"]


def _sequence(values, name: str, n: int | None = None) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidTypeError(f"{name} must be a sequence of real numbers") from exc
    if array.ndim != 1 or len(array) == 0:
        raise InvalidArgumentError(f"{name} must be a non-empty one-dimensional sequence")
    if len(array) > MAX_SIMULATION_STEPS:
        raise InvalidArgumentError(
            f"{name} has {len(array)} samples; at most {MAX_SIMULATION_STEPS:.0e} are simulated"
        )
    if n is not None and len(array) != n:
        raise InvalidArgumentError(f"{name} has {len(array)} samples, the reference {n}")
    if not np.all(np.isfinite(array)):
        raise InvalidArgumentError(f"{name} must hold finite numbers only")
    return array


def simulate_inputs(
    model: ServoModel, gain: float, period: float, reference, load=None
) -> SimulatedRun:
    """Simulate the hardware loop for a reference sequence and an optional load.

    Parameters
    ----------
    model : ServoModel
        The identified model (``identify(runs).model``) or ``model.linear()``.
    gain : float
        The report's gain g.
    period : float
        The sampling period T [s].
    reference : sequence of float
        ``r(k)`` [deg], one value per sample ``k = 0 .. n-1``.
    load : sequence of float, optional
        ``w(k)`` [V]: the load as an equivalent voltage added at the motor
        over ``[kT, (k+1)T)`` (negative: a torque opposing positive motion).

    Returns
    -------
    SimulatedRun
        ``time = kT``, the applied voltage ``u(k)`` (without the load) and
        the measured angle ``theta_m(k)``.

    Raises
    ------
    InvalidTypeError, InvalidArgumentError
        For a wrong model, non-finite numbers or sequences of unequal length.

    See Also
    --------
    derivations.lab.servo_model.simulate : A step reference, without load.
    derivations.steady_state_error, derivations.disturbance_offset : The
        linear loop's steady ramp error and load offset, exactly.

    Notes
    -----
    The linear part is the report's loop (Ogata, *Discrete-Time Control
    Systems*, 2nd ed., §4-4 for the ramp error); the nonlinearities are
    those of :mod:`derivations.lab.servo_model`.

    Examples
    --------
    >>> from derivations.lab.servo_model import ServoModel
    >>> m = ServoModel(volts_per_degree=1 / 36, motor_rate=36.0)
    >>> sim = simulate_inputs(m, 2.0, 0.1, [0.0] * 60, load=[-0.1] * 60)
    >>> round(float(sim.angle[-1]), 6), round(-0.1 / (2.0 / 36), 6)   # offset w/(g K_c)
    (-1.8, -1.8)
    """
    if not isinstance(model, ServoModel):
        raise InvalidTypeError(f"model must be a ServoModel, got {type(model).__name__}")
    gain = _real(gain, "gain")
    period = _real(period, "period", positive=True)
    r = _sequence(reference, "reference")
    n = len(r)
    w = np.zeros(n) if load is None else _sequence(load, "load", n)
    d = model.delay
    kc = gain * model.volts_per_degree
    lo, hi = model.voltage_limits
    increment = model.motor_rate * period
    q_angle = _rounder(model.angle_step) if model.angle_step else None
    q_volt = _rounder(model.voltage_step) if model.voltage_step else None
    measured = np.zeros(n)
    applied = np.zeros(n)
    theta = 0.0
    for k in range(n):
        measured[k] = q_angle(theta) if q_angle is not None else theta
        u = 0.0
        if k >= d:
            u = kc * (r[k - d] - measured[k - d])
            if q_volt is not None:
                u = q_volt(u)
            u = min(max(u, lo), hi)
        applied[k] = u
        theta = theta + increment * (u + w[k])
        if not math.isfinite(theta):
            raise InvalidArgumentError("the simulated angle overflowed: the inputs are too large")
    return SimulatedRun(
        time=np.round(np.arange(n) * period, 12),
        voltage=applied,
        angle=measured,
        model=model,
        gain=gain,
        period=period,
    )


@dataclass(frozen=True)
class VoltageSegment:
    """A stretch of logged rows with one nonzero applied voltage.

    ``start`` and ``rows``: the first row's index and how many rows; ``voltage``
    [V]; ``speed`` [deg/s]: the angle's change from the first row to the row
    after the last, over that time (``nan`` when the run ends inside the
    stretch).
    """

    start: int
    rows: int
    voltage: float
    speed: float


def constant_voltage_segments(run, min_rows: int = 2) -> list[VoltageSegment]:
    """The stretches of ``run`` where the logged voltage keeps one nonzero value.

    In the ``K_m/s`` model of the motor a constant voltage is a constant
    speed, so these are the run's constant-speed segments.  Only logged rows
    are seen: for a run logged every n-th sample the voltage between two
    rows is not known.

    Parameters
    ----------
    run : Run or SimulatedRun
        Anything with ``time``, ``voltage`` and ``angle`` arrays.
    min_rows : int
        The shortest stretch reported.

    Returns
    -------
    list of VoltageSegment
        Longest first (then in time order).

    Examples
    --------
    >>> from derivations.lab.runs import bundled_runs
    >>> seg = constant_voltage_segments(bundled_runs()[1])[0]     # table 3, g = 1, T = 0.1 s
    >>> seg.rows, seg.voltage                                     # the creep at the end
    (7, 0.01)
    """
    if isinstance(min_rows, bool) or not isinstance(min_rows, int) or min_rows < 1:
        raise InvalidArgumentError(f"min_rows must be a positive integer, got {min_rows!r}")
    t = np.asarray(run.time, dtype=float)
    v = np.asarray(run.voltage, dtype=float)
    a = np.asarray(run.angle, dtype=float)
    out = []
    i = 0
    while i < len(v):
        j = i
        while j + 1 < len(v) and v[j + 1] == v[i]:
            j += 1
        if v[i] != 0 and j - i + 1 >= min_rows:
            speed = (a[j + 1] - a[i]) / (t[j + 1] - t[i]) if j + 1 < len(v) else math.nan
            out.append(VoltageSegment(i, j - i + 1, float(v[i]), float(speed)))
        i = j + 1
    return sorted(out, key=lambda s: (-s.rows, s.start))
