"""Quality checks of the identified numbers: is each one something the runs vouch for?

A wrong number with no warning is the worst outcome of an analysis.  Each
check below compares an identified quantity with what the data or the
bundled runs' model make plausible, and returns a sentence naming the
likely cause when it fails:

* :func:`check_units` -- the scale of one run's columns: angles that move by
  about the reference *in radians* while the units say degrees, voltages a
  thousand times too small or too large;
* :func:`check_failures` -- the voltage residual of the delay regression (an
  error: without it no K_c or d means anything);
* :func:`check_identification` -- the fit: the angle residual of each settled run (1 deg, a third of the
  5 % band), the relative standard errors, the agreement of the two K_m
  estimates, and each parameter against the prior (the bundled runs).

Nothing here raises; :func:`~derivations.lab.identification.identify`
issues the sentences as warnings, or raises with them when no number can be
vouched for.

Examples
--------
>>> from derivations.lab.runs import bundled_runs
>>> [check_units(run) for run in bundled_runs()]
[[], [], [], [], [], []]
"""

from __future__ import annotations

import math

import numpy as np

from ..metrics import step_metrics

__all__ = ["check_units", "check_failures", "check_identification", "RMS_BOUND", "PRIOR_FACTOR"]

#: Largest RMS angle error [deg] of a settled run's fit (a third of the 5 % band of 60 deg).
RMS_BOUND = 1.0
#: A parameter more than this factor away from the prior's is implausible.
PRIOR_FACTOR = 2.0
#: Largest relative standard error of K_c and K_m.
RELATIVE_ERROR = 0.1

_UNIT_HINT = {
    "angle": 'set "units": {{"angle": "{0}"}} in the sidecar, pass --units angle={0}, or '
    "write the header as angle[{0}]",
    "voltage": 'set "units": {{"voltage": "{0}"}} in the sidecar, pass --units voltage={0}, or '
    "write the header as voltage[{0}]",
}


def settled_runs(runs, band: float = 0.05):
    """The runs whose measured angle settles within ``band`` of the reference."""
    out = []
    for run in runs:
        m = step_metrics(run.time, run.angle, run.reference, band)
        if m.settled:
            out.append(run)
    return out


def _span(values: np.ndarray) -> float:
    return float(np.max(np.abs(values - values[0]))) if len(values) else 0.0


def check_units(run) -> list[str]:
    """Doubts about the units of one run's angle and voltage columns (empty if none)."""
    out = []
    units = getattr(run, "units", {}) or {}
    ref = abs(run.reference)
    span = _span(run.angle)
    if ref >= 5 and span > 0:
        in_rad = math.radians(ref)
        if units.get("angle", "deg") == "deg" and 0.3 * in_rad <= span <= 3 * in_rad:
            out.append(
                f"run {run.name}: the angles look like radians: they move by at most "
                f"{span:.3g}, while the step of {run.reference:g} deg is {in_rad:.3g} rad; "
                "if the file is in radians, " + _UNIT_HINT["angle"].format("rad")
            )
        elif units.get("angle") == "rad" and 0.3 * ref <= math.radians(span) <= 3 * ref:
            out.append(
                f"run {run.name}: the angles look like degrees read as radians: they move by "
                f"{span:.4g} deg, about {math.degrees(1):.0f} times the step of "
                f"{run.reference:g} deg; if the file is in degrees, "
                + _UNIT_HINT["angle"].format("deg")
            )
    top = float(np.max(np.abs(run.voltage))) if len(run.voltage) else 0.0
    moved = span > 0.1 * ref
    if units.get("voltage", "V") == "mV" and 0 < top < 0.05 and moved:
        out.append(
            f"run {run.name}: the voltages look 1000 times too small: the largest is {top:.3g} V "
            f"({top * 1e3:.3g} in the file, read as mV) for a motor that turned {span:.3g} deg; "
            "if the file is in volts, " + _UNIT_HINT["voltage"].format("V")
        )
    elif units.get("voltage", "V") == "V" and top > 100:
        out.append(
            f"run {run.name}: the voltages look like millivolts: the largest is {top:.4g} V; "
            "if the file is in mV, " + _UNIT_HINT["voltage"].format("mV")
        )
    return out


def _factor(value: float, reference: float) -> float:
    if not (value > 0 and reference > 0):
        return math.inf
    return max(value / reference, reference / value)


