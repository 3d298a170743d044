"""Controllers: PI/PID forms, c2d maps against python-control, deadbeat, pole placement."""

from fractions import Fraction

import control as ct
import mpmath
import numpy as np
import pytest
import sympy as sp
from conftest import T, s, z
from hypothesis import given, settings
from hypothesis import strategies as st
from references import series_reference

from derivations import characteristic_polynomial, zoh_discretize
from derivations.controllers import (
    c2d,
    deadbeat,
    discrete_pi,
    discrete_pid,
    lead_lag,
    place_gains,
    poles_from_damping,
)
from derivations.errors import InvalidArgumentError, NotExactError

Kp, Ki, Kd = sp.symbols("K_p K_i K_d")
POINTS = (0.3 + 0.7j, -1.2 + 0.1j, 2.0 + 0j, 1.5j)


def _tf(C):
    num, den = sp.fraction(sp.cancel(sp.together(C)))
    return ct.tf(
        [float(c) for c in sp.Poly(num, s).all_coeffs()],
        [float(c) for c in sp.Poly(den, s).all_coeffs()],
    )


def _difference(Cz, sysd):
    f = sp.lambdify(z, Cz, "mpmath")
    worst = 0.0
    for zz in POINTS:
        ours, ref = complex(f(zz)), complex(sysd(zz))
        worst = max(worst, abs(ours - ref) / max(1.0, abs(ref)))
    return worst


def test_pi_forms_are_the_textbook_integrators():
    Tv = sp.Rational(1, 10)
    assert sp.simplify(discrete_pi(Kp, Ki, Tv, z) - (Kp + Ki * Tv * z / (z - 1))) == 0
    assert sp.simplify(discrete_pi(Kp, Ki, Tv, z, "forward") - (Kp + Ki * Tv / (z - 1))) == 0
    tustin = Kp + Ki * Tv * (z + 1) / (2 * (z - 1))
    assert sp.simplify(discrete_pi(Kp, Ki, Tv, z, "tustin") - tustin) == 0


def test_pid_backward_and_tustin_derivatives():
    C = discrete_pid(Kp, Ki, Kd, T, z)
    assert sp.simplify(C - (Kp + Ki * T * z / (z - 1) + Kd * (z - 1) / (T * z))) == 0
    Ct = discrete_pid(Kp, Ki, Kd, T, z, "tustin")
    expected = Kp + Ki * T * (z + 1) / (2 * (z - 1)) + Kd * 2 * (z - 1) / (T * (z + 1))
    assert sp.simplify(Ct - expected) == 0
    with pytest.raises(InvalidArgumentError, match="not causal"):
        discrete_pid(Kp, Ki, Kd, T, z, "forward")
    with pytest.raises(InvalidArgumentError, match="form must be"):
        discrete_pid(Kp, Ki, Kd, T, z, "trapezoid")


def test_pid_tustin_equals_python_control_tustin():
    Tv = 0.1
    C_s = 2 + 3 / s + sp.Rational(1, 2) * s / (1 + s / 20)  # a filtered PID
    Cz = c2d(C_s, s, z, sp.Rational(1, 10), "tustin")
    assert _difference(Cz, ct.c2d(_tf(C_s), Tv, "tustin")) < 1e-10


coefficient = st.integers(1, 9).map(lambda n: sp.Rational(n, 2))


@st.composite
def controllers(draw):
    """Proper C(s) with real poles and zeros off the origin (python-control's matched needs that)."""
    zeros = draw(st.lists(coefficient, min_size=0, max_size=2))
    poles = draw(st.lists(coefficient, min_size=len(zeros), max_size=3, unique=True))
    gain = draw(st.integers(1, 5))
    return gain * sp.Mul(*(s + a for a in zeros)) / sp.Mul(*(s + b for b in poles))


