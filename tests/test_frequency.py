"""derivations/frequency.py: margins against python-control, a dense mpmath sweep, the stable set.

References share no code with the library: ``control.stability_margins``
(polynomial roots in z, double precision) and ``references.sweep_margins``
(sign changes on a 4000-point grid of the unit circle, refined at 40 digits).
"""

from __future__ import annotations

import warnings

import control
import mpmath
import numpy as np
import pytest
import sympy as sp
from conftest import T, g, s, z
from hypothesis import given
from hypothesis import strategies as st
from references import sweep_margins

from derivations import (
    InvalidArgumentError,
    InvalidTypeError,
    Margins,
    NotExactError,
    frequency_response,
    margins,
    stable_interval,
    zoh_discretize,
)
from derivations.servo_loop.delay import gain_bound_closed_form

omega = sp.Symbol("omega", positive=True)


def coefficients(L, digits=60):
    """Numerator and denominator coefficients of L(z) as decimal strings (highest first)."""
    num, den = sp.fraction(sp.together(L))  # no cancel: slow on exp(-1/10) (none to cancel)
    N, D = sp.Poly(num, z), sp.Poly(den, z)
    lead = D.LC()
    return (
        [str(sp.N(c / lead, digits)) for c in N.all_coeffs()],
        [str(sp.N(c / lead, digits)) for c in D.all_coeffs()],
    )


def control_margins(L, dt):
    num, den = coefficients(L, 30)
    sys = control.tf([float(c) for c in num], [float(c) for c in den], float(dt))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return control.stability_margins(sys, returnall=True, method="poly")


def close(a, b, tol):
    a, b = complex(sp.N(a, 40)), complex(b)
    return abs(a - b) <= tol * max(1.0, abs(b))


def mp_close(a, b, digits=25):
    with mpmath.workdps(40):
        tol = mpmath.mpf(10) ** -digits
        a = mpmath.mpf(str(sp.N(a, 40)))
        return abs(a - b) <= tol * max(1, abs(b))


# -- the report's loop -------------------------------------------------------------


@pytest.mark.parametrize("d", [0, 1, 2, 3])
def test_report_loop_gain_margin_is_the_stable_bound_over_the_gain(d):
    m = margins(g * T / (z**d * (z - 1)), z, T)
    bound = gain_bound_closed_form(d, T)
    sup = stable_interval(sp.expand(z**d * (z - 1) + g * T), z, g).sup
    assert sp.N(sup - bound, 50) == 0 or abs(sp.N(sup - bound, 50)) < 1e-45
    for gT in (sp.Rational(1, 20), sp.Rational(1, 5), bound * T / 2):
        values = {g: gT / T}
        gm = m.gain_margin.subs(values)
        assert abs(sp.N(gm - bound * T / gT, 50)) < 1e-40
        assert abs(sp.N(m.phase_crossover.subs(values) * T - sp.pi / (2 * d + 1), 50)) < 1e-40


@pytest.mark.parametrize("d", [0, 1, 2, 3])
def test_report_loop_phase_margin_closed_form(d):
    """Phase of -L on the circle: pi/2 - (d + 1/2) theta; |L| = 1 at theta = 2 asin(gT/2)."""
    m = margins(g * T / (z**d * (z - 1)), z, T)
    for gT in (sp.Rational(1, 20), sp.Rational(1, 4), sp.Rational(1, 2)):
        theta = 2 * sp.asin(gT / 2)
        pm = sp.pi / 2 - (d + sp.Rational(1, 2)) * theta

        def at(expr, gT=gT):
            return expr.subs(g, gT / T).subs(T, sp.Rational(1, 10))

        assert abs(sp.N(at(m.phase_margin) - pm * 180 / sp.pi, 50)) < 1e-35
        assert abs(sp.N(at(m.gain_crossover) - theta * 10, 50)) < 1e-35
        assert abs(sp.N(at(m.delay_margin_samples) - pm / theta, 50)) < 1e-35


def test_report_loop_exact_forms():
    m = margins(g * T / (z * (z - 1)), z, T)
    assert m.gain_margin == 1 / (g * T)
    assert m.phase_crossover == sp.pi / (3 * T)
    assert margins(g * T / (z - 1), z, T).phase_crossover == sp.pi / T  # Nyquist
    m2 = margins(g * T / (z**2 * (z - 1)), z, T)
    assert m2.phase_crossovers == (sp.pi / (5 * T), sp.pi / T)
    assert m2.gain_margin.args[0][0] == (sp.sqrt(5) - 1) / (2 * g * T)


