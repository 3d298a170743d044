"""The report's loop x/(z^d (z - 1)): closed-form margins against the general margins()."""

import math

import control
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from derivations import margins
from derivations.errors import InvalidArgumentError
from derivations.servo_loop.delay import gain_bound_closed_form
from derivations.servo_loop.margins import (
    admissible_pole_region,
    report_admissible_gains,
    report_margins,
)

z = sp.Symbol("z")
x = sp.Symbol("x", positive=True)
T = sp.Rational(1, 10)


@pytest.mark.parametrize("d", range(4))
@pytest.mark.parametrize("xv", [sp.Rational(1, 10), sp.Rational(1, 4), sp.Rational(1, 2)])
def test_closed_forms_equal_the_general_margins(d, xv):
    if xv >= gain_bound_closed_form(d, 1):
        pytest.skip("unstable: margins() wraps the negative phase margin for the delay margin")
    closed = report_margins(d, x)
    general = margins(xv / (z**d * (z - 1)), z, T)
    assert abs(sp.N(closed.gain_margin.subs(x, xv) - _first_gm(d, xv), 40)) < 1e-35
    assert (
        abs(sp.N(closed.phase_margin.subs(x, xv) * 180 / sp.pi - general.phase_margin, 40)) < 1e-30
    )
    assert abs(sp.N(closed.gain_crossover.subs(x, xv) / T - general.gain_crossover, 40)) < 1e-30
    assert abs(sp.N(closed.delay_margin.subs(x, xv) - general.delay_margin_samples, 40)) < 1e-30
    assert sp.simplify(closed.phase_crossover / T - general.phase_crossovers[0]) == 0


def _first_gm(d, xv):
    # the gain margin at the lowest phase crossover: the general margins for a small gain
    general = margins(sp.Rational(1, 1000) / (z**d * (z - 1)), z, T)
    return general.gain_margin / 1000 / xv


@pytest.mark.parametrize("d", range(5))
def test_delay_margin_is_zero_at_the_stable_bound(d):
    m = report_margins(d, x)
    bound = gain_bound_closed_form(d, 1)
    assert sp.simplify(m.delay_margin.subs(x, bound)) == 0
    assert sp.simplify(m.gain_margin.subs(x, bound) - 1) == 0


@settings(max_examples=30, deadline=None)
@given(d=st.integers(0, 3), xv=st.floats(0.02, 1.98))
def test_against_python_control(d, xv):
    xv = xv * float(gain_bound_closed_form(d, 1)) / 2  # stable gains
    m = report_margins(d, x)
    sys_ = control.tf([xv], np.r_[1.0, -1.0, np.zeros(d)], 1.0)
    _, pm, _, _, wc, _ = control.stability_margins(sys_, method="poly")
    assert math.isclose(float(m.phase_margin.subs(x, xv)) * 180 / math.pi, pm, abs_tol=1e-7)
    assert math.isclose(float(m.gain_crossover.subs(x, xv)), wc, rel_tol=1e-7)


def test_refuses_gains_without_a_gain_crossover():
    with pytest.raises(InvalidArgumentError):
        report_margins(1, 3)
    with pytest.raises(InvalidArgumentError):
        report_margins(1, sp.Symbol("y"))


def test_region_and_admissible_gains():
    r = admissible_pole_region(sp.Rational(1, 10), 2, T)
    assert abs(sp.N(r.zeta_min) - 0.5911550) < 1e-6
    assert abs(sp.N(r.radius) - 0.05**0.05) < 1e-12
    ((low, high),) = report_admissible_gains(1, r)
    # the lower end: the larger real pole (1 + sqrt(1 - 4x))/2 reaches the radius
    rad = float(r.radius)
    assert math.isclose(low, rad * (1 - rad), rel_tol=1e-9)
    # the upper end: the complex pair's damping ratio is zeta_min
    rho, phi = math.sqrt(high), math.acos(1 / (2 * math.sqrt(high)))
    zeta = -math.log(rho) / math.hypot(math.log(rho), phi)
    assert math.isclose(zeta, float(r.zeta_min), rel_tol=1e-9)
    with pytest.raises(InvalidArgumentError):
        admissible_pole_region(sp.Rational(3, 2), 2, T)


def test_admissible_gains_without_delay():
    # d = 0: one pole at 1 - x; inside the radius from x = 1 - radius on
    r = admissible_pole_region(sp.Rational(1, 10), 2, T)
    ((low, _),) = report_admissible_gains(0, r)
    assert math.isclose(low, 1 - float(r.radius), rel_tol=1e-9)
    assert report_admissible_gains(2, r) == []
