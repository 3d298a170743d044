"""derivations.other_plants: chapter 7's bound in T/tau and its numeric checks, against real values."""

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations import (
    characteristic_polynomial,
    closed_loop,
    evaluate_sequence,
    stable_interval,
    step_response,
    zoh_discretize,
)
from derivations.errors import InvalidArgumentError
from derivations.other_plants import (
    active_term,
    bisect_gain_bound,
    bound_curve,
    bound_in_ratio,
    has_square_root,
    in_exponential,
    largest_pole_modulus,
    loop_coefficients,
    motor_c2d,
    motor_step_by_recursion,
    motor_zoh_coefficients,
    pole_modulus_mp,
)

ct = pytest.importorskip("control")
s, z = sp.symbols("s z")
k = sp.Symbol("k", integer=True, nonnegative=True)
T, tau, K, x, E = sp.symbols("T tau K x E", positive=True)
R = sp.Rational


@pytest.fixture(scope="module")
def bounds():
    out = {}
    for d in (0, 1):
        G = zoh_discretize(1 / (s * (tau * s + 1)), s, z, T, delay=d)
        out[d] = stable_interval(characteristic_polynomial(K, G, z), z, K).sup
    return out


def test_largest_pole_modulus_real_values():
    assert largest_pole_modulus([1.0, -1.0, 0.25]) == pytest.approx(0.5)
    assert largest_pole_modulus([1.0, -1.0, 0.5]) == pytest.approx(2**-0.5)
    with pytest.raises(InvalidArgumentError):
        largest_pole_modulus([0.0, 1.0])


@given(st.floats(0.01, 1.9))
@settings(max_examples=30, deadline=None)
def test_loop_coefficients_of_the_report_loop(x_):
    # the report's loop T/(z - 1) with one sample of delay: z^2 - z + gT
    integrator = ct.tf([0.1], [1, -1], 0.1)
    c = loop_coefficients(integrator, x_ / 0.1, 1)
    assert np.allclose(c, [1.0, -1.0, x_])
    assert (largest_pole_modulus(c) < 1) == (x_ < 1)


def test_motor_c2d_matches_the_closed_form_coefficients():
    plant = motor_c2d(0.2, 0.1)
    b1, b0, a = motor_zoh_coefficients(1, 0.2, 0.1)
    assert np.allclose(plant.num[0][0], [float(b1), float(b0)], atol=1e-15)
    assert np.allclose(plant.den[0][0], [1, -(1 + float(a)), float(a)], atol=1e-15)
    with_e = motor_c2d(0.1, 0.01, 0.01)
    assert len(with_e.den[0][0]) == 4
    with pytest.raises(InvalidArgumentError):
        motor_c2d(-0.2, 0.1)


def test_bisection_finds_the_exact_bounds(bounds):
    for d in (0, 1):
        exact = float(bounds[d].subs({tau: R(1, 5), T: R(1, 10)}))
        assert bisect_gain_bound(motor_c2d(0.2, 0.1), d, 80.0) == pytest.approx(exact, rel=1e-10)
    assert bounds[0].subs({tau: R(1, 5), T: R(1, 10)}).evalf(8) == pytest.approx(21.809969, 1e-7)
    with pytest.raises(InvalidArgumentError):
        bisect_gain_bound(motor_c2d(0.2, 0.1), 1, 1.0)  # stable there


def test_bound_in_ratio_depends_on_x_only(bounds):
    terms = bound_in_ratio(bounds[0], T, tau, x)
    assert len(terms) == 2 and all(t.free_symbols == {x} for t in terms)
    assert bound_curve(terms, x)(0.5) * 0.5 / 2 == pytest.approx(1.0905, abs=1e-4)
    d1 = bound_in_ratio(bounds[1], T, tau, x)
    assert sum(has_square_root(t) for t in d1) == 2 and len(d1) == 3
    # K_max tau at T/tau = 0.5 times 1/tau = 5 is the bound at tau = 0.2, T = 0.1
    assert bound_curve(d1, x)(0.5) / 0.2 == pytest.approx(7.463603, abs=1e-6)
    with pytest.raises(InvalidArgumentError):
        bound_in_ratio(bounds[0] + K, T, tau, x)


def test_in_exponential_keeps_the_value(bounds):
    for term in bound_in_ratio(bounds[1], T, tau, x):
        shown = in_exponential(term, x, E)
        assert not shown.has(sp.exp)
        for v in (R(1, 3), 2, 7):
            assert abs(sp.N((shown.subs(E, sp.exp(x)) - term).subs(x, v), 30)) < 1e-25


def test_active_term_and_the_kink(bounds):
    terms = bound_in_ratio(bounds[0], T, tau, x)
    assert active_term(terms, x, R(1, 100)) != active_term(terms, x, 100)
    assert sp.limit(x * active_term(terms, x, 100), x, sp.oo) / 2 == 1


def test_pole_modulus_mp_straddles_the_quartic_bound():
    P = 50 / (s * (R(1, 10) * s + 1) * (R(1, 100) * s + 1))
    chi = characteristic_polynomial(K, zoh_discretize(P, s, z, R(1, 100), delay=1), z)
    sup = stable_interval(chi, z, K).sup
    with mpmath.workdps(60):
        Kf, eps = mpmath.mpf(str(sup)), mpmath.mpf(10) ** -30
        assert (
            pole_modulus_mp(chi, z, K, Kf * (1 - eps))
            < 1
            < pole_modulus_mp(chi, z, K, Kf * (1 + eps))
        )
    assert float(sup) == pytest.approx(0.8521199830, abs=1e-10)


def test_recursion_equals_the_exact_step_response():
    G = zoh_discretize(2 / (s * (R(1, 5) * s + 1)), s, z, R(1, 10), delay=1)
    exact = evaluate_sequence(step_response(closed_loop(1, G, z), z, k), k, range(30), dps=30)
    rec = motor_step_by_recursion(2, R(1, 5), R(1, 10), 30)
    with mpmath.workdps(40):
        assert max(abs(mpmath.mpf(str(a)) - b) for a, b in zip(exact, rec)) < 1e-25
    assert float(rec[3]) == pytest.approx(0.14715177646857694, abs=1e-15)
    with pytest.raises(InvalidArgumentError):
        motor_step_by_recursion(2, R(1, 5), R(1, 10), 3, delay=-1)
