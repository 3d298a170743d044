"""Transcendental and irrational constants as polynomial generators.

A plant with a time constant gives pulse transfer functions whose
coefficients hold ``exp(-T/tau)``, ``exp(-1/2)``, ``cos(1/10)`` or roots of
polynomials.  SymPy's generic algebra with such atoms (the ``EX`` domain)
is slow -- a cubic loop ran for minutes -- because every zero test
evaluates them numerically.  Here each such *constant* is replaced by a
symbol (a generator) before the algebra and put back at the end, so the
polynomials have coefficients in ``Q[generators, parameters]``, where SymPy
is fast.  Results stay exact: every identity proved over the polynomial
ring holds for the generators' true values.

Related exponentials share a generator where the power stays small:
``exp(-1/2)`` and ``exp(-1)`` are ``E`` and ``E**2``; ``exp(-1/10)``,
``exp(-1)`` and ``exp(-11/10)`` are ``E1``, ``E2`` and ``E1*E2`` (not
``E1**10``, which would make every polynomial ten times longer).  The ring
may thus not know every relation between its generators (nor that
``cos^2 + sin^2 = 1``, nor what a ``CRootOf`` satisfies); nothing depends on
them, because the callers decide every structural question (is a leading
coefficient, a discriminant, a resultant zero?) with
:meth:`Constants.sign`, which evaluates the true values in interval
arithmetic and answers only when the enclosure excludes zero.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, field

import mpmath
import sympy as sp

from ._checks import as_expr, basic
from .errors import InvalidArgumentError, InvalidTypeError

__all__ = ["Constants", "abstract_constants", "certified_sign"]

#: precision (bits) of the first interval evaluation; doubled up to _MAX_BITS
_START_BITS = 128
_MAX_BITS = 2048


@dataclass(eq=False)
class Constants:
    """The generators of one computation: symbol -> the constant it stands for."""

    values: dict = field(default_factory=dict)  # Dummy -> original expression
    _by_value: dict = field(default_factory=dict)  # original expression -> Dummy
    _exp_bases: dict = field(default_factory=dict)  # monomial -> [(coefficient, Dummy), ...]

    # -- building -------------------------------------------------------------
    def _generator(self, value: sp.Expr, name: str) -> sp.Dummy:
        sym = self._by_value.get(value)
        if sym is None:
            kwargs = {}
            if isinstance(value, sp.exp):  # decided structurally: no numeric evaluation
                if value.args[0].is_extended_real:
                    kwargs["positive"] = True
            elif value.has(sp.CRootOf):
                if value.is_extended_real:
                    kwargs["real"] = True
            elif value.is_positive:
                kwargs["positive"] = True
            elif value.is_real:
                kwargs["real"] = True
            sym = sp.Dummy(name, **kwargs)
            self.values[sym] = value
            self._by_value[value] = sym
        return sym

    def _exp(self, exponent: sp.Expr) -> sp.Expr:
        """exp(exponent) as a monomial in exponential generators (small powers)."""
        out = sp.Integer(1)
        for m, c in _exponent_terms(exponent).items():
            basis = self._exp_bases.setdefault(m, [])
            combination = _small_combination(c, [b for b, _ in basis])
            if combination is None:
                basis.append((c, self._generator(exp_of(c * m), "E")))
                combination = {len(basis) - 1: 1}
            for i, n in combination.items():
                out *= basis[i][1] ** n
        return out

    def add_exponents(self, exponents) -> None:
        """Choose the exponential generators for ``exp(e)``, e in ``exponents``, ahead of use.

        Smallest exponents first, so that ``exp(-T)`` is the generator and
        ``exp(-2 T)`` its square rather than the other way round.
        """
        terms = [_exponent_terms(e) for e in exponents]
        for m in {m for t in terms for m in t}:
            for c in sorted({t[m] for t in terms if m in t}, key=lambda c: (abs(c), bool(c > 0))):
                self._exp(c * m)

    def abstract(self, expr, variables=frozenset()) -> sp.Expr:
        """``expr`` with every non-rational constant replaced by a generator.

        ``variables`` (``z``, ``s``) must enter rationally; symbols stay;
        every other subexpression that is not a rational number --
        ``exp``, ``cos``, ``sqrt(2)``, ``pi``, ``CRootOf``, and functions of
        the parameters such as ``exp(-T/tau)`` -- becomes a generator.
        """
        return _abstract(basic(expr), self, frozenset(variables))

    # -- using ------------------------------------------------------------------
    @property
    def symbols(self) -> set:
        return set(self.values)

    def restore(self, expr):
        """Put the constants back (``RootSum`` and ``Piecewise`` included)."""
        if not self.values:
            return expr
        return _restore(basic(expr), self.values)

    def sign(self, expr) -> int | None:
        """+1, -1 or 0 when certain; None when it cannot be decided.

        Assumptions decide first (a positive generator stays positive);
        expressions whose constants are all numbers are evaluated in
        interval arithmetic (:func:`certified_sign`).
        """
        expr = basic(expr)
        if expr.is_Number:
            return 0 if expr.is_zero else (1 if expr.is_positive else -1)
        restored = self.restore(expr)
        if not restored.free_symbols:
            return certified_sign(restored)
        for value in (expr, restored, sp.factor(restored), self._bounded(expr)):
            if value.is_positive:
                return 1
            if value.is_negative:
                return -1
            if value.is_zero:
                return 0
        return None

    def is_nonzero(self, expr) -> bool | None:
        """True/False when it is certain whether ``expr`` vanishes; None otherwise.

        Unlike :meth:`sign` this also decides complex constants (such as
        ``exp(-I/10)``), by the signs of their real and imaginary parts.
        """
        sign = self.sign(expr)
        if sign is not None:
            return sign != 0
        restored = self.restore(basic(expr))
        if restored.free_symbols or not restored.has(sp.I):
            return None
        re, im = sp.expand_complex(restored).as_real_imag()
        signs = [certified_sign(part) for part in (re, im)]
        if any(x not in (0, None) for x in signs):
            return True
        return False if all(x == 0 for x in signs) else None

    def _bounded(self, expr) -> sp.Expr:
        """``expr`` with each exponential generator written through a positive t.

        ``exp(x) = 1/(1 + t)`` when x < 0 and ``1 + t`` when x > 0: signs
        that follow from 0 < exp(x) < 1 (or > 1) then follow from t > 0.
        """
        subs = {}
        for sym, value in self.values.items():
            if isinstance(value, sp.exp):
                t = sp.Dummy("t", positive=True)
                if value.args[0].is_negative:
                    subs[sym] = 1 / (1 + t)
                elif value.args[0].is_positive:
                    subs[sym] = 1 + t
        if not subs:
            return sp.Dummy()  # a symbol of unknown sign
        rest = {k: v for k, v in self.values.items() if k not in subs}
        return sp.factor(sp.together(_restore(expr.xreplace(subs), rest)))


def _is_polynomial_node(expr) -> bool:
    return expr.is_Add or expr.is_Mul or (expr.is_Pow and expr.exp.is_Integer)


def _abstract(expr, consts: Constants, variables) -> sp.Expr:
    if expr.is_Rational or expr.is_Symbol:
        return expr
    if isinstance(expr, (sp.Piecewise, sp.core.relational.Relational, sp.Lambda, sp.RootSum)):
        raise InvalidTypeError(f"cannot treat {type(expr).__name__} as a coefficient")
    if _is_polynomial_node(expr):
        return expr.func(*[_abstract(a, consts, variables) for a in expr.args])
    if variables and expr.has(*variables):
        free = expr.free_symbols & variables
        raise InvalidArgumentError(
            f"{expr} is not a rational function of {', '.join(sorted(map(str, free)))}"
        )
    if expr.is_Number or expr is sp.I:  # I stays: SymPy's Gaussian domains know I**2 = -1
        return expr
    if expr is sp.E:
        return consts._exp(sp.Integer(1))
    if isinstance(expr, sp.exp) or (expr.is_Pow and expr.base is sp.E):
        exponent = expr.exp if expr.is_Pow else expr.args[0]
        return consts._exp(exponent)
    return consts._generator(expr, "C")


def exp_of(arg: sp.Expr) -> sp.Expr:
    """``exp(arg)``, unevaluated when evaluation could only return it unchanged.

    ``exp.eval`` tests every factor of a product with ``is_comparable``,
    which for ``re(CRootOf(...))`` refines the root's isolating rectangle:
    tenths of a second per root.  Without a ``log``, ``I``, ``pi`` or an
    infinity in ``arg`` (and ``arg`` not a number) it returns nothing new,
    so the unevaluated object is the same expression.
    """
    if arg.is_Number or arg.has(sp.log, sp.I, sp.pi, sp.oo, -sp.oo, sp.zoo, sp.nan):
        return sp.exp(arg)
    return sp.exp(arg, evaluate=False)


def _exponent_terms(exponent) -> dict:
    """``{monomial: rational coefficient}`` of an exponent (a sum of terms)."""
    terms: dict = {}
    for term in sp.Add.make_args(sp.expand(exponent)):
        c, m = term.as_coeff_Mul()
        if not c.is_Rational:
            c, m = sp.Integer(1), term
        terms[m] = terms.get(m, 0) + c
    return {m: c for m, c in terms.items() if c != 0}


def abstract_constants(exprs, variables=frozenset()):
    """Abstract the constants of several expressions with one shared set of generators.

    All exponentials are collected first, so that each independent exponent
    gets one generator whose powers give the others.  Returns
    ``(expressions, constants)``.

    >>> import sympy as sp
    >>> z = sp.Symbol('z')
    >>> (e,), c = abstract_constants([z**2 - sp.exp(-sp.S.Half) * z + sp.exp(-1)], variables={z})
    >>> [str(v) for v in c.values.values()], c.restore(e)
    (['exp(-1/2)'], z**2 - z*exp(-1/2) + exp(-1))
    """
    exprs = [basic(e) for e in exprs]
    consts = Constants()
    exponents = []
    for e in exprs:
        exponents += [a.args[0] for a in e.atoms(sp.exp)]
        exponents += [a.exp for a in e.atoms(sp.Pow) if a.base is sp.E]
        if e.has(sp.E):
            exponents.append(sp.Integer(1))
    consts.add_exponents(exponents)
    return [consts.abstract(e, variables) for e in exprs], consts


#: largest power of one exponential generator used to write another
_MAX_POWER = 3


def _small_combination(c, basis):
    """``{i: n}`` with ``c = sum n * basis[i]``, small integers n, or None.

    One generator to a power up to 3, or two generators to powers up to 2,
    positive powers only (so that expressions stay polynomials in them):
    ``exp(-1)`` is then a new generator beside ``exp(-1/10)`` (not its tenth
    power), and ``exp(-11/10)`` their product.  Relations between
    generators that this leaves out are never needed: every decision that
    depends on the constants' true values is certified numerically.
    """
    for i, b in enumerate(basis):
        n = c / b
        if n.is_Integer and 1 <= n <= _MAX_POWER:
            return {i: int(n)}
    for i, b1 in enumerate(basis):
        for j in range(i + 1, len(basis)):
            b2 = basis[j]
            for n1 in (1, 2):
                n2 = (c - n1 * b1) / b2
                if n2.is_Integer and 1 <= n2 <= 2:
                    return {i: n1, j: int(n2)}
    return None


def _restore(expr, values):
    if isinstance(expr, sp.RootSum):
        poly = sp.Poly(sp.expand(_restore(expr.poly.as_expr(), values)), expr.poly.gen)
        fun = expr.fun
        return sp.RootSum._new(
            poly, sp.Lambda(fun.variables, _restore(fun.expr, values)), expr.auto
        )
    if not expr.args:
        return values.get(expr, expr)
    if not (expr.free_symbols & set(values)):
        return expr
    return expr.func(*[_restore(a, values) for a in expr.args])


# -- certified signs ---------------------------------------------------------------


@contextmanager
def interval_precision(bits: int):
    """mpmath's interval context at ``bits`` of precision for the block, restored after."""
    iv = mpmath.iv
    saved = iv.prec
    iv.prec = bits
    try:
        yield iv
    finally:
        iv.prec = saved


