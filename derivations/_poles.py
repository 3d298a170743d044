"""How the roots of each denominator factor are written in a closed form.

Each monic factor ``q`` of a :class:`~derivations._fraction.Fraction` gets a
:class:`Roots`: explicit real roots, complex-conjugate pairs ``u ± i v``
(so that real inputs give real-form results), explicit complex roots (for
complex coefficients, no pairing), or *summed* -- the closed form is a sum
over the roots of ``q`` (``RootSum``), which needs no solving and holds for
any degree and any coefficients.

Which one (``form``):

* ``"radicals"`` -- explicit roots: linear and quadratic factors in
  radicals, numeric rational factors of any degree exactly (Cardano's
  trigonometric form for three real roots, ``CRootOf`` above); a factor of
  degree >= 3 with symbolic or transcendental coefficients has no such form
  and is refused;
* ``"roots"`` -- every factor of degree >= 2 summed over its roots;
* ``"auto"`` (the default) -- explicit where cheap (degree <= 2, numeric
  rational cubics), summed otherwise.

A quadratic whose discriminant's sign depends on parameters gives two
structures, one per sign (:func:`root_structures`); coinciding roots are
handled one level up (:mod:`derivations._regimes`).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import sympy as sp

from ._checks import shorten
from .errors import InvalidArgumentError, NotExactError

__all__ = ["Roots", "root_structures", "FORMS"]

FORMS = ("auto", "radicals", "roots")
_DIGITS = 50  # precision used only to classify numeric roots (real or not)
_EXPLICIT_MAX_DEGREE = 3  # "auto": numeric rational factors written explicitly up to here


@dataclass(frozen=True)
class Roots:
    """The roots of one factor, as the closed form writes them."""

    real: tuple = ()  # explicit real roots
    pairs: tuple = ()  # ((u, v), ...): the pair u ± i v, v > 0
    complex: tuple = ()  # explicit roots of a factor with complex coefficients
    summed: bool = False  # sum over the roots of the factor (RootSum)


def _real_cbrt(x: sp.Expr) -> sp.Expr:
    return -((-x) ** sp.Rational(1, 3)) if sp.N(x, _DIGITS) < 0 else x ** sp.Rational(1, 3)


def _cubic_roots(q: sp.Poly) -> Roots | None:
    """Real-form roots of a numeric rational cubic (Viete / Cardano)."""
    a, b, c, d = q.all_coeffs()
    shift = -b / (3 * a)
    p = sp.cancel((3 * a * c - b**2) / (3 * a**2))
    r = sp.cancel((2 * b**3 - 9 * a * b * c + 27 * a**2 * d) / (27 * a**3))
    disc = -(4 * p**3 + 27 * r**2)
    if disc == 0:
        return None
    if disc > 0:  # three distinct real roots, trigonometric form
        theta = sp.acos(sp.Rational(3, 2) * r / p * sp.sqrt(-3 / p)) / 3
        return Roots(
            real=tuple(
                sp.simplify(2 * sp.sqrt(-p / 3) * sp.cos(theta - 2 * sp.pi * j / 3)) + shift
                for j in range(3)
            )
        )
    root = sp.sqrt(r**2 / 4 + p**3 / 27)
    t0 = _real_cbrt(-r / 2 + root) + _real_cbrt(-r / 2 - root)
    return Roots(real=(t0 + shift,), pairs=((-t0 / 2 + shift, sp.sqrt(3 * t0**2 + 4 * p) / 2),))


def _numeric_roots(q: sp.Poly) -> Roots:
    """Exact roots of an irreducible numeric rational factor, conjugates paired."""
    if q.degree() == 3:
        roots = _cubic_roots(q)
        if roots is not None:
            return roots
    # CRootOf: SymPy orders real roots first, then complex roots by real
    # part, each pair with the negative imaginary part first
    all_roots = q.all_roots()
    real = tuple(r for r in all_roots if r.is_real)
    upper = [r for r in all_roots if not r.is_real][1::2]
    return Roots(real=real, pairs=tuple((sp.re(r), sp.im(r)) for r in upper))


def _quadratic(q: sp.Poly, sign: int) -> Roots:
    _, b, c = q.all_coeffs()
    u = -b / 2
    disc = sp.factor(b**2 - 4 * c)
    if sign > 0:
        w = sp.sqrt(disc) / 2
        return Roots(real=(u + w, u - w))
    return Roots(pairs=((u, sp.sqrt(sp.factor(-disc)) / 2),))


def quadratic_discriminant(q: sp.Poly) -> sp.Expr:
    _, b, c = q.all_coeffs()
    return sp.factor(b**2 - 4 * c)


def _is_numeric_rational(q: sp.Poly) -> bool:
    return q.domain.is_ZZ or q.domain.is_QQ


def root_structures(fraction, consts, form: str = "auto", complex_coefficients: bool = False):
    """Every root structure of the fraction's factors: ``[(condition, [Roots, ...]), ...]``.

    ``condition`` is ``sympy.true`` unless a quadratic's discriminant has a
    sign that depends on parameters; then one entry per sign.

    Examples
    --------
    >>> import sympy as sp
    >>> from derivations._fraction import split_fraction
    >>> from derivations._constants import Constants
    >>> z = sp.Symbol('z')
    >>> F = split_fraction(1, (z - 2) * (z**2 + 1), z)
    >>> [(c, [r.real or r.pairs for r in roots]) for c, roots in root_structures(F, Constants())]
    [(True, [(2,), ((0, 1),)])]
    """
    if form not in FORMS:
        raise InvalidArgumentError(
            f"form must be one of {', '.join(map(repr, FORMS))}, got {form!r}"
        )
    fixed: list = []
    undecided: list = []  # (position, quadratic, discriminant)
    for position, (q, _) in enumerate(fraction.factors):
        n = q.degree()
        if n == 1:
            root = -q.all_coeffs()[1]
            fixed.append(Roots(complex=(root,)) if complex_coefficients else Roots(real=(root,)))
            continue
        symbolic = not _is_numeric_rational(q)
        if form == "roots":
            fixed.append(Roots(summed=True))
        elif complex_coefficients:
            if n == 2 and form != "roots":
                fixed.append(Roots(complex=tuple(sp.roots(q, multiple=True))))
            elif form == "radicals":
                raise _no_radicals(q)
            else:
                fixed.append(Roots(summed=True))
        elif n == 2:
            disc = quadratic_discriminant(q)
            sign = consts.sign(disc)
            if sign == 0:
                raise InvalidArgumentError(
                    f"the factor {consts.restore(q.as_expr())} has a double root at the true "
                    "values of its constants although its coefficients do not show it; "
                    "simplify them (e.g. sp.nsimplify) and try again"
                )
            if sign is None:
                fixed.append(None)
                undecided.append((position, q, disc))
            else:
                fixed.append(_quadratic(q, sign))
        elif not symbolic and (n <= _EXPLICIT_MAX_DEGREE or form == "radicals"):
            fixed.append(_numeric_roots(q))
        elif form == "radicals":
            raise _no_radicals(q, consts)
        else:
            fixed.append(Roots(summed=True))
    structures = []
    for signs in itertools.product((1, -1), repeat=len(undecided)):
        roots = list(fixed)
        conditions = []
        for (position, q, disc), sign in zip(undecided, signs):
            roots[position] = _quadratic(q, sign)
            conditions.append(disc > 0 if sign > 0 else disc < 0)
        structures.append((sp.And(*conditions), roots))
    return structures


def _no_radicals(q: sp.Poly, consts=None) -> NotExactError:
    shown = consts.restore(q.as_expr()) if consts is not None else q.as_expr()
    return NotExactError(
        f"the factor {shorten(shown)} of degree {q.degree()} has symbolic, transcendental or "
        "complex coefficients: servo-z writes explicit roots only for factors of degree <= 2 "
        "and for numeric rational factors (Cardano's and Ferrari's radicals with such "
        "coefficients are unwieldy and ill-conditioned; from degree 5 on there are none). "
        "Use form='roots' (a sum over its roots, exact for any degree) or substitute "
        "rational numbers"
    )
