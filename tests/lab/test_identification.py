"""Identification: known parameters recovered from noisy synthetic runs; the measured fit."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations.lab.identification import angle_quantum, identify, rms_error, settled_runs
from derivations.lab.limit_cycle import predicted_limit_cycle
from derivations.lab.runs import Run, bundled_runs
from derivations.lab.servo_model import ServoModel, simulate, simulate_run

LAB_GRID = [(g, T) for g in (1.0, 2.1) for T in (0.02, 0.1, 0.5)]


def synthetic_runs(model, grid=LAB_GRID, noise=0.03, seed=1, duration=None):
    """Runs logged as the lab logs them: every 0.1 s at T = 0.02 s, two decimals."""
    rng = np.random.default_rng(seed)
    runs = []
    for g, T in grid:
        log = max(T, 0.1)
        sim = simulate(model, g, T, 60.0, duration or 59 * log, log, angle_noise=noise, rng=rng)
        runs.append(
            Run(
                name=f"synthetic_g{g}_T{T}",
                gain=g,
                period=T,
                reference=60.0,
                log_interval=log,
                time=sim.time,
                voltage=np.round(sim.voltage, 2),
                angle=np.round(sim.angle, 2),
                target=np.full_like(sim.time, 60.0),
            )
        )
    return runs


TRUE = ServoModel(
    volts_per_degree=1.02 / 36,
    motor_rate=61.3,
    delay=1,
    voltage_limits=(-4.5, 4.8),
    voltage_step=0.01,
    angle_step=0.05,
)


@pytest.fixture(scope="module")
def synthetic():
    return identify(synthetic_runs(TRUE))


def test_synthetic_structure_is_recovered(synthetic):
    m = synthetic.model
    assert m.delay == 1
    assert m.voltage_limits == (-4.5, 4.8)
    assert m.voltage_step == 0.01
    assert math.isclose(m.angle_step, 0.05, rel_tol=1e-4)


def test_synthetic_constants_are_recovered_within_their_error(synthetic):
    kc, km = synthetic.estimates["volts_per_degree"], synthetic.estimates["motor_rate"]
    assert abs(kc.value - TRUE.volts_per_degree) < max(4 * kc.stderr, 0.002 * TRUE.volts_per_degree)
    assert abs(km.value - TRUE.motor_rate) < max(4 * km.stderr, 0.005 * TRUE.motor_rate)
    one_step = synthetic.estimates["motor_rate_one_step"]
    assert abs(one_step.value - TRUE.motor_rate) < 0.01 * TRUE.motor_rate


def test_synthetic_two_sample_delay_is_found():
    model = ServoModel(
        volts_per_degree=1 / 36,
        motor_rate=50.0,
        delay=2,
        voltage_limits=(-5, 5),
        voltage_step=0.01,
        angle_step=0.06,
    )
    ident = identify(synthetic_runs(model, grid=[(1.0, 0.1), (2.0, 0.1), (1.0, 0.2)]))
    assert ident.delay == 2
    assert ident.delay_rms[2] < min(v for d, v in ident.delay_rms.items() if d != 2) / 5


@settings(max_examples=6, deadline=None)
@given(km=st.floats(30.0, 120.0), scale=st.floats(0.5, 2.0), seed=st.integers(0, 2**16))
def test_recovery_over_random_motors(km, scale, seed):
    model = ServoModel(
        volts_per_degree=scale / 36,
        motor_rate=km,
        voltage_limits=(-5, 5),
        voltage_step=0.01,
        angle_step=0.06,
    )
    gains = [0.4 / (scale * km / 36 * 0.1), 0.8 / (scale * km / 36 * 0.1)]  # gT K_c K_m = 0.4, 0.8
    ident = identify(synthetic_runs(model, grid=[(g, 0.1) for g in gains], seed=seed, duration=8.0))
    assert ident.delay == 1
    assert abs(ident.model.volts_per_degree / model.volts_per_degree - 1) < 0.01
    assert abs(ident.model.motor_rate / km - 1) < 0.01


# --- the measured runs -------------------------------------------------------


@pytest.fixture(scope="module")
def measured():
    runs = bundled_runs()
    return runs, identify(runs)


def test_measured_parameters(measured):
    _, ident = measured
    m, est = ident.model, ident.estimates
    assert m.delay == 1
    assert abs(1 / m.volts_per_degree - 36) < 0.05  # 5 V per 180 deg
    assert m.voltage_limits == (-5.0, 4.9)
    assert m.voltage_step == 0.01
    assert abs(m.angle_step - 0.059989) < 2e-6
    assert 59.0 < m.motor_rate < 60.5 and 0.5 < est["motor_rate"].stderr < 2.0  # run-to-run scatter
    # the independent one-step estimate agrees within the stated error
    assert abs(est["motor_rate_one_step"].value - m.motor_rate) < 2 * est["motor_rate"].stderr


def test_delay_is_one_sample_by_a_wide_margin(measured):
    _, ident = measured
    res = ident.delay_rms
    assert res[1] < 0.011  # the 0.01 V log rounding and little else
    assert min(res[0], res[2], res[3]) > 30 * res[1]


def test_angle_quantum_explains_every_logged_angle():
    runs = bundled_runs()
    q = angle_quantum(runs).value
    angles = np.concatenate([r.angle for r in runs])
    assert np.max(np.abs(angles - q * np.round(angles / q))) <= 0.005 + 1e-9


# Bound on the fit residual of the settled runs: 1 deg, a third of the 5 %
# settling band (3 deg).  A model inside it reproduces every Table 8 metric
# that is read against the band; the sensor alone contributes 0.06/sqrt(12)
# = 0.017 deg, and the run-to-run scatter of K_m (about 2 %) about 0.5 deg.
RMS_BOUND = 1.0


def test_fit_residual_of_settled_runs(measured):
    runs, ident = measured
    settled = settled_runs(runs)
    assert [r.table for r in settled] == [2, 3, 4, 5, 6]
    for run in settled:
        assert ident.rms[run.name] < RMS_BOUND, run.name
        assert ident.rms[run.name] == rms_error(ident.model, run)


def test_model_reproduces_final_plateaus(measured):
    """Voltage rounding to 0.01 V stops the motor short of 60 deg, as measured."""
    runs, ident = measured
    for run in runs:
        if run.table in (2, 3, 5, 6):  # the runs that come to rest short of 60 deg
            assert run.angle[-1] < 60
            assert abs(simulate_run(ident.model, run).angle[-1] - run.angle[-1]) < 0.1  # 1-2 counts
    stopped = simulate(ident.model, 1.0, 0.1, 60.0, 10.0)
    creeping = simulate(replace(ident.model, voltage_step=0.0), 1.0, 0.1, 60.0, 10.0)
    assert stopped.angle[-1] < 59.95 < creeping.angle[-1]


def test_hardware_bound_matches_every_stability_verdict(measured):
    runs, ident = measured
    model = ident.model
    assert abs(model.stable_gain_bound(0.5) - 1.2) < 0.02
    for run in runs:
        stable_measured = run in settled_runs(runs)
        assert (run.gain < model.stable_gain_bound(run.period)) == stable_measured
        # the report's own bound g < 1/T happens to give the same six verdicts
        assert (run.gain < 1 / run.period) == stable_measured


def test_unstable_run_is_a_bounded_limit_cycle(measured):
    runs, ident = measured
    model = ident.model
    long = simulate(model, 2.1, 0.5, 60.0, 300.0)
    tail = long.angle[-60:]
    # bounded, periodic with period 6 samples (3 s), as the describing function predicts
    assert np.allclose(tail[6:], tail[:-6], atol=0.2)
    lc = predicted_limit_cycle(model, 2.1, 0.5)
    assert lc.period_samples == 6
    swing = (tail.max() - tail.min()) / 2
    lo, hi = lc.sampled_amplitude_range
    assert 0.9 * lo < swing < hi
    # the measured run swings by the same amount in its last 3 s
    measured_swing = (runs[5].angle[-6:].max() - runs[5].angle[-6:].min()) / 2
    assert abs(measured_swing - swing) < 0.05 * swing
    # without saturation the same loop diverges
    free = simulate(model.linear(), 2.1, 0.5, 60.0, 30.0)
    assert np.max(np.abs(free.angle)) > 1e4
    assert predicted_limit_cycle(model, 1.0, 0.5) is None


def test_prior_fills_what_a_single_run_cannot_show(measured):
    runs, ident = measured
    only = identify([runs[0]], prior=ident)  # T = 0.02 s, logged every 0.1 s
    assert only.estimates["delay"].method.startswith("prior")
    assert only.model.delay == 1
    assert not only.estimates["motor_rate"].method.startswith("prior")
    with pytest.raises(ValueError, match="no run logs every controller sample"):
        identify([runs[0]])
