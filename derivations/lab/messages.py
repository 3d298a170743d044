"""The words ``servo-z-analyse`` prints, in English or Japanese.

The analyser's English is the source text; its Japanese is looked up in
the gettext catalog ``derivations/lab/locale/ja.po`` (read once, with
:func:`derivations.i18n.catalog.load_catalog`).  Three kinds of lookup:

* :meth:`Messages.text` -- a fixed string (a table heading, a verdict such
  as ``did not settle``), verbatim;
* :meth:`Messages.fill` -- the analyser's own sentence with values, given as
  a template with ``{1}``, ``{2}``, ... and the values;
* :meth:`Messages.message` -- a message built elsewhere, above all the text
  of an exception from the lab modules (:mod:`derivations.lab.runs`,
  :mod:`~derivations.lab.identification`, :mod:`~derivations.lab.quality`,
  ...), translated where it is printed.  Its numbers, quoted values, paths
  and math become placeholders (:func:`~derivations.i18n.catalog.template_of`
  with ``kind="message"``); before that, the values that template_of cannot
  tell from words -- file and folder names, run names, column names, option
  flags, lists -- are protected by the patterns in :data:`VALUES`, and the
  parts that are messages of their own (the reason in ``prior (...)``, the
  detail of a JSON error) are translated separately (:data:`NESTED`).  A
  message made of several joined by ``"; "`` or ``" -- and so: "`` is
  translated part by part when it has no entry of its own.

A text without a translation prints in English: the analyser never fails
for a missing entry.  With :data:`STRICT` set (the tests do) a missing entry
raises :class:`~derivations.i18n.catalog.MissingTranslation` instead.

The language (:func:`language_from_environment`) comes, as gettext does it,
from ``LANGUAGE`` (a colon-separated list: the first supported language
wins), then from the first of ``LC_ALL``, ``LC_MESSAGES`` and ``LANG`` that
is set (Japanese if it starts with ``ja``), then from the system's locale
(:func:`system_language`: :func:`locale.getlocale`, and on Windows the
user's interface language).

Examples
--------
>>> language_from_environment({"LANG": "ja_JP.UTF-8"}), language_from_environment({"LANG": "C"})
('ja', 'en')
>>> language_from_environment({"LC_ALL": "C", "LANG": "ja_JP.UTF-8"})
'en'
>>> language_from_environment({"LANGUAGE": "fr:ja:en", "LANG": "C"})
'ja'
>>> language_from_environment({}, system="ja_JP")
'ja'
>>> ja = Messages("ja")
>>> ja.text("did not settle")
'整定せず'
>>> ja.message("run.csv:5: voltage 'x' is not a number")
"run.csv:5: 列 voltage の値 'x' は数値ではない"
>>> Messages("en").message("run.csv:5: voltage 'x' is not a number")
"run.csv:5: voltage 'x' is not a number"
"""

from __future__ import annotations

import locale
import os
import re
import sys
import unicodedata
from contextlib import contextmanager
from functools import lru_cache
from importlib import resources
from pathlib import Path

from ..errors import InvalidArgumentError
from ..i18n.catalog import (
    JAPANESE,
    Catalog,
    MissingTranslation,
    fill,
    load_catalog,
    needs_translation,
    template_of,
)
from ..i18n.figure_text import translated_texts
from .runs import MEANING

__all__ = [
    "LANGUAGES",
    "ENVIRONMENT",
    "STRICT",
    "Messages",
    "catalog",
    "catalog_path",
    "language_from_environment",
    "system_language",
    "display_width",
    "pad",
]

LANGUAGES = ("en", "ja")
#: The environment variables that choose the language, first set first.
ENVIRONMENT = ("LC_ALL", "LC_MESSAGES", "LANG")
#: Raise :class:`MissingTranslation` for a text without a Japanese entry (for the tests).
STRICT = False


def _language_of(name: str) -> str | None:
    """``"ja"`` for ``ja_JP.UTF-8``, ``"en"`` for ``en_GB``, ``C`` or ``POSIX``; else None."""
    code = name.strip().lower()
    if code.startswith("ja"):
        return "ja"
    if code.startswith("en") or code.split(".")[0] in ("c", "posix"):
        return "en"
    return None


