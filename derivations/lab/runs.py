"""Measured step responses of the servo: the run file format and its loader.

A *run* is one CSV file of samples plus a JSON sidecar of the same stem that
says what was measured::

    table3_g1.0_T0.1.csv                time,voltage,angle,target
                                        0,0,0,60
                                        0.1,1.67,0,60
                                        ...
    table3_g1.0_T0.1.json               {"gain": 1.0, "period": 0.1,
                                         "reference": 60, "log_interval": 0.1,
                                         "units": {"time": "s", "voltage": "V",
                                                   "angle": "deg", "target": "deg"}}

CSV columns: ``time``, ``voltage`` (input voltage 入力電圧), ``angle`` (output
angle 出力角度) and optionally ``target`` (目標角度, else the reference).
Blank lines, ``#`` comments and a repeated header line are skipped (the seed's
tables repeat their header).  Metadata keys: ``gain`` (g), ``period`` (the
sampling period T [s]), ``reference`` (the step [deg]), optionally
``log_interval`` (time between logged rows [s], a whole multiple of T;
default T) and ``units`` of the columns (time: s or ms; voltage: V or mV;
angle, target: deg or rad; default s, V, deg).  Values
are converted to s, V and deg.  Optional: ``description``, ``table`` (the
source table number), ``source``.

Anything malformed raises :class:`RunFormatError`, whose message starts with
``file:line:`` of the offending place.

Examples
--------
>>> run = load_run(data_directory() / "table3_g1.0_T0.1.csv")
>>> run.gain, run.period, run.log_interval, len(run.time)
(1.0, 0.1, 0.1, 60)
>>> float(run.voltage[1]), float(run.angle[2])
(1.67, 9.84)
"""

from __future__ import annotations

import csv
import json
import math
import os
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

__all__ = [
    "Run",
    "RunFormatError",
    "load_run",
    "bundled_runs",
    "data_directory",
    "reported_table8",
    "report_text",
    "UNITS",
]

#: Known units of each column and their factor to s, V and deg.
UNITS = {
    "time": {"s": 1.0, "ms": 1e-3},
    "voltage": {"V": 1.0, "mV": 1e-3},
    "angle": {"deg": 1.0, "rad": 180.0 / math.pi},
    "target": {"deg": 1.0, "rad": 180.0 / math.pi},
}
REQUIRED_COLUMNS = ("time", "voltage", "angle")
REQUIRED_METADATA = ("gain", "period", "reference")
CLI_FLAGS = {
    "gain": "--gain",
    "period": "--period",
    "reference": "--reference",
    "log_interval": "--log-interval",
}


class RunFormatError(ValueError):
    """A run file or its metadata is malformed; the message names file and line."""


@dataclass(frozen=True, eq=False)
class Run:
    """One measured step response: samples in s, V and deg plus what was set.

    ``voltage[i]`` is the input voltage applied from ``time[i]`` on and
    ``angle[i]`` the angle read at ``time[i]``.
    """

    name: str
    gain: float
    period: float
    reference: float
    log_interval: float
    time: np.ndarray = field(repr=False)
    voltage: np.ndarray = field(repr=False)
    angle: np.ndarray = field(repr=False)
    target: np.ndarray = field(repr=False)
    table: int | None = None
    description: str = ""
    path: Path | None = field(default=None, repr=False)

    @property
    def samples_per_log(self) -> int:
        """Controller samples between two logged rows (1 when every sample is logged)."""
        return round(self.log_interval / self.period)

    @property
    def label(self) -> str:
        """Short label, e.g. ``g = 1.0, T = 0.1 s``."""
        return f"g = {self.gain:.1f}, T = {self.period:g} s"


def data_directory() -> Path:
    """The folder of the bundled runs (package data: ``derivations/lab/data/runs``).

    The bundled files ship inside the package (and its wheel) and are found
    with :mod:`importlib.resources`.  The environment variable
    ``SERVO_Z_DATA`` overrides the folder.
    """
    env = os.environ.get("SERVO_Z_DATA")
    folder = Path(env) if env else _package_data() / "runs"
    if not folder.is_dir():
        where = "SERVO_Z_DATA" if env else "the installed package"
        raise FileNotFoundError(
            f"bundled runs not found at {folder} (from {where}); reinstall servo-z "
            "or set SERVO_Z_DATA to a folder of run files"
        )
    return folder


