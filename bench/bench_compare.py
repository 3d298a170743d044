"""servo-z side by side with the tools users would otherwise pick (not a test).

    make bench-compare                  # full run, writes bench/RESULTS.md
    .venv/bin/python bench/bench_compare.py --quick   # smoke run, prints only

Measured in one run on one machine; ratios are reported because the
machines are noisy.  Sections:

1. symbolic: ``step_response`` / ``zoh_discretize`` against lcapy 1.26
   (``IZT``; its ZOH workaround: inverse Laplace of G/s, sampled by hand,
   ``ZT``, times 1 - 1/z), each result checked against the recursion;
2. numeric: the closed form evaluated with numpy against
   ``control.forced_response`` and ``scipy.signal.dlsim``, 10^3...10^6 samples,
   errors against 40-digit mpmath values of the closed form;
3. stability map: 1000 x 1000 (g, T) grid from the exact interval of
   ``stable_interval`` against numeric roots per grid point;
4. handouts: the full build against ``jupyter nbconvert --to pdf`` (xelatex,
   when installed), and notebook execution against the floor (a kernel that
   runs only each notebook's import cell).
"""

from __future__ import annotations

import argparse
import datetime as dt
import importlib.metadata as md
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mpmath
import numpy as np
import sympy as sp
from sympy.core.cache import clear_cache

from derivations import stable_interval, step_response, zoh_discretize
from tests.references import series_coefficients

ROOT = Path(__file__).resolve().parents[1]

z, s = sp.symbols("z s")
k = sp.Symbol("k", integer=True, nonnegative=True)
g, T, K, tau = sp.symbols("g T K tau", positive=True)


def max_error(seq_fn, truth) -> float:
    """Largest |closed form - truth| over the samples; inf if any sample is NaN or infinite."""
    worst = 0.0
    for i, v in enumerate(truth):
        try:
            got = complex(sp.N(seq_fn(i), 30))
        except (TypeError, ValueError, ZeroDivisionError):
            return float("inf")
        err = abs(got - complex(sp.N(v, 30)))
        if not np.isfinite(err):
            return float("inf")  # e.g. 0/0 at a repeated pole reached through symbols
        worst = max(worst, err)
    return worst


def is_exact(expr) -> bool:
    return not any(isinstance(a, sp.Float) for a in sp.preorder_traversal(expr))


# ---------------------------------------------------------------- 1. symbolic


def lcapy_izt(F: sp.Expr):
    import lcapy  # noqa: PLC0415

    X = lcapy.expr(str(F))
    return X.IZT().sympy


def lcapy_sequence(result, subs):
    expr = result
    for sym in list(expr.free_symbols):
        if sym.name in {str(key) for key in subs}:
            expr = expr.subs(sym, next(v for key, v in subs.items() if str(key) == sym.name))
    free_n = [sym for sym in expr.free_symbols if sym.name == "n"]
    return lambda i: expr.subs(free_n[0], i) if free_n else expr


def servo_sequence(result, subs):
    expr = result.subs(subs)
    return lambda i: expr.subs(k, i)


SYMBOLIC_CASES = [
    # name, X(z) with symbols g, T, values used for the check
    (
        "report loop, symbolic g, T",
        g * T / (z**2 - z + g * T) * z / (z - 1),
        {g: sp.Rational(1, 2), T: sp.Rational(1, 5)},
    ),
    (
        "report loop, gT = 1/10",
        sp.Rational(1, 10) / (z**2 - z + sp.Rational(1, 10)) * z / (z - 1),
        {},
    ),
    (
        "repeated pole gT = 1/4",
        sp.Rational(1, 4) / (z**2 - z + sp.Rational(1, 4)) * z / (z - 1),
        {},
    ),
    (
        "repeated pole via symbols, g = 1/(4T)",
        g * T / (z**2 - z + g * T) * z / (z - 1),
        {g: sp.Rational(5, 4), T: sp.Rational(1, 5)},
    ),
    (
        "two-sample delay, gT = 1/4 (cubic)",
        sp.Rational(1, 4) / (z**3 - z**2 + sp.Rational(1, 4)) * z / (z - 1),
        {},
    ),
    (
        "two-sample delay, symbolic g, T",
        g * T / (z**3 - z**2 + g * T) * z / (z - 1),
        {g: sp.Rational(1, 2), T: sp.Rational(1, 5)},
    ),
]


