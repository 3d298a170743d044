"""Build the PDF handouts: one per notebook plus a combined handout with contents.

    python tools/build_handouts.py                 # execute fresh, then typeset
    python tools/build_handouts.py --stored        # typeset the stored outputs only
    python tools/build_handouts.py notebooks/02_stability.ipynb --out build/x

Route (pip-installed tools only, nothing fetched): the notebooks are executed
into ``<out>/executed/`` (sources untouched), pandoc from the
``pypandoc-binary`` wheel converts each to Typst with the Lua filter
``handouts/outputs.lua`` (one rendering per output: figure, typeset math or
table), and the ``typst`` wheel compiles it with ``handouts/style.typ`` and
the IPAexGothic font of ``matplotlib-fontja``.  System fonts are ignored and
the timestamp is the last commit's, so a rebuild gives identical bytes.

Before typesetting, each notebook's outputs are made printable (``prepare``):
an output longer than 60 lines is cut with a note ("… 9,940 more lines"), a
line longer than 400 characters likewise ("… 9,999,600 more characters");
a cell keeps at most 30 outputs; terminal colour codes, carriage-return
overwrites and control characters are removed; an output that only has
HTML, JavaScript or a widget prints a note ("(HTML output not shown in the
PDF)") instead of its Python repr; a LaTeX or Markdown rendering larger
than 20,000 characters falls back to the (cut) plain text.  An image in a
Markdown cell must be a file in the notebook's folder (or below it) named
by a relative path: URLs, absolute paths and paths leaving the folder are
refused.  Raw Typst in a notebook is never passed through, and equation
tags reach Typst as escaped strings.

Every failure is one line on stderr naming the notebook (and the cell or
file), with no Python traceback; the failed notebook's old PDF, its
intermediate files and the combined PDF are removed, so that no stale file
passes for a good one, and every PDF is written atomically.  Exit status 1:
a notebook failed when executed (a cell raised, ran longer than
``--timeout`` seconds, or killed the kernel).  Exit status 2: everything
else -- a bad option, a file that is not a valid notebook, a refused image,
a saved error output with ``--stored`` (unless the cell is tagged
``raises-exception``), a pandoc or Typst error or warning.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import datetime as dt
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))

sys.modules.setdefault("rfc3987_syntax", None)  # ~1 s of imports saved (see run_notebooks.py)
import kernel_zygote  # noqa: E402
import nbformat  # noqa: E402
import run_notebooks  # noqa: E402
from translate_notebook import (  # noqa: E402
    TranslationError,
    strip_translation_metadata,
    translate_notebook,
)

from derivations._atomic import write_bytes_atomically  # noqa: E402
from derivations.i18n.catalog import load_catalog  # noqa: E402
from derivations.i18n.figure_text import CATALOGS_VARIABLE  # noqa: E402

HANDOUTS = ROOT / "handouts"
COMBINED = "servo-z_handouts.pdf"
EXERCISES = "servo-z_exercises.pdf"  # the exercise notebook without its solutions
SOLUTIONS = "servo-z_solutions.pdf"  # ... with them, for the lecturer
LANGUAGES = ("en", "ja")  # "en": the notebooks as written; "ja": from notebooks/locale/ja/*.po
LOCALE = ROOT / "notebooks" / "locale"  # <locale>/ja/<notebook>.po, one catalog per notebook
HANDOUT_CATALOG = "_handouts.po"  # in <locale>/ja/: the words below, in Japanese

# The builder's own words: title block (see style.typ), contents, notes on cut outputs.
WORDS = {
    "experiment": "サーボモータのディジタル制御 — Digital control of a servo motor",
    "handout": "Handout (講義資料)",
    "licence": "Text and figures: CC BY 4.0 · code: BSD-3-Clause · report data anonymised",
    "title": "servo-z handouts",
    "contents": "Contents (目次)",
}
NOTES = (
    "… {1} more line (cut for the handout)",
    "… {1} more lines (cut for the handout)",
    "… {1} more character (cut for the handout)",
    "… {1} more characters (cut for the handout)",
    "… {1} more output (cut for the handout)",
    "… {1} more outputs (cut for the handout)",
    "(interactive widget not shown in the PDF)",
    "(HTML output not shown in the PDF)",
)
HANDOUT_TEXTS = (*WORDS.values(), *NOTES)  # what tools/i18n.py puts in HANDOUT_CATALOG


@dataclass(frozen=True)
class Edition:
    """One way of printing the notebooks.

    ``student``: prose, math, tables and figures -- every code cell's input
    is hidden unless the cell is tagged ``show-code`` (the one line that
    matters), a code cell without outputs disappears, and cells tagged
    ``solution`` are left out.  ``code``: today's view with all code and
    the solutions, for self-study.  ``solutions``: the student view with the
    solutions (only for the exercise notebook).
    """

    name: str
    folder: str  # under --out; "" for the top level
    hide_code: bool
    solutions: bool


STUDENT = Edition("student", "", hide_code=True, solutions=False)
CODE = Edition("code", "code", hide_code=False, solutions=True)
WITH_SOLUTIONS = Edition("solutions", "solutions", hide_code=True, solutions=True)
EDITIONS = (STUDENT, CODE)


def is_exercises(path: Path) -> bool:
    return path.stem.endswith("_exercises")


def edition_copy(nb, edition: Edition):
    """The cells of ``nb`` that ``edition`` prints, with hide tags set (see :class:`Edition`).

    >>> nb = nbformat.v4.new_notebook(cells=[
    ...     nbformat.v4.new_code_cell("import numpy"),
    ...     nbformat.v4.new_code_cell("1 + 1", outputs=[nbformat.v4.new_output(
    ...         "execute_result", {"text/plain": "2"}, execution_count=1)]),
    ...     nbformat.v4.new_markdown_cell("answer", metadata={"tags": ["solution"]})])
    >>> [c.metadata.get("tags") for c in edition_copy(nb, STUDENT).cells]
    [['hide-input']]
    >>> len(edition_copy(nb, CODE).cells)
    3
    """
    nb = copy.deepcopy(nb)
    kept = []
    for cell in nb.cells:
        tags = list(cell.get("metadata", {}).get("tags", []))
        if "solution" in tags and not edition.solutions:
            continue
        if cell.cell_type == "code" and edition.hide_code and "show-code" not in tags:
            if not cell.get("outputs"):
                continue  # set-up and assertion cells: nothing to show
            if "hide-input" not in tags:
                tags.append("hide-input")
        if tags:
            cell.setdefault("metadata", {})["tags"] = tags
        kept.append(cell)
    nb.cells = kept
    return nb


NAME = re.compile(r"^\d\d_[A-Za-z0-9_]+\.ipynb$")


MAX_LINES = 60  # lines kept of one output
MAX_LINE_CHARS = 400  # characters kept of one output line (4 printed lines)
MAX_OUTPUTS = 30  # outputs kept of one cell
MAX_RICH_CHARS = 20_000  # larger text/latex or text/markdown: use the plain text
PANDOC_TIMEOUT = 300  # s; pandoc only ever sees cut outputs, so this is a safety net
IMAGE_TYPES = ("image/png", "image/jpeg", "image/gif", "image/svg+xml")
OBJECT_REPR = re.compile(r"<[\w.]+ object(?: at 0x[0-9a-fA-F]+)?>")
CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f]")
LONG_RUN = re.compile(r"\S{60,}")  # typst cannot wrap a run without spaces: allow breaks in it
BREAK = "\u200b"  # zero-width space: a line-break opportunity, invisible
SVG_EXTERNAL = re.compile(r"""href\s*=\s*["'](?!data:|#)""")


