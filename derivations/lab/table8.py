"""The report's Table 8 recomputed from its own data and from the identified model.

Definitions (the report states only the 5 % settling tolerance):

* **stability (安定性)** -- *measured*: the angle settles within the 5 % band
  and stays there to the end of the record; *model*: the small-signal poles
  of the hardware loop are inside the unit circle, ``g K_c K_m T < 1``;
* **rise time T_r (立ち上がり時間)** -- first logged sample at or above 90 %
  of the step minus the first at or above 10 % (no interpolation);
* **settling time T_s (整定時間)** -- first logged sample from which every
  later sample stays within ±5 % of the reference (3 deg of 60 deg);
* **oscillation (振動)** -- the angle swings beyond the band above the
  reference and later beyond the band below it (a swing inside the band is
  indistinguishable from settling);
* **overshoot (行き過ぎ)** -- the peak exceeds the reference by more than one
  count of the angle sensor (1.5 quanta, allowing for the log's rounding; a
  one-count excursion is sensor resolution, not overshoot).

Times are compared at the log's resolution: a cell agrees when it equals the
recomputed value to the precision the report prints.

Examples
--------
>>> from derivations.lab.runs import bundled_runs, reported_table8
>>> rows = recompute_table8(bundled_runs())
>>> [(r["table"], r["rise_time"]["measured"], r["rise_time"]["report"]) for r in rows][4]
(6, '0.2', '0.3')
"""

from __future__ import annotations

from ..errors import InvalidArgumentError, InvalidTypeError
from ..metrics import format_time, step_metrics
from .runs import reported_table8
from .servo_model import simulate_run

__all__ = ["qualitative", "recompute_table8", "rise_time_from_input", "table8_markdown", "BAND"]

BAND = 0.05
STABLE, UNSTABLE, PRESENT, ABSENT = "安定", "不安定", "有", "無"


def qualitative(time, angle, reference, band: float = BAND, quantum: float = 0.06) -> dict:
    """Stability, oscillation and overshoot of one response, as Table 8's words."""
    m = step_metrics(time, angle, reference, band)
    y0 = float(angle[0])
    width = band * abs(reference - y0)
    sign = 1.0 if reference >= y0 else -1.0
    err = [sign * (float(y) - reference) for y in angle]
    first_above = next((i for i, e in enumerate(err) if e > width), None)
    swings = first_above is not None and any(e < -width for e in err[first_above:])
    return {
        "metrics": m,
        "stability": STABLE if m.settled else UNSTABLE,
        "oscillation": PRESENT if swings else ABSENT,
        "overshoot": PRESENT if max(err) > quantum * 1.5 else ABSENT,
    }


def rise_time_from_input(run) -> float | None:
    """Time of the first sample at or above 90 % minus that of the first nonzero voltage.

    This is the reading that reproduces the report's rise times (its T_r
    counts from when the voltage is first applied, not from 10 %).
    """
    level = run.angle[0] + 0.9 * (run.reference - run.angle[0])
    start = next((t for t, u in zip(run.time, run.voltage) if u != 0), None)
    reach = next((t for t, y in zip(run.time, run.angle) if y >= level), None)
    if start is None or reach is None:
        return None
    return round(float(reach - start), 9)


def _compare(report: str, measured: str) -> str:
    if report == measured:
        return "agrees"
    if report == "-" and measured != "-":
        return f"report gives none; data give {measured}"
    if measured == "-":
        return f"report gives {report}; data give none"
    try:
        diff = float(report) - float(measured)
    except ValueError:
        return f"report says {report}; data say {measured}"
    if abs(diff) < 1e-9:
        return "agrees"
    return f"report {report} differs by {diff:+.2g} s"