TIMEOUT = 120  # seconds per call


def _measure(run, check, repeats):
    """(median seconds, exact, correct, error, note) over ``repeats`` fresh processes.

    Each call runs in its own forked child with a cleared SymPy cache, so no
    tool profits from its own memo of an earlier repeat (lcapy caches its
    transforms); a tool that hangs or fails is reported, not waited for.
    """
    results = []
    for _ in range(repeats):
        results.append(_in_child(lambda: _once(run, check)))
        if results[-1][4]:
            return results[-1]
    seconds = statistics.median(r[0] for r in results)
    return (seconds,) + results[-1][1:]


def _once(run, check):
    try:
        clear_cache()
        start = time.perf_counter()
        result = run()
        seconds = time.perf_counter() - start
        err = check(result)
        return seconds, is_exact(result), err < 1e-12, err, ""
    except Exception as exc:  # noqa: BLE001  (a peer's failure is a result)
        return float("nan"), False, False, float("nan"), f"{type(exc).__name__}: {str(exc)[:60]}"


def _in_child(job):
    """Run ``job()`` in a forked process; a tool that hangs is reported, not waited for."""
    import multiprocessing as mp  # noqa: PLC0415

    ctx = mp.get_context("fork")
    queue = ctx.Queue()
    proc = ctx.Process(target=lambda: queue.put(job()))
    proc.start()
    proc.join(TIMEOUT)
    if proc.is_alive():
        proc.kill()
        proc.join()
        return float("nan"), False, False, float("nan"), f"no result within {TIMEOUT} s"
    return (
        queue.get() if not queue.empty() else (float("nan"), False, False, float("nan"), "crashed")
    )


def bench_symbolic(quick: bool):
    try:
        import lcapy  # noqa: F401, PLC0415  (imported once here, so no child times the import)
    except ImportError:
        pass
    rows = []
    cases = SYMBOLIC_CASES[:2] if quick else SYMBOLIC_CASES
    repeats = 1 if quick else 3
    for name, X, values in cases:
        truth = series_coefficients(X.subs(values), z, 25)  # exact long division in 1/z
        entry = {"case": name}
        for tool, run, seq in (
            ("servo-z", lambda: step_response(X * (z - 1) / z, z, k), servo_sequence),
            ("lcapy", lambda: lcapy_izt(X), lcapy_sequence),
        ):

            def check(result, seq=seq):
                return max_error(seq(result, values), truth)

            entry[tool] = _measure(run, check, repeats)
            print(f"  {name}: {tool} {entry[tool][0]:.3g} s {entry[tool][4]}", flush=True)
        rows.append(entry)
    # ZOH of K/(s (tau s + 1)): servo-z directly, lcapy by its workaround
    values = {K: 1, tau: sp.Rational(1, 2), T: sp.Rational(1, 10)}
    ref_num, ref_den = _c2d_reference()

    def lcapy_zoh():
        import lcapy  # noqa: PLC0415

        step = (lcapy.expr("K/(s*(tau*s+1))") / lcapy.s)(lcapy.t).sympy
        step = step.args[0][0] if isinstance(step, sp.Piecewise) else step
        tsym = next(sym for sym in step.free_symbols if sym.name == "t")
        sampled = lcapy.expr(str(step.subs(tsym, sp.Symbol("n") * sp.Symbol("T"))) + "*u(n)")
        return ((1 - 1 / lcapy.z) * sampled.ZT()).simplify().sympy

    def zoh_error(result):
        zsym = next(sym for sym in result.free_symbols if sym.name == "z")
        vals = {
            sym: values[key]
            for sym in result.free_symbols
            for key in values
            if sym.name == key.name
        }
        num, den = sp.fraction(sp.together(result.subs(vals)))
        num_c = np.array(sp.Poly(sp.expand(num), zsym).all_coeffs(), dtype=float)
        den_c = np.array(sp.Poly(sp.expand(den), zsym).all_coeffs(), dtype=float)
        return float(
            max(
                np.max(np.abs(num_c / den_c[0] - ref_num)),
                np.max(np.abs(den_c / den_c[0] - ref_den)),
            )
        )

    entry = {"case": "ZOH of K/(s(τs+1))"}
    for tool, run in (
        ("servo-z", lambda: zoh_discretize(K / (s * (tau * s + 1)), s, z, T)),
        ("lcapy", lcapy_zoh),
    ):
        entry[tool] = _measure(run, zoh_error, repeats)
    rows.append(entry)
    return rows


