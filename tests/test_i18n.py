"""Translation core: templates, placeholders, paragraphs, tables, lookups that refuse."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations.i18n.catalog import (
    Catalog,
    MissingTranslation,
    fill,
    generated_units,
    latex_units,
    needs_translation,
    paragraphs,
    placeholders,
    template_of,
)

WORDS = st.sampled_from(["rise", "time", "gT", "settles", "in", "samples", "の", "安定", "s", "%"])
NUMBERS = st.one_of(
    st.integers(-10_000, 10_000).map(str),
    st.floats(-1e6, 1e6, allow_nan=False).map(lambda x: f"{x:.3g}"),
)
MATH = st.sampled_from(["$x$", "$g < 1/T$", "$\\rho^k$"])


@given(st.lists(st.one_of(WORDS, NUMBERS, MATH, st.just("{"), st.just("}")), max_size=12))
def test_template_and_fill_give_the_text_back(parts):
    text = " ".join(parts)
    template, values = template_of(text)
    assert fill(template, values) == text
    assert placeholders(template) == set(range(1, len(values) + 1))


def test_numbers_math_and_code_become_placeholders():
    assert template_of("settles in 5 samples (−0.25 %), see `step_metrics` and $gT = 1/4$") == (
        "settles in {1} samples ({2} %), see {3} and {4}",
        ["5", "−0.25", "`step_metrics`", "$gT = 1/4$"],
    )
    assert template_of("a {literal} brace") == ("a {{literal}} brace", [])


def test_messages_also_hide_quoted_values_and_paths():
    msg = "run.csv, line 3: field 'angle' is not a number: 'abc'"
    template, values = template_of(msg, kind="message")
    assert template == "{1}, line {2}: field {3} is not a number: {4}"
    assert values == ["run.csv", "3", "'angle'", "'abc'"]
    with pytest.raises(ValueError, match="kind"):
        template_of("x", kind="html")


def test_translation_may_reorder_placeholders():
    cat = Catalog({"{1} of {2} runs settle": "{2} 回の実験のうち {1} 回が整定する"})
    assert cat.generated("5 of 6 runs settle") == "6 回の実験のうち 5 回が整定する"


def test_a_placeholder_without_value_is_refused():
    with pytest.raises(MissingTranslation, match=r"placeholder \{3\}"):
        fill("{1} と {3}", ["a", "b"])


@pytest.mark.parametrize(
    ("text", "needed"),
    [
        ("g = 1.0, T = 0.1 s", False),
        ("安定 / 不安定", False),
        ("$\\text{stable}$", False),
        ("https://example.org/page (1.2)", False),
        ("rise time [s]", True),
        ("**Check.** The bound", True),
    ],
)
def test_only_english_words_need_a_translation(text, needed):
    assert needs_translation(text) is needed


def test_paragraphs_keep_display_math_whole():
    md = "First line\nsecond line\n\n$$a\n\nb$$\n\nlast"
    assert paragraphs(md) == ["First line\nsecond line", "$$a\n\nb$$", "last"]


def test_tables_are_translated_cell_by_cell():
    md = "Intro sentence.\n\n| run | T [s] | settles |\n|---|---|---|\n| g = 1 | 0.1 | yes |"
    assert generated_units(md) == ["Intro sentence.", "run", "settles", "yes"]
    cat = Catalog(
        {
            "Intro sentence.": "はじめに。",
            "run": "実験",
            "T [s]": "T [s]",
            "settles": "整定",
            "yes": "する",
        }
    )
    assert cat.generated_markdown(md) == (
        "はじめに。\n\n| 実験 | T [s] | 整定 |\n|---|---|---|\n| g = 1 | 0.1 | する |"
    )


def test_escaped_and_math_pipes_do_not_split_a_cell():
    md = "| max \\|pole\\|, K | $|z|$ |\n|---|---|"
    assert generated_units(md) == ["max \\|pole\\|, K"]


def test_text_in_typeset_math():
    latex = r"\text{Jury table, row 2:}\quad \begin{matrix}1\end{matrix}\ \mathrm{d}z"
    assert latex_units(latex) == ["Jury table, row 2:"]
    cat = Catalog({"Jury table, row {1}:": "ジュリーの表、{1} 行目："})
    assert cat.latex(latex).startswith(r"\text{ジュリーの表、2 行目：}")


def test_missing_and_fuzzy_translations_are_refused_by_name():
    cat = Catalog({"old": "古い"}, fuzzy=["changed text"])
    with pytest.raises(MissingTranslation, match="no translation for 'new text'"):
        cat.static("new text")
    with pytest.raises(MissingTranslation, match="fuzzy translation .* for 'changed text'"):
        cat.static("changed text")
    assert cat.static("g = 1") == "g = 1"  # nothing to translate
    long = "word " * 60
    assert str(MissingTranslation(long)).endswith("...'")
