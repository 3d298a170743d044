"""The one door for user values (issue 23): no string is ever evaluated as code.

``derivations/_checks.py`` is the only module that turns values into SymPy
objects, and it does so strictly.  The source of every other module is read
with :mod:`ast` for the calls that would evaluate a string (``sympify``,
``S(...)``, ``parse_expr``, ``eval``, ``exec``); and the public functions
that took strings into ``sympify`` are fed a string that would create a
file if it ran.
"""

import ast
from pathlib import Path

import pytest
import sympy as sp
from conftest import T, g, k, z

from derivations import InvalidTypeError, evaluate_sequence

PACKAGE = Path(__file__).resolve().parents[1] / "derivations"
DOOR = PACKAGE / "_checks.py"
#: callables that evaluate a string as code (sympify's non-strict path does)
FORBIDDEN = {"sympify", "S", "parse_expr", "parse_latex", "sympify_method_args", "nsimplify"}
#: the calls that remain, each on a value the module built itself: file -> names
ALLOWED = {"derivations/stability.py": {"nsimplify"}}  # a midpoint of two Floats
#: builtins that run a string (``Poly.eval`` is a method, not these)
BUILTINS = {"eval", "exec", "compile"}
PAYLOAD = "__import__('pathlib').Path('PWNED').touch()"


def _forbidden_uses(path: Path) -> list[str]:
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Call):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
            if name in FORBIDDEN or (isinstance(func, ast.Name) and name in BUILTINS):
                found.append(f"{path.relative_to(PACKAGE.parent)}:{node.lineno}: {name}(...)")
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("sympy"):
            for alias in node.names:
                if alias.name in FORBIDDEN or alias.name == "_sympify":
                    found.append(
                        f"{path.relative_to(PACKAGE.parent)}:{node.lineno}: import {alias.name}"
                    )
    return found


def test_no_module_but_the_door_converts_with_sympify():
    offenders = [
        use
        for path in sorted(PACKAGE.rglob("*.py"))
        if path != DOOR
        for use in _forbidden_uses(path)
        if use.rsplit(": ", 1)[1].removesuffix("(...)")
        not in ALLOWED.get(str(path.relative_to(PACKAGE.parent)), ())
    ]
    assert offenders == [], "convert through derivations._checks instead:\n" + "\n".join(offenders)


def test_the_scan_finds_what_it_looks_for(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text(
        "import sympy as sp\nfrom sympy import sympify\nsp.sympify(x)\nsp.S(x)\neval(y)\nsp.S.One\n"
    )
    assert [u.rsplit(": ", 1)[1] for u in _forbidden_uses_in(sample, tmp_path)] == [
        "import sympify",
        "sympify(...)",
        "S(...)",
        "eval(...)",
    ]


def _forbidden_uses_in(path: Path, root: Path) -> list[str]:
    global PACKAGE
    saved, PACKAGE = PACKAGE, root / "pkg"
    try:
        return sorted(_forbidden_uses(path), key=lambda u: int(u.split(":")[1]))
    finally:
        PACKAGE = saved


def test_the_door_itself_sympifies_only_strictly():
    text = DOOR.read_text(encoding="utf-8")
    assert "sympify(" not in text.replace("_sympify(", "")


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: evaluate_sequence(PAYLOAD, k, range(2)), "f must be .*not the string"),
        (lambda: evaluate_sequence(k, k, range(2), subs={PAYLOAD: 1}), "subs key .* is a string"),
        (lambda: evaluate_sequence(g * k, k, range(2), subs={g: PAYLOAD}), r"subs\[g\] .*string"),
        (lambda: evaluate_sequence(k, k, [PAYLOAD]), r"samples\[0\] must be an integer"),
    ],
)
def test_evaluate_sequence_runs_no_string(call, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InvalidTypeError, match=message):
        call()
    assert not (tmp_path / "PWNED").exists()


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(subs={PAYLOAD: 1}), "subs key .* is a string"),
        (dict(subs={g: PAYLOAD}), r"subs\[g\] .*string"),
        (dict(H=PAYLOAD), "H must be .*not the string"),
        (dict(T=PAYLOAD), "T must be .*not the string"),
        (dict(H=([PAYLOAD], [1, -1])), r"H numerator\[0\] is the string"),
    ],
)
def test_to_control_runs_no_string(kwargs, message, tmp_path, monkeypatch):
    pytest.importorskip("control")
    from derivations import to_control

    monkeypatch.chdir(tmp_path)
    args = dict(H=g * T / (z**2 - z + g * T), z=z, T=0.1, subs={g: 1, T: sp.Rational(1, 10)})
    args.update(kwargs)
    with pytest.raises(InvalidTypeError, match=message):
        to_control(**args)
    assert not (tmp_path / "PWNED").exists()


