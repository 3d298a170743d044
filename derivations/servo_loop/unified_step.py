"""One formula for the step response of the report's loop, valid in every regime.

The loop ``gT / (z^2 - z + gT)`` (one sample of delay) has the step response

    ``θ(k) = r [1 - ρ^k sin((k+1)φ) / sin φ]``,  ``ρ = √(gT)``,  ``cos φ = 1 / (2√(gT))``,

with ``x = gT``.  For ``x > 1/4`` the angle ``φ`` is real (complex poles
``ρ e^{±iφ}``); for ``x < 1/4`` it is imaginary, ``φ = iψ`` with
``cosh ψ = 1/(2√x)``, and ``sin((k+1)φ)/sin φ = sinh((k+1)ψ)/sinh ψ`` (real
poles ``ρ e^{±ψ}``); at ``x = 1/4`` the ratio is its limit ``k + 1`` (the
double pole 1/2).  ``sin((k+1)φ)/sin φ`` is the Chebyshev polynomial
``U_k(cos φ)``.

:func:`unified_step_differences` proves that the formula equals each branch
of the library's exact ``Piecewise`` (:func:`~derivations.step.step_response`)
symbolically.  Source: the second-order difference equation and its
characteristic roots, Ogata, *Discrete-Time Control Systems*, 2nd ed., §2-5
and §4-2 (the damped sinusoid ``ρ^k sin(kφ + θ)``).
"""

from __future__ import annotations

import sys as _sys

import mpmath
import sympy as sp

from .. import _checks
from ..errors import InvalidArgumentError, InvalidTypeError

__all__ = ["unified_step", "unified_step_differences", "unified_step_values"]


def unified_step(x, k, r=1) -> sp.Expr:
    """``r [1 - ρ^k sin((k+1)φ)/sin φ]`` with ``ρ = √x``, ``φ = acos(1/(2√x))``, ``x = gT``.

    The expression is the one a student reads; at ``x = 1/4`` it is a 0/0
    whose limit is ``r [1 - (k+1)/2^k]`` (use :func:`unified_step_values`
    for numbers in every regime).

    Examples
    --------
    >>> import sympy as sp
    >>> x = sp.Symbol('x', positive=True); k = sp.Symbol('k', integer=True, nonnegative=True)
    >>> unified_step(x, k)
    -x**(k/2)*sin((k + 1)*acos(1/(2*sqrt(x))))/sqrt(1 - 1/(4*x)) + 1
    """
    x = _checks.exact(x, "x")
    k = _checks.exact(k, "k")
    r = _checks.exact(r, "r")
    phi = sp.acos(1 / (2 * sp.sqrt(x)))
    return r * (1 - sp.sqrt(x) ** k * sp.sin((k + 1) * phi) / sp.sin(phi))


def unified_step_values(x, n: int, r=1, dps: int = 30) -> list[float]:
    """``θ(0), ..., θ(n-1)`` of :func:`unified_step` as floats, in every regime.

    Complex ``φ`` for ``x < 1/4`` (mpmath complex arithmetic; the imaginary
    part vanishes), the limit ``k + 1`` at ``x = 1/4``.

    >>> [round(v, 6) for v in unified_step_values(0.3, 5)]
    [0.0, 0.0, 0.3, 0.6, 0.81]
    >>> unified_step_values(sp.Rational(1, 4), 4)
    [0.0, 0.0, 0.25, 0.5]
    """
    x = _checks.exact(x, "x")
    if not (x.is_number and x.is_positive):
        raise InvalidArgumentError(f"x = gT must be a positive number, got {x}")
    if not isinstance(n, int) or isinstance(n, bool):
        raise InvalidTypeError(f"n must be a non-negative integer, got {n!r}")
    n = _checks.check_count(n, "n")
    dps = _checks.check_dps(dps)
    r_value = _checks.finite_real(r, "r")
    # 1 - ρ^j U_j cancels: for x far from 1 it loses about |log10 x| digits
    # (φ near π/2 for a large x, ρ^j tiny against U_j huge for a small x)
    magnitude = abs(int(mpmath.log10(mpmath.mpf(sp.N(x, 20)))))
    if magnitude > _checks.MAX_DPS:
        raise InvalidArgumentError(
            f"x = {sp.N(x, 6)} is beyond 10^±{_checks.MAX_DPS}: out of numeric reach"
        )
    with mpmath.workdps(dps + magnitude + 10):
        xm = mpmath.mpf(sp.N(x, dps + magnitude + 15))
        rho = mpmath.sqrt(xm)
        if x == sp.Rational(1, 4):
            ratio = [mpmath.mpf(j + 1) for j in range(n)]
        else:
            phi = mpmath.acos(mpmath.mpc(1) / (2 * rho))
            ratio = [mpmath.sin((j + 1) * phi) / mpmath.sin(phi) for j in range(n)]
        values = [r_value * (1 - mpmath.re(rho**j * u)) for j, u in enumerate(ratio)]
        biggest = mpmath.mpf(_sys.float_info.max)
        for j, v in enumerate(values):
            if abs(v) > biggest:
                raise InvalidArgumentError(
                    f"θ({j}) overflows float64 (x = {sp.N(x, 6)} is an unstable loop): "
                    f"ask for fewer samples than n = {n}"
                )
        return [float(v) for v in values]


