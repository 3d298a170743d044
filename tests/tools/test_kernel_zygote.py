"""Forked kernels: the same start as a fresh kernel, and nothing left running afterwards."""

import os
import time
from pathlib import Path

import pytest
from conftest import make_notebook

from tools import run_notebooks
from tools.handouts import build as build_handouts

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.slow

PROBE = """\
import os, sys, matplotlib, json
print(json.dumps({"cwd": os.getcwd(), "path": sys.path, "backend": matplotlib.get_backend(),
                  "probe": os.environ.get("SERVO_Z_PROBE"), "main": type(sys.modules["__main__"]).__name__}))
"""


def _notebook(path, *sources):
    return make_notebook(path, *sources)  # a title cell, then one code cell per source


class _Args:
    stored = False
    no_zygote = False


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def test_forked_kernel_starts_like_a_fresh_one(tmp_path, monkeypatch):
    monkeypatch.setenv("SERVO_Z_PROBE", "yes")
    folder = tmp_path / "deep folder"
    folder.mkdir()
    path = _notebook(folder / "01_probe.ipynb", PROBE)
    fresh = run_notebooks.execute(path, 60)
    with build_handouts._kernels(_Args()) as kernel:
        assert kernel is not None
        forked = run_notebooks.execute(path, 60, kernel=kernel)
    assert forked.cells[1].outputs[0].text == fresh.cells[1].outputs[0].text
    assert '"probe": "yes"' in forked.cells[1].outputs[0].text
    assert str(folder) in forked.cells[1].outputs[0].text


def test_timeouts_and_dead_kernels_leave_nothing_running(tmp_path):
    pid_file = tmp_path / "pid"
    slow = _notebook(
        tmp_path / "01_slow.ipynb",
        f"import os, time\nopen({str(pid_file)!r}, 'w').write(str(os.getpid()))\ntime.sleep(60)",
    )
    dies = _notebook(tmp_path / "02_dies.ipynb", "import os\nos._exit(3)")
    with build_handouts._kernels(_Args()) as kernel:
        with pytest.raises(run_notebooks.NotebookError, match="timed out after 2 s in cell 2"):
            run_notebooks.execute(slow, 2, kernel=kernel)
        pid = int(pid_file.read_text())
        deadline = time.monotonic() + 10
        while _alive(pid) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not _alive(pid)
        with pytest.raises(run_notebooks.NotebookError, match="kernel died"):
            run_notebooks.execute(dies, 30, kernel=kernel)


def test_zygote_ends_with_the_build(tmp_path):
    with build_handouts._kernels(_Args()) as kernel:
        sock = Path(kernel[1]) / "zygote.sock"
        deadline = time.monotonic() + 30
        while not sock.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert sock.exists()
    assert not sock.exists()


def test_no_zygote_and_stored_use_jupyters_kernel():
    args = _Args()
    args.no_zygote = True
    with build_handouts._kernels(args) as kernel:
        assert kernel is None