def test_the_issue_example_against_python_control():
    L = sp.Rational(1, 20) / (z**2 - z)
    m = margins(L, z, sp.Rational(1, 10))
    gm, pm, wpc, wgc = control.margin(control.tf([0.05], [1, -1, 0], 0.1))
    assert (m.gain_margin, m.phase_crossover) == (20, 10 * sp.pi / 3)
    for mine, theirs in zip(
        (m.gain_margin, m.phase_margin, m.phase_crossover, m.gain_crossover), (gm, pm, wpc, wgc)
    ):
        assert close(mine, theirs, 1e-9)
    assert round(float(pm), 2) == 85.70 and round(float(wgc), 5) == 0.50005
    assert isinstance(m, Margins)


def test_no_crossing_gives_infinite_margins():
    m = margins(z / 10 / (z - sp.Rational(1, 2)), z, 1)  # |L| < 1, never real negative
    assert (m.gain_margin, m.phase_margin, m.delay_margin) == (sp.oo, sp.oo, sp.oo)
    assert m.phase_crossover is sp.nan and m.gain_crossover is sp.nan


def test_symbolic_gain_beyond_the_crossover_range():
    m = margins(g * T / (z * (z - 1)), z, T)
    assert m.phase_margin.subs({g: 3, T: 1}) == sp.oo  # gT > 2: |L| < 1 on the whole circle


# -- proportional control: GM = K_max / K ------------------------------------------


PLANTS = [
    (2 / (s * (s / 5 + 1)), sp.Rational(1, 10), 1),
    (1 / (s * (s + 1)), 1, 0),
    (1 / (s * (s + 1)), 1, 2),
    (1 / ((s + 1) * (s + 2)), sp.Rational(1, 2), 1),
]


@pytest.mark.parametrize("G, Ts, d", PLANTS)
def test_gain_margin_equals_stable_bound_over_gain(G, Ts, d):
    K = sp.Symbol("K")
    Gz = zoh_discretize(G, s, z, Ts, delay=d)
    num, den = sp.fraction(sp.cancel(sp.together(Gz)))
    stable = stable_interval(sp.expand(den + K * num), z, K)
    kmax = sp.N(stable.sup, 45)
    for K0 in (kmax / 3, kmax / 2):
        K0 = sp.Rational(str(sp.N(K0, 12)))
        m = margins(K0 * Gz, z, Ts)
        assert abs(sp.N(m.gain_margin, 45) - kmax / K0) < 1e-30 * kmax / K0


# -- random plants: python-control and the dense sweep -----------------------------


def _pole(data):
    return data.draw(st.sampled_from([sp.Rational(n, 2) for n in range(1, 9)]))


@st.composite
def loops(draw):
    kind = draw(st.sampled_from(["real1", "real2", "real3", "pair", "zero", "integrator"]))
    p = [sp.Rational(draw(st.integers(1, 16)), 4) for _ in range(3)]
    if kind == "real1":
        G = 1 / (s + p[0])
    elif kind == "real2":
        G = 1 / ((s + p[0]) * (s + p[0] + p[1]))
    elif kind == "real3":
        G = 1 / ((s + p[0]) * (s + p[0] + p[1]) * (s + p[0] + p[1] + p[2]))
    elif kind == "pair":
        G = 1 / (s**2 + p[0] * s + p[1] ** 2 + p[0] ** 2 / 4)
    elif kind == "zero":
        G = (s + p[2]) / ((s + p[0]) * (s + p[0] + p[1]))
    else:
        G = 1 / (s * (s + p[0]))
    Ts = draw(st.sampled_from([sp.Rational(1, 10), sp.Rational(1, 2), sp.Integer(1)]))
    d = draw(st.integers(0, 3))
    K = sp.Rational(draw(st.integers(1, 40)), 4)
    return K * zoh_discretize(G, s, z, Ts, delay=d), Ts


