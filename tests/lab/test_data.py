"""The bundled run files are exact transcriptions of the seed report's tables 2-7.

The seed text is parsed here independently of the loader (plain string
handling, no csv module), and every row is compared as text.
"""

import json
import re

import pytest

from derivations.lab.runs import (
    bundled_runs,
    data_directory,
    load_run,
    report_text,
    reported_table8,
)

HEADING = re.compile(r"表 (\d): 定数ゲイン ([\d.]+)\s*[,，]\s*サンプ\S*周期\s*\$?\s*([\d.]+)\[s\]")


def seed_tables():
    tables, current = {}, None
    for line in report_text().splitlines():
        m = HEADING.match(line)
        if m:
            current = int(m.group(1))
            tables[current] = {"gain": float(m.group(2)), "period": float(m.group(3)), "rows": []}
            continue
        if line.startswith(("(a)", "表 8")):
            current = None
        cells = line.strip().split("\t")
        if current and len(cells) == 4 and cells[0] != "時間":
            tables[current]["rows"].append(cells)
    return tables


TABLES = seed_tables()


def test_seed_has_six_tables_of_sixty_rows():
    assert sorted(TABLES) == [2, 3, 4, 5, 6, 7]
    assert all(len(t["rows"]) == 60 for t in TABLES.values())


@pytest.mark.parametrize("table", sorted(TABLES))
def test_csv_matches_seed_row_for_row(table):
    seed = TABLES[table]
    (csv_path,) = data_directory().glob(f"table{table}_*.csv")
    lines = csv_path.read_text(encoding="utf-8").splitlines()
    assert lines[0] == "time,voltage,angle,target"
    assert [line.split(",") for line in lines[1:]] == seed["rows"]
    meta = json.loads(csv_path.with_suffix(".json").read_text(encoding="utf-8"))
    assert meta["table"] == table
    assert meta["gain"] == seed["gain"] and meta["period"] == seed["period"]
    assert meta["reference"] == 60.0
    assert meta["log_interval"] == (0.1 if seed["period"] == 0.02 else seed["period"])
    assert meta["units"] == {"time": "s", "voltage": "V", "angle": "deg", "target": "deg"}
    run = load_run(csv_path)
    assert len(run.time) == 60
    assert run.angle.tolist() == [float(r[2]) for r in seed["rows"]]
    assert run.voltage.tolist() == [float(r[1]) for r in seed["rows"]]


def test_bundled_runs_in_table_order():
    runs = bundled_runs()
    assert [r.table for r in runs] == [2, 3, 4, 5, 6, 7]
    assert [(r.gain, r.period) for r in runs] == [
        (1.0, 0.02),
        (1.0, 0.1),
        (1.0, 0.5),
        (2.1, 0.02),
        (2.1, 0.1),
        (2.1, 0.5),
    ]
    assert [r.samples_per_log for r in runs] == [5, 1, 1, 5, 1, 1]


def test_table8_transcribed():
    text = report_text()
    rows = reported_table8()["rows"]
    assert len(rows) == 6
    assert "1.0\t0.02\t50\t安定\t1.4\t1.9\t無\t無" in text
    assert "\t0.5\t2\t不安定\t-\t-\t有\t有" in text
    printed = [
        [r["stability"], r["rise_time"], r["settling_time"], r["oscillation"], r["overshoot"]]
        for r in rows
    ]
    assert printed == [
        ["安定", "1.4", "1.9", "無", "無"],
        ["安定", "1.1", "1.5", "無", "無"],
        ["安定", "-", "17", "有", "有"],
        ["安定", "0.6", "0.9", "無", "無"],
        ["安定", "0.3", "0.7", "無", "有"],
        ["不安定", "-", "-", "有", "有"],
    ]
    for r in rows:
        assert r["table"] in TABLES and float(r["period"]) == TABLES[r["table"]]["period"]


STUDENT_NUMBER = re.compile(r"\b1[0-9]10[0-9]{4}\b")  # the form of the removed student numbers


def test_report_is_anonymised():
    text = report_text()
    assert "提出者・共同実験者: 省略" in text
    assert not STUDENT_NUMBER.search(text)
    head = text[: text.index("実験日")]
    assert head.count("\n") < 12, "only the title and the removal note precede the dates"


def test_bundled_data_is_package_data():
    from importlib import resources

    folder = resources.files("derivations.lab") / "data"
    assert (folder / "table8.json").is_file() and (folder / "report_2016.txt").is_file()
    assert len([p for p in (folder / "runs").iterdir() if p.name.endswith(".csv")]) == 6
