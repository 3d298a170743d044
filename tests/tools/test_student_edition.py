"""The student editions read as a handout, not as a notebook: checked on their visible text.

The printable student copies are built as the handout builder builds them
(``edition_copy`` + ``prepare``; Japanese through ``translate_cell`` with the
catalogs), from the stored outputs, and their visible text -- Markdown cells
and outputs, code hidden -- is scanned for

* what points at code the reader cannot see ("the cell below", 「次のセル」,
  "notebook 3" where the PDF has chapter 3);
* names of the library, its functions and of tools (``derivations``,
  ``np.roots``, ``sympy.limit``, nbval, mpmath ...);
* Python reprs and raw computer-algebra output (``[0, 1/10, ...]``,
  ``Piecewise(``, ``RootSum``, ``Lambda``);
* equation references: every "(N.M)" names an equation tagged ``\\tag{N.M}``;
* the Japanese spacing rule: no space between inline math and 、。（）「」;
* the glossary: no variant of a term (``Term.variants``) in the Japanese
  text, nor in the analyser's catalog ``derivations/lab/locale/ja.po``.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

import nbformat
import polib
import pytest

from derivations.i18n.catalog import load_catalog
from derivations.presentation.glossary import GLOSSARY
from tools.handouts.editions import HANDOUT_CATALOG, STUDENT, WITH_SOLUTIONS, edition_copy
from tools.handouts.printable import prepare
from tools.handouts.translate import translate_cell

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
LOCALE = ROOT / "notebooks" / "locale" / "ja"
ANALYSER_PO = ROOT / "derivations" / "lab" / "locale" / "ja.po"

# Phrases a reader of the PDF cannot follow, identifiers and reprs; case-insensitive.
FORBIDDEN = {
    "code pointer": [
        r"\bthe cells? (?:below|above)\b",
        r"\b(?:this|next|previous|following|last|first) cell\b",
        r"\bin the cell\b",
        r"\(asserted above\)",
        r"\basserted (?:above|below)\b",
        r"\bnotebook \d",
        r"\bnotebooks? \d\d\b",
        r"\bkernel\b",
        r"次のセル",
        r"上のセル",
        r"下のセル",
        r"このセル",
        r"ノートブック\s*\d",
        r"[:：]\s*$",  # a sentence that announces something the student edition does not show
    ],
    "identifier": [
        r"`derivations|\bderivations\.\w|derivations package|\bthe library\b",
        r"mapping=",
        r"\bnp\.\w+",
        r"\bnumpy\b",
        r"\bsympy\.\w+",
        r"\bsp\.\w+",
        r"(?-i:\bFraction\b)",
        r"\bcontrol\.\w+",
        r"\bnbval\b",
        r"\bmpmath\b",
        r"\bsympy\b",
        r"python-control|\bnumpy\b|`c2d`",
        r"\bwidgets?\b",
        r"\bPython\b",
        r"\bimport\b",
        r"\bassert\b",
        r"`[a-z_]+\(",
        r"(?<![\\\w])[a-z]+_[a-z_]+\(",  # snake_case call
    ],
    "repr": [
        r"\[\s*-?\d+(?:/\d+)?\s*,\s*-?\d+/\d+",  # [0, 1/10, ...
        r"\(\s*0\s*,\s*1/T\s*\)",
        r"\(0, min\(",
        r"\bPiecewise\b",
        r"\bRootSum\b",
        r"(?-i:\bLambda\b)",  # sympy's Lambda, not LaTeX's \\lambda
        r"λ\s*[a-z]?\s*[:→]",
        r"(?-i:\bTrue\b|\bFalse\b|\bNone\b)",
        r"\bfor T = 1/\(4",
        r"casus irreducibilis",
        r"\\text\{(?:for|otherwise)\}",  # a Piecewise printed as it is
        r"\d\d-digit|\d\d digits|\d\d\s?桁|\bcertified\b|精度保証",  # verification detail
        r"\b1e-\d\d\b|\d[eE]-[23]\d\b",
    ],
}


@cache
def _catalog(stem: str):
    return load_catalog([LOCALE / f"{stem}.po", LOCALE / HANDOUT_CATALOG])


def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else (value or "")


@cache
def printable(path: Path, lang: str, edition=STUDENT):
    nb = nbformat.read(path, as_version=4)
    nb = edition_copy(prepare(nb, path.name, stored=True), edition)
    if lang == "ja":
        for cell in nb.cells:
            translate_cell(cell, _catalog(path.stem), drawings=False)
    return nb


def visible_text(nb) -> list[tuple[int, str]]:
    """(cell index, text) of what the student edition prints: Markdown and outputs."""
    found = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "markdown":
            found.append((i, cell.source))
        elif cell.cell_type == "code":
            if "show-code" in cell.get("metadata", {}).get("tags", []):
                pass  # the one line shown on purpose is code, not prose
            for out in cell.get("outputs", []):
                if out.get("output_type") == "stream":
                    found.append((i, _text(out.get("text"))))
                    continue
                data = out.get("data", {})
                for key in ("text/markdown", "text/latex"):
                    if key in data:
                        found.append((i, _text(data[key])))
                        break
                else:
                    if "text/plain" in data and not any(k.startswith("image/") for k in data):
                        found.append((i, _text(data["text/plain"])))
    return found


def _strip_code(text: str) -> str:
    """Text without fenced code blocks and URLs (links may name files)."""
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    return re.sub(r"\(https?://[^)]*\)|https?://\S+", "", text)


def _paragraphs(text: str) -> list[str]:
    """Paragraphs on one line each (a phrase may be broken across lines); table rows apart."""
    out = []
    for block in re.split(r"\n\s*\n", text):
        lines = block.splitlines()
        if lines and all(x.lstrip().startswith("|") for x in lines if x.strip()):
            out += lines
        else:
            out += re.split(r"\n(?=\s*[*-] |\s*\d+\. )", block)  # list items apart
    return [" ".join(p.split()) for p in out if p.strip()]


MATH = re.compile(r"\$\$.+?\$\$|\$[^$\n]+?\$")

CASES = [(p, lang) for p in NOTEBOOKS for lang in ("en", "ja")]


def _faults(path: Path, lang: str, kinds=("code pointer", "identifier", "repr")):
    faults = []
    editions = [STUDENT, WITH_SOLUTIONS] if path.stem.endswith("_exercises") else [STUDENT]
    for edition in editions:
        for i, text in visible_text(printable(path, lang, edition)):
            for line in _paragraphs(_strip_code(text)):
                prose = MATH.sub(" ", line)  # identifiers and pointers: outside math
                for kind in kinds:
                    for pattern in FORBIDDEN[kind]:
                        if kind == "code pointer" and pattern.startswith("[:："):
                            continue  # handled below, per cell
                        where = line if kind == "repr" else prose
                        if re.search(pattern, where, flags=re.I):
                            faults.append(
                                f"{path.stem} [{lang}] cell {i} {kind}: {line.strip()[:160]}"
                            )
                            break
        nb = printable(path, lang, edition)
        for i, cell in enumerate(nb.cells):
            if cell.cell_type != "markdown":
                continue
            nxt = nb.cells[i + 1] if i + 1 < len(nb.cells) else None
            if re.search(r"[:：]\s*$", cell.source.strip() + "\n") and (
                nxt is None or nxt.cell_type == "markdown"
            ):
                last = cell.source.strip().splitlines()[-1]
                faults.append(f"{path.stem} [{lang}] cell {i} dangling colon: {last[:160]}")
    return sorted(set(faults))


@pytest.mark.parametrize("path, lang", CASES, ids=[f"{p.stem}-{lang}" for p, lang in CASES])
def test_no_notebook_residue(path, lang):
    assert _faults(path, lang) == []


TAG = re.compile(r"\\tag\{(\d+\.\d+)\}")
# "(1.5)", and "eq. 1.5" / "eqs. 1.5" / 「式 1.5」 without the brackets
REFERENCE = re.compile(
    r"(?<![\w.$^_{])\((\d{1,2}\.\d{1,2})\)|(?:\beqs?\.|式)\s*(\d{1,2}\.\d{1,2})\b"
)
RANGE = re.compile(r"\((\d{1,2})\.(\d{1,2})\)\s*(?:–|-|〜|～|to)\s*\((\d{1,2})\.(\d{1,2})\)")


def _all_text(lang: str) -> str:
    return "\n".join(_strip_code(t) for p in NOTEBOOKS for _, t in visible_text(printable(p, lang)))


def _tags(lang: str) -> set[str]:
    """Equation numbers: \\tag{N.M} in the text, and code cells tagged eq-N.M (outputs.lua)."""
    found = set(TAG.findall(_all_text(lang)))
    for p in NOTEBOOKS:
        for cell in printable(p, lang).cells:
            for tag in cell.get("metadata", {}).get("tags", []):
                if re.fullmatch(r"eq-\d+\.\d+", tag):
                    found.add(tag[3:])
    return found


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_equation_references_exist(lang):
    text = _all_text(lang)
    tags = _tags(lang)
    assert tags, "no tagged equation found"
    cited = {a or b for a, b in REFERENCE.findall(text)}
    for m in RANGE.finditer(text):
        if m.group(1) == m.group(3):
            cited |= {f"{m.group(1)}.{k}" for k in range(int(m.group(2)), int(m.group(4)) + 1)}
    assert sorted(cited - tags) == []


def _japanese_spacing_faults(text: str) -> list[str]:
    faults = []
    for line in _strip_code(text).splitlines():
        masked = re.sub(r"\$\$.+?\$\$", "", line)
        for m in re.finditer(r"\$[^$\n]+?\$", masked):
            before = masked[max(0, m.start() - 2) : m.start()]
            after = masked[m.end() : m.end() + 2]
            if re.fullmatch(r".?[、。（）「」，．] ", before + " ") is None and re.search(
                r"[、。（）「」][ \u3000\u2006]+$", before
            ):
                faults.append(line.strip()[:120])
            if re.match(r"[ \u3000\u2006]+[、。（）「」]", after):
                faults.append(line.strip()[:120])
    return faults


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_japanese_spacing_around_math(path):
    faults = []
    for _, text in visible_text(printable(path, "ja")):
        faults += _japanese_spacing_faults(text)
    assert faults == []


def test_japanese_spacing_check_finds_faults():
    assert _japanese_spacing_faults("$P(1) > 0$ 、かつ") != []
    assert _japanese_spacing_faults("（ $gT = 0.75$ ）") != []
    assert _japanese_spacing_faults("（$gT = 0.75$）で $g$ は") == []


def _variants_in(text: str) -> list[str]:
    text = re.sub(r"「[^」]*」", "", text)  # the report's own words, quoted
    return [f"{v} instead of {t.japanese}" for t in GLOSSARY for v in t.variants if v in text]


def _editions(path: Path):
    return [STUDENT, WITH_SOLUTIONS] if path.stem.endswith("_exercises") else [STUDENT]


def test_japanese_handouts_use_the_glossary_terms():
    found = []
    for path in NOTEBOOKS:
        for edition in _editions(path):
            for _, text in visible_text(printable(path, "ja", edition)):
                found += [f"{path.stem}: {v}" for v in _variants_in(text)]
    assert sorted(set(found)) == []


def test_every_glossary_term_is_used_in_the_japanese_text_of_its_chapter():
    """A term the glossary lists is one the reader meets: in its chapter's Japanese edition."""
    by_number = {int(p.stem[:2]): p for p in NOTEBOOKS}
    missing = []
    for term in GLOSSARY:
        path = by_number.get(term.notebook)
        assert path is not None, f"{term.japanese}: no chapter {term.notebook}"
        text = "\n".join(t for _, t in visible_text(printable(path, "ja")))
        if term.japanese not in text:
            missing.append(f"{term.japanese} (chapter {term.notebook})")
    assert missing == []


