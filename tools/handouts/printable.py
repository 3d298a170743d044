"""Outputs made printable: cut, cleaned, and safe for pandoc and Typst.

An output longer than 60 lines is cut with a note ("… 9,940 more lines"), a
line longer than 400 characters likewise ("… 9,999,600 more characters");
a cell keeps at most 30 outputs; terminal colour codes, carriage-return
overwrites and control characters are removed; an output that only has
HTML, JavaScript or a widget prints a note ("(HTML output not shown in the
PDF)") instead of its Python repr; a LaTeX or Markdown rendering larger
than 20,000 characters falls back to the (cut) plain text.

In Markdown cells and outputs, a word of more than 400 characters (outside code spans,
math, link targets and web addresses) is cut likewise: pandoc's Typst
writer and Typst itself take minutes on one 300,000-character word.
Shorter long words get break opportunities in ``handouts/outputs.lua``.
"""

from __future__ import annotations

import copy
import re

import nbformat

from .. import run_notebooks

MAX_LINES = 60  # lines kept of one output
MAX_LINE_CHARS = 400  # characters kept of one output line (4 printed lines)
MAX_OUTPUTS = 30  # outputs kept of one cell
MAX_RICH_CHARS = 20_000  # larger text/latex or text/markdown: use the plain text
IMAGE_TYPES = ("image/png", "image/jpeg", "image/gif", "image/svg+xml")
OBJECT_REPR = re.compile(r"<[\w.]+ object(?: at 0x[0-9a-fA-F]+)?>")
CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f]")
LONG_RUN = re.compile(r"\S{60,}")  # typst cannot wrap a run without spaces: allow breaks in it
BREAK = "\u200b"  # zero-width space: a line-break opportunity, invisible
# spans of Markdown that are never cut: code, math, link targets, <autolinks>, web addresses
_KEPT = r"`[^`]*`|\$\$.*?\$\$|\$[^$\n]*\$|\]\([^)\s]{0,2000}\)|<[^<>\s]{1,2000}>|https?://[^\s)>\]]{1,1000}"
MARKDOWN_WORD = re.compile(f"({_KEPT})|([^\\s`$<\\[\\]*]{{{MAX_LINE_CHARS + 1},}})", re.S)
SVG_EXTERNAL = re.compile(r"""href\s*=\s*["'](?!data:|#)""")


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


def _cut_word(match: re.Match) -> str:
    word = match.group(2)
    if word is None:
        return match.group(0)
    rest = len(word) - MAX_LINE_CHARS
    return f"{word[:MAX_LINE_CHARS]} … {_n(rest, 'more character')} (cut for the handout)"


def cut_long_words(markdown: str) -> str:
    """A Markdown cell's source with each word longer than MAX_LINE_CHARS cut, with a note.

    >>> cut_long_words("x" * 500)[395:]
    'xxxxx … 100 more characters (cut for the handout)'
    >>> len(cut_long_words("`" + "y" * 500 + "`"))  # a code span is kept
    502
    """
    return MARKDOWN_WORD.sub(_cut_word, markdown)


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
    if "text/markdown" in kept:
        kept["text/markdown"] = cut_long_words(kept["text/markdown"])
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
        if cell.get("cell_type") == "markdown":
            cell["source"] = cut_long_words(_text(cell.get("source", "")))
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
