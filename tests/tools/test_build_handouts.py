"""PDF handouts: built from fresh executions, reproducible, Japanese embedded, failures clean.

The PDFs read here are the session's shared build (``conftest.handouts``:
``make handouts`` into a temporary folder, shared with
``test_japanese_edition.py``); the rebuild (``conftest.handouts_rebuilt``)
typesets the executed notebooks again with ``--stored``.
"""

import functools
import re
import shutil
import unicodedata
from pathlib import Path

import pypdf
import pytest
from conftest import make_notebook

from tools.handouts import build as build_handouts

pytestmark = pytest.mark.slow  # kernels and typst: left out of `make check`

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = sorted(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))


def build(out, *extra):
    return build_handouts.main(["--stored", "--out", str(out), *extra])


@functools.cache
def _text_of(path, stamp):
    return "".join(page.extract_text() for page in pypdf.PdfReader(path).pages)


def text_of(path):
    """The PDF's text (parsed once per file version: several tests read the same PDFs)."""
    info = Path(path).stat()
    return _text_of(Path(path), (info.st_mtime_ns, info.st_size))


def test_one_pdf_per_notebook_and_a_combined_one(handouts):
    pdfs = sorted(p.name for p in handouts.glob("*.pdf"))
    extra = ["servo-z_exercises.pdf", "servo-z_solutions.pdf"]
    assert pdfs == sorted([f"{n}.pdf" for n in NOTEBOOKS] + ["servo-z_handouts.pdf"] + extra)
    code = sorted(p.name for p in (handouts / "code").glob("*.pdf"))
    assert code == sorted(set(pdfs) - set(extra))  # the code edition: the code shown
    pages = {n: len(pypdf.PdfReader(handouts / f"{n}.pdf").pages) for n in NOTEBOOKS}
    assert all(1 <= p <= 12 for p in pages.values()), pages
    combined = pypdf.PdfReader(handouts / "servo-z_handouts.pdf")
    # one title block instead of nine: the combined handout may be a page or two shorter
    assert sum(pages.values()) - 3 <= len(combined.pages) <= sum(pages.values()) + 3
    assert all(abs(float(page.mediabox.width) - 595.28) < 1 for page in combined.pages)  # A4
    assert all(abs(float(page.mediabox.height) - 841.89) < 1 for page in combined.pages)


def test_licence_version_and_no_personal_data(handouts):
    import derivations

    first = pypdf.PdfReader(handouts / "01_pulse_transfer_function.pdf").pages[0].extract_text()
    assert "CC BY 4.0" in first and "BSD-3-Clause" in first
    assert f"servo-z {derivations.__version__}" in first
    assert not re.search(r"\b1[0-9]10[0-9]{4}\b", text_of(handouts / "servo-z_handouts.pdf"))


def test_text_layer_has_key_strings(handouts):
    combined = text_of(handouts / "servo-z_handouts.pdf")
    squeezed = "".join(combined.split())  # typst spaces Latin inside Japanese (逆 z 変換)
    for term in (
        "パルス伝達関数",
        "零次ホールド",
        "安定判別",
        "双一次変換",
        "逆z変換",
        "整定時間",
        "実験結果",
        "正誤表",
        "制御工学実験 II",
        "Contents (目次)",
    ):
        assert "".join(term.split()) in squeezed, term
    stability = text_of(handouts / "02_stability.pdf")
    assert "0 < g < 1/T" in stability and "Jury" in stability


def test_japanese_font_is_embedded(handouts):
    reader = pypdf.PdfReader(handouts / "04_experiment.pdf")
    embedded = {}
    for page in reader.pages:
        for font in page["/Resources"]["/Font"].values():
            font = font.get_object()
            descriptor = (
                font["/DescendantFonts"][0].get_object()["/FontDescriptor"].get_object()
                if "/DescendantFonts" in font
                else font.get("/FontDescriptor", {})
            )
            embedded[str(font["/BaseFont"])] = any(
                k in descriptor for k in ("/FontFile", "/FontFile2", "/FontFile3")
            )
    ipa = [name for name in embedded if "IPAexGothic" in name]
    assert ipa and all(embedded[name] for name in ipa)
    assert all(embedded.values())


