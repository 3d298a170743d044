"""Independent references for the tests (they share no code with ``derivations``)."""

from __future__ import annotations

import mpmath
import sympy as sp

DPS = 50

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


def series(F, z, n):
    """f(0..n-1) of F(z) = sum f(k) z^-k at DPS digits (long division in mpmath).

    No ``cancel`` or ``Poly`` of the exact expression: with exp/cos/CRootOf
    atoms they take minutes.  Each ``CRootOf`` is first replaced by its value
    to DPS + 20 digits, then the numerator and denominator are evaluated to
    DPS + 20 digits and read off power by power; common factors do not change
    the series.
    """
    num, den = sp.fraction(F)
    extra = DPS + 20
    roots = {r: r.evalf(extra) for r in F.atoms(sp.CRootOf)}

    def coefficients(expr):
        expr = sp.expand(sp.N(expr.xreplace(roots), extra))
        terms = {}
        for term in sp.Add.make_args(expr):
            c, power = term.as_independent(z)
            k = 0 if power == 1 else sp.degree(power, z)
            terms[k] = terms.get(k, 0) + c
        top = max(terms)
        return [mpmath.mpmathify(sp.N(terms.get(k, 0), extra)) for k in range(top, -1, -1)]

    with mpmath.workdps(DPS):
        a = coefficients(den)
        b_desc = coefficients(num)
        nd = len(a) - 1
        b = [mpmath.mpf(0)] * (nd + 1)
        for i, c in enumerate(reversed(b_desc)):
            b[nd - i] = c
        out = []
        for m in range(n):
            acc = b[m] if m <= nd else mpmath.mpf(0)
            for j in range(1, min(m, nd) + 1):
                acc -= a[j] * out[m - j]
            out.append(acc / a[0])
    return out
