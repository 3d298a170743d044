"""The Makefile's tasks without make (Windows, or any machine without make).

    python -m tools.tasks handouts      # make handouts
    python -m tools.tasks test          # make test: test-main, then test-min
    python -m tools.tasks test-main     # make test-main: the main suite only
    python -m tools.tasks check         # make check (the fast loop)
    python -m tools.tasks lint | format | notebooks | translations | docs
    python -m tools.tasks test-min      # make test-min: the oldest supported dependencies
    python -m tools.tasks test-pythons [VERSION:PYTHON ...]   # make test-pythons

Run it with any Python 3.11 or later from the top folder of the repository.
Like make, it creates ``.venv/`` with ``python -m venv`` on first use, installs
``environment.txt`` and the package (again whenever either file or
``pyproject.toml`` changes), then runs the same commands as the Makefile
with that venv's interpreter (``.venv\\Scripts\\python.exe`` on Windows,
``.venv/bin/python`` elsewhere).  The Makefile stays the primary interface;
this module only mirrors it, using the standard library.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV = ROOT / ".venv"
MIN_VENV = ROOT / ".venv-min"

PYTEST = ["-m", "pytest", "-q", "-n", "2", "--dist", "loadscope"]
# the fast tests: doctests of derivations/ and tests/ outside tests/tools, no nbval
FAST_TESTS = [
    "-m",
    "pytest",
    "-q",
    "-p",
    "no:cacheprovider",
    "-o",
    "addopts=",
    "--strict-markers",
    "--doctest-modules",
    "-m",
    "not slow",
    "tests",
    "derivations",
    "--ignore=tests/tools",
    "--ignore=derivations/presentation/notebook.py",  # needs the `notebook` extra
]
FAST_ENV = {"SERVO_Z_EXAMPLES": "5"}  # hypothesis examples per property, as in make check
# what the fast tests import: their pins are taken from environment.txt
FAST_TEST_NEEDS = (
    "sympy",
    "mpmath",
    "numpy",
    "scipy",
    "control",
    "matplotlib",
    "matplotlib-fontja",
    "polib",
    "pytest",
    "hypothesis",
    # the `notebook` extra, for the doctests of derivations.presentation.notebook
    "ipykernel",
    "ipywidgets",
)
# make test-pythons: the interpreters of the machine this project is tested on
DEFAULT_PYTHONS = (
    "3.11:python3.11",
    "3.12:/root/.pyenv/versions/3.12.1/bin/python3",
    "3.13:/root/.pyenv/versions/3.13.0/bin/python3",
)
PIP_QUIET = ["-m", "pip", "install", "--quiet", "--disable-pip-version-check"]


def venv_python(venv: Path, os_name: str | None = None) -> Path:
    """The interpreter of a venv, on Windows (``os.name == "nt"``) and elsewhere."""
    if (os_name or os.name) == "nt":
        return venv / "Scripts" / "python.exe"
    return venv / "bin" / "python"


def run(cmd: list[str | os.PathLike], env: dict | None = None) -> None:
    """Run a command in the top folder; stop with its exit status if it fails."""
    print("+", " ".join(str(c) for c in cmd), flush=True)
    status = subprocess.call([str(c) for c in cmd], cwd=ROOT, env=env)
    if status:
        raise SystemExit(status)


def _quiet_env() -> dict:
    return {**os.environ, "PYTHONWARNINGS": "ignore"}


def ensure_venv(base: str | os.PathLike = sys.executable) -> Path:
    """make's $(STAMP): .venv/ with environment.txt and the package, as the Makefile sets it up."""
    py = venv_python(VENV)
    stamp = VENV / ".installed"
    sources = [ROOT / "environment.txt", ROOT / "pyproject.toml"]
    if stamp.exists() and all(s.stat().st_mtime <= stamp.stat().st_mtime for s in sources):
        return py
    if not py.exists():
        run([base, "-m", "venv", VENV])
    run([py, *PIP_QUIET, "-r", "environment.txt"])
    run([py, *PIP_QUIET, "--no-deps", "--no-build-isolation", "-e", "."], env=_quiet_env())
    # matplotlib's font cache now, so no notebook prints "building the font cache"
    subprocess.call(
        [str(py), "-c", "import matplotlib.pyplot"], cwd=ROOT, stderr=subprocess.DEVNULL
    )
    stamp.touch()
    return py


def lint() -> None:
    py = ensure_venv()
    run([py, "-m", "ruff", "check", "."])
    run([py, "-m", "ruff", "format", "--check", "."])
    run([py, "-m", "mypy"])


