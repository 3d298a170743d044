"""Input checks shared by the public functions.

Every public function of :mod:`derivations` validates its arguments here
first, so that bad input fails with a short ``ValueError`` or ``TypeError``
naming the argument and the problem, never with a deep SymPy traceback or a
silently wrong answer.
"""

from __future__ import annotations

import math
import numbers

import sympy as sp

from .errors import InvalidArgumentError, InvalidTypeError

__all__ = [
    "as_expr",
    "as_symbol",
    "check_finite",
    "check_period",
    "check_delay",
    "as_polynomial",
    "as_rational_function",
]


def as_expr(value, name: str) -> sp.Expr:
    """Sympify ``value`` or raise ``TypeError`` naming the argument (a ``Poly`` is its expression)."""
    if isinstance(value, sp.Poly):
        value = value.as_expr()
    if isinstance(value, sp.Basic):
        expr = value
    else:
        if isinstance(value, str):
            raise InvalidTypeError(
                f"{name} must be a SymPy expression or a number, not the string "
                f"{value!r}; build it with sympy symbols (sp.Symbol('s'))"
            )
        try:
            expr = sp.sympify(value, strict=True)
        except (sp.SympifyError, TypeError, ValueError) as exc:
            raise InvalidTypeError(
                f"{name} must be a SymPy expression or a number, got "
                f"{type(value).__name__}: {value!r}"
            ) from exc
    if not isinstance(expr, sp.Expr):
        raise InvalidTypeError(
            f"{name} must be a SymPy expression, got {type(expr).__name__}: {expr}"
        )
    check_finite(expr, name)
    return expr


def shorten(expr, limit: int = 160) -> str:
    """``str(expr)``, cut in the middle with an ellipsis when longer than ``limit``."""
    text = str(expr)
    if len(text) <= limit:
        return text
    half = (limit - 5) // 2
    return f"{text[:half]} ... {text[-half:]}"


def as_symbol(value, name: str) -> sp.Symbol:
    """Return ``value`` if it is a SymPy symbol, else raise ``TypeError``."""
    if not isinstance(value, sp.Symbol):
        raise InvalidTypeError(
            f"{name} must be a SymPy Symbol (e.g. sp.Symbol('{name}')), got "
            f"{type(value).__name__}: {value!r}"
        )
    return value


def finite_real(value, name: str) -> float:
    """``value`` as a finite float: Python, numpy (0-d arrays too) or SymPy numbers; never strings.

    Raises ``TypeError`` for strings and non-numbers, ``ValueError`` for nan,
    infinities and complex values, each naming the argument.
    """
    import numpy as np  # noqa: PLC0415  (importing derivations stays free of numpy)

    if isinstance(value, (str, bytes)):
        raise InvalidTypeError(f"{name} must be a number, not the string {value!r}")
    if isinstance(value, bool) or value is None:
        raise InvalidTypeError(f"{name} must be a number, got {value!r}")
    if isinstance(value, np.ndarray):
        if value.shape != ():
            raise InvalidTypeError(
                f"{name} must be a single number, got an array of shape {value.shape}"
            )
        value = value[()]
    if isinstance(value, sp.Basic):
        if not (value.is_number and value.is_real):
            raise InvalidArgumentError(f"{name} must be a finite real number, got {value}")
        value = float(value) if value.is_finite else float("nan")
    elif isinstance(value, (int, float, np.integer, np.floating)):
        value = float(value)
    else:
        raise InvalidTypeError(f"{name} must be a number, got {type(value).__name__}: {value!r}")
    if not math.isfinite(value):
        raise InvalidArgumentError(f"{name} must be a finite number, got {value}")
    return value


def check_contains(expr: sp.Expr, var: sp.Symbol, name: str) -> None:
    """Refuse an expression that looks like a function of another variable.

    Without ``var`` an expression is accepted only as a constant: a number
    times a product of powers of symbols (a gain such as ``K`` or ``2*T``).
    ``1/(x + 1)`` is refused -- a transfer function in the wrong variable.
    """
    if var in expr.free_symbols or not expr.free_symbols:
        return
    namesakes = [v for v in expr.free_symbols if v.name == var.name]
    if namesakes:
        raise InvalidArgumentError(
            f"{name} = {shorten(expr)} contains a symbol named {var.name} that is not the "
            f"variable {var}: their assumptions differ ({namesakes[0].assumptions0} against "
            f"{var.assumptions0}); build both with the same sp.Symbol"
        )
    if all(
        f.is_number or (f.as_base_exp()[0].is_Symbol and f.as_base_exp()[1].is_Integer)
        for f in sp.Mul.make_args(expr)
    ):
        return
    raise InvalidArgumentError(
        _wrong_variable_message(expr, var, f"{name} = {shorten(expr)}")
        + " (only a constant gain may be free of it)"
    )


def check_finite(expr: sp.Expr, name: str) -> None:
    """Reject NaN and infinities anywhere inside ``expr``."""
    if expr.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
        raise InvalidArgumentError(f"{name} contains a non-finite number (nan or infinity): {expr}")


def check_period(T, name: str = "T") -> sp.Expr:
    """Check that the sampling period is positive.

    A number must be finite and > 0; a symbol must be declared positive
    (``sp.Symbol('T', positive=True)``), since every result (e^{pT},
    the orientation of stability intervals) depends on that sign.
    """
    T = as_expr(T, name)
    if T.is_number:
        if not T.is_real:
            raise InvalidArgumentError(f"sampling period {name} must be a real number, got {T}")
        if not T.is_positive:
            raise InvalidArgumentError(f"sampling period {name} must be positive, got {name} = {T}")
        return T
    if T.is_positive is False or T.is_nonpositive:
        raise InvalidArgumentError(f"sampling period {name} must be positive, got {name} = {T}")
    if not T.is_positive:
        raise InvalidArgumentError(
            f"sampling period {name} = {T} is not known to be positive; declare its "
            f"symbols positive, e.g. sp.Symbol('{T}', positive=True)"
        )
    return T


