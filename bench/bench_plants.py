"""The pipeline on real plants: timings against the targets, values against references.

Run with ``make bench`` (or ``.venv/bin/python bench/bench_plants.py``);
writes ``bench/RESULTS_plants.md``.  Each time is the median of 3 calls with
a cleared SymPy cache.  Every result is checked by a method that shares no
code with the library:

* step responses: the closed form evaluated to 40 digits
  (``evaluate_sequence``) against the power-series recursion of Y(z) in
  mpmath, k = 0..39, target error 1e-25;
* stable gain sets: the upper bound against bisection (100 halvings from +-1e-6) on the
  largest root modulus from ``mpmath.polyroots`` at 60 digits, target 1e-20
  (relative);
* ZOH: the pulse response of the derived G(z) (its series) against the
  state-space reference ``h(k) = C Phi^(k-1) Gamma`` with ``Phi, Gamma``
  from one matrix exponential at 50 digits (mpmath.expm), target 1e-25.

Targets (issue 11): step response and stable set of each loop < 1 s; ZOH of
numeric plants up to order 6 < 2 s; the report's loop with 2 and 3 samples
of delay, symbolic g and T, in closed form < 2 s.
"""

from __future__ import annotations

import platform
import statistics
import sys
import time
from pathlib import Path

import mpmath
import sympy as sp
from sympy.core.cache import clear_cache

from derivations import (
    characteristic_polynomial,
    closed_loop,
    evaluate_sequence,
    stable_interval,
    step_response,
    zoh_discretize,
)

ROOT = Path(__file__).resolve().parents[1]

s, z = sp.symbols("s z")
k = sp.Symbol("k", integer=True, nonnegative=True)
g, T, K = sp.symbols("g T K", positive=True)
N = 40


def timed(fn, repeats=3):
    times, result = [], None
    for _ in range(repeats):
        clear_cache()
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def series(F, n, dps=50):
    """First n coefficients of F(z) = sum f(k) z^-k by long division (mpmath)."""
    num, den = sp.fraction(sp.cancel(sp.together(F)))
    a = [mpmath.mpmathify(sp.N(c, dps + 10)) for c in sp.Poly(den, z).all_coeffs()]
    nd = len(a) - 1
    b = [mpmath.mpf(0)] * (nd + 1)
    for (i,), c in sp.Poly(num, z).terms():
        b[nd - i] = mpmath.mpmathify(sp.N(c, dps + 10))
    out = []
    for m in range(n):
        acc = (b[m] if m < len(b) else 0) - sum(a[j] * out[m - j] for j in range(1, min(m, nd) + 1))
        out.append(acc / a[0])
    return out


def step_error(H, y):
    with mpmath.workdps(50):
        ref = series(H * z / (z - 1), N)
        vals = evaluate_sequence(y, k, range(N), dps=40)
        return max(abs(_mp(v) - r) for v, r in zip(vals, ref))


def _mp(value):
    """A SymPy number as an mpmath number at the working precision (no float on the way)."""
    re, im = sp.sympify(value).as_real_imag()
    return mpmath.mpc(mpmath.mpf(str(sp.N(re, 50))), mpmath.mpf(str(sp.N(im, 50))))


def radius(chi, value):
    coeffs = [mpmath.mpmathify(sp.N(c.subs(K, value), 70)) for c in sp.Poly(chi, z).all_coeffs()]
    return max(abs(r) for r in mpmath.polyroots(coeffs, maxsteps=300, extraprec=300))


def bisection_error(chi, bound):
    with mpmath.workdps(60):
        b = mpmath.mpmathify(sp.N(bound, 60))
        lo, hi = b * (1 - mpmath.mpf("1e-6")), b * (1 + mpmath.mpf("1e-6"))
        for _ in range(100):  # 1e-6 * 2^-100 < 1e-36
            mid = (lo + hi) / 2
            if radius(chi, sp.Float(mid, 60)) < 1:
                lo = mid
            else:
                hi = mid
        return abs((lo + hi) / 2 - b) / b


def zoh_reference_error(G, Tv, Gz):
    """Pulse response of Gz against the state-space ZOH of G at 50 digits."""
    num, den = sp.fraction(sp.cancel(sp.together(G)))
    den_c = sp.Poly(den, s).all_coeffs()
    lead = den_c[0]
    a = [c / lead for c in den_c[1:]]
    n = len(a)
    b = [c / lead for c in sp.Poly(num, s).all_coeffs()]
    b = [0] * (n + 1 - len(b)) + b  # numerator padded to degree n
    d0 = b[0]
    c_row = [b[n - i] - d0 * (a[n - 1 - i] if i < n else 0) for i in range(n)]
    with mpmath.workdps(50):
        A = mpmath.zeros(n + 1, n + 1)
        for i in range(n - 1):
            A[i, i + 1] = 1
        for i in range(n):
            A[n - 1, i] = -mpmath.mpmathify(sp.N(a[n - 1 - i], 60))
        A[n - 1, n] = 1  # the input enters the last state
        M = mpmath.expm(A * mpmath.mpmathify(sp.N(Tv, 60)))
        Phi = M[:n, :n]
        Gamma = M[:n, n]
        C = mpmath.matrix([[mpmath.mpmathify(sp.N(c, 60)) for c in c_row]])
        h = [mpmath.mpmathify(sp.N(d0, 60))]
        x = Gamma
        for _ in range(1, 20):
            h.append((C * x)[0])
            x = Phi * x
        ref = series(Gz, 20)
        return max(abs(p - q) / max(1, abs(q)) for p, q in zip(ref, h))