def recompute_table8(runs, model=None, band: float = BAND) -> list[dict]:
    """Table 8 row by row: the report's cell, the data's value, the model's, a verdict.

    Parameters
    ----------
    runs : list of :class:`~derivations.lab.runs.Run` (the six bundled runs)
    model : :class:`~derivations.lab.servo_model.ServoModel`, optional
        If given, each cell also carries the simulated run's value, and the
        stability row the small-signal verdict ``g K_c K_m T < bound``.

    Returns
    -------
    list of dict
        One dict per run with keys ``table``, ``gain``, ``period`` and, per
        column (``stability``, ``rise_time``, ``settling_time``,
        ``oscillation``, ``overshoot``), a dict with ``report``,
        ``measured``, ``model`` and ``verdict``.
    """
    reported = {row["table"]: row for row in reported_table8()["rows"]}
    rows = []
    if isinstance(runs, (str, bytes)) or not hasattr(runs, "__iter__"):
        raise InvalidTypeError(
            f"runs must be a list of Run (e.g. bundled_runs()), got {type(runs).__name__}"
        )
    runs = list(runs)
    bad = [type(r).__name__ for r in runs if not hasattr(r, "time") or not hasattr(r, "table")]
    if bad:
        raise InvalidTypeError(f"runs must hold Run objects, got {', '.join(sorted(set(bad)))}")
    for run in runs:
        rep = reported.get(run.table)
        if rep is None:
            raise InvalidArgumentError(
                f"run {run.name} has no row in Table 8 (table {run.table!r})"
            )
        quantum = model.angle_step if model is not None and model.angle_step else 0.06
        meas = qualitative(run.time, run.angle, run.reference, band, quantum)
        sim = None
        if model is not None:
            s = simulate_run(model, run)
            sim = qualitative(s.time, s.angle, run.reference, band, quantum)
            sim["stability"] = (
                STABLE if run.gain < model.stable_gain_bound(run.period) else UNSTABLE
            )
        row = {"table": run.table, "gain": run.gain, "period": run.period, "run": run.name}
        for key in ("stability", "oscillation", "overshoot"):
            row[key] = {
                "report": rep[key],
                "measured": meas[key],
                "model": sim[key] if sim else None,
                "verdict": "agrees"
                if rep[key] == meas[key]
                else f"report says {rep[key]}; data say {meas[key]}",
            }
        for key, attr in (("rise_time", "rise_time"), ("settling_time", "settling_time")):
            measured = format_time(getattr(meas["metrics"], attr), run.log_interval, missing="-")
            row[key] = {
                "report": rep[key],
                "measured": measured,
                "model": (
                    format_time(getattr(sim["metrics"], attr), run.log_interval, missing="-")
                    if sim
                    else None
                ),
                "verdict": _compare(rep[key], measured),
            }
        from_input = rise_time_from_input(run)
        row["rise_time"]["from_input"] = from_input
        if (
            row["rise_time"]["verdict"] != "agrees"
            and from_input is not None
            and rep["rise_time"] != "-"
        ):
            if abs(float(rep["rise_time"]) - from_input) < 1e-9:
                row["rise_time"]["verdict"] += f" (equals t_90 - t_input = {from_input:g} s)"
        rows.append(row)
    return rows


COLUMNS = [
    ("stability", "安定性 stability"),
    ("rise_time", "$T_r$ [s]"),
    ("settling_time", "$T_s$ [s]"),
    ("oscillation", "振動 oscillation"),
    ("overshoot", "行き過ぎ overshoot"),
]


def table8_markdown(rows) -> str:
    """Table 8 as Markdown: each cell "report / data / model", disagreements in bold, "–" for none."""
    head = "| g | T [s] | " + " | ".join(title for _, title in COLUMNS) + " |"
    lines = [head, "|" + "---|" * (2 + len(COLUMNS))]
    for row in rows:
        cells = []
        for key, _ in COLUMNS:
            c = row[key]
            shown = [c["report"], c["measured"]] + ([c["model"]] if c["model"] is not None else [])
            text = " / ".join(
                "–" if v == "-" else v for v in shown
            )  # en dash: "-" would start a list
            cells.append(text if c["verdict"] == "agrees" else f"**{text}**")
        lines.append(f"| {row['gain']:.1f} | {row['period']:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