class BuildError(RuntimeError):
    """The build cannot go on; the message names the notebook or option."""


def _n(count: int, word: str) -> str:
    return f"{count:,} {word}{'' if count == 1 else 's'}"


def _clean_line(line: str) -> str:
    line = run_notebooks.strip_ansi(line)
    if "\r" in line:  # a terminal shows what was written after the last carriage return
        line = line.rstrip("\r").rsplit("\r", 1)[-1]
    while "\b" in line:  # a backspace erases the character before it
        i = line.index("\b")
        line = line[: max(i - 1, 0)] + line[i + 1 :]
    return CONTROL.sub("", line).replace("\t", "    ")


def _breakable(match: re.Match) -> str:
    run = match.group(0)
    return BREAK.join(run[i : i + 10] for i in range(0, len(run), 10))


def cut_text(text: str) -> str:
    """Printable text of one output: cleaned, at most MAX_LINES lines of MAX_LINE_CHARS.

    >>> cut_text("a\\n" * 100).splitlines()[-1]
    '… 40 more lines (cut for the handout)'
    >>> cut_text("\\x1b[31mred\\x1b[0m " + "x" * 500).replace(BREAK, "")[396:]
    'xxxx … 104 more characters (cut for the handout)'
    """
    ends_with_newline = text.endswith("\n")
    parts = text.split("\n", MAX_LINES)
    rest = 0
    if len(parts) > MAX_LINES:
        rest = parts.pop().count("\n") + 1
        if ends_with_newline:
            rest -= 1
    elif ends_with_newline:
        parts.pop()
    lines = []
    for line in parts:
        line = _clean_line(line)
        if len(line) > MAX_LINE_CHARS:
            cut = len(line) - MAX_LINE_CHARS
            line = f"{line[:MAX_LINE_CHARS]} … {_n(cut, 'more character')} (cut for the handout)"
        lines.append(LONG_RUN.sub(_breakable, line))
    if rest > 0:
        lines.append(f"… {_n(rest, 'more line')} (cut for the handout)")
    return "\n".join(lines) + ("\n" if ends_with_newline or rest else "")


