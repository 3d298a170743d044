"""The pipeline on real plants: time constants, any degree, complex coefficients.

Every result of ``derivations`` is checked against the references of ``references.py``,
which share no code with the library: the power-series recursion of
``Y(z) = N/D`` in mpmath (long division in ``z^-1``), a state-space ZOH
(``Phi = e^{AT}``, ``Gamma`` from the augmented exponential) at 50 digits,
a bisection on the spectral radius for gain bounds, numpy roots, and
python-control's ``c2d`` (all in ``references.py``).  The cases of issue
11 are in ``test_regressions_issue11.py``.
"""

from __future__ import annotations

import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from references import (
    assert_close,
    bisect_gain_bound,
    c2d_pulse,
    mp_number,
    mp_terms,
    series_reference,
    spectral_radius,
    zoh_reference,
)

from derivations import (
    UnitCircleRootError,
    bilinear,
    characteristic_polynomial,
    closed_loop,
    evaluate_sequence,
    from_control,
    hurwitz_conditions,
    inverse_z,
    is_schur_stable,
    stable_interval,
    step_response,
    to_control,
    zoh_discretize,
)


def _examples(n: int) -> int:
    """``n`` examples, or fewer when the profile asks for fewer (``make check``)."""
    return min(n, settings.default.max_examples)


s, z, w = sp.symbols("s z w")
k = sp.Symbol("k", integer=True, nonnegative=True)
T = sp.Symbol("T", positive=True)
K = sp.Symbol("K", positive=True)
R = sp.Rational

# ---------------------------------------------------------------------------
# independent references (sympy for bookkeeping, mpmath for every number)
# ---------------------------------------------------------------------------

# ---------------------------------------------------------------------------
# strategies
# ---------------------------------------------------------------------------

TAUS = [R(1, 5), R(1, 2), 1, 2]
PERIODS = [R(1, 10), R(1, 4), R(1, 2)]


@st.composite
def time_constant_plants(
    draw, max_real=3, pair=True, zero=True, integrator=True, strictly_proper=False
):
    """K0 N(s) / (prod (tau s + 1) * [s^2 + 2 zeta w s + w^2] * [s]), N = 1 or s + c.

    ``pair="any"`` allows zeta = 0 (poles on the imaginary axis).  The zero
    never cancels a pole; ``strictly_proper`` keeps it only where the
    denominator has degree >= 2 (no direct feedthrough).
    """
    gain = draw(st.sampled_from([1, 2, 5]))
    taus = draw(st.lists(st.sampled_from(TAUS), min_size=1, max_size=max_real))
    den = sp.Mul(*(tau * s + 1 for tau in taus))
    if pair and draw(st.booleans()):
        zeta = draw(st.sampled_from([R(1, 4), R(1, 2)] + ([0] if pair == "any" else [])))
        wn = draw(st.sampled_from([1, R(3, 2), 2]))
        den *= s**2 + 2 * zeta * wn * s + wn**2
    if integrator and draw(st.booleans()):
        den *= s
    num = sp.Integer(gain)
    if zero and draw(st.booleans()):
        c = draw(st.sampled_from([c for c in (R(1, 2), 1, 3) if 1 / c not in taus]))
        if not strictly_proper or sp.degree(den, s) >= 2:
            num *= s + c
    return num / den


# ---------------------------------------------------------------------------
# ZOH
# ---------------------------------------------------------------------------


@settings(max_examples=_examples(12), deadline=None)
@given(
    time_constant_plants(pair="any"),
    st.sampled_from(PERIODS),
    st.integers(0, 3),
)
def test_zoh_matches_state_space_reference(G, Tv, delay):
    Gz = zoh_discretize(G, s, z, Tv, delay=delay)
    assert not Gz.has(sp.I)
    ours = series_reference(Gz, z, 21)
    assert_close(ours, zoh_reference(G, s, Tv, 21, delay))
    # python-control, double precision: a looser check
    assert_close(ours, c2d_pulse(G, s, Tv, 21, delay), tol=1e-6)


