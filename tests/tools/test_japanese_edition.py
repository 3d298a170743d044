"""The Japanese edition: every edition built, Japanese throughout, one term per concept,
fonts embedded, notebooks equal to the English ones but for the words, rebuilds identical.

The build is the session's shared one (``conftest.handouts``: the notebooks
executed once, the kernels drawing the Japanese figures, both languages);
the rebuild typesets its executed notebooks again and must give the same
bytes.  That fresh executions draw the same figures is checked in
``test_build_handouts.py`` (fresh PNGs against the stored ones).
"""

import functools
import re
import unicodedata
from pathlib import Path

import nbformat
import pypdf
import pytest

from derivations.i18n.catalog import JAPANESE
from derivations.presentation.glossary import GLOSSARY
from tools.handouts import build as build_handouts
from tools.handouts.editions import HANDOUT_TEXTS

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.slow

NOTEBOOKS = sorted(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
ENGLISH_RUN = re.compile(r"[A-Za-z][A-Za-z'’-]+(?:[ ,]+[A-Za-z][A-Za-z'’-]+){3,}")
# English that stays English in the Japanese edition: book titles and names
KEPT = (
    "Discrete-Time Control Systems",
    "Digital Control of Dynamic Systems",
)


@pytest.fixture(scope="module")
def builds(handouts, handouts_rebuilt):
    return handouts, handouts_rebuilt


@functools.cache
def _lines_of(path, stamp):
    text = "\n".join(page.extract_text() for page in pypdf.PdfReader(path).pages)
    return tuple(" ".join(line.split()) for line in text.splitlines() if line.strip())


def lines_of(path):
    """The PDF's text lines, each whitespace run one space (parsed once per file version)."""
    info = Path(path).stat()
    return list(_lines_of(Path(path), (info.st_mtime_ns, info.st_size)))


def test_every_edition_in_japanese(builds):
    ja = builds[0] / "ja"
    for name in NOTEBOOKS:
        assert (ja / f"{name}.pdf").is_file() and (ja / "code" / f"{name}.pdf").is_file()
    for name in ("servo-z_handouts.pdf", "code/servo-z_handouts.pdf"):
        assert (ja / name).is_file()
    for name in ("servo-z_exercises.pdf", "servo-z_solutions.pdf"):
        assert JAPANESE.search("".join(lines_of(ja / name)))
    notebooks = builds[0] / "notebooks" / "ja"
    assert sorted(p.stem for p in notebooks.glob("*.ipynb")) == NOTEBOOKS


def _prose(lines):
    """Lines of running text: at least 8 letters (Latin or Japanese)."""
    return [line for line in lines if len(re.findall(r"[A-Za-z]|" + JAPANESE.pattern, line)) >= 8]


def test_nine_in_ten_prose_lines_are_japanese(builds):
    lines = _prose(lines_of(builds[0] / "ja" / "servo-z_handouts.pdf"))
    japanese = [line for line in lines if JAPANESE.search(line)]
    assert len(lines) > 500
    assert len(japanese) / len(lines) >= 0.9, [x for x in lines if not JAPANESE.search(x)][:20]


@pytest.mark.parametrize(
    "name", ["servo-z_handouts.pdf", "servo-z_exercises.pdf", "servo-z_solutions.pdf"]
)
def test_no_english_sentence(builds, name):
    found = []
    for line in lines_of(builds[0] / "ja" / name):
        for kept in KEPT:
            line = line.replace(kept, "")
        found += ENGLISH_RUN.findall(line)
    assert found == []


def test_each_term_in_one_form(builds):
    text = "".join(lines_of(builds[0] / "ja" / "servo-z_handouts.pdf"))
    text = re.sub(r"「[^」]*」", "", text)  # the report's own words, quoted
    text = re.sub(r"\s+", "", unicodedata.normalize("NFKC", text))  # math italic 𝑧 -> z
    for term in GLOSSARY:
        assert term.japanese in text, term.japanese
        for variant in term.variants:
            assert variant not in text, f"{variant} instead of {term.japanese}"


def test_fonts_are_embedded(builds):
    for pdf in (builds[0] / "ja").rglob("*.pdf"):
        reader = pypdf.PdfReader(pdf)
        names = set()
        for page in reader.pages:
            for font in page["/Resources"].get("/Font", {}).values():
                font = font.get_object()
                names.add(font["/BaseFont"].split("+")[-1])
                for descendant in font.get("/DescendantFonts", []):
                    descriptor = descendant.get_object()["/FontDescriptor"].get_object()
                    assert any(k in descriptor for k in ("/FontFile", "/FontFile2", "/FontFile3"))
        assert "IPAexMincho" in names, pdf


def test_rebuild_is_byte_identical(builds):
    first, second = builds
    pdfs = sorted(p.relative_to(first / "ja") for p in (first / "ja").rglob("*.pdf"))
    assert len(pdfs) == 2 * len(NOTEBOOKS) + 4
    for rel in pdfs:
        assert (first / "ja" / rel).read_bytes() == (second / "ja" / rel).read_bytes(), rel


def _code(nb):
    return [c.source for c in nb.cells if c.cell_type == "code"]


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_japanese_notebook_equals_english_but_for_words(builds, name):
    english = nbformat.read(ROOT / "notebooks" / f"{name}.ipynb", as_version=4)
    japanese = nbformat.read(builds[0] / "notebooks" / "ja" / f"{name}.ipynb", as_version=4)
    assert _code(japanese) == _code(english)
    assert len(japanese.cells) == len(english.cells)
    for en, ja in zip(english.cells, japanese.cells, strict=True):
        assert en.cell_type == ja.cell_type
        if en.cell_type != "code":
            continue
        assert [o.output_type for o in ja.outputs] == [o.output_type for o in en.outputs]
        for o_en, o_ja in zip(en.outputs, ja.outputs, strict=True):
            data_en, data_ja = o_en.get("data", {}), o_ja.get("data", {})
            assert set(data_ja) == set(data_en)
            if "text/latex" in data_en and "\\text" not in data_en["text/latex"]:
                assert data_ja["text/latex"] == data_en["text/latex"]
            if "image/png" in data_en:  # the figure, drawn again in Japanese
                assert "servo_z" not in o_ja.metadata.get("image/png", {})


def test_missing_and_fuzzy_translations_fail_the_build(tmp_path):
    src = tmp_path / "nb"
    src.mkdir()
    nb = nbformat.v4.new_notebook(
        cells=[
            nbformat.v4.new_markdown_cell("# A title"),
            nbformat.v4.new_markdown_cell("A paragraph to translate."),
            nbformat.v4.new_code_cell("print(1 + 1)"),
        ]
    )
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nbformat.write(nb, src / "01_demo.ipynb")
    locale = tmp_path / "locale" / "ja"
    locale.mkdir(parents=True)
    import polib

    def catalog(entries, fuzzy=()):
        po = polib.POFile()
        for msgid, msgstr in entries.items():
            e = polib.POEntry(msgid=msgid, msgstr=msgstr)
            if msgid in fuzzy:
                e.flags.append("fuzzy")
            po.append(e)
        po.save(str(locale / "01_demo.po"))

    words = polib.POFile()
    for text in HANDOUT_TEXTS:
        words.append(polib.POEntry(msgid=text, msgstr="訳" + text))
    words.save(str(locale / "_handouts.po"))
    args = [
        str(src / "01_demo.ipynb"),
        "--out",
        str(tmp_path / "out"),
        "--locale",
        str(tmp_path / "locale"),
    ]

    catalog({"# A title": "# 題"})
    assert build_handouts.main(args) == 2
    catalog(
        {"# A title": "# 題", "A paragraph to translate.": "訳す段落。"},
        fuzzy=["A paragraph to translate."],
    )
    assert build_handouts.main(args) == 2
    assert not (tmp_path / "out" / "ja" / "01_demo.pdf").exists()
    catalog({"# A title": "# 題", "A paragraph to translate.": "訳す段落。"})
    assert build_handouts.main([*args, "--lang", "ja"]) == 0
    assert "訳す段落" in "".join(lines_of(tmp_path / "out" / "ja" / "01_demo.pdf"))
    assert not (tmp_path / "out" / "01_demo.pdf").exists()  # --lang ja: no English edition


def test_japanese_line_breaking(builds):
    """No line starts with closing punctuation (kinsoku): 。、）」 stay with the text before."""
    for name in ("servo-z_handouts.pdf", "servo-z_exercises.pdf", "servo-z_solutions.pdf"):
        starts = [
            line[:20] for line in lines_of(builds[0] / "ja" / name) if line[:1] in "。、）」』"
        ]
        assert starts == [], name
