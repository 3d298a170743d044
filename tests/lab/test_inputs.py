"""The hardware loop under a ramp and a load (derivations.lab.inputs).

References: the linear loop's exact ramp response and load response
(``derivations.response`` of the closed loop, inverse z-transform), the
steady errors of ``steady_state_error``/``disturbance_offset`` (final-value
theorem), and ``simulate`` itself for a constant reference.
"""

import numpy as np
import pytest
import sympy as sp
from conftest import k, z
from hypothesis import given
from hypothesis import strategies as st

from derivations import (
    InvalidArgumentError,
    InvalidTypeError,
    ServoModel,
    bundled_runs,
    disturbance_offset,
    evaluate_sequence,
    response,
    simulate,
    steady_state_error,
)
from derivations.lab.inputs import VoltageSegment, constant_voltage_segments, simulate_inputs

R = sp.Rational
LINEAR = ServoModel(volts_per_degree=1 / 36, motor_rate=45.0)  # K_c K_m = 1.25 1/s


def _loop(gain, period):
    x = R(str(gain)) * R(1, 36) * 45 * R(str(period))  # g K_c K_m T
    return x, x / (z**2 - z + x)


@given(st.sampled_from([0.5, 1.0, 2.0, 3.0]), st.sampled_from([0.1, 0.2]))
def test_linear_ramp_is_the_exact_ramp_response(gain, period):
    omega, n = 12.0, 40
    sim = simulate_inputs(LINEAR, gain, period, omega * period * np.arange(n))
    _, H = _loop(gain, period)
    exact = response(H, z, k, "ramp") * R(12) * R(str(period))
    values = np.array([float(v) for v in evaluate_sequence(exact, k, range(n))])
    assert np.max(np.abs(sim.angle - values)) < 1e-9


def test_ramp_error_tends_to_omega_over_loop_gain():
    gain, period, omega, n = 2.0, 0.1, 12.0, 400
    sim = simulate_inputs(LINEAR, gain, period, omega * period * np.arange(n))
    error = omega * period * np.arange(n) - sim.angle
    T, g = R(1, 10), R(2)
    e_ramp = steady_state_error(g * R(1, 36), 45 * T / (z * (z - 1)), z, T, "ramp")
    assert error[-1] == pytest.approx(omega * float(e_ramp), abs=1e-9)
    assert error[-1] == pytest.approx(omega / LINEAR.loop_gain(gain), abs=1e-9)


def test_load_response_and_offset():
    gain, period, w, n = 1.5, 0.1, -0.2, 300
    sim = simulate_inputs(LINEAR, gain, period, np.zeros(n), load=np.full(n, w))
    T, g = R(1, 10), R(3, 2)
    C, G, Gw = g * R(1, 36), 45 * T / (z * (z - 1)), 45 * T / (z - 1)
    Hw = Gw / (1 + C * G)
    exact = response(Hw, z, k, "step") * R(str(w))
    values = np.array([float(v) for v in evaluate_sequence(exact, k, range(n))])
    assert np.max(np.abs(sim.angle - values)) < 1e-9
    offset = disturbance_offset(C, G, z, disturbance_path=Gw, magnitude=R(str(w)))
    assert sim.angle[-1] == pytest.approx(float(offset), abs=1e-9)
    assert float(offset) == pytest.approx(w / (gain / 36))


def test_constant_reference_is_simulate():
    model = ServoModel(
        volts_per_degree=0.0278,
        motor_rate=59.8,
        voltage_limits=(-5.0, 4.9),
        voltage_step=0.01,
        angle_step=0.06,
    )
    for gain, period in ((1.0, 0.1), (2.1, 0.5)):
        sim = simulate(model, gain, period, 60.0, 59 * period)
        mine = simulate_inputs(model, gain, period, np.full(60, 60.0))
        assert np.array_equal(sim.angle, mine.angle) and np.array_equal(sim.voltage, mine.voltage)


def test_saturation_caps_the_speed():
    model = ServoModel(volts_per_degree=1 / 36, motor_rate=60.0, voltage_limits=(-5.0, 4.9))
    fast = 1.5 * 60.0 * 4.9  # faster than the motor can turn at the highest voltage
    sim = simulate_inputs(model, 1.0, 0.1, fast * 0.1 * np.arange(200))
    assert np.all(sim.voltage <= 4.9) and sim.voltage[-1] == 4.9
    speed = np.diff(sim.angle[-20:]) / 0.1
    assert np.allclose(speed, 60.0 * 4.9)


def test_segments_of_the_bundled_runs():
    runs = bundled_runs()
    table7 = constant_voltage_segments(runs[5])
    assert all(isinstance(s, VoltageSegment) for s in table7)
    assert max(s.rows for s in table7) == 2  # no long constant-speed stretch
    saturated = [s for s in table7 if s.voltage in (4.9, -5.0) and not np.isnan(s.speed)]
    assert saturated and all(abs(s.speed / s.voltage - 59.8) < 1.5 for s in saturated)
    table3 = constant_voltage_segments(runs[1], min_rows=3)
    assert [(s.start, s.rows, s.voltage) for s in table3] == [(24, 7, 0.01), (21, 3, 0.02)]


def test_segment_at_the_end_has_no_speed():
    class Run:
        time = np.arange(4) * 0.1
        voltage = np.array([0.0, 1.0, 1.0, 1.0])
        angle = np.zeros(4)

    (seg,) = constant_voltage_segments(Run())
    assert seg.rows == 3 and np.isnan(seg.speed)


def test_bad_input():
    with pytest.raises(InvalidTypeError):
        simulate_inputs("model", 1.0, 0.1, [0.0])
    with pytest.raises(InvalidArgumentError):
        simulate_inputs(LINEAR, 1.0, 0.1, [])
    with pytest.raises(InvalidArgumentError):
        simulate_inputs(LINEAR, 1.0, 0.1, [0.0, np.nan])
    with pytest.raises(InvalidArgumentError):
        simulate_inputs(LINEAR, 1.0, 0.1, [0.0, 1.0], load=[0.0])
    with pytest.raises(InvalidTypeError):
        simulate_inputs(LINEAR, 1.0, 0.1, ["a", object()])
    with pytest.raises(InvalidArgumentError):
        constant_voltage_segments(bundled_runs()[0], min_rows=0)
