"""Translation catalogs: English source text to Japanese, in gettext PO files.

The English notebooks are the single source; a Japanese edition is made by
looking each piece of English up in a PO catalog (the format of Poedit,
Weblate and Sphinx's i18n, read and written with ``polib``).

Two kinds of entry:

* **static text** -- a paragraph of a Markdown cell, looked up verbatim;
* **generated text** -- a sentence, table cell, printed line or figure label
  built by code.  Its numbers, inline math, inline code (and, for messages,
  quoted values and file names) are replaced by numbered placeholders
  ``{1}``, ``{2}``, ... before the lookup (:func:`template_of`), so that the
  entry stays valid when a computed number changes and a translation cannot
  state a number of its own: the numbers are filled back in from the
  English text (:func:`fill`).

Only text with English words needs an entry (:func:`needs_translation`):
``g = 1.0, T = 0.1 s`` or ``安定 / 不安定`` are used as they are.

A lookup that finds no translation, or only a fuzzy one, raises
:class:`MissingTranslation`, which names the text: a Japanese edition never
shows English where Japanese was expected.

Examples
--------
>>> template_of("settled within 0.5 s at $T = 0.1$")
('settled within {1} s at {2}', ['0.5', '$T = 0.1$'])
>>> fill("{1} 秒以内に整定（{2}）", ['0.5', '$T = 0.1$'])
'0.5 秒以内に整定（$T = 0.1$）'
>>> needs_translation("g = 1.0, T = 0.1 s"), needs_translation("rise time [s]")
(False, True)
>>> cat = Catalog({"settled after {1} samples": "{1} サンプルで整定"})
>>> cat.generated("settled after 5 samples")
'5 サンプルで整定'
>>> cat.generated("rise time [s]")
Traceback (most recent call last):
...
derivations.errors.MissingTranslation: no translation for 'rise time [s]'
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from pathlib import Path

from ..errors import InvalidArgumentError, MissingTranslation
from .po_syntax import check_po_file

__all__ = [
    "MissingTranslation",
    "Catalog",
    "template_of",
    "fill",
    "needs_translation",
    "paragraphs",
    "load_catalog",
    "generated_units",
    "latex_units",
    "Recorder",
    "VERBATIM",
    "JAPANESE",
]

# Tokens that stay as they are in every language, in the order tried.
_MATH = r"\$\$.+?\$\$|\$[^$\n]+?\$"
_CODE = r"`[^`\n]+`"
_QUOTED = r"'[^'\n]*'|\"[^\"\n]*\""
_PATH = r"(?:[\w.~-]*/)+[\w.-]+|[\w.-]+\.(?:csv|tsv|txt|json|png|pdf|ipynb|xlsx)\b"
_NUMBER = r"[-−+]?\d+(?:[.,]\d+)*(?:[eE][-+]?\d+)?"
_TOKENS = {
    "text": re.compile(f"({_MATH})|({_CODE})|({_NUMBER})", re.S),
    "message": re.compile(f"({_MATH})|({_CODE})|({_QUOTED})|({_PATH})|({_NUMBER})", re.S),
}
#: Math and inline code: kept character for character by every translation.
VERBATIM = re.compile(f"{_MATH}|{_CODE}", re.S)
_PLACEHOLDER = re.compile(r"\{(\d+)\}")
_WORD = re.compile(r"[A-Za-z]{2,}")
_URL = re.compile(r"https?://\S+")
JAPANESE = re.compile(r"[\u3040-\u30ff\u3400-\u9fff\uff00-\uffef]")


def template_of(text: str, kind: str = "text") -> tuple[str, list[str]]:
    """``text`` with its numbers and math (``kind="message"``: also quoted values and paths)
    replaced by ``{1}``, ``{2}``, ...; returns the template and the values in order.

    Literal braces are doubled, as in :meth:`str.format`.
    """
    if kind not in _TOKENS:
        raise InvalidArgumentError(f"kind: expected 'text' or 'message', got {kind!r}")
    values: list[str] = []
    out, last = [], 0
    for m in _TOKENS[kind].finditer(text):
        out.append(text[last : m.start()].replace("{", "{{").replace("}", "}}"))
        values.append(m.group(0))
        out.append(f"{{{len(values)}}}")
        last = m.end()
    out.append(text[last:].replace("{", "{{").replace("}", "}}"))
    return "".join(out), values


def fill(translation: str, values: list[str]) -> str:
    """Put ``values`` into a translated template's placeholders (each may be used in any order)."""

    def one(m: re.Match) -> str:
        if m.group(0) in ("{{", "}}"):
            return m.group(0)[0]
        i = int(m.group(1))
        if not 1 <= i <= len(values):
            raise MissingTranslation(translation, f"placeholder {{{i}}} has no value")
        return values[i - 1]

    return re.sub(r"\{\{|\}\}|\{(\d+)\}", one, translation)


