"""Bad input, round 3 (issue 23, item 3): runs that cannot mislead.

A time column that does not start at 0 is shifted (and the output says so);
a copy of a run under another name is refused (it would shrink the
uncertainties); samples beyond any physical range are refused naming the
line, with no leaked RuntimeWarning; every printed name has its control
characters escaped; and no message is longer than ``MAX_MESSAGE`` characters.
Every command-line case exits 2 with one line ``error: ...``, no traceback
and no file written, in English and in Japanese.
"""

import json
import math
import shutil
import warnings
from dataclasses import replace

import numpy as np
import pytest
import test_bad_input_lab as battery

from derivations.errors import InvalidArgumentError, RunFormatError
from derivations.lab import messages
from derivations.lab._safe import MAX_MESSAGE, clip, printable
from derivations.lab.analyse import main
from derivations.lab.identification import identify
from derivations.lab.runs import bundled_runs, load_run

META = battery.META
TABLE3 = battery.TABLE3
ESC = "\x1b"
CONTROL = ("\x1b", "\x07", "\x9b", "\r", "\u202e", "\x00")


def _rows(offset=0.0, scale=1.0, voltage=None, angle=None):
    out = []
    for t, v, a in battery.table3_rows():
        out.append(
            f"{(float(t) + offset) * scale:.10g},{voltage if voltage is not None else v},"
            f"{angle if angle is not None else a}"
        )
    return "time,voltage,angle\n" + "\n".join(out) + "\n"