@settings(max_examples=_examples(6), deadline=None)
@given(time_constant_plants(pair="any"), st.sampled_from(PERIODS), st.integers(0, 2))
def test_zoh_symbolic_period_then_substituted(G, Tv, delay):
    symbolic = zoh_discretize(G, s, z, T, delay=delay)
    numeric = zoh_discretize(G, s, z, Tv, delay=delay)
    for point in (R(1, 2) + sp.I, -2, R(7, 3)):
        a = complex(sp.N(symbolic.subs({T: Tv, z: point}), 30))
        b = complex(sp.N(numeric.subs(z, point), 30))
        assert abs(a - b) <= 1e-25 * max(1, abs(b)), (point, a, b)


# ---------------------------------------------------------------------------
# closed loop: gain bounds and step responses
# ---------------------------------------------------------------------------


def _interval_ends(S):
    assert isinstance(S, sp.Interval), S
    assert S.left_open and S.right_open, S
    return S.inf, S.sup


def _assert_bound(end, bound):
    """An end of stable_interval equals the bisection's bound (to 1e-20 relative)."""
    if end in (sp.oo, -sp.oo):
        assert bound == (mpmath.inf if end == sp.oo else -mpmath.inf), (end, bound)
        return
    assert mpmath.isfinite(bound), (end, bound)
    assert abs(mp_number(end) - bound) <= 1e-20 * max(1, abs(bound)), (end, bound)


def _component_containing(S: sp.Set, value) -> sp.Set:
    """The interval of a union that holds ``value`` (a biproper loop is also stable for
    large negative gains, beyond the point where 1 + K G is ill-posed)."""
    pieces = S.args if isinstance(S, sp.Union) else (S,)
    (piece,) = [p for p in pieces if p.contains(value) is sp.true]
    return piece


def check_loop(G, Tv, delay, samples=40):
    """The loop 1 + K G(z): stable_interval against the bisection (both ends), then the
    step response at half the largest stable gain against the recursion."""
    Gz = zoh_discretize(G, s, z, Tv, delay=delay)
    P = characteristic_polynomial(K, Gz, z)
    start = R(1, 10**6)  # a small positive gain is stable for these plants
    lo, hi = _interval_ends(_component_containing(stable_interval(P, z, K), start))
    x = sp.Symbol("x", real=True)
    Px = P.subs(K, x)
    _assert_bound(hi, bisect_gain_bound(Px, z, x, start, +1))
    if lo == 0:
        # an integrator: K = 0 leaves the pole at z = 1, a negative gain is unstable
        assert spectral_radius(mp_terms(Px, z, x), -mpmath.mpf(1) / 10**6) >= 1
    else:
        _assert_bound(lo, bisect_gain_bound(Px, z, x, start, -1))
    Kc = 1 if hi == sp.oo else sp.nsimplify(sp.Float(sp.N(hi / 2, 30), 6), rational=True)
    check_step_response(Gz, Kc, samples)


def check_step_response(Gz, Kc, samples=40):
    """Step response of the closed loop of Gz at the gain Kc against the recursion."""
    H = closed_loop(Kc, Gz, z)
    y = step_response(H, z, k)
    values = evaluate_sequence(y, k, range(samples), dps=40)
    assert_close(values, series_reference(H * z / (z - 1), z, samples))


@settings(max_examples=_examples(5), deadline=None)
@given(
    time_constant_plants(max_real=2, pair=False, strictly_proper=True),
    st.sampled_from(PERIODS),
    st.integers(0, 1),
)
def test_loop_gain_bounds_and_step_response(G, Tv, delay):
    check_loop(G, Tv, delay)


def _loop_id(case):
    G, Tv, delay = case
    return f"{G}, T={Tv}, d={delay}".replace(" ", "")


#: plants with a complex pair whose loops stay small enough to be quick
PAIR_PLANTS = [
    (2 / ((s + 1) * (s**2 + s + 1)), R(1, 4), 0),
    ((s + 1) / (s * (s**2 + 2 * s + 4)), R(1, 10), 1),
]


