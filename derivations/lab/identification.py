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
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import (
    IdentificationError,
    InvalidArgumentError,
    InvalidTypeError,
    QualityWarning,
)
from ..metrics import step_metrics
from .quality import check_failures, check_identification, check_units, settled_runs
from .runs import Run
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
    "IdentificationError",
    "QualityWarning",
]

#: Largest delay tried when identifying the computation delay.
MAX_DELAY = 3
#: Search range of the output-error fit of K_m [deg/(s V)].
MOTOR_RATE_BOUNDS = (1.0, 1000.0)
#: Runs longer than this many rows are fitted on their first rows (see :func:`fit_window`).
FIT_ROWS = 5000
#: Fewest rows of a long run's fit window.
FIT_MIN_ROWS = 1000
#: Most controller samples of one run's fit window.
FIT_STEPS = 1_000_000
#: Most candidate encoder steps tried by :func:`angle_quantum`.
MAX_QUANTUM_CANDIDATES = 100_000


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
        digits = min(max(0, -math.floor(math.log10(self.stderr)) + 1), 12)
        return f"{self.value:.{digits}f} ± {self.stderr:.{digits}f}"


@dataclass(frozen=True, eq=False)
class Identification:
    """The identified model, each parameter's estimate and the fit residuals.

    ``warnings`` are the failed quality checks; ``windows`` maps a long run's
    name to the number of its first rows that were identified on
    (:func:`fit_window`).
    """

    model: ServoModel
    estimates: dict = field(repr=False)
    delay_rms: dict = field(repr=False)
    rms: dict = field(repr=False)
    warnings: tuple = field(default=(), repr=False)
    windows: dict = field(default_factory=dict, repr=False)

    @property
    def delay(self) -> int:
        return self.model.delay


def _every_sample(runs):
    return [r for r in runs if r.samples_per_log == 1]


def _need(runs, what):
    if not runs:
        raise InvalidArgumentError(
            f"cannot identify {what}: no run logs every controller sample "
            "(log_interval == period); give such a run or a prior model"
        )
    return runs


