"""Discrete controllers: PI/PID forms, s-to-z maps, deadbeat and pole placement.

* :func:`discrete_pid` -- ``Kp + Ki I(z) + Kd D(z)`` with the integral and
  derivative by backward differences (``s -> (z - 1)/(T z)``), forward
  differences (``s -> (z - 1)/T``) or Tustin (``s -> 2 (z - 1)/(T (z + 1))``)
  (Ogata, *Discrete-Time Control Systems*, 2nd ed., §3-6; Åström--Wittenmark
  §8.3).  The brief's PI ``Kp + Ki T z/(z - 1)`` is the backward form.
* :func:`c2d` -- ``C(s)`` to ``C(z)``: ``"tustin"`` (optionally prewarped at
  ``w``: ``s -> w/tan(wT/2) (z - 1)/(z + 1)``), ``"matched"`` pole--zero
  (``z = e^{sT}``; gain matched at low frequency), ``"foh"`` (the triangle
  hold ``(z - 1)^2/(T z) Z[C(s)/s^2]``), ``"zoh"``, ``"backward"``,
  ``"forward"`` (Franklin--Powell--Workman, *Digital Control of Dynamic
  Systems*, 3rd ed., §6.2--6.3).
* :func:`lead_lag` -- ``K (s + a)/(s + b)`` through :func:`c2d`.
* :func:`deadbeat` -- the minimal-time controller for a step (Ogata §4-6,
  ripple-free design).
* :func:`place_gains`, :func:`poles_from_damping` -- exact gains of a fixed
  controller structure for given closed-loop poles (or ``zeta``, ``w_n``
  through ``z = e^{sT}``).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import _checks
from ._constants import certified_sign
from .closed_loop import characteristic_polynomial, closed_loop
from .errors import InvalidArgumentError, NotExactError
from .stability import is_schur_stable
from .zoh import zoh_discretize

__all__ = [
    "DeadbeatDesign",
    "c2d",
    "deadbeat",
    "discrete_pi",
    "discrete_pid",
    "lead_lag",
    "place_gains",
    "poles_from_damping",
]

_FORMS = ("backward", "forward", "tustin")
_METHODS = ("tustin", "matched", "foh", "zoh", "backward", "forward")


def _s_of_z(form: str, z: sp.Symbol, T: sp.Expr) -> sp.Expr:
    if form == "backward":
        return (z - 1) / (T * z)
    if form == "forward":
        return (z - 1) / T
    if form == "tustin":
        return 2 * (z - 1) / (T * (z + 1))
    raise InvalidArgumentError(f"form must be one of {', '.join(_FORMS)}, got {form!r}")


def _tidy(expr: sp.Expr, z: sp.Symbol) -> sp.Expr:
    num, den = sp.fraction(sp.cancel(sp.together(expr)))
    lc = sp.Poly(den, z).LC()
    return sp.expand(num / lc) / sp.expand(den / lc)


def discrete_pid(Kp, Ki, Kd, T, z, form: str = "backward") -> sp.Expr:
    """``Kp + Ki/s + Kd s`` with ``s`` replaced by the difference ``form``.

    Parameters
    ----------
    Kp, Ki, Kd : Expr
        Gains (numbers or symbols).
    T : Expr
        Sampling period.
    z : Symbol
    form : {"backward", "forward", "tustin"}
        The forward form of a derivative is not causal: ``Kd`` must be 0.

    See Also
    --------
    discrete_pi : Without the derivative term.
    c2d : Any s-domain controller mapped to z.
    place_gains : Gains for given closed-loop poles.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); T, Kp, Ki = sp.symbols('T K_p K_i', positive=True)
    >>> discrete_pid(Kp, Ki, 0, T, z)
    (K_i*T*z + K_p*z - K_p)/(z - 1)
    """
    z = _checks.as_symbol(z, "z")
    T = _checks.check_period(_checks.exact(T, "T"))
    Kp, Ki, Kd = (_checks.exact(v, name) for v, name in ((Kp, "Kp"), (Ki, "Ki"), (Kd, "Kd")))
    if form == "forward" and Kd != 0:
        raise InvalidArgumentError(
            "form='forward' with Kd != 0: a forward-difference derivative (z - 1)/T is not "
            "causal; use form='backward' or 'tustin'"
        )
    s_z = _s_of_z(form, z, T)
    return _tidy(Kp + Ki / s_z + Kd * s_z, z)


def discrete_pi(Kp, Ki, T, z, form: str = "backward") -> sp.Expr:
    """``Kp + Ki I(z)``: ``I = T z/(z - 1)`` (backward), ``T/(z - 1)``, ``T (z + 1)/(2 (z - 1))``.

    See Also
    --------
    discrete_pid : With a derivative term.
    stable_region : The stable (Kp, Ki) region.
    c2d : Any s-domain controller mapped to z.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); T = sp.Symbol('T', positive=True)
    >>> discrete_pi(1, 1, T, z, form="tustin")
    (T*z/2 + T/2 + z - 1)/(z - 1)
    """
    return discrete_pid(Kp, Ki, 0, T, z, form)


def _low_frequency(N: sp.Poly, D: sp.Poly, var: sp.Symbol) -> tuple[int, sp.Expr]:
    """``(k, c)`` with ``N/D ~ c var^(-k)`` near ``var = 0``."""
    k, x = 0, sp.Poly(var, var)
    while D.eval(0) == 0:
        D, k = D.exquo(x), k + 1
    while N.eval(0) == 0:
        N, k = N.exquo(x), k - 1
    return k, N.eval(0) / D.eval(0)


def _matched(C, s, z, T, infinite_zeros: int) -> sp.Expr:
    num, den = sp.fraction(sp.cancel(sp.together(C)))
    N, D = sp.Poly(num, s), sp.Poly(den, s)
    if N.free_symbols - {s} or D.free_symbols - {s}:
        raise NotExactError(
            "matched pole-zero mapping needs the poles and zeros of C(s): substitute numbers "
            "for its symbols (or use method='tustin', which is exact for symbols)"
        )
    relative = D.degree() - N.degree()
    if not 0 <= infinite_zeros <= relative:
        raise InvalidArgumentError(
            f"infinite_zeros = {infinite_zeros} must lie in 0..{relative} (the relative degree)"
        )
    zeros, poles = sp.roots(N, multiple=True), sp.roots(D, multiple=True)
    if len(zeros) != N.degree() or len(poles) != D.degree():
        raise NotExactError(
            "the poles or zeros of C(s) have no closed form; use method='tustin' or 'zoh'"
        )
    # C(s) ~ c_s s^-k near s = 0; with z = e^{sT}, (z - 1) ~ s T: the gain matches c_s there
    k, c_s = _low_frequency(N, D, s)
    zero_factors, zero_at_one = _mapped_factors(zeros, z, T)
    pole_factors, pole_at_one = _mapped_factors(poles, z, T)
    c_z = sp.Integer(2) ** infinite_zeros * zero_at_one / pole_at_one
    gain = sp.factor_terms(c_s * T**k / c_z)
    return gain * sp.Mul(*zero_factors) * (z + 1) ** infinite_zeros / sp.Mul(*pole_factors)


def _mapped_factors(roots: list, z: sp.Symbol, T: sp.Expr) -> tuple[list, sp.Expr]:
    """The factors ``z - e^{rT}`` of the mapped roots (a conjugate pair as one real quadratic),
    and the product of ``1 - e^{rT}`` over the roots other than ``r = 0`` (each pair real too)."""
    factors, at_one, left = [], sp.Integer(1), list(roots)
    while left:
        r = left.pop(0)
        a, b = sp.re(r), sp.im(r)
        if b != 0 and sp.conjugate(r) in left:
            left.remove(sp.conjugate(r))
            c = 2 * sp.exp(a * T) * sp.cos(b * T)
            factors.append(z**2 - c * z + sp.exp(2 * a * T))
            at_one *= 1 - c + sp.exp(2 * a * T)
            continue
        factors.append(z - sp.exp(r * T))
        if r != 0:
            at_one *= 1 - sp.exp(r * T)
    return factors, at_one


def c2d(
    C,
    s,
    z,
    T,
    method: str = "tustin",
    *,
    prewarp_frequency=None,
    infinite_zeros: int = 0,
) -> sp.Expr:
    """Map a continuous controller ``C(s)`` to ``C(z)``.

    Parameters
    ----------
    C : Expr
        A proper rational function of ``s``.
    s, z : Symbol
    T : Expr
        Sampling period.
    method : {"tustin", "matched", "foh", "zoh", "backward", "forward"}
    prewarp_frequency : Expr, optional
        Tustin only: the frequency ``w`` (rad/s) at which ``C(e^{i w T})``
        equals ``C(i w)``.
    infinite_zeros : int
        Matched only: how many zeros at ``s = oo`` to place at ``z = -1``
        (0 as python-control does; Franklin--Powell--Workman place all but
        one, or all).

    See Also
    --------
    zoh_discretize : The ZOH pulse transfer function of a plant.
    lead_lag : A lead or lag compensator mapped to z.
    discrete_pid : PID in its discrete forms.

    Notes
    -----
    Matched: every pole and zero ``p`` goes to ``e^{pT}``; the gain makes
    ``C(z)`` agree with ``C(s)`` at low frequency: ``s^k C(s)`` at ``s = 0``
    equals ``((z - 1)/T)^k C(z)`` at ``z = 1``, ``k`` the number of poles at
    the origin (the DC gain when ``k = 0``; python-control returns nan when
    ``k > 0``).  FOH is the triangle hold ``(z - 1)/T`` times the ZOH of
    ``C(s)/s`` (Franklin--Powell--Workman §6.3.2).

    Examples
    --------
    >>> import sympy as sp
    >>> s, z = sp.symbols('s z'); T = sp.Symbol('T', positive=True)
    >>> c2d(1/s, s, z, T)
    (T*z/2 + T/2)/(z - 1)
    >>> c2d((s + 1)/s, s, z, sp.log(2), "matched")
    2*(z - 1/2)*log(2)/(z - 1)
    """
    s = _checks.as_symbol(s, "s")
    z = _checks.as_symbol(z, "z")
    T = _checks.check_period(_checks.exact(T, "T"))
    C = _checks.exact(C, "C")
    num, den = _checks.as_rational_function(C, s, "C") if s in C.free_symbols else (None, None)
    if num is not None and den is not None and num.degree() > den.degree():
        raise InvalidArgumentError(f"C = {C} is improper: it has no causal discrete equivalent")
    if method not in _METHODS:
        raise InvalidArgumentError(f"method must be one of {', '.join(_METHODS)}, got {method!r}")
    if prewarp_frequency is not None and method != "tustin":
        raise InvalidArgumentError("prewarp_frequency applies to method='tustin' only")
    if s not in C.free_symbols:
        return C
    if method == "tustin":
        if prewarp_frequency is None:
            scale = 2 / T
        else:
            w = _checks.exact(prewarp_frequency, "prewarp_frequency")
            if w.is_number and not w.is_positive:
                raise InvalidArgumentError(f"prewarp_frequency must be positive, got {w}")
            nyquist = sp.pi / T
            beyond = sp.simplify(w - nyquist)
            if beyond.is_nonnegative or (w.is_number and T.is_number and not (w < nyquist)):
                raise InvalidArgumentError(
                    f"prewarp_frequency = {w} rad/s is not below the Nyquist frequency "
                    f"pi/T = {nyquist} rad/s: tan(w T/2) is infinite there and changes sign "
                    "beyond it, so the prewarped map would be wrong"
                )
            scale = w / sp.tan(w * T / 2)
        return _tidy(C.subs(s, scale * (z - 1) / (z + 1)), z)
    if method in ("backward", "forward"):
        return _tidy(C.subs(s, _s_of_z(method, z, T)), z)
    if method == "zoh":
        return zoh_discretize(C, s, z, T)
    if method == "foh":
        return _tidy((z - 1) / T * zoh_discretize(C / s, s, z, T), z)
    return _matched(C, s, z, T, infinite_zeros)


def lead_lag(K, zero, pole, T, z, method: str = "tustin", **options) -> sp.Expr:
    """``K (s + zero)/(s + pole)`` mapped by :func:`c2d` (a lead when ``zero < pole``).

    See Also
    --------
    c2d : The maps it uses.
    discrete_pid : PID in its discrete forms.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z')
    >>> lead_lag(1, 1, 10, sp.Rational(1, 10), z)
    (7*z/10 - 19/30)/(z - 1/3)
    """
    s = sp.Dummy("s")
    K, zero, pole = (_checks.exact(v, n) for v, n in ((K, "K"), (zero, "zero"), (pole, "pole")))
    return c2d(K * (s + zero) / (s + pole), s, z, T, method, **options)


# --- deadbeat -------------------------------------------------------------


@dataclass(frozen=True)
class DeadbeatDesign:
    """A deadbeat design: controller, closed loop, and the samples to settle.

    ``H = C G/(1 + C G)`` is ``B(z)/(B(1) z^N)`` (ripple-free) or ``z^-r``
    (minimal prototype); ``U`` is the control signal's transfer ``U/R``;
    after ``output_settles`` samples the output equals the step exactly and
    after ``control_settles`` samples the control signal is constant
    (``None`` if it never is: a minimal prototype that cancels plant zeros
    rings between the samples).
    """

    C: sp.Expr
    closed_loop: sp.Expr
    control: sp.Expr
    output_settles: int
    control_settles: int | None


def _fir_length(F: sp.Expr, z: sp.Symbol) -> int | None:
    """``N`` if ``F = P(z)/z^N`` is a polynomial in ``z^-1`` (its last power), else None."""
    num, den = sp.fraction(sp.cancel(sp.together(F)))
    D = sp.Poly(den, z)
    if len(D.terms()) != 1:
        return None
    N = sp.Poly(num, z)
    return D.degree() - min(m[0] for m in N.monoms())


def deadbeat(G, z, input: str = "step", *, ripple_free: bool = True) -> DeadbeatDesign:
    """Deadbeat controller for a step: the output reaches it exactly in finite time.

    With ``G = B(z)/A(z)`` (``n = deg A``) the ripple-free design asks for
    ``H = B(z)/(B(1) z^n)``: ``C = A/(B(1) z^n - B)``, the control
    ``U/R = A/(B(1) z^n)`` is a polynomial in ``z^-1``, so ``u`` is constant
    after ``n`` samples and the output has no ripple between samples.  The
    minimal prototype ``H = z^-r`` (``r`` the relative degree) settles in
    ``r`` samples but cancels the plant's zeros, so it needs them inside the
    unit circle.  Both cancel the plant's poles: they must lie inside the
    unit circle or at ``z = 1``.

    See Also
    --------
    place_gains : Gains for given closed-loop poles.
    closed_loop : The loop it designs.
    step_response : Its exact response.

    Notes
    -----
    Ogata, *Discrete-Time Control Systems*, 2nd ed., §4-6 (deadbeat response;
    ripple-free design); Åström--Wittenmark §5.4.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); T = sp.Symbol('T', positive=True)
    >>> d = deadbeat(T/(z*(z - 1)), z)
    >>> d.C, d.closed_loop, d.output_settles
    (z/(T*(z + 1)), z**(-2), 2)
    """
    z = _checks.as_symbol(z, "z")
    if input != "step":
        raise InvalidArgumentError(f"input must be 'step' (the only input designed), got {input!r}")
    num, den = _checks.as_rational_function(_checks.exact(G, "G"), z, "G")
    if num.is_zero:
        raise InvalidArgumentError("G is zero: nothing to control")
    n, m = den.degree(), num.degree()
    if m > n:
        raise InvalidArgumentError(f"G = {G} is improper in z (not causal)")
    _check_cancellable(den, z, "pole")
    B1 = num.eval(1)
    if B1 == 0:
        raise InvalidArgumentError("G has a zero at z = 1: no controller makes a step deadbeat")
    A, B = den.as_expr(), num.as_expr()
    if ripple_free:
        # H = B/(B(1) z^n), C = A/(B(1) z^n - B), U/R = A/(B(1) z^n)
        C_num, C_den = _cancel_integrator(den, sp.Poly(B1 * z**n - B, z), z)
        control = A / (B1 * z**n)
        output = n
    else:
        _check_cancellable(num, z, "zero", allow_one=False)
        # H = z^(m - n), C = A/(B (z^(n-m) - 1)), U/R = A/(B z^(n-m))
        C_num, C_den = _cancel_integrator(den, num * sp.Poly(z ** (n - m) - 1, z), z)
        control = A / (B * z ** (n - m))
        output = n - m
    C = C_num / C_den
    loop = closed_loop(C, G, z)
    settles = _fir_length(control, z)
    return DeadbeatDesign(C, loop, control, output, settles)


def _cancel_integrator(num: sp.Poly, den: sp.Poly, z: sp.Symbol) -> tuple[sp.Expr, sp.Expr]:
    """Divide out the common factors ``z - 1`` (remainders certified zero), monic denominator."""
    one = sp.Poly(z - 1, z)
    while num.degree() > 0 and den.degree() > 0:
        (qn, rn), (qd, rd) = num.div(one), den.div(one)
        if certified_sign(rn.as_expr()) != 0 or certified_sign(rd.as_expr()) != 0:
            break
        num, den = qn, qd
    lead = den.LC()
    return sp.expand(num.as_expr() / lead), sp.expand(den.as_expr() / lead)


def _check_cancellable(poly: sp.Poly, z: sp.Symbol, what: str, allow_one: bool = True) -> None:
    """Refuse a design that cancels a root on or outside the unit circle (``z = 1`` aside).

    Decided exactly or by certified interval arithmetic
    (:func:`derivations.is_schur_stable`); symbolic coefficients are the
    caller's statement that the roots are inside (documented).
    """
    if poly.free_symbols - {z}:
        return
    rest = poly
    one = sp.Poly(z - 1, z)
    while allow_one and rest.degree() > 0:
        quotient, remainder = rest.div(one)
        if certified_sign(remainder.as_expr()) != 0:
            break
        rest = quotient
    if rest.degree() < 1:
        return
    if not is_schur_stable(rest.all_coeffs()):
        raise InvalidArgumentError(
            f"G has a {what} on or outside the unit circle (a root of {rest.as_expr()}): a "
            "deadbeat controller that cancels it is not internally stable; this design does "
            "not handle it"
        )


# --- pole placement ---------------------------------------------------------


def poles_from_damping(zeta, omega_n, T) -> tuple[sp.Expr, sp.Expr]:
    """The z-plane pair ``e^{sT}``, ``s = -zeta w_n +- i w_n sqrt(1 - zeta^2)`` (``0 <= zeta < 1``).

    See Also
    --------
    place_gains : Gains that put the poles there.

    Examples
    --------
    >>> import sympy as sp
    >>> poles_from_damping(0, 1, sp.pi)
    (-1, -1)
    """
    zeta = _checks.exact(zeta, "zeta")
    omega_n = _checks.exact(omega_n, "omega_n")
    T = _checks.check_period(_checks.exact(T, "T"))
    if zeta.is_number and not (0 <= zeta < 1):
        raise InvalidArgumentError(f"zeta must lie in [0, 1) for a complex pair, got {zeta}")
    decay = sp.exp(-zeta * omega_n * T)
    angle = omega_n * sp.sqrt(1 - zeta**2) * T
    return (
        decay * (sp.cos(angle) + sp.I * sp.sin(angle)),
        decay * (sp.cos(angle) - sp.I * sp.sin(angle)),
    )


def place_gains(C, G, z, gains, poles) -> dict:
    """Exact gains of the controller ``C`` (symbols ``gains``) that give the closed-loop ``poles``.

    The characteristic polynomial of ``C G`` (degree ``n``) must equal
    ``prod (z - p)`` over ``poles`` (``n`` of them, conjugates in pairs):
    ``n`` equations in the gains, solved exactly.  Refused when the
    structure cannot reach those poles (no solution) or leaves them free.

    See Also
    --------
    poles_from_damping : Poles in z for a damping ratio and natural frequency.
    deadbeat : All poles at the origin.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); Kp, Ki = sp.symbols('K_p K_i'); T = sp.Rational(1, 10)
    >>> C = discrete_pi(Kp, Ki, T, z)
    >>> place_gains(C, T/(z - 1), z, [Kp, Ki], [sp.Rational(1, 2), sp.Rational(1, 2)])
    {K_i: 25, K_p: 15/2}
    """
    z = _checks.as_symbol(z, "z")
    gains = [_checks.as_symbol(k, "gains") for k in gains]
    poles = [_checks.exact(p, "poles") for p in poles]
    P = sp.Poly(characteristic_polynomial(C, G, z), z)
    if P.degree() != len(poles):
        raise InvalidArgumentError(
            f"the closed loop has {P.degree()} poles ({P.as_expr()}); give that many, got "
            f"{len(poles)}"
        )
    product = sp.Poly(sp.expand(sp.Mul(*(z - p for p in poles))), z)
    target = sp.Poly([sp.expand(sp.expand_complex(c)) for c in product.all_coeffs()], z)
    if any(c.has(sp.I) for c in target.all_coeffs()):
        raise InvalidArgumentError(f"the poles {poles} must come in conjugate pairs")
    lead = P.LC()
    equations = [sp.expand(c * 1 - lead * t) for c, t in zip(P.all_coeffs(), target.all_coeffs())]
    solutions = sp.solve(equations, gains, dict=True)
    if not solutions:
        raise InvalidArgumentError(
            f"no gains {gains} give the poles {poles}: the structure cannot place them"
        )
    if len(solutions) > 1 or set(solutions[0]) != set(gains):
        raise InvalidArgumentError(
            f"the poles do not determine the gains {gains} uniquely: {solutions}"
        )
    return {k: sp.simplify(v) for k, v in solutions[0].items()}
