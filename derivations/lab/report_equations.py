"""The seed report's equations, transcribed as SymPy expressions.

These are *data*: what the 2016 lab report (制御工学実験 II, サーボモータのディジタル
制御) wrote, symbol for symbol, so that tests and the errata notebook can check
each one against the derivations.  Nothing here is derived.  Symbols follow
the report: gain g, sampling period T, step size r, the report's w-plane
variable s.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["symbols", "EQUATIONS"]

z, s, x = sp.symbols("z s x")
k = sp.Symbol("k", integer=True, nonnegative=True)
g, T, r = sp.symbols("g T r", positive=True)
_root = sp.sqrt(1 - 4 * g * T)


def symbols():
    """The report's symbols: ``dict(z=, s=, k=, g=, T=, r=, x=)``."""
    return dict(z=z, s=s, k=k, g=g, T=T, r=r, x=x)


#: equation label -> what the report wrote (a SymPy object)
EQUATIONS = {
    # (2) ZOH of 1/s and (3) with one sample of computation delay
    "2": T / (z - 1),
    "3": T / (z**2 - z),
    # (4) closed loop and (5) its stable gains
    "4": g * T / (z**2 - z + g * T),
    "5": sp.Interval.open(0, 1 / T),
    # (6) characteristic equation, as printed ("x" where z is meant)
    "6": z**2 - x + g * T,
    # (7) the report's bilinear map and (8) the w-plane polynomial
    "7": (s + 1) / (s - 1),
    "8": g * T * s**2 + 2 * (1 - g * T) * s + 2 + g * T,
    # §4.1 Hurwitz step: the matrix, the determinant condition and its conclusion
    "4.1 matrix": sp.Matrix([[2 * (1 - g * T), 0], [g * T, 2 + g * T]]),
    "4.1 determinant": (1 - g * T) * (2 + g * T),
    "4.1 conclusion": g < 2 / T,
    # (9) roots in the w-plane
    "9": [(-(1 - g * T) + _root) / (g * T), (-(1 - g * T) - _root) / (g * T)],
    # §5.1, real-root case 0 < gT < 1/4: the report concludes g < 2/T
    "5.1 conclusion": g < 2 / T,
    # (10) the step response transform
    "10": g * T / (z**2 - z + g * T) * r * z / (z - 1),
    # (11) the factorisation of z^2 - z + gT and its partial fractions
    "11 factorisation": (z + 1 + _root) * (z + 1 - _root),
    "11 partial fractions": r
    * g
    * T
    * (
        (2 * _root + 2 - 8 * g * T) / (z + 1 + _root)
        - (2 * _root - 2 + 8 * g * T) / (z + 1 + sp.sqrt(1 + 4 * g * T))
        + 4 * g * T / z
    ),
    # (13) with the constants a1, a2, b1, b2 below eq. (13)
    "13": lambda kk: (
        r
        * g
        * T
        * (
            (2 * _root + 2 - 8 * g * T) * (1 + _root) ** kk
            + (2 * _root - 2 + 8 * g * T) * (1 + sp.sqrt(1 + 4 * g * T)) ** kk
            + sp.KroneckerDelta(kk, 0)
        )
    ),
}
