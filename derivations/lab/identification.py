"""Identify the hardware loop of :mod:`derivations.lab.servo_model` from measured runs.

Each parameter is read off the logged samples by least squares or by a
direct test, and each comes with a standard error:

* **computation delay d** -- the logged voltage ``u(k)`` is regressed on
  ``g (r - θ(k - d))`` for d = 0, 1, 2, 3; the true delay gives the smallest
  residual (runs that log every sample);
* **controller scaling K_c** [V/deg] -- that regression's slope, over the
  samples that are not saturated;
* **voltage limits** -- the logged voltage where the demanded voltage is
  larger than what was applied (saturation);
* **voltage resolution** -- the smallest nonzero logged voltage step;
* **angle quantum q** [deg] -- the encoder step: every logged angle is a
  multiple of q up to the log's rounding to 0.01 deg;
* **motor constant K_m** [deg/(s V)] -- by *output-error* least squares: the
  full model is simulated for every run that settles and K_m minimises the
  squared angle error over all of them.  An independent one-step estimate,
  ``θ(k+1) - θ(k) = K_m T u(k)`` by linear least squares, cross-checks it.

Reference: L. Ljung, *System Identification: Theory for the User*, 2nd ed.,
ch. 7 (prediction-error and output-error methods) and 9 (covariance of
least-squares estimates).

Examples
--------
>>> from derivations.lab.runs import bundled_runs
>>> ident = identify(bundled_runs())
>>> ident.delay, round(1 / ident.model.volts_per_degree, 1)
(1, 36.0)
>>> ident.model.voltage_limits
(-5.0, 4.9)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..metrics import step_metrics
from .servo_model import ServoModel, simulate_run

__all__ = [
    "Estimate",
    "Identification",
    "identify",
    "delay_residuals",
    "controller_scaling",
    "voltage_limits",
    "voltage_resolution",
    "angle_quantum",
    "motor_rate_one_step",
    "motor_rate_output_error",
    "settled_runs",
    "rms_error",
]

#: Largest delay tried when identifying the computation delay.
MAX_DELAY = 3


@dataclass(frozen=True)
class Estimate:
    """An identified value with its standard error (1 sigma) and how it was found."""

    value: float
    stderr: float
    method: str
    samples: int = 0

    def __str__(self) -> str:
        if not math.isfinite(self.stderr) or self.stderr == 0:
            return f"{self.value:.6g}"
        digits = max(0, -math.floor(math.log10(self.stderr)) + 1)
        return f"{self.value:.{digits}f} ± {self.stderr:.{digits}f}"


@dataclass(frozen=True, eq=False)
class Identification:
    """The identified model, each parameter's estimate and the fit residuals."""

    model: ServoModel
    estimates: dict = field(repr=False)
    delay_rms: dict = field(repr=False)
    rms: dict = field(repr=False)

    @property
    def delay(self) -> int:
        return self.model.delay


def _every_sample(runs):
    return [r for r in runs if r.samples_per_log == 1]


def _need(runs, what):
    if not runs:
        raise ValueError(
            f"cannot identify {what}: no run logs every controller sample "
            "(log_interval == period); give such a run or a prior model"
        )
    return runs


