"""Theory against the hardware, run by run (issue 13): the identified loop gain predicts
the measured metrics; the report's theory does not."""

import pytest

from derivations import bundled_runs, identify
from derivations.lab.theory_vs_hardware import compare_with_theory, spread_of_per_run_estimates


@pytest.fixture(scope="module")
def fitted():
    runs = bundled_runs()
    return runs, identify(runs)


def test_identified_loop_gain_predicts_every_settling_run(fitted):
    runs, ident = fitted
    predictions = compare_with_theory(runs, ident.model)
    assert [p.label for p in predictions] == [r.label for r in runs]
    for p, run in zip(predictions, runs):
        assert p.x_theory == pytest.approx(run.gain * run.period)
        if p.measured.settled:
            assert abs(p.identified.settling_time - p.measured.settling_time) <= 0.5
            assert abs(p.identified.overshoot_percent - p.measured.overshoot_percent) <= 2
    assert not predictions[-1].measured.settled and predictions[-1].x_identified > 1


def test_the_report_theory_misses_at_long_periods(fitted):
    runs, ident = fitted
    p = compare_with_theory(runs, ident.model)[2]  # g = 1, T = 0.5 s
    assert p.theory.overshoot_percent < 30 < p.measured.overshoot_percent


def test_per_run_spread_of_the_motor_constant(fitted):
    _, ident = fitted
    s = spread_of_per_run_estimates(ident.estimates, "motor_rate")
    assert len(s["values"]) == 5  # the unstable run has no K_m of its own
    assert s["spread"] == pytest.approx(ident.estimates["motor_rate"].stderr)
    assert s["ratio"] > 10


def test_too_few_per_run_estimates():
    with pytest.raises(ValueError, match="at least two per-run estimates of motor_rate"):
        spread_of_per_run_estimates({}, "motor_rate")


@pytest.mark.parametrize(
    "args, message",
    [
        (lambda runs, model: (None, model), "runs must be a list of Run objects"),
        (lambda runs, model: ([1, 2], model), r"runs\[0\] must be a Run"),
        (lambda runs, model: (runs, "model"), "model must be a ServoModel"),
    ],
)
def test_compare_refuses_what_is_not_a_run_or_a_model(fitted, args, message):
    runs, ident = fitted
    with pytest.raises(TypeError, match=message):
        compare_with_theory(*args(runs, ident.model))


def test_spread_needs_the_estimates_dict():
    with pytest.raises(TypeError, match="estimates must be the dict"):
        spread_of_per_run_estimates("abc", "motor_rate")
