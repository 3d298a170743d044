"""The findings of a fresh adversarial battery (not the project's own), each a regression test.

Security: strings in the state-space matrices; silently wrong: prewarping at or
beyond the Nyquist frequency, an empty system, a metadata key given twice or
misspelt; hangs: Jury's table of z^25 + 1/2, stable_interval of degree 30, a
FIFO as a catalog; low-level exceptions escaping the lab's functions.
"""

import json
import os

import numpy as np
import pytest
import sympy as sp

import derivations as d
from derivations.errors import (
    InvalidArgumentError,
    InvalidTypeError,
    NotExactError,
    RunFormatError,
)

s, z = sp.symbols("s z")
K = sp.Symbol("K", positive=True)
CODE = "__import__('pathlib').Path('PWNED').touch()"


@pytest.mark.parametrize(
    "call",
    [
        lambda: d.zoh_state_space([[CODE]], [[1]], 1),
        lambda: d.zoh_state_space([[0]], [[CODE]], 1),
        lambda: d.matrix_exponential([[CODE]], 1),
        lambda: d.matrix_exponential(np.array([[CODE]], dtype=object), 1),
        lambda: d.zoh_state_space([["a", "b"], ["c", "d"]], [[0], [1]], 1),
    ],
)
def test_strings_in_matrices_are_refused_unevaluated(call, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InvalidTypeError, match="string"):
        call()
    assert not (tmp_path / "PWNED").exists()


def test_pulse_transfer_from_state_space_refuses_a_string_output_matrix(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sampled = d.zoh_state_space([[0]], [[1]], sp.Rational(1, 10))
    with pytest.raises(InvalidTypeError, match="string"):
        d.pulse_transfer_from_state_space(sampled, [[CODE]], [[0]], z)
    assert not (tmp_path / "PWNED").exists()


@pytest.mark.parametrize("A", [[], [[]], [[1, 2], [3]]])
def test_empty_or_ragged_matrices_are_refused(A):
    with pytest.raises(InvalidArgumentError, match="empty|different lengths"):
        d.zoh_state_space(A, [[1]], 1)


@pytest.mark.parametrize("w", [sp.pi, 4, 10])
def test_prewarping_at_or_beyond_nyquist_is_refused(w):
    with pytest.raises(InvalidArgumentError, match="Nyquist"):
        d.c2d(1 / (s + 1), s, z, 1, prewarp_frequency=w)


def test_prewarping_below_nyquist_matches_the_frequency():
    C = d.c2d(1 / (s + 1), s, z, 1, prewarp_frequency=1)
    # at the prewarp frequency the map is exact: C(e^{i w T}) = C(i w)
    value = complex(sp.N(C.subs(z, sp.exp(sp.I))))
    assert value == pytest.approx(complex(1 / (1j + 1)))


def test_jury_of_a_high_degree_is_fast_and_right():
    assert d.is_schur_stable([1] + [0] * 24 + [sp.Rational(1, 2)]) is True
    assert d.is_schur_stable([1.0] + [0.0] * 29 + [0.5]) is True
    assert d.is_schur_stable([1] + [0] * 39 + [2]) is False


def test_stable_interval_refuses_degree_beyond_its_limit():
    with pytest.raises(NotExactError, match="is_schur_stable"):
        d.stable_interval(z**30 + K * z + sp.Rational(1, 3), z, K)


def _run(folder, meta_text):
    csv = folder / "run.csv"
    csv.write_text("time,voltage,angle\n0,1.0,0\n0.1,0.5,30\n0.2,0.1,55\n0.3,0.0,60\n")
    (folder / "run.json").write_text(meta_text)
    return csv


def test_a_metadata_key_given_twice_is_refused(tmp_path):
    csv = _run(tmp_path, '{"gain": 1.0, "gain": 7, "period": 0.1, "reference": 60}')
    with pytest.raises(RunFormatError, match="'gain' is given twice"):
        d.load_run(csv)


def test_a_misspelt_metadata_key_is_refused(tmp_path):
    meta = {"gain": 1.0, "period": 0.1, "reference": 60, "log_intervall": 0.1}
    csv = _run(tmp_path, json.dumps(meta))
    with pytest.raises(RunFormatError, match="typo of 'log_interval'"):
        d.load_run(csv)


def test_an_extra_key_for_people_is_kept(tmp_path):
    meta = {"gain": 1.0, "period": 0.1, "reference": 60, "notes": "room 3"}
    assert d.load_run(_run(tmp_path, json.dumps(meta))).gain == 1.0


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_is_not_a_run_file(tmp_path):
    fifo = tmp_path / "run.csv"
    os.mkfifo(fifo)
    with pytest.raises(RunFormatError, match="not a regular file"):
        d.load_run(fifo, {"gain": 1.0, "period": 0.1, "reference": 60})


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_is_not_a_catalog(tmp_path):
    from derivations.i18n.po_syntax import CatalogSyntaxError, check_po_file

    fifo = tmp_path / "x.po"
    os.mkfifo(fifo)
    with pytest.raises(CatalogSyntaxError, match="not a regular file"):
        check_po_file(fifo)


@pytest.mark.parametrize(
    "call",
    [
        lambda: d.stable_region(z**2 + K * z + 1, z, None),
        lambda: d.load_run("x.csv", {"gain": 1}, names=5),
        lambda: d.simulate_run(d.ServoModel(), None),
        lambda: d.recompute_table8(runs=5),
        lambda: d.recompute_table8(runs=[1, 2]),
    ],
)
def test_wrong_types_get_our_errors(call):
    with pytest.raises((InvalidArgumentError, InvalidTypeError)):
        call()
