"""Fractional delay: the modified z-transform in zoh_discretize and the report's loop."""

import numpy as np
import pytest
import sympy as sp
from conftest import T, g, s, z
from hypothesis import given, settings
from hypothesis import strategies as st
from references import fractional_zoh_reference, series_reference
from test_zoh import plants

from derivations import stable_interval, zoh_discretize
from derivations.errors import InvalidArgumentError, InvalidTypeError
from derivations.fractional_delay import (
    derived_fractional_gain_bound,
    fractional_gain_bound,
    fractional_report_plant,
    fractional_report_polynomial,
    fractional_stable_gain_interval,
)

lam = sp.Symbol("lam", nonnegative=True)
fractions = st.fractions(min_value=0, max_value=1, max_denominator=12).filter(lambda f: f < 1)


def _max_error(Gz, G, Tv, lam_value, whole, n=10):
    ours = series_reference(Gz, z, n)
    ref = fractional_zoh_reference(G, s, Tv, lam_value, n, whole=whole)
    return max(float(abs(a - b)) / max(1.0, float(abs(b))) for a, b in zip(ours, ref))


def test_refused_before_issue_21_half_a_sample_is_accepted():
    # exp(-0.05 s) with T = 0.1 was "not a whole number of samples"
    Gz = zoh_discretize(sp.exp(-0.05 * s) / s, s, z, 0.1)
    expected = sp.Rational(1, 10) * (z / 2 + sp.Rational(1, 2)) / (z * (z - 1))
    assert sp.simplify(Gz - expected) == 0


def test_symbolic_fraction_gives_the_report_plant():
    Gz = zoh_discretize(sp.exp(-lam * T * s) / s, s, z, T, delay_fraction=lam)
    assert sp.simplify(Gz - fractional_report_plant(lam, z, T)) == 0
    assert sp.simplify(Gz.subs(lam, 0) - T / (z - 1)) == 0


def test_symbolic_fraction_with_whole_samples_and_time_constant():
    tau = sp.Symbol("tau", positive=True)
    G = 1 / (s * (tau * s + 1))
    Gz = zoh_discretize(sp.exp(-(2 + lam) * T * s) * G, s, z, T, delay_fraction=lam)
    values = {T: sp.Rational(1, 5), tau: sp.Rational(1, 2), lam: sp.Rational(1, 3)}
    numeric = Gz.subs(values)
    G_num = G.subs(values)
    assert _max_error(numeric, G_num, sp.Rational(1, 5), sp.Rational(1, 3), 2) < 1e-40


def test_feedthrough_with_symbolic_fraction_has_a_branch_at_zero():
    G = (2 * s + 1) / (s + 4)
    Gz = zoh_discretize(sp.exp(-lam * T * s) * G, s, z, T, delay_fraction=lam)
    assert isinstance(Gz, sp.Piecewise)
    at_zero = Gz.subs(lam, 0)
    assert sp.simplify(at_zero - zoh_discretize(G, s, z, T)) == 0
    half = Gz.subs(lam, sp.Rational(1, 2)).subs(T, sp.Rational(1, 10))
    assert _max_error(half, G, sp.Rational(1, 10), sp.Rational(1, 2), 0) < 1e-40


def test_fraction_zero_is_the_ordinary_zoh():
    G = (2 * s + 1) / (s * (s + 4))
    assert (
        sp.simplify(
            zoh_discretize(sp.exp(-T * s) * G, s, z, T) - zoh_discretize(G, s, z, T, delay=1)
        )
        == 0
    )


def test_two_delay_factors_add():
    Gz = zoh_discretize(sp.exp(-s / 40) * sp.exp(-s / 40) / (s + 1), s, z, sp.Rational(1, 10))
    ref = zoh_discretize(sp.exp(-s / 20) / (s + 1), s, z, sp.Rational(1, 10))
    assert sp.simplify(Gz - ref) == 0


@settings(max_examples=15)
@given(
    plants(),
    fractions,
    st.integers(0, 2),
    st.sampled_from([sp.Rational(1, 10), sp.Rational(1, 2), 1]),
)
def test_fractional_zoh_equals_augmented_matrix_exponential(G, frac, whole, Tv):
    lam_value = sp.Rational(frac.numerator, frac.denominator)
    L = (whole + lam_value) * Tv
    Gz = zoh_discretize(G * sp.exp(-L * s), s, z, Tv)
    assert not Gz.has(sp.I)
    assert _max_error(Gz, G, Tv, lam_value, whole) < 1e-40


