"""inverse_z / step_response against the power-series recursion (shares no code)."""

import pytest
import sympy as sp
from conftest import T, g, k, series_coefficients, z
from hypothesis import given
from hypothesis import strategies as st

from derivations import closed_loop, inverse_z, step_response

N_SAMPLES = 51  # k = 0 ... 50


def _max_error(f, F, n=N_SAMPLES, digits=40):
    reference = series_coefficients(F, z, n)
    return max(abs(sp.N(f.subs(k, i), digits) - sp.N(reference[i], digits)) for i in range(n))


@st.composite
def z_functions(draw):
    """Proper rational F(z): real, repeated, complex (and repeated complex) poles, poles at 0."""
    factors = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["origin", "real", "repeated", "complex", "complex2"]))
        if kind == "origin":
            factors.append(z ** draw(st.integers(1, 2)))
        elif kind == "real":
            factors.append(z - sp.Rational(draw(st.fractions(-1, 1, max_denominator=5))))
        elif kind == "repeated":
            factors.append((z - sp.Rational(draw(st.fractions(-1, 1, max_denominator=4)))) ** 2)
        else:
            a = sp.Rational(draw(st.fractions(-1, 1, max_denominator=4)))
            b = sp.Rational(draw(st.fractions(sp.Rational(1, 4), 1, max_denominator=4)))
            factors.append(((z - a) ** 2 + b**2) ** (2 if kind == "complex2" else 1))
    den = sp.expand(sp.Mul(*factors))
    n = sp.degree(den, z)
    m = draw(st.integers(0, n))
    coeffs = draw(st.lists(st.integers(-3, 3), min_size=m + 1, max_size=m + 1))
    if coeffs[0] == 0:
        coeffs[0] = 1
    num = sum(c * z ** (m - i) for i, c in enumerate(coeffs))
    return num / den


@given(z_functions())
def test_inverse_z_matches_recursion(F):
    f = inverse_z(F, z, k)
    assert not f.has(sp.nan, sp.zoo)
    assert _max_error(f, F) < 1e-25


@given(z_functions())
def test_inverse_z_is_real(F):
    f = inverse_z(F, z, k)
    for i in (0, 3, 17):
        value = complex(sp.N(f.subs(k, i), 30))
        assert abs(value.imag) < 1e-25


REPORT_LOOP = g * T / (z**2 - z + g * T)


def test_report_step_response_covers_every_regime():
    y = step_response(REPORT_LOOP, z, k)
    assert isinstance(y, sp.Piecewise)
    for gT in (
        sp.Rational(1, 10),
        sp.Rational(1, 4),
        sp.Rational(1, 2),
        sp.Rational(9, 10),
        1,
        sp.Rational(3, 2),
    ):
        for Tv in (sp.Rational(1, 50), sp.Rational(1, 2)):
            yk = y.subs({g: gT / Tv, T: Tv})
            assert not yk.has(sp.nan, sp.zoo), gT
            F = (REPORT_LOOP * z / (z - 1)).subs({g: gT / Tv, T: Tv})
            assert _max_error(yk, F) < 1e-25, gT


def test_repeated_pole_at_quarter_is_exact():
    y = step_response(REPORT_LOOP, z, k).subs(g, 1 / (4 * T))
    # poles 1/2 (double): y(k) = 1 - (1 + k) 2^-k
    assert sp.simplify(y - (1 - (1 + k) * sp.Rational(1, 2) ** k)) == 0


def test_oscillatory_regime_is_in_real_form():
    y = step_response(REPORT_LOOP, z, k)
    oscillatory = y.args[-1][0]
    assert oscillatory.has(sp.cos) and oscillatory.has(sp.sin) and not oscillatory.has(sp.I)


@pytest.mark.slow  # a cubic with radicals: 8 s
def test_two_samples_of_delay_numeric_is_exact():
    H = closed_loop(g, T / (z**2 * (z - 1)), z).subs(g * T, sp.Rational(1, 4))
    H = sp.cancel(H.subs(g, sp.Rational(1, 4) / T))
    y = step_response(H, z, k)
    assert not y.has(sp.Float)
    assert _max_error(y, H * z / (z - 1)) < 1e-30


def test_pole_at_origin_gives_finite_terms():
    f = inverse_z((z**2 + 2 * z + 3) / z**2, z, k)
    assert [f.subs(k, i) for i in range(4)] == [1, 2, 3, 0]


def test_scaled_step():
    r = sp.Symbol("r", positive=True)
    y = step_response(sp.Rational(1, 2) / (z - sp.Rational(1, 2)), z, k, r=r)
    assert sp.simplify(y - r * (1 - sp.Rational(1, 2) ** k)) == 0


def test_improper_is_rejected():
    with pytest.raises(ValueError, match="improper"):
        inverse_z(z**2 / (z - 1), z, k)
