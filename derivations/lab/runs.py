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

CSV columns: ``time`` (時間), ``voltage`` (input voltage 入力電圧), ``angle``
(output angle 出力角度) and optionally ``target`` (目標角度, which must equal
the reference).  A header cell may carry its unit in brackets, e.g.
``時間[ms],入力電圧[V],出力角度[deg]`` (see :mod:`derivations.lab._header`).
Blank lines, ``#`` comments and a repeated header line are skipped (the seed's
tables repeat their header).  The file may be UTF-8 (with or without the BOM
of Excel's "CSV UTF-8"), Shift_JIS/cp932 (Excel's Japanese "CSV") or UTF-16,
separated by commas, tabs or semicolons.

Metadata keys: ``gain`` (g > 0), ``period`` (the sampling period T [s]),
``reference`` (the step [deg], not 0), optionally ``log_interval`` (time
between logged rows [s], a whole multiple of T, at most
``MAX_SAMPLES_PER_LOG`` T; default T) and ``units`` of the columns (time: s
or ms; voltage: V or mV; angle, target: deg or rad; default s, V, deg) --
in the sidecar or in the header, not both.  Values are converted to s, V
and deg.  Optional: ``description``, ``table`` (the source table number),
``source``.

Anything malformed raises :class:`RunFormatError`, whose message starts with
``file:line:`` of the offending place (or names the metadata field).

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
import difflib
import hashlib
import json
import math
import numbers
import os
import unicodedata
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import InvalidTypeError, RunFormatError
from ._header import canonical_unit, parse_header_cell
from ._safe import MAX_CELL, clip
from ._safe import cell as _quoted
from ._text import DecodeError, decode

__all__ = [
    "Run",
    "RunFormatError",
    "load_run",
    "bundled_runs",
    "data_directory",
    "reported_table8",
    "report_text",
    "UNITS",
    "MAX_ROWS",
    "MAX_SAMPLES_PER_LOG",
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
    "units": "--units",
}
#: What each metadata number is, for the messages.
MEANING = {
    "gain": "the controller gain g",
    "period": "the sampling period T [s]",
    "reference": "the step [deg]",
    "log_interval": "the time between logged rows [s]",
}
#: Largest number of logged rows (10^6 rows take a few seconds; more would not fit in memory).
MAX_ROWS = 3_000_000
#: Largest run file read [bytes].
MAX_FILE_BYTES = 200_000_000
#: Largest sidecar read [bytes].
MAX_SIDECAR_BYTES = 1_000_000
#: Most controller samples between two logged rows (log_interval / period).
MAX_SAMPLES_PER_LOG = 1000
#: Plausible ranges of the metadata numbers (outside them a computation would overflow or hang).
LIMITS = {
    "gain": (0.0, 1e6),
    "period": (1e-5, 1e4),
    "reference": (0.0, 1e6),
    "log_interval": (1e-5, 1e5),
}
#: Most header cells a message lists.
MAX_HEADER_SHOWN = 8
#: Largest magnitude of a sample, in s, V and deg: beyond it no servo run was measured (a corrupt
#: file, or a unit off by many orders of magnitude).  Millivolts read as volts stay within it, so
#: that the quality checks can name that mistake.
PHYSICAL_LIMITS = {"time": 1e7, "voltage": 1e6, "angle": 1e7, "target": 1e7}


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
    units: dict = field(default_factory=dict, repr=False)
    encoding: str = field(default="utf-8", repr=False)
    time_offset: float = 0.0

    @property
    def fingerprint(self) -> str:
        """A content hash of the samples (time, voltage, angle), the same for byte-identical copies.

        Two runs with one fingerprint are one measurement under two names: the
        command line and :func:`~derivations.lab.identification.identify`
        refuse to count it twice.
        """
        digest = hashlib.sha256()
        for values in (self.time, self.voltage, self.angle):
            # to 1e-9 (s, V, deg): a copy converted from ms or rad differs in the last bit
            array = np.ascontiguousarray(np.round(np.asarray(values, dtype=float), 9) + 0.0)
            digest.update(len(array).to_bytes(8, "little"))
            digest.update(array.tobytes())
        return digest.hexdigest()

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


