"""Analyse measured run files: metrics, identified parameters and a figure each.

Usage::

    python -m derivations.lab.analyse                 # the six bundled runs
    python -m derivations.lab.analyse my_run.csv      # your own run (+ my_run.json)
    python -m derivations.lab.analyse my_run.csv --gain 1.5 --period 0.1 --reference 60
    python -m derivations.lab.analyse 実験1.csv --units time=ms,angle=deg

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
on stderr for long runs.  Exit status: 0 on success, 2 for bad input (one
line ``error: ...`` naming the file, line, field or option).

Everything printed, and the figures' words, are in Japanese with ``--lang ja``
or when the locale is Japanese (the first of ``LC_ALL``, ``LC_MESSAGES``,
``LANG`` that is set starts with ``ja``); ``--lang en`` insists on English.
The translations are in ``derivations/lab/locale/ja.po``
(:mod:`derivations.lab.messages`).
"""

from __future__ import annotations

import argparse
import contextlib
import io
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

from ..metrics import format_time, step_metrics
from .identification import IdentificationError, QualityWarning, identify
from .messages import LANGUAGES, Messages, display_width, language_from_environment, pad
from .runs import CLI_FLAGS, UNITS, RunFormatError, bundled_runs, load_run
from .servo_model import simulate_run

__all__ = ["main"]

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

#: Above this many rows in all (or this many bytes of files) progress is shown.
PROGRESS_ROWS = 50_000
PROGRESS_BYTES = 2_000_000
#: Most points drawn per curve in a figure (longer runs are thinned, keeping extremes).
FIGURE_POINTS = 4000


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2), in the language of ``messages``."""

    messages = Messages("en")

    def error(self, message):
        tr = self.messages
        m = re.fullmatch(r"argument (\S+): (.*)", message, re.S)
        text = tr.fill("argument {1}: {2}", m[1], tr.message(m[2])) if m else tr.message(message)
        self.exit(2, tr.fill("error: {1} (see --help)", text) + "\n")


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
        add_help=False,
        formatter_class=formatter,
    )
    p.messages = tr
    p._positionals.title = h("positional arguments")
    p._optionals.title = h("options")
    p.add_argument("-h", "--help", action="help", help=h("show this help message and exit"))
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
    p.add_argument("--no-figures", action="store_true", help=h("print only"))
    p.add_argument(
        "--strict", action="store_true", help=h("treat a failed quality check as an error")
    )
    p.add_argument(
        "--lang",
        choices=LANGUAGES,
        default=tr.language,
        help=h("language of the output (default: from LC_ALL, LC_MESSAGES or LANG)"),
    )
    return p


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

    def __init__(self, enabled: bool, tr: Messages):
        self.enabled = enabled
        self.tr = tr
        self.start = time.perf_counter()

    def __call__(self, text: str) -> None:
        """Show ``text`` (already in the output language)."""
        elapsed = time.perf_counter() - self.start
        if self.enabled or elapsed > 2.0:
            print(f"{PROG}: [{elapsed:5.1f} s] {text}...", file=sys.stderr, flush=True)

    def message(self, text: str) -> None:
        """Show a stage named by another module (translated)."""
        if self.enabled or time.perf_counter() - self.start > 2.0:
            self(self.tr.message(text))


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


def _distinct_names(runs, files) -> list:
    """Runs with distinct names: a repeated stem takes its folder's name as a prefix."""
    seen: dict = {}
    for i, f in enumerate(files):
        key = _identity(f)
        if key in seen:
            raise RunFormatError(
                f"{f}: given twice (arguments {seen[key] + 1} and {i + 1}); each run counts once"
            )
        seen[key] = i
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
    fig = run_figure(run, sim)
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


def _analyse(args, tr: Messages | None = None) -> int:
    tr = tr or Messages("en")
    files = list(args.files)
    tr.remember(*files, *(f.with_suffix(".json") for f in files if f.name))
    tr.remember(args.out, *(p for p in args.out.parents if str(p) not in (".", "/")))
    sizes = sum(f.stat().st_size for f in files if f.is_file())
    say = _Progress(sizes > PROGRESS_BYTES, tr)
    if not args.no_figures:
        _check_out(args.out)
    if files:
        meta = _metadata(args)
        runs = []
        for f in files:
            say(tr.fill("reading {1}", f))
            runs.append(load_run(f, meta, names=CLI_FLAGS))
            tr.remember_runs(runs[-1].name)
        runs = _distinct_names(runs, files)
    else:
        if args.units or any(
            v is not None for v in (args.gain, args.period, args.reference, args.log_interval)
        ):
            raise RunFormatError(
                "--gain, --period, --reference, --log-interval and --units apply to run files; "
                "give the files (without files the bundled runs are analysed as they are)"
            )
        runs = bundled_runs()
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
        print(tr.fill("{1}: warning: {2}", PROG, tr.message(text)), file=sys.stderr)
    if args.strict and ident.warnings:
        raise IdentificationError(
            f"{len(ident.warnings)} quality check(s) failed (--strict): {ident.warnings[0]}"
        )
    pngs, figures = {}, {}
    if not args.no_figures:
        for run in runs:
            say(tr.fill("drawing {1}", run.name))
            path = args.out / f"{run.name}.png"
            pngs[path] = _png(run, simulate_run(ident.model, run), tr)
            figures[run.name] = path
    lines = _report(runs, ident, figures, tr)
    _write_all(pngs)
    print("\n".join(lines))
    return 0


def _can_print_japanese() -> None:
    """Let a console that cannot show Japanese print escapes rather than fail."""
    for stream in (sys.stdout, sys.stderr):
        try:
            "日本語 ± · θ − …".encode(stream.encoding or "ascii")  # what the report prints
        except (LookupError, UnicodeEncodeError):
            with contextlib.suppress(AttributeError, ValueError):
                stream.reconfigure(errors="backslashreplace")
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
    except (RunFormatError, IdentificationError, FileNotFoundError, ValueError, TypeError) as exc:
        print(tr.fill(error, tr.message(str(exc))), file=sys.stderr)
    except OSError as exc:
        where = f"{exc.filename}: " if exc.filename else ""
        what = tr.text(exc.strerror) if exc.strerror else tr.message(str(exc))
        print(tr.fill(error, where + what), file=sys.stderr)
    except MemoryError:
        text = tr.text("out of memory (the runs are too long for this machine)")
        print(tr.fill(error, text), file=sys.stderr)
    except KeyboardInterrupt:
        print(tr.fill(error, tr.text("interrupted; nothing was written")), file=sys.stderr)
        return 130
    return 2


if __name__ == "__main__":
    sys.exit(main())
