"""Analyse measured run files: metrics, identified parameters and a figure each.

Usage::

    servo-z-analyse                                   # the six bundled runs
    servo-z-analyse my_run.csv                        # your own run (+ my_run.json)
    servo-z-analyse my_run.csv --gain 1.5 --period 0.1 --reference 60
    servo-z-analyse 実験1.csv --units time=ms,angle=deg
    servo-z-analyse --batch runs/ --format csv > summary.csv
    servo-z-analyse my_run.csv --format json --quiet --no-figures

(or ``python -m derivations.lab.analyse ...``.)

A run is a CSV (``time,voltage,angle[,target]``, or Japanese
``時間,入力電圧,出力角度``, units optionally in brackets) with a JSON sidecar
of the same stem (see :mod:`derivations.lab.runs`); ``--gain``,
``--period``, ``--reference``, ``--log-interval`` and ``--units`` supply or
override its metadata.  Parameters that a user's runs cannot determine (e.g.
the computation delay from a run logged every 0.1 s at T = 0.02 s) are
taken from the model identified on the bundled runs, and marked "prior".
Every identified number is checked (:mod:`derivations.lab.quality`); a
failed check is a warning on stderr naming the likely cause (``--strict``
makes it an error).  Figures go to ``--out`` (default ``build/analysis``),
one PNG per run, written only when everything succeeded.  Progress is shown
on stderr for long runs (``--quiet`` silences it; warnings and errors are
still shown).  Exit status: 0 on success, 2 for bad input (one line
``error: ...`` naming the file, line, field or option; nothing is written),
1 for a batch in which some runs failed (their rows say why).

What cannot mislead: a time column that does not start at 0 is shifted to
start at 0 and the output says so (``time_offset_s``); two runs with the
same samples (a copied file under another name: the same content hash) are
refused, as they would shrink the uncertainties; samples beyond any
physical range (``1e308``) are refused naming the line; every name printed
(files, columns, metadata) has its control characters escaped (``\\x1b``),
and a message is at most :data:`~derivations.lab._safe.MAX_MESSAGE`
characters (``… N more characters``).

Output formats (``--format``)
-----------------------------
``text`` (the default) is the report for people.  ``json`` and ``csv`` are
for scripts; their keys do not depend on the language (the texts in them --
errors, methods, warnings -- do).  Progress, warnings and errors go to
stderr in every format; on an error (exit status 2) nothing is printed on
stdout.  ``json`` prints one object::

    {"schema": "servo-z-analyse/1",        # changes only with the schema
     "version": "0.4.0",                   # derivations.__version__
     "language": "en",
     "model": {                            # null when identification failed
        "parameters": {                    # the keys of PARAMETERS below
           "motor_rate": {"value": 59.2, "stderr": 0.041,
                          "unit": "deg/(s V)", "method": "...", "prior": false},
           ...},
        "loop_gain_per_gain_1_per_s": 1.663,        # g K_c K_m / g
        "stable_gain_bound_times_period_s": 0.6015},  # stable for g < this / T
     "runs": [{...one row, the keys of RUN_FIELDS...}],
     "warnings": ["..."],                  # failed quality checks
     "notes": ["..."]}                     # e.g. a shifted time column

A run's row (:data:`RUN_FIELDS`; the columns of ``csv``, in this order):
``run``, ``file``, ``status`` (``ok`` or ``error``), ``error`` (the message,
or null / empty), ``gain``, ``period_s``, ``reference_deg``,
``log_interval_s``, ``time_offset_s`` (what was subtracted from the time
column), ``rows``, ``rise_time_s``, ``settling_time_s`` (null / empty when
it did not rise or settle), ``overshoot_percent``,
``steady_state_error_deg``, ``rms_error_deg`` (of the identified model),
``stable_gain_bound`` (at this period) and ``figure`` (its path, or null).
Numbers are numbers (in ``csv``: ``repr`` of the float), units are in the
key names; strings have their control characters escaped as in the text
output.  :data:`JSON_SCHEMA` is the same as a JSON Schema.

Batch mode
----------
``--batch FOLDER`` analyses every ``*.csv`` in the folder (not its
subfolders nor hidden files, in name order) and prints one summary: one row per file.  A
file that fails to load -- or is a copy of another -- gets a row with
``status`` ``error`` and its message, and the others are analysed together
(exit status 1); if no file loads, or the model cannot be identified from
those that do, it is an error as usual (exit status 2, nothing printed).

Language
--------
Everything printed, and the figures' words, are in Japanese with ``--lang
ja``, in English with ``--lang en``; without ``--lang`` the language is the
first supported one of ``LANGUAGE`` (colon-separated), then Japanese if the
first of ``LC_ALL``, ``LC_MESSAGES``, ``LANG`` that is set starts with
``ja`` (English if it is set to anything else), then the system locale's
(:func:`derivations.lab.messages.language_from_environment`).  The
translations are in ``derivations/lab/locale/ja.po``
(:mod:`derivations.lab.messages`).
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import math
import os
import re
import sys
import tempfile
import time
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..metrics import Verdict, format_time, step_metrics
from ._safe import MAX_MESSAGE, clip, printable
from .identification import IdentificationError, QualityWarning, identify
from .messages import LANGUAGES, Messages, display_width, language_from_environment, pad
from .runs import CLI_FLAGS, UNITS, RunFormatError, bundled_runs, load_run
from .servo_model import simulate_run

__all__ = ["main", "SCHEMA", "JSON_SCHEMA", "FORMATS", "RUN_FIELDS", "PARAMETER_UNITS"]

PROG = "servo-z-analyse"

PARAMETERS = [
    ("delay", "computation delay d [samples]"),
    ("volts_per_degree", "controller scaling K_c [V/deg]"),
    ("motor_rate", "motor constant K_m [deg/(s V)]"),
    ("motor_rate_one_step", "K_m, one-step check [deg/(s V)]"),
    ("u_min", "saturation u_min [V]"),
    ("u_max", "saturation u_max [V]"),
    ("voltage_step", "voltage resolution [V]"),
    ("angle_step", "angle quantum q [deg]"),
]

#: The units of each parameter, as in the JSON output.
PARAMETER_UNITS = {
    "delay": "samples",
    "volts_per_degree": "V/deg",
    "motor_rate": "deg/(s V)",
    "motor_rate_one_step": "deg/(s V)",
    "u_min": "V",
    "u_max": "V",
    "voltage_step": "V",
    "angle_step": "deg",
}
#: The name of the JSON schema (changes only when the schema does).
SCHEMA = "servo-z-analyse/1"
#: The output formats of ``--format``.
FORMATS = ("text", "csv", "json")
#: The keys of a run's row in the JSON output, and the columns of the CSV output, in order.
RUN_FIELDS = (
    "run",
    "file",
    "status",
    "error",
    "gain",
    "period_s",
    "reference_deg",
    "log_interval_s",
    "time_offset_s",
    "rows",
    "rise_time_s",
    "settling_time_s",
    "overshoot_percent",
    "steady_state_error_deg",
    "rms_error_deg",
    "stable_gain_bound",
    "figure",
)

_NUMBER = {"type": ["number", "null"]}
#: The JSON output as a JSON Schema (draft 2020-12); the tests validate the output against it.
JSON_SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": SCHEMA,
    "type": "object",
    "required": ["schema", "version", "language", "model", "runs", "warnings", "notes"],
    "additionalProperties": False,
    "properties": {
        "schema": {"const": SCHEMA},
        "version": {"type": "string"},
        "language": {"enum": list(LANGUAGES)},
        "model": {
            "type": "object",
            "required": [
                "parameters",
                "loop_gain_per_gain_1_per_s",
                "stable_gain_bound_times_period_s",
            ],
            "additionalProperties": False,
            "properties": {
                "parameters": {
                    "type": "object",
                    "propertyNames": {"enum": list(PARAMETER_UNITS)},
                    "additionalProperties": {
                        "type": "object",
                        "required": ["value", "stderr", "unit", "method", "prior"],
                        "additionalProperties": False,
                        "properties": {
                            "value": {"type": "number"},
                            "stderr": _NUMBER,
                            "unit": {"type": "string"},
                            "method": {"type": "string"},
                            "prior": {"type": "boolean"},
                        },
                    },
                },
                "loop_gain_per_gain_1_per_s": {"type": "number"},
                "stable_gain_bound_times_period_s": {"type": "number"},
            },
        },
        "runs": {
            "type": "array",
            "items": {
                "type": "object",
                "required": list(RUN_FIELDS),
                "additionalProperties": False,
                "properties": {
                    **{k: _NUMBER for k in RUN_FIELDS},
                    "run": {"type": ["string", "null"]},
                    "file": {"type": ["string", "null"]},
                    "status": {"enum": ["ok", "error"]},
                    "error": {"type": ["string", "null"]},
                    "rows": {"type": ["integer", "null"]},
                    "figure": {"type": ["string", "null"]},
                },
            },
        },
        "warnings": {"type": "array", "items": {"type": "string"}},
        "notes": {"type": "array", "items": {"type": "string"}},
    },
}

#: Above this many rows in all (or this many bytes of files) progress is shown.
PROGRESS_ROWS = 50_000
#: Progress is also shown once a run of the analyser has taken this many seconds.
PROGRESS_SECONDS = 2.0
PROGRESS_BYTES = 2_000_000
#: Most points drawn per curve in a figure (longer runs are thinned, keeping extremes).
FIGURE_POINTS = 4000


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2), in the language of ``messages``."""

    messages = Messages("en")

    def error(self, message):
        tr = self.messages
        message = clip(message, MAX_MESSAGE)
        m = re.fullmatch(r"argument (\S+): (.*)", message, re.S)
        text = tr.fill("argument {1}: {2}", m[1], tr.message(m[2])) if m else tr.message(message)
        self.exit(2, _safe_line(tr.fill("error: {1} (see --help)", text), tr) + "\n")


