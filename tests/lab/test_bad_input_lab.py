"""Bad input for the lab (issue 12): a clear message, never a traceback, a hang or a wrong number.

The loader (:func:`load_run`) raises :class:`RunFormatError` naming the file
and line or the metadata field; ``servo-z-analyse`` exits 2 with one line
``error: ...`` on stderr and leaves no file behind; the identification
warns, or refuses, when a number fails its quality check.
"""

import json
import math
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.lab.analyse import main
from derivations.lab.identification import IdentificationError, QualityWarning, identify
from derivations.lab.runs import RunFormatError, bundled_runs, data_directory, load_run
from derivations.lab.servo_model import ServoModel, simulate

META = {"gain": 1.0, "period": 0.1, "reference": 60, "log_interval": 0.1}
GOOD = "time,voltage,angle,target\n0,0,0,60\n0.1,1.67,0,60\n0.2,1.67,9.84,60\n"
TABLE3 = data_directory() / "table3_g1.0_T0.1.csv"


def write(folder, text, meta=META, name="run", encoding="utf-8"):
    path = Path(folder) / f"{name}.csv"
    path.write_bytes(text if isinstance(text, bytes) else text.encode(encoding))
    if meta is not None:
        body = meta if isinstance(meta, str) else json.dumps(meta)
        path.with_suffix(".json").write_text(body, encoding="utf-8")
    return path


def table3_rows():
    """(time, voltage, angle) of the bundled table-3 run, as text."""
    lines = TABLE3.read_text(encoding="utf-8").splitlines()[1:]
    return [line.split(",")[:3] for line in lines]


# --- the loader: (csv text, metadata, keyword arguments, fragments of the message) -------------

