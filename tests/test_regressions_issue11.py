"""Regressions of issue 11 ("tried as a new user would"): real plants through the pipeline.

Each case once failed (a traceback, a hang, a wrong number) or guards a
result that is easy to break; each is here once, with its verified value.
The references -- the power-series recursion, the state-space ZOH at 50
digits, the bisection on the spectral radius, ``mpmath.polyroots`` just
inside and just outside each stable-gain bound -- are in ``references.py``
and share no code with the library.  Floats in a plant are read as the
decimals they print (``0.2`` is 1/5), as everywhere in servo-z, so the
references use those rationals.
"""

from __future__ import annotations

import mpmath
import pytest
import sympy as sp
from references import (
    DPS,
    assert_close,
    bisect_gain_bound,
    mp_number,
    mp_terms,
    series_reference,
    spectral_radius,
    zoh_reference,
)

from derivations import (
    UnitCircleRootError,
    bilinear,
    characteristic_polynomial,
    closed_loop,
    evaluate_sequence,
    hurwitz_conditions,
    inverse_z,
    is_schur_stable,
    stable_interval,
    step_response,
    zoh_discretize,
)

s, z, w = sp.symbols("s z w")
k = sp.Symbol("k", integer=True, nonnegative=True)
K = sp.Symbol("K", positive=True)
g, T, tau = sp.symbols("g T tau", positive=True)
x = sp.Symbol("x", real=True)
R = sp.Rational


def _radius(P, gain):
    """Largest root modulus of P at K = gain, by ``mpmath.polyroots`` at 60 digits."""
    with mpmath.workdps(60):
        coeffs = [mp_number(c.subs(K, gain)) for c in sp.Poly(P, z).all_coeffs()]
        return max(abs(r) for r in mpmath.polyroots(coeffs, maxsteps=300, extraprec=300))


def _upper_bound_matches_bisection(P, expected):
    """stable_interval(P, z, K) = (0, b): b against ``expected`` (all its digits), a
    bisection, and the roots just inside and just outside b (1e-25 relative)."""
    S = stable_interval(P, z, K)
    assert isinstance(S, sp.Interval) and S.left_open and S.right_open, S
    assert S.inf == 0
    b = mp_number(S.sup)
    with mpmath.workdps(DPS):
        digits = mpmath.mpf(10) ** (5 - len(expected))
        assert abs(b - mpmath.mpf(expected)) <= digits * abs(b), (S.sup, expected)
        bound = bisect_gain_bound(P.subs(K, x), z, x, R(1, 10**6), +1)
        assert abs(b - bound) <= mpmath.mpf(10) ** -20 * abs(bound), (S.sup, bound)
        # below 0 the loop is unstable (the integrator's pole leaves z = 1 outwards)
        terms = mp_terms(P.subs(K, x), z, x)
        assert spectral_radius(terms, -mpmath.mpf(1) / 10**6) >= 1
    end = sp.N(S.sup, 60)
    assert (
        _radius(P, end * (1 - sp.Float("1e-25", 60)))
        < 1
        < _radius(P, end * (1 + sp.Float("1e-25", 60)))
    )
    return S


# 1 --------------------------------------------------------------------------


def _case1_plant():
    return zoh_discretize(2 / (s * (0.2 * s + 1)), s, z, 0.1, delay=1)


def test_1_decimal_plant_with_delay_zoh():
    G = _case1_plant()
    assert not G.has(sp.Float)
    assert_close(
        series_reference(G, z, 21),
        zoh_reference(2 / (s * (R(1, 5) * s + 1)), s, R(1, 10), 21, delay=1),
    )


def test_1_decimal_plant_with_delay_step_response_is_fast_and_right():
    G = _case1_plant()
    H = closed_loop(1, G, z)
    y = step_response(H, z, k)  # was > 12 min; its time is measured in bench/bench_plants.py
    assert y.has(sp.RootSum)  # a cubic with coefficients in exp(-1/2)
    assert_close(
        evaluate_sequence(y, k, range(40), dps=40), series_reference(H * z / (z - 1), z, 40)
    )


def test_1_decimal_plant_with_delay_stable_gains():
    G = _case1_plant()
    _upper_bound_matches_bisection(characteristic_polynomial(K, G, z), "3.731801578052340971493993")


# 2 --------------------------------------------------------------------------


def _dc_motor():
    return zoh_discretize(50 / (s * (0.1 * s + 1) * (0.01 * s + 1)), s, z, 0.01, delay=1)