def placeholders(template: str) -> set[int]:
    """The placeholder numbers used in a template."""
    return {int(n) for n in _PLACEHOLDER.findall(template.replace("{{", "").replace("}}", ""))}


def needs_translation(text: str) -> bool:
    """Whether ``text`` has English words outside math, code, numbers and links."""
    rest = _URL.sub(" ", text)
    rest = _TOKENS["text"].sub(" ", rest)
    return bool(_WORD.search(rest))


def paragraphs(markdown: str) -> list[str]:
    """The blocks of a Markdown text separated by blank lines (display math stays with its block)."""
    blocks: list[str] = []
    current: list[str] = []
    in_math = False
    for line in markdown.splitlines():
        if not line.strip() and not in_math:
            if current:
                blocks.append("\n".join(current))
                current = []
            continue
        current.append(line)
        if line.count("$$") % 2:
            in_math = not in_math
    if current:
        blocks.append("\n".join(current))
    return blocks


class Catalog:
    """English-to-Japanese lookups from a mapping ``msgid -> msgstr`` (translated entries only).

    ``fuzzy`` holds the msgids whose translation is marked fuzzy: they are
    refused like missing ones, with their own reason.
    """

    def __init__(self, entries: Mapping[str, str], fuzzy: Iterable[str] = ()):
        self.entries = dict(entries)
        self.fuzzy = set(fuzzy)

    def lookup(self, msgid: str) -> str:
        """The translation of a catalog key (a paragraph or a template); raises MissingTranslation."""
        if msgid in self.fuzzy:
            raise MissingTranslation(msgid, "fuzzy translation (English changed)")
        text = self.entries.get(msgid)
        if not text:
            raise MissingTranslation(msgid)
        return text

    def static(self, text: str) -> str:
        """The translation of a Markdown paragraph (verbatim lookup)."""
        if not needs_translation(text):
            return text
        return self.lookup(text)

    def markdown(self, markdown: str) -> str:
        """A Markdown cell, paragraph by paragraph."""
        return "\n\n".join(self.static(p) for p in paragraphs(markdown))

    def generated(self, text: str, kind: str = "text") -> str:
        """The translation of a generated text, its numbers and math filled in from ``text``."""
        template, values = template_of(text, kind)
        if not needs_translation(template):
            return text
        return fill(self.lookup(template), values)

    def generated_markdown(self, markdown: str) -> str:
        """Generated Markdown: tables cell by cell, other blocks whole (see :func:`generated_units`)."""
        out = []
        for block in paragraphs(markdown):
            if _is_table(block):
                out.append("\n".join(_map_row(row, self.generated) for row in block.splitlines()))
            else:
                out.append(self.generated(block))
        return "\n\n".join(out)

    def latex(self, latex: str) -> str:
        """Typeset math: the text of each ``\\text{...}`` (as generated text)."""
        return _LATEX_TEXT.sub(lambda m: m.group(1) + self.generated(m.group(2)) + "}", latex)

    def lines(self, text: str) -> str:
        """Printed text, line by line."""
        return "\n".join(
            self.generated(line) if line.strip() else line for line in text.split("\n")
        )