def _regression(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Slope through the origin, its standard error, and the residual RMS."""
    sxx = float(x @ x)
    if sxx == 0 or len(x) == 0:
        raise InvalidArgumentError(
            "no informative samples for the regression (every regressor is zero, or no "
            "sample is left)"
        )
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
    if top == 0:
        raise InvalidArgumentError("the logged voltage is 0 throughout: the controller never acted")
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
    if not np.any(steps > 0):
        why = (
            "(all-zero data? the controller never acted)"
            if values[0] == 0
            else "(a constant voltage: the controller never responded to the angle)"
        )
        raise InvalidArgumentError(
            f"cannot identify the voltage resolution: the logged voltage of "
            f"{', '.join(r.name for r in runs)} is {values[0]:g} V throughout {why}"
        )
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
        raise InvalidArgumentError(
            "cannot identify the angle quantum: fewer than three distinct nonzero angles"
        )
    smallest_step = float(np.diff(np.concatenate([[0.0], angles])).min())
    top = float(angles.max())
    lo_q, hi_q = max(smallest_step - 2 * h, h), smallest_step + 2 * h
    candidates = range(max(int(top / hi_q), 1), int(top / lo_q) + 2)
    if len(candidates) > MAX_QUANTUM_CANDIDATES:
        raise InvalidArgumentError(
            f"cannot identify the angle quantum: the angles span {top:g} deg in steps as "
            f"small as {smallest_step:g} deg ({len(candidates)} candidate steps)"
        )
    feasible = []
    for n in candidates:
        interval = _common_step_interval(angles, h, (top - h) / n, (top + h) / n)
        if interval is not None:
            feasible.append(interval)
    if not feasible:
        raise InvalidArgumentError(
            "cannot identify the angle quantum: the angles fit no common step"
        )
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


def rms_error(model: ServoModel, run) -> float:
    """RMS [deg] of simulated minus measured angle over the logged samples."""
    sim = simulate_run(model, run)
    return float(np.sqrt(np.mean((sim.angle - run.angle) ** 2)))


def fit_window(run, rows: int = FIT_ROWS, steps: int = FIT_STEPS):
    """The run itself, or for a long run its first rows: the step and its settling.

    A run of more than ``rows`` logged rows is identified on its first
    ``max(FIT_MIN_ROWS, 4 s)`` rows, where ``s`` is the row at which it
    settles within 5 % (the bundled runs span about four times their
    settling), or on its first ``rows`` rows if it does not settle; and on
    at most ``steps`` controller samples.  After the settling the angle
    rests: a long tail adds nothing to the step but its weight, which would
    bias the regressions towards the plateau (where the voltage rounds to
    0) and cost one simulated sample per row in every K_m trial.  A short
    run is returned unchanged.
    """
    n = len(run.time)
    if n <= rows:
        return run
    m = step_metrics(run.time, run.angle, run.reference, 0.05)
    keep = rows
    if m.settled:
        settle = int(np.searchsorted(run.time, m.settling_time))
        keep = max(FIT_MIN_ROWS, 4 * settle + 1)
    keep = min(keep, n, max(steps // run.samples_per_log, 2))
    if keep >= n:
        return run
    return replace(
        run,
        time=run.time[:keep],
        voltage=run.voltage[:keep],
        angle=run.angle[:keep],
        target=run.target[:keep],
    )


def motor_rate_output_error(
    runs, model: ServoModel, bounds=MOTOR_RATE_BOUNDS, start: float | None = None
) -> Estimate:
    """K_m minimising the summed squared angle error of the simulated runs.

    The standard error follows from the residual variance and the
    sensitivity of the simulated angles to K_m (Gauss-Newton covariance).
    Long runs are fitted on their :func:`fit_window`.

    Raises
    ------
    IdentificationError
        When the best K_m lies at an edge of ``bounds``: no K_m in the range
        explains the angles, and the value would be the range, not the motor.
    """
    if not runs:
        raise InvalidArgumentError("cannot fit K_m: no settled run to fit")
    from scipy.optimize import minimize_scalar  # noqa: PLC0415  (scipy only when fitting)

    windows = [fit_window(r) for r in runs]

    def residuals(km):
        m = replace(model, motor_rate=km)
        return np.concatenate([simulate_run(m, r).angle - r.angle for r in windows])

    def cost(km):
        res = residuals(km)
        return float(res @ res)

    # a coarse scan (within 10 % of ``start`` if given) brackets the minimum;
    # Brent's method then refines it
    grid = np.geomspace(*bounds, 61) if start is None else np.linspace(0.9 * start, 1.1 * start, 11)  # type: ignore[call-overload]
    costs = [cost(k) for k in grid]
    i = int(np.argmin(costs))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    km = float(
        minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": 1e-6 * hi}).x
    )
    if start is None and (km < bounds[0] * 1.01 or km > bounds[1] / 1.01):
        names = ", ".join(r.name for r in runs)
        raise IdentificationError(
            f"K_m = {km:.4g} deg/(s V) is at the edge of the search range "
            f"{bounds[0]:g}..{bounds[1]:g}: no motor constant explains the angles of {names} "
            "(check the units of the voltage and the angle)"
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
            for r in windows
        ]
    )
    s2 = float(res @ res) / max(len(res) - 1, 1)
    sensitivity = float(jac @ jac)
    se = math.sqrt(s2 / sensitivity) if sensitivity > 0 else math.inf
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


def _check_runs(runs) -> list:
    if isinstance(runs, (str, bytes)) or not hasattr(runs, "__iter__"):
        raise InvalidTypeError(
            f"identify() needs a list of runs, got {type(runs).__name__}: {runs!r}"
        )
    runs = list(runs)
    if not runs:
        raise InvalidArgumentError("identify() needs at least one run")
    names: dict = {}
    prints: dict = {}  # fingerprint -> position: identical data under two names
    for i, run in enumerate(runs):
        if not isinstance(run, Run):
            raise InvalidTypeError(
                f"identify() needs Run objects (from load_run or bundled_runs), got "
                f"{type(run).__name__} {run!r} at position {i}"
            )
        if len(run.time) < 2:
            raise InvalidArgumentError(f"run {run.name!r} has fewer than two samples")
        if run.time[0] != 0:
            raise InvalidArgumentError(
                f"run {run.name!r}: its time starts at {float(run.time[0]):g} s, not at 0; the "
                "step is taken at t = 0 (subtract the first time, as the loader does)"
            )
        for j, other in enumerate(runs[:i]):
            if other is run or (
                run.path is not None and other.path is not None and _same_file(run.path, other.path)
            ):
                raise InvalidArgumentError(
                    f"run {run.name!r} is given twice (positions {j} and {i}); each run counts once"
                )
        if run.fingerprint in prints:
            j = prints[run.fingerprint]
            raise InvalidArgumentError(
                f"run {run.name!r} has the same samples as run {runs[j].name!r} (positions {j} "
                f"and {i}): one measurement under two names counts once"
            )
        prints[run.fingerprint] = i
        if run.name in names:
            raise InvalidArgumentError(
                f"two runs are named {run.name!r} (positions {names[run.name]} and {i}); "
                "give them distinct names (dataclasses.replace(run, name=...))"
            )
        names[run.name] = i
    return runs


def _same_file(a, b) -> bool:
    try:
        return a.samefile(b)
    except OSError:
        return a.resolve() == b.resolve()


def identify(runs, prior: Identification | None = None, *, progress=None) -> Identification:
    """Identify the hardware loop from runs; see :mod:`derivations.lab.identification`.

    Parameters
    ----------
    runs : list of :class:`~derivations.lab.runs.Run`
    prior : Identification, optional
        Used for any parameter these runs cannot determine (e.g. a single
        run logged every 0.1 s at T = 0.02 s shows no delay); such estimates
        are marked "prior".  Each estimate is also checked against it
        (:mod:`derivations.lab.quality`).
    progress : callable, optional
        Called with a short text as each stage starts (the command line
        prints it for long runs).

    Returns
    -------
    Identification
        ``model`` (a :class:`ServoModel`), ``estimates`` (name ->
        :class:`Estimate`), ``delay_rms`` (d -> RMS [V]), ``rms``
        (run name -> RMS angle error [deg] of the identified model) and
        ``warnings`` (the failed quality checks, each also issued as a
        :class:`QualityWarning`).

    Raises
    ------
    IdentificationError
        When no number can be vouched for (e.g. K_m at the edge of its search
        range; the message names the likely cause).
    TypeError, ValueError
        For what is not a list of distinct runs.
    """
    runs = _check_runs(runs)
    if prior is not None and not isinstance(prior, Identification):
        raise InvalidTypeError(f"prior must be an Identification, got {type(prior).__name__}")
    say = progress or (lambda text: None)
    unit_doubts = [w for run in runs for w in check_units(run)]
    windows = [fit_window(r) for r in runs]
    cut = {w.name: len(w.time) for w, r in zip(windows, runs) if w is not r}
    if cut:
        say(
            "long runs: identified on their first rows ("
            + ", ".join(f"{name}: {k}" for name, k in cut.items())
            + ")"
        )
    try:
        ident = _identify(windows, prior, say)
    except IdentificationError as exc:
        if unit_doubts:
            raise IdentificationError(f"{'; '.join(unit_doubts)} -- and so: {exc}") from None
        raise
    say("quality checks")
    fatal = check_failures(ident, runs)
    if fatal:
        raise IdentificationError(
            "; ".join(unit_doubts + [f"so {t}" if unit_doubts else t for t in fatal])
        )
    if cut:
        say("RMS error of the whole runs")
        ident = replace(ident, rms={run.name: rms_error(ident.model, run) for run in runs})
    failed = check_identification(ident, runs, prior)
    if unit_doubts and failed:
        # the fit confirms the doubt about the units: no number can be vouched for
        raise IdentificationError(f"{'; '.join(unit_doubts)} -- and so: {'; '.join(failed)}")
    found = unit_doubts + failed
    for text in found:
        warnings.warn(text, QualityWarning, stacklevel=2)
    return replace(ident, warnings=tuple(found), windows=cut)


def _identify(runs, prior, say) -> Identification:
    est: dict = {}

    def from_prior(name, why):
        if prior is None:
            raise why
        p = prior.estimates[name]
        return Estimate(p.value, p.stderr, f"prior ({why})", p.samples)

    say(f"delay and controller scaling ({sum(len(r.time) for r in runs)} rows)")
    resolution = voltage_resolution(runs)
    try:
        delay_rms = delay_residuals(runs)
        delay = min(delay_rms, key=delay_rms.get)  # type: ignore[arg-type]
        method = "smallest residual of u(k) on g·e(k-d)"
        runner_up = min((d for d in delay_rms if d != delay), key=delay_rms.get)  # type: ignore[arg-type]
        if prior is not None and delay_rms[runner_up] < 3 * delay_rms[delay]:
            # a smooth response fits several delays alike (u decays geometrically)
            method = (
                f"prior (these runs do not tell d apart: RMS {delay_rms[delay]:.3g} V at "
                f"d = {delay}, {delay_rms[runner_up]:.3g} V at d = {runner_up})"
            )
            delay = prior.model.delay
        kc0 = controller_scaling(runs, delay)
        limits = voltage_limits(runs, delay, kc0.value, resolution)
        kc = controller_scaling(runs, delay, limits)
        est["delay"] = Estimate(delay, 0.0, method, kc.samples)
        est["volts_per_degree"] = kc
    except IdentificationError:
        raise
    except ValueError as exc:
        delay_rms = prior.delay_rms if prior is not None else {}
        est["delay"] = from_prior("delay", exc)
        est["volts_per_degree"] = from_prior("volts_per_degree", exc)
        delay = int(est["delay"].value)
        limits = (-math.inf, math.inf)
    if not (math.isfinite(est["volts_per_degree"].value) and est["volts_per_degree"].value > 0):
        raise IdentificationError(
            f"the controller scaling K_c comes out as {est['volts_per_degree'].value:.3g} V/deg: "
            "the logged voltage does not follow g·(reference - angle) with a positive factor "
            "(check the sign and units of the gain, the voltage and the angle)"
        )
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
    if not limits[0] < 0 < limits[1]:
        raise IdentificationError(
            f"the saturation limits come out as {limits[0]:g}..{limits[1]:g} V, which do not "
            "contain 0 V (check the sign of the logged voltage)"
        )
    est["u_min"] = Estimate(limits[0], 0.0, methods[0])
    est["u_max"] = Estimate(limits[1], 0.0, methods[1])
    est["voltage_step"] = Estimate(resolution, 0.0, "smallest logged voltage step")
    say("angle quantum")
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
    one_step = est.get("motor_rate_one_step", Estimate(60.0, 0, "")).value
    base = ServoModel(
        volts_per_degree=est["volts_per_degree"].value,
        motor_rate=one_step if math.isfinite(one_step) and one_step > 0 else 60.0,
        delay=delay,
        voltage_limits=limits,
        voltage_step=resolution,
        angle_step=est["angle_step"].value,
    )
    fit_runs = settled_runs(runs)
    try:
        say(f"motor constant K_m: output-error fit over {len(fit_runs)} settled run(s)")
        pooled = motor_rate_output_error(fit_runs, base)
        if len(fit_runs) == 1:
            per_run = [pooled]  # type: ignore[assignment]
        else:
            per_run = []  # type: ignore[assignment]
            for r in fit_runs:
                say(f"K_m of {r.name}")
                per_run.append(motor_rate_output_error([r], base, start=pooled.value))  # type: ignore[attr-defined]
        for run, e in zip(fit_runs, per_run):
            est[f"motor_rate[{run.name}]"] = e
        est["motor_rate"] = _with_run_scatter(pooled, [e.value for e in per_run])
    except IdentificationError:
        raise
    except ValueError as exc:
        est["motor_rate"] = from_prior("motor_rate", exc)
    model = replace(base, motor_rate=est["motor_rate"].value)
    say("RMS error of each run")
    rms = {run.name: rms_error(model, run) for run in runs}
    return Identification(model=model, estimates=est, delay_rms=delay_rms, rms=rms)
