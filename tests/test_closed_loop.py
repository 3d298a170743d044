"""derivations/closed_loop.py: closed_loop, characteristic_polynomial, difference_equation.

The closed loop against python-control's ``feedback`` (double precision) and
the recursion of ``tests/references.py`` (50 digits); the characteristic
polynomial's roots against numpy; the difference equation run forward
against the power series.  Internal stability (issue 20, item 5): a mode
that cancels between C and G is still in the loop -- reference: numpy roots
of D_C D_G + N_C N_G.
"""

import warnings

import control as ct
import numpy as np
import pytest
import sympy as sp
from conftest import T, g, k, s, z
from hypothesis import given
from hypothesis import strategies as st
from references import assert_close, max_root_modulus, series_reference

from derivations import (
    IllPosedLoopError,
    InternalStabilityWarning,
    InvalidArgumentError,
    characteristic_polynomial,
    closed_loop,
    difference_equation,
    stable_interval,
    zoh_discretize,
)

K = sp.Symbol("K")
half = sp.Rational(1, 2)


def _quiet(f, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InternalStabilityWarning)
        return f(*args, **kwargs)


# -- the loop of the report and random loops, against python-control and numpy ------------


def test_report_loop_closed_form():
    """Report eq. (4): C = g, G = T/(z^2 - z) give gT/(z^2 - z + gT)."""
    H = closed_loop(g, T / (z**2 - z), z)
    assert sp.simplify(H - g * T / (z**2 - z + g * T)) == 0
    assert characteristic_polynomial(g, T / (z**2 - z), z) == z**2 - z + g * T
    # at g = 5, T = 1/10: the poles 1/2 +- i/2, |z| = 1/sqrt(2)
    values = {g: 5, T: sp.Rational(1, 10)}
    assert (
        abs(max_root_modulus(characteristic_polynomial(g, T / (z**2 - z), z), z, values) - 2**-0.5)
        < 1e-12
    )


def _tf(expr):
    num, den = sp.fraction(sp.together(expr))
    return ct.tf(
        [float(c) for c in sp.Poly(num, z).all_coeffs()],
        [float(c) for c in sp.Poly(den, z).all_coeffs()],
        True,
    )


small = st.integers(-3, 3)


@st.composite
def loops(draw):
    """C = c (z - a)/(z - b) or a constant, G = N/D of degree 1..3 (strictly proper), rationals."""
    n = draw(st.integers(1, 3))
    den = z**n + sum(sp.Rational(draw(small), 4) * z**i for i in range(n))
    num = sum(sp.Rational(draw(small), 2) * z**i for i in range(n))
    if num == 0:
        num = sp.Integer(1)
    c = sp.Rational(draw(st.integers(1, 6)), 4)
    if draw(st.booleans()):
        a, b = sp.Rational(draw(small), 4), sp.Rational(draw(small), 4)
        C = c * (z - a) / (z - b)
    else:
        C = c
    return C, num / den


@given(loops())
def test_closed_loop_matches_python_control(loop):
    C, G = loop
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", InternalStabilityWarning)
        try:
            H = closed_loop(C, G, z)
            P = characteristic_polynomial(C, G, z, internal=False)
        except IllPosedLoopError:
            return
    reference = ct.feedback(_tf(C) * _tf(G), 1)
    for point in (2, -3, 0.5 + 1.5j, 7j):
        ours = complex(sp.N(H.subs(z, sp.nsimplify(point)), 30))
        theirs = complex(reference(point))
        assert abs(ours - theirs) <= 1e-9 * max(1, abs(theirs)), (C, G, point)
    # the closed-loop poles are the roots of the input-output polynomial
    poles = np.sort_complex(np.roots([complex(c) for c in sp.Poly(P, z).all_coeffs()]))
    expected = ct.poles(ct.minreal(reference, verbose=False))
    assert len(poles) == sp.degree(P, z)
    assert max(abs(poles)) == pytest.approx(max(abs(expected)), abs=1e-6)


def test_difference_equation_of_the_report_loop():
    H = g * T / (z**2 - z + g * T)
    y, u = sp.Function("y"), sp.Function("u")
    eq = difference_equation(H, z, k)
    assert eq == sp.Eq(y(k), y(k - 1) - g * T * y(k - 2) + g * T * u(k - 2))
    # run forward from rest with a unit step, gT = 3/10: the power series of H z/(z - 1)
    rhs = eq.rhs.subs({g: 3, T: sp.Rational(1, 10)})
    ys: dict = {}

    def value(n):
        return sp.Integer(0) if n < 0 else ys[n]

    for n in range(30):
        ys[n] = rhs.subs(k, n).replace(y, value).replace(u, lambda m: 1 if m >= 0 else 0)
    reference = series_reference(H * z / (z - 1), z, 30, subs={g: 3, T: sp.Rational(1, 10)})
    assert_close([ys[n] for n in range(30)], reference, tol=1e-40)
    assert ys[1] == 0 and ys[2] == sp.Rational(3, 10)  # one sample of delay in the plant


def test_difference_equation_of_a_biproper_filter():
    y, u = sp.Function("y"), sp.Function("u")
    eq = difference_equation((2 * z - 1) / (4 * z - 1), z, k)
    assert eq == sp.Eq(y(k), y(k - 1) / 4 + u(k) / 2 - u(k - 1) / 4)


def test_refusals():
    with pytest.raises(InvalidArgumentError, match="improper"):
        difference_equation(z**2 / (z - 1), z, k)
    with pytest.raises(InvalidArgumentError, match="zero"):
        closed_loop(0, 1 / (z - 1), z)
    with pytest.raises(IllPosedLoopError, match="ill-posed"):
        closed_loop(-1, sp.Integer(1), z)


# -- internal stability -------------------------------------------------------------------