class Recorder(Catalog):
    r"""A catalog that answers every lookup with the English and records what was looked up.

    Run any translation through it to learn which entries that translation
    needs: ``units`` holds ``(catalog key, text, generated?)`` in order, the
    key being the text itself for static text and its template for
    generated text.

    >>> r = Recorder()
    >>> r.generated_markdown("| run | T |\n|---|---|\n| settles in 5 samples | 0.1 |")
    '| run | T |\n|---|---|\n| settles in 5 samples | 0.1 |'
    >>> [key for key, _, _ in r.units]
    ['run', 'settles in {1} samples']
    """

    def __init__(self):
        super().__init__({})
        self.units: list[tuple[str, str, bool]] = []

    def static(self, text: str) -> str:
        if needs_translation(text):
            self.units.append((text, text, False))
        return text

    def generated(self, text: str, kind: str = "text") -> str:
        template, _ = template_of(text, kind)
        if needs_translation(template):
            self.units.append((template, text, True))
        return text

    def lookup(self, msgid: str) -> str:
        self.units.append((msgid, msgid, True))
        return msgid


_LATEX_TEXT = re.compile(r"(\\(?:text|mathrm|textrm)\{)([^{}]*)\}")


def latex_units(latex: str) -> list[str]:
    """The texts inside ``\\text{...}`` of typeset math that :meth:`Catalog.latex` looks up."""
    recorder = Recorder()
    recorder.latex(latex)
    return [text for _, text, _ in recorder.units]


def _is_table(block: str) -> bool:
    return all(line.lstrip().startswith("|") for line in block.splitlines())


_SEPARATOR = re.compile(r"^\|?\s*:?-{3,}:?\s*(\|\s*:?-{3,}:?\s*)*\|?\s*$")


_CELL_SPLIT = re.compile(r"(?<!\\)\|")  # a pipe, but not an escaped one (\|)


def _cells(row: str) -> list[str]:
    """The cells of a Markdown table row; ``|`` inside math or code, or escaped, does not split."""
    template, values = template_of(row.strip())
    cells = _CELL_SPLIT.split(template)[1:]  # text before the first pipe is empty
    if cells and not cells[-1].strip():
        cells.pop()  # after the closing pipe
    return [fill(c, values).strip() for c in cells]


def _map_row(row: str, func) -> str:
    if _SEPARATOR.match(row.strip()):
        return row
    return "| " + " | ".join(func(c) for c in _cells(row)) + " |"


def generated_units(markdown: str) -> list[str]:
    """The texts of generated Markdown that :meth:`Catalog.generated_markdown` looks up."""
    recorder = Recorder()
    recorder.generated_markdown(markdown)
    return [text for _, text, _ in recorder.units]


def load_catalog(paths: Path | Iterable[Path]) -> Catalog:
    """A :class:`Catalog` from one or more PO files (entries without translation are left out).

    Each file is first checked strictly (:func:`~derivations.i18n.po_syntax.check_po_file`):
    an unterminated string, a keyword out of place or a duplicate msgid raises
    :class:`~derivations.i18n.po_syntax.CatalogSyntaxError` naming the file and line.
    """
    import polib  # noqa: PLC0415

    if isinstance(paths, (str, Path)):
        paths = [paths]
    entries, fuzzy = {}, set()
    for path in paths:
        check_po_file(path)
        for entry in polib.pofile(str(path)):
            if entry.obsolete:
                continue
            if "fuzzy" in entry.flags:
                fuzzy.add(entry.msgid)
            elif entry.msgstr:
                entries[entry.msgid] = entry.msgstr
    return Catalog(entries, fuzzy)