@settings(max_examples=15)
@given(controllers(), st.sampled_from([sp.Rational(1, 10), sp.Rational(1, 2)]))
def test_maps_equal_python_control(C, Tv):
    sysc = _tf(C)
    for method in ("tustin", "matched", "foh", "zoh"):
        Cz = c2d(C, s, z, Tv, method)
        assert _difference(Cz, ct.c2d(sysc, float(Tv), method)) < 1e-9, method
    w = 3.0
    Cz = c2d(C, s, z, Tv, "tustin", prewarp_frequency=3)
    assert _difference(Cz, ct.c2d(sysc, float(Tv), "tustin", prewarp_frequency=w)) < 1e-9


def test_prewarped_tustin_matches_at_the_warp_frequency():
    C = 1 / (s + 1)
    Tv = sp.Rational(1, 2)
    Cz = c2d(C, s, z, Tv, "tustin", prewarp_frequency=2)
    at = complex(sp.N(Cz.subs(z, sp.exp(2 * sp.I * Tv)), 30))
    assert abs(at - complex(sp.N(C.subs(s, 2 * sp.I)))) < 1e-20


def test_matched_with_a_pole_at_the_origin():
    # python-control returns nan here; reasoning: K (z - e^{-T})/(z - 1) with the
    # integrator's gain matched: s C(s) -> 1 and ((z - 1)/T) C(z) -> K (1 - e^{-T})/T
    Tv = sp.Rational(1, 10)
    Cz = c2d((s + 1) / s, s, z, Tv, "matched")
    K = Tv / (1 - sp.exp(-Tv))
    assert sp.simplify(Cz - K * (z - sp.exp(-Tv)) / (z - 1)) == 0
    # the low-frequency asymptote agrees (mpmath): C(e^{i w T}) ~ C(i w) as w -> 0
    f = sp.lambdify(z, Cz, "mpmath")
    with mpmath.workdps(40):
        w = mpmath.mpf("1e-8")
        ours = f(mpmath.exp(1j * w * mpmath.mpf(1) / 10))
        ref = (1j * w + 1) / (1j * w)
        assert abs(ours / ref - 1) < 1e-6


def test_matched_zeros_at_infinity_go_to_minus_one():
    Cz = c2d(1 / (s + 1), s, z, T, "matched", infinite_zeros=1)
    assert sp.simplify(Cz.subs(z, -1)) == 0
    with pytest.raises(InvalidArgumentError, match="infinite_zeros"):
        c2d(1 / (s + 1), s, z, T, "matched", infinite_zeros=2)


def test_matched_refuses_symbolic_poles():
    a = sp.Symbol("a", positive=True)
    with pytest.raises(NotExactError, match="tustin"):
        c2d(1 / (s + a), s, z, T, "matched")


def test_foh_is_the_triangle_hold():
    Cz = c2d(1 / (s + 1), s, z, T, "foh")
    E = sp.exp(-T)
    # Franklin-Powell-Workman: (z-1)^2/(T z) Z[1/(s^2 (s+1))]
    Z = T * z / (z - 1) ** 2 - z / (z - 1) + z / (z - E)
    assert sp.simplify(Cz - (z - 1) ** 2 / (T * z) * Z) == 0


def test_lead_lag():
    Cz = lead_lag(2, 1, 10, sp.Rational(1, 10), z)
    Cs = 2 * (s + 1) / (s + 10)
    assert _difference(Cz, ct.c2d(_tf(Cs), 0.1, "tustin")) < 1e-12


def test_bad_maps():
    with pytest.raises(InvalidArgumentError, match="method must be"):
        c2d(1 / s, s, z, T, "impulse")
    with pytest.raises(InvalidArgumentError, match="improper"):
        c2d(s**2 / (s + 1), s, z, T)
    with pytest.raises(InvalidArgumentError, match="applies to"):
        c2d(1 / s, s, z, T, "zoh", prewarp_frequency=1)


# --- deadbeat ---


def _step_output(H, n):
    return series_reference(H * z / (z - 1), z, n)


