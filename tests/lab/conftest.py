"""The lab tests: the analyser's time-based progress lines off (they depend on the machine's load).

Progress for long inputs (``PROGRESS_ROWS``) is unaffected and has its own tests.
"""

import pytest

from derivations.lab import analyse


@pytest.fixture(autouse=True)
def no_progress_by_the_clock(monkeypatch):
    monkeypatch.setattr(analyse, "PROGRESS_SECONDS", float("inf"))
