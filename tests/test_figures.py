"""``presentation/figures.py`` and the explorer notebook (issue 13, sections 3 and 7).

Every axis of every figure names one quantity with its unit in brackets
(``[-]`` for a dimensionless one) and carries no literal markup; the poles
drawn are the roots of the characteristic polynomial by numpy; the stored
explorer notebook shows its static views without a kernel.
"""

from __future__ import annotations

import inspect
import json
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from derivations.lab.runs import bundled_runs
from derivations.lab.servo_model import ServoModel, simulate_run
from derivations.presentation import figures

ROOT = Path(__file__).resolve().parent.parent
EXPLORER = ROOT / "notebooks" / "06_explorer.ipynb"


def _run_cases():
    runs = bundled_runs()
    model = ServoModel()
    yield "run_figure", figures.run_figure(runs[1])
    for run in runs:
        yield f"run_figure({run.name}, model)", figures.run_figure(run, simulate_run(model, run))


def _explorer_cases():
    for d in range(5):
        for g in (2.5, 9.5, 10.5, 25.0):
            yield f"explorer_figure({g}, 0.1, {d})", figures.explorer_figure(g, 0.1, d)
    for d in range(4):
        yield f"explorer_grid_figure({d})", figures.explorer_grid_figure(d)


CASES = {"run_figure": _run_cases, "explorer_figure": _explorer_cases}
COVERED = {"run_figure", "explorer_figure", "explorer_grid_figure"}

UNIT = re.compile(r"\[[^\[\]]+\]$")  # one unit, in brackets, at the end
MATH = re.compile(r"\$[^$]*\$")


def _outside_math(text: str) -> str:
    assert text.count("$") % 2 == 0, f"unbalanced $ in {text!r}"
    return MATH.sub("", text)


def all_figures():
    for make in CASES.values():
        yield from make()


def test_every_figure_function_is_covered():
    drawing = {
        name
        for name in figures.__all__
        if inspect.isfunction(getattr(figures, name))
        and inspect.signature(getattr(figures, name)).return_annotation in (Figure, "Figure")
    }
    assert drawing == COVERED


@pytest.mark.parametrize("family", sorted(CASES))
def test_every_axis_has_one_quantity_with_its_unit_and_no_literal_markup(family):
    for name, fig in CASES[family]():
        assert fig.axes, name
        for i, ax in enumerate(fig.axes):
            for which, label in (("x", ax.get_xlabel()), ("y", ax.get_ylabel())):
                where = f"{name}, axis {i}, {which}label {label!r}"
                assert label.strip(), where
                assert UNIT.search(label), where  # e.g. "時間 time t [s]", "実部 Re z [-]"
                assert len(re.findall(r"\[[^\]]*\]", label)) == 1, where  # one quantity
                plain = _outside_math(label)
                assert not re.search(r"[_^\\{}]", plain), where  # θ_d would show its "_"
        texts = [ax.get_title(loc) for ax in fig.axes for loc in ("left", "center", "right")]
        texts += [fig._suptitle.get_text()] if fig._suptitle else []
        for text in texts:
            assert not re.search(r"[_\\{}]", _outside_math(text)), (name, text)


def test_figures_draw_every_glyph_and_their_mathtext():
    """Each label renders: the mathtext parses and no glyph falls back to a box."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for fig in (
            figures.run_figure(bundled_runs()[1]),
            figures.explorer_figure(10.5, 0.1, 1),
            figures.explorer_grid_figure(3),
        ):
            FigureCanvasAgg(fig).draw()


def test_unit_conventions():
    assert figures.TIME_LABEL.endswith("[s]") and figures.ANGLE_LABEL.endswith("[deg]")
    assert figures.VOLTAGE_LABEL.endswith("[V]") and figures.SAMPLE_LABEL.endswith("[samples]")
    assert "$\\theta/\\theta_d$" in figures.RATIO_LABEL and figures.RATIO_LABEL.endswith("[-]")


# --- the poles drawn --------------------------------------------------------------------


def numpy_poles(x: float, d: int) -> np.ndarray:
    """Roots of z^(d+1) - z^d + x, the polynomial assembled by numpy's own arithmetic."""
    z_d1 = np.r_[1.0, np.zeros(d + 1)]
    z_d = np.r_[1.0, np.zeros(d)]
    return np.roots(np.polyadd(np.polysub(z_d1, z_d), [x]))


def drawn_poles(ax) -> np.ndarray:
    (line,) = [ln for ln in ax.get_lines() if ln.get_gid() == "poles"]
    return np.asarray(line.get_xdata()) + 1j * np.asarray(line.get_ydata())


def same_points(a, b, tol=1e-6):  # a double root (x = 1/4, d = 1) costs digits
    key = lambda c: (round(c.real, 4), round(c.imag, 4))  # noqa: E731
    a, b = sorted(a, key=key), sorted(b, key=key)
    return len(a) == len(b) and all(abs(p - q) < tol for p, q in zip(a, b, strict=True))


