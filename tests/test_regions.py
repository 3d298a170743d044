"""Two-parameter stable regions against numpy roots; D-decomposition curves; the plot."""

from fractions import Fraction

import matplotlib
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.errors import InvalidArgumentError
from derivations.regions import report_pi_polynomial, stable_region

z, p, q = sp.symbols("z p q", real=True)
CASES = [
    report_pi_polynomial(z, p, q),
    z**2 + p * z + q,
    z**3 + p * z**2 + q * z + sp.Rational(1, 4),
    z**3 - z**2 + p * z + q * p,  # not affine: a product of the parameters
]
REGIONS = [stable_region(P, z, (p, q)) for P in CASES]


def _radius(P, pv, qv):
    coeffs = [float(c) for c in sp.Poly(P.subs({p: pv, q: qv}), z).all_coeffs()]
    return max(abs(np.roots(coeffs)))


grid = st.fractions(Fraction(-2), Fraction(2), max_denominator=16)


@settings(max_examples=60)
@given(st.integers(0, len(CASES) - 1), grid, grid)
def test_region_agrees_with_numpy_roots(index, pv, qv):
    P, region = CASES[index], REGIONS[index]
    pv, qv = sp.Rational(pv.numerator, pv.denominator), sp.Rational(qv.numerator, qv.denominator)
    radius = _radius(P, pv, qv)
    if abs(radius - 1) < 1e-9:
        return  # on the boundary: numpy cannot tell
    assert region.contains(pv, qv) == (radius < 1)


def test_the_stability_triangle():
    r = REGIONS[1]
    assert r.complex_boundary == (-2 * sp.cos(r.theta), 1)
    assert r.contains(0, 0) and not r.contains(0, 1) and not r.contains(2, 1)


def test_report_pi_region():
    r = REGIONS[0]
    theta = r.theta
    assert sp.simplify(r.complex_boundary[0] - 2 * (1 - sp.cos(theta))) == 0
    expected_q = -2 * (sp.cos(theta) - 1) * (2 * sp.cos(theta) - 1)
    assert sp.simplify(r.complex_boundary[1] - expected_q) == 0
    assert r.real_boundaries[0] == q  # P(1) = q: integral action
    # q -> 0 recovers the report's 0 < g T < 1 for p = Kp T
    assert r.contains(sp.Rational(1, 2), sp.Rational(1, 100))
    assert not r.contains(sp.Rational(11, 10), sp.Rational(1, 100))
    # the top of the region: q = 1/4 at p = 1/2 (theta = pi/3... cos = 1/2 gives q = 0)
    assert r.contains(sp.Rational(1, 2), sp.Rational(24, 100))
    assert not r.contains(sp.Rational(1, 2), sp.Rational(26, 100))


@pytest.mark.parametrize("index", [0, 1, 2])
def test_complex_boundary_puts_a_root_on_the_unit_circle(index):
    P, region = CASES[index], REGIONS[index]
    for value in (0.3, 1.1, 2.4):
        pv, qv = (float(e.subs(region.theta, value)) for e in region.complex_boundary)
        coeffs = [complex(c) for c in sp.Poly(P.subs({p: pv, q: qv}), z).all_coeffs()]
        roots = np.roots(coeffs)
        assert min(abs(roots - np.exp(1j * value))) < 1e-8


def test_not_affine_has_implicit_equations_only():
    r = REGIONS[3]
    assert r.complex_boundary is None
    assert len(r.complex_equations) == 2


def test_bad_input():
    with pytest.raises(InvalidArgumentError, match="two symbols"):
        stable_region(z**2 + p, z, (p,))
    with pytest.raises(InvalidArgumentError, match="not a polynomial"):
        stable_region(z**2 + sp.exp(p) * z + q, z, (p, q))


def test_plot_labels_and_no_global_change():
    from derivations.presentation.region_plot import plot_stable_region

    before = dict(matplotlib.rcParams)
    fig = plot_stable_region(REGIONS[0], (-1.5, 1.5), (-0.5, 1.5), resolution=40)
    ax = fig.axes[0]
    assert "[-]" in ax.get_xlabel() and "[-]" in ax.get_ylabel()
    assert "K_p" in ax.get_xlabel() and "K_i" in ax.get_ylabel()
    assert dict(matplotlib.rcParams) == before