@pytest.mark.slow
@pytest.mark.parametrize("G, Tv, delay", PAIR_PLANTS, ids=map(_loop_id, PAIR_PLANTS))
def test_loop_with_a_complex_pair(G, Tv, delay):
    check_loop(G, Tv, delay)


#: biproper plants (a direct feedthrough): 1 + K G(z) has a leading coefficient in K
BIPROPER_PLANTS = [
    ((s + R(1, 2)) / (s / 5 + 1), R(1, 10), 0),  # stable for every K > 0
    ((s + 10) / (s + 1), R(1, 4), 0),  # the zero of G(z) is at z = -1.21: a finite bound
]


@pytest.mark.parametrize("G, Tv, delay", BIPROPER_PLANTS, ids=map(_loop_id, BIPROPER_PLANTS))
def test_loop_of_a_biproper_plant(G, Tv, delay):
    check_loop(G, Tv, delay)


class TookTooLong(Exception):
    """A library call did not return within its time limit."""


def run_with_time_limit(code: str, seconds: float) -> str:
    """Run ``code`` in a fresh interpreter; its stdout, or TookTooLong after ``seconds``."""
    try:
        done = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, timeout=seconds
        )
    except subprocess.TimeoutExpired:
        raise TookTooLong(f"no result after {seconds} s") from None
    assert done.returncode == 0, done.stderr
    return done.stdout


_PRELUDE = """
import sympy as sp
from derivations import *
s, z = sp.symbols('s z'); k = sp.Symbol('k', integer=True, nonnegative=True)
K = sp.Symbol('K', positive=True)
"""


@pytest.mark.slow
def test_stable_interval_of_a_fourth_order_plant_with_delay_returns():
    G = 1 / (s * (s + 1) * (s + 2) * (s + 3))
    out = run_with_time_limit(
        _PRELUDE
        + f"G = zoh_discretize({G}, s, z, sp.Rational(1, 10), delay=1)\n"
        + "S = stable_interval(characteristic_polynomial(K, G, z), z, K)\n"
        + "print(S.inf, sp.N(S.sup, 40))\n",
        30,
    )
    lo, hi = out.split()
    assert lo == "0"
    Gz = zoh_discretize(G, s, z, R(1, 10), delay=1)
    x = sp.Symbol("x", real=True)
    bound = bisect_gain_bound(characteristic_polynomial(x, Gz, z), z, x, R(1, 10**6), +1)
    with mpmath.workdps(50):
        assert abs(mpmath.mpf(hi) - bound) <= 1e-20 * bound


@pytest.mark.slow
def test_step_response_of_a_fifth_order_loop_with_a_complex_pair_returns():
    G = (2 * s + 2) / (s * (s / 2 + 1) * (s**2 + 2 * s + 4))
    out = run_with_time_limit(
        _PRELUDE
        + f"G = zoh_discretize({G}, s, z, sp.Rational(1, 10), delay=1)\n"
        + "y = step_response(closed_loop(1, G, z), z, k)\n"
        + "print(' '.join(str(v) for v in evaluate_sequence(y, k, range(30), dps=40)))\n",
        15,
    )
    values = [sp.Float(v, 40) for v in out.split()]
    H = closed_loop(1, zoh_discretize(G, s, z, R(1, 10), delay=1), z)
    assert_close(values, series_reference(H * z / (z - 1), z, 30))


# ---------------------------------------------------------------------------
# complex coefficients
# ---------------------------------------------------------------------------

gaussian = st.builds(
    lambda a, b: sp.Rational(a) + sp.I * sp.Rational(b),
    st.fractions(-1, 1, max_denominator=4),
    st.fractions(-1, 1, max_denominator=4),
)
inside_disc = gaussian.filter(lambda p: abs(complex(p)) < 1)


@settings(max_examples=_examples(10), deadline=None)
@given(
    st.lists(st.tuples(gaussian.filter(lambda a: a != 0), inside_disc), min_size=1, max_size=3),
    st.booleans(),
    st.booleans(),
)
def test_inverse_z_of_complex_coefficients(terms, with_i, repeated):
    F = sp.Add(*(a / (z - p) for a, p in terms))
    if with_i:
        F += z / (z - sp.I)
    if repeated:
        a, p = terms[0]
        F += a * z / (z - p) ** 2
    f = inverse_z(F, z, k)
    values = evaluate_sequence(f, k, range(25), dps=40)
    assert_close(values, series_reference(F, z, 25))


