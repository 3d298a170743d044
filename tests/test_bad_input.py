"""Bad input fails with a short ValueError/TypeError naming the problem."""

import copy
import pickle

import numpy as np
import pytest
import sympy as sp
from conftest import T, g, k, s, w, z

from derivations import (
    DID_NOT_RISE,
    DID_NOT_SETTLE,
    bilinear,
    characteristic_polynomial,
    closed_loop,
    inverse_z,
    is_schur_stable,
    jury_conditions,
    routh_array,
    stable_interval,
    step_metrics,
    step_response,
    zoh_discretize,
)

Tfree = sp.Symbol("Tfree")  # not declared positive


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        (dict(T=-0.1), ValueError, "must be positive"),
        (dict(T=0), ValueError, "must be positive"),
        (dict(T=Tfree), ValueError, "not known to be positive"),
        (dict(T=sp.nan), ValueError, "non-finite"),
        (dict(T=float("inf")), ValueError, "non-finite"),
        (dict(delay=-1), ValueError, "non-negative integer"),
        (dict(delay=1.5), TypeError, "non-negative integer"),
        (dict(delay="1"), TypeError, "non-negative integer"),
        (dict(G=s**2 / (s + 1)), ValueError, "improper"),
        (dict(G=sp.sin(s) / s), ValueError, "not a rational function"),
        # exp(-T s/3) is a fractional delay, accepted since issue 21 (test_fractional_delay);
        # a symbolic L that is not written (d + lam) T is still refused
        (dict(G=sp.exp(-sp.Symbol("L", positive=True) * s) / s), ValueError, "delay_fraction"),
        (dict(G=1 / z), ValueError, "must be a function of s"),
        (dict(G="1/s"), TypeError, "string"),
        (dict(G=1 / (s + sp.oo)), ValueError, "non-finite"),
    ],
)
def test_zoh_bad_input(kwargs, error, message):
    args = dict(G=1 / s, s=s, z=z, T=T, delay=0)
    args.update(kwargs)
    with pytest.raises(error, match=message):
        zoh_discretize(**args)


def test_wrong_variable_is_named():
    with pytest.raises(ValueError, match="does not contain the variable z .*w.*wrong variable"):
        jury_conditions(w**2 - w + sp.Rational(1, 2), z)
    with pytest.raises(ValueError, match="wrong variable"):
        stable_interval(w**2 - w + g * T, z, g)
    with pytest.raises(ValueError, match="wrong variable"):
        routh_array(z**2 + 1, w)


def test_not_a_polynomial():
    with pytest.raises(ValueError, match="not a polynomial"):
        jury_conditions(1 / z + 1, z)
    with pytest.raises(ValueError, match="not a polynomial in the parameter"):
        stable_interval(z**2 + sp.exp(g), z, g)


def test_symbol_arguments_must_be_symbols():
    with pytest.raises(TypeError, match="must be a SymPy Symbol"):
        inverse_z(z / (z - 1), "z", k)


def test_stable_interval_other_symbols_not_scalable():
    a = sp.Symbol("a", positive=True)
    with pytest.raises(ValueError, match="other than through"):
        stable_interval(z**2 - a * z + g, z, g)


def test_bilinear_unknown_mapping():
    with pytest.raises(ValueError, match="mapping must be one of"):
        bilinear(z**2 - z + 1, z, w, mapping="tustin")


def test_closed_loop_without_loop():
    with pytest.raises(ValueError, match="zero"):
        closed_loop(0, T / (z - 1), z)


def test_step_response_not_rational():
    with pytest.raises(ValueError, match="not a rational function"):
        step_response(sp.exp(z), z, k)


# ---------------------------------------------------------------------------
# issue 12: the library's arguments -- every refusal names the argument
# ---------------------------------------------------------------------------

x = sp.Symbol("x")
half = sp.Rational(1, 2)


