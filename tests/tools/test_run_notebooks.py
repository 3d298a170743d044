"""tools.run_notebooks: a failing notebook names itself and its cell, and writes nothing."""

import nbformat
import pytest
from conftest import make_notebook as make

from tools import run_notebooks as runner

pytestmark = pytest.mark.slow  # kernels and typst: left out of `make check`


def test_good_notebook_is_executed_into_out(tmp_path, capsys):
    src = make(tmp_path / "01_ok.ipynb", "print(6 * 7)")
    before = src.read_bytes()
    assert runner.main([str(src), "--out", str(tmp_path / "out")]) == 0
    assert src.read_bytes() == before  # source untouched
    out = nbformat.read(tmp_path / "out" / "01_ok.ipynb", as_version=4)
    assert out.cells[1].outputs[0]["text"] == "42\n"
    assert "execution" not in out.cells[1].metadata
    assert "executing 01_ok.ipynb" in capsys.readouterr().out


def test_failing_notebook_names_cell_and_writes_nothing(tmp_path, capsys):
    src = make(tmp_path / "02_bad.ipynb", "x = 1", "1 / 0")
    code = runner.main([str(src), "--out", str(tmp_path / "out")])
    assert code == 1
    err = capsys.readouterr().err
    assert "02_bad.ipynb: cell 3" in err and "ZeroDivisionError" in err
    assert not (tmp_path / "out" / "02_bad.ipynb").exists()


def test_missing_notebook(tmp_path, capsys):
    assert runner.main([str(tmp_path / "nope.ipynb")]) == 2
    assert "no such notebook" in capsys.readouterr().err