def _run(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.fixture(autouse=True)
def _english(monkeypatch):
    for name in ("LC_ALL", "LC_MESSAGES", "LANG", "LANGUAGE"):
        monkeypatch.delenv(name, raising=False)


@pytest.fixture
def strict(monkeypatch):
    monkeypatch.setattr(messages, "STRICT", True)


# --- time columns that do not start at 0 are shifted, and the output says so -------------------


@pytest.mark.parametrize(
    "offset, scale, units, expected",
    [
        (1000.0, 1, None, 1000.0),
        (-0.5, 1, None, -0.5),
        (5.0, 1000, "ms", 5.0),
        (3600.0, 1, None, 3600.0),
    ],
    ids=["1000 s", "negative start", "5000 ms", "one hour"],
)
def test_a_late_start_is_shifted_to_zero(tmp_path, offset, scale, units, expected):
    meta = {**META, "units": {"time": units}} if units else META
    run = load_run(battery.write(tmp_path, _rows(offset, scale), meta))
    reference = load_run(TABLE3)
    assert run.time[0] == 0 and run.time_offset == pytest.approx(expected)
    assert np.allclose(run.time, reference.time, atol=1e-9)


def test_the_settling_time_of_a_late_run_is_from_its_start(tmp_path, capsys):
    path = battery.write(tmp_path, _rows(1000.0), META, "late")
    code, out, err = _run([str(path), "--no-figures", "--quiet"], capsys)
    assert code == 0 and "Traceback" not in err
    row = next(line for line in out.splitlines() if line.startswith("late "))
    assert "1002" not in row and "1001" not in row and " 1.5 " in row
    assert "note: run late: the time column starts at 1000 s; it was shifted to start at 0" in out
    code, out, _ = _run([str(path), "--no-figures", "--quiet", "--format", "json"], capsys)
    run = json.loads(out)["runs"][0]
    assert run["time_offset_s"] == 1000.0 and run["settling_time_s"] == 1.5
    assert any("starts at 1000 s" in n for n in json.loads(out)["notes"])


def test_the_shift_is_said_in_japanese(tmp_path, capsys, strict):
    path = battery.write(tmp_path, _rows(1000.0), META, "late")
    code, out, _ = _run([str(path), "--no-figures", "--quiet", "--lang", "ja"], capsys)
    assert code == 0
    assert (
        "注: 実験 late: 時間の列が 1000 s から始まっているため、0 から始まるようにずらした" in out
    )


def test_identify_refuses_a_run_that_does_not_start_at_zero(strict):
    run = load_run(TABLE3)
    late = replace(run, time=run.time + 1000.0)
    with pytest.raises(InvalidArgumentError, match=r"its time starts at 1000 s, not at 0") as info:
        identify([late])
    assert (
        "実験 'table3_g1.0_T0.1': 時間が 0 ではなく 1000 s から始まっている"
        in messages.Messages("ja").message(str(info.value))
    )


def test_a_batch_skips_hidden_files(tmp_path, capsys):
    folder = tmp_path / "runs"
    folder.mkdir()
    _copies(folder, 1)
    (folder / "._copy0.csv").write_bytes(b"\x00\x05\x16\x07 Mac OS X resource fork")
    code, out, _ = _run(["--batch", str(folder), "--format", "csv", "--no-figures", "-q"], capsys)
    assert code == 0 and len(out.splitlines()) == 2


def test_the_bundled_runs_start_at_zero():
    assert [r.time_offset for r in bundled_runs()] == [0.0] * 6


# --- one measurement under two names counts once ----------------------------------------------


def _copies(tmp_path, n, transform=lambda text, i: text):
    text = battery._table3_text("time,voltage,angle")
    return [battery.write(tmp_path, transform(text, i), META, f"copy{i}") for i in range(n)]


def test_identify_refuses_identical_samples_under_two_names(tmp_path):
    a, b = (load_run(p) for p in _copies(tmp_path, 2))
    with pytest.raises(
        InvalidArgumentError, match=r"run 'copy1' has the same samples as run 'copy0'"
    ):
        identify([a, b])
    renamed = replace(load_run(TABLE3), name="other", path=None)
    with pytest.raises(InvalidArgumentError, match="one measurement under two names counts once"):
        identify([load_run(TABLE3), renamed])


def test_distinct_runs_are_not_taken_for_copies(tmp_path):
    a = load_run(_copies(tmp_path, 1)[0])
    lines = _rows().splitlines()
    t, v, angle = lines[10].split(",")
    lines[10] = f"{t},{v},{float(angle) + 0.06:g}"  # one encoder step
    b = load_run(battery.write(tmp_path, "\n".join(lines) + "\n", META, "changed"))
    assert a.fingerprint != b.fingerprint


COPY_CASES = {
    "two copies": lambda p: _copies(p, 2),
    "200 copies": lambda p: _copies(p, 200),
    "a copy in ms": lambda p: [
        battery.write(p, battery._table3_text("time,voltage,angle"), META, "in_s"),
        battery.write(p, _rows(scale=1000), {**META, "units": {"time": "ms"}}, "in_ms"),
    ],
    "a copy shifted in time": lambda p: [
        battery.write(p, _rows(), META, "first"),
        battery.write(p, _rows(500.0), META, "later"),
    ],
    "a copy in another folder": lambda p: [
        battery.write(p, _rows(), META, "mine"),
        battery.write((p / "sub").mkdir() or p / "sub", _rows(), META, "theirs"),
    ],
}


@pytest.mark.parametrize("case", COPY_CASES)
@pytest.mark.parametrize("lang", ["en", "ja"])
def test_the_cli_refuses_a_copy(tmp_path, capsys, strict, case, lang):
    files = COPY_CASES[case](tmp_path)
    out_dir = tmp_path / "figures"
    argv = [str(f) for f in files] + ["--out", str(out_dir), "--lang", lang]
    code, out, err = _run(argv, capsys)
    line = _one_error_line(code, out, err, lang)
    assert str(files[1]) in line and str(files[0]) in line
    assert ("the same samples as" if lang == "en" else "と同じサンプルである") in line
    assert not out_dir.exists()


def _one_error_line(code, out, err, lang="en"):
    assert code == 2, err
    assert out == "" and "Traceback" not in err
    lines = err.strip().splitlines()
    prefix = "error: " if lang == "en" else "エラー: "
    assert len(lines) == 1 and lines[0].startswith(prefix), err
    assert len(lines[0]) <= MAX_MESSAGE + 100
    assert not any(c in err for c in CONTROL)
    return lines[0]


def test_a_batch_counts_a_copy_once(tmp_path, capsys):
    folder = tmp_path / "runs"
    folder.mkdir()
    _copies(folder, 3)
    code, out, err = _run(["--batch", str(folder), "--format", "csv", "--no-figures", "-q"], capsys)
    assert code == 1 and "Traceback" not in err
    rows = out.splitlines()[1:]
    assert [r.split(",")[2] for r in rows] == ["ok", "error", "error"]
    assert "the same samples as" in rows[1] and "copy0.csv" in rows[1]


# --- samples beyond any physical range ----------------------------------------------------------

RANGE_CASES = {
    "voltage 1e308": (_rows(voltage="1e308"), META, "voltage 1e+308 V"),
    "angle 1e308": (_rows(angle="1e308"), META, "angle 1e+308 deg"),
    "angle -1e300": (_rows(angle="-1e300"), META, "angle -1e+300 deg"),
    "voltage 1e300 mV": (_rows(voltage="1e300"), {**META, "units": {"voltage": "mV"}}, "1e+300 mV"),
    "angle 1e308 rad": (_rows(angle="1e308"), {**META, "units": {"angle": "rad"}}, "1e+308 rad"),
    "time 1e308": (
        "time,voltage,angle\n1e308,0,0\n1e308,1,1\n",
        META,
        "time 1e+308 s",
    ),
    "target 1e250": (
        "time,voltage,angle,target\n0,0,0,1e250\n0.1,1,1,60\n",
        META,
        "target 1e+250 deg",
    ),
}


@pytest.mark.parametrize("case", RANGE_CASES)
def test_samples_beyond_the_physical_range_are_refused(tmp_path, case):
    text, meta, fragment = RANGE_CASES[case]
    path = battery.write(tmp_path, text, meta)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning (overflow) on the way
        with pytest.raises(RunFormatError) as info:
            load_run(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}:2: ") and fragment in msg and "beyond the physical range" in msg


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_the_cli_refuses_1e308_without_a_runtime_warning(tmp_path, capsys, strict, lang):
    path = battery.write(tmp_path, _rows(voltage="1e308"), META, "huge")
    out_dir = tmp_path / "figures"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        line = _one_error_line(
            *_run([str(path), "--out", str(out_dir), "--lang", lang], capsys), lang
        )
    assert f"{path}:2:" in line and "inf" not in line and "all-zero" not in line
    assert ("beyond the physical range" if lang == "en" else "物理的にありうる範囲") in line
    assert not out_dir.exists()


@pytest.mark.parametrize("lang", ["en", "ja"])
def test_a_constant_voltage_is_not_called_all_zero(tmp_path, capsys, strict, lang):
    rows = "".join(f"{k * 0.1:.1f},3,{min(60, 2 * k)}\n" for k in range(60))
    path = battery.write(tmp_path, "time,voltage,angle\n" + rows, META, "const")
    line = _one_error_line(*_run([str(path), "--no-figures", "--lang", lang], capsys), lang)
    assert "3 V" in line and "all-zero" not in line and "すべてゼロ" not in line
    assert ("a constant voltage" if lang == "en" else "電圧が一定") in line


# --- names with control characters are printed escaped ------------------------------------------

NAMES = {
    "title escape": "run\x1b]0;pwned\x07",
    "colour escape": "run\x1b[31mred",
    "carriage return": "ok\rFAKE",
    "C1 CSI": "run\x9b31m",
    "right-to-left override": "run\u202evsc",
}


@pytest.mark.parametrize("name", NAMES)
def test_an_escape_in_a_file_name_is_shown_escaped_in_an_error(tmp_path, capsys, name):
    raw = NAMES[name]
    path = battery.write(tmp_path, battery.GOOD, None, raw)  # no sidecar: an error naming it
    line = _one_error_line(*_run([str(path), "--no-figures"], capsys))
    assert printable(str(path)) in line and "missing metadata" in line


@pytest.mark.parametrize("fmt", ["text", "csv", "json"])
def test_an_escape_in_a_run_name_is_shown_escaped_in_the_output(tmp_path, capsys, fmt):
    path = tmp_path / "run\x1b]0;pwned\x07.csv"
    shutil.copy(TABLE3, path)
    shutil.copy(TABLE3.with_suffix(".json"), path.with_suffix(".json"))
    code, out, err = _run([str(path), "--no-figures", "-q", "--format", fmt], capsys)
    assert code == 0 and "Traceback" not in err
    assert not any(c in out + err for c in CONTROL)
    assert "run\\x1b]0;pwned\\x07" in (json.loads(out)["runs"][0]["run"] if fmt == "json" else out)


def test_an_escape_in_a_header_cell_is_escaped(tmp_path, capsys):
    path = battery.write(tmp_path, "time,voltage,angle\x1b[2J\n0,0,0\n0.1,1,1\n", META, "bad")
    line = _one_error_line(*_run([str(path), "--no-figures"], capsys))
    assert "unknown column" in line and "\\x1b[2J" in line


def test_an_escape_in_a_metadata_key_is_escaped(tmp_path, capsys):
    meta = {"gai\x1b[5mn": 1, "period": 0.1, "reference": 60}
    path = battery.write(tmp_path, battery.GOOD, meta, "bad")
    line = _one_error_line(*_run([str(path), "--no-figures"], capsys))
    assert "missing metadata: gain" in line and "\\x1b[5m" in line


def test_an_escape_in_an_argument_is_escaped(capsys):
    line = _one_error_line(*_run(["--units", "ti\x1bme=s"], capsys))
    assert "argument --units" in line
    line = _one_error_line(*_run(["--bogus\x1b]0;x\x07"], capsys))
    assert "unrecognized arguments" in line and "\\x1b]0;x\\x07" in line


# --- no message is longer than MAX_MESSAGE characters -------------------------------------------

LONG_CASES = {  # (csv text, metadata, what the message says)
    "10 MB header cell": (
        "time,voltage," + "a" * 10_000_000 + "\n0,0,0\n0.1,1,1\n",
        META,
        "more characters",
    ),
    "100000 header cells": (
        ",".join(["time", "voltage"] + ["x"] * 100_000) + "\n0,0\n",
        META,
        "99994 more cells",
    ),
    "1 MB number": (
        battery.GOOD + "0.3," + "1" * 1_000_000 + "x,1,60\n",
        META,
        "more characters",
    ),
    "900 kB metadata string": (battery.GOOD, {**META, "gain": "x" * 900_000}, "more characters"),
    "900 kB unit": (
        battery.GOOD,
        {**META, "units": {"angle": "u" * 900_000}},
        "more characters",
    ),
    "900 kB key": (
        battery.GOOD,
        {"gain" + "n" * 900_000: 1, "period": 0.1, "reference": 60},
        "missing metadata: gain",
    ),
    "900 kB column in units": (
        battery.GOOD,
        {**META, "units": {"c" * 900_000: "s"}},
        "more characters",
    ),
}


@pytest.mark.parametrize("case", LONG_CASES)
def test_a_huge_value_gives_a_short_message(tmp_path, capsys, case):
    text, meta, fragment = LONG_CASES[case]
    path = battery.write(tmp_path, text, meta, "long")
    with pytest.raises(RunFormatError) as info:
        load_run(path)
    assert len(str(info.value)) < 2000 and str(path.parent) in str(info.value)
    assert fragment in str(info.value)
    line = _one_error_line(*_run([str(path), "--no-figures", "-q"], capsys))
    assert str(path.parent) in line


def test_a_huge_value_in_japanese(tmp_path, capsys, strict):
    path = battery.write(tmp_path, LONG_CASES["10 MB header cell"][0], META, "long")
    line = _one_error_line(*_run([str(path), "--no-figures", "-q", "--lang", "ja"], capsys), "ja")
    assert "不明な列 'aaaa" in line and "…'（ほか 9999940 文字）" in line
    assert "more characters" not in line
    path = battery.write(tmp_path, LONG_CASES["100000 header cells"][0], META, "wide")
    line = _one_error_line(*_run([str(path), "--no-figures", "-q", "--lang", "ja"], capsys), "ja")
    assert "…（ほか 99994 列）" in line and "more cells" not in line


def test_a_huge_argument_gives_a_short_message(capsys):
    line = _one_error_line(*_run(["--units", "t" * 1_000_000], capsys))
    assert "more characters" in line


def test_clip_says_how_much_was_left_out():
    assert clip("abc" * 1000, 10) == "abcabcabca… 2990 more characters"
    assert clip("short") == "short"
    assert math.isfinite(MAX_MESSAGE)


EVERY_CONTROL = "".join(chr(c) for c in [*range(1, 32), 127, *range(0x80, 0xA0)] if chr(c) != "/")


@pytest.mark.parametrize("fmt", ["text", "csv", "json"])
def test_every_control_character_in_a_name_is_escaped(tmp_path, capsys, fmt):
    path = tmp_path / f"r{EVERY_CONTROL}\u2028\u200b.csv"
    shutil.copy(TABLE3, path)
    shutil.copy(TABLE3.with_suffix(".json"), path.with_suffix(".json"))
    code, out, err = _run([str(path), "--no-figures", "-q", "--format", fmt], capsys)
    assert code == 0 and "Traceback" not in err
    unsafe = set(EVERY_CONTROL + "\u2028\u200b") - {"\n"}
    assert not unsafe & set(out + err)
    if fmt == "csv":
        assert out.count("\n") == 2  # a header and one row: no line break from the name
