"""Results that stay valid across every pole structure of a symbolic system.

A closed form built from the roots of a denominator is valid only while
its root structure stays the same.  When the coefficients hold parameters,
the structure changes on special sets:

* a factor's discriminant vanishes (two roots merge: the report's critically
  damped loop, gT = 1/4; any degree);
* two factors share a root (their resultant vanishes), e.g. a pole meeting
  the pole at z = 1 of the step;
* a coefficient of a monic factor has a pole (its leading coefficient
  vanished: the degree drops).

:func:`by_pole_structure` finds those sets, solves each for one parameter,
recomputes the result there, and returns a ``Piecewise`` whose generic
branches come from :func:`derivations._poles.root_structures`.  Conditions
that cannot hold -- ruled out by the parameters' assumptions (``g*T = 0``
with positive g, T) or, for constants such as ``exp(-1/2)``, by a certified
numeric sign -- are dropped, so no branch is ever ``nan`` or ``zoo``.
Generators of constants (:mod:`derivations._constants`) are never solved
for: they are numbers, not parameters.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence

import sympy as sp

from ._checks import basic, shorten
from ._fraction import split_fraction
from ._poles import root_structures
from ._root_separation import certified_simple_roots
from .errors import InvalidArgumentError, NotExactError

__all__ = ["by_pole_structure"]

#: Polynomial degree in a parameter up to which special cases are solved.
_MAX_SOLVE_DEGREE = 2


def _simple_constant_factors(factors, var, consts) -> list:
    """The factors with only constant coefficients, if their product provably has simple roots.

    Their discriminants and mutual resultants then need not be formed: a
    quintic's discriminant over two exponentials takes half a minute to
    expand, only to be shown nonzero.
    """
    constant = [f for f in factors if not (f.free_symbols - {var} - consts.symbols)]
    if not any(f.free_symbols - {var} for f in constant):
        return []
    product = sp.Poly(1, var, domain=constant[0].domain)
    for f in constant:
        product = product * f
    coefficients = [consts.restore(c) for c in product.all_coeffs()]
    return constant if certified_simple_roots(coefficients) else []


def _critical_polynomials(fraction, consts) -> list[sp.Expr]:
    """Expressions in the parameters whose zeros change the root structure."""
    var = fraction.var
    factors = [f for f, _ in fraction.factors]
    critical: list[sp.Expr] = []
    proved = _simple_constant_factors(factors, var, consts)
    for f in factors:
        if not (f.free_symbols - {var}):
            continue
        if f in proved:
            continue
        for c in f.all_coeffs():
            critical.append(sp.fraction(sp.together(c))[1])
        if f.degree() >= 2:
            critical.append(f.discriminant())
    for f, h in itertools.combinations(factors, 2):
        if f in proved and h in proved:
            continue
        if (f.free_symbols | h.free_symbols) - {var}:
            critical.append(sp.resultant(f.as_expr(), h.as_expr(), var))
    pieces: list[sp.Expr] = []
    for c in critical:
        for piece in _pieces(c):
            if piece not in pieces:
                pieces.append(piece)
    return pieces


def _pieces(expr) -> list[sp.Expr]:
    """The irreducible factors holding symbols of the numerator of ``expr``."""
    c = sp.fraction(sp.together(basic(expr)))[0]
    if not c.free_symbols:
        return []
    return [piece for piece, _ in sp.factor_list(c)[1] if piece.free_symbols]


def _substitute(fraction, equation: sp.Expr, sym: sp.Symbol, value: sp.Expr):
    """``fraction`` at ``sym = value``, a root of ``equation``.

    A quadratic factor whose discriminant has ``equation`` as a factor has a
    double root there; it is written as the square ``(z + b/2)^2`` so that
    the double root is exact by construction (with radicals in ``value`` --
    the critical gain of ``K/(s(s+1))`` -- the substituted coefficients do not
    show it, and no zero test on them is cheap or certain).
    """
    var = fraction.var
    mapping = {sym: value}
    num = fraction.numerator.as_expr().subs(mapping)
    den = basic(fraction.lead).subs(mapping)
    for f, m in fraction.factors:
        if f.degree() == 2 and sym in f.free_symbols and equation in _pieces(f.discriminant()):
            _, b, _ = f.all_coeffs()  # monic
            den *= (var + sp.radsimp(sp.together(b.subs(mapping))) / 2) ** (2 * m)
        else:
            den *= f.as_expr().subs(mapping) ** m
    return split_fraction(num, den, var)


def _solve(equation: sp.Expr, consts, prefer: Sequence[sp.Symbol]):
    """Solutions ``(symbol, value)`` of ``equation = 0``; [] if it cannot hold."""
    nonzero = consts.is_nonzero(equation)
    if nonzero:
        return []
    sign = 0 if nonzero is False else None
    params = equation.free_symbols - consts.symbols
    restored = consts.restore(equation)
    if sign == 0 or not params:
        if sign == 0:
            raise InvalidArgumentError(
                f"the root structure is degenerate: {shorten(restored)} vanishes at the true values of "
                "its constants; simplify the coefficients (e.g. sp.nsimplify) and try again"
            )
        raise NotExactError(
            f"cannot decide whether {shorten(restored)} is zero, which decides the pole structure; "
            "substitute numbers for its symbols"
        )
    # a parameter inside a constant (T in exp(-T)) is never solved for: the
    # generator standing for exp(-T) would not follow the substitution
    inside = set().union(*(basic(v).free_symbols for v in consts.values.values()))
    order = [s for s in prefer if s in params] + sorted(params - set(prefer), key=str)
    order = [s for s in order if s not in inside]
    for sym in order:
        if (
            not equation.is_polynomial(sym)
            or not 1 <= sp.degree(equation, sym) <= _MAX_SOLVE_DEGREE
        ):
            continue
        if sp.degree(equation, sym) == 2 and equation.free_symbols & consts.symbols:
            # the quadratic formula: sp.solve simplifies its radicals over the
            # generators, which costs a second for no gain
            a, b, c = sp.Poly(equation, sym).all_coeffs()
            root = sp.sqrt(sp.expand(b**2 - 4 * a * c))
            solutions = [(-b - root) / (2 * a), (-b + root) / (2 * a)]
        else:
            try:
                solutions = sp.solve(equation, sym)
            except NotImplementedError:
                continue
        if any(isinstance(v, sp.CRootOf) for v in solutions):
            continue
        return [(sym, v) for v in solutions if sym not in v.free_symbols]
    degrees = [
        str(sp.degree(equation, p)) if equation.is_polynomial(p) else "not polynomial"
        for p in sorted(params, key=str)
    ]
    raise NotExactError(
        f"the pole structure changes where {shorten(_shown(equation, consts))} = 0, which cannot "
        f"be solved in closed form for {', '.join(sorted(s.name for s in params))} (degree "
        f"{', '.join(degrees)}); substitute numbers for them (or evaluate the loop numerically "
        "with derivations.evaluate_sequence at given values)"
    )


def _shown(expr, consts) -> sp.Expr:
    """``expr`` for a message: constants restored, real stand-ins under their users' names."""
    expr = consts.restore(basic(expr))
    return expr.xreplace(
        {d: sp.Symbol(d.name) for d in expr.free_symbols if isinstance(d, sp.Dummy)}
    )


