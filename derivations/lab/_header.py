"""Column names and units of a run file's header, in English or Japanese.

A header cell is a column name, optionally followed by its unit in brackets
or parentheses: ``time``, ``time [ms]``, ``時間[ms]``, ``出力角度（deg）``.
Names and units are compared after Unicode NFKC normalisation (full-width
letters and brackets become ASCII) and case folding.

>>> parse_header_cell("時間[ms]")
('time', 'ms')
>>> parse_header_cell("Output angle (°)")
('angle', 'deg')
>>> parse_header_cell("speed")
(None, None)
"""

from __future__ import annotations

import re
import unicodedata

__all__ = [
    "COLUMN_NAMES",
    "UNIT_NAMES",
    "normalise",
    "canonical_unit",
    "parse_header_cell",
]

#: Accepted spellings of each column (after :func:`normalise`).
COLUMN_NAMES = {
    "time": ("time", "t", "時間", "時刻", "経過時間", "サンプリング時間"),
    "voltage": ("voltage", "u", "v", "input voltage", "入力電圧", "電圧", "入力"),
    "angle": ("angle", "theta", "θ", "output angle", "出力角度", "角度", "出力", "回転角"),
    "target": ("target", "target angle", "目標角度", "目標値", "目標"),
}

#: Accepted spellings of each unit (after :func:`normalise`), by canonical unit.
UNIT_NAMES = {
    "s": ("s", "sec", "secs", "second", "seconds", "秒"),
    "ms": ("ms", "msec", "millisecond", "milliseconds", "ミリ秒"),
    "V": ("v", "volt", "volts", "ボルト"),
    "mV": ("mv", "millivolt", "millivolts", "ミリボルト"),
    "deg": ("deg", "degree", "degrees", "°", "度"),
    "rad": ("rad", "radian", "radians", "ラジアン"),
}

_COLUMN_OF = {alias: column for column, names in COLUMN_NAMES.items() for alias in names}
_UNIT_OF = {alias: unit for unit, names in UNIT_NAMES.items() for alias in names}
_WITH_UNIT = re.compile(r"^(?P<name>.*?)\s*[\[(](?P<unit>[^\[\]()]*)[\])]$")


def normalise(text: str) -> str:
    """NFKC, case-folded, ``_`` as a space, inner runs of spaces as one."""
    text = unicodedata.normalize("NFKC", text).replace("_", " ").casefold()
    return " ".join(text.split())


def canonical_unit(text) -> str | None:
    """``'ms'`` for ``'msec'``, ``'deg'`` for ``'°'``...; None if unknown."""
    if not isinstance(text, str):
        return None
    return _UNIT_OF.get(normalise(text))


def parse_header_cell(cell: str) -> tuple[str | None, str | None]:
    """(column, unit) of one header cell; None for what is not recognised.

    A cell with a bracket whose unit is unknown returns ``(column, '?unit')``
    so that the caller can name it.
    """
    text = normalise(cell)
    match = _WITH_UNIT.match(text)
    if match is None:
        return _COLUMN_OF.get(text), None
    column = _COLUMN_OF.get(match["name"].strip())
    unit_text = match["unit"].strip()
    unit = _UNIT_OF.get(unit_text)
    if unit is None:
        unit = "?" + unit_text
    return column, unit
