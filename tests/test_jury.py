"""derivations/jury.py: next_jury_row, jury_table, jury_conditions.

The table against rows worked out by hand (Ogata, *Discrete-Time Control
Systems*, 2nd ed., §4-3); the conditions against numpy's roots
(``tests/references.py``) on random polynomials and on the report's loop.
"""

from fractions import Fraction

import pytest
import sympy as sp
from conftest import T, g, max_root_modulus, numeric_polynomials, z
from hypothesis import assume, given

from derivations import jury_conditions, jury_table
from derivations.jury import next_jury_row

R = sp.Rational


def test_next_jury_row_by_hand():
    # x = [a0, a1, a2, a3]: b_k = a3 a_{k+1} - a0 a_{2-k}
    assert next_jury_row([1, -1, 0, R(1, 4)]) == [-R(1, 4), 1, -R(15, 16)]
    assert next_jury_row([Fraction(2), Fraction(3), Fraction(5)]) == [Fraction(9), Fraction(21)]
    assert next_jury_row([2, 3, 5]) == [5 * 3 - 2 * 3, 5 * 5 - 2 * 2]  # [9, 21]


def test_jury_table_of_a_quartic_by_hand():
    """P = z^4 - 1.2 z^3 + 0.07 z^2 + 0.3 z - 0.08 (Ogata, Example 4-4): stable."""
    P = z**4 - R(6, 5) * z**3 + R(7, 100) * z**2 + R(3, 10) * z - R(8, 100)
    rows = jury_table(P, z)
    a = [1, -R(6, 5), R(7, 100), R(3, 10), -R(8, 100)]
    b = [a[4] * a[k + 1] - a[0] * a[3 - k] for k in range(4)]
    c = [b[3] * b[k + 1] - b[0] * b[2 - k] for k in range(3)]
    assert rows == [a, b, c]
    assert [len(r) for r in rows] == [5, 4, 3]
    conditions = jury_conditions(P, z)
    assert len(conditions) == 4 + 1
    assert all(sp.simplify(c) is sp.true for c in conditions)
    assert max_root_modulus(P, z) < 1


def test_report_loop_conditions():
    """z^2 - z + gT: |gT| < 1, P(1) = gT > 0, P(-1) = 2 + gT > 0 -- stable for 0 < gT < 1."""
    conditions = jury_conditions(z**2 - z + g * T, z)
    assert [sp.simplify(c) for c in conditions] == [g * T < 1, True, True]
    for gT, stable in ((R(1, 100), True), (R(99, 100), True), (1, False), (R(3, 2), False)):
        values = [c.subs(g * T, gT) for c in conditions]
        assert all(sp.simplify(v) is sp.true for v in values) is stable
        assert (max_root_modulus([1, -1, gT]) < 1) is stable


def test_the_first_three_conditions_are_the_values_at_one_and_minus_one():
    P = 2 * z**3 + z**2 - R(1, 2) * z + R(1, 5)
    first, at_one, at_minus_one, *_ = jury_conditions(P, z)
    assert first.lhs == R(1, 5) and first.rhs == 2
    assert at_one.lhs == P.subs(z, 1) == R(27, 10)
    assert at_minus_one.lhs == -P.subs(z, -1) == R(3, 10)


@given(numeric_polynomials())
def test_jury_agrees_with_the_roots(P):
    modulus = max_root_modulus(sp.Poly(P, z).all_coeffs())
    assume(abs(modulus - 1) > 1e-6)
    conditions = jury_conditions(P, z)
    assert len(conditions) == max(sp.degree(P, z) + 1, 3)
    assert all(bool(sp.simplify(c)) for c in conditions) == (modulus < 1)


def test_complex_coefficients_are_refused():
    with pytest.raises(ValueError, match="complex"):
        jury_conditions(z**2 - sp.I * z / 2 + R(1, 4), z)
    with pytest.raises(ValueError, match="complex"):
        jury_conditions(z**2 + sp.I * z / 4, z)
