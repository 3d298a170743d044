"""Issue 12, the handout builder: bad input never gives a traceback, a hang or a runaway.

Every case builds one tiny notebook in ``tmp_path`` and asserts the exit
status, that the one-line message names the notebook (and the cell or
file), that stderr holds no Python traceback, and that no PDF is left for a
failed notebook (an old one is planted first).  Cases that fail before
typesetting (the file is checked first) run in milliseconds; the ones that
typeset a small PDF take well under a second; the ones that start a kernel
are marked ``slow``.

Exit status: 1 when a notebook fails while executing (a cell raised, timed
out, killed the kernel), 2 for every other failure (see the docstrings of
``tools.handouts`` and ``tools.run_notebooks``).
"""

from __future__ import annotations

import base64
import json
import os
import subprocess
import sys
from pathlib import Path

import nbformat
import pypdf
import pytest
from nbformat.v4 import (
    new_code_cell,
    new_markdown_cell,
    new_notebook,
    new_output,
    new_raw_cell,
)

from tools import run_notebooks
from tools.handouts import build as build_handouts

ROOT = Path(__file__).resolve().parents[2]

# a 1x1 PNG
PNG = base64.b64decode(
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAIAAACQd1PeAAAADElEQVR4nGP4z8AAAAMBAQDJ/pLvAAAAAElFTkSuQmCC"
)
NAME = "01_case.ipynb"


def notebook(*cells, kernel=True):
    nb = new_notebook(cells=[new_markdown_cell("# Case"), *cells])
    if kernel:
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3"}
    return nb


def code(source="x", outputs=(), tags=()):
    cell = new_code_cell(source)
    cell.outputs = [new_output(**o) if isinstance(o, dict) else o for o in outputs]
    if tags:
        cell.metadata["tags"] = list(tags)
    return cell


def stream(text, name="stdout"):
    return {"output_type": "stream", "name": name, "text": text}


def display(data):
    return {"output_type": "display_data", "data": data}


def error(ename="ZeroDivisionError", evalue="division by zero"):
    return {
        "output_type": "error",
        "ename": ename,
        "evalue": evalue,
        "traceback": ["\x1b[0;31m---------\x1b[0m", f"\x1b[0;31m{ename}\x1b[0m: {evalue}"],
    }


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "nb").mkdir()
    return tmp_path / "nb"


@pytest.fixture
def out(tmp_path):
    """An output folder holding stale PDFs that a failed build must remove."""
    out = tmp_path / "out"
    out.mkdir()
    (out / NAME.replace(".ipynb", ".pdf")).write_bytes(b"%PDF-1.7 stale")
    (out / build_handouts.COMBINED).write_bytes(b"%PDF-1.7 stale")
    return out


def write(folder, content):
    path = folder / NAME
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif isinstance(content, str):
        path.write_text(content, encoding="utf-8")
    else:
        nbformat.write(content, path)
    return path


def build(path, out, capsys, *extra):
    code_ = build_handouts.main([str(path), "--out", str(out), *extra])
    captured = capsys.readouterr()
    return code_, captured.out, captured.err


def assert_clean_failure(code_, err, out, status, *fragments):
    assert code_ == status, err
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.startswith("error:")]
    assert len(lines) == 1, err  # one line of error
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    assert not (out / NAME.replace(".ipynb", ".pdf")).exists(), "stale PDF left in place"
    assert not (out / build_handouts.COMBINED).exists(), "stale combined PDF left in place"
    assert not list(out.rglob("*.tmp"))
    assert not (out / "executed" / NAME).exists()


def pdf_text(out):
    reader = pypdf.PdfReader(out / NAME.replace(".ipynb", ".pdf"))
    return "".join(page.extract_text() for page in reader.pages), len(reader.pages)


# --- files that are not notebooks: refused before anything runs (fast) ---------------------

_valid = json.loads(nbformat.writes(notebook(code("1"))))


def _without(key):
    data = json.loads(json.dumps(_valid))
    del data[key]
    return json.dumps(data)


