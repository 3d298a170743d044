"""How the swing of an oscillating run changes over time: extremes per time window.

Used to describe the limit cycle of the unstable run from its data (the
prose of notebook 04 quotes these numbers; it once said "the swing grows"
where the data show it shrinking).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidArgumentError

__all__ = ["Window", "swing_by_window", "describe_swing"]


@dataclass(frozen=True)
class Window:
    """The extremes of the angle in ``start <= t < end``."""

    start: float
    end: float
    low: float
    high: float

    @property
    def swing(self) -> float:
        """Peak-to-peak angle in the window."""
        return self.high - self.low


def swing_by_window(time, angle, window: float) -> list[Window]:
    """Minimum and maximum of ``angle`` in consecutive windows of ``window`` seconds.

    The last window ends at the last sample (inclusive).

    >>> t = np.arange(0, 30, 0.5); a = 100 * np.exp(-t / 30) * np.cos(2 * np.pi * t / 3)
    >>> [round(w.swing) for w in swing_by_window(t, a, 10)]
    [195, 138, 97]
    """
    t = np.asarray(time, dtype=float)
    y = np.asarray(angle, dtype=float)
    if t.ndim != 1 or t.shape != y.shape or t.size == 0:
        raise InvalidArgumentError(
            f"time and angle must be 1-D arrays of one length, got {t.shape} and {y.shape}"
        )
    if not (np.isfinite(window) and window > 0):
        raise InvalidArgumentError(f"window must be a positive number of seconds, got {window}")
    out = []
    start = float(t[0])
    while start <= t[-1]:
        end = start + window
        inside = (t >= start) & ((t < end) | ((end >= t[-1]) & (t <= t[-1])))
        if inside.any():
            out.append(Window(start, min(end, float(t[-1])), y[inside].min(), y[inside].max()))
        start = end
    return out


def describe_swing(windows: list[Window]) -> str:
    """One English sentence: the extremes per window and whether the swing grows or shrinks.

    >>> describe_swing([Window(0, 10, -150, 262), Window(10, 20, -111, 231)])
    'the angle swings between −150° and 262° in 0–10 s and between −111° and 231° in 10–20 s: the swing shrinks (412° → 342° peak to peak)'
    """
    parts = [f"between {w.low:.0f}° and {w.high:.0f}° in {w.start:g}–{w.end:g} s" for w in windows]
    first, last = windows[0].swing, windows[-1].swing
    trend = "shrinks" if last < 0.95 * first else "grows" if last > 1.05 * first else "stays"
    joined = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
    text = "the angle swings " + joined
    return (text + f": the swing {trend} ({first:.0f}° → {last:.0f}° peak to peak)").replace(
        "-", "−"
    )
