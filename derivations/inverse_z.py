"""Exact inverse z-transform of a rational function, in real form.

Method (Ogata, *Discrete-Time Control Systems*, 2nd ed., §2-5): expand
``F(z)/z`` in partial fractions.  A term ``A/(z-p)^j`` of ``F(z)/z`` is the
term ``A z/(z-p)^j`` of ``F(z)``, whose inverse is
``A * binomial(k, j-1) * p^(k-j+1)`` for every ``k >= 0``; a term ``B/z^j``
(a pole at the origin, from computation delay or a proper-but-not-strictly
proper ``F``) is the finite term ``B * delta(k - j + 1)``.  Complex-conjugate
pairs ``p = rho e^{i phi}`` are combined into
``2 binomial(k, j-1) rho^(k-j+1) (Re A cos((k-j+1)phi) - Im A sin((k-j+1)phi))``.
When the pole structure depends on symbols the result is a ``Piecewise``
over every regime (:mod:`derivations._regimes`).
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from ._laurent import placeholder_roots, pole_coefficients, tidy
from ._regimes import by_pole_structure

__all__ = ["inverse_z"]


def _binomial_poly(k: sp.Symbol, n: int) -> sp.Expr:
    """``binomial(k, n)`` as a polynomial in ``k`` (zero at k = 0..n-1)."""
    return sp.expand(sp.ff(k, n) / sp.factorial(n))


def _angle(re: sp.Expr, im: sp.Expr) -> sp.Expr:
    """Argument of ``re + i im`` for ``im > 0``, in (0, pi)."""
    if re.is_zero:
        return sp.pi / 2
    if re.is_positive:
        return sp.atan(sp.cancel(im / re))
    if re.is_negative:
        return sp.pi + sp.atan(sp.cancel(im / re))
    return sp.atan2(im, re)


def _sequence(args, lead, poles, z: sp.Symbol, k: sp.Symbol) -> sp.Expr:
    roots, values = placeholder_roots(poles)
    terms = []
    for index, root in enumerate(roots):
        if root.conjugate:
            continue  # folded into its partner's real form
        pole = poles[root.pole_index]
        taylor = pole_coefficients(
            args[0], sp.Poly(args[1], z), lead, poles, roots, values, index, z, tidy
        )
        m = root.order
        for j in range(1, m + 1):
            re_a, im_a = taylor[m - j]  # coefficient of 1/(z - p)^j in F(z)/z
            if pole.value.is_zero:
                terms.append(re_a * sp.KroneckerDelta(k, j - 1))
            elif pole.pair:
                shift = k - j + 1
                rho = sp.sqrt(pole.re**2 + pole.im**2)
                phi = _angle(pole.re, pole.im)
                terms.append(
                    2
                    * _binomial_poly(k, j - 1)
                    * rho**shift
                    * (re_a * sp.cos(phi * shift) - im_a * sp.sin(phi * shift))
                )
            else:
                terms.append(re_a * _binomial_poly(k, j - 1) * pole.value ** (k - j + 1))
    return sp.Add(*terms)


def inverse_z(F, z, k):
    r"""Closed form of the sequence whose z-transform is the rational ``F(z)``.

    Parameters
    ----------
    F : Expr
        A proper rational function of ``z`` (``F(z) = sum_k f(k) z^{-k}``);
        coefficients may hold symbols.
    z : Symbol
        The transform variable.
    k : Symbol
        The sample index of the result (declare it ``integer=True,
        nonnegative=True`` for the tidiest output).

    Returns
    -------
    Expr
        ``f(k)``, valid for every integer ``k >= 0``: geometric, polynomial
        times geometric (repeated poles), ``rho^k (A cos k phi + B sin k phi)``
        (complex pairs) and ``KroneckerDelta`` terms (poles at ``z = 0``).  If
        the pole structure depends on symbols, a ``Piecewise`` over every
        regime, with no ``nan`` or ``zoo`` at the boundaries.

    Raises
    ------
    ValueError
        If ``F`` is not rational in ``z`` or is improper (no causal sequence
        has an improper z-transform).

    Notes
    -----
    Partial fractions of ``F(z)/z``: Ogata, *Discrete-Time Control Systems*,
    2nd ed., Prentice Hall 1995, §2-5.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); k = sp.Symbol('k', integer=True, nonnegative=True)
    >>> inverse_z(z / (z - sp.Rational(1, 2)), z, k)
    (1/2)**k
    >>> inverse_z(1 / (z - 1)**2, z, k)   # one-sample-delayed ramp, minus delta
    k + KroneckerDelta(0, k) - 1
    >>> g, T = sp.symbols('g T', positive=True)
    >>> f = inverse_z(g*T / (z**2 - z + g*T), z, k)
    >>> [c for _, c in f.args]
    [Eq(T, 1/(4*g)), T*g < 1/4, True]
    """
    z = _checks.as_symbol(z, "z")
    k = _checks.as_symbol(k, "k")
    num, den = _checks.as_rational_function(_checks.exact(F, "F"), z, "F")
    if num.is_zero:
        return sp.Integer(0)
    if num.degree() > den.degree():
        raise ValueError(
            f"F = {F} is improper (numerator degree {num.degree()} > denominator "
            f"degree {den.degree()} in {z}): it is not the z-transform of a causal sequence"
        )
    (numerator, denominator), restore = _checks.real_symbols(
        [num.as_expr(), sp.expand(den.as_expr() * z)], exclude={z}
    )
    result = by_pole_structure(
        lambda args, lead, poles: _sequence(args, lead, poles, z, k),
        [numerator, denominator],
        lambda args: sp.Poly(args[1], z),
        z,
    )
    return result.xreplace(restore.mapping)