def _cell_patch(**changes):
    data = json.loads(json.dumps(_valid))
    data["cells"][1].update(changes)
    return json.dumps(data)


NOT_NOTEBOOKS = {
    "empty file": ("", "invalid JSON at line 1"),
    "not JSON": ("this is not json", "invalid JSON at line 1, column 1"),
    "truncated JSON": (nbformat.writes(notebook(code("1")))[:200], "invalid JSON"),
    "not UTF-8": (b"\xff\xfe\x00\x01binary", "not UTF-8"),
    "JSON null": ("null", "no 'nbformat' version"),
    "JSON list": ("[1, 2, 3]", "no 'nbformat' version"),
    "JSON without nbformat": ('{"cells": []}', "no 'nbformat' version"),
    "nbformat 99": (
        '{"nbformat": 99, "nbformat_minor": 0, "cells": [], "metadata": {}}',
        "not a valid Jupyter notebook",
    ),
    "no cells": (_without("cells"), "not a valid Jupyter notebook"),
    "no metadata": (_without("metadata"), "not a valid Jupyter notebook"),
    "unknown cell type": (_cell_patch(cell_type="spreadsheet"), "not a valid Jupyter notebook"),
    "source is a number": (_cell_patch(source=42), "not a valid Jupyter notebook"),
    "bogus output type": (
        _cell_patch(outputs=[{"output_type": "bogus"}]),
        "not a valid Jupyter notebook",
    ),
    "deeply nested JSON": ("[" * 100_000 + "]" * 100_000, "not a notebook"),
}


@pytest.mark.parametrize("content, message", NOT_NOTEBOOKS.values(), ids=NOT_NOTEBOOKS.keys())
def test_builder_refuses_a_file_that_is_not_a_notebook(folder, out, capsys, content, message):
    path = write(folder, content)
    code_, _, err = build(path, out, capsys, "--stored")
    assert_clean_failure(code_, err, out, 2, NAME, message)


@pytest.mark.parametrize("content, message", NOT_NOTEBOOKS.values(), ids=NOT_NOTEBOOKS.keys())
def test_runner_refuses_a_file_that_is_not_a_notebook(folder, tmp_path, capsys, content, message):
    path = write(folder, content)
    before = path.read_bytes()
    stale = tmp_path / "executed"
    stale.mkdir()
    (stale / NAME).write_text("stale", encoding="utf-8")
    assert run_notebooks.main([str(path), "--out", str(stale)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and f"{NAME}: " in err and message in err
    assert len([line for line in err.splitlines() if line.startswith("error:")]) == 1
    assert path.read_bytes() == before and not (stale / NAME).exists()


def test_a_bad_file_is_refused_before_any_notebook_runs(folder, out, capsys):
    good = folder / "02_good.ipynb"
    nbformat.write(notebook(code("import time; time.sleep(600)")), good)  # would hang
    bad = write(folder, "{")
    code_ = build_handouts.main([str(good), str(bad), "--out", str(out)])  # good one first
    err = capsys.readouterr().err
    assert_clean_failure(code_, err, out, 2, NAME, "invalid JSON")


@pytest.mark.parametrize("tool", ["tools.handouts", "tools.run_notebooks"])
def test_no_traceback_from_the_command_line(folder, tmp_path, tool):
    path = write(folder, '{"nbformat": 4, "cells": "oops"}')
    proc = subprocess.run(
        [sys.executable, "-m", tool, str(path), "--out", str(tmp_path / "o")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "PYTHONWARNINGS": "default"},
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines()[-1].startswith(f"error: {NAME}: not a valid Jupyter")


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--timeout", "0"], "must be at least 1"),
        (["--timeout", "ten"], "must be a whole number"),
        (["--timeout", "-5"], "must be at least 1"),
    ],
)
@pytest.mark.parametrize("main", [build_handouts.main, run_notebooks.main], ids=["build", "run"])
def test_bad_timeout_option(main, argv, message, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2 and message in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--lang", "fr"], "--lang: expected en, ja or en,ja, got 'fr'"),
        (["--lang", ","], "--lang: expected en, ja or en,ja"),
        (["--notebooks-out", "{file}"], "--notebooks-out: {file} exists and is not a folder"),
        (["--notebooks-out", "{dir}"], "--notebooks-out: {dir}/ja exists and is not a folder"),
    ],
)
def test_bad_language_options(argv, message, tmp_path, capsys):
    (tmp_path / "file").write_text("x")
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "ja").write_text("x")
    names = {"file": str(tmp_path / "file"), "dir": str(tmp_path / "d")}
    with pytest.raises(SystemExit) as info:
        build_handouts.main([a.format(**names) for a in argv])
    assert info.value.code == 2 and message.format(**names) in capsys.readouterr().err