@pytest.mark.parametrize(
    "G, error, message",
    [
        (sp.exp(s) / (s + 1), ValueError, "time advance.*not causal"),
        (sp.exp(2 * T * s) / s, ValueError, "time advance.*not causal"),
        (1 / (x + 1), ValueError, "G = 1/\\(x \\+ 1\\) does not contain the variable s.*wrong"),
        (x / (x**2 + 1), ValueError, "does not contain the variable s"),
        (None, TypeError, "G must be a SymPy expression"),
        ([1, 2], TypeError, "G must be a SymPy expression"),
        (b"1/s", TypeError, "G must be"),
        (1 / (s + sp.nan), ValueError, "non-finite"),
        (sp.Symbol("s", positive=True) / 1, ValueError, "named s that is not the variable"),
    ],
)
def test_zoh_refuses_plants_that_are_not_transfer_functions_in_s(G, error, message):
    with pytest.raises(error, match=message):
        zoh_discretize(G, s, z, T)


@pytest.mark.parametrize("G", [sp.Integer(3), g, 2 * g * T, sp.Poly(1, s).as_expr() * g])
def test_zoh_accepts_a_constant_gain(G):
    assert sp.simplify(zoh_discretize(G, s, z, T) - G) == 0


def test_a_poly_is_accepted_where_an_expression_is():
    assert zoh_discretize(1 / s, s, z, T) == T / (z - 1)
    assert stable_interval(sp.Poly(z**2 - z + g * T, z), z, g) == sp.Interval.open(0, 1 / T)
    assert len(jury_conditions(sp.Poly(z**2 - z + half, z), z)) == 3
    assert routh_array(sp.Poly(w**2 + 2 * w + 1, w), w)[0] == [1, 1]
    assert bilinear(sp.Poly(z - half, z), z, w) == bilinear(z - half, z, w)


@pytest.mark.parametrize(
    "args, error, message",
    [
        ((1 / (s - 1), z, k), ValueError, "F = 1/\\(s - 1\\) does not contain the variable z"),
        ((z / (z - half), z, z), ValueError, "k must be a symbol other than z"),
        ((z / (z - half), "z", k), TypeError, "z must be a SymPy Symbol"),
        ((z / (z - half), z, "k"), TypeError, "k must be a SymPy Symbol"),
        (("z/(z-1)", z, k), TypeError, "string"),
        ((z**2 / (z - 1), z, k), ValueError, "improper"),
        ((k * z / (z - 1), z, k), ValueError, "contains the sample index"),
        ((sp.sin(z), z, k), ValueError, "not a rational function"),
        ((z / (z - sp.nan), z, k), ValueError, "non-finite"),
    ],
)
def test_inverse_z_bad_input(args, error, message):
    with pytest.raises(error, match=message):
        inverse_z(*args)


def test_inverse_z_bad_form():
    with pytest.raises(ValueError, match="form must be one of"):
        inverse_z(z / (z - half), z, k, form="closed")


def test_inverse_z_of_a_constant_is_an_impulse():
    assert inverse_z(3 * g, z, k) == 3 * g * sp.KroneckerDelta(0, k)


def test_a_namesake_symbol_is_explained():
    z_real = sp.Symbol("z", real=True)
    with pytest.raises(ValueError, match="named z with other assumptions"):
        jury_conditions(z_real**2 - half, z)


# -- step_metrics and its verdicts ---------------------------------------------

