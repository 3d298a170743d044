"""A rational function with its denominator kept as irreducible factors.

Closed forms are built factor by factor, so the denominator is never
expanded: ``(z^2 - 2 E C z + E^2)^4 (z - 1)`` stays a quadratic to the
fourth power instead of becoming a degree-9 polynomial whose roots would
have to be found again.  Common factors of numerator and denominator are
cancelled factor by factor (exact division), so ``N/D`` is in lowest terms.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ._checks import basic

__all__ = ["Fraction", "split_cancelling", "split_fraction"]


@dataclass(frozen=True)
class Fraction:
    """``numerator / (lead * prod factor**multiplicity)``, factors monic in ``var``."""

    numerator: sp.Poly
    lead: sp.Expr
    factors: tuple  # ((Poly, int), ...)
    var: sp.Symbol

    @property
    def degree(self) -> int:
        return sum(f.degree() * m for f, m in self.factors)

    def denominator_expr(self) -> sp.Expr:
        """The denominator as a product (never expanded)."""
        return self.lead * sp.Mul(*(f.as_expr() ** m for f, m in self.factors))

    def as_expr(self) -> sp.Expr:
        return self.numerator.as_expr() / self.denominator_expr()

    def domain_symbols(self) -> set:
        syms = set(self.numerator.free_symbols) | set(getattr(self.lead, "free_symbols", ()))
        for f, _ in self.factors:
            syms |= f.free_symbols
        return syms - {self.var}

    def field(self):
        """A coefficient field holding the numerator's, the lead's and every factor's coefficients."""
        return _common_field(
            [self.numerator, sp.Poly(self.lead, self.var)] + [f for f, _ in self.factors]
        )

    def subs(self, mapping: dict) -> Fraction:
        """Substitute values for parameters and split afresh (factors may change)."""
        num = self.numerator.as_expr().subs(mapping)
        den = sp.Mul(*(f.as_expr().subs(mapping) ** m for f, m in self.factors))
        return split_fraction(num, den * basic(self.lead).subs(mapping), self.var)

    def times(self, expr) -> Fraction:
        """This fraction times a rational function ``expr`` of ``var`` (factors kept)."""
        num, den = sp.fraction(sp.together(expr))
        return split_fraction(
            self.numerator.as_expr() * num, self.denominator_expr() * den, self.var
        )


def _factor_list(expr, var):
    """``sp.factor_list``, factor by factor of a product when sympy cannot sort its result.

    sympy 1.14 sorts the factors by their coefficients and fails with a
    TypeError when two factors (as ``z - E1`` and ``z - E2``) differ only in
    coefficients that are polynomial-ring elements.
    """
    try:
        return sp.factor_list(expr, var)
    except TypeError:
        pass
    coeff, factors = sp.Integer(1), []
    for arg in sp.Mul.make_args(basic(expr)):
        base, power = arg.as_base_exp()
        if not (power.is_Integer and power > 0) or not base.has(var):
            coeff *= arg
            continue
        try:
            c, fs = sp.factor_list(base, var)
        except TypeError:  # several factors of one piece: square-free parts
            c, fs = sp.sqf_list(base, var)
        coeff *= c**power
        factors += [(f, m * int(power)) for f, m in fs]
    return coeff, factors


def _monic_factors(expr, var):
    """(constant, [(monic irreducible Poly, multiplicity)]) of a product, factor by factor."""
    coeff, factors = _factor_list(expr, var)
    out: dict = {}
    for f, m in factors:
        poly = sp.Poly(f, var)
        if poly.degree() == 0:
            coeff *= f**m
            continue
        lc = poly.LC()
        coeff *= lc**m
        monic = sp.Poly(sp.cancel(poly.as_expr() / lc), var)
        key = monic.as_expr()
        out[key] = (monic, out.get(key, (None, 0))[1] + m)
    return coeff, list(out.values())


def split_fraction(numerator, denominator, var) -> Fraction:
    """Split ``numerator / denominator`` into a :class:`Fraction` (see :func:`split_cancelling`).

    >>> import sympy as sp
    >>> z = sp.Symbol('z')
    >>> F = split_fraction(z - 1, (z - 1)**2 * (z**2 + 1)**3, z)
    >>> F.numerator.as_expr(), F.lead, [(f.as_expr(), m) for f, m in F.factors]
    (1, 1, [(z - 1, 1), (z**2 + 1, 3)])
    """
    return split_cancelling(numerator, denominator, var)[0]


def split_cancelling(numerator, denominator, var) -> tuple[Fraction, list]:
    """``(Fraction, cancelled)``: the fraction in lowest terms and the factors cancelled.

    The denominator is factored piece by piece (a power stays a power);
    each denominator factor is divided out of the numerator as often as it
    divides exactly.  ``cancelled`` lists ``(monic factor, multiplicity)``
    of the common factors removed (the modes hidden from input-output).

    >>> import sympy as sp
    >>> z = sp.Symbol('z')
    >>> F, gone = split_cancelling((z - 2) * (z - 1), (z - 1)**2 * (z - 2), z)
    >>> [(f.as_expr(), m) for f, m in F.factors], [(f.as_expr(), m) for f, m in gone]
    ([(z - 1, 1)], [(z - 2, 1), (z - 1, 1)])
    """
    lead, factors = _monic_factors(denominator, var)
    num = sp.Poly(sp.expand(numerator), var)
    if num.is_zero:
        return Fraction(num, sp.Integer(1), (), var), []
    field = _common_field([num] + [f for f, _ in factors])
    num = num.set_domain(field)
    kept, cancelled = [], []
    for f, m in factors:
        f_field = f.set_domain(field)
        removed = 0
        while m:
            q, r = num.div(f_field)
            if not r.is_zero:
                break
            num, m, removed = q, m - 1, removed + 1
        if m:
            kept.append((f, m))
        if removed:
            cancelled.append((f, removed))
    lead = sp.cancel(lead)
    num_expr = sp.expand(num.as_expr())
    # keep the numerator's coefficients free of the lead's denominators
    return Fraction(sp.Poly(num_expr, var), lead, tuple(kept), var), cancelled


def _common_field(polys):
    dom = polys[0].domain
    for p in polys[1:]:
        dom = dom.unify(p.domain)
    return dom if dom.is_Field else dom.get_field()


def has_complex_coefficients(fraction) -> bool:
    """True if a coefficient is not real (holds I, or a constant that is not real)."""
    polys = [fraction.numerator] + [f for f, _ in fraction.factors]
    return any(p.domain.is_ZZ_I or p.domain.is_QQ_I or p.has(sp.I) for p in polys) or bool(
        basic(fraction.lead).has(sp.I)
    )
