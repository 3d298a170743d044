"""Numbers of exact constants and of pulse-transfer coefficients: evaluate_expression, evaluate_coefficients.

Checked against the 50-digit state-space ZOH (tests/references.py), python-control's
``c2d`` and mpmath's own root finder -- none of which shares code with the evaluation.
"""

import control as ct
import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from references import assert_close, zoh_reference

from derivations import (
    PrecisionError,
    evaluate_coefficients,
    evaluate_expression,
    evaluate_sequence,
    numeric,
    step_response,
    zoh_discretize,
)
from derivations.errors import InvalidArgumentError, InvalidTypeError

s, z, x = sp.symbols("s z x")
k = sp.Symbol("k", integer=True, nonnegative=True)
g, T = sp.symbols("g T", positive=True)


def pulse_response(num, den, n):
    """h(0..n-1) of num/den (highest power first) by long division, in mpmath."""
    num = [mpmath.mpf(str(c)) for c in num]
    den = [mpmath.mpf(str(c)) for c in den]
    num = [mpmath.mpf(0)] * (len(den) - len(num)) + num
    h = []
    for i in range(n):
        acc = num[i] if i < len(num) else mpmath.mpf(0)
        acc -= mpmath.fsum(den[j] * h[i - j] for j in range(1, min(i, len(den) - 1) + 1))
        h.append(acc / den[0])
    return h


@pytest.fixture(scope="module")
def quartic():
    """The ZOH of 1/(s^4 + s + 1) at T = 1/10: a 4,400-operation exact form with CRootOf poles."""
    return zoh_discretize(1 / (s**4 + s + 1), s, z, sp.Rational(1, 10))


def test_quartic_zoh_coefficients_equal_the_state_space_reference(quartic):
    num, den = evaluate_coefficients(quartic, z, dps=40)
    assert den[0] - 1 == 0 and len(den) == 5 and len(num) == 5
    assert num[0].is_zero  # the z^4 term of the numerator cancels exactly: reported as 0
    with mpmath.workdps(50):
        h = pulse_response(num, den, 30)
        assert_close(
            h, zoh_reference(1 / (s**4 + s + 1), s, sp.Rational(1, 10), 30), tol=1e-30, scale=1e-5
        )


def test_quartic_zoh_coefficients_equal_python_control(quartic):
    num, den = evaluate_coefficients(quartic, z, dps=20)
    ref = ct.c2d(ct.tf([1], [1, 0, 0, 1, 1]), 0.1, method="zoh")
    np.testing.assert_allclose([float(c) for c in den], ref.den[0][0], rtol=1e-9)
    np.testing.assert_allclose([float(c) for c in num[1:]], ref.num[0][0], rtol=1e-7)


def test_coefficients_at_more_digits_extend_the_fewer(quartic):
    few, _ = evaluate_coefficients(quartic, z, dps=15)
    many, _ = evaluate_coefficients(quartic, z, dps=60)
    for a, b in zip(few, many):
        assert a.is_zero if b.is_zero else abs(a - b) <= abs(b) * sp.Float(10) ** -14


def test_coefficients_with_symbols_substituted():
    tau = sp.Symbol("tau", positive=True)
    G = zoh_discretize(1 / (s * (tau * s + 1)), s, z, T, delay=1)
    num, den = evaluate_coefficients(
        G, z, dps=25, subs={tau: sp.Rational(1, 5), T: sp.Rational(1, 10)}
    )
    with mpmath.workdps(30):
        e = mpmath.exp(mpmath.mpf(-1) / 2)
        expected_den = [1, -(1 + e), e, 0]
        for c, ref in zip(den, expected_den):
            assert abs(mpmath.mpf(str(c)) - ref) < mpmath.mpf(10) ** -24
    assert len(num) == 2


def test_expression_with_a_real_crootof():
    with mpmath.workdps(40):
        root = mpmath.findroot(lambda v: v**5 - v - 1, 1.17)
        value = evaluate_expression(sp.exp(-sp.CRootOf(x**5 - x - 1, 0)), dps=35)
        assert abs(mpmath.mpf(str(value)) - mpmath.exp(-root)) < mpmath.mpf(10) ** -34


