"""stable_interval on plants of order 5 to 8: the certified unit-circle route (issue 19).

The reference shares no code with the library: numpy's eigenvalue roots of
the float64 characteristic polynomial and a bisection on its spectral radius.
"""

import numpy as np
import pytest
import sympy as sp

from derivations import characteristic_polynomial, stable_interval, zoh_discretize
from derivations._circle_crossings import _chebyshev_u, _q_coefficients

s, z = sp.symbols("s z")
K = sp.Symbol("K", positive=True)
T = sp.Rational(1, 10)

PLANTS = {
    "five real poles": (1 / ((s + 1) * (s + 2) * (s + 3) * (s + 4) * (s + 5)), 0),
    "order 6, a complex pair": (
        1 / ((s + 1) * (s + 2) * (s + 3) * (s + 4) * (s**2 + 2 * s + 5)),
        0,
    ),
    "order 8, two pairs and a zero": (
        (s + 3) / ((s + 1) * (s + 2) * (s + 4) * (s + 5) * (s**2 + s + 1) * (s**2 + 2 * s + 10)),
        0,
    ),
    "order 5, one sample of delay": (1 / ((s + 1) * (s + 2) * (s + 3) * (s + 4) * (s + 5)), 1),
}


def _bisected_bound(Gz) -> float:
    num, den = sp.fraction(sp.together(Gz))
    n = [float(c) for c in sp.Poly(num, z).all_coeffs()]
    d = [float(c) for c in sp.Poly(den, z).all_coeffs()]

    def stable(k):
        return max(abs(np.roots(np.polyadd(d, k * np.array(n))))) < 1

    lo, hi = 0.0, 1.0
    while stable(hi):
        lo, hi = hi, 2 * hi
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return lo


@pytest.mark.parametrize("name", sorted(PLANTS))
def test_high_order_bound_matches_bisection(name):
    G, delay = PLANTS[name]
    Gz = zoh_discretize(G, s, z, T, delay=delay)
    stable = stable_interval(characteristic_polynomial(K, Gz, z), z, K)
    assert isinstance(stable, sp.Interval) and stable.left_open and stable.right_open
    # the lower end is -1/DC gain, exact
    assert stable.inf == -1 / sp.limit(G, s, 0)
    assert float(stable.sup) == pytest.approx(_bisected_bound(Gz), rel=1e-8)
    assert isinstance(stable.sup, sp.Float) and stable.sup._prec >= 130  # 40 digits


def test_q_vanishes_where_the_locus_meets_the_circle():
    """Im[A(e^{it}) B(e^{-it})] = sin(t) Q(cos t) for the report's loop z^2 - z + x."""
    a, b = [0, -1, 1], [1, 0, 0]  # A = z^2 - z, B = 1
    q = _q_coefficients([sp.Integer(c) for c in a], [sp.Integer(c) for c in b])
    for t in (0.3, 1.1, 2.0):
        lhs = complex(np.polyval(a[::-1], np.exp(1j * t)) * np.polyval(b[::-1], np.exp(-1j * t)))
        rhs = np.sin(t) * np.polyval([float(c) for c in q[::-1]], np.cos(t))
        assert lhs.imag == pytest.approx(rhs)
    assert _chebyshev_u(3) == [0, -4, 0, 8]
