"""The words in a figure, and the same figure drawn again in Japanese.

A figure's titles, axis labels, legend entries and annotations are its
``matplotlib.text.Text`` artists.  :func:`figure_templates` lists those that
hold English words, as catalog templates (numbers and math as placeholders,
see :mod:`derivations.i18n.catalog`).  :func:`translated_texts` swaps
them for their translations for the time of one drawing and restores them.

:func:`install_png_formatter` makes every figure a notebook displays carry,
in its output metadata, the list of its templates (``servo_z.texts``: what
``tools/i18n.py update`` extracts), and -- when the environment variable
``SERVO_Z_FIGURE_CATALOGS`` names PO files, as the handout build does -- a
second PNG drawn with the translations (``servo_z.ja``).  One execution
thus serves both languages; without the variable nothing is drawn twice.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import matplotlib.pyplot as plt
>>> fig, ax = plt.subplots()
>>> _ = ax.set_xlabel("time [s]"); _ = ax.set_title("g = 1.0, T = 0.1")
>>> figure_templates(fig)
['time [s]']
>>> from derivations.i18n.catalog import Catalog
>>> with translated_texts(fig, Catalog({"time [s]": "時間 [s]"})) as missing:
...     ax.get_xlabel(), missing
('時間 [s]', [])
>>> ax.get_xlabel()
'time [s]'
>>> plt.close(fig)
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from functools import lru_cache
from pathlib import Path

from .catalog import Catalog, MissingTranslation, load_catalog, needs_translation, template_of

__all__ = ["figure_templates", "translated_texts", "install_png_formatter", "CATALOGS_VARIABLE"]

CATALOGS_VARIABLE = "SERVO_Z_FIGURE_CATALOGS"


def _texts(fig):
    from matplotlib.text import Text  # noqa: PLC0415

    return [t for t in fig.findobj(Text) if t.get_visible() and needs_translation(t.get_text())]


def figure_templates(fig) -> list[str]:
    """The catalog templates of the figure's texts with English words, sorted, each once."""
    return sorted({template_of(t.get_text())[0] for t in _texts(fig)})


@contextmanager
def translated_texts(fig, catalog: Catalog):
    """Within the block the figure's texts are translated; yields the list of untranslated ones."""
    saved, missing = [], []
    for t in _texts(fig):
        text = t.get_text()
        try:
            new = catalog.generated(text)
        except MissingTranslation:
            missing.append(text)
            continue
        saved.append((t, text))
        t.set_text(new)
    try:
        yield missing
    finally:
        for t, text in saved:
            t.set_text(text)


@lru_cache(maxsize=4)
def _catalog(paths: str) -> Catalog:
    return load_catalog([Path(p) for p in paths.split(os.pathsep) if p])


def install_png_formatter(shell, **print_kwargs) -> None:
    """Let the shell's PNG formatter add the templates (and a Japanese PNG) to each figure."""
    from IPython.core.pylabtools import retina_figure  # noqa: PLC0415
    from matplotlib.figure import Figure  # noqa: PLC0415

    def png(fig):
        result = retina_figure(fig, base64=True, **print_kwargs)
        if result is None:
            return None
        data, metadata = result
        texts = figure_templates(fig)
        if texts:
            extra = {"texts": texts}
            paths = os.environ.get(CATALOGS_VARIABLE, "")
            if paths:
                with translated_texts(fig, _catalog(paths)) as missing:
                    if missing:
                        extra["missing"] = sorted({template_of(t)[0] for t in missing})
                    else:
                        extra["ja"] = retina_figure(fig, base64=True, **print_kwargs)[0]
            metadata = {**metadata, "servo_z": extra}
        return data, metadata

    shell.display_formatter.formatters["image/png"].for_type(Figure, png)
