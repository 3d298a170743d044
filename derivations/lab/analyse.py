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
"""

from __future__ import annotations

import argparse
import io
import math
import os
import sys
import tempfile
import time
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..metrics import format_time, step_metrics
from .identification import IdentificationError, QualityWarning, identify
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
    """argparse with one-line errors (exit status 2)."""

    def error(self, message):
        self.exit(2, f"error: {message} (see --help)\n")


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


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("files", nargs="*", type=Path, help="run CSV files (default: the bundled runs)")
    p.add_argument(
        "--out", type=Path, default=Path("build/analysis"), help="folder for the figures"
    )
    p.add_argument(
        "--gain", type=_number("positive"), help="controller gain g (overrides the metadata)"
    )
    p.add_argument("--period", type=_number("positive"), help="sampling period T [s]")
    p.add_argument("--reference", type=_number("nonzero"), help="step reference [deg]")
    p.add_argument("--log-interval", type=_number("positive"), help="time between logged rows [s]")
    p.add_argument(
        "--units",
        type=_units,
        action="append",
        help="units of the columns, e.g. time=ms,voltage=mV,angle=rad (overrides the sidecar)",
    )
    p.add_argument("--no-figures", action="store_true", help="print only")
    p.add_argument("--strict", action="store_true", help="treat a failed quality check as an error")
    return p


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

    def __init__(self, enabled: bool):
        self.enabled = enabled
        self.start = time.perf_counter()

    def __call__(self, text: str) -> None:
        elapsed = time.perf_counter() - self.start
        if self.enabled or elapsed > 2.0:
            print(f"{PROG}: [{elapsed:5.1f} s] {text}...", file=sys.stderr, flush=True)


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


def _png(run, sim) -> bytes:
    from ..presentation.figures import run_figure, style  # noqa: PLC0415  (matplotlib only when drawing)

    run, sim = _thin(run, sim)
    fig = run_figure(run, sim)
    buffer = io.BytesIO()
    with style():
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


def _report(runs, ident, figures: dict, args) -> list[str]:
    model = ident.model
    lines = ["Identified parameters (± one standard error):"]
    for key, title in PARAMETERS:
        if key in ident.estimates:
            e = ident.estimates[key]
            lines.append(f"  {title:36s} {e!s:>26s}   {e.method}")
    lines.append(
        f"  loop gain g·K_c·K_m = {model.loop_gain(1.0):.4g}·g [1/s]; "
        f"stable for g < {model.stable_gain_bound(1.0):.4g}/T"
    )
    if ident.windows:
        cut = ", ".join(f"{n}: first {k} rows" for n, k in ident.windows.items())
        lines.append(f"  long runs were identified on the step and its settling ({cut})")
    if ident.warnings:
        lines.append(
            f"  ! {len(ident.warnings)} quality check(s) failed: the numbers above may be wrong "
            "(see the warnings on stderr)"
        )
    lines.append("")
    width = max([22] + [len(r.name) for r in runs])
    lines.append(
        f"{'run':{width}s} {'g':>4s} {'T [s]':>6s} {'bound g':>8s} {'T_r [s]':>8s} {'T_s [s]':>14s}"
        f" {'overshoot %':>11s} {'e_ss [deg]':>14s} {'RMS [deg]':>9s}"
    )
    for run in runs:
        m = step_metrics(run.time, run.angle, run.reference, 0.05)
        lines.append(
            f"{run.name:{width}s} {run.gain:4.1f} {run.period:6g} {model.stable_gain_bound(run.period):8.3g}"
            f" {format_time(m.rise_time, run.log_interval, 4):>8s} {format_time(m.settling_time, digits=4):>14s}"
            f" {m.overshoot_percent:11.3g} {format_time(m.steady_state_error, digits=4):>14s} {ident.rms[run.name]:9.3g}"
        )
        if run.name in figures:
            lines.append(f"{'':{width}s} figure: {figures[run.name]}")
    return lines


def _analyse(args) -> int:
    files = list(args.files)
    sizes = sum(f.stat().st_size for f in files if f.is_file())
    say = _Progress(sizes > PROGRESS_BYTES)
    if not args.no_figures:
        _check_out(args.out)
    if files:
        meta = _metadata(args)
        runs = []
        for f in files:
            say(f"reading {f}")
            runs.append(load_run(f, meta, names=CLI_FLAGS))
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
    say.enabled = say.enabled or sum(len(r.time) for r in runs) > PROGRESS_ROWS
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", QualityWarning)
        if files:
            say("the prior: the model of the bundled runs")
            prior = identify(bundled_runs())
            ident = identify(runs, prior=prior, progress=say)
        else:
            ident = identify(runs, progress=say)
    for text in ident.warnings:
        print(f"{PROG}: warning: {text}", file=sys.stderr)
    if args.strict and ident.warnings:
        raise IdentificationError(
            f"{len(ident.warnings)} quality check(s) failed (--strict): {ident.warnings[0]}"
        )
    pngs, figures = {}, {}
    if not args.no_figures:
        for run in runs:
            say(f"drawing {run.name}")
            path = args.out / f"{run.name}.png"
            pngs[path] = _png(run, simulate_run(ident.model, run))
            figures[run.name] = path
    lines = _report(runs, ident, figures, args)
    _write_all(pngs)
    print("\n".join(lines))
    return 0


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        return _analyse(args)
    except (RunFormatError, IdentificationError, FileNotFoundError, ValueError, TypeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
    except OSError as exc:
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"error: {where}{exc.strerror or exc}", file=sys.stderr)
    except MemoryError:
        print("error: out of memory (the runs are too long for this machine)", file=sys.stderr)
    except KeyboardInterrupt:
        print("error: interrupted; nothing was written", file=sys.stderr)
        return 130
    return 2


if __name__ == "__main__":
    sys.exit(main())
