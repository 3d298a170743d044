"""Results that stay valid across every pole structure of a symbolic system.

A closed form built from the poles of a denominator (partial fractions, ZOH,
inverse z) is valid only while the pole structure stays the same.  When the
coefficients hold symbols the structure changes on special sets:

* a quadratic factor's discriminant vanishes (two poles merge: the report's
  critically damped loop, gT = 1/4);
* two factors share a root (their resultant vanishes), e.g. a pole meeting the
  pole at zero;
* a factor's leading coefficient vanishes (its degree drops).

:func:`by_pole_structure` finds those sets, solves each for one symbol,
recomputes the result there, and returns a ``Piecewise`` whose generic branches
come from :func:`derivations._poles.pole_structures`.  Conditions that the
symbols' assumptions already rule out (``g*T = 0`` with positive g, T) are
dropped, so no branch is ever ``nan`` or ``zoo``.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence

import sympy as sp

from ._poles import Pole, pole_structures

__all__ = ["by_pole_structure"]

Compute = Callable[[Sequence[sp.Expr], sp.Expr, list[Pole]], sp.Expr]


def _critical_polynomials(poly: sp.Poly, var: sp.Symbol) -> list[sp.Expr]:
    """Polynomials in the parameters whose zeros change the pole structure."""
    _, factors = sp.factor_list(poly.as_expr(), var)
    factors = [sp.Poly(f, var) for f, _ in factors if sp.Poly(f, var).degree() > 0]
    critical: list[sp.Expr] = []
    for f in factors:
        if not (f.free_symbols - {var}):
            continue
        critical.append(f.LC())
        if f.degree() == 2:
            critical.append(f.discriminant())
    for f, h in itertools.combinations(factors, 2):
        if (f.free_symbols | h.free_symbols) - {var}:
            critical.append(sp.resultant(f.as_expr(), h.as_expr(), var))
    irreducible: list[sp.Expr] = []
    for c in critical:
        c = sp.sympify(c)
        if not c.free_symbols:
            continue
        for piece, _ in sp.factor_list(c)[1]:
            if piece.free_symbols and piece.is_zero is not False and piece not in irreducible:
                irreducible.append(piece)
    return irreducible


def _solve_for_one_symbol(equation: sp.Expr, prefer: Sequence[sp.Symbol]):
    """Solutions ``(symbol, value)`` of ``equation = 0`` for the first solvable symbol.

    Returns ``[]`` if the assumptions on the symbols exclude every solution.
    """
    free = equation.free_symbols
    order = [s for s in prefer if s in free] + sorted(free - set(prefer), key=str)
    for sym in order:
        if not equation.is_polynomial(sym) or sp.degree(equation, sym) < 1:
            continue
        try:
            solutions = sp.solve(equation, sym)
        except NotImplementedError:
            continue
        return [(sym, v) for v in solutions if sym not in v.free_symbols]
    raise ValueError(f"cannot solve the pole-structure condition {equation} = 0")


def by_pole_structure(
    compute: Compute,
    args: Sequence[sp.Expr],
    denominator: Callable[[Sequence[sp.Expr]], sp.Poly],
    var: sp.Symbol,
    prefer: Sequence[sp.Symbol] = (),
) -> sp.Expr:
    """Evaluate ``compute`` on every pole structure and join them in a Piecewise.

    Parameters
    ----------
    compute : callable
        ``compute(args, lead, poles)`` returns the closed form for a fixed
        pole structure (``lead`` is the leading coefficient of the
        denominator, ``poles`` a list of :class:`~derivations._poles.Pole`).
    args : sequence of Expr
        The expressions the result is computed from; special cases substitute
        into them and recompute.
    denominator : callable
        ``denominator(args)`` gives the polynomial (in ``var``) whose roots are
        the poles.
    var : Symbol
        The polynomial variable (``s`` or ``z``).
    prefer : sequence of Symbol
        Symbols to solve special-case conditions for, in order of preference.

    Returns
    -------
    Expr
        A plain expression when the structure cannot change, else a
        ``Piecewise`` covering every case; equality cases come first.

    Examples
    --------
    >>> import sympy as sp
    >>> z, a = sp.Symbol('z'), sp.Symbol('a', positive=True)
    >>> count = lambda args, lead, poles: sp.Integer(len(poles))
    >>> by_pole_structure(count, [(z - 1)*(z - a)], lambda args: sp.Poly(args[0], z), z)
    Piecewise((1, Eq(a, 1)), (2, True))
    """
    poly = denominator(args)
    branches: list[tuple[sp.Expr, sp.Basic]] = []
    for equation in _critical_polynomials(poly, var):
        for sym, value in _solve_for_one_symbol(equation, prefer):
            special = [sp.sympify(a).subs(sym, value) for a in args]
            branches.append(
                (by_pole_structure(compute, special, denominator, var, prefer), sp.Eq(sym, value))
            )
    for condition, lead, poles in pole_structures(poly, var):
        branches.append((compute(args, lead, poles), condition))
    if len(branches) == 1:
        return branches[0][0]
    branches[-1] = (branches[-1][0], sp.true)
    return sp.Piecewise(*branches)
