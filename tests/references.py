"""The independent references of the tests and benchmarks, written once.

Nothing here calls into ``derivations``: every reference shares no code with
the library it checks.

* :func:`series_coefficients` -- the power-series recursion of ``N/D`` in
  exact arithmetic (sympy);
* :func:`series_reference` -- the same recursion in mpmath at 50 digits (any
  numeric coefficients: exp, cos, ``CRootOf``; ``subs`` for parameters);
* :func:`zoh_reference` -- a state-space ZOH (``Phi = e^{AT}``, ``Gamma`` from
  the augmented exponential) at 50 digits;
* :func:`bisect_gain_bound` -- where the roots leave the unit disc, by a walk
  and a bisection on the spectral radius (mpmath);
* :func:`max_root_modulus` -- the largest root modulus by numpy (a
  polynomial or its coefficients);
* :func:`c2d_pulse` -- python-control's ``c2d`` (double precision).

Other sections below hold the references of the newer modules.
"""

from __future__ import annotations

import control as ct
import mpmath
import numpy as np
import sympy as sp

s, z = sp.symbols("s z")


def series_coefficients(F, var, n):
    """First n coefficients f(0..n-1) of F(var) = sum f(k) var^-k, by recursion.

    F = N/D: D(z) Y(z) = N(z) read as a difference equation in z^-1.
    """
    num, den = sp.fraction(sp.cancel(sp.together(F)))
    N = sp.Poly(num, var)
    D = sp.Poly(den, var)
    nd = D.degree()
    a = D.all_coeffs()  # z^nd ... z^0  ->  w^0 ... w^nd with w = 1/z
    b = [0] * (nd + 1)
    for (i,), c in N.terms():
        b[nd - i] = c
    out = []
    for m in range(n):
        acc = (b[m] if m < len(b) else 0) - sum(a[j] * out[m - j] for j in range(1, min(m, nd) + 1))
        out.append(sp.nsimplify(acc / a[0]) if isinstance(acc, float) else sp.expand(acc / a[0]))
    return out


def max_root_modulus(poly, var=None, subs=None) -> float:
    """Largest root modulus by numpy (an independent check); 0 for a constant.

    ``poly`` is a polynomial in ``var`` (``subs`` substituted first) or, with
    ``var`` left out, its coefficients, highest power first.
    """
    if var is None:
        coefficients = list(poly)
    else:
        poly = sp.sympify(poly)
        if subs:
            poly = poly.subs(subs)
        coefficients = sp.Poly(sp.expand(poly), var).all_coeffs()
    c = np.array([complex(sp.N(x)) for x in coefficients])
    while len(c) and c[0] == 0:
        c = c[1:]
    if len(c) <= 1:
        return 0.0
    return float(np.max(np.abs(np.roots(c))))


DPS = 50  #: digits of every reference
_WORK = DPS + 30  #: digits used while building a reference's inputs


def mp_number(value) -> mpmath.mpf | mpmath.mpc:
    """A numeric sympy expression (no free symbols) as an mpmath number."""
    v = sp.N(value, _WORK + 10)
    re, im = v.as_real_imag()
    re, im = sp.N(re, _WORK + 10), sp.N(im, _WORK + 10)
    with mpmath.workdps(_WORK + 10):
        if im == 0:
            return mpmath.mpf(str(re))
        return mpmath.mpc(str(re), str(im))


def _root_values(expr) -> dict:
    """Every ``CRootOf`` in ``expr`` as a high-precision number.

    The roots come from ``mpmath.polyroots``; sympy's isolating interval
    (which is what names the root) only picks which one.
    """
    out = {}
    with mpmath.workdps(_WORK + 10):
        tiny = mpmath.mpf(10) ** (-_WORK)
        for r in expr.atoms(sp.CRootOf):
            coeffs = [int(c) for c in sp.Poly(r.expr, r.poly.gen).all_coeffs()]
            candidates = mpmath.polyroots(coeffs, maxsteps=500, extraprec=4 * _WORK)
            box = r._get_interval()
            real = not hasattr(box, "ax")
            bounds = (box.a, box.b, 0, 0) if real else (box.ax, box.bx, box.ay, box.by)
            lo_x, hi_x, lo_y, hi_y = (
                mpmath.mpf(int(q.p)) / int(q.q) for q in map(sp.Rational, bounds)
            )
            inside = [
                mpmath.mpc(c)
                for c in candidates
                if lo_x - tiny <= mpmath.re(c) <= hi_x + tiny
                and lo_y - tiny <= mpmath.im(c) <= hi_y + tiny
            ]
            assert len(inside) == 1, (r, inside)
            value = inside[0]
            out[r] = sp.Float(mpmath.nstr(value.real, _WORK + 10), _WORK + 10)
            if not real:
                out[r] += sp.I * sp.Float(mpmath.nstr(value.imag, _WORK + 10), _WORK + 10)
    return out


