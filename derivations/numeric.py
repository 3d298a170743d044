"""Numbers from exact closed forms, at any precision.

A closed form from :func:`~derivations.inverse_z` or
:func:`~derivations.step_response` may hold ``RootSum`` terms -- sums over
the roots of a polynomial that the library never solved.
:func:`evaluate_sequence` evaluates such a sequence at given samples: the
roots of each ``RootSum``'s polynomial are computed once with mpmath's
``polyroots`` at the requested precision plus guard digits (and their
accuracy is checked), every term is evaluated in mpmath, and the result is
rounded to ``dps`` significant digits.  It shares no code with the
derivation, so it is also an independent check of it.

Reference: mpmath's ``polyroots`` (Durand--Kerner iteration with error
estimate), F. Johansson et al., *mpmath: a Python library for
arbitrary-precision floating-point arithmetic*.
"""

from __future__ import annotations

import mpmath
import sympy as sp

from . import _checks
from .errors import InvalidArgumentError, InvalidTypeError

__all__ = ["evaluate_sequence"]

_GUARD = 20  # extra decimal digits for the roots and the summation


def _roots(poly: sp.Poly, dps: int) -> list:
    coeffs = [
        mpmath.mpmathify(complex(0) if c == 0 else sp.N(c, dps + _GUARD)) for c in poly.all_coeffs()
    ]
    roots, error = mpmath.polyroots(coeffs, maxsteps=400, extraprec=4 * (dps + _GUARD), error=True)
    if error > mpmath.mpf(10) ** (-(dps + _GUARD // 2)):
        raise ArithmeticError(
            f"the roots of {poly.as_expr()} could not be found to {dps} digits "
            f"(error estimate {mpmath.nstr(error, 3)}); are they repeated?"
        )
    return roots


def evaluate_sequence(f, k, samples, dps: int = 30, subs: dict | None = None) -> list:
    """Values of the sequence ``f(k)`` at ``samples``, to ``dps`` significant digits.

    Parameters
    ----------
    f : Expr
        A closed form in ``k`` (``RootSum``, ``Piecewise``, ``KroneckerDelta``
        terms allowed).
    k : Symbol
        The sample index.
    samples : iterable of int
    dps : int
        Significant decimal digits of the result (1 to 10000).
    subs : dict, optional
        Values for the other symbols (parameters), keyed by the symbols
        themselves; after substitution ``f`` must depend on ``k`` only.
        Strings are refused, never evaluated (as keys and as values).

    Returns
    -------
    list of sympy.Float (or complex ``Float`` sums for complex sequences)

    See Also
    --------
    inverse_z : A closed-form sequence to evaluate.
    step_response : A closed-form step response to evaluate.
    step_metrics : The metrics of the numbers.

    Examples
    --------
    >>> import sympy as sp
    >>> from derivations import step_response
    >>> z = sp.Symbol('z'); k = sp.Symbol('k', integer=True, nonnegative=True)
    >>> g, T = sp.symbols('g T', positive=True)
    >>> y = step_response(g*T / (z**3 - z**2 + g*T), z, k)   # a RootSum: cubic loop
    >>> [str(v) for v in evaluate_sequence(y, k, range(3, 7), dps=12, subs={g: 1, T: sp.Rational(1, 10)})]
    ['0.100000000000', '0.200000000000', '0.300000000000', '0.390000000000']
    """
    k = _checks.as_symbol(k, "k")
    dps = _checks.check_dps(dps)
    f = _checks.as_expr(f, "f")  # never a string: sympify would run it as code
    subs = _checks.substitutions(subs)
    samples = _sample_indices(samples)
    if subs:
        f = f.xreplace(subs)
        f = _collapse(f)
    placeholders = {}
    for node in f.atoms(sp.RootSum):
        placeholders[node] = sp.Dummy("R")
    outer = f.xreplace(placeholders)
    others = outer.free_symbols - {k} - set(placeholders.values())
    for node in placeholders:
        others |= (node.poly.free_symbols - {node.poly.gen}) | (
            node.fun.expr.free_symbols - {k, node.fun.variables[0]}
        )
    if others:
        raise InvalidArgumentError(
            f"f depends on {', '.join(sorted(map(str, others)))} besides {k}; give their values in subs"
            + _checks.namesake_hint(others, subs)
        )
    sums = []  # lambdify only now: every symbol left is an argument (no name printed as code)
    for node, sym in placeholders.items():
        var = node.fun.variables[0]
        body = sp.lambdify((var, k), node.fun.expr, modules="mpmath")
        sums.append((sym, node.poly, body))
    out = []
    with mpmath.workdps(dps + _GUARD):
        roots = {sym: _roots(poly, dps) for sym, poly, _ in sums}
        for n in samples:
            values, scale = {}, mpmath.mpf(1)
            for sym, _, body in sums:
                terms = [body(r, n) for r in roots[sym]]
                values[sym] = sum(terms)
                scale = max(scale, max((abs(t) for t in terms), default=0))
            expr = outer.subs(k, n)
            number = sp.N(expr.xreplace({s: _to_sympy(v) for s, v in values.items()}), dps + _GUARD)
            re, im = number.as_real_imag()
            tiny = sp.Float(10) ** (-dps - _GUARD // 2) * sp.Float(scale)
            if abs(im) <= tiny:
                number = re  # a real sequence: the roots' imaginary parts cancel
            if abs(number) <= tiny:
                number = sp.Float(0)  # zero to this precision (the terms cancel)
            out.append(sp.N(number, dps))
    return out


def _sample_indices(samples) -> list[int]:
    """The sample indices: integers, at most MAX_SAMPLES of them (never strings)."""
    if isinstance(samples, (str, bytes)) or not hasattr(samples, "__iter__"):
        raise InvalidTypeError(
            f"samples must be an iterable of integers (e.g. range(10)), got {type(samples).__name__}"
        )
    out: list[int] = []
    for i, n in enumerate(samples):
        if len(out) >= _checks.MAX_SAMPLES:
            raise InvalidArgumentError(f"samples holds more than {_checks.MAX_SAMPLES} indices")
        out.append(_checks.check_count(n, f"samples[{i}]", maximum=10**18))
    return out


def _collapse(f):
    """Resolve a Piecewise whose conditions became numeric."""
    if isinstance(f, sp.Piecewise):
        for expr, cond in f.args:
            decided = sp.simplify(cond) if not isinstance(cond, bool) else cond
            if decided == sp.true:
                return _collapse(expr)
            if decided != sp.false:
                value = _decide(cond)
                if value:
                    return _collapse(expr)
        raise InvalidArgumentError("no branch of the Piecewise holds for these values")
    return f


def _decide(cond) -> bool:
    from ._constants import certified_sign  # noqa: PLC0415

    if isinstance(cond, sp.Eq):
        return certified_sign(cond.lhs - cond.rhs) == 0
    if isinstance(cond, (sp.StrictLessThan, sp.LessThan)):
        return certified_sign(cond.rhs - cond.lhs) == 1
    if isinstance(cond, (sp.StrictGreaterThan, sp.GreaterThan)):
        return certified_sign(cond.lhs - cond.rhs) == 1
    if isinstance(cond, sp.And):
        return all(_decide(c) for c in cond.args)
    raise InvalidArgumentError(f"cannot decide the condition {cond}")


def _to_sympy(value):
    if isinstance(value, mpmath.mpc):
        return sp.Float(value.real, mpmath.mp.dps) + sp.I * sp.Float(value.imag, mpmath.mp.dps)
    return sp.Float(value, mpmath.mp.dps)
