"""Final values, system type, error constants, steady errors and other inputs (issue 20, item 3).

References: the difference equation run forward in 40-digit arithmetic
(tests/references.py), numpy roots for stability.
"""

import mpmath
import pytest
import sympy as sp
from conftest import T, g, k, s, z
from hypothesis import assume, given
from hypothesis import strategies as st
from references import max_root_modulus, series_reference

from derivations import (
    ErrorConstants,
    InvalidArgumentError,
    disturbance_offset,
    error_constants,
    final_value,
    response,
    steady_state_error,
    system_type,
    zoh_discretize,
)

K = sp.Symbol("K")
half = sp.Rational(1, 2)


def _close(a, b, tol=1e-25):
    with mpmath.workdps(40):
        a, b = mpmath.mpf(sp.N(a, 40)), mpmath.mpf(b)
        return abs(a - b) <= tol * max(1, abs(b))


def test_final_value_of_a_stable_step_response():
    assert final_value(z / (z - 1) * half / (z - half), z) == 1


def test_final_value_refuses_without_a_limit():
    with pytest.raises(InvalidArgumentError, match="unit circle"):
        final_value(z / (z - 2), z)
    with pytest.raises(InvalidArgumentError, match="unit circle"):
        final_value(z / (z + 1), z)  # (-1)^k: a pole on the circle
    with pytest.raises(InvalidArgumentError, match="unit circle"):
        final_value(z / (z - 1) ** 2, z)  # the ramp


def test_final_value_of_the_report_loop_is_conditional():
    F = g * T / (z**2 - z + g * T) * z / (z - 1)
    value = final_value(F, z, param=g)
    assert value == sp.Piecewise((1, g < 1 / T))
    assert final_value(F.subs({g: 1, T: half}), z) == 1
    with pytest.raises(InvalidArgumentError):
        final_value(F.subs({g: 2, T: 1}), z)


def test_final_value_with_exponentials():
    p = sp.exp(-half)
    F = (1 - p) / (z - p) * z / (z - 1)
    assert final_value(F, z) == 1


@st.composite
def stable_rational(draw):
    """A stable H(z): 1-3 real poles, maybe a complex pair, maybe a zero, delay 0-3."""
    poles = draw(
        st.lists(st.fractions("-9/10", "9/10", max_denominator=10), min_size=1, max_size=3)
    )
    den = sp.Mul(*(z - sp.Rational(p) for p in poles))
    if draw(st.booleans()):
        r = sp.Rational(draw(st.fractions("1/10", "9/10", max_denominator=10)))
        c = sp.Rational(draw(st.fractions(-1, 1, max_denominator=5)))
        den *= z**2 - 2 * r * c * z + r**2
    num = sp.Integer(draw(st.integers(1, 3)))
    if draw(st.booleans()):
        num *= z - sp.Rational(draw(st.fractions(-2, 2, max_denominator=5)))
    den *= z ** draw(st.integers(0, 3))
    return num / den


@given(stable_rational())
def test_final_value_matches_the_recursion(H):
    F = H * z / (z - 1)
    value = final_value(F, z)
    tail = series_reference(F, z, 400)[-1]
    assert abs(mpmath.mpf(sp.N(value, 40)) - tail) < mpmath.mpf(10) ** -12


def test_system_type_and_error_constants_of_the_report_loop():
    L = g * T / (z * (z - 1))
    assert system_type(L, z) == 1
    assert error_constants(L, z, T) == ErrorConstants(sp.oo, g, 0)
    assert system_type(g * T**2 * (z + 1) / (2 * (z - 1) ** 2), z) == 2
    assert system_type(half / (z - half), z) == 0
    assert system_type((z - 1) / (z - 1) ** 2, z) == 1  # a zero at 1 cancels one pole


def test_error_constants_of_a_type_zero_and_a_type_two_loop():
    assert error_constants(half / (z - half), z, T) == ErrorConstants(1, 0, 0)
    L = T**2 * (z + 1) / (2 * (z - 1) ** 2)  # ZOH of 1/s^2
    assert error_constants(L, z, T) == ErrorConstants(sp.oo, sp.oo, 1)


@pytest.mark.parametrize("d", [0, 1, 2, 3])
def test_report_loop_errors_for_every_delay(d):
    G = zoh_discretize(1 / s, s, z, T, delay=d)
    step = steady_state_error(g, G, z, T, "step")
    ramp = steady_state_error(g, G, z, T, "ramp")
    parabola = steady_state_error(g, G, z, T, "parabola")
    assert isinstance(ramp, sp.Piecewise)
    assert step.args[0][0] == 0 and ramp.args[0][0] == 1 / g and parabola.args[0][0] == sp.oo
    # the condition is the stable interval: g = 0.9 x bound inside, 1.1 x bound outside
    bound = {0: 2, 1: 1, 2: (sp.sqrt(5) - 1) / 2, 3: None}[d]
    if bound is not None:
        cond = ramp.args[0][1]
        assert cond.subs({g: sp.Rational(9, 10) * bound, T: 1}) == sp.true
        assert cond.subs({g: sp.Rational(11, 10) * bound, T: 1}) == sp.false


def test_ramp_error_matches_the_recursion_on_a_real_plant():
    G = zoh_discretize(1 / (s * (s + 1)), s, z, 1, delay=1)
    Kv = half
    value = steady_state_error(Kv, G, z, 1, "ramp")
    assert value == 2
    E = z / (z - 1) ** 2 / (1 + Kv * G)
    assert abs(series_reference(E, z, 600)[-1] - 2) < mpmath.mpf(10) ** -15
    cond = steady_state_error(K, G, z, 1, "ramp")
    assert cond.args[0][0] == 1 / K
    assert cond.args[0][1].subs(K, half) == sp.true
    assert cond.args[0][1].subs(K, 1) == sp.false  # K_max = 0.8047...


