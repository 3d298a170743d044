"""Every equation of the seed report: reproduced where right, refuted where wrong."""

import sympy as sp
from conftest import series_coefficients

from derivations import (
    bilinear,
    characteristic_polynomial,
    closed_loop,
    hurwitz_matrix,
    hurwitz_minors,
    stable_interval,
    step_response,
    zoh_discretize,
)
from derivations.lab.report_equations import EQUATIONS, symbols

S = symbols()
z, s, k, g, T, r = (S[n] for n in "z s k g T r".split())
plant = zoh_discretize(1 / s, s, z, T)
delayed = zoh_discretize(1 / s, s, z, T, delay=1)
H = closed_loop(g, delayed, z)
chi = characteristic_polynomial(g, delayed, z)


def same(a, b):
    return sp.simplify(a - b) == 0


# --- right ---------------------------------------------------------------
def test_eq2_eq3_eq4_eq5_are_right():
    assert same(plant, EQUATIONS["2"])
    assert same(delayed, EQUATIONS["3"])
    assert same(H, EQUATIONS["4"])
    assert stable_interval(chi, z, g) == EQUATIONS["5"]


def test_eq8_w_plane_polynomial_is_right():
    assert same(bilinear(chi, z, s, mapping="report"), EQUATIONS["8"])
    assert same(EQUATIONS["7"].subs(s, 2), 3)  # the report's map is z = (s+1)/(s-1)


def test_hurwitz_matrix_is_right():
    assert hurwitz_matrix(EQUATIONS["8"], s) == EQUATIONS["4.1 matrix"]


def test_eq9_roots_are_right():
    for root in EQUATIONS["9"]:
        assert same(EQUATIONS["8"].subs(s, root), 0)


def test_eq10_is_right():
    assert same(EQUATIONS["10"], H * r * z / (z - 1))


# --- wrong ---------------------------------------------------------------
def test_eq6_has_x_where_z_belongs():
    assert not same(EQUATIONS["6"], chi)
    assert same(EQUATIONS["6"].subs(S["x"], z), chi)


def test_hurwitz_determinant_does_not_give_2_over_T():
    minors = hurwitz_minors(EQUATIONS["8"], s)
    assert same(minors[-1], 2 * EQUATIONS["4.1 determinant"])
    # the determinant condition with gT > 0 is gT < 1, not gT < 2
    xs = sp.Symbol("xs", positive=True)
    solution = sp.solve_univariate_inequality(
        EQUATIONS["4.1 determinant"].subs(g * T, xs) > 0, xs, relational=False
    )
    assert solution.intersect(sp.Interval.open(0, sp.oo)) == sp.Interval.open(0, 1)
    # a gain the report's "g < 2/T" admits is unstable: g = 1.5/T
    assert EQUATIONS["4.1 conclusion"].subs(g, sp.Rational(3, 2) / T)
    assert sp.Rational(3, 2) / T not in stable_interval(chi, z, g)


def test_section_5_1_real_case_is_always_satisfied_not_g_lt_2_over_T():
    # for 0 < gT < 1/4: -(1 - gT) + sqrt(1 - 4gT) < 0  <=>  (gT)^2 + 2 gT > 0: always true
    xs = sp.Symbol("xs", positive=True)
    lhs = -(1 - xs) + sp.sqrt(1 - 4 * xs)
    for value in (sp.Rational(1, 100), sp.Rational(1, 10), sp.Rational(24, 100)):
        assert lhs.subs(xs, value) < 0
    assert same((1 - xs) ** 2 - (1 - 4 * xs), xs**2 + 2 * xs)


def test_eq11_factorisation_is_wrong():
    assert not same(sp.expand(EQUATIONS["11 factorisation"]), z**2 - z + g * T)
    # the right one: (z - (1 + sqrt(1-4gT))/2)(z - (1 - sqrt(1-4gT))/2)
    root = sp.sqrt(1 - 4 * g * T)
    assert same(sp.expand((z - (1 + root) / 2) * (z - (1 - root) / 2)), z**2 - z + g * T)


def test_eq11_partial_fractions_are_wrong():
    # the report's expansion is meant to equal G(z)/z = r gT / ((z^2 - z + gT) z)
    claimed = EQUATIONS["11 partial fractions"]
    target = r * g * T / ((z**2 - z + g * T) * z)
    point = {g: sp.Rational(1, 10), T: 1, r: 1, z: 3}
    assert abs(sp.N((claimed - target).subs(point))) > 1e-3


def test_eq13_sequence_is_wrong():
    values = {g: sp.Rational(1, 10), T: 1, r: 1}
    reference = series_coefficients(EQUATIONS["10"].subs(values), z, 6)
    claimed = [sp.N(EQUATIONS["13"](i).subs(values)) for i in range(6)]
    assert any(abs(c - sp.N(v)) > 1e-3 for c, v in zip(claimed, reference))
    # the derived closed form does reproduce the recursion
    y = step_response(H, z, k, r=r).subs(values)
    assert all(abs(sp.N(y.subs(k, i) - v)) < 1e-20 for i, v in enumerate(reference))
