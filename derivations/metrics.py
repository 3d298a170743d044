"""Step-response metrics of sampled data: rise time, settling time, overshoot.

Definitions (``convention="servo-z"``, the default), for samples ``y[i]`` at
times ``t[i]``, start value ``y0 = y[0]`` and final value ``y_f`` (the
reference ``r`` unless ``final`` is given):

* **rise time** -- time of the first sample at or beyond 90 % of the step
  ``y0 + 0.9 (y_f - y0)`` minus that of the first sample at or beyond 10 %
  (samples only, no interpolation: the signal exists only at the samples);
* **settling time** -- time of the first sample from which every later sample
  stays within ``band * |y_f - y0|`` of ``y_f`` (inclusive).  If the last
  sample is outside the band the response *did not settle* (unstable, or the
  record is too short);
* **overshoot** -- ``max(0, (peak - y_f)/(y_f - y0)) * 100`` % with the peak
  taken in the step's direction; **peak time** its first sample;
* **steady-state error** -- ``r - y[-1]``, only if the response settled.

``convention="python-control"`` reproduces ``control.step_info`` on the same
arrays: levels relative to 0, ``y_f = y[-1]`` unless given, a sample is
outside the band when ``|y/y_f - 1| >= band`` (default 0.02), overshoot
relative to ``y_f``, peak of ``|y|``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from . import _checks
from .errors import InvalidArgumentError, InvalidTypeError

__all__ = [
    "StepMetrics",
    "step_metrics",
    "format_time",
    "DID_NOT_SETTLE",
    "DID_NOT_RISE",
    "Verdict",
]


class Verdict:
    """A metric that has no value, e.g. ``"did not settle"``.

    It prints and formats as its text (so it fits in tables) and compares
    equal to it, but it is not a number and not a ``str``: arithmetic,
    ``float()`` and numpy arrays refuse it with a ``TypeError`` instead of
    producing a number or a string array.

    >>> print(DID_NOT_SETTLE), f"{DID_NOT_SETTLE:>16}", DID_NOT_SETTLE == "did not settle"
    did not settle
    (None, '  did not settle', True)
    >>> DID_NOT_SETTLE * 2
    Traceback (most recent call last):
    ...
    derivations.errors.InvalidTypeError: 'did not settle' is a verdict, not a number: no arithmetic on it
    """

    __slots__ = ("text",)
    text: str

    def __init__(self, text: str) -> None:
        object.__setattr__(self, "text", str(text))

    def __setattr__(self, name, value):
        raise AttributeError("a Verdict is immutable")

    def __str__(self) -> str:
        return self.text

    __repr__ = __str__

    def __format__(self, spec: str) -> str:
        return format(self.text, spec)

    def __eq__(self, other) -> bool:
        if isinstance(other, Verdict):
            return self.text == other.text
        return isinstance(other, str) and other == self.text

    def __hash__(self) -> int:
        return hash(self.text)

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self

    def __reduce__(self):
        return (Verdict, (self.text,))

    def _refuse(self, *args, **kwargs):
        raise InvalidTypeError(f"{self.text!r} is a verdict, not a number: no arithmetic on it")

    __add__ = __radd__ = __sub__ = __rsub__ = __mul__ = __rmul__ = _refuse
    __truediv__ = __rtruediv__ = __floordiv__ = __rfloordiv__ = _refuse
    __mod__ = __rmod__ = __pow__ = __rpow__ = __neg__ = __pos__ = __abs__ = _refuse
    __lt__ = __le__ = __gt__ = __ge__ = __float__ = __int__ = __index__ = _refuse
    __complex__ = __round__ = __array__ = _refuse


#: The settling time of a response whose last sample is outside the band.
DID_NOT_SETTLE = Verdict("did not settle")
#: The rise time of a response that never reaches 90 % of the step.
DID_NOT_RISE = Verdict("did not reach 90 %")


@dataclass(frozen=True)
class StepMetrics:
    """Metrics of one step response; see :mod:`derivations.metrics` for definitions."""

    rise_time: float | Verdict
    settling_time: float | Verdict
    overshoot_percent: float
    peak: float
    peak_time: float
    steady_state_error: float | Verdict
    final_value: float
    band: float
    convention: str

    @property
    def settled(self) -> bool:
        return not isinstance(self.settling_time, Verdict)

    def as_dict(self) -> dict:
        return asdict(self)


def _validate(t, y, r, band):
    t = _checks.real_array(t, "t")
    y = _checks.real_array(y, "y")
    if t.ndim != 1 or y.ndim != 1 or len(t) != len(y):
        raise InvalidArgumentError(
            f"t and y must be 1-D arrays of equal length, got shapes {t.shape} and {y.shape}"
        )
    if len(t) < 2:
        raise InvalidArgumentError("need at least two samples")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise InvalidArgumentError("t and y must be finite (no nan or inf)")
    if np.any(np.diff(t) <= 0):
        i = int(np.nonzero(np.diff(t) <= 0)[0][0])
        raise InvalidArgumentError(
            f"t must be strictly increasing (t[{i}] = {t[i]}, t[{i + 1}] = {t[i + 1]})"
        )
    r = _checks.finite_real(r, "reference r")
    band = _checks.finite_real(band, "band")
    if not (0 < band < 1):
        raise InvalidArgumentError(
            f"band must be between 0 and 1 (a fraction, 0.05 = 5 %), got {band}"
        )
    return t, y, r, band


def _first_at_or_beyond(y, level, direction):
    hits = np.nonzero(direction * (y - level) >= 0)[0]
    return int(hits[0]) if hits.size else None


def step_metrics(t, y, r, band=0.05, *, final=None, convention="servo-z") -> StepMetrics:
    """Rise time, settling time, overshoot, peak, steady-state error of a step response.

    Parameters
    ----------
    t, y : array_like
        Sample times (strictly increasing) and values.
    r : float
        The reference (step size for a step from 0).
    band : float
        Settling band as a fraction of the step (0.05 = 5 %, the report's
        Table 8).  With ``convention="python-control"`` and ``band=None`` it
        is python-control's 0.02.
    final : float, optional
        Final value the response should settle at; default ``r`` (servo-z) or
        ``y[-1]`` (python-control).
    convention : {"servo-z", "python-control"}

    Returns
    -------
    StepMetrics
        Times in the units of ``t``; ``DID_NOT_SETTLE``/``DID_NOT_RISE`` where
        the data give no value.

    See Also
    --------
    step_response : The exact response to sample.
    evaluate_sequence : Its numbers, to give here.

    Examples
    --------
    >>> m = step_metrics([0, 1, 2, 3, 4, 5], [0, 0.5, 0.95, 1.1, 1.0, 1.0], r=1)
    >>> m.rise_time, m.settling_time, round(m.overshoot_percent, 6)
    (1.0, 4.0, 10.0)
    >>> step_metrics([0, 1, 2], [0, 2, 4], r=1).settling_time
    did not settle
    """
    if convention not in ("servo-z", "python-control"):
        raise InvalidArgumentError(
            f"convention must be 'servo-z' or 'python-control', got {convention!r}"
        )
    if band is None:
        if convention != "python-control":
            raise InvalidArgumentError(
                "band=None is only meaningful with convention='python-control'"
            )
        band = 0.02
    t, y, r, band = _validate(t, y, r, band)
    if final is not None:
        final = _checks.finite_real(final, "final")
    if convention == "python-control":
        return _python_control(t, y, r, band, final)
    y0 = float(y[0])
    y_f = float(r if final is None else final)
    step = y_f - y0
    if step == 0:
        raise InvalidArgumentError(
            "the final value equals the start value: there is no step to measure"
        )
    direction = 1.0 if step > 0 else -1.0
    i10 = _first_at_or_beyond(y, y0 + 0.1 * step, direction)
    i90 = _first_at_or_beyond(y, y0 + 0.9 * step, direction)
    rise = float(t[i90] - t[i10]) if i90 is not None else DID_NOT_RISE
    inside = np.abs(y - y_f) <= band * abs(step) * (1 + 1e-12)
    if inside[-1]:
        outside = np.nonzero(~inside)[0]
        settle_index = int(outside[-1]) + 1 if outside.size else 0
        settling = float(t[settle_index])
        error = float(r - y[-1])
    else:
        settling = error = DID_NOT_SETTLE  # type: ignore[assignment]
    peak_index = int(np.argmax(direction * y))
    peak = float(y[peak_index])
    overshoot = max(0.0, (peak - y_f) / step) * 100.0
    return StepMetrics(
        rise, settling, overshoot, peak, float(t[peak_index]), error, y_f, band, convention
    )


def _python_control(t, y, r, band, final):
    y_f = float(y[-1] if final is None else final)
    if y_f == 0:
        raise InvalidArgumentError("python-control's definitions need a non-zero final value")
    sign = np.sign(y_f)
    i10 = _first_at_or_beyond(y, 0.1 * y_f, sign)
    i90 = _first_at_or_beyond(y, 0.9 * y_f, sign)
    rise = float(t[i90] - t[i10]) if i90 is not None else DID_NOT_RISE
    outside = np.nonzero(np.abs(y / y_f - 1) >= band)[0]
    settle_index = 0 if outside.size == 0 else int(outside[-1]) + 1
    settling = float(t[settle_index]) if settle_index < len(t) else DID_NOT_SETTLE
    dy = np.abs((sign * y).max()) - abs(y_f)
    overshoot = float(abs(100.0 * dy / y_f)) if dy > 0 else 0.0
    peak_index = int(np.abs(y).argmax())
    error = float(r - y[-1]) if settle_index < len(t) else DID_NOT_SETTLE
    return StepMetrics(
        rise,
        settling,
        overshoot,
        float(abs(y[peak_index])),
        float(t[peak_index]),
        error,
        y_f,
        band,
        "python-control",
    )


def format_time(
    value, resolution: float | None = None, digits: int = 6, missing: str | None = None
) -> str:
    """A metric's time as text, e.g. for tables.

    A :class:`Verdict` prints as itself (or as ``missing`` if given).  A rise
    time of exactly 0 with a sample ``resolution`` means that 10 % and 90 %
    fall between the same two samples and prints as ``"< resolution"``.

    >>> format_time(1.4000000000000001), format_time(0.0, 0.5), format_time(DID_NOT_SETTLE, missing="-")
    ('1.4', '< 0.5', '-')
    """
    if isinstance(value, Verdict):
        return str(value) if missing is None else missing
    if value == 0 and resolution:
        return f"< {resolution:g}"
    return f"{value:.{digits}g}"
