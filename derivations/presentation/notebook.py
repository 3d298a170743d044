"""Shared set-up and display helpers for the notebooks (no derivations here).

:func:`setup` makes every stored output deterministic: SymPy prints LaTeX
(MathJax) plus plain text at a fixed width, whatever ``COLUMNS`` is; NumPy
prints fixed precision; figures are PNG at twice the screen resolution
(200 dpi, print quality for the handouts) with the Japanese font.
:func:`table` shows a Markdown table, which Jupyter renders and the handout
build typesets as a table.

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

__all__ = ["setup", "table", "PRINT_COLUMNS"]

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
