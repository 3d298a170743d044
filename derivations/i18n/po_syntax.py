"""A strict check of a gettext PO file's syntax, before ``polib`` reads it.

``polib`` is lenient: a string whose closing quote is missing is read up to
where it stops (the rest of the entry, or of the file, is lost without a
word), a keyword without its string is skipped, and of two entries with the
same ``msgid`` (and ``msgctxt``) the last one silently wins.  A catalog that
polib would read differently from what its author sees is refused here,
naming the file and the line:

* every line is blank, a comment (``#...``), a keyword (``msgctxt``,
  ``msgid``, ``msgid_plural``, ``msgstr``, ``msgstr[N]``) followed by one
  quoted string, or a quoted string continuing the keyword above it;
* every quoted string is closed by an unescaped ``"`` with nothing after it
  but spaces, and uses only the escapes ``\\\\ \\" \\n \\t \\r \\a \\b \\f \\v``;
* the keywords come in order: ``[msgctxt] msgid [msgid_plural] msgstr...``,
  each entry having exactly one ``msgid`` and at least one ``msgstr``;
* no two entries share ``msgid`` and ``msgctxt``.

Obsolete entries (``#~``) are comments here, as they are to every reader.

>>> check_po_text('msgid "a"\\nmsgstr "b"\\n', "x.po")
>>> check_po_text('msgid "a\\nmsgstr "b"\\n', "x.po")
Traceback (most recent call last):
...
derivations.i18n.po_syntax.CatalogSyntaxError: x.po:1: unterminated string
"""

from __future__ import annotations

import re
import stat
from pathlib import Path

from ..errors import ServoZError

__all__ = ["CatalogSyntaxError", "check_po_file", "check_po_text", "MAX_PO_BYTES"]

MAX_PO_BYTES = 20 * 1024 * 1024  # a catalog larger than this is refused (the real ones: < 200 kB)

_KEYWORD = re.compile(r"^(msgctxt|msgid_plural|msgid|msgstr(?:\[\d+\])?)\s*(.*)$")
_ESCAPES = {"\\": "\\", '"': '"', "n": "\n", "t": "\t", "r": "\r", "a": "\a", "b": "\b"}
_ESCAPES.update({"f": "\f", "v": "\v"})


class CatalogSyntaxError(ServoZError, ValueError):
    """A PO file that is not well formed; the message is ``file:line: what``."""


def _string(text: str, where: str) -> str:
    """The value of one quoted PO string (``text`` starts at its opening quote)."""
    if not text.startswith('"'):
        raise CatalogSyntaxError(f"{where}: expected a quoted string, got {text[:40]!r}")
    out, i = [], 1
    while i < len(text):
        c = text[i]
        if c == "\\":
            if i + 1 >= len(text):
                break
            nxt = text[i + 1]
            if nxt not in _ESCAPES:
                raise CatalogSyntaxError(f"{where}: unknown escape \\{nxt} in a string")
            out.append(_ESCAPES[nxt])
            i += 2
            continue
        if c == '"':
            rest = text[i + 1 :].strip()
            if rest:
                raise CatalogSyntaxError(
                    f"{where}: text after the closing quote of a string: {rest[:40]!r}"
                )
            return "".join(out)
        out.append(c)
        i += 1
    raise CatalogSyntaxError(f"{where}: unterminated string")


def check_po_text(text: str, name: str) -> None:
    """Raise :class:`CatalogSyntaxError` (``name:line: ...``) unless ``text`` is a strict PO file."""
    seen: dict[tuple[str | None, str], int] = {}
    entry: dict[str, str] = {}  # keyword -> value of the entry being read
    start = 0  # line of the entry's first keyword
    order: list[str] = []
    current: str | None = None  # the keyword a continuation string belongs to

    def finish(line_no: int) -> None:
        nonlocal entry, order, current
        if not order:
            return
        where = f"{name}:{start}"
        if "msgid" not in entry:
            raise CatalogSyntaxError(f"{where}: an entry without msgid")
        if not any(k.startswith("msgstr") for k in order):
            raise CatalogSyntaxError(f"{where}: msgid without msgstr")
        key = (entry.get("msgctxt"), entry["msgid"])
        if key in seen:
            raise CatalogSyntaxError(
                f"{where}: duplicate msgid {entry['msgid'][:60]!r} "
                f"(first at line {seen[key]}; of two entries polib keeps the last)"
            )
        seen[key] = start
        entry, order, current = {}, [], None

    lines = text.split("\n")
    for number, raw in enumerate(lines, start=1):
        line = raw.strip()
        where = f"{name}:{number}"
        if not line:
            finish(number)
            continue
        if line.startswith("#"):
            if order:  # comments come before an entry's keywords, never between them
                if not any(k.startswith("msgstr") for k in order):
                    raise CatalogSyntaxError(f"{where}: a comment between msgid and msgstr")
                finish(number)
            continue
        if line.startswith('"'):
            if current is None:
                raise CatalogSyntaxError(f"{where}: a string that follows no keyword")
            entry[current] += _string(line, where)
            continue
        m = _KEYWORD.match(line)
        if not m:
            raise CatalogSyntaxError(f"{where}: not PO syntax: {line[:40]!r}")
        keyword, rest = m.groups()
        base = keyword.split("[")[0]
        if base in ("msgctxt", "msgid") and any(k.startswith("msgstr") for k in order):
            finish(number)  # a new entry without a blank line before it
        if keyword in entry:
            raise CatalogSyntaxError(f"{where}: {keyword} twice in one entry")
        expected = {
            "msgctxt": not order,
            "msgid": not order or order == ["msgctxt"],
            "msgid_plural": bool(order) and order[-1] == "msgid",
            "msgstr": bool(order) and order[-1] in ("msgid", "msgid_plural"),
        }
        if not expected[base]:
            previous = order[-1] if order else "nothing"
            raise CatalogSyntaxError(f"{where}: {keyword} after {previous}")
        if not order:
            start = number
        entry[keyword] = _string(rest, where)
        order.append(keyword)
        current = keyword
    finish(len(lines))


def check_po_file(path: Path | str) -> None:
    """Check one PO file (see the module docstring); raise :class:`CatalogSyntaxError`.

    The file must be at most :data:`MAX_PO_BYTES` and UTF-8; a file that
    cannot be read raises ``OSError`` as usual.
    """
    path = Path(path)
    info = path.stat()  # stat never opens the file: a FIFO or a device is refused unread
    if not stat.S_ISREG(info.st_mode):
        raise CatalogSyntaxError(f"{path}: not a regular file (a folder, device, pipe or socket)")
    size = info.st_size
    if size > MAX_PO_BYTES:
        raise CatalogSyntaxError(
            f"{path}: {size / 2**20:.0f} MB, more than the {MAX_PO_BYTES // 2**20} MB a catalog may have"
        )
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise CatalogSyntaxError(f"{path}:{line}: not UTF-8") from None
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise CatalogSyntaxError(f"{path}:{line}: a NUL character")
    check_po_text(text.removeprefix("\ufeff"), str(path))
