"""Each measured run against two predictions: the report's theory and the identified loop gain.

For a run at gain g and period T, the report's theory is the ideal loop
``θ(k+1) = θ(k) + x (r − θ(k−d))`` with ``x = gT``; the hardware's linear
small-signal loop is the same with ``x = g K_c K_m T`` (the identified loop
gain, :meth:`~derivations.lab.servo_model.ServoModel.loop_gain`).  Both are
sampled at the run's logged times and measured with the same
:func:`~derivations.metrics.step_metrics` as the data, so the three columns
compare like with like.  (The full model with saturation and quantisation is
Table 8's "model" column, :mod:`derivations.lab.table8`.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidArgumentError, InvalidTypeError
from ..metrics import StepMetrics, step_metrics
from ..servo_loop.ideal_loop import ideal_step

__all__ = ["Prediction", "compare_with_theory", "spread_of_per_run_estimates"]


@dataclass(frozen=True)
class Prediction:
    """Step metrics of one run: the report's theory, the identified loop gain, the data."""

    label: str
    theory: StepMetrics  # x = gT
    identified: StepMetrics  # x = g K_c K_m T
    measured: StepMetrics
    x_theory: float
    x_identified: float


def _ideal_on_log(run, x: float, delay: int) -> np.ndarray:
    """The ideal loop's angle at the run's logged times (a sample-and-hold of θ(k))."""
    n = int(math.ceil(run.time[-1] / run.period)) + 1
    theta = ideal_step(x, n, delay=delay, r=run.reference)
    k = np.floor(np.asarray(run.time) / run.period + 1e-9).astype(int)
    return theta[k]


def compare_with_theory(runs, model, band: float = 0.05) -> list[Prediction]:
    """Rise time, settling time and overshoot of each run: two predictions and the data.

    Examples
    --------
    >>> from derivations import bundled_runs, identify
    >>> runs = bundled_runs(); model = identify(runs).model
    >>> p = compare_with_theory(runs, model)[1]          # table 3: g = 1, T = 0.1 s
    >>> round(p.x_theory, 3), round(p.x_identified, 3)
    (0.1, 0.166)
    >>> p.theory.settling_time, p.identified.settling_time, p.measured.settling_time
    (2.7, 1.4, 1.5)
    """
    from .runs import Run  # noqa: PLC0415
    from .servo_model import ServoModel  # noqa: PLC0415

    if not isinstance(model, ServoModel):
        raise InvalidTypeError(
            f"model must be a ServoModel (identify(runs).model), got {type(model).__name__}"
        )
    if isinstance(runs, (str, bytes)) or not hasattr(runs, "__iter__"):
        raise InvalidTypeError(f"runs must be a list of Run objects, got {type(runs).__name__}")
    runs = list(runs)
    bad = [i for i, r in enumerate(runs) if not isinstance(r, Run)]
    if bad:
        raise InvalidTypeError(
            f"runs[{bad[0]}] must be a Run (load_run or bundled_runs), got {type(runs[bad[0]]).__name__}"
        )
    out = []
    for run in runs:
        x_theory = run.gain * run.period
        x_identified = model.loop_gain(run.gain) * run.period
        theory = _ideal_on_log(run, x_theory, delay=1)
        identified = _ideal_on_log(run, x_identified, delay=model.delay)
        out.append(
            Prediction(
                label=run.label,
                theory=step_metrics(run.time, theory, run.reference, band),
                identified=step_metrics(run.time, identified, run.reference, band),
                measured=step_metrics(run.time, run.angle, run.reference, band),
                x_theory=x_theory,
                x_identified=x_identified,
            )
        )
    return out


def spread_of_per_run_estimates(estimates: dict, name: str) -> dict:
    """The per-run estimates ``name[run]``: values, their standard errors and the spread.

    Returns ``values`` (run name -> value), ``stderrs``, ``spread`` (the
    sample standard deviation of the values) and ``ratio`` = spread / median
    per-run standard error: far above 1 means the runs differ by more than
    each fit's noise explains.

    >>> from derivations import bundled_runs, identify
    >>> s = spread_of_per_run_estimates(identify(bundled_runs()).estimates, "motor_rate")
    >>> len(s["values"]), s["ratio"] > 10
    (5, True)
    """
    if not isinstance(estimates, dict):
        raise InvalidTypeError(
            f"estimates must be the dict Identification.estimates, got {type(estimates).__name__}"
        )
    prefix = f"{name}["
    per_run = {k[len(prefix) : -1]: e for k, e in estimates.items() if k.startswith(prefix)}
    if len(per_run) < 2:
        raise InvalidArgumentError(
            f"need at least two per-run estimates of {name}, got {len(per_run)}"
        )
    values = {k: e.value for k, e in per_run.items()}
    stderrs = {k: e.stderr for k, e in per_run.items()}
    spread = float(np.std(list(values.values()), ddof=1))
    typical = float(np.median(list(stderrs.values())))
    return {
        "values": values,
        "stderrs": stderrs,
        "spread": spread,
        "ratio": spread / typical if typical > 0 else math.inf,
    }
