"""LaTeX of polynomials and rational functions in the order a textbook prints them.

SymPy orders terms by its own rules (``T g + z^{2} - z``, ``(-a + z)(z - 1)``);
a student reads ``z^{2} - z + T g`` and ``(z - 1)(z - a)``: descending powers
of the variable, each coefficient as one factor.  Only the printing changes.

Examples
--------
>>> import sympy as sp
>>> z, a = sp.symbols('z a'); g, T = sp.symbols('g T', positive=True)
>>> rational_latex(T*g/(T*g + z**2 - z), z)
'\\\\frac{T g}{z^{2} - z + T g}'
>>> rational_latex(1/((z - 1)*(-a + z)), z)
'\\\\frac{1}{\\\\left(z - 1\\\\right) \\\\left(z - a\\\\right)}'
"""

from __future__ import annotations

import sympy as sp

from .._checks import as_expr, as_symbol
from ..errors import InvalidArgumentError

__all__ = ["polynomial_latex", "rational_latex"]


def _coefficient(c: sp.Expr) -> tuple[str, str]:
    """(sign, LaTeX of |c|) with a compound coefficient in parentheses."""
    sign = "-" if c.could_extract_minus_sign() else "+"
    c = -c if sign == "-" else c
    text = sp.latex(c)
    if isinstance(c, sp.Add):
        text = rf"\left({text}\right)"
    return sign, text


def polynomial_latex(expr, var) -> str:
    """``expr`` as a polynomial in ``var``, highest power first.

    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> polynomial_latex(T*g + z**2 - z, z)
    'z^{2} - z + T g'
    >>> polynomial_latex(2*z**2 - (1 + g)*z, z)
    '2 z^{2} - \\\\left(g + 1\\\\right) z'
    >>> polynomial_latex(z + T - 2*g - 3, z)
    'z + T - 2 g - 3'
    """
    var = as_symbol(var, "var")
    expr = sp.expand(as_expr(expr, "expr"))
    if not expr.is_polynomial(var):
        raise InvalidArgumentError(f"expr = {expr} is not a polynomial in {var}")
    poly = sp.Poly(expr, var)
    parts = []
    for (power,), c in poly.terms():
        sign, text = _coefficient(c)
        if power == 0 and isinstance(c, sp.Add):
            # a compound constant term needs no parentheses: print it with its own
            # signs (negating it and dropping the parentheses would flip them)
            text = sp.latex(c)
            sign, text = ("-", text[2:]) if text.startswith("- ") else ("+", text)
        monomial = (
            "" if power == 0 else (sp.latex(var) if power == 1 else f"{sp.latex(var)}^{{{power}}}")
        )
        if monomial and text == "1":
            text = ""
        body = " ".join(p for p in (text, monomial) if p) or "1"
        parts.append((sign, body))
    if not parts:
        return "0"
    first_sign, first = parts[0]
    out = ("- " if first_sign == "-" else "") + first
    for sign, body in parts[1:]:
        out += f" {sign} {body}"
    return out


def _factor_latex(expr, var) -> str:
    factors = []
    for f in sp.Mul.make_args(expr):
        base, power = f.as_base_exp()
        if not base.has(var):
            factors.append(sp.latex(f))
            continue
        text = polynomial_latex(base, var)
        if len(sp.Mul.make_args(expr)) > 1 or power != 1:
            text = rf"\left({text}\right)" if isinstance(sp.expand(base), sp.Add) else text
        factors.append(text if power == 1 else f"{text}^{{{sp.latex(power)}}}")
    return " ".join(factors)


def rational_latex(expr, var) -> str:
    """``N/D`` with numerator and denominator (or each of its factors) in descending powers."""
    var = as_symbol(var, "var")
    expr = as_expr(expr, "expr")
    if not expr.is_rational_function(var):
        raise InvalidArgumentError(f"expr = {expr} is not a rational function of {var}")
    num, den = sp.fraction(expr)
    top = _factor_latex(num, var)
    if den == 1:
        return top
    return rf"\frac{{{top}}}{{{_factor_latex(den, var)}}}"