def _scale_cause(ratio: float) -> str:
    """A likely cause of a parameter off by ``ratio`` (value / prior)."""
    for factor, cause in (
        (180 / math.pi, "angles in radians read as degrees"),
        (1000.0, "voltages in V read as mV, or the reverse"),
    ):
        for r, direction in ((ratio, ""), (1 / ratio, "")):
            if abs(math.log(r / factor)) < math.log(1.3):
                return f"a factor of about {factor:.3g}: {cause}{direction}?"
    return "is the gain g (metadata 'gain') the one that was set, and are the units right?"


def check_failures(ident, runs) -> list[str]:
    """What makes the identified numbers worthless (an error, not a warning).

    The logged voltage must follow ``g K_c e(k - d)`` for the identified
    delay to within five voltage steps (or 5 % of the largest voltage):
    otherwise neither d nor K_c means anything.
    """
    model = ident.model
    if model.delay not in ident.delay_rms:
        return []
    top = max(float(np.max(np.abs(r.voltage))) for r in runs)
    best = ident.delay_rms[model.delay]
    if best > max(5 * model.voltage_step, 0.05 * top):
        return [
            f"the logged voltage does not follow g·K_c·(reference - angle) for any delay "
            f"d = 0..{max(ident.delay_rms)} (best RMS residual {best:.3g} V at d = "
            f"{model.delay}, voltages up to {top:.3g} V): the gain, the reference or the "
            "units of the angle may be wrong, so no K_c or d can be given"
        ]
    return []


def check_identification(ident, runs, prior=None) -> list[str]:
    """The failed checks of an :class:`~derivations.lab.identification.Identification`."""
    out = []
    est = ident.estimates
    model = ident.model
    # the delay regression: a clear winner (with a prior, check_failures and
    # the comparison with the prior's delay cover it)
    if ident.delay_rms and not est["delay"].method.startswith("prior") and prior is None:
        best = ident.delay_rms[model.delay]
        others = [v for d, v in ident.delay_rms.items() if d != model.delay]
        if others and min(others) < 3 * best:
            out.append(
                f"the computation delay d = {model.delay} is not clear-cut: the residual at "
                f"another delay is less than three times as large ({min(others):.3g} V against "
                f"{best:.3g} V)"
            )
    # the fit of each settled run
    for run in settled_runs(runs):
        rms = ident.rms.get(run.name, 0.0)
        if rms > RMS_BOUND:
            out.append(
                f"the model does not reproduce run {run.name}: RMS angle error {rms:.3g} deg, "
                f"more than {RMS_BOUND:g} deg (check its gain, period and units)"
            )
    for key, what in (("volts_per_degree", "K_c"), ("motor_rate", "K_m")):
        e = est[key]
        if e.method.startswith("prior"):
            continue
        if not math.isfinite(e.stderr) or e.stderr > RELATIVE_ERROR * abs(e.value):
            out.append(
                f"{what} = {e.value:.4g} is poorly determined (± {e.stderr:.2g}, more than "
                f"{RELATIVE_ERROR:.0%}): these runs hardly constrain it"
            )
    one_step, km = est.get("motor_rate_one_step"), est["motor_rate"]
    if one_step is not None and not km.method.startswith("prior"):
        spread = 3 * math.hypot(one_step.stderr, km.stderr)
        if abs(one_step.value - km.value) > max(spread, 0.05 * km.value):
            out.append(
                f"the two estimates of K_m disagree: {km.value:.4g} (output error) against "
                f"{one_step.value:.4g} (one step); the model may not describe these runs"
            )
    if prior is not None:
        out += _against_prior(ident, prior)
    return out


def _against_prior(ident, prior) -> list[str]:
    out = []
    est, model = ident.estimates, ident.model
    if not est["delay"].method.startswith("prior") and model.delay != prior.model.delay:
        out.append(
            f"the computation delay d = {model.delay} differs from the bundled runs' "
            f"d = {prior.model.delay} (is the period T the one that was set?)"
        )
    for key, what, unit in (
        ("volts_per_degree", "K_c", "V/deg"),
        ("motor_rate", "K_m", "deg/(s V)"),
    ):
        e = est[key]
        if e.method.startswith("prior"):
            continue
        p = prior.estimates[key].value
        factor = _factor(e.value, p)
        if factor > PRIOR_FACTOR:
            out.append(
                f"{what} = {e.value:.4g} {unit} is {factor:.3g} times "
                f"{'larger' if e.value > p else 'smaller'} than the bundled runs' {p:.4g}: "
                + _scale_cause(e.value / p if e.value > 0 else math.inf)
            )
    return out
