"""The cases of issue 11 ("tried as a new user would"), each with its verified value.

References share no code with the library: the power-series recursion of
Y(z) in mpmath (``test_real_plants.series_reference``, shared by the issue-11 tests), and the largest root modulus from ``mpmath.polyroots`` just
inside and just outside each stable-gain bound.
"""

import mpmath
import pytest
import sympy as sp
from conftest import T, g, k, s, z
from references import series_reference

from derivations import (
    UnitCircleRootError,
    bilinear,
    characteristic_polynomial,
    closed_loop,
    evaluate_sequence,
    from_control,
    hurwitz_conditions,
    inverse_z,
    is_schur_stable,
    jury_conditions,
    stable_interval,
    step_response,
    to_control,
    zoh_discretize,
)

K, tau = sp.symbols("K tau", positive=True)


def max_error(f, F, n=30):
    with mpmath.workdps(50):
        ref = series_reference(F, z, n)
        values = evaluate_sequence(f, k, range(n), dps=40)
        return max(
            abs(
                mpmath.mpmathify(sp.N(sp.re(v), 45)) + 1j * mpmath.mpmathify(sp.N(sp.im(v), 45)) - r
            )
            for v, r in zip(values, ref)
        )


def radius(chi, gain):
    with mpmath.workdps(60):
        coeffs = [mpmath.mpmathify(sp.N(c.subs(K, gain), 70)) for c in sp.Poly(chi, z).all_coeffs()]
        return max(abs(r) for r in mpmath.polyroots(coeffs, maxsteps=300, extraprec=300))


def assert_bound(chi, bound, digits):
    end = sp.N(bound, 60)
    assert sp.Abs(end - sp.Float(digits, 60)) < sp.Float(10) ** (5 - len(digits))
    assert (
        radius(chi, end * (1 - sp.Float("1e-25", 60)))
        < 1
        < radius(chi, end * (1 + sp.Float("1e-25", 60)))
    )


G_TAU = zoh_discretize(2 / (s * (sp.Rational(1, 5) * s + 1)), s, z, sp.Rational(1, 10), delay=1)


def test_time_constant_loop_step_response_and_gains():
    """Ran > 12 min before: a cubic with coefficients in exp(-1/2)."""
    H = closed_loop(1, G_TAU, z)
    y = step_response(H, z, k)
    assert y.has(sp.RootSum)
    assert max_error(y, H * z / (z - 1)) < 1e-25
    assert_bound(
        characteristic_polynomial(K, G_TAU, z),
        stable_interval(characteristic_polynomial(K, G_TAU, z), z, K).end,
        "3.731801578052340971493993",
    )


@pytest.mark.parametrize(
    "delay, digits",
    [
        (0, "2.392211191177332814376553"),
        (1, "0.8047185265209062717901801"),
        (2, "0.5068631968882921042870489"),
    ],
)
def test_second_order_plant_gains_for_each_delay(delay, digits):
    """d = 2 raised TypeError (comparison of non-real roots) before."""
    chi = characteristic_polynomial(K, zoh_discretize(1 / (s * (s + 1)), s, z, 1, delay=delay), z)
    assert_bound(chi, stable_interval(chi, z, K).end, digits)


@pytest.mark.slow  # a few seconds: left out of `make check`
def test_dc_motor_with_electrical_pole():
    """No result in 200 s before (a quartic in exp(-1/10), exp(-1))."""
    G = zoh_discretize(50 / (s * (s / 10 + 1) * (s / 100 + 1)), s, z, sp.Rational(1, 100), delay=1)
    chi = characteristic_polynomial(K, G, z)
    assert_bound(chi, stable_interval(chi, z, K).end, "0.8521199830071870479796093")
    H = closed_loop(1, G, z)
    assert max_error(step_response(H, z, k), H * z / (z - 1)) < 1e-25


def test_symbolic_time_constant_step_response():
    """Raised 'cannot solve the pole-structure condition exp(T/tau) - 1 = 0' before."""
    y = step_response(zoh_discretize(1 / (tau * s + 1), s, z, T), z, k)
    assert sp.simplify(y - (1 - sp.exp(-k * T / tau))) == 0


@pytest.mark.slow  # a few seconds: left out of `make check`
@pytest.mark.parametrize("delay", [0, 1])
def test_symbolic_time_constant_gains_in_closed_form(delay):
    """A bare PolynomialError before; now a closed form that equals the numeric path."""
    chi = characteristic_polynomial(
        K, zoh_discretize(1 / (s * (tau * s + 1)), s, z, T, delay=delay), z
    )
    S = stable_interval(chi, z, K)
    assert S.start == 0 and S.end.has(sp.exp) and not S.end.has(sp.Float)
    for Tv, tv in ((1, 1), (sp.Rational(1, 10), sp.Rational(1, 5)), (5, 1)):
        numeric = stable_interval(chi.subs({T: Tv, tau: tv}), z, K)
        assert abs(sp.N(S.end.subs({T: Tv, tau: tv}) - numeric.end, 40)) < 1e-30