def test_the_student_edition_has_no_code(handouts):
    for body in (handouts / "typst" / "student").glob("0*.typ"):
        assert "```python" not in body.read_text(encoding="utf-8"), body.name
    text = text_of(handouts / "01_pulse_transfer_function.pdf")
    assert "zoh_discretize(1 / s, s, z, T)" not in text and "import " not in text
    flat = unicodedata.normalize("NFKC", "".join(text.split()))  # math italic 𝑇 -> T
    assert "Pulse transfer function" in text and "T/(z" in flat
    student = len(pypdf.PdfReader(handouts / "servo-z_handouts.pdf").pages)
    code = len(pypdf.PdfReader(handouts / "code" / "servo-z_handouts.pdf").pages)
    assert student < 0.75 * code


def test_exercises_without_and_solutions_with_answers(handouts):
    exercises = text_of(handouts / "servo-z_exercises.pdf")
    solutions = text_of(handouts / "servo-z_solutions.pdf")
    assert exercises == text_of(handouts / "12_exercises.pdf")
    assert len(re.findall(r"Exercise 12\.\d+", exercises)) >= 12
    assert "Solution 8." not in exercises and "Solution 8." not in text_of(
        handouts / "servo-z_handouts.pdf"
    )
    assert len(re.findall(r"Solution 12\.\d+", solutions)) == len(
        re.findall(r"Exercise 12\.\d+", exercises)
    )
    assert "identify(" not in solutions  # the answers' code is hidden, their results shown
    words = " ".join(solutions.split())  # a phrase may be broken across lines
    assert "limit cycle" in words and "Jury" in words
    assert all(  # the solutions say on every page that they are for instructors
        page.extract_text().lstrip().startswith("Solutions — for instructors")
        for page in pypdf.PdfReader(handouts / "servo-z_solutions.pdf").pages
    )


def test_hidden_code_is_hidden_and_other_code_shown(handouts):
    text = text_of(handouts / "code" / "01_pulse_transfer_function.pdf")
    assert "import control as ct" not in text  # the set-up cell is tagged hide-input
    assert "zoh_discretize(1 / s, s, z, T)" in text  # ordinary code is shown
    explorer = text_of(handouts / "code" / "06_explorer.pdf")
    assert "explorer(gain" not in explorer  # hide-cell: the widget cell
    assert "explorer_figure(9.5, 0.1, 1)" in explorer  # the static views


def test_inline_code_stays_inline(handouts):
    # the student edition keeps inline code only where the reader types it
    text = " ".join(text_of(handouts / "12_exercises.pdf").split())
    assert "started as servo-z-analyse mine.csv," in text


def test_equation_numbers_and_math(handouts):
    text = text_of(handouts / "01_pulse_transfer_function.pdf")
    assert "(1.1)" in text and "(1.5)" in text and "report's eq. (4)" in text
    for name, numbers in (
        ("02_stability", ("(2.1)", "(2.3)", "(2.5)")),
        ("03_step_response", ("(3.1)", "(3.2)", "(3.3)", "(3.5)")),
        ("04_experiment", ("(4.1)", "(4.2)")),
        ("05_errata", ("(5.1)", "(5.13)")),
    ):
        shown = text_of(handouts / f"{name}.pdf")
        assert all(n in shown for n in numbers), name
    combined = "".join(text_of(handouts / "servo-z_handouts.pdf").split())
    assert "用語集" in combined and "まとめ" in combined