def language_from_environment(environ=None, system: str | None = None) -> str:
    """The output language the environment asks for: ``"ja"`` or ``"en"``.

    Parameters
    ----------
    environ : mapping, optional
        The environment (default :data:`os.environ`).
    system : str, optional
        The system's locale name, used when no variable is set; by default
        :func:`system_language` when ``environ`` is :data:`os.environ`, and
        none (English) for a mapping given.

    Returns
    -------
    str
        The first supported language of ``LANGUAGE`` (``"fr:ja:en"`` gives
        ``"ja"``); else ``"ja"`` if the first of ``LC_ALL``, ``LC_MESSAGES``,
        ``LANG`` that is set starts with ``ja``, ``"en"`` if one is set to
        anything else; else the system locale's language; else ``"en"``.
    """
    if environ is None:
        environ = os.environ
        if system is None:
            system = system_language()
    for item in environ.get("LANGUAGE", "").split(":"):
        if item and _language_of(item) in LANGUAGES:
            return _language_of(item)  # type: ignore[return-value]
    for name in ENVIRONMENT:
        value = environ.get(name, "")
        if value:
            return "ja" if value.lower().startswith("ja") else "en"
    return _language_of(system or "") or "en"


#: Windows language identifiers whose primary language is Japanese (LANG_JAPANESE).
_WINDOWS_JAPANESE = 0x11


def system_language() -> str:
    """The system locale's name (``"ja_JP"``, ``"en_US"``...), or ``""`` if it has none.

    :func:`locale.getlocale` first; on Windows, where that may say nothing,
    the user's interface language (``GetUserDefaultUILanguage``) and then
    ``locale.getdefaultlocale``.
    """
    try:
        name = locale.getlocale()[0] or ""
    except (ValueError, TypeError):
        name = ""
    if name or sys.platform != "win32":
        return name
    try:  # Windows
        import ctypes  # noqa: PLC0415

        langid = ctypes.windll.kernel32.GetUserDefaultUILanguage()
        if langid & 0x3FF == _WINDOWS_JAPANESE:
            return "ja_JP"
        import warnings  # noqa: PLC0415

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            return locale.getdefaultlocale()[0] or ""
    except (AttributeError, OSError, ValueError):
        return ""


def catalog_path() -> Path:
    """The Japanese catalog (package data ``derivations/lab/locale/ja.po``)."""
    return Path(str(resources.files("derivations.lab") / "locale" / "ja.po"))


@lru_cache(maxsize=1)
def catalog() -> Catalog:
    """The Japanese catalog, read once (empty if it cannot be read: English is printed then)."""
    try:
        return load_catalog(catalog_path())
    except (OSError, ValueError, ImportError):
        if STRICT:
            raise
        return Catalog({})


def display_width(text: str) -> int:
    """Columns a terminal gives ``text``: East Asian wide and full-width characters take 2."""
    return sum(2 if unicodedata.east_asian_width(c) in "WF" else 1 for c in text)


def pad(text: str, width: int, align: str = "<") -> str:
    """``text`` padded with spaces to ``width`` columns (``"<"`` left, ``">"`` right)."""
    spaces = " " * max(0, width - display_width(text))
    return text + spaces if align == "<" else spaces + text


# --- the parts of a message that are values, or messages of their own ----------------------