def _constant_atoms(expr, variables) -> list:
    """Subexpressions free of ``variables`` that a polynomial ring cannot hold (exp, cos, CRootOf, sqrt)."""
    atoms = expr.atoms(sp.Function, sp.CRootOf, sp.Pow, sp.NumberSymbol)
    return [
        a
        for a in atoms
        if not (a.free_symbols & set(variables))
        and not (isinstance(a, sp.Pow) and a.exp.is_Integer)
        and not a.is_Rational
    ]


def mp_terms(expr, *variables) -> dict:
    """``expr``, a polynomial in ``variables`` with numeric coefficients: {exponents: mpmath value}."""
    expr = sp.sympify(expr)
    atoms = _constant_atoms(expr, variables)
    dummies = [sp.Dummy() for _ in atoms]
    coded = expr.xreplace(dict(zip(atoms, dummies)))
    roots = _root_values(expr)
    out: dict = {}
    with mpmath.workdps(_WORK):
        values = [mp_number(a.xreplace(roots)) for a in atoms]
        poly = sp.Poly(coded, *variables, *dummies)
        m = len(variables)
        for monom, c in poly.terms():
            term = mpmath.mpf(int(c.p)) / int(c.q) if c.is_Rational else mp_number(c)
            for v, e in zip(values, monom[m:]):
                if e:
                    term *= v**e
            key = monom[:m]
            out[key] = out.get(key, 0) + term
    return out


def mp_coefficients(expr, var) -> list:
    """Coefficients of the polynomial ``expr`` in ``var``, highest power first, in mpmath."""
    terms = mp_terms(expr, var)
    n = max(e for (e,) in terms)
    return [terms.get((n - i,), mpmath.mpf(0)) for i in range(n + 1)]


def _numerator_denominator(F, var):
    """mpmath coefficients of the denominator and the numerator of the rational F(var)."""
    num, den = sp.fraction(F)  # as written, when that is polynomial over polynomial (fast)
    try:
        return mp_coefficients(den, var), mp_coefficients(num, var)
    except sp.PolynomialError:
        num, den = sp.fraction(sp.together(F))
        return mp_coefficients(den, var), mp_coefficients(num, var)


def series_reference(F, var, n, subs=None, dps=DPS) -> list:
    """f(0..n-1) of F(var) = sum f(k) var^-k: D(z) Y(z) = N(z) read as a recursion in z^-1.

    The long division of ``N/D`` in mpmath at ``dps`` digits (``subs``
    substituted first).  No ``cancel`` of the exact expression: constants
    such as ``exp(-1/2)``, ``cos(1)`` or a ``CRootOf`` stand for themselves
    while the coefficients are read off (:func:`mp_coefficients`; each
    ``CRootOf`` from ``mpmath.polyroots``), and a common factor of ``N`` and
    ``D`` does not change the series.
    """
    F = sp.sympify(F)
    if subs:
        F = F.subs(subs)
    a, b = _numerator_denominator(F, var)
    nd = len(a) - 1
    assert len(b) - 1 <= nd, "F must be proper"
    b = [mpmath.mpf(0)] * (nd + 1 - len(b)) + b
    out = []
    with mpmath.workdps(dps):
        for m in range(n):
            acc = mpmath.mpmathify(b[m]) if m <= nd else mpmath.mpf(0)
            for j in range(1, min(m, nd) + 1):
                acc -= a[j] * out[m - j]
            out.append(acc / a[0])
    return out


def zoh_reference(G, s, Tv, n, delay=0) -> list:
    """Pulse response h(0..n-1) of the ZOH-sampled proper G(s), by state space at 50 digits.

    Controllable canonical realisation (A, B, C, D) of G;
    ``expm([[A, B], [0, 0]] T) = [[Phi, Gamma], [0, 1]]``; h(0) = D,
    h(k) = C Phi^(k-1) Gamma; ``delay`` whole samples shift it.
    """
    a, b = _numerator_denominator(G, s)
    with mpmath.workdps(DPS):
        n_s = len(a) - 1
        assert len(b) - 1 <= n_s, "G must be proper"
        lead = a[0]
        a = [c / lead for c in a]
        b = [mpmath.mpf(0)] * (n_s + 1 - len(b)) + [c / lead for c in b]
        D = b[0]
        c = [b[i] - D * a[i] for i in range(n_s + 1)]  # strictly proper part, s^(n_s - i)
        Tm = mp_number(Tv)
        M = mpmath.zeros(n_s + 1, n_s + 1)
        for i in range(n_s - 1):
            M[i, i + 1] = Tm
        for j in range(n_s):
            M[n_s - 1, j] = -a[n_s - j] * Tm
        M[n_s - 1, n_s] = Tm
        E = mpmath.expm(M)
        Phi = E[:n_s, :n_s]
        x = E[:n_s, n_s]  # Gamma
        C = mpmath.matrix([[c[n_s - j] for j in range(n_s)]])
        h = [D]
        for _ in range(1, n):
            h.append((C * x)[0, 0])
            x = Phi * x
    return ([mpmath.mpf(0)] * delay + h)[:n]