class _Unsupported(Exception):
    pass


def _interval(expr, iv):
    """Enclosure of a real constant expression in mpmath interval arithmetic."""
    if expr.is_Integer:
        return iv.mpf(int(expr))
    if expr.is_Rational:
        return iv.mpf(int(expr.p)) / iv.mpf(int(expr.q))
    if expr.is_Float:
        return iv.mpf(str(expr))
    if expr is sp.pi:
        return iv.pi
    if expr is sp.E:
        return iv.e
    if expr.is_Add:
        total = iv.mpf(0)
        for a in expr.args:
            total += _interval(a, iv)
        return total
    if expr.is_Mul:
        total = iv.mpf(1)
        for a in expr.args:
            total *= _interval(a, iv)
        return total
    if expr.is_Pow:
        base = _interval(expr.base, iv)
        if expr.exp.is_Integer:
            return base ** int(expr.exp)
        if expr.exp == sp.Rational(1, 2):
            return iv.sqrt(base)
        if expr.exp == -sp.Rational(1, 2):
            return 1 / iv.sqrt(base)
        if expr.exp.is_Rational and base.a > 0:
            return iv.exp(_interval(expr.exp, iv) * iv.log(base))
        raise _Unsupported(expr)
    if isinstance(expr, sp.exp):
        return iv.exp(_interval(expr.args[0], iv))
    if isinstance(expr, sp.log):
        return iv.log(_interval(expr.args[0], iv))
    if isinstance(expr, sp.cos):
        return iv.cos(_interval(expr.args[0], iv))
    if isinstance(expr, sp.sin):
        return iv.sin(_interval(expr.args[0], iv))
    raise _Unsupported(expr)


