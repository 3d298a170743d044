"""Input checks shared by the public functions: the library's one door for user values.

Every public function of :mod:`derivations` converts its arguments here
first, so that bad input fails with a short ``ValueError`` or ``TypeError``
(types from :mod:`derivations.errors`) naming the argument and the problem,
never with a deep SymPy traceback or a silently wrong answer.

**No string is ever evaluated.**  ``sympy.sympify`` evaluates a string as
Python code; this module is the only place of the package that converts
values to SymPy objects, and it does so strictly (``_sympify``: numbers and
SymPy objects only).  ``tests/test_one_door.py`` checks, with :mod:`ast`,
that no other module calls ``sympify``, ``S(...)``, ``parse_expr``,
``eval`` or ``exec``.  The doors:

* :func:`exact` / :func:`as_expr` -- an expression or a number (floats read
  as the decimals they print);
* :func:`substitutions` -- a ``subs`` mapping, keys and values;
* :func:`transfer_function` / :func:`transfer_functions` -- a transfer
  function as an expression, a python-control ``TransferFunction``, a
  ``sympy.physics.control`` transfer function or ``(num, den)`` coefficients;
* :func:`check_count`, :func:`check_dps`, :func:`check_delay` -- the size
  limits (:data:`MAX_SAMPLES`, :data:`MAX_DPS`, :data:`MAX_DELAY`);
* :func:`basic` -- for the library's own values (strict, never a string);
* :func:`optional_import` -- an optional dependency, or
  :class:`~derivations.errors.MissingDependencyError` naming the extra.

Examples
--------
>>> import sympy as sp
>>> s = sp.Symbol('s')
>>> transfer_function(([1], [1, 0.5]), s, "G")
1/(s + 1/2)
>>> try:
...     exact("__import__('os')", "G")
... except InvalidTypeError as exc:
...     print(type(exc).__name__, "strings are never evaluated" in str(exc))
InvalidTypeError True
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from types import ModuleType
from typing import TYPE_CHECKING

import sympy as sp
from sympy.core.sympify import _sympify

from .errors import InvalidArgumentError, InvalidTypeError, MissingDependencyError

if TYPE_CHECKING:  # numpy is imported where it is used: `import derivations` stays light
    import numpy as np

__all__ = [
    "MAX_DEGREE",
    "MAX_DELAY",
    "MAX_DPS",
    "MAX_SAMPLES",
    "as_expr",
    "as_symbol",
    "basic",
    "check_count",
    "check_delay",
    "check_dps",
    "check_finite",
    "check_period",
    "as_polynomial",
    "as_rational_function",
    "exact",
    "optional_import",
    "substitutions",
    "transfer_function",
    "transfer_functions",
]

#: the most samples a function computes one by one (ideal_step, unified_step_values, ...)
MAX_SAMPLES = 100_000
#: the most significant digits asked of an arbitrary-precision evaluation
MAX_DPS = 10_000
#: the most samples of delay (z^-d) a function builds
MAX_DELAY = 1_000
#: the highest power of the variable in a polynomial or transfer function
MAX_DEGREE = 1_000

_STRING_HINT = (
    "strings are never evaluated; build it with sympy objects "
    "(sp.Symbol('s'), sp.Rational(1, 10)) or numbers"
)


def basic(value) -> sp.Basic:
    """A SymPy object from a value the library itself built (strict: never parses a string).

    For the package's internal use in place of ``sympify``: SymPy objects pass
    unchanged, Python and numpy numbers are converted, anything else
    (strings included) is refused.

    >>> basic(3), basic(sp.Rational(1, 2))
    (3, 1/2)
    """
    if isinstance(value, sp.Basic):
        return value
    if isinstance(value, (str, bytes)):
        raise InvalidTypeError(
            f"got the string {value!r} where a SymPy object is needed; {_STRING_HINT}"
        )
    try:
        return _sympify(value)
    except (sp.SympifyError, TypeError, ValueError) as exc:
        raise InvalidTypeError(
            f"cannot use {type(value).__name__} {value!r} as a SymPy object"
        ) from exc


def as_expr(value, name: str) -> sp.Expr:
    """Sympify ``value`` or raise ``TypeError`` naming the argument (a ``Poly`` is its expression)."""
    if isinstance(value, sp.Poly):
        value = value.as_expr()
    if isinstance(value, sp.Basic):
        expr = value
    else:
        if isinstance(value, (str, bytes)):
            raise InvalidTypeError(
                f"{name} must be a SymPy expression or a number, not the string "
                f"{shorten(repr(value))}; {_STRING_HINT}"
            )
        try:
            expr = _sympify(value)
        except (sp.SympifyError, TypeError, ValueError) as exc:
            raise InvalidTypeError(
                f"{name} must be a SymPy expression or a number, got "
                f"{type(value).__name__}: {value!r}"
            ) from exc
    if not isinstance(expr, sp.Expr):
        raise InvalidTypeError(
            f"{name} must be a SymPy expression, got {type(expr).__name__}: {expr}"
        )
    check_finite(expr, name)
    return expr


def shorten(expr, limit: int = 160) -> str:
    """``str(expr)``, cut in the middle with an ellipsis when longer than ``limit``."""
    text = str(expr)
    if len(text) <= limit:
        return text
    half = (limit - 5) // 2
    return f"{text[:half]} ... {text[-half:]}"


def as_symbol(value, name: str) -> sp.Symbol:
    """Return ``value`` if it is a SymPy symbol, else raise ``TypeError``."""
    if not isinstance(value, sp.Symbol):
        raise InvalidTypeError(
            f"{name} must be a SymPy Symbol (e.g. sp.Symbol('{name}')), got "
            f"{type(value).__name__}: {value!r}"
        )
    return value


def finite_real(value, name: str) -> float:
    """``value`` as a finite float: Python, numpy (0-d arrays too) or SymPy numbers; never strings.

    Raises ``TypeError`` for strings and non-numbers, ``ValueError`` for nan,
    infinities and complex values, each naming the argument.
    """
    import numpy as np  # noqa: PLC0415  (importing derivations stays free of numpy)

    if isinstance(value, (str, bytes)):
        raise InvalidTypeError(f"{name} must be a number, not the string {value!r}")
    if isinstance(value, bool) or value is None:
        raise InvalidTypeError(f"{name} must be a number, got {value!r}")
    if isinstance(value, np.ndarray):
        if value.shape != ():
            raise InvalidTypeError(
                f"{name} must be a single number, got an array of shape {value.shape}"
            )
        value = value[()]
    if isinstance(value, sp.Basic):
        if not (value.is_number and value.is_real):
            raise InvalidArgumentError(f"{name} must be a finite real number, got {value}")
    elif not isinstance(value, (int, float, np.integer, np.floating)):
        raise InvalidTypeError(f"{name} must be a number, got {type(value).__name__}: {value!r}")
    try:
        number = float(value) if not isinstance(value, sp.Basic) or value.is_finite else math.nan
    except OverflowError:  # an integer (or rational) beyond float64
        raise InvalidArgumentError(
            f"{name} = {shorten(value, 40)} is beyond the range of float64"
        ) from None
    if not math.isfinite(number):
        raise InvalidArgumentError(f"{name} must be a finite number, got {number}")
    return number


def real_array(values, name: str) -> np.ndarray:
    """``values`` as a 1-D float array: numbers only (never strings), real, any length.

    Non-finite entries are left for the caller to judge.

    >>> real_array([1, 2.5], "t").tolist()
    [1.0, 2.5]
    """
    import numpy as np  # noqa: PLC0415

    if isinstance(values, (str, bytes)):
        raise InvalidTypeError(
            f"{name} must be an array of numbers, not the string {shorten(repr(values))}"
        )
    array = np.asarray(values)
    if array.dtype.kind in "USO" and array.size:
        for i, v in enumerate(array.ravel().tolist()):
            if isinstance(v, (str, bytes)):
                raise InvalidTypeError(
                    f"{name}[{i}] is the string {shorten(repr(v))}; {name} must hold numbers"
                )
        if array.dtype.kind == "O":  # SymPy numbers, None, ...: one by one
            flat = array.ravel().tolist()
            array = np.array(
                [finite_real(v, f"{name}[{i}]") for i, v in enumerate(flat)], dtype=float
            ).reshape(array.shape)
    if array.dtype.kind == "c":
        raise InvalidArgumentError(f"{name} must be real, got complex values")
    if array.dtype.kind not in "biuf":
        raise InvalidTypeError(f"{name} must be an array of numbers, got dtype {array.dtype}")
    return array.astype(float)


def check_contains(expr: sp.Expr, var: sp.Symbol, name: str) -> None:
    """Refuse an expression that looks like a function of another variable.

    Without ``var`` an expression is accepted only as a constant: a number
    times a product of powers of symbols (a gain such as ``K`` or ``2*T``).
    ``1/(x + 1)`` is refused -- a transfer function in the wrong variable.
    """
    if var in expr.free_symbols or not expr.free_symbols:
        return
    namesakes = [v for v in expr.free_symbols if v.name == var.name]
    if namesakes:
        raise InvalidArgumentError(
            f"{name} = {shorten(expr)} contains a symbol named {var.name} that is not the "
            f"variable {var}: their assumptions differ ({namesakes[0].assumptions0} against "
            f"{var.assumptions0}); build both with the same sp.Symbol"
        )
    if all(
        f.is_number or (f.as_base_exp()[0].is_Symbol and f.as_base_exp()[1].is_Integer)
        for f in sp.Mul.make_args(expr)
    ):
        return
    raise InvalidArgumentError(
        _wrong_variable_message(expr, var, f"{name} = {shorten(expr)}")
        + " (only a constant gain may be free of it)"
    )


def check_finite(expr: sp.Expr, name: str) -> None:
    """Reject NaN and infinities anywhere inside ``expr``."""
    if expr.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
        raise InvalidArgumentError(f"{name} contains a non-finite number (nan or infinity): {expr}")


def check_period(T, name: str = "T") -> sp.Expr:
    """Check that the sampling period is positive.

    A number must be finite and > 0; a symbol must be declared positive
    (``sp.Symbol('T', positive=True)``), since every result (e^{pT},
    the orientation of stability intervals) depends on that sign.
    """
    T = as_expr(T, name)
    if T.is_number:
        if not T.is_real:
            raise InvalidArgumentError(f"sampling period {name} must be a real number, got {T}")
        if not T.is_positive:
            raise InvalidArgumentError(f"sampling period {name} must be positive, got {name} = {T}")
        return T
    if T.is_positive is False or T.is_nonpositive:
        raise InvalidArgumentError(f"sampling period {name} must be positive, got {name} = {T}")
    if not T.is_positive:
        raise InvalidArgumentError(
            f"sampling period {name} = {T} is not known to be positive; declare its "
            f"symbols positive, e.g. sp.Symbol('{T}', positive=True)"
        )
    return T


def check_delay(delay, name: str = "delay", maximum: int = MAX_DELAY) -> int:
    """Check that a computation delay is a whole number of samples from 0 to ``maximum``.

    >>> check_delay(2)
    2
    """
    if isinstance(delay, bool) or not isinstance(delay, (numbers.Integral, sp.Integer)):
        raise InvalidTypeError(
            f"{name} must be a non-negative integer number of samples, got "
            f"{type(delay).__name__}: {delay!r}"
        )
    delay = int(delay)
    if delay < 0:
        raise InvalidArgumentError(
            f"{name} must be a non-negative integer number of samples, got {delay}"
        )
    if delay > maximum:
        raise InvalidArgumentError(
            f"{name} = {delay} samples is beyond the limit of {maximum} (z^-{name} would "
            "be a polynomial of that degree)"
        )
    return delay


def check_count(n, name: str = "n", *, minimum: int = 0, maximum: int = MAX_SAMPLES) -> int:
    """A whole number from ``minimum`` to ``maximum`` (a count of samples), naming the argument.

    >>> check_count(5)
    5
    """
    if isinstance(n, bool) or not isinstance(n, (numbers.Integral, sp.Integer)):
        raise InvalidTypeError(f"{name} must be an integer, got {type(n).__name__}: {n!r}")
    n = int(n)
    if not minimum <= n <= maximum:
        raise InvalidArgumentError(
            f"{name} must be an integer from {minimum} to {maximum}, got {n}"
        )
    return n


def check_dps(dps, name: str = "dps") -> int:
    """Significant decimal digits: an integer from 1 to :data:`MAX_DPS`.

    >>> check_dps(30)
    30
    """
    if isinstance(dps, bool) or not isinstance(dps, (numbers.Integral, sp.Integer)):
        raise InvalidArgumentError(
            f"{name} must be an integer number of digits from 1 to {MAX_DPS}, got {dps!r}"
        )
    dps = int(dps)
    if not 1 <= dps <= MAX_DPS:
        raise InvalidArgumentError(
            f"{name} must be an integer number of digits from 1 to {MAX_DPS}, got {dps!r}"
        )
    return dps


def _wrong_variable_message(expr: sp.Expr, var: sp.Symbol, what: str) -> str:
    others = sorted(str(s) for s in expr.free_symbols)
    hint = (
        f" (a symbol named {var.name} with other assumptions is not {var}: build both with "
        "the same sp.Symbol)"
        if var.name in others
        else ""
    )
    return (
        f"{what} does not contain the variable {var} (it contains "
        f"{', '.join(others) if others else 'no symbols'}); wrong variable?{hint}"
    )


def check_degree(expr: sp.Expr, var: sp.Symbol, name: str) -> None:
    """Refuse a power of ``var`` (or of a factor holding it) beyond :data:`MAX_DEGREE`.

    Read from the expression's powers before anything is expanded, so that
    ``z**-10**6`` or ``(z - 1)**5000`` is refused at once rather than expanded
    into a million coefficients.

    >>> check_degree(sp.Symbol('z')**-3, sp.Symbol('z'), "G")
    """
    for power in expr.atoms(sp.Pow):
        base, exponent = power.as_base_exp()
        if exponent.is_Integer and abs(int(exponent)) > MAX_DEGREE and base.has(var):
            raise InvalidArgumentError(
                f"{name} holds ({shorten(base, 40)})**{exponent}: a degree beyond the limit of "
                f"{MAX_DEGREE} in {var}"
            )


def as_polynomial(expr, var: sp.Symbol, name: str = "poly", *, min_degree: int = 1) -> sp.Poly:
    """Return ``expr`` as a ``Poly`` in ``var``, with clear errors.

    Raises
    ------
    TypeError
        If ``expr`` is not a SymPy expression or ``var`` not a Symbol.
    ValueError
        If ``expr`` does not contain ``var``, is not a polynomial in it, or has
        degree below ``min_degree``.
    """
    var = as_symbol(var, "variable")
    if isinstance(expr, sp.Poly):
        expr = expr.as_expr()
    expr = as_expr(expr, name)
    if var not in expr.free_symbols:
        raise InvalidArgumentError(_wrong_variable_message(expr, var, f"{name} = {shorten(expr)}"))
    check_degree(expr, var, name)
    expr = sp.expand(expr)
    if not expr.is_polynomial(var):
        raise InvalidArgumentError(f"{name} = {expr} is not a polynomial in {var}")
    poly = sp.Poly(expr, var)
    if poly.degree() < min_degree:
        raise InvalidArgumentError(
            f"{name} = {expr} has degree {poly.degree()} in {var}; need >= {min_degree}"
        )
    return poly


def as_rational_function(expr, var: sp.Symbol, name: str) -> tuple[sp.Poly, sp.Poly]:
    """Split a rational function of ``var`` into numerator and denominator polys.

    Raises ``ValueError`` if ``expr`` is not rational in ``var`` or is zero over
    zero.
    """
    var = as_symbol(var, "variable")
    expr = as_expr(expr, name)
    check_degree(expr, var, name)
    if not expr.is_rational_function(var):
        raise InvalidArgumentError(f"{name} = {shorten(expr)} is not a rational function of {var}")
    num, den = sp.fraction(sp.cancel(sp.together(expr)))
    if den == 0:
        raise InvalidArgumentError(f"{name} = {expr} has a zero denominator")
    return sp.Poly(num, var), sp.Poly(den, var)


def exact(value, name: str) -> sp.Expr:
    """Sympify ``value`` and turn every float into the rational it prints as.

    ``0.1`` becomes ``1/10`` (not the binary fraction 3602879701896397/2**55),
    so that exact methods work on what the user wrote.
    """
    expr = as_expr(value, name)
    floats = expr.atoms(sp.Float)
    if floats:
        expr = expr.xreplace({f: sp.Rational(repr(float(f))) for f in floats})
    return expr


class SymbolRestore:
    """Substitutions between user symbols and real stand-ins (see real_symbols)."""

    def __init__(self, mapping: dict):
        self.mapping = mapping  # stand-in -> original
        self.inverse = {v: k for k, v in mapping.items()}


def real_symbols(exprs, exclude=frozenset()):
    """Replace symbols not known to be real by real stand-ins.

    Control parameters are real; real-form results (cos/sin pairs) need SymPy
    to know that.  Returns the substituted expressions and a
    :class:`SymbolRestore` to put the user's symbols back.
    """
    exprs = [basic(e) for e in exprs]
    free = set().union(*(e.free_symbols for e in exprs)) - set(exclude)
    mapping = {}
    for sym in sorted(free, key=str):
        if sym.is_real is not True:
            mapping[sp.Dummy(sym.name, real=True)] = sym
    restore = SymbolRestore(mapping)
    return [e.xreplace(restore.inverse) for e in exprs], restore


def check_polynomial(
    expr, var: sp.Symbol, name: str = "poly", *, min_degree: int = 1, expanded: bool = False
) -> int:
    """Validate ``expr`` as a polynomial in ``var`` as :func:`as_polynomial` does; its degree.

    No ``Poly`` is built: for coefficients full of ``exp`` atoms that costs
    seconds (the degree is read off the expanded terms instead).
    """
    var = as_symbol(var, "variable")
    if isinstance(expr, sp.Poly):
        expr = expr.as_expr()
    expr = as_expr(expr, name)
    if var not in expr.free_symbols:
        raise InvalidArgumentError(_wrong_variable_message(expr, var, f"{name} = {expr}"))
    if not expanded:
        expr = sp.expand(expr)
    if not expr.is_polynomial(var):
        raise InvalidArgumentError(f"{name} = {expr} is not a polynomial in {var}")
    degree = max(int(term.as_powers_dict().get(var, 0)) for term in sp.Add.make_args(expr))
    if degree < min_degree:
        raise InvalidArgumentError(
            f"{name} = {expr} has degree {degree} in {var}; need >= {min_degree}"
        )
    return degree


# -- mappings ----------------------------------------------------------------------


def substitutions(subs, name: str = "subs") -> dict:
    """A ``subs`` mapping with SymPy keys and exact values; strings refused, never evaluated.

    Keys must be SymPy expressions (usually symbols); values go through
    :func:`exact` (floats read as the decimals they print).  ``None`` is the
    empty mapping.

    >>> g = sp.Symbol('g')
    >>> substitutions({g: 0.5})
    {g: 1/2}
    """
    if subs is None:
        return {}
    if not isinstance(subs, Mapping):
        raise InvalidTypeError(
            f"{name} must be a dict from SymPy symbols to numbers, got {type(subs).__name__}"
        )
    checked = {}
    for key, value in subs.items():
        if isinstance(key, (str, bytes)):
            raise InvalidTypeError(
                f"{name} key {shorten(repr(key))} is a string: use the symbol itself "
                f"(sp.Symbol({key!r}) with the assumptions it was built with); {_STRING_HINT}"
            )
        if not isinstance(key, sp.Expr):
            raise InvalidTypeError(
                f"{name} key {key!r} must be a SymPy symbol, got {type(key).__name__}"
            )
        checked[key] = exact(value, f"{name}[{key}]")
    return checked


def namesake_hint(left, subs: dict) -> str:
    """A hint when a symbol left over has the name of a ``subs`` key with other assumptions.

    >>> namesake_hint({sp.Symbol('g', positive=True)}, {sp.Symbol('g'): 1})
    ' (subs has a key named g, but it is another symbol: its assumptions differ; use the very symbol of the expression)'
    """
    names = {getattr(key, "name", None) for key in subs}
    clashes = sorted(s.name for s in left if s.name in names)
    if not clashes:
        return ""
    return (
        f" (subs has a key named {', '.join(clashes)}, but it is another symbol: its "
        "assumptions differ; use the very symbol of the expression)"
    )


# -- optional dependencies --------------------------------------------------------


def optional_import(module: str, extra: str, purpose: str) -> ModuleType:
    """Import an optional dependency, or raise MissingDependencyError naming the extra.

    >>> optional_import("math", "none", "a doctest").__name__
    'math'
    """
    from importlib import import_module  # noqa: PLC0415

    try:
        return import_module(module)
    except ImportError as exc:
        raise MissingDependencyError(
            f"{purpose} needs the optional package {module.split('.')[0]!r}, which is not "
            f"installed: pip install 'servo-z[{extra}]'"
        ) from exc


# -- transfer functions from the neighbours ---------------------------------------


def _is_from(value, package: str) -> bool:
    """Whether ``value``'s class comes from ``package`` (checked without importing it)."""
    module = type(value).__module__ or ""
    return module == package or module.startswith(package + ".")


