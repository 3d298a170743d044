"""Local (Laurent) coefficients of a rational function at its poles.

For ``R(x) = N(x) / (lead * prod (x - p_i)^{m_i})`` the coefficient of
``1/(x - p)^j`` in the partial-fraction expansion is the Taylor coefficient
``g_{m-j}`` of ``g(x) = (x - p)^m R(x)`` at ``p`` (Ogata, *Discrete-Time
Control Systems*, 2nd ed., §2-5, the residue method).  Both the ZOH
discretisation and the inverse z-transform use it, with each pole value
replaced by a placeholder symbol so that the algebra stays rational; the
caller substitutes the real values at the end.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

from ._poles import Pole

__all__ = [
    "Root",
    "placeholder_roots",
    "taylor_coefficients",
    "algebraic_taylor_coefficients",
    "real_part",
    "imag_part",
    "evaluate_reduced",
    "pole_coefficients",
    "tidy",
]


@dataclass(frozen=True)
class Root:
    """One root as the algebra sees it: a placeholder value and its order.

    ``pole_index`` points back to the :class:`Pole` it comes from; a pair
    contributes two roots, ``conjugate=False`` for ``U + iV`` and ``True`` for
    ``U - iV``.
    """

    value: sp.Expr
    order: int
    pole_index: int
    conjugate: bool = False


def placeholder_roots(poles: Sequence[Pole]):
    """Replace every pole by real placeholder symbols.

    Returns ``(roots, values)``: the list of :class:`Root` (pairs give two)
    and the substitution ``{placeholder: true value}`` to apply at the end.
    A real pole ``p`` becomes ``R_i``; a pair ``u ± iv`` becomes
    ``U_i ± i V_i``.
    """
    roots: list[Root] = []
    values: dict[sp.Symbol, sp.Expr] = {}
    for i, pole in enumerate(poles):
        if pole.pair:
            u, v = sp.Dummy(f"U{i}", real=True), sp.Dummy(f"V{i}", positive=True)
            values[u], values[v] = pole.re, pole.im
            roots.append(Root(u + sp.I * v, pole.order, i))
            roots.append(Root(u - sp.I * v, pole.order, i, conjugate=True))
        elif pole.value.is_zero:
            roots.append(Root(sp.Integer(0), pole.order, i))
        else:
            r = sp.Dummy(f"R{i}", real=True, nonzero=True)
            values[r] = pole.value
            roots.append(Root(r, pole.order, i))
    return roots, values


def _taylor(g: sp.Expr, var: sp.Symbol, point: sp.Expr, order: int) -> list[sp.Expr]:
    """``g^(j)(point) / j!`` for j < order (uncancelled)."""
    coefficients = []
    for j in range(order):
        coefficients.append(g.subs(var, point) / sp.factorial(j))
        if j + 1 < order:
            g = sp.diff(g, var)
    return coefficients


def taylor_coefficients(
    numerator: sp.Expr, lead: sp.Expr, roots: Sequence[Root], index: int, var: sp.Symbol
) -> list[sp.Expr]:
    """Taylor coefficients ``g_0 .. g_{m-1}`` of ``(var - p)^m R(var)`` at ``p``.

    ``R = numerator / (lead * prod (var - root)^order)`` and ``p`` is
    ``roots[index]``.

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol('x')
    >>> roots = [Root(sp.Integer(0), 2, 0), Root(sp.Integer(1), 1, 1)]
    >>> taylor_coefficients(sp.Integer(1), sp.Integer(1), roots, 0, x)  # 1/(x^2 (x-1))
    [-1, -1]
    """
    p, m = roots[index].value, roots[index].order
    rest = lead
    for j, r in enumerate(roots):
        if j != index:
            rest *= (var - r.value) ** r.order
    return [sp.cancel(c) for c in _taylor(numerator / rest, var, p, m)]


def real_part(expr: sp.Expr) -> sp.Expr:
    """Real part of a rational expression in real placeholders and ``I``."""
    return sp.cancel((expr + expr.subs(sp.I, -sp.I)) / 2)


def imag_part(expr: sp.Expr) -> sp.Expr:
    """Imaginary part of a rational expression in real placeholders and ``I``."""
    return sp.cancel((expr - expr.subs(sp.I, -sp.I)) / (2 * sp.I))


def algebraic_taylor_coefficients(
    numerator: sp.Expr, denominator: sp.Poly, pole: Pole, var: sp.Symbol
) -> list[sp.Poly]:
    """Taylor coefficients of ``(var - p)^m N/D`` at a root ``p`` of a rational factor.

    The algebra is done in Q[P]/(f(P)), where f is the pole's irreducible
    factor, so each coefficient comes back as a polynomial in P of degree
    below deg f -- small and exact whatever radicals or ``CRootOf`` the root
    itself needs.  Evaluate it with :func:`evaluate_reduced`.
    """
    f, m = pole.factor, pole.order
    P = sp.Dummy("P")
    fz = f.as_expr()
    rest = sp.quo(denominator.as_expr(), fz**m, var)
    local = sp.quo(fz, var - P, var)  # f(z)/(z - P), exact because f(P) = 0
    modulus = sp.Poly(f.as_expr().subs(var, P), P)
    coefficients = []
    for c in _taylor(numerator / (rest * local**m), var, P, m):
        num, den = sp.fraction(sp.cancel(c))
        inverse = sp.invert(sp.Poly(den, P), modulus)
        coefficients.append((sp.Poly(num, P) * inverse).rem(modulus))
    return coefficients


def evaluate_reduced(reduced: sp.Poly, pole: Pole) -> tuple[sp.Expr, sp.Expr]:
    """Real and imaginary parts of ``reduced(p)`` for the pole's value ``p``."""
    if not pole.pair:
        return sp.Add(*(c * pole.value**i for (i,), c in reduced.terms())), sp.Integer(0)
    re_sum, im_sum = [], []
    for (i,), c in reduced.terms():
        for l in range(i + 1):  # binomial expansion of (re + i im)^i
            term = c * sp.binomial(i, l) * pole.re ** (i - l) * pole.im**l
            if l % 2 == 0:
                re_sum.append(term * (-1) ** (l // 2))
            else:
                im_sum.append(term * (-1) ** (l // 2))
    return sp.Add(*re_sum), sp.Add(*im_sum)


def tidy(expr: sp.Expr) -> sp.Expr:
    """Cheap, exact tidying of a coefficient (no numeric approximation)."""
    expr = sp.cancel(expr)
    if expr.has(sp.CRootOf):
        return expr
    if expr.has(sp.Pow):
        expr = sp.radsimp(expr)
    return sp.factor(expr) if expr.free_symbols else expr


def pole_coefficients(
    numerator,
    denominator: sp.Poly,
    lead,
    poles,
    roots,
    values,
    index: int,
    var: sp.Symbol,
    tidy=tidy,
):
    """Taylor coefficients ``g_0..g_{m-1}`` at ``roots[index]`` as (real, imaginary) parts.

    ``g(var) = (var - p)^m numerator/denominator``; for a real pole the
    imaginary parts are 0.  Uses the reduced algebra of
    :func:`algebraic_taylor_coefficients` for roots of rational factors and
    the placeholder algebra of :func:`taylor_coefficients` otherwise.
    """
    pole = poles[roots[index].pole_index]
    if pole.factor is not None:  # algebraic root: work modulo its minimal polynomial
        reduced = algebraic_taylor_coefficients(numerator, denominator, pole, var)
        return [evaluate_reduced(c, pole) for c in reduced]
    if not pole.pair and pole.value.is_rational_function():
        # a rational root: divide it out exactly, no placeholders or radicals
        rest = sp.quo(denominator.as_expr(), (var - pole.value) ** pole.order, var)
        return [
            (tidy(c), sp.Integer(0)) for c in _taylor(numerator / rest, var, pole.value, pole.order)
        ]
    parts = []
    for a in taylor_coefficients(numerator, lead, roots, index, var):
        if pole.pair:
            parts.append((tidy(real_part(a).subs(values)), tidy(imag_part(a).subs(values))))
        else:
            parts.append((tidy(a.subs(values)), sp.Integer(0)))
    return parts