def test_steady_state_error_refuses_an_unstable_loop():
    G = zoh_discretize(1 / (s * (s + 1)), s, z, 1, delay=1)
    with pytest.raises(InvalidArgumentError, match="not stable"):
        steady_state_error(2, G, z, 1)
    with pytest.raises(InvalidArgumentError, match="not stable"):  # a PI that cannot stabilise
        steady_state_error(K * (z - half) / (z - 1), G, z, 1, "ramp")
    with pytest.raises(InvalidArgumentError, match="input"):
        steady_state_error(half, G, z, 1, "sine")


def test_pi_controller_removes_the_ramp_error():
    G = zoh_discretize(1 / (s * (s + 1)), s, z, 1, delay=1)
    C = sp.Rational(1, 10) * (z - sp.Rational(9, 10)) / (z - 1)
    assert max_root_modulus(sp.fraction(sp.together(1 + C * G))[0], z) < 1
    assert steady_state_error(C, G, z, 1, "ramp") == 0
    assert steady_state_error(C, G, z, 1, "step") == 0


def test_internally_unstable_loop_has_no_steady_state_error():
    # the controller's zero cancels the plant's unstable pole: y looks fine, the loop is not
    C = K * (z - 2) / (z - 1)
    G = sp.Rational(1, 10) / (z - 2)
    with pytest.warns(Warning), pytest.raises(InvalidArgumentError, match="not stable"):
        steady_state_error(C, G, z, 1)


def test_load_torque_offset_of_the_servo():
    # disturbance before the integrator: proportional control leaves w/g
    for d in range(4):
        G = zoh_discretize(1 / s, s, z, T, delay=d)
        Gw = zoh_discretize(1 / s, s, z, T)
        offset = disturbance_offset(g, G, z, disturbance_path=Gw, magnitude=3)
        assert offset.args[0][0] == 3 / g
    # numbers: the recursion of Y = G_w W / (1 + C G)
    G = zoh_discretize(1 / s, s, z, half, delay=1)
    Gw = zoh_discretize(1 / s, s, z, half)
    assert disturbance_offset(1, G, z, disturbance_path=Gw) == 1
    Y = Gw * z / (z - 1) / (1 + G)
    assert abs(series_reference(Y, z, 300)[-1] - 1) < mpmath.mpf(10) ** -20
    # an integrator in the controller rejects it
    C = sp.Rational(1, 5) * (z - sp.Rational(4, 5)) / (z - 1)
    assert disturbance_offset(C, G, z, disturbance_path=Gw) == 0


def test_response_to_other_inputs_matches_the_recursion():
    H = g * T / (z**2 - z + g * T)
    values = {g: 2, T: sp.Rational(1, 10)}
    for name, R in (("step", z / (z - 1)), ("ramp", z / (z - 1) ** 2), ("impulse", 1)):
        y = response(H, z, k, name)
        ref = series_reference(H * R, z, 12, subs=values)
        for n in range(12):
            assert _close(y.subs(values).subs(k, n), ref[n]), (name, n)
    R = z / (z - sp.Rational(1, 3)) + z / (z + 1)
    y = response(half / (z - half), z, k, R)
    ref = series_reference(half / (z - half) * R, z, 10)
    assert all(_close(y.subs(k, n), ref[n]) for n in range(10))
    with pytest.raises(InvalidArgumentError):
        response(H, z, k, "chirp")
    with pytest.raises(InvalidArgumentError):
        response(H, z, k, z**4 / (z - 1))  # H R improper: not causal


@st.composite
def servo_loops(draw):
    """A type-1 plant 1/(s(tau s + 1)) or 1/s, ZOH, delay 0-2, with a gain well inside the stable set."""
    tau = draw(st.sampled_from([None, sp.Rational(1, 5), sp.Rational(1, 2), 1]))
    d = draw(st.integers(0, 2))
    Gs = 1 / s if tau is None else 1 / (s * (tau * s + 1))
    Ts = draw(st.sampled_from([sp.Rational(1, 10), sp.Rational(1, 2)]))
    G = zoh_discretize(Gs, s, z, Ts, delay=d)
    gain = sp.Rational(draw(st.integers(1, 20)), 10)
    return G, Ts, gain


@given(servo_loops())
def test_ramp_error_is_one_over_kv_and_matches_the_recursion(loop):
    G, Ts, gain = loop
    assume(max_root_modulus(sp.fraction(sp.together(1 + gain * G))[0], z) < 0.97)
    e = steady_state_error(gain, G, z, Ts, "ramp")
    assert e == 1 / gain  # Kv = gain for these plants (continuous velocity constant 1)
    E = Ts * z / (z - 1) ** 2 / (1 + gain * G)
    tail = series_reference(E, z, 1500)[-1]
    assert abs(tail - mpmath.mpf(sp.N(e, 40))) < mpmath.mpf(10) ** -10


def test_bad_input_is_refused_with_the_argument_named():
    from derivations import InvalidTypeError, intersample_response

    with pytest.raises(InvalidTypeError, match="F"):
        final_value("z/(z - 1)", z)  # strings are never evaluated
    with pytest.raises(InvalidTypeError, match="input"):
        response(half / (z - half), z, k, ["step"])
    with pytest.raises(InvalidTypeError, match="param"):
        final_value(z / (z - half), z, param="g")
    with pytest.raises(InvalidArgumentError, match="rational"):
        system_type(sp.exp(z), z)
    with pytest.raises(InvalidArgumentError):
        intersample_response(1 / s, s, 1, z, 1, k, sp.Symbol("theta"), delay=-1)
