"""zoh_discretize against the report, a textbook closed form, and python-control c2d."""

import control as ct
import sympy as sp
from conftest import T, s, z
from hypothesis import given
from hypothesis import strategies as st

from derivations import zoh_discretize

K, tau = sp.symbols("K tau", positive=True)


def test_report_equation_2_and_3():
    assert zoh_discretize(1 / s, s, z, T) == T / (z - 1)
    assert sp.simplify(zoh_discretize(1 / s, s, z, T, delay=1) - T / (z**2 - z)) == 0


def test_transport_delay_that_is_a_whole_number_of_samples():
    assert sp.simplify(zoh_discretize(sp.exp(-2 * T * s) / s, s, z, T) - T / (z**2 * (z - 1))) == 0


def test_motor_with_time_constant_matches_ogata():
    # Ogata, Discrete-Time Control Systems, Table 2-1 / Example 3-?: K/(s(tau s + 1))
    E = sp.exp(-T / tau)
    expected = K * ((T - tau + tau * E) * z + (tau - (T + tau) * E)) / ((z - 1) * (z - E))
    assert sp.simplify(zoh_discretize(K / (s * (tau * s + 1)), s, z, T) - expected) == 0


def test_feedthrough_term():
    Gz = zoh_discretize((2 * s + 1) / (s + 4), s, z, T)
    assert sp.limit(Gz, z, sp.oo) == 2  # direct term survives the hold


def test_repeated_symbolic_poles_have_their_own_branch():
    a, b = sp.symbols("a b", positive=True)
    Gz = zoh_discretize(1 / ((s + a) * (s + b)), s, z, T)
    assert isinstance(Gz, sp.Piecewise)
    at_equal = Gz.subs(a, b)
    assert not at_equal.has(sp.nan, sp.zoo)
    expected = zoh_discretize(1 / (s + b) ** 2, s, z, T)
    assert sp.simplify(at_equal - expected) == 0


def _c2d_error(G, Tv):
    """Max relative difference between zoh_discretize and control.c2d at test points."""
    Gz = zoh_discretize(G, s, z, Tv)
    num, den = sp.fraction(sp.cancel(sp.together(G)))
    sysc = ct.tf(
        [float(c) for c in sp.Poly(num, s).all_coeffs()],
        [float(c) for c in sp.Poly(den, s).all_coeffs()],
    )
    sysd = ct.c2d(sysc, float(Tv), "zoh")
    f = sp.lambdify(z, Gz, "mpmath")
    err = 0.0
    for zz in (0.3 + 0.7j, -1.2 + 0.1j, 2.0 + 0j, 1.5j):
        ours = complex(f(zz))
        ref = complex(sysd(zz))
        err = max(err, abs(ours - ref) / max(1.0, abs(ref)))
    return err


rationals = st.fractions(min_value=-3, max_value=3, max_denominator=4).map(sp.Rational)


@st.composite
def plants(draw):
    """Proper rational plants with every pole structure."""
    factors = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["zero", "real", "repeated", "complex"]))
        if kind == "zero":
            factors.append(s)
        elif kind == "real":
            factors.append(s + draw(st.fractions(1, 3, max_denominator=3)))
        elif kind == "repeated":
            factors.append((s + draw(st.fractions(1, 3, max_denominator=2))) ** 2)
        else:
            sigma = draw(st.fractions(0, 2, max_denominator=2))
            omega = draw(st.fractions(1, 3, max_denominator=2))
            factors.append((s + sigma) ** 2 + omega**2)
    den = sp.expand(sp.Mul(*factors) if factors else 1)
    n = sp.degree(den, s)
    num_degree = draw(st.integers(0, n))
    coeffs = draw(st.lists(rationals, min_size=num_degree + 1, max_size=num_degree + 1))
    if coeffs[0] == 0:
        coeffs[0] = sp.Integer(1)
    num = sum(c * s ** (num_degree - i) for i, c in enumerate(coeffs))
    return sp.nsimplify(num) / den


@given(plants(), st.sampled_from([sp.Rational(1, 10), sp.Rational(1, 4), sp.Rational(1, 2), 1]))
def test_zoh_equals_python_control_c2d(G, Tv):
    assert _c2d_error(G, Tv) < 1e-9


@given(plants())
def test_zoh_symbolic_T_then_substituted_equals_numeric_T(G):
    symbolic = zoh_discretize(G, s, z, T)
    numeric = zoh_discretize(G, s, z, sp.Rational(1, 3))
    for zz in (sp.Rational(1, 2) + sp.I, -2):
        a = complex(sp.N(symbolic.subs({T: sp.Rational(1, 3), z: zz}), 30))
        b = complex(sp.N(numeric.subs(z, zz), 30))
        assert abs(a - b) < 1e-20 * max(1, abs(b))


@given(plants())
def test_zoh_has_real_coefficients(G):
    Gz = zoh_discretize(G, s, z, sp.Rational(1, 5))
    value = complex(sp.N(Gz.subs(z, sp.Rational(7, 3)), 30))
    assert abs(value.imag) < 1e-20 * max(1, abs(value))
    assert not Gz.has(sp.I)


def test_delay_shifts_by_whole_samples():
    G = 1 / (s * (s + 1))
    assert sp.simplify(zoh_discretize(G, s, z, T, delay=2) - zoh_discretize(G, s, z, T) / z**2) == 0
