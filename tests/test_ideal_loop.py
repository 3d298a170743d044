"""The ideal loop's numeric helpers against independent references (issue 13).

``loop_poles`` used to overwrite the ``z`` coefficient with ``x`` for
``d = 0`` and returned the root of ``z + x``.
"""

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from derivations.servo_loop.ideal_loop import ideal_step, loop_poles, spectral_radius

zs = sp.Symbol("z")


def reference_poles(x: float, d: int) -> np.ndarray:
    """Roots of z^(d+1) - z^d + x from the SymPy polynomial's coefficients (mpmath)."""
    coeffs = sp.Poly(zs ** (d + 1) - zs**d + sp.Rational(x), zs).all_coeffs()
    with mpmath.workdps(40):
        roots = mpmath.polyroots([mpmath.mpf(c.p) / c.q for c in coeffs], 400, 200)
    return np.array([complex(r) for r in roots])


def _same_roots(a, b, tol=1e-6):  # a double root (x = 1/4, d = 1) costs digits
    a, b = sorted(a, key=lambda c: (c.real, c.imag)), sorted(b, key=lambda c: (c.real, c.imag))
    return len(a) == len(b) and all(abs(p - q) < tol for p, q in zip(a, b))


@pytest.mark.parametrize("d", range(6))
@pytest.mark.parametrize("x", [0.05, 0.25, 0.3, 0.7, 1.0, 1.5])
def test_loop_poles_are_the_roots_of_the_characteristic_polynomial(x, d):
    assert _same_roots(loop_poles(x, d), reference_poles(x, d))


@pytest.mark.parametrize("d", range(6))
@pytest.mark.parametrize("x", [0.05, 0.3, 0.7, 1.5])
def test_spectral_radius_is_the_largest_modulus(x, d):
    assert spectral_radius(x, d) == pytest.approx(max(abs(reference_poles(x, d))), rel=1e-9)


def test_no_delay_single_pole():
    assert loop_poles(0.7, 0) == pytest.approx([0.3])
    assert spectral_radius(1.5, 0) == pytest.approx(0.5)  # stable: 0 < gT < 2 without delay
    assert spectral_radius(2.5, 0) == pytest.approx(1.5)


@given(st.floats(0.01, 1.9), st.integers(0, 4))
def test_the_poles_decide_whether_the_simulated_step_settles(x, d):
    y = ideal_step(x, 600, delay=d)
    rho = spectral_radius(x, d)
    if rho < 0.97:
        assert abs(y[-1] - 1) < 1e-3
    elif rho > 1.03:
        assert not np.all(np.isfinite(y)) or abs(y[-1] - 1) > 1e-3 or np.max(np.abs(y)) > 10