R10 = sp.Rational(1, 10)

LOOPS = [
    ("2/(s(0.2s+1)), T = 0.1 s, d = 1", 2 / (s * (s / 5 + 1)), sp.Rational(1, 10), 1),
    ("K/(s(s+1)), T = 1 s, d = 0", 1 / (s * (s + 1)), 1, 0),
    ("K/(s(s+1)), T = 1 s, d = 1", 1 / (s * (s + 1)), 1, 1),
    ("K/(s(s+1)), T = 1 s, d = 2", 1 / (s * (s + 1)), 1, 2),
    (
        "DC motor 50/(s(0.1s+1)(0.01s+1)), T = 0.01 s, d = 1",
        50 / (s * (s / 10 + 1) * (s / 100 + 1)),
        sp.Rational(1, 100),
        1,
    ),
    # found by the property tests (tests/test_real_plants.py): minutes and 33 s before
    ("1/(s(s+1)(s+2)(s+3)), T = 0.1 s, d = 1", 1 / (s * (s + 1) * (s + 2) * (s + 3)), R10, 1),
    (
        "(2s+2)/(s(s/2+1)(s^2+2s+4)), T = 0.1 s, d = 1",
        (2 * s + 2) / (s * (s / 2 + 1) * (s**2 + 2 * s + 4)),
        R10,
        1,
    ),
]

PLANTS = [
    ("1/((s+1)(s+100)(s+1000)) (stiff)", 1 / ((s + 1) * (s + 100) * (s + 1000))),
    ("s/(s^2+2s+2)^3 (repeated pair)", s / (s**2 + 2 * s + 2) ** 3),
    ("1/(s^4+s+1) (irreducible quartic)", 1 / (s**4 + s + 1)),
    ("1/(s^5+2s+1) (irreducible quintic)", 1 / (s**5 + 2 * s + 1)),
    (
        "(s+3)/((s+1)(s^2+s+1)(s^3+2s+5)) (order 6)",
        (s + 3) / ((s + 1) * (s**2 + s + 1) * (s**3 + 2 * s + 5)),
    ),
    ("1/(s^6+s+1) (irreducible sextic)", 1 / (s**6 + s + 1)),
]


def main() -> int:
    lines = [
        "# servo-z on real plants (issue 11)",
        "",
        f"Generated by `bench/bench_plants.py`: Python {platform.python_version()}, "
        f"sympy {sp.__version__}, mpmath {mpmath.__version__}, {platform.machine()}. "
        "Median of 3 calls, cleared SymPy cache. References share no code with the library.",
        "",
        "## Loops: closed-form step response and stable gain set (target < 1 s each)",
        "",
        "| loop | step response | error vs recursion | stable set | K_max | rel. error vs bisection |",
        "|---|---|---|---|---|---|",
    ]
    for name, G, Tv, d in LOOPS:
        Gz = zoh_discretize(G, s, z, Tv, delay=d)
        gain = sp.Rational(1, 2) if name.startswith("K/") else 1
        H = closed_loop(gain, Gz, z)
        t_step, y = timed(lambda H=H: step_response(H, z, k))
        chi = characteristic_polynomial(K, Gz, z)
        t_set, S = timed(lambda chi=chi: stable_interval(chi, z, K))
        lines.append(
            f"| {name} | {t_step:.3f} s | {mpmath.nstr(step_error(H, y), 2)} | {t_set:.3f} s "
            f"| {sp.N(S.end, 20)} | {mpmath.nstr(bisection_error(chi, S.end), 2)} |"
        )
        print(lines[-1], flush=True)
    lines += [
        "",
        "## ZOH of numeric plants (target < 2 s each), T = 0.1 s",
        "",
        "| plant | time | max rel. error of the pulse response vs state-space expm (50 digits) |",
        "|---|---|---|",
    ]
    for name, G in PLANTS:
        t, Gz = timed(lambda G=G: zoh_discretize(G, s, z, sp.Rational(1, 10)))
        lines.append(
            f"| {name} | {t:.3f} s | {mpmath.nstr(zoh_reference_error(G, sp.Rational(1, 10), Gz), 2)} |"
        )
        print(lines[-1], flush=True)
    lines += [
        "",
        "## The report's loop with more delay, symbolic g and T (target < 2 s)",
        "",
        "| delay | time | form | error vs recursion at g = 1, T = 1/10 |",
        "|---|---|---|---|",
    ]
    for d in (2, 3):
        H = g * T / (z ** (d + 1) - z**d + g * T)
        t, y = timed(lambda H=H: step_response(H, z, k))
        err = step_error(
            H.subs({g: 1, T: sp.Rational(1, 10)}), y.subs({g: 1, T: sp.Rational(1, 10)})
        )
        form = (
            "Piecewise: " + ", ".join(str(c) for _, c in y.args)
            if isinstance(y, sp.Piecewise)
            else "plain"
        )
        lines.append(f"| {d} | {t:.3f} s | {form} | {mpmath.nstr(err, 2)} |")
        print(lines[-1], flush=True)
    (ROOT / "bench" / "RESULTS_plants.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    print("wrote bench/RESULTS_plants.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
