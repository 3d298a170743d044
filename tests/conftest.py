"""Shared symbols, the hypothesis profile, notebook fixtures and the shared handout build.

The independent references (power-series recursion, state-space ZOH,
bisection, numpy roots, python-control) are in ``references.py``; conftest
re-exports the two oldest for the tests that import them from here.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import HealthCheck, assume, settings
from hypothesis import strategies as st
from references import max_root_modulus, series_coefficients  # noqa: F401  (re-exported)

settings.register_profile(
    "servo-z",
    deadline=None,
    max_examples=int(os.environ.get("SERVO_Z_EXAMPLES", "30")),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    derandomize=True,
    print_blob=True,
)
settings.load_profile("servo-z")

s, z, w = sp.symbols("s z w")
k = sp.Symbol("k", integer=True, nonnegative=True)
g, T = sp.symbols("g T", positive=True)


def make_notebook(path, *sources, title="# Test notebook"):
    """Write a notebook with a title cell and one code cell per source; return the path."""
    import nbformat
    from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

    nb = new_notebook(cells=[new_markdown_cell(title)] + [new_code_cell(src) for src in sources])
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nbformat.write(nb, path)
    return path


def pytest_collection_modifyitems(config, items):
    """Mark nbval's notebook cells ``slow``: ``make check`` leaves them out."""
    for item in items:
        if str(item.fspath).endswith(".ipynb"):
            item.add_marker(pytest.mark.slow)


# -- nbval's kernels forked from one zygote ------------------------------------------------
#
# A fresh kernel spends 2-3 s of CPU importing SymPy, NumPy, SciPy, matplotlib,
# python-control and ``derivations`` before the first cell; the notebooks'
# kernels are forked instead from one process that has imported them
# (tools/handouts/kernel_zygote.py, the handout build's own mechanism, whose
# kernels start like fresh ones: tests/tools/test_kernel_zygote.py).  Only
# with ``--nbval-current-env`` (pyproject's addopts), where ``fork`` exists,
# and unless SERVO_Z_NO_ZYGOTE is set; nbval still compares every output.

_ZYGOTE: dict = {}


def _start_nbval_zygote(config) -> None:
    import json  # noqa: PLC0415
    import subprocess  # noqa: PLC0415
    import sys  # noqa: PLC0415
    import tempfile  # noqa: PLC0415

    import nbval.kernel  # noqa: PLC0415

    from tools.handouts import kernel_zygote  # noqa: PLC0415

    folder = Path(tempfile.mkdtemp(prefix="servo-z-nbval-"))
    sock = folder / "zygote.sock"
    _ZYGOTE["process"] = subprocess.Popen(
        [sys.executable, str(Path(kernel_zygote.__file__).resolve()), "serve", str(sock)],
        stdin=subprocess.DEVNULL,
    )
    _ZYGOTE["folder"] = folder
    spec_dir = kernel_zygote.kernel_spec_dir(folder, sock) / kernel_zygote.KERNEL_NAME
    spec = json.loads((spec_dir / "kernel.json").read_text(encoding="utf-8"))
    manager = nbval.kernel.NbvalKernelspecManager
    original = manager.get_kernel_spec

    def get_kernel_spec(self, kernel_name):
        if kernel_name == nbval.kernel.CURRENT_ENV_KERNEL_NAME:
            return self.kernel_spec_class(resource_dir=str(spec_dir), **spec)
        return original(self, kernel_name)

    manager.get_kernel_spec = get_kernel_spec
    # the first kernel waits for the zygote's imports: allow for a loaded machine
    option = config.option
    option.nbval_kernel_startup_timeout = max(int(option.nbval_kernel_startup_timeout), 300)


def pytest_collection_finish(session):
    """Start the zygote as soon as notebooks are collected, so it imports while tests run."""
    config = session.config
    if (
        _ZYGOTE
        or not hasattr(os, "fork")
        or os.environ.get("SERVO_Z_NO_ZYGOTE")
        or not getattr(config.option, "nbval_current_env", False)
        or not any(str(item.fspath).endswith(".ipynb") for item in session.items)
    ):
        return
    _start_nbval_zygote(config)


