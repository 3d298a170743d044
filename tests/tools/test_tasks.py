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


def _commands(monkeypatch, task):
    commands = []
    monkeypatch.setattr(tasks, "ensure_venv", lambda base=None: Path("py"))
    monkeypatch.setattr(tasks, "run", lambda cmd, env=None: commands.append([str(c) for c in cmd]))
    monkeypatch.setattr(tasks, "venv_python", lambda venv, os_name=None: Path("py"))
    tasks.main([task])
    return commands


def test_test_main_runs_lint_the_browser_install_then_the_makefiles_pytest(monkeypatch):
    commands = _commands(monkeypatch, "test-main")
    assert [c[2] for c in commands[:3]] == ["ruff", "ruff", "mypy"]
    assert commands[3][1:] == ["-m", "tools.browser", "install"]
    makefile = (ROOT / "Makefile").read_text()
    pytest_line = re.search(r"^PYTEST := \$\(PY\) (.*)$", makefile, re.M)[1]
    assert " ".join(commands[4][1:]) == pytest_line
    assert len(commands) == 5


def test_test_runs_the_main_suite_then_the_minimum_versions_job(monkeypatch):
    """make test = test-main + test-min, as the README's one test command runs every test."""
    commands = _commands(monkeypatch, "test")
    assert commands[:5] == _commands(monkeypatch, "test-main")
    assert "requirements-min.txt" in commands[6]  # after `venv`: .venv-min/ from the floors
    assert commands[-1][1:] == tasks.FAST_TESTS
    makefile = (ROOT / "Makefile").read_text()
    assert re.search(
        r"^test: test-main\n\t@\$\(MAKE\) --no-print-directory test-min$", makefile, re.M
    )
    assert (ROOT / ".ci" / "run").read_text().strip().endswith("\nmake test")


def test_a_missing_interpreter_is_skipped(capsys, monkeypatch):
    monkeypatch.setattr(tasks, "run", lambda *a, **k: pytest.fail("nothing should run"))
    tasks.test_pythons(["3.99:/nowhere/python3.99"])
    assert "Python 3.99: /nowhere/python3.99 not found, skipped" in capsys.readouterr().out