def _coefficients(values, var: sp.Symbol, name: str, part: str) -> list[sp.Expr]:
    """One coefficient sequence (descending powers), each entry exact and free of ``var``."""
    import numpy as np  # noqa: PLC0415  (importing derivations stays free of numpy)

    if isinstance(values, np.ndarray):
        if values.ndim != 1:
            raise InvalidArgumentError(
                f"{name}: the {part} must be a 1-D sequence of coefficients, got an array of "
                f"shape {values.shape}"
            )
        values = values.tolist()
    if isinstance(values, (str, bytes)) or not isinstance(values, (list, tuple)):
        raise InvalidTypeError(
            f"{name}: the {part} must be a list, tuple or 1-D array of coefficients "
            f"(descending powers), got {type(values).__name__}: {shorten(repr(values))}"
        )
    if not values:
        raise InvalidArgumentError(f"{name}: the {part} has no coefficients")
    if len(values) > MAX_DEGREE + 1:
        raise InvalidArgumentError(
            f"{name}: the {part} has {len(values)} coefficients, a degree beyond the limit "
            f"of {MAX_DEGREE}"
        )
    out = []
    for i, c in enumerate(values):
        where = f"{name} {part}[{i}]"
        if isinstance(c, (str, bytes)):
            raise InvalidTypeError(f"{where} is the string {shorten(repr(c))}; {_STRING_HINT}")
        if isinstance(c, bool) or not isinstance(c, (numbers.Number, sp.Expr)):
            raise InvalidTypeError(
                f"{where} must be a number or a SymPy expression, got {type(c).__name__}: "
                f"{shorten(repr(c))}"
            )
        c = exact(c, where)
        if var in c.free_symbols:
            raise InvalidArgumentError(
                f"{where} = {shorten(c)} contains {var}: coefficients are the numbers in front "
                f"of the powers of {var}"
            )
        out.append(c)
    return out


