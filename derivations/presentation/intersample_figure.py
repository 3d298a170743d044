"""The sampled loop's continuous angle, drawn as it is: a curve between the samples.

:func:`sampled_response` evaluates the exact response of
:func:`derivations.intersample_response` -- ``y(kT + theta)`` for every
sample ``k`` and offset ``0 <= theta <= T`` -- on a fine grid, and the held
plant input (the zero-order hold's staircase) from the exact ``u(k)``.  The
closed forms are turned into NumPy functions once (``lambdify``), so a
figure of a few hundred samples takes a fraction of a second after the
derivation; a ``RootSum`` (the sum over the roots of a cubic or quartic
characteristic polynomial) is expanded over its roots computed to 30
digits first.  :func:`plot_sampled_response` draws the result in the
house convention: the continuous angle ``theta(t)`` as a curve, the samples
``theta(k)`` as markers at ``t = kT``, and the held voltage -- the only
staircase -- on a second axes when one is given.

The loop is :func:`derivations.intersample_response`'s: reference step
``r``, error ``e(k) = r - y(kT)``, controller ``u = C(z) e``, applied
``delay`` samples late through a zero-order hold to the plant ``G(s)``.
The report's loop (plant ``1/s``, gain ``g``, one sample of delay) is
``G = 1/s``, ``C = g``, ``delay = 1``; the motor with a mechanical time
constant is ``G = K/(s (tau s + 1))``.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import matplotlib.pyplot as plt
>>> import sympy as sp
>>> s, z = sp.symbols("s z")
>>> resp = sampled_response(1 / s, s, 3, z, sp.Rational(1, 10), delay=1, samples=30)
>>> fig, (ax, ax_u) = plt.subplots(2, 1, sharex=True)
>>> artists = plot_sampled_response(ax, resp, u_ax=ax_u)
>>> round(float(resp.y_k[2]), 9), round(float(resp.u[1]), 9)  # theta(2T) = gT; u over [T, 2T) = g
(0.3, 3.0)
>>> plt.close(fig)
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath
import numpy as np
import sympy as sp

from .. import _checks
from ..errors import InvalidArgumentError
from ..intersample import intersample_response
from ..inverse_z import inverse_z
from ..zoh import zoh_discretize

__all__ = [
    "SampledResponse",
    "sampled_response",
    "fractional_sampled_response",
    "plot_sampled_response",
]

_DIGITS = 30  # digits of the roots a RootSum is expanded over


@dataclass(frozen=True)
class SampledResponse:
    """A sampled loop's response, evaluated from the exact closed forms.

    Attributes
    ----------
    t, y : ndarray
        The continuous output ``y(t)`` on a grid of ``per_sample + 1`` points in
        every sample period ``[kT, (k+1)T]`` (each period's last point is its
        limit from the left, so a jump of a biproper plant shows as a vertical
        step); ``len(t) == samples * (per_sample + 1)``.
    t_k, y_k : ndarray
        The sampling instants ``kT`` and the samples ``y(kT)``, ``k = 0 .. samples``.
    u : ndarray
        The held plant input over ``[kT, (k+1)T)``, ``k = 0 .. samples - 1``:
        the controller output ``u(k - delay)``, zero before the first one arrives
        (with ``u_offset`` > 0: over ``[kT + u_offset, (k+1)T + u_offset)``).
    period : float
        ``T``.
    delay : int
        The computation delay in whole samples.
    u_offset : float
        The fraction of the delay in seconds, ``lam T`` of
        :func:`fractional_sampled_response` (0 for a whole-sample delay).
    """

    t: np.ndarray
    y: np.ndarray
    t_k: np.ndarray
    y_k: np.ndarray
    u: np.ndarray
    period: float
    delay: int
    u_offset: float = 0.0

    @property
    def u_edges(self) -> np.ndarray:
        """The times bounding the held input's steps: ``kT`` (plus ``u_offset``)."""
        return np.arange(len(self.u) + 1) * self.period + self.u_offset


def _expand_root_sums(expr: sp.Expr) -> sp.Expr:
    """Every ``RootSum`` as the explicit sum over its roots, computed to 30 digits."""
    sums = {}
    for rs in expr.atoms(sp.RootSum):
        poly = sp.Poly(rs.poly.as_expr(), rs.poly.gens[0])
        with mpmath.workdps(_DIGITS + 20):
            coeffs = [mpmath.mpmathify(sp.N(c, _DIGITS + 20)) for c in poly.all_coeffs()]
            roots = mpmath.polyroots(coeffs, maxsteps=400, extraprec=200)
        sums[rs] = sp.Add(
            *(
                rs.fun(sp.Float(mpmath.re(r), _DIGITS) + sp.I * sp.Float(mpmath.im(r), _DIGITS))
                for r in roots
            )
        )
    return expr.xreplace(sums) if sums else expr


