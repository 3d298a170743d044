"""Analyse measured run files: metrics, identified parameters and a figure each.

Usage::

    python -m derivations.lab.analyse                 # the six bundled runs
    python -m derivations.lab.analyse my_run.csv      # your own run (+ my_run.json)
    python -m derivations.lab.analyse my_run.csv --gain 1.5 --period 0.1 --reference 60

A run is a CSV (``time,voltage,angle[,target]``) with a JSON sidecar of the
same stem (see :mod:`derivations.lab.runs`); ``--gain``, ``--period``,
``--reference`` and ``--log-interval`` supply or override its metadata.
Parameters that a user's runs cannot determine (e.g. the computation delay
from a run logged every 0.1 s at T = 0.02 s) are taken from the model
identified on the bundled runs, and marked "prior".  Figures go to
``--out`` (default ``build/analysis``), one PNG per run.  Exit status: 0 on
success, 2 for bad input (the message names file and line).
"""

from __future__ import annotations

import argparse
import io
import sys
from pathlib import Path

from .._atomic import write_bytes_atomically
from ..metrics import format_time, step_metrics
from .identification import identify
from .runs import RunFormatError, bundled_runs, load_run
from .servo_model import simulate_run

__all__ = ["main"]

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


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m derivations.lab.analyse", description=__doc__.split("\n\n")[0]
    )
    p.add_argument("files", nargs="*", type=Path, help="run CSV files (default: the bundled runs)")
    p.add_argument(
        "--out", type=Path, default=Path("build/analysis"), help="folder for the figures"
    )
    p.add_argument("--gain", type=float, help="controller gain g (overrides the metadata)")
    p.add_argument("--period", type=float, help="sampling period T [s]")
    p.add_argument("--reference", type=float, help="step reference [deg]")
    p.add_argument("--log-interval", type=float, help="time between logged rows [s]")
    p.add_argument("--no-figures", action="store_true", help="print only")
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
    return given or None  # a missing log_interval defaults to the period (in the loader)


def _save(fig, path: Path) -> None:
    """Write the PNG atomically, so a failed run leaves no half-written figure."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=150, metadata={"Software": None})
    write_bytes_atomically(path, buffer.getvalue())


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        if args.files:
            meta = _metadata(args)
            runs = [load_run(f, meta) for f in args.files]
            prior = identify(bundled_runs())
            ident = identify(runs, prior=prior)
        else:
            runs = bundled_runs()
            ident = identify(runs)
    except (RunFormatError, FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    model = ident.model
    print("Identified parameters (± one standard error):")
    for key, title in PARAMETERS:
        if key in ident.estimates:
            e = ident.estimates[key]
            print(f"  {title:36s} {e!s:>26s}   {e.method}")
    print(
        f"  loop gain g·K_c·K_m = {model.loop_gain(1.0):.4g}·g [1/s]; "
        f"stable for g < {model.stable_gain_bound(1.0):.4g}/T"
    )
    print()
    print(
        f"{'run':22s} {'g':>4s} {'T [s]':>6s} {'bound g':>8s} {'T_r [s]':>8s} {'T_s [s]':>14s}"
        f" {'overshoot %':>11s} {'e_ss [deg]':>14s} {'RMS [deg]':>9s}"
    )
    for run in runs:
        m = step_metrics(run.time, run.angle, run.reference, 0.05)
        print(
            f"{run.name:22s} {run.gain:4.1f} {run.period:6g} {model.stable_gain_bound(run.period):8.3g}"
            f" {format_time(m.rise_time, run.log_interval, 4):>8s} {format_time(m.settling_time, digits=4):>14s}"
            f" {m.overshoot_percent:11.3g} {format_time(m.steady_state_error, digits=4):>14s} {ident.rms[run.name]:9.3g}"
        )
        if not args.no_figures:
            from ..presentation.figures import run_figure, style  # noqa: PLC0415  (matplotlib only when drawing)

            fig = run_figure(run, simulate_run(model, run))
            path = args.out / f"{run.name}.png"
            with style():
                _save(fig, path)
            print(f"{'':22s} figure: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
