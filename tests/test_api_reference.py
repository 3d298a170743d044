"""The API reference (docs/api/*.rst) documents every public name under its import path.

The public modules are discovered, not listed: every module of ``derivations``
whose dotted path has no part starting with ``_``. A name of
``derivations.__all__`` must be documented as ``derivations.<name>`` (what
users type), never under the module that defines it; any other name in a
module's ``__all__`` under that module (or under its home module, when the
module only re-exports it). The reStructuredText sources are parsed, so this
test is fast; the site build (tests/tools/test_build_site.py, slow) checks
that the entries render.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import derivations

ROOT = Path(__file__).resolve().parents[1]
API = ROOT / "docs" / "api"
DIRECTIVE = re.compile(r"^\.\. (auto\w+|currentmodule|module|program)::\s*(\S+)", re.M)


def public_modules() -> list[str]:
    names = ["derivations"]
    for info in pkgutil.walk_packages(derivations.__path__, "derivations."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            names.append(info.name)
    return names


def documented() -> tuple[set[str], set[str]]:
    """The objects and the modules that the .rst sources document, as full dotted paths."""
    objects, modules = set(), set()
    for page in sorted(API.glob("*.rst")):
        current = ""
        for kind, target in DIRECTIVE.findall(page.read_text(encoding="utf-8")):
            if kind in ("currentmodule", "module"):
                current = target
            elif kind == "automodule":
                current = target
                modules.add(target)
            elif kind.startswith("auto"):
                full = target if target.startswith("derivations.") else f"{current}.{target}"
                objects.add(full)
    return objects, modules


def expected_paths(module_name: str) -> dict[str, set[str]]:
    """Each name of a module's __all__: the dotted paths it may be documented under."""
    module = importlib.import_module(module_name)
    out = {}
    for name in getattr(module, "__all__", None) or []:
        obj = getattr(module, name)
        if name in derivations.__all__ and getattr(derivations, name) is obj:
            out[f"{module_name}.{name}"] = {f"derivations.{name}"}
            continue
        paths = {f"{module_name}.{name}"}
        home = getattr(obj, "__module__", None)
        if (inspect.isclass(obj) or inspect.isfunction(obj)) and home and home != module_name:
            paths.add(f"{home}.{name}")
        out[f"{module_name}.{name}"] = paths
    return out


def test_public_modules_are_discovered():
    modules = public_modules()
    for name in ("derivations.stability", "derivations.lab.runs", "derivations.servo_loop.delay"):
        assert name in modules
    assert not any("._" in name for name in modules)


def test_every_public_module_has_a_section():
    _, modules = documented()
    missing = sorted(set(public_modules()) - modules - {"derivations"})
    assert not missing, f"no `.. automodule::` in docs/api/*.rst for {missing}"


def test_every_exported_name_is_documented_under_its_import_path():
    objects, _ = documented()
    missing = []
    for module_name in public_modules():
        for where, paths in expected_paths(module_name).items():
            if not paths & objects:
                missing.append(f"{where} (as {' or '.join(sorted(paths))})")
    assert not missing, "not in docs/api/*.rst:\n" + "\n".join(sorted(set(missing)))
    assert len(derivations.__all__) >= 47


def test_top_level_names_are_not_shown_under_their_module_path():
    objects, _ = documented()
    wrong = []
    for name in derivations.__all__:
        home = getattr(getattr(derivations, name), "__module__", None)
        if home and home != "derivations" and f"{home}.{name}" in objects:
            wrong.append(f"{home}.{name} -> derivations.{name}")
    assert not wrong, wrong


def test_documented_names_exist():
    objects, _ = documented()
    for path in sorted(objects):
        module_name, _, name = path.rpartition(".")
        assert hasattr(importlib.import_module(module_name), name), path


def test_every_page_is_in_the_table_of_contents():
    index = (ROOT / "docs" / "index.md").read_text(encoding="utf-8")
    for page in [*sorted(p.stem for p in API.glob("*.rst")), "cli"]:
        assert f"api/{page}\n" in index, page


def test_command_line_page_has_every_option():
    from derivations.lab.analyse import _parser
    from tools.build_site import cli_page

    parser = _parser()
    page = cli_page(parser)
    assert ".. program:: servo-z-analyse" in page
    options = re.findall(r"^\.\. option:: (.+)$", page, re.M)
    assert len(options) == len(parser._actions)
    for action in parser._actions:
        flags = action.option_strings or [action.dest]
        assert any(all(f in line for f in flags) for line in options), flags
    assert "\\*.csv" in page  # help text is literal, not emphasis
    assert "servo-z-analyse --batch runs --format csv" in page  # the examples of --help


def test_core_functions_cross_reference_each_other():
    """Every core function of derivations/*.py has a numpydoc See Also of exported names."""
    for name in derivations.__all__:
        obj = getattr(derivations, name)
        if not inspect.isfunction(obj) or obj.__module__.count(".") != 1:
            continue  # the lab's names (derivations.lab.*) are not the core
        doc = inspect.getdoc(obj) or ""
        assert "See Also\n--------\n" in doc, name
        section = doc.split("See Also\n--------\n", 1)[1].split("\n\n", 1)[0]
        for line in section.splitlines():
            target = line.split(" : ", 1)[0].strip()
            assert target in derivations.__all__, (name, target)