@pytest.mark.parametrize("x", [0.1, 0.25, 0.5, 0.7, 0.9, 1.5, 2.2])
def test_no_delay_pole_is_drawn_at_one_minus_gt(x):
    fig = figures.explorer_figure(x / 0.1, 0.1, 0)
    assert np.allclose(drawn_poles(fig.axes[0]), [1 - x])
    assert np.allclose(numpy_poles(x, 0), [1 - x])


@pytest.mark.parametrize("d", range(4))
def test_grid_draws_numpy_poles_in_every_column(d):
    gains = figures.explorer_grid_gains(d)
    fig = figures.explorer_grid_figure(d)
    pole_axes = fig.axes[: len(gains)]
    for x, ax in zip(gains, pole_axes, strict=True):
        assert ax.get_title().startswith(f"gT = {x:g}")
        assert same_points(drawn_poles(ax), numpy_poles(x, d)), (d, x)


def test_grid_gains_cover_stable_and_unstable():
    bounds = [2.0, 1.0, 2 * np.sin(np.pi / 10), 2 * np.sin(np.pi / 14)]
    for d, bound in enumerate(bounds):
        gains = figures.explorer_grid_gains(d)
        assert {0.1, 0.25, 0.5, 0.9} <= set(gains) and len(gains) == 5
        assert list(gains) == sorted(gains)
        assert any(x > bound for x in gains) and any(x < bound for x in gains)
        for x in gains:  # red (unstable) exactly when a pole is outside the circle
            assert (max(abs(numpy_poles(x, d))) >= 1) == (x > bound)


def test_step_panels_agree_with_the_poles_for_no_delay():
    """d = 0: the drawn response is 1 - (1 - gT)^k, the pole's geometric sequence."""
    fig = figures.explorer_grid_figure(0)
    gains = figures.explorer_grid_gains(0)
    for x, ax in zip(gains, fig.axes[len(gains) :], strict=True):
        (dots,) = [ln for ln in ax.get_lines() if ln.get_linestyle() == "None"]
        k = np.asarray(dots.get_xdata())
        assert np.allclose(dots.get_ydata(), 1 - (1 - x) ** k)


# --- the stored explorer notebook ---------------------------------------------------


def explorer_cells():
    return json.loads(EXPLORER.read_text(encoding="utf-8"))["cells"]


def test_explorer_stores_its_static_views():
    cells = explorer_cells()
    shown = [
        out
        for cell in cells
        if cell["cell_type"] == "code"
        and not {"hide-cell", "hide-output", "remove-cell", "remove-output"}
        & set(cell["metadata"].get("tags", []))
        for out in cell.get("outputs", [])
        if "image/png" in out.get("data", {})
    ]
    assert len(shown) >= 4
    # one grid per d = 0..3, each in its own cell followed by its caption (Figure 6.1-6.4)
    for d in range(4):
        (i,) = [
            i for i, c in enumerate(cells) if f"explorer_grid_figure({d})" in "".join(c["source"])
        ]
        plain = ["".join(o["data"]["text/plain"]) for o in cells[i]["outputs"] if "data" in o]
        assert plain == ["<Figure size 750x820 with 10 Axes>"]  # 3 columns, 2 blocks
        caption = "".join(cells[i + 1]["source"])
        assert cells[i + 1]["cell_type"] == "markdown" and caption.startswith(
            f"**Figure 6.{d + 1}** — "
        )
    last = cells[-1]
    assert last["cell_type"] == "markdown" and "まとめ" in "".join(last["source"])


def test_explorer_widget_cell_is_hidden_and_works_for_every_delay(monkeypatch):
    pytest.importorskip("ipywidgets")
    import IPython.display  # noqa: PLC0415

    cells = explorer_cells()
    (widget,) = [
        c for c in cells if c["cell_type"] == "code" and "explorer(" in "".join(c["source"])
    ]
    assert "hide-cell" in widget["metadata"]["tags"]
    shown = []
    monkeypatch.setattr(IPython.display, "display", shown.append)
    namespace = {"display": lambda view: namespace.update(view=view)}
    exec("".join(widget["source"]), namespace)  # the notebook's own cell
    view = namespace["view"]
    sliders = {w.description: w for w in view.children if hasattr(w, "continuous_update")}
    assert set(sliders) == {"g [1/s]", "T [s]", "d"}
    assert not any(w.continuous_update for w in sliders.values())  # one redraw per drag
    assert sliders["d"].min <= 0 and sliders["d"].max >= 3
    for d in range(4):
        view.f(g=7.0, T=0.1, d=d)
        assert same_points(drawn_poles(shown[-1].axes[0]), numpy_poles(0.7, d))
    assert np.allclose(drawn_poles(shown[-4].axes[0]), [0.3])