def test_a_symbol_named_like_code_is_never_run(tmp_path, monkeypatch):
    """lambdify prints symbol names as code: only arguments may be left when it runs."""
    monkeypatch.chdir(tmp_path)
    evil = sp.Symbol(PAYLOAD)
    f = sp.RootSum(
        sp.Poly(sp.Symbol("r") ** 2 - sp.Rational(1, 4), sp.Symbol("r")),
        sp.Lambda(sp.Symbol("r"), evil * sp.Symbol("r") ** k),
    )
    with pytest.raises(ValueError, match="give their values in subs"):
        evaluate_sequence(f, k, range(3))
    assert not (tmp_path / "PWNED").exists()


def test_the_errata_rows_run_no_string(tmp_path, monkeypatch):
    from derivations.lab.errata import impulse_response_rows

    monkeypatch.chdir(tmp_path)
    for kwargs in (dict(r=PAYLOAD), dict(x=PAYLOAD)):
        with pytest.raises(InvalidTypeError, match="must be a number, not the string"):
            impulse_response_rows(**{"x": 0.1, "n": 3, **kwargs})
    assert not (tmp_path / "PWNED").exists()


# -- every argument of every core function, one at a time ------------------------------

_s, _w = sp.symbols("s w")
_x = sp.Symbol("x", positive=True)


def _valid_calls():
    """(function, a valid call's arguments): each will get the payload in one argument."""
    import numpy as np

    import derivations as d
    from derivations.presentation import latex
    from derivations.servo_loop import delay, ideal_loop, pole_behaviour, unified_step

    t = np.linspace(0, 1, 11)
    chi = z**2 - z + g * T
    return [
        (d.zoh_discretize, dict(G=1 / _s, s=_s, z=z, T=T, delay=0)),
        (d.closed_loop, dict(C=g, G=T / (z**2 - z), z=z)),
        (d.characteristic_polynomial, dict(C=g, G=T / (z**2 - z), z=z)),
        (d.difference_equation, dict(H=_loop(), z=z, k=k)),
        (d.jury_conditions, dict(poly=chi, z=z)),
        (d.jury_table, dict(poly=chi, z=z)),
        (d.bilinear, dict(poly=chi, z=z, w=_w)),
        (d.routh_array, dict(poly=_w**2 + 2 * _w + 1, w=_w)),
        (d.hurwitz_matrix, dict(poly=_w**2 + 2 * _w + 1, w=_w)),
        (d.hurwitz_minors, dict(poly=_w**2 + 2 * _w + 1, w=_w)),
        (d.hurwitz_conditions, dict(poly=_w**2 + 2 * _w + 1, w=_w)),
        (d.stable_interval, dict(poly=chi, z=z, param=g)),
        (d.is_schur_stable, dict(coefficients=[1, -1, 0.5])),
        (d.inverse_z, dict(F=z / (z - sp.Rational(1, 2)), z=z, k=k)),
        (d.step_response, dict(H=sp.Rational(1, 2) / (z - sp.Rational(1, 2)), z=z, k=k, r=1)),
        (d.evaluate_sequence, dict(f=g * k, k=k, samples=range(2), dps=15, subs={g: 1})),
        (d.step_metrics, dict(t=t, y=1 - np.exp(-5 * t), r=1.0, band=0.05)),
        (delay.report_characteristic_polynomial, dict(d=1, z=z, g=g, T=T)),
        (delay.stable_gain_interval, dict(d=1, z=z, g=g, T=T)),
        (delay.gain_bound_closed_form, dict(d=1, T=T)),
        (ideal_loop.loop_poles, dict(x=0.3, delay=1)),
        (ideal_loop.spectral_radius, dict(x=0.3, delay=1)),
        (ideal_loop.ideal_step, dict(x=0.3, n=5, delay=1, r=1.0)),
        (ideal_loop.metrics_against_gain, dict(xs=[0.3], n=50, delay=1, band=0.05)),
        (pole_behaviour.continuous_equivalent, dict(pole=0.5, T=0.1)),
        (pole_behaviour.damping_and_natural_frequency, dict(pole=0.5, T=0.1)),
        (pole_behaviour.report_loop_polar, dict(x=0.5)),
        (pole_behaviour.settling_samples_bound, dict(x=0.3, band=0.05)),
        (unified_step.unified_step, dict(x=_x, k=k, r=1)),
        (unified_step.unified_step_values, dict(x=0.3, n=5, r=1, dps=20)),
        (unified_step.unified_step_differences, dict(g=g, T=T, k=k)),
        (d.closed_loop, dict(C=([1], [1, 0]), G=([0.1], [1, -1]), z=z)),  # (num, den)
        (d.zoh_discretize, dict(G=([1], [1, 0]), s=_s, z=z, T=T)),
        (latex.polynomial_latex, dict(expr=chi, var=z)),
        (latex.rational_latex, dict(expr=_loop(), var=z)),
    ] + _control_calls()