def _regression(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Slope through the origin, its standard error, and the residual RMS."""
    sxx = float(x @ x)
    if sxx == 0:
        raise ValueError("no informative samples for the regression (all regressors are zero)")
    slope = float(x @ y) / sxx
    resid = y - slope * x
    dof = max(len(x) - 1, 1)
    s2 = float(resid @ resid) / dof
    return slope, math.sqrt(s2 / sxx), math.sqrt(float(resid @ resid) / len(x))


def _demand_pairs(runs, delay, keep):
    """(g (r - θ(k-d)), u(k)) over the samples that ``keep(run, u)`` accepts."""
    xs, ys = [], []
    for run in runs:
        e = run.reference - run.angle
        x = run.gain * e[: len(e) - delay]
        y = run.voltage[delay:]
        mask = keep(run, y)
        xs.append(x[mask])
        ys.append(y[mask])
    return np.concatenate(xs), np.concatenate(ys)


def _below_80_percent(runs):
    top = max(float(np.max(np.abs(r.voltage))) for r in runs)
    return lambda run, u: np.abs(u) < 0.8 * top


def delay_residuals(runs) -> dict:
    """RMS voltage residual [V] of ``u(k) ≈ K_c g (r - θ(k-d))`` for each d.

    >>> from derivations.lab.runs import bundled_runs
    >>> res = delay_residuals(bundled_runs())
    >>> min(res, key=res.get), res[1] < 0.02 < res[0]
    (1, True)
    """
    runs = _need(_every_sample(runs), "the computation delay")
    keep = _below_80_percent(runs)
    out = {}
    for d in range(MAX_DELAY + 1):
        x, y = _demand_pairs(runs, d, keep)
        out[d] = _regression(x, y)[2]
    return out


def controller_scaling(runs, delay: int, limits=None) -> Estimate:
    """K_c [V/deg]: slope of the logged voltage against ``g (r - θ(k-d))``.

    Saturated samples (those at ``limits``) are left out; without ``limits``
    only samples below 80 % of the largest logged voltage are used.
    """
    runs = _need(_every_sample(runs), "the controller scaling K_c")
    if limits is None:
        keep = _below_80_percent(runs)
    else:
        lo, hi = limits
        keep = lambda run, u: (u > lo) & (u < hi)  # noqa: E731
    x, y = _demand_pairs(runs, delay, keep)
    slope, se, _ = _regression(x, y)
    return Estimate(slope, se, "least squares of u(k) on g·e(k-d), unsaturated samples", len(x))


def voltage_limits(runs, delay: int, volts_per_degree: float, resolution: float = 0.01):
    """The saturation limits (u_min, u_max) [V], or infinities where not reached.

    A sample is saturated when the applied voltage has the demanded sign, is
    at least half the largest logged voltage, and the demanded
    ``K_c g e(k-d)`` exceeds it by more than two resolution steps; the limit
    is the most extreme applied value among those samples.  (The half-size
    rule keeps isolated logging glitches, such as table 4 at t = 19 s, from
    passing for saturation.)
    """
    runs = _need(_every_sample(runs), "the voltage limits")
    top = max(float(np.max(np.abs(r.voltage))) for r in runs)
    x, applied = _demand_pairs(runs, delay, lambda run, u: np.ones(len(u), dtype=bool))
    demand = volts_per_degree * x
    clipped = (
        (np.sign(applied) == np.sign(demand))
        & (np.abs(applied) >= 0.5 * top)
        & (np.abs(demand) > np.abs(applied) + 2 * resolution)
    )
    high, low = applied[clipped & (applied > 0)], applied[clipped & (applied < 0)]
    return (float(low.min()) if low.size else -math.inf), (
        float(high.max()) if high.size else math.inf
    )


def voltage_resolution(runs) -> float:
    """The smallest nonzero difference between logged voltages [V]."""
    values = np.unique(np.round(np.concatenate([r.voltage for r in runs]), 9))
    steps = np.diff(values)
    return float(np.round(steps[steps > 0].min(), 9))


def angle_quantum(runs, decimals: int = 2) -> Estimate:
    """The encoder step q [deg]: all angles are multiples of q, to the log's rounding.

    Every logged angle ``a`` satisfies ``|a - n q| <= h`` for some integer n,
    with ``h = 0.5·10^-decimals``.  The largest angle pins q to a narrow
    interval for each candidate n; the candidate consistent with every other
    angle is kept, and the estimate is the middle of its feasible interval
    (standard error: half its width over sqrt(3), a uniform distribution).

    >>> from derivations.lab.runs import bundled_runs
    >>> str(angle_quantum(bundled_runs()))
    '0.059988662 ± 0.000000024'
    """
    h = 0.5 * 10.0**-decimals
    angles = np.unique(np.abs(np.concatenate([r.angle for r in runs])))
    angles = angles[angles > h]
    if len(angles) < 3:
        raise ValueError(
            "cannot identify the angle quantum: fewer than three distinct nonzero angles"
        )
    smallest_step = float(np.diff(np.concatenate([[0.0], angles])).min())
    top = float(angles.max())
    lo_q, hi_q = max(smallest_step - 2 * h, h), smallest_step + 2 * h
    feasible = []
    for n in range(max(int(top / hi_q), 1), int(top / lo_q) + 2):
        interval = _common_step_interval(angles, h, (top - h) / n, (top + h) / n)
        if interval is not None:
            feasible.append(interval)
    if not feasible:
        raise ValueError("cannot identify the angle quantum: the angles fit no common step")
    # sub-multiples of q fit too; the encoder step is the largest that fits
    q_lo, q_hi = max(feasible)
    q, half = (q_lo + q_hi) / 2, (q_hi - q_lo) / 2
    return Estimate(
        float(q),
        float(half) / math.sqrt(3),
        f"common step of all angles within ±{h:g} deg rounding",
        len(angles),
    )


def _common_step_interval(angles, h, q_lo, q_hi):
    """Shrink [q_lo, q_hi] so every angle is within h of a multiple; None if empty."""
    for a in angles[::-1]:
        m = round(a / ((q_lo + q_hi) / 2))
        if m == 0:
            return None
        q_lo, q_hi = max(q_lo, (a - h) / m), min(q_hi, (a + h) / m)
        if q_lo > q_hi:
            return None
    return q_lo, q_hi


def motor_rate_one_step(runs) -> tuple[Estimate, dict]:
    """K_m by linear least squares on ``θ(k+1) - θ(k) = K_m T u(k)``; also per run."""
    runs = _need(_every_sample(runs), "K_m from one-step increments")
    per_run = {}
    xs, ys = [], []
    for run in runs:
        x, y = run.period * run.voltage[:-1], np.diff(run.angle)
        xs.append(x)
        ys.append(y)
        slope, se, _ = _regression(x, y)
        per_run[run.name] = Estimate(slope, se, "one-step least squares", len(x))
    slope, se, _ = _regression(np.concatenate(xs), np.concatenate(ys))
    return Estimate(
        slope, se, "one-step least squares θ(k+1)-θ(k) = K_m T u(k)", sum(len(x) for x in xs)
    ), per_run


def settled_runs(runs, band: float = 0.05):
    """The runs whose measured angle settles within ``band`` of the reference."""
    out = []
    for run in runs:
        m = step_metrics(run.time, run.angle, run.reference, band)
        if m.settled:
            out.append(run)
    return out


def rms_error(model: ServoModel, run) -> float:
    """RMS [deg] of simulated minus measured angle over the logged samples."""
    sim = simulate_run(model, run)
    return float(np.sqrt(np.mean((sim.angle - run.angle) ** 2)))


def motor_rate_output_error(
    runs, model: ServoModel, bounds=(1.0, 1000.0), start: float | None = None
) -> Estimate:
    """K_m minimising the summed squared angle error of the simulated runs.

    The standard error follows from the residual variance and the
    sensitivity of the simulated angles to K_m (Gauss-Newton covariance).
    """
    if not runs:
        raise ValueError("cannot fit K_m: no settled run to fit")
    from scipy.optimize import minimize_scalar  # noqa: PLC0415  (scipy only when fitting)

    def residuals(km):
        m = replace(model, motor_rate=km)
        return np.concatenate([simulate_run(m, r).angle - r.angle for r in runs])

    def cost(km):
        res = residuals(km)
        return float(res @ res)

    # a coarse scan (within 10 % of ``start`` if given) brackets the minimum;
    # Brent's method then refines it
    grid = np.geomspace(*bounds, 61) if start is None else np.linspace(0.9 * start, 1.1 * start, 11)
    costs = [cost(k) for k in grid]
    i = int(np.argmin(costs))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    km = float(
        minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": 1e-6 * hi}).x
    )
    res = residuals(km)
    lin = replace(model, motor_rate=km).linear()
    dk = 1e-4 * km
    jac = np.concatenate(
        [
            (
                simulate_run(replace(lin, motor_rate=km + dk), r).angle
                - simulate_run(replace(lin, motor_rate=km - dk), r).angle
            )
            / (2 * dk)
            for r in runs
        ]
    )
    s2 = float(res @ res) / max(len(res) - 1, 1)
    se = math.sqrt(s2 / float(jac @ jac))
    return Estimate(km, se, "output-error least squares over the settled runs", len(res))


def _with_run_scatter(pooled: Estimate, per_run: list) -> Estimate:
    """The pooled estimate with an uncertainty that includes run-to-run scatter.

    The pooled standard error assumes white residuals and one true value;
    the runs disagree systematically by more than that, so the reported
    error is the larger of it and the standard deviation of the per-run
    estimates (the spread a single K_m must cover).
    """
    if len(per_run) < 2:
        return pooled
    between = float(np.std(per_run, ddof=1))
    return Estimate(
        pooled.value,
        max(pooled.stderr, between),
        pooled.method + f"; ± the standard deviation of {len(per_run)} per-run fits",
        pooled.samples,
    )


def identify(runs, prior: Identification | None = None) -> Identification:
    """Identify the hardware loop from runs; see :mod:`derivations.lab.identification`.

    Parameters
    ----------
    runs : list of :class:`~derivations.lab.runs.Run`
    prior : Identification, optional
        Used for any parameter these runs cannot determine (e.g. a single
        run logged every 0.1 s at T = 0.02 s shows no delay); such estimates
        are marked "prior".

    Returns
    -------
    Identification
        ``model`` (a :class:`ServoModel`), ``estimates`` (name ->
        :class:`Estimate`), ``delay_rms`` (d -> RMS [V]) and ``rms``
        (run name -> RMS angle error [deg] of the identified model).
    """
    runs = list(runs)
    if not runs:
        raise ValueError("identify() needs at least one run")
    est: dict = {}

    def from_prior(name, why):
        if prior is None:
            raise why
        p = prior.estimates[name]
        return Estimate(p.value, p.stderr, f"prior ({why})", p.samples)

    try:
        delay_rms = delay_residuals(runs)
        delay = min(delay_rms, key=delay_rms.get)
        kc0 = controller_scaling(runs, delay)
        resolution = voltage_resolution(runs)
        limits = voltage_limits(runs, delay, kc0.value, resolution)
        kc = controller_scaling(runs, delay, limits)
        est["delay"] = Estimate(delay, 0.0, "smallest residual of u(k) on g·e(k-d)", kc.samples)
        est["volts_per_degree"] = kc
    except ValueError as exc:
        delay_rms = prior.delay_rms if prior is not None else {}
        est["delay"] = from_prior("delay", exc)
        est["volts_per_degree"] = from_prior("volts_per_degree", exc)
        delay = int(est["delay"].value)
        resolution = voltage_resolution(runs)
        limits = (-math.inf, math.inf)
    measured = "applied voltage where the demand was clipped"
    methods = [measured if math.isfinite(v) else "not reached in these runs" for v in limits]
    if prior is not None:
        p_lo, p_hi = prior.model.voltage_limits
        if not math.isfinite(limits[0]):
            limits, methods[0] = (
                (p_lo, limits[1]),
                "prior (no clipped negative voltage in these runs)",
            )
        if not math.isfinite(limits[1]):
            limits, methods[1] = (
                (limits[0], p_hi),
                "prior (no clipped positive voltage in these runs)",
            )
    est["u_min"] = Estimate(limits[0], 0.0, methods[0])
    est["u_max"] = Estimate(limits[1], 0.0, methods[1])
    est["voltage_step"] = Estimate(resolution, 0.0, "smallest logged voltage step")
    try:
        est["angle_step"] = angle_quantum(runs)
    except ValueError as exc:
        est["angle_step"] = from_prior("angle_step", exc)
    try:
        est["motor_rate_one_step"], per_run = motor_rate_one_step(runs)
        for name, e in per_run.items():
            est[f"motor_rate_one_step[{name}]"] = e
    except ValueError:
        pass
    base = ServoModel(
        volts_per_degree=est["volts_per_degree"].value,
        motor_rate=est.get("motor_rate_one_step", Estimate(60.0, 0, "")).value,
        delay=delay,
        voltage_limits=limits,
        voltage_step=resolution,
        angle_step=est["angle_step"].value,
    )
    fit_runs = settled_runs(runs)
    try:
        pooled = motor_rate_output_error(fit_runs, base)
        per_run = [motor_rate_output_error([r], base, start=pooled.value) for r in fit_runs]
        for run, e in zip(fit_runs, per_run):
            est[f"motor_rate[{run.name}]"] = e
        est["motor_rate"] = _with_run_scatter(pooled, [e.value for e in per_run])
    except ValueError as exc:
        est["motor_rate"] = from_prior("motor_rate", exc)
    model = replace(base, motor_rate=est["motor_rate"].value)
    rms = {run.name: rms_error(model, run) for run in runs}
    return Identification(model=model, estimates=est, delay_rms=delay_rms, rms=rms)
