"""Issue 23, the third battery: translations, links, resources and processes.

* **Translations that cannot state a number of their own**: the Japanese
  build checks its catalogs before any notebook runs (placeholders, numbers,
  math, markup equal to the English) and reads them strictly (an
  unterminated string, a stray line, a duplicate msgid are refused with the
  file and line) -- ``tools.catalogs check`` too.
* **Links**: only http(s) and internal links become link annotations.
* **Resources**: images that are devices, FIFOs or huge files, a
  300,000-character word, 10^5 cells -- refused or built, quickly and in
  bounded memory.  These cases run the command in a subprocess with a time
  bound (``timeout=``) and a memory bound (``RLIMIT_AS`` of 2 GB).
* **Processes**: what a notebook starts in its own session ends with the build.

Each failure case asserts the exit status, one ``error:`` line naming the
cause, no traceback and no PDF left (a stale one is planted first).
"""

from __future__ import annotations

import base64
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import polib
import pypdf
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

from derivations.i18n.po_syntax import CatalogSyntaxError, check_po_file
from tools import catalogs
from tools.handouts import build as build_handouts
from tools.handouts import inputs
from tools.handouts.editions import HANDOUT_TEXTS

ROOT = Path(__file__).resolve().parents[2]
NAME = "01_case.ipynb"
PDF = NAME.replace(".ipynb", ".pdf")
PNG = base64.b64decode(
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAIAAACQd1PeAAAADElEQVR4nGP4z8AAAAMBAQDJ/pLvAAAAAElFTkSuQmCC"
)
MEMORY = 2 * 2**30  # bytes of address space a bounded build may use
SECONDS = 120  # a bounded build must end within this (a hang would take 300 s or more)


def notebook(*cells):
    nb = new_notebook(cells=[new_markdown_cell("# Case"), *cells])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3"}
    return nb


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "nb").mkdir()
    return tmp_path / "nb"


@pytest.fixture
def out(tmp_path):
    """An output folder with stale PDFs (English and Japanese) that a failed build must remove."""
    out = tmp_path / "out"
    (out / "ja").mkdir(parents=True)
    for where in (out, out / "ja"):
        (where / PDF).write_bytes(b"%PDF-1.7 stale")
        (where / build_handouts.COMBINED).write_bytes(b"%PDF-1.7 stale")
    return out


def write(folder, nb):
    path = folder / NAME
    nbformat.write(nb, path)
    return path


def assert_clean_failure(code_, err, out, status, *fragments):
    assert code_ == status, err
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.startswith("error:")]
    assert len(lines) == 1, err
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    for where in (out, out / "ja"):
        assert not (where / PDF).exists(), "stale PDF left in place"
        assert not (where / build_handouts.COMBINED).exists(), "stale combined PDF left"
    assert not list(out.rglob("*.tmp"))


def build(path, out, capsys, *extra):
    code_ = build_handouts.main([str(path), "--out", str(out), *extra])
    captured = capsys.readouterr()
    return code_, captured.out, captured.err


