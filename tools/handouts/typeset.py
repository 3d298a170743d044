"""Typesetting: a printable notebook to Typst with pandoc, Typst to PDF with the typst wheel.

pandoc from the ``pypandoc-binary`` wheel converts each notebook with the Lua
filter ``handouts/outputs.lua`` (one rendering per output: figure, typeset
math or table); the ``typst`` wheel compiles it with ``handouts/style.typ``
and the IPAexGothic font of ``matplotlib-fontja``.  System fonts are
ignored and the timestamp is the last commit's, so a rebuild gives
identical bytes.  An image in a Markdown cell must be a file in the
notebook's folder (or below it) named by a relative path, a regular file of
at most 20 MB (checked before pandoc runs, :mod:`~tools.handouts.inputs`).
Only web (http, https) and internal links are kept as links.
"""

from __future__ import annotations

import datetime as dt
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from .. import run_notebooks
from ..errors import BuildError
from .editions import WORDS

ROOT = Path(__file__).resolve().parents[2]
HANDOUTS = ROOT / "handouts"
PANDOC_TIMEOUT = 300  # s; pandoc only ever sees cut outputs, so this is a safety net
PANDOC_HEAP = "1536m"  # pandoc's heap limit (GHC runtime -M): a safety net too


def pandoc_path() -> str:
    import pypandoc  # noqa: PLC0415

    return pypandoc.get_pandoc_path()


def font_dir() -> Path:
    import matplotlib_fontja  # noqa: PLC0415

    return Path(matplotlib_fontja.__file__).resolve().parent / "fonts"


def version_and_date() -> tuple[str, str, int]:
    """Package version + commit, the commit's date and its Unix time (for typst)."""
    from derivations import __version__ as version  # noqa: PLC0415  (importlib.metadata)

    try:
        out = subprocess.run(
            ["git", "-C", str(ROOT), "log", "-1", "--format=%h %ct"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.split()
        commit, stamp = out[0], int(out[1])
    except (OSError, subprocess.CalledProcessError, IndexError, ValueError):
        commit, stamp = "", int(os.environ.get("SOURCE_DATE_EPOCH", "0"))
    date = dt.datetime.fromtimestamp(stamp, dt.UTC).strftime("%Y-%m-%d")
    return (f"{version} ({commit})" if commit else version), date, stamp


def to_typst(notebook: Path, typ_dir: Path, folder: Path | None = None) -> Path:
    """Convert one prepared notebook to a Typst body (figures into media/<stem>/).

    ``folder`` is the source notebook's folder: images in its Markdown cells
    are looked up there, and only there.
    """
    folder = (folder or notebook.parent).resolve()
    name = f"{notebook.stem}.ipynb"
    target = typ_dir / f"{notebook.stem}.typ"
    media = Path("media") / notebook.stem
    shutil.rmtree(typ_dir / media, ignore_errors=True)
    cmd = [
        pandoc_path(),
        "+RTS",
        f"-M{PANDOC_HEAP}",
        "-RTS",
        "--from",
        "ipynb+east_asian_line_breaks",
        "--to",
        "typst",
        "--ipynb-output=all",
        "--columns=1000",
        f"--resource-path={folder}",
        "--lua-filter",
        str(HANDOUTS / "outputs.lua"),
        f"--extract-media={media.as_posix()}",
        str(notebook),
        "--output",
        target.name,
    ]
    with tempfile.TemporaryDirectory(prefix="servo-z-") as tmp:
        report = Path(tmp) / "report.tsv"
        report.touch()
        try:
            proc = subprocess.run(
                cmd,
                cwd=typ_dir,
                capture_output=True,
                text=True,
                errors="replace",
                timeout=PANDOC_TIMEOUT,
                env={**os.environ, "SERVOZ_REPORT": str(report)},
            )
        except subprocess.TimeoutExpired:
            raise BuildError(f"{name}: pandoc took longer than {PANDOC_TIMEOUT} s") from None
        lines = report.read_text(encoding="utf-8", errors="replace").splitlines()
    if "Heap exhausted" in proc.stderr:
        raise BuildError(f"{name}: pandoc needed more than {PANDOC_HEAP} of memory")
    for line in lines:
        kind, cell, src, reason = (line.split("\t") + ["", "", "", ""])[:4]
        if kind == "image":
            path = folder / src
            if not path.resolve().is_relative_to(folder):
                reason = "a link to a file outside the notebook's folder"
            elif not path.is_file():
                reason = "not a file"
            else:
                continue
        raise BuildError(f"{name}: cell {cell}: image {src!r} refused: {reason}")
    if proc.returncode != 0 or proc.stderr.strip():
        detail = run_notebooks.one_line(proc.stderr.strip() or f"exit status {proc.returncode}")
        raise BuildError(f"{name}: pandoc failed: {detail}")
    return target


def _typst_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def wrapper(
    bodies: list[Path],
    version: str,
    date: str,
    combined: bool,
    language: str = "en",
    words=None,
    header: str | None = None,
) -> str:
    """The Typst main file of one PDF; ``words`` (default :data:`WORDS`) in the edition's language.

    ``header``: a running header on every page (the solutions: "Solutions — for instructors").
    """
    words = words or WORDS
    tb = ", ".join(f"{k}: {_typst_string(words[k])}" for k in ("experiment", "handout", "licence"))
    common = f"version: {_typst_string(version)}, date: {_typst_string(date)}, words: ({tb})"
    head = (
        f'#import "style.typ": *\n'
        f"#show: handout.with(version: {_typst_string(version)}, date: {_typst_string(date)}, "
        f"combined: {'true' if combined else 'false'}, language: {_typst_string(language)}, "
        f"name: {_typst_string(words['title'])}"
        + (f", header: {_typst_string(header)}" if header else "")
        + ")\n"
    )
    if combined:
        head += (
            f"#title-block(title: {_typst_string(words['title'])}, {common})\n"
            f"#outline(title: {_typst_string(words['contents'])}, depth: 2)\n"
        )
    else:
        head += f"#title-block({common})\n"
    sep = "#pagebreak(weak: true)\n" if combined else ""
    return head + "".join(f'{sep}#include "{b.name}"\n' for b in bodies)


def compile_pdf(source: Path, stamp: int) -> tuple[bytes, int]:
    """Compile with typst; raise BuildError on any error *or warning*. Returns (pdf, pages)."""
    import typst  # noqa: PLC0415

    try:
        pdf, warnings = typst.compile_with_warnings(
            str(source),
            root=str(source.parent),
            font_paths=[str(font_dir()), str(HANDOUTS / "fonts")],
            ignore_system_fonts=True,
            timestamp=stamp,
            pdf_tags=False,
        )
    except typst.TypstError as exc:
        detail = run_notebooks.one_line((getattr(exc, "diagnostic", "") or str(exc)).strip())
        raise BuildError(f"{source.name}: typst error: {detail}") from None
    if warnings:
        text = run_notebooks.one_line("; ".join(str(w) for w in warnings))
        raise BuildError(f"{source.name}: typst warning (treated as an error): {text}")
    return pdf, len(re.findall(rb"/Type\s*/Page(?![s\w])", pdf))