def assert_close(values, reference, tol=1e-25, scale=1):
    """|values - reference| <= tol * max(scale, |reference|), term by term."""
    assert len(values) == len(reference)
    for i, (a, b) in enumerate(zip(values, reference)):
        a = mp_number(a) if isinstance(a, sp.Basic) else a
        with mpmath.workdps(DPS):
            err = abs(a - b)
            assert err <= tol * max(scale, abs(b)), f"k = {i}: {a} != {b} (error {err})"


def spectral_radius(terms: dict, param_value) -> mpmath.mpf:
    """max |root| of sum c z^i x^j (terms from mp_terms(P, z, x)) at x = param_value."""
    n = max(i for i, _ in terms)
    coeffs = [mpmath.mpf(0)] * (n + 1)
    for (i, j), c in terms.items():
        coeffs[n - i] += c * param_value**j
    while coeffs and coeffs[0] == 0:
        coeffs.pop(0)
    roots = mpmath.polyroots(coeffs, maxsteps=400, extraprec=2 * DPS)
    return max(abs(r) for r in roots)


def bisect_gain_bound(P, z, param, start, direction=1, steps=110) -> mpmath.mpf:
    """Where the roots of P(z, param) first leave the unit disc, walking from ``start``.

    ``start`` must be stable.  The walk doubles the distance from ``start``
    until a root has |z| >= 1, then bisects ``steps`` times (mpmath, 50 digits);
    ``direction * inf`` if it is still stable 10^8 away.
    """
    terms = mp_terms(P, z, param)
    with mpmath.workdps(DPS):
        start = mpmath.mpf(start)

        def stable(x):
            return spectral_radius(terms, x) < 1

        assert stable(start), "the walk must start at a stable gain"
        step = mpmath.mpf(1) / 64
        inside = start
        while True:
            outside = start + direction * step
            if not stable(outside):
                break
            inside = outside
            step *= 2
            if step > 1e8:
                return direction * mpmath.inf  # stable as far as the walk went
        for _ in range(steps):
            mid = (inside + outside) / 2
            if stable(mid):
                inside = mid
            else:
                outside = mid
        return (inside + outside) / 2


def c2d_pulse(G, s, Tv, n, delay=0) -> list:
    """Pulse response of python-control's ``c2d(G, T, 'zoh')`` (double precision)."""
    num, den = sp.fraction(sp.together(G))
    sysc = ct.tf(
        [complex(c).real for c in sp.Poly(num, s).all_coeffs()],
        [complex(c).real for c in sp.Poly(den, s).all_coeffs()],
    )
    sysd = ct.c2d(sysc, float(Tv), "zoh")
    nd, dd = sysd.num[0][0], sysd.den[0][0]
    Hz = sp.Add(*(sp.Float(c, 17) * z**i for i, c in enumerate(reversed(nd)))) / sp.Add(
        *(sp.Float(c, 17) * z**i for i, c in enumerate(reversed(dd)))
    )
    return series_reference(Hz / z**delay, z, n)


# ---------------------------------------------------------------------------
# The response between samples: the sampled loop simulated in state space,
# x' = A x + B u with u held, by 50-digit matrix exponentials (mpmath expm).
# ---------------------------------------------------------------------------


def state_space(G, s):
    """Controllable canonical (A, B, C, D) of a proper G(s), as mpmath matrices."""
    num, den = sp.fraction(sp.together(G))
    N = sp.Poly(sp.expand(num), s)
    D = sp.Poly(sp.expand(den), s)
    lc = D.LC()
    a = [c / lc for c in D.all_coeffs()][1:]
    n = len(a)
    b = [sp.Integer(0)] * (n + 1 - len(N.all_coeffs())) + [c / lc for c in N.all_coeffs()]
    d0 = b[0]
    c = [b[i + 1] - d0 * a[i] for i in range(n)]  # highest power first
    A = mpmath.zeros(n, n)
    for j in range(n):
        A[0, j] = -mpmath.mpf(sp.N(a[j], 60))
    for i in range(1, n):
        A[i, i - 1] = 1
    B = mpmath.zeros(n, 1)
    B[0, 0] = 1
    C = mpmath.zeros(1, n)
    for j in range(n):
        C[0, j] = mpmath.mpf(sp.N(c[j], 60))
    return A, B, C, mpmath.mpf(sp.N(d0, 60))


