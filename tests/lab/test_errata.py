"""derivations/lab/errata.py: the errata list, its quotations, and the checks behind it.

The references share no code with the module: the impulse response by the
power-series recursion of conftest, the rise times read off the report's own
tables by hand, the settling optimum by a plain loop.
"""

import json
import re
from pathlib import Path

import pytest
import sympy as sp
from conftest import series_coefficients

from derivations.lab.errata import (
    ERRATA,
    fastest_settling,
    impulse_response_rows,
    in_powers_of,
    matching_definitions,
    normalise,
    occurrences,
    rise_time_definitions,
)
from derivations.lab.report_equations import EQUATIONS, symbols
from derivations.lab.runs import bundled_runs, report_text

NOTEBOOK = Path(__file__).resolve().parents[2] / "notebooks" / "05_errata.ipynb"
S = symbols()


def test_ids_are_consecutive_and_fields_filled():
    assert [e.id for e in ERRATA] == [f"E{i}" for i in range(1, len(ERRATA) + 1)]
    kinds = {"wrong result", "wrong claim", "omission", "notation", "typo"}
    for e in ERRATA:
        assert e.where and e.quote and e.correct and e.proof and e.weight in kinds


@pytest.mark.parametrize("erratum", ERRATA, ids=lambda e: e.id)
def test_every_quotation_is_in_the_report(erratum):
    assert normalise(erratum.quote) in normalise(report_text())


def test_every_quotation_and_proof_is_in_the_notebook():
    cells = json.loads(NOTEBOOK.read_text(encoding="utf-8"))["cells"]
    code = normalise("".join("".join(c["source"]) for c in cells if c["cell_type"] == "code"))
    prose = normalise("".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown"))
    for e in ERRATA:
        assert normalise(e.quote) in prose, e.id
        assert f"##{e.id}—" in prose, e.id  # a section per erratum
        equations = re.findall(r"\((5\.\d+)\)", e.proof)
        tables = re.findall(r"Table 5\.\d+", e.proof)
        assert equations or tables, e.id
        for number in equations:
            assert f"\\tag{{{number}}}" in prose, (e.id, number)
        for name in tables:
            assert normalise(f"**{name}**") in code, (e.id, name)  # a captioned table


def test_occurrences_ignores_white_space_and_dollars():
    text = "時刻  $kT$  の制御偏差"
    assert occurrences("時刻 kT の制御偏差", text) == 1
    assert occurrences("$kT$の", text) == 1
    assert occurrences("サンプリング", text) == 0
    with pytest.raises(ValueError):
        occurrences(" $ ", text)


def test_typo_counts_by_plain_search():
    # an independent count on the raw text, where these words contain no spaces
    raw = report_text()
    for word in ("サンプルング周期", "定常ゲイン", "制御偏差時刻", "飽和"):
        assert occurrences(word) == raw.count(word)


def test_impulse_response_against_power_series():
    g, T, r, z = S["g"], S["T"], S["r"], S["z"]
    x = sp.Rational(1, 10)
    reference = series_coefficients((r * EQUATIONS["4"]).subs({g: x, T: 1, r: 2}), z, 10)
    rows = impulse_response_rows(x, 10, r=2)
    assert [kk for kk, _, _ in rows] == list(range(10))
    assert all(abs(rh - float(v)) < 1e-12 for (_, rh, _), v in zip(rows, reference))


def test_report_eq13_is_not_the_impulse_response_and_grows():
    rows = impulse_response_rows(0.1, 12)
    assert all(abs(c - rh) > 0.3 for _, rh, c in rows)
    claimed = [c for _, _, c in rows]
    assert all(b > a for a, b in zip(claimed, claimed[1:]))  # grows without bound


def test_impulse_response_rows_rejects_no_samples():
    with pytest.raises(ValueError):
        impulse_response_rows(0.1, 0)


# rise times read by hand off tables 2-7 of the report (first sample >= 6 deg,
# >= 54 deg, first nonzero voltage)
BY_HAND = {
    2: {"10_90": 1.4, "0_90": 1.5, "t90_from_input": 1.4},
    3: {"10_90": 1.0, "0_90": 1.2, "t90_from_input": 1.1},
    4: {"10_90": 0.5, "0_90": 1.5, "t90_from_input": 1.0},
    5: {"10_90": 0.6, "0_90": 0.7, "t90_from_input": 0.6},
    6: {"10_90": 0.2, "0_90": 0.4, "t90_from_input": 0.3},
    7: {"10_90": 0.0, "0_90": 1.0, "t90_from_input": 0.5},
}


def test_rise_time_definitions_against_hand_reading():
    for run in bundled_runs():
        got = rise_time_definitions(run)
        for name, value in BY_HAND[run.table].items():
            assert got[name] == pytest.approx(value, abs=1e-9), (run.table, name)


def test_interpolated_rise_time_table3_by_hand():
    run = next(r for r in bundled_runs() if r.table == 3)
    # 10 % = 6 deg between 0.1 s (0) and 0.2 s (9.84); 90 % = 54 deg between 1.1 s (53.75) and 1.2 s (55.01)
    t10 = 0.1 + 6 / 9.84 * 0.1
    t90 = 1.1 + (54 - 53.75) / (55.01 - 53.75) * 0.1
    assert rise_time_definitions(run)["10_90_interpolated"] == pytest.approx(t90 - t10, abs=1e-9)


def test_only_time_from_input_matches_the_report():
    assert matching_definitions(bundled_runs()) == ["t90_from_input"]


def test_fastest_settling_by_plain_loop():
    def settling(x, n=600):
        y = [0.0, 0.0]
        while len(y) <= n:
            y.append(y[-1] - x * y[-2] + x)
        last_out = max(i for i, v in enumerate(y) if abs(v - 1) > 0.05)
        return last_out + 1

    grid = [i / 100 for i in range(1, 100)]
    values = [settling(x) for x in grid]
    best = min(values)
    at = [x for x, v in zip(grid, values) if v == best]
    assert fastest_settling() == (min(at), max(at), float(best))


def test_in_powers_of_keeps_the_terms():
    z, g, T = S["z"], S["g"], S["T"]
    e = in_powers_of(z**2 - z + g * T, z)
    assert sp.simplify(e - (z**2 - z + g * T)) == 0
    assert sp.latex(e, order="none").startswith("z^{2}")