def test_glossary_variants_are_not_the_terms_themselves():
    """A variant that contains its own term would flag every use of the term."""
    for term in GLOSSARY:
        assert all(term.japanese not in v for v in term.variants), term.japanese
        assert len(set(term.variants)) == len(term.variants), term.japanese


def test_analyser_catalog_uses_the_glossary_terms():
    po = polib.pofile(str(ANALYSER_PO))
    found = [f"{e.msgid[:40]!r}: {v}" for e in po for v in _variants_in(e.msgstr)]
    assert found == []


def test_the_check_finds_residue():
    nb = nbformat.v4.new_notebook(
        cells=[
            nbformat.v4.new_markdown_cell("As the cell below shows, `derivations` agrees."),
            nbformat.v4.new_code_cell(
                "x",
                outputs=[
                    nbformat.v4.new_output(
                        "execute_result", {"text/plain": "[0, 1/10, 1/10]"}, execution_count=1
                    )
                ],
            ),
        ]
    )
    texts = [t for _, t in visible_text(edition_copy(nb, STUDENT))]
    hits = [
        kind
        for t in texts
        for kind, patterns in FORBIDDEN.items()
        if any(re.search(p, t, flags=re.I) for p in patterns)
    ]
    assert {"code pointer", "identifier", "repr"} <= set(hits)


def test_solutions_are_marked_for_instructors(tmp_path):
    """Every page of the solutions carries the running header; the exercises do not."""
    import pypdf

    from tools.handouts import build

    (exercises,) = [p for p in NOTEBOOKS if p.stem.endswith("_exercises")]
    args = [str(exercises), "--stored", "--lang", "en", "--out", str(tmp_path)]
    assert build.main(args) == 0
    header = "Solutions — for instructors"
    pages = pypdf.PdfReader(tmp_path / "servo-z_solutions.pdf").pages
    assert all(page.extract_text().lstrip().startswith(header) for page in pages)
    pages = pypdf.PdfReader(tmp_path / "servo-z_exercises.pdf").pages
    assert not any(header in page.extract_text() for page in pages)
    words = _catalog(exercises.stem)
    assert words.static(header) == "解答（教員用）"
