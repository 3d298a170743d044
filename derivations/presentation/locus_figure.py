"""The root locus of ``K L(z)`` in the z-plane, with the unit circle and the s-plane grid.

The closed-loop poles (roots of ``D + K N`` by ``numpy.roots``, each branch
followed from one gain to the next by nearest neighbour) are drawn over the
unit circle (the stability boundary) and the images ``z = e^{sT}`` of lines
of constant damping ratio ``zeta`` and constant natural frequency
``omega_n`` (Franklin, Powell & Workman, *Digital Control of Dynamic
Systems*, ch. 2 and 7; Ogata, *Discrete-Time Control Systems*, 2nd ed., ch. 4).
Open-loop poles are crosses, zeros circles.  The figure is a
``matplotlib.figure.Figure`` drawn inside :func:`~derivations.presentation.figures.style`:
no global setting changes.

Examples
--------
>>> import sympy as sp
>>> z = sp.Symbol('z')
>>> fig = locus_figure(1 / (z * (z - 1)), z, sp.Rational(1, 10))
>>> ax = fig.axes[0]
>>> ax.get_xlabel(), ax.get_ylabel()
('実部 Re z [-]', '虚部 Im z [-]')
"""

from __future__ import annotations

import numpy as np
import sympy as sp
from matplotlib.figure import Figure

from .. import _checks
from ..errors import InvalidArgumentError
from .figures import IM_Z_LABEL, RE_Z_LABEL, style

__all__ = ["locus_figure", "locus_points", "BRANCH_GID"]

#: ``gid`` of every branch line (tests read the plotted points through it)
BRANCH_GID = "root-locus-branch"


def _coefficients(L, z):
    z = _checks.as_symbol(z, "z")
    L = _checks.exact(L, "L")
    num, den = _checks.as_rational_function(L, z, "L")
    if L.free_symbols - {z}:
        raise InvalidArgumentError(
            f"L depends on {', '.join(sorted(map(str, L.free_symbols - {z})))}: substitute numbers"
        )
    if num.degree() > den.degree():
        raise InvalidArgumentError(f"L = {L} is improper")
    lead = den.LC()
    n = np.array([float(sp.N(c / lead, 30)) for c in num.all_coeffs()])
    d = np.array([float(sp.N(c / lead, 30)) for c in den.all_coeffs()])
    return n, d


def _default_gains(n, d, count=400):
    """Gains from 0 to 3 times the first gain that puts a root on or outside the circle."""
    grid = np.geomspace(1e-6, 1e6, 241)
    padded = np.concatenate([np.zeros(len(d) - len(n)), n])
    outside = [k for k in grid if np.max(np.abs(np.roots(d + k * padded))) >= 1]
    top = 3 * outside[0] if outside else 10.0
    return np.concatenate([[0.0], np.geomspace(top * 1e-4, top, count - 1)])


def locus_points(L, z, gains=None):
    """``(gains, roots)``: the closed-loop poles of ``K L(z)`` for each gain, branches in order.

    ``roots[i, j]`` is branch ``j`` at ``gains[i]``; each branch is continued
    to the nearest root at the next gain.
    """
    n, d = _coefficients(L, z)
    gains = _default_gains(n, d) if gains is None else np.asarray(gains, dtype=float)
    padded = np.concatenate([np.zeros(len(d) - len(n)), n])
    rows = []
    for k in gains:
        roots = np.roots(d + k * padded)
        if rows:
            previous, ordered = rows[-1], np.empty_like(roots)
            free = list(range(len(roots)))
            for j, p in enumerate(previous):
                best = min(free, key=lambda i, p=p: abs(roots[i] - p))
                ordered[j] = roots[best]
                free.remove(best)
            roots = ordered
        rows.append(roots)
    return gains, np.array(rows)


def _grid(ax, T: float, zetas, fractions):
    """Constant-zeta and constant-omega_n curves ``z = exp(s T)``, both half-planes."""
    for zeta in zetas:
        wnT = np.linspace(0, np.pi / np.sqrt(1 - zeta**2), 200)
        zz = np.exp(wnT * (-zeta + 1j * np.sqrt(1 - zeta**2)))
        for sign in (1, -1):
            ax.plot(zz.real, sign * zz.imag, color="0.75", lw=0.6, zorder=0)
        # label at the angle 100 deg, left of the imaginary axis: clear of a locus on Re z > 0
        k = int(np.argmin(np.abs(np.angle(zz) - np.radians(100))))
        ax.annotate(
            f"ζ = {zeta:g}", (zz[k].real, zz[k].imag), fontsize=10, color="0.35", ha="right"
        )
    zeta = np.linspace(0, 1, 100)
    for f in fractions:
        wnT = f * np.pi
        zz = np.exp(wnT * (-zeta + 1j * np.sqrt(1 - zeta**2)))
        for sign in (1, -1):
            ax.plot(zz.real, sign * zz.imag, color="0.75", lw=0.6, ls="--", zorder=0)
        x0, y0 = zz[0].real, zz[0].imag
        inside = x0 < -0.5  # near z = -1 the label goes inside the circle, clear of the axis
        ax.annotate(
            f"ωn = {wnT / T:.3g} rad/s",
            (x0, y0),
            xytext=(x0 + 0.03, y0 + 0.03) if inside else (x0 * 1.04, y0 * 1.04 + 0.02),
            fontsize=10,
            color="0.35",
            ha="left" if inside or x0 >= 0 else "right",
        )


