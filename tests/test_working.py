"""presentation.working: the Jury table and the Routh array as a student writes them (real values)."""

import numpy as np
import sympy as sp

from derivations import jury_conditions, routh_array, stable_interval
from derivations.presentation.working import (
    jury_table_markdown,
    poles_markdown,
    routh_array_markdown,
)

z, w = sp.symbols("z w")
x = sp.Symbol("x", positive=True)


def _rows(markdown):
    return [[c.strip() for c in line.strip("|").split("|")] for line in markdown.splitlines()[2:]]


def test_jury_table_of_the_averaging_loop_with_delay():
    P = z**3 - z**2 + x / 2 * z + x / 2
    rows = _rows(jury_table_markdown(P, z))
    # rows 1, 2: the coefficients from z^0 up, and reversed; rows 3, 4: b_k, one entry fewer
    assert rows[0] == ["1", "$x / 2$", "$x / 2$", "$-1$", "$1$"]
    assert rows[1] == ["2", "$1$", "$-1$", "$x / 2$", "$x / 2$"]
    b0, b2 = x**2 / 4 - 1, -x  # b_0 = a_0^2 - 1, b_2 = a_0 a_2 - a_1 (exercise 12.5)
    assert rows[2][1] == f"${sp.latex(sp.factor(b0), fold_short_frac=True)}$"
    assert rows[2][3] == f"${sp.latex(b2)}$"
    assert rows[2][4] == "" and len(rows) == 4
    # the table's last condition |b_0| > |b_2| is the one that sets the bound 2 sqrt 2 - 2
    assert stable_interval(P, z, x).sup == 2 * sp.sqrt(2) - 2
    assert len(jury_conditions(P, z)) == 4


def test_jury_table_of_a_quadratic_has_two_rows():
    rows = _rows(jury_table_markdown(z**2 - z + sp.Rational(1, 4), z))
    assert rows == [["1", r"$\frac{1}{4}$", "$-1$", "$1$"], ["2", "$1$", "$-1$", r"$\frac{1}{4}$"]]


def test_routh_array_rows_match_the_library():
    Q = 2 * w**2 + (2 - x) * w + x
    rows = _rows(routh_array_markdown(Q, w))
    assert [r[0] for r in rows] == ["$w^{2}$", "$w^{1}$", "$w^{0}$"]
    assert rows[1][1] == f"${sp.latex(sp.factor(2 - x), fold_short_frac=True)}$"
    assert len(rows) == len(routh_array(Q, w))


def test_poles_markdown_lists_pairs_once_with_their_moduli():
    # exercise 12.21: 25 z^3 - 55 z^2 + 40 z - 9, a pair of modulus 0.918 and a real pole 0.427
    P = 25 * z**3 - 55 * z**2 + 40 * z - 9
    text = poles_markdown(P, z)
    roots = np.roots([25, -55, 40, -9])
    pair = max(roots, key=lambda r: r.imag)
    real = min(roots, key=lambda r: abs(r.imag)).real
    assert text == (
        f"$z = {pair.real:.3f} \\pm {pair.imag:.3f}i$ ($|z| = {abs(pair):.3f}$); "
        f"$z = {real:.3f}$ ($|z| = {abs(real):.3f}$)"
    )
    assert text.startswith("$z = 0.886 \\pm 0.239i$ ($|z| = 0.918$)")
    # largest modulus first: a real pole outside a pair comes first
    assert poles_markdown((z - sp.Rational(9, 10)) * (z**2 - z + sp.Rational(1, 2)), z).startswith(
        "$z = 0.900$"
    )