def _number(kind: str):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
        if kind == "positive" and value <= 0:
            raise argparse.ArgumentTypeError(f"must be positive, got {text}")
        if kind == "nonzero" and value == 0:
            raise argparse.ArgumentTypeError("must not be 0: a step of 0 deg shows nothing")
        return value

    parse.__name__ = f"{kind} number"
    return parse


def _units(text: str) -> dict:
    """``time=ms,angle=rad`` -> {"time": "ms", "angle": "rad"} (checked by the loader)."""
    out = {}
    for item in text.split(","):
        column, sep, unit = item.partition("=")
        column, unit = column.strip(), unit.strip()
        if not sep or not column or not unit:
            raise argparse.ArgumentTypeError(
                f"{item!r} is not column=unit (e.g. --units time=ms,voltage=mV,angle=rad)"
            )
        if column not in UNITS:
            raise argparse.ArgumentTypeError(
                f"unknown column {column!r} (known: {', '.join(UNITS)})"
            )
        out[column] = unit
    return out


def _parser(tr: Messages | None = None) -> argparse.ArgumentParser:
    tr = tr or Messages("en")
    h = tr.text
    formatter = type("_Formatter", (_Formatter,), {"usage": h("usage: ")})
    p = _Parser(
        prog=PROG,
        description=h(__doc__.split("\n\n")[0]),
        epilog=_epilog(tr),
        add_help=False,
        formatter_class=formatter,  # type: ignore[arg-type]
    )
    p.messages = tr
    p._positionals.title = h("positional arguments")
    p._optionals.title = h("options")
    p.add_argument("-h", "--help", action="help", help=h("show this help message and exit"))
    p.add_argument(
        "--version",
        action="version",
        version=f"{PROG} {_version()}",
        help=h("show the version of servo-z and exit"),
    )
    p.add_argument(
        "files", nargs="*", type=Path, help=h("run CSV files (default: the bundled runs)")
    )
    p.add_argument(
        "--out", type=Path, default=Path("build/analysis"), help=h("folder for the figures")
    )
    p.add_argument(
        "--gain", type=_number("positive"), help=h("controller gain g (overrides the metadata)")
    )
    p.add_argument("--period", type=_number("positive"), help=h("sampling period T [s]"))
    p.add_argument("--reference", type=_number("nonzero"), help=h("step reference [deg]"))
    p.add_argument(
        "--log-interval", type=_number("positive"), help=h("time between logged rows [s]")
    )
    p.add_argument(
        "--units",
        type=_units,
        action="append",
        help=h("units of the columns, e.g. time=ms,voltage=mV,angle=rad (overrides the sidecar)"),
    )
    p.add_argument(
        "--batch",
        type=Path,
        metavar="FOLDER",
        help=h("analyse every *.csv in FOLDER and print one summary row per file"),
    )
    p.add_argument(
        "--format",
        choices=FORMATS,
        default="text",
        help=h("output format: a report (text), or for scripts csv or json (default: text)"),
    )
    p.add_argument(
        "-q", "--quiet", action="store_true", help=h("no progress messages (warnings still show)")
    )
    p.add_argument("--no-figures", action="store_true", help=h("print only"))
    p.add_argument(
        "--strict", action="store_true", help=h("treat a failed quality check as an error")
    )
    p.add_argument(
        "--lang",
        choices=LANGUAGES,
        default=tr.language,
        help=h(
            "language of the output (default: from LANGUAGE, LC_ALL, LC_MESSAGES, LANG "
            "or the system locale)"
        ),
    )
    return p


