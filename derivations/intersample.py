"""The continuous output of a sampled loop between the sampling instants.

The loop: reference step ``r``, error ``e(k) = r - y(kT)``, controller
``u = C(z) e``, applied ``d`` samples late through a zero-order hold to the
plant ``G(s)``.  Between ``kT`` and ``(k+1)T`` the plant is driven by the
held inputs, so ``y(kT + theta)``, ``0 <= theta < T``, is a sequence in
``k`` for each offset ``theta`` -- with the *modified z-transform*

    ``Y(z, theta) = G(z, theta) z^-d U(z)``,
    ``G(z, theta) = (1 - z^-1) Z{ h(kT + theta) }``,

``h`` the step response of ``G(s)`` (the modified z-transform: E. I. Jury,
*Theory and Application of the z-Transform Method*, Wiley 1964;
Franklin--Powell--Workman, *Digital Control of Dynamic Systems*, 3rd ed.;
Åström--Wittenmark, *Computer-Controlled Systems*, 3rd ed., on the
response between samples).  ``h`` comes from the partial fractions of
``G(s)/s`` over the explicit poles of ``G``; each term
``A t^(j-1) e^(p t)/(j-1)!`` sampled at ``t = kT + theta`` is a polynomial in
``k`` times ``(e^(pT))^k``, whose z-transform is rational.  The sequence is
then inverted exactly by :func:`~derivations.inverse_z`.  At ``theta = 0`` it
is the sampled step response.
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from .errors import InvalidArgumentError, NotExactError
from .inverse_z import inverse_z

__all__ = ["intersample_response", "modified_pulse_transfer"]


def _explicit_poles(den: sp.Expr, s: sp.Symbol) -> dict:
    """``{pole: multiplicity}`` of the plant's denominator, explicitly, or refuse."""
    poly = sp.Poly(den, s)
    poles = sp.roots(poly, s)
    if sum(poles.values()) != poly.degree():
        raise NotExactError(
            f"the poles of the plant (roots of {_checks.shorten(poly.as_expr())} = 0) have no "
            "explicit closed form here (degree >= 3 with symbols, or an irreducible quintic); "
            "substitute numbers for the plant's symbols, or use the sampled response "
            "(derivations.step_response) at the sampling instants"
        )
    return poles


def _pair_sign(p: sp.Expr) -> int:
    """+1 / -1 for a numeric pole of a complex pair above / below the real axis, else 0."""
    if p.free_symbols or not p.has(sp.I):
        return 0
    im = sp.im(p)
    return 0 if im == 0 else (1 if sp.N(im, 30) > 0 else -1)


def _z_of_power_geometric(m: int, a: sp.Expr, z: sp.Symbol) -> sp.Expr:
    """``Z{k^m a^k} = (-z d/dz)^m z/(z - a)``."""
    F = z / (z - a)
    for _ in range(m):
        F = sp.together(-z * sp.diff(F, z))
    return F


