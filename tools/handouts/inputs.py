"""Limits on what the build reads, checked in Python before pandoc sees anything.

pandoc reads every image a Markdown cell names, before the Lua filter can
refuse it: an image that is a symbolic link to a device or a FIFO, or a
sparse file of 4 GB, would make it wait forever or fill the memory.  So the
builder looks at the images itself first (:func:`check_images`), with
``os.stat`` only (which never opens a FIFO or a device):

* an image named by a relative path must resolve (symbolic links followed)
  to a *regular file* inside the notebook's folder, of at most
  :data:`MAX_IMAGE_BYTES`;
* a cell attachment may hold at most :data:`MAX_IMAGE_BYTES` (decoded).

The references are found in the Markdown cells and the Markdown outputs:
``![..](src)``, reference definitions ``[id]: src`` and HTML ``<img src=..>``.
URLs, absolute paths and paths leaving the folder are refused by the Lua
filter (``handouts/outputs.lua``) as before; what it reports as an image is
checked again after pandoc.  A file swapped between the check and pandoc's
read (a race with another process) is not caught.

A notebook may have at most :data:`MAX_CELLS` cells (checked by
:func:`tools.run_notebooks.load` before the notebook is validated), and one
build may read at most :data:`MAX_TOTAL_BYTES` of notebooks
(:func:`check_total_size`).
"""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path

from ..errors import BuildError
from ..run_notebooks import MAX_CELLS

__all__ = ["MAX_CELLS", "MAX_IMAGE_BYTES", "MAX_TOTAL_BYTES", "check_images", "check_total_size"]

MAX_IMAGE_BYTES = 20 * 1024 * 1024  # an image file or attachment larger than this is refused
MAX_TOTAL_BYTES = 300 * 1024 * 1024  # the notebooks of one build, together (the suite: 4 MB)

_IMAGE = re.compile(r"!\[(?:[^\]\\]|\\.)*\]\(\s*(?:<([^>\n]*)>|([^\s)]+))", re.S)
_REFERENCE = re.compile(r"^ {0,3}\[[^\]\n]+\]:\s*(?:<([^>\n]*)>|(\S+))", re.M)
_HTML_IMG = re.compile(r"<img\b[^>]*?\bsrc\s*=\s*(?:\"([^\"]*)\"|'([^']*)'|([^\s>]+))", re.I | re.S)
_NOT_A_FILE = re.compile(r"^(?:[A-Za-z][\w+.-]*:|[/\\]|#)")  # URLs, absolute paths, anchors


def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else str(value or "")


def image_sources(markdown: str) -> list[str]:
    """Every path a Markdown text may name as an image (links' targets of reference definitions too).

    >>> image_sources('![a](x.png "t") <img src="y.png">\\n[r]: <z w.png>')
    ['x.png', 'z w.png', 'y.png']
    """
    found = []
    for regex in (_IMAGE, _REFERENCE, _HTML_IMG):
        for m in regex.finditer(markdown):
            found.append(next(g for g in m.groups() if g is not None))
    return found


def _refusal(src: str, folder: Path) -> str | None:
    """Why the image file ``src`` (relative to ``folder``) is refused, or None."""
    if not src or _NOT_A_FILE.match(src) or "%" in src or "\\" in src or "\0" in src:
        return None  # the Lua filter refuses these without reading anything
    real = Path(os.path.realpath(folder / src))
    if not real.is_relative_to(folder):
        return "a link to a file outside the notebook's folder"
    try:
        info = os.stat(real)
    except OSError:
        return None  # missing: the Lua filter says "not found"
    if not stat.S_ISREG(info.st_mode):
        return "not a regular file (a folder, device, FIFO or socket)"
    if info.st_size > MAX_IMAGE_BYTES:
        return (
            f"{info.st_size / 2**20:.0f} MB, more than the {MAX_IMAGE_BYTES // 2**20} MB "
            "an image may have"
        )
    return None


def _markdown_texts(cell) -> list[str]:
    if cell.get("cell_type") == "markdown":
        return [_text(cell.get("source"))]
    texts = []
    for out in cell.get("outputs", []) if cell.get("cell_type") == "code" else []:
        data = out.get("data", {}) if isinstance(out, dict) else {}
        if "text/markdown" in data:
            texts.append(_text(data["text/markdown"]))
        if "text/html" in data:  # never shown, but keep the check simple and strict
            texts.append(_text(data["text/html"]))
    return texts


def check_images(nb, name: str, folder: Path) -> None:
    """Raise BuildError naming the cell if an image of ``nb`` is not a small regular file
    inside ``folder`` (see the module docstring); reads no image."""
    folder = folder.resolve()
    for index, cell in enumerate(nb.cells, start=1):
        for key, bundle in (cell.get("attachments") or {}).items():
            for mime, data in (bundle or {}).items():
                size = len(_text(data)) * 3 // 4
                if size > MAX_IMAGE_BYTES:
                    raise BuildError(
                        f"{name}: cell {index}: attachment {key!r} ({mime}) refused: "
                        f"{size / 2**20:.0f} MB, more than the {MAX_IMAGE_BYTES // 2**20} MB "
                        "an image may have"
                    )
        for text in _markdown_texts(cell):
            for src in image_sources(text):
                reason = _refusal(src.strip(), folder)
                if reason:
                    raise BuildError(f"{name}: cell {index}: image {src!r} refused: {reason}")


def check_total_size(paths: list[Path]) -> None:
    """Raise BuildError if the notebooks together exceed :data:`MAX_TOTAL_BYTES`."""
    total = 0
    for path in paths:
        try:
            total += path.stat().st_size
        except OSError:
            continue  # the notebook's own check names the file
    if total > MAX_TOTAL_BYTES:
        raise BuildError(
            f"the {len(paths)} notebooks are {total / 2**20:.0f} MB together, more than the "
            f"{MAX_TOTAL_BYTES // 2**20} MB one build may read"
        )
