"""The stable region of two parameters, drawn with its D-decomposition curves.

Every axis label names a quantity, its symbol and its unit in brackets
(``[-]`` for a dimensionless gain such as ``K_p T``); the figure is a
``matplotlib.figure.Figure`` built without pyplot, so no global setting
(``rcParams``) changes.

Examples
--------
>>> import sympy as sp
>>> from derivations.regions import stable_region, report_pi_polynomial
>>> z, p, q = sp.symbols('z p q', real=True)
>>> fig = plot_stable_region(stable_region(report_pi_polynomial(z, p, q), z, (p, q)),
...                          (-1.5, 1.5), (-0.5, 1.5))
>>> ax = fig.axes[0]; ax.get_xlabel(), ax.get_ylabel()
('normalised proportional gain $K_p T$ [-]', 'normalised integral gain $K_i T^2$ [-]')
"""

from __future__ import annotations

import numpy as np
import sympy as sp
from matplotlib.figure import Figure

__all__ = ["plot_stable_region"]

P_LABEL = "normalised proportional gain $K_p T$ [-]"
Q_LABEL = "normalised integral gain $K_i T^2$ [-]"


def plot_stable_region(
    region,
    p_range: tuple[float, float],
    q_range: tuple[float, float],
    *,
    p_label: str = P_LABEL,
    q_label: str = Q_LABEL,
    resolution: int = 240,
    ax=None,
) -> Figure:
    """Shade the stable set of ``region`` and draw ``P(1) = 0``, ``P(-1) = 0`` and the complex curve.

    Parameters
    ----------
    region : StableRegion
        From :func:`derivations.regions.stable_region`.
    p_range, q_range : (float, float)
        The window.
    p_label, q_label : str
        Axis labels: quantity, symbol and unit (default: the report's PI gains).
    resolution : int
        Grid points per axis for the shading (the curves are exact).
    ax : Axes, optional
        Draw into this axes instead of a new figure.
    """
    p, q = region.parameters
    if ax is None:
        fig = Figure(figsize=(6.0, 4.6), layout="constrained")
        ax = fig.add_subplot()
    else:
        fig = ax.figure
    ps = np.linspace(*p_range, resolution)
    qs = np.linspace(*q_range, resolution)
    PP, QQ = np.meshgrid(ps, qs)
    inside = np.ones_like(PP, dtype=bool)
    for c in region.conditions:
        f = sp.lambdify((p, q), c.lhs - c.rhs, "numpy")
        inside &= np.broadcast_to(f(PP, QQ), PP.shape) > 0
    ax.contourf(PP, QQ, inside.astype(float), levels=[0.5, 1.5], colors=["#cfe3f5"])
    styles = (("P(1) = 0 (root at z = 1)", "-", "C0"), ("P(-1) = 0 (root at z = -1)", "--", "C1"))
    for expr, (label, line, colour) in zip(region.real_boundaries, styles):
        f = sp.lambdify((p, q), expr, "numpy")
        values = np.broadcast_to(f(PP, QQ), PP.shape).astype(float)
        ax.contour(PP, QQ, values, levels=[0], colors=[colour], linestyles=[line])
        ax.plot([], [], line, color=colour, label=label)
    if region.complex_boundary is not None:
        theta = np.linspace(1e-3, np.pi - 1e-3, 600)
        fp, fq = (sp.lambdify(region.theta, e, "numpy") for e in region.complex_boundary)
        ax.plot(
            np.broadcast_to(fp(theta), theta.shape),
            np.broadcast_to(fq(theta), theta.shape),
            ":",
            color="C2",
            label=r"$P(e^{i\theta}) = 0$ (complex pair on $|z| = 1$)",
        )
    ax.set_xlim(*p_range)
    ax.set_ylim(*q_range)
    ax.set_xlabel(p_label)
    ax.set_ylabel(q_label)
    ax.legend(loc="best", fontsize="small")
    return fig
