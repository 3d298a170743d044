"""Figures of measured and simulated runs, labelled as in the report.

Sampled signals are drawn as steps (``where="post"``: a voltage holds over
its sample period, as the zero-order hold does) with markers at the logged
samples.  Labels carry the report's Japanese terms (入力電圧, 出力角度, 時間)
set in IPAexGothic from the pinned ``matplotlib-fontja`` wheel.  Every axis
label names one quantity, its symbol and its unit in brackets; ``[-]``
marks a dimensionless quantity (a ratio, a coordinate of the z-plane) and
``[samples]`` a time counted in sampling periods.  Symbols with sub- or
superscripts are set as mathtext (``$\\theta/\\theta_d$``), never as literal
markup.

Examples
--------
>>> from derivations.lab.runs import bundled_runs
>>> fig = run_figure(bundled_runs()[1])
>>> [ax.get_ylabel() for ax in fig.axes]
['入力電圧 input voltage u [V]', '出力角度 output angle θ [deg]']
"""

from __future__ import annotations

import contextlib
import importlib.util
from pathlib import Path

import matplotlib
from matplotlib import font_manager
from matplotlib.figure import Figure

__all__ = [
    "run_figure",
    "explorer_figure",
    "explorer_grid_figure",
    "explorer_grid_gains",
    "style",
    "STYLE",
    "VOLTAGE_LABEL",
    "ANGLE_LABEL",
    "TIME_LABEL",
    "SAMPLE_LABEL",
    "RATIO_LABEL",
    "RE_Z_LABEL",
    "IM_Z_LABEL",
    "JAPANESE_FONT",
]

VOLTAGE_LABEL = "入力電圧 input voltage u [V]"
ANGLE_LABEL = "出力角度 output angle θ [deg]"
TIME_LABEL = "時間 time t [s]"
SAMPLE_LABEL = "時間 time k [samples]"
RATIO_LABEL = r"出力角度比 angle ratio $\theta/\theta_d$ [-]"
RE_Z_LABEL = "実部 Re z [-]"
IM_Z_LABEL = "虚部 Im z [-]"
JAPANESE_FONT = "IPAexGothic"

#: The rc settings every figure of servo-z is drawn with.  Importing this
#: module changes no global setting: the functions below draw inside
#: :func:`style`, and :func:`derivations.presentation.notebook.setup` applies
#: it to a whole notebook on request.
STYLE = {"font.family": [JAPANESE_FONT], "svg.hashsalt": "servo-z"}


def register_japanese_font() -> None:
    """Add IPAexGothic (from the ``matplotlib-fontja`` wheel) to matplotlib's fonts.

    Only the font list grows; no rc setting changes.  (Importing
    ``matplotlib_fontja`` itself would switch the global font family, so its
    folder is located without importing it.)
    """
    if any(f.name == JAPANESE_FONT for f in font_manager.fontManager.ttflist):
        return
    spec = importlib.util.find_spec("matplotlib_fontja")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("matplotlib-fontja is not installed: it provides the Japanese font")
    ttf = Path(list(spec.submodule_search_locations)[0]) / "fonts" / "ipaexg.ttf"
    font_manager.fontManager.addfont(str(ttf))


@contextlib.contextmanager
def style():
    """Draw (and save) inside servo-z's figure style, leaving global settings as they were."""
    register_japanese_font()
    with matplotlib.rc_context(STYLE):
        yield


def run_figure(run, simulated=None, *, title: str | None = None) -> Figure:
    """Input voltage (a) and angle (b) of a run against time, with the model overlaid.

    Parameters
    ----------
    run : :class:`~derivations.lab.runs.Run`
    simulated : :class:`~derivations.lab.servo_model.SimulatedRun`, optional
        Drawn as a dashed step line over the measurement.
    title : str, optional
        Defaults to the run's gain and period.
    """
    with style():
        return _run_figure(run, simulated, title)