BIG = "1" + "0" * 400
LOADER_CASES = {
    "missing column": (
        "time,voltage,target\n0,0,60\n0.1,1,60\n",
        META,
        {},
        ["run.csv:1:", "missing column angle"],
    ),
    "unknown column": (
        "time,voltage,angle,speed\n0,0,0,1\n0.1,1,1,1\n",
        META,
        {},
        ["run.csv:1:", "unknown column speed"],
    ),
    "two angle columns": (
        "time,voltage,angle,角度\n0,0,0,1\n0.1,1,1,1\n",
        META,
        {},
        ["run.csv:1:", "two columns are angle"],
    ),
    "unknown header unit": (
        "time[h],voltage,angle\n0,0,0\n1,1,1\n",
        {k: v for k, v in META.items()},
        {},
        ["run.csv:1:", "unknown unit 'h' for time"],
    ),
    "volts unit on time": (
        "time[V],voltage,angle\n0,0,0\n1,1,1\n",
        META,
        {},
        ["run.csv:1:", "unknown unit 'V' for time"],
    ),
    "header and sidecar units": (
        "time[ms],voltage,angle\n0,0,0\n100,1,1\n",
        {**META, "units": {"time": "ms"}},
        {},
        ["run.csv:1:", "not both"],
    ),
    "not a number": (
        GOOD + "0.3,abc,12,60\n",
        META,
        {},
        ["run.csv:5:", "voltage 'abc' is not a number"],
    ),
    "nan": (
        GOOD + "0.3,1,nan,60\n",
        META,
        {},
        ["run.csv:5:", "angle 'nan' is not a finite number"],
    ),
    "inf": (GOOD + "0.3,inf,1,60\n", META, {}, ["run.csv:5:", "not a finite number"]),
    "overflowing number": (
        GOOD + "0.3,1e999,1,60\n",
        META,
        {},
        ["run.csv:5:", "not a finite number"],
    ),
    "underscore number": (
        GOOD + "0.3,1_0,1,60\n",
        META,
        {},
        ["run.csv:5:", "'1_0' is not a number"],
    ),
    "too few values": (GOOD + "0.3,1,12\n", META, {}, ["run.csv:5:", "3 values, expected 4"]),
    "too many values": (GOOD + "0.3,1,67,12,60\n", META, {}, ["run.csv:5:", "a decimal comma?"]),
    "decimal comma": (GOOD + '0.3,"1,67",12,60\n', META, {}, ["run.csv:5:", "write 1.67"]),
    "repeated time": (GOOD + "0.2,1,12,60\n", META, {}, ["run.csv:5:", "repeats line 4"]),
    "time goes back": (GOOD + "0.1,1,12,60\n", META, {}, ["run.csv:5:", "goes back"]),
    "off the grid": (GOOD + "0.35,1,12,60\n", META, {}, ["run.csv:5:", "log_interval is 0.1 s"]),
    "ms without units": (
        "time,voltage,angle\n0,0,0\n100,1.67,0\n",
        META,
        {},
        ["run.csv:3:", '"units": {"time": "ms"}', "--units time=ms"],
    ),
    "s with ms units": (
        "time,voltage,angle\n0,0,0\n0.1,1.67,0\n",
        {**META, "units": {"time": "ms"}},
        {},
        ["run.csv:3:", "time in s"],
    ),
    "no log interval": (
        "time,voltage,angle\n0,0,0\n0.1,1.67,0\n",
        {"gain": 1, "period": 0.02, "reference": 60},
        {},
        ["run.csv:3:", "--log-interval 0.1", '"log_interval": 0.1'],
    ),
    "empty file": ("\n", META, {}, ["run.csv:1:", "empty run file"]),
    "only comments": ("# nothing\n# here\n", META, {}, ["run.csv:1:", "empty run file"]),
    "header only": ("time,voltage,angle\n", META, {}, ["run.csv:1:", "fewer than two rows"]),
    "one row": ("time,voltage,angle\n0,0,0\n", META, {}, ["run.csv:1:", "fewer than two rows"]),
    "starts at the reference": (
        "time,voltage,angle\n0,0,60\n0.1,0,60\n",
        META,
        {},
        ["run.csv:2:", "starts at the reference"],
    ),
    "target disagrees": (
        "time,voltage,angle,target\n0,0,0,60\n0.1,1.67,0,30\n",
        META,
        {},
        ["run.csv:3:", "target 30 deg disagrees", "reference 60"],
    ),
    "target in radians": (
        "time,voltage,angle,target\n0,0,0,1.0472\n0.1,1.67,0,1.0472\n",
        META,
        {},
        ["run.csv:2:", "target looks like radians"],
    ),
    "binary": (b"\x00\x01\x02time,voltage\n", META, {}, ["run.csv:1:", "binary file"]),
    "neither utf8 nor cp932": (
        b"time,voltage,angle\n\x80\xff\xfe\x81\n",
        META,
        {},
        ["run.csv", "neither UTF-8", "line 2, column 1", "cp932"],
    ),
    "broken BOM utf-8": (
        b"\xef\xbb\xbftime\xff\xfe,voltage\n",
        META,
        {},
        ["run.csv", "utf-8-sig byte-order mark", "0xff"],
    ),
    "missing sidecar": (GOOD, None, {}, ["run.csv", "missing metadata", "run.json", "--gain"]),
    "missing key": (
        GOOD,
        {"gain": 1.0, "reference": 60},
        {},
        ["run.json", "missing metadata: period", "--period"],
    ),
    "typo in key": (
        GOOD,
        {"gian": 1.0, "period": 0.1, "reference": 60},
        {},
        ["run.json", "missing metadata: gain", "'gian' for 'gain'"],
    ),
    "invalid json": (
        GOOD,
        '{\n  "gain": 1.0,\n  "period": ,\n}',
        {},
        ["run.json:3:", "not valid JSON"],
    ),
    "json list": (GOOD, "[1, 2]", {}, ["run.json:1:", "must be a JSON object", "list"]),
    "json deep": (GOOD, "[" * 100000 + "]" * 100000, {}, ["run.json", "not valid JSON"]),
    "json huge int": (
        GOOD,
        '{"gain": ' + "9" * 5000 + ', "period": 0.1, "reference": 60}',
        {},
        ["run.json", "not valid JSON"],
    ),
    "gain zero": (GOOD, {**META, "gain": 0}, {}, ["run.json", "'gain' must be positive", "g = 0"]),
    "gain negative": (
        GOOD,
        {**META, "gain": -1.5},
        {},
        ["run.json", "'gain' must be positive", "positive feedback"],
    ),
    "gain 400 digits": (
        GOOD,
        '{"gain": ' + BIG + ', "period": 0.1, "reference": 60}',
        {},
        ["run.json", "'gain' must be a finite number", "401-digit"],
    ),
    "gain huge float": (
        GOOD,
        {**META, "gain": 1e300},
        {},
        ["run.json", "'gain'", "plausible range"],
    ),
    "gain string": (
        GOOD,
        {**META, "gain": "one"},
        {},
        ["run.json", "'gain' must be a finite number", "'one'"],
    ),
    "gain quoted number": (
        GOOD,
        {**META, "gain": "1.5"},
        {},
        ["run.json", "'gain'", "without quotes"],
    ),
    "gain bool": (
        GOOD,
        {**META, "gain": True},
        {},
        ["run.json", "'gain' must be a finite number", "boolean"],
    ),
    "gain null": (GOOD, {**META, "gain": None}, {}, ["run.json", "'gain'", "null"]),
    "gain list": (GOOD, {**META, "gain": [1]}, {}, ["run.json", "'gain'", "list"]),
    "gain NaN": (
        GOOD,
        '{"gain": NaN, "period": 0.1, "reference": 60}',
        {},
        ["run.json", "'gain' must be a finite number", "nan"],
    ),
    "reference zero": (
        GOOD,
        {**META, "reference": 0},
        {},
        ["run.json", "'reference' must not be 0"],
    ),
    "reference huge": (
        GOOD,
        {**META, "reference": 1e9},
        {},
        ["run.json", "'reference'", "plausible range"],
    ),
    "period zero": (GOOD, {**META, "period": 0}, {}, ["run.json", "'period' must be positive"]),
    "period negative": (
        GOOD,
        {**META, "period": -0.1},
        {},
        ["run.json", "'period' must be positive"],
    ),
    "period tiny": (
        GOOD,
        {**META, "period": 1e-9},
        {},
        ["run.json", "'period'", "plausible range"],
    ),
    "log interval zero": (
        GOOD,
        {**META, "log_interval": 0},
        {},
        ["run.json", "'log_interval' must be positive"],
    ),
    "log interval not a multiple": (
        GOOD,
        {**META, "period": 0.03},
        {},
        ["run.json", "not a whole multiple of the period"],
    ),
    "too many samples per log": (
        GOOD,
        {**META, "period": 0.00001},
        {},
        ["run.json", "10000 periods", "at most 1000"],
    ),
    "units a list": (
        GOOD,
        {**META, "units": ["s", "V"]},
        {},
        ["run.json", "'units' must map column names", "list"],
    ),
    "units a string": (
        GOOD,
        {**META, "units": "deg"},
        {},
        ["run.json", "'units' must map", "string"],
    ),
    "unit unknown": (
        GOOD,
        {**META, "units": {"angle": "gradian"}},
        {},
        ["run.json", "unknown unit 'gradian' for angle", "deg, rad"],
    ),
    "unit not a string": (
        GOOD,
        {**META, "units": {"angle": 3}},
        {},
        ["run.json", "unknown unit 3 for angle"],
    ),
    "unit for unknown column": (
        GOOD,
        {**META, "units": {"speed": "s"}},
        {},
        ["run.json", "unknown column 'speed'"],
    ),
    "table not an int": (
        GOOD,
        {**META, "table": "three"},
        {},
        ["run.json", "'table' must be a table number"],
    ),
    "description not a string": (
        GOOD,
        {**META, "description": 3},
        {},
        ["run.json", "'description' must be a string"],
    ),
    "given gain zero": (
        GOOD,
        None,
        {"metadata": {"gain": 0, "period": 0.1, "reference": 60}},
        ["run.csv", "metadata['gain'] must be positive"],
    ),
    "given names the flag": (
        GOOD,
        None,
        {
            "metadata": {"gain": 1, "period": 0.1, "reference": 60, "units": {"time": "h"}},
            "names": {"units": "--units"},
        },
        ["run.csv", "--units", "unknown unit 'h'"],
    ),
}


