"""w-plane Routh/Hurwitz, stable_interval, the report-loop bounds and numpy roots agree
(Jury alone: test_jury.py)."""

import numpy as np
import pytest
import sympy as sp
from conftest import T, g, max_root_modulus, numeric_polynomials, w, z
from hypothesis import assume, given
from hypothesis import strategies as st

from derivations import (
    bilinear,
    hurwitz_conditions,
    hurwitz_minors,
    is_schur_stable,
    jury_conditions,
    routh_array,
    stable_interval,
)
from derivations.servo_loop.delay import gain_bound_closed_form, stable_gain_interval

x = sp.Symbol("x", real=True)


def test_report_interval():
    assert stable_interval(z**2 - z + g * T, z, g) == sp.Interval.open(0, 1 / T)


def test_report_jury_and_hurwitz_give_the_same_interval():
    chi = z**2 - z + g * T
    xs = sp.Symbol("xs", positive=True)
    jury = sp.And(*[sp.simplify(c) for c in jury_conditions(chi, z)]).subs(g * T, xs)
    hurwitz = sp.And(*hurwitz_conditions(bilinear(chi, z, w), w)).subs(g * T, xs)
    for value in (sp.Rational(1, 100), sp.Rational(1, 2), sp.Rational(99, 100)):
        assert jury.subs(xs, value) and hurwitz.subs(xs, value)
    for value in (1, sp.Rational(3, 2), 2):
        assert not jury.subs(xs, value) and not hurwitz.subs(xs, value)


@st.composite
def parametric_polynomials(draw):
    n = draw(st.integers(1, 4))
    A = draw(st.lists(st.integers(-3, 3), min_size=n + 1, max_size=n + 1))
    B = draw(st.lists(st.integers(-2, 2), min_size=n + 1, max_size=n + 1))
    A[0] = draw(st.integers(1, 3))
    B[0] = 0
    assume(any(B))
    return sum((a + b * x) * z ** (n - i) for i, (a, b) in enumerate(zip(A, B)))


@given(
    parametric_polynomials(),
    st.lists(st.fractions(-4, 4, max_denominator=7), min_size=6, max_size=6),
)
def test_stable_interval_matches_numpy_roots(P, points):
    S = stable_interval(P, z, x)
    for p in points:
        value = sp.Rational(p)
        coeffs = sp.Poly(P.subs(x, value), z).all_coeffs()
        modulus = max_root_modulus(coeffs)
        if abs(modulus - 1) < 1e-6:
            continue  # too close to the boundary for floating point
        assert (value in S) == (modulus < 1), (P, value, S, modulus)


@given(numeric_polynomials())
def test_hurwitz_schur_and_roots_agree(P):
    coeffs = sp.Poly(P, z).all_coeffs()
    modulus = max_root_modulus(coeffs)
    assume(abs(modulus - 1) > 1e-6)
    by_roots = modulus < 1  # Jury against the roots: tests/test_jury.py
    Q = bilinear(P, z, w)
    if sp.degree(Q, w) == sp.degree(P, z):  # no root at z = -1
        lead = sp.Poly(Q, w).LC()
        Q = sp.expand(Q * sp.sign(lead))
        hurwitz = all(bool(c) for c in hurwitz_conditions(Q, w))
        assert hurwitz == by_roots
    assert is_schur_stable(coeffs) == by_roots


def test_routh_first_column_and_hurwitz_minors_agree_on_report_w_plane():
    Q = bilinear(z**2 - z + g * T, z, w, mapping="report")
    first_column = [row[0] for row in routh_array(Q, w)]
    minors = hurwitz_minors(Q, w)
    # Routh's first column is Delta_1, Delta_2/Delta_1 (times a_0 = gT)
    assert sp.simplify(first_column[1] - minors[0]) == 0
    assert sp.simplify(first_column[2] - minors[1] / minors[0]) == 0


def test_routh_special_cases():
    """Ogata's two special cases, with the arrays written out by hand."""
    eps = sp.Symbol("epsilon", positive=True)
    # a zero first element: w^3 + w + 1 -> epsilon replaces it; the first column
    # 1, eps, (eps - 1)/eps, 1 has two sign changes as eps -> 0+: two roots in Re w > 0
    rows = routh_array(w**3 + 0 * w**2 + w + 1, w)
    first = [r[0] for r in rows]
    assert first[:2] == [1, eps] and sp.simplify(first[2] - (eps - 1) / eps) == 0 and first[3] == 1
    assert [sp.sign(c.subs(eps, sp.Rational(1, 1000))) for c in first] == [1, 1, -1, 1]
    # a row of zeros: w^4 + 3w^2 + 2 -> the auxiliary polynomial's derivative 4w^3 + 6w
    rows = routh_array(w**4 + 3 * w**2 + 2, w)
    assert rows == [
        [1, 3, 2],
        [4, 6, 0],
        [sp.Rational(3, 2), 2, 0],
        [sp.Rational(2, 3), 0, 0],
        [2, 0, 0],
    ]


@pytest.mark.parametrize("d", range(0, 11))
def test_delay_bound_closed_form(d):
    S = stable_gain_interval(d, z, g, T)
    bound = gain_bound_closed_form(d, T)
    assert S.start == 0 and S.left_open and S.right_open
    assert abs(sp.N((S.end - bound) * T, 40)) < 1e-35
    # exact: the derived endpoint and 2 sin(pi/(2(2d+1))) have the same minimal polynomial
    X = sp.Symbol("X")
    assert sp.minimal_polynomial(S.end * T, X) == sp.minimal_polynomial(bound * T, X)


def test_delay_bounds_of_the_report():
    ends = [stable_gain_interval(d, z, g, T).end for d in (0, 1, 2)]
    for end, expected in zip(ends, [2 / T, 1 / T, (sp.sqrt(5) - 1) / (2 * T)]):
        assert sp.simplify(end - expected) == 0


def test_stability_map_vectorised_matches_roots():
    # the bound depends on gT only: check a small (g, T) grid numerically
    bound_x = float(stable_gain_interval(1, z, g, T).end * T)
    for gv in np.linspace(0.5, 30, 7):
        for Tv in (0.02, 0.1, 0.5):
            modulus = max_root_modulus([1, -1, gv * Tv])
            if abs(modulus - 1) > 1e-9:
                assert (gv * Tv < bound_x) == (modulus < 1)