#: The examples of ``--help``: the command and what it does (translated).
EXAMPLES = (
    ("", "the six bundled runs"),
    (" run1.csv run2.csv --out figures", "your runs, each with its .json sidecar"),
    (" 実験1.csv --gain 1.5 --period 0.1 --reference 60", "the metadata given as options"),
    (" --batch runs --format csv > summary.csv", "one summary row per run of a folder"),
    (" run1.csv --format json --quiet --no-figures", "the results for a script"),
)


def _epilog(tr: Messages) -> str:
    """The examples of ``--help``, one per line, in the language of ``tr``."""
    lines = [tr.text("examples:")]
    for command, what in EXAMPLES:
        lines += ["  " + PROG + command, "      " + tr.text(what)]
    return "\n".join(lines)


def _version() -> str:
    """The package version (``derivations.__version__``, from the installed metadata)."""
    import derivations  # noqa: PLC0415

    return derivations.__version__


class _Formatter(argparse.HelpFormatter):
    """Help in the parser's language: the usage prefix, and lines measured in display width."""

    usage = "usage: "

    def add_usage(self, usage, actions, groups, prefix=None):
        super().add_usage(usage, actions, groups, prefix or self.usage)

    def _format_usage(self, usage, actions, groups, prefix):
        text = super()._format_usage(usage, actions, groups, prefix)
        extra = display_width(prefix or "") - len(prefix or "")  # wide characters in the prefix
        lines = text.split("\n")
        return "\n".join(lines[:1] + [" " * extra + x if x[:1] == " " else x for x in lines[1:]])

    def _split_lines(self, text, width):
        if display_width(text) == len(text):
            return super()._split_lines(text, width)
        lines, line = [], ""
        for token in re.findall(r"[!-~]+ ?| |.", " ".join(text.split())):
            if line and display_width(line + token.rstrip()) > width and token not in "。、）":
                lines.append(line.rstrip())
                line = ""
            line += token
        return lines + [line.rstrip()] if line.strip() else lines

    def _fill_text(self, text, width, indent):
        if "\n" in text:  # the examples: one per line, as written
            return "\n".join(indent + line for line in text.splitlines())
        if display_width(text) == len(text):
            return super()._fill_text(text, width, indent)
        return "\n".join(indent + line for line in self._split_lines(text, width - len(indent)))