@pytest.mark.parametrize(
    "G",
    [
        T / (z * (z - 1)),
        zoh_discretize(1 / (s * (s + 1)), s, z, sp.Rational(1, 2)),
        zoh_discretize(1 / ((s + 1) * (s + 2)), s, z, sp.Rational(1, 5)),
        zoh_discretize(sp.exp(-s / 20) / (s * (s + 1)), s, z, sp.Rational(1, 10)),
    ],
)
def test_ripple_free_deadbeat_settles_exactly(G):
    G = G.subs(T, sp.Rational(1, 10))
    d = deadbeat(G, z)
    N = d.output_settles
    y = _step_output(d.closed_loop, N + 6)
    u = series_reference(d.control * z / (z - 1), z, N + 6)
    assert all(abs(v - 1) < 1e-40 for v in y[N:])
    assert abs(y[N - 1] - 1) > 1e-10  # not earlier than N
    M = d.control_settles
    assert M is not None and M <= N
    assert all(abs(v - u[M]) < 1e-40 for v in u[M:])


def test_minimal_prototype_settles_in_the_relative_degree():
    G = zoh_discretize(1 / (s * (s + 1)), s, z, sp.Rational(1, 2))
    d = deadbeat(G, z, ripple_free=False)
    assert d.output_settles == 1
    assert sp.simplify(d.closed_loop - 1 / z) == 0
    assert d.control_settles is None  # it cancels the plant zero: the control rings


def test_deadbeat_refuses_an_unstable_pole():
    with pytest.raises(InvalidArgumentError, match="not internally stable"):
        deadbeat(1 / (z - 2), z)
    with pytest.raises(InvalidArgumentError, match="'step'"):
        deadbeat(1 / (z - sp.Rational(1, 2)), z, input="ramp")


# --- pole placement ---


def test_pole_placement_for_the_pi_loop():
    Tv = sp.Rational(1, 10)
    C = discrete_pi(Kp, Ki, Tv, z)
    G = Tv / (z - 1)
    p1, p2 = poles_from_damping(sp.Rational(1, 2), 5, Tv)
    gains = place_gains(C, G, z, [Kp, Ki], [p1, p2])
    P = characteristic_polynomial(C.subs(gains), G, z)
    roots = np.roots([complex(sp.N(c)) for c in sp.Poly(P, z).all_coeffs()])
    wanted = np.array([complex(sp.N(p1)), complex(sp.N(p2))])
    assert np.allclose(sorted(roots, key=lambda r: r.imag), sorted(wanted, key=lambda r: r.imag))
    assert all(v.is_real for v in gains.values())


@settings(max_examples=15)
@given(
    st.fractions(Fraction(-9, 10), Fraction(9, 10), max_denominator=10),
    st.fractions(Fraction(-9, 10), Fraction(9, 10), max_denominator=10),
)
def test_pole_placement_puts_poles_where_asked(a, b):
    Tv = sp.Rational(1, 5)
    C = discrete_pi(Kp, Ki, Tv, z, "forward")
    G = zoh_discretize(1 / (s + 1), s, z, Tv)
    poles = [sp.Rational(a.numerator, a.denominator), sp.Rational(b.numerator, b.denominator)]
    gains = place_gains(C, G, z, [Kp, Ki], poles)
    P = sp.Poly(characteristic_polynomial(C.subs(gains), G, z), z)
    for p in poles:
        assert abs(complex(sp.N(P.eval(p), 40))) < 1e-30


def test_pole_placement_refusals():
    C = Kp
    with pytest.raises(InvalidArgumentError, match="give that many"):
        place_gains(C, T / (z * (z - 1)), z, [Kp], [0])
    with pytest.raises(InvalidArgumentError, match="cannot place"):
        place_gains(C, T / (z * (z - 1)), z, [Kp], [sp.Rational(1, 2), sp.Rational(1, 3)])
    with pytest.raises(InvalidArgumentError, match="zeta"):
        poles_from_damping(1, 1, T)
