"""The glossary (用語集): every term is used where the glossary says it is defined."""

import json
from pathlib import Path

import pytest

from derivations.presentation.glossary import GLOSSARY, glossary_by_chapter, glossary_markdown

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


def _prose(number: int) -> str:
    (path,) = NOTEBOOKS.glob(f"{number:02d}_*.ipynb")
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    return "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")


@pytest.mark.parametrize("term", GLOSSARY, ids=lambda t: t.english)
def test_each_term_is_used_in_its_defining_notebook(term):
    assert term.japanese in _prose(term.notebook)


def test_terms_are_unique_and_complete():
    names = [t.japanese for t in GLOSSARY]
    assert len(set(names)) == len(names)
    for required in (
        "定数ゲイン",
        "サンプリング周期",
        "零次ホールド",
        "パルス伝達関数",
        "計算時間遅れ",
        "特性方程式",
        "双一次変換",
        "フルビッツの安定判別",
        "逆z変換",
        "立ち上がり時間",
        "整定時間",
        "行き過ぎ量",
        "定常偏差",
        "飽和",
        "リミットサイクル",
    ):  # the terms issue 13 names
        assert required in names


def test_the_glossary_notebook_shows_the_table():
    nb = json.loads((NOTEBOOKS / "13_glossary.ipynb").read_text(encoding="utf-8"))
    shown = "".join(nb["cells"][1]["outputs"][0]["data"]["text/markdown"])
    assert shown == glossary_by_chapter()
    # every term once, in the glossary's order, in tables of one chapter each
    rows = [line for line in shown.splitlines() if line.startswith("| ") and "用語" not in line]
    assert [r.split(" | ")[0][2:] for r in rows] == [t.japanese for t in GLOSSARY]
    assert glossary_markdown().count("\n") == len(GLOSSARY) + 1