def _polynomial(coeffs: list[sp.Expr], var: sp.Symbol) -> sp.Expr:
    n = len(coeffs) - 1
    return sp.Add(*(c * var ** (n - i) for i, c in enumerate(coeffs)))


def _from_python_control(
    value, var: sp.Symbol, name: str, continuous: bool
) -> tuple[list, list, sp.Expr | None]:
    """``(num, den, dt)`` of a SISO python-control transfer function."""
    if type(value).__name__ != "TransferFunction":
        raise InvalidTypeError(
            f"{name} is a python-control {type(value).__name__}; give a TransferFunction "
            "(control.ss2tf converts a state-space system)"
        )
    control = optional_import("control", "control", f"reading {name}")
    if value.ninputs != 1 or value.noutputs != 1:
        raise InvalidArgumentError(
            f"{name} must be SISO, got {value.noutputs} outputs and {value.ninputs} inputs"
        )
    dt = value.dt
    if continuous:
        if not (dt is None or (dt is not True and dt == 0)):
            raise InvalidArgumentError(
                f"{name} is a sampled python-control system (dt = {dt}); a continuous "
                f"plant in {var} (dt = 0) is needed here"
            )
        period = None
    else:
        if dt is True:
            raise InvalidArgumentError(
                f"{name} is a discrete-time python-control system with an unspecified "
                "sampling period (dt=True); give dt as a number"
            )
        if dt is None or dt == 0:
            raise InvalidArgumentError(
                f"{name} is a continuous-time python-control system (dt = {dt}); a sampled "
                f"one in {var} is needed here (discretize it first: zoh_discretize)"
            )
        period = exact(float(dt), f"{name}.dt")
    num, den = control.tfdata(value)
    return list(num[0][0]), list(den[0][0]), period