@pytest.mark.parametrize("case", LOADER_CASES, ids=list(LOADER_CASES))
def test_loader_names_the_place(tmp_path, case):
    text, meta, kw, fragments = LOADER_CASES[case]
    path = write(tmp_path, text, meta)
    with pytest.raises(RunFormatError) as info:
        load_run(path, **kw)
    msg = str(info.value)
    for fragment in fragments:
        assert fragment in msg, (fragment, msg)
    assert "\n" not in msg


API_CASES = {
    "load_run(None)": (lambda p: load_run(None), TypeError, "path must be a file path"),
    "load_run(3)": (lambda p: load_run(3), TypeError, "got 3"),
    "load_run metadata list": (lambda p: load_run(p, [1]), TypeError, "metadata must be a dict"),
    "load_run folder": (lambda p: load_run(p.parent), RunFormatError, "is a folder"),
    "load_run missing": (
        lambda p: load_run(p.parent / "nope.csv"),
        FileNotFoundError,
        "nope.csv: no such run file",
    ),
    "identify ints": (lambda p: identify([1, 2]), TypeError, "Run objects"),
    "identify string": (lambda p: identify("run.csv"), TypeError, "a list of runs"),
    "identify none": (lambda p: identify(None), TypeError, "a list of runs"),
    "identify empty": (lambda p: identify([]), ValueError, "at least one run"),
    "identify the same run twice": (
        lambda p: identify([load_run(p), load_run(p)]),
        ValueError,
        "given twice",
    ),
    "identify bad prior": (lambda p: identify([load_run(p)], prior=3), TypeError, "prior must be"),
    "simulate gain nan": (
        lambda p: simulate(ServoModel(), math.nan, 0.1, 60, 1),
        ValueError,
        "gain must be a finite number",
    ),
    "simulate reference inf": (
        lambda p: simulate(ServoModel(), 1, 0.1, math.inf, 1),
        ValueError,
        "reference",
    ),
    "simulate period 0": (lambda p: simulate(ServoModel(), 1, 0, 60, 1), ValueError, "period"),
    "simulate huge duration": (
        lambda p: simulate(ServoModel(), 1, 0.1, 60, 1e9),
        ValueError,
        "at most 1e+07",
    ),
    "simulate gain string": (
        lambda p: simulate(ServoModel(), "1", 0.1, 60, 1),
        TypeError,
        "gain must be a real number",
    ),
    "simulate model none": (
        lambda p: simulate(None, 1, 0.1, 60, 1),
        TypeError,
        "model must be a ServoModel",
    ),
    "simulate noise negative": (
        lambda p: simulate(ServoModel(), 1, 0.1, 60, 1, angle_noise=-1),
        ValueError,
        "angle_noise",
    ),
}


