"""python -m tools.tasks: the Makefile's tasks without make (Windows), the same commands."""

import re
from pathlib import Path

import pytest

from tools import tasks

ROOT = Path(__file__).resolve().parents[2]


def test_every_make_target_has_a_task():
    makefile = (ROOT / "Makefile").read_text()
    phony = re.search(r"^\.PHONY:(.*)$", makefile, re.M)[1].split()
    missing = set(phony) - set(tasks.TASKS) - {"test-pythons", "bench", "clean"}
    assert not missing, missing


def test_venv_interpreter_on_windows_and_elsewhere():
    assert tasks.venv_python(Path(".venv"), "nt") == Path(".venv") / "Scripts" / "python.exe"
    assert tasks.venv_python(Path(".venv"), "posix") == Path(".venv") / "bin" / "python"


def test_the_fast_tests_use_the_pins_of_environment_txt():
    pins = tasks.pins(ROOT / "environment.txt", tasks.FAST_TEST_NEEDS)
    assert {p.split("==")[0] for p in pins} == set(tasks.FAST_TEST_NEEDS)


def test_test_runs_lint_then_the_makefiles_pytest(monkeypatch):
    commands = []
    monkeypatch.setattr(tasks, "ensure_venv", lambda base=None: Path("py"))
    monkeypatch.setattr(tasks, "run", lambda cmd, env=None: commands.append([str(c) for c in cmd]))
    monkeypatch.setattr(tasks, "venv_python", lambda venv, os_name=None: Path("py"))
    tasks.main(["test"])
    assert [c[2] for c in commands[:3]] == ["ruff", "ruff", "mypy"]
    makefile = (ROOT / "Makefile").read_text()
    pytest_line = re.search(r"^PYTEST := \$\(PY\) (.*)$", makefile, re.M)[1]
    assert " ".join(commands[3][1:]) == pytest_line


def test_a_missing_interpreter_is_skipped(capsys, monkeypatch):
    monkeypatch.setattr(tasks, "run", lambda *a, **k: pytest.fail("nothing should run"))
    tasks.test_pythons(["3.99:/nowhere/python3.99"])
    assert "Python 3.99: /nowhere/python3.99 not found, skipped" in capsys.readouterr().out
