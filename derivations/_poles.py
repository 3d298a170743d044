"""Roots of a denominator with their multiplicities, split by pole structure.

Both the ZOH discretisation (poles in s) and the inverse z-transform (poles in
z) need every root of a denominator with its multiplicity, and need complex
roots grouped in conjugate pairs so that results have real coefficients.  When
the coefficients hold symbols, *which* roots are real depends on the symbols:
:func:`pole_structures` returns one case per sign of each quadratic factor's
discriminant, with the condition under which it holds.  (Coinciding roots --
discriminant zero, two factors sharing a root -- are handled one level up, in
:mod:`derivations._regimes`.)
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass

import sympy as sp

__all__ = ["Pole", "pole_structures"]

_DIGITS = 50  # precision used only to *classify* numeric roots (real or not)


@dataclass(frozen=True)
class Pole:
    """A root of multiplicity ``order``.

    For a complex-conjugate pair (``pair=True``) one entry stands for both
    roots ``re ± i·im``; ``value`` is ``re + i·im``.
    """

    value: sp.Expr
    order: int
    pair: bool = False
    re: sp.Expr | None = None
    im: sp.Expr | None = None
    #: the irreducible rational factor the root belongs to (numeric roots of
    #: degree >= 2 only): callers reduce algebra modulo it, keeping it small
    factor: sp.Poly | None = None


def _is_real_number(value: sp.Expr) -> bool:
    re, im = sp.N(value, _DIGITS).as_real_imag()
    return abs(im) <= max(abs(re), 1) * sp.Float(10) ** (10 - _DIGITS)


def _real_cbrt(x: sp.Expr) -> sp.Expr:
    """The real cube root of a real number."""
    return -((-x) ** sp.Rational(1, 3)) if sp.N(x, _DIGITS) < 0 else x ** sp.Rational(1, 3)


def _cubic_poles(factor: sp.Poly, order: int) -> list[Pole] | None:
    """Real-form roots of a numeric cubic (Viete / Cardano), or None if repeated.

    Three real roots: 2 sqrt(-p/3) cos(acos(3q/(2p) sqrt(-3/p))/3 - 2 pi j/3);
    one real root t0 (real cube roots) and the pair of t^2 + t0 t + t0^2 + p.
    """
    a, b, c, d = factor.all_coeffs()
    shift = -b / (3 * a)
    p = sp.cancel((3 * a * c - b**2) / (3 * a**2))
    q = sp.cancel((2 * b**3 - 9 * a * b * c + 27 * a**2 * d) / (27 * a**3))
    disc = sp.N(-(4 * p**3 + 27 * q**2), _DIGITS)
    if abs(disc) < sp.Float(10) ** (10 - _DIGITS):
        return None
    if disc > 0:  # three distinct real roots, trigonometric form
        theta = sp.acos(sp.Rational(3, 2) * q / p * sp.sqrt(-3 / p)) / 3
        return [
            Pole(
                sp.simplify(2 * sp.sqrt(-p / 3) * sp.cos(theta - 2 * sp.pi * j / 3)) + shift, order
            )
            for j in range(3)
        ]
    root = sp.sqrt(q**2 / 4 + p**3 / 27)
    t0 = _real_cbrt(-q / 2 + root) + _real_cbrt(-q / 2 - root)
    re, im = -t0 / 2, sp.sqrt(3 * t0**2 + 4 * p) / 2
    return [
        Pole(t0 + shift, order),
        Pole(re + shift + sp.I * im, order, pair=True, re=re + shift, im=im),
    ]


def _numeric_factor_poles(factor: sp.Poly, var: sp.Symbol, order: int) -> list[Pole]:
    """Exact roots of an irreducible numeric factor, conjugates paired."""
    if factor.degree() == 3:
        poles = _cubic_poles(factor, order)
        if poles is not None:
            return poles
    rational = factor.domain.is_ZZ or factor.domain.is_QQ
    if factor.degree() > 3 and rational:
        # CRootOf: exact for any degree.  SymPy orders real roots first, then
        # complex roots by real part, each pair with the negative imaginary
        # part first -- so no numeric evaluation is needed to pair them.
        roots = factor.all_roots()
        poles = [Pole(r, order) for r in roots if r.is_real]
        upper = [r for r in roots if not r.is_real][1::2]
        return poles + [Pole(r, order, pair=True, re=sp.re(r), im=sp.im(r)) for r in upper]
    roots = sp.roots(factor, var)  # {root: multiplicity}
    if sum(roots.values()) != factor.degree():
        raise ValueError(
            f"cannot find the roots of {factor.as_expr()} in closed form (degree {factor.degree()})"
        )
    poles: list[Pole] = []
    complex_roots = []
    for r, mult in roots.items():
        if _is_real_number(r):
            poles.append(Pole(sp.re(r) if r.has(sp.I) else r, order * mult))
        elif sp.N(sp.im(r), _DIGITS) > 0:
            complex_roots.append((r, mult))
    for r, mult in complex_roots:  # one entry per conjugate pair
        poles.append(Pole(r, order * mult, pair=True, re=sp.re(r), im=sp.im(r)))
    return poles


def _linear_pole(factor: sp.Poly, order: int) -> Pole:
    a, b = factor.all_coeffs()
    return Pole(sp.cancel(-b / a), order)


def _quadratic_poles(factor: sp.Poly, var: sp.Symbol, order: int, sign: int) -> list[Pole]:
    """Poles of a symbolic quadratic whose discriminant has the given sign."""
    a, b, c = factor.all_coeffs()
    disc = sp.factor(b**2 - 4 * a * c)
    if sign > 0:
        root = sp.sqrt(disc)
        return [
            Pole(sp.cancel(-b / (2 * a)) + root / (2 * a), order),
            Pole(sp.cancel(-b / (2 * a)) - root / (2 * a), order),
        ]
    re = sp.cancel(-b / (2 * a))
    im = sp.sqrt(sp.factor(-disc)) / (2 * sp.Abs(a))
    return [Pole(re + sp.I * im, order, pair=True, re=re, im=im)]


def discriminant_sign(factor: sp.Poly) -> int | None:
    """+1, 0, -1 if the discriminant's sign is known from assumptions, else None."""
    disc = sp.factor(factor.discriminant())
    if disc.is_zero:
        return 0
    if disc.is_positive:
        return 1
    if disc.is_negative:
        return -1
    return None