def _shade(ax, region) -> None:
    """Fill the z-plane points with ``|z| <= radius`` and damping ratio ``>= zeta_min``."""
    radius, zeta_min = float(region.radius), float(region.zeta_min)
    grid = np.linspace(-1.05, 1.05, 421)
    X, Y = np.meshgrid(grid, grid)
    Z = X + 1j * Y
    with np.errstate(divide="ignore", invalid="ignore"):
        S = np.log(Z)  # s T of each point (principal branch)
        zeta = np.where(np.abs(S) > 0, -S.real / np.abs(S), 1.0)
    mask = (np.abs(Z) <= radius) & (zeta >= zeta_min)
    ax.contourf(X, Y, mask.astype(float), levels=[0.5, 1.5], colors=["#f6d28b"], zorder=0)
    ax.contour(X, Y, mask.astype(float), levels=[0.5], colors=["#b07b10"], linewidths=0.8)
    ax.plot(
        [],
        [],
        "s",
        color="#f6d28b",
        ms=8,
        label=f"admissible region, $\\zeta \\geq {zeta_min:.2f}$, $|z| \\leq {radius:.2f}$",
    )


def locus_figure(
    L,
    z,
    T,
    gains=None,
    *,
    zetas=(0.2, 0.4, 0.6, 0.8),
    frequencies=(0.2, 0.4, 0.6, 0.8, 1.0),
    region=None,
    title: str | None = None,
) -> Figure:
    """The root locus of ``K L(z)``, K >= 0, with the unit circle and the zeta / omega_n grid.

    Parameters
    ----------
    L : Expr
        The loop without its gain, numbers only (substitute symbols first).
    z : Symbol
    T : number
        The sampling period [s] (labels the constant-omega_n curves in rad/s).
    gains : array_like, optional
        The gains K to draw; default 0 up to three times the first gain that
        reaches the unit circle.
    zetas : sequence of float
        Damping ratios of the constant-zeta curves.
    frequencies : sequence of float
        ``omega_n T / pi`` of the constant-omega_n curves.
    region : PoleRegion, optional
        Shade the admissible poles (:func:`~derivations.servo_loop.margins.admissible_pole_region`):
        damping ratio at least ``zeta_min`` and ``|z|`` at most ``radius``.
    title : str, optional
        The axes title (default: the range of K).

    Returns
    -------
    matplotlib.figure.Figure
        One axes, equal aspect; every branch line has ``gid`` :data:`BRANCH_GID`.
    """
    T = float(_checks.check_period(_checks.exact(T, "T")))
    gains, roots = locus_points(L, z, gains)
    n, d = _coefficients(L, z)
    with style():
        fig = Figure(figsize=(5.8, 6.8), layout="constrained")
        ax = fig.add_subplot()
        _grid(ax, T, zetas, frequencies)
        if region is not None:
            _shade(ax, region)
        t = np.linspace(0, 2 * np.pi, 400)
        ax.plot(np.cos(t), np.sin(t), color="k", lw=1.0, label="unit circle |z| = 1")
        for j in range(roots.shape[1]):
            ax.plot(
                roots[:, j].real,
                roots[:, j].imag,
                color="C0",
                lw=1.4,
                gid=BRANCH_GID,
                label="root locus" if j == 0 else None,
            )
        poles = np.roots(d)
        ax.plot(poles.real, poles.imag, "x", color="C3", ms=8, label="open-loop poles")
        if len(n) > 1 and np.any(n[:-1] != 0):
            zeros = np.roots(np.trim_zeros(n, "f"))
            ax.plot(
                zeros.real,
                zeros.imag,
                "o",
                mfc="none",
                color="C2",
                ms=8,
                label="open-loop zeros",
            )
        ax.set_aspect("equal")
        reach = max(1.2, float(np.max(np.abs(roots))) * 1.05)
        ax.set_xlim(-min(reach, 3.0), min(reach, 3.0))
        ax.set_ylim(-min(reach, 3.0), min(reach, 3.0))
        ax.set_xlabel(RE_Z_LABEL, fontsize=11)
        ax.set_ylabel(IM_Z_LABEL, fontsize=11)
        ax.tick_params(labelsize=11)
        ax.set_title(
            title if title is not None else f"root locus, K = 0 … {gains[-1]:.3g}",
            fontsize=11,
        )
        ax.legend(fontsize=11, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2)
        ax.grid(False)
    return fig