# --- --stored with a saved error output (fast: refused before typesetting) ----------------


def test_stored_error_output_is_refused_naming_the_cell(folder, out, capsys):
    path = write(folder, notebook(code("x = 1"), code("1 / 0", [error()])))
    code_, _, err = build(path, out, capsys, "--stored")
    assert_clean_failure(
        code_, err, out, 2, NAME, "cell 3 ('1 / 0')", "saved error output", "ZeroDivisionError"
    )
    assert "\x1b" not in err


def test_stored_error_output_with_colour_codes_in_the_value(folder, out, capsys):
    bad = error("ValueError", "\x1b[1mbad\x1b[0m value")
    path = write(folder, notebook(code("f()", [stream("before\n"), bad])))
    code_, _, err = build(path, out, capsys, "--stored")
    assert_clean_failure(code_, err, out, 2, "cell 2 ('f()')", "ValueError: bad value")


# --- images: only files in the notebook's folder (pandoc + the filter, no Typst) ----------


def image_case(folder, tmp_path, src, cell_type="markdown"):
    (tmp_path / "secret.png").write_bytes(PNG)  # outside the notebook's folder
    (folder / "inside.png").write_bytes(PNG)
    if cell_type == "markdown":
        cell = new_markdown_cell(f"A figure: {src}")
    else:
        cell = code("show()", [display({"text/markdown": src, "text/plain": "<Markdown>"})])
    return write(folder, notebook(cell))


REFUSED_IMAGES = {
    "absolute path": ("![x]({secret})", "an absolute path"),
    "parent folder": ("![x](../secret.png)", "outside the notebook's folder"),
    "sneaky parent": ("![x](sub/../../secret.png)", "outside the notebook's folder"),
    "http URL": ("![x](http://127.0.0.1:9/a.png)", "a URL"),
    "file URL": ("![x](file://{secret})", "a URL"),
    "percent escapes": ("![x](%2e%2e/secret.png)", "%-escapes"),
    "missing file": ("![x](nowhere.png)", "not found"),
    "HTML img tag": ('<p><img src="{secret}"></p>', "an absolute path"),
    "symbolic link out": ("![x](link.png)", "a link to a file outside"),
}


@pytest.mark.parametrize("cell_type", ["markdown", "markdown output"])
@pytest.mark.parametrize("src, message", REFUSED_IMAGES.values(), ids=REFUSED_IMAGES.keys())
def test_image_outside_the_folder_is_refused(
    folder, tmp_path, out, capsys, src, message, cell_type
):
    src = src.format(secret=tmp_path / "secret.png")
    path = image_case(folder, tmp_path, src, cell_type)
    (folder / "link.png").symlink_to(tmp_path / "secret.png")
    code_, _, err = build(path, out, capsys, "--stored")
    assert_clean_failure(code_, err, out, 2, NAME, "cell 2", "refused", message)
    assert not list((out / "typst").rglob("*.png")), "the refused file was copied"


@pytest.mark.parametrize("src", ["![x](inside.png)", "![x](sub/deeper.png)", "![x](./inside.png)"])
def test_image_beside_the_notebook_is_found(folder, tmp_path, out, capsys, src):
    (folder / "sub").mkdir()
    (folder / "sub" / "deeper.png").write_bytes(PNG)
    path = image_case(folder, tmp_path, src)
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    reader = pypdf.PdfReader(out / "01_case.pdf")
    xobjects = reader.pages[0]["/Resources"].get("/XObject", {})
    assert any(x.get_object()["/Subtype"] == "/Image" for x in xobjects.values())


