"""Timings of the derivations core on the report's loop (not a test).

Run with ``make bench`` (or ``.venv/bin/python bench/bench_core.py``).  Each
figure is the median of several runs in a fresh SymPy cache, so that
SymPy's memoisation does not hide the real cost.  Targets (issue 2): each
function on the report's loop with symbolic g, T under 0.5 s; ``inverse_z``
of the two-sample-delay step response at numeric gT under 1 s.
"""

from __future__ import annotations

import platform
import statistics
import subprocess
import sys
import time

import sympy as sp
from sympy.core.cache import clear_cache

from derivations import (
    bilinear,
    characteristic_polynomial,
    closed_loop,
    hurwitz_minors,
    inverse_z,
    jury_conditions,
    routh_array,
    stable_interval,
    step_response,
    zoh_discretize,
)

s, z, w = sp.symbols("s z w")
k = sp.Symbol("k", integer=True, nonnegative=True)
g, T = sp.symbols("g T", positive=True)
DELAYED = T / (z**2 - z)
CHI = z**2 - z + g * T
H = g * T / (z**2 - z + g * T)


def median_time(fn, repeats=5):
    times = []
    for _ in range(repeats):
        clear_cache()
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


CASES = [
    ("zoh_discretize(1/s, delay=1)", lambda: zoh_discretize(1 / s, s, z, T, delay=1), 0.5),
    ("closed_loop", lambda: closed_loop(g, DELAYED, z), 0.5),
    ("characteristic_polynomial", lambda: characteristic_polynomial(g, DELAYED, z), 0.5),
    ("jury_conditions", lambda: jury_conditions(CHI, z), 0.5),
    ("bilinear (report map)", lambda: bilinear(CHI, z, w, mapping="report"), 0.5),
    ("routh_array", lambda: routh_array(bilinear(CHI, z, w), w), 0.5),
    ("hurwitz_minors", lambda: hurwitz_minors(bilinear(CHI, z, w), w), 0.5),
    ("stable_interval", lambda: stable_interval(CHI, z, g), 0.5),
    ("inverse_z (impulse)", lambda: inverse_z(H, z, k), 0.5),
    ("step_response (all regimes)", lambda: step_response(H, z, k), 0.5),
    (
        "step_response, d=2, gT=1/4 (cubic)",
        lambda: step_response(sp.Rational(1, 4) / (z**3 - z**2 + sp.Rational(1, 4)), z, k),
        1.0,
    ),
    ("stable_interval, d=10", lambda: stable_interval(z**10 * (z - 1) + g * T, z, g), None),
    (
        "zoh_discretize K/(s(tau s+1)) symbolic",
        lambda: zoh_discretize(
            sp.Symbol("K", positive=True) / (s * (sp.Symbol("tau", positive=True) * s + 1)), s, z, T
        ),
        None,
    ),
]


IMPORT_TARGET = 0.35  # seconds, issue 10
HEAVY = ("scipy", "matplotlib", "control")


def import_time(repeats: int = 7) -> tuple[float, list[str]]:
    """Median wall time of ``import derivations`` in a fresh interpreter, and heavy modules loaded.

    Measured inside the child (perf_counter around the import), so the
    interpreter's own start-up is not counted.
    """
    code = (
        "import sys, time; t = time.perf_counter(); import derivations; "
        "dt = time.perf_counter() - t; "
        f"print(dt, *[m for m in {HEAVY!r} if m in sys.modules])"
    )
    times, heavy = [], set()
    for _ in range(repeats):
        out = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        )
        first, *loaded = out.stdout.split()
        times.append(float(first))
        heavy.update(loaded)
    return statistics.median(times), sorted(heavy)


def main() -> int:
    seconds, heavy = import_time()
    flag = "ok" if seconds <= IMPORT_TARGET and not heavy else "SLOW"
    print(
        f"{'import derivations':45s} {seconds:10.3f} {IMPORT_TARGET:8.2f} {flag}"
        f"  (loads {', '.join(heavy) if heavy else 'none of scipy, matplotlib, control'})"
    )
    print(
        f"servo-z core benchmark  python {platform.python_version()}  sympy {sp.__version__}  "
        f"{platform.machine()}"
    )
    print(f"{'case':45s} {'median [s]':>10s} {'target':>8s}")
    late = 0
    for name, fn, target in CASES:
        t = median_time(fn)
        flag = "" if target is None else ("ok" if t < target else "SLOW")
        late += flag == "SLOW"
        print(f"{name:45s} {t:10.3f} {'' if target is None else f'{target:.1f}':>8s} {flag}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