# ---------------------------------------------------------------------------
# roots on the unit circle through the w-plane
# ---------------------------------------------------------------------------


@settings(max_examples=_examples(15), deadline=None)
@given(
    st.sampled_from([1, -1]),
    st.fractions(-1, 1, max_denominator=9).filter(lambda a: abs(a) < 1),
    st.sampled_from([None, R(1, 3), -R(1, 2), R(1, 2) * sp.I]),
)
def test_roots_on_the_unit_circle_are_never_stable(root, a, extra):
    P = sp.expand((z - root) * (z - sp.Rational(a)) * (1 if extra is None else z - extra))
    coeffs = sp.Poly(P, z).all_coeffs()
    numpy_modulus = float(np.max(np.abs(np.roots([complex(c) for c in coeffs]))))
    assert numpy_modulus >= 1 - 1e-12
    assert is_schur_stable(coeffs) is False
    if extra is not None and extra.has(sp.I):
        return  # hurwitz_conditions are for real coefficients
    for mapping in ("standard", "report"):
        try:
            Q = bilinear(P, z, w, mapping=mapping)
        except UnitCircleRootError as exc:
            assert (root, mapping) in ((-1, "standard"), (1, "report"))
            assert f"z = {root}" in str(exc)
        else:
            assert (root, mapping) in ((1, "standard"), (-1, "report"))
            assert not all(c is sp.true for c in hurwitz_conditions(Q, w))


# ---------------------------------------------------------------------------
# python-control round trip
# ---------------------------------------------------------------------------

decimals = st.sampled_from(["0.1", "0.25", "0.5", "-0.3", "1.2", "-0.75", "0.05", "2"])


@settings(max_examples=_examples(15), deadline=None)
@given(
    st.lists(decimals, min_size=1, max_size=3),
    st.lists(decimals, min_size=1, max_size=3),
    st.sampled_from(["0.1", "0.01", "0.25"]),
)
def test_control_round_trip_of_decimal_coefficients(num, den, Tv):
    den = den + ["1"] * (len(num) - len(den))  # proper
    H_float = sp.Add(*(sp.Float(c) * z**i for i, c in enumerate(num))) / (
        z ** len(den) + sp.Add(*(sp.Float(c) * z**i for i, c in enumerate(den)))
    )
    H_exact = sp.Add(*(sp.Rational(c) * z**i for i, c in enumerate(num))) / (
        z ** len(den) + sp.Add(*(sp.Rational(c) * z**i for i, c in enumerate(den)))
    )
    system = to_control(H_float, z, float(Tv))
    assert system.dt == float(Tv)
    back = from_control(system, z).expr
    assert not back.has(sp.Float)
    assert sp.simplify(back - H_exact) == 0
    if all(sp.Rational(float(c)) == sp.Rational(c) for c in num + den):
        assert sp.simplify(back - H_float) == 0  # binary fractions: the floats are exact
    assert from_control(to_control(H_exact, z, sp.Rational(Tv)), z).expr.equals(H_exact)


def test_control_round_trip_of_the_example():
    H = 0.5 / (z**2 - z + 0.5)
    system = to_control(H, z, 0.1, name="loop")
    assert system.dt == 0.1 and system.name == "loop"
    back = from_control(system, z).expr
    assert sp.simplify(back - H) == 0
    assert sp.simplify(back - R(1, 2) / (z**2 - z + R(1, 2))) == 0


@pytest.mark.parametrize("form", ["auto", "roots"])
def test_step_response_forms_agree_on_a_time_constant_loop(form):
    Gz = zoh_discretize(2 / (s * (s / 2 + 1)), s, z, R(1, 4))
    H = closed_loop(R(1, 2), Gz, z)
    y = step_response(H, z, k, form=form)
    assert_close(
        evaluate_sequence(y, k, range(30), dps=40), series_reference(H * z / (z - 1), z, 30)
    )
