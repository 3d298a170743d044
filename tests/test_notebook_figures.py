"""Every axis label drawn in a notebook names its unit in brackets (issue 13)."""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("0*.ipynb"))
LABEL = re.compile(r"""(?:set_[xy]label|colorbar\([^)]*label=)\s*\(?\s*r?(["'])(.*?)\1""")


def _labels(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    for cell in cells:
        if cell["cell_type"] == "code":
            for match in LABEL.finditer("".join(cell["source"])):
                yield match.group(2)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_axis_labels_have_units_and_no_literal_markup(path):
    for label in _labels(path):
        if label in ("TIME_LABEL", "STEP_LABEL"):
            continue
        assert re.search(r"\[[^\]]+\]", label), f"{path.name}: axis label without a unit: {label!r}"
        outside_math = re.sub(r"\$[^$]*\$", "", label)
        assert "_" not in outside_math, f"{path.name}: literal underscore in {label!r}"
