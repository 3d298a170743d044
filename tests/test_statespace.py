"""State-space sampling: Phi, Gamma (Gamma0, Gamma1) against zoh_discretize and mpmath."""

import mpmath
import pytest
import sympy as sp
from conftest import T, s, z
from hypothesis import given, settings
from hypothesis import strategies as st
from references import DPS, _canonical, _hold_integral

from derivations import zoh_discretize
from derivations.errors import InvalidArgumentError, InvalidTypeError
from derivations.statespace import (
    SampledStateSpace,
    controllable_canonical_form,
    matrix_exponential,
    pulse_transfer_from_state_space,
    zoh_state_space,
)

PLANTS = [
    1 / (s * (s + 1)),
    (s + 2) / (s**2 + 2 * s + 5),
    (2 * s + 1) / (s + 4),
    1 / (s + 1) ** 2,
    1 / (s**2 + 2),
    1 / (s * (s + 1) * (s + 3)),
]


def _difference(H, ref, values):
    worst = 0.0
    for zz in (sp.Rational(1, 2) + sp.I, 3, -sp.Rational(7, 5)):
        v = complex(sp.N((H - ref).subs(values).subs(z, zz), 40))
        worst = max(worst, abs(v))
    return worst


@pytest.mark.parametrize("G", PLANTS)
@pytest.mark.parametrize("lam", [0, sp.Rational(1, 3), sp.Rational(3, 4)])
def test_pulse_transfer_equals_zoh_discretize_symbolic_T(G, lam):
    A, B, C, D = controllable_canonical_form(G, s)
    sampled = zoh_state_space(A, B, T, delay_fraction=lam)
    H = pulse_transfer_from_state_space(sampled, C, D, z)
    assert not H.has(sp.I)
    ref = zoh_discretize(G * sp.exp(-lam * T * s), s, z, T)
    assert _difference(H, ref, {T: sp.Rational(1, 3)}) < 1e-30


def test_report_plant_with_symbolic_fraction():
    lam = sp.Symbol("lam", nonnegative=True)
    sampled = zoh_state_space([[0]], [[1]], T, delay_fraction=lam)
    assert (
        sampled.Gamma0 == sp.Matrix([[(1 - lam) * T]])
        or sp.simplify(sampled.Gamma0[0] - (1 - lam) * T) == 0
    )
    H = pulse_transfer_from_state_space(sampled, [[1]], [[0]], z)
    assert sp.simplify(H - T * ((1 - lam) * z + lam) / (z * (z - 1))) == 0


@settings(max_examples=10)
@given(
    st.lists(st.integers(-3, 3), min_size=4, max_size=4),
    st.fractions(0, 1, max_denominator=6).filter(lambda f: f < 1),
)
def test_gammas_equal_the_augmented_exponential_at_50_digits(entries, frac):
    A = sp.Matrix(2, 2, entries)
    B = sp.Matrix([[0], [1]])
    lam = sp.Rational(frac.numerator, frac.denominator)
    Tv = sp.Rational(1, 2)
    sampled = zoh_state_space(A, B, Tv, delay_fraction=lam)
    with mpmath.workdps(DPS):
        Am = mpmath.matrix([[int(e) for e in A.row(i)] for i in range(2)])
        Bm = mpmath.matrix([[0], [1]])
        Tm = mpmath.mpf(1) / 2
        lm = mpmath.mpf(frac.numerator) / frac.denominator
        Phi, _ = _hold_integral(Am, Bm, Tm)
        E0, Gamma0 = _hold_integral(Am, Bm, Tm - lm * Tm)
        _, inner = _hold_integral(Am, Bm, lm * Tm)
        Gamma1 = E0 * inner
        for ours, ref in ((sampled.Phi, Phi), (sampled.Gamma0, Gamma0), (sampled.Gamma1, Gamma1)):
            for i in range(ours.rows):
                for j in range(ours.cols):
                    error = sp.N(ours[i, j] - sp.Float(ref[i, j], DPS), DPS)
                    assert abs(error) < sp.Float("1e-40")


def test_matrix_exponential_of_a_jordan_block_and_a_rotation():
    t = sp.Symbol("t", positive=True)
    E = matrix_exponential([[-1, 1], [0, -1]], t)
    assert E == sp.Matrix([[sp.exp(-t), t * sp.exp(-t)], [0, sp.exp(-t)]])
    R = matrix_exponential([[0, 1], [-1, 0]], t)
    assert sp.simplify(
        R - sp.Matrix([[sp.cos(t), sp.sin(t)], [-sp.sin(t), sp.cos(t)]])
    ) == sp.zeros(2)


def test_gamma_is_gamma0_plus_gamma1_and_canonical_form_round_trip():
    G = (s + 2) / (s**2 + 2 * s + 5)
    A, B, C, D = controllable_canonical_form(G, s)
    assert sp.simplify((C * (s * sp.eye(2) - A).inv() * B)[0] + D[0] - G) == 0
    plain = zoh_state_space(A, B, sp.Rational(1, 10))
    split = zoh_state_space(A, B, sp.Rational(1, 10), delay_fraction=sp.Rational(1, 2))
    diff = (plain.Gamma - split.Gamma).applyfunc(lambda e: abs(complex(sp.N(e, 40))))
    assert max(diff) < 1e-35
    assert isinstance(plain, SampledStateSpace)


def test_references_agree_with_canonical_form():
    A, B, C, D = _canonical(1 / (s * (s + 1)), s)
    assert A[1, 1] == -1 and C[0, 0] == 1


@pytest.mark.parametrize(
    "call, error",
    [
        (lambda: zoh_state_space([[0, 1]], [[1]], T), InvalidArgumentError),
        (lambda: zoh_state_space([[0]], [[1]], -1), InvalidArgumentError),
        (lambda: zoh_state_space([[0]], [[1]], T, delay_fraction=1), InvalidArgumentError),
        (lambda: zoh_state_space("A", [[1]], T), InvalidTypeError),
        (lambda: pulse_transfer_from_state_space(None, [[1]], [[0]], z), InvalidTypeError),
        (lambda: controllable_canonical_form(s**2 / (s + 1), s), InvalidArgumentError),
    ],
)
def test_statespace_bad_input(call, error):
    with pytest.raises(error):
        call()
