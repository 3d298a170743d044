"""The command line: bundled runs by default, a user's file, and bad input."""

import csv
import io
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import derivations
from derivations.i18n.catalog import JAPANESE
from derivations.lab import analyse, messages
from derivations.lab.analyse import JSON_SCHEMA, PARAMETER_UNITS, RUN_FIELDS, SCHEMA, main
from derivations.lab.messages import language_from_environment
from derivations.lab.runs import data_directory


def test_bundled_runs(capsys, tmp_path):
    assert main(["--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "controller scaling K_c [V/deg]" in out and "stable for g < 0.60" in out
    assert "table7_g2.1_T0.5" in out and "did not settle" in out
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert len(pngs) == 6 and pngs[0] == "table2_g1.0_T0.02.png"
    assert not list(tmp_path.glob("*.tmp"))


def test_users_file_with_metadata_from_options(capsys, tmp_path):
    src = data_directory() / "table6_g2.1_T0.1.csv"
    mine = tmp_path / "group3.csv"
    shutil.copy(src, mine)  # no sidecar: options give it
    code = main(
        [
            str(mine),
            "--gain",
            "2.1",
            "--period",
            "0.1",
            "--reference",
            "60",
            "--out",
            str(tmp_path / "fig"),
        ]
    )
    assert code == 0
    out = capsys.readouterr().out
    assert "group3" in out and (tmp_path / "fig" / "group3.png").is_file()
    assert "prior" in out or "unsaturated samples" in out


def test_bad_file_exits_2_naming_file_and_line(capsys, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,voltage,angle\n0,0,0\n0.1,x,1\n", encoding="utf-8")
    code = main([str(bad), "--gain", "1", "--period", "0.1", "--reference", "60", "--no-figures"])
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "bad.csv:3: voltage 'x' is not a number" in err


def test_period_option_keeps_the_sidecars_log_interval(capsys):
    run = data_directory() / "table2_g1.0_T0.02.csv"  # logged every 0.1 s at T = 0.02 s
    assert main([str(run), "--period", "0.02", "--no-figures"]) == 0
    assert "table2_g1.0_T0.02" in capsys.readouterr().out


def test_borrowed_saturation_is_marked_prior(capsys, tmp_path):
    mine = tmp_path / "calm.csv"
    shutil.copy(data_directory() / "table3_g1.0_T0.1.csv", mine)  # never saturates
    assert (
        main([str(mine), "--gain", "1", "--period", "0.1", "--reference", "60", "--no-figures"])
        == 0
    )
    out = capsys.readouterr().out
    assert "prior (no clipped positive voltage in these runs)" in out


# --- for scripts (issue 24, item 6): --version, --help examples, --format, --quiet, --batch, --lang


ROOT = Path(__file__).resolve().parents[2]
SYSTEM_LANGUAGE = messages.system_language
TABLE3 = data_directory() / "table3_g1.0_T0.1.csv"
TABLE4 = data_directory() / "table4_g1.0_T0.5.csv"


@pytest.fixture(autouse=True)
def _no_locale(monkeypatch):
    for name in ("LC_ALL", "LC_MESSAGES", "LANG", "LANGUAGE"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(messages, "system_language", lambda: "")


def _run(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _validate(document: dict) -> None:
    """The JSON output against JSON_SCHEMA (with jsonschema if installed) and by hand."""
    try:
        import jsonschema
    except ImportError:  # pragma: no cover
        pass
    else:
        jsonschema.validate(document, JSON_SCHEMA)
    assert set(document) == set(JSON_SCHEMA["required"]) and document["schema"] == SCHEMA
    for key, p in document["model"]["parameters"].items():
        assert p["unit"] == PARAMETER_UNITS[key] and isinstance(p["value"], float)
    for row in document["runs"]:
        assert list(row) == list(RUN_FIELDS)


def test_version(capsys):
    code, out, _ = _run(["--version"], capsys)
    assert code == 0 and out == f"servo-z-analyse {derivations.__version__}\n"


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_help_has_examples(capsys, monkeypatch, lang):
    monkeypatch.setattr(messages, "STRICT", True)
    code, out, _ = _run(["--help", "--lang", lang], capsys)
    assert code == 0
    heading = "examples:" if lang == "en" else "使用例:"
    examples = out.split(heading + "\n")[1].splitlines()
    assert "  servo-z-analyse --batch runs --format csv > summary.csv" in examples
    assert "--format {text,csv,json}" in out and "--version" in out and "--quiet" in out
    if lang == "en":
        assert not JAPANESE.search(out.replace("実験1.csv", ""))
    else:
        assert "      フォルダ内の実験を 1 行ずつの一覧表にまとめる" in examples


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_json_output_follows_the_schema(capsys, lang):
    code, out, err = _run(["--no-figures", "--format", "json", "--lang", lang, "-q"], capsys)
    assert code == 0 and err == ""
    document = json.loads(out)
    _validate(document)
    assert document["language"] == lang and document["version"] == derivations.__version__
    runs = document["runs"]
    assert [r["run"] for r in runs][:2] == ["table2_g1.0_T0.02", "table3_g1.0_T0.1"]
    assert all(r["status"] == "ok" and r["error"] is None for r in runs) and len(runs) == 6
    table7 = runs[-1]
    assert table7["settling_time_s"] is None and table7["overshoot_percent"] > 300
    assert runs[1]["settling_time_s"] == 1.5 and runs[1]["time_offset_s"] == 0.0
    km = document["model"]["parameters"]["motor_rate"]
    assert km["unit"] == "deg/(s V)" and 50 < km["value"] < 70 and km["prior"] is False
    assert document["model"]["stable_gain_bound_times_period_s"] == pytest.approx(0.6015, abs=1e-4)
    if lang == "ja":
        assert JAPANESE.search(km["method"])


def test_csv_output_has_one_row_per_run(capsys, tmp_path):
    code, out, err = _run(["--format", "csv", "--out", str(tmp_path), "-q"], capsys)
    assert code == 0 and err == ""
    rows = list(csv.DictReader(io.StringIO(out)))
    assert list(rows[0]) == list(RUN_FIELDS) and len(rows) == 6
    assert float(rows[1]["settling_time_s"]) == 1.5 and rows[5]["settling_time_s"] == ""
    assert rows[0]["figure"] == str(tmp_path / "table2_g1.0_T0.02.png")
    assert (tmp_path / "table2_g1.0_T0.02.png").is_file()


def test_quiet_silences_progress(capsys, monkeypatch):
    monkeypatch.setattr(analyse, "PROGRESS_ROWS", 0)  # progress for any run
    code, _, err = _run([str(TABLE3), "--no-figures"], capsys)
    assert code == 0 and "quality checks..." in err
    code, _, err = _run([str(TABLE3), "--no-figures", "--quiet"], capsys)
    assert code == 0 and err == ""


def _folder(tmp_path, bad=True):
    folder = tmp_path / "runs"
    folder.mkdir()
    for source in (TABLE3, TABLE4):
        shutil.copy(source, folder / source.name)
        shutil.copy(source.with_suffix(".json"), folder / source.with_suffix(".json").name)
    if bad:
        (folder / "broken.csv").write_text("time,voltage,angle\n0,0,0\n0.1,x,1\n")
        (folder / "broken.json").write_text('{"gain": 1, "period": 0.1, "reference": 60}')
    (folder / "notes.txt").write_text("not a run")
    return folder


def test_batch_summary_as_csv_keeps_going_past_a_bad_file(capsys, tmp_path):
    folder = _folder(tmp_path)
    code, out, err = _run(["--batch", str(folder), "--format", "csv", "--no-figures", "-q"], capsys)
    assert code == 1 and "Traceback" not in err
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [r["run"] for r in rows] == ["broken", "table3_g1.0_T0.1", "table4_g1.0_T0.5"]
    assert (
        rows[0]["status"] == "error"
        and "broken.csv:3: voltage 'x' is not a number" in rows[0]["error"]
    )
    assert rows[0]["gain"] == "" and [r["status"] for r in rows[1:]] == ["ok", "ok"]
    assert "warning: " in err and "broken.csv:3" in err


def test_batch_as_json_and_text_with_figures(capsys, tmp_path):
    folder = _folder(tmp_path)
    figures = tmp_path / "fig"
    code, out, _ = _run(
        ["--batch", str(folder), "--format", "json", "--out", str(figures), "-q"], capsys
    )
    assert code == 1
    document = json.loads(out)
    _validate(document)
    assert [r["status"] for r in document["runs"]] == ["error", "ok", "ok"]
    assert document["runs"][0]["figure"] is None
    assert sorted(p.name for p in figures.iterdir()) == [
        "table3_g1.0_T0.1.png",
        "table4_g1.0_T0.5.png",
    ]
    code, out, _ = _run(["--batch", str(folder), "--no-figures", "-q"], capsys)
    assert code == 1 and "not analysed: " in out and "broken.csv:3" in out


def test_a_clean_batch_exits_0(capsys, tmp_path):
    folder = _folder(tmp_path, bad=False)
    code, out, _ = _run(["--batch", str(folder), "--format", "csv", "--no-figures", "-q"], capsys)
    assert code == 0 and len(out.splitlines()) == 3


@pytest.mark.parametrize("lang", ["en", "ja"])
@pytest.mark.parametrize(
    "case, fragment, japanese",
    [
        ("missing", "no such folder", "そのようなフォルダはない"),
        ("a file", "is not a folder", "フォルダではない"),
        ("empty", "no run files (*.csv)", "実験ファイル（*.csv）がない"),
        ("and files", "not both", "どちらか一方だけ"),
        ("all bad", "none of its 1 run file(s) could be read", "どれも読めなかった"),
    ],
)
def test_batch_errors(capsys, monkeypatch, tmp_path, lang, case, fragment, japanese):
    monkeypatch.setattr(messages, "STRICT", True)
    folder = tmp_path / "runs"
    argv = ["--batch", str(folder)]
    if case == "a file":
        folder.write_text("")
    elif case in ("empty", "and files", "all bad"):
        folder.mkdir()
    if case == "and files":
        argv.append(str(TABLE3))
    if case == "all bad":
        (folder / "a.csv").write_text("time,voltage,angle\n0,0,0\n0.1,x,1\n")
        (folder / "a.json").write_text('{"gain": 1, "period": 0.1, "reference": 60}')
    out_dir = tmp_path / "fig"
    code, out, err = _run(argv + ["--out", str(out_dir), "--lang", lang, "-q"], capsys)
    assert code == 2 and out == "" and "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: " if lang == "en" else "エラー: ")
    assert (fragment if lang == "en" else japanese) in lines[0] and "--batch" in lines[0]
    assert not out_dir.exists()


@pytest.mark.parametrize(
    "environ, system, language",
    [
        ({"LANGUAGE": "ja"}, "", "ja"),
        ({"LANGUAGE": "fr:ja:en", "LANG": "C"}, "", "ja"),
        ({"LANGUAGE": "en:ja", "LANG": "ja_JP.UTF-8"}, "", "en"),
        ({"LANGUAGE": "de:fr", "LANG": "ja_JP.UTF-8"}, "", "ja"),  # none supported: LANG
        ({"LANGUAGE": "", "LC_ALL": "ja_JP.UTF-8"}, "", "ja"),
        ({}, "ja_JP", "ja"),  # the system locale
        ({}, "en_US", "en"),
        ({}, "", "en"),
        ({"LANG": "C"}, "ja_JP", "en"),  # a variable set wins over the system locale
    ],
)
def test_the_language_from_language_variables_and_system(environ, system, language):
    assert language_from_environment(environ, system=system) == language


def test_language_order_on_the_command_line(capsys, monkeypatch):
    monkeypatch.setenv("LANGUAGE", "fr:ja")
    monkeypatch.setenv("LANG", "C")
    code, out, _ = _run(["--no-figures"], capsys)
    assert code == 0 and "同定したパラメータ" in out
    code, out, _ = _run(["--no-figures", "--lang", "en"], capsys)
    assert code == 0 and "Identified parameters" in out
    monkeypatch.delenv("LANGUAGE")
    monkeypatch.delenv("LANG")
    monkeypatch.setattr(messages, "system_language", lambda: "ja_JP")
    code, out, _ = _run(["--no-figures"], capsys)
    assert code == 0 and "同定したパラメータ" in out


def test_the_system_locale_is_read_safely():
    name = SYSTEM_LANGUAGE()  # the real one (the fixture replaces it in the other tests)
    assert isinstance(name, str) and language_from_environment({}, system=name) in ("en", "ja")


def test_json_for_a_script_as_a_process(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "LANG": "C"}
    env.pop("LANGUAGE", None)
    proc = subprocess.run(
        [sys.executable, "-m", "derivations.lab.analyse", str(TABLE3), "--format", "json",
         "--quiet", "--no-figures"],
        capture_output=True, text=True, encoding="utf-8", cwd=tmp_path, env=env, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0 and proc.stderr == ""
    document = json.loads(proc.stdout)
    _validate(document)
    assert document["runs"][0]["run"] == "table3_g1.0_T0.1"


@pytest.mark.parametrize("langid, expected", [(0x0411, "ja_JP"), (0x0409, "en_US")])
def test_the_windows_ui_language(monkeypatch, langid, expected):
    import ctypes
    import locale

    class Kernel32:
        @staticmethod
        def GetUserDefaultUILanguage():
            return langid

    monkeypatch.setattr(messages.sys, "platform", "win32")
    monkeypatch.setattr(locale, "getlocale", lambda *a: (None, None))
    monkeypatch.setattr(locale, "getdefaultlocale", lambda *a: ("en_US", "cp1252"), raising=False)
    monkeypatch.setattr(ctypes, "windll", type("windll", (), {"kernel32": Kernel32}), raising=False)
    assert SYSTEM_LANGUAGE() == expected


def test_a_batch_in_japanese(capsys, monkeypatch, tmp_path):
    monkeypatch.setattr(messages, "STRICT", True)
    folder = _folder(tmp_path)
    code, out, err = _run(["--batch", str(folder), "--no-figures", "-q", "--lang", "ja"], capsys)
    assert code == 1 and "Traceback" not in err
    assert f"解析しなかった: {folder}/broken.csv:3: 列 voltage の値 'x' は数値ではない" in out
    assert err.startswith("servo-z-analyse: 警告: ")
    code, out, _ = _run(
        ["--batch", str(folder), "--no-figures", "-q", "--lang", "ja", "--format", "json"], capsys
    )
    document = json.loads(out)
    _validate(document)
    assert document["language"] == "ja" and "数値ではない" in document["runs"][0]["error"]
