"""The report's loop with a computation delay of a fraction of a sample.

Plant ``1/s`` behind a zero-order hold, sampling period ``T``, the control
signal applied ``lam T`` after the sample (``0 <= lam < 1``).  The modified
z-transform (:func:`derivations.zoh_discretize` with ``exp(-lam T s)``) gives

    G(z) = T ((1 - lam) z + lam) / (z (z - 1)),

so with gain ``g`` and ``x = g T`` the characteristic polynomial is
``z^2 + ((1 - lam) x - 1) z + lam x``.  Jury's conditions (Ogata,
*Discrete-Time Control Systems*, 2nd ed., §4-3) for a quadratic
``z^2 + a_1 z + a_0`` are ``|a_0| < 1``, ``P(1) > 0``, ``P(-1) > 0``:
``lam x < 1``, ``x > 0`` and ``(1 - 2 lam) x < 2``.  Hence::

    0 < g T < 2 / (1 - 2 lam)   for 0 <= lam <= 1/4  (a real root leaves at z = -1),
    0 < g T < 1 / lam           for 1/4 <= lam < 1    (a complex pair leaves, |z|^2 = lam x).

The bound is 2 at ``lam = 0`` (no delay), rises to 4 at ``lam = 1/4`` -- the
zero at ``-lam/(1 - lam)`` of the sampled plant pulls the root that would
leave at ``-1`` back -- and falls to 1 as ``lam -> 1`` (the report's one
sample of delay).  :func:`fractional_gain_bound` is that closed form;
:func:`derived_fractional_gain_bound` derives it from the Jury conditions
for a symbolic ``lam``; :func:`fractional_stable_gain_interval` gives the
exact interval for a number ``lam`` through :func:`derivations.stable_interval`.
Åström--Wittenmark, *Computer-Controlled Systems*, 3rd ed., §2.3 (sampling
with a computation delay); Franklin--Powell--Workman, *Digital Control of
Dynamic Systems*, 3rd ed., §4.3.4.
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from .errors import InvalidArgumentError
from .jury import jury_conditions
from .stability import stable_interval

__all__ = [
    "derived_fractional_gain_bound",
    "fractional_gain_bound",
    "fractional_report_plant",
    "fractional_report_polynomial",
    "fractional_stable_gain_interval",
]


def _check_fraction(lam, name: str = "lam") -> sp.Expr:
    """``lam`` as an exact number in [0, 1) or a real symbol (its range stated by the caller)."""
    lam = _checks.exact(lam, name)
    if lam.is_number:
        if not (lam.is_real and 0 <= lam < 1):
            raise InvalidArgumentError(f"{name} must lie in [0, 1), got {name} = {lam}")
        return lam
    if not isinstance(lam, sp.Symbol) or lam.is_real is False:
        raise InvalidArgumentError(
            f"{name} = {lam} must be a number in [0, 1) or a real symbol standing for one"
        )
    return lam


def fractional_report_plant(lam, z, T) -> sp.Expr:
    """``T ((1 - lam) z + lam) / (z (z - 1))``: ZOH of 1/s delayed by ``lam T``.

    See Also
    --------
    fractional_report_polynomial : Its closed loop's characteristic polynomial.
    zoh_discretize : The general modified z-transform.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); T = sp.Symbol('T', positive=True)
    >>> fractional_report_plant(sp.Rational(1, 2), z, T)
    T*(z/2 + 1/2)/(z*(z - 1))
    """
    lam = _check_fraction(lam)
    z = _checks.as_symbol(z, "z")
    T = _checks.check_period(_checks.exact(T, "T"))
    return T * ((1 - lam) * z + lam) / (z * (z - 1))


def fractional_report_polynomial(lam, z, g, T) -> sp.Expr:
    """``z (z - 1) + g T ((1 - lam) z + lam)``: the loop's characteristic polynomial.

    See Also
    --------
    fractional_report_plant : The plant it comes from.
    fractional_gain_bound : Its stable bound in closed form.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> fractional_report_polynomial(0, z, g, T)
    T*g*z + z**2 - z
    """
    lam = _check_fraction(lam)
    z = _checks.as_symbol(z, "z")
    g = _checks.as_expr(g, "g")
    T = _checks.check_period(_checks.exact(T, "T"))
    return sp.expand(z * (z - 1) + g * T * ((1 - lam) * z + lam))


def fractional_gain_bound(lam, T=1) -> sp.Expr:
    """Upper bound of the stable gain: ``g < bound``, the closed form in ``lam``.

    ``2/((1 - 2 lam) T)`` for ``lam <= 1/4``, ``1/(lam T)`` above; for a
    symbol ``lam`` a ``Piecewise`` (valid for ``0 <= lam < 1``, which the
    caller states).  The lower bound is always 0.

    See Also
    --------
    derived_fractional_gain_bound : The same bound derived from the Jury conditions.
    fractional_report_polynomial : The characteristic polynomial it bounds.

    Examples
    --------
    >>> import sympy as sp
    >>> [fractional_gain_bound(sp.Rational(k, 4)) for k in range(4)]
    [2, 4, 2, 4/3]
    >>> lam = sp.Symbol('lam', nonnegative=True)
    >>> fractional_gain_bound(lam)
    Piecewise((2/(1 - 2*lam), lam <= 1/4), (1/lam, True))
    """
    lam = _check_fraction(lam)
    T = _checks.check_period(_checks.exact(T, "T"))
    quarter = sp.Rational(1, 4)
    if lam.is_number:
        return (2 / (1 - 2 * lam) if lam <= quarter else 1 / lam) / T
    return sp.Piecewise((2 / ((1 - 2 * lam) * T), lam <= quarter), (1 / (lam * T), True))


def fractional_stable_gain_interval(lam, z, g, T) -> sp.Set:
    """Exact stable set of ``g`` for a number ``lam`` (derived by :func:`stable_interval`).

    See Also
    --------
    fractional_gain_bound : The same bound in closed form.
    stable_interval : The general method.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> fractional_stable_gain_interval(sp.Rational(1, 2), z, g, T)
    Interval.open(0, 2/T)
    """
    lam = _check_fraction(lam)
    if not lam.is_number:
        raise InvalidArgumentError(
            f"lam = {lam} is symbolic: fractional_stable_gain_interval needs a number; "
            "derived_fractional_gain_bound gives the bound as a function of lam"
        )
    g = _checks.as_symbol(g, "g")
    return stable_interval(fractional_report_polynomial(lam, z, g, T), z, g)


def _linear_bounds(conditions, x):
    """Each condition ``a x < b`` (or ``>``) as ``(a, b)``; ``|e| < c`` gives two."""
    out = []
    for c in conditions:
        lhs = sp.expand(c.lhs - c.rhs) if isinstance(c, sp.StrictLessThan) else None
        if lhs is None:
            lhs = sp.expand(c.rhs - c.lhs)  # a > b  ->  b - a < 0
        abs_terms = lhs.atoms(sp.Abs)
        variants = [lhs]
        for term in abs_terms:
            variants = [v.subs(term, sign * term.args[0]) for v in variants for sign in (1, -1)]
        for v in variants:
            v = sp.expand(v)
            if sp.degree(v, x) > 1:
                raise InvalidArgumentError(f"the condition {c} is not linear in the gain")
            out.append((v.coeff(x, 1), -v.coeff(x, 0)))  # a x - b < 0
    return out


def derived_fractional_gain_bound(lam: sp.Symbol) -> sp.Expr:
    """The stable bound on ``x = g T`` derived from Jury's conditions for symbolic ``lam``.

    Each condition is linear in ``x``: ``a(lam) x < b(lam)``.  The active
    upper bound ``min b/a`` over those with ``a > 0`` can change only where
    some ``a`` vanishes or two bounds cross; between those points in
    ``(0, 1)`` one evaluation decides which bound is active.  Returns a
    ``Piecewise`` in ``lam`` on ``[0, 1)`` (checked to agree with
    :func:`fractional_gain_bound`).

    See Also
    --------
    fractional_gain_bound : The same bound in closed form.
    fractional_stable_gain_interval : The bound through stable_interval.

    Examples
    --------
    >>> import sympy as sp
    >>> lam = sp.Symbol('lam', nonnegative=True)
    >>> derived_fractional_gain_bound(lam)
    Piecewise((-2/(2*lam - 1), lam <= 1/4), (1/lam, True))
    """
    lam = _checks.as_symbol(lam, "lam")
    x, z = sp.Dummy("x", positive=True), sp.Dummy("z")
    P = sp.expand(z * (z - 1) + x * ((1 - lam) * z + lam))
    bounds = _linear_bounds(jury_conditions(P, z), x)
    points = {sp.Integer(0), sp.Integer(1)}
    ratios = [sp.cancel(b / a) for a, b in bounds if a != 0]
    for a, _ in bounds:
        points |= set(sp.solve(a, lam))
    for i, r in enumerate(ratios):
        for q in ratios[i + 1 :]:
            points |= set(sp.solve(sp.numer(sp.together(r - q)), lam))
    cuts = sorted(p for p in points if p.is_real and 0 <= p <= 1)
    pieces: list[tuple[sp.Expr, sp.Expr]] = []
    for left, right in zip(cuts, cuts[1:]):
        mid = (left + right) / 2
        active = [sp.cancel(b / a) for a, b in bounds if a != 0 and a.subs(lam, mid) > 0]
        best = min(active, key=lambda r: r.subs(lam, mid))
        if pieces and sp.simplify(pieces[-1][0] - best) == 0:
            pieces[-1] = (best, right)
        else:
            pieces.append((best, right))
    args = [(expr, lam <= right) for expr, right in pieces[:-1]] + [(pieces[-1][0], True)]
    return sp.Piecewise(*args)
