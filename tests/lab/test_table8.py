"""Table 8 recomputed from the measured runs and the identified model."""

import pytest

from derivations.lab.identification import identify
from derivations.lab.runs import bundled_runs
from derivations.lab.table8 import qualitative, recompute_table8, table8_markdown


@pytest.fixture(scope="module")
def rows():
    runs = bundled_runs()
    return recompute_table8(runs, identify(runs).model)


def cell(rows, table, key):
    return next(r for r in rows if r["table"] == table)[key]


def test_cells_that_agree(rows):
    for table in (2, 3, 4, 5, 6, 7):
        for key in ("stability", "settling_time", "oscillation", "overshoot"):
            assert cell(rows, table, key)["verdict"] == "agrees", (table, key)
    assert cell(rows, 2, "rise_time")["measured"] == "1.4"
    assert cell(rows, 5, "rise_time")["measured"] == "0.6"
    assert [cell(rows, t, "settling_time")["measured"] for t in (2, 3, 4, 5, 6, 7)] == [
        "1.9",
        "1.5",
        "17",
        "0.9",
        "0.7",
        "-",
    ]


def test_rise_times_the_report_gets_wrong(rows):
    # 10-90 %: 1.0 s and 0.2 s; the report's 1.1 and 0.3 are t_90 minus the first voltage sample
    t3, t6 = cell(rows, 3, "rise_time"), cell(rows, 6, "rise_time")
    assert (t3["report"], t3["measured"], t3["from_input"]) == ("1.1", "1", 1.1)
    assert (t6["report"], t6["measured"], t6["from_input"]) == ("0.3", "0.2", 0.3)
    assert "differs by +0.1 s" in t3["verdict"] and "t_90 - t_input" in t6["verdict"]
    t4 = cell(rows, 4, "rise_time")
    assert (t4["report"], t4["measured"]) == ("-", "0.5")


def test_model_agrees_with_data_on_every_qualitative_cell(rows):
    for row in rows:
        for key in ("stability", "oscillation", "overshoot"):
            assert row[key]["model"] == row[key]["measured"], (row["table"], key)


def test_definitions_on_small_cases():
    t = [0, 1, 2, 3, 4, 5]
    assert (
        qualitative(t, [0, 30, 64, 59.5, 60, 60], 60)["oscillation"] == "無"
    )  # dip inside the band
    assert qualitative(t, [0, 30, 64, 56, 60, 60], 60)["oscillation"] == "有"
    assert qualitative(t, [0, 30, 60.06, 60, 60, 60], 60)["overshoot"] == "無"  # one count
    assert qualitative(t, [0, 30, 61, 60, 60, 60], 60)["overshoot"] == "有"
    assert qualitative(t, [0, 30, 90, 10, 100, 0], 60)["stability"] == "不安定"


def test_markdown_marks_disagreements(rows):
    text = table8_markdown(rows)
    assert text.count("\n") == 7
    assert "**1.1 / 1 / 1**" in text and "| 2.1 | 0.5 | 不安定 / 不安定 / 不安定 |" in text