def _c2d_reference():
    import control as ct  # noqa: PLC0415

    ref = ct.c2d(ct.tf([1], [0.5, 1, 0], name="plant"), 0.1, method="zoh")
    den = ref.den[0][0]
    return ref.num[0][0] / den[0], den / den[0]


# ---------------------------------------------------------------- 2. numeric


def bench_numeric(quick: bool):
    import control as ct  # noqa: PLC0415
    from scipy import signal  # noqa: PLC0415

    rows = []
    sizes = [10**3, 10**4] if quick else [10**3, 10**4, 10**5, 10**6]
    for x in (sp.Rational(1, 2), sp.Rational(99, 100)):
        closed = step_response(g * T / (z**2 - z + g * T), z, k).subs({T: 1, g: x})
        f = sp.lambdify(k, closed, "numpy")
        fm = sp.lambdify(k, closed, "mpmath")
        mpmath.mp.dps = 40
        for n in sizes:
            kk = np.arange(n)
            probe = np.unique(np.linspace(0, n - 1, 200).astype(int))
            exact = np.array([float(fm(mpmath.mpf(int(i)))) for i in probe])
            sys_d = ct.tf([float(x)], [1, -1, float(x)], 1, name="loop")
            methods = {
                "closed form (numpy)": lambda: f(kk.astype(float)),
                "control.forced_response": lambda: (
                    ct.forced_response(sys_d, T=kk.astype(float), U=np.ones(n)).outputs
                ),
                "scipy.signal.dlsim": lambda: signal.dlsim(
                    (np.array([float(x)]), np.array([1.0, -1.0, float(x)]), 1),
                    np.ones(n),
                    t=kk.astype(float),
                )[1].ravel(),
            }
            for name, fn in methods.items():
                times = []
                for _ in range(1 if (quick or n >= 10**6) else 3):
                    start = time.perf_counter()
                    y = fn()
                    times.append(time.perf_counter() - start)
                rows.append(
                    {
                        "gT": str(x),
                        "n": n,
                        "method": name,
                        "seconds": statistics.median(times),
                        "error": float(np.max(np.abs(np.asarray(y)[probe] - exact))),
                    }
                )
    return rows


# ---------------------------------------------------------------- 3. stability map