def test_2_dc_motor_zoh():
    G = _dc_motor()
    reference = zoh_reference(50 / (s * (s / 10 + 1) * (s / 100 + 1)), s, R(1, 100), 21, delay=1)
    assert_close(series_reference(G, z, 21), reference)


@pytest.mark.slow  # shares its case with test_real_plant_cases
def test_2_dc_motor_stable_gains():
    _upper_bound_matches_bisection(
        characteristic_polynomial(K, _dc_motor(), z), "0.852119983007187047979609"
    )


@pytest.mark.slow  # shares its case with test_real_plant_cases
def test_2_dc_motor_step_response_at_unit_gain():
    H = closed_loop(1, _dc_motor(), z)
    y = step_response(H, z, k)
    assert_close(
        evaluate_sequence(y, k, range(40), dps=40), series_reference(H * z / (z - 1), z, 40)
    )


# 3 --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "delay, expected",
    [
        (0, "2.392211191177332814376553"),
        (1, "0.8047185265209062717901801"),
        (2, "0.5068631968882921042870489"),  # raised TypeError
    ],
)
def test_3_motor_with_unit_time_constant_and_delay(delay, expected):
    G = zoh_discretize(K / (s * (s + 1)), s, z, 1, delay=delay)
    _upper_bound_matches_bisection(characteristic_polynomial(1, G, z), expected)


# 4 --------------------------------------------------------------------------


def test_4_first_order_lag_symbolic_step_response():
    """Raised 'cannot solve the pole-structure condition exp(T/tau) - 1 = 0' before."""
    y = step_response(zoh_discretize(1 / (tau * s + 1), s, z, T), z, k)
    assert sp.simplify(y - (1 - sp.exp(-k * T / tau))) == 0


@pytest.mark.slow  # a few seconds: left out of `make check`
@pytest.mark.parametrize("delay", [0, 1])
def test_4_symbolic_time_constant_gains_in_closed_form(delay):
    """A bare PolynomialError before; now a closed form that equals the numeric path."""
    chi = characteristic_polynomial(
        K, zoh_discretize(1 / (s * (tau * s + 1)), s, z, T, delay=delay), z
    )
    S = stable_interval(chi, z, K)
    assert S.start == 0 and S.end.has(sp.exp) and not S.end.has(sp.Float)
    for Tv, tv in ((1, 1), (R(1, 10), R(1, 5)), (5, 1)):
        numeric = stable_interval(chi.subs({T: Tv, tau: tv}), z, K)
        assert abs(sp.N(S.end.subs({T: Tv, tau: tv}) - numeric.end, 40)) < 1e-30


def test_4_symbolic_time_constant_two_delays_is_a_clear_refusal():
    chi = characteristic_polynomial(K, zoh_discretize(1 / (s * (tau * s + 1)), s, z, T, delay=2), z)
    with pytest.raises(ValueError, match="substitute numbers"):
        stable_interval(chi, z, K)


# 5 --------------------------------------------------------------------------


@pytest.mark.slow  # shares its case with test_real_plant_cases
def test_5_quadruple_complex_pair_inverse_z():
    G = s / (s**2 + 2 * s + 2) ** 4
    Gz = zoh_discretize(G, s, z, R(1, 10))
    f = inverse_z(Gz, z, k)
    reference = series_reference(Gz, z, 30)
    assert_close(reference, zoh_reference(G, s, R(1, 10), 30))
    scale = max(abs(v) for v in reference)  # the sequence is small: compare relative to it
    assert scale > 1e-8
    # the closed form evaluated by mpmath at 80 digits (evaluate_sequence takes ~4 s for 30)
    closed = sp.lambdify(k, f, "mpmath")
    with mpmath.workdps(80):
        values = [closed(mpmath.mpf(n)) for n in range(30)]
    assert_close(values, reference, tol=1e-30, scale=scale)
    some = [0, 7, 29]
    numbers = evaluate_sequence(f, k, some, dps=30)
    assert_close(numbers, [reference[n] for n in some], scale=scale)


# 6 --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "delay, special",
    [(2, R(4, 27)), (3, R(27, 256))],
    ids=["d=2", "d=3"],
)
def test_6_report_loop_with_delay_symbolic(delay, special):
    H = g * T / (z ** (delay + 1) - z**delay + g * T)
    y = step_response(H, z, k)
    assert isinstance(y, sp.Piecewise)
    first = y.args[0][1]
    assert first == sp.Eq(T, special / g)
    # that special value is where the characteristic polynomial has a double root
    c = sp.Symbol("c", positive=True)
    disc = sp.discriminant(z ** (delay + 1) - z**delay + c, z)
    assert disc.subs(c, special) == 0
    assert set(sp.solve(disc, c)) == {special}
    for values in ({g: 1, T: R(1, 10)}, {g: 1, T: special}, {g: 2, T: special / 2}):
        numbers = evaluate_sequence(y, k, range(40), dps=40, subs=values)
        assert_close(numbers, series_reference((H * z / (z - 1)).subs(values), z, 40))