def load_run(path, metadata: dict | None = None, *, names: dict | None = None) -> Run:
    """Load one run file and its metadata; see :mod:`derivations.lab.runs`.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    metadata : dict, optional
        The metadata; by default read from the JSON file of the same stem.
        Keys given here override the sidecar's.
    names : dict, optional
        How to call each key of ``metadata`` in messages (the command line
        passes ``{"gain": "--gain", ...}``); default ``metadata['gain']``.

    Raises
    ------
    RunFormatError
        Missing column or metadata, non-numeric value, time not increasing or
        off the logging grid, unknown units, undecodable text -- naming file
        and line or the metadata field.
    FileNotFoundError
        No such file.
    TypeError
        ``path`` is not a path, or ``metadata`` not a dict.
    """
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    if not isinstance(path, (str, os.PathLike)):
        raise InvalidTypeError(f"load_run: path must be a file path (str or Path), got {path!r}")
    if names is not None and not isinstance(names, dict):
        raise InvalidTypeError(
            f"load_run: names must be a dict from metadata keys to how messages call them, "
            f"got {type(names).__name__}"
        )
    if metadata is not None and not isinstance(metadata, dict):
        raise InvalidTypeError(
            f"load_run: metadata must be a dict such as {{'gain': 1.0, 'period': 0.1, "
            f"'reference': 60}}, got {type(metadata).__name__}: {metadata!r}"
        )
    path = Path(path)
    if not path.is_file():
        if path.is_dir():
            raise RunFormatError(f"{path}: is a folder, not a run file (give the .csv file)")
        if path.exists():
            raise RunFormatError(
                f"{path}: not a regular file (a device, pipe or socket); give the .csv file"
            )
        raise FileNotFoundError(f"{path}: no such run file")
    meta = _read_metadata(path, metadata, names or {})
    table = _read_table(path)
    units = _merge_units(path, meta, table)
    with np.errstate(over="ignore"):  # 1e308 rad is inf deg: refused just below
        columns = {
            name: values * UNITS[name][units.get(name, _DEFAULT_UNITS[name])]
            for name, values in table.columns.items()
        }
    _check_range(path, columns, table, units)
    _check_time(path, columns["time"], table.lines, meta, units)
    offset = float(columns["time"][0])
    if offset != 0:
        # a logger that counts from when it was switched on: the step is at the first row
        columns["time"] = np.round(columns["time"] - offset, 9)
    if columns["angle"][0] == meta["reference"]:
        raise RunFormatError(
            f"{path}:{table.lines[0]}: the angle starts at the reference "
            f"{meta['reference']:g} deg: there is no step to analyse (is the reference right?)"
        )
    target = columns.get("target")
    if target is None:
        target = np.full_like(columns["time"], meta["reference"])
    else:
        _check_target(path, target, table.lines, meta, units)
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
        units={name: units.get(name, _DEFAULT_UNITS[name]) for name in table.columns},
        encoding=table.encoding,
        time_offset=offset,
    )


_DEFAULT_UNITS = {"time": "s", "voltage": "V", "angle": "deg", "target": "deg"}


def _read_bytes(path: Path, limit: int, what: str) -> bytes:
    try:
        size = path.stat().st_size
        if size > limit:
            raise RunFormatError(
                f"{path}: {size / 1e6:.0f} MB is too large for {what} (at most {limit / 1e6:g} MB)"
            )
        return path.read_bytes()
    except OSError as exc:
        raise RunFormatError(f"{path}: cannot read: {exc.strerror or exc}") from None


#: Every metadata key the loader reads (others are kept for people, e.g. notes).
KNOWN_METADATA = (*REQUIRED_METADATA, "log_interval", "units", "table", "description")


class _DuplicateKey(ValueError):
    def __init__(self, key: str):
        super().__init__(key)
        self.key = key


def _no_duplicate_keys(pairs: list) -> dict:
    out: dict = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKey(key)
        out[key] = value
    return out


def _check_typos(where: str, meta: dict) -> None:
    """Refuse a key that is not read but is a near miss of one that is (``gian`` for ``gain``)."""
    for key in meta:
        if key in KNOWN_METADATA or not isinstance(key, str) or len(key) > 60:
            continue
        close = difflib.get_close_matches(key, KNOWN_METADATA, n=1, cutoff=0.75)
        if close:
            raise RunFormatError(
                f"{where}: metadata {_shown_value(key)} is not a key the loader reads "
                f"(it would be ignored); a typo of {close[0]!r}?"
            )


