"""The response between samples (issue 20, item 4).

Reference: the loop simulated in state space with 50-digit matrix
exponentials (tests/references.py), at mid-sample and other offsets.
"""

import mpmath
import pytest
import sympy as sp
from conftest import T, k, s, z
from hypothesis import given, settings
from hypothesis import strategies as st
from references import sampled_loop_output

from derivations import (
    NotExactError,
    closed_loop,
    evaluate_sequence,
    intersample_response,
    modified_pulse_transfer,
    step_response,
    zoh_discretize,
)

theta = sp.Symbol("theta", nonnegative=True)
tau = sp.Symbol("tau", positive=True)
half = sp.Rational(1, 2)


def _proportional(gain):
    return lambda errors, inputs: mpmath.mpf(sp.N(gain, 70)) * errors[-1]


def _values(y, points, Ts):
    """y at (k, theta) points, 40 digits."""
    out = []
    for n, offset in points:
        (value,) = evaluate_sequence(y.subs(theta, offset), k, [n], dps=40)
        out.append(str(value))
    return out


def _max_difference(got, ref):
    with mpmath.workdps(50):
        return max(abs(mpmath.mpf(a) - b) for a, b in zip(got, ref))


@pytest.mark.parametrize(
    "G", [1 / s, 1 / (s * (s + 1)), 1 / (s * (tau * s + 1)), (s + 2) / ((s + 1) ** 2 * (s + 3))]
)
def test_modified_transform_at_zero_offset_is_the_pulse_transfer_function(G):
    Gm = modified_pulse_transfer(G, s, z, T, theta)
    assert sp.simplify(Gm.subs(theta, 0) - zoh_discretize(G, s, z, T)) == 0


def test_complex_pair_at_zero_offset():
    G = 1 / (s**2 + s + 1)
    Gm = modified_pulse_transfer(G, s, z, half, theta).subs(theta, 0)
    diff = Gm - zoh_discretize(G, s, z, half)
    for value in (2, 3 + sp.I):
        assert abs(sp.N(diff.subs(z, value), 40)) < 1e-35


def test_integrator_is_linear_between_samples():
    y = intersample_response(1 / s, s, half, z, 1, k, theta)
    assert sp.diff(y, theta, 2) == 0
    assert sp.simplify(y.subs(theta, 0) - step_response(half / (z - half), z, k)) == 0


@pytest.mark.parametrize("d", [0, 1, 2])
def test_report_loop_matches_the_state_space_simulation(d):
    gain, Ts = sp.Rational(3, 5), half
    form = "roots" if d >= 2 else "auto"  # a cubic: a sum over its roots evaluates fast
    y = intersample_response(1 / s, s, gain, z, Ts, k, theta, delay=d, form=form)
    points = [(n, f) for n in range(5) for f in (0, Ts / 4, Ts / 2, 9 * Ts / 10)]
    ref = sampled_loop_output(1 / s, s, Ts, _proportional(gain), d, [n * Ts + f for n, f in points])
    got = _values(y, points, Ts)
    assert _max_difference(got, ref) < mpmath.mpf(10) ** -30


@pytest.mark.parametrize("d", [0, 1])
def test_first_order_servo_is_exponential_between_samples(d):
    G, gain, Ts = 1 / (s * (s / 2 + 1)), 1, half
    y = intersample_response(G, s, gain, z, Ts, k, theta, delay=d)
    assert y.has(sp.exp(-2 * theta))
    points = [(n, Ts / 2) for n in range(8)] + [(3, Ts / 7), (5, 3 * Ts / 4)]
    ref = sampled_loop_output(G, s, Ts, _proportional(gain), d, [n * Ts + f for n, f in points])
    got = _values(y, points, Ts)
    assert _max_difference(got, ref) < mpmath.mpf(10) ** -30
    y0 = step_response(closed_loop(gain, zoh_discretize(G, s, z, Ts, delay=d), z), z, k)
    assert evaluate_sequence(y.subs(theta, 0), k, range(6)) == evaluate_sequence(y0, k, range(6))


def test_pi_controller_between_samples():
    G, Ts = 1 / (s * (s + 1)), half
    a, gain = sp.Rational(4, 5), sp.Rational(1, 2)
    C = gain * (z - a) / (z - 1)

    def pi(errors, inputs):
        previous_u = inputs[-1] if inputs else 0
        previous_e = errors[-2] if len(errors) > 1 else 0
        return previous_u + mpmath.mpf(sp.N(gain, 70)) * (
            errors[-1] - mpmath.mpf(sp.N(a, 70)) * previous_e
        )

    y = intersample_response(G, s, C, z, Ts, k, theta, delay=1)
    points = [(n, Ts / 2) for n in range(6)]
    ref = sampled_loop_output(G, s, Ts, pi, 1, [n * Ts + f for n, f in points])
    got = _values(y, points, Ts)
    assert _max_difference(got, ref) < mpmath.mpf(10) ** -30


@settings(max_examples=8)
@given(
    st.sampled_from(
        [
            1 / s,
            1 / (s * (s + 1)),
            1 / (s * (s + 2) * (s + 3)),
            1 / (s**2 + s + 1),
            (s + 1) / (s * (s + 3)),
        ]
    ),
    st.integers(0, 3),
    st.sampled_from([sp.Rational(1, 10), sp.Rational(1, 5)]),
    st.sampled_from([sp.Rational(1, 4), sp.Rational(1, 2)]),
)
def test_random_loops_match_the_simulation(G, d, gain, Ts):
    y = intersample_response(G, s, gain, z, Ts, k, theta, delay=d)
    points = [(n, Ts / 3) for n in (0, 2, 5)]
    ref = sampled_loop_output(G, s, Ts, _proportional(gain), d, [n * Ts + f for n, f in points])
    assert not y.has(sp.I)  # complex pairs in real form
    got = _values(y, points, Ts)
    assert _max_difference(got, ref) < mpmath.mpf(10) ** -25


def test_symbolic_time_constant_in_the_modified_transform():
    Gm = modified_pulse_transfer(1 / (s * (tau * s + 1)), s, z, T, theta)
    assert Gm.has(sp.exp(-theta / tau))


def test_refuses_poles_without_explicit_form():
    with pytest.raises(NotExactError, match="substitute numbers"):
        intersample_response(1 / (s**5 + s + 3), s, 1, z, 1, k, theta)
