"""Independent references for the tests, sharing no code with ``derivations``.

Each section names its topic.  Add a section rather than importing from a
test module, so that any test can reuse a reference.
"""

from __future__ import annotations

import mpmath
import numpy as np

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