def test_unstable_cancellation_is_never_stable():
    """Today's failure: C = K (z - 2)/(z - 1) around a pole at z = 2 gave a stable range of K."""
    C = K * (z - 2) / (z - 1)
    G = sp.Rational(1, 10) / (z - 2)
    with pytest.warns(InternalStabilityWarning, match="z - 2"):
        P = characteristic_polynomial(C, G, z)
    assert sp.Poly(P, z).eval(2) == 0
    assert stable_interval(P, z, K) == sp.EmptySet
    # the input-output polynomial, on request, has a stable range
    io = characteristic_polynomial(C, G, z, internal=False)
    assert io == sp.expand(z - 1 + K / 10)
    assert stable_interval(io, z, K) == sp.Interval.open(0, 20)


def test_closed_loop_warns_but_keeps_the_input_output_map():
    C = K * (z - 2) / (z - 1)
    G = sp.Rational(1, 10) / (z - 2)
    with pytest.warns(InternalStabilityWarning):
        H = closed_loop(C, G, z)
    assert sp.simplify(H - (K / 10) / (z - 1 + K / 10)) == 0


def test_marginal_cancellation_of_the_integrator():
    C = K * (z - 1) / (z - half)
    G = T / (z * (z - 1))
    with pytest.warns(InternalStabilityWarning):
        P = characteristic_polynomial(C, G, z)
    assert stable_interval(P.subs(T, 1), z, K) == sp.EmptySet


def test_stable_cancellation_is_harmless_and_unchanged():
    p = sp.exp(-1)
    G = zoh_discretize(1 / (s * (s + 1)), s, z, 1)
    C = K * (z - p) / (z - half)
    with warnings.catch_warnings():
        warnings.simplefilter("error", InternalStabilityWarning)
        P = characteristic_polynomial(C, G, z)
    assert P == characteristic_polynomial(C, G, z, internal=False)
    assert sp.Poly(P, z).degree() == 2


def test_ordinary_loops_are_unchanged():
    with warnings.catch_warnings():
        warnings.simplefilter("error", InternalStabilityWarning)
        assert characteristic_polynomial(g, T / (z**2 - z), z) == z**2 - z + g * T
        for d in range(4):
            G = zoh_discretize(1 / s, s, z, T, delay=d)
            assert characteristic_polynomial(g, G, z) == characteristic_polynomial(
                g, G, z, internal=False
            )


@pytest.mark.parametrize(
    "pole, zero",
    [
        (sp.E, sp.exp(1)),
        (sp.exp(1), sp.simplify(sp.E * sp.exp(2) / sp.exp(2))),
        (sp.exp(sp.Rational(1, 2)) ** 2, sp.E),
        (1 / sp.exp(-1), sp.E),
    ],
)
def test_cancellation_does_not_depend_on_spelling(pole, zero):
    G = sp.simplify(1 / ((z - 1) * (z - pole)))
    C = K * (z - zero) / (z - half)
    with pytest.warns(InternalStabilityWarning):
        P = characteristic_polynomial(C, G, z)
    assert abs(sp.N(sp.Poly(P, z).eval(sp.E), 30)) < 1e-25
    assert stable_interval(P, z, K) == sp.EmptySet


def test_symbolic_cancellation_is_kept():
    a = sp.Symbol("a")
    with pytest.warns(InternalStabilityWarning):
        P = characteristic_polynomial(K * (z - a) / (z - 1), 1 / (z - a), z)
    assert sp.expand(P.subs(z, a)) == 0


@given(
    st.sampled_from([2, -2, sp.Rational(3, 2), 1, -1]),
    st.integers(0, 2),
    st.sampled_from([sp.Rational(1, 10), half, 2]),
)
def test_hidden_unstable_mode_is_a_root(a, d, gain):
    """D_C D_G + N_C N_G has the hidden root; characteristic_polynomial keeps it."""
    C = gain * (z - a) / (z - sp.Rational(1, 3))
    G = 1 / (z**d * (z - a) * (z - half))
    P = _quiet(characteristic_polynomial, C, G, z)
    full = sp.expand((z - sp.Rational(1, 3)) * z**d * (z - a) * (z - half) + gain * (z - a))
    assert abs(max_root_modulus(P, z) - max_root_modulus(full, z)) < 1e-9
    assert max_root_modulus(P, z) >= 1 - 1e-12


def test_piecewise_plant_goes_through_branch_by_branch():
    """Today's failure: a symbolic damping ratio gives a Piecewise that closed_loop rejected."""
    zeta = sp.Symbol("zeta", positive=True)
    G = zoh_discretize(1 / (s**2 + 2 * zeta * s + 1), s, z, half)
    assert isinstance(G, sp.Piecewise)
    H = closed_loop(K, G, z)
    P = characteristic_polynomial(K, G, z)
    assert isinstance(H, sp.Piecewise) and isinstance(P, sp.Piecewise)
    assert [c for _, c in H.args] == [c for _, c in G.args] == [c for _, c in P.args]
    for (h, _), (gb, _) in zip(H.args, G.args):
        assert sp.simplify(
            h.subs({zeta: 2, K: 3}) - (3 * gb / (1 + 3 * gb)).subs(zeta, 2)
        ) == 0 or (abs(sp.N((h - 3 * gb / (1 + 3 * gb)).subs({zeta: 2, K: 3, z: 2}), 30)) < 1e-25)


def test_stable_interval_of_a_piecewise_polynomial():
    a = sp.Symbol("a", positive=True)
    P = sp.Piecewise((z - 1 + g * T, a > 1), (z**2 - z + g * T, True))
    S = stable_interval(P, z, g)
    assert S == sp.Piecewise(
        (sp.Interval.open(0, 2 / T), a > 1), (sp.Interval.open(0, 1 / T), True)
    )
