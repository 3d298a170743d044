"""The figure helper for the angle between samples (derivations.presentation.intersample_figure).

References: at the samples, the exact discrete step response of the closed
loop (``step_response(closed_loop(...))``, evaluated to 30 digits); between
the samples, an ODE solution (scipy's ``solve_ivp`` on the plant's
differential equation, driven by the held input of a controller simulated
sample by sample) that shares no code with the modified z-transform.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
import sympy as sp
from conftest import k, s, z
from scipy.integrate import solve_ivp

from derivations import (
    InvalidArgumentError,
    closed_loop,
    evaluate_sequence,
    step_response,
    zoh_discretize,
)
from derivations.presentation.intersample_figure import (
    SampledResponse,
    fractional_sampled_response,
    plot_sampled_response,
    sampled_response,
)

R = sp.Rational


def _ode_loop(rhs, n_states, T, gain, delay, samples, per_sample, r=1.0, integral=None):
    """Angle on the grid of sampled_response, by integrating the plant ODE per sample period.

    ``rhs(x, v)`` is the plant's state derivative under input ``v``; the
    output is ``x[0]``.  The controller: ``u(k) = gain e(k)`` (plus ``integral``
    times the running sum of e for PI), held from ``(k + delay) T``.
    """
    x = np.zeros(n_states)
    us, held, curve, total = [], [], [], 0.0
    for n in range(samples):
        e = r - x[0]
        total += e
        us.append(gain * e + (integral * total if integral else 0.0))
        v = us[n - delay] if n >= delay else 0.0
        held.append(v)
        grid = np.linspace(0.0, T, per_sample + 1)
        sol = solve_ivp(
            lambda t, xx, v=v: rhs(xx, v), (0.0, T), x, t_eval=grid, rtol=1e-11, atol=1e-13
        )
        curve.extend(sol.y[0])
        x = sol.y[:, -1]
    return np.array(curve), np.array(held)


CASES = {
    # the report's loop: plant 1/s, gain g = 3 (1/s), T = 0.1 s, one sample of delay
    "report 1/s": (1 / s, R(3), R(1, 10), 1, lambda x, v: np.array([v]), 1),
    # K/(s(tau s + 1)), K = 2, tau = 0.2 s, T = 0.1 s, one sample of delay (a cubic: RootSum)
    "motor d=1": (
        2 / (s * (R(1, 5) * s + 1)),
        1,
        R(1, 10),
        1,
        lambda x, v: np.array([x[1], (2 * v - x[1]) / 0.2]),
        2,
    ),
    "motor d=0": (
        2 / (s * (R(1, 5) * s + 1)),
        R(3, 2),
        R(1, 10),
        0,
        lambda x, v: np.array([x[1], (2 * v - x[1]) / 0.2]),
        2,
    ),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_samples_are_the_discrete_step_response(name):
    G, gain, T, d, _, _ = CASES[name]
    resp = sampled_response(G, s, gain, z, T, delay=d, samples=25, per_sample=6)
    y = step_response(closed_loop(gain, zoh_discretize(G, s, z, T, delay=d), z), z, k)
    exact = np.array([float(v) for v in evaluate_sequence(y, k, range(26))])
    assert resp.t_k == pytest.approx(np.arange(26) * float(T), abs=1e-15)
    assert np.max(np.abs(resp.y_k - exact)) < 1e-10
    # the curve passes through the samples: the first point of each period is y(kT)
    assert np.max(np.abs(resp.y[::7] - exact[:25])) < 1e-10


@pytest.mark.parametrize("name", sorted(CASES))
def test_curve_between_samples_is_the_ode_solution(name):
    G, gain, T, d, rhs, n = CASES[name]
    resp = sampled_response(G, s, gain, z, T, delay=d, samples=30, per_sample=8)
    curve, held = _ode_loop(rhs, n, float(T), float(gain), d, 30, 8)
    assert resp.t.shape == resp.y.shape == (30 * 9,)
    assert np.max(np.abs(resp.y - curve)) < 1e-8
    assert np.max(np.abs(resp.u - held)) < 1e-8
    assert resp.u_edges[-1] == pytest.approx(30 * float(T))


def test_pi_controller_and_reference_height():
    T, gain, ki = R(1, 10), R(2), R(1, 5)
    C = gain + ki * z / (z - 1)  # u(k) = gain e(k) + ki sum e
    resp = sampled_response(1 / s, s, C, z, T, delay=1, r=90, samples=20, per_sample=5)
    curve, held = _ode_loop(lambda x, v: np.array([v]), 1, 0.1, 2.0, 1, 20, 5, r=90.0, integral=0.2)
    assert np.max(np.abs(resp.y - curve)) < 1e-7
    assert np.max(np.abs(resp.u - held)) < 1e-7


def test_integrator_is_linear_between_samples():
    resp = sampled_response(1 / s, s, R(4), z, R(1, 10), delay=1, samples=10, per_sample=4)
    y = resp.y.reshape(10, 5)
    assert np.max(np.abs(np.diff(y, 2, axis=1))) < 1e-12


def test_plot_draws_curve_markers_and_staircase():
    resp = sampled_response(1 / s, s, 3, z, 0.1, delay=1, samples=12)
    fig, (ax, ax_u) = plt.subplots(2, 1)
    try:
        artists = plot_sampled_response(ax, resp, u_ax=ax_u, color="C3", scale=2.0)
        curve, marks, stairs = artists["curve"], artists["samples"], artists["u"]
        assert curve.get_linestyle() == "-" and marks.get_linestyle() == "None"
        assert np.allclose(curve.get_ydata(), 2 * resp.y)
        assert np.allclose(marks.get_xdata(), resp.t_k)
        values, edges = stairs.get_data()[:2]
        assert np.allclose(values, resp.u) and np.allclose(edges, resp.u_edges)
        labels = [t.get_text() for t in ax.legend().get_texts()]
        assert labels == ["angle between samples θ(t)", "samples θ(k)"]
    finally:
        plt.close(fig)
    fig, ax = plt.subplots()
    try:
        assert sorted(plot_sampled_response(ax, resp)) == ["curve", "samples"]
    finally:
        plt.close(fig)


def test_result_type_and_bad_input():
    resp = sampled_response(1 / s, s, 3, z, 0.1, samples=3, per_sample=1)
    assert isinstance(resp, SampledResponse) and resp.delay == 1 and resp.period == 0.1
    g = sp.Symbol("g", positive=True)
    with pytest.raises(InvalidArgumentError, match="substitute numbers"):
        sampled_response(1 / s, s, g, z, 0.1)
    for bad in (0, -1, 2.5, True):
        with pytest.raises(InvalidArgumentError):
            sampled_response(1 / s, s, 3, z, 0.1, samples=bad)


def test_decimal_parameters_with_long_digits():
    # identified parameters are floats with 17 significant digits: big integers in the closed form
    Kc, Km = 0.027781060167087274, 59.847205975354306
    resp = sampled_response(Km / s, s, Kc, z, 0.5, delay=1, r=60, samples=20, per_sample=4)
    curve, _ = _ode_loop(lambda x, v: np.array([Km * v]), 1, 0.5, Kc, 1, 20, 4, r=60.0)
    assert np.max(np.abs(resp.y - curve)) < 1e-7


# --- a computation delay shorter than a sample (fractional_sampled_response) ---


def _ode_fractional(rhs, n_states, T, gain, lam, samples, offsets, r=1.0):
    """Angle at ``kT + offsets`` with u(k) = gain e(k) applied at kT + lam T, by solve_ivp."""
    x, previous, out = np.zeros(n_states), 0.0, []
    for _ in range(samples):
        u = gain * (r - x[0])
        row = []
        for lo, hi, v in ((0.0, lam * T, previous), (lam * T, T, u)):
            inside = [o for o in offsets if lo <= o <= hi]
            if hi > lo:
                sol = solve_ivp(
                    lambda t, xx, v=v: rhs(xx, v),
                    (lo, hi),
                    x,
                    t_eval=inside,
                    rtol=1e-11,
                    atol=1e-13,
                    dense_output=True,
                )
                row.extend(sol.sol(o)[0] for o in inside if not (row and o == lo))
                x = sol.y[:, -1] if not inside or inside[-1] != hi else sol.sol(hi)
            elif not row:
                row.extend(x[0] for _ in inside[:1])
        out.append(row[: len(offsets)])
        previous = u
    return np.array(out).ravel()


FRACTIONAL = {
    "report 1/s, lam 1/4": (1 / s, R(3), R(1, 10), R(1, 4), lambda x, v: np.array([v]), 1),
    "motor, lam 2/5": (
        2 / (s * (R(1, 5) * s + 1)),
        R(2),
        R(1, 10),
        R(2, 5),
        lambda x, v: np.array([x[1], (2 * v - x[1]) / 0.2]),
        2,
    ),
}


@pytest.mark.parametrize("name", sorted(FRACTIONAL))
def test_fractional_samples_are_the_discrete_step_response(name):
    G, gain, T, lam, _, _ = FRACTIONAL[name]
    resp = fractional_sampled_response(G, s, gain, z, T, lam, samples=20, per_sample=5)
    H = closed_loop(gain, zoh_discretize(G * sp.exp(-lam * T * s), s, z, T), z)
    exact = evaluate_sequence(step_response(H, z, k), k, range(21), dps=30)
    assert np.allclose(resp.y_k, [float(v) for v in exact], atol=1e-12)
    assert resp.delay == 0 and resp.u_offset == pytest.approx(float(lam * T))
    assert resp.u_edges[0] == pytest.approx(float(lam * T))


@pytest.mark.parametrize("name", sorted(FRACTIONAL))
def test_fractional_curve_is_the_ode_solution(name):
    G, gain, T, lam, rhs, n = FRACTIONAL[name]
    resp = fractional_sampled_response(G, s, gain, z, T, lam, samples=12, per_sample=5)
    offsets = sorted({round(float(T) * j / 5, 15) for j in range(6)} | {float(lam * T)})
    ref = _ode_fractional(rhs, n, float(T), float(gain), float(lam), 12, offsets)
    assert resp.y.shape == ref.shape
    assert np.max(np.abs(resp.y - ref)) < 1e-8


def test_fractional_ends_are_the_whole_sample_loops():
    G, T = 2 / (s * (R(1, 5) * s + 1)), R(1, 10)
    for lam, d in ((R(0), 0), (R(1), 1)):
        frac = fractional_sampled_response(G, s, 1, z, T, lam, samples=10, per_sample=4)
        whole = sampled_response(G, s, 1, z, T, delay=d, samples=10, per_sample=4)
        assert np.allclose(frac.y_k, whole.y_k, atol=1e-12)
        assert np.allclose(frac.y, whole.y, atol=1e-9)
        assert frac.delay == d


def test_fractional_integrator_kinks_at_the_delay():
    # plant 1/s: theta(kT + lam T) = theta(k) + lam T u(k-1), straight lines between
    g, T, lam = R(4), R(1, 10), R(1, 4)
    resp = fractional_sampled_response(1 / s, s, g, z, T, lam, samples=8, per_sample=4)
    y = resp.y.reshape(8, -1)  # offsets 0, T/4 (= lam T), T/2, 3T/4, T
    u_prev = np.concatenate([[0.0], resp.u[:-1]])
    assert np.allclose(y[:, 1], resp.y_k[:-1] + float(lam * T) * u_prev, atol=1e-12)
    assert np.allclose(np.diff(y[:, 1:], axis=1), float(T) / 4 * resp.u[:, None], atol=1e-12)


def test_fractional_bad_input():
    for lam in (R(-1, 10), R(11, 10), sp.Symbol("lam")):
        with pytest.raises(InvalidArgumentError):
            fractional_sampled_response(1 / s, s, 1, z, R(1, 10), lam)
    with pytest.raises(InvalidArgumentError):
        fractional_sampled_response(1 / s, s, 1, z, R(1, 10), R(1, 2), samples=0)