_COLUMN = r"(?:time|voltage|angle|target)"
_NAME = r"[^\s:,()]+"  # a run name, when the analyser has not named it (see Messages.remember_runs)
_TYPE = r"(?:list|string|boolean|null|object|int|float)"  # JSON types, as runs.py names them
#: Patterns whose groups ``v...`` are values, kept as they are (run names: ``{names}``).
VALUES = [
    r"^(?P<v>\.|/)(?=: )",  # the current or root folder given as a run file
    r"^unrecognized arguments: (?P<v>.+)$",
    r"could match (?P<v>.+)$",
    r"missing metadata: (?P<v>[\w, ]+?) \(",
    r"or as (?P<v>--[\w-]+(?:, --[\w-]+)*)\)",
    r"missing column (?P<v>[\w, ]+?) \(",
    r"\(header has (?P<v>.*?)(?=; expected|; known|\)$)",
    r"unknown column (?P<v>.+?) \(header has",
    r"two columns are (?P<v>\w+) \(header",
    rf"(?<=: )(?P<v>{_COLUMN})(?= ['\"].*is not a (?:finite )?number)",
    rf"unknown unit (?P<v>.+?) for (?P<v2>{_COLUMN})\b",
    r"\(known: (?P<v>[^)]*)\)",
    r"values, expected \d+ \((?P<v>[^)]*)\)",
    r"the header \((?P<v>[^)]*)\) and the metadata 'units' \((?P<v2>[^)]*)\)",
    r"got an? (?:\w+): (?P<v>.+)$",
    r"first rows \((?P<v>.+)\)$",
    r"byte (?P<v>0x[0-9a-f]{2})",
    r"starts with an? (?P<v>[\w-]+) byte-order mark but is not (?P<v2>[\w-]+) ",
    r"read as (?P<v>[\w-]+)\)",
    r"(?<=--units )(?P<v>\w+=\w+(?:,\w+=\w+)*)",
    r"header as (?P<v>\w+\[\w+\])",
    r"(?<= )(?P<v>deg/\(s V\))(?= is )",
    r"\brun (?P<v>{names})(?=: )",
    r"\bof (?P<v>{names}(?:, {names})*)(?= is | \()",
    r"^(?:K_m of|drawing) (?P<v>.+)$",
    r"(?<![\w-])(?P<v>--[a-z][a-z-]*)(?![\w-])",
    r"(?P<v>(?P<q>['\"]).*?…(?P=q) \(\d+ more characters\))",  # a clipped value (_safe.cell)
    rf"(?<=: )(?P<v>{_COLUMN} \S+ \w+)(?= is beyond the physical range)",
    r"at most (?P<v>\S+ (?:s|V|deg)) in magnitude",
]
#: Patterns whose group ``t`` is a message of its own, translated on its own.
NESTED = [
    r"^prior \((?P<t>.+)\)$",
    r"^\d+ quality check\(s\) failed \(--strict\): (?P<t>.+)$",
    r": not valid JSON \((?P<t>.+)\)$",
    r"than the bundled runs’ \S+: (?P<t>.+)$",
    r": cannot read: (?P<t>.+)$",
    r"\((?P<t>{meanings})\)",
    r"; a typo\? the metadata has (?P<t>.+)$",
    rf"got (?P<t>{_TYPE}|-?nan|-?inf)$",
    rf"got an? (?P<t>{_TYPE})(?:: |$)",
]
#: Joints between messages, outermost first, and their Japanese.
JOINTS = (
    (" -- and so: ", "。したがって、"),
    ("; so ", "。したがって、"),
    ("; ", "。"),
)
#: The marks of a clipped value (:func:`derivations.lab._safe.cell`, a long header), translated
#: after the rest of the message.
_CLIPPED = (
    (re.compile(r"(?<=…['\"]) \((\d+) more characters\)"), "({1} more characters)"),
    (re.compile(r"… (\d+) more cells\b"), "… {1} more cells"),
)
# English apostrophes that are not quotes (template_of would pair them with a quote).
_APOSTROPHES = [(re.compile(r"(?<=[a-z])'s\b"), "’s"), (re.compile(r"\bruns' "), "runs’ ")]