_t = np.linspace(0.0, 10.0, 101)
_y = 1 - np.exp(-_t)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        (dict(final=float("nan")), ValueError, "final must be a finite number"),
        (dict(final=float("inf")), ValueError, "final must be a finite number"),
        (dict(final="1"), TypeError, "final must be a number, not the string"),
        (dict(final=[1.0]), TypeError, "final must be a number"),
        (dict(r=float("nan")), ValueError, "reference r must be a finite number"),
        (dict(r="1"), TypeError, "reference r must be a number, not the string"),
        (dict(r=None), TypeError, "reference r must be a number"),
        (dict(r=[1.0, 2.0]), TypeError, "reference r must be a number"),
        (dict(r=np.array([1.0, 2.0])), TypeError, "reference r must be a single number"),
        (dict(r=sp.I), ValueError, "reference r must be a finite real number"),
        (dict(r=g), ValueError, "reference r must be a finite real number"),
        (dict(r=True), TypeError, "reference r must be a number"),
        (dict(band="0.05"), TypeError, "band must be a number, not the string"),
        (dict(band=0), ValueError, "band must be between 0 and 1"),
        (dict(band=1.5), ValueError, "band must be between 0 and 1"),
        (dict(band=float("nan")), ValueError, "band must be a finite number"),
        (dict(t=_t[::-1]), ValueError, "t must be strictly increasing"),
        (dict(t=_t[:-1]), ValueError, "equal length"),
        (dict(y=np.full(101, np.nan)), ValueError, "finite"),
        (dict(t=_t[:1], y=_y[:1]), ValueError, "at least two samples"),
        (dict(convention="scipy"), ValueError, "convention must be"),
    ],
)
def test_step_metrics_bad_input(kwargs, error, message):
    args = dict(t=_t, y=_y, r=1.0)
    args.update(kwargs)
    with pytest.raises(error, match=message):
        step_metrics(**args)


@pytest.mark.parametrize("r", [1, 1.0, np.float64(1), np.array(1.0), sp.Integer(1), sp.Float(1)])
def test_step_metrics_takes_any_real_number_type(r):
    assert step_metrics(_t, _y, r) == step_metrics(_t, _y, 1.0)


@pytest.mark.parametrize(
    "use",
    [
        lambda v: v * 2,
        lambda v: 2 * v,
        lambda v: v + 1.0,
        lambda v: 1.0 + v,
        lambda v: v - 1,
        lambda v: v / 2,
        lambda v: -v,
        lambda v: abs(v),
        lambda v: float(v),
        lambda v: int(v),
        lambda v: round(v),
        lambda v: v < 1.0,
        lambda v: max(1.0, v),
        lambda v: np.array([1.0, v]),
        lambda v: np.asarray(v, dtype=float),
        lambda v: np.mean([1.0, v]),
    ],
)
def test_arithmetic_on_a_verdict_fails_loudly(use):
    for verdict in (DID_NOT_SETTLE, DID_NOT_RISE):
        with pytest.raises(TypeError, match="is a verdict, not a number"):
            use(verdict)


def test_a_verdict_still_prints_and_compares():
    assert f"{DID_NOT_SETTLE}" == "did not settle" == DID_NOT_SETTLE
    assert f"{DID_NOT_RISE:>20}" == f"{'did not reach 90 %':>20}"
    assert copy.deepcopy(DID_NOT_SETTLE) is DID_NOT_SETTLE
    assert pickle.loads(pickle.dumps(DID_NOT_SETTLE)) == DID_NOT_SETTLE


# -- Routh, Jury, Schur: numbers, never strings ----------------------------------


@pytest.mark.parametrize(
    "epsilon, error, message",
    [
        (0, ValueError, "epsilon must be a positive Symbol"),
        (-1, ValueError, "epsilon must be a positive Symbol"),
        (sp.Symbol("e"), ValueError, "epsilon must be a positive Symbol"),
        ("0.1", TypeError, "epsilon must be .*not the string"),
        (sp.nan, ValueError, "non-finite"),
    ],
)
def test_routh_epsilon_must_be_positive(epsilon, error, message):
    with pytest.raises(error, match=message):
        routh_array(w**4 + w**3 + 2 * w**2 + 2 * w + 1, w, epsilon=epsilon)


