"""The package's face: its public names, its import cost, its version and licence files."""

import subprocess
import sys
import tomllib
import types
from pathlib import Path

import derivations

ROOT = Path(__file__).resolve().parents[1]


def test_all_is_exactly_the_public_api():
    names = set(derivations.__all__)
    assert len(names) == len(derivations.__all__), "duplicates in __all__"
    for name in names:
        assert getattr(derivations, name) is not None
    public = {
        n
        for n in dir(derivations)
        if not n.startswith("_") and not isinstance(getattr(derivations, n), types.ModuleType)
    }
    assert public == names


def test_renamed_and_private_internals():
    assert not hasattr(derivations, "routh_conditions")
    assert derivations.hurwitz_conditions.__module__ == "derivations.routh"
    # internals are not exported: no public name is defined in a module starting with _
    for name in derivations.__all__:
        module = getattr(getattr(derivations, name), "__module__", "derivations")
        assert not any(part.startswith("_") for part in module.split(".")[1:]), (name, module)


def test_every_refusal_is_a_servo_z_error():
    from derivations import errors

    for name in errors.__all__:
        cls = getattr(errors, name)
        assert issubclass(cls, (errors.ServoZError, Warning)), name
    assert issubclass(errors.InvalidArgumentError, ValueError)
    assert issubclass(errors.InvalidTypeError, TypeError)
    assert issubclass(errors.MissingDependencyError, ImportError)


def test_import_loads_no_heavy_module():
    code = (
        "import sys, derivations; "
        "print(*[m for m in ('scipy', 'matplotlib', 'control') if m in sys.modules])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_lab_names_load_on_first_use():
    code = (
        "import sys, derivations; derivations.identify; print('scipy' in sys.modules); "
        "from derivations import bundled_runs; print(len(bundled_runs()))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "6"]


def test_figures_change_no_global_setting():
    code = (
        "import matplotlib; before = dict(matplotlib.rcParams); "
        "from derivations.presentation import figures; from derivations import bundled_runs; "
        "figures.run_figure(bundled_runs()[1]); "
        "print(sorted(k for k in before if before[k] != matplotlib.rcParams[k]))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_versions_agree():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert derivations.__version__ == meta["version"]
    assert meta["name"] == "servo-z"
    assert f"version: {meta['version']}\n" in (ROOT / "CITATION.cff").read_text()


def test_licence_covers_what_the_distribution_ships():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    # the code, and the bundled report and runs (derivations/lab/data/), which have their own terms
    assert meta["license"] == "BSD-3-Clause AND LicenseRef-servo-z-lab-report"
    for name in meta["license-files"]:
        assert (ROOT / name).is_file(), name
    assert "LICENSES/LicenseRef-servo-z-lab-report.txt" in meta["license-files"]


def test_metadata_for_the_package_index():
    import re

    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    citation = (ROOT / "CITATION.cff").read_text()
    # no public repository yet: no Project-URLs, rather than a placeholder address;
    # once there is one, pyproject's URLs and CITATION.cff name the same repository
    urls = meta.get("urls", {})
    if urls:
        assert set(urls) == {"Homepage", "Repository", "Documentation", "Changelog", "Issues"}
        assert f'repository-code: "{urls["Repository"]}"' in citation
        assert all(url.startswith(urls["Repository"]) for url in urls.values())
    else:
        assert "repository-code:" not in citation and "\nurl:" not in citation
    tracked = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True
    ).stdout.split()
    placeholder = "github.com/" + "servo-z/servo-z"  # the address once made up for it
    for name in tracked:
        path = ROOT / name
        if path.suffix in {".md", ".toml", ".cff", ".py", ".rst", ".txt"} and path.is_file():
            assert placeholder not in path.read_text(encoding="utf-8", errors="replace"), name
    for version in ("3.11", "3.12", "3.13"):
        assert f"Programming Language :: Python :: {version}" in meta["classifiers"]
    # the index shows README.md without the repository: every link must be absolute
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    relative = [
        t for t in re.findall(r"\]\(([^)]+)\)", readme) if not t.startswith(("https://", "#"))
    ]
    assert not relative, relative


def test_every_dependency_has_the_tested_floor():
    """pyproject's lower bounds are exactly the pins of requirements-min.txt (make test-min)."""
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    floors = {}
    for line in (ROOT / "requirements-min.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, version = line.split("==")
            floors[name] = version
    required = meta["dependencies"] + meta["optional-dependencies"]["control"]
    for requirement in required:
        name, sep, version = requirement.partition(">=")
        assert sep and floors.get(name) == version, requirement
    assert floors["sympy"] == "1.13.3"  # 1.12 has no Matrix.to_DM (issue #24)
    assert f"## [{meta['version']}]" in (ROOT / "CHANGELOG.md").read_text()


def test_licence_files():
    assert "BSD 3-Clause" in (ROOT / "LICENSE").read_text()
    assert "Attribution 4.0 International" in (ROOT / "LICENSES" / "CC-BY-4.0.txt").read_text()
    assert "CC BY 4.0" in (ROOT / "handouts" / "style.typ").read_text()
