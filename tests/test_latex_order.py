"""Conventional order in displayed results (issue 13): descending powers of the variable."""

import re

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from derivations.presentation.latex import polynomial_latex, rational_latex

z, a = sp.symbols("z a")
g, T = sp.symbols("g T", positive=True)


@pytest.mark.parametrize(
    "expr, expected",
    [
        (T * g + z**2 - z, "z^{2} - z + T g"),
        (z**3 - z**2 + g * T, "z^{3} - z^{2} + T g"),
        (-(z**2) + 1, "- z^{2} + 1"),
        (z * (1 - g) + 2, r"- \left(g - 1\right) z + 2"),
        (sp.Integer(0) * z, "0"),
    ],
)
def test_polynomial_latex(expr, expected):
    assert polynomial_latex(expr, z) == expected


def test_rational_latex_keeps_factors_in_order():
    assert rational_latex(T * g / (T * g + z**2 - z), z) == r"\frac{T g}{z^{2} - z + T g}"
    assert rational_latex(T / (z * (z - 1)), z) == r"\frac{T}{z \left(z - 1\right)}"
    assert rational_latex(1 / ((z - 1) * (-a + z)), z).endswith(
        r"{\left(z - 1\right) \left(z - a\right)}"
    )


@given(st.lists(st.integers(-5, 5), min_size=2, max_size=6))
def test_powers_come_in_descending_order(coeffs):
    expr = sum(c * z**i for i, c in enumerate(coeffs))
    text = polynomial_latex(expr, z)
    powers = [int(p) if p else 1 for p in re.findall(r"z(?:\^\{(\d+)\})?", text)]
    nonzero = sorted((i for i, c in enumerate(coeffs) if c and i > 0), reverse=True)
    assert powers == nonzero
    assert text.count("+") + text.count("-") >= sum(1 for c in coeffs if c) - 1


@pytest.mark.parametrize(
    "call, error, message",
    [
        (lambda: polynomial_latex("z**2", z), TypeError, "not the string"),
        (lambda: polynomial_latex(1 / z, z), ValueError, "not a polynomial in z"),
        (lambda: polynomial_latex(z**2, "z"), TypeError, "var must be a SymPy Symbol"),
        (lambda: rational_latex(sp.sin(z), z), ValueError, "not a rational function of z"),
    ],
)
def test_bad_input(call, error, message):
    with pytest.raises(error, match=message):
        call()


def _from_latex(text):
    """Read back the LaTeX these printers write (products by spaces, powers, \\left( \\right))."""
    from sympy.parsing.sympy_parser import (
        implicit_multiplication_application,
        parse_expr,
        standard_transformations,
    )

    plain = text.replace(r"\left(", "(").replace(r"\right)", ")").replace(r"\tau", "tau")
    plain = re.sub(r"\^\{([^}]*)\}", r"**(\1)", plain)
    plain = re.sub(r"\\frac\{(.*)\}\{(.*)\}", r"(\1)/(\2)", plain)
    names = {"z": z, "a": a, "g": g, "T": T, "tau": sp.Symbol("tau", positive=True)}
    return parse_expr(
        plain,
        local_dict=names,
        transformations=(*standard_transformations, implicit_multiplication_application),
    )


COEFFICIENT = st.builds(
    lambda c1, c2, c3: c1 * a + c2 * T * g + c3,
    st.integers(-3, 3),
    st.integers(-3, 3),
    st.integers(-3, 3),
)


@given(st.lists(COEFFICIENT, min_size=1, max_size=4))
def test_polynomial_latex_means_the_polynomial(coefficients):
    """Regression: a compound constant term with leading minus was printed with flipped signs."""
    poly = sum(c * z**i for i, c in enumerate(coefficients))
    assert sp.expand(_from_latex(polynomial_latex(poly, z)) - poly) == 0


def test_compound_negative_constant_keeps_its_signs():
    tau = sp.Symbol("tau", positive=True)
    num = z * (T + a * tau - tau) - T * a - a * tau + tau
    assert polynomial_latex(num, z) == r"\left(T + a \tau - \tau\right) z - T a - a \tau + \tau"
    assert sp.expand(_from_latex(polynomial_latex(num, z)) - num) == 0
