"""Figures of measured and simulated runs, labelled as in the report.

Sampled signals are drawn as steps (``where="post"``: a voltage holds over
its sample period, as the zero-order hold does) with markers at the logged
samples.  Labels carry the report's Japanese terms (入力電圧, 出力角度, 時間)
set in IPAexGothic from the pinned ``matplotlib-fontja`` wheel.

Examples
--------
>>> from derivations.lab.runs import bundled_runs
>>> fig = run_figure(bundled_runs()[1])
>>> [ax.get_ylabel() for ax in fig.axes]
['入力電圧 input voltage [V]', '出力角度 output angle [deg]']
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
    "style",
    "STYLE",
    "VOLTAGE_LABEL",
    "ANGLE_LABEL",
    "TIME_LABEL",
    "JAPANESE_FONT",
]

VOLTAGE_LABEL = "入力電圧 input voltage [V]"
ANGLE_LABEL = "出力角度 output angle [deg]"
TIME_LABEL = "時間 time [s]"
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
        fontsize=11,
    )
    return fig


def explorer_figure(gain: float, period: float, delay: int = 1, samples: int = 40) -> Figure:
    """Poles of ``z^d (z - 1) + gT`` with the unit circle, and the step response.

    The ideal loop of the report with ``d`` samples of delay: left, its
    poles (numeric roots) in the z-plane; right, ``θ(k)`` by the loop's own
    recursion, drawn as samples.  Used by the interactive explorer and its
    static fallback.
    """
    with style():
        return _explorer_figure(gain, period, delay, samples)


def _explorer_figure(gain, period, delay, samples):
    import numpy as np  # noqa: PLC0415

    from ..delay import gain_bound_closed_form  # noqa: PLC0415
    from ..ideal_loop import ideal_step, loop_poles  # noqa: PLC0415

    x = gain * period
    poles = loop_poles(x, delay)
    radius = float(np.max(np.abs(poles)))
    bound = float(gain_bound_closed_form(delay, 1))
    fig = Figure(figsize=(9.0, 3.4), layout="constrained")
    ax_z, ax_y = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1, 1.6]})
    circle = np.exp(1j * np.linspace(0, 2 * np.pi, 361))
    ax_z.plot(circle.real, circle.imag, color="0.4", lw=1)
    ax_z.plot(poles.real, poles.imag, "x", color="C3" if radius >= 1 else "C0", ms=9, mew=2)
    ax_z.set_aspect("equal")
    lim = max(1.25, radius * 1.1)
    ax_z.set_xlim(-lim, lim)
    ax_z.set_ylim(-lim, lim)
    ax_z.set_xlabel("Re z")
    ax_z.set_ylabel("Im z")
    ax_z.set_title(f"極 poles, max |z| = {radius:.3f}", fontsize=10)
    ax_z.grid(alpha=0.3)
    k = np.arange(samples + 1)
    y = ideal_step(x, samples, delay)
    ax_y.step(k * period, np.clip(y, -3, 5), where="post", color="C0")
    ax_y.plot(k * period, np.clip(y, -3, 5), ".", color="C0", ms=4)
    ax_y.axhline(1, color="0.5", lw=0.8, ls=":")
    ax_y.set_ylim(-0.5 if y.min() > -0.5 else -3.2, 2.2 if y.max() < 2.2 else 5.2)
    ax_y.set_xlabel(TIME_LABEL)
    ax_y.set_ylabel("出力角度 θ / θ_d")
    verdict = "stable 安定" if x < bound else "unstable 不安定"
    ax_y.set_title(
        f"g = {gain:g}, T = {period:g} s, d = {delay}: gT = {x:.3g} "
        f"(bound {bound:.3g}) — {verdict}",
        fontsize=10,
    )
    ax_y.grid(alpha=0.3)
    return fig