# --- content that reached Typst as code ----------------------------------------------------


def test_equation_tag_cannot_run_typst_code(folder, out, capsys):
    (out / "typst").mkdir()
    attack = r'$$x = 1 \tag{1") + read("style.typ") + ("}$$'
    path = write(folder, notebook(new_markdown_cell(attack)))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    text, _ = pdf_text(out)
    assert "servo-z handouts: page" not in text  # style.typ's first line was not read
    assert 'read("style.typ")' in text  # the tag is printed as written


@pytest.mark.parametrize(
    "cell",
    [
        new_raw_cell('#read("style.typ")', metadata={"raw_mimetype": "text/typst"}),
        new_raw_cell('#read("style.typ")', metadata={"format": "typst"}),
        new_markdown_cell('```{=typst}\n#read("style.typ")\n```'),
        new_markdown_cell('Inline `#read("style.typ")`{=typst} raw.'),
    ],
    ids=["raw cell mimetype", "raw cell format", "raw block", "raw inline"],
)
def test_raw_typst_is_not_passed_through(folder, out, capsys, cell):
    path = write(folder, notebook(cell))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    text, _ = pdf_text(out)
    assert "servo-z handouts: page" not in text


# --- outputs made printable ----------------------------------------------------------------


def test_ten_thousand_lines_are_cut_with_a_note(folder, out, capsys):
    text = "".join(f"line {i}\n" for i in range(10_000))
    path = write(folder, notebook(code("loop()", [stream(text)])))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    pdf, pages = pdf_text(out)
    assert pages <= 3 and "line 59" in pdf and "line 60\n" not in pdf
    assert "9,940 more lines (cut for the handout)" in pdf


def test_one_long_line_is_cut_with_a_note(folder, out, capsys):
    path = write(folder, notebook(code("print(s)", [stream("y" * 1_000_000 + "\n")])))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    pdf, pages = pdf_text(out)
    assert pages <= 2 and "999,600 more characters (cut for the handout)" in pdf
    assert "".join(pdf.split()).count("y") >= 400  # wrapped, all shown


def test_many_small_outputs_are_cut(folder, out, capsys):
    outputs = [display({"text/plain": f"value {i}"}) for i in range(500)]
    path = write(folder, notebook(code("show()", outputs)))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    pdf, _ = pdf_text(out)
    assert "value 29" in pdf and "value 30" not in pdf and "470 more outputs" in pdf


def test_many_stream_chunks_are_one_block(folder, out, capsys):
    outputs = [stream(f"chunk {i}\n") for i in range(1000)]
    path = write(folder, notebook(code("loop()", outputs)))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    pdf, pages = pdf_text(out)
    assert pages <= 3 and "940 more lines" in pdf


def test_colour_codes_and_control_characters_are_removed(folder, out, capsys):
    text = "\x1b[31mred\x1b[0m \x1b[1;32mgreen\x1b[0m\x07 done\n10%\r50%\r100%\nab\bc\n"
    path = write(folder, notebook(code("show()", [stream(text)])))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    pdf, _ = pdf_text(out)
    assert "red green done" in pdf and "[31m" not in pdf and "[0m" not in pdf
    assert "100%" in pdf and "50%" not in pdf and "ac" in pdf


@pytest.mark.parametrize(
    "data, shown, hidden",
    [
        (
            {"text/html": "<b>hi</b>", "text/plain": "<IPython.core.display.HTML object>"},
            "(HTML output not shown in the PDF)",
            "IPython.core.display.HTML object",
        ),
        ({"text/html": "<b>hi</b>"}, "(HTML output not shown in the PDF)", "<b>"),
        (
            {
                "application/javascript": "alert(1)",
                "text/plain": "<IPython.core.display.Javascript object>",
            },
            "(application/javascript output not shown in the PDF)",
            "Javascript object",
        ),
        (
            {"text/html": "<table></table>", "text/plain": "   a  b\n0  1  2"},
            "0 1 2",  # a table's own plain text is kept
            "not shown",
        ),
    ],
    ids=["HTML object", "HTML only", "JavaScript", "HTML with text"],
)
def test_html_outputs_have_a_defined_rendering(folder, out, capsys, data, shown, hidden):
    path = write(folder, notebook(code("show()", [display(data)])))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    pdf, _ = pdf_text(out)
    assert shown in " ".join(pdf.split()) and hidden not in pdf


