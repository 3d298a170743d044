"""servo-z-analyse in Japanese: the table, the messages and the figures (--lang ja or a ja locale).

English stays as it was by default and under ``LANG=C``; every entry of
``derivations/lab/locale/ja.po`` is translated with its placeholders kept;
and every message of the bad-input battery (``test_bad_input_lab``) has a
Japanese translation -- :data:`derivations.lab.messages.STRICT` makes a
missing one an exception instead of English.
"""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import polib
import pytest
import test_bad_input_lab as battery

from derivations.i18n.catalog import JAPANESE, placeholders
from derivations.lab import analyse, messages
from derivations.lab.analyse import main
from derivations.lab.messages import Messages, display_width, language_from_environment
from derivations.lab.runs import data_directory
from derivations.presentation.glossary import GLOSSARY

ROOT = Path(__file__).resolve().parents[2]
TABLE3 = data_directory() / "table3_g1.0_T0.1.csv"
LOCALE_VARIABLES = ("LC_ALL", "LC_MESSAGES", "LANG", "LANGUAGE")


@pytest.fixture
def english_locale(monkeypatch):
    for name in LOCALE_VARIABLES:
        monkeypatch.delenv(name, raising=False)


@pytest.fixture
def strict(monkeypatch, english_locale):
    """A text without a Japanese entry raises instead of printing in English."""
    monkeypatch.setattr(messages, "STRICT", True)