def _run_figure(run, simulated, title):
    fig = Figure(figsize=(9.0, 3.2), layout="constrained")
    ax_u, ax_y = fig.subplots(1, 2)
    ax_u.step(
        run.time, run.voltage, where="post", color="C0", marker=".", ms=3, label="measured 測定"
    )
    ax_y.step(
        run.time, run.angle, where="post", color="C0", marker=".", ms=3, label="measured 測定"
    )
    ax_y.axhline(run.reference, color="0.5", lw=0.8, ls=":", label="目標角度 target")
    if simulated is not None:
        ax_u.step(
            simulated.time,
            simulated.voltage,
            where="post",
            color="C3",
            ls="--",
            lw=1.2,
            label="model モデル",
        )
        ax_y.step(
            simulated.time,
            simulated.angle,
            where="post",
            color="C3",
            ls="--",
            lw=1.2,
            label="model モデル",
        )
    ax_u.set_ylabel(VOLTAGE_LABEL)
    ax_y.set_ylabel(ANGLE_LABEL)
    for ax, tag in ((ax_u, "(a) 入力電圧"), (ax_y, "(b) 角度")):
        ax.set_xlabel(TIME_LABEL)
        ax.set_title(tag, fontsize=10, loc="left")
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(fontsize=8, loc="best")
    fig.suptitle(
        title or f"定数ゲイン g = {run.gain:.1f}, サンプリング周期 T = {run.period:g} s",
        fontsize=12,
    )
    return fig


def explorer_figure(gain: float, period: float, delay: int = 1, samples: int = 40) -> Figure:
    """Poles of ``z^d (z - 1) + gT`` with the unit circle, and the step response.

    The ideal loop of the report with ``d`` samples of delay: left, its
    poles (:func:`~derivations.servo_loop.ideal_loop.loop_poles`) in the z-plane;
    right, ``θ(kT)/θ_d`` by the loop's own recursion, drawn as samples
    (markers) against time in seconds, joined by the angle between the
    samples: under a held voltage the integrator's angle ramps, so θ(t) is
    exactly the straight line from sample to sample (never a staircase).
    The view of the interactive explorer.

    Parameters
    ----------
    gain : float
        The constant gain g [1/s].
    period : float
        The sampling period T [s].
    delay : int
        The computation delay d [samples].
    samples : int
        How many sampling periods to draw.

    Examples
    --------
    >>> fig = explorer_figure(7.0, 0.1, delay=0)
    >>> poles = fig.axes[0].get_lines()[1]  # the first line is the unit circle
    >>> poles.get_gid(), poles.get_xdata().round(3).tolist()
    ('poles', [0.3])
    """
    with style():
        return _explorer_figure(gain, period, delay, samples)


def explorer_grid_gains(delay: int) -> tuple[float, ...]:
    """The gT of the static grid's columns for ``d`` samples of delay.

    0.1, 0.25 (the repeated pole for d = 1), 0.5 and 0.9, and one value just
    beyond the bound ``2 sin(π/(2(2d+1)))`` (1.1 times it, to two digits):
    unstable for every d, in increasing order.

    >>> [explorer_grid_gains(d) for d in (0, 3)]
    [(0.1, 0.25, 0.5, 0.9, 2.2), (0.1, 0.25, 0.49, 0.5, 0.9)]
    """
    from ..servo_loop.delay import gain_bound_closed_form  # noqa: PLC0415

    unstable = float(f"{1.1 * float(gain_bound_closed_form(delay, 1)):.2g}")
    return tuple(sorted((0.1, 0.25, 0.5, 0.9, unstable)))


def explorer_grid_figure(delay: int, gains=None, samples: int = 30) -> Figure:
    """The explorer's static views for one delay: poles over step response, per gT.

    One column per ``x = gT`` (default :func:`explorer_grid_gains`): top,
    the poles of ``z^d (z - 1) + x`` and the unit circle; bottom, the step
    response ``θ(k)/θ_d`` against the sample number k (markers; the line
    between them is the continuous angle, which ramps under the held
    voltage).  In samples the
    response depends on gT alone, so the grid holds for every T.  Drawn
    where no kernel runs the sliders (GitHub, the site, the PDF handouts).
    Pole location against transient response as in Ogata, *Discrete-Time
    Control Systems*, 2nd ed., sec. 4-3.

    Examples
    --------
    >>> fig = explorer_grid_figure(0)
    >>> [ax.get_title().splitlines()[0] for ax in fig.axes[:5]]
    ['gT = 0.1', 'gT = 0.25', 'gT = 0.5', 'gT = 0.9', 'gT = 2.2']
    """
    with style():
        return _explorer_grid_figure(delay, gains, samples)


def _draw_poles(ax, poles, lim, *, ms=9):
    import numpy as np  # noqa: PLC0415

    radius = float(np.max(np.abs(poles)))
    circle = np.exp(1j * np.linspace(0, 2 * np.pi, 361))
    ax.plot(circle.real, circle.imag, color="0.4", lw=1)
    ax.plot(
        poles.real,
        poles.imag,
        "x",
        color="C3" if radius >= 1 else "C0",
        ms=ms,
        mew=2,
        gid="poles",
    )
    ax.set_aspect("equal")
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.grid(alpha=0.3)
    return radius