def check_delay(delay, name: str = "delay") -> int:
    """Check that a computation delay is a non-negative whole number of samples."""
    if isinstance(delay, bool) or not isinstance(delay, (numbers.Integral, sp.Integer)):
        raise InvalidTypeError(
            f"{name} must be a non-negative integer number of samples, got "
            f"{type(delay).__name__}: {delay!r}"
        )
    delay = int(delay)
    if delay < 0:
        raise InvalidArgumentError(
            f"{name} must be a non-negative integer number of samples, got {delay}"
        )
    return delay


def _wrong_variable_message(expr: sp.Expr, var: sp.Symbol, what: str) -> str:
    others = sorted(str(s) for s in expr.free_symbols)
    hint = (
        f" (a symbol named {var.name} with other assumptions is not {var}: build both with "
        "the same sp.Symbol)"
        if var.name in others
        else ""
    )
    return (
        f"{what} does not contain the variable {var} (it contains "
        f"{', '.join(others) if others else 'no symbols'}); wrong variable?{hint}"
    )


def as_polynomial(expr, var: sp.Symbol, name: str = "poly", *, min_degree: int = 1) -> sp.Poly:
    """Return ``expr`` as a ``Poly`` in ``var``, with clear errors.

    Raises
    ------
    TypeError
        If ``expr`` is not a SymPy expression or ``var`` not a Symbol.
    ValueError
        If ``expr`` does not contain ``var``, is not a polynomial in it, or has
        degree below ``min_degree``.
    """
    var = as_symbol(var, "variable")
    if isinstance(expr, sp.Poly):
        expr = expr.as_expr()
    expr = as_expr(expr, name)
    if var not in expr.free_symbols:
        raise InvalidArgumentError(_wrong_variable_message(expr, var, f"{name} = {expr}"))
    expr = sp.expand(expr)
    if not expr.is_polynomial(var):
        raise InvalidArgumentError(f"{name} = {expr} is not a polynomial in {var}")
    poly = sp.Poly(expr, var)
    if poly.degree() < min_degree:
        raise InvalidArgumentError(
            f"{name} = {expr} has degree {poly.degree()} in {var}; need >= {min_degree}"
        )
    return poly


def as_rational_function(expr, var: sp.Symbol, name: str) -> tuple[sp.Poly, sp.Poly]:
    """Split a rational function of ``var`` into numerator and denominator polys.

    Raises ``ValueError`` if ``expr`` is not rational in ``var`` or is zero over
    zero.
    """
    var = as_symbol(var, "variable")
    expr = as_expr(expr, name)
    if not expr.is_rational_function(var):
        raise InvalidArgumentError(f"{name} = {expr} is not a rational function of {var}")
    num, den = sp.fraction(sp.cancel(sp.together(expr)))
    if den == 0:
        raise InvalidArgumentError(f"{name} = {expr} has a zero denominator")
    return sp.Poly(num, var), sp.Poly(den, var)


def exact(value, name: str) -> sp.Expr:
    """Sympify ``value`` and turn every float into the rational it prints as.

    ``0.1`` becomes ``1/10`` (not the binary fraction 3602879701896397/2**55),
    so that exact methods work on what the user wrote.
    """
    expr = as_expr(value, name)
    floats = expr.atoms(sp.Float)
    if floats:
        expr = expr.xreplace({f: sp.Rational(repr(float(f))) for f in floats})
    return expr


class SymbolRestore:
    """Substitutions between user symbols and real stand-ins (see real_symbols)."""

    def __init__(self, mapping: dict):
        self.mapping = mapping  # stand-in -> original
        self.inverse = {v: k for k, v in mapping.items()}


def real_symbols(exprs, exclude=frozenset()):
    """Replace symbols not known to be real by real stand-ins.

    Control parameters are real; real-form results (cos/sin pairs) need SymPy
    to know that.  Returns the substituted expressions and a
    :class:`SymbolRestore` to put the user's symbols back.
    """
    exprs = [sp.sympify(e) for e in exprs]
    free = set().union(*(e.free_symbols for e in exprs)) - set(exclude)
    mapping = {}
    for sym in sorted(free, key=str):
        if sym.is_real is not True:
            mapping[sp.Dummy(sym.name, real=True)] = sym
    restore = SymbolRestore(mapping)
    return [e.xreplace(restore.inverse) for e in exprs], restore


def check_polynomial(
    expr, var: sp.Symbol, name: str = "poly", *, min_degree: int = 1, expanded: bool = False
) -> int:
    """Validate ``expr`` as a polynomial in ``var`` as :func:`as_polynomial` does; its degree.

    No ``Poly`` is built: for coefficients full of ``exp`` atoms that costs
    seconds (the degree is read off the expanded terms instead).
    """
    var = as_symbol(var, "variable")
    if isinstance(expr, sp.Poly):
        expr = expr.as_expr()
    expr = as_expr(expr, name)
    if var not in expr.free_symbols:
        raise InvalidArgumentError(_wrong_variable_message(expr, var, f"{name} = {expr}"))
    if not expanded:
        expr = sp.expand(expr)
    if not expr.is_polynomial(var):
        raise InvalidArgumentError(f"{name} = {expr} is not a polynomial in {var}")
    degree = max(int(term.as_powers_dict().get(var, 0)) for term in sp.Add.make_args(expr))
    if degree < min_degree:
        raise InvalidArgumentError(
            f"{name} = {expr} has degree {degree} in {var}; need >= {min_degree}"
        )
    return degree
