"""Fractional-delay ZOH of the plants of RESULTS_plants.md and the report loop's bound (issue 21).

Each case runs in a fresh interpreter (no SymPy cache, no refined ``CRootOf``
left over from an earlier case), three times; the table gives the median
wall time and the median CPU time of the process (the CPU time is what a
quiet machine's wall time would be: on a loaded machine the wall time
counts the other processes too).  Targets: < 2 s each.

Every result is checked against a reference that shares no code with the
library: the pulse response of ZOH + G(s) e^{-lam T s} from the state-space
model at 50 digits (``tests.references.fractional_zoh_reference``, one
augmented-matrix exponential per interval in mpmath), target 1e-25; the
bound against symbolic ``lam`` is compared with the closed form at 20 values.

Run from the repository's top folder::

    python -m bench.bench_fractional_delay                 # this checkout
    python -m bench.bench_fractional_delay --before /path/to/older/checkout

``--before`` times the same cases with ``PYTHONPATH`` set to the other
checkout (e.g. a worktree of the commit before a speed fix) and writes both
columns.  Writes ``bench/RESULTS_fractional_delay.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
from pathlib import Path

import mpmath
import sympy as sp

ROOT = Path(__file__).resolve().parents[1]
T = sp.Rational(1, 10)
FRACTIONS = (sp.Rational(1, 2), sp.Rational(1, 4))
TIMEOUT = 300

#: the plants of bench/RESULTS_plants.md (their names, as there; the child builds them)
PLANT_NAMES = [
    "1/((s+1)(s+100)(s+1000)) (stiff)",
    "s/(s^2+2s+2)^3 (repeated pair)",
    "1/(s^4+s+1) (irreducible quartic)",
    "1/(s^5+2s+1) (irreducible quintic)",
    "(s+3)/((s+1)(s^2+s+1)(s^3+2s+5)) (order 6)",
    "1/(s^6+s+1) (irreducible sextic)",
]

_CHILD = r"""
import json, sys, time
import mpmath
import sympy as sp
case, index, lam = sys.argv[1], int(sys.argv[2]), sp.Rational(sys.argv[3])
s, z = sp.symbols("s z")
T = sp.Rational(1, 10)
from derivations import zoh_discretize
from derivations.fractional_delay import derived_fractional_gain_bound, fractional_gain_bound
if case == "zoh":
    G = [
        1 / ((s + 1) * (s + 100) * (s + 1000)),
        s / (s**2 + 2 * s + 2) ** 3,
        1 / (s**4 + s + 1),
        1 / (s**5 + 2 * s + 1),
        (s + 3) / ((s + 1) * (s**2 + s + 1) * (s**3 + 2 * s + 5)),
        1 / (s**6 + s + 1),
    ][index]
    wall, cpu = time.perf_counter(), time.process_time()
    try:
        Gz = zoh_discretize(G * sp.exp(-lam * T * s), s, z, T)
    except Exception as exc:
        Gz = "refused: " + type(exc).__name__
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    if isinstance(Gz, str):
        check = Gz
    else:
        from tests.references import fractional_zoh_reference, series
        with mpmath.workdps(50):
            ours = series(Gz, z, 20)
            ref = fractional_zoh_reference(G, s, T, lam, 20, whole=0)
            check = mpmath.nstr(max(abs(a - b) / max(1, abs(b)) for a, b in zip(ours, ref)), 2)
else:
    lam_symbol = sp.Symbol("lam", nonnegative=True)
    wall, cpu = time.perf_counter(), time.process_time()
    bound = derived_fractional_gain_bound(lam_symbol)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    values = [sp.Rational(k, 20) for k in range(20)]
    agree = all(bound.subs(lam_symbol, v) == fractional_gain_bound(v) for v in values)
    check = f"`{bound}` | {agree}"
print(json.dumps({"wall": wall, "cpu": cpu, "check": check}))
"""


def run(checkout: Path, case: str, index: int, lam, repeats: int = 3):
    """Median wall and CPU time of ``repeats`` fresh processes, and the last check."""
    env = dict(os.environ, PYTHONPATH=f"{checkout}{os.pathsep}{ROOT}")
    walls, cpus, result = [], [], None
    for _ in range(repeats):
        try:
            done = subprocess.run(
                [sys.executable, "-c", _CHILD, case, str(index), str(lam)],
                cwd=checkout,
                env=env,
                capture_output=True,
                text=True,
                timeout=TIMEOUT,
                check=True,
            )
        except subprocess.TimeoutExpired:
            return None, None, f"no result within {TIMEOUT} s"
        data = json.loads(done.stdout.strip().splitlines()[-1])
        walls.append(data["wall"])
        cpus.append(data["cpu"])
        result = data["check"]
    return statistics.median(walls), statistics.median(cpus), result


def _seconds(timing) -> str:
    wall, cpu, check = timing
    if wall is None:
        return check or "—"
    if check.startswith("refused"):
        return "refused (NotExactError)"
    return f"{wall:.2f} s ({cpu:.2f} s CPU)"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", type=Path, help="an older checkout to time the same cases in")
    args = parser.parse_args(argv)
    rows = []
    for index, name in enumerate(PLANT_NAMES):
        for lam in FRACTIONS:
            before = run(args.before, "zoh", index, lam) if args.before else (None, None, "")
            after = run(ROOT, "zoh", index, lam)
            error = "—" if after[2].startswith(("refused", "no result")) else after[2]
            rows.append(f"| {name} | {lam} | {_seconds(before)} | {_seconds(after)} | {error} |")
            print(rows[-1], flush=True)
    before = run(args.before, "bound", 0, 0) if args.before else (None, None, "")
    after = run(ROOT, "bound", 0, 0)
    bound_row = f"| {_seconds(before)} | {_seconds(after)} | {after[2]} |"
    print(bound_row, flush=True)
    lines = [
        "# Fractional-delay ZOH and the report loop's bound against λ (issue 21)",
        "",
        f"Generated by `python -m bench.bench_fractional_delay`: Python "
        f"{platform.python_version()}, sympy {sp.__version__}, mpmath {mpmath.__version__}, "
        f"{platform.machine()}, {os.cpu_count()} cores shared with other jobs (load average "
        f"{os.getloadavg()[0]:.1f} at the end). Each time is the median of 3 fresh processes: "
        "wall time and, in brackets, the process's CPU time (what a quiet machine's wall time "
        "would be; on a loaded machine the wall time counts the other jobs too). Target: < 2 s "
        "each. T = 0.1 s, delay λT. The error is the largest relative error of the first 20 "
        "samples of the pulse response against the state-space reference at 50 digits "
        "(augmented-matrix exponentials in mpmath, sharing no code with the library; "
        "target 1e-25).",
        "",
        "| plant | λ | before | after | error vs 50-digit reference |",
        "|---|---|---|---|---|",
        *rows,
        "",
        "## The report's loop: the bound on gT against a symbolic λ, derived from Jury's conditions",
        "",
        "| before | after | result | equals the closed form at λ = 0, 1/20, …, 19/20 |",
        "|---|---|---|---|",
        bound_row,
    ]
    out = ROOT / "bench" / "RESULTS_fractional_delay.md"
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {out.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