def unified_step_differences(g, T, k) -> dict[str, sp.Expr]:
    """Each branch of the exact step response minus the unified formula, simplified.

    All three are zero: that is the symbolic proof that the unified formula
    is the library's ``Piecewise`` in every regime.  In each regime the
    unified formula is first written without ``acos`` (the step a student
    does by hand):

    * ``gT > 1/4``: ``φ = atan √(4gT - 1)`` and
      ``sin((k+1)φ)/sin φ = cos kφ + sin kφ / tan φ``;
    * ``gT < 1/4``: ``ρ e^{±ψ} = (1 ± √(1 - 4gT))/2 = p_1, p_2`` (the real poles), so
      ``ρ^k sinh((k+1)ψ)/sinh ψ = (p_1^{k+1} - p_2^{k+1})/(p_1 - p_2)``;
    * ``gT = 1/4``: the limit ``(k + 1)/2^k``.

    Examples
    --------
    >>> import sympy as sp
    >>> g, T = sp.symbols('g T', positive=True); k = sp.Symbol('k', integer=True, nonnegative=True)
    >>> unified_step_differences(g, T, k)
    {'gT > 1/4': 0, 'gT < 1/4': 0, 'gT = 1/4': 0}
    """
    g = _checks.as_symbol(g, "g")
    T = _checks.as_symbol(T, "T")
    k = _checks.as_symbol(k, "k")
    from ..closed_loop import closed_loop  # noqa: PLC0415  (the pipeline under test)
    from ..step import step_response  # noqa: PLC0415

    z = sp.Dummy("z")
    x = sp.Dummy("x", positive=True)
    exact = step_response(closed_loop(g, T / (z**2 - z), z), z, k).subs(T, x / g)
    branches = {}
    for expr, cond in exact.args:
        if isinstance(cond, sp.Eq):
            branches["gT = 1/4"] = expr
        elif cond is sp.true:
            branches["gT > 1/4"] = expr
        else:
            branches["gT < 1/4"] = expr
    rho = sp.sqrt(x)
    phi = sp.atan(sp.sqrt(4 * x - 1))
    oscillating = 1 - rho**k * (sp.cos(k * phi) + sp.sin(k * phi) / sp.tan(phi))
    q = sp.sqrt(1 - 4 * x)
    p1, p2 = (1 + q) / 2, (1 - q) / 2
    real = 1 - (p1 ** (k + 1) - p2 ** (k + 1)) / (p1 - p2)
    double = 1 - (k + 1) / 2**k
    return {
        "gT > 1/4": sp.simplify(
            sp.powsimp(sp.expand(branches["gT > 1/4"] - oscillating), force=True)
        ),
        "gT < 1/4": sp.simplify(sp.expand(sp.expand_power_exp(branches["gT < 1/4"] - real))),
        "gT = 1/4": sp.simplify(branches["gT = 1/4"] - double),
    }