class Messages:
    """The analyser's texts in one language (``"en"``: as they are)."""

    def __init__(self, language: str = "en"):
        if language not in LANGUAGES:
            raise InvalidArgumentError(f"language: expected one of {LANGUAGES}, got {language!r}")
        self.language = language
        self.paths: list[str] = []  # file and folder names messages may contain
        self.names: list[str] = []  # run names
        self._patterns = None

    @property
    def japanese(self) -> bool:
        return self.language == "ja"

    @property
    def list_separator(self) -> str:
        return "、" if self.japanese else ", "

    def remember(self, *paths) -> None:
        """File and folder names that messages may contain, kept as they are wherever they occur."""
        for path in paths:
            text = str(path)
            if len(text) > 1 and text != ".." and text not in self.paths:
                self.paths.append(text)

    def remember_runs(self, *names) -> None:
        """Run names, kept as they are where a message names a run (``run x: ...``)."""
        for name in names:
            if name and name not in self.names:
                self.names.append(str(name))
                self._patterns = None

    @contextmanager
    def figure(self, fig):
        """Within the block the figure's words are in this language (see :mod:`~derivations.i18n.figure_text`)."""
        from matplotlib.text import Text  # noqa: PLC0415  (matplotlib only when drawing)

        if not self.japanese:
            saved = [(t, t.get_text()) for t in fig.findobj(Text) if JAPANESE.search(t.get_text())]
            for t, text in saved:
                t.set_text(english_figure_text(text))
            try:
                yield []
            finally:
                for t, text in saved:
                    t.set_text(text)
            return

        entries, saved = catalog().entries, []
        with translated_texts(fig, catalog()) as missing:
            if missing and STRICT:
                raise MissingTranslation(missing[0])
            for t in fig.findobj(Text):  # Japanese texts with an entry, e.g. the title's commas
                template, values = template_of(t.get_text())
                if template in entries and not needs_translation(t.get_text()):
                    saved.append((t, t.get_text()))
                    t.set_text(fill(entries[template], values))
            try:
                yield missing
            finally:
                for t, text in saved:
                    t.set_text(text)

    # -- lookups ---------------------------------------------------------------------------

    def text(self, text: str) -> str:
        """A fixed string, verbatim (one without English words may still have an entry)."""
        if not self.japanese:
            return text
        entries = catalog().entries
        if text in entries:
            return entries[text]
        return self._missing(text) if needs_translation(text) else text

    def fill(self, template: str, *values) -> str:
        """The analyser's template (``{1}``, ``{2}``, ...) translated, its values filled in."""
        return fill(self.text(template), [str(v) for v in values])

    def message(self, text: str) -> str:
        """A message built elsewhere (e.g. an exception's), translated with its values."""
        if not self.japanese or not text:
            return text
        try:
            out = self._message(str(text))
        except MissingTranslation:
            if STRICT:
                raise
            return text
        for pattern, template in _CLIPPED:  # inside values kept as they are
            out = pattern.sub(lambda m, t=template: fill(self.text(t), [m[1]]), out)  # type: ignore[misc]
        return out

    def _missing(self, text: str) -> str:
        if STRICT:
            raise MissingTranslation(text)
        return text

    # -- the translation of a message --------------------------------------------------------

    def _message(self, text: str) -> str:
        try:
            return self._whole(text)
        except MissingTranslation as first:
            for joint, japanese in JOINTS:
                if joint in text:
                    parts = _partition(text.split(joint), joint, self._message)
                    if parts is not None:
                        return japanese.join(parts)
            raise first

    def _whole(self, text: str) -> str:
        normal = text
        for pattern, replacement in _APOSTROPHES:
            normal = pattern.sub(replacement, normal)
        spans = self._spans(normal)
        protected, stand_ins, last = [], [], 0
        for i, (start, end, value) in enumerate(spans):
            token = f'"\ue000{i}\ue001"'
            protected.append(normal[last:start] + token)
            stand_ins.append((token, value))
            last = end
        protected.append(normal[last:])
        out = catalog().generated("".join(protected), kind="message")
        for token, value in stand_ins:
            out = out.replace(token, value)
        return out

    def _spans(self, text: str) -> list:
        """Non-overlapping (start, end, replacement) of the values and nested messages."""
        spans: list = []

        def add(start, end, value):
            if start < end and all(end <= s or start >= e for s, e, _ in spans):
                spans.append((start, end, value))

        for pattern in self._compiled()[0]:  # nested messages first: they hold values
            for m in pattern.finditer(text):
                add(m.start("t"), m.end("t"), self._message(m.group("t")))
        for value in sorted(self.paths, key=len, reverse=True):  # paths the analyser knows
            for m in re.finditer(rf"(?<![\w./-]){re.escape(value)}(?![\w/-])", text):
                add(m.start(), m.end(), m.group(0))
        for pattern in self._compiled()[1]:
            for m in pattern.finditer(text):
                for name, value in m.groupdict().items():
                    if value is not None:
                        add(m.start(name), m.end(name), value)
        return sorted(spans)

    def _compiled(self):
        if self._patterns is None:
            names = "|".join(
                [re.escape(k) for k in sorted(self.names, key=len, reverse=True)] + [_NAME]
            )
            meanings = "|".join(re.escape(m) for m in MEANING.values())
            self._patterns = (
                [re.compile(p.replace("{meanings}", meanings)) for p in NESTED],
                [re.compile(p.replace("{names}", f"(?:{names})")) for p in VALUES],
            )
        return self._patterns


#: English of the figures' Japanese-only or bilingual texts (the rest: :func:`english_figure_text`).
FIGURE_ENGLISH = {
    "(a) 入力電圧": "(a) input voltage",
    "(b) 角度": "(b) angle",
    "measured 測定": "measured",
    "model モデル": "model",
    "目標角度 target": "target",
}
_JAPANESE_WORD = re.compile(r"\s*[^\s\x00-\x7f]*" + JAPANESE.pattern + r"[^\s\x00-\x7f]*")


def english_figure_text(text: str) -> str:
    """A figure's text in English: its entry in :data:`FIGURE_ENGLISH`, or without its Japanese words.

    >>> english_figure_text("入力電圧 input voltage u [V]")
    'input voltage u [V]'
    """
    if text in FIGURE_ENGLISH:
        return FIGURE_ENGLISH[text]
    return " ".join(_JAPANESE_WORD.sub(" ", text).split())


def _partition(parts: list[str], joint: str, translate) -> list[str] | None:
    """Translations of consecutive groups of ``parts`` (not all of them as one), or None."""
    n = len(parts)
    best: list = [None] * (n + 1)  # best[i]: translations covering parts[:i]
    best[0] = []
    for end in range(1, n + 1):
        for start in range(end):  # the longest last group first
            if best[start] is None or (start == 0 and end == n):
                continue
            try:
                piece = translate(joint.join(parts[start:end]))
            except MissingTranslation:
                continue
            best[end] = best[start] + [piece]
            break
    return best[n]