def sampled_loop_output(G, s, T, controller, delay, times, dps=50):
    """y(t) of unity feedback, ZOH, plant G(s), unit step reference, at ``times``.

    ``controller(e_history, u_history) -> u`` gives u(k) from e(0..k) and
    u(0..k-1); the held input applied on [kT, (k+1)T) is u(k - delay).
    Integration is exact for a held input: x(t + h) = e^{Ah} x(t) + (int_0^h e^{As} ds) B u,
    both from the matrix exponential of the augmented matrix [[A, B], [0, 0]].
    """
    with mpmath.workdps(dps + 10):
        A, B, C, D = state_space(G, s)
        if D != 0:
            raise ValueError("a strictly proper plant is needed (no algebraic loop)")
        n = A.rows
        T = mpmath.mpf(sp.N(T, dps + 10))

        def propagate(h):
            M = mpmath.zeros(n + 1, n + 1)
            for i in range(n):
                for j in range(n):
                    M[i, j] = A[i, j] * h
                M[i, n] = B[i, 0] * h
            E = mpmath.expm(M)
            return E[:n, :n], E[:n, n]

        full = propagate(T)
        times = [mpmath.mpf(sp.N(t, dps + 10)) for t in times]
        horizon = int(mpmath.floor(max(times) / T)) + 1
        x = mpmath.zeros(n, 1)
        errors, inputs, held, states = [], [], [], []
        for k in range(horizon + 1):
            errors.append(1 - (C * x)[0, 0])
            inputs.append(controller(errors, inputs))
            u = inputs[k - delay] if k - delay >= 0 else mpmath.mpf(0)
            held.append(u)
            states.append(x)
            Phi, Gam = full
            x = Phi * x + Gam * u
        out = []
        for t in times:
            k = int(mpmath.floor(t / T))
            tau = t - k * T
            Phi, Gam = propagate(tau)
            xt = Phi * states[k] + Gam * held[k]
            out.append((C * xt)[0, 0])
        return out


# --- fractional delay: ZOH with a delay (d + lam) T, by the augmented matrix exponential ---


def _canonical(G, s):
    """Controllable canonical (A, B, C, D) of a proper rational G(s), mpmath at DPS digits."""
    num, den = sp.fraction(sp.cancel(sp.together(G)))
    a = [mpmath.mpmathify(sp.N(c, DPS + 10)) for c in sp.Poly(den, s).all_coeffs()]
    b = [mpmath.mpmathify(sp.N(c, DPS + 10)) for c in sp.Poly(num, s).all_coeffs()]
    n = len(a) - 1
    lead = a[0]
    a = [c / lead for c in a]
    b = [mpmath.mpf(0)] * (n + 1 - len(b)) + [c / lead for c in b]
    D = b[0]
    c = [b[i] - D * a[i] for i in range(n + 1)]
    A = mpmath.zeros(n, n)
    for i in range(n - 1):
        A[i, i + 1] = 1
    for j in range(n):
        A[n - 1, j] = -a[n - j]
    B = mpmath.zeros(n, 1)
    B[n - 1, 0] = 1
    C = mpmath.matrix([[c[n - j] for j in range(n)]])
    return A, B, C, D


def _hold_integral(A, B, t):
    """(e^{A t}, int_0^t e^{A r} dr B) from expm([[A, B], [0, 0]] t)."""
    n = A.rows
    M = mpmath.zeros(n + 1, n + 1)
    for i in range(n):
        for j in range(n):
            M[i, j] = A[i, j] * t
        M[i, n] = B[i, 0] * t
    E = mpmath.expm(M)
    return E[:n, :n], E[:n, n]