def _run(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _user_run(tmp_path, name="group3"):
    path = tmp_path / f"{name}.csv"
    shutil.copy(TABLE3, path)
    shutil.copy(TABLE3.with_suffix(".json"), path.with_suffix(".json"))
    return path


# --- choosing the language ------------------------------------------------------------------


@pytest.mark.parametrize(
    "environ, language",
    [
        ({}, "en"),
        ({"LANG": "ja_JP.UTF-8"}, "ja"),
        ({"LANG": "ja"}, "ja"),
        ({"LANG": "C"}, "en"),
        ({"LANG": "en_US.UTF-8"}, "en"),
        ({"LC_MESSAGES": "ja_JP.UTF-8", "LANG": "C"}, "ja"),
        ({"LC_ALL": "C", "LC_MESSAGES": "ja_JP.UTF-8", "LANG": "ja_JP.UTF-8"}, "en"),
        ({"LC_ALL": "ja_JP.eucJP", "LANG": "C"}, "ja"),
        ({"LC_ALL": "", "LANG": "ja_JP.UTF-8"}, "ja"),  # an empty variable is not set
    ],
)
def test_language_from_the_environment(environ, language):
    assert language_from_environment(environ) == language


def test_the_option_wins_over_the_environment(monkeypatch, capsys, english_locale):
    monkeypatch.setenv("LANG", "ja_JP.UTF-8")
    code, out, _ = _run(["--no-figures", "--lang", "en"], capsys)
    assert code == 0 and "Identified parameters" in out and not JAPANESE.search(out)
    monkeypatch.setenv("LANG", "C")
    code, out, _ = _run(["--no-figures", "--lang=ja"], capsys)
    assert code == 0 and "同定したパラメータ" in out


# --- the report -------------------------------------------------------------------------------


def _japanese_report_is_aligned(out: str) -> None:
    lines = out.splitlines()
    blank = lines.index("")
    params = [line for line in lines[1:blank] if not line.startswith("  実効ループゲイン")]
    ends = set()
    for line in params:
        m = re.match(r"^  (.+?\]) +(-?[\d.]+(?: ± [\d.]+)?)   (.+)$", line)
        assert m, line
        ends.add(display_width(line[: m.end(2)]))
    assert len(ends) == 1, params  # the values end in one column
    table = [line for line in lines[blank + 1 :] if not line.lstrip().startswith("図: ")]
    assert len({display_width(line) for line in table}) == 1, table  # every row as wide


def test_the_report_in_japanese(capsys, strict):
    code, out, err = _run(["--no-figures", "--lang", "ja"], capsys)
    assert code == 0 and err == ""
    for text in (
        "同定したパラメータ（± は標準誤差）:",
        "計算時間遅れ d [サンプル]",
        "制御器の換算係数 K_c [V/deg]",
        "モータ定数 K_m [deg/(s V)]",
        "飽和の下限 u_min [V]",
        "実効ループゲイン g·K_c·K_m = 1.663·g [1/s]。g < 0.6015/T で安定",
        "立ち上がり時間 [s]",
        "整定時間 [s]",
        "行き過ぎ量 %",
        "定常偏差 [deg]",
        "整定せず",
        "table7_g2.1_T0.5",
    ):
        assert text in out, text
    for english in ("Identified", "did not settle", "loop gain", "overshoot", "least squares"):
        assert english not in out
    _japanese_report_is_aligned(out)


def test_the_locale_chooses_japanese(monkeypatch, capsys, strict, tmp_path):
    monkeypatch.setenv("LANG", "ja_JP.UTF-8")
    code, out, err = _run([str(_user_run(tmp_path)), "--out", str(tmp_path / "fig")], capsys)
    assert code == 0 and err == ""
    assert "同定したパラメータ" in out and "図: " in out and "事前モデルの値（" in out
    assert (tmp_path / "fig" / "group3.png").is_file()
    _japanese_report_is_aligned(out)


def test_japanese_run_names_keep_the_columns(capsys, strict, tmp_path):
    path = _user_run(tmp_path, "実験1_第3班")
    for lang in ("ja", "en"):
        code, out, _ = _run([str(path), "--no-figures", "--lang", lang], capsys)
        assert code == 0
        table = out.split("\n\n")[1].splitlines()
        assert table[1].startswith("実験1_第3班 ")
        assert len({display_width(line) for line in table}) == 1, table


@pytest.mark.parametrize("environment", [{}, {"LANG": "C"}, {"LC_ALL": "C", "LANG": "ja_JP.UTF-8"}])
def test_english_is_unchanged(monkeypatch, capsys, english_locale, environment):
    for name, value in environment.items():
        monkeypatch.setenv(name, value)
    code, out, err = _run(["--no-figures"], capsys)
    assert code == 0 and err == ""
    assert out.startswith("Identified parameters (± one standard error):\n")
    assert "  controller scaling K_c [V/deg]              0.027781 ± 0.000018   least" in out
    assert "  loop gain g·K_c·K_m = 1.663·g [1/s]; stable for g < 0.6015/T\n" in out
    assert (
        "run                       g  T [s]  bound g  T_r [s]        T_s [s] overshoot %"
        "     e_ss [deg] RMS [deg]\n"
    ) in out
    assert (
        "table7_g2.1_T0.5        2.1    0.5      1.2    < 0.5 did not settle         337"
        " did not settle      97.9"
    ) in out
    assert not JAPANESE.search(out)


def test_english_errors_are_unchanged(capsys, english_locale, tmp_path):
    bad = battery.write(tmp_path, battery.GOOD, {**battery.META, "gain": 0}, "bad")
    code, out, err = _run([str(bad), "--no-figures"], capsys)
    assert code == 2 and out == ""
    assert err == (
        f"error: {tmp_path}/bad.json: metadata 'gain' must be positive (the controller gain g), "
        "got 0 (g = 0 gives no control; a negative g is positive feedback)\n"
    )
    code, _, err = _run(["--gain", "abc"], capsys)
    assert code == 2 and err == "error: argument --gain: 'abc' is not a number (see --help)\n"


def test_help_in_japanese(capsys, strict):
    code, out, _ = _run(["--help", "--lang", "ja"], capsys)
    assert code == 0
    assert out.startswith("使い方: servo-z-analyse [-h]")
    for text in ("位置引数:", "オプション:", "このヘルプを表示して終了する", "--lang {en,ja}"):
        assert text in out
    code, out, _ = _run(["--help", "--lang", "en"], capsys)
    assert out.startswith("usage: servo-z-analyse") and "show this help message and exit" in out


def test_progress_and_warnings_in_japanese(monkeypatch, capsys, strict, tmp_path):
    monkeypatch.setattr(analyse, "PROGRESS_ROWS", 0)  # show the progress
    path = battery.write(
        tmp_path, battery._table3_text("time,voltage,angle"), {**battery.META, "period": 0.05}
    )
    code, out, err = _run([str(path), "--no-figures", "--lang", "ja"], capsys)
    assert code == 0
    lines = err.splitlines()
    assert any(re.match(r"servo-z-analyse: \[ *[\d.]+ s\] 品質チェック\.\.\.$", x) for x in lines)
    assert any("の K_m..." in x or "モータ定数 K_m: " in x for x in lines)
    warning = [x for x in lines if x.startswith("servo-z-analyse: 警告: ")]
    assert warning and "モデルは実験 run を再現しない。" in warning[0]
    assert "! 品質チェックのうち" in out
    shown = [x.removeprefix("servo-z-analyse: ").replace(" run ", " ") for x in lines]
    assert not [x for x in shown if _english_words(x)], lines  # "run" is the run's name


# --- the figures --------------------------------------------------------------------------------


def _figure_texts(monkeypatch):
    """Record the visible texts of every figure saved."""
    from matplotlib.figure import Figure
    from matplotlib.text import Text

    saved = []
    original = Figure.savefig

    def savefig(fig, *args, **kwargs):
        saved.append([t.get_text() for t in fig.findobj(Text) if t.get_visible() and t.get_text()])
        return original(fig, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    return saved


def test_the_figure_in_japanese(monkeypatch, capsys, strict, tmp_path):
    saved = _figure_texts(monkeypatch)
    code, _, _ = _run([str(_user_run(tmp_path)), "--out", str(tmp_path), "--lang", "ja"], capsys)
    assert code == 0 and len(saved) == 1
    texts = saved[0]
    for text in (
        "定数ゲイン g = 1.0、サンプリング周期 T = 0.1 s",
        "入力電圧 u [V]",
        "出力角度 θ [deg]",
        "時間 t [s]",
        "実測",
        "モデル",
        "目標角度",
    ):
        assert text in texts, (text, texts)
    assert not [t for t in texts if _english_words(t)], texts


def test_the_figure_in_english(monkeypatch, capsys, english_locale, tmp_path):
    saved = _figure_texts(monkeypatch)
    code, _, _ = _run([str(_user_run(tmp_path)), "--out", str(tmp_path)], capsys)
    assert code == 0
    texts = saved[0]
    for text in (
        "gain g = 1.0, sampling period T = 0.1 s",
        "input voltage u [V]",
        "output angle θ [deg]",
        "time t [s]",
        "measured",
        "model",
        "target",
        "(a) input voltage",
        "(b) angle",
    ):
        assert text in texts, (text, texts)
    assert not [t for t in texts if JAPANESE.search(t)], texts  # no Japanese-only title left


# --- bad input in Japanese: one line, exit 2, every message translated -------------------------


def _one_japanese_error_line(code, out, err):
    assert code == 2, err
    assert out == "" and "Traceback" not in err
    lines = err.strip().splitlines()
    errors = [x for x in lines if x.startswith("エラー: ")]
    assert len(errors) == 1 and errors[0] == lines[-1], err
    assert "error:" not in err
    assert JAPANESE.search(errors[0][len("エラー: ") :]), errors[0]
    return errors[0]


@pytest.mark.parametrize(
    "kind",
    [
        pytest.param(k, marks=pytest.mark.slow) if k in battery.SLOW_CLI else k
        for k in battery.CLI_CASES
    ],
)
def test_every_cli_error_of_the_battery_in_japanese(tmp_path, capsys, strict, kind):
    out_dir = tmp_path / "figures"
    argv = battery._setup(tmp_path, kind) + ["--out", str(out_dir), "--lang", "ja"]
    line = _one_japanese_error_line(*_run(argv, capsys))
    for fragment in battery.CLI_CASES[kind]:  # the values named stay as they are
        if re.fullmatch(r"[\w.]+\.(csv|json)(:\d+:)?|--[\w-]+|'[^']*'", fragment):
            assert fragment in line, (fragment, line)
    assert not out_dir.exists() or not any(out_dir.iterdir())


LOADER = [k for k, (_, _, kw, _) in battery.LOADER_CASES.items() if not kw]


@pytest.mark.parametrize("case", LOADER)
def test_every_loader_error_of_the_battery_in_japanese(tmp_path, capsys, strict, case):
    text, meta, _, fragments = battery.LOADER_CASES[case]
    path = battery.write(tmp_path, text, meta)
    line = _one_japanese_error_line(*_run([str(path), "--no-figures", "--lang", "ja"], capsys))
    assert fragments[0] in line  # the file (and line) first, as in English
    assert line.startswith(f"エラー: {tmp_path}/run.")


def test_a_bad_file_in_japanese_as_a_process(tmp_path):
    bad = battery.write(tmp_path, battery.GOOD + "0.3,x,1,60\n", battery.META, "bad")
    env = {"PATH": "/usr/bin:/bin", "LANG": "ja_JP.UTF-8", "PYTHONIOENCODING": "utf-8"}
    proc = subprocess.run(
        [sys.executable, "-m", "derivations.lab.analyse", str(bad), "--no-figures"],
        capture_output=True,
        text=True,
        encoding="utf-8",
        cwd=ROOT,
        env=env,
        timeout=60,
    )
    assert proc.returncode == 2 and proc.stdout == "" and "Traceback" not in proc.stderr
    assert proc.stderr == f"エラー: {bad}:5: 列 voltage の値 'x' は数値ではない\n"


def test_paths_with_spaces_and_japanese_names(tmp_path, capsys, strict):
    folder = tmp_path / "第3班 の データ"
    folder.mkdir()
    bad = battery.write(folder, battery.GOOD, {**battery.META, "reference": 0}, "実験 1")
    line = _one_japanese_error_line(*_run([str(bad), "--no-figures", "--lang", "ja"], capsys))
    assert line == (
        f"エラー: {folder}/実験 1.json: メタデータ 'reference'（ステップの大きさ [deg]）は 0 であってはならない。"
        "0 deg のステップでは何も見えない"
    )
    blocker = tmp_path / "taken"
    blocker.write_text("")
    code, out, err = _run([str(TABLE3), "--out", str(blocker), "--lang", "ja"], capsys)
    assert err == f"エラー: --out {blocker}: すでに存在し、フォルダではない\n"


def test_an_option_error_in_japanese(capsys, strict):
    line = _one_japanese_error_line(*_run(["--lang", "ja", "--period", "0"], capsys))
    assert line == "エラー: 引数 --period: 正の数でなければならないが、0 である（--help を参照）"
    line = _one_japanese_error_line(*_run(["--lang", "ja", "--gain", "1"], capsys))
    assert "実験ファイルに対するオプションである" in line


def test_an_unknown_language_is_refused(monkeypatch, capsys, english_locale):
    code, _, err = _run(["--lang", "fr"], capsys)
    assert code == 2 and err.startswith("error: argument --lang: invalid choice: 'fr'")
    monkeypatch.setenv("LANG", "ja_JP.UTF-8")
    code, _, err = _run(["--lang", "fr"], capsys)
    assert (
        code == 2
        and err
        == "エラー: 引数 --lang: 無効な値 'fr'（'en'、'ja' から選ぶこと）（--help を参照）\n"
    )


def test_a_message_without_translation_prints_in_english(monkeypatch, capsys, english_locale):
    def load_run(*args, **kwargs):
        raise battery.RunFormatError("run.csv:7: a brand-new problem nobody has translated")

    monkeypatch.setattr(analyse, "load_run", load_run)
    code, out, err = _run([str(TABLE3), "--no-figures", "--lang", "ja"], capsys)
    assert code == 2 and out == ""
    assert err == "エラー: run.csv:7: a brand-new problem nobody has translated\n"
    assert Messages("ja").message("something else entirely") == "something else entirely"
    monkeypatch.setattr(messages, "STRICT", True)
    with pytest.raises(KeyError, match="brand-new"):
        main([str(TABLE3), "--no-figures", "--lang", "ja"])


def test_composite_messages_are_translated_part_by_part(strict):
    ja = Messages("ja")
    ja.remember_runs("good", "zero")
    text = (
        "run good: the voltages look like millivolts: the largest is 1670 V; if the file is in mV, "
        'set "units": {"voltage": "mV"} in the sidecar, pass --units voltage=mV, or write the '
        "header as voltage[mV] -- and so: the model does not reproduce run good: RMS angle error "
        "3 deg, more than 1 deg (check its gain, period and units)"
    )
    out = ja.message(text)
    assert out.startswith("実験 good: 電圧がミリボルトのようである。最大の電圧が 1670 V である。")
    assert '"units": {"voltage": "mV"}' in out and "--units voltage=mV" in out
    assert "。したがって、モデルは実験 good を再現しない。" in out
    assert not _english_words(out.replace("good", "")), out


# --- the catalog -------------------------------------------------------------------------------

PO = polib.pofile(str(messages.catalog_path()))
ENTRIES = [e for e in PO if not e.obsolete]
# words a Japanese text keeps: units, symbols, formats, names of keys, columns and encodings
KEPT = {
    "deg", "rad", "ms", "mV", "RMS", "JSON", "CSV", "UTF", "BOM", "NUL", "Python", "null",
    "nan", "inf", "gain", "period", "reference", "target", "time", "voltage", "angle", "servo",
    "LC_ALL", "LC_MESSAGES", "LANG", "LANGUAGE", "SERVO_Z_DATA", "log_interval", "metadata", "sys",
    "set_int_max_str_digits", "u_min", "u_max", "K_c", "K_m", "Shift_JIS", "cp932", "MB", "csv",
}  # fmt: skip


def _english_words(text: str) -> list[str]:
    rest = re.sub(r"\{\d+\}|--[\w-]+|\w+=\w+(?:,\w+=\w+)*|\"[^\"]*\"|'[^']*'", " ", text)
    rest = re.sub(r"[\w/]*\[[^\]]*\]|\w+\(\S*\)|\S*[·=]\S*", " ", rest)  # units, math
    return [w for w in re.findall(r"[A-Za-z_]{2,}[A-Za-z_0-9]*", rest) if w not in KEPT]


def test_the_catalog_is_package_data_and_loads_once():
    assert messages.catalog_path().is_file()
    assert messages.catalog() is messages.catalog()
    assert len(messages.catalog().entries) == len(ENTRIES) > 200
    assert "locale/*.po" in (ROOT / "pyproject.toml").read_text(encoding="utf-8")


@pytest.mark.parametrize("entry", ENTRIES, ids=lambda e: e.msgid[:60])
def test_every_entry_is_translated_with_its_placeholders(entry):
    assert entry.msgstr and "fuzzy" not in entry.flags
    assert placeholders(entry.msgstr) == placeholders(entry.msgid)
    assert entry.msgstr.count("{{") == entry.msgid.count("{{")
    assert JAPANESE.search(entry.msgstr)
    assert not _english_words(entry.msgstr), entry.msgstr


def test_the_catalog_uses_the_glossary_terms():
    text = "\n".join(e.msgstr for e in ENTRIES)
    for term in GLOSSARY:
        for variant in term.variants:
            assert variant not in text, (variant, term.japanese)
    for term in ("定数ゲイン", "サンプリング周期", "計算時間遅れ", "立ち上がり時間", "整定時間"):
        assert term in text
    for term in ("行き過ぎ量", "定常偏差", "飽和", "実効ループゲイン", "目標角度"):
        assert term in text


def test_japanese_punctuation():
    for entry in ENTRIES:
        text = entry.msgstr.replace("時間,入力電圧,出力角度[,目標角度]", "")  # a CSV header
        if JAPANESE.search(text):
            assert not re.search(r"[\u3040-\u30ff\u4e00-\u9fff][,.;]", text), entry.msgstr
            assert not re.search(r"(です|ます|ました|でした)(?=[。、）]|$)", text), entry.msgstr