@pytest.mark.parametrize("case", API_CASES, ids=list(API_CASES))
def test_api_names_the_argument(tmp_path, case):
    call, kind, fragment = API_CASES[case]
    path = write(tmp_path, GOOD)
    with pytest.raises(kind) as info:
        call(path)
    assert fragment in str(info.value)


# --- what a student's spreadsheet writes: all of these load ----------------------------------


def _table3_text(header, sep=",", scale=1.0):
    rows = [sep.join([f"{float(t) * scale:g}", v, a]) for t, v, a in table3_rows()]
    return header + "\r\n" + "\r\n".join(rows) + "\r\n"


@pytest.mark.parametrize(
    "header, sep, scale, encoding, meta",
    [
        (
            "時間[ms],入力電圧[V],出力角度[deg]",
            ",",
            1000,
            "cp932",
            {"gain": 1, "period": 0.1, "reference": 60},
        ),
        ("time,voltage,angle", ",", 1, "utf-8-sig", META),
        (
            "時間（s）,入力電圧（V）,出力角度（°）",
            ",",
            1,
            "utf-8",
            {"gain": 1, "period": 0.1, "reference": 60},
        ),
        (
            "Time [sec]\tVoltage [V]\tAngle [deg]",
            "\t",
            1,
            "utf-16",
            {"gain": 1, "period": 0.1, "reference": 60},
        ),
        ("time;voltage;angle", ";", 1, "utf-8", META),
        ("TIME,Voltage,Output_Angle", ",", 1, "cp932", META),
    ],
    ids=[
        "cp932 japanese ms",
        "excel bom",
        "full-width brackets",
        "utf-16 tabs",
        "semicolons",
        "case",
    ],
)
def test_spreadsheet_exports_load(tmp_path, header, sep, scale, encoding, meta):
    path = write(tmp_path, _table3_text(header, sep, scale).encode(encoding), meta)
    run = load_run(path)
    reference = load_run(TABLE3)
    assert np.allclose(run.time, reference.time) and np.array_equal(run.angle, reference.angle)


