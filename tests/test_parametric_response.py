"""Responses as functions of a parameter, for the standard plants (issue 20, item 6).

Reference: the difference equation run forward in 40-digit arithmetic
(tests/references.py) at gains in every regime, the critical gains included.
"""

import functools

import mpmath
import pytest
import sympy as sp
from conftest import k, s, z
from hypothesis import given, settings
from hypothesis import strategies as st
from references import series_reference

from derivations import (
    NotExactError,
    closed_loop,
    evaluate_sequence,
    step_response,
    zoh_discretize,
)

K = sp.Symbol("K")
T = sp.Symbol("T", positive=True)


def _agrees(y, H, value, n=10):
    ref = series_reference(H.subs(K, value) * z / (z - 1), z, n)
    got = evaluate_sequence(y, k, range(n), dps=35, subs={K: value})
    with mpmath.workdps(40):
        return max(abs(mpmath.mpf(str(a)) - b) for a, b in zip(got, ref)) < mpmath.mpf(10) ** -25


@functools.cache
def _servo():
    H = closed_loop(K, zoh_discretize(1 / (s * (s + 1)), s, z, 1), z)
    return H, step_response(H, z, k)


@pytest.fixture(scope="module")
def servo():
    """Today's failure: K/(s(s+1)), T = 1, K symbolic raised an internal error."""
    return _servo()


def test_symbolic_gain_gives_every_regime(servo):
    H, y = servo
    assert isinstance(y, sp.Piecewise)
    conditions = [c for _, c in y.args]
    critical = [c.rhs for c in conditions if isinstance(c, sp.Eq) and c.rhs != 0]
    assert len(critical) == 2  # the two gains of a double closed-loop pole
    assert conditions[-1] == sp.true


def test_critical_gains_are_double_poles(servo):
    H, y = servo
    den = sp.fraction(sp.together(H))[1]
    for c in [c.rhs for _, c in y.args if isinstance(c, sp.Eq) and c.rhs != 0]:
        disc = sp.discriminant(sp.Poly(den.subs(K, c), z))
        assert abs(sp.N(disc, 50)) < 1e-40


def test_symbolic_gain_matches_the_recursion_in_every_regime(servo):
    H, y = servo
    critical = [c.rhs for _, c in y.args if isinstance(c, sp.Eq)]
    for value in critical + [sp.Rational(1, 10), 1, 5, 20, -1]:
        assert _agrees(y, H, value), value


@settings(max_examples=10)
@given(st.fractions("-3", "25", max_denominator=20))
def test_symbolic_gain_at_random_gains(value):
    H, y = _servo()
    assert _agrees(y, H, sp.Rational(value), n=6)


@pytest.mark.parametrize("d", [1, 2])
def test_symbolic_gain_with_delay_refuses_naming_the_regime_condition(d):
    """A cubic or quartic loop: the double-pole gains are roots of a cubic in K with exponentials."""
    H = closed_loop(K, zoh_discretize(1 / (s * (s + 1)), s, z, 1, delay=d), z)
    with pytest.raises(NotExactError, match=r"pole structure changes where .*K.* = 0") as info:
        step_response(H, z, k)
    assert "_K" not in str(info.value)
    y = step_response(H.subs(K, sp.Rational(1, 2)), z, k)  # the alternative named: a number
    assert _agrees(y, H, sp.Rational(1, 2))


def test_symbolic_gain_and_period_refuses_clearly():
    """Today's failure: after half a minute, CoercionFailed: nan is not in any domain."""
    H = closed_loop(K, zoh_discretize(1 / (s * (s + 1)), s, z, T), z)
    with pytest.raises(NotExactError, match="Substitute numbers"):
        step_response(H, z, k)


def test_symbolic_gain_with_a_time_constant_number():
    H = closed_loop(K, zoh_discretize(1 / (s * (s / 5 + 1)), s, z, sp.Rational(1, 10)), z)
    y = step_response(H, z, k)
    assert isinstance(y, sp.Piecewise)
    for value in (1, 10, 40):
        assert _agrees(y, H, value)
