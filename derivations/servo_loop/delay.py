"""The report's loop with ``d`` samples of computation delay.

Plant ``T/(z - 1)`` (ZOH of 1/s), proportional gain ``g``, ``d`` samples of
delay: characteristic polynomial ``z^d (z - 1) + g T``.  On the unit circle
``z = e^{i theta}`` the crossing condition ``|e^{i theta} - 1| = gT`` with
phase ``d theta + (pi + theta)/2 = pi`` gives ``theta = pi/(2d + 1)``, hence
the closed form

    0 < g < 2 sin(pi / (2 (2d + 1))) / T,

which is 2/T for d = 0, 1/T for d = 1 (the report), (sqrt(5) - 1)/(2T) for
d = 2.  :func:`stable_gain_interval` derives the interval exactly for any d;
:func:`gain_bound_closed_form` is the formula; the tests check that they agree.
"""

from __future__ import annotations

import sympy as sp

from .. import _checks
from ..stability import stable_interval

__all__ = ["report_characteristic_polynomial", "stable_gain_interval", "gain_bound_closed_form"]


def report_characteristic_polynomial(d, z, g, T):
    """``z^d (z - 1) + g T``: the report's loop with ``d`` samples of delay.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> report_characteristic_polynomial(1, z, g, T)
    T*g + z**2 - z
    """
    d = _checks.check_delay(d, "d")
    z = _checks.as_symbol(z, "z")
    g = _checks.exact(g, "g")
    T = _checks.check_period(_checks.exact(T, "T"))
    return sp.expand(z**d * (z - 1) + g * T)


def stable_gain_interval(d, z, g, T):
    """Exact stable interval of ``g`` for ``d`` samples of delay (derived).

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> [stable_gain_interval(d, z, g, T) for d in (0, 1)]
    [Interval.open(0, 2/T), Interval.open(0, 1/T)]
    """
    return stable_interval(report_characteristic_polynomial(d, z, g, T), z, g)


def gain_bound_closed_form(d, T):
    """Upper gain bound ``2 sin(pi/(2(2d+1)))/T`` (the closed form in d).

    Examples
    --------
    >>> import sympy as sp
    >>> T = sp.Symbol('T', positive=True)
    >>> [gain_bound_closed_form(d, T) for d in (0, 1, 2)]
    [2/T, 1/T, (-1/2 + sqrt(5)/2)/T]
    """
    d = _checks.check_delay(d, "d")
    T = _checks.check_period(T)
    return 2 * sp.sin(sp.pi / (2 * (2 * d + 1))) / T