def test_trailing_separators_and_full_width_digits_load(tmp_path):
    run = load_run(write(tmp_path, "time,voltage,angle,\n0,0,0,\n0.1,１.６７,0,\n"))
    assert run.voltage.tolist() == [0.0, 1.67]


def test_units_flag_overrides_the_sidecar(tmp_path):
    path = write(
        tmp_path, "time,voltage,angle\n0,0,0\n100,1670,1\n", {**META, "units": {"time": "s"}}
    )
    run = load_run(path, {"units": {"time": "ms", "voltage": "mV"}})
    assert run.time.tolist() == [0.0, 0.1] and run.voltage.tolist() == [0.0, 1.67]


# --- the command line ----------------------------------------------------------------------


def _setup(tmp_path, kind):
    """Files for one CLI case; returns the argument list (without --out)."""
    if kind == "missing file":
        return [str(tmp_path / "nope.csv")]
    if kind == "folder":
        return [str(tmp_path)]
    good = write(
        tmp_path,
        _table3_text("time,voltage,angle"),
        {"gain": 1, "period": 0.1, "reference": 60},
        "good",
    )
    simple = {
        "bad number": (GOOD + "0.3,x,1,60\n", META),
        "no sidecar": (GOOD, None),
        "gain zero": (GOOD, {**META, "gain": 0}),
        "gain 400 digits": (GOOD, '{"gain": ' + BIG + ', "period": 0.1, "reference": 60}'),
        "sidecar units list": (GOOD, {**META, "units": ["s"]}),
        "reference zero": (GOOD, {**META, "reference": 0}),
        "bom header": ("\ufefftime,voltage\n0,0\n", META),
        "cp932 bad bytes": (b"time,voltage,angle\n\x80\xff\xfe\x81\n", META),
        "japanese unknown column": ("時間,電流,出力角度\n0,0,0\n0.1,1,1\n", META),
        "target disagrees": ("time,voltage,angle,target\n0,0,0,60\n0.1,1.67,0,45\n", META),
    }
    if kind in simple:
        text, meta = simple[kind]
        return [str(write(tmp_path, text, meta, "bad"))]
    if kind == "all zero":
        rows = "".join(f"{t},0,0\n" for t, _, _ in table3_rows())
        return [str(write(tmp_path, "time,voltage,angle\n" + rows, META, "zero"))]
    if kind == "radians as degrees":
        rows = "".join(f"{t},{v},{math.radians(float(a)):.5f}\n" for t, v, a in table3_rows())
        return [str(write(tmp_path, "time,voltage,angle\n" + rows, META, "rad"))]
    if kind == "volts as mV":
        rows = "".join(f"{t},{v},{a}\n" for t, v, a in table3_rows())
        return [
            str(
                write(
                    tmp_path,
                    "time,voltage,angle\n" + rows,
                    {**META, "units": {"voltage": "mV"}},
                    "volts",
                )
            )
        ]
    if kind == "same file twice":
        return [str(good), str(good)]
    if kind == "same file by two paths":
        return [str(good), str(tmp_path / "." / "good.csv")]
    return [str(good)] + {
        "period tiny": ["--period", "0.000001"],
        "period per log": ["--period", "0.00001", "--log-interval", "0.1"],
        "gain zero flag": ["--gain", "0"],
        "gain negative flag": ["--gain", "-1"],
        "gain text flag": ["--gain", "abc"],
        "gain inf flag": ["--gain", "inf"],
        "gain nan flag": ["--gain", "nan"],
        "gain huge flag": ["--gain", "1e400"],
        "reference zero flag": ["--reference", "0"],
        "log interval off": ["--log-interval", "0.3"],
        "units bad": ["--units", "time"],
        "units column": ["--units", "speed=s"],
        "units unit": ["--units", "time=h"],
        "unknown option": ["--gian", "1"],
        # a gain 2.5 times too small: K_c disagrees with the bundled runs' (a warning);
        # --strict makes it the one error line (cheap: no fine-period simulation)
        "strict on a warning": ["--strict", "--gain", "0.4"],
    }[kind]


