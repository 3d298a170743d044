"""The stable set of a gain when the plant has a symbolic time constant.

With ``T`` and ``tau`` symbolic the characteristic polynomial holds
``e^{-T/tau}``, and the boundaries of the stable set are roots of equations
in it.  For the loops of low order that a course meets -- K/(s(tau s + 1))
with no or one sample of delay -- the Jury conditions are of degree 1 or 2
in the gain, and their coefficients depend on ``u = T/tau`` alone, so the
stable set has a closed form once the coefficients' signs are known.  Those
signs are proved for every ``u > 0`` (:mod:`derivations._exp_sign`); if one
cannot be, the function says which condition and suggests numbers.

Method: substitute ``T = u tau`` (u > 0) and the gain ``K = x / M`` (M a
monomial of the other symbols, as in :func:`~derivations.stable_interval`);
write Jury's conditions as polynomials in x that must be positive --
``P(1)``, ``(-1)^n P(-1)``, ``a_0 -+ a_n`` and, for each reduced row with
last entry L (negative for the first row, positive after) and first F,
``-+L -+ F`` -- and solve each for x; intersect.  Ogata, *Discrete-Time
Control Systems*, 2nd ed., §4-3 (the Jury test).
"""

from __future__ import annotations

import sympy as sp

from ._exp_sign import sign_for_positive
from .errors import InvalidArgumentError
from .jury import next_jury_row

__all__ = ["symbolic_stable_set"]


def _fail(message: str) -> InvalidArgumentError:
    return InvalidArgumentError(
        f"{message}; substitute numbers for the plant's symbols (e.g. .subs({{T: 0.1, tau: 0.2}}))"
    )


def _exponential_variable(consts):
    """The one generator with a symbolic value exp(c m): (generator, u, substitution)."""
    symbolic = [(g, v) for g, v in consts.values.items() if v.free_symbols]
    if len(symbolic) != 1 or not isinstance(symbolic[0][1], sp.exp):
        shown = ", ".join(str(v) for _, v in symbolic)
        raise _fail(f"the stable set with the symbolic constants {shown} has no closed form here")
    gen, value = symbolic[0]
    c, m = value.args[0].as_coeff_Mul()
    if not c.is_Rational or not m.is_positive:
        raise _fail(f"{value}: the exponent must be a rational multiple of positive symbols")
    powers = m.as_powers_dict()
    pick = next(
        (s for s, e in sorted(powers.items(), key=lambda t: str(t[0])) if abs(e) == 1), None
    )
    if pick is None or not pick.is_Symbol:
        raise _fail(f"{value}: no symbol enters its exponent to the power +-1")
    u = sp.Dummy("u", positive=True)
    rest = m / pick ** powers[pick]
    # |c| m = u  ->  pick = u / (|c| rest)  (or its inverse for power -1)
    solved = u / (abs(c) * rest) if powers[pick] == 1 else abs(c) * rest / u
    exp_u = sp.exp(-u) if c < 0 else sp.exp(u)
    back = {u: abs(c) * m}
    return gen, u, {pick: solved}, exp_u, back


def _conditions(coeffs):
    """Jury's conditions as expressions that must be positive (leading coefficient > 0)."""
    n = len(coeffs) - 1
    at_one = sp.Add(*coeffs)
    at_minus_one = sp.Add(*(c * (-1) ** (n - i) for i, c in enumerate(coeffs)))
    conditions = [at_one, (-1) ** n * at_minus_one, coeffs[0] - coeffs[-1], coeffs[0] + coeffs[-1]]
    row, first = coeffs, True
    while len(row) > 3:
        row = [sp.expand(e) for e in next_jury_row(row)]
        last, lead = row[-1], row[0]
        sign = -1 if first else 1  # the first reduced row ends negative, later ones positive
        conditions += [sign * last - lead, sign * last + lead]
        first = False
    return conditions


def _bound_pairs(condition, x, u, show):
    """(lower bounds, upper bounds, needs x > 0) of ``condition(x) > 0``."""
    poly = sp.Poly(sp.expand(condition), x)
    c = poly.all_coeffs()[::-1]  # c[0] + c[1] x + ...
    shown = show(sp.factor(condition))
    if poly.degree() <= 0:
        sign = sign_for_positive(c[0] if c else 0, u)
        if sign == 1:
            return [], [], False
        if sign == -1:
            return [sp.oo], [], False  # never: the set is empty
        raise _fail(f"cannot prove the sign of the stability condition {shown} > 0")
    if poly.degree() == 1:
        s1 = sign_for_positive(c[1], u)
        if s1 is None or s1 == 0:
            raise _fail(f"cannot prove the sign of the gain's coefficient in {shown} > 0")
        bound = sp.factor(-c[0] / c[1])
        return ([bound], [], False) if s1 > 0 else ([], [bound], False)
    if poly.degree() == 2:
        s2, s0 = sign_for_positive(c[2], u), sign_for_positive(c[0], u)
        if s2 is None or s0 is None or s2 * s0 != -1:
            raise _fail(
                f"cannot solve the quadratic stability condition {shown} > 0 (its roots are "
                "not proved to have opposite signs)"
            )
        disc = sp.factor(c[1] ** 2 - 4 * c[2] * c[0])
        positive_root = (-sp.factor(c[1]) + s2 * sp.sqrt(disc)) / (2 * sp.factor(c[2]))
        # roots of opposite signs: with x > 0 the condition is one-sided
        return ([positive_root], [], True) if s2 > 0 else ([], [positive_root], True)
    raise _fail(f"the stability condition {shown} > 0 has degree {poly.degree()} in the gain")