def _control_calls():
    try:
        import control
    except ImportError:  # pragma: no cover  (the extra is not installed)
        return []
    import derivations as d

    sampled = control.tf([0.1], [1, -1], 0.1)
    return [
        (d.to_control, dict(H=_loop(), z=z, T=0.1, subs={g: 1, T: sp.Rational(1, 10)}, name="x")),
        (d.from_control, dict(sys=sampled, z=z, rationalize=1e-12)),
        (d.closed_loop, dict(C=control.tf([5], [1, 0], 0.1), G=sampled, z=z)),
        (d.zoh_discretize, dict(G=control.tf([1], [1, 0]), s=_s, z=z, T=T)),
    ]


def _loop():
    return g * T / (z**2 - z + g * T)


def _one_argument_each():
    for function, kwargs in _valid_calls():
        for name in kwargs:
            yield pytest.param(function, kwargs, name, id=f"{function.__name__}-{name}")


@pytest.mark.parametrize("function, kwargs, name", list(_one_argument_each()))
def test_a_string_in_any_argument_is_refused_and_never_run(
    function, kwargs, name, tmp_path, monkeypatch
):
    from derivations.errors import ServoZError

    monkeypatch.chdir(tmp_path)
    with pytest.raises(ServoZError) as info:
        function(**{**kwargs, name: PAYLOAD})
    assert isinstance(info.value, (TypeError, ValueError))
    assert not (tmp_path / "PWNED").exists()


@pytest.mark.parametrize(
    "function, kwargs", [pytest.param(f, kw, id=f.__name__) for f, kw in _valid_calls()]
)
def test_the_valid_calls_are_valid(function, kwargs):
    function(**kwargs)  # so that each refusal above is the payload's doing


_BAD_VALUES = {
    "None": None,
    "nan": float("nan"),
    "inf": float("inf"),
    "10^400": 10**400,
    "-1": -1,
    "1j": 1j,
    "list": [1, 2],
    "object": object(),
    "10^-400": sp.Rational(1, 10**400),
    "True": True,
    "sympy-nan": sp.nan,
    "0": 0,
    "1e308": 1e308,
    "2-D array": [[1.0]],
}


@pytest.mark.parametrize("function, kwargs, name", list(_one_argument_each()))
def test_a_bad_value_in_any_argument_is_ours_or_accepted(function, kwargs, name):
    """nan, extremes, wrong types: an error of ours, or an answer -- never numpy's or sympy's."""
    import warnings

    from derivations.errors import ServoZError

    for label, value in _BAD_VALUES.items():
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                function(**{**kwargs, name: value})
        except ServoZError:
            pass
        except Exception as exc:  # pragma: no cover  (the failure's report)
            pytest.fail(f"{name} = {label}: {type(exc).__module__}.{type(exc).__name__}: {exc}")
