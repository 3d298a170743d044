"""Every equation of the seed report: reproduced where right, refuted where wrong."""

import sympy as sp
from conftest import series_coefficients

from derivations import (
    bilinear,
    characteristic_polynomial,
    closed_loop,
    hurwitz_matrix,
    hurwitz_minors,
    inverse_z,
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


def test_eq13_is_not_the_impulse_response():
    # the report's g(k) is the inverse z-transform of its G(z) = r * eq. (4): r h(k)
    values = {g: sp.Rational(1, 10), T: 1, r: 1}
    reference = series_coefficients((r * EQUATIONS["4"]).subs(values), z, 6)
    claimed = [sp.N(EQUATIONS["13"](i).subs(values)) for i in range(6)]
    assert all(abs(c - sp.N(v)) > 1e-1 for c, v in zip(claimed, reference))
    # the library's inverse z-transform of eq. (4) does reproduce the power series
    h = inverse_z(H, z, k).subs(values)
    assert all(abs(sp.N(h.subs(k, i) - v)) < 1e-20 for i, v in enumerate(reference))
    # and the step response is the running sum of the impulse response (report: r * sum g(k))
    y = step_response(H, z, k, r=r).subs(values)
    assert all(
        abs(sp.N(y.subs(k, i) - sum(reference[: i + 1]))) < 1e-20 for i in range(len(reference))
    )


def test_inverse_of_a_over_1_plus_b_zinv_is_a_times_minus_b_to_the_k():
    # report eq. (12) -> (13) writes a b^k; the series of a z / (z + b) says a (-b)^k
    a, b = sp.Rational(3, 2), sp.Rational(1, 3)
    coeffs = series_coefficients(a * z / (z + b), z, 6)
    assert coeffs == [a * (-b) ** i for i in range(6)]
    assert coeffs != [a * b**i for i in range(6)]


def test_eq9_at_gT_one_quarter_is_a_double_root_neither_case_of_5_1():
    assert [w.subs(g, 1 / (4 * T)) for w in EQUATIONS["9"]] == [-3, -3]


def test_real_parts_of_z_poles_say_nothing_about_stability():
    # section 5.1's "real parts negative" applied to eq. (4): at gT = 1/2 the z-poles have
    # real part 1/2 yet |z| < 1, stable; the w-plane roots of eq. (8) have real part -1
    poles = sp.Poly(chi.subs(g, sp.Rational(1, 2) / T), z).nroots()
    assert all(sp.re(p) > 0 and abs(p) < 1 for p in poles)
    for w0 in EQUATIONS["9"]:
        assert sp.re(w0.subs(g, sp.Rational(1, 2) / T)) == -1


def test_steady_state_gain_of_eq4_is_one_for_every_g():
    # section 3's "定常ゲイン" (steady-state gain) is not what is entered: it is 1 for every g
    assert sp.simplify(EQUATIONS["4"].subs(z, 1)) == 1