def pytest_unconfigure(config):
    process = _ZYGOTE.pop("process", None)
    if process is not None:
        process.terminate()
        try:
            process.wait(timeout=10)
        except Exception:  # noqa: BLE001  (it ends with its parent anyway)
            process.kill()
        import shutil  # noqa: PLC0415

        shutil.rmtree(_ZYGOTE.pop("folder"), ignore_errors=True)


# -- one handout build per test session ----------------------------------------------------
#
# The build is what ``make handouts`` does (every notebook executed once, both
# languages, every edition, the combined handouts); the rebuild typesets the
# executed notebooks of that build again with ``--stored`` (both languages), so
# that comparing the two shows that typesetting is reproducible and that the
# stored-outputs route gives the same bytes as the executing one.
#
# Under pytest-xdist every worker is its own process: the first that needs a
# build makes it in the session's shared temporary folder while holding a file
# lock, the others wait on the lock and read the result (``fcntl``; where it is
# missing, each worker builds its own copy).

try:
    import fcntl
except ImportError:  # Windows: no lock, so no sharing between workers
    fcntl = None


def _shared_root(tmp_path_factory) -> Path:
    base = tmp_path_factory.getbasetemp()
    # xdist: basetemp is <session>/popen-gwN, one per worker, in one session folder
    if fcntl is not None and os.environ.get("PYTEST_XDIST_WORKER"):
        return base.parent
    return base


@contextlib.contextmanager
def _locked(path: Path):
    with open(path, "a") as handle:
        if fcntl is not None:
            fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            if fcntl is not None:
                fcntl.flock(handle, fcntl.LOCK_UN)


def shared_build(tmp_path_factory, name: str, argv) -> Path:
    """``<root>/<name>`` built once per session by ``tools.handouts`` with ``argv(out)``."""
    root = _shared_root(tmp_path_factory)
    out = root / f"shared-{name}"
    status = root / f"shared-{name}.status"
    with _locked(root / f"shared-{name}.lock"):
        if not status.exists():
            try:
                from tools.handouts import build as build_handouts  # noqa: PLC0415

                code = build_handouts.main([str(a) for a in argv(out)])
            except BaseException as exc:  # a crash: the waiting workers must not rebuild
                status.write_text(f"crashed: {exc!r}", encoding="utf-8")
                raise
            status.write_text(str(code), encoding="utf-8")
        result = status.read_text(encoding="utf-8")
    assert result == "0", f"the shared handout build {name} failed: exit status {result}"
    return out


@pytest.fixture(scope="session")
def handouts(tmp_path_factory) -> Path:
    """``make handouts`` into a temporary folder: English at the top, Japanese in ``ja/``,
    the executed notebooks in ``executed/``, the Japanese notebooks in ``notebooks/ja/``."""
    return shared_build(tmp_path_factory, "handouts", lambda out: ["--out", out])


@pytest.fixture(scope="session")
def handouts_rebuilt(tmp_path_factory, handouts) -> Path:
    """The handouts typeset again, both languages, from the build's executed notebooks."""
    executed = sorted((handouts / "executed").glob("*.ipynb"))
    return shared_build(
        tmp_path_factory,
        "rebuilt",
        lambda out: ["--stored", "--lang", "en,ja", "--out", out, *executed],
    )


@pytest.fixture(autouse=True)
def _no_analyser_progress_by_the_clock(request, monkeypatch):
    """The lab tests: the analyser's time-based progress lines off (they depend on the load).

    Progress for long inputs (``PROGRESS_ROWS``) is unaffected and has its own tests.
    """
    if "lab" in request.node.path.parts:
        monkeypatch.setattr("derivations.lab.analyse.PROGRESS_SECONDS", float("inf"))


@st.composite
def numeric_polynomials(draw):
    """A polynomial in z of degree 1-5 with small rational coefficients (Jury and Hurwitz tests)."""
    n = draw(st.integers(1, 5))
    c = draw(st.lists(st.fractions(-2, 2, max_denominator=4), min_size=n + 1, max_size=n + 1))
    assume(c[0] != 0)
    return sum(sp.Rational(a) * z ** (n - i) for i, a in enumerate(c))