CLI_CASES = {
    "missing file": ["nope.csv", "no such run file"],
    "folder": ["is a folder"],
    "bad number": ["bad.csv:5:", "voltage 'x' is not a number"],
    "no sidecar": ["bad.csv", "missing metadata", "--gain"],
    "gain zero": ["bad.json", "'gain' must be positive"],
    "gain 400 digits": ["bad.json", "'gain'", "401-digit"],
    "sidecar units list": ["bad.json", "'units'", "list"],
    "reference zero": ["bad.json", "'reference' must not be 0"],
    "bom header": ["bad.csv:1:", "missing column angle", "(header has time, voltage;"],
    "cp932 bad bytes": ["bad.csv", "neither UTF-8", "cp932"],
    "japanese unknown column": ["bad.csv:1:", "unknown column 電流"],
    "target disagrees": ["bad.csv:3:", "target 45 deg disagrees"],
    "all zero": ["zero", "0 V throughout"],
    "radians as degrees": ["rad", "the angles look like radians", "angle=rad"],
    "volts as mV": ["volts", "1000 times too small", "K_m", "edge of the search range"],
    "same file twice": ["good.csv", "given twice"],
    "same file by two paths": ["good.csv", "given twice"],
    "period tiny": ["--period", "plausible range"],
    "period per log": ["10000 periods", "is the period in seconds?"],
    "gain zero flag": ["argument --gain", "must be positive"],
    "gain negative flag": ["argument --gain", "must be positive"],
    "gain text flag": ["argument --gain", "'abc' is not a number"],
    "gain inf flag": ["argument --gain", "not a finite number"],
    "gain nan flag": ["argument --gain", "not a finite number"],
    "gain huge flag": ["argument --gain", "not a finite number"],
    "reference zero flag": ["argument --reference", "must not be 0"],
    "log interval off": ["good.csv:3:", "log_interval is 0.3 s"],
    "units bad": ["argument --units", "column=unit"],
    "units column": ["argument --units", "unknown column 'speed'"],
    "units unit": ["--units", "unknown unit 'h' for time"],
    "unknown option": ["unrecognized arguments: --gian"],
    "strict on a warning": [
        "--strict",
        "quality check",
        "K_c",
        "2.5 times larger than the bundled",
    ],
}
SLOW_CLI: set[str] = set()  # cases too slow for `make check` (none since the strict case is cheap)