def test_expression_with_complex_crootofs_is_real_when_the_pair_is():
    r0, r1 = sp.CRootOf(x**4 + x + 1, 0), sp.CRootOf(x**4 + x + 1, 1)  # a conjugate pair
    value = evaluate_expression(sp.exp(r0) + sp.exp(r1), dps=30)
    assert value.is_real
    with mpmath.workdps(40):
        roots = mpmath.polyroots([1, 0, 0, 1, 1], extraprec=100)
        pair = [r for r in roots if mpmath.re(r) < 0]
        assert (
            abs(mpmath.mpf(str(value)) - mpmath.re(mpmath.fsum(mpmath.exp(r) for r in pair)))
            < 1e-29
        )


def test_report_delay_bound_to_many_digits():
    bound = 2 * sp.sin(sp.pi / (2 * (2 * 3 + 1))) / T  # three samples of delay
    value = evaluate_expression(bound, dps=50, subs={T: sp.Rational(1, 10)})
    with mpmath.workdps(60):
        assert abs(mpmath.mpf(str(value)) - 20 * mpmath.sin(mpmath.pi / 14)) < mpmath.mpf(10) ** -48


def test_cancellation_raises_the_working_precision():
    # exp(1e-30) - 1: 30 of the first 50 working digits cancel; more digits are taken until two agree
    value = evaluate_expression(sp.exp(sp.Rational(1, 10**30)) - 1, dps=30)
    with mpmath.workdps(120):
        exact = mpmath.expm1(mpmath.mpf(10) ** -30)
        assert abs(mpmath.mpf(str(value)) - exact) <= exact * mpmath.mpf(10) ** -29
    assert not value.is_zero  # not mistaken for a zero at the first working precision


def test_cancellation_beyond_the_largest_working_precision_is_refused(monkeypatch):
    monkeypatch.setattr(numeric, "_MAX_WORKING_DIGITS", 100)  # 5,000 in use: the same path, sooner
    with pytest.raises(PrecisionError, match="cannot be vouched for to 30 digits"):
        evaluate_expression(sp.exp(sp.Rational(1, 10**30)) - 1, dps=30)


def test_exact_zero_by_cancellation_is_zero():
    r = sp.CRootOf(x**3 - x - 1, 0)
    assert evaluate_expression(sp.exp(2 * r) - sp.exp(r) ** 2, dps=20).is_zero
    assert evaluate_expression(sp.sin(sp.pi / 7) ** 2 + sp.cos(sp.pi / 7) ** 2 - 1, dps=20).is_zero


@pytest.mark.parametrize(
    ("call", "error", "names"),
    [
        (lambda: evaluate_expression("2*pi", 10), InvalidTypeError, "expr"),
        (lambda: evaluate_expression(g * T, 10), InvalidArgumentError, "T, g"),
        (lambda: evaluate_expression(g, 10, subs={"g": 1}), InvalidTypeError, "subs"),
        (lambda: evaluate_coefficients(g / (z - 1), z, 10), InvalidArgumentError, "g"),
        (lambda: evaluate_coefficients(1 / (z - 1), "z", 10), InvalidTypeError, "z"),
        (
            lambda: evaluate_coefficients(sp.exp(z), z, 10),
            InvalidArgumentError,
            "rational function",
        ),
        (lambda: evaluate_expression(sp.pi, 0), InvalidArgumentError, "dps"),
    ],
)
def test_bad_input_names_the_argument(call, error, names):
    with pytest.raises(error, match=names):
        call()


def test_a_rootsum_is_sent_to_evaluate_sequence():
    y = step_response(g * T / (z**3 - z**2 + g * T), z, k)
    constant = y.subs({k: 5, g: 1, T: sp.Rational(1, 10)})
    if constant.has(sp.RootSum):
        with pytest.raises(InvalidArgumentError, match="evaluate_sequence"):
            evaluate_expression(constant, 10)
    [v] = evaluate_sequence(y, k, [5], dps=10, subs={g: 1, T: sp.Rational(1, 10)})
    assert abs(v - sp.Float("0.3")) < 1e-9


@settings(max_examples=8, deadline=None)
@given(
    st.lists(st.integers(-5, 5), min_size=3, max_size=4).filter(lambda c: c[0] != 0),
    st.integers(0, 10),
)
def test_crootof_values_equal_sympys_own_refinement(coefficients, which):
    poly = sp.Poly([1, *coefficients], x)
    if not poly.is_irreducible or poly.degree() < 3:
        return
    r = sp.CRootOf(poly.as_expr(), which % poly.degree())
    value = evaluate_expression(sp.exp(r / 3), dps=25)
    reference = sp.exp(r / 3).evalf(35)
    assert abs(value - reference) <= sp.Float(10) ** -23 * abs(reference)
