"""Shared set-up and display helpers for the notebooks (no derivations here).

:func:`setup` makes every stored output deterministic: SymPy prints LaTeX
(MathJax) plus plain text at a fixed width, whatever ``COLUMNS`` is; NumPy
prints fixed precision; figures are PNG at twice the screen resolution
(200 dpi, print quality for the handouts) with the Japanese font.
:func:`table` shows a Markdown table, which Jupyter renders and the handout
build typesets as a table. :func:`explorer` is the interactive view of the
explorer chapter, with the sliders of :func:`explorer_sliders`.

Examples
--------
>>> print(table(["g", "T"], [[1.0, 0.1]]).data)
| g | T |
|---|---|
| 1.0 | 0.1 |
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from .._checks import optional_import

__all__ = ["setup", "table", "explorer_sliders", "explorer", "PRINT_COLUMNS"]

PRINT_COLUMNS = 100


def setup() -> None:
    """Printing and figure settings for a notebook; call it in the first cell.

    Needs IPython (``pip install 'servo-z[notebook]'``): without it
    :class:`~derivations.errors.MissingDependencyError` names that extra.
    """
    ipython = _ipython()  # before any setting changes
    sp.init_printing(use_latex="mathjax", num_columns=PRINT_COLUMNS)
    np.set_printoptions(precision=6, suppress=True, linewidth=PRINT_COLUMNS)
    import matplotlib  # noqa: PLC0415

    from .figures import STYLE, register_japanese_font  # noqa: PLC0415

    register_japanese_font()
    matplotlib.rcParams.update(STYLE)  # type: ignore[arg-type]
    matplotlib.rcParams.update(
        {"figure.dpi": 100, "savefig.dpi": 200, "figure.max_open_warning": 0}
    )
    ip = ipython.get_ipython()
    if ip is not None:
        ip.run_line_magic("matplotlib", "inline")
        ip.run_line_magic("config", "InlineBackend.figure_formats = ['retina']")
        ip.run_line_magic(
            "config",
            "InlineBackend.print_figure_kwargs = {'bbox_inches': 'tight', 'metadata': {'Software': None}}",
        )
        from ..i18n.figure_text import install_png_formatter  # noqa: PLC0415

        install_png_formatter(ip, bbox_inches="tight", metadata={"Software": None})


def _ipython():
    """IPython, or MissingDependencyError naming the ``notebook`` extra."""
    return optional_import("IPython", "notebook", "the notebook helpers")


def _cell(value) -> str:
    if isinstance(value, sp.Basic):
        return f"${sp.latex(value)}$"
    return str(value)


def table(headers, rows):
    """A Markdown table (IPython ``Markdown``); SymPy cells become inline math."""
    Markdown = optional_import("IPython.display", "notebook", "table").Markdown
    lines = ["| " + " | ".join(map(str, headers)) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return Markdown("\n".join(lines))


def explorer_sliders(gain: float = 2.5, period: float = 0.1, delay: int = 1) -> dict:
    """The sliders of the interactive explorer: gain g, sampling period T, delay d.

    Each slider has ``continuous_update=False``: the figure is redrawn once,
    when a drag ends, instead of once for every value passed on the way (each
    redraw takes a kernel round trip, so a drag would queue a dozen of them).
    Needs ipywidgets (``pip install 'servo-z[notebook]'``): without it
    :class:`~derivations.errors.MissingDependencyError` names that extra.

    Parameters
    ----------
    gain : float
        The starting gain g [1/s], on a slider from 0.1 to 30 in steps of 0.1.
    period : float
        The starting sampling period T [s], on a logarithmic slider from 0.01
        to 1 s.
    delay : int
        The starting computation delay d [samples], from 0 to 4.

    Returns
    -------
    dict
        ``{"g": FloatSlider, "T": FloatLogSlider, "d": IntSlider}``, the
        keyword arguments of :func:`~derivations.presentation.figures.explorer_figure`'s
        view for ``ipywidgets.interact``.

    Examples
    --------
    >>> sliders = explorer_sliders()
    >>> [(name, s.value, s.continuous_update) for name, s in sliders.items()]
    [('g', 2.5, False), ('T', 0.1, False), ('d', 1, False)]
    """
    widgets = optional_import("ipywidgets", "notebook", "the explorer's sliders")
    common = {"continuous_update": False}
    return {
        "g": widgets.FloatSlider(
            value=gain, min=0.1, max=30.0, step=0.1, description="g [1/s]", **common
        ),
        "T": widgets.FloatLogSlider(
            value=period, base=10, min=-2, max=0, step=0.05, description="T [s]", **common
        ),
        "d": widgets.IntSlider(value=delay, min=0, max=4, description="d", **common),
    }


def explorer(gain: float = 2.5, period: float = 0.1, delay: int = 1):
    """The interactive explorer: the poles and step response of the ideal loop, with sliders.

    ``ipywidgets.interact`` over
    :func:`~derivations.presentation.figures.explorer_figure` with the sliders
    of :func:`explorer_sliders` (redrawn when a drag ends, not during it).
    Make it the last line of a notebook cell, so that the cell shows it.

    Parameters
    ----------
    gain : float
        The starting gain g [1/s].
    period : float
        The starting sampling period T [s].
    delay : int
        The starting computation delay d [samples].

    Returns
    -------
    ipywidgets.interactive
        The widget: the three sliders and the figure below them.

    Examples
    --------
    >>> import contextlib, io
    >>> with contextlib.redirect_stdout(io.StringIO()):  # outside Jupyter: no figure to see
    ...     view = explorer(gain=9.5, delay=0)
    >>> [(child.description, child.value) for child in view.children[:3]]
    [('g [1/s]', 9.5), ('T [s]', 0.1), ('d', 0)]
    """
    widgets = optional_import("ipywidgets", "notebook", "the explorer")
    display = optional_import("IPython.display", "notebook", "the explorer").display
    from .figures import explorer_figure  # noqa: PLC0415  (matplotlib only when used)

    def _show(g: float, T: float, d: int) -> None:
        display(explorer_figure(g, T, d))

    return widgets.interactive(_show, **explorer_sliders(gain, period, delay))
