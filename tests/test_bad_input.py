"""Bad input fails with a short ValueError/TypeError naming the problem."""

import pytest
import sympy as sp
from conftest import T, g, k, s, w, z

from derivations import (
    bilinear,
    closed_loop,
    inverse_z,
    jury_conditions,
    routh_array,
    stable_interval,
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
        (dict(G=sp.exp(-T * s / 3) / s), ValueError, "modified z-transform"),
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