def bench_map(quick: bool):
    n = 200 if quick else 1000
    gs, Ts = np.geomspace(0.01, 100, n), np.geomspace(0.001, 1.0, n)
    G, TT = np.meshgrid(gs, Ts, indexing="ij")
    start = time.perf_counter()
    interval = stable_interval(z**2 - z + g * T, z, g)
    sup = sp.lambdify(T, interval.sup, "numpy")
    exact = (G > 0) & (G < sup(TT))
    t_exact = time.perf_counter() - start
    x = (G * TT).ravel()
    start = time.perf_counter()
    companion = np.zeros((x.size, 2, 2))
    companion[:, 0, 0], companion[:, 0, 1], companion[:, 1, 0] = 1.0, -x, 1.0
    numeric = (np.abs(np.linalg.eigvals(companion)).max(axis=1) < 1).reshape(G.shape)
    t_eig = time.perf_counter() - start
    sub = 100 if not quick else 40
    idx = np.linspace(0, n - 1, sub).astype(int)
    start = time.perf_counter()
    per_point = np.array(
        [[np.abs(np.roots([1, -1, G[i, j] * TT[i, j]])).max() < 1 for j in idx] for i in idx]
    )
    t_roots = (time.perf_counter() - start) * (n * n) / (sub * sub)
    disagree = int(np.sum(exact != numeric))
    sub_disagree = int(np.sum(exact[np.ix_(idx, idx)] != per_point))
    return {
        "n": n,
        "exact": t_exact,
        "eig": t_eig,
        "roots_extrapolated": t_roots,
        "disagree": disagree,
        "sub_disagree": sub_disagree,
        "points": n * n,
    }


# ---------------------------------------------------------------- 4. handouts


def _run(cmd, **kw):
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, stdin=subprocess.DEVNULL, **kw)
    return time.perf_counter() - start, proc


def _best_of(n, cmd, **kw):
    """Shortest of n runs of a command (the least disturbed by the noisy machine)."""
    runs = [_run(cmd, **kw) for _ in range(n)]
    return min(r[0] for r in runs), runs[-1][1]


def bench_handouts(quick: bool):
    import nbformat  # noqa: PLC0415

    from tools import run_notebooks  # noqa: PLC0415

    py = sys.executable
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        seconds, proc = _best_of(
            1 if quick else 2,
            [py, "-m", "tools.handouts", "--out", str(tmp / "full")],
            cwd=ROOT,
        )
        out["full build"] = seconds if proc.returncode == 0 else float("nan")
        seconds, proc = _best_of(
            1 if quick else 3,
            [
                py,
                "-m",
                "tools.handouts",
                "--stored",
                "--out",
                str(tmp / "stored"),
            ],
            cwd=ROOT,
        )
        out["typeset only (--stored)"] = seconds if proc.returncode == 0 else float("nan")
        if shutil.which("xelatex") and not quick:
            import pypandoc  # noqa: PLC0415  (nbconvert needs pandoc on PATH: give it the wheel's)

            env = dict(
                os.environ,
                PATH=str(Path(pypandoc.get_pandoc_path()).parent) + os.pathsep + os.environ["PATH"],
            )
            notebooks = [str(p) for p in run_notebooks.notebook_paths()]
            seconds, proc = _best_of(
                2,
                [
                    py,
                    "-m",
                    "jupyter",
                    "nbconvert",
                    "--to",
                    "pdf",
                    "--output-dir",
                    str(tmp / "nbc"),
                    *notebooks,
                ],
                cwd=ROOT,
                env=env,
            )
            out["nbconvert --to pdf (xelatex, stored outputs)"] = (
                seconds if proc.returncode == 0 else float("nan")
            )
            out["nbconvert error"] = (
                "" if proc.returncode == 0 else proc.stderr.strip().splitlines()[-1][:120]
            )
            pdf = tmp / "nbc" / "02_stability.pdf"
            if pdf.exists():
                import pypdf  # noqa: PLC0415

                text = "".join(p.extract_text() for p in pypdf.PdfReader(pdf).pages)
                out["nbconvert keeps Japanese"] = "安定判別" in text
            ours = "".join(
                p.extract_text()
                for p in __import__("pypdf").PdfReader(tmp / "stored" / "02_stability.pdf").pages
            )
            out["servo-z keeps Japanese"] = "安定判別" in ours
        else:
            out["nbconvert --to pdf (xelatex, stored outputs)"] = None
            out["nbconvert skipped"] = "--quick" if quick else "xelatex not installed"
        # execution: each notebook against the floor (its import cell alone)
        rows = []
        for path in run_notebooks.notebook_paths():
            full = float("inf")
            for _ in range(1 if quick else 2):
                start = time.perf_counter()
                run_notebooks.execute(path)
                full = min(full, time.perf_counter() - start)
            nb = nbformat.read(path, as_version=4)
            first = next(c for c in nb.cells if c.cell_type == "code")
            floor_nb = nbformat.v4.new_notebook(cells=[first])
            floor_nb.metadata = nb.metadata
            floor_path = tmp / path.name
            nbformat.write(floor_nb, floor_path)
            floor = float("inf")
            for _ in range(1 if quick else 2):
                start = time.perf_counter()
                run_notebooks.execute(floor_path)
                floor = min(floor, time.perf_counter() - start)
            rows.append((path.name, full, floor))
            if quick:
                break
        out["execution"] = rows
    return out


