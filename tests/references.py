"""Independent references for the tests of issue 20 (they import nothing from ``derivations``).

Each section names its topic.  The references use other methods than the
library: recursions of the difference equation in mpmath, numpy roots,
matrix exponentials at 50 digits.
"""

from __future__ import annotations

import mpmath
import numpy as np
import sympy as sp

# ---------------------------------------------------------------------------
# Steady state and responses to other inputs: the difference equation run
# forward in 40-digit arithmetic (long division of N(z)/D(z) in z^-1).
# ---------------------------------------------------------------------------


def sequence(F, var, n, subs=None, dps=40):
    """f(0..n-1) of F(var) = sum f(k) var^-k by recursion, in mpmath at ``dps`` digits."""
    F = sp.sympify(F)
    if subs:
        F = F.subs(subs)
    num, den = sp.fraction(sp.together(F))
    N = sp.Poly(sp.expand(num), var)
    D = sp.Poly(sp.expand(den), var)
    with mpmath.workdps(dps):
        a = [mpmath.mpf(sp.N(c, dps + 10)) for c in D.all_coeffs()]
        nd = len(a) - 1
        b = [mpmath.mpf(0)] * (nd + 1)
        for (i,), c in N.terms():
            b[nd - i] = mpmath.mpf(sp.N(c, dps + 10))
        out = []
        for m in range(n):
            acc = b[m] if m < len(b) else mpmath.mpf(0)
            for j in range(1, min(m, nd) + 1):
                acc -= a[j] * out[m - j]
            out.append(acc / a[0])
        return out


def max_root_modulus(poly, var, subs=None):
    """Largest root modulus of a polynomial, by numpy (0 for a constant)."""
    poly = sp.sympify(poly)
    if subs:
        poly = poly.subs(subs)
    c = np.array([complex(sp.N(x)) for x in sp.Poly(sp.expand(poly), var).all_coeffs()])
    return float(np.max(np.abs(np.roots(c)))) if len(c) > 1 else 0.0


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
