"""Numbers from exact closed forms, at any precision.

A closed form from :func:`~derivations.inverse_z` or
:func:`~derivations.step_response` may hold ``RootSum`` terms -- sums over
the roots of a polynomial that the library never solved.
:func:`evaluate_sequence` evaluates such a sequence at given samples: the
roots of each ``RootSum``'s polynomial are computed once with mpmath's
``polyroots`` at the requested precision plus guard digits (and their
accuracy is checked), every term is evaluated in mpmath, and the result is
rounded to ``dps`` significant digits.  It shares no code with the
derivation, so it is also an independent check of it.

Reference: mpmath's ``polyroots`` (Durand--Kerner iteration with error
estimate), F. Johansson et al., *mpmath: a Python library for
arbitrary-precision floating-point arithmetic*.
"""

from __future__ import annotations

import mpmath
import sympy as sp

from . import _checks
from .errors import InvalidArgumentError, InvalidTypeError, PrecisionError

__all__ = ["evaluate_coefficients", "evaluate_expression", "evaluate_sequence"]

_GUARD = 20  # extra decimal digits for the roots and the summation


def _roots(poly: sp.Poly, dps: int) -> list:
    coeffs = [
        mpmath.mpmathify(complex(0) if c == 0 else sp.N(c, dps + _GUARD)) for c in poly.all_coeffs()
    ]
    roots, error = mpmath.polyroots(coeffs, maxsteps=400, extraprec=4 * (dps + _GUARD), error=True)
    if error > mpmath.mpf(10) ** (-(dps + _GUARD // 2)):
        raise PrecisionError(
            f"the roots of {poly.as_expr()} could not be found to {dps} digits "
            f"(error estimate {mpmath.nstr(error, 3)}); are they repeated?"
        )
    return roots


def evaluate_sequence(f, k, samples, dps: int = 30, subs: dict | None = None) -> list:
    """Values of the sequence ``f(k)`` at ``samples``, to ``dps`` significant digits.

    Parameters
    ----------
    f : Expr
        A closed form in ``k`` (``RootSum``, ``Piecewise``, ``KroneckerDelta``
        terms allowed).
    k : Symbol
        The sample index.
    samples : iterable of int
    dps : int
        Significant decimal digits of the result (1 to 10000).
    subs : dict, optional
        Values for the other symbols (parameters), keyed by the symbols
        themselves; after substitution ``f`` must depend on ``k`` only.
        Strings are refused, never evaluated (as keys and as values).

    Returns
    -------
    list of sympy.Float (or complex ``Float`` sums for complex sequences)

    See Also
    --------
    inverse_z : A closed-form sequence to evaluate.
    step_response : A closed-form step response to evaluate.
    step_metrics : The metrics of the numbers.

    Examples
    --------
    >>> import sympy as sp
    >>> from derivations import step_response
    >>> z = sp.Symbol('z'); k = sp.Symbol('k', integer=True, nonnegative=True)
    >>> g, T = sp.symbols('g T', positive=True)
    >>> y = step_response(g*T / (z**3 - z**2 + g*T), z, k)   # a RootSum: cubic loop
    >>> [str(v) for v in evaluate_sequence(y, k, range(3, 7), dps=12, subs={g: 1, T: sp.Rational(1, 10)})]
    ['0.100000000000', '0.200000000000', '0.300000000000', '0.390000000000']
    """
    k = _checks.as_symbol(k, "k")
    dps = _checks.check_dps(dps)
    f = _checks.as_expr(f, "f")  # never a string: sympify would run it as code
    subs = _checks.substitutions(subs)
    samples = _sample_indices(samples)
    if subs:
        f = f.xreplace(subs)
        f = _collapse(f)
    placeholders = {}
    for node in f.atoms(sp.RootSum):
        placeholders[node] = sp.Dummy("R")
    outer = f.xreplace(placeholders)
    others = outer.free_symbols - {k} - set(placeholders.values())
    for node in placeholders:
        others |= (node.poly.free_symbols - {node.poly.gen}) | (
            node.fun.expr.free_symbols - {k, node.fun.variables[0]}
        )
    if others:
        raise InvalidArgumentError(
            f"f depends on {', '.join(sorted(map(str, others)))} besides {k}; give their values in subs"
            + _checks.namesake_hint(others, subs)
        )
    sums = []  # lambdify only now: every symbol left is an argument (no name printed as code)
    for node, sym in placeholders.items():
        var = node.fun.variables[0]
        body = sp.lambdify((var, k), node.fun.expr, modules="mpmath")
        sums.append((sym, node.poly, body))
    out = []
    with mpmath.workdps(dps + _GUARD):
        roots = {sym: _roots(poly, dps) for sym, poly, _ in sums}
        for n in samples:
            values, scale = {}, mpmath.mpf(1)
            for sym, _, body in sums:
                terms = [body(r, n) for r in roots[sym]]
                values[sym] = sum(terms)
                scale = max(scale, max((abs(t) for t in terms), default=0))
            expr = outer.subs(k, n)
            number = sp.N(expr.xreplace({s: _to_sympy(v) for s, v in values.items()}), dps + _GUARD)
            re, im = number.as_real_imag()
            tiny = sp.Float(10) ** (-dps - _GUARD // 2) * sp.Float(scale)
            if abs(im) <= tiny:
                number = re  # a real sequence: the roots' imaginary parts cancel
            if abs(number) <= tiny:
                number = sp.Float(0)  # zero to this precision (the terms cancel)
            out.append(sp.N(number, dps))
    return out


def _constant_subtrees(expr: sp.Expr, z: sp.Symbol | None) -> set:
    """The largest subexpressions of ``expr`` free of ``z`` that are not plain numbers."""
    found: set = set()
    stack = [expr]
    while stack:
        node = stack.pop()
        if z is None or not node.has(z):
            if not node.is_Number:
                found.add(node)
            continue
        stack.extend(node.args)
    return found


class _Constant:
    """A constant expression evaluated in mpmath at any working precision."""

    def __init__(self, expr: sp.Expr, name: str):
        if expr.has(sp.RootSum):
            raise InvalidArgumentError(
                f"{name} holds a RootSum (a sum over roots in k): evaluate such a sequence "
                "with derivations.evaluate_sequence"
            )
        roots = list(expr.atoms(sp.CRootOf))
        left = expr.free_symbols
        if left:
            raise InvalidArgumentError(
                f"{name} depends on {', '.join(sorted(map(str, left)))}; give their values in subs"
            )
        self.roots = roots
        dummies = [sp.Dummy(f"r{i}") for i in range(len(roots))]
        body = expr.xreplace(dict(zip(roots, dummies)))
        # lambdify prints a sympy expression (never a user's string) as mpmath code
        self.fun = sp.lambdify(dummies, body, modules="mpmath")

    def value(self, wp: int):
        with mpmath.workdps(wp):
            return mpmath.mpmathify(self.fun(*[_crootof_value(r, wp) for r in self.roots]))


_ROOTS_CACHE: dict = {}


def _mpq(v) -> mpmath.mpf:
    """An end of sympy's isolating interval (a ``PythonMPQ`` or gmpy ``mpq``) in mpmath."""
    return mpmath.mpf(int(v.numerator)) / int(v.denominator)


def _crootof_value(r: sp.CRootOf, wp: int):
    """The value of ``r`` to ``wp`` digits: mpmath's roots of its polynomial, the one in its isolating box.

    sympy isolates the root (a certified interval or rectangle holding it
    alone); mpmath's ``polyroots`` gives every root with an error estimate;
    the root inside the box is ``r``.  Refining sympy's box to ``wp`` digits
    instead takes seconds per complex root.
    """
    key = (r.poly, wp)
    if key not in _ROOTS_CACHE:
        if len(_ROOTS_CACHE) > 256:
            _ROOTS_CACHE.clear()
        _ROOTS_CACHE[key] = _roots(sp.Poly(r.poly.as_expr(), r.poly.gen), wp - _GUARD)
    box = r._get_interval()
    margin = mpmath.mpf(10) ** (-(wp // 2))
    if r.is_real:
        lo, hi, ylo, yhi = _mpq(box.a), _mpq(box.b), -margin, margin
    else:
        lo, ylo, hi, yhi = (_mpq(v) for v in (box.ax, box.ay, box.bx, box.by))
    inside = [
        v
        for v in _ROOTS_CACHE[key]
        if lo - margin <= mpmath.re(v) <= hi + margin
        and ylo - margin <= mpmath.im(v) <= yhi + margin
    ]
    if len(inside) == 1:
        v = inside[0]
        return mpmath.mpf(mpmath.re(v)) if r.is_real else mpmath.mpc(v)
    re, im = r.evalf(wp + 5).as_real_imag()  # a box too wide to tell: sympy refines it
    return (
        mpmath.mpf(str(re)) if r.is_real else mpmath.mpc(mpmath.mpf(str(re)), mpmath.mpf(str(im)))
    )


_MAX_WORKING_DIGITS = 5000


def _vouched(evaluate, dps: int, what: str) -> list:
    """The values of ``evaluate(wp)`` (a list of ``(value, scale)``) on which two precisions agree.

    The working precision starts at ``dps + 20`` digits and doubles until two
    successive evaluations agree to ``dps + 1`` digits.  A value below the
    working precision relative to the size ``scale`` of the terms it sums, at
    three successive precisions, is zero.  Past 5,000 working digits:
    :class:`PrecisionError`.
    """
    levels = [dps + _GUARD]
    history = [evaluate(levels[0])]
    while True:
        levels.append(2 * levels[-1])
        history.append(evaluate(levels[-1]))
        out: list = []
        with mpmath.workdps(levels[-1]):
            for i in range(len(history[-1])):
                low, high = history[-2][i][0], history[-1][i][0]
                if low is None or high is None:
                    break
                tiny = [
                    abs(v[i][0]) <= mpmath.mpf(10) ** (3 - wp) * max(mpmath.mpf(1), v[i][1])
                    for v, wp in zip(history[-3:], levels[-3:])
                ]
                if all(tiny):
                    if len(tiny) < 3:
                        break  # a zero only when a third precision confirms it
                    out.append(sp.Float(0))
                elif not tiny[-1] and abs(low - high) <= mpmath.mpf(10) ** (-(dps + 1)) * abs(high):
                    out.append(_rounded(high, dps))
                else:
                    break
        if len(out) == len(history[-1]):
            return out
        if levels[-1] >= _MAX_WORKING_DIGITS:
            raise PrecisionError(
                f"{what} cannot be vouched for to {dps} digits: evaluations at {levels[-2]} and "
                f"{levels[-1]} working digits disagree (the exact form cancels nearly all of them); "
                "try a smaller dps"
            )


def _rounded(value, dps: int) -> sp.Expr:
    number = _to_sympy(value)
    re, im = number.as_real_imag()
    if abs(im) <= sp.Float(10) ** (-(dps + 1)) * abs(number):
        number = re
    return sp.N(number, dps)


def evaluate_expression(expr, dps: int = 30, subs: dict | None = None) -> sp.Expr:
    """The number ``expr`` (a gain bound, a coefficient, a pole) to ``dps`` digits.

    Every ``CRootOf`` is evaluated by sympy's certified root isolation; the
    expression is then evaluated in mpmath at ``dps + 20`` digits and at
    twice that, doubling until two evaluations agree to ``dps`` digits.
    Use it, not ``float()`` or a float64 ``lambdify``, for a large exact form:
    float64 keeps about 16 digits and a cancelling sum can lose all of them.

    Parameters
    ----------
    expr : Expr
        A constant expression (after ``subs``): numbers, ``exp``, ``cos``,
        radicals, ``CRootOf``, ``Piecewise`` whose conditions become decidable.
    dps : int
        Significant decimal digits of the result (1 to 10000).
    subs : dict, optional
        Values for the symbols, keyed by the symbols themselves (strings
        are refused, never evaluated).

    Returns
    -------
    sympy.Float (or a complex ``Float`` sum)

    Raises
    ------
    PrecisionError
        If evaluations still disagree within ``dps`` digits at 5,000
        working digits.

    See Also
    --------
    evaluate_coefficients : The coefficients of a pulse transfer function.
    evaluate_sequence : A sequence at given samples.
    stable_interval : Exact gain bounds to evaluate.

    Notes
    -----
    The agreement of two precisions is the standard a-posteriori test of
    floating-point error (J.-M. Muller et al., *Handbook of Floating-Point
    Arithmetic*, 2nd ed., ch. 12); the root isolation is sympy's ``CRootOf``.

    Examples
    --------
    >>> import sympy as sp
    >>> g = sp.Symbol('g', positive=True)
    >>> evaluate_expression(2 * sp.sin(sp.pi / 10) / g, dps=20, subs={g: sp.Rational(1, 10)})
    6.1803398874989484820
    >>> x = sp.Symbol('x')
    >>> evaluate_expression(sp.exp(-sp.CRootOf(x**5 - x - 1, 0)), dps=15)
    0.311204826256633
    """
    dps = _checks.check_dps(dps)
    expr = _checks.as_expr(expr, "expr")  # never a string: sympify would run it as code
    subs = _checks.substitutions(subs)
    if subs:
        expr = _collapse(expr.xreplace(subs))
    left = expr.free_symbols
    if left:
        raise InvalidArgumentError(
            f"expr depends on {', '.join(sorted(map(str, left)))}; give their values in subs"
            + _checks.namesake_hint(left, subs)
        )
    terms = [_Constant(t, "expr") for t in sp.Add.make_args(expr)]

    def value(work: int) -> list:
        parts = [t.value(work) for t in terms]
        with mpmath.workdps(work):
            return [(mpmath.fsum(parts), max((abs(v) for v in parts), default=mpmath.mpf(0)))]

    return _vouched(value, dps, "expr")[0]


def evaluate_coefficients(F, z, dps: int = 30, subs: dict | None = None) -> tuple[list, list]:
    """The coefficients of ``F(z) = N(z)/D(z)``, ``D`` monic, to ``dps`` digits.

    The fast way to the numbers of a large exact pulse transfer function (the
    ZOH of a plant with irrational poles holds ``exp``, ``cos`` and ``CRootOf``
    terms): the constant parts are evaluated once each, as in
    :func:`evaluate_expression` (two precisions, only agreed digits), and
    combined into the coefficients of the numerator and of the monic
    denominator, highest power first.  ``sympy.N`` of the same coefficients
    can take minutes.

    Parameters
    ----------
    F : Expr
        A rational function of ``z`` whose coefficients are constants (after
        ``subs``).
    z : Symbol
    dps : int
        Significant decimal digits (1 to 10000).
    subs : dict, optional
        Values for the other symbols, keyed by the symbols themselves.

    Returns
    -------
    num : list of sympy.Float
        The numerator's coefficients, highest power first.
    den : list of sympy.Float
        The monic denominator's, highest power first (``den[0] == 1``).  A coefficient that vanishes to
        the working precision (relative to the terms it sums) is ``0``.

    Raises
    ------
    PrecisionError
        If evaluations still disagree within ``dps`` digits at 5,000
        working digits.

    See Also
    --------
    evaluate_expression : One number.
    zoh_discretize : The exact pulse transfer functions to evaluate.
    to_control : The float64 transfer function for python-control.

    Notes
    -----
    Floating-point evaluation of exact coefficients: Ogata, *Discrete-Time
    Control Systems*, 2nd ed., sec. 3-5, warns that pulse-transfer
    coefficients of fast-sampled plants are sensitive to rounding; the
    check by two precisions makes the loss visible instead of silent.

    Examples
    --------
    >>> import sympy as sp
    >>> from derivations import zoh_discretize
    >>> s, z = sp.symbols('s z')
    >>> num, den = evaluate_coefficients(zoh_discretize(1 / (s * (s + 1)), s, z, 1), z, dps=12)
    >>> num, den
    ([0.367879441171, 0.264241117657], [1.00000000000, -1.36787944117, 0.367879441171])
    """
    z = _checks.as_symbol(z, "z")
    dps = _checks.check_dps(dps)
    F = _checks.as_expr(F, "F")
    subs = _checks.substitutions(subs)
    if subs:
        F = _collapse(F.xreplace(subs))
    left = F.free_symbols - {z}
    if left:
        raise InvalidArgumentError(
            f"F depends on {', '.join(sorted(map(str, left)))} besides {z}; give their values in subs"
            + _checks.namesake_hint(left, subs)
        )
    constants = list(_constant_subtrees(F, z))  # in any order (sorting would print them)
    dummies = [sp.Dummy(f"c{i}") for i in range(len(constants))]
    num, den = sp.fraction(sp.together(F.xreplace(dict(zip(constants, dummies)))))
    try:
        polys = [sp.Poly(part, z) for part in (num, den)]
    except sp.PolynomialError as exc:
        raise InvalidArgumentError(f"F is not a rational function of {z}") from exc
    if polys[1].is_zero:
        raise InvalidArgumentError("F has a zero denominator")
    parts = [_Constant(c, "F") for c in constants]
    terms = [
        [
            sp.Poly(coeff, *dummies).terms() if dummies else [((), coeff)]
            for coeff in poly.all_coeffs()
        ]
        for poly in polys
    ]
    sizes = [len(row) for row in terms]

    def coefficients(work: int) -> list:
        values = [p.value(work) for p in parts]
        rows = []
        with mpmath.workdps(work):
            for row in terms:
                for monomials in row:
                    products = []
                    for powers, c in monomials:
                        c = sp.Rational(c)
                        term = mpmath.mpf(int(c.p)) / int(c.q)
                        for v, e in zip(values, powers):
                            term *= v**e
                        products.append(term)
                    rows.append((mpmath.fsum(products), max((abs(m) for m in products), default=0)))
            lead, lead_scale = rows[sizes[0]]
            if abs(lead) <= mpmath.mpf(10) ** (3 - work) * max(mpmath.mpf(1), lead_scale):
                return [(None, 0)] * len(rows)  # the leading coefficient vanishes here: more digits
            return [(v / lead, s / abs(lead)) for v, s in rows]

    flat = _vouched(coefficients, dps, "a coefficient of F")
    return flat[: sizes[0]], flat[sizes[0] :]


def _sample_indices(samples) -> list[int]:
    """The sample indices: integers, at most MAX_SAMPLES of them (never strings)."""
    if isinstance(samples, (str, bytes)) or not hasattr(samples, "__iter__"):
        raise InvalidTypeError(
            f"samples must be an iterable of integers (e.g. range(10)), got {type(samples).__name__}"
        )
    out: list[int] = []
    for i, n in enumerate(samples):
        if len(out) >= _checks.MAX_SAMPLES:
            raise InvalidArgumentError(f"samples holds more than {_checks.MAX_SAMPLES} indices")
        out.append(_checks.check_count(n, f"samples[{i}]", maximum=10**18))
    return out


def _collapse(f):
    """Resolve a Piecewise whose conditions became numeric."""
    if isinstance(f, sp.Piecewise):
        for expr, cond in f.args:
            decided = sp.simplify(cond) if not isinstance(cond, bool) else cond
            if decided == sp.true:
                return _collapse(expr)
            if decided != sp.false:
                value = _decide(cond)
                if value:
                    return _collapse(expr)
        raise InvalidArgumentError("no branch of the Piecewise holds for these values")
    return f


def _decide(cond) -> bool:
    from ._constants import certified_sign  # noqa: PLC0415

    if isinstance(cond, sp.Eq):
        return certified_sign(cond.lhs - cond.rhs) == 0
    if isinstance(cond, (sp.StrictLessThan, sp.LessThan)):
        return certified_sign(cond.rhs - cond.lhs) == 1
    if isinstance(cond, (sp.StrictGreaterThan, sp.GreaterThan)):
        return certified_sign(cond.lhs - cond.rhs) == 1
    if isinstance(cond, sp.And):
        return all(_decide(c) for c in cond.args)
    raise InvalidArgumentError(f"cannot decide the condition {cond}")


def _to_sympy(value):
    if isinstance(value, mpmath.mpc):
        return sp.Float(value.real, mpmath.mp.dps) + sp.I * sp.Float(value.imag, mpmath.mp.dps)
    return sp.Float(value, mpmath.mp.dps)
