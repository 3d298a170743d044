"""``python -m derivations``: derive the seed report's results and print them.

This is the project's main job until the handout build exists: every result
of the report's theory section, derived from scratch.
"""

from __future__ import annotations

import sys
import time

import sympy as sp

from . import (
    bilinear,
    characteristic_polynomial,
    closed_loop,
    hurwitz_minors,
    jury_conditions,
    stable_interval,
    step_response,
    zoh_discretize,
)
from .servo_loop.delay import gain_bound_closed_form, stable_gain_interval


def main() -> int:
    start = time.perf_counter()
    s, z, w = sp.symbols("s z w")
    k = sp.Symbol("k", integer=True, nonnegative=True)
    g, T = sp.symbols("g T", positive=True)
    rows = []
    plant = zoh_discretize(1 / s, s, z, T)
    delayed = zoh_discretize(1 / s, s, z, T, delay=1)
    rows.append(("(2)  ZOH of 1/s", plant))
    rows.append(("(3)  with one sample of delay", sp.factor(delayed)))
    rows.append(("(4)  closed loop", closed_loop(g, delayed, z)))
    chi = characteristic_polynomial(g, delayed, z)
    rows.append(("(6)  characteristic polynomial", chi))
    rows.append(("     Jury conditions", [sp.simplify(c) for c in jury_conditions(chi, z)]))
    report_w = bilinear(chi, z, w, mapping="report")
    rows.append(("(8)  w-plane, report's map", sp.collect(report_w, w)))
    rows.append(("     Hurwitz minors", hurwitz_minors(report_w, w)))
    rows.append(("(5)  stable gains", stable_interval(chi, z, g)))
    for d in range(4):
        rows.append((f"     delay d = {d}: stable gains", stable_gain_interval(d, z, g, T)))
        rows.append(("     closed form 2 sin(pi/(2(2d+1)))/T", gain_bound_closed_form(d, T)))
    rows.append(("(10) step response theta(k)/r", step_response(closed_loop(g, delayed, z), z, k)))
    for label, value in rows:
        print(f"{label}:\n    {value}")
    print(f"derived in {time.perf_counter() - start:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
