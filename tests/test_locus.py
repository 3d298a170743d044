"""derivations/locus.py and presentation/locus_figure.py: the root locus features in z.

References share no code with the library: numpy roots of D + K N (the
branches at K -+ a small step, the largest modulus at the crossing gain),
python-control's ``root_locus_map``, and the dense mpmath sweep.
"""

from __future__ import annotations

import cmath

import control
import matplotlib
import numpy as np
import pytest
import sympy as sp
from conftest import T, s, z
from hypothesis import given
from hypothesis import strategies as st

from derivations import LocusFeatures, NotExactError, root_locus_features, zoh_discretize
from derivations.presentation.locus_figure import BRANCH_GID, locus_figure, locus_points
from derivations.servo_loop.delay import gain_bound_closed_form


def polys(L):
    num, den = sp.fraction(sp.together(L))  # no cancel: slow on exp(-1/10) (none to cancel)
    N, D = sp.Poly(num, z), sp.Poly(den, z)
    lead = D.LC()
    n = np.array([complex(sp.N(c / lead, 30)).real for c in N.all_coeffs()])
    d = np.array([complex(sp.N(c / lead, 30)).real for c in D.all_coeffs()])
    return np.concatenate([np.zeros(len(d) - len(n)), n]), d


def closed_loop_roots(L, K):
    n, d = polys(L)
    return np.roots(d + float(K) * n)


# -- the report's loop -------------------------------------------------------------


def test_report_loop_one_sample_of_delay():
    f = root_locus_features(1 / (z * (z - 1)), z)
    assert isinstance(f, LocusFeatures)
    assert f.breakaway == ((sp.Rational(1, 2), sp.Rational(1, 4)),)
    assert f.unit_circle == ((sp.pi / 3, 1),)
    assert f.asymptote_angles == (sp.pi / 2, 3 * sp.pi / 2) and f.centroid == sp.Rational(1, 2)
    assert f.break_in == () and f.departure == () and f.arrival == ()


def test_report_loop_gains_carry_a_positive_factor():
    f = root_locus_features(T / (z * (z - 1)), z)  # K = g: gains in g
    assert f.breakaway == ((sp.Rational(1, 2), 1 / (4 * T)),)
    assert f.unit_circle == ((sp.pi / 3, 1 / T),)


@pytest.mark.parametrize("d", [0, 1, 2, 3])
def test_report_loop_every_delay(d):
    f = root_locus_features(1 / (z**d * (z - 1)), z)
    # the first crossing is the stable bound 2 sin(pi/(2(2d+1))) at theta = pi/(2d+1)
    theta, gain = f.unit_circle[0]
    assert sp.simplify(theta - sp.pi / (2 * d + 1)) == 0
    assert abs(sp.N(gain - gain_bound_closed_form(d, 1), 50)) < 1e-45
    if d:
        z0 = sp.Rational(d, d + 1)  # dK/dz = z^(d-1) ((d+1) z - d)
        assert f.breakaway == ((z0, z0**d * (1 - z0)),)
    assert len(f.asymptote_angles) == d + 1 and f.centroid == sp.Rational(1, d + 1)
    for K in (gain,):
        moduli = np.abs(closed_loop_roots(1 / (z**d * (z - 1)), sp.N(K, 20)))
        assert abs(np.max(moduli) - 1) < 1e-9


# -- independent checks on other loops ---------------------------------------------


def check_breakpoints(L, f):
    """At a breakaway point two real roots merge: numpy's roots at K(1 -+ 1e-6) straddle it."""
    for point, gain in f.breakaway + f.break_in:
        x, K = float(sp.N(point)), float(sp.N(gain))
        assert K > 0
        roots = closed_loop_roots(L, K)
        near = sorted(roots, key=lambda r: abs(r - x))[:2]
        assert all(abs(r - x) < 1e-5 for r in near)
        before = closed_loop_roots(L, K * (1 - 1e-6))
        after = closed_loop_roots(L, K * (1 + 1e-6))
        near_before = sorted(before, key=lambda r: abs(r - x))[:2]
        near_after = sorted(after, key=lambda r: abs(r - x))[:2]
        real_before = all(abs(r.imag) < 1e-12 for r in near_before)
        real_after = all(abs(r.imag) < 1e-12 for r in near_after)
        if (point, gain) in f.breakaway:
            assert real_before and not real_after
        else:
            assert real_after and not real_before


def check_crossings(L, f):
    for theta, gain in f.unit_circle:
        roots = closed_loop_roots(L, sp.N(gain, 20))
        target = cmath.exp(1j * float(sp.N(theta)))
        assert min(abs(r - target) for r in roots) < 1e-7


def check_departures(L, f):
    """The branch leaves each complex pole along the stated angle (numpy roots at small K)."""
    for pole, angles in f.departure:
        p = complex(sp.N(pole, 30))
        roots = closed_loop_roots(L, 1e-8)
        moved = min(roots, key=lambda r: abs(r - p))
        direction = cmath.phase(moved - p)
        assert min(abs(cmath.exp(1j * direction) - cmath.exp(1j * float(a))) for a in angles) < 1e-3