def _from_sympy_control(value, var: sp.Symbol, name: str) -> tuple[sp.Expr, sp.Expr]:
    """``(num, den)`` expressions of a SISO ``sympy.physics.control`` transfer function."""
    from sympy.physics.control import lti as spc  # noqa: PLC0415  (only when one is passed)

    # Series, Parallel, Feedback -> TransferFunction (in sympy 1.13 Feedback is a
    # subclass of TransferFunction, so the exact class is what counts)
    if isinstance(value, spc.SISOLinearTimeInvariant) and type(value) is not spc.TransferFunction:
        value = value.doit()
    if not isinstance(value, spc.TransferFunction):
        raise InvalidTypeError(
            f"{name} is a sympy.physics.control {type(value).__name__}; give a SISO "
            "TransferFunction"
        )
    if value.var != var:
        same_name = value.var.name == var.name
        raise InvalidArgumentError(
            f"{name} is a sympy TransferFunction in {value.var}, not in {var}"
            + (
                ": the symbols' assumptions differ; build both with the same sp.Symbol"
                if same_name
                else ""
            )
        )
    return value.num, value.den


def _read(value, var: sp.Symbol, name: str, continuous: bool) -> tuple[sp.Expr, sp.Expr | None]:
    """``(expr, period)``: a transfer function as an exact expression and its dt (or None)."""
    period = None
    if _is_from(value, "control"):
        num, den, period = _from_python_control(value, var, name, continuous)
        num, den = (
            _polynomial(_coefficients(c, var, name, part), var)
            for c, part in ((num, "numerator"), (den, "denominator"))
        )
    elif _is_from(value, "sympy.physics.control"):
        num, den = _from_sympy_control(value, var, name)
        num, den = exact(num, f"{name} numerator"), exact(den, f"{name} denominator")
    elif (
        isinstance(value, (tuple, list))
        and len(value) == 2
        and all(
            isinstance(part, (tuple, list)) or type(part).__name__ == "ndarray" for part in value
        )
    ):
        num, den = (
            _polynomial(_coefficients(c, var, name, part), var)
            for c, part in zip(value, ("numerator", "denominator"))
        )
    elif isinstance(value, (tuple, list)) or type(value).__name__ == "ndarray":
        raise InvalidTypeError(
            f"{name} must be a SymPy expression, a transfer function (python-control or "
            "sympy.physics.control) or a (num, den) pair of coefficient sequences, got "
            f"{type(value).__name__}: {shorten(repr(value))}"
        )
    else:
        return exact(value, name), None
    if sp.expand(den) == 0:
        raise InvalidArgumentError(f"{name} has a zero denominator")
    return num / den, period