def test_two_builds_are_identical(handouts, handouts_rebuilt):
    """Every English PDF again, from the stored route: the same bytes (Japanese:
    test_japanese_edition.test_rebuild_is_byte_identical)."""
    pdfs = sorted(p for p in handouts.rglob("*.pdf") if p.relative_to(handouts).parts[0] != "ja")
    assert len(pdfs) == 2 * (len(NOTEBOOKS) + 1) + 2
    for pdf in pdfs:
        name = pdf.relative_to(handouts)
        assert (handouts_rebuilt / name).read_bytes() == pdf.read_bytes(), name


def _figures(nb):
    return [
        o["data"]["image/png"]
        for c in nb.cells
        if c.cell_type == "code"
        for o in c.outputs
        if "image/png" in o.get("data", {})
    ]


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_fresh_figures_equal_the_stored_ones(handouts, name):
    """An execution draws every figure to the same bytes as the stored run did
    (nbval does not compare images): figures are reproducible and stored ones current."""
    import nbformat

    stored = nbformat.read(ROOT / "notebooks" / f"{name}.ipynb", as_version=4)
    fresh = nbformat.read(handouts / "executed" / f"{name}.ipynb", as_version=4)
    assert _figures(fresh) == _figures(stored)


def test_typst_warning_fails_the_build(tmp_path):
    source = tmp_path / "warn.typ"
    source.write_text('#set text(font: "No Such Font")\nHello\n', encoding="utf-8")
    with pytest.raises(build_handouts.BuildError, match="warning"):
        build_handouts.compile_pdf(source, 0)


def test_failing_notebook_exits_nonzero_naming_cell_and_leaves_no_stale_pdf(tmp_path, capsys):
    bad = make_notebook(tmp_path / "09_broken.ipynb", "x = 1", "raise RuntimeError('boom')")
    out = tmp_path / "out"
    out.mkdir()
    (out / "09_broken.pdf").write_bytes(b"%PDF-1.7 stale")
    (out / "servo-z_handouts.pdf").write_bytes(b"%PDF-1.7 stale")
    assert build_handouts.main([str(bad), "--out", str(out)]) == 1
    captured = capsys.readouterr()
    assert "09_broken.ipynb: cell 3" in captured.err and "RuntimeError: boom" in captured.err
    assert not (out / "09_broken.pdf").exists() and not (out / "servo-z_handouts.pdf").exists()
    assert not list(out.glob("*.tmp"))


def test_single_notebook_by_name_and_no_combined(tmp_path, capsys):
    assert build(tmp_path, "05_errata.ipynb") == 0  # a bare name is looked up in notebooks/
    assert sorted(p.name for p in tmp_path.glob("*.pdf")) == ["05_errata.pdf"]
    assert "1 handout in" in capsys.readouterr().out


def test_good_notebook_builds_from_a_fresh_execution(tmp_path):
    good = make_notebook(
        tmp_path / "08_small.ipynb",
        "import sympy as sp\nsp.init_printing(use_latex='mathjax')\nsp.Symbol('x')**2",
    )
    source = good.read_bytes()
    assert build_handouts.main([str(good), "--out", str(tmp_path / "out"), "--no-combined"]) == 0
    assert good.read_bytes() == source  # sources untouched
    assert (tmp_path / "out" / "executed" / "08_small.ipynb").is_file()
    assert "x" in text_of(tmp_path / "out" / "08_small.pdf")


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--jobs", "0"], "--jobs must be at least 1"),
        (["no/such.ipynb"], "no such notebook"),
    ],
)
def test_bad_options(argv, message, capsys):
    with pytest.raises(SystemExit) as info:
        build_handouts.main(argv)
    assert info.value.code == 2 and message in capsys.readouterr().err


def test_notebook_name_with_space_is_refused(tmp_path, capsys):
    path = tmp_path / "01 my notebook.ipynb"
    shutil.copy(Path(__file__).resolve().parents[2] / "notebooks" / "05_errata.ipynb", path)
    with pytest.raises(SystemExit):
        build_handouts.main([str(path), "--out", str(tmp_path / "o")])
    assert "notebook names must look like 01_name.ipynb" in capsys.readouterr().err
