"""The house's floors: every import in ``derivations/`` runs downwards, and none runs in a circle.

Floors, from the bottom: the symbolic core (``derivations/*.py``); the report's
loop (``servo_loop/``) and translation (``i18n/``); then the lab (``lab/``) and
presentation (``presentation/``) side by side, figures drawing the lab's runs.
On top, the applications: the package's face and the command lines.  Imports are read with :mod:`ast`, inside
functions too, so a lazy import cannot hide a cycle.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "derivations"

#: floor of each folder; an import may only go to the same floor or lower
FLOORS = {"": 0, "servo_loop": 1, "i18n": 1, "lab": 2, "presentation": 2}
#: figures draw the lab's runs
ALLOWED_ACROSS = {("presentation", "lab")}
#: the applications on top: they may use every floor
APPLICATIONS = {"derivations", "derivations.__main__", "derivations.lab.analyse"}


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("derivations"):
                continue
            for alias in node.names:  # `from . import _checks` names a module
                candidate = f"{target}.{alias.name}"
                found.add(candidate if _exists(candidate) else target)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("derivations")}
    return {t for t in found if t != name}


def _exists(module: str) -> bool:
    path = PACKAGE.parent.joinpath(*module.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def _folder(module: str) -> str:
    parts = module.split(".")[1:]
    return parts[0] if parts and parts[0] in FLOORS and len(parts) > 1 else ""


GRAPH = {_module_name(p): _imports(p) for p in PACKAGE.rglob("*.py")}


@pytest.mark.parametrize("module", sorted(GRAPH))
def test_imports_run_downwards(module):
    if module in APPLICATIONS:  # the package's face and the command lines use every floor
        return
    here = _folder(module)
    for target in GRAPH[module]:
        there = _folder(target)
        if FLOORS[there] < FLOORS[here] or there == here:
            continue
        rest = target.removeprefix("derivations.")
        assert (here, rest) in ALLOWED_ACROSS or (here, there) in ALLOWED_ACROSS, (
            f"{module} imports {target}: {here or 'core'} may not depend on {there or 'core'}"
        )


def test_no_import_cycle():
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(node):
        state[node] = 1
        path.append(node)
        for target in sorted(GRAPH.get(node, ())):
            if target == "derivations" or target not in GRAPH:
                continue
            if state.get(target) == 1:
                cycle = path[path.index(target) :] + [target]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if target not in state:
                visit(target)
        path.pop()
        state[node] = 2

    for node in sorted(GRAPH):
        if node not in state and node != "derivations":
            visit(node)