def certified_sign(expr) -> int | None:
    """Sign of a real constant expression, proved by interval arithmetic.

    Returns +1 or -1 when an enclosure excludes zero (precision is raised
    up to 2048 bits), 0 when SymPy proves the expression zero, and None
    otherwise.  Constants interval arithmetic cannot enclose (``CRootOf``,
    ``atan``) are evaluated with 30 guard digits beyond the decision.

    >>> import sympy as sp
    >>> certified_sign(sp.exp(-1) - sp.Rational(3678794411714423, 10**16))
    1
    >>> certified_sign(sp.cos(1)**2 + sp.sin(1)**2 - 1)
    0
    """
    expr = basic(expr)
    if expr.is_zero:
        return 0
    if expr.has(sp.I) or expr.free_symbols:
        return None
    bits = _START_BITS
    while bits <= _MAX_BITS:
        try:
            with interval_precision(bits) as iv:
                enclosure = _interval(expr, iv)
            if enclosure.a > 0:
                return 1
            if enclosure.b < 0:
                return -1
        except _Unsupported:
            return _guarded_sign(expr, bits)
        except (ZeroDivisionError, ValueError):
            pass
        bits *= 2
    return 0 if sp.simplify(expr) == 0 else None


def certified_polynomial_signs(coefficients, points) -> list[int | None]:
    """Signs of ``sum c_i x^(n-i)`` at rational ``points``, proved by interval Horner.

    ``coefficients`` are real constant expressions, highest first; they are
    enclosed once per precision and shared by all points (no SymPy
    arithmetic on 40-digit rationals).  A sign is None when its enclosure
    keeps containing zero up to 2048 bits or a constant cannot be enclosed.

    >>> import sympy as sp
    >>> certified_polynomial_signs([1, 0, -sp.exp(-1)], [sp.Rational(3, 5), 1])
    [-1, 1]
    """
    coefficients = [as_expr(c, f"coefficients[{i}]") for i, c in enumerate(coefficients)]
    points = [sp.Rational(p) for p in points]
    signs: list[int | None] = [None] * len(points)
    bits = _START_BITS
    while bits <= _MAX_BITS and None in signs:
        try:
            with interval_precision(bits) as iv:
                enclosed = [_interval(c, iv) for c in coefficients]
                for i, point in enumerate(points):
                    if signs[i] is not None:
                        continue
                    x = iv.mpf(int(point.p)) / iv.mpf(int(point.q))
                    value = iv.mpf(0)
                    for c in enclosed:
                        value = value * x + c
                    if value.a > 0:
                        signs[i] = 1
                    elif value.b < 0:
                        signs[i] = -1
        except _Unsupported:
            return signs
        except (ZeroDivisionError, ValueError):
            pass
        bits *= 2
    return signs


def _guarded_sign(expr, bits) -> int | None:
    digits = int(bits * 0.30103)
    value = sp.N(expr, digits + 30)
    if value.is_zero or not value.is_comparable:
        return None
    re, im = value.as_real_imag()
    if abs(im) > abs(re):
        return None
    if abs(re) < sp.Float(10) ** (-digits):
        return 0 if sp.simplify(expr) == 0 else None
    return 1 if re > 0 else -1