@pytest.mark.parametrize(
    "kind",
    [pytest.param(k, marks=pytest.mark.slow) if k in SLOW_CLI else k for k in CLI_CASES],
)
def test_cli_exits_2_with_one_line(tmp_path, capsys, kind):
    out = tmp_path / "figures"
    argv = _setup(tmp_path, kind) + ["--out", str(out)]
    with pytest.raises(SystemExit) if kind in ARGPARSE else _nothing() as exit_info:
        code = main(argv)
    if kind in ARGPARSE:
        code = exit_info.value.code
    captured = capsys.readouterr()
    assert code == 2
    err = captured.err.strip().splitlines()
    errors = [line for line in err if "error:" in line]
    assert len(errors) == 1 and errors[0].startswith("error: "), captured.err
    for fragment in CLI_CASES[kind]:
        assert fragment in errors[0], (fragment, errors[0])
    assert "Traceback" not in captured.err
    assert captured.out == ""  # nothing printed before the failure
    assert not out.exists() or not any(out.iterdir())


ARGPARSE = {k for k in CLI_CASES if "flag" in k or k.startswith(("units ", "unknown option"))}
ARGPARSE.discard("units unit")  # a unit is checked by the loader


class _nothing:
    def __enter__(self):
        return None

    def __exit__(self, *exc):
        return False


@pytest.mark.parametrize(
    "setup",
    ["existing file", "under a file"],
)
def test_cli_bad_out_is_refused_before_any_work(tmp_path, capsys, setup):
    blocker = tmp_path / "taken"
    blocker.write_text("not a folder")
    out = blocker if setup == "existing file" else blocker / "figures"
    code = main([str(TABLE3), "--out", str(out)])
    captured = capsys.readouterr()
    assert code == 2 and captured.out == ""
    assert captured.err.startswith(f"error: --out {out}") and "not a folder" in captured.err
    assert blocker.read_text() == "not a folder"


def test_cli_as_a_process_has_no_traceback(tmp_path):
    bad = write(tmp_path, GOOD, {**META, "gain": 0}, "bad")
    root = Path(__file__).resolve().parents[2]
    proc = subprocess.run(
        [sys.executable, "-m", "derivations.lab.analyse", str(bad), "--no-figures"],
        capture_output=True,
        text=True,
        cwd=root,
        timeout=60,
    )
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert (
        proc.stderr.count("\n") == 1 and "bad.json: metadata 'gain' must be positive" in proc.stderr
    )


