"""servo-z-analyse on long runs: wall time and peak memory against the issue-12 targets.

Run with ``make bench`` (or ``.venv/bin/python bench/bench_lab.py``); writes
``bench/RESULTS_lab.md``.  Each run file is a step of the model identified on
the bundled runs (g = 1, T = 0.1 s, logged every sample, 0.02 deg sensor
noise, two decimals), 10^4 to 10^6 rows long; one more is logged every 0.1 s
at T = 0.02 s.  Each analysis runs in a fresh process (``python -m
derivations.lab.analyse FILE``), so the time includes the interpreter, the
imports, the prior (the bundled runs' model), reading the file and the
figure; the peak memory is the child's maximum resident set size.

Target (issue 12): 10^6 rows in < 10 s with < 500 MB, progress on stderr
for anything over a couple of seconds.
"""

from __future__ import annotations

import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from derivations.lab.identification import identify
from derivations.lab.runs import bundled_runs
from derivations.lab.servo_model import simulate

ROOT = Path(__file__).resolve().parents[1]

TARGET_SECONDS, TARGET_MB = 10.0, 500.0
# The peak RSS of children accumulates over every child waited for, so each
# case runs under a wrapper process that reports its own child's peak.
WRAPPER = """\
import resource, subprocess, sys, time
t = time.perf_counter()
p = subprocess.run(sys.argv[2:], capture_output=True, text=True, cwd=sys.argv[1])
dt = time.perf_counter() - t
peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
sys.stdout.write(f"{dt} {peak} {p.returncode}\\n" + p.stderr)
"""
CASES = [  # rows, period, log interval, figures
    (10_000, 0.1, 0.1, True),
    (100_000, 0.1, 0.1, True),
    (1_000_000, 0.1, 0.1, True),
    (1_000_000, 0.1, 0.1, False),
    (1_000_000, 0.02, 0.1, True),
]


def make_run(folder: Path, model, rows: int, period: float, log: float) -> Path:
    sim = simulate(
        model, 1.0, period, 60.0, (rows - 1) * log, log, angle_noise=0.02,
        rng=np.random.default_rng(1),
    )  # fmt: skip
    path = folder / f"run_{rows}_T{period:g}.csv"
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("time,voltage,angle,target\n")
        table = np.column_stack(
            [sim.time, np.round(sim.voltage, 2), np.round(sim.angle, 2), np.full(rows, 60)]
        )
        np.savetxt(fh, table, fmt=["%.10g", "%.2f", "%.2f", "%d"], delimiter=",")
    meta = {"gain": 1.0, "period": period, "reference": 60.0, "log_interval": log}
    path.with_suffix(".json").write_text(json.dumps(meta), encoding="utf-8")
    return path


def analyse(path: Path, out: Path, figures: bool) -> tuple[float, float, str, int]:
    """Seconds, peak MB, the stderr and the exit status of one analysis in a fresh process."""
    argv = [sys.executable, "-m", "derivations.lab.analyse", str(path)]
    argv += ["--out", str(out)] if figures else ["--no-figures"]
    proc = subprocess.run(
        [sys.executable, "-c", WRAPPER, str(ROOT), *argv],
        capture_output=True,
        text=True,
        timeout=600,
    )
    first, _, stderr = proc.stdout.partition("\n")
    seconds, peak, code = first.split()
    return float(seconds), float(peak), stderr, int(code)


def main() -> int:
    model = identify(bundled_runs()).model
    rows_out = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for rows, period, log, figures in CASES:
            path = make_run(folder, model, rows, period, log)
            size = path.stat().st_size / 1e6
            seconds, peak, stderr, code = analyse(path, folder / "fig", figures)
            progress = sum(1 for line in stderr.splitlines() if "] " in line)
            ok = code == 0 and (rows < 1_000_000 or (seconds < TARGET_SECONDS and peak < TARGET_MB))
            rows_out.append((rows, period, log, figures, size, seconds, peak, progress, code, ok))
            print(
                f"{rows:>9d} rows, T = {period:g} s, log {log:g} s, figures {figures!s:5s}: "
                f"{seconds:6.2f} s, {peak:6.0f} MB, {progress} progress lines, exit {code}"
                f"{'' if ok else '  <-- MISSES THE TARGET'}"
            )
            path.unlink()
    write_results(rows_out)
    return 0 if all(r[-1] for r in rows_out) else 1


def write_results(rows_out) -> None:
    lines = [
        "# servo-z-analyse on long runs",
        "",
        "Written by `bench/bench_lab.py` (`make bench`).  "
        f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, "
        f"{time.strftime('%Y-%m-%d')}.",
        "",
        "Each analysis is one fresh process (`python -m derivations.lab.analyse FILE`): the "
        "time includes start-up, imports, the prior (the bundled runs' model), reading the file "
        "and, where marked, the figure.  Target (issue 12): 10^6 rows in < 10 s and < 500 MB, "
        "with progress on stderr.",
        "",
        "| rows | T [s] | logged every [s] | figure | file [MB] | time [s] | peak memory [MB] "
        "| progress lines | target |",
        "|---:|---:|---:|---|---:|---:|---:|---:|---|",
    ]
    for rows, period, log, figures, size, seconds, peak, progress, code, ok in rows_out:
        target = "met" if ok and rows >= 1_000_000 else ("—" if ok else f"MISSED (exit {code})")
        lines.append(
            f"| {rows:,} | {period:g} | {log:g} | {'yes' if figures else 'no'} | {size:.1f} "
            f"| {seconds:.2f} | {peak:.0f} | {progress} | {target} |"
        )
    lines += [
        "",
        "Before issue 12: 10^5 rows took 65 s and 10^6 rows 7 min 29 s and about 1 GB, with no "
        "progress shown.  What changed: the loader parses with numpy in one pass (no per-row "
        "Python objects kept), the simulation loop runs on Python floats and stops once the "
        "loop is at rest (the rest of the run repeats its last sample), and a run longer than "
        "5000 rows is identified on its step and settling (four times the settling, at least "
        "1000 rows), its RMS error still over all rows; the figure draws at most about 4000 "
        "points per curve, keeping each bin's extremes.",
        "",
    ]
    (ROOT / "bench" / "RESULTS_lab.md").write_text("\n".join(lines), encoding="utf-8")


if __name__ == "__main__":
    sys.exit(main())