def fmt() -> None:
    py = ensure_venv()
    run([py, "-m", "ruff", "format", "."])
    run([py, "-m", "ruff", "check", "--fix", "."])


def test_main() -> None:
    """make test-main: lint, the browser's packages where apt-get can, every test in .venv/."""
    lint()
    py = venv_python(VENV)
    run([py, "-m", "tools.browser", "install"])
    run([py, *PYTEST])


def test() -> None:
    """make test: the main suite, then the minimum-versions job."""
    test_main()
    test_min()


def check() -> None:
    lint()
    env = {**os.environ, "SERVO_Z_EXAMPLES": "5"}
    py = venv_python(VENV)
    run([py, "-m", "pytest", "-q", "-n", "2", "--dist", "load", "-m", "not slow"], env=env)


def handouts() -> None:
    run([ensure_venv(), "-m", "tools.handouts"])


def notebooks() -> None:
    run([ensure_venv(), "-m", "tools.run_notebooks"])


def translations() -> None:
    py = ensure_venv()
    run([py, "-m", "tools.catalogs", "update"])
    run([py, "-m", "tools.catalogs", "check"])


def docs() -> None:
    run([ensure_venv(), "-m", "tools.build_site"])


def test_min() -> None:
    """make test-min: .venv-min/ from requirements-min.txt, then the fast tests."""
    py = venv_python(MIN_VENV)
    if not py.exists():
        run([sys.executable, "-m", "venv", MIN_VENV])
    run([py, *PIP_QUIET, "-r", "requirements-min.txt"])
    run([py, *PIP_QUIET, "--no-deps", "-e", "."], env=_quiet_env())
    run([py, "-m", "pip", "check"])
    run([py, *FAST_TESTS], env={**os.environ, **FAST_ENV})


def pins(path: Path, names: tuple[str, ...]) -> list[str]:
    """The ``name==version`` lines of a requirements file for the given names."""
    wanted = {n.lower() for n in names}
    out = []
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.split("#", 1)[0].strip()
        if "==" in line and line.split("==", 1)[0].strip().lower() in wanted:
            out.append(line)
    return out


def test_pythons(specs: list[str]) -> None:
    """The fast tests on each VERSION:PYTHON; an interpreter not installed is skipped."""
    import shutil  # noqa: PLC0415  (only this task needs it)

    requirements = pins(ROOT / "environment.txt", FAST_TEST_NEEDS)
    results = []
    for spec in specs or DEFAULT_PYTHONS:
        version, _, base = spec.partition(":")
        base = base or f"python{version}"
        found = shutil.which(base) or (base if Path(base).is_file() else None)
        if not found:
            print(f"Python {version}: {base} not found, skipped", flush=True)
            results.append((version, "skipped (not installed)"))
            continue
        venv = ROOT / f".venv-py{version}"
        py = venv_python(venv)
        if not py.exists():
            run([found, "-m", "venv", venv])
        run([py, *PIP_QUIET, *requirements])
        run([py, *PIP_QUIET, "--no-deps", "-e", "."], env=_quiet_env())
        env = {**os.environ, **FAST_ENV}
        # every doctest, the notebook helpers' too (the `notebook` extra is installed here)
        fast = [a for a in FAST_TESTS if a != "--ignore=derivations/presentation/notebook.py"]
        print(f"+ {py} {' '.join(fast)}", flush=True)
        status = subprocess.call([str(py), *fast], cwd=ROOT, env=env)
        results.append((version, "passed" if status == 0 else f"FAILED (exit {status})"))
    for version, result in results:
        print(f"Python {version}: {result}")
    if any(r.startswith("FAILED") for _, r in results):
        raise SystemExit(1)


TASKS = {
    "handouts": handouts,
    "test": test,
    "test-main": test_main,
    "check": check,
    "lint": lint,
    "format": fmt,
    "notebooks": notebooks,
    "translations": translations,
    "docs": docs,
    "test-min": test_min,
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tools.tasks", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("task", choices=[*TASKS, "test-pythons"])
    parser.add_argument(
        "pythons",
        nargs="*",
        help="test-pythons only: VERSION:PYTHON pairs (default: 3.11, 3.12 and 3.13)",
    )
    args = parser.parse_args(argv)
    if args.pythons and args.task != "test-pythons":
        parser.error("only test-pythons takes VERSION:PYTHON arguments")
    if args.task == "test-pythons":
        test_pythons(args.pythons)
    else:
        TASKS[args.task]()
    return 0


if __name__ == "__main__":
    sys.exit(main())