@pytest.mark.parametrize(
    "coefficients, error, message",
    [
        ([float("nan"), 1], ValueError, "coefficients\\[0\\].*non-finite"),
        ([1, float("inf")], ValueError, "coefficients\\[1\\].*non-finite"),
        (["1", "0.5"], TypeError, "coefficients\\[0\\].*strings are never evaluated"),
        ([1, "__import__('os').system('true')"], TypeError, "strings are never evaluated"),
        ("1, 0.5", TypeError, "must be a sequence of numbers"),
        (5, TypeError, "must be a sequence of numbers"),
        ([], ValueError, "the polynomial is zero"),
        ([0, 0], ValueError, "the polynomial is zero"),
        ([1, None], TypeError, "coefficients\\[1\\]"),
        ([1, g], (TypeError, ValueError), "coefficients\\[1\\]"),
    ],
)
def test_is_schur_stable_bad_input(coefficients, error, message):
    with pytest.raises(error, match=message):
        is_schur_stable(coefficients)


@pytest.mark.parametrize(
    "call, error, message",
    [
        (lambda: jury_conditions("z**2 - 1/2", z), TypeError, "poly must be .*string"),
        (lambda: jury_conditions(sp.Integer(3), z), ValueError, "does not contain the variable"),
        (lambda: jury_conditions(z**2 + sp.nan, z), ValueError, "non-finite"),
        (lambda: stable_interval(z**2 - z + g * T, z, z), ValueError, "other than z"),
        (lambda: stable_interval(z**2 - z + g * T, z, "g"), TypeError, "param must be"),
        (lambda: stable_interval(z**2 - sp.I * z + g, z, g), ValueError, "complex coefficients"),
        (lambda: stable_interval(z**2 - z + sp.sqrt(g), z, g), ValueError, "not a polynomial"),
        (lambda: bilinear("z - 1/2", z, w), TypeError, "string"),
        (lambda: bilinear(z - half, z, z), ValueError, "w"),
        (lambda: closed_loop("g", T / (z - 1), z), TypeError, "C must be .*string"),
        (lambda: closed_loop(g, T / (z - 1), "z"), TypeError, "z must be a SymPy Symbol"),
        (lambda: closed_loop(g, sp.sin(z), z), ValueError, "not a rational function"),
        (lambda: characteristic_polynomial(g, 1 / (z - z), z), ValueError, "non-finite|zero"),
        (lambda: step_response(z / (z - 1), z, z), ValueError, "other than z"),
        (lambda: step_response(1 / (s - 1), z, k), ValueError, "does not contain the variable z"),
    ],
)
def test_core_functions_name_the_bad_argument(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_the_internal_certifiers_never_read_strings():
    from derivations._constants import certified_polynomial_signs
    from derivations._root_separation import certified_simple_roots

    with pytest.raises(TypeError, match=r"coefficients\[0\].*not the string"):
        certified_simple_roots(["1", "2", "1"])
    with pytest.raises(TypeError, match=r"coefficients\[0\].*not the string"):
        certified_polynomial_signs(["1"], [1])


# ---------------------------------------------------------------------------
# issue 23 (items 1 and 4) and issue 24 (item 1): the one door for user values
# ---------------------------------------------------------------------------

import sys  # noqa: E402

import derivations.errors as errors  # noqa: E402
from derivations import evaluate_sequence  # noqa: E402
from derivations.servo_loop.delay import report_characteristic_polynomial  # noqa: E402
from derivations.servo_loop.ideal_loop import (  # noqa: E402
    ideal_step,
    loop_poles,
    metrics_against_gain,
)
from derivations.servo_loop.pole_behaviour import settling_samples_bound  # noqa: E402
from derivations.servo_loop.unified_step import unified_step_values  # noqa: E402

control = pytest.importorskip("control")
spc = pytest.importorskip("sympy.physics.control")


def _refused(call, error, message):
    """The refusal is ours (a class of derivations.errors), names the cause, and is not deeper."""
    with pytest.raises(error, match=message) as info:
        call()
    assert type(info.value).__module__ == "derivations.errors", type(info.value)
    return info.value


_loop = g * T / (z**2 - z + g * T)
_numbers = {g: 1, T: sp.Rational(1, 10)}
_IA, _IT = errors.InvalidArgumentError, errors.InvalidTypeError


@pytest.mark.parametrize(
    "call, error, message",
    [
        # evaluate_sequence: subs, dps, samples
        (lambda: evaluate_sequence(k, k, range(3), subs=[(g, 1)]), _IT, "subs must be a dict"),
        (lambda: evaluate_sequence(k, k, range(3), subs={1: 2}), _IT, "subs key 1 must be"),
        (lambda: evaluate_sequence(g * k, k, range(3), subs={g: float("nan")}), _IA, r"subs\[g\]"),
        (lambda: evaluate_sequence(k, k, range(3), dps=0), _IA, "dps must be"),
        (lambda: evaluate_sequence(k, k, range(3), dps=10**6), _IA, "dps must be .* 10000"),
        (lambda: evaluate_sequence(k, k, range(3), dps=True), _IA, "dps must be"),
        (lambda: evaluate_sequence(k, k, 5), _IT, "samples must be an iterable"),
        (lambda: evaluate_sequence(k, k, [1.5]), _IT, r"samples\[0\] must be an integer"),
        (lambda: evaluate_sequence(k, k, [-1]), _IA, r"samples\[0\] must be an integer from 0"),
        (lambda: evaluate_sequence(k, k, range(10**7)), _IA, "samples holds more than"),
        (
            lambda: evaluate_sequence(g * k, k, range(2), subs={sp.Symbol("g"): 1}),
            _IA,
            "key named g, but it is another symbol",
        ),
        # to_control: numbers float64 cannot hold
        (lambda: _to_control(10**400 / (z - 1)), _IA, "numerator coefficient of z\\^0 .*overflows"),
        (lambda: _to_control(sp.Rational(1, 10**400) / (z - half)), _IA, "underflows float64"),
        (
            lambda: _to_control(z**2 / (z**2 + sp.Rational(1, 10**400))),
            _IA,
            "denominator coefficient of z\\^0 .*under",
        ),
        (lambda: _to_control(sp.I / (z - 1)), _IA, "numerator coefficient .* is complex"),
        (lambda: _to_control((1 + sp.I * z) / (z**2 - half)), _IA, "z\\^1 .* is complex"),
        (lambda: _to_control(1 / (z - half), T=10**400), _IA, "T = .* overflows"),
        (lambda: _to_control(1 / (z - half), T=g), _IA, "T = g must be a number"),
        (lambda: _to_control(1 / (z - half), name=5), _IT, "name must be a str"),
        (lambda: _to_control(_loop, subs="g=1"), _IT, "subs must be a dict"),
        (lambda: _to_control(_loop, subs={sp.Symbol("g"): 1, T: 1}), _IA, "another symbol"),
        # to_control: a python-control system as H
        (lambda: _to_control(control.tf([1], [1, -0.5], 0.1), T=0.2), _IA, "dt = 1/10 .*T = 1/5"),
        (lambda: _to_control(control.tf([1], [1, 1])), _IA, "H is a continuous-time"),
        (lambda: _to_control(control.tf([1], [1, 1], True)), _IA, "unspecified sampling period"),
        # closed_loop, characteristic_polynomial: ill-posed loops and neighbours' inputs
        (lambda: closed_loop(-1, 1, z), errors.IllPosedLoopError, "ill-posed"),
        (lambda: characteristic_polynomial(-1, 1, z), errors.IllPosedLoopError, "ill-posed"),
        (lambda: closed_loop(1 - z, 1 / (z - 1), z), errors.IllPosedLoopError, "1 \\+ C\\*G"),
        (
            lambda: closed_loop(control.tf(2, 1, 0.2), control.tf([1], [1, -1], 0.1), z),
            _IA,
            "C is sampled with dt = 1/5 but G with dt = 1/10",
        ),
        (lambda: closed_loop(2, control.tf(1, [1, 1]), z), _IA, "G is a continuous-time"),
        (lambda: closed_loop(([1], [0]), 1 / z, z), _IA, "C has a zero denominator"),
        (lambda: closed_loop(([1, "2"], [1]), 1 / z, z), _IT, r"C numerator\[1\] is the string"),
        (lambda: closed_loop(([z], [1, 1]), 1 / z, z), _IA, r"C numerator\[0\] = z contains z"),
        (
            lambda: closed_loop((np.ones((2, 2)), [1]), 1 / z, z),
            _IA,
            "C: the numerator must be a 1-D",
        ),
        (lambda: closed_loop(([], [1]), 1 / z, z), _IA, "C: the numerator has no coefficients"),
        (lambda: closed_loop(([None], [1]), 1 / z, z), _IT, r"C numerator\[0\] must be a number"),
        (lambda: closed_loop(([1], "z - 1"), 1 / z, z), _IT, "C must be a SymPy expression"),
        (
            lambda: closed_loop(control.ss([[0.5]], [[1]], [[1]], [[0]], 0.1), 1 / z, z),
            _IT,
            "C is a python-control StateSpace.*ss2tf",
        ),
        (
            lambda: closed_loop(control.tf([[[1], [1]]], [[[1, 1], [1, 2]]], 0.1), 1 / z, z),
            _IA,
            "C must be SISO",
        ),
        # sympy.physics.control: the variable must match
        (
            lambda: step_response(spc.TransferFunction(1, s + 1, s), z, k),
            _IA,
            "H is a sympy .* in s, not in z",
        ),
        (
            lambda: step_response(spc.TransferFunction(1, _zr - half, _zr), z, k),
            _IA,
            "assumptions differ",
        ),
        (
            lambda: inverse_z(spc.TransferFunctionMatrix([[spc.TransferFunction(1, z, z)]]), z, k),
            _IT,
            "F is a sympy.physics.control TransferFunctionMatrix",
        ),
        # zoh_discretize
        (lambda: zoh_discretize(1 / s, s, s, T), _IA, "z and s are the same symbol"),
        (lambda: zoh_discretize(control.tf(1, [1, 0], 0.1), s, z, T), _IA, "G is a sampled"),
        (lambda: zoh_discretize(1 / s, s, z, T, delay=10**9), _IA, "delay = 1000000000 .*limit"),
        # stable_interval over an integer parameter
        (lambda: stable_interval(z**2 - z + _n / 10, z, _n), _IA, "param n is declared integer"),
        # the report's loop helpers: nan, extremes, runaway sizes
        (lambda: loop_poles(float("nan")), _IA, "x must be a finite number"),
        (lambda: loop_poles("0.3"), _IT, "x must be a number, not the string"),
        (lambda: loop_poles(0.3, delay=10**6), _IA, "delay = 1000000 samples is beyond"),
        (lambda: ideal_step(0.3, 10**9), _IA, "n must be an integer from 0 to 100000"),
        (lambda: ideal_step(0.3, 3.5), _IT, "n must be an integer"),
        (lambda: ideal_step(1e308, 5), _IA, "overflows float64 at sample 3"),
        (lambda: ideal_step(float("nan"), 3), _IA, "x must be a finite number"),
        (lambda: ideal_step(0.3, 3, r="1"), _IT, "r must be a number, not the string"),
        (lambda: settling_samples_bound(1e-320), _IA, "x = gT = .* so small"),
        (lambda: settling_samples_bound(float("nan")), _IA, "x must be a finite number"),
        (lambda: unified_step_values(0.3, 5, dps=0), _IA, "dps must be"),
        (lambda: unified_step_values(0.3, 10**9), _IA, "n must be an integer from 0"),
        (lambda: unified_step_values(1e308, 5), _IA, "θ\\(3\\) overflows float64"),
        (lambda: unified_step_values(float("inf"), 5), _IA, "x contains a non-finite"),
        (lambda: metrics_against_gain(["0.3"]), _IT, r"xs\[0\] must be a number, not the string"),
        (lambda: metrics_against_gain([0.3], n=10**9), _IA, "n must be an integer from 1"),
        (lambda: metrics_against_gain("0.3"), _IT, "xs must be a sequence"),
        (lambda: report_characteristic_polynomial(1, "z", g, T), _IT, "z must be a SymPy Symbol"),
        (lambda: report_characteristic_polynomial(10**9, z, g, T), _IA, "d = 1000000000 samples"),
        # degrees beyond MAX_DEGREE: refused before anything is expanded
        (lambda: closed_loop(1, z ** -(10**6), z), _IA, "G holds .*beyond the limit of 1000"),
        (lambda: inverse_z(z ** -(10**5), z, k), _IA, "F holds .*beyond the limit"),
        (lambda: jury_conditions((z - half) ** 5000, z), _IA, "poly holds .*beyond the limit"),
        (lambda: step_response(([1], [1] + [0] * 1001), z, k), _IA, "1002 coefficients"),
        (lambda: zoh_discretize(s ** -(10**6), s, z, T), _IA, "G holds .*beyond the limit"),
        # step_metrics: arrays of numbers, never strings
        (lambda: step_metrics(["0", "1"], [0, 1], 1), _IT, r"t\[0\] is the string"),
        (
            lambda: step_metrics([0, 1], "01", 1),
            _IT,
            "y must be an array of numbers, not the string",
        ),
        (lambda: step_metrics([0, 1], [0, 1j], 1), _IA, "y must be real"),
        (lambda: step_metrics([0, 1], [None, 1], 1), _IT, r"y\[0\] must be a number"),
        # from_control
        (lambda: _from_control(control.tf(1, [1, 1])), _IA, "sys is a continuous-time"),
        (lambda: _from_control(control.tf(1, [1, 1], True)), _IA, "unspecified sampling period"),
        (lambda: _from_control(control.tf(1, [1, 1], 0.1), rationalize=0), _IA, "rationalize must"),
        (lambda: _from_control("1/(z+1)"), _IT, "sys must be a control.TransferFunction"),
    ],
)
def test_the_door_refuses_with_our_error_naming_the_cause(call, error, message):
    _refused(call, error, message)


_zr = sp.Symbol("z", real=True)
_n = sp.Symbol("n", integer=True)


def _to_control(H, T=0.1, subs=None, name=None):
    from derivations import to_control

    return to_control(H, z, T, subs=subs, name=name)


def _from_control(sys, **kwargs):
    from derivations import from_control

    return from_control(sys, z, **kwargs)


def test_to_control_without_python_control_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "control", None)  # import control -> ImportError
    error = _refused(
        lambda: _to_control(1 / (z - half)), errors.MissingDependencyError, r"servo-z\[control\]"
    )
    assert isinstance(error, ImportError)