def transfer_function(
    value, var: sp.Symbol, name: str, *, continuous: bool = False, period=None
) -> sp.Expr:
    """A transfer function in ``var`` as an exact SymPy expression, from any of its forms.

    Parameters
    ----------
    value
        A SymPy expression; a python-control ``TransferFunction`` (SISO;
        continuous, ``dt = 0``, when ``continuous``, else sampled with a
        numeric ``dt``); a ``sympy.physics.control`` ``TransferFunction`` (or
        ``Series``/``Parallel``/``Feedback``) whose variable is ``var``; or a
        ``(num, den)`` pair of coefficient sequences or 1-D arrays in
        descending powers, as python-control takes them.  Floats are read as
        the decimals they print; strings are refused, never evaluated.
        python-control and ``sympy.physics.control`` are imported only when
        such an object is passed.
    var : Symbol
        ``s`` or ``z``.
    name : str
        The argument's name, for the messages.
    continuous : bool
        Whether a continuous plant (in s) is needed rather than a sampled one.
    period : number, optional
        The sampling period the caller was given: a sampled python-control
        system must have the same ``dt``.

    Examples
    --------
    >>> z = sp.Symbol('z')
    >>> transfer_function(([0.5], [1, -1, 0.5]), z, "G")
    1/(2*(z**2 - z + 1/2))
    """
    var = as_symbol(var, "variable")
    expr, dt = _read(value, var, name, continuous)
    check_degree(expr, var, name)
    if dt is not None and period is not None:
        T = basic(period)
        if T.is_number and sp.simplify(T - dt) != 0:
            raise InvalidArgumentError(
                f"{name} is sampled with dt = {dt} but the sampling period given is T = {T}"
            )
    return expr


def transfer_functions(var: sp.Symbol, period=None, **values) -> list[sp.Expr]:
    """Several sampled transfer functions (see :func:`transfer_function`) with one dt.

    Two python-control systems with different ``dt`` cannot be in one loop.

    >>> z = sp.Symbol('z')
    >>> transfer_functions(z, C=2, G=([1], [1, -1]))
    [2, 1/(z - 1)]
    """
    var = as_symbol(var, "z")
    out, seen = [], None
    for name, value in values.items():
        expr, dt = _read(value, var, name, False)
        check_degree(expr, var, name)
        if dt is not None:
            if seen is not None and sp.simplify(seen[1] - dt) != 0:
                raise InvalidArgumentError(
                    f"{seen[0]} is sampled with dt = {seen[1]} but {name} with dt = {dt}"
                )
            seen = (name, dt)
        out.append(expr)
    if seen is not None and period is not None:
        transfer_function(values[seen[0]], var, seen[0], period=period)
    return out