def pole_structures(poly: sp.Poly, var: sp.Symbol):
    """Every pole structure of ``poly``: a list of ``(condition, lead, poles)``.

    ``condition`` is ``sympy.true`` when the structure does not depend on the
    symbols; otherwise one entry per sign of each symbolic quadratic factor's
    discriminant (``> 0``: two real roots, ``< 0``: a complex pair).  The zero
    discriminant and other coincidences are excluded here and handled by the
    caller (:mod:`derivations._regimes`).

    Numeric factors of any degree are solved exactly (radicals up to degree 2,
    ``CRootOf`` above).  Symbolic factors above degree 2 raise ``ValueError``.

    Examples
    --------
    >>> import sympy as sp
    >>> s = sp.Symbol('s')
    >>> [(cond, [(p.value, p.order, p.pair) for p in poles])
    ...  for cond, lead, poles in pole_structures(sp.Poly(s**3 + 2*s**2 + 5*s, s), s)]
    [(True, [(0, 1, False), (-1 + 2*I, 1, True)])]
    """
    lead, factors = sp.factor_list(poly.as_expr(), var)
    fixed: list[Pole] = []
    undecided: list[tuple[sp.Poly, int]] = []
    for factor_expr, order in factors:
        factor = sp.Poly(factor_expr, var)
        if factor.degree() == 0:
            lead *= factor_expr**order
            continue
        lead *= factor.LC() ** order
        symbols = factor.free_symbols - {var}
        if not symbols:
            poles = _numeric_factor_poles(factor, var, order)
            if factor.degree() >= 2 and (factor.domain.is_ZZ or factor.domain.is_QQ):
                poles = [dataclasses.replace(p, factor=factor) for p in poles]
            fixed.extend(poles)
        elif factor.degree() == 1:
            fixed.append(_linear_pole(factor, order))
        elif factor.degree() == 2:
            sign = discriminant_sign(factor)
            if sign is None:
                undecided.append((factor, order))
            elif sign == 0:
                a, b, _ = factor.all_coeffs()
                fixed.append(Pole(sp.cancel(-b / (2 * a)), 2 * order))
            else:
                fixed.extend(_quadratic_poles(factor, var, order, sign))
        else:
            raise ValueError(
                f"the factor {factor_expr} has degree {factor.degree()} in {var} with "
                f"symbolic coefficients; closed forms are supported for symbolic "
                f"factors up to degree 2 -- substitute numbers for "
                f"{', '.join(sorted(map(str, symbols)))}"
            )
    structures = []
    for signs in itertools.product((1, -1), repeat=len(undecided)):
        poles = list(fixed)
        conditions = []
        for (factor, order), sign in zip(undecided, signs):
            poles.extend(_quadratic_poles(factor, var, order, sign))
            disc = sp.factor(factor.discriminant())
            conditions.append(disc > 0 if sign > 0 else disc < 0)
        structures.append((sp.And(*conditions), lead, poles))
    return structures
