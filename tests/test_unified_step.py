"""The unified step formula and the poles-to-behaviour relations (issue 13).

References: the library's exact Piecewise (symbolic differences), the
report's difference equation simulated step by step (ideal_step), and the
z = e^{sT} map applied forwards to continuous poles.
"""

import cmath
import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from derivations.servo_loop.ideal_loop import ideal_step, metrics_against_gain
from derivations.servo_loop.pole_behaviour import (
    continuous_equivalent,
    damping_and_natural_frequency,
    report_loop_polar,
    settling_samples_bound,
)
from derivations.servo_loop.unified_step import (
    unified_step,
    unified_step_differences,
    unified_step_values,
)

g, T = sp.symbols("g T", positive=True)
k = sp.Symbol("k", integer=True, nonnegative=True)


def test_the_unified_formula_is_the_piecewise_in_every_regime():
    assert unified_step_differences(g, T, k) == {"gT > 1/4": 0, "gT < 1/4": 0, "gT = 1/4": 0}


@pytest.mark.parametrize("x", [0.05, 0.2, 0.25, 0.26, 1 / 3, 0.5, 0.9, 1.2])
def test_unified_values_equal_the_difference_equation(x):
    assert unified_step_values(sp.nsimplify(x), 60) == pytest.approx(
        list(ideal_step(x, 59)), abs=1e-9
    )


def test_unified_expression_evaluates_to_the_same_numbers():
    xs = sp.Symbol("x", positive=True)
    expr = unified_step(xs, k, r=2)
    for x in (sp.Rational(1, 5), sp.Rational(1, 2)):
        values = [complex(sp.N(expr.subs({xs: x, k: j}), 20)) for j in range(10)]
        assert [v.real for v in values] == pytest.approx(unified_step_values(x, 10, r=2))
        assert max(abs(v.imag) for v in values) < 1e-15


@given(st.floats(0.02, 0.98))
def test_settling_bound_holds(x):
    exact = metrics_against_gain([x], n=2000)["settling"][0]
    assert exact <= math.ceil(settling_samples_bound(x)) + 1e-9


def test_fastest_settling_is_near_a_quarter_to_a_third():
    xs = np.linspace(0.05, 0.95, 181)
    settling = metrics_against_gain(xs, n=600)["settling"]
    best = xs[int(np.nanargmin(settling))]
    assert 0.2 <= best <= 0.4
    bounds = [settling_samples_bound(x) for x in xs]
    assert 0.24 <= xs[int(np.argmin(bounds))] <= 0.35


@given(st.floats(0.05, 0.95), st.floats(0.05, 50.0), st.floats(0.001, 0.2))
def test_damping_and_frequency_invert_the_sampling_map(zeta, wn, Ts):
    s = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    if abs(s.imag) * Ts >= math.pi:  # aliased: the principal log gives another pole
        return
    z_ = cmath.exp(s * Ts)
    assert continuous_equivalent(z_, Ts) == pytest.approx(s, rel=1e-9)
    assert damping_and_natural_frequency(z_, Ts) == pytest.approx((zeta, wn), rel=1e-9)


def test_report_loop_polar_matches_the_poles():
    for x in (0.1, 0.25, 0.3, 0.8):
        rho, phi = report_loop_polar(x)
        poles = np.roots([1, -1, x])
        assert sorted(abs(poles)) == pytest.approx(
            sorted(abs(rho * cmath.exp(s * 1j * phi)) for s in (1, -1))
        )


@pytest.mark.parametrize(
    "call, error, message",
    [
        (lambda: settling_samples_bound(0), ValueError, "x = gT must be positive"),
        (lambda: settling_samples_bound("0.3"), TypeError, "x must be a number"),
        (lambda: settling_samples_bound(0.3, band=2), ValueError, "band must be between"),
        (lambda: continuous_equivalent(0, 0.1), ValueError, "z = 0"),
        (lambda: continuous_equivalent(0.5, -1), ValueError, "T must be positive"),
        (lambda: unified_step_values(-1, 3), ValueError, "x = gT must be a positive"),
        (lambda: unified_step_values(0.3, -1), ValueError, "n must be an integer from 0"),
        (lambda: unified_step("x", k), TypeError, "string"),
        (lambda: unified_step_differences("g", T, k), TypeError, "g must be a SymPy Symbol"),
        (lambda: damping_and_natural_frequency("0.5", 0.1), TypeError, "pole must be a number"),
        (lambda: continuous_equivalent(float("inf"), 0.1), ValueError, "pole must be finite"),
        (lambda: report_loop_polar(float("nan")), ValueError, "x must be a finite number"),
    ],
)
def test_bad_input(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_an_unstable_loop_never_settles():
    assert settling_samples_bound(1.0) == math.inf