def _read_metadata(path: Path, given: dict | None, names: dict) -> dict:
    sidecar = path.with_suffix(".json")
    meta: dict = {}
    origin: dict = {}
    if sidecar.is_file():
        text, _ = _decoded(sidecar, _read_bytes(sidecar, MAX_SIDECAR_BYTES, "a sidecar"))
        try:
            meta = json.loads(text, object_pairs_hook=_no_duplicate_keys)
        except _DuplicateKey as exc:
            raise RunFormatError(
                f"{sidecar}: metadata {_shown_value(exc.key)} is given twice; keep one "
                "(JSON would silently keep the last)"
            ) from None
        except json.JSONDecodeError as exc:
            raise RunFormatError(f"{sidecar}:{exc.lineno}: not valid JSON ({exc.msg})") from None
        except (ValueError, RecursionError) as exc:
            raise RunFormatError(f"{sidecar}:1: not valid JSON ({exc})") from None
        if not isinstance(meta, dict):
            raise RunFormatError(
                f"{sidecar}:1: metadata must be a JSON object {{...}}, got a {_json_type(meta)}"
            )
        origin = {key: f"{sidecar}: metadata {key!r}" for key in meta}
    elif given is None:
        raise RunFormatError(
            f"{path}: missing metadata: expected {sidecar.name} next to it with "
            f"{', '.join(REQUIRED_METADATA)} (or, on the command line, pass "
            f"{', '.join(CLI_FLAGS[k] for k in REQUIRED_METADATA)}; in Python, metadata=...)"
        )
    for key, value in (given or {}).items():
        meta[key] = value
        origin[key] = f"{path}: {names.get(key, f'metadata[{key!r}]')}"
    where = str(sidecar) if sidecar.is_file() else f"{path} (metadata given)"
    missing = [k for k in REQUIRED_METADATA if k not in meta]
    if missing:
        flags = ", ".join(CLI_FLAGS[k] for k in missing)
        typos = [
            f"{_shown_value(k)} for {m!r}"
            for m in missing
            for k in difflib.get_close_matches(
                m, [str(k) for k in meta if len(str(k)) <= 2 * MAX_CELL], n=1, cutoff=0.6
            )
        ]
        hint = f"; a typo? the metadata has {', '.join(typos)}" if typos else ""
        raise RunFormatError(
            f"{where}: missing metadata: {', '.join(missing)} "
            f"(give them in {sidecar.name} or as {flags}){hint}"
        )
    _check_typos(where, meta)
    explicit_log = "log_interval" in meta
    if not explicit_log:
        meta["log_interval"] = meta["period"]
        origin["log_interval"] = origin["period"]
    for key in ("gain", "period", "reference", "log_interval"):
        meta[key] = _metadata_number(origin[key], key, meta[key])
    meta["log_interval_given"] = explicit_log
    ratio = meta["log_interval"] / meta["period"]
    if round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-6:
        raise RunFormatError(
            f"{where}: log_interval {meta['log_interval']:g} s is not a whole multiple "
            f"of the period {meta['period']:g} s"
            + ("" if explicit_log else " (log_interval defaults to the period)")
        )
    if round(ratio) > MAX_SAMPLES_PER_LOG:
        raise RunFormatError(
            f"{where}: log_interval {meta['log_interval']:g} s is {round(ratio)} periods of "
            f"T = {meta['period']:g} s; at most {MAX_SAMPLES_PER_LOG} controller samples per "
            'logged row are supported (is the period in seconds? --period and "period" take s)'
        )
    meta["units"] = _metadata_units(origin.get("units", where), meta.get("units"))
    meta["units_from_sidecar"] = bool(meta["units"]) and "units" not in (given or {})
    table = meta.get("table")
    if table is not None and (isinstance(table, bool) or not isinstance(table, int)):
        raise RunFormatError(
            f"{origin.get('table', where)} must be a table number (an integer) or null, "
            f"got {_shown_value(table)}"
        )
    description = meta.get("description", "")
    if not isinstance(description, str):
        raise RunFormatError(
            f"{origin.get('description', where)} must be a string, got {_json_type(description)}"
        )
    return meta


def _json_type(value) -> str:
    names = {dict: "object", list: "list", str: "string", bool: "boolean", type(None): "null"}
    return names.get(type(value), type(value).__name__)