def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else str(value)


def _printable_data(data: dict) -> dict:
    """The renderings of one rich output that the handout can show, made safe."""
    kept = {}
    images = [k for k in IMAGE_TYPES if k in data]
    for key in images:
        if key == "image/svg+xml":
            if len(images) > 1 or SVG_EXTERNAL.search(_text(data[key])):
                continue  # a raster copy is safer; an SVG must not load outside files
        kept[key] = data[key]
    for key in ("text/latex", "text/markdown"):
        if key in data and len(_text(data[key])) <= MAX_RICH_CHARS:
            kept[key] = _text(data[key])
    plain = _text(data.get("text/plain", ""))
    if not kept:
        others = [k for k in data if k != "text/plain"]
        if "application/vnd.jupyter.widget-view+json" in data:
            plain = "(interactive widget not shown in the PDF)"
        elif others and (not plain.strip() or OBJECT_REPR.fullmatch(plain.strip())):
            kind = "HTML" if "text/html" in data else others[0]
            plain = f"({kind} output not shown in the PDF)"
        elif not plain.strip() and not others:
            return {}
    kept["text/plain"] = cut_text(plain) if plain else plain
    return kept


def prepare(nb, name: str, stored: bool):
    """A copy of ``nb`` whose outputs the handout can print (see the module docstring).

    Raises BadNotebook for a saved error output when ``stored`` (a cell
    tagged ``raises-exception`` may keep one: its traceback is printed).
    """
    nb = copy.deepcopy(nb)
    for index, cell in enumerate(nb.cells, start=1):
        if cell.get("cell_type") != "code":
            continue
        allowed = "raises-exception" in cell.get("metadata", {}).get("tags", [])
        outputs = []
        for out in cell.get("outputs", []):
            kind = out.get("output_type")
            if kind == "error":
                if not allowed:
                    what = f"{out.get('ename')}: {run_notebooks.strip_ansi(str(out.get('evalue')))}"
                    raise run_notebooks.BadNotebook(
                        f"{name}: {run_notebooks.cell_label(nb, index)} holds a saved error "
                        f"output ({run_notebooks.one_line(what, 200)}); re-run the notebook "
                        "(make notebooks), or tag the cell raises-exception if the error is meant"
                    )
                text = "\n".join(_text(line) for line in out.get("traceback", [])) + "\n"
                out = {"output_type": "stream", "name": "stderr", "text": text}
                kind = "stream"
            if kind == "stream":
                text = _text(out.get("text", ""))
                last = outputs[-1] if outputs else None
                if last and last["output_type"] == "stream" and last["name"] == out.get("name"):
                    last["text"] += text  # one block per stream, cut once
                else:
                    outputs.append(
                        {"output_type": "stream", "name": out.get("name", "stdout"), "text": text}
                    )
            elif kind in ("execute_result", "display_data"):
                data = _printable_data(out.get("data", {}))
                if data:
                    out["data"] = nbformat.from_dict(data)
                    out["metadata"] = {
                        k: v for k, v in out.get("metadata", {}).items() if k in data
                    }
                    outputs.append(out)
        for out in outputs:
            if out["output_type"] == "stream":
                out["text"] = cut_text(out["text"])
        if len(outputs) > MAX_OUTPUTS:
            dropped = len(outputs) - MAX_OUTPUTS
            outputs = outputs[:MAX_OUTPUTS] + [
                {
                    "output_type": "stream",
                    "name": "stdout",
                    "text": f"… {_n(dropped, 'more output')} (cut for the handout)\n",
                }
            ]
        cell["outputs"] = [nbformat.from_dict(o) for o in outputs]
    return nb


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
    bodies: list[Path], version: str, date: str, combined: bool, language: str = "en", words=None
) -> str:
    """The Typst main file of one PDF; ``words`` (default :data:`WORDS`) in the edition's language."""
    words = words or WORDS
    tb = ", ".join(f"{k}: {_typst_string(words[k])}" for k in ("experiment", "handout", "licence"))
    common = f"version: {_typst_string(version)}, date: {_typst_string(date)}, words: ({tb})"
    head = (
        f'#import "style.typ": *\n'
        f"#show: handout.with(version: {_typst_string(version)}, date: {_typst_string(date)}, "
        f"combined: {'true' if combined else 'false'}, language: {_typst_string(language)}, "
        f"name: {_typst_string(words['title'])})\n"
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


TIMINGS = "timings.json"  # in <out>/executed/: each notebook's last build (execute + typeset) time


def _load_timings(exec_dir: Path) -> dict:
    """The last build's execution times (for scheduling only; never affects a PDF)."""
    try:
        data = json.loads((exec_dir / TIMINGS).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {k: float(v) for k, v in data.items() if isinstance(v, (int, float))}


def _estimate(nb) -> float:
    """Seconds a first build may take on ``nb``: code and figures (drawn twice) to execute,
    prose to typeset in four editions."""
    code = sum(len(c.source) for c in nb.cells if c.cell_type == "code")
    prose = sum(len(c.source) for c in nb.cells if c.cell_type == "markdown")
    figures = sum(
        "image/png" in o.get("data", {})
        for c in nb.cells
        if c.cell_type == "code"
        for o in c.outputs
    )
    return code / 2000 + 1.2 * figures + prose / 4000


def _save_timings(exec_dir: Path, timings: dict) -> None:
    exec_dir.mkdir(parents=True, exist_ok=True)
    write_bytes_atomically(
        exec_dir / TIMINGS, json.dumps(timings, indent=1, sort_keys=True).encode("utf-8")
    )


def _parse(argv):
    p = argparse.ArgumentParser(
        prog="python tools/build_handouts.py", description=__doc__.split("\n\n")[0]
    )
    p.add_argument(
        "notebooks",
        nargs="*",
        type=Path,
        help="notebook paths, or names in notebooks/ (default: every notebook there)",
    )
    p.add_argument("--out", type=Path, default=ROOT / "build" / "handouts", help="output folder")
    p.add_argument(
        "--stored", action="store_true", help="do not execute; typeset the stored outputs"
    )
    p.add_argument("--jobs", type=int, default=3, help="notebooks executed in parallel (default 3)")
    p.add_argument(
        "--timeout",
        type=run_notebooks.positive_int,
        default=run_notebooks.TIMEOUT,
        help=f"seconds a cell may run (default {run_notebooks.TIMEOUT})",
    )
    p.add_argument(
        "--lang",
        default=None,
        help="languages, comma-separated: en, ja (ja goes to <out>/ja/; default: en,ja when "
        "every notebook has a catalog in notebooks/locale/ja/ and --stored is not given, else en)",
    )
    p.add_argument(
        "--locale",
        type=Path,
        default=LOCALE,
        help="folder of the catalogs, <locale>/ja/<notebook>.po (default notebooks/locale)",
    )
    p.add_argument(
        "--notebooks-out",
        type=Path,
        default=None,
        help="where the translated notebooks go (default: <out>/../notebooks for the default "
        "--out, else <out>/notebooks)",
    )
    p.add_argument(
        "--no-zygote",
        action="store_true",
        help="start every kernel from scratch instead of forking one that has imported "
        "the libraries (tools/kernel_zygote.py)",
    )
    p.add_argument(
        "--no-combined",
        action="store_true",
        help="skip the combined handout (skipped anyway for a single notebook)",
    )
    args = p.parse_args(argv)
    if args.lang is not None:
        langs = [x.strip() for x in args.lang.split(",") if x.strip()]
        if not langs or any(x not in LANGUAGES for x in langs):
            p.error(f"--lang: expected en, ja or en,ja, got {args.lang!r}")
        args.lang = [x for x in LANGUAGES if x in langs]
    if args.notebooks_out is None:
        default = ROOT / "build" / "handouts"
        args.notebooks_out = (
            default.parent / "notebooks"
            if args.out.resolve() == default
            else args.out / "notebooks"
        )
    if args.jobs < 1:
        p.error(f"--jobs must be at least 1, got {args.jobs}")
    if args.out.exists() and not args.out.is_dir():
        p.error(f"--out {args.out} exists and is not a folder")
    for folder in (args.notebooks_out, args.notebooks_out / "ja"):
        if folder.exists() and not folder.is_dir():
            p.error(f"--notebooks-out: {folder} exists and is not a folder")
    paths = [
        (n if n.exists() or n.parent != Path(".") else run_notebooks.NOTEBOOKS / n).resolve()
        for n in args.notebooks
    ] or run_notebooks.notebook_paths()
    for n in paths:
        if not n.is_file():
            p.error(f"no such notebook: {n}")
        if not NAME.match(n.name):
            p.error(
                f"{n.name}: notebook names must look like 01_name.ipynb (number, underscore, no spaces)"
            )
    if not paths:
        p.error("no notebooks found in notebooks/")
    if args.lang is None:
        # Japanese needs a catalog per notebook, and an execution: the kernels
        # draw the Japanese figures (stored outputs hold only the English ones)
        translated = all((args.locale / "ja" / f"{n.stem}.po").is_file() for n in paths)
        args.lang = list(LANGUAGES) if translated and not args.stored else ["en"]
    return args, paths


def _show(path: Path) -> str:
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def _remove_stale(out: Path, stem: str | None) -> None:
    """Remove a failed notebook's PDFs and intermediate files, and the combined PDFs."""
    names = []
    for prefix in ("", "ja/"):
        names += [f"{prefix}{COMBINED}", f"{prefix}{CODE.folder}/{COMBINED}"]
        names += [f"{prefix}{EXERCISES}", f"{prefix}{SOLUTIONS}"]
        if stem is None:
            continue
        for edition in (*EDITIONS, WITH_SOLUTIONS):
            sub = f"{edition.folder}/" if edition.folder else ""
            typ = f"typst/{prefix}{edition.name}"
            names += [
                f"{prefix}{sub}{stem}.pdf",
                f"{typ}/{stem}.ipynb",
                f"{typ}/{stem}.typ",
                f"{typ}/{stem}.main.typ",
            ]
            shutil.rmtree(out / typ / "media" / stem, ignore_errors=True)
    if stem is not None:
        names.append(f"executed/{stem}.ipynb")
    for name in names:
        path = out / name
        if path.is_file():
            path.unlink()
            if path.suffix == ".pdf":
                print(f"removed stale {path}", file=sys.stderr)


def _fail(out: Path, label: str, stem: str | None, exc: Exception) -> int:
    print(f"{label}: FAILED", flush=True)
    print(f"error: {run_notebooks.one_line(exc, 2000)}", file=sys.stderr)
    _remove_stale(out, stem)
    return 1 if isinstance(exc, run_notebooks.NotebookError) else 2


def main(argv=None) -> int:
    args, paths = _parse(argv)
    out = args.out.resolve()
    try:
        with _kernels(args) as kernel:
            args.kernel = kernel
            return _build(args, paths, out)
    except KeyboardInterrupt:
        print("error: interrupted; the PDFs of this build were not all written", file=sys.stderr)
        _remove_stale(out, None)
        return 130


@contextlib.contextmanager
def _kernels(args):
    """The kernel spec to execute with: forked from a zygote (default) or Jupyter's own."""
    if args.stored or args.no_zygote or not hasattr(os, "fork"):
        yield None
        return
    with tempfile.TemporaryDirectory(prefix="servo-z-kernels-") as tmp:
        sock = Path(tmp) / "zygote.sock"
        zygote = subprocess.Popen(
            [sys.executable, str(Path(kernel_zygote.__file__).resolve()), "serve", str(sock)],
            stdin=subprocess.DEVNULL,
        )
        try:
            yield kernel_zygote.KERNEL_NAME, str(kernel_zygote.kernel_spec_dir(Path(tmp), sock))
        finally:
            zygote.terminate()
            try:
                zygote.wait(timeout=10)
            except subprocess.TimeoutExpired:
                zygote.kill()


def _catalogs(paths: list[Path], langs: list[str], locale: Path) -> dict:
    """Per notebook, the Japanese catalog (its own entries and the handout's words)."""
    if "ja" not in langs:
        return {}
    found = {}
    words = locale / "ja" / HANDOUT_CATALOG
    for path in paths:
        po = locale / "ja" / f"{path.stem}.po"
        for needed in (po, words):
            if not needed.is_file():
                raise TranslationError(
                    f"{path.name}: no Japanese catalog {_show(needed)} (run python tools/i18n.py "
                    "update, then translate it; or build with --lang en)"
                )
        try:
            found[path.name] = load_catalog([po, words])
        except (OSError, ValueError) as exc:
            raise TranslationError(
                f"{po.name}: not a readable PO file: {run_notebooks.one_line(exc)}"
            ) from None
    return found


def _japanese_words(catalogs: dict) -> dict:
    catalog = next(iter(catalogs.values()))
    try:
        return {k: catalog.static(v) for k, v in WORDS.items()}
    except KeyError as exc:
        raise TranslationError(f"{HANDOUT_CATALOG}: {exc}") from None


def _build(args, paths: list[Path], out: Path) -> int:
    typ_dir, exec_dir = out / "typst", out / "executed"
    langs = args.lang
    n = len(paths)
    notebooks = []
    for i, path in enumerate(paths, start=1):  # every file is checked before any runs
        try:
            nb = run_notebooks.load(path)
            if args.stored:
                nb = prepare(nb, path.name, stored=True)
        except run_notebooks.BadNotebook as exc:
            return _fail(out, f"[{i}/{n}] {path.name}", path.stem, exc)
        notebooks.append(nb)
    try:
        catalogs = _catalogs(paths, langs, args.locale)
        words = {"en": WORDS, **({"ja": _japanese_words(catalogs)} if catalogs else {})}
    except TranslationError as exc:
        return _fail(out, "translations", None, exc)
    if catalogs:  # the kernels draw each figure a second time, in Japanese
        os.environ[CATALOGS_VARIABLE] = os.pathsep.join(
            str(p) for p in sorted((args.locale / "ja").glob("*.po"))
        )
    for lang in langs:
        for edition in (*EDITIONS, WITH_SOLUTIONS):
            folder = _typ_folder(typ_dir, lang, edition)
            folder.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(HANDOUTS / "style.typ", folder / "style.typ")
    version, date, stamp = version_and_date()
    start = time.perf_counter()

    def execute(path: Path, nb):
        t0 = time.perf_counter()
        if args.stored:
            return nb, nb, 0.0
        nb = run_notebooks.execute(path, args.timeout, nb=nb, kernel=args.kernel)
        run_notebooks.write_atomically(nb, exec_dir / path.name)
        return nb, prepare(nb, path.name, stored=False), time.perf_counter() - t0

    def typeset(path: Path, printable, edition: Edition, lang: str) -> tuple[Path, bytes, int]:
        folder = _typ_folder(typ_dir, lang, edition)
        source = folder / path.name  # the printable copy pandoc reads
        run_notebooks.write_atomically(edition_copy(printable, edition), source)
        body = to_typst(source, folder, folder=path.parent)
        single = folder / f"{path.stem}.main.typ"
        single.write_text(
            wrapper([body], version, date, False, lang, words[lang]), encoding="utf-8"
        )
        pdf, pages = compile_pdf(single, stamp)
        return body, pdf, pages

    def work(path: Path, nb):
        """Execute (unless --stored), translate and typeset every edition, in a worker thread."""
        executed, printable, seconds = execute(path, nb)
        t0 = time.perf_counter()
        printable_in = {}
        if "en" in langs:
            printable_in["en"] = strip_translation_metadata(printable)
        if "ja" in langs:
            catalog = catalogs[path.name]
            printable_in["ja"] = translate_notebook(printable, catalog, path.name)
            ja_notebook = translate_notebook(executed, catalog, path.name)
        else:
            ja_notebook = None
        done = {}
        for lang, copy_ in printable_in.items():
            for e in EDITIONS:
                done[lang, e.name] = typeset(path, copy_, e, lang)
            if is_exercises(path):
                done[lang, WITH_SOLUTIONS.name] = typeset(path, copy_, WITH_SOLUTIONS, lang)
        return seconds, done, ja_notebook, time.perf_counter() - t0

    bodies: dict = {(lang, e.name): [] for lang in langs for e in EDITIONS}
    timings = _load_timings(exec_dir)
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        # the slowest notebooks (by the last build's times, else by an estimate) start first
        order = sorted(range(n), key=lambda j: -timings.get(paths[j].name, _estimate(notebooks[j])))
        futures = {j: pool.submit(work, paths[j], notebooks[j]) for j in order}
        for i, path in enumerate(paths, start=1):
            try:
                seconds, done, ja_notebook, typeset_seconds = futures[i - 1].result()
            except (
                run_notebooks.NotebookError,
                run_notebooks.BadNotebook,
                BuildError,
                TranslationError,
            ) as exc:
                for f in futures.values():
                    f.cancel()
                (args.notebooks_out / "ja" / path.name).unlink(missing_ok=True)
                return _fail(out, f"[{i}/{n}] {path.name}", path.stem, exc)
            timings[path.name] = seconds + typeset_seconds  # the whole work of the notebook
            for (lang, edition_name), (body, pdf, _) in done.items():
                root = out / "ja" if lang == "ja" else out
                if edition_name == WITH_SOLUTIONS.name:
                    write_bytes_atomically(root / EXERCISES, done[lang, STUDENT.name][1])
                    write_bytes_atomically(root / SOLUTIONS, pdf)
                    continue
                edition = STUDENT if edition_name == STUDENT.name else CODE
                write_bytes_atomically(root / edition.folder / f"{path.stem}.pdf", pdf)
                bodies[lang, edition_name].append(body)
            if ja_notebook is not None and not args.stored:
                run_notebooks.write_atomically(ja_notebook, args.notebooks_out / "ja" / path.name)
            ran = "stored outputs" if args.stored else f"executed {seconds:.1f} s"
            counts = ", ".join(
                f"{lang} {k} {v[2]}" if len(langs) > 1 else f"{k} {v[2]}"
                for (lang, k), v in done.items()
            )
            print(
                f"[{i}/{n}] {path.name}: {ran}, typeset {typeset_seconds:.2f} s, "
                f"pages: {counts} -> {_show(out / f'{path.stem}.pdf')}",
                flush=True,
            )
    if not args.stored:
        _save_timings(exec_dir, timings)
    if not args.no_combined and n > 1:
        jobs = []
        for lang in langs:
            for edition in EDITIONS:
                combined = _typ_folder(typ_dir, lang, edition) / "combined.main.typ"
                combined.write_text(
                    wrapper(bodies[lang, edition.name], version, date, True, lang, words[lang]),
                    encoding="utf-8",
                )
                jobs.append((lang, edition, combined))
        # typst releases the GIL: the combined handouts compile side by side
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            compiled = [pool.submit(compile_pdf, combined, stamp) for *_, combined in jobs]
            for (lang, edition, _), future in zip(jobs, compiled, strict=True):
                try:
                    pdf, pages = future.result()
                except BuildError as exc:
                    return _fail(out, "combined handout", None, exc)
                target = (out / "ja" if lang == "ja" else out) / edition.folder / COMBINED
                write_bytes_atomically(target, pdf)
                label = f"{lang}, {edition.name}" if len(langs) > 1 else edition.name
                print(f"combined handout ({label}): {pages} pages -> {_show(target)}", flush=True)
    print(f"{n} handout{'s' if n != 1 else ''} in {time.perf_counter() - start:.1f} s")
    return 0


def _typ_folder(typ_dir: Path, lang: str, edition: Edition) -> Path:
    return typ_dir / edition.name if lang == "en" else typ_dir / lang / edition.name


if __name__ == "__main__":
    sys.exit(main())
