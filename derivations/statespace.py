"""Exact zero-order-hold sampling of a state-space model.

``x' = A x + B u``, ``y = C x + D u`` with ``u`` held over each period ``T``:

    x(k+1) = Phi x(k) + Gamma u(k),   Phi = e^{A T},   Gamma = int_0^T e^{A r} dr B

(Ogata, *Discrete-Time Control Systems*, 2nd ed., §5-5;
Åström--Wittenmark, *Computer-Controlled Systems*, 3rd ed., §2.3).  Both
come from one exponential of the augmented matrix:
``exp([[A, B], [0, 0]] t) = [[e^{A t}, int_0^t e^{A r} dr B], [0, I]]``.
With a delay ``tau = lam T`` (``0 < lam < 1``) the input that acts over a
period is ``u(k-1)`` for ``tau`` and ``u(k)`` for the rest:

    x(k+1) = Phi x(k) + Gamma0 u(k) + Gamma1 u(k-1),
    Gamma0 = int_0^{T - tau} e^{A r} dr B,   Gamma1 = e^{A (T - tau)} int_0^tau e^{A r} dr B.

The exponential is exact: from the Jordan form of the (augmented) matrix,
``e^{J t}`` block by block (``e^{mu t} t^k / k!``), so ``t`` may be a
symbol.  A matrix whose eigenvalues have no closed form with symbolic
entries is refused (:class:`~derivations.errors.NotExactError`).
:func:`pulse_transfer_from_state_space` gives ``C (zI - Phi)^-1 Gamma + D``,
equal to :func:`derivations.zoh_discretize` of ``C (sI - A)^-1 B + D``.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import _checks
from ._constants import abstract_constants
from .errors import InvalidArgumentError, InvalidTypeError, NotExactError

__all__ = [
    "SampledStateSpace",
    "controllable_canonical_form",
    "matrix_exponential",
    "pulse_transfer_from_state_space",
    "zoh_state_space",
]


def _as_matrix(M, name: str) -> sp.Matrix:
    """A matrix of exact entries, each through the one door (strings refused, never parsed)."""
    if isinstance(M, sp.MatrixBase):
        rows = M.tolist()
    else:
        if hasattr(M, "tolist") and not isinstance(M, (str, bytes)):
            M = M.tolist()  # a numpy array (dtype=object included)
        if isinstance(M, (str, bytes)) or not isinstance(M, (list, tuple)):
            raise InvalidTypeError(
                f"{name} must be a matrix (a sympy Matrix or a list of rows), got "
                f"{type(M).__name__}"
            )
        rows = [list(r) if isinstance(r, (list, tuple)) else [r] for r in M]
        if any(isinstance(r, (str, bytes)) for r in M):
            raise InvalidTypeError(f"{name} holds a string; strings are never evaluated")
    if not rows or not rows[0]:
        raise InvalidArgumentError(f"{name} is empty: a state-space model needs at least one state")
    if any(len(r) != len(rows[0]) for r in rows):
        raise InvalidArgumentError(f"{name}: the rows have different lengths")
    checked = [
        [_checks.exact(e, f"{name}[{i}][{j}]") for j, e in enumerate(r)] for i, r in enumerate(rows)
    ]
    return sp.Matrix(checked)


def _exp_real_form(mu: sp.Expr, t: sp.Expr) -> sp.Expr:
    """``e^{mu t}`` as ``e^{u t} (cos(v t) + i sin(v t))`` for a complex number ``mu = u + i v``."""
    if mu.is_number and not mu.is_real:
        u, v = sp.re(mu), sp.im(mu)
        return sp.exp(u * t) * (sp.cos(v * t) + sp.I * sp.sin(v * t))
    return sp.exp(mu * t)


def _real_form(expr: sp.Expr) -> sp.Expr:
    """The imaginary parts of conjugate terms cancel: drop them when they do."""
    if not expr.has(sp.I):
        return expr
    real = sp.expand(sp.expand_complex(expr))
    return real if not real.has(sp.I) else expr


def matrix_exponential(A, t) -> sp.Matrix:
    """Exact ``e^{A t}`` from the Jordan form ``A = P J P^-1``.

    Parameters
    ----------
    A : Matrix
        Square; numbers (rationals, radicals) or symbols whose eigenvalues
        SymPy can write down.
    t : Expr
        A number or a symbol (real, for the real form of complex pairs).

    See Also
    --------
    zoh_state_space : The sampling that uses it.

    Examples
    --------
    >>> import sympy as sp
    >>> t = sp.Symbol('t', positive=True)
    >>> matrix_exponential([[0, 1], [0, 0]], t)
    Matrix([
    [1, t],
    [0, 1]])
    >>> matrix_exponential([[-1, 0], [0, -2]], t)
    Matrix([
    [exp(-t),         0],
    [      0, exp(-2*t)]])
    """
    A = _as_matrix(A, "A")
    t = _checks.exact(t, "t")
    if not A.is_square:
        raise InvalidArgumentError(f"A must be square, got shape {A.shape}")
    if A.is_zero_matrix:
        return sp.eye(A.rows)
    try:
        P, J = A.jordan_form()
    except (sp.MatrixError, NotImplementedError, ValueError) as exc:
        raise NotExactError(
            f"the eigenvalues of A = {_checks.shorten(A)} have no closed form here ({exc}); "
            "substitute numbers for its symbols, or use scipy.linalg.expm on numbers"
        ) from None
    n = J.rows
    E = sp.zeros(n, n)
    i = 0
    while i < n:
        mu = J[i, i]
        size = 1
        while i + size < n and J[i + size - 1, i + size] == 1 and J[i + size, i + size] == mu:
            size += 1
        growth = _exp_real_form(mu, t)
        for r in range(size):
            for c in range(r, size):
                E[i + r, i + c] = growth * t ** (c - r) / sp.factorial(c - r)
        i += size
    result = P * E * P.inv()
    return result.applyfunc(lambda e: _real_form(sp.powsimp(sp.expand(e))))


def _hold(A: sp.Matrix, B: sp.Matrix, t) -> tuple[sp.Matrix, sp.Matrix]:
    """``(e^{A t}, int_0^t e^{A r} dr B)`` from the augmented exponential."""
    n, m = A.rows, B.cols
    M = sp.zeros(n + m, n + m)
    M[:n, :n] = A
    M[:n, n:] = B
    E = matrix_exponential(M, t)
    return E[:n, :n], E[:n, n:]


@dataclass(frozen=True)
class SampledStateSpace:
    """``x(k+1) = Phi x(k) + Gamma0 u(k) + Gamma1 u(k-1)``, ``y = C x + D u(k - [lam > 0])``.

    Without a fractional delay ``Gamma1`` is zero and ``Gamma0`` is the
    usual ``Gamma`` (also available as :attr:`Gamma`).
    """

    Phi: sp.Matrix
    Gamma0: sp.Matrix
    Gamma1: sp.Matrix
    fraction: sp.Expr

    @property
    def Gamma(self) -> sp.Matrix:
        return self.Gamma0 + self.Gamma1


def zoh_state_space(A, B, T, delay_fraction=0) -> SampledStateSpace:
    """Exact ``Phi``, ``Gamma`` (and ``Gamma0``, ``Gamma1`` for a delay ``lam T``).

    Parameters
    ----------
    A, B : Matrix
        The continuous model ``x' = A x + B u``.
    T : Expr
        Sampling period (number or positive symbol).
    delay_fraction : Expr
        ``lam`` in ``[0, 1)``: the input arrives ``lam T`` after the sample
        (a number, or a symbol whose range the caller states).

    See Also
    --------
    matrix_exponential : The exact exponential it uses.
    pulse_transfer_from_state_space : Back to a pulse transfer function.
    controllable_canonical_form : A realisation of a transfer function.

    Notes
    -----
    Åström--Wittenmark, *Computer-Controlled Systems*, 3rd ed., §2.3;
    Ogata, *Discrete-Time Control Systems*, 2nd ed., §5-5.

    Examples
    --------
    >>> import sympy as sp
    >>> T = sp.Symbol('T', positive=True)
    >>> d = zoh_state_space([[0]], [[1]], T, delay_fraction=sp.Rational(1, 4))
    >>> d.Phi, d.Gamma0, d.Gamma1
    (Matrix([[1]]), Matrix([[3*T/4]]), Matrix([[T/4]]))
    """
    A = _as_matrix(A, "A")
    B = _as_matrix(B, "B")
    if not A.is_square or B.rows != A.rows:
        raise InvalidArgumentError(
            f"A ({A.shape}) must be square with as many rows as B ({B.shape})"
        )
    T = _checks.check_period(_checks.exact(T, "T"))
    lam = _checks.exact(delay_fraction, "delay_fraction")
    if lam.is_number and not (lam.is_real and 0 <= lam < 1):
        raise InvalidArgumentError(f"delay_fraction must lie in [0, 1), got {lam}")
    Phi, Gamma = _hold(A, B, T)
    if lam == 0:
        return SampledStateSpace(Phi, Gamma, sp.zeros(*Gamma.shape), lam)
    E0, Gamma0 = _hold(A, B, (1 - lam) * T)
    _, inner = _hold(A, B, lam * T)
    Gamma1 = (E0 * inner).applyfunc(lambda e: sp.powsimp(sp.expand(e)))
    return SampledStateSpace(Phi, Gamma0, Gamma1, lam)


def pulse_transfer_from_state_space(sampled: SampledStateSpace, C, D, z) -> sp.Matrix | sp.Expr:
    """``C (zI - Phi)^-1 (Gamma0 + Gamma1/z) + D z^-[lam > 0]`` (a scalar for one input and output).

    See Also
    --------
    zoh_state_space : The sampled matrices it takes.
    zoh_discretize : The same result from the transfer function.

    Examples
    --------
    >>> import sympy as sp
    >>> z = sp.Symbol('z'); T = sp.Symbol('T', positive=True)
    >>> d = zoh_state_space([[0]], [[1]], T, delay_fraction=sp.Rational(1, 2))
    >>> sp.factor(pulse_transfer_from_state_space(d, [[1]], [[0]], z))
    T*(z + 1)/(2*z*(z - 1))
    """
    if not isinstance(sampled, SampledStateSpace):
        raise InvalidTypeError("sampled must be the SampledStateSpace of zoh_state_space")
    C = _as_matrix(C, "C")
    D = _as_matrix(D, "D")
    z = _checks.as_symbol(z, "z")
    n = sampled.Phi.rows
    # exp, cos, sin as plain symbols while inverting: polynomial algebra, fast
    parts = [sampled.Phi, sampled.Gamma0, sampled.Gamma1, C, D]
    flat, consts = abstract_constants([e for M in parts for e in M], variables={z})
    pieces, start = [], 0
    for M in parts:
        pieces.append(sp.Matrix(M.rows, M.cols, flat[start : start + len(M)]))
        start += len(M)
    Phi, Gamma0, Gamma1, Cm, Dm = pieces
    zI = z * sp.eye(n) - Phi
    det = sp.expand(zI.det(method="berkowitz"))
    # H = [C adj(zI - Phi) (z Gamma0 + Gamma1) + D det z^[lam = 0]] / (det z)
    direct = det if sampled.fraction != 0 else det * z
    numerator = Cm * zI.adjugate(method="berkowitz") * (z * Gamma0 + Gamma1) + Dm * direct
    H = numerator.applyfunc(lambda e: consts.restore(sp.cancel(sp.expand(e) / (det * z))))
    return H[0, 0] if H.shape == (1, 1) else H


def controllable_canonical_form(G, s) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix]:
    """``(A, B, C, D)`` of a proper rational ``G(s)`` (Ogata §5-2, controllable canonical form).

    See Also
    --------
    zoh_state_space : Its exact sampling.
    pulse_transfer_from_state_space : Back to a pulse transfer function.

    Examples
    --------
    >>> import sympy as sp
    >>> s = sp.Symbol('s')
    >>> controllable_canonical_form(1/(s*(s + 1)), s)
    (Matrix([
    [0,  1],
    [0, -1]]), Matrix([
    [0],
    [1]]), Matrix([[1, 0]]), Matrix([[0]]))
    """
    s = _checks.as_symbol(s, "s")
    num, den = _checks.as_rational_function(_checks.exact(G, "G"), s, "G")
    n = den.degree()
    if num.degree() > n:
        raise InvalidArgumentError(f"G = {G} is improper: it has no state-space model")
    lead = den.LC()
    a = [c / lead for c in den.all_coeffs()]
    b = [sp.Integer(0)] * (n + 1 - len(num.all_coeffs())) + [c / lead for c in num.all_coeffs()]
    D = b[0]
    c = [sp.expand(b[i] - D * a[i]) for i in range(n + 1)]
    A = sp.zeros(n, n)
    for i in range(n - 1):
        A[i, i + 1] = 1
    for j in range(n):
        A[n - 1, j] = -a[n - j]
    B = sp.zeros(n, 1)
    if n:
        B[n - 1, 0] = 1
    C = sp.Matrix([[c[n - j] for j in range(n)]])
    return A, B, C, sp.Matrix([[D]])