def _requested_language(argv) -> str | None:
    """The value of the last ``--lang`` in ``argv`` (before ``--``), if it is a language."""
    lang = None
    for i, arg in enumerate(argv):
        if arg == "--":
            break
        if arg == "--lang" and i + 1 < len(argv):
            lang = argv[i + 1]
        elif arg.startswith("--lang="):
            lang = arg.partition("=")[2]
    return lang if lang in LANGUAGES else None


def _metadata(args) -> dict | None:
    given = {
        k: v
        for k, v in (
            ("gain", args.gain),
            ("period", args.period),
            ("reference", args.reference),
            ("log_interval", args.log_interval),
        )
        if v is not None
    }
    if args.units:
        given["units"] = {k: v for part in args.units for k, v in part.items()}
    return given or None  # a missing log_interval defaults to the period (in the loader)


class _Progress:
    """Stage messages on stderr, for long inputs or once two seconds have passed."""

    def __init__(self, enabled: bool, tr: Messages, quiet: bool = False):
        self.enabled = enabled
        self.tr = tr
        self.quiet = quiet
        self.start = time.perf_counter()

    def _showing(self) -> bool:
        return not self.quiet and (
            self.enabled or time.perf_counter() - self.start > PROGRESS_SECONDS
        )

    def __call__(self, text: str) -> None:
        """Show ``text`` (already in the output language)."""
        if self._showing():
            elapsed = time.perf_counter() - self.start
            _say(f"{PROG}: [{elapsed:5.1f} s] {text}...", self.tr)

    def message(self, text: str) -> None:
        """Show a stage named by another module (translated)."""
        if self._showing():
            self(self.tr.message(text))


def _safe_line(text: str, tr: Messages) -> str:
    """``text`` fit for a terminal: control characters escaped, at most MAX_MESSAGE characters."""
    return printable(clip(text, MAX_MESSAGE, tr.text("… {1} more characters")))


def _say(text: str, tr: Messages) -> None:
    """Print one line on stderr (progress, a warning or an error), made safe."""
    print(_safe_line(text, tr), file=sys.stderr, flush=True)


