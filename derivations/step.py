"""Closed-form step response of a pulse transfer function."""

from __future__ import annotations

from . import _checks
from .inverse_z import inverse_z

__all__ = ["step_response"]


def step_response(H, z, k, r=1, form="auto"):
    """Exact response ``y(k)`` of ``H(z)`` to the step ``r * 1(k)``.

    ``Y(z) = H(z) r z/(z - 1)`` inverted with :func:`inverse_z`, so the result
    is valid for every ``k >= 0`` and covers every pole-structure regime.

    See Also
    --------
    closed_loop : The transfer function to give it.
    inverse_z : The inverse z-transform it uses.
    step_metrics : Rise time, overshoot and settling of the sampled response.
    evaluate_sequence : Numbers of the response.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); k = sp.Symbol('k', integer=True, nonnegative=True)
    >>> step_response(sp.Rational(1, 2) / (z - sp.Rational(1, 2)), z, k)
    1 - 1/2**k
    """
    z = _checks.as_symbol(z, "z")
    r = _checks.exact(r, "r")
    H = _checks.transfer_function(H, z, "H")
    _checks.check_contains(H, z, "H")
    return inverse_z(H * r * z / (z - 1), z, k, form=form)
