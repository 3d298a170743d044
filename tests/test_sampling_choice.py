"""Choice of T: rules of thumb, alias frequency (against numpy sampling), quantisation."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from derivations.errors import InvalidArgumentError
from derivations.sampling_choice import (
    alias_frequency,
    period_from_crossover,
    period_from_rise_time,
    quantisation_limits,
)


def test_rules_of_thumb():
    assert period_from_rise_time(1) == (sp.Rational(1, 10), sp.Rational(1, 4))
    low, high = period_from_crossover(5)
    assert (low * 5, high * 5) == (sp.Rational(15, 100), sp.Rational(1, 2))
    with pytest.raises(InvalidArgumentError, match="positive"):
        period_from_rise_time(-1)


@given(st.integers(1, 400), st.sampled_from([10, 50, 100, 1000]))
def test_alias_frequency_against_sampled_cosines(f, fs):
    """cos(2 pi f k / fs) equals cos(2 pi f_alias k / fs) at every sample."""
    alias = alias_frequency(f, sp.Rational(1, fs))
    assert 0 <= alias <= sp.Rational(fs, 2)
    k = np.arange(64)
    a = np.cos(2 * np.pi * f * k / fs)
    b = np.cos(2 * np.pi * float(alias) * k / fs)
    assert np.allclose(a, b, atol=1e-9)


def test_quantisation():
    limits = quantisation_limits(sp.Rational(1, 1000), 20, sp.Rational(1, 100))
    assert limits.control_quantum == sp.Rational(1, 50)
    assert limits.output_per_sample == sp.Rational(1, 5000)
    with pytest.raises(InvalidArgumentError, match="symbolic"):
        alias_frequency(sp.Symbol("f", positive=True), 1)