def _explorer_figure(gain, period, delay, samples):
    import numpy as np  # noqa: PLC0415

    from ..servo_loop.delay import gain_bound_closed_form  # noqa: PLC0415
    from ..servo_loop.ideal_loop import ideal_step, loop_poles  # noqa: PLC0415

    x = gain * period
    poles = loop_poles(x, delay)
    bound = float(gain_bound_closed_form(delay, 1))
    fig = Figure(figsize=(9.0, 3.4), layout="constrained")
    ax_z, ax_y = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1, 1.6]})
    radius = float(np.max(np.abs(poles)))
    _draw_poles(ax_z, poles, max(1.25, radius * 1.1))
    ax_z.set_xlabel(RE_Z_LABEL)
    ax_z.set_ylabel(IM_Z_LABEL)
    ax_z.set_title(f"poles, max |z| = {radius:.3f}", fontsize=10)
    stable = x < bound
    color = "C0" if stable else "C3"
    k = np.arange(samples + 1)
    y = ideal_step(x, samples, delay)
    # theta(t) ramps linearly between samples (1/s under a held voltage): a line, not steps
    ax_y.plot(k * period, np.clip(y, -3, 5), "-", color=color, lw=1)
    ax_y.plot(k * period, np.clip(y, -3, 5), "o", color=color, ms=3)
    ax_y.axhline(1, color="0.5", lw=0.8, ls=":")
    ax_y.set_ylim(-0.5 if y.min() > -0.5 else -3.2, 2.2 if y.max() < 2.2 else 5.2)
    ax_y.set_xlabel(TIME_LABEL)
    ax_y.set_ylabel(RATIO_LABEL)
    verdict = "stable" if stable else "unstable"
    ax_y.set_title(
        f"g = {gain:g} 1/s, T = {period:g} s, d = {delay}: gT = {x:.3g}, "
        f"bound {bound:.3g} — {verdict}",
        fontsize=10,
    )
    ax_y.grid(alpha=0.3)
    return fig


def _explorer_grid_figure(delay, gains, samples):
    import numpy as np  # noqa: PLC0415

    from ..servo_loop.delay import gain_bound_closed_form  # noqa: PLC0415
    from ..servo_loop.ideal_loop import ideal_step, loop_poles  # noqa: PLC0415

    xs = tuple(explorer_grid_gains(delay) if gains is None else gains)
    bound = float(gain_bound_closed_form(delay, 1))
    poles = [loop_poles(x, delay) for x in xs]
    lim = max(1.5, 1.1 * max(float(np.max(np.abs(p))) for p in poles))
    # three columns, poles above each step response: labels stay >= 8 pt on the page
    cols = 3
    blocks = -(-len(xs) // cols)
    fig = Figure(figsize=(7.5, 4.1 * blocks), layout="constrained")
    grid = fig.add_gridspec(2 * blocks, cols, height_ratios=[1, 0.85] * blocks)
    slots = [divmod(i, cols) for i in range(len(xs))]
    pole_axes = [fig.add_subplot(grid[2 * b, c]) for b, c in slots]
    step_axes = [fig.add_subplot(grid[2 * b + 1, c]) for b, c in slots]
    k = np.arange(samples + 1)
    for x, p, ax_z, ax_y in zip(xs, poles, pole_axes, step_axes, strict=True):
        radius = _draw_poles(ax_z, p, lim, ms=8)
        ax_z.set_xlabel(RE_Z_LABEL, fontsize=10)
        ax_z.set_ylabel(IM_Z_LABEL, fontsize=10)
        stable = x < bound
        ax_z.set_title(
            f"gT = {x:g}\nmax |z| = {radius:.2f}, {'stable' if stable else 'unstable'}",
            fontsize=11,
            color="black" if stable else "C3",
        )
        y = ideal_step(x, samples, delay)
        color = "C0" if stable else "C3"
        ax_y.plot(k, y, "-", color=color, lw=0.8)  # the angle ramps between samples
        ax_y.plot(k, y, "o", color=color, ms=3)
        ax_y.axhline(1, color="0.5", lw=0.8, ls=":")
        ax_y.set_ylim(-0.7, 2.7)
        ax_y.set_xlabel(SAMPLE_LABEL, fontsize=10)
        ax_y.set_ylabel(RATIO_LABEL, fontsize=10)
        ax_y.grid(alpha=0.3)
        for ax in (ax_z, ax_y):
            ax.tick_params(labelsize=10)
            ax.locator_params(nbins=4)
    fig.suptitle(
        f"d = {delay}: stable for gT < 2 sin(π/{2 * (2 * delay + 1)}) = {bound:.3g}",
        fontsize=12,
    )
    return fig