def _metadata_number(where: str, key: str, value) -> float:
    """A finite metadata number within :data:`LIMITS`; the message names the field."""
    what = MEANING[key]
    if isinstance(value, str):
        hint = ""
        try:
            float(value)
            hint = f" (write the number without quotes: {value.strip()})"
        except ValueError:
            pass
        raise RunFormatError(
            f"{where} must be a finite number ({what}), got the string {_shown_value(value)}{hint}"
        )
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise RunFormatError(f"{where} must be a finite number ({what}), got {_json_type(value)}")
    try:
        number = float(value)
    except (OverflowError, ValueError):
        number = math.inf
    if not math.isfinite(number):
        shown = value if isinstance(value, float) else f"a {len(str(abs(value)))}-digit number"
        raise RunFormatError(f"{where} must be a finite number ({what}), got {shown}")
    if key != "reference" and number <= 0:
        extra = (
            " (g = 0 gives no control; a negative g is positive feedback)" if key == "gain" else ""
        )
        raise RunFormatError(f"{where} must be positive ({what}), got {number:g}{extra}")
    if key == "reference" and number == 0:
        raise RunFormatError(f"{where} must not be 0 ({what}): a step of 0 deg shows nothing")
    lo, hi = LIMITS[key]
    if not lo <= abs(number) <= hi:
        raise RunFormatError(
            f"{where} = {number:g} is outside the plausible range {lo:g}..{hi:g} ({what})"
        )
    return number


def _metadata_units(where: str, units) -> dict:
    if units is None:
        return {}
    if not isinstance(units, dict):
        raise RunFormatError(
            f"{where} must map column names to units, e.g. "
            f'{{"time": "ms"}}, got a {_json_type(units)}: {_shown_value(units)}'
        )
    out = {}
    for column, unit in units.items():
        if column not in UNITS:
            raise RunFormatError(
                f"{where}: units given for unknown column {_shown_value(column)} "
                f"(known: {', '.join(UNITS)})"
            )
        canonical = canonical_unit(unit)
        if canonical not in UNITS[column]:
            known = ", ".join(UNITS[column])
            raise RunFormatError(
                f"{where}: unknown unit {_shown_value(unit)} for {column} (known: {known})"
            )
        out[column] = canonical
    return out


def _decoded(path: Path, data: bytes) -> tuple[str, str]:
    try:
        text, encoding = decode(data, str(path))
    except DecodeError as exc:
        raise RunFormatError(str(exc)) from None
    nul = text.find("\0")
    if nul >= 0:
        line = text.count("\n", 0, nul) + 1
        raise RunFormatError(
            f"{path}:{line}: a NUL character: this is a binary file, not a text "
            f"(CSV/JSON) file (read as {encoding})"
        )
    return text, encoding


@dataclass
class _Table:
    columns: dict  # name -> float array, in the file's units
    lines: np.ndarray  # line number of each row
    header_line: int
    header_units: dict  # name -> unit given in the header
    encoding: str


def _show(text: str) -> str:
    """A header cell for a message: as it is if plain, else quoted (and clipped)."""
    if text.isprintable() and text.strip() == text and text and len(text) <= MAX_CELL:
        return text
    return _quoted(text)


def _shown_value(value) -> str:
    """Any metadata value for a message, at most about MAX_CELL characters."""
    return _quoted(value) if isinstance(value, str) else clip(repr(value), MAX_CELL, "…")


def _split(line: str, delimiter: str) -> list[str]:
    try:
        cells = next(csv.reader([line], delimiter=delimiter), [])
    except csv.Error:
        cells = line.split(delimiter)
    while cells and not cells[-1].strip():
        cells.pop()  # a trailing separator, as some spreadsheets write
    return cells