def _check_out(out: Path) -> None:
    """Refuse an ``--out`` that cannot become a folder, before any work is done."""
    if out.exists() and not out.is_dir():
        raise RunFormatError(f"--out {out}: exists and is not a folder")
    parent = out
    while not parent.exists():
        if parent.parent == parent:
            break
        parent = parent.parent
    if not parent.is_dir():
        raise RunFormatError(f"--out {out}: {parent} is a file, not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise RunFormatError(f"--out {out}: cannot write into {parent} (permission denied)")


def _given_once(files) -> None:
    """Refuse a file given twice (by one path or two)."""
    seen: dict = {}
    for i, f in enumerate(files):
        key = _identity(f)
        if key in seen:
            raise RunFormatError(
                f"{f}: given twice (arguments {seen[key] + 1} and {i + 1}); each run counts once"
            )
        seen[key] = i


def _distinct_names(runs, files) -> list:
    """Runs with distinct names: a repeated stem takes its folder's name as a prefix."""
    _given_once(files)
    stems = [r.name for r in runs]
    out, used = [], set()
    for run, f in zip(runs, files):
        name = run.name
        if stems.count(name) > 1:
            name = f"{f.resolve().parent.name or 'run'}_{run.name}"
        base, n = name, 2
        while name in used:
            name, n = f"{base}_{n}", n + 1
        used.add(name)
        out.append(run if name == run.name else replace(run, name=name))
    return out


def _identity(path: Path):
    try:
        st = path.stat()
        return (st.st_dev, st.st_ino)
    except OSError:
        return str(path.resolve())


def _thin(run, sim):
    """The run and simulation with at most about FIGURE_POINTS points, extremes kept."""
    n = len(run.time)
    if n <= FIGURE_POINTS or len(sim.time) != n:
        return run, sim
    bins = FIGURE_POINTS // 4
    edges = np.linspace(0, n, bins + 1).astype(int)
    keep = [edges[:-1], [n - 1]]
    for y in (run.voltage, run.angle, sim.voltage, sim.angle):
        keep += [
            edges[:-1] + np.array([np.argmax(y[a:b]) for a, b in zip(edges[:-1], edges[1:])]),
            edges[:-1] + np.array([np.argmin(y[a:b]) for a, b in zip(edges[:-1], edges[1:])]),
        ]
    idx = np.unique(np.concatenate(keep))
    thin_run = replace(
        run, time=run.time[idx], voltage=run.voltage[idx], angle=run.angle[idx],
        target=run.target[idx],
    )  # fmt: skip
    thin_sim = replace(sim, time=sim.time[idx], voltage=sim.voltage[idx], angle=sim.angle[idx])
    return thin_run, thin_sim


def _png(run, sim, tr: Messages | None = None) -> bytes:
    from ..presentation.figures import run_figure, style  # noqa: PLC0415  (matplotlib only when drawing)

    run, sim = _thin(run, sim)
    english = tr is None or not tr.japanese  # the figure's own title is Japanese (the catalog's)
    title = f"gain g = {run.gain:.1f}, sampling period T = {run.period:g} s" if english else None
    fig = run_figure(run, sim, title=title)
    buffer = io.BytesIO()
    with style(), tr.figure(fig) if tr else contextlib.nullcontext():
        fig.savefig(buffer, format="png", dpi=150, metadata={"Software": None})
    return buffer.getvalue()


def _write_all(files: dict) -> None:
    """Write every figure or none: all to temporary files first, then rename each."""
    if not files:
        return
    folder = next(iter(files)).parent
    folder.mkdir(parents=True, exist_ok=True)
    temps = {}
    try:
        for path, data in files.items():
            fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
            temps[path] = tmp
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
            os.chmod(tmp, 0o644)
        for path, tmp in temps.items():
            os.replace(tmp, path)
    finally:
        for tmp in temps.values():
            if os.path.exists(tmp):
                os.unlink(tmp)


#: The run table's columns: heading and least width (the first left-aligned, the others right).
COLUMNS = [
    ("run", 22),
    ("g", 4),
    ("T [s]", 6),
    ("bound g", 8),
    ("T_r [s]", 8),
    ("T_s [s]", 14),
    ("overshoot %", 11),
    ("e_ss [deg]", 14),
    ("RMS [deg]", 9),
]


def _report(runs, ident, figures: dict, tr: Messages | None = None) -> list[str]:
    """The printed report; columns are aligned by display width (a wide character takes 2)."""
    tr = tr or Messages("en")
    model = ident.model
    lines = [tr.text("Identified parameters (± one standard error):")]
    rows = [
        (tr.text(title), str(ident.estimates[key]), tr.message(ident.estimates[key].method))
        for key, title in PARAMETERS
        if key in ident.estimates
    ]
    title_width = max([36] + [display_width(title) for title, _, _ in rows])
    for title, value, how in rows:
        lines.append(f"  {pad(title, title_width)} {pad(value, 26, '>')}   {how}")
    lines.append(
        "  "
        + tr.fill(
            "loop gain g·K_c·K_m = {1}·g [1/s]; stable for g < {2}/T",
            f"{model.loop_gain(1.0):.4g}",
            f"{model.stable_gain_bound(1.0):.4g}",
        )
    )
    if ident.windows:
        cut = tr.list_separator.join(
            tr.fill("{1}: first {2} rows", n, k) for n, k in ident.windows.items()
        )
        lines.append(
            "  " + tr.fill("long runs were identified on the step and its settling ({1})", cut)
        )
    if ident.warnings:
        lines.append(
            "  "
            + tr.fill(
                "! {1} quality check(s) failed: the numbers above may be wrong "
                "(see the warnings on stderr)",
                len(ident.warnings),
            )
        )
    lines.append("")
    headings = [tr.text(heading) for heading, _ in COLUMNS]
    widths = [max(least, display_width(h)) for h, (_, least) in zip(headings, COLUMNS)]
    widths[0] = max([widths[0]] + [display_width(r.name) for r in runs])

    def row(cells) -> str:
        return " ".join(
            pad(c, w, "<" if i == 0 else ">") for i, (c, w) in enumerate(zip(cells, widths))
        )

    lines.append(row(headings))
    for run in runs:
        m = step_metrics(run.time, run.angle, run.reference, 0.05)
        lines.append(
            row(
                [
                    run.name,
                    f"{run.gain:.1f}",
                    f"{run.period:g}",
                    f"{model.stable_gain_bound(run.period):.3g}",
                    tr.text(format_time(m.rise_time, run.log_interval, 4)),
                    tr.text(format_time(m.settling_time, digits=4)),
                    f"{m.overshoot_percent:.3g}",
                    tr.text(format_time(m.steady_state_error, digits=4)),
                    f"{ident.rms[run.name]:.3g}",
                ]
            )
        )
        if run.name in figures:
            lines.append(pad("", widths[0]) + " " + tr.fill("figure: {1}", figures[run.name]))
    return lines


def _duplicate_of(runs: list, files: list) -> dict:
    """Index -> (index of the earlier run with the same samples) for every copy among ``runs``."""
    seen: dict = {}
    copies = {}
    for i, run in enumerate(runs):
        if run is None:
            continue
        key = run.fingerprint
        if key in seen:
            copies[i] = seen[key]
        else:
            seen[key] = i
    return copies


def _copy_message(files: list, i: int, j: int) -> str:
    return (
        f"{files[i]}: the same samples as {files[j]} (the same content): a copy of one run "
        "under another name would count it twice; give each run once"
    )


def _batch_files(folder: Path) -> list[Path]:
    """The run files of a ``--batch`` folder, in name order."""
    if not folder.is_dir():
        if folder.exists():
            raise RunFormatError(f"--batch {folder}: is not a folder")
        raise RunFormatError(f"--batch {folder}: no such folder")
    files = sorted(
        (
            f
            for f in folder.iterdir()
            if f.suffix.lower() == ".csv" and not f.name.startswith(".") and f.is_file()
        ),  # not hidden files (macOS writes ._name.csv next to each file on a USB stick)
        key=lambda f: f.name,
    )
    if not files:
        raise RunFormatError(f"--batch {folder}: no run files (*.csv) in the folder")
    return files


def _load_all(args, files: list, tr: Messages, say) -> tuple[list, dict]:
    """The runs of ``files`` (None where loading failed) and the messages of the failures.

    Outside a batch the first failure raises; in a batch it becomes the file's row.
    """
    _given_once(files)
    meta = _metadata(args)
    runs: list = []
    failed: dict = {}
    for i, f in enumerate(files):
        say(tr.fill("reading {1}", f))
        try:
            runs.append(load_run(f, meta, names=CLI_FLAGS))
            tr.remember_runs(runs[-1].name)
        except (RunFormatError, OSError, ValueError) as exc:
            if not args.batch:
                raise
            runs.append(None)
            failed[i] = _english_text(exc)
    for i, j in _duplicate_of(runs, files).items():
        if not args.batch:
            raise RunFormatError(_copy_message(files, i, j))
        runs[i] = None
        failed[i] = _copy_message(files, i, j)
    loaded = [(r, f) for r, f in zip(runs, files) if r is not None]
    if not loaded:
        raise RunFormatError(
            f"--batch {args.batch}: none of its {len(files)} run file(s) could be read; "
            + next(iter(failed.values()))
        )
    named = iter(_distinct_names([r for r, _ in loaded], [f for _, f in loaded]))
    return [next(named) if r is not None else None for r in runs], failed


def _value(x) -> float | None:
    """A metric as a number, or None for a verdict (did not settle, did not rise)."""
    return None if isinstance(x, Verdict) else float(x)


def _row(run, f, ident, figures: dict, error: str | None = None) -> dict:
    """A run's row of the JSON and CSV outputs (the keys of RUN_FIELDS)."""
    row = dict.fromkeys(RUN_FIELDS)
    row.update(file=str(f) if f is not None else None, status="error" if error else "ok")
    row["error"] = error
    if run is None:
        row["run"] = Path(f).stem if f is not None else None
        return row
    m = step_metrics(run.time, run.angle, run.reference, 0.05)
    row.update(
        run=run.name,
        gain=run.gain,
        period_s=run.period,
        reference_deg=run.reference,
        log_interval_s=run.log_interval,
        time_offset_s=run.time_offset,
        rows=len(run.time),
        rise_time_s=_value(m.rise_time),
        settling_time_s=_value(m.settling_time),
        overshoot_percent=float(m.overshoot_percent),
        steady_state_error_deg=_value(m.steady_state_error),
        rms_error_deg=float(ident.rms[run.name]),
        stable_gain_bound=float(ident.model.stable_gain_bound(run.period)),
        figure=str(figures[run.name]) if run.name in figures else None,
    )
    return row


def _model(ident, tr: Messages) -> dict:
    """The identified model for the JSON output."""
    parameters = {
        key: {
            "value": float(ident.estimates[key].value),
            "stderr": float(ident.estimates[key].stderr),
            "unit": PARAMETER_UNITS[key],
            "method": printable(tr.message(ident.estimates[key].method)),
            "prior": ident.estimates[key].method.startswith("prior"),
        }
        for key, _ in PARAMETERS
        if key in ident.estimates
    }
    return {
        "parameters": parameters,
        "loop_gain_per_gain_1_per_s": float(ident.model.loop_gain(1.0)),
        "stable_gain_bound_times_period_s": float(ident.model.stable_gain_bound(1.0)),
    }


def _finite(x):
    """JSON has no inf or nan: they are written as null."""
    return x if not isinstance(x, float) or math.isfinite(x) else None


def _json(rows: list, ident, notes: list, tr: Messages) -> str:
    document = {
        "schema": SCHEMA,
        "version": _version(),
        "language": tr.language,
        "model": _model(ident, tr),
        "runs": [{k: _finite(_clean(v)) for k, v in row.items()} for row in rows],
        "warnings": [printable(tr.message(w)) for w in ident.warnings],
        "notes": [printable(n) for n in notes],
    }
    for p in document["model"]["parameters"].values():  # type: ignore[index]
        p["stderr"] = _finite(p["stderr"])
    return json.dumps(document, ensure_ascii=False, indent=2)


def _clean(value):
    return printable(value) if isinstance(value, str) else value


def _csv(rows: list) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(RUN_FIELDS)
    for row in rows:
        writer.writerow(
            ["" if row[k] is None else repr(row[k]) if isinstance(row[k], float) else
             _clean(row[k]) for k in RUN_FIELDS]
        )  # fmt: skip
    return buffer.getvalue().rstrip("\n")


def _notes(runs, tr: Messages) -> list[str]:
    """What the output must say about how the runs were read (a shifted time column)."""
    return [
        tr.fill(
            "run {1}: the time column starts at {2} s; it was shifted to start at 0 "
            "(the step is at the first row)",
            run.name,
            f"{run.time_offset:g}",
        )
        for run in runs
        if run.time_offset != 0
    ]


def _english_text(exc: BaseException) -> str:
    """The message of an exception, in English."""
    if isinstance(exc, OSError) and not isinstance(exc, FileNotFoundError) and exc.strerror:
        return (f"{exc.filename}: " if exc.filename else "") + exc.strerror
    return str(exc)


def _error_text(exc: BaseException | str, tr: Messages) -> str:
    """The message of an exception, translated (an overlong one is clipped, in English)."""
    if isinstance(exc, OSError) and not isinstance(exc, FileNotFoundError) and exc.strerror:
        where = f"{exc.filename}: " if exc.filename else ""
        return where + tr.text(exc.strerror)
    text = str(exc)
    if len(text) > MAX_MESSAGE:
        return clip(text, MAX_MESSAGE, tr.text("… {1} more characters"))
    return tr.message(text)


def _analyse(args, tr: Messages | None = None) -> int:
    tr = tr or Messages("en")
    if args.batch is not None and args.files:
        raise RunFormatError(
            "--batch takes a folder of runs: give either --batch and a folder, or run files, "
            "not both"
        )
    tr.remember(args.out, *(p for p in args.out.parents if str(p) not in (".", "/")))
    if args.batch is not None:
        tr.remember(args.batch)
    files = _batch_files(args.batch) if args.batch is not None else list(args.files)
    tr.remember(*files, *(f.with_suffix(".json") for f in files if f.name))
    sizes = sum(f.stat().st_size for f in files if f.is_file())
    say = _Progress(sizes > PROGRESS_BYTES, tr, args.quiet)
    if not args.no_figures:
        _check_out(args.out)
    failed: dict = {}
    if files:
        slots, failed = _load_all(args, files, tr, say)
        runs = [r for r in slots if r is not None]
    else:
        if args.units or any(
            v is not None for v in (args.gain, args.period, args.reference, args.log_interval)
        ):
            raise RunFormatError(
                "--gain, --period, --reference, --log-interval and --units apply to run files; "
                "give the files (without files the bundled runs are analysed as they are)"
            )
        runs = bundled_runs()
        slots = runs
    tr.remember_runs(*(r.name for r in runs))
    say.enabled = say.enabled or sum(len(r.time) for r in runs) > PROGRESS_ROWS
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", QualityWarning)
        if files:
            say(tr.text("the prior: the model of the bundled runs"))
            prior = identify(bundled_runs())
            ident = identify(runs, prior=prior, progress=say.message)
        else:
            ident = identify(runs, progress=say.message)
    for text in ident.warnings:
        _say(tr.fill("{1}: warning: {2}", PROG, tr.message(text)), tr)
    if args.strict and ident.warnings:
        raise IdentificationError(
            f"{len(ident.warnings)} quality check(s) failed (--strict): {ident.warnings[0]}"
        )
    failed = {i: _error_text(text, tr) for i, text in failed.items()}  # in the output language
    for i in failed:
        _say(tr.fill("{1}: warning: {2}", PROG, failed[i]), tr)
    pngs, figures = {}, {}
    if not args.no_figures:
        for run in runs:
            say(tr.fill("drawing {1}", run.name))
            path = args.out / f"{run.name}.png"
            pngs[path] = _png(run, simulate_run(ident.model, run), tr)
            figures[run.name] = path
    notes = _notes(runs, tr)
    if args.format == "text":
        lines = _report(runs, ident, figures, tr)
        lines += [tr.fill("note: {1}", n) for n in notes]
        if failed:
            lines.append("")
            lines += [tr.fill("not analysed: {1}", failed[i]) for i in sorted(failed)]
        output = "\n".join(printable(line) for line in lines)
    else:
        sources = files or [r.path for r in runs]
        rows = [
            _row(run, f, ident, figures, failed.get(i))
            for i, (run, f) in enumerate(zip(slots, sources))
        ]
        output = _json(rows, ident, notes, tr) if args.format == "json" else _csv(rows)
    _write_all(pngs)
    print(output)
    return 1 if failed else 0


def _can_print_japanese() -> None:
    """Let a console that cannot show Japanese print escapes rather than fail."""
    for stream in (sys.stdout, sys.stderr):
        try:
            "日本語 ± · θ − …".encode(stream.encoding or "ascii")  # what the report prints
        except (LookupError, UnicodeEncodeError):
            with contextlib.suppress(AttributeError, ValueError):
                stream.reconfigure(errors="backslashreplace")  # type: ignore[union-attr]
        except AttributeError:
            pass


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    tr = Messages(_requested_language(argv) or language_from_environment())
    if tr.japanese:
        _can_print_japanese()
    args = _parser(tr).parse_args(argv)
    if args.lang != tr.language:
        tr = Messages(args.lang)
        if tr.japanese:
            _can_print_japanese()
    error = "error: {1}"
    try:
        return _analyse(args, tr)
    except (RunFormatError, IdentificationError, OSError, ValueError, TypeError) as exc:
        _say(tr.fill(error, _error_text(exc, tr)), tr)
    except MemoryError:
        _say(tr.fill(error, tr.text("out of memory (the runs are too long for this machine)")), tr)
    except KeyboardInterrupt:
        _say(tr.fill(error, tr.text("interrupted; nothing was written")), tr)
        return 130
    return 2


if __name__ == "__main__":
    sys.exit(main())