def test_the_notebook_helpers_without_ipython_name_the_extra(monkeypatch):
    from derivations.presentation import notebook

    for name in ("IPython", "IPython.display"):
        monkeypatch.setitem(sys.modules, name, None)
    _refused(lambda: notebook.table(["a"], [[1]]), errors.MissingDependencyError, "notebook")
    _refused(notebook.setup, errors.MissingDependencyError, r"servo-z\[notebook\]")


def test_hurwitz_conditions_normalise_a_negative_leading_coefficient():
    from derivations import hurwitz_conditions

    stable = sp.expand(-(w + 1) * (w + 2) * (w + 3))
    assert all(c == sp.true for c in hurwitz_conditions(stable, w))
    assert hurwitz_conditions(stable, w) == hurwitz_conditions(-stable, w)


def test_the_report_loop_helpers_stay_right_at_the_extremes():
    assert settling_samples_bound(1e-17) == pytest.approx(-np.log(0.05) / 1e-17 - 1, rel=1e-9)
    assert 0 < settling_samples_bound(0.25000000000000006) < 100
    assert 0 < settling_samples_bound(0.24999999999999997) < 100
    for x in (5e-324, 1e-200, 1e150):  # the formula far from x = 1 against the recursion
        n = 4
        assert unified_step_values(x, n) == pytest.approx(ideal_step(x, n - 1).tolist(), rel=1e-12)