def modified_pulse_transfer(G, s, z, T, theta):
    """``G(z, theta) = (1 - z^-1) Z{h(kT + theta)}``: the ZOH plant seen at ``kT + theta``.

    ``h`` is the step response of ``G(s)``; ``theta`` the offset in
    ``[0, T)``.  At ``theta = 0`` this is the ZOH pulse transfer function.

    See Also
    --------
    intersample_response : The output between samples from it.
    zoh_discretize : The pulse transfer function at the samples.

    Examples
    --------
    >>> import sympy as sp
    >>> s, z = sp.symbols('s z'); T, th = sp.symbols('T theta', positive=True)
    >>> sp.factor(modified_pulse_transfer(1 / s, s, z, T, th))
    (T + theta*z - theta)/(z - 1)
    """
    s = _checks.as_symbol(s, "s")
    z = _checks.as_symbol(z, "z")
    theta = _checks.as_symbol(theta, "theta")
    G = _checks.exact(G, "G")
    T = _checks.check_period(_checks.exact(T, "T"))
    num, den = sp.fraction(sp.together(G))
    if not (num.is_polynomial(s) and den.is_polynomial(s)) or not den.has(s) and not num.has(s):
        raise InvalidArgumentError(f"G = {_checks.shorten(G)} is not a rational function of {s}")
    if sp.degree(num, s) > sp.degree(den, s):
        raise InvalidArgumentError(f"G = {_checks.shorten(G)} is improper")
    poles = _explicit_poles(den * s, s)  # of the step response's transform num/(den s)
    lead = sp.Poly(den * s, s).LC()
    k_terms = []
    zr = sp.Dummy("z", real=True)
    for p, mult in poles.items():
        pair = _pair_sign(p)
        if pair == -1:
            continue  # the conjugate of a pole already taken, in real form
        # Laurent coefficients at p: A_j of A_j/(s - p)^j, j = 1..mult, from
        # num / (lead prod_{q != p} (s - q)^m_q) -- the denominator written by its roots
        others = sp.Mul(*((s - q) ** m for q, m in poles.items() if q != p))
        core = num / (lead * others)
        for j in range(1, mult + 1):
            A = sp.diff(core, s, mult - j).subs(s, p) / sp.factorial(mult - j)
            A = sp.radsimp(sp.cancel(sp.expand(A)))
            if A == 0:
                continue
            a = sp.exp(p * T)
            shift = sp.exp(p * theta)
            for m in range(j):
                c = sp.binomial(j - 1, m) * T**m * theta ** (j - 1 - m) / sp.factorial(j - 1)
                term = A * shift * c * _z_of_power_geometric(m, a, z)
                if pair == 1:  # term + its conjugate = 2 Re(term) for real z, T, theta
                    term = 2 * sp.re(sp.expand_complex(term.subs(z, zr))).subs(zr, z)
                k_terms.append(term)
    return sp.together(sp.Add(*k_terms) * (z - 1) / z)


def intersample_response(G, s, C, z, T, k, theta, *, delay: int = 0, r=1, form: str = "auto"):
    """Exact ``y(kT + theta)``, ``0 <= theta < T``, of the sampled unity-feedback loop.

    Parameters
    ----------
    G : Expr
        The plant, a proper rational function of ``s`` with explicit poles
        (symbolic time constants allowed).
    s : Symbol
    C : Expr
        The controller, a rational function of ``z``.
    z : Symbol
    T : Expr
        The sampling period.
    k : Symbol
        The sample index (``integer=True, nonnegative=True``).
    theta : Symbol
        The offset after ``kT``; the result holds for ``0 <= theta < T``
        (declare it ``nonnegative=True``).
    delay : int
        Computation delay ``d`` in samples: ``u(k)`` is applied at ``(k+d)T``.
    r : Expr
        The reference step's height.
    form : {"auto", "radicals", "roots"}
        As for :func:`~derivations.inverse_z`.

    Returns
    -------
    Expr
        ``y(kT + theta)`` as a function of ``k`` and ``theta`` (a ``Piecewise``
        over the regimes when the closed-loop poles depend on parameters).
        At ``theta = 0`` it is the sampled response
        ``step_response(closed_loop(C, zoh_discretize(G, s, z, T, delay), z), z, k)``.
        For ``G = 1/s`` it is linear in ``theta``; for ``K/(s(tau s + 1))``
        it holds ``exp(-theta/tau)``.

    Raises
    ------
    NotExactError
        If the plant's poles have no explicit form (the message names the
        alternative).

    See Also
    --------
    modified_pulse_transfer : The transform it inverts.
    step_response : The same response at the sampling instants.

    Examples
    --------
    >>> import sympy as sp
    >>> s, z = sp.symbols('s z'); k = sp.Symbol('k', integer=True, nonnegative=True)
    >>> th = sp.Symbol('theta', nonnegative=True)
    >>> y = intersample_response(1 / s, s, sp.Rational(1, 2), z, 1, k, th)   # gT = 1/2
    >>> y
    1 + (theta - 2)/(2*2**k)
    """
    s = _checks.as_symbol(s, "s")
    z = _checks.as_symbol(z, "z")
    k = _checks.as_symbol(k, "k")
    theta = _checks.as_symbol(theta, "theta")
    d = _checks.check_delay(delay)
    C = _checks.exact(C, "C")
    _checks.check_contains(C, z, "C")
    r = _checks.exact(r, "r")
    Gm = modified_pulse_transfer(G, s, z, T, theta)
    G0 = Gm.subs(theta, 0)
    loop = C * G0 / z**d
    U = C * r * z / (z - 1) / (1 + loop)
    return inverse_z(sp.together(Gm / z**d * U), z, k, form=form)