# 7 --------------------------------------------------------------------------


@pytest.mark.slow  # shares its case with test_real_plant_cases
@pytest.mark.parametrize(
    "G", [1 / (s**4 + s + 1), 1 / (s**5 + 2 * s + 1)], ids=["quartic", "quintic"]
)
def test_7_plants_without_closed_form_poles(G):
    Gz = zoh_discretize(G, s, z, R(1, 10))
    assert_close(series_reference(Gz, z, 21), zoh_reference(G, s, R(1, 10), 21))


# 8 --------------------------------------------------------------------------


def test_8_inverse_z_of_a_complex_pole():
    assert inverse_z(z / (z - sp.I), z, k) == sp.I**k


def test_8_zoh_of_a_complex_coefficient_plant():
    Tv = R(1, 10)
    Gz = zoh_discretize(1 / (s + sp.I), s, z, Tv)
    # x' = -i x + u: h(0) = 0, h(k) = (1 - e^{-iT}) e^{-iT(k-1)} / i for k >= 1
    with mpmath.workdps(DPS):
        Tm = mpmath.mpf(1) / 10
        e = mpmath.exp(-1j * Tm)
        closed = [mpmath.mpc(0)] + [(1 - e) * e ** (n - 1) / 1j for n in range(1, 21)]
    assert_close(closed, zoh_reference(1 / (s + sp.I), s, Tv, 21), tol=1e-40)
    assert_close(series_reference(Gz, z, 21), closed)
    # complex coefficients are not put in real form: inverse_z keeps them
    assert Gz.has(sp.I)
    assert_close(evaluate_sequence(inverse_z(Gz, z, k), k, range(21), dps=40), closed)


# jury_conditions refusing complex coefficients: tests/test_jury.py


def test_8_stable_interval_refuses_complex_coefficients():
    with pytest.raises(ValueError, match="complex"):
        stable_interval(z**2 - sp.I * z / 2 + K, z, K)


def test_8_is_schur_stable_decides_complex_coefficients():
    assert is_schur_stable([1, -sp.I / 2, R(1, 4)]) is True  # roots of modulus 1/2
    assert is_schur_stable([1, -sp.I]) is False  # the root i
    assert is_schur_stable([1, sp.I / 2]) is True and is_schur_stable([1, 2 * sp.I]) is False


# 9 --------------------------------------------------------------------------


def test_9_root_at_minus_one_standard_map():
    with pytest.raises(UnitCircleRootError, match="z = -1"):
        bilinear((z + 1) * (z - R(1, 2)), z, w)


def test_9_root_at_minus_one_report_map():
    Q = bilinear((z + 1) * (z - R(1, 2)), z, w, mapping="report")
    assert sp.expand(Q - (w**2 + 3 * w)) == 0
    conditions = hurwitz_conditions(Q, w)
    assert not all(c is sp.true for c in conditions)
    assert sp.false in conditions
    assert is_schur_stable([1, R(1, 2), -R(1, 2)]) is False  # (z + 1)(z - 1/2)


def test_9_root_at_one_report_map():
    with pytest.raises(UnitCircleRootError, match="z = 1"):
        bilinear((z - 1) * (z + R(1, 3)), z, w, mapping="report")
    assert issubclass(UnitCircleRootError, ValueError)


# 10 -------------------------------------------------------------------------


def test_10_radicals_refused_for_a_symbolic_cubic():
    with pytest.raises(ValueError, match="form='roots'"):
        step_response(g * T / (z**3 - z**2 + g * T), z, k, form="radicals")


def test_10_roots_form_of_a_rational_quadratic():
    H = R(1, 2) / (z**2 - z + R(1, 2))
    summed = step_response(H, z, k, form="roots")
    assert summed.has(sp.RootSum)
    default = step_response(H, z, k)
    assert not default.has(sp.RootSum)
    reference = series_reference(H * z / (z - 1), z, 30)
    assert_close(evaluate_sequence(summed, k, range(30), dps=40), reference)
    assert_close(evaluate_sequence(default, k, range(30), dps=40), reference)


def test_strings_are_never_evaluated():
    with pytest.raises(TypeError, match="strings are never evaluated"):
        is_schur_stable(["__import__('os').system('true')", 1])