@given(loops())
def test_random_loops_against_sweep_and_python_control(case):
    L, Ts = case
    m = margins(L, z, Ts)
    num, den = coefficients(L)
    gm, pm, wpc, wgc, all_pc, all_gc = sweep_margins(num, den, str(Ts))
    # the reference: every crossing, to 1e-25
    assert len(m.phase_crossovers) == len(all_pc) and len(m.gain_crossovers) == len(all_gc)
    for mine, ref in zip(m.phase_crossovers + m.gain_crossovers, all_pc + all_gc):
        assert mp_close(mine, ref)
    if gm == mpmath.inf:
        assert m.gain_margin == sp.oo
    else:
        assert mp_close(m.gain_margin, gm) and mp_close(m.phase_crossover, wpc)
    if pm == mpmath.inf:
        assert m.phase_margin == sp.oo and m.delay_margin == sp.oo
    else:
        assert mp_close(m.phase_margin, pm) and mp_close(m.gain_crossover, wgc)
    # python-control (which leaves out the Nyquist frequency) on every crossing below it;
    # a pole on the circle (at z = 1) it sees as a crossing with a huge |L|: left out
    GM, PM, _, W180, WC, _ = control_margins(L, Ts)
    # python-control works in double precision on polynomial roots: clustered poles near
    # z = 1 (a fast sampling of slow poles) cost it digits; the sweep above is the 1e-25 check
    poles = np.roots([float(c) for c in den])
    spread = (
        min(abs(a - b) for i, a in enumerate(poles) for b in poles[i + 1 :])
        if len(poles) > 1
        else 1
    )
    tol = 1e-9 if spread > 0.05 else 1e-6
    nyquist = float(sp.pi / Ts)
    pc = [(w, v) for w, v in zip(W180, GM) if abs(w - nyquist) > 1e-6 and v > 1e-6]
    mine_pc = [w for w in m.phase_crossovers if abs(float(w) - nyquist) > 1e-6]
    assert len(pc) == len(mine_pc)
    for mine, (w, _) in zip(mine_pc, sorted(pc)):
        assert close(mine, w, tol)
    assert len(WC) == len(m.gain_crossovers)
    for mine, w in zip(m.gain_crossovers, sorted(WC)):
        assert close(mine, w, tol)
    if len(PM):
        assert close(m.phase_margin, PM[np.argmin(np.abs(PM))], tol)


def test_transcendental_coefficients_give_certified_numbers():
    L = 3 * zoh_discretize(1 / ((s + 1) * (s + 2) * (s + 3)), s, z, sp.Rational(1, 10), delay=1)
    m = margins(L, z, sp.Rational(1, 10))
    num, den = coefficients(L)
    gm, pm, wpc, wgc, _, _ = sweep_margins(num, den, "0.1")
    assert mp_close(m.gain_margin, gm) and mp_close(m.phase_crossover, wpc)


# -- frequency_response ------------------------------------------------------------


def test_frequency_response_matches_direct_evaluation():
    L = g * T / (z * (z - 1))
    H = frequency_response(L, z, T)
    assert H.has(omega)
    value = H.subs({g: 2, T: sp.Rational(1, 10), omega: 3})
    zz = complex(sp.exp(sp.I * sp.Rational(3, 10)))
    assert abs(complex(sp.N(value)) - 0.2 / (zz * (zz - 1))) < 1e-14


def test_frequency_response_takes_a_given_omega():
    w = sp.Symbol("w", positive=True)
    assert frequency_response(1 / z, z, 1, w) == sp.exp(-sp.I * w)


# -- refusals ----------------------------------------------------------------------


def test_bad_arguments_are_refused_by_name():
    with pytest.raises(InvalidArgumentError, match="T"):
        margins(1 / (z - 1), z, -1)
    with pytest.raises(InvalidArgumentError, match="improper"):
        margins(z**2 / (z - 1), z, 1)
    with pytest.raises(InvalidTypeError, match="L"):
        margins("1/(z-1)", z, 1)
    with pytest.raises(InvalidTypeError, match="z"):
        margins(1 / (z - 1), "z", 1)
    with pytest.raises(InvalidArgumentError, match="omega"):
        frequency_response(1 / z, z, 1, sp.Symbol("w"))
    with pytest.raises(InvalidArgumentError, match="zero"):
        margins(sp.Integer(0) / z, z, 1)


def test_symbols_outside_a_gain_are_refused():
    a = sp.Symbol("a", positive=True)
    with pytest.raises(NotExactError, match="substitute numbers"):
        margins(1 / (z - a), z, 1)
