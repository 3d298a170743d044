"""What each edition of the handouts prints, and the builder's own words.

Three editions come from one execution: the student edition (no code, no
solutions), the code edition (every cell), and, for the exercise notebook
only, the student view with the solutions (for the lecturer).
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass
from pathlib import Path

import nbformat  # noqa: F401  (the doctest below builds notebooks)

COMBINED = "servo-z_handouts.pdf"
EXERCISES = "servo-z_exercises.pdf"  # the exercise notebook without its solutions
SOLUTIONS = "servo-z_solutions.pdf"  # ... with them, for the lecturer
HANDOUT_CATALOG = "_handouts.po"  # in <locale>/ja/: the words below, in Japanese

# The builder's own words: title block (see style.typ), contents, notes on cut outputs.
WORDS = {
    "experiment": "サーボモータのディジタル制御 — Digital control of a servo motor",
    "handout": "Handout (講義資料)",
    "licence": "Text and figures: CC BY 4.0 · code: BSD-3-Clause · report data anonymised",
    "title": "servo-z handouts",
    "contents": "Contents (目次)",
    "solutions": "Solutions — for instructors",  # the running header of the solutions PDF
}
NOTES = (
    "… {1} more line (cut for the handout)",
    "… {1} more lines (cut for the handout)",
    "… {1} more character (cut for the handout)",
    "… {1} more characters (cut for the handout)",
    "… {1} more output (cut for the handout)",
    "… {1} more outputs (cut for the handout)",
    "(interactive widget not shown in the PDF)",
    "(HTML output not shown in the PDF)",
)
HANDOUT_TEXTS = (*WORDS.values(), *NOTES)  # what tools.catalogs puts in HANDOUT_CATALOG


@dataclass(frozen=True)
class Edition:
    """One way of printing the notebooks.

    ``student``: prose, math, tables and figures -- every code cell's input
    is hidden unless the cell is tagged ``show-code`` (the one line that
    matters), a code cell without outputs disappears, and cells tagged
    ``solution`` are left out.  ``code``: today's view with all code and
    the solutions, for self-study; cells tagged ``code-edition-only`` (the
    evidence of a check, in detail) are printed only there.  ``solutions``: the student view with the
    solutions (only for the exercise notebook).
    """

    name: str
    folder: str  # under --out; "" for the top level
    hide_code: bool
    solutions: bool


STUDENT = Edition("student", "", hide_code=True, solutions=False)
CODE = Edition("code", "code", hide_code=False, solutions=True)
WITH_SOLUTIONS = Edition("solutions", "solutions", hide_code=True, solutions=True)
EDITIONS = (STUDENT, CODE)

NAME = re.compile(r"^\d\d_[A-Za-z0-9_]+\.ipynb$")


def is_exercises(path: Path) -> bool:
    return path.stem.endswith("_exercises")


def edition_copy(nb, edition: Edition):
    """The cells of ``nb`` that ``edition`` prints, with hide tags set (see :class:`Edition`).

    >>> nb = nbformat.v4.new_notebook(cells=[
    ...     nbformat.v4.new_code_cell("import numpy"),
    ...     nbformat.v4.new_code_cell("1 + 1", outputs=[nbformat.v4.new_output(
    ...         "execute_result", {"text/plain": "2"}, execution_count=1)]),
    ...     nbformat.v4.new_markdown_cell("answer", metadata={"tags": ["solution"]})])
    >>> [c.metadata.get("tags") for c in edition_copy(nb, STUDENT).cells]
    [['hide-input']]
    >>> len(edition_copy(nb, CODE).cells)
    3
    """
    nb = copy.deepcopy(nb)
    kept = []
    for cell in nb.cells:
        tags = list(cell.get("metadata", {}).get("tags", []))
        if "solution" in tags and not edition.solutions:
            continue
        if "code-edition-only" in tags and edition.hide_code:
            continue  # verification evidence: the code edition's, not the student's
        if cell.cell_type == "code" and edition.hide_code and "show-code" not in tags:
            if not cell.get("outputs"):
                continue  # set-up and assertion cells: nothing to show
            if "hide-input" not in tags:
                tags.append("hide-input")
        if tags:
            cell.setdefault("metadata", {})["tags"] = tags
        kept.append(cell)
    nb.cells = kept
    return nb