def _numpy_function(expr: sp.Expr, args: tuple):
    """``expr`` of ``args`` as a NumPy function returning real floats."""
    expr = _expand_root_sums(expr)
    expr = expr.replace(
        lambda e: isinstance(e, sp.KroneckerDelta),
        lambda e: sp.Piecewise((1, sp.Eq(e.args[0], e.args[1])), (0, True)),
    )
    # integers beyond float range of exactness (from decimal inputs) become 30-digit floats:
    # NumPy cannot take sqrt/exp of a Python int that does not fit in 64 bits
    big = {q: sp.Float(q, _DIGITS) for q in expr.atoms(sp.Rational) if max(abs(q.p), q.q) > 2**53}
    expr = expr.xreplace(big) if big else expr
    free = expr.free_symbols - set(args)
    if free:
        raise InvalidArgumentError(
            f"the response still depends on {sorted(map(str, free))}: substitute numbers for "
            "every parameter of the plant and the controller before drawing it"
        )
    f = sp.lambdify(args, expr, "numpy")

    def evaluate(*values):
        out = np.asarray(f(*values), dtype=complex)
        return np.broadcast_to(out.real, np.broadcast(*values).shape).astype(float)

    return evaluate


def sampled_response(
    G,
    s,
    C,
    z,
    T,
    *,
    delay: int = 1,
    r=1,
    samples: int = 30,
    per_sample: int = 24,
) -> SampledResponse:
    """Evaluate the exact response of the sampled loop between and at the samples.

    Parameters
    ----------
    G : Expr
        The plant, a proper rational function of ``s`` with numeric
        coefficients and explicit poles (``1/s``, ``K/(s (tau s + 1))``, ...).
    s : Symbol
    C : Expr
        The controller, a rational function of ``z`` with numeric coefficients
        (a number for proportional control, the report's gain ``g``).
    z : Symbol
    T : number
        The sampling period (a float is read as the decimal it prints as).
    delay : int
        Computation delay in samples (the report: 1).
    r : number
        The reference step's height (the output is in its unit).
    samples : int
        How many sample periods to evaluate, ``k = 0 .. samples - 1``.
    per_sample : int
        Grid intervals per sample period for the curve.

    Returns
    -------
    SampledResponse
        ``t, y`` (the curve), ``t_k, y_k`` (the samples) and ``u`` (the held input).

    Raises
    ------
    InvalidArgumentError
        If a parameter other than ``s`` and ``z`` is left symbolic, or
        ``samples``/``per_sample`` is not a positive integer.
    NotExactError
        If the plant's poles have no explicit form.

    See Also
    --------
    derivations.intersample_response : The exact closed form evaluated here.
    plot_sampled_response : Draws the result.

    Notes
    -----
    The curve is the modified z-transform's inverse (E. I. Jury, *Theory and
    Application of the z-Transform Method*, 1964; Franklin--Powell--Workman,
    *Digital Control of Dynamic Systems*, 3rd ed., the response between
    samples), evaluated in floating point from the closed form.

    Examples
    --------
    >>> import sympy as sp
    >>> s, z = sp.symbols("s z")
    >>> resp = sampled_response(1 / s, s, 5, z, sp.Rational(1, 10), delay=1, samples=4, per_sample=2)
    >>> resp.y_k.round(6).tolist()          # gT = 1/2: 0, 0, 0.5, 1, 1.25
    [0.0, 0.0, 0.5, 1.0, 1.25]
    >>> resp.y[:6].round(6).tolist()        # periods 0 and 1 at theta = 0, T/2, T: linear
    [0.0, 0.0, 0.0, 0.0, 0.25, 0.5]
    """
    for name, value in (("samples", samples), ("per_sample", per_sample)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise InvalidArgumentError(f"{name} must be a positive integer, not {value!r}")
    s = _checks.as_symbol(s, "s")
    z = _checks.as_symbol(z, "z")
    d = _checks.check_delay(delay)
    T = _checks.check_period(_checks.exact(T, "T"))
    C = _checks.exact(C, "C")
    r = _checks.exact(r, "r")
    k = sp.Dummy("k", integer=True, nonnegative=True)
    theta = sp.Dummy("theta", nonnegative=True)
    y = intersample_response(G, s, C, z, T, k, theta, delay=d, r=r)
    G0 = zoh_discretize(G, s, z, T)
    held = sp.together(C * r * z / (z - 1) / (1 + C * G0 / z**d) / z**d)  # u(k - d)
    u = inverse_z(held, z, k)

    f_y = _numpy_function(y, (k, theta))
    f_u = _numpy_function(u, (k,))
    Tf = float(T)
    ks = np.arange(samples, dtype=float)
    offsets = np.linspace(0.0, Tf, per_sample + 1)
    K, TH = np.meshgrid(ks, offsets, indexing="ij")
    t = (K * Tf + TH).ravel()
    curve = f_y(K, TH).ravel()
    k_all = np.arange(samples + 1, dtype=float)
    y_k = f_y(k_all, np.zeros_like(k_all))
    return SampledResponse(
        t=t,
        y=curve,
        t_k=k_all * Tf,
        y_k=y_k,
        u=f_u(ks),
        period=Tf,
        delay=d,
    )


def _mp_series(F, z, n: int) -> list:
    """``f(0 .. n-1)`` of ``F(z) = sum f(k) z^-k`` by long division at 30 digits."""
    num, den = (sp.Poly(p, z).all_coeffs() for p in sp.fraction(sp.cancel(sp.together(F))))
    if len(num) > len(den):
        raise InvalidArgumentError("the response is not causal (improper in z)")
    with mpmath.workdps(_DIGITS):
        num = [mpmath.mpf(0)] * (len(den) - len(num)) + [
            mpmath.mpmathify(sp.N(c, _DIGITS)) for c in num
        ]
        den = [mpmath.mpmathify(sp.N(c, _DIGITS)) for c in den]
        rem, out = num + [mpmath.mpf(0)] * n, []
        for i in range(n):
            q = rem[i] / den[0]
            out.append(float(q))
            for j, d in enumerate(den):
                rem[i + j] -= q * d
    return out


def fractional_sampled_response(
    G,
    s,
    C,
    z,
    T,
    lam,
    *,
    r=1,
    samples: int = 30,
    per_sample: int = 24,
) -> SampledResponse:
    r"""The exact response of the loop whose computation delay is ``lam T``, ``0 <= lam <= 1``.

    The controller output ``u(k)``, computed from ``e(k) = r - y(kT)``, is
    applied at ``kT + lam T`` and held until the next one arrives, so the
    plant sees ``u(k-1)`` over ``[kT, kT + lam T)`` and ``u(k)`` after it.  The
    output at ``kT + theta`` is the modified z-transform's: with the delayed
    plant's pulse transfer function ``G_mu(z)`` (zero-order hold, then
    ``G(s) e^{-mu T s}``),

    .. math:: Y_\theta(z) = G_{\lambda - \theta/T}(z)\,U(z) \ (\theta \le \lambda T), \qquad
              Y_\theta(z) = z\,G_{1 + \lambda - \theta/T}(z)\,U(z) \ (\theta > \lambda T),

    with ``U(z) = C(z) E(z)`` and ``E = R/(1 + C G_lam)``; each is derived
    exactly (:func:`derivations.zoh_discretize`) and its sequence found by long
    division at 30 digits.

    Parameters
    ----------
    G : Expr
        The plant, a proper rational function of ``s`` with numeric coefficients.
    s : Symbol
    C : Expr
        The controller, a rational function of ``z`` with numeric coefficients.
    z : Symbol
    T : number
        The sampling period.
    lam : number
        The computation delay as a fraction of ``T``, ``0 <= lam <= 1``
        (``lam = 1`` is :func:`sampled_response` with ``delay=1``).
    r : number
        The reference step's height.
    samples, per_sample : int
        As for :func:`sampled_response`.

    Returns
    -------
    SampledResponse
        ``u`` holds ``u(k)``, ``k = 0 .. samples - 1``, applied from
        ``kT + lam T`` (``u_offset = lam T``); ``delay`` is 0 (1 for ``lam = 1``).

    Raises
    ------
    InvalidArgumentError
        ``lam`` outside ``[0, 1]`` or symbolic, or ``samples``/``per_sample``
        not positive integers.

    See Also
    --------
    sampled_response : A whole number of samples of delay.
    derivations.fractional_report_plant : The report's plant with this delay.

    Notes
    -----
    The modified z-transform with a delay shorter than a sample:
    Franklin--Powell--Workman, *Digital Control of Dynamic Systems*, 3rd ed.,
    §4.3.4; Ogata, *Discrete-Time Control Systems*, 2nd ed., §3-5.  Cost: one
    exact ZOH discretisation per grid offset, so keep ``per_sample`` small
    (the report's plant ``1/s`` is linear between its two kinks, ``kT`` and
    ``kT + lam T``; any grid containing ``lam T`` draws it exactly).

    Examples
    --------
    >>> import sympy as sp
    >>> s, z = sp.symbols("s z")
    >>> R = sp.Rational
    >>> resp = fractional_sampled_response(1 / s, s, 5, z, R(1, 10), R(1, 2), samples=3, per_sample=2)
    >>> resp.y_k.round(6).tolist()          # gT = 1/2, lam = 1/2
    [0.0, 0.25, 0.6875, 0.953125]
    >>> resp.y[:3].round(6).tolist()        # first period: u(-1) = 0 until T/2, then u(0) = 5
    [0.0, 0.0, 0.25]
    """
    for name, value in (("samples", samples), ("per_sample", per_sample)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise InvalidArgumentError(f"{name} must be a positive integer, not {value!r}")
    s = _checks.as_symbol(s, "s")
    z = _checks.as_symbol(z, "z")
    T = _checks.check_period(_checks.exact(T, "T"))
    C = _checks.exact(C, "C")
    r = _checks.exact(r, "r")
    lam = _checks.exact(lam, "lam")
    if not lam.is_number or not (0 <= lam <= 1):
        raise InvalidArgumentError(f"lam must be a number in [0, 1], not {lam}")
    G_lam = zoh_discretize(G * sp.exp(-lam * T * s), s, z, T)
    U = sp.together(C * r * z / (z - 1) / (1 + C * G_lam))
    n = samples + 1
    offsets = [T * sp.Rational(j, per_sample) for j in range(per_sample + 1)]
    if lam * T not in offsets:
        offsets = sorted(offsets + [lam * T])
    columns = []
    for theta in offsets:
        if theta <= lam * T:
            G_theta = zoh_discretize(G * sp.exp(-(lam * T - theta) * s), s, z, T)
        else:
            G_theta = z * zoh_discretize(G * sp.exp(-(T + lam * T - theta) * s), s, z, T)
        columns.append(_mp_series(G_theta * U, z, n))
    grid = np.array(columns).T  # grid[k, j] = y(kT + offsets[j])
    Tf = float(T)
    t = (np.arange(samples)[:, None] * Tf + np.array([float(o) for o in offsets])[None, :]).ravel()
    return SampledResponse(
        t=t,
        y=grid[:samples].ravel(),
        t_k=np.arange(n) * Tf,
        y_k=grid[:, 0],
        u=np.array(_mp_series(U, z, samples)),
        period=Tf,
        delay=1 if lam == 1 else 0,
        u_offset=0.0 if lam == 1 else float(lam * T),
    )


def plot_sampled_response(
    ax,
    response: SampledResponse,
    *,
    u_ax=None,
    label: str | None = "angle between samples θ(t)",
    sample_label: str | None = "samples θ(k)",
    u_label: str | None = "held input u",
    color=None,
    marker: str = "o",
    markersize: float = 4.0,
    scale: float = 1.0,
    u_scale: float = 1.0,
) -> dict:
    """Draw ``theta(t)`` as a curve, ``theta(k)`` as markers and the held input as a staircase.

    Parameters
    ----------
    ax : matplotlib Axes
        Where the angle is drawn.
    response : SampledResponse
        From :func:`sampled_response`.
    u_ax : matplotlib Axes, optional
        Where the held input is drawn as a staircase (a second panel, or
        ``ax.twinx()``); without it the input is not drawn.
    label, sample_label, u_label : str or None
        Legend entries (``None``: none).  Axis labels are the caller's (use
        :data:`~derivations.presentation.figures.TIME_LABEL` and a label with
        the unit of the reference).
    color : matplotlib colour, optional
        Of the curve and its markers (default: the axes' next colour); the
        staircase uses the same colour.
    marker, markersize : str, float
        The sample markers.
    scale, u_scale : float
        Multiply the angle / the input by these before drawing (e.g. a unit
        conversion); the response itself is not changed.

    Returns
    -------
    dict
        The artists: ``"curve"``, ``"samples"`` and, with ``u_ax``, ``"u"``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> import sympy as sp
    >>> s, z = sp.symbols("s z")
    >>> resp = sampled_response(2 / (s * (s / 5 + 1)), s, 1, z, sp.Rational(1, 10), delay=1)
    >>> fig, ax = plt.subplots()
    >>> artists = plot_sampled_response(ax, resp, color="C0")
    >>> sorted(artists), artists["samples"].get_linestyle()
    (['curve', 'samples'], 'None')
    >>> plt.close(fig)
    """
    (curve,) = ax.plot(response.t, response.y * scale, color=color, lw=1.5, label=label)
    colour = curve.get_color()
    (marks,) = ax.plot(
        response.t_k,
        response.y_k * scale,
        marker,
        ls="none",
        color=colour,
        ms=markersize,
        label=sample_label,
    )
    artists = {"curve": curve, "samples": marks}
    if u_ax is not None:
        artists["u"] = u_ax.stairs(
            response.u * u_scale,
            response.u_edges,
            color=colour,
            lw=1.2,
            label=u_label,
            baseline=None,
        )
    return artists