def test_rational_loop_with_a_complex_pair_and_a_zero():
    L = (z + sp.Rational(1, 2)) / ((z - sp.Rational(1, 2)) * (z**2 - z + sp.Rational(1, 2)))
    f = root_locus_features(L, z)
    assert f.departure == ((sp.Rational(1, 2) + sp.I / 2, (sp.atan(sp.Rational(1, 2)),)),)
    assert f.centroid == 1  # (1/2 + 1 + 1/2) / 2
    check_crossings(L, f)
    check_departures(L, f)


def test_break_in_between_two_zeros():
    L = (z - sp.Rational(1, 5)) * (z + sp.Rational(1, 2)) / ((z - 1) * (z - sp.Rational(1, 2)))
    f = root_locus_features(L, z)
    assert len(f.breakaway) == 1 and len(f.break_in) == 1
    check_breakpoints(L, f)
    assert f.asymptote_angles == () and f.centroid is None


def test_arrival_angles_at_complex_zeros():
    L = (z**2 + sp.Rational(1, 4)) / ((z - 1) * (z - sp.Rational(1, 2)) * z)
    f = root_locus_features(L, z)
    ((zero, (angle,)),) = f.arrival
    assert zero == sp.I / 2
    q = 0.5j
    roots = closed_loop_roots(L, 1e8)
    arrived = min(roots, key=lambda r: abs(r - q))
    assert abs(cmath.exp(1j * cmath.phase(arrived - q)) - cmath.exp(1j * float(angle))) < 1e-3


@st.composite
def plants(draw):
    p = [sp.Rational(draw(st.integers(1, 16)), 4) for _ in range(3)]
    kind = draw(st.sampled_from(["real2", "pair", "zero", "integrator"]))
    G = {
        "real2": 1 / ((s + p[0]) * (s + p[0] + p[1])),
        "pair": 1 / (s**2 + p[0] * s + p[1] ** 2 + p[0] ** 2 / 4),
        "zero": (s + p[2]) / ((s + p[0]) * (s + p[0] + p[1])),
        "integrator": 1 / (s * (s + p[0])),
    }[kind]
    Ts = draw(st.sampled_from([sp.Rational(1, 10), sp.Rational(1, 2)]))
    return zoh_discretize(G, s, z, Ts, delay=draw(st.integers(0, 2)))


@given(plants())
def test_random_plants_against_numpy_roots(L):
    f = root_locus_features(L, z)
    check_breakpoints(L, f)
    check_crossings(L, f)
    check_departures(L, f)
    n, d = polys(L)
    # the centroid is (sum of poles - sum of zeros) / (n - m), from numpy's roots
    m = len(np.trim_zeros(n, "f")) - 1
    if len(d) - 1 > m:
        centroid = (np.roots(d).sum() - np.roots(np.trim_zeros(n, "f")).sum()) / (len(d) - 1 - m)
        assert abs(float(sp.N(f.centroid)) - centroid.real) < 1e-9


def test_symbols_outside_a_factor_are_refused():
    a = sp.Symbol("a", positive=True)
    with pytest.raises(NotExactError):
        root_locus_features(1 / (z - a), z)


# -- the figure --------------------------------------------------------------------


def test_figure_points_are_python_controls_root_locus():
    L = sp.Rational(1, 20) / (z**2 - z)
    gains = np.linspace(0, 40, 81)
    fig = locus_figure(L, z, sp.Rational(1, 10), gains)
    lines = [ln for ln in fig.axes[0].get_lines() if ln.get_gid() == BRANCH_GID]
    plotted = np.array([ln.get_xdata() + 1j * ln.get_ydata() for ln in lines]).T
    sys = control.tf([0.05], [1, -1, 0], 0.1)
    reference = control.root_locus_map(sys, gains).loci
    for mine, theirs in zip(plotted, reference):
        assert np.allclose(np.sort_complex(mine), np.sort_complex(theirs), atol=1e-9)


def test_figure_labels_and_no_global_change():
    before = dict(matplotlib.rcParams)
    fig = locus_figure(1 / (z * (z - 1)), z, sp.Rational(1, 10))
    ax = fig.axes[0]
    assert "[-]" in ax.get_xlabel() and "[-]" in ax.get_ylabel()
    assert dict(matplotlib.rcParams) == before
    texts = [t.get_text() for t in ax.texts]
    assert any("ζ" in t for t in texts) and any("rad/s" in t for t in texts)


def test_locus_points_follow_branches():
    gains, roots = locus_points(1 / (z * (z - 1)), z, np.linspace(0, 1, 101))
    assert roots.shape == (101, 2)
    # continuity: no branch jumps by more than the step allows
    assert np.max(np.abs(np.diff(roots, axis=0))) < 0.2