# ---------------------------------------------------------------- report


def versions() -> str:
    names = [
        "sympy",
        "numpy",
        "scipy",
        "control",
        "lcapy",
        "matplotlib",
        "nbclient",
        "typst",
        "pypandoc-binary",
        "nbconvert",
    ]
    parts = []
    for name in names:
        try:
            parts.append(f"{name} {md.version(name)}")
        except md.PackageNotFoundError:
            parts.append(f"{name} (not installed)")
    tex = (
        subprocess.run(
            ["xelatex", "--version"], capture_output=True, text=True
        ).stdout.splitlines()[0]
        if shutil.which("xelatex")
        else "xelatex not installed"
    )
    return ", ".join(parts) + f"; {tex}"


def fmt_s(x) -> str:
    if x is None or (isinstance(x, float) and np.isnan(x)):
        return "—"
    return f"{x * 1000:.1f} ms" if x < 1 else f"{x:.2f} s"


def ratio(a, b) -> str:
    if (
        a is None
        or b is None
        or any(isinstance(v, float) and (np.isnan(v) or v == 0) for v in (a, b))
    ):
        return "—"
    return f"{a / b:.2g}×"


def report(sym, num, smap, hand, total) -> str:
    lines = [
        "# servo-z benchmarks",
        "",
        f"Generated by `bench/bench_compare.py` on {dt.date.today().isoformat()} in {total:.0f} s.",
        "",
        f"- machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}, Python {platform.python_version()}",
        f"- versions: {versions()}",
        "- symbolic times: median of 3 calls, each in a fresh process with a cleared SymPy cache; numeric: median of 3 (1 at 10^6); "
        "ratios are peer time / servo-z time (> 1: servo-z is faster).",
        "",
        "## 1. Symbolic: closed-form step response and ZOH, servo-z vs lcapy",
        "",
        "Correct = the closed form reproduces the exact recursion (long division of X(z)) for k = 0…24 "
        "to 1e-12 (evaluated to 30 digits) at the listed values (ZOH: the c2d coefficients to 1e-12). Exact = no floats in the result.",
        "",
        "| case | servo-z | exact, correct | lcapy | exact, correct | lcapy / servo-z |",
        "|---|---|---|---|---|---|",
    ]
    for row in sym:
        a, b = row["servo-z"], row["lcapy"]

        def flags(e):
            if e[4]:
                return f"fails: {e[4]}"
            return f"{'yes' if e[1] else 'no'}, {'yes' if e[2] else 'NO (err ' + format(e[3], '.1e') + ')'}"

        lines.append(
            f"| {row['case']} | {fmt_s(a[0])} | {flags(a)} | {fmt_s(b[0])} | {flags(b)} | {ratio(b[0], a[0])} |"
        )
    lines += [
        "",
        "## 2. Numeric: evaluating the step response",
        "",
        "Max error at 200 probe samples against the closed form evaluated to 40 digits (mpmath). "
        "gT = 0.99 is next to the stability boundary (pole modulus 0.995): slow decay, many significant samples.",
        "",
        "| gT | samples | method | time | max error | time / closed form |",
        "|---|---|---|---|---|---|",
    ]
    base = {}
    for row in num:
        key = (row["gT"], row["n"])
        if row["method"].startswith("closed"):
            base[key] = row["seconds"]
        lines.append(
            f"| {row['gT']} | {row['n']:.0e} | {row['method']} | {fmt_s(row['seconds'])} | {row['error']:.1e} | "
            f"{ratio(row['seconds'], base.get(key))} |"
        )
    lines += [
        "",
        f"## 3. Stability map, {smap['n']}×{smap['n']} (g, T) grid",
        "",
        "| method | time | ratio to exact |",
        "|---|---|---|",
        f"| exact interval from `stable_interval` (derive once, then vectorised) | {fmt_s(smap['exact'])} | 1× |",
        f"| numeric roots, batched `numpy.linalg.eigvals` | {fmt_s(smap['eig'])} | {ratio(smap['eig'], smap['exact'])} |",
        f"| `numpy.roots` per grid point (timed on 100×100, scaled) | {fmt_s(smap['roots_extrapolated'])} | "
        f"{ratio(smap['roots_extrapolated'], smap['exact'])} |",
        "",
        f"Disagreements: {smap['disagree']} of {smap['points']} points (batched eigvals), "
        f"{smap['sub_disagree']} on the per-point subgrid — at the boundary g = 1/T, within rounding.",
        "",
        "## 4. Handouts",
        "",
        "| build | time | ratio to servo-z full build |",
        "|---|---|---|",
    ]
    full = hand.get("full build")
    for key in (
        "full build",
        "typeset only (--stored)",
        "nbconvert --to pdf (xelatex, stored outputs)",
    ):
        value = hand.get(key)
        if value is None:
            lines.append(
                f"| {key} | skipped: {hand.get('nbconvert skipped', 'xelatex not installed')} | — |"
            )
        else:
            lines.append(f"| {key} | {fmt_s(value)} | {ratio(value, full)} |")
    nbc, typeset = (
        hand.get("nbconvert --to pdf (xelatex, stored outputs)"),
        hand.get("typeset only (--stored)"),
    )
    if nbc and typeset:
        lines.append(
            f"\nOn the same stored outputs, nbconvert → xelatex takes {ratio(nbc, typeset)} "
            "as long as servo-z's pandoc → typest typesetting.".replace("typest", "typst")
        )
    if hand.get("nbconvert error"):
        lines.append(f"\nnbconvert failed: `{hand['nbconvert error']}`")
    if "nbconvert keeps Japanese" in hand:
        lines.append(
            f"\nJapanese text in the PDF text layer: servo-z {'yes' if hand['servo-z keeps Japanese'] else 'no'}, "
            f"nbconvert {'yes' if hand['nbconvert keeps Japanese'] else 'no'}."
        )
    lines += [
        "",
        "Notebook execution against the floor (a fresh kernel running only the notebook's import cell):",
        "",
        "| notebook | full | floor (imports) | full / floor |",
        "|---|---|---|---|",
    ]
    for name, full_t, floor_t in hand["execution"]:
        lines.append(f"| {name} | {fmt_s(full_t)} | {fmt_s(floor_t)} | {ratio(full_t, floor_t)} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="smoke run: fewer cases, print only")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    print("1/4 symbolic ...", flush=True)
    sym = bench_symbolic(args.quick)
    print("2/4 numeric ...", flush=True)
    num = bench_numeric(args.quick)
    print("3/4 stability map ...", flush=True)
    smap = bench_map(args.quick)
    print(f"4/4 handouts ... ({time.perf_counter() - start:.0f} s so far)", flush=True)
    hand = bench_handouts(args.quick)
    text = report(sym, num, smap, hand, time.perf_counter() - start)
    if args.quick:
        print(text)
    else:
        (ROOT / "bench" / "RESULTS.md").write_text(text, encoding="utf-8")
        print(text)
        print("written bench/RESULTS.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
