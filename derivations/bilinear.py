"""The bilinear (w-plane) transform of a polynomial in z.

``z = (w + 1)/(w - 1)`` maps the unit disc onto the open left half-plane, so a
polynomial in z is Schur-stable iff ``(w - 1)^n P((w + 1)/(w - 1))`` is Hurwitz
(Ogata, *Discrete-Time Control Systems*, 2nd ed., §4-3, "the bilinear
transformation coupled with the Routh stability criterion"); the seed report
uses this form, with s for w (``mapping="report"``).  ``mapping="standard"``
is ``z = (1 + w)/(1 - w)``, the w-transformation of frequency-response design
with its factor T/2 scaled out; it differs by ``w -> 1/w`` (coefficients
reversed) and gives the same conditions.
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from ._typing import ExprLike
from .errors import InvalidArgumentError, UnitCircleRootError

__all__ = ["bilinear", "MAPPINGS", "UnitCircleRootError"]

#: name -> (z as a function of w, the factor that clears the denominators)
MAPPINGS = {
    "standard": (lambda w: (1 + w) / (1 - w), lambda w: 1 - w),
    "report": (lambda w: (w + 1) / (w - 1), lambda w: w - 1),
}


def bilinear(poly: ExprLike, z: sp.Symbol, w: sp.Symbol, mapping: str = "standard") -> sp.Expr:
    """The w-plane polynomial ``(den)^n P(z(w))``, expanded in ``w``.

    Parameters
    ----------
    poly : Expr
        Polynomial in ``z`` of degree ``n >= 1``.
    z, w : Symbol
    mapping : {"standard", "report"}
        ``"standard"``: ``z = (1 + w)/(1 - w)`` (the w-transformation with
        T/2 scaled out); ``"report"``: ``z = (w + 1)/(w - 1)``, Ogata's §4-3
        form and the seed report's eq. (7).

    Raises
    ------
    UnitCircleRootError
        If the map's pole (z = -1 standard, z = 1 report) is a root of
        ``poly``: the w-polynomial would lose a degree and hide a root on the
        unit circle.  With parameters the degree drops only on the set
        where ``P(-1)`` (``P(1)``) vanishes, which the w-plane conditions
        already exclude (their leading coefficient must be positive).

    See Also
    --------
    routh_array : The Routh array of the mapped polynomial.
    hurwitz_conditions : Its Hurwitz stability conditions.
    jury_conditions : The z-plane test, without the mapping.

    Examples
    --------
    >>> import sympy as sp
    >>> z, s = sp.symbols('z s'); g, T = sp.symbols('g T', positive=True)
    >>> sp.collect(bilinear(z**2 - z + g*T, z, s, mapping="report"), s)  # eq. (8)
    T*g*s**2 + T*g + s*(-2*T*g + 2) + 2
    """
    if mapping not in MAPPINGS:
        raise InvalidArgumentError(f"mapping must be one of {sorted(MAPPINGS)}, got {mapping!r}")
    w = _checks.as_symbol(w, "w")
    p = _checks.as_polynomial(_checks.exact(poly, "poly"), z, "poly")
    if w in p.free_symbols:
        raise InvalidArgumentError(f"poly already contains the w-plane variable {w}")
    z_of_w, clear = MAPPINGS[mapping]
    n = p.degree()
    pole = -1 if mapping == "standard" else 1
    if sp.expand(p.eval(pole)) == 0:
        raise UnitCircleRootError(
            f"poly = {p.as_expr()} has the root {z} = {pole} on the unit circle "
            f"(P({pole}) = 0): it is not Schur-stable, and its w-plane image under the "
            f"{mapping} map would lose a degree and hide that root from Routh-Hurwitz"
        )
    # sum_i a_i (num)^i (den)^(n-i), in polynomial arithmetic (no rational expansion)
    num_w, den_w = sp.fraction(z_of_w(w))
    num_p, den_p = sp.Poly(num_w, w), sp.Poly(den_w, w)
    sign = sp.Poly(clear(w), w).exquo(den_p)  # clear(w) = +-den(w)
    total = sp.Poly(0, w, domain=p.domain)
    for (i,), a in p.terms():
        total += (num_p**i * den_p ** (n - i)).set_domain(p.domain) * a
    return sp.expand((total * sign**n).as_expr())
