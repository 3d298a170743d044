"""A notebook in another language, from its executed English original and a catalog.

Code cells and their code stay as they are; every text a reader sees is
looked up in the catalog (``derivations.i18n.catalog``):

* Markdown cells, paragraph by paragraph;
* generated Markdown outputs (sentences whole, tables cell by cell) and
  printed text (line by line), as templates whose numbers and math come from
  the English output;
* figures: the Japanese PNG that the kernel drew beside the English one
  (``servo_z.ja`` in the output's metadata, see
  ``derivations.i18n.figure_text``); a figure with English words but
  no Japanese drawing is refused.

Math (``text/latex``) is not translated.  Any text without a usable
translation raises :class:`TranslationError` naming the notebook, the cell
and the text.
"""

from __future__ import annotations

import copy
import re

from derivations.i18n.catalog import Catalog, MissingTranslation

from ..errors import TranslationError

__all__ = ["TranslationError", "translate_cell", "translate_notebook", "strip_translation_metadata"]


# Japanese typesetting puts a small space between kana/kanji and inline math,
# none next to punctuation (、。（）「」 carry their own blank): a six-per-em
# space (U+2006) where a letter meets the math, so that 「（$x$）」 stays tight.
_INLINE_MATH = re.compile(r"(?<!\$)\$(?!\$)[^$\n]+?(?<!\$)\$(?!\$)")
_CJK_LETTER = re.compile(r"[\u3041-\u3096\u30a1-\u30fa\u30fc\u3005\u4e00-\u9fff]")
MATH_SPACE = "\u2006"


def space_inline_math(text: str) -> str:
    """``text`` with a six-per-em space between inline math and an adjacent kana or kanji.

    >>> space_inline_math("制御偏差$e(k)$と（$x$）、$$y$$")
    '制御偏差\u2006$e(k)$\u2006と（$x$）、$$y$$'
    """

    def one(m: re.Match) -> str:
        before = text[m.start() - 1 : m.start()]
        after = text[m.end() : m.end() + 1]
        lead = MATH_SPACE if before and _CJK_LETTER.match(before) else ""
        trail = MATH_SPACE if after and _CJK_LETTER.match(after) else ""
        return lead + m.group(0) + trail

    return _INLINE_MATH.sub(one, text)


def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else (value or "")


def _output(out, catalog: Catalog, drawings: bool) -> None:
    kind = out.get("output_type")
    if kind == "stream":
        out["text"] = catalog.lines(_text(out.get("text")))
        return
    if kind not in ("execute_result", "display_data"):
        return
    data = out.get("data", {})
    if "text/markdown" in data:
        data["text/markdown"] = space_inline_math(
            catalog.generated_markdown(_text(data["text/markdown"]))
        )
    elif "text/latex" in data:
        data["text/latex"] = catalog.latex(_text(data["text/latex"]))
    elif list(data) == ["text/plain"]:
        data["text/plain"] = catalog.lines(_text(data["text/plain"]))
    png = out.get("metadata", {}).get("image/png")
    figure = png.pop("servo_z", None) if isinstance(png, dict) else None
    if not figure:
        return
    for template in figure.get("texts", []):
        catalog.lookup(template)  # each figure text must be translated
    if not drawings:
        return
    if "ja" not in figure:
        text = (figure.get("missing") or figure["texts"])[0]
        raise MissingTranslation(
            text,
            "no Japanese drawing of the figure (drawn only when the notebook is executed, "
            "with every text of the figure translated)",
        )
    data["image/png"] = figure["ja"]


def translate_cell(cell, catalog: Catalog, drawings: bool = True) -> None:
    """Translate one cell in place: Markdown, or a code cell's outputs (see the module docstring).

    ``drawings=False`` looks the figures' texts up but keeps their PNG (the
    stored notebooks hold no Japanese drawing): what ``tools.catalogs`` uses,
    with a :class:`~derivations.i18n.catalog.Recorder`, to learn which
    entries a notebook needs -- so extraction and translation cannot disagree.
    """
    if cell.cell_type == "markdown":
        cell.source = space_inline_math(catalog.markdown(cell.source))
    elif cell.cell_type == "code":
        for out in cell.get("outputs", []):
            _output(out, catalog, drawings)


def translate_notebook(nb, catalog: Catalog, name: str):
    """A translated copy of the executed notebook ``nb`` (``name`` for messages)."""
    nb = copy.deepcopy(nb)
    for index, cell in enumerate(nb.cells):
        try:
            translate_cell(cell, catalog)
        except MissingTranslation as exc:
            raise TranslationError(
                f"{name}: cell {index}: {exc} (run python -m tools.catalogs update, then translate "
                f"it in notebooks/locale/ja/{name.removesuffix('.ipynb')}.po)"
            ) from None
    return nb


def strip_translation_metadata(nb):
    """The English copy: the Japanese drawings removed from the figures' metadata."""
    nb = copy.deepcopy(nb)
    for cell in nb.cells:
        for out in cell.get("outputs", []) if cell.cell_type == "code" else []:
            meta = out.get("metadata", {}).get("image/png")
            if isinstance(meta, dict) and "servo_z" in meta:
                meta["servo_z"].pop("ja", None)
    return nb