def _read_table(path: Path) -> _Table:
    text, encoding = _decoded(path, _read_bytes(path, MAX_FILE_BYTES, "a run file"))
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    header_index = next(
        (i for i, line in enumerate(lines) if line.strip() and not line.lstrip().startswith("#")),
        None,
    )
    if header_index is None:
        raise RunFormatError(
            f"{path}:1: empty run file (expected a header {','.join(REQUIRED_COLUMNS)},target)"
        )
    header_line = header_index + 1
    raw = lines[header_index]
    delimiter = next((d for d in (",", "\t", ";") if d in raw), ",")
    cells = _split(raw, delimiter)
    names, header_units = _header(path, header_line, cells, encoding)
    data, numbers_at = [], []
    repeated = [c.strip() for c in cells]
    for i in range(header_index + 1, len(lines)):
        line = lines[i]
        stripped = line.strip()
        if not stripped or stripped.startswith("#") or not stripped.strip(delimiter + " "):
            continue
        if stripped[0].isalpha() and [c.strip() for c in _split(line, delimiter)] == repeated:
            continue  # a repeated header, as in the seed's tables
        data.append(line)
        numbers_at.append(i + 1)
        if len(data) > MAX_ROWS:
            raise RunFormatError(
                f"{path}:{i + 1}: more than {MAX_ROWS} rows of samples; split the run or "
                "keep every n-th row (the figures and fit need far fewer)"
            )
    if len(data) < 2:
        raise RunFormatError(f"{path}:{header_line}: fewer than two rows of samples")
    values = _fast_values(data, delimiter, len(names))
    if values is None:
        values = _slow_values(path, data, numbers_at, delimiter, names)
    line_numbers = np.asarray(numbers_at)
    bad = ~np.isfinite(values)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        text_cell = _split(data[row], delimiter)[col].strip()
        raise RunFormatError(
            f"{path}:{line_numbers[row]}: {names[col]} {_quoted(text_cell)} is not a finite number"
        )
    columns = {name: np.ascontiguousarray(values[:, j]) for j, name in enumerate(names)}
    return _Table(columns, line_numbers, header_line, header_units, encoding)


def _header(path: Path, line: int, cells: list[str], encoding: str):
    parsed = [parse_header_cell(cell) for cell in cells]
    shown = ", ".join(_show(c) for c in cells[:MAX_HEADER_SHOWN])
    if len(cells) > MAX_HEADER_SHOWN:
        shown += f", … {len(cells) - MAX_HEADER_SHOWN} more cells"
    found = [column for column, _ in parsed]
    missing = [c for c in REQUIRED_COLUMNS if c not in found]
    if missing and not any(found):
        raise RunFormatError(
            f"{path}:{line}: missing column {', '.join(missing)} (header has {shown}; "
            "expected time,voltage,angle[,target] or 時間,入力電圧,出力角度[,目標角度], "
            f"units optional in brackets, e.g. 時間[ms]; read as {encoding})"
        )
    names, units = [], {}
    for cell, (column, unit) in zip(cells, parsed):
        if column is None:
            raise RunFormatError(
                f"{path}:{line}: unknown column {_show(cell.strip())} (header has {shown}; "
                "known: time/時間, voltage/入力電圧, angle/出力角度, target/目標角度, "
                "each optionally with a unit in brackets)"
            )
        if column in names:
            raise RunFormatError(f"{path}:{line}: two columns are {column} (header has {shown})")
        if unit is not None:
            if unit not in UNITS[column]:
                raise RunFormatError(
                    f"{path}:{line}: unknown unit {_shown_value(unit.lstrip('?'))} for {column} in the "
                    f"header (known: {', '.join(UNITS[column])})"
                )
            units[column] = unit
        names.append(column)
    if missing:
        raise RunFormatError(
            f"{path}:{line}: missing column {', '.join(missing)} "
            f"(header has {shown}; expected time,voltage,angle[,target])"
        )
    return names, units


def _fast_values(data: list[str], delimiter: str, width: int):
    """All rows at once (numpy's C parser); None if any row is irregular."""
    try:
        values = np.loadtxt(
            data, delimiter=delimiter, comments=None, quotechar='"', ndmin=2, dtype=float
        )
    except (ValueError, TypeError):
        return None
    return values if values.shape == (len(data), width) else None


def _slow_values(path: Path, data, numbers_at, delimiter: str, names) -> np.ndarray:
    """Row by row, for the first bad cell's message (or the rows numpy would not take)."""
    values = np.empty((len(data), len(names)))
    for i, (line, number) in enumerate(zip(data, numbers_at)):
        cells = [c.strip() for c in _split(line, delimiter)]
        if len(cells) != len(names):
            hint = (
                " (a decimal comma? write 1.67, not 1,67)"
                if len(cells) > len(names) and delimiter == ","
                else ""
            )
            raise RunFormatError(
                f"{path}:{number}: {len(cells)} values, expected {len(names)} "
                f"({','.join(names)}){hint}"
            )
        for j, (name, text) in enumerate(zip(names, cells)):
            values[i, j] = _parse_number(path, number, name, text)
    return values


