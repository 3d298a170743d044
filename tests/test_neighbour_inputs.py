"""Transfer functions from the neighbours (issue 24, item 1).

Every public function that takes a transfer function also takes a
python-control ``TransferFunction``, a ``sympy.physics.control`` transfer
function and ``(num, den)`` coefficients (lists or numpy arrays, descending
powers): each gives the same exact result as the SymPy expression.
"""

import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from conftest import T, k, s, z

from derivations import (
    characteristic_polynomial,
    closed_loop,
    difference_equation,
    from_control,
    inverse_z,
    step_response,
    to_control,
    zoh_discretize,
)

control = pytest.importorskip("control")
spc = pytest.importorskip("sympy.physics.control")

R = sp.Rational
PLANT = 2 / (s * (s + 4))  # a motor: integrator and a time constant
PLANT_FORMS = [
    pytest.param(control.tf([2], [1, 4, 0]), id="python-control"),
    pytest.param(spc.TransferFunction(2, s * (s + 4), s), id="sympy.physics.control"),
    pytest.param(([2], [1, 4, 0]), id="lists"),
    pytest.param((np.array([2.0]), np.array([1.0, 4.0, 0.0])), id="numpy"),
    pytest.param(
        spc.Series(spc.TransferFunction(2, s, s), spc.TransferFunction(1, s + 4, s)), id="Series"
    ),
]


@pytest.mark.parametrize("G", PLANT_FORMS)
def test_zoh_discretize_takes_every_form_of_the_plant(G):
    expected = zoh_discretize(PLANT, s, z, T)
    assert sp.simplify(zoh_discretize(G, s, z, T) - expected) == 0


LOOP_G = R(1, 10) / (z - 1)  # T/(z - 1) with T = 0.1
LOOP_FORMS = [
    pytest.param(control.tf([0.1], [1, -1], 0.1), id="python-control"),
    pytest.param(spc.TransferFunction(R(1, 10), z - 1, z), id="sympy.physics.control"),
    pytest.param(([0.1], [1, -1]), id="lists"),
    pytest.param((np.array([0.1]), np.array([1.0, -1.0])), id="numpy"),
]


@pytest.mark.parametrize("G", LOOP_FORMS)
def test_the_loop_functions_take_every_form(G):
    C = 5 / z  # one sample of delay, gain 5: the report's loop at gT = 1/2
    assert sp.simplify(closed_loop(C, G, z) - closed_loop(C, LOOP_G, z)) == 0
    assert characteristic_polynomial(C, G, z) == characteristic_polynomial(C, LOOP_G, z)
    assert characteristic_polynomial(C, G, z) == z**2 - z + R(1, 2)


@pytest.mark.parametrize("H", LOOP_FORMS)
def test_sequences_and_difference_equations_take_every_form(H):
    assert sp.simplify(step_response(H, z, k) - step_response(LOOP_G, z, k)) == 0
    assert sp.simplify(inverse_z(H, z, k) - inverse_z(LOOP_G, z, k)) == 0
    assert difference_equation(H, z, k) == difference_equation(LOOP_G, z, k)


def test_both_controller_and_plant_from_python_control():
    C = control.tf([5], [1, 0], 0.1)
    G = control.tf([0.1], [1, -1], 0.1)
    assert characteristic_polynomial(C, G, z) == z**2 - z + R(1, 2)


@pytest.mark.parametrize("H", LOOP_FORMS)
def test_to_control_takes_every_form(H):
    sys_ = to_control(H, z, 0.1)
    assert sys_.dt == 0.1
    assert sys_.num[0][0].tolist() == [0.1] and sys_.den[0][0].tolist() == [1.0, -1.0]


def test_from_control_returns_the_expression_and_its_period():
    back = from_control(control.tf([0.1], [1, -0.9], 0.05), z)
    assert back.expr == R(1, 10) / (z - R(9, 10)) and back.dt == R(1, 20)
    H, dt = back  # a named tuple
    assert (H, dt) == (back.expr, back.dt)


def test_from_control_recovers_simple_rationals_within_the_tolerance():
    H = R(1, 3) / (z**2 - z + R(2, 7))
    system = to_control(H, z, 0.1)
    assert from_control(system, z).expr != H  # the decimals as printed
    assert from_control(system, z, rationalize=1e-12).expr == H
    assert from_control(system, z, rationalize=1e-12).dt == R(1, 10)


def test_floats_are_read_as_the_decimals_they_print():
    assert closed_loop(1, ([0.1], [1, -0.7]), z) == R(1, 10) / (z - R(3, 5))


def test_symbolic_coefficients_in_a_pair():
    g = sp.Symbol("g", positive=True)
    assert characteristic_polynomial(g, ([T], [1, -1, 0]), z) == T * g + z**2 - z


def test_expressions_do_not_load_the_neighbours():
    code = (
        "import sys, sympy as sp; from derivations import zoh_discretize, closed_loop; "
        "s, z = sp.symbols('s z'); zoh_discretize(1/s, s, z, sp.Rational(1, 10)); "
        "closed_loop(1, ([1], [1, -0.5]), z); "
        "print(*[m for m in ('control', 'sympy.physics.control', 'scipy') if m in sys.modules])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_a_sympy_feedback_is_the_closed_loop():
    C, G = spc.TransferFunction(5, z, z), spc.TransferFunction(R(1, 10), z - 1, z)
    loop = spc.Feedback(spc.Series(C, G), spc.TransferFunction(1, 1, z))
    H = closed_loop(5 / z, LOOP_G, z)
    assert sp.simplify(step_response(loop, z, k) - step_response(H, z, k)) == 0