def test_same_stem_in_two_folders_gets_two_names(tmp_path, capsys):
    table4 = data_directory() / "table4_g1.0_T0.5.csv"  # two runs: a copy would be refused
    for group, source in (("group1", TABLE3), ("group2", table4)):
        (tmp_path / group).mkdir()
        shutil.copy(source, tmp_path / group / "run.csv")
        shutil.copy(source.with_suffix(".json"), tmp_path / group / "run.json")
    out = tmp_path / "fig"
    assert (
        main(
            [
                str(tmp_path / "group1" / "run.csv"),
                str(tmp_path / "group2" / "run.csv"),
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert sorted(p.name for p in out.iterdir()) == ["group1_run.png", "group2_run.png"]
    assert "group1_run" in capsys.readouterr().out


# --- quality checks -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def prior():
    with warnings.catch_warnings():
        warnings.simplefilter("error", QualityWarning)
        return identify(bundled_runs())


def test_no_quality_warning_on_the_bundled_runs(prior):
    assert prior.warnings == ()
    with warnings.catch_warnings():
        warnings.simplefilter("error", QualityWarning)
        for run in bundled_runs():
            assert identify([run], prior=prior).warnings == (), run.name


def test_radians_read_as_degrees_are_refused(tmp_path, prior):
    rows = "".join(f"{t},{v},{math.radians(float(a)):.5f}\n" for t, v, a in table3_rows())
    run = load_run(write(tmp_path, "time,voltage,angle\n" + rows, META))
    with pytest.raises(IdentificationError, match="the angles look like radians"):
        identify([run], prior=prior)


def test_volts_read_as_millivolts_are_refused(tmp_path, prior):
    rows = "".join(f"{t},{v},{a}\n" for t, v, a in table3_rows())
    run = load_run(
        write(tmp_path, "time,voltage,angle\n" + rows, {**META, "units": {"voltage": "mV"}})
    )
    with pytest.raises(IdentificationError, match="1000 times too small.*edge of the search range"):
        identify([run], prior=prior)


def test_millivolts_read_as_volts_warn(tmp_path, prior):
    rows = "".join(f"{t},{float(v) * 1000:g},{a}\n" for t, v, a in table3_rows())
    run = load_run(write(tmp_path, "time,voltage,angle\n" + rows, META))
    with pytest.raises(IdentificationError, match="look like millivolts"):
        identify([run], prior=prior)


def test_a_wrong_period_warns(tmp_path, prior):
    run = load_run(write(tmp_path, _table3_text("time,voltage,angle"), {**META, "period": 0.05}))
    with pytest.warns(QualityWarning) as record:
        ident = identify([run], prior=prior)
    assert ident.warnings and "the model does not reproduce run run" in str(record[0].message)


def test_radians_with_their_units_are_fine(tmp_path, prior):
    rows = "".join(f"{t},{v},{math.radians(float(a)):.7f}\n" for t, v, a in table3_rows())
    run = load_run(
        write(
            tmp_path,
            "time,voltage,angle[rad]\n" + rows,
            {"gain": 1, "period": 0.1, "reference": 60},
        )
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error", QualityWarning)
        ident = identify([run], prior=prior)
    assert abs(ident.model.motor_rate - 59.2) < 0.5


# --- fuzz: whatever the bytes, the loader raises only its own error ---------------------------

CELLS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**30), 10**30).map(str),
    st.text(max_size=6),
    st.sampled_from(["", " ", "time", "時間", "1,5", "#", '"', "nan", "1e999", "\ufeff"]),
)
HEADERS = st.lists(
    st.sampled_from(
        [
            "time",
            "voltage",
            "angle",
            "target",
            "時間[ms]",
            "入力電圧[V]",
            "出力角度",
            "x",
            "angle[rad]",
            "",
        ]
    ),
    min_size=0,
    max_size=5,
)


def _fuzz_load(folder, data: bytes, meta):
    path = write(folder, data, meta)
    try:
        load_run(path)
    except RunFormatError as exc:
        message = str(exc)
        # one line naming the file, never a Python repr of an internal object
        assert path.stem in message, message  # run.csv or run.json, named
        assert "\n" not in message and "object at 0x" not in message, message


@settings(max_examples=40, deadline=None)
@given(data=st.binary(max_size=300))
def test_fuzz_random_bytes(tmp_path_factory, data):
    _fuzz_load(tmp_path_factory.mktemp("fuzz"), data, META)


@settings(max_examples=40, deadline=None)
@given(
    header=HEADERS,
    rows=st.lists(st.lists(CELLS, max_size=5), max_size=6),
    sep=st.sampled_from([",", "\t", ";"]),
    encoding=st.sampled_from(["utf-8", "utf-8-sig", "cp932", "utf-16", "latin-1"]),
)
def test_fuzz_rows_and_encodings(tmp_path_factory, header, rows, sep, encoding):
    text = "\n".join([sep.join(header)] + [sep.join(r) for r in rows])
    data = text.encode(encoding, errors="replace")
    _fuzz_load(tmp_path_factory.mktemp("fuzz"), data, META)


JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=5),
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner, max_size=3)
    ),
    max_leaves=6,
)


@settings(max_examples=40, deadline=None)
@given(
    meta=st.dictionaries(
        st.sampled_from(
            ["gain", "period", "reference", "log_interval", "units", "table", "description", "x"]
        ),
        JSON_VALUES | st.floats(0.01, 10),
        max_size=7,
    )
)
def test_fuzz_metadata(tmp_path_factory, meta):
    folder = tmp_path_factory.mktemp("fuzz")
    _fuzz_load(folder, GOOD.encode(), json.dumps(meta, allow_nan=True))
