"""The order of the work: the slowest notebooks first, by the last build's times."""

from __future__ import annotations

import json
from pathlib import Path

from derivations._atomic import write_bytes_atomically

TIMINGS = "timings.json"  # in <out>/executed/: each notebook's last build (execute + typeset) time


def load_timings(exec_dir: Path) -> dict:
    """The last build's execution times (for scheduling only; never affects a PDF)."""
    try:
        data = json.loads((exec_dir / TIMINGS).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {k: float(v) for k, v in data.items() if isinstance(v, (int, float))}


def estimate(nb) -> float:
    """Seconds a first build may take on ``nb``: code and figures (drawn twice) to execute,
    prose to typeset in four editions."""
    code = sum(len(c.source) for c in nb.cells if c.cell_type == "code")
    prose = sum(len(c.source) for c in nb.cells if c.cell_type == "markdown")
    figures = sum(
        "image/png" in o.get("data", {})
        for c in nb.cells
        if c.cell_type == "code"
        for o in c.outputs
    )
    return code / 2000 + 1.2 * figures + prose / 4000


def save_timings(exec_dir: Path, timings: dict) -> None:
    exec_dir.mkdir(parents=True, exist_ok=True)
    write_bytes_atomically(
        exec_dir / TIMINGS, json.dumps(timings, indent=1, sort_keys=True).encode("utf-8")
    )
