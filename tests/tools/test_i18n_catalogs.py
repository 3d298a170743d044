"""The Japanese catalogs: complete, in step with the notebooks, well formed; `python -m tools.catalogs update` merges."""

from pathlib import Path

import nbformat
import polib
import pytest

from tools import catalogs as i18n

ROOT = Path(__file__).resolve().parents[2]

CATALOGS = i18n.catalogs()


@pytest.mark.parametrize("path, units, title", CATALOGS, ids=[c[0].name for c in CATALOGS])
def test_catalog_is_complete_and_in_step(path, units, title):
    po = polib.pofile(str(path))
    ids = {e.msgid for e in po if not e.obsolete}
    wanted = {u for u, _, _ in units}
    assert wanted - ids == set(), (
        f"{title}: source text without an entry (run python -m tools.catalogs update)"
    )
    assert ids - wanted == set(), f"{path.name}: entries whose English is gone"
    assert i18n.problems(path) == []  # translated, not fuzzy, well formed


def test_every_notebook_has_a_catalog():
    notebooks = sorted(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
    catalogs = sorted(p.stem for p in (ROOT / "notebooks/locale/ja").glob("[0-9][0-9]_*.po"))
    assert notebooks == catalogs


def test_catalog_sizes():
    sizes = {path.stem: len(units) for path, units, _ in CATALOGS}
    assert all(n >= 10 for n in sizes.values()), sizes
    assert sum(sizes.values()) > 500


def _notebook(*paragraphs):
    return nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(p) for p in paragraphs])


def test_update_keeps_marks_fuzzy_adds_and_drops(tmp_path):
    po_path = tmp_path / "x.po"
    first = i18n.notebook_units(_notebook("The loop is stable.", "A second paragraph here."))
    assert i18n.merge(po_path, first, "x") == (0, 0, 2)
    po = polib.pofile(str(po_path))
    po.find("The loop is stable.").msgstr = "閉ループは安定である。"
    po.find("A second paragraph here.").msgstr = "二つ目の段落。"
    po.save()
    changed = i18n.notebook_units(
        _notebook("The loop is stable for every g.", "Completely different words.")
    )
    kept, fuzzy, new = i18n.merge(po_path, changed, "x")
    assert (kept, fuzzy, new) == (0, 1, 1)
    po = polib.pofile(str(po_path))
    entry = po.find("The loop is stable for every g.")
    assert "fuzzy" in entry.flags and entry.msgstr == "閉ループは安定である。"
    assert entry.previous_msgid == "The loop is stable."
    assert po.find("Completely different words.").msgstr == ""
    assert po.find("A second paragraph here.") is None  # English gone: dropped
    assert any("fuzzy" in line for line in i18n.problems(po_path))


def test_generated_text_is_extracted_as_templates():
    nb = nbformat.v4.new_notebook(
        cells=[
            nbformat.v4.new_code_cell(
                "x",
                outputs=[
                    nbformat.v4.new_output("stream", name="stdout", text="settles in 5 samples\n"),
                    nbformat.v4.new_output(
                        "display_data",
                        {"text/markdown": "| run | T |\n|---|---|\n| g = 1 | 0.1 |"},
                    ),
                    nbformat.v4.new_output(
                        "display_data",
                        {"image/png": "AAAA", "text/plain": "<Figure>"},
                        metadata={"image/png": {"servo_z": {"texts": ["time [s]"]}}},
                    ),
                ],
            )
        ]
    )
    units = [u for u, _, generated in i18n.notebook_units(nb) if generated]
    assert units == ["settles in {1} samples", "run", "time [s]"]


@pytest.mark.parametrize(
    ("msgid", "msgstr", "why"),
    [
        ("settles in {1} samples", "サンプルで整定する", "placeholders"),
        ("the pole $z = 1$ here", "ここで極 $z = 2$", "math or code"),
        ("## 7.3 Stable gains", "安定なゲイン", "heading level"),
        ("* one\n* two", "* 一つ", "list items"),
        ("**Check.** Done", "検証。完了", "bold markers"),
        ("The loop is stable.", "閉ループは安定である．", "punctuation"),
        ("The rise time is short.", "立上り時間は短い。", "terminology"),
        ("The loop is stable again.", "The loop is stable again.", "no Japanese"),
    ],
)
def test_malformed_translations_are_named(msgid, msgstr, why):
    assert any(why in reason for reason in i18n.malformed(msgid, msgstr))


def test_well_formed_translations_pass():
    assert i18n.malformed("settles in {1} samples", "{1} サンプルで整定する") == []
    assert i18n.malformed("K_max", "K_max") == []  # a symbol may stay as it is
    long = "stability region (g, T)"
    assert i18n.malformed(long, long) != []
    assert i18n.malformed(long, long, keep_english=True) == []
    quoted = "The report writes 「定常ゲイン．」 here."
    assert i18n.malformed(quoted, "報告書は「定常ゲイン．」と書く。") == []


def test_unreadable_catalogs_are_named_not_tracebacks(tmp_path, monkeypatch, capsys):
    broken, garbled = tmp_path / "broken.po", tmp_path / "garbled.po"
    broken.write_text('msgid "a"\nmsgstr\n"oops', encoding="utf-8")
    garbled.write_bytes(b"msgid \xff\xfe")
    assert i18n.main(["check", str(broken), str(garbled)]) == 1
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 2 and all("not a readable PO file" in line for line in out)
    assert "broken.po" in out[0] and "garbled.po" in out[1]
    monkeypatch.setattr(i18n, "catalogs", lambda: [(broken, [("x", "cell 0", False)], "t")])
    assert i18n.main(["update"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "broken.po:2: not a readable PO file" in err
    assert "Traceback" not in err
