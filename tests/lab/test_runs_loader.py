"""The run loader: a user's own files, unit conversion, and every malformed case."""

import json
import math

import pytest

from derivations.lab.runs import RunFormatError, load_run

META = {
    "gain": 1.0,
    "period": 0.1,
    "reference": 60,
    "log_interval": 0.1,
    "units": {"time": "s", "voltage": "V", "angle": "deg", "target": "deg"},
}
GOOD = "time,voltage,angle,target\n0,0,0,60\n0.1,1.67,0,60\n0.2,1.67,9.84,60\n"


def write(tmp_path, csv_text, meta=META, name="run"):
    path = tmp_path / f"{name}.csv"
    path.write_text(csv_text, encoding="utf-8")
    if meta is not None:
        text = meta if isinstance(meta, str) else json.dumps(meta)
        path.with_suffix(".json").write_text(text, encoding="utf-8")
    return path


def error(tmp_path, csv_text, meta=META, **kw):
    path = write(tmp_path, csv_text, meta)
    with pytest.raises(RunFormatError) as info:
        load_run(path, **kw)
    return str(info.value)


def test_user_run_loads(tmp_path):
    run = load_run(write(tmp_path, GOOD))
    assert run.name == "run" and run.gain == 1.0 and run.table is None
    assert run.angle.tolist() == [0.0, 0.0, 9.84]


def test_repeated_header_blank_lines_and_comments_are_skipped(tmp_path):
    text = "# logged by group 3\ntime,voltage,angle,target\ntime,voltage,angle,target\n\n0,0,0,60\n0.1,1.67,0,60\n"
    assert len(load_run(write(tmp_path, text)).time) == 2


def test_target_column_is_optional(tmp_path):
    run = load_run(write(tmp_path, "time,voltage,angle\n0,0,0\n0.1,1.67,0\n"))
    assert run.target.tolist() == [60.0, 60.0]


def test_units_are_converted(tmp_path):
    meta = {**META, "units": {"time": "ms", "voltage": "mV", "angle": "rad"}}
    run = load_run(write(tmp_path, "time,voltage,angle\n0,0,0\n100,1670,0.5\n", meta))
    assert run.time.tolist() == [0.0, 0.1]
    assert run.voltage.tolist() == [0.0, 1.67]
    assert math.isclose(run.angle[1], 0.5 * 180 / math.pi)


def test_metadata_argument_replaces_a_missing_sidecar(tmp_path):
    path = write(tmp_path, GOOD, meta=None)
    run = load_run(path, {"gain": 2.0, "period": 0.1, "reference": 60, "log_interval": 0.1})
    assert run.gain == 2.0


def test_missing_column(tmp_path):
    msg = error(tmp_path, "time,voltage,target\n0,0,60\n0.1,1,60\n")
    assert "run.csv:1:" in msg and "missing column angle" in msg


def test_unknown_column(tmp_path):
    assert "unknown column speed" in error(
        tmp_path, "time,voltage,angle,speed\n0,0,0,1\n0.1,1,1,1\n"
    )


def test_non_numeric_value(tmp_path):
    msg = error(tmp_path, GOOD + "0.3,abc,12,60\n")
    assert "run.csv:5:" in msg and "voltage 'abc' is not a number" in msg


def test_nan_is_rejected(tmp_path):
    assert "run.csv:5: angle 'nan' is not a finite number" in error(
        tmp_path, GOOD + "0.3,1,nan,60\n"
    )


def test_wrong_number_of_fields(tmp_path):
    assert "run.csv:5: 3 values, expected 4" in error(tmp_path, GOOD + "0.3,1,12\n")


def test_duplicated_time(tmp_path):
    msg = error(tmp_path, GOOD + "0.2,1,12,60\n")
    assert "run.csv:5:" in msg and "repeats line 4" in msg


def test_time_going_back(tmp_path):
    msg = error(tmp_path, GOOD + "0.1,1,12,60\n")
    assert "run.csv:5:" in msg and "goes back" in msg


def test_time_off_the_logging_grid(tmp_path):
    msg = error(tmp_path, GOOD + "0.35,1,12,60\n")
    assert "run.csv:5:" in msg and "log_interval is 0.1 s" in msg


def test_missing_sidecar(tmp_path):
    msg = error(tmp_path, GOOD, meta=None)
    assert "missing metadata" in msg and "run.json" in msg


def test_missing_metadata_key(tmp_path):
    meta = {k: v for k, v in META.items() if k != "period"}
    msg = error(tmp_path, GOOD, meta)
    assert "run.json" in msg and "missing metadata: period" in msg


def test_invalid_json_names_line(tmp_path):
    msg = error(tmp_path, GOOD, meta='{\n  "gain": 1.0,\n  "period": ,\n}')
    assert "run.json:3: not valid JSON" in msg


def test_unknown_units(tmp_path):
    meta = {**META, "units": {**META["units"], "angle": "gradian"}}
    msg = error(tmp_path, GOOD, meta)
    assert "unknown unit 'gradian' for angle" in msg and "deg, rad" in msg


def test_non_numeric_metadata(tmp_path):
    assert "metadata 'gain' must be a finite number" in error(
        tmp_path, GOOD, {**META, "gain": "one"}
    )


@pytest.mark.parametrize("key", ["period", "log_interval"])
def test_non_positive_period(tmp_path, key):
    assert f"metadata '{key}' must be positive" in error(tmp_path, GOOD, {**META, key: 0})


def test_log_interval_not_a_multiple_of_period(tmp_path):
    msg = error(tmp_path, GOOD, {**META, "period": 0.03})
    assert "not a whole multiple of the period" in msg


def test_empty_file(tmp_path):
    assert "empty run file" in error(tmp_path, "\n")


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such run file"):
        load_run(tmp_path / "nope.csv")


def test_decimal_comma_gets_a_hint(tmp_path):
    assert "a decimal comma? write 1.67" in error(tmp_path, GOOD + "0.3,1,67,12,60\n")
    assert "voltage '1,67' is not a number (a decimal comma? write 1.67)" in error(
        tmp_path, GOOD + '0.3,"1,67",12,60\n'
    )


def test_milliseconds_without_units_get_a_hint(tmp_path):
    msg = error(tmp_path, "time,voltage,angle\n0,0,0\n100,1.67,0\n")
    assert "time step 100 s" in msg and '"units": {"time": "ms"}' in msg


def test_units_in_the_header_get_a_hint(tmp_path):
    msg = error(tmp_path, "time [s],voltage [V],angle [deg]\n0,0,0\n0.1,1,1\n")
    assert "units go in the JSON sidecar" in msg


def test_log_interval_and_units_default(tmp_path):
    meta = {"gain": 1.0, "period": 0.1, "reference": 60}
    run = load_run(write(tmp_path, GOOD, meta))
    assert run.log_interval == 0.1 and run.samples_per_log == 1


def test_missing_keys_name_the_command_line_flags(tmp_path):
    msg = error(tmp_path, GOOD, meta=None, metadata={"gain": 1.0})
    assert "missing metadata: period, reference" in msg and "--period, --reference" in msg
