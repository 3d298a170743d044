"""Decode the bytes of a run file or sidecar as a student's spreadsheet saved them.

Excel writes "CSV UTF-8" with a byte-order mark, plain "CSV" in the
system's code page (Shift_JIS, i.e. cp932, on a Japanese Windows) and
"Unicode text" as UTF-16 with tabs.  :func:`decode` tries, in order, the
encoding a BOM announces, UTF-8 and cp932, and names the file and the
encodings tried when none fits.

>>> decode(b"\\xef\\xbb\\xbftime,angle\\n", "run.csv")
('time,angle\\n', 'utf-8-sig')
>>> decode("時間".encode("cp932"), "run.csv")[1]
'cp932'
"""

from __future__ import annotations

import codecs

from ..errors import DecodeError

__all__ = ["decode", "DecodeError"]

_BOMS = (
    (codecs.BOM_UTF8, "utf-8-sig", "utf-8"),
    (codecs.BOM_UTF16_LE, "utf-16", "utf-16-le"),
    (codecs.BOM_UTF16_BE, "utf-16", "utf-16-be"),
)


def _where(data: bytes, position: int) -> str:
    line = data.count(b"\n", 0, position) + 1
    column = position - (data.rfind(b"\n", 0, position) + 1) + 1
    return f"line {line}, column {column}"


def decode(data: bytes, name: str) -> tuple[str, str]:
    """The text of ``data`` and the encoding it was read with.

    Raises
    ------
    DecodeError
        Naming ``name``, the encodings tried and the first byte that failed.
    """
    for bom, encoding, body in _BOMS:
        if data.startswith(bom):
            try:
                return data[len(bom) :].decode(body), encoding
            except UnicodeDecodeError as exc:
                at = exc.start + len(bom)
                raise DecodeError(
                    f"{name}: starts with a {encoding} byte-order mark but is not {encoding} "
                    f"(byte 0x{data[at]:02x} at {_where(data, at)})"
                ) from None
    try:
        return data.decode("utf-8"), "utf-8"
    except UnicodeDecodeError as exc:
        utf8_error = exc
    try:
        return data.decode("cp932"), "cp932"
    except UnicodeDecodeError:
        pass
    bad = utf8_error.start
    raise DecodeError(
        f"{name}: cannot read the text: it is neither UTF-8 (byte 0x{data[bad]:02x} at "
        f"{_where(data, bad)}) nor Shift_JIS/cp932; save it from the spreadsheet as "
        '"CSV UTF-8 (comma delimited)"'
    )