def _parse_number(path: Path, line: int, column: str, text: str) -> float:
    normal = unicodedata.normalize("NFKC", text).strip()
    try:
        if "_" in normal:
            raise ValueError
        value = float(normal)
    except ValueError:
        hint = f" (a decimal comma? write {text.replace(',', '.')})" if "," in text else ""
        if len(text) > 40:
            hint = ""
        raise RunFormatError(
            f"{path}:{line}: {column} {_quoted(text, 40)} is not a number{hint}"
        ) from None
    if not math.isfinite(value):
        raise RunFormatError(f"{path}:{line}: {column} {_quoted(text)} is not a finite number")
    return value


def _merge_units(path: Path, meta: dict, table: _Table) -> dict:
    """Units of the columns: from the header or from the metadata, never both."""
    given = meta["units"]
    header = table.header_units
    if header and given:
        conflict = [c for c in header if c in given and given[c] != header[c]]
        if conflict or meta["units_from_sidecar"]:
            cells = ", ".join(f"{c} [{u}]" for c, u in header.items())
            said = ", ".join(f"{c}: {u}" for c, u in given.items())
            raise RunFormatError(
                f"{path}:{table.header_line}: units are in both the header ({cells}) and the "
                f"metadata 'units' ({said}); units go in the JSON sidecar or the header, not "
                "both: remove one"
            )
    return {**given, **header}


def _check_time(path: Path, time: np.ndarray, lines, meta: dict, units: dict) -> None:
    step = meta["log_interval"]
    dt = np.diff(time)
    bad = np.nonzero((dt <= 0) | (np.abs(dt - step) > 1e-6 * max(1.0, step)))[0]
    if not bad.size:
        return
    i = int(bad[0]) + 1
    d = float(dt[i - 1])
    if d == 0:
        raise RunFormatError(f"{path}:{lines[i]}: time {time[i]:g} s repeats line {lines[i - 1]}")
    if d < 0:
        raise RunFormatError(
            f"{path}:{lines[i]}: time {time[i]:g} s goes back (line {lines[i - 1]} has {time[i - 1]:g} s)"
        )
    hint = ""
    unit = units.get("time", "s")
    if abs(d / step - 1000) < 1 and unit == "s":
        hint = ' (time in ms? set "units": {"time": "ms"} in the sidecar, --units time=ms, or write the header as time[ms])'
    elif abs(d / step - 1e-3) < 1e-6 and unit == "ms":
        hint = " (time in s, while the units say ms?)"
    elif not meta["log_interval_given"]:
        hint = (
            f" (no log_interval is given, so it defaults to the period; if a row is logged "
            f'every {d:g} s, set "log_interval": {d:g} in the sidecar or pass --log-interval {d:g})'
        )
    raise RunFormatError(
        f"{path}:{lines[i]}: time step {d:g} s, but the metadata's log_interval is {step:g} s{hint}"
    )


def _check_range(path: Path, columns: dict, table: _Table, units: dict) -> None:
    """Samples beyond :data:`PHYSICAL_LIMITS` (e.g. 1e308) are refused, naming the first."""
    for name, values in columns.items():
        limit = PHYSICAL_LIMITS[name]
        with np.errstate(invalid="ignore", over="ignore"):
            beyond = np.nonzero(~(np.abs(values) <= limit))[0]
        if beyond.size:
            i = int(beyond[0])
            raw = table.columns[name][i]
            unit = units.get(name, _DEFAULT_UNITS[name])
            si = "s" if name == "time" else ("V" if name == "voltage" else "deg")
            raise RunFormatError(
                f"{path}:{table.lines[i]}: {name} {raw:g} {unit} is beyond the physical range "
                f"of a servo run (at most {limit:g} {si} in magnitude): a corrupt file, or "
                "the wrong unit?"
            )


def _check_target(path: Path, target: np.ndarray, lines, meta: dict, units: dict) -> None:
    """The target column must be the reference: servo-z analyses one fixed step."""
    reference = meta["reference"]
    tolerance = max(0.01, 0.005 * abs(reference))
    off = np.nonzero(np.abs(target - reference) > tolerance)[0]
    if not off.size:
        return
    i = int(off[0])
    value = float(target[i])
    hint = ""
    if units.get("target", "deg") == "deg" and abs(math.degrees(value) - reference) <= tolerance:
        hint = ' (the target looks like radians: set "units": {"target": "rad"})'
    raise RunFormatError(
        f"{path}:{lines[i]}: target {value:g} deg disagrees with the metadata's reference "
        f"{reference:g} deg; a run is one step to a fixed reference: give the reference that "
        f"was set, or drop the target column{hint}"
    )