@settings(max_examples=8)
@given(plants(), fractions.filter(lambda f: f > 0))
def test_symbolic_fraction_then_substituted_equals_numeric(G, frac):
    lam_value = sp.Rational(frac.numerator, frac.denominator)
    Tv = sp.Rational(1, 4)
    symbolic = zoh_discretize(G * sp.exp(-lam * Tv * s), s, z, Tv, delay_fraction=lam)
    numeric = zoh_discretize(G * sp.exp(-lam_value * Tv * s), s, z, Tv)
    for zz in (sp.Rational(1, 2) + sp.I, -2):
        a = complex(sp.N(symbolic.subs(lam, lam_value).subs(z, zz), 30))
        b = complex(sp.N(numeric.subs(z, zz), 30))
        assert abs(a - b) < 1e-20 * max(1, abs(b))


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        (
            dict(G=sp.exp(-sp.Symbol("L", positive=True) * s) / s),
            InvalidArgumentError,
            "delay_fraction",
        ),
        (
            dict(G=sp.exp(-(lam + sp.Rational(1, 2)) * T * s) / s, delay_fraction=lam),
            InvalidArgumentError,
            "not a whole number",
        ),
        (dict(G=sp.exp(-lam * T * s) / s, delay_fraction="lam"), InvalidTypeError, "Symbol"),
        (dict(G=sp.exp(T * s / 2) / s), InvalidArgumentError, "time advance"),
    ],
)
def test_fractional_delay_bad_input(kwargs, error, message):
    args = dict(s=s, z=z, T=T)
    args.update(kwargs)
    with pytest.raises(error, match=message):
        zoh_discretize(**args)


# --- the report's loop with a delay lam T ---


def test_closed_form_bound_equals_the_derived_one():
    derived = derived_fractional_gain_bound(lam)
    closed = fractional_gain_bound(lam)
    for value in [sp.Rational(k, 20) for k in range(20)]:
        assert derived.subs(lam, value) == closed.subs(lam, value)


def test_bound_end_points():
    assert fractional_gain_bound(0) == 2
    assert fractional_gain_bound(sp.Rational(1, 4)) == 4
    assert sp.limit(1 / lam, lam, 1) == 1  # lam -> 1: the report's bound gT < 1
    assert fractional_gain_bound(sp.Rational(99, 100)) == sp.Rational(100, 99)


@pytest.mark.parametrize("value", [sp.Rational(k, 12) for k in range(12)])
def test_bound_against_stable_interval(value):
    interval = fractional_stable_gain_interval(value, z, g, T)
    assert interval == sp.Interval.open(0, fractional_gain_bound(value, T))


def _radius(value, x):
    coeffs = [1, float((1 - value) * x - 1), float(value * x)]
    return max(abs(np.roots(coeffs)))


@given(fractions)
def test_bound_against_numpy_roots(frac):
    value = sp.Rational(frac.numerator, frac.denominator)
    bound = float(fractional_gain_bound(value))
    assert _radius(value, 0.999 * bound) < 1
    assert _radius(value, 1.001 * bound) > 1
    assert _radius(value, 0.5 * bound) < 1


def test_plant_is_the_zoh_of_the_delayed_integrator():
    value = sp.Rational(3, 7)
    Gz = zoh_discretize(sp.exp(-value * T * s) / s, s, z, T)
    assert sp.simplify(Gz - fractional_report_plant(value, z, T)) == 0
    P = fractional_report_polynomial(value, z, g, T)
    assert sp.expand(P - (z * (z - 1) + g * T * ((1 - value) * z + value))) == 0
    assert stable_interval(P, z, g) == fractional_stable_gain_interval(value, z, g, T)


def test_fraction_out_of_range_is_refused():
    with pytest.raises(InvalidArgumentError, match="lie in"):
        fractional_gain_bound(1)
    with pytest.raises(InvalidArgumentError, match="symbolic"):
        fractional_stable_gain_interval(lam, z, g, T)


def test_a_sextic_with_a_fractional_delay_is_refused_not_computed_for_minutes():
    from derivations.errors import NotExactError

    with pytest.raises(NotExactError, match="whole number"):
        zoh_discretize(sp.exp(-s / 20) / (s**6 + s + 1), s, z, sp.Rational(1, 10))
