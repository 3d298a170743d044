"""The stable range of T with T inside exponentials: certified endpoints against numpy roots."""

import mpmath as mp
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations import characteristic_polynomial, stable_sampling_periods, zoh_discretize
from derivations.errors import InvalidArgumentError, NotExactError

s, z = sp.symbols("s z")
T = sp.Symbol("T", positive=True)


def motor_poly(K, tau, delay=1):
    G = zoh_discretize(1 / (s * (tau * s + 1)), s, z, T, delay=delay)
    return characteristic_polynomial(K, G, z)


def radius(P, t):
    coeffs = [float(c) for c in sp.Poly(P.subs(T, t), z).all_coeffs()]
    return float(np.max(np.abs(np.roots(coeffs))))


def mp_radius(P, t, dps=50):
    with mp.workdps(dps):
        coeffs = [mp.mpf(str(sp.N(c.subs(T, t), dps))) for c in sp.Poly(P, z).all_coeffs()]
        return max(abs(r) for r in mp.polyroots(coeffs, maxsteps=200, extraprec=200))


CASES = [(2, sp.Rational(1, 10), 1), (sp.Rational(5, 3), sp.Rational(1, 20), 1), (1, 1, 0)]


@pytest.mark.parametrize(("K", "tau", "delay"), CASES)
def test_grid_of_numpy_roots_agrees(K, tau, delay):
    P = motor_poly(K, tau, delay)
    upper = 3 if delay else 8
    result = stable_sampling_periods(P, z, T, upper)
    grid = np.linspace(0.002, upper, 700)
    for t in grid:
        verdict = result.contains(sp.Rational(t))
        if verdict is None:
            continue
        r = radius(P, sp.Rational(t))
        if abs(r - 1) > 1e-7:
            assert verdict == (r < 1), (t, r)


@pytest.mark.parametrize(("K", "tau", "delay"), CASES[:2])
def test_endpoint_enclosure_brackets_the_crossing(K, tau, delay):
    P = motor_poly(K, tau, delay)
    result = stable_sampling_periods(P, z, T, 3, tolerance=sp.Rational(1, 10**20))
    ((start, end),) = result.intervals
    assert start.exact and start.value == 0
    assert end.high - end.low <= sp.Rational(1, 10**20)
    # 50-digit roots: inside just below the enclosure, outside just above it
    eps = sp.Rational(1, 10**15)
    assert mp_radius(P, end.low - eps) < 1 < mp_radius(P, end.high + eps)


def test_no_delay_is_stable_for_every_period_below_the_search_end():
    # K/(s(tau s + 1)) without delay at K tau = 1/2: stable up to a bound past 1/K
    P = motor_poly(sp.Rational(1, 2), 1, 0)
    result = stable_sampling_periods(P, z, T, 10)
    ((start, end),) = result.intervals
    assert start.value == 0 and 4 < float(end) < 10
    assert (
        radius(P, end.value - sp.Rational(1, 100)) < 1 < radius(P, end.value + sp.Rational(1, 100))
    )


def test_polynomial_in_T_is_exact():
    result = stable_sampling_periods(z**3 - z**2 + 2 * T, z, T, 5)
    ((start, end),) = result.intervals
    assert end.exact and sp.simplify(end.value - (sp.sqrt(5) - 1) / 4) == 0


@settings(max_examples=8, deadline=None)
@given(
    st.fractions(sp.Rational(1, 2), 5, max_denominator=8),
    st.fractions(sp.Rational(1, 50), 1, max_denominator=50),
)
def test_random_motors_against_numpy(K, tau):
    K, tau = sp.Rational(K.numerator, K.denominator), sp.Rational(tau.numerator, tau.denominator)
    P = motor_poly(K, tau, 1)
    upper = sp.Rational(2) / K
    result = stable_sampling_periods(P, z, T, upper, tolerance=sp.Rational(1, 10**9))
    assert len(result.intervals) == 1 and result.intervals[0][0].value == 0
    end = result.intervals[0][1]
    assert end.value < 1 / K  # below the 1/s model's bound 1/K (chapter 7)
    below, above = end.low * sp.Rational(999, 1000), end.high * sp.Rational(1001, 1000)
    assert radius(P, below) < 1 < radius(P, above)


def test_refusals():
    with pytest.raises(InvalidArgumentError, match="besides"):
        stable_sampling_periods(z**2 - z + sp.Symbol("g") * T, z, T, 1)
    with pytest.raises(InvalidArgumentError, match="lower < upper"):
        stable_sampling_periods(z - sp.exp(-T), z, T, 0)
    with pytest.raises(InvalidArgumentError, match="only sums"):
        stable_sampling_periods(z**2 - z + sp.sin(T), z, T, 1)
    with pytest.raises(InvalidArgumentError, match="leading"):
        stable_sampling_periods(T * z**2 - z + sp.exp(-T), z, T, 1)
    with pytest.raises(NotExactError, match="even order"):
        # 1 + a_1 = (T - 1/2)^2 e^-T touches zero at T = 1/2 without crossing
        P = z - 1 + (T - sp.Rational(1, 2)) ** 2 * sp.exp(-T)
        stable_sampling_periods(P, z, T, 1, lower=sp.Rational(1, 10))