def test_markdown_inside_a_raw_html_block_is_kept(folder, out, capsys):
    source = "<details><summary>Summary</summary>\nHidden **bold** words\n</details>"
    path = write(folder, notebook(new_markdown_cell(source)))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    pdf, _ = pdf_text(out)
    assert "Summary" in pdf and "Hidden bold words" in pdf and "**" not in pdf


def test_a_meant_error_is_printed_without_colour_codes(folder, out, capsys):
    cell = code("1 / 0", [error()], tags=["raises-exception"])
    path = write(folder, notebook(cell))
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    pdf, _ = pdf_text(out)
    assert "ZeroDivisionError: division by zero" in pdf and "[0;31m" not in pdf


def test_a_huge_latex_output_falls_back_to_the_cut_text(folder, out, capsys):
    latex = "$" + " + ".join(f"x_{{{i}}}" for i in range(20_000)) + "$"
    plain = " + ".join(f"x{i}" for i in range(20_000))
    path = write(
        folder, notebook(code("big", [display({"text/latex": latex, "text/plain": plain})]))
    )
    code_, _, err = build(path, out, capsys, "--stored")
    assert code_ == 0, err
    pdf, pages = pdf_text(out)
    assert pages <= 2 and "more characters (cut for the handout)" in pdf


def test_typst_or_pandoc_trouble_is_one_line(folder, out, capsys):
    path = write(folder, notebook(new_markdown_cell(r"$$\frac{1}{$$")))
    code_, _, err = build(path, out, capsys, "--stored")
    assert_clean_failure(code_, err, out, 2, NAME, "pandoc failed")


# --- executing: time-outs and dead kernels (kernels: slow) ----------------------------------


@pytest.mark.slow
def test_infinite_loop_times_out_naming_the_cell(folder, out, capsys):
    path = write(folder, notebook(code("x = 1"), code("while True:\n    pass")))
    code_, _, err = build(path, out, capsys, "--timeout", "3")
    assert_clean_failure(code_, err, out, 1, NAME, "timed out after 3 s in cell 3 ('while True:')")
    assert "KeyboardInterrupt" not in err


@pytest.mark.slow
def test_runner_timeout_naming_the_cell(folder, tmp_path, capsys):
    path = write(folder, notebook(code("import time\ntime.sleep(60)")))
    before = path.read_bytes()
    assert run_notebooks.main([str(path), "--timeout", "2"]) == 1
    err = capsys.readouterr().err
    assert "timed out after 2 s in cell 2 ('import time')" in err and "Traceback" not in err
    assert path.read_bytes() == before  # in place: nothing written


@pytest.mark.slow
def test_dead_kernel_names_the_cell(folder, out, capsys):
    path = write(folder, notebook(code("import os\nos._exit(1)")))
    code_, _, err = build(path, out, capsys)
    assert_clean_failure(code_, err, out, 1, NAME, "kernel died in cell 2 ('import os')")


@pytest.mark.slow
def test_fresh_html_output_and_ten_megabytes_of_print(folder, out, capsys):
    source = (
        "from IPython.display import HTML, display\n"
        "display(HTML('<b>bold</b>'))\n"
        "for i in range(100_000):\n"
        "    print(f'{i:06d}', 'z' * 93)"
    )
    path = write(folder, notebook(code(source)))
    code_, _, err = build(path, out, capsys, "--timeout", "120")
    assert code_ == 0, err
    pdf, pages = pdf_text(out)
    assert "(HTML output not shown in the PDF)" in pdf and "HTML object" not in pdf
    assert pages <= 3 and "99,940 more lines (cut for the handout)" in pdf