def _extreme(bounds, u, pick_larger: bool):
    """Max (or Min) of bounds, dropping every bound another one provably dominates."""
    kept: list[sp.Expr] = []
    for b in bounds:
        if b in kept:
            continue
        dominated = False
        for other in list(kept):
            if b.has(sp.sqrt(sp.Dummy())) or any(
                p.exp.is_Rational and not p.exp.is_Integer for p in (b - other).atoms(sp.Pow)
            ):
                continue  # radicals: not worth a proof attempt
            sign = sign_for_positive(sp.together(other - b), u)
            if sign is None:
                continue
            if (sign > 0) == pick_larger:  # other beats b
                dominated = True
                break
            kept.remove(other)  # b beats other
        if not dominated:
            kept.append(b)
    if not kept:
        return None
    return sp.Max(*kept) if pick_larger else sp.Min(*kept)


def _gain_exponent(Q, param, other):
    """e with every term of Q(param = x / other^e) of one degree in ``other``, or None."""
    poly = sp.Poly(Q, param, other)
    degrees = {(k, d) for (k, d), _ in poly.terms()}
    e = None
    ref = next(iter(degrees))
    for k, d in degrees:
        if k == ref[0]:
            if d != ref[1]:
                return None
            continue
        # d - e k must be constant: e = (d - d_ref) / (k - k_ref)
        candidate = sp.Rational(d - ref[1], k - ref[0])
        if e is None:
            e = candidate
        elif e != candidate:
            return None
    return 0 if e is None else e


def symbolic_stable_set(P, z, param, consts):
    """Closed-form stable set of ``param`` for a polynomial holding exp(c m), m symbolic.

    Other symbols may enter only through ``param`` times a power of each
    (:func:`_gain_exponent`).  Raises ``ValueError`` naming the condition
    that could not be solved.
    """
    gen, u, subs, exp_u, back = _exponential_variable(consts)
    numeric = {g: v for g, v in consts.values.items() if g != gen}
    Q = sp.expand(P.xreplace({gen: exp_u}).xreplace(numeric).subs(subs))
    Q = sp.expand(sp.fraction(sp.together(Q))[0])
    others = sorted(Q.free_symbols - {z, param, u}, key=str)
    x = sp.Dummy("x", positive=True)
    E = sp.Dummy("E", positive=True)  # E = e^u
    mapping = {}
    for atom in Q.atoms(sp.exp):
        ratio = sp.simplify(atom.args[0] / u)
        if not ratio.is_Integer:
            raise _fail(f"the coefficients hold {atom}, not a power of e^(T/tau)")
        mapping[atom] = E ** int(ratio)
    Q_E = sp.expand(sp.fraction(sp.together(Q.xreplace(mapping)))[0])
    M = sp.Integer(1)  # param = x / M
    for other in others:
        e = _gain_exponent(Q_E, param, other)
        if e is None:
            raise _fail(
                f"the stable set of {param} depends on {other} otherwise than through "
                f"{param} times a power of {other}"
            )
        M *= other**e
    Qx = sp.expand(sp.fraction(sp.together(Q_E.subs(param, x / M)))[0])
    for other in others:  # a common power of each other symbol divides out
        lowest = min(m[0] for m in sp.Poly(Qx, other).monoms())
        Qx = sp.expand(sp.cancel(Qx / other**lowest))
    if Qx.free_symbols - {z, x, u, E}:
        raise _fail(f"could not eliminate {', '.join(map(str, others))}")
    Qx = Qx.xreplace({E: sp.exp(u)})
    coeffs = sp.Poly(Qx, z).all_coeffs()
    lead = sign_for_positive(coeffs[0], u)
    if lead is None:
        raise _fail(f"cannot prove the sign of the leading coefficient {sp.factor(coeffs[0])}")
    if lead < 0:
        coeffs = [-c for c in coeffs]
    lows, highs, needs_positive = [], [], False

    def show(expr):
        return sp.factor(expr.subs({x: param * M}).subs({u: back[u]}))

    for condition in _conditions(coeffs):
        lo, hi, positive = _bound_pairs(condition, x, u, show)
        lows += lo
        highs += hi
        needs_positive |= positive
    if sp.oo in lows:
        return sp.S.EmptySet
    if needs_positive and not any(b == 0 for b in lows):
        raise _fail(
            "the quadratic stability conditions were solved for a positive gain, but x > 0 does not follow from the others"
        )
    low, high = _extreme(lows, u, True), _extreme(highs, u, False)
    low = -sp.oo if low is None else low
    high = sp.oo if high is None else high
    restore = {u: back[u]}

    def to_param(bound):
        if bound in (sp.oo, -sp.oo):
            return bound
        if isinstance(bound, (sp.Min, sp.Max)):
            return bound.func(*(to_param(a) for a in bound.args))
        value = (sp.factor(sp.together(bound)) / M).subs(restore)
        return sp.factor(value)

    return sp.Interval.open(to_param(low), to_param(high))