def _limits():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def bounded(path, out, *extra, timeout=SECONDS):
    """The command in a subprocess with a memory bound; (status, stdout, stderr)."""
    proc = subprocess.run(
        [sys.executable, "-m", "tools.handouts", str(path), "--out", str(out), *extra],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,  # a hang fails the test instead of stalling it
        preexec_fn=_limits,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    return proc.returncode, proc.stdout, proc.stderr


# --- translations: checked before anything runs --------------------------------------------

GENERATED = "settled after 5 samples within 0.5 s"
ENTRIES = {
    "# Case": "# 事例",
    "The period is $T = 0.1$ and the gain 2.5.": "周期は$T = 0.1$、ゲインは2.5である。",
    "settled after {1} samples within {2} s": "{1} サンプルで整定（{2} 秒以内）",
}


def japanese_case(tmp_path, folder, entries=None, text=None):
    """A notebook, its catalog (``text``: the PO file as written) and the handout's words."""
    nb = notebook(
        new_markdown_cell("The period is $T = 0.1$ and the gain 2.5."),
        new_code_cell("show()"),
    )
    nb.cells[2].outputs = [
        new_output("display_data", data={"text/markdown": GENERATED, "text/plain": "<md>"})
    ]
    path = write(folder, nb)
    locale = tmp_path / "locale"
    (locale / "ja").mkdir(parents=True)
    po_path = locale / "ja" / "01_case.po"
    if text is not None:
        po_path.write_text(text, encoding="utf-8")
    else:
        po = polib.POFile()
        for msgid, msgstr in (entries or ENTRIES).items():
            po.append(polib.POEntry(msgid=msgid, msgstr=msgstr))
        po.save(str(po_path))
    words = polib.POFile()
    for t in HANDOUT_TEXTS:
        words.append(polib.POEntry(msgid=t, msgstr="訳" + t))
    words.save(str(locale / "ja" / "_handouts.po"))
    return path, ["--stored", "--lang", "ja", "--locale", str(locale)]


def test_a_good_catalog_builds(tmp_path, folder, out, capsys):
    path, args = japanese_case(tmp_path, folder)
    code_, _, err = build(path, out, capsys, *args)
    assert code_ == 0, err
    text = "".join(p.extract_text() for p in pypdf.PdfReader(out / "ja" / PDF).pages)
    assert "サンプルで整定（0.5 秒以内）" in text


WRONG = {
    "placeholder dropped, number hard-coded": (
        "settled after {1} samples within {2} s",
        "{1} サンプルで整定（0.7 秒以内）",
        "placeholders [1, 2] became [1]",
    ),
    "number changed": (
        "The period is $T = 0.1$ and the gain 2.5.",
        "周期は$T = 0.1$、ゲインは3.5である。",
        "number 2.5 of the English missing",
    ),
    "math changed": (
        "The period is $T = 0.1$ and the gain 2.5.",
        "周期は$T = 0.2$、ゲインは2.5である。",
        "math or code '$T = 0.1$' changed or missing",
    ),
    "number of its own": (
        "# Case",
        "# 事例 12.5",
        "number 12.5 not in the English",
    ),
    "bold added": (
        "# Case",
        "# **事例**",
        "bold markers (**) changed",
    ),
}


@pytest.mark.parametrize("msgid, msgstr, message", WRONG.values(), ids=WRONG.keys())
def test_a_translation_that_says_something_else_is_refused(
    tmp_path, folder, out, capsys, msgid, msgstr, message
):
    path, args = japanese_case(tmp_path, folder, {**ENTRIES, msgid: msgstr})
    code_, _, err = build(path, out, capsys, *args)
    assert_clean_failure(code_, err, out, 2, "01_case.po:", message)
    assert not (out / "typst").exists(), "the check runs before anything is typeset"


BAD_PO = {
    "unterminated string": (
        'msgid "# Case"\nmsgstr "# 事例\n\nmsgid "x y z"\nmsgstr "訳"\n',
        2,
        "unterminated string",
    ),
    "duplicate msgid": (
        'msgid "# Case"\nmsgstr "# 事例"\n\nmsgid "# Case"\nmsgstr "# 別"\n',
        4,
        "duplicate msgid '# Case' (first at line 1",
    ),
    "stray line": ('msgid "# Case"\nmsgstr "# 事例"\ngarbage here\n', 3, "not PO syntax"),
    "msgid without msgstr": ('msgid "# Case"\n\nmsgid "b"\nmsgstr "c"\n', 1, "msgid without"),
    "text after the quote": ('msgid "# Case" x\nmsgstr "# 事例"\n', 1, "text after the closing"),
}


@pytest.mark.parametrize("text, line, reason", BAD_PO.values(), ids=BAD_PO.keys())
def test_a_malformed_catalog_is_refused_by_the_build(
    tmp_path, folder, out, capsys, text, line, reason
):
    path, args = japanese_case(tmp_path, folder, text=text)
    code_, _, err = build(path, out, capsys, *args)
    assert_clean_failure(code_, err, out, 2, f"01_case.po:{line}: not a readable PO", reason)


@pytest.mark.parametrize("text, line, reason", BAD_PO.values(), ids=BAD_PO.keys())
def test_a_malformed_catalog_is_refused_by_the_check(tmp_path, capsys, text, line, reason):
    po = tmp_path / "01_case.po"
    po.write_text(text, encoding="utf-8")
    assert catalogs.main(["check", str(po)]) == 1
    printed = capsys.readouterr().out
    assert f"01_case.po:{line}: not a readable PO file ({reason}" in printed
    assert "every entry is translated" not in printed


def test_the_real_catalogs_are_well_formed():
    paths = sorted((ROOT / "notebooks" / "locale" / "ja").glob("*.po"))
    paths.append(ROOT / "derivations" / "lab" / "locale" / "ja.po")
    assert len(paths) >= 11
    for path in paths:
        check_po_file(path)  # raises CatalogSyntaxError naming file and line


def test_strict_reader_names_file_and_line(tmp_path):
    po = tmp_path / "x.po"
    po.write_text('msgid "a"\nmsgstr "b"\n\nmsgid "c"\nmsgstr "d\n', encoding="utf-8")
    with pytest.raises(CatalogSyntaxError, match=r"x\.po:5: unterminated string"):
        check_po_file(po)


# --- links: only http(s) and internal ones survive ------------------------------------------


def link_uris(pdf: Path) -> list[str]:
    uris = []
    for page in pypdf.PdfReader(pdf).pages:
        for annot in page.get("/Annots") or []:
            action = annot.get_object().get("/A")
            if action is not None:
                action = action.get_object()
                uris.append(str(action.get("/URI", action.get("/S"))))
    return uris


LINKS = {
    "javascript": "[run me](javascript:alert(1))",
    "file URL": "[secrets](file:///etc/passwd)",
    "autolink to a file": "<file:///etc/hosts>",
    "data URL": "[data](data:text/html;base64,PGI+eDwvYj4=)",
    "relative file": "[a file](notes.txt)",
    "HTML anchor": '<a href="javascript:steal()">html link</a>',
}


@pytest.mark.parametrize("link", LINKS.values(), ids=LINKS.keys())
def test_only_web_links_become_link_annotations(folder, out, capsys, link):
    (folder / "notes.txt").write_text("notes")
    cell = new_markdown_cell(f"Before {link} and [web](https://example.org/x) after.")
    path = write(folder, notebook(cell))
    code_, _, err = build(path, out, capsys, "--stored", "--lang", "en")
    assert code_ == 0, err
    assert link_uris(out / PDF) == ["https://example.org/x"]
    text = "".join(p.extract_text() for p in pypdf.PdfReader(out / PDF).pages)
    assert "Before" in text and "after" in text  # the link's text is kept


# --- images that would exhaust pandoc: refused before it runs -------------------------------


def _image_build(folder, out, src, make, cell=None):
    make(folder)
    cell = cell or new_markdown_cell(f"A figure: {src}")
    path = write(folder, notebook(cell))
    start = time.monotonic()
    result = bounded(path, out, "--stored", "--lang", "en")
    return result, time.monotonic() - start


def _fifo(folder):
    os.mkfifo(folder / "fifo.png")


def _device(folder):
    (folder / "zero.png").symlink_to("/dev/zero")


def _sparse(folder):
    with open(folder / "big.png", "wb") as f:
        f.truncate(4 * 2**30)  # 4 GB, no disk used


def _folder(folder):
    (folder / "dir.png").mkdir()


def _chain(folder):
    os.mkfifo(folder / "fifo")
    (folder / "sub").mkdir()
    (folder / "sub" / "pic.png").symlink_to("../fifo")


HOSTILE_IMAGES = {
    "FIFO": ("![x](fifo.png)", _fifo, "not a regular file"),
    "symlink to /dev/zero": ("![x](zero.png)", _device, "outside the notebook's folder"),
    "4 GB sparse file": ("![x](big.png)", _sparse, "4096 MB, more than the 20 MB"),
    "a folder": ("![x](dir.png)", _folder, "not a regular file"),
    "symlink chain to a FIFO": ("![x](sub/pic.png)", _chain, "not a regular file"),
    "reference-style": ("![x][r]\n\n[r]: fifo.png", _fifo, "not a regular file"),
    "HTML img": ('<img src="fifo.png">', _fifo, "not a regular file"),
    "title and spaces": ('![x]( fifo.png "a title")', _fifo, "not a regular file"),
}


@pytest.mark.parametrize("src, make, message", HOSTILE_IMAGES.values(), ids=HOSTILE_IMAGES.keys())
def test_a_hostile_image_is_refused_quickly(folder, out, src, make, message):
    (code_, _, err), _ = _image_build(folder, out, src, make)
    assert_clean_failure(code_, err, out, 2, NAME, "cell 2: image", "refused", message)


def test_a_hostile_image_in_a_markdown_output_is_refused(folder, out):
    cell = new_code_cell("show()")
    cell.outputs = [
        new_output("display_data", data={"text/markdown": "![x](fifo.png)", "text/plain": "x"})
    ]
    (code_, _, err), _ = _image_build(folder, out, "", _fifo, cell)
    assert_clean_failure(code_, err, out, 2, NAME, "cell 2: image 'fifo.png' refused")


def test_a_huge_attachment_is_refused(folder, out, capsys, monkeypatch):
    monkeypatch.setattr(inputs, "MAX_IMAGE_BYTES", 1000)  # a 20 MB notebook is slow to write
    cell = new_markdown_cell("![x](attachment:big.png)")
    cell.attachments = {"big.png": {"image/png": base64.b64encode(PNG * 100).decode()}}
    path = write(folder, notebook(cell))
    code_, _, err = build(path, out, capsys, "--stored", "--lang", "en")
    assert_clean_failure(code_, err, out, 2, NAME, "cell 2: attachment 'big.png'", "refused")


# --- sizes: long words, many cells, a large build -----------------------------------------


WORD = "x" * 300_000

LONG = {
    "word in prose": f"A {WORD} word.",
    "word as link text": f"A [{WORD}](https://example.org/) link.",
    "word in bold": f"A **{WORD}** word.",
}


@pytest.mark.parametrize("source", LONG.values(), ids=LONG.keys())
def test_a_300000_character_word_builds_quickly(folder, out, source):
    path = write(folder, notebook(new_markdown_cell(source)))
    code_, _, err = bounded(path, out, "--stored", "--lang", "en")
    assert code_ == 0, err
    text = "".join(p.extract_text() for p in pypdf.PdfReader(out / PDF).pages)
    assert "299,600 more characters (cut for the handout)" in " ".join(text.split())


def test_a_long_word_gets_break_opportunities(folder, out, capsys):
    word = "y" * 300  # under the cut: printed whole, broken across lines
    path = write(folder, notebook(new_markdown_cell(f"A {word} and `{'z' * 80}` code.")))
    code_, _, err = build(path, out, capsys, "--stored", "--lang", "en")
    assert code_ == 0, err
    typ = (out / "typst" / "student" / "01_case.typ").read_text(encoding="utf-8")
    assert "y" * 10 + "\u200b" in typ and "y" * 11 not in typ
    assert "z" * 80 in typ  # code spans are not touched
    text = "".join(p.extract_text() for p in pypdf.PdfReader(out / PDF).pages)
    assert "y" * 300 in "".join(text.split()).replace("\u200b", "")


def test_a_notebook_of_100000_cells_is_refused_in_bounded_memory(folder, out):
    data = json.loads(nbformat.writes(notebook()))
    data["cells"] += [
        {"cell_type": "markdown", "id": f"c{i}", "metadata": {}, "source": f"cell {i}"}
        for i in range(100_000)
    ]
    path = folder / NAME
    path.write_text(json.dumps(data), encoding="utf-8")  # nbformat.write would take a minute
    code_, _, err = bounded(path, out, "--stored", "--lang", "en")
    assert_clean_failure(code_, err, out, 2, NAME, "100,001 cells, more than the 5,000")


def test_a_build_larger_than_the_limit_is_refused(folder, out, capsys, monkeypatch):
    monkeypatch.setattr(inputs, "MAX_TOTAL_BYTES", 1000)
    path = write(folder, notebook(new_markdown_cell("z " * 1000)))
    code_, _, err = build(path, out, capsys, "--stored", "--lang", "en")
    assert_clean_failure(code_, err, out, 2, "1 notebooks are 0 MB together", "one build may read")


# --- processes: nothing outlives the build (kernels: slow) ---------------------------------


def _sleepers(mark: str) -> list[str]:
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                cmd = Path(f"/proc/{entry}/cmdline").read_bytes().split(b"\0")
            except OSError:
                continue
            if cmd[:2] == [b"sleep", mark.encode()]:
                found.append(entry)
    return found


@pytest.mark.slow
@pytest.mark.parametrize("zygote", [True, False], ids=["forked kernel", "fresh kernel"])
@pytest.mark.parametrize("fails", [False, True], ids=["succeeds", "fails"])
def test_a_process_in_its_own_session_ends_with_the_build(folder, out, zygote, fails):
    mark = f"{600 + 2 * zygote + fails}"
    source = (
        "import subprocess\n"
        f'p = subprocess.Popen(["sleep", "{mark}"], start_new_session=True)\n'
        f'q = subprocess.Popen(["sh", "-c", "sleep {mark} & sleep {mark}"], '
        "start_new_session=True)\n" + ("1 / 0\n" if fails else "")
    )
    path = write(folder, notebook(new_code_cell(source)))
    extra = ["--lang", "en", "--timeout", "60"] + ([] if zygote else ["--no-zygote"])
    try:
        code_, _, err = bounded(path, out, *extra, timeout=300)
        if fails:
            assert_clean_failure(code_, err, out, 1, NAME, "ZeroDivisionError")
        else:
            assert code_ == 0, err
        assert _sleepers(mark) == []
    finally:
        for pid in _sleepers(mark):  # the test's own processes, by their id
            os.kill(int(pid), 9)