def _package_data() -> Path:
    """The package's data folder as a real path (wheels install it as files)."""
    return Path(str(resources.files("derivations.lab") / "data"))


def bundled_runs() -> list[Run]:
    """The six measured runs of the seed report (tables 2-7), in table order.

    >>> [(r.table, r.label) for r in bundled_runs()][:2]
    [(2, 'g = 1.0, T = 0.02 s'), (3, 'g = 1.0, T = 0.1 s')]
    """
    runs = [load_run(p) for p in sorted(data_directory().glob("*.csv"))]
    return sorted(runs, key=lambda r: (r.table is None, r.table or 0, r.name))


def reported_table8() -> dict:
    """The report's Table 8 as printed (package data ``table8.json``), cells as strings."""
    text = (resources.files("derivations.lab") / "data" / "table8.json").read_text(encoding="utf-8")
    return json.loads(text)


def report_text() -> str:
    """The seed report as transcribed (anonymised: the students' names are removed)."""
    return (resources.files("derivations.lab") / "data" / "report_2016.txt").read_text(
        encoding="utf-8"
    )


def load_run(path, metadata: dict | None = None) -> Run:
    """Load one run file and its metadata; see :mod:`derivations.lab.runs`.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    metadata : dict, optional
        The metadata; by default read from the JSON file of the same stem.
        Keys given here override the sidecar's.

    Raises
    ------
    RunFormatError
        Missing column or metadata, non-numeric value, time not increasing or
        off the logging grid, unknown units -- naming file and line.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such run file")
    meta = _read_metadata(path, metadata)
    rows, header_line = _read_rows(path)
    units = meta["units"]
    columns = {}
    for name in rows:
        factor = UNITS[name][units[name]] if name in units else 1.0
        columns[name] = np.array([v for v, _ in rows[name]]) * factor
    lines = [line for _, line in rows["time"]]
    _check_time(path, columns["time"], lines, meta)
    target = columns.get("target")
    if target is None:
        target = np.full_like(columns["time"], meta["reference"])
    return Run(
        name=path.stem,
        gain=meta["gain"],
        period=meta["period"],
        reference=meta["reference"],
        log_interval=meta["log_interval"],
        time=columns["time"],
        voltage=columns["voltage"],
        angle=columns["angle"],
        target=target,
        table=meta.get("table"),
        description=meta.get("description", ""),
        path=path,
    )


def _read_metadata(path: Path, given: dict | None) -> dict:
    sidecar = path.with_suffix(".json")
    meta: dict = {}
    where = str(sidecar)
    if sidecar.is_file():
        try:
            with open(sidecar, encoding="utf-8") as fh:
                meta = json.load(fh)
        except json.JSONDecodeError as exc:
            raise RunFormatError(f"{sidecar}:{exc.lineno}: not valid JSON ({exc.msg})") from None
        if not isinstance(meta, dict):
            raise RunFormatError(f"{sidecar}:1: metadata must be a JSON object")
    elif given is None:
        raise RunFormatError(
            f"{path}: missing metadata: expected {sidecar.name} next to it with "
            f"{', '.join(REQUIRED_METADATA)} (or, on the command line, pass "
            f"{', '.join(CLI_FLAGS[k] for k in REQUIRED_METADATA)}; in Python, metadata=...)"
        )
    if given:
        meta = {**meta, **given}
        where = str(sidecar) if sidecar.is_file() else f"{path} (metadata given)"
    meta.setdefault("units", {"time": "s", "voltage": "V", "angle": "deg", "target": "deg"})
    missing = [k for k in REQUIRED_METADATA if k not in meta]
    if missing:
        flags = ", ".join(CLI_FLAGS[k] for k in missing)
        raise RunFormatError(
            f"{where}: missing metadata: {', '.join(missing)} "
            f"(give them in {sidecar.name} or as {flags})"
        )
    meta.setdefault("log_interval", meta["period"])
    for key in ("gain", "period", "reference", "log_interval"):
        value = meta[key]
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
        ):
            raise RunFormatError(
                f"{where}: metadata {key!r} must be a finite number, got {value!r}"
            )
        meta[key] = float(value)
    for key in ("period", "log_interval"):
        if meta[key] <= 0:
            raise RunFormatError(f"{where}: metadata {key!r} must be positive, got {meta[key]:g}")
    ratio = meta["log_interval"] / meta["period"]
    if round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-6:
        raise RunFormatError(
            f"{where}: log_interval {meta['log_interval']:g} s is not a whole multiple "
            f"of the period {meta['period']:g} s"
        )
    units = meta["units"]
    if not isinstance(units, dict):
        raise RunFormatError(f"{where}: metadata 'units' must map column names to units")
    for column, unit in units.items():
        if column not in UNITS:
            raise RunFormatError(f"{where}: units given for unknown column {column!r}")
        if unit not in UNITS[column]:
            known = ", ".join(UNITS[column])
            raise RunFormatError(f"{where}: unknown unit {unit!r} for {column} (known: {known})")
    return meta


def _parse_number(path: Path, line: int, column: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        hint = f" (a decimal comma? write {text.replace(',', '.')})" if "," in text else ""
        raise RunFormatError(f"{path}:{line}: {column} {text!r} is not a number{hint}") from None
    if not math.isfinite(value):
        raise RunFormatError(f"{path}:{line}: {column} {text!r} is not a finite number")
    return value


def _read_rows(path: Path):
    with open(path, encoding="utf-8", newline="") as fh:
        numbered = [
            (i, row)
            for i, row in enumerate(csv.reader(fh), start=1)
            if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#")
        ]
    if not numbered:
        raise RunFormatError(
            f"{path}:1: empty run file (expected a header {','.join(REQUIRED_COLUMNS)},target)"
        )
    header_line, header = numbered[0]
    names = [h.strip() for h in header]
    missing = [c for c in REQUIRED_COLUMNS if c not in names]
    if missing:
        units_hint = (
            " -- units go in the JSON sidecar, not the header"
            if any("[" in n for n in names)
            else ""
        )
        raise RunFormatError(
            f"{path}:{header_line}: missing column {', '.join(missing)} "
            f"(header has {', '.join(names)}; expected time,voltage,angle[,target]){units_hint}"
        )
    unknown = [n for n in names if n not in UNITS]
    if unknown:
        raise RunFormatError(f"{path}:{header_line}: unknown column {', '.join(unknown)}")
    rows = {n: [] for n in names}
    for line, row in numbered[1:]:
        cells = [c.strip() for c in row]
        if cells == names:
            continue  # a repeated header, as in the seed's tables
        if len(cells) != len(names):
            hint = " (a decimal comma? write 1.67, not 1,67)" if len(cells) > len(names) else ""
            raise RunFormatError(
                f"{path}:{line}: {len(cells)} values, expected {len(names)} ({','.join(names)}){hint}"
            )
        for name, text in zip(names, cells):
            rows[name].append((_parse_number(path, line, name, text), line))
    if len(rows["time"]) < 2:
        raise RunFormatError(f"{path}:{header_line}: fewer than two rows of samples")
    return rows, header_line


def _check_time(path: Path, time: np.ndarray, lines: list[int], meta: dict) -> None:
    step = meta["log_interval"]
    for i in range(1, len(time)):
        dt = time[i] - time[i - 1]
        if dt == 0:
            raise RunFormatError(
                f"{path}:{lines[i]}: time {time[i]:g} s repeats line {lines[i - 1]}"
            )
        if dt < 0:
            raise RunFormatError(
                f"{path}:{lines[i]}: time {time[i]:g} s goes back (line {lines[i - 1]} has {time[i - 1]:g} s)"
            )
        if abs(dt - step) > 1e-6 * max(1.0, step):
            hint = ""
            if abs(dt / step - 1000) < 1:
                hint = ' (time in ms? set "units": {"time": "ms"} in the sidecar)'
            raise RunFormatError(
                f"{path}:{lines[i]}: time step {dt:g} s, but the metadata's log_interval is {step:g} s{hint}"
            )
