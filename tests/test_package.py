"""The distribution: a wheel built from the repository installs and runs on its own.

The wheel is installed with ``--no-deps`` into a fresh virtual environment
that sees the project's environment (its site-packages on the path) but not
the repository, and ``servo-z-analyse`` runs there on the bundled runs and
on a user's file.
"""

import re
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(cmd, **kw):
    proc = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert proc.returncode == 0, f"{cmd}\n{proc.stdout}\n{proc.stderr}"
    return proc


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    out = tmp_path_factory.mktemp("wheel")
    src = out / "src"  # build from a copy: setuptools writes build/ and *.egg-info
    shutil.copytree(
        ROOT,
        src,
        ignore=shutil.ignore_patterns(
            ".git", ".venv", "build", "*.egg-info", "__pycache__", ".hypothesis", "notebooks"
        ),
    )
    _run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--disable-pip-version-check",
            "-q",
            "-w",
            str(out),
            str(src),
        ]
    )
    (path,) = out.glob("servo_z-*.whl")
    return path


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory):
    venv = tmp_path_factory.mktemp("venv")
    _run([sys.executable, "-m", "venv", str(venv)])
    py = venv / "bin" / "python"
    site = _run(
        [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]
    ).stdout.strip()
    # the project's environment (sympy, numpy, ...) without the repository's own package
    (Path(site) / "project_env.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    _run(
        [
            str(py),
            "-m",
            "pip",
            "install",
            "--no-deps",
            "--disable-pip-version-check",
            "-q",
            str(wheel),
        ]
    )
    return venv


pytestmark = pytest.mark.slow


def test_wheel_contents(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    runs = [n for n in names if n.startswith("derivations/lab/data/runs/")]
    assert len([n for n in runs if n.endswith(".csv")]) == 6 and len(runs) == 12
    for required in (
        "derivations/lab/data/table8.json",
        "derivations/lab/data/report_2016.txt",
        "derivations/presentation/figures.py",
        "derivations/_poles.py",
        "derivations/lab/locale/ja.po",
        "derivations/i18n/catalog.py",
    ):
        assert required in names
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    assert any(
        n.endswith(".dist-info/licenses/LICENSES/LicenseRef-servo-z-lab-report.txt") for n in names
    )
    # the CC BY 4.0 material (notebooks' prose, handouts, site) is not in the wheel
    assert not any(n.endswith(".ipynb") or n.endswith(".pdf") for n in names)
    metadata = next(n for n in names if n.endswith(".dist-info/METADATA"))
    text = zipfile.ZipFile(wheel).read(metadata).decode()
    assert "Name: servo-z" in text and (
        "License-Expression: BSD-3-Clause AND LicenseRef-servo-z-lab-report" in text
    )
    # no public repository yet: no Project-URL rather than a made-up one
    assert "Project-URL" not in text and "github.com/servo-z" not in text
    assert "Classifier: Programming Language :: Python :: 3.13" in text
    assert "Requires-Dist: sympy>=1.13.3" in text
    report = zipfile.ZipFile(wheel).read("derivations/lab/data/report_2016.txt").decode()
    assert not re.search(r"\b1[0-9]10[0-9]{4}\b", report) and "省略" in report


def test_cli_on_bundled_runs(installed, tmp_path):
    out = _run(
        [str(installed / "bin" / "servo-z-analyse"), "--out", str(tmp_path / "fig")], cwd=tmp_path
    ).stdout
    assert "stable for g < 0.60" in out and "table7_g2.1_T0.5" in out
    assert len(list((tmp_path / "fig").glob("*.png"))) == 6
    where = _run(
        [
            str(installed / "bin" / "python"),
            "-c",
            "import derivations; print(derivations.__file__)",
        ],
        cwd=tmp_path,
    ).stdout
    assert str(installed) in where, "the CLI must run from the installed wheel, not the repository"


def test_cli_on_a_users_file(installed, tmp_path):
    from derivations.lab.runs import data_directory

    for suffix in (".csv", ".json"):
        shutil.copy(data_directory() / f"table6_g2.1_T0.1{suffix}", tmp_path / f"mine{suffix}")
    out = _run(
        [str(installed / "bin" / "servo-z-analyse"), "mine.csv", "--no-figures"], cwd=tmp_path
    ).stdout
    assert re.search(r"^mine\s+2\.1\s+0\.1\b", out, re.M)


def test_cli_in_japanese_from_the_wheel(installed, tmp_path):
    """The catalog is package data: the installed analyser speaks Japanese."""
    cmd = [str(installed / "bin" / "servo-z-analyse"), "--no-figures", "--lang", "ja"]
    out = _run(cmd, cwd=tmp_path).stdout
    assert "実効ループゲイン" in out and "整定時間" in out