def _check_no_parametric_radical(value: sp.Expr, sym: sp.Symbol, consts) -> None:
    """Refuse a special case ``sym = value`` whose value is a radical of other parameters.

    At such a point (the gain of a double pole, ``K = K_c(T)``, with ``T``
    symbolic) the remaining structure questions are equations in radicals of
    the other parameters and of ``exp(-T)``: sympy's generic algebra on them
    runs for minutes and still cannot decide them.  Radicals of constants
    alone (``T`` a number) are fine.
    """
    radicals = [
        p
        for p in basic(value).atoms(sp.Pow)
        if not p.exp.is_Integer and (p.base.free_symbols - consts.symbols)
    ]
    if radicals:
        raise NotExactError(
            f"the pole structure changes at {sym.name} = {shorten(_shown(value, consts))}, a "
            f"radical of {', '.join(sorted(str(s.name) for s in value.free_symbols - consts.symbols))}; "
            f"the regimes there cannot be decided exactly while they are symbolic. Substitute "
            "numbers for the parameters other than the gain (each gives an exact Piecewise in "
            "the gain), or evaluate numerically with derivations.evaluate_sequence"
        )


def _radicals_as_generators(value: sp.Expr, consts) -> sp.Expr:
    """``value`` with each radical of constants (``sqrt((1 - e^-1)^3)``) a new generator.

    The special case's algebra then stays in the polynomial ring over the
    generators instead of sympy's slow ``EX`` domain; its signs are decided
    on the true values, as for every generator.
    """
    radicals = {
        p: consts._generator(consts.restore(p), "R")
        for p in basic(value).atoms(sp.Pow)
        if not p.exp.is_Integer and p.free_symbols
    }
    return value.xreplace(radicals) if radicals else value


def by_pole_structure(
    compute: Callable,
    fraction,
    consts,
    *,
    form: str = "auto",
    complex_coefficients: bool = False,
    prefer: Sequence[sp.Symbol] = (),
) -> sp.Expr:
    """Evaluate ``compute`` on every pole structure and join them in a ``Piecewise``.

    Parameters
    ----------
    compute : callable
        ``compute(fraction, roots)`` returns the closed form for one
        structure (``roots``: a :class:`~derivations._poles.Roots` per factor).
    fraction : :class:`~derivations._fraction.Fraction`
    consts : :class:`~derivations._constants.Constants`
    form, complex_coefficients
        Passed to :func:`~derivations._poles.root_structures`.
    prefer : sequence of Symbol
        Parameters to solve special-case conditions for, in order of preference.

    Returns
    -------
    Expr
        A plain expression when the structure cannot change, else a
        ``Piecewise`` covering every case, equality cases first.  Conditions
        are in the generators' symbols (the caller restores them).

    Examples
    --------
    >>> import sympy as sp
    >>> from derivations._fraction import split_fraction
    >>> from derivations._constants import Constants
    >>> z, a = sp.Symbol('z'), sp.Symbol('a', positive=True)
    >>> count = lambda fraction, roots: sp.Integer(len(fraction.factors))
    >>> by_pole_structure(count, split_fraction(1, (z - 1)*(z - a), z), Constants())
    Piecewise((1, Eq(a, 1)), (2, True))
    """
    branches: list[tuple[sp.Expr, sp.Basic]] = []
    for equation in _critical_polynomials(fraction, consts):
        for sym, value in _solve(equation, consts, prefer):
            _check_no_parametric_radical(value, sym, consts)
            value = _radicals_as_generators(value, consts)
            special = _substitute(fraction, equation, sym, value)
            result = by_pole_structure(
                compute,
                special,
                consts,
                form=form,
                complex_coefficients=complex_coefficients,
                prefer=prefer,
            )
            branches.append((result, sp.Eq(sym, value)))
    for condition, roots in root_structures(fraction, consts, form, complex_coefficients):
        branches.append((compute(fraction, roots), condition))
    if len(branches) == 1:
        return branches[0][0]
    branches[-1] = (branches[-1][0], sp.true)
    return sp.Piecewise(*branches)
