"""Exact pulse transfer functions to and from python-control.

:func:`to_control` turns an exact ``H(z)`` (after substituting numbers for
its parameters) into ``control.TransferFunction(num, den, dt=T)``, so that
python-control's simulations and plots can be used on a derived result;
:func:`from_control` turns a discrete-time SISO transfer function back into
an exact SymPy rational function, reading every float as the decimal it
prints as (``0.1`` -> ``1/10``), as everywhere in servo-z.  python-control
is imported only when these functions run.
"""

from __future__ import annotations

import sympy as sp

from . import _checks
from .errors import InvalidArgumentError, InvalidTypeError

__all__ = ["to_control", "from_control"]


def to_control(H, z, T, subs=None, name=None):
    """``control.TransferFunction`` of the exact pulse transfer function ``H(z)``.

    Parameters
    ----------
    H : Expr
        A rational function of ``z``; any other symbol must get a value in
        ``subs``.  Constants such as ``exp(-1/2)`` are evaluated to double
        precision.
    z : Symbol
    T : number
        The sampling period [s], > 0 (the transfer function's ``dt``).
    subs : dict, optional
        Values for the parameters of ``H``.
    name : str, optional
        The system's name (python-control numbers unnamed systems
        ``sys[N]``, which changes from run to run).

    Returns
    -------
    control.TransferFunction

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); g, T = sp.symbols('g T', positive=True)
    >>> sys = to_control(g*T/(z**2 - z + g*T), z, 0.1, subs={g: 5, T: 0.1}, name="loop")
    >>> sys.dt, sys.den[0][0].tolist()
    (0.1, [1.0, -1.0, 0.5])
    """
    import control  # noqa: PLC0415  (only when converting)

    z = _checks.as_symbol(z, "z")
    T = _checks.check_period(_checks.exact(T, "T"))
    H = _checks.exact(H, "H")
    if subs:
        H = H.subs({sp.sympify(k): _checks.exact(v, f"subs[{k}]") for k, v in subs.items()})
    free = H.free_symbols - {z}
    if free:
        raise InvalidArgumentError(
            f"H depends on {', '.join(sorted(map(str, free)))}: give their values in subs"
        )
    if not H.is_rational_function(z):
        raise InvalidArgumentError(f"H = {H} is not a rational function of {z}")
    num, den = sp.fraction(sp.cancel(sp.together(H)))
    N, D = sp.Poly(num, z), sp.Poly(den, z)
    if N.degree() > D.degree():
        raise InvalidArgumentError(f"H = {H} is improper: no causal discrete-time system has it")
    lead = D.LC()
    num_c = [float(sp.N(c / lead, 30)) for c in N.all_coeffs()]
    den_c = [float(sp.N(c / lead, 30)) for c in D.all_coeffs()]
    return control.tf(num_c, den_c, float(T), name=name)


def from_control(sys, z):
    """The exact rational function of ``z`` of a discrete-time SISO ``control.TransferFunction``.

    Every coefficient is read as the decimal it prints as, so a transfer
    function typed with decimals comes back exact.

    Examples
    --------
    >>> import control, sympy as sp
    >>> z = sp.Symbol('z')
    >>> from_control(control.tf([0.5], [1, -1, 0.5], 0.1), z)
    1/(2*(z**2 - z + 1/2))
    """
    import control  # noqa: PLC0415

    z = _checks.as_symbol(z, "z")
    if not isinstance(sys, control.TransferFunction):
        raise InvalidTypeError(f"sys must be a control.TransferFunction, got {type(sys).__name__}")
    if sys.ninputs != 1 or sys.noutputs != 1:
        raise InvalidArgumentError(
            f"sys must be SISO, got {sys.noutputs} outputs and {sys.ninputs} inputs"
        )
    if not sys.isdtime(strict=True):
        raise InvalidArgumentError(
            "sys must be a discrete-time system (dt > 0): a pulse transfer function"
        )
    num, den = control.tfdata(sys)

    def poly(coefficients):
        return sp.Add(
            *(
                _checks.exact(float(c), "coefficient") * z**i
                for i, c in enumerate(reversed(list(coefficients)))
            )
        )

    N, D = poly(num[0][0]), poly(den[0][0])
    if sp.expand(D) == 0:
        raise InvalidArgumentError("sys has a zero denominator")
    lead = sp.Poly(D, z).LC()
    return sp.factor_terms(sp.expand(N / lead)) / sp.expand(D / lead)