def test_symbolic_time_constant_two_delays_is_a_clear_refusal():
    chi = characteristic_polynomial(K, zoh_discretize(1 / (s * (tau * s + 1)), s, z, T, delay=2), z)
    with pytest.raises(ValueError, match="substitute numbers"):
        stable_interval(chi, z, K)


@pytest.mark.slow  # a few seconds: left out of `make check`
def test_inverse_z_keeps_the_factors_of_a_repeated_pair():
    """The library expanded the degree-8 denominator and refused it before."""
    G = zoh_discretize(s / (s**2 + 2 * s + 2) ** 4, s, z, sp.Rational(1, 10))
    f = inverse_z(G, z, k)
    assert max_error(f, G, 20) < 1e-25


@pytest.mark.slow  # a few seconds: left out of `make check`
@pytest.mark.parametrize(
    "delay, special",
    [(2, sp.Eq(T, sp.Rational(4, 27) / g)), (3, sp.Eq(T, sp.Rational(27, 256) / g))],
)
def test_report_loop_with_more_delay_symbolic(delay, special):
    """Refused before (a cubic/quartic with symbolic coefficients)."""
    H = g * T / (z ** (delay + 1) - z**delay + g * T)
    y = step_response(H, z, k)
    assert isinstance(y, sp.Piecewise) and y.args[0][1] == special
    values = {g: 1, T: sp.Rational(1, 10)}
    assert max_error(y.subs(values), (H * z / (z - 1)).subs(values)) < 1e-25
    at_special = {g: 1, T: special.rhs.subs(g, 1)}
    assert max_error(y.subs(at_special), (H * z / (z - 1)).subs(at_special)) < 1e-25


def test_complex_coefficients_are_not_put_in_real_form():
    assert inverse_z(z / (z - sp.I), z, k) == sp.I**k
    G = zoh_discretize(1 / (s + sp.I), s, z, sp.Rational(1, 10))
    assert max_error(inverse_z(G, z, k), G, 10) < 1e-25
    assert G.has(sp.I)
    with pytest.raises(ValueError, match="complex"):
        jury_conditions(z**2 + sp.I * z / 4, z)
    with pytest.raises(ValueError, match="complex"):
        stable_interval(z**2 + sp.I * g * z / 4, z, g)
    assert is_schur_stable([1, sp.I / 2]) and not is_schur_stable([1, 2 * sp.I])


def test_bilinear_reports_the_root_on_the_unit_circle():
    w = sp.Symbol("w")
    with pytest.raises(UnitCircleRootError, match="z = -1"):
        bilinear((z + 1) * (z - sp.Rational(1, 2)), z, w)
    Q = bilinear((z + 1) * (z - sp.Rational(1, 2)), z, w, mapping="report")
    assert not all(bool(c) for c in hurwitz_conditions(Q, w))
    with pytest.raises(UnitCircleRootError, match="z = 1"):
        bilinear((z - 1) * (z + sp.Rational(1, 3)), z, w, mapping="report")
    assert not is_schur_stable([1, sp.Rational(1, 2), -sp.Rational(1, 2)])


def test_forms():
    H = g * T / (z**3 - z**2 + g * T)
    with pytest.raises(ValueError, match="form='roots'"):
        step_response(H, z, k, form="radicals")
    quadratic = sp.Rational(1, 10) / (z**2 - z + sp.Rational(1, 10))
    summed = step_response(quadratic, z, k, form="roots")
    assert summed.has(sp.RootSum)
    explicit = step_response(quadratic, z, k)
    values = evaluate_sequence(summed, k, range(8), dps=30)
    assert all(abs(sp.N(explicit.subs(k, i) - v, 30)) < 1e-25 for i, v in enumerate(values))


@pytest.mark.slow  # a few seconds: left out of `make check`
def test_python_control_round_trip():
    H = sp.Rational(1, 2) / (z**2 - z + sp.Rational(1, 2))
    sys = to_control(H, z, 0.1, name="loop")
    assert sys.dt == 0.1 and sys.name == "loop"
    assert sp.simplify(from_control(sys, z).expr - H) == 0


def test_strings_are_never_evaluated():
    with pytest.raises(TypeError, match="strings are never evaluated"):
        is_schur_stable(["__import__('os').system('true')", 1])
