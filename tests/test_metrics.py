"""step_metrics: definitions, python-control's step_info conventions, verdicts."""

import control as ct
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from derivations import DID_NOT_RISE, DID_NOT_SETTLE, step_metrics


def _report_loop_response(gT, n=80):
    y = np.zeros(n)
    for i in range(2, n):  # y(k) = y(k-1) + gT (1 - y(k-2))
        y[i] = y[i - 1] + gT * (1 - y[i - 2])
    return np.arange(n) * 0.1, y


def test_definitions_on_a_hand_example():
    t = [0, 1, 2, 3, 4, 5, 6]
    y = [0, 0.05, 0.5, 0.92, 1.08, 1.03, 1.01]
    m = step_metrics(t, y, r=1, band=0.05)
    assert m.rise_time == 3 - 2  # first >= 0.9 at t=3, first >= 0.1 at t=2
    assert m.settling_time == 5  # inside +-0.05 from t = 5 on
    assert m.overshoot_percent == pytest.approx(8.0)
    assert (m.peak, m.peak_time) == (1.08, 4)
    assert m.steady_state_error == pytest.approx(-0.01)


def test_unstable_response_did_not_settle():
    t, y = _report_loop_response(1.2)
    m = step_metrics(t, y, r=1)
    assert m.settling_time is DID_NOT_SETTLE and m.steady_state_error is DID_NOT_SETTLE
    assert not m.settled
    with pytest.raises(TypeError):
        m.settling_time + 1.0  # a verdict never becomes a number


def test_slow_response_did_not_rise():
    m = step_metrics([0, 1, 2], [0, 0.2, 0.4], r=1)
    assert m.rise_time is DID_NOT_RISE and m.settling_time is DID_NOT_SETTLE


@given(st.floats(0.02, 0.95), st.floats(0.01, 0.1))
def test_python_control_convention_reproduces_step_info(gT, threshold):
    t, y = _report_loop_response(gT, n=200)
    ours = step_metrics(t, y, r=1, band=threshold, convention="python-control")
    theirs = ct.step_info(y, t, SettlingTimeThreshold=threshold)
    assert ours.rise_time == pytest.approx(theirs["RiseTime"])
    assert ours.settling_time == pytest.approx(theirs["SettlingTime"])
    assert ours.overshoot_percent == pytest.approx(theirs["Overshoot"])
    assert ours.peak == pytest.approx(theirs["Peak"])
    assert ours.peak_time == pytest.approx(theirs["PeakTime"])


@pytest.mark.parametrize(
    "t, y, r, band, message",
    [
        ([0, 1], [0], 1, 0.05, "equal length"),
        ([0], [0], 1, 0.05, "two samples"),
        ([0, 1, 1], [0, 1, 1], 1, 0.05, "strictly increasing"),
        ([0, 1], [0, float("nan")], 1, 0.05, "finite"),
        ([0, 1], [0, 1], float("inf"), 0.05, "finite number"),
        ([0, 1], [0, 1], 1, 5, "between 0 and 1"),
        ([0, 1], [1, 1], 1, 0.05, "no step"),
    ],
)
def test_bad_input(t, y, r, band, message):
    with pytest.raises(ValueError, match=message):
        step_metrics(t, y, r, band)


def test_bad_convention():
    with pytest.raises(ValueError, match="convention"):
        step_metrics([0, 1], [0, 1], 1, convention="matlab")