def fractional_zoh_reference(G, s, Tv, lam, n, whole=0) -> list:
    """Pulse response h(0..n-1) of ZOH + G(s) e^{-(whole + lam) T s}, 0 <= lam < 1, 50 digits.

    Åström--Wittenmark §2.3: x(k+1) = Phi x(k) + Gamma0 u(k) + Gamma1 u(k-1) with
    Gamma0 = int_0^{T - tau} e^{A r} dr B, Gamma1 = e^{A (T - tau)} int_0^tau e^{A r} dr B,
    tau = lam T; y(k) = C x(k) + D u(k - 1) (tau > 0) or D u(k) (tau = 0).
    """
    with mpmath.workdps(DPS):
        A, B, C, D = _canonical(G, s)
        Tm = mpmath.mpmathify(sp.N(Tv, DPS + 10))
        lm = mpmath.mpmathify(sp.N(lam, DPS + 10))
        tau = lm * Tm
        Phi, _ = _hold_integral(A, B, Tm)
        E0, Gamma0 = _hold_integral(A, B, Tm - tau)
        _, inner = _hold_integral(A, B, tau)
        Gamma1 = E0 * inner
        h = []
        x = mpmath.zeros(A.rows, 1)
        for k in range(n):
            u_now = 1 if k == 0 else 0
            u_before = 1 if k == 1 else 0
            y = (C * x)[0, 0] + D * (u_before if lam != 0 else u_now)
            h.append(y)
            x = Phi * x + Gamma0 * u_now + Gamma1 * u_before
    return ([mpmath.mpf(0)] * whole + h)[:n]


# -- margins of a sampled loop: a dense mpmath sweep of the unit circle ------------
#
# L(e^{i theta}) from the coefficient lists (mpmath.polyval), sign changes of
# Im L and of |L| - 1 on a grid of theta in [0, pi], each refined by bisection
# (mpmath.findroot, 'anderson') to the working precision.  The choice among
# several crossings follows python-control (smallest |log GM|, smallest |PM|).


def _loop_value(num, den, theta):
    zz = mpmath.expj(theta)
    return mpmath.polyval(num, zz) / mpmath.polyval(den, zz)


def _sweep_roots(f, grid, coarse):
    """Roots of ``f`` on ``grid``: sign changes of ``coarse`` (numpy) refined in mpmath."""
    values = coarse(np.array([float(t) for t in grid]))
    roots = []
    for i in range(len(grid) - 1):
        if values[i] == 0:
            roots.append(grid[i])
        elif values[i] * values[i + 1] < 0:
            roots.append(mpmath.findroot(f, (grid[i], grid[i + 1]), solver="anderson"))
    if values[-1] == 0:
        roots.append(grid[-1])
    return roots


def sweep_margins(num, den, dt, points=4000, dps=40):
    """``(gm, pm_deg, w_pc, w_gc, all_pc, all_gc)`` of ``L = num/den`` (coefficients, highest first).

    Phase crossovers in ``[0, pi/dt]`` where ``L < 0``; gain crossovers in
    ``(0, pi/dt]``.  Infinite margins are ``mpmath.inf``, missing frequencies
    None.  The coefficients are taken as given (exact strings or mpf).
    """
    with mpmath.workdps(dps):
        dt = mpmath.mpf(dt)
        num = [mpmath.mpf(c) for c in num]
        den = [mpmath.mpf(c) for c in den]
        grid = [mpmath.pi * k / points for k in range(points + 1)]
        grid[0] = mpmath.mpf(0)
        n64 = np.array([float(c) for c in num])
        d64 = np.array([float(c) for c in den])

        def loop64(t):
            zz = np.exp(1j * t)
            return np.polyval(n64, zz) / np.polyval(d64, zz)

        phase = _sweep_roots(
            lambda t: mpmath.im(_loop_value(num, den, t)),
            grid[1:-1],
            lambda t: loop64(t).imag,
        )
        tiny = mpmath.mpf(10) ** (-dps // 2)  # a pole on the circle (rounded coefficients)
        phase += [t for t in (grid[0], grid[-1]) if abs(mpmath.polyval(den, mpmath.expj(t))) > tiny]
        pc = []
        for t in phase:
            value = _loop_value(num, den, t)
            if mpmath.re(value) < 0:
                pc.append((t / dt, 1 / abs(value)))
        gc = []
        for t in _sweep_roots(
            lambda t: abs(_loop_value(num, den, t)) - 1, grid[1:], lambda t: np.abs(loop64(t)) - 1
        ):
            value = _loop_value(num, den, t)
            pm = mpmath.degrees(mpmath.arg(-value))
            gc.append((t / dt, pm))
        gm, w_pc = mpmath.inf, None
        if pc:
            w_pc, gm = min(pc, key=lambda r: abs(mpmath.log(r[1])))
        pm, w_gc = mpmath.inf, None
        if gc:
            w_gc, pm = min(gc, key=lambda r: abs(r[1]))
        return gm, pm, w_pc, w_gc, sorted(w for w, _ in pc), sorted(w for w, _ in gc)
