"""Text that is safe to print: control characters escaped, long texts clipped.

A file name, a header cell or a metadata string is the student's text, and
anything may be in it: terminal escape sequences (which set the terminal's
title and colours), a carriage return that overwrites the line, a
right-to-left override, or ten megabytes in one cell.  Whatever the
analyser prints passes through :func:`printable` (control and format
characters shown escaped, as Python writes them) and messages through
:func:`clip` (at most :data:`MAX_MESSAGE` characters, the rest elided).

>>> printable("run\\x1b]0;pwned\\x07.csv")
'run\\\\x1b]0;pwned\\\\x07.csv'
>>> printable("実験 1\\u202e.csv")
'実験 1\\\\u202e.csv'
>>> clip("x" * 30, 10)
'xxxxxxxxxx… 20 more characters'
>>> cell("a" * 100, 8)
"'aaaaaaaa…' (92 more characters)"
"""

from __future__ import annotations

import unicodedata

__all__ = ["printable", "clip", "cell", "MAX_MESSAGE", "MAX_CELL"]

#: Most characters of one printed message (the rest is elided).
MAX_MESSAGE = 1000
#: Most characters of one value (a header cell, a number's text) quoted in a message.
MAX_CELL = 60


_UNSAFE = frozenset({"Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"})


def _escape(char: str) -> str:
    code = ord(char)
    if code < 0x100:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"


def printable(text: str, keep: str = "") -> str:
    """``text`` with its control, format and separator characters escaped (``\\x1b``).

    Parameters
    ----------
    text : str
        What is to be printed.
    keep : str, optional
        Characters to keep as they are (e.g. ``"\\n"`` for a multi-line report).

    Returns
    -------
    str
        The text, with each character of Unicode category Cc, Cf, Cs, Co, Cn,
        Zl or Zp (other than those in ``keep``) written as its escape.
    """
    text = str(text)
    if text.isprintable():
        return text
    return "".join(
        _escape(c) if c not in keep and unicodedata.category(c) in _UNSAFE else c for c in text
    )


def clip(text: str, limit: int = MAX_MESSAGE, more: str = "… {1} more characters") -> str:
    """``text`` cut to ``limit`` characters, followed by how many were left out.

    Parameters
    ----------
    text : str
    limit : int, optional
        The most characters kept.
    more : str, optional
        What follows the kept part; ``{1}`` is the number of characters left
        out (the command line passes it in the output's language).
    """
    if len(text) <= limit:
        return text
    return text[:limit] + more.replace("{1}", str(len(text) - limit))


def cell(text: str, limit: int = MAX_CELL) -> str:
    """A value for a message: quoted as Python writes it, at most ``limit`` characters of it."""
    if len(text) <= limit:
        return repr(text)
    return f"{text[:limit] + '…'!r} ({len(text) - limit} more characters)"
